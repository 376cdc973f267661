//! The session: what was loaded and how it was prepared. It loads the files through the
//! command line's own loader (`pathfollow_io::scene::load_scene`), prepares every method on
//! the path once ([`EveryMethod`]), analyses them for the panel (plots, fallbacks, flips),
//! and after each edit of the editor prepares them again, keeping what the edit left as it
//! was. It owns the editor's document and what the last gesture did; the views and the
//! panel read what it prepared and prepare nothing themselves.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Result;
use pathfollow_core::Path;
use pathfollow_core::edit::Polygon;
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::influence::{EditedStretch, FlipAt, Influence, Within};
use pathfollow_core::mesh::{DEFAULT_MODEL_SIZE, Mesh};
use pathfollow_io::scene::{PathRequest, SceneRequest};

use crate::analysis::Analysis;
use crate::before::BeforeEdit;
use crate::editor::{self, Editor};
use crate::files::Files;
use crate::platform::{self, Analysing, Analyst, Platform};
use crate::playback::Playback;
use crate::readout::Plots;
use crate::state::Flips;

/// Segments up to which the analysis (the plots, the fallbacks, every flip) is made on the
/// frame: at a load, after an edit and on every frame of a drag. A longer path's is made
/// off the frame by the platform's [`Analyst`] once a load or a gesture is done (every
/// method along the whole path: about 6 s on one core for a walk of 100,000 segments), and
/// shows when it is there; the panel and the status say so meanwhile.
const LIVE_PLOT_SEGMENTS: usize = 4096;

/// Flip announcements the panel keeps.
const ANNOUNCEMENTS: usize = 6;

/// What was loaded last with success, prepared: the path and the model, the methods on
/// the path, and what the panel shows of them.
pub(crate) struct Loaded {
    pub(crate) path: Path,
    /// The model's mesh (centred and scaled), shared with the views' renderers.
    pub(crate) mesh: Arc<Mesh>,
    /// The mesh's largest extent (kept: a big model's takes a pass over its vertices).
    model_size: f64,
    /// One orienter per method, for the readout, the plots and the views (shared: each
    /// method is prepared on the path once per load).
    pub(crate) methods: EveryMethod,
    pub(crate) analysis: Analysis,
    /// Counts up with every load and every edit, so that the views know to build their
    /// scenes again.
    pub(crate) generation: u64,
    /// Counts up with every load from the files (not with edits): a new load is framed
    /// again, an edit keeps the camera.
    pub(crate) load: u64,
    /// The analysis is not this path's yet: a long path's is made off the frame (the
    /// analysis before the edit, or none after a load, until it comes). Before: the
    /// analysis is that of the path before a drag that goes on (a long path's is made
    /// again when the drag ends).
    pub(crate) stale: bool,
}

impl Loaded {
    /// `path` and `mesh` prepared: every method on the path, and their analysis.
    fn prepare(path: Path, mesh: Arc<Mesh>, generation: u64, load: u64) -> Loaded {
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        let live = path.curve().segment_count() <= LIVE_PLOT_SEGMENTS;
        Loaded {
            analysis: if live {
                Analysis::of(&methods)
            } else {
                Analysis::none_yet(&path)
            },
            stale: !live,
            path,
            model_size: f64::from(mesh.size()),
            mesh,
            methods,
            generation,
            load,
        }
    }

    /// This scene on `path`, an edit of its path whose first changed control point is
    /// `first_point`: the arc-length table ([`Path::edit_of`]) and the methods
    /// ([`EveryMethod::after_edit`]) take over what they made before the edit; the
    /// analysis is made again on a short path, and a long path keeps the one before (made
    /// again off the frame, [`LIVE_PLOT_SEGMENTS`]).
    fn after_edit(&self, path: Path, first_point: usize, generation: u64) -> Loaded {
        let first =
            pathfollow_core::edit::first_changed_segment(first_point, path.curve().is_closed());
        let path = path.edit_of(&self.path, first);
        let methods = self.methods.after_edit(&path, first);
        let live = path.curve().segment_count() <= LIVE_PLOT_SEGMENTS;
        Loaded {
            analysis: if live {
                Analysis::of(&methods)
            } else {
                self.analysis.clone()
            },
            path,
            mesh: self.mesh.clone(),
            model_size: self.model_size,
            methods,
            generation,
            load: self.load,
            stale: !live,
        }
    }

    /// What the editor reads of this scene, `method` the one shown.
    pub(crate) fn edit_shown(&self, method: Method) -> editor::Edited<'_> {
        editor::Edited {
            path: &self.path,
            methods: &self.methods,
            method,
            model_size: self.model_size,
        }
    }
}

