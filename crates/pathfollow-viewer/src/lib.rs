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

mod before;
mod blit;
mod camera;
mod editor;
pub mod files;
mod keyed;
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
pub use native::{Outcome, STATE_FILE_VARIABLE, display_available, run};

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
    /// Start in edit mode.
    pub edit: bool,
    /// Start with the object at interpolated keys: keys a segment and the way.
    pub keys: Option<(usize, pathfollow_core::keys::Interpolation)>,
    /// Draw the model in this one colour (linear RGBA) instead of its own.
    pub model_color: Option<glam::Vec4>,
    /// The files the model names, at hand (the page fetches them beside its `model=`).
    pub companions: Vec<pathfollow_io::scene::NamedBytes>,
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
            keys: None,
            screenshot: false,
            edit: false,
            model_color: None,
            companions: Vec::new(),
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
    /// The window's title: the file's name, marked while edits are unsaved.
    pub title: String,
    /// Frames drawn while a gesture moved points (a drag), and their seconds: the editor's
    /// frame rate.
    pub drag_frames: u64,
    /// Seconds of those frames.
    pub drag_seconds: f64,
    /// Where the editor stands, for tests and tools (the page's status attributes).
    pub edit: EditState,
}

/// Every method's flips, `u` (shared: a long path has thousands, the same from one frame to
/// the next).
pub type Flips = Arc<Vec<(Method, f64)>>;

/// Where the editor stands, and the interpolated keys shown, for tests and tools: the page
/// writes it into the attributes of its status element (`data-points`, `data-selected`,
/// `data-edits`, `data-dirty`, `data-keys`), the desktop into the file named by
/// `PATHFOLLOW_VIEWER_STATE` where it is set.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EditState {
    /// Every control point's place in the first 3D view, `[x, y]` in points (the page's CSS
    /// pixels) from the window's top left; `None` behind the camera or off the view.
    pub points: Vec<Option<[f32; 2]>>,
    /// The selected indices, increasing.
    pub selected: Vec<usize>,
    /// Steps applied (undo lowers it).
    pub edits: usize,
    /// Whether there are unsaved edits.
    pub dirty: bool,
    /// Whether edit mode is on.
    pub on: bool,
    /// The interpolated keys the object is drawn at, where they are on.
    pub keys: Option<KeysShown>,
    /// Every method's flips (`pathfollow compare`'s), `u`.
    pub flips: Flips,
    /// What the last gesture did to each method (empty before the first).
    pub influence: Vec<ChangeShown>,
}

/// The interpolated keys shown (the panel's choice) and what they do at the object.
#[derive(Debug, Clone, PartialEq)]
pub struct KeysShown {
    /// `euler`, `nlerp`, `slerp` or `squad`.
    pub way: &'static str,
    /// Keys a segment.
    pub per_segment: usize,
    /// The Euler sequence, as SciPy writes it.
    pub sequence: String,
    /// The angle between the interpolated and the exact orientation of the method shown,
    /// at the object, degrees to a thousandth.
    pub error_deg: f64,
}

impl KeysShown {
    /// As JSON.
    #[must_use]
    pub fn json(&self) -> String {
        format!(
            "{{\"way\":\"{}\",\"per_segment\":{},\"sequence\":\"{}\",\"error_deg\":{}}}",
            self.way, self.per_segment, self.sequence, self.error_deg
        )
    }
}

/// `v` to a tenth (`-12.3`), written by integer arithmetic: the state of a 100,000-point
/// path is 200,000 such numbers, written during drags (a float's exact formatting cost a
/// tenth of a drag frame).
fn push_tenths(out: &mut String, v: f32) {
    let tenths = (f64::from(v) * 10.0).round() as i64;
    if tenths < 0 {
        out.push('-');
    }
    let mut a = tenths.unsigned_abs();
    // the digits backwards, the tenth first
    let mut digits = [0u8; 24];
    let mut n = 0;
    loop {
        digits[n] = b'0' + (a % 10) as u8;
        n += 1;
        a /= 10;
        if a == 0 && n >= 2 {
            break;
        }
    }
    for (i, &d) in digits[..n].iter().enumerate().rev() {
        out.push(char::from(d));
        if i == 1 {
            out.push('.');
        }
    }
}

