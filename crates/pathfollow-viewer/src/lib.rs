//! # pathfollow-viewer
//!
//! The interactive viewer of pathfollow, one app for the desktop window (eframe's native
//! runner) and the web page (eframe's web runner, WebAssembly). What differs (choosing and
//! dropping files, the page's downloads) is behind one small interface (`platform`),
//! implemented in `native` and `web`; only this crate root chooses between them.
//!
//! It is laid out as parts that each draw themselves (as egui's demo app gives each window a
//! `ui`): `playback` (play, scrub, timing), `settings` (method, compare views, curve
//! colour, camera, what the scene shows), [`files`] (typed, dialog, dropped, reloaded when
//! they change on the desktop; picked, dropped or fetched in the browser), `readout`
//! (where the object is, the live plots) and `views` (the 3D views, one per method in
//! compare mode, with linked cameras, drawn by `pathfollow-render` on egui's own wgpu
//! device). What a frame needs is made once per load or change of settings, never per
//! frame.
//!
//! Controls: left drag orbits, right or middle drag pans, the wheel zooms, a double click
//! focuses on the object, F frames everything, space plays and pauses.
//!
//! ```no_run
//! # #[cfg(not(target_arch = "wasm32"))]
//! # fn main() -> anyhow::Result<()> {
//! let outcome = pathfollow_viewer::run(pathfollow_viewer::ViewerOptions::default())?;
//! println!("drew {} frames", outcome.frames);
//! # Ok(())
//! # }
//! # #[cfg(target_arch = "wasm32")]
//! # fn main() {}
//! ```

mod blit;
mod camera;
pub mod files;
mod platform;
mod playback;
mod readout;
mod settings;
mod views;

#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(target_arch = "wasm32")]
pub mod web;

#[cfg(not(target_arch = "wasm32"))]
pub use native::{Outcome, display_available, run};

/// This build's platform: the desktop window.
#[cfg(not(target_arch = "wasm32"))]
fn this_platform() -> Box<dyn platform::Platform> {
    Box::new(native::Desktop)
}

/// This build's platform: the web page.
#[cfg(target_arch = "wasm32")]
fn this_platform() -> Box<dyn platform::Platform> {
    Box::new(web::Page)
}

use std::sync::Arc;

use anyhow::Result;
use eframe::egui;
use pathfollow_core::Path;
use pathfollow_core::compare::{Along, Measure};
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::mesh::{DEFAULT_MODEL_SIZE, Mesh};

pub use files::Source;

/// Samples a segment of the plots of twist and rotation step, at most.
const PLOT_SAMPLES_PER_SEGMENT: usize = 24;

/// Samples of the plots in all, about, where the path is long: one per segment at least
/// (the plots show 2000 of them; what a load costs must not grow 24 times the path).
const PLOT_SAMPLES: usize = 50_000;

/// What to open and how to start.
#[derive(Debug, Clone)]
pub struct ViewerOptions {
    /// Control points; the built-in spiral without them.
    pub path: Option<Source>,
    /// Wrap the control polygon.
    pub closed: bool,
    /// OBJ model; the built-in plane without one.
    pub model: Option<Source>,
    /// Close after this many seconds (for tests; the desktop only).
    pub quit_after: Option<f64>,
    /// Start without antialiasing (faster on software rasterizers).
    pub no_antialiasing: bool,
    /// The method to start with.
    pub method: Method,
    /// Start in compare mode.
    pub compare: bool,
    /// Start with the chase camera.
    pub chase: bool,
    /// Start paused with the object at this global parameter.
    pub at: Option<f64>,
    /// Start with the curve coloured by this measure.
    pub curve_color: Option<Measure>,
    /// Start with the ribbon of each view's frames along the curve.
    pub ribbon: bool,
    /// Ignore the tilts of the control-point file.
    pub no_tilt: bool,
    /// At `quit_after`, take a picture of the window (returned by [`run`]).
    pub screenshot: bool,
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
            curve_color: None,
            ribbon: false,
            no_tilt: false,
            screenshot: false,
        }
    }
}

/// What the app tells its platform: frames drawn, the adapter, the picture asked for, and
/// the status line (`ready: ...` or `error: ...`) that the web page shows for people and
/// programs.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// Frames drawn.
    pub frames: u64,
    /// Seconds since the first frame.
    pub seconds: f64,
    /// The graphics adapter.
    pub adapter: String,
    /// The window's picture as PNG, where one was asked for.
    pub screenshot: Option<Vec<u8>>,
    /// `ready: N control points, M segments, METHOD` once a scene is drawn, or `error:
    /// FILE:LINE: message` after a failed load.
    pub status: String,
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
    /// One orienter per method, for the readout, the plots and the views (shared: each
    /// method is prepared on the path once per load).
    methods: EveryMethod,
    /// Control points of the path.
    points: usize,
    /// Counts up with every load, so that the views know to build their scenes again.
    generation: u64,
}