/// What a load made: the path, the polygon the editor edits (its control points, or the
/// file's through points), the model's mesh, the notes for the panel and the files on
/// disk the model named.
type Made = (Path, Polygon, Arc<Mesh>, Vec<String>, Vec<PathBuf>);

/// Loads `files` through the same code as the commands (`pathfollow_io::scene`: the same
/// checks and notes).
fn load(files: &Files) -> Result<Made> {
    let (path_file, model_file) = files.read()?;
    let named = model_file
        .as_ref()
        .map(|m| files.named_by(m))
        .unwrap_or_default();
    let scene = pathfollow_io::scene::load_scene(&SceneRequest {
        path: PathRequest {
            file: path_file.as_ref(),
            closed: files.closed,
            no_tilt: files.no_tilt,
            through: files.through,
        },
        model: model_file.as_ref(),
        at_hand: files.companions(),
        model_size: Some(DEFAULT_MODEL_SIZE),
        model_color: files.model_color,
    })?;
    let path = scene.path;
    let polygon = match path.through_points {
        Some(t) => Polygon::through(t.points, t.tilts, files.closed),
        None => Polygon::of_path(&path.path),
    };
    Ok((path.path, polygon, Arc::new(scene.mesh), scene.notes, named))
}

/// The gesture under way: the methods before it, with their plots and flips, and how many
/// of the last announcements are its own.
#[derive(Clone)]
struct Gesture {
    methods: EveryMethod,
    plots: Plots,
    flips: Flips,
    told: usize,
    /// What counts as unchanged ([`within`]).
    within: Within,
}

/// What an edit's report counts as unchanged on `path`: the control points to the bit, or
/// where the editor moves `through` points (each move moves the whole curve a little),
/// what moved by less than a millionth of the path's size.
fn within(path: &Path, through: bool) -> Within {
    if through {
        let (lo, hi) = path.curve().bounding_box();
        Within::through((hi - lo).max_element())
    } else {
        Within::EXACT
    }
}

/// The first control point (or tilt) that differs between `before` and `after` (an edit
/// of it), counting a change of their number: where the path is to be made again from.
fn first_changed_point(before: &Path, after: &Path) -> usize {
    let (b, a) = (
        before.curve().control_points(),
        after.curve().control_points(),
    );
    let tilt = |p: &Path, i: usize| p.tilt().map_or(0.0, |t| t.degrees()[i]);
    let common = b.len().min(a.len());
    (0..common)
        .find(|&i| b[i] != a[i] || tilt(before, i).to_bits() != tilt(after, i).to_bits())
        .unwrap_or(common)
        .min(a.len().saturating_sub(1))
}

impl Gesture {
    /// Tells the flips born and gone from the gesture's start to `now` (`after`, an edit of
    /// its path), in place of what it told before: a flip born and gone again within one
    /// drag is not told, and no line of a gesture repeats. Keeps the last
    /// [`ANNOUNCEMENTS`].
    fn announce(&mut self, announcements: &mut Vec<String>, now: &Path, after: &[FlipAt]) {
        let told = self.told.min(announcements.len());
        announcements.truncate(announcements.len() - told);
        let stretch = EditedStretch::between(self.methods.path(), now, &self.within);
        let before = announcements.len();
        for method in Method::ALL {
            let (born, gone) =
                pathfollow_core::influence::flips_diff(method, (&self.flips, after), stretch);
            for u in born {
                announcements.push(format!("{}: flip born at u {u:.2}", method.name()));
            }
            for u in gone {
                announcements.push(format!("{}: flip gone (was u {u:.2})", method.name()));
            }
        }
        self.told = announcements.len() - before;
        let extra = announcements.len().saturating_sub(ANNOUNCEMENTS);
        announcements.drain(..extra);
        self.told = self.told.min(announcements.len());
    }
}

/// The files, what was loaded from them and prepared, and the editor of its path.
pub(crate) struct Session {
    pub(crate) files: Files,
    pub(crate) loaded: Option<Loaded>,
    /// The last load error (the last good scene stays).
    pub(crate) error: Option<String>,
    /// The last load's notes (repeated points, a model's).
    pub(crate) notes: Vec<String>,
    loads: u64,
    /// Loads and edits: each makes the scene again.
    generations: u64,
    /// The path editor of what was loaded.
    pub(crate) editor: Option<Editor>,
    /// Start in edit mode (until the first load).
    edit_first: bool,
    /// The file changed on disk while there were unsaved edits: keep mine or take theirs.
    pub(crate) conflict: bool,
    /// The object's `u` while points are dragged (playback pauses and the path changes).
    held_u: Option<f64>,
    /// The gesture under way, to tell what it did.
    gesture: Option<Gesture>,
    /// The path before the last gesture, drawn faint until the next one.
    pub(crate) before_edit: Option<BeforeEdit>,
    /// What the last gesture did to each method.
    pub(crate) influence: Option<Influence>,
    /// Flips born and gone while editing, newest last (the panel shows the last few).
    pub(crate) announcements: Vec<String>,
    /// Where long paths are analysed, off the frame.
    analyst: Box<dyn Analyst>,
    /// The analysis under way: for which generation, and the gesture whose flips it tells.
    analysing: Option<(u64, Box<dyn Analysing>, Option<Gesture>)>,
}

