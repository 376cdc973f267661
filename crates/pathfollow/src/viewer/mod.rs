//! The interactive viewer: an eframe/egui window with the 3D views and a side panel. It is
//! laid out as parts that each draw themselves (as egui's demo app gives each window a
//! `ui`): [`playback`] (play, scrub, timing), [`settings`] (method, compare views, curve
//! colour, camera, what the scene shows), [`files`] (typed, dialog, dropped, reloaded when
//! they change), [`readout`] (where the object is, the live plots) and [`views`] (the 3D
//! views, one per method in compare mode, with linked cameras). What a frame needs is made
//! once per load or change of settings, never per frame.
//!
//! Controls: left drag orbits, right or middle drag pans, the wheel zooms, a double click
//! focuses on the object, F frames everything, space plays and pauses. Files open from
//! the panel (typed, or through the system's file dialog) or by dropping them on the window.

mod camera;
mod files;
mod playback;
mod readout;
mod settings;
mod views;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Result;
use eframe::egui;
use pathfollow_core::Path;
use pathfollow_core::compare::Along;
use pathfollow_core::frames::{FrameOptions, Method, Orienter};
use pathfollow_core::mesh::{DEFAULT_MODEL_SIZE, Mesh};

use crate::cli::PathArgs;
use crate::input::{load_model, load_path, require_single_precision};

/// Samples a segment of the plots of twist and rotation step.
const PLOT_SAMPLES_PER_SEGMENT: usize = 24;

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
    /// Start with the object at this global parameter, paused.
    pub at: Option<f64>,
    /// Start with the curve coloured by this measure.
    pub curve_colour: Option<pathfollow_core::compare::Measure>,
    /// At `quit_after`, save a PNG of the window here before closing.
    pub screenshot: Option<PathBuf>,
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
            at: None,
            curve_colour: None,
            screenshot: None,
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

/// What was loaded last with success: the path and the model, and what the panel shows
/// of them, computed once per load.
struct Loaded {
    path: Path,
    /// The model's mesh (centred and scaled), shared with the views' renderers.
    mesh: Arc<Mesh>,
    plots: readout::Plots,
    /// Samples of the plots.
    samples: usize,
    /// Fallbacks per method at the plot samples.
    fallbacks: Vec<(Method, usize)>,
    /// One orienter per method of [`Method::ALL`], for the readout.
    orienters: Vec<Orienter>,
    /// Counts up with every load, so that the views know to build their scenes again.
    generation: u64,
}

/// Loads through the same code as the commands (the same checks and notes).
fn load(files: &files::Files, generation: u64) -> Result<Loaded> {
    let loaded = load_path(&PathArgs {
        path: files.path.clone(),
        closed: files.closed,
    })?;
    require_single_precision(&loaded)?;
    let path = loaded.path;
    let mesh = Arc::new(load_model(
        files.model.as_deref(),
        &path,
        Some(DEFAULT_MODEL_SIZE),
    )?);
    let us = path.curve().uniform_params(PLOT_SAMPLES_PER_SEGMENT);
    let along = Along::new(&path, &us, &FrameOptions::default());
    let mut orienters: Vec<Orienter> = Method::ALL
        .iter()
        .map(|&m| Orienter::new(&path, m, &FrameOptions::default()))
        .collect();
    let fallbacks = orienters
        .iter_mut()
        .map(|o| {
            o.orient_all(&us);
            (o.method(), o.fallbacks())
        })
        .collect();
    Ok(Loaded {
        plots: readout::Plots::new(&along),
        samples: us.len(),
        mesh,
        path,
        fallbacks,
        orienters,
        generation,
    })
}

/// The viewer: its parts, and what was loaded.
struct Viewer {
    files: files::Files,
    loaded: Option<Loaded>,
    /// The last load error (the last good scene stays).
    error: Option<String>,
    loads: u64,
    playback: playback::Playback,
    settings: settings::Settings,
    views: views::Views,
    quit_after: Option<f64>,
    /// Where to save the window's picture before quitting, and the picture once it came.
    screenshot: Option<(PathBuf, ScreenshotSlot)>,
    started: Instant,
    frame_time: f64,
    stats: Arc<std::sync::Mutex<Stats>>,
}

impl Viewer {
    fn new(options: ViewerOptions, stats: Arc<std::sync::Mutex<Stats>>) -> Viewer {
        let mut settings = settings::Settings::new(
            options.method,
            options.compare,
            options.chase,
            !options.no_antialiasing,
        );
        settings.curve_colour = options.curve_colour;
        let mut viewer = Viewer {
            files: files::Files::new(options.path, options.closed, options.model),
            loaded: None,
            error: None,
            loads: 0,
            playback: playback::Playback::default(),
            settings,
            views: views::Views::default(),
            quit_after: options.quit_after,
            screenshot: options.screenshot.map(|f| (f, ScreenshotSlot::default())),
            started: Instant::now(),
            frame_time: 0.0,
            stats,
        };
        viewer.reload();
        if let (Some(u), Some(l)) = (options.at, &viewer.loaded) {
            viewer.playback.start_at(&l.path, u);
            viewer.playback.playing = false;
        }
        viewer
    }

