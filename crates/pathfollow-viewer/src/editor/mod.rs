//! Edit mode: shaping the path where one sees it. The control points are handles in every
//! 3D view; a person selects them (click, Shift+click, a box dragged on empty space, A, Alt+A),
//! moves them (drag, or G then the pointer; X, Y or Z locks to a world axis; Ctrl snaps to
//! the grid step; Esc or a right click cancels), inserts (I, at the curve point nearest the
//! pointer, previewed while I is held), extrudes (E), deletes (X or Delete), tilts (the ring
//! about the tangent, `[` and `]`, or the panel) and undoes (Ctrl+Z, Ctrl+Shift+Z or
//! Ctrl+Y). Saving (Ctrl+S) goes through the platform.
//!
//! The document is a [`Polygon`] with its [`History`] (`pathfollow_core::edit`): every
//! gesture is one step that stores what it changed. While a gesture goes on, the polygon
//! changes as the pointer moves, and the app makes the path again every frame
//! ([`Editor::take_changed`]); the step is recorded when the gesture ends.
//!
//! This file holds the editor's state, selection, history and verbs, in window points
//! (`glam::Vec2`) and world units, with no egui type, so that its tests need no window;
//! `gesture` holds the gestures (no egui either). The rooms around them: `input` (egui's
//! keys and pointer to verbs), `geometry` (views, rays, the tilt ring, hit tests), `paint`
//! (handles and rings over a view) and `panel` (the editor's part of the side panel).

mod geometry;
mod gesture;
mod input;
mod paint;
mod panel;
#[cfg(test)]
mod tests;

use std::collections::BTreeSet;

use glam::Vec2;
use pathfollow_core::Path;
use pathfollow_core::edit::{ControlPoint, Edit, EditError, History, Polygon, Step};
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::tilt::fit::fit_like;

use geometry::nice_step;
pub(crate) use geometry::{ScreenRect, ViewGeometry};
use gesture::Gesture;

/// Tilt steps of `[` and `]`, degrees (with Shift: a tenth of it).
const TILT_STEP_DEG: f64 = 5.0;

/// What the editor reads of the scene shown: the path made from its polygon and the
/// methods prepared on it.
#[derive(Clone, Copy)]
pub(crate) struct Edited<'a> {
    /// The path made from the polygon.
    pub(crate) path: &'a Path,
    /// Every method prepared on it.
    pub(crate) methods: &'a EveryMethod,
    /// The method of the view the gesture is in (the ring shows its frame).
    pub(crate) method: Method,
    /// The model's size, world units (the ring's radius follows it).
    pub(crate) model_size: f64,
}

/// What the panel or a key asks of the app: saving goes through the platform.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Ask {
    /// Save to the file the path came from (or ask where, without one).
    Save,
    /// Save under a name chosen now.
    SaveAs,
}

/// The path editor: the document, the selection and the gesture under way.
pub(crate) struct Editor {
    /// Whether edit mode is on.
    pub(crate) on: bool,
    polygon: Revised,
    history: History,
    /// The history's state when the file was loaded or last saved.
    saved_state: u64,
    selected: BTreeSet<usize>,
    hovered: Option<usize>,
    gesture: Option<Gesture>,
    /// The view the pointer was last in (G, E and I work there).
    last_view: Option<ViewGeometry>,
    /// The handles' places in the window, per view (`None`: outside it), kept while the
    /// polygon, the camera and the view stay (a long path's are many).
    projected: Vec<(Projection, Vec<Option<Vec2>>)>,
    /// The step Ctrl snaps positions to, world units.
    grid_step: f64,
    /// The last message: what a verb could not do (`true`), or a save's outcome.
    message: Option<(String, bool)>,
    /// The first control point changed since the app last made the path.
    changed: Option<usize>,
    /// While I is held: the `u` a point would be inserted at.
    insert_preview: Option<f64>,
    /// The method auto-bank fits the tilt to.
    bank_like: Method,
}

/// The polygon edited, and a number that changes with every change to it (unique among
/// every editor's polygons: a load makes a new one).
#[derive(Debug, Clone)]
struct Revised {
    polygon: Polygon,
    revision: u64,
}

impl Revised {
    fn new(polygon: Polygon) -> Revised {
        Revised {
            polygon,
            revision: Revised::next(),
        }
    }

    fn next() -> u64 {
        static REVISIONS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        REVISIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    }

    /// The polygon, to change.
    fn edit(&mut self) -> &mut Polygon {
        self.revision = Revised::next();
        &mut self.polygon
    }
}

impl std::ops::Deref for Revised {
    type Target = Polygon;

    fn deref(&self) -> &Polygon {
        &self.polygon
    }
}

/// What a view's projection of the handles was made from: the polygon's revision, the
/// camera, the view's rectangle and its picture's size.
type Projection = (u64, pathfollow_render::Camera, ScreenRect, (u32, u32));