/// Loads through the same code as the commands (`pathfollow_io::scene`: the same checks
/// and notes); the notes come back for the panel.
fn load(files: &files::Files, generation: u64) -> Result<(Loaded, Vec<String>)> {
    let (path_file, model_file) = files.read()?;
    let mut loaded = pathfollow_io::scene::load_path(path_file.as_ref(), files.closed)?;
    if files.no_tilt {
        loaded.path = loaded.path.without_tilt();
    }
    pathfollow_io::scene::require_single_precision(&loaded)?;
    let model = pathfollow_io::scene::load_model(model_file.as_ref())?;
    let path = loaded.path;
    let mesh = Arc::new(pathfollow_io::scene::sized_mesh(
        model,
        &path,
        Some(DEFAULT_MODEL_SIZE),
    ));
    let segments = path.curve().segment_count();
    let per_segment = (PLOT_SAMPLES / segments).clamp(1, PLOT_SAMPLES_PER_SEGMENT);
    let us = path.curve().uniform_params(per_segment);
    let methods = EveryMethod::new(&path, &FrameOptions::default());
    let along = Along::new(&methods, &us);
    let fallbacks = along
        .series
        .iter()
        .map(|s| (s.method, s.fallbacks))
        .collect();
    let loaded_scene = Loaded {
        plots: readout::Plots::new(&along),
        samples: us.len(),
        points: path.curve().control_points().len(),
        mesh,
        path,
        fallbacks,
        methods,
        generation,
    };
    Ok((loaded_scene, loaded.notes))
}

/// The viewer app: its parts, what was loaded, and what it reports to its platform.
pub struct Viewer {
    files: files::Files,
    /// How files are chosen and dropped, and the panel's extras, on this platform.
    platform: Box<dyn platform::Platform>,
    loaded: Option<Loaded>,
    /// The last load error (the last good scene stays).
    error: Option<String>,
    /// The last load's notes (repeated points).
    notes: Vec<String>,
    loads: u64,
    playback: playback::Playback,
    settings: settings::Settings,
    views: views::Views,
    quit_after: Option<f64>,
    /// The picture of the window to take before quitting, where one is asked for.
    screenshot: Option<Arc<std::sync::Mutex<Screenshot>>>,
    /// egui's clock at the first frame.
    started: Option<f64>,
    frame_time: f64,
    report: Arc<std::sync::Mutex<Report>>,
}

impl Viewer {
    /// The app for `options`; it reports to `report`.
    #[must_use]
    pub fn new(options: ViewerOptions, report: Arc<std::sync::Mutex<Report>>) -> Viewer {
        let mut settings = settings::Settings::new(
            options.method,
            options.compare,
            options.chase,
            !options.no_antialiasing,
        );
        settings.path.curve_color = options.curve_color;
        settings.ribbon = options.ribbon;
        let mut viewer = Viewer {
            files: {
                let mut files = files::Files::new(options.path, options.closed, options.model);
                files.no_tilt = options.no_tilt;
                files
            },
            platform: this_platform(),
            loaded: None,
            error: None,
            notes: Vec::new(),
            loads: 0,
            playback: playback::Playback::default(),
            settings,
            views: views::Views::default(),
            quit_after: options.quit_after,
            screenshot: options.screenshot.then(Default::default),
            started: None,
            frame_time: 0.0,
            report,
        };
        viewer.reload();
        if let (Some(u), Some(l)) = (options.at, &viewer.loaded) {
            viewer.playback.start_at(&l.path, u);
            viewer.playback.playing = false;
        }
        viewer
    }

    /// The files, for the platform to give new ones (the web page's picker, drop and
    /// fetch).
    pub fn files_mut(&mut self) -> &mut files::Files {
        &mut self.files
    }

    /// Chooses how the object is oriented, or compare mode.
    pub fn set_method(&mut self, method: Method, compare: bool) {
        self.settings.method = method;
        self.settings.compare = compare;
    }

    /// Puts the object at `u`, paused.
    pub fn set_u(&mut self, u: f64) {
        if let Some(l) = &self.loaded {
            self.playback.start_at(&l.path, u);
            self.playback.playing = false;
        }
    }

    /// Loads again; on failure the last good scene stays and the error shows.
    pub fn reload(&mut self) {
        self.loads += 1;
        match load(&self.files, self.loads) {
            Ok((l, notes)) => {
                self.loaded = Some(l);
                self.notes = notes;
                self.error = None;
            }
            Err(e) => self.error = Some(format!("{e:#}")),
        }
        self.files.loaded();
        self.publish_status();
    }

    /// The status line: the last error where the last load failed, else what is drawn.
    fn status(&self) -> String {
        match (&self.error, &self.loaded) {
            (Some(e), _) => format!("error: {e}"),
            (None, Some(l)) => {
                let method = if self.settings.compare && !self.settings.overlay {
                    "compare".to_owned()
                } else {
                    self.settings.method.name().to_owned()
                };
                format!(
                    "ready: {} control points, {} segments, {method}",
                    l.points,
                    l.path.curve().segment_count()
                )
            }
            (None, None) => "loading".to_owned(),
        }
    }