impl Session {
    /// A session of `files`, loaded; its editor in edit mode from the start where
    /// `edit_first`.
    pub(crate) fn new(files: Files, edit_first: bool, analyst: Box<dyn Analyst>) -> Session {
        let mut session = Session {
            files,
            loaded: None,
            error: None,
            notes: Vec::new(),
            loads: 0,
            generations: 0,
            editor: None,
            edit_first,
            conflict: false,
            held_u: None,
            gesture: None,
            before_edit: None,
            influence: None,
            announcements: Vec::new(),
            analyst,
            analysing: None,
        };
        session.reload();
        session
    }

    /// Loads again; on failure the last good scene stays and the error shows. The
    /// editor starts again on what was loaded (its history goes).
    pub(crate) fn reload(&mut self) {
        self.loads += 1;
        self.generations += 1;
        let mut named = None;
        match load(&self.files) {
            Ok((path, polygon, mesh, notes, model_named)) => {
                named = Some(model_named);
                match &mut self.editor {
                    Some(e) => e.reset(polygon),
                    None => self.editor = Some(Editor::new(polygon, self.edit_first)),
                }
                self.loaded = Some(Loaded::prepare(path, mesh, self.generations, self.loads));
                self.held_u = None;
                self.gesture = None;
                self.before_edit = None;
                self.influence = None;
                self.announcements.clear();
                self.notes = notes;
                self.error = None;
                self.conflict = false;
                self.analyse_if_stale();
            }
            Err(e) => self.error = Some(format!("{e:#}")),
        }
        self.files.loaded(named);
    }

    /// Whether there are unsaved edits.
    pub(crate) fn dirty(&self) -> bool {
        self.editor.as_ref().is_some_and(Editor::dirty)
    }

    /// Whether a gesture of the editor moves points now.
    pub(crate) fn dragging(&self) -> bool {
        self.editor.as_ref().is_some_and(Editor::dragging)
    }

    /// Whether edit mode is on.
    pub(crate) fn editing(&self) -> bool {
        self.editor.as_ref().is_some_and(|e| e.on)
    }

    /// The object's `u` now on `path`: where a drag holds it, else where `playback` has it.
    pub(crate) fn u(&self, path: &Path, playback: &Playback) -> f64 {
        self.held_u.unwrap_or_else(|| playback.u(path))
    }

    /// Makes the scene again from the editor's polygon after an edit, keeping the object
    /// at its `u`, the camera and the model; once a drag has ended, playback goes on from
    /// there. Whether the scene changed.
    pub(crate) fn apply_edit(&mut self, playback: &mut Playback) -> bool {
        let (Some(editor), Some(l)) = (&mut self.editor, &self.loaded) else {
            return false;
        };
        let dragging = editor.dragging();
        let Some(first) = editor.take_changed() else {
            if !dragging {
                self.after_drag(playback);
            }
            return false;
        };
        let u = self.held_u.unwrap_or_else(|| playback.u(&l.path));
        let through = editor.polygon().is_through();
        let path = match editor.polygon().to_path() {
            Ok(path) => path,
            Err(e) => {
                editor.tell(e.to_string(), true);
                return false;
            }
        };
        // a through point moves every control point (by less and less away from it): the
        // path is made again from the first that differs
        let first = if through {
            first_changed_point(&l.path, &path)
        } else {
            first
        };
        self.files.closed = path.curve().is_closed();
        self.generations += 1;
        let new = l.after_edit(path, first, self.generations);
        let gesture = self.gesture.get_or_insert_with(|| {
            // a new gesture: the last one's before goes
            self.before_edit = None;
            Gesture {
                methods: l.methods.clone(),
                plots: l.analysis.plots.clone(),
                flips: l.analysis.flips.clone(),
                told: 0,
                within: within(&l.path, through),
            }
        });
        if !new.stale {
            gesture.announce(&mut self.announcements, &new.path, &new.analysis.flips);
        }
        let u = u.min(new.path.u_max());
        self.loaded = Some(new);
        // the object keeps its u while the drag goes on, and from there after it
        self.held_u = Some(u);
        if !dragging {
            self.after_drag(playback);
        }
        true
    }