impl EditState {
    /// `points` as a JSON array (`null` for a point not shown).
    #[must_use]
    pub fn points_json(&self) -> String {
        let mut out = String::with_capacity(self.points.len() * 16 + 2);
        out.push('[');
        for (i, p) in self.points.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            match p {
                Some([x, y]) => {
                    out.push('[');
                    push_tenths(&mut out, *x);
                    out.push(',');
                    push_tenths(&mut out, *y);
                    out.push(']');
                }
                None => out.push_str("null"),
            }
        }
        out.push(']');
        out
    }

    /// The whole state as one JSON object.
    #[must_use]
    pub fn json(&self) -> String {
        self.json_with_flips(&self.flips_json())
    }

    /// [`json`](Self::json) with `flips` as [`flips_json`](Self::flips_json) wrote them
    /// (kept by a writer while they stay: a long path has thousands).
    #[must_use]
    pub fn json_with_flips(&self, flips: &str) -> String {
        format!(
            "{{\"points\":{},\"selected\":{:?},\"edits\":{},\"dirty\":{},\"edit\":{},\"keys\":{},\"flips\":{},\"influence\":{}}}",
            self.points_json(),
            self.selected,
            self.edits,
            self.dirty,
            self.on,
            self.keys
                .as_ref()
                .map_or("null".to_owned(), KeysShown::json),
            flips,
            self.influence_json()
        )
    }

    /// `flips` as JSON: `[{"method": M, "u": U}, ...]`.
    #[must_use]
    pub fn flips_json(&self) -> String {
        let items: Vec<String> = self
            .flips
            .iter()
            .map(|(m, u)| format!("{{\"method\":\"{}\",\"u\":{u}}}", m.name()))
            .collect();
        format!("[{}]", items.join(","))
    }

    /// `influence` as JSON: `{M: {"from": U, "to": U, "tail_roll_deg": A or null}, ...}`
    /// (`from` and `to` null where nothing changed), `null` before the first edit.
    #[must_use]
    pub fn influence_json(&self) -> String {
        if self.influence.is_empty() {
            return "null".to_owned();
        }
        let opt = |v: Option<f64>| v.map_or("null".to_owned(), |v| v.to_string());
        let items: Vec<String> = self
            .influence
            .iter()
            .map(|c| {
                format!(
                    "\"{}\":{{\"from\":{},\"to\":{},\"tail_roll_deg\":{}}}",
                    c.method.name(),
                    opt(c.changed.map(|c| c.0)),
                    opt(c.changed.map(|c| c.1)),
                    opt(c.tail_roll_deg)
                )
            })
            .collect();
        format!("{{{}}}", items.join(","))
    }
}

/// One method's part of what the last gesture did ([`EditState::influence`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ChangeShown {
    /// The method.
    pub method: Method,
    /// Where its frames changed, `u` from and to.
    pub changed: Option<(f64, f64)>,
    /// The roll of a tail that only rolled, degrees.
    pub tail_roll_deg: Option<f64>,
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
    /// Counts up with every load and every edit, so that the views know to build their
    /// scenes again.
    generation: u64,
    /// Counts up with every load from the files (not with edits): a new load is framed
    /// again, an edit keeps the camera.
    load: u64,
    /// The plots are those of the path before a drag that goes on (a long path's plots
    /// are made again when the drag ends).
    plots_stale: bool,
    /// Every method's flips, as `pathfollow compare --per-segment` [`flip_samples`]
    /// reports them (stale with the plots).
    flips: Flips,
    /// The diagonal of the curve's bounding box, the readout's scale of nearness to
    /// breaking (stale with the plots: the box takes a pass over the whole path).
    diagonal: f64,
}