    /// Shows `error` as a load error (a file the platform could not fetch).
    pub fn show_error(&mut self, error: String) {
        self.error = Some(error);
        self.publish_status();
    }

    fn publish_status(&self) {
        let status = self.status();
        if let Ok(mut r) = self.report.lock() {
            r.status = status;
        }
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("pathfollow");
        self.playback.ui(ui);
        ui.separator();
        self.settings.ui(ui);
        ui.separator();
        if self.files.ui(ui, &mut *self.platform) {
            self.reload();
        }
        for e in [&self.error, &self.views.error].into_iter().flatten() {
            ui.colored_label(egui::Color32::from_rgb(200, 40, 40), e);
        }
        for note in &self.notes {
            ui.small(note);
        }
        let Some(l) = &self.loaded else { return };
        self.platform.extras_ui(
            ui,
            &platform::Shown {
                path: &l.path,
                mesh: &l.mesh,
                method: self.settings.method,
                compare: self.settings.compare,
                curve_color: self.settings.path.curve_color,
            },
        );
        ui.separator();
        let u = self.playback.u(&l.path);
        let method = self.settings.method;
        let frame = l.methods.get(method).at(u).frame;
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

    /// At `quit_after`: the picture, if asked for, then close.
    fn quit_when_due(&mut self, ui: &egui::Ui, elapsed: f64) {
        if !self.quit_after.is_some_and(|q| elapsed >= q) {
            return;
        }
        let Some(slot) = &self.screenshot else {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
            return;
        };
        let taken = slot
            .lock()
            .map(|mut s| std::mem::take(&mut *s))
            .unwrap_or_default();
        match taken {
            Screenshot::Taken(image) => {
                match screenshot_png(&image) {
                    Ok(png) => {
                        if let Ok(mut r) = self.report.lock() {
                            r.screenshot = Some(png);
                        }
                    }
                    Err(e) => self.error = Some(format!("{e:#}")),
                }
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
            }
            Screenshot::Coming => {
                // asked, not yet there
                if let Ok(mut s) = slot.lock() {
                    *s = Screenshot::Coming;
                }
            }
            Screenshot::NotAsked => {
                if let Ok(mut s) = slot.lock() {
                    *s = Screenshot::Coming;
                }
                let slot = slot.clone();
                ui.ctx().request_screenshot(move |image| {
                    if let Ok(mut s) = slot.lock() {
                        *s = Screenshot::Taken(image);
                    }
                });
            }
        }
    }
}

/// Where the window's picture stands.
#[derive(Debug, Default)]
enum Screenshot {
    /// Not asked for yet.
    #[default]
    NotAsked,
    /// Asked for, not there yet.
    Coming,
    /// Taken.
    Taken(Arc<egui::ColorImage>),
}

/// The window's picture as PNG.
fn screenshot_png(image: &egui::ColorImage) -> Result<Vec<u8>> {
    let [w, h] = image.size;
    let picture = pathfollow_render::Picture {
        width: w as u32,
        height: h as u32,
        rgba: image.pixels.iter().flat_map(|c| c.to_array()).collect(),
    };
    Ok(pathfollow_render::encode::png(&picture)?)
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
        let (now, dt) = ui.input(|i| (i.time, f64::from(i.unstable_dt).min(0.25)));
        let started = *self.started.get_or_insert(now);
        self.frame_time = if self.frame_time == 0.0 {
            dt
        } else {
            0.9 * self.frame_time + 0.1 * dt
        };
        if self.files.changed(now) {
            self.reload();
        }
        let (space, f_key, dropped) = ui.input(|i| {
            (
                i.key_pressed(egui::Key::Space) && !i.focused,
                i.key_pressed(egui::Key::F),
                i.raw.dropped_files.clone(),
            )
        });
        if space {
            self.playback.playing = !self.playback.playing;
        }
        if f_key && !ui.ctx().egui_wants_keyboard_input() {
            self.views.reset_camera();
        }
        if self.platform.take_dropped(&mut self.files, dropped) || self.files.take_delivered() {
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
                        views::ViewScene {
                            path: &l.path,
                            mesh: &l.mesh,
                            methods: &l.methods,
                            generation: l.generation,
                        },
                        &mut self.settings,
                        u,
                    );
                }
                None => {
                    ui.centered_and_justified(|ui| ui.label("nothing loaded"));
                }
            });
        let elapsed = now - started;
        let status = self.status();
        if let Ok(mut r) = self.report.lock() {
            r.frames += 1;
            r.seconds = elapsed;
            r.status = status;
            if let Some(a) = frame.wgpu_render_state().map(|r| r.adapter.get_info()) {
                r.adapter = format!("{} ({:?})", a.name, a.backend);
            }
        }
        self.quit_when_due(ui, elapsed);
        ui.ctx().request_repaint();
    }
}
