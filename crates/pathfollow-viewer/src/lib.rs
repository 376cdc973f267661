//! # pathfollow-viewer
//!
//! The interactive viewer of pathfollow, one app for the desktop window (eframe's native
//! runner) and the web page (eframe's web runner, WebAssembly). What differs (choosing and
//! dropping files, the page's downloads) is behind one small interface (`platform`),
//! implemented in `native` and `web`; only this crate root chooses between them.
//!
//! A room per job:
//!
//! | file | job |
//! |---|---|
//! | `session` | load the files, prepare every method once, analyse; again after each edit |
//! | `analysis` | the plots, fallbacks and flips of the methods on a path, and as numbers for the page's worker |
//! | `views` | the 3D views (one per method in compare mode, linked cameras), drawn by `pathfollow-render` from what the session prepared |
//! | `panel` | the side panel: files, playback, `settings`, `keyed` keys, `readout` and plots |
//! | `editor/` | the path editor: state, verbs and `gesture`s (no egui), `input`, `geometry`, `paint`, `panel` |
//! | `app` | one frame, in order (`phases` times each part) |
//! | `state` | what the viewer reports: the status line, and the editor's state for tests and tools |
//! | `window` | the title, closing with unsaved edits, a test's screenshot |
//! | `platform`, `native`, `web` | what differs between the desktop window and the web page (`web/worker.rs`: the analysis worker) |
//!
//! Each part draws itself (as egui's demo app gives each window a `ui`); what a frame
//! needs is made once per load, edit or change of settings, never per frame. Controls: left drag orbits, right or middle drag pans, the wheel zooms, a double click
//! focuses on the object, F frames everything, space plays and pauses. Tab turns edit mode
//! on and off (`editor`: the path shaped in the views, undone step by step, saved).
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

mod analysis;
mod app;
mod before;
mod blit;
mod camera;
mod editor;
pub mod files;
mod keyed;
mod panel;
mod phases;
mod platform;
mod playback;
mod readout;
mod session;
mod settings;
mod state;
mod views;
mod window;

#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(target_arch = "wasm32")]
pub mod web;

#[cfg(not(target_arch = "wasm32"))]
pub use native::{Outcome, STATE_FILE_VARIABLE, ViewerError, run};

/// This build's analyst of long paths: threads on the desktop, workers on the page.
fn this_analyst() -> Box<dyn platform::Analyst> {
    #[cfg(not(target_arch = "wasm32"))]
    return Box::new(native::Threads);
    #[cfg(target_arch = "wasm32")]
    return Box::new(web::Workers);
}

/// This build's platform: the desktop window, or the web page.
fn this_platform() -> Box<dyn platform::Platform> {
    #[cfg(not(target_arch = "wasm32"))]
    return Box::new(native::Desktop);
    #[cfg(target_arch = "wasm32")]
    return Box::new(web::Page);
}

use std::sync::{Arc, Mutex};

use eframe::egui;
use pathfollow_core::compare::Measure;
use pathfollow_core::frames::Method;

pub use files::Source;
pub use phases::Phases;
pub use state::{ChangeShown, EditState, FlipList, Flips, Influence, KeysShown, Points, Report};

/// What to open and how to start.
#[derive(Debug, Clone, Default)]
pub struct ViewerOptions {
    /// Control points; the built-in spiral without them.
    pub path: Option<Source>,
    /// Wrap the control polygon.
    pub closed: bool,
    /// The model (OBJ, STL, glTF); the built-in plane without one.
    pub model: Option<Source>,
    /// The files the model names, at hand (the page fetches them beside its `model=`).
    pub companions: Vec<pathfollow_io::scene::NamedBytes>,
    /// What the front end could not take of how it was asked to start (the page's address
    /// parameters), one line each, shown in the panel.
    pub notes: Vec<String>,
    /// Draw the model in this one colour (linear RGBA) instead of its own.
    pub model_color: Option<glam::Vec4>,
    /// Ignore the tilts of the control-point file.
    pub no_tilt: bool,
    /// The file's points are points the curve passes through (at `u = 0, 1, 2, …`), not
    /// control points: the editor's handles are those points, on the curve.
    pub through: bool,
    /// The method to start with (the default: `rmf`).
    pub method: Method,
    /// Start in compare mode.
    pub compare: bool,
    /// Start with the chase camera (as `camera` of a
    /// [`CameraRig::Chase`](pathfollow_core::shot::CameraRig::Chase) at its default
    /// distances).
    pub chase: bool,
    /// Start with this camera (the command line's `--camera`, the page's `camera=`).
    pub camera: Option<pathfollow_core::shot::CameraRig>,
    /// The vertical field of view of a camera other than the orbit, degrees; `None`:
    /// [`DEFAULT_FOV_DEG`](pathfollow_core::shot::DEFAULT_FOV_DEG).
    pub fov_deg: Option<f64>,
    /// Start with this many copies of the object on the path (a train; 0 or 1: the object).
    pub objects: u32,
    /// Their spacing along the arc, path units; `None`: the model's length plus a tenth.
    pub spacing: Option<f64>,
    /// Start paused with the object at this global parameter.
    pub at: Option<f64>,
    /// Start with the curve coloured by this measure.
    pub curve_color: Option<Measure>,
    /// Start with the ribbon of each view's frames along the curve.
    pub ribbon: bool,
    /// Start with the object at interpolated keys: keys a segment and the way.
    pub keys: Option<(usize, pathfollow_core::keys::Interpolation)>,
    /// Start in edit mode.
    pub edit: bool,
    /// Start without antialiasing (faster on software rasterizers).
    pub no_antialiasing: bool,
    /// Close after this many seconds (for tests; the desktop only).
    pub quit_after: Option<f64>,
    /// At `quit_after`, take a picture of the window (returned by [`run`]).
    pub screenshot: bool,
}