/// The diagonal of `path`'s curve's bounding box.
fn diagonal(path: &Path) -> f64 {
    let (lo, hi) = path.curve().bounding_box();
    (hi - lo).length()
}

/// Samples a segment at which the viewer finds the flips: `compare`'s default, fewer on a
/// long path (so that finding them costs at most about 50,000 samples a method).
fn flip_samples(segments: usize) -> usize {
    (50_000 / segments.max(1)).clamp(1, pathfollow_core::path::DEFAULT_SAMPLES_PER_SEGMENT)
}

impl Loaded {
    /// What the editor reads of this scene, `method` the one shown.
    fn edit_shown(&self, method: Method) -> editor::Shown<'_> {
        editor::Shown {
            path: &self.path,
            methods: &self.methods,
            method,
            model_size: f64::from(self.mesh.size()),
        }
    }
}

/// Loads through the same code as the commands (`pathfollow_io::scene`: the same checks
/// and notes); the path, the model's mesh and the notes for the panel.
fn load(files: &files::Files) -> Result<(Path, Arc<Mesh>, Vec<String>)> {
    let (path_file, model_file) = files.read()?;
    let mut loaded = pathfollow_io::scene::load_path(path_file.as_ref(), files.closed)?;
    if files.no_tilt {
        loaded.path = loaded.path.without_tilt();
    }
    pathfollow_io::scene::require_single_precision(&loaded)?;
    let model = pathfollow_io::scene::load_model(model_file.as_ref(), files.companions())?;
    let mut notes = loaded.notes;
    notes.extend(model.notes.iter().cloned());
    let mesh = pathfollow_io::scene::sized_mesh(model, &loaded.path, Some(DEFAULT_MODEL_SIZE));
    let mesh = match files.model_color {
        Some(color) => mesh.painted(color),
        None => mesh,
    };
    Ok((loaded.path, Arc::new(mesh), notes))
}

/// The flips born and gone from `old` to `new` (an edit), told in `announcements`.
fn announce_flips(announcements: &mut Vec<String>, old: &Loaded, new: &Loaded) {
    if new.plots_stale {
        return;
    }
    let stretch = pathfollow_core::influence::EditedStretch::between(&old.path, &new.path);
    let samples = flip_samples(new.path.curve().segment_count());
    announce(announcements, (&old.flips, &new.flips), stretch, samples);
}

/// Tells the flips born and gone from the flips `before` to `after` of an edit that
/// changed `stretch`, keeping the last [`ANNOUNCEMENTS`].
fn announce(
    announcements: &mut Vec<String>,
    (before, after): (
        &[pathfollow_core::influence::Flip],
        &[pathfollow_core::influence::Flip],
    ),
    stretch: Option<pathfollow_core::influence::EditedStretch>,
    per_segment: usize,
) {
    for method in Method::ALL {
        let (born, gone) =
            pathfollow_core::influence::flips_diff(method, (before, after), stretch, per_segment);
        for u in born {
            announcements.push(format!("{}: flip born at u {u:.2}", method.name()));
        }
        for u in gone {
            announcements.push(format!("{}: flip gone (was u {u:.2})", method.name()));
        }
    }
    let extra = announcements.len().saturating_sub(ANNOUNCEMENTS);
    announcements.drain(..extra);
}

/// Flip announcements the panel keeps.
const ANNOUNCEMENTS: usize = 6;

/// What the panel and the views need of `path`: the methods prepared on it and the plots.
fn prepare(path: Path, mesh: Arc<Mesh>, generation: u64, load: u64) -> Loaded {
    let methods = EveryMethod::new(&path, &FrameOptions::default());
    let (plots, samples, fallbacks) = analyse(&path, &methods);
    let flips = Arc::new(pathfollow_core::influence::flips(
        &methods,
        flip_samples(path.curve().segment_count()),
    ));
    Loaded {
        flips,
        plots,
        samples,
        points: path.curve().control_points().len(),
        mesh,
        diagonal: diagonal(&path),
        path,
        fallbacks,
        methods,
        generation,
        load,
        plots_stale: false,
    }
}