impl Editor {
    /// The editor of `polygon` (a path's control points, or its through points), in edit
    /// mode or not.
    pub(crate) fn new(polygon: Polygon, on: bool) -> Editor {
        let (lo, hi) = polygon.points().iter().fold(
            (glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let extent = (hi - lo).max_element().max(1e-9);
        Editor {
            on,
            polygon: Revised::new(polygon),
            history: History::default(),
            saved_state: 0,
            selected: BTreeSet::new(),
            hovered: None,
            gesture: None,
            last_view: None,
            projected: Vec::new(),
            grid_step: nice_step(extent / 20.0),
            message: None,
            changed: None,
            insert_preview: None,
            bank_like: Method::Banked,
        }
    }

    /// Starts again on a polygon loaded from its file (the history and the selection go).
    pub(crate) fn reset(&mut self, polygon: Polygon) {
        let on = self.on;
        let bank = self.bank_like;
        *self = Editor::new(polygon, on);
        self.bank_like = bank;
    }

    /// The polygon edited.
    pub(crate) fn polygon(&self) -> &Polygon {
        &self.polygon
    }

    /// Whether there are edits not saved.
    pub(crate) fn dirty(&self) -> bool {
        self.history.state() != self.saved_state
    }

    /// Steps applied (undo lowers it).
    pub(crate) fn edits(&self) -> usize {
        self.history.applied_in_all()
    }

    /// The selected indices, increasing.
    pub(crate) fn selected(&self) -> Vec<usize> {
        self.selected.iter().copied().collect()
    }

    /// The numbers the selected points share, `x, y, z` and the tilt in degrees: `None`
    /// where they differ, and all `None` with nothing selected (the panel shows a dash).
    pub(crate) fn shared_numbers(&self) -> [Option<f64>; 4] {
        let numbers = |i: usize| {
            let p = self.polygon.point(i);
            [p.position.x, p.position.y, p.position.z, p.tilt_deg]
        };
        let mut selected = self.selected.iter().map(|&i| numbers(i));
        let Some(first) = selected.next() else {
            return [None; 4];
        };
        let mut shared = first.map(Some);
        for other in selected {
            for (s, v) in shared.iter_mut().zip(other) {
                if s.is_some_and(|s| s.to_bits() != v.to_bits()) {
                    *s = None;
                }
            }
        }
        shared
    }

    /// Whether a gesture moves points now (playback pauses meanwhile).
    pub(crate) fn dragging(&self) -> bool {
        matches!(
            self.gesture,
            Some(Gesture::Move(_) | Gesture::Tilt { .. } | Gesture::Typed { .. })
        )
    }

    /// Marks the polygon saved as it is now.
    pub(crate) fn saved(&mut self, message: String) {
        self.saved_state = self.history.state();
        self.message = Some((message, false));
    }

    /// Shows `message` in the panel (an error in red).
    pub(crate) fn tell(&mut self, message: String, error: bool) {
        self.message = Some((message, error));
    }

    /// The first control point changed since the last call, if any: the app makes the
    /// path again from [`polygon`](Self::polygon).
    pub(crate) fn take_changed(&mut self) -> Option<usize> {
        self.changed.take()
    }

    /// Where the handles show in view `view` (0: the first) this frame.
    pub(crate) fn projected(&self, view: usize) -> &[Option<Vec2>] {
        self.projected.get(view).map_or(&[], |p| p.1.as_slice())
    }

    /// Projects the handles into view `index` (call once a frame per view, first view
    /// first), unless they are projected there already for this polygon and view.
    pub(crate) fn project(&mut self, index: usize, view: &ViewGeometry) {
        let key = (self.polygon.revision, view.camera, view.rect, view.size);
        if self.projected.get(index).is_some_and(|p| p.0 == key) {
            return;
        }
        self.projected.truncate(index);
        let rect = view.rect;
        let places = self
            .polygon
            .points()
            .iter()
            .map(|&p| view.project(p).filter(|q| rect.contains(*q)))
            .collect();
        self.projected.push((key, places));
    }

    fn changed_at(&mut self, first: usize) {
        self.changed = Some(self.changed.map_or(first, |c| c.min(first)));
        // indices past the end (after a delete) leave the selection
        let n = self.polygon.len();
        self.selected.retain(|&i| i < n);
    }

    /// Applies and records one step.
    fn push(&mut self, label: impl Into<String>, edits: Vec<Edit>) {
        let step = Step {
            label: label.into(),
            edits,
        };
        let first = self.history.push(step, self.polygon.edit());
        self.changed_at(first);
    }

    fn fail(&mut self, e: &EditError) {
        self.message = Some((e.to_string(), true));
    }

    /// Turns edit mode on or off (a gesture under way ends as its step).
    pub(crate) fn toggle_on(&mut self) {
        self.commit();
        self.on = !self.on;
    }

    /// Undoes the last step (a gesture under way is cancelled instead).
    pub(crate) fn undo(&mut self) {
        if self.gesture.is_some() {
            self.cancel();
            return;
        }
        if let Some(first) = self.history.undo(self.polygon.edit()) {
            self.changed_at(first);
        }
    }

    /// Redoes the next step.
    pub(crate) fn redo(&mut self) {
        if self.gesture.is_none()
            && let Some(first) = self.history.redo(self.polygon.edit())
        {
            self.changed_at(first);
        }
    }

    /// Goes to the history's state after its first `applied` steps (0: as loaded).
    fn jump(&mut self, applied: usize) {
        self.commit();
        if let Some(first) = self.history.jump(applied, self.polygon.edit()) {
            self.changed_at(first);
        }
    }

    /// Selects every point.
    fn select_all(&mut self) {
        self.selected = (0..self.polygon.len()).collect();
    }

    /// Selects none.
    fn select_none(&mut self) {
        self.selected.clear();
    }

    /// Writes points without recording (a gesture's live state).
    fn write(&mut self, indices: &[usize], points: &[ControlPoint]) {
        self.polygon.edit().write(indices, points);
        if let Some(&first) = indices.first() {
            self.changed_at(first);
        }
    }

    /// The tilt channel added to the polygon where it has none, as the first edit of a
    /// gesture that tilts.
    fn tilt_channel(&mut self) -> Vec<Edit> {
        if self.polygon.tilts().is_some() {
            return Vec::new();
        }
        let e = Edit::AddTiltChannel;
        e.apply(self.polygon.edit());
        vec![e]
    }

    /// Inserts a point at `u` of `path` (the curve changes shape nearby) and selects it.
    fn insert_at(&mut self, path: &Path, u: f64) {
        let (edit, index) = self.polygon.insert_at(path, u);
        self.push(format!("insert a point at u {u:.3}"), vec![edit]);
        self.selected = BTreeSet::from([index]);
        self.message = Some((
            format!("inserted point {index}: the curve changes shape nearby"),
            false,
        ));
    }

    /// Deletes the selection.
    fn delete(&mut self) {
        let indices = self.selected();
        match self.polygon.delete(&indices) {
            Ok(e) => {
                self.push(format!("delete {} points", indices.len()), vec![e]);
                self.selected.clear();
            }
            Err(e) => self.fail(&e),
        }
    }

    /// Doubles the segments: exactly (the curve does not change), or for through points
    /// by the curve's points between them (the curve keeps every old point).
    fn subdivide(&mut self) {
        self.commit();
        match self.polygon.subdivide() {
            Ok(e) => {
                let label = if self.polygon.is_through() {
                    "subdivide all (points at the half knots)"
                } else {
                    "subdivide all (exact)"
                };
                self.push(label, vec![e]);
                self.selected.clear();
            }
            Err(e) => self.fail(&e),
        }
    }

    /// Closes an open polygon, or opens a closed one.
    fn toggle_closed(&mut self) {
        let closed = self.polygon.is_closed();
        match self.polygon.set_closed(!closed) {
            Ok(Some(e)) => self.push(if closed { "open" } else { "close" }, vec![e]),
            Ok(None) => {}
            Err(e) => self.fail(&e),
        }
    }

    /// Reverses the polygon's order; the selection stays on the same points.
    fn reverse(&mut self) {
        let e = self.polygon.reverse();
        self.push("reverse", vec![e]);
        let n = self.polygon.len();
        self.selected = self.selected.iter().map(|&i| n - 1 - i).collect();
    }

    /// Every selected point's tilt by `steps` of [`TILT_STEP_DEG`].
    fn step_tilt(&mut self, steps: f64) {
        let indices = self.selected();
        let degrees: Vec<f64> = indices
            .iter()
            .map(|&i| self.polygon.point(i).tilt_deg + steps * TILT_STEP_DEG)
            .collect();
        self.set_tilts(
            &indices,
            &degrees,
            format!("tilt {:+}°", steps * TILT_STEP_DEG),
        );
    }

    /// The selected points' tilts set to 0.
    fn zero_tilts(&mut self) {
        let indices = self.selected();
        let zeros = vec![0.0; indices.len()];
        self.set_tilts(&indices, &zeros, "tilt = 0".to_owned());
    }

    fn set_tilts(&mut self, indices: &[usize], degrees: &[f64], label: String) {
        if indices.is_empty() {
            self.fail(&EditError::NothingSelected);
            return;
        }
        match self.polygon.set_tilts(indices, degrees) {
            Ok(edits) => self.push(label, edits),
            Err(e) => self.fail(&e),
        }
    }

    /// The tilt with which rmf follows [`bank_like`](Self::bank_like), on the selected
    /// points of `path`.
    fn auto_bank(&mut self, path: &Path) {
        let indices = self.selected();
        let fit = fit_like(path, self.bank_like, &FrameOptions::default());
        // the fit is a tilt per control point; a through point takes the fitted channel's
        // value where it is, at its knot
        let per_point = if self.polygon.is_through() {
            pathfollow_core::through::points_at_knots(&fit.degrees, self.polygon.is_closed())
        } else {
            fit.degrees
        };
        let degrees: Vec<f64> = indices.iter().map(|&i| per_point[i]).collect();
        self.set_tilts(
            &indices,
            &degrees,
            format!(
                "auto-bank {} points like {}",
                indices.len(),
                self.bank_like.name()
            ),
        );
    }
}