    /// Loads again; on failure the last good scene stays and the error shows.
    fn reload(&mut self) {
        self.loads += 1;
        match load(&self.files, self.loads) {
            Ok(l) => {
                self.loaded = Some(l);
                self.error = None;
            }
            Err(e) => self.error = Some(format!("{e:#}")),
        }
        self.files.loaded();
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("pathfollow");
        self.playback.ui(ui);
        ui.separator();
        self.settings.ui(ui);
        ui.separator();
        if self.files.ui(ui) {
            self.reload();
        }
        for e in [&self.error, &self.views.error].into_iter().flatten() {
            ui.colored_label(egui::Color32::from_rgb(200, 40, 40), e);
        }
        let Some(l) = &self.loaded else { return };
        ui.separator();
        let u = self.playback.u(&l.path);
        let method = self.settings.method;
        let frame = l
            .orienters
            .iter()
            .find(|o| o.method() == method)
            .expect("one orienter a method")
            .at(u)
            .frame;
        let fallbacks = l
            .fallbacks
            .iter()
            .find(|(m, _)| *m == method)
            .map_or(0, |f| f.1);
        readout::readout(
            ui,
            &readout::Moment {
                path: &l.path,
                u,
                frame,
                fallbacks,
                samples: l.samples,
                frame_time: self.frame_time,
            },
        );
        ui.separator();
        l.plots.ui(ui, u, method, self.settings.compare);
    }
}

/// The window's picture: `None` before it is asked for, `Some(None)` while it comes.
type ScreenshotSlot = Arc<std::sync::Mutex<Option<Option<Arc<egui::ColorImage>>>>>;

/// Saves the window's picture as PNG, through the same output rules as every command.
fn save_screenshot(file: &std::path::Path, image: &egui::ColorImage) -> Result<()> {
    let [w, h] = image.size;
    let picture = pathfollow_render::Picture {
        width: w as u32,
        height: h as u32,
        rgba: image.pixels.iter().flat_map(|c| c.to_array()).collect(),
    };
    let bytes = pathfollow_render::encode::png(&picture)?;
    crate::output::write_output(Some(file), &[], &bytes)
}

/// An egui colour of a scene colour.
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
        if self.files.changed() {
            self.reload();
        }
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
            self.playback.playing = !self.playback.playing;
        }
        if f_key && !ui.ctx().egui_wants_keyboard_input() {
            self.views.reset_camera();
        }
        if self.files.dropped(dropped) {
            self.reload();
        }
        self.playback.advance(dt);
        egui::Panel::right("controls")
            .resizable(true)
            .default_size(340.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.side_panel(ui));
            });
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| match &self.loaded {
                Some(l) => {
                    let u = self.playback.u(&l.path);
                    self.views.ui(
                        ui,
                        frame,
                        (&l.path, &l.mesh, l.generation),
                        &mut self.settings,
                        u,
                    );
                }
                None => {
                    ui.centered_and_justified(|ui| ui.label("nothing loaded"));
                }
            });
        let elapsed = self.started.elapsed().as_secs_f64();
        if let Ok(mut s) = self.stats.lock() {
            s.frames += 1;
            s.seconds = elapsed;
            if let Some(a) = frame.wgpu_render_state().map(|r| r.adapter.get_info()) {
                s.adapter = format!("{} ({:?})", a.name, a.backend);
            }
        }
        if self.quit_after.is_some_and(|q| elapsed >= q) {
            match &self.screenshot {
                None => ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close),
                Some((file, slot)) => {
                    let taken = slot.lock().ok().and_then(|mut s| s.take());
                    match taken {
                        Some(Some(image)) => {
                            if let Err(e) = save_screenshot(file, &image) {
                                eprintln!("pathfollow: {e:#}");
                            }
                            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
                        }
                        Some(None) => {} // asked, not yet there
                        None => {
                            if let Ok(mut s) = slot.lock() {
                                *s = Some(None);
                            }
                            let slot = slot.clone();
                            ui.ctx().request_screenshot(move |image| {
                                if let Ok(mut s) = slot.lock() {
                                    *s = Some(Some(image));
                                }
                            });
                        }
                    }
                }
            }
        }
        ui.ctx().request_repaint();
    }
}