/// The plots of `methods` on `path`, how many samples they have and the fallbacks of each
/// method among them.
fn analyse(path: &Path, methods: &EveryMethod) -> (readout::Plots, usize, Vec<(Method, usize)>) {
    let segments = path.curve().segment_count();
    let per_segment = (PLOT_SAMPLES / segments).clamp(1, PLOT_SAMPLES_PER_SEGMENT);
    let us = path.curve().uniform_params(per_segment);
    let along = Along::new(methods, &us);
    let fallbacks = along
        .series
        .iter()
        .map(|s| (s.method, s.fallbacks))
        .collect();
    (readout::Plots::new(&along), us.len(), fallbacks)
}

/// Segments up to which the plots follow a drag frame by frame; a longer path's plots
/// are made again when the drag ends (every method along the whole path after the moved
/// point: about 0.5 s on a path of 100,000 segments).
const LIVE_PLOT_SEGMENTS: usize = 4096;

/// `old` made again on `path`, an edit of its path whose first changed control point is
/// `first_point`: the arc-length table ([`Path::edit_of`]) and the methods
/// ([`EveryMethod::after_edit`]) take over what they made before the edit; the plots are
/// made again unless a drag goes on over a long path (`dragging`).
fn after_edit(
    old: &Loaded,
    path: Path,
    first_point: usize,
    dragging: bool,
    generation: u64,
) -> Loaded {
    let first = pathfollow_core::edit::first_changed_segment(first_point, path.curve().is_closed());
    // the arc-length table and the methods' carried grids are kept up to the edit
    let path = path.edit_of(&old.path, first);
    let methods = old.methods.after_edit(&path, first);
    let live = !dragging || path.curve().segment_count() <= LIVE_PLOT_SEGMENTS;
    let (plots, samples, fallbacks) = if live {
        analyse(&path, &methods)
    } else {
        (old.plots.clone(), old.samples, old.fallbacks.clone())
    };
    let flips = if live {
        Arc::new(pathfollow_core::influence::flips(
            &methods,
            flip_samples(path.curve().segment_count()),
        ))
    } else {
        old.flips.clone()
    };
    Loaded {
        flips,
        plots,
        samples,
        points: path.curve().control_points().len(),
        mesh: old.mesh.clone(),
        diagonal: if live { diagonal(&path) } else { old.diagonal },
        path,
        fallbacks,
        methods,
        generation,
        load: old.load,
        plots_stale: !live,
    }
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
    /// Loads and edits: each makes the scene again.
    generations: u64,
    /// The path editor of what was loaded.
    editor: Option<editor::Editor>,
    /// Start in edit mode (until the first load).
    edit_first: bool,
    /// The file changed on disk while there were unsaved edits: keep mine or take theirs.
    conflict: bool,
    /// Closing was asked with unsaved edits: the dialog shows.
    confirm_quit: bool,
    /// Closing is allowed now (the dialog's answer, or a test's `quit_after`).
    allow_close: bool,
    /// The title last sent to the window.
    title: String,
    /// The object's `u` while points are dragged (playback pauses and the path changes).
    held_u: Option<f64>,
    /// The path and methods before the gesture under way, with their plots, to tell what
    /// it did.
    gesture_start: Option<(EveryMethod, readout::Plots)>,
    /// The path before the last gesture, drawn faint until the next one.
    before_edit: Option<before::BeforeEdit>,
    /// What the last gesture did to each method.
    influence: Option<pathfollow_core::influence::Influence>,
    /// Flips born and gone while editing, newest last (the panel shows the last few).
    announcements: Vec<String>,
    playback: playback::Playback,
    settings: settings::Settings,
    /// Interpolated keys: the panel's choice, and the keys made for it.
    key_options: keyed::KeyOptions,
    interpolated: Option<keyed::Interpolated>,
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
                files.model_color = options.model_color;
                for c in options.companions {
                    files.add_companion(c);
                }
                files
            },
            platform: this_platform(),
            loaded: None,
            error: None,
            notes: Vec::new(),
            loads: 0,
            generations: 0,
            editor: None,
            edit_first: options.edit,
            conflict: false,
            confirm_quit: false,
            allow_close: false,
            title: String::new(),
            held_u: None,
            gesture_start: None,
            before_edit: None,
            influence: None,
            announcements: Vec::new(),
            playback: playback::Playback::default(),
            settings,
            key_options: options
                .keys
                .map_or_else(Default::default, |(per_segment, way)| keyed::KeyOptions {
                    on: true,
                    per_segment,
                    way,
                    ..Default::default()
                }),
            interpolated: None,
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

    /// Loads again; on failure the last good scene stays and the error shows. The
    /// editor starts again on what was loaded (its history goes).
    pub fn reload(&mut self) {
        self.loads += 1;
        self.generations += 1;
        match load(&self.files) {
            Ok((path, mesh, notes)) => {
                match &mut self.editor {
                    Some(e) => e.reset(&path),
                    None => self.editor = Some(editor::Editor::new(&path, self.edit_first)),
                }
                self.loaded = Some(prepare(path, mesh, self.generations, self.loads));
                self.held_u = None;
                self.gesture_start = None;
                self.before_edit = None;
                self.influence = None;
                self.announcements.clear();
                self.notes = notes;
                self.error = None;
                self.conflict = false;
            }
            Err(e) => self.error = Some(format!("{e:#}")),
        }
        self.files.loaded();
        self.publish_status();
    }

    /// Makes the scene again from the editor's polygon after an edit, keeping the object
    /// at its `u`, the camera and the model.
    fn apply_edit(&mut self) {
        let (Some(editor), Some(l)) = (&mut self.editor, &self.loaded) else {
            return;
        };
        let dragging = editor.dragging();
        let Some(first) = editor.take_changed() else {
            if !dragging {
                self.after_drag();
            }
            return;
        };
        let u = self.held_u.unwrap_or_else(|| self.playback.u(&l.path));
        match editor.polygon().to_path() {
            Ok(path) => {
                self.files.closed = path.curve().is_closed();
                self.generations += 1;
                let new = after_edit(l, path, first, dragging, self.generations);
                if self.gesture_start.is_none() {
                    // a new gesture: the last one's before goes
                    self.gesture_start = Some((l.methods.clone(), l.plots.clone()));
                    self.before_edit = None;
                }
                announce_flips(&mut self.announcements, l, &new);
                let u = u.min(new.path.u_max());
                self.loaded = Some(new);
                // the object keeps its u while the drag goes on, and from there after it
                self.held_u = Some(u);
                if !dragging {
                    self.after_drag();
                }
                self.publish_status();
            }
            Err(e) => editor.tell(e.to_string(), true),
        }
    }

    /// Once a drag has ended: playback goes on from the `u` the object kept, and a long
    /// path's plots are made again.
    fn after_drag(&mut self) {
        let Some(l) = &mut self.loaded else { return };
        if let Some(u) = self.held_u.take() {
            self.playback.start_at(&l.path, u);
        }
        if l.plots_stale {
            let old = l.flips.clone();
            (l.plots, l.samples, l.fallbacks) = analyse(&l.path, &l.methods);
            l.flips = Arc::new(pathfollow_core::influence::flips(
                &l.methods,
                flip_samples(l.path.curve().segment_count()),
            ));
            l.diagonal = diagonal(&l.path);
            l.plots_stale = false;
            if let Some((start, _)) = &self.gesture_start {
                let stretch =
                    pathfollow_core::influence::EditedStretch::between(start.path(), &l.path);
                let samples = flip_samples(l.path.curve().segment_count());
                announce(&mut self.announcements, (&old, &l.flips), stretch, samples);
            }
        }
        // the gesture is over: what it did to each method
        if let Some((start, plots)) = self.gesture_start.take() {
            let influence = pathfollow_core::influence::influence(
                &start,
                &l.methods,
                flip_samples(l.path.curve().segment_count()),
            );
            self.before_edit = Some(before::BeforeEdit::new(
                start, plots, &l.methods, &influence,
            ));
            self.influence = Some(influence);
        }
    }

    /// The interpolated keys shown and their error at the object, where they are on.
    fn keys_shown(&self) -> Option<KeysShown> {
        let (Some(l), Some(keyed)) = (&self.loaded, &self.interpolated) else {
            return None;
        };
        let u = self.u(&l.path);
        let method = self.settings.method;
        let exact = l.methods.get(method).at(u).rotation;
        let error = pathfollow_core::numerics::rotation_angle_between(keyed.at(method, u), exact);
        // what the keys drawn were made with (the panel's choice reaches them next frame)
        let (way, per_segment, sequence) = keyed.made_with();
        Some(KeysShown {
            way: way.name(),
            per_segment,
            sequence: sequence.to_string(),
            error_deg: (error.to_degrees() * 1e3).round() / 1e3,
        })
    }

    /// The object's `u` now: where a drag holds it, else where playback has it.
    fn u(&self, path: &Path) -> f64 {
        self.held_u.unwrap_or_else(|| self.playback.u(path))
    }

    /// Saves the editor's polygon through the platform: to the file it came from, or to
    /// one chosen now. A failure keeps every edit and says why in the panel.
    fn save(&mut self, ask: editor::Ask) {
        let Some(editor) = &mut self.editor else {
            return;
        };
        let polygon = editor.polygon();
        let text =
            pathfollow_export::points::control_points_text(polygon.points(), polygon.tilts());
        let request = platform::Save {
            text: &text,
            to: self.files.path_source(),
            choose: ask == editor::Ask::SaveAs,
        };
        match self.platform.save(&request) {
            Ok(Some(saved)) => {
                let name = saved.name();
                self.files.saved(saved);
                editor.saved(format!(
                    "saved {name} ({} points{})",
                    polygon.len(),
                    if polygon.is_closed() {
                        "; closed: open it with --closed"
                    } else {
                        ""
                    }
                ));
            }
            Ok(None) => {}
            Err(e) => editor.tell(format!("not saved: {e}; your edits are kept"), true),
        }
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

    /// Saves the path as edited (the page's save button).
    pub fn request_save(&mut self) {
        self.save(editor::Ask::Save);
    }

    /// Whether there are unsaved edits.
    #[must_use]
    pub fn dirty(&self) -> bool {
        self.editor.as_ref().is_some_and(editor::Editor::dirty)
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

    /// What the last gesture did to each method, and the flips born and gone while editing.
    fn influence_ui(&self, ui: &mut egui::Ui) {
        if self.influence.is_none() && self.announcements.is_empty() {
            return;
        }
        ui.label("what the last edit did to each method:");
        if let Some(r) = &self.influence {
            for m in &r.methods {
                ui.colored_label(
                    color32(pathfollow_render::drawing::method_color(m.method)),
                    m.sentence(),
                );
            }
        }
        for a in &self.announcements {
            ui.small(a);
        }
    }

    /// The editor's part of the panel: at the top in edit mode, else below the files.
    fn editor_ui(&mut self, ui: &mut egui::Ui) {
        if let (Some(editor), Some(l)) = (&mut self.editor, &self.loaded)
            && let Some(ask) = editor.ui(ui, &l.edit_shown(self.settings.method))
        {
            self.save(ask);
        }
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("pathfollow");
        if self.editor.as_ref().is_some_and(|e| e.on) {
            self.editor_ui(ui);
            self.influence_ui(ui);
            ui.separator();
        }
        self.playback.ui(ui);
        ui.separator();
        self.settings.ui(ui);
        self.key_options.ui(ui);
        ui.separator();
        if self.files.ui(ui, &mut *self.platform) {
            self.reload();
        }
        if self.conflict {
            ui.colored_label(
                egui::Color32::from_rgb(200, 40, 40),
                "the file changed on disk, and your edits are not saved",
            );
            ui.horizontal(|ui| {
                if ui.button("keep mine").clicked() {
                    self.conflict = false;
                }
                if ui.button("take theirs").clicked() {
                    self.reload();
                }
            });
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
        if !self.editor.as_ref().is_some_and(|e| e.on) {
            ui.separator();
            self.editor_ui(ui);
        }
        let Some(l) = &self.loaded else { return };
        ui.separator();
        let u = self.u(&l.path);
        let method = self.settings.method;
        let orientation = l.methods.get(method).at(u);
        let keyed = self.interpolated.as_ref().filter(|_| self.key_options.on);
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
                frame: orientation.frame,
                rotation: orientation.rotation,
                sequence: self.key_options.sequence,
                danger: {
                    // world-up's frame only for banked, the one method measured against
                    // it (it is carried along the path: dear after a point dragged)
                    let world_up = if method == Method::Banked {
                        l.methods.get(Method::WorldUp).at(u)
                    } else {
                        orientation
                    };
                    let d = pathfollow_core::compare::danger(
                        method,
                        &l.path.eval(u),
                        l.diagonal,
                        l.methods.get(method).options().world_up,
                        &orientation,
                        &world_up,
                    );
                    // short: the readout's rows keep the panel's width
                    let what = match (method, l.methods.get(Method::Rmf).closing_twist()) {
                        (Method::Frenet, _) => "low curvature".to_owned(),
                        (Method::WorldUp, _) => "tangent near up".to_owned(),
                        (Method::Banked, _) => "bank near 90°".to_owned(),
                        (Method::AxisAngle, _) => "tangent near -Z".to_owned(),
                        (Method::Rmf, Some(twist)) => {
                            format!("closing twist {:.2}°", twist.to_degrees())
                        }
                        (Method::Rmf, None) => "none (open)".to_owned(),
                    };
                    (d, what)
                },
                keyed: keyed.map(|k| {
                    let error = pathfollow_core::numerics::rotation_angle_between(
                        k.at(method, u),
                        orientation.rotation,
                    );
                    (k.made_with().0.name(), error.to_degrees())
                }),
                fallbacks,
                samples: l.samples,
                frame_time: self.frame_time,
            },
        );
        ui.separator();
        if l.plots_stale {
            ui.small("the plots show the path before this drag: they follow when it ends");
        }
        l.plots.ui(
            ui,
            u,
            method,
            self.settings.compare,
            self.before_edit.as_ref().map(|b| &b.plots),
        );
        if let Some(k) = keyed {
            k.ui(ui, u, method, self.settings.compare);
        }
    }

    /// The editor's keys (and Ctrl+S), unless a text field has the keyboard.
    fn keys(&mut self, ctx: &egui::Context) {
        let typing = ctx.egui_wants_keyboard_input();
        let (Some(editor), Some(l)) = (&mut self.editor, &self.loaded) else {
            return;
        };
        if let Some(ask) = editor.keys(ctx, typing, &l.edit_shown(self.settings.method)) {
            self.save(ask);
        }
    }

    /// Closing the window with unsaved edits asks first: save, discard or keep editing.
    fn close_or_ask(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested()) && self.dirty() && !self.allow_close {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.confirm_quit = true;
        }
        if !self.confirm_quit {
            return;
        }
        egui::Window::new("unsaved changes")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .show(ctx, |ui| {
                ui.label("The path has edits that are not saved.");
                ui.horizontal(|ui| {
                    if ui.button("save and quit").clicked() {
                        self.save(editor::Ask::Save);
                        if !self.dirty() {
                            self.allow_close = true;
                            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                        }
                        self.confirm_quit = false;
                    }
                    if ui.button("quit without saving").clicked() {
                        self.allow_close = true;
                        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                    }
                    if ui.button("keep editing").clicked() {
                        self.confirm_quit = false;
                    }
                });
            });
    }

    /// The window's title: the path's file name, and a mark while edits are unsaved.
    fn title(&self) -> String {
        let name = self.files.path_name();
        let mark = if self.dirty() { " • unsaved" } else { "" };
        format!("pathfollow — {name}{mark}")
    }

    /// At `quit_after`: the picture, if asked for, then close.
    fn quit_when_due(&mut self, ui: &egui::Ui, elapsed: f64) {
        if !self.quit_after.is_some_and(|q| elapsed >= q) {
            return;
        }
        self.allow_close = true;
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
            if self.dirty() {
                // never over unsaved edits: ask
                self.conflict = true;
                self.files.loaded();
            } else {
                self.reload();
            }
        }
        self.keys(ui.ctx());
        self.close_or_ask(ui.ctx());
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
        if !self.editor.as_ref().is_some_and(editor::Editor::dragging) {
            self.playback.advance(dt);
        }
        // the keys of what is shown, made again when the scene or the choice changes
        self.interpolated = match (&self.loaded, self.key_options.on) {
            (Some(l), true) => Some(keyed::Interpolated::update(
                self.interpolated.take(),
                &l.methods,
                l.generation,
                &self.key_options,
            )),
            _ => None,
        };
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
                    let u = self.u(&l.path);
                    self.views.ui(
                        ui,
                        frame,
                        views::ViewScene {
                            path: &l.path,
                            mesh: &l.mesh,
                            methods: &l.methods,
                            generation: l.generation,
                            load: l.load,
                            keyed: self.interpolated.as_ref(),
                            before: self.before_edit.as_ref(),
                            dragging: self.editor.as_ref().is_some_and(editor::Editor::dragging),
                        },
                        &mut self.settings,
                        self.editor.as_mut(),
                        u,
                    );
                }
                None => {
                    ui.centered_and_justified(|ui| ui.label("nothing loaded"));
                }
            });
        self.apply_edit();
        let elapsed = now - started;
        let status = self.status();
        let title = self.title();
        if title != self.title {
            ui.ctx()
                .send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title.clone();
        }
        let edit = self.editor.as_ref().map(|e| EditState {
            // every point's place, only where a test or tool reads it
            points: if self.platform.reports_edit_state() {
                e.projected(0)
                    .iter()
                    .map(|p| p.map(|p| [p.x, p.y]))
                    .collect()
            } else {
                Vec::new()
            },
            selected: e.selected(),
            edits: e.edits(),
            dirty: e.dirty(),
            on: e.on,
            keys: self.keys_shown(),
            flips: self
                .loaded
                .as_ref()
                .map(|l| l.flips.clone())
                .unwrap_or_default(),
            influence: self
                .influence
                .iter()
                .flat_map(|r| &r.methods)
                .map(|m| ChangeShown {
                    method: m.method,
                    changed: m.changed,
                    tail_roll_deg: m.tail_roll_deg,
                })
                .collect(),
        });
        let dragging = self.editor.as_ref().is_some_and(editor::Editor::dragging);
        if let Ok(mut r) = self.report.lock() {
            r.frames += 1;
            r.seconds = elapsed;
            r.status = status;
            r.title = title;
            if dragging {
                r.drag_frames += 1;
                r.drag_seconds += dt;
            }
            if let Some(edit) = edit {
                r.edit = edit;
            }
            if let Some(a) = frame.wgpu_render_state().map(|r| r.adapter.get_info()) {
                r.adapter = format!("{} ({:?})", a.name, a.backend);
            }
        }
        self.quit_when_due(ui, elapsed);
        ui.ctx().request_repaint();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tenths_are_written_as_the_formatter_writes_them() {
        for v in [0.0f32, 5.0, 12.34, -3.96, 1279.95, -0.04, 0.06, 99999.9] {
            let mut out = String::new();
            push_tenths(&mut out, v);
            let expected = format!("{:.1}", (f64::from(v) * 10.0).round() / 10.0);
            // the formatter keeps the sign of a negative zero
            assert_eq!(out, expected.replace("-0.0", "0.0"), "{v}");
        }
    }
}
