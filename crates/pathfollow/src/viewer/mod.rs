//! The interactive viewer: an eframe/egui window with the 3D view (drawn by
//! `pathfollow-render` on egui's own wgpu device, shown as a texture) and a side panel:
//! playback, method and compare mode, files, the readout, and live plots per method of the
//! twist against the RMF and the rotation step along the path.
//!
//! Controls: left drag orbits, right or middle drag pans, the wheel zooms, a double click
//! focuses on the object, F frames everything, space plays and pauses. Files open from
//! the panel (typed, or through the system's file dialog) or by dropping them on the window.

mod camera;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Instant, SystemTime};

use anyhow::Result;
use eframe::egui;
use glam::DVec3;
use pathfollow_core::Path;
use pathfollow_core::compare::{Series, series};
use pathfollow_core::frames::{FrameOptions, Method, Orienter};
use pathfollow_core::mesh::{DEFAULT_MODEL_SIZE, Mesh};
use pathfollow_core::track::Timing;
use pathfollow_render::scene::colors;
use pathfollow_render::{Renderer, SceneBuilder, SceneOptions};

use camera::OrbitCamera;

use crate::cli::PathArgs;
use crate::input::{load_model, load_path, require_single_precision};

/// Samples a segment of the plots of twist and rotation step.
const PLOT_SAMPLES_PER_SEGMENT: usize = 24;

/// Seconds the object takes along the whole path at first.
const SECONDS_PER_RUN: f64 = 10.0;

/// How often files are checked for changes, seconds.
const WATCH_INTERVAL_S: f64 = 0.5;

/// The 3D view's resolution as a fraction of the window's pixels on a software rasterizer
/// (every pixel costs CPU time there); 1 on a GPU.
const SOFTWARE_RESOLUTION: f32 = 0.5;

/// A double click puts the camera this many model sizes from the object.
const FOCUS_DISTANCE: f64 = 4.0;

/// What to open and how long to stay.
#[derive(Debug, Clone)]
pub(crate) struct ViewerOptions {
    /// Control-point file; the built-in spiral without one.
    pub path: Option<PathBuf>,
    /// Wrap the control polygon.
    pub closed: bool,
    /// OBJ model; the built-in plane without one.
    pub model: Option<PathBuf>,
    /// Close the window after this many seconds (for tests).
    pub quit_after: Option<f64>,
    /// Start without antialiasing (faster on software rasterizers).
    pub no_antialiasing: bool,
    /// The method to start with.
    pub method: Method,
    /// Start in compare mode.
    pub compare: bool,
    /// Start with the chase camera.
    pub chase: bool,
}

impl Default for ViewerOptions {
    fn default() -> Self {
        Self {
            path: None,
            closed: false,
            model: None,
            quit_after: None,
            no_antialiasing: false,
            method: Method::Rmf,
            compare: false,
            chase: false,
        }
    }
}

/// Whether a window can open here (Linux needs an X11 or Wayland display).
pub(crate) fn display_available() -> bool {
    if cfg!(target_os = "linux") {
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some()
    } else {
        true
    }
}