/// The viewer app: its parts, and what it reports to its platform.
pub struct Viewer {
    /// What was loaded and prepared, and the editor of its path.
    session: session::Session,
    /// How files are chosen and dropped, and the panel's extras, on this platform.
    platform: Box<dyn platform::Platform>,
    playback: playback::Playback,
    settings: settings::Settings,
    /// Interpolated keys: the panel's choice, and the keys made for it.
    key_options: keyed::KeyOptions,
    interpolated: Option<keyed::Interpolated>,
    views: views::Views,
    window: window::Window,
    /// egui's clock at the first frame.
    started: Option<f64>,
    /// Seconds a frame, smoothed.
    frame_time: f64,
    report: Arc<Mutex<Report>>,
    /// [`ViewerOptions::notes`].
    start_notes: Vec<String>,
    /// Whether the last frame showed every row of the readout inside the window.
    readout_shown: bool,
    /// Where the frames' time went.
    phases: Phases,
}

impl Viewer {
    /// The app for `options`; it reports to `report`.
    #[must_use]
    pub fn new(options: ViewerOptions, report: Arc<Mutex<Report>>) -> Viewer {
        let camera =
            options.camera.or(options
                .chase
                .then_some(pathfollow_core::shot::CameraRig::Chase {
                    behind: pathfollow_core::shot::DEFAULT_CHASE_BEHIND,
                    above: pathfollow_core::shot::DEFAULT_CHASE_ABOVE,
                }));
        let shot = settings::Shot::starting(
            camera,
            options
                .fov_deg
                .unwrap_or(pathfollow_core::shot::DEFAULT_FOV_DEG),
            options.objects,
            options.spacing,
        );
        let mut settings = settings::Settings::new(
            options.method,
            options.compare,
            shot,
            !options.no_antialiasing,
        );
        settings.path.curve_color = options.curve_color;
        settings.ribbon = options.ribbon;
        let mut files = files::Files::new(options.path, options.closed, options.model);
        files.no_tilt = options.no_tilt;
        files.through = options.through;
        files.model_color = options.model_color;
        for c in options.companions {
            files.add_companion(c);
        }
        let key_options = options
            .keys
            .map_or_else(Default::default, |(per_segment, way)| keyed::KeyOptions {
                on: true,
                per_segment,
                way,
                ..Default::default()
            });
        let mut viewer = Viewer {
            session: session::Session::new(files, options.edit, this_analyst()),
            platform: this_platform(),
            playback: playback::Playback::default(),
            settings,
            key_options,
            interpolated: None,
            views: views::Views::default(),
            window: window::Window::new(options.quit_after, options.screenshot),
            started: None,
            frame_time: 0.0,
            report,
            start_notes: options.notes,
            readout_shown: false,
            phases: Phases::default(),
        };
        viewer.publish_status();
        if let Some(u) = options.at {
            viewer.set_u(u);
        }
        viewer
    }

    /// The files, for the platform to give new ones (the web page's picker, drop and
    /// fetch).
    pub fn files_mut(&mut self) -> &mut files::Files {
        &mut self.session.files
    }

    /// Puts the object at `u`, paused.
    pub fn set_u(&mut self, u: f64) {
        if let Some(l) = &self.session.loaded {
            self.playback.start_at(&l.path, u);
            self.playback.playing = false;
        }
    }

    /// Loads again; on failure the last good scene stays and the error shows. The
    /// editor starts again on what was loaded (its history goes).
    pub fn reload(&mut self) {
        self.session.reload();
        self.publish_status();
    }

    /// Saves the path as edited (the page's save button).
    pub fn request_save(&mut self) {
        self.session.save(&mut *self.platform, editor::Ask::Save);
    }

    /// Whether there are unsaved edits.
    #[must_use]
    pub fn dirty(&self) -> bool {
        self.session.dirty()
    }

    /// Shows `error` as a load error (a file the platform could not fetch).
    pub fn show_error(&mut self, error: String) {
        self.session.error = Some(error);
        self.publish_status();
    }

    /// The status line: `ready: ...` with the method shown, or the last error.
    fn status(&self) -> String {
        let shown = if self.settings.compare && !self.settings.overlay {
            "compare"
        } else {
            self.settings.method.name()
        };
        self.session.status(shown)
    }

    fn publish_status(&self) {
        let status = self.status();
        if let Ok(mut r) = self.report.lock() {
            r.status = status;
        }
    }
}

/// An egui colour of a scene colour (sRGB components in `0..=1`).
fn color32(c: [f32; 4]) -> egui::Color32 {
    egui::Color32::from_rgb(
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
    )
}