    /// Starts the analysis of a long path off the frame where the one shown is not its
    /// own, once no drag goes on (and not again while one for this scene is under way).
    fn analyse_if_stale(&mut self) {
        let Some(l) = &self.loaded else { return };
        let under_way = self.analysing.as_ref().is_some_and(|a| a.0 == l.generation);
        if !l.stale || self.dragging() || under_way {
            return;
        }
        let job = self.analyst.start(&l.methods);
        self.analysing = Some((l.generation, job, self.gesture.clone()));
    }

    /// Takes the analysis made off the frame once it is there, if it is still of the path
    /// shown, and tells what its gesture did to the flips. Whether it came.
    pub(crate) fn take_analysis(&mut self) -> bool {
        let Some((generation, job, _)) = &mut self.analysing else {
            return false;
        };
        let Some(done) = job.take() else {
            return false;
        };
        let generation = *generation;
        let gesture = self.analysing.take().and_then(|a| a.2);
        let Some(l) = self.loaded.as_mut().filter(|l| l.generation == generation) else {
            return false;
        };
        match done {
            Ok(analysis) => {
                l.analysis = analysis;
                l.stale = false;
                if let Some(mut gesture) = gesture {
                    gesture.announce(&mut self.announcements, &l.path, &l.analysis.flips);
                }
            }
            Err(e) => self.notes.push(format!("no plots or flips: {e}")),
        }
        true
    }

    /// Whether a long path's analysis is being made.
    pub(crate) fn analysing(&self) -> bool {
        self.analysing.is_some()
    }

    /// Once a drag has ended: playback goes on from the `u` the object kept, a long
    /// path's analysis is made again, and what the gesture did is told.
    fn after_drag(&mut self, playback: &mut Playback) {
        let Some(l) = &mut self.loaded else { return };
        if let Some(u) = self.held_u.take() {
            playback.start_at(&l.path, u);
        }
        self.analyse_if_stale();
        let Some(l) = &mut self.loaded else { return };
        // the gesture is over: what it did to each method
        if let Some(Gesture {
            methods: start,
            plots,
            within,
            ..
        }) = self.gesture.take()
        {
            // the frames compared at compare's default sampling, fewer a segment on a long
            // path (at most about 50,000 samples a method)
            let segments = l.path.curve().segment_count();
            let per_segment = (50_000 / segments.max(1))
                .clamp(1, pathfollow_core::path::DEFAULT_SAMPLES_PER_SEGMENT);
            let influence =
                pathfollow_core::influence::influence(&start, &l.methods, per_segment, &within);
            self.before_edit = Some(BeforeEdit::new(start, plots, &l.methods, &influence));
            self.influence = Some(influence);
        }
    }

    /// Saves the editor's polygon through `platform`: to the file it came from, or to one
    /// chosen now (`ask`). A failure keeps every edit and says why in the panel.
    pub(crate) fn save(&mut self, platform: &mut dyn Platform, ask: editor::Ask) {
        let Some(editor) = &mut self.editor else {
            return;
        };
        let polygon = editor.polygon();
        let mut text =
            pathfollow_export::points::control_points_text(polygon.points(), polygon.tilts());
        if polygon.is_through() {
            // the file says how to read it back to the same curve
            text.insert_str(
                0,
                "# points the curve passes through at u = 0, 1, 2, ...: read them with --through\n",
            );
        }
        let request = platform::Save {
            text: &text,
            to: self.files.path_source(),
            choose: ask == editor::Ask::SaveAs,
        };
        match platform.save(&request) {
            Ok(Some(saved)) => {
                let name = saved.name();
                self.files.saved(saved);
                editor.saved(format!(
                    "saved {name} ({} {}points{}{})",
                    polygon.len(),
                    if polygon.is_through() { "through " } else { "" },
                    if polygon.is_closed() {
                        "; closed: open it with --closed"
                    } else {
                        ""
                    },
                    if polygon.is_through() {
                        "; open it with --through"
                    } else {
                        ""
                    }
                ));
            }
            Ok(None) => {}
            Err(e) => editor.tell(format!("not saved: {e}; your edits are kept"), true),
        }
    }

    /// The status line: the last error where the last load failed, else what is drawn
    /// (`shown`: the method's name, or `compare`).
    pub(crate) fn status(&self, shown: &str) -> String {
        match (&self.error, &self.loaded) {
            (Some(e), _) => format!("error: {e}"),
            (None, Some(l)) => format!(
                "ready: {}, {} segments, {shown}{}",
                match self.editor.as_ref().map(Editor::polygon) {
                    Some(p) if p.is_through() => format!(
                        "{} through points ({} control points)",
                        p.len(),
                        l.path.curve().control_points().len()
                    ),
                    _ => format!("{} control points", l.path.curve().control_points().len()),
                },
                l.path.curve().segment_count(),
                if self.analysing() {
                    "; analysing the methods along the path"
                } else {
                    ""
                }
            ),
            (None, None) => "loading".to_owned(),
        }
    }
}