/// Opens the window and runs until it is closed.
pub(crate) fn run(options: ViewerOptions) -> Result<()> {
    let native = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: egui::ViewportBuilder::default()
            .with_title("pathfollow")
            .with_inner_size([1280.0, 720.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    let stats = std::sync::Arc::new(std::sync::Mutex::new(Stats::default()));
    let app_stats = stats.clone();
    eframe::run_native(
        "pathfollow",
        native,
        Box::new(move |_cc| Ok(Box::new(Viewer::new(options, app_stats)))),
    )
    .map_err(|e| anyhow::anyhow!("the viewer failed: {e}"))?;
    let s = stats.lock().map(|s| s.clone()).unwrap_or_default();
    if s.frames > 0 {
        eprintln!(
            "pathfollow view: drew {} frames in {:.1} s ({:.1} frames/s) on {}",
            s.frames,
            s.seconds,
            s.frames as f64 / s.seconds.max(1e-9),
            s.adapter
        );
    }
    Ok(())
}

#[derive(Debug, Clone, Default)]
struct Stats {
    frames: u64,
    seconds: f64,
    adapter: String,
}

/// Playback modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PlayMode {
    Once,
    Loop,
    PingPong,
}

/// What was loaded last with success.
struct Loaded {
    path: Path,
    /// The model's mesh (centred and scaled), shared with the renderer's buffer cache from
    /// frame to frame.
    mesh: Arc<Mesh>,
    plots: Vec<Series>,
    plot_u: Vec<f64>,
    fallbacks: Vec<(Method, usize)>,
}

fn modified(file: &Option<PathBuf>) -> Option<SystemTime> {
    file.as_ref()
        .and_then(|f| std::fs::metadata(f).and_then(|m| m.modified()).ok())
}

/// Loads through the same code as the commands (the same checks and notes).
fn load(options: &ViewerOptions) -> Result<Loaded> {
    let loaded = load_path(&PathArgs {
        path: options.path.clone(),
        closed: options.closed,
    })?;
    require_single_precision(&loaded)?;
    let path = loaded.path;
    let mesh = Arc::new(load_model(
        options.model.as_deref(),
        &path,
        Some(DEFAULT_MODEL_SIZE),
    )?);
    let plot_u = path.curve().uniform_params(PLOT_SAMPLES_PER_SEGMENT);
    let plots = series(&path, &plot_u, &FrameOptions::default());
    let fallbacks = Method::ALL
        .iter()
        .map(|&m| {
            let mut o = Orienter::new(&path, m, &FrameOptions::default());
            o.orient_all(&plot_u);
            (m, o.fallbacks())
        })
        .collect();
    Ok(Loaded {
        mesh,
        path,
        plots,
        plot_u,
        fallbacks,
    })
}

struct Viewer {
    options: ViewerOptions,
    loaded: Option<Loaded>,
    error: Option<String>,
    stamps: (Option<SystemTime>, Option<SystemTime>),
    last_check: Instant,
    path_text: String,
    model_text: String,
    // playback
    method: Method,
    compare: bool,
    timing: Timing,
    mode: PlayMode,
    playing: bool,
    seconds_per_run: f64,
    progress: f64,
    direction: f64,
    // view
    orbit: Option<OrbitCamera>,
    chase: bool,
    control_polygon: bool,
    tangents: usize,
    tangent_scale: f64,
    grid: bool,
    antialiasing: bool,
    /// The 3D view's resolution as a fraction of the window's pixels; decided on the first
    /// frame: 1 on a GPU, 1/2 on a software rasterizer (llvmpipe), where every pixel costs.
    resolution: Option<f32>,
    // drawing
    renderer: Option<Renderer>,
    texture: Option<(egui::TextureId, [u32; 2])>,
    started: Instant,
    frame_time: f64,
    stats: std::sync::Arc<std::sync::Mutex<Stats>>,
}

impl Viewer {
    fn new(options: ViewerOptions, stats: std::sync::Arc<std::sync::Mutex<Stats>>) -> Viewer {
        let (loaded, error) = match load(&options) {
            Ok(l) => (Some(l), None),
            Err(e) => (None, Some(format!("{e:#}"))),
        };
        let antialiasing = !options.no_antialiasing;
        let (method, compare, chase) = (options.method, options.compare, options.chase);
        Viewer {
            path_text: options
                .path
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            model_text: options
                .model
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            stamps: (modified(&options.path), modified(&options.model)),
            options,
            loaded,
            error,
            last_check: Instant::now(),
            method,
            compare,
            timing: Timing::Speed,
            mode: PlayMode::Loop,
            playing: true,
            seconds_per_run: SECONDS_PER_RUN,
            progress: 0.0,
            direction: 1.0,
            orbit: None,
            chase,
            control_polygon: true,
            tangents: SceneOptions::default().tangents_per_segment,
            tangent_scale: SceneOptions::default().tangent_scale,
            grid: true,
            antialiasing,
            resolution: None,
            renderer: None,
            texture: None,
            started: Instant::now(),
            frame_time: 0.0,
            stats,
        }
    }

    /// Loads again; on failure the last good scene stays and the error shows.
    fn reload(&mut self) {
        match load(&self.options) {
            Ok(l) => {
                self.loaded = Some(l);
                self.error = None;
                self.orbit = None;
            }
            Err(e) => self.error = Some(format!("{e:#}")),
        }
        self.stamps = (modified(&self.options.path), modified(&self.options.model));
    }

    fn watch_files(&mut self) {
        if self.last_check.elapsed().as_secs_f64() < WATCH_INTERVAL_S {
            return;
        }
        self.last_check = Instant::now();
        let now = (modified(&self.options.path), modified(&self.options.model));
        if now != self.stamps {
            self.reload();
        }
    }

    fn advance(&mut self, dt: f64) {
        if !self.playing {
            return;
        }
        self.progress += self.direction * dt / self.seconds_per_run.max(0.1);
        if self.progress > 1.0 || self.progress < 0.0 {
            match self.mode {
                PlayMode::Once => {
                    self.progress = self.progress.clamp(0.0, 1.0);
                    self.playing = false;
                }
                PlayMode::Loop => self.progress = self.progress.rem_euclid(1.0),
                PlayMode::PingPong => {
                    self.direction = -self.direction;
                    self.progress = self.progress.clamp(0.0, 1.0);
                }
            }
        }
    }

    fn u(&self, path: &Path) -> f64 {
        match self.timing {
            Timing::Param => self.progress * path.u_max(),
            Timing::Speed => path.param_at(self.progress * path.length()),
        }
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("pathfollow");
        ui.horizontal(|ui| {
            if ui
                .button(if self.playing { "pause" } else { "play" })
                .clicked()
            {
                self.playing = !self.playing;
            }
            ui.radio_value(&mut self.mode, PlayMode::Once, "once");
            ui.radio_value(&mut self.mode, PlayMode::Loop, "loop");
            ui.radio_value(&mut self.mode, PlayMode::PingPong, "ping-pong");
        });
        ui.add(egui::Slider::new(&mut self.progress, 0.0..=1.0).text("along the path"));
        ui.add(egui::Slider::new(&mut self.seconds_per_run, 1.0..=60.0).text("seconds a run"));
        ui.horizontal(|ui| {
            ui.label("timing");
            ui.radio_value(&mut self.timing, Timing::Speed, "constant speed");
            ui.radio_value(&mut self.timing, Timing::Param, "even t (assignment)");
        });
        ui.separator();
        egui::ComboBox::from_label("method")
            .selected_text(self.method.name())
            .show_ui(ui, |ui| {
                for m in Method::ALL {
                    ui.selectable_value(&mut self.method, m, m.name());
                }
            });
        ui.checkbox(&mut self.compare, "compare: every method at once");
        if self.compare {
            ui.horizontal_wrapped(|ui| {
                for (m, c) in Method::ALL.iter().zip(colors::METHODS) {
                    ui.colored_label(color32(c), m.name());
                }
            });
        }
        ui.checkbox(&mut self.chase, "chase camera");
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.control_polygon, "control polygon");
            ui.checkbox(&mut self.grid, "grid");
            if ui
                .checkbox(&mut self.antialiasing, "antialiasing")
                .changed()
            {
                // a new renderer with the other sample count, and its texture registered anew
                self.renderer = None;
                self.texture = None;
            }
        });
        ui.add(egui::Slider::new(&mut self.tangents, 0..=16).text("tangents a segment"));
        if let Some(r) = &mut self.resolution {
            ui.add(egui::Slider::new(r, 0.25..=1.0).text("3D resolution"));
        }
        ui.add(
            egui::Slider::new(&mut self.tangent_scale, 0.02..=2.0)
                .logarithmic(true)
                .text("tangent length (x p')"),
        );
        ui.separator();
        ui.label("path file (empty: the built-in spiral)");
        ui.horizontal(|ui| {
            ui.text_edit_singleline(&mut self.path_text);
            if ui.button("browse").clicked()
                && let Some(f) = rfd::FileDialog::new()
                    .set_title("control points")
                    .pick_file()
            {
                self.path_text = f.display().to_string();
                self.options.path = Some(f);
                self.reload();
            }
        });
        ui.label("model file (empty: the built-in plane)");
        ui.horizontal(|ui| {
            ui.text_edit_singleline(&mut self.model_text);
            if ui.button("browse").clicked()
                && let Some(f) = rfd::FileDialog::new()
                    .set_title("OBJ model")
                    .add_filter("Wavefront OBJ", &["obj", "OBJ"])
                    .pick_file()
            {
                self.model_text = f.display().to_string();
                self.options.model = Some(f);
                self.reload();
            }
        });
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.options.closed, "closed");
            if ui.button("open").clicked() {
                let opt = |s: &str| (!s.trim().is_empty()).then(|| PathBuf::from(s.trim()));
                self.options.path = opt(&self.path_text);
                self.options.model = opt(&self.model_text);
                self.reload();
            }
        });
        ui.small(
            "or drop a control-point file or an .obj on the window; files reload when they change",
        );
        if let Some(e) = &self.error {
            ui.colored_label(egui::Color32::from_rgb(200, 40, 40), e);
        }
        ui.separator();
        self.readout(ui);
        ui.separator();
        self.plots(ui);
    }

    fn readout(&self, ui: &mut egui::Ui) {
        let Some(l) = &self.loaded else { return };
        let u = self.u(&l.path);
        let at = l.path.locate(u);
        let e = l.path.eval(u);
        let mut o = Orienter::new(&l.path, self.method, &FrameOptions::default());
        let frame = o.orient(u).frame;
        let v = |v: DVec3| format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z);
        egui::Grid::new("readout").num_columns(2).show(ui, |ui| {
            let mut row = |k: &str, val: String| {
                ui.label(k);
                ui.monospace(val);
                ui.end_row();
            };
            row("segment, t", format!("{}, {:.4}", at.segment, at.t));
            row("u, s", format!("{u:.4}, {:.3}", l.path.length_at(u)));
            row("position", v(e.position));
            row("tangent p'", v(e.d1));
            row("forward", v(frame.forward));
            row("up", v(frame.up));
            row("left", v(frame.left()));
            let fb = l
                .fallbacks
                .iter()
                .find(|(m, _)| *m == self.method)
                .map_or(0, |f| f.1);
            row("fallbacks", format!("{fb} of {} samples", l.plot_u.len()));
            row(
                "frame time",
                format!(
                    "{:.1} ms ({:.0} frames/s)",
                    self.frame_time * 1e3,
                    1.0 / self.frame_time.max(1e-9)
                ),
            );
        });
    }

    fn plots(&self, ui: &mut egui::Ui) {
        let Some(l) = &self.loaded else { return };
        let u_now = self.u(&l.path);
        for (title, pick) in [
            ("twist against rmf, degrees", 0usize),
            ("rotation step, degrees", 1usize),
        ] {
            ui.label(title);
            egui_plot::Plot::new(title)
                .height(120.0)
                .allow_scroll(false)
                .show(ui, |p| {
                    for (s, c) in l.plots.iter().zip(colors::METHODS) {
                        if !self.compare && s.method != self.method && s.method != Method::Rmf {
                            continue;
                        }
                        let ys = if pick == 0 { &s.twist_deg } else { &s.step_deg };
                        let points: Vec<[f64; 2]> =
                            l.plot_u.iter().zip(ys).map(|(&u, &y)| [u, y]).collect();
                        p.line(egui_plot::Line::new(s.method.name(), points).color(color32(c)));
                    }
                    p.vline(egui_plot::VLine::new("now", u_now).color(egui::Color32::GRAY));
                });
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let size = ui.available_size();
        let Some(render_state) = frame.wgpu_render_state() else {
            ui.label("this viewer needs the wgpu renderer");
            return;
        };
        let resolution = *self.resolution.get_or_insert_with(|| {
            if render_state.adapter.get_info().device_type == eframe::wgpu::DeviceType::Cpu {
                SOFTWARE_RESOLUTION
            } else {
                1.0
            }
        });
        let ppp = ui.ctx().pixels_per_point() * resolution;
        let (w, h) = (
            ((size.x * ppp) as u32).max(16),
            ((size.y * ppp) as u32).max(16),
        );
        let samples = if self.antialiasing { 4 } else { 1 };
        let renderer = self.renderer.get_or_insert_with(|| {
            let info = render_state.adapter.get_info();
            Renderer::with_device_and_samples(
                render_state.device.clone(),
                render_state.queue.clone(),
                format!("{} ({:?})", info.name, info.backend),
                samples,
            )
        });
        let Some(l) = &self.loaded else {
            ui.centered_and_justified(|ui| ui.label("nothing loaded"));
            return;
        };
        let options = SceneOptions {
            methods: if self.compare {
                Method::ALL.to_vec()
            } else {
                vec![self.method]
            },
            control_polygon: self.control_polygon,
            tangents_per_segment: self.tangents,
            tangent_scale: self.tangent_scale,
            grid: self.grid,
            ..SceneOptions::default()
        };
        let builder = SceneBuilder::new(&l.path, l.mesh.clone(), options);
        let aspect = f64::from(w) / f64::from(h);
        let orbit = *self
            .orbit
            .get_or_insert_with(|| OrbitCamera::from_camera(&builder.default_camera(aspect)));
        let u = match self.timing {
            Timing::Param => self.progress * l.path.u_max(),
            Timing::Speed => l.path.param_at(self.progress * l.path.length()),
        };
        let cam = if self.chase {
            let mut o = Orienter::new(&l.path, self.method, &FrameOptions::default());
            camera::chase(
                l.path.position(u),
                &o.orient(u).frame,
                f64::from(l.mesh.size()),
            )
        } else {
            orbit.camera()
        };
        let mut scene = builder.scene_at(u, cam);
        // widths are in the texture's pixels: keep them as wide on screen
        for line in &mut scene.lines {
            line.width = (line.width * resolution).max(1.0);
        }
        if let Err(e) = renderer.draw_to_texture(&scene, w, h) {
            self.error = Some(e.to_string());
            return;
        }
        let view = renderer.texture_view().expect("just drawn");
        let mut egui_renderer = render_state.renderer.write();
        let id = match self.texture {
            Some((id, dims)) if dims == [w, h] => id,
            Some((id, _)) => {
                egui_renderer.update_egui_texture_from_wgpu_texture(
                    &render_state.device,
                    view,
                    eframe::wgpu::FilterMode::Linear,
                    id,
                );
                id
            }
            None => egui_renderer.register_native_texture(
                &render_state.device,
                view,
                eframe::wgpu::FilterMode::Linear,
            ),
        };
        drop(egui_renderer);
        self.texture = Some((id, [w, h]));
        let response = ui.add(
            egui::Image::new(egui::load::SizedTexture::new(id, size))
                .sense(egui::Sense::click_and_drag()),
        );
        let orbit = self.orbit.as_mut().expect("set above");
        let d = response.drag_delta();
        if response.dragged_by(egui::PointerButton::Primary) {
            orbit.orbit(f64::from(d.x), f64::from(d.y));
        }
        if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            orbit.pan(f64::from(d.x), f64::from(d.y), f64::from(size.y));
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                orbit.zoom(f64::from(scroll));
            }
        }
        if response.double_clicked() {
            orbit.target = l.path.position(u);
            orbit.distance = f64::from(l.mesh.size()) * FOCUS_DISTANCE;
        }
    }
}

fn color32(c: [f32; 4]) -> egui::Color32 {
    egui::Color32::from_rgb(
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
    )
}

impl eframe::App for Viewer {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let dt = ui.input(|i| f64::from(i.unstable_dt)).min(0.25);
        self.frame_time = if self.frame_time == 0.0 {
            dt
        } else {
            0.9 * self.frame_time + 0.1 * dt
        };
        self.watch_files();
        let (space, f_key, dropped) = ui.input(|i| {
            (
                i.key_pressed(egui::Key::Space) && !i.focused,
                i.key_pressed(egui::Key::F),
                i.raw
                    .dropped_files
                    .iter()
                    .map(|f| f.path().to_path_buf())
                    .filter(|p| !p.as_os_str().is_empty())
                    .collect::<Vec<_>>(),
            )
        });
        if space {
            self.playing = !self.playing;
        }
        if f_key && !ui.ctx().egui_wants_keyboard_input() {
            self.orbit = None; // framed anew on the next draw
        }
        if !dropped.is_empty() {
            for file in dropped {
                let is_model = file
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("obj"));
                if is_model {
                    self.model_text = file.display().to_string();
                    self.options.model = Some(file);
                } else {
                    self.path_text = file.display().to_string();
                    self.options.path = Some(file);
                }
            }
            self.reload();
        }
        self.advance(dt);
        egui::Panel::right("controls")
            .resizable(true)
            .default_size(340.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.side_panel(ui));
            });
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.view(ui, frame));
        let elapsed = self.started.elapsed().as_secs_f64();
        if let Ok(mut s) = self.stats.lock() {
            s.frames += 1;
            s.seconds = elapsed;
            if let Some(r) = &self.renderer {
                s.adapter = r.adapter().to_owned();
            }
        }
        if self.options.quit_after.is_some_and(|q| elapsed >= q) {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
        ui.ctx().request_repaint();
    }
}
