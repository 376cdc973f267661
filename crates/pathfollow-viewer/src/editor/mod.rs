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
//! This file holds the editor's state and its verbs, in window points (`glam::Vec2`) and
//! world units, with no egui type, so that its tests need no window. The rooms around it:
//! `input` (egui's keys and pointer to verbs), `geometry` (views, rays, the tilt ring, hit
//! tests), `paint` (handles and rings over a view) and `panel` (the editor's part of the
//! side panel).

mod geometry;
mod input;
mod paint;
mod panel;
#[cfg(test)]
mod tests;

use std::collections::BTreeSet;

use glam::{DVec3, Vec2};
use pathfollow_core::Path;
use pathfollow_core::edit::{ControlPoint, Edit, EditError, History, Polygon, Step};
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::tilt::fit::fit_like;

use geometry::{Axis, Ring, handle_at, nearest_on_axis, nice_step, plane_hit};
pub(crate) use geometry::{ScreenRect, ViewGeometry};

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

/// A move of the selection under way.
#[derive(Debug, Clone)]
struct Move {
    indices: Vec<usize>,
    /// Their positions when it began.
    before: Vec<DVec3>,
    /// The grabbed point's position when it began.
    anchor: DVec3,
    /// The pointer when it began.
    from: Vec2,
    axis: Option<Axis>,
    /// Started by a key (G, E): follows the pointer without a button, a click ends it.
    by_key: bool,
    label: String,
    /// Edits made before the move, part of its step (E's new point).
    first: Vec<Edit>,
    view: ViewGeometry,
}

/// A gesture under way; each ends as one step of the history.
#[derive(Debug, Clone)]
enum Gesture {
    Move(Move),
    /// A box dragged on empty space; with Shift it adds to the selection.
    Box {
        from: Vec2,
        to: Vec2,
        add: bool,
    },
    /// The tilt ring of one point dragged round.
    Tilt {
        index: usize,
        before: ControlPoint,
        /// The tilt channel, where the path had none: added when the gesture began.
        first: Vec<Edit>,
        /// The pointer's angle about the tangent when it began, radians.
        from_angle: f64,
        ring: Ring,
        view: ViewGeometry,
    },
    /// A number of the panel being typed or dragged: one step when it is left.
    Typed {
        indices: Vec<usize>,
        before: Vec<ControlPoint>,
        /// The tilt channel, where a tilt was typed on a path without one.
        first: Vec<Edit>,
        label: String,
    },
}

/// The path editor: the document, the selection and the gesture under way.
pub(crate) struct Editor {
    /// Whether edit mode is on.
    pub(crate) on: bool,
    polygon: Polygon,
    history: History,
    /// The history's state when the file was loaded or last saved.
    saved_state: u64,
    selected: BTreeSet<usize>,
    hovered: Option<usize>,
    gesture: Option<Gesture>,
    /// The view the pointer was last in (G, E and I work there).
    last_view: Option<ViewGeometry>,
    /// The handles' places in the window, per view, this frame (`None`: behind the camera).
    projected: Vec<Vec<Option<Vec2>>>,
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

impl Editor {
    /// The editor of `path`'s polygon, in edit mode or not.
    pub(crate) fn new(path: &Path, on: bool) -> Editor {
        let size = path.curve().bounding_box();
        let extent = (size.1 - size.0).max_element().max(1e-9);
        Editor {
            on,
            polygon: Polygon::of_path(path),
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

    /// Starts again on a path loaded from its file (the history and the selection go).
    pub(crate) fn reset(&mut self, path: &Path) {
        let on = self.on;
        let bank = self.bank_like;
        *self = Editor::new(path, on);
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
        self.projected.get(view).map_or(&[], Vec::as_slice)
    }

    /// Projects the handles into view `index` (call once a frame per view, first view
    /// first).
    pub(crate) fn project(&mut self, index: usize, view: &ViewGeometry) {
        if index == 0 {
            self.projected.clear();
        }
        let rect = view.rect;
        let places = self
            .polygon
            .points()
            .iter()
            .map(|&p| view.project(p).filter(|q| rect.contains(*q)))
            .collect();
        self.projected.push(places);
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
        let first = self.history.push(step, &mut self.polygon);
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
        if let Some(first) = self.history.undo(&mut self.polygon) {
            self.changed_at(first);
        }
    }

    /// Redoes the next step.
    pub(crate) fn redo(&mut self) {
        if self.gesture.is_none()
            && let Some(first) = self.history.redo(&mut self.polygon)
        {
            self.changed_at(first);
        }
    }

    /// Goes to the history's state after its first `applied` steps (0: as loaded).
    fn jump(&mut self, applied: usize) {
        self.commit();
        if let Some(first) = self.history.jump(applied, &mut self.polygon) {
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

    /// Ends the gesture under way as one step.
    fn commit(&mut self) {
        let Some(gesture) = self.gesture.take() else {
            return;
        };
        match gesture {
            Gesture::Move(m) => {
                let after: Vec<ControlPoint> =
                    m.indices.iter().map(|&i| self.polygon.point(i)).collect();
                let mut edits = m.first;
                let moved = m.before.iter().zip(&after).any(|(b, a)| *b != a.position);
                if moved {
                    edits.push(Edit::Set {
                        indices: m.indices.clone(),
                        before: after
                            .iter()
                            .zip(&m.before)
                            .map(|(a, &position)| ControlPoint { position, ..*a })
                            .collect(),
                        after,
                    });
                }
                if !edits.is_empty() {
                    self.history.record(Step {
                        label: m.label,
                        edits,
                    });
                }
            }
            Gesture::Tilt {
                index,
                before,
                first,
                ..
            } => {
                let after = self.polygon.point(index);
                let label = format!("tilt point {index} to {:.1}°", after.tilt_deg);
                self.record_set(label, first, vec![index], vec![before]);
            }
            Gesture::Typed {
                indices,
                before,
                first,
                label,
            } => self.record_set(label, first, indices, before),
            Gesture::Box { .. } => {}
        }
    }

    /// Cancels the gesture under way: the points go back where they were.
    fn cancel(&mut self) {
        let Some(gesture) = self.gesture.take() else {
            return;
        };
        match gesture {
            Gesture::Move(m) => {
                let before: Vec<ControlPoint> = m
                    .indices
                    .iter()
                    .zip(&m.before)
                    .map(|(&i, &position)| ControlPoint {
                        position,
                        ..self.polygon.point(i)
                    })
                    .collect();
                self.restore(&m.indices, &before, &m.first);
                if !m.first.is_empty() {
                    self.selected = m.indices.iter().map(|&i| i.saturating_sub(1)).collect();
                    self.selected.retain(|&i| i < self.polygon.len());
                }
            }
            Gesture::Tilt {
                index,
                before,
                first,
                ..
            } => self.restore(&[index], &[before], &first),
            Gesture::Typed {
                indices,
                before,
                first,
                ..
            } => self.restore(&indices, &before, &first),
            Gesture::Box { .. } => {}
        }
        self.message = Some(("cancelled".to_owned(), false));
    }

    /// Records a gesture that changed the points at `indices` from `before` to what they
    /// are now, after the edits `first` (if it changed anything).
    fn record_set(
        &mut self,
        label: String,
        mut edits: Vec<Edit>,
        indices: Vec<usize>,
        before: Vec<ControlPoint>,
    ) {
        let after: Vec<ControlPoint> = indices.iter().map(|&i| self.polygon.point(i)).collect();
        if after == before {
            for e in edits.iter().rev() {
                e.undo(&mut self.polygon);
            }
            return;
        }
        edits.push(Edit::Set {
            indices,
            before,
            after,
        });
        self.history.record(Step { label, edits });
    }

    /// Puts the points back as they were before a gesture, and undoes its first edits.
    fn restore(&mut self, indices: &[usize], before: &[ControlPoint], first: &[Edit]) {
        self.write(indices, before);
        for e in first.iter().rev() {
            let f = e.undo(&mut self.polygon);
            self.changed_at(f);
        }
    }

    /// Writes points without recording (a gesture's live state).
    fn write(&mut self, indices: &[usize], points: &[ControlPoint]) {
        self.polygon.write(indices, points);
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
        e.apply(&mut self.polygon);
        vec![e]
    }

    /// A move of the selection (with its `first` edits) that starts at pointer `from` in
    /// `view`, its anchor the point `anchor`.
    fn begin_move(&mut self, from: Vec2, view: ViewGeometry, by_key: bool, first: Vec<Edit>) {
        let indices = self.selected();
        let before: Vec<DVec3> = indices.iter().map(|&i| self.polygon.points()[i]).collect();
        let label = match (&first[..], &indices[..]) {
            ([_, ..], [index]) => format!("extrude point {index}"),
            ([], [index]) if !by_key => format!("move point {index}"),
            _ => format!("move {} points", indices.len()),
        };
        self.gesture = Some(Gesture::Move(Move {
            anchor: before[before.len() - 1],
            indices,
            before,
            from,
            axis: None,
            by_key,
            label,
            first,
            view,
        }));
    }

    /// G (the selection) or E (a new point beyond the selected end): a move that follows
    /// the pointer, now at `at`, until a click, in the view the pointer was last in.
    fn begin_key_move(&mut self, at: Vec2, extrude: bool) {
        let Some(view) = self.last_view else {
            return;
        };
        self.commit();
        let mut first = Vec::new();
        if extrude {
            let [from] = self.selected()[..] else {
                self.fail(&EditError::NothingSelected);
                return;
            };
            match self.polygon.extrude(from) {
                Ok((edit, index)) => {
                    let f = edit.apply(&mut self.polygon);
                    self.changed_at(f);
                    first.push(edit);
                    self.selected = BTreeSet::from([index]);
                }
                Err(e) => {
                    self.fail(&e);
                    return;
                }
            }
        }
        if self.selected.is_empty() {
            self.fail(&EditError::NothingSelected);
            return;
        }
        self.begin_move(at, view, true, first);
    }

    /// X, Y or Z during a move: locks it to that world axis, or frees it where it was
    /// locked to it (as in Blender).
    fn lock_axis(&mut self, axis: Axis) {
        if let Some(Gesture::Move(m)) = &mut self.gesture {
            m.axis = (m.axis != Some(axis)).then_some(axis);
        }
    }

    /// The pointer is over view `index` (`view`), at `at` where it is known.
    fn hover(&mut self, index: usize, view: ViewGeometry, at: Option<Vec2>) {
        self.last_view = Some(view);
        self.hovered = at.and_then(|at| handle_at(self.projected(index), at));
    }

    /// A drag of the primary button begins at `from` in view `index`: the tilt ring's knob
    /// turns, a handle moves the selection (taking it in first), empty space boxes.
    fn begin_drag(
        &mut self,
        index: usize,
        from: Vec2,
        add: bool,
        view: ViewGeometry,
        shown: &Edited<'_>,
    ) {
        self.commit();
        let knob = self.ring(shown).filter(|(_, ring)| {
            view.project(ring.knob())
                .is_some_and(|k| k.distance(from) <= geometry::PICK_RADIUS)
        });
        if let Some((index, ring)) = knob {
            let before = self.polygon.point(index);
            let first = self.tilt_channel();
            let from_angle = ring.angle(view.ray(from)).unwrap_or(0.0);
            self.gesture = Some(Gesture::Tilt {
                index,
                before,
                first,
                from_angle,
                ring,
                view,
            });
        } else if let Some(hit) = handle_at(self.projected(index), from) {
            if !self.selected.contains(&hit) {
                if !add {
                    self.selected.clear();
                }
                self.selected.insert(hit);
            }
            self.begin_move(from, view, false, Vec::new());
            // the grabbed point is the anchor, whichever of the selection it is
            if let Some(Gesture::Move(m)) = &mut self.gesture {
                m.anchor = self.polygon.points()[hit];
            }
        } else {
            self.gesture = Some(Gesture::Box {
                from,
                to: from,
                add,
            });
        }
    }

    /// The primary button's drag goes on at `at` (`snap`: Ctrl is held).
    fn drag_to(&mut self, at: Vec2, snap: bool) {
        let step = snap.then_some(self.grid_step);
        match &mut self.gesture {
            Some(Gesture::Move(_)) => self.follow(at, step),
            Some(Gesture::Box { to, .. }) => *to = at,
            Some(Gesture::Tilt { .. }) => self.turn(at, snap),
            _ => {}
        }
    }

    /// The primary button's drag ends over view `index`: a box selects what it holds, any
    /// other gesture is one step.
    fn end_drag(&mut self, index: usize) {
        let Some(Gesture::Box { from, to, add }) = self.gesture.clone() else {
            self.commit();
            return;
        };
        let area = ScreenRect::from_corners(from, to);
        if !add {
            self.selected.clear();
        }
        let inside: Vec<usize> = self
            .projected(index)
            .iter()
            .enumerate()
            .filter(|(_, p)| p.is_some_and(|p| area.contains(p)))
            .map(|(i, _)| i)
            .collect();
        self.selected.extend(inside);
        self.gesture = None;
    }

    /// A click at `at` in view `index`: selects the handle there (Shift: adds or takes it
    /// out), or none on empty space (Shift: keeps the selection).
    fn click(&mut self, index: usize, at: Vec2, add: bool) {
        match handle_at(self.projected(index), at) {
            Some(hit) if add && !self.selected.remove(&hit) => {
                self.selected.insert(hit);
            }
            Some(_) if add => {}
            Some(hit) => self.selected = BTreeSet::from([hit]),
            None if !add => self.selected.clear(),
            None => {}
        }
    }

    /// Moves the selection of the move under way to follow the pointer at `at`, snapped to
    /// multiples of `snap` world units where it is given.
    fn follow(&mut self, at: Vec2, snap: Option<f64>) {
        let Some(Gesture::Move(m)) = &self.gesture else {
            return;
        };
        let target = |at: Vec2| {
            let (o, d) = m.view.ray(at);
            match m.axis {
                Some(axis) => nearest_on_axis(o, d, m.anchor, axis.vector()),
                None => plane_hit(o, d, m.anchor, m.view.forward()).unwrap_or(m.anchor),
            }
        };
        let mut moved = m.anchor + (target(at) - target(m.from));
        if let Some(step) = snap.filter(|s| *s > 0.0) {
            let snapped = (moved / step).round() * step;
            moved = match m.axis {
                None => snapped,
                Some(a) => moved + (snapped - moved) * a.vector(),
            };
        }
        let delta = moved - m.anchor;
        let indices = m.indices.clone();
        let points: Vec<ControlPoint> = indices
            .iter()
            .zip(&m.before)
            .map(|(&i, &b)| ControlPoint {
                position: b + delta,
                ..self.polygon.point(i)
            })
            .collect();
        self.write(&indices, &points);
    }

    /// Turns the tilt of the ring under way to follow the pointer at `at` (`snap`: to whole
    /// multiples of the tilt step).
    fn turn(&mut self, at: Vec2, snap: bool) {
        let Some(Gesture::Tilt {
            index,
            before,
            from_angle,
            ring,
            view,
            ..
        }) = &self.gesture
        else {
            return;
        };
        let Some(angle) = ring.angle(view.ray(at)) else {
            return;
        };
        let turn = (angle - from_angle + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        let mut tilt = before.tilt_deg + turn.to_degrees();
        if snap {
            tilt = (tilt / TILT_STEP_DEG).round() * TILT_STEP_DEG;
        }
        let (index, position) = (*index, before.position);
        self.write(
            &[index],
            &[ControlPoint {
                position,
                tilt_deg: tilt,
            }],
        );
    }

    /// The tilt ring of the one selected point.
    fn ring(&self, shown: &Edited<'_>) -> Option<(usize, Ring)> {
        let [index] = self.selected()[..] else {
            return None;
        };
        Some((index, Ring::of(index, &self.polygon, shown)))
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

    /// Doubles the segments exactly (the curve does not change).
    fn subdivide(&mut self) {
        self.commit();
        let e = self.polygon.subdivide();
        self.push("subdivide all (exact)", vec![e]);
        self.selected.clear();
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
        let degrees: Vec<f64> = indices.iter().map(|&i| fit.degrees[i]).collect();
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

    /// Point `index` typed as `point` in the panel: the live state of a typing gesture,
    /// one step when [`end_typing`](Self::end_typing) is called.
    fn type_point(&mut self, index: usize, point: ControlPoint) {
        let start = self.polygon.point(index);
        if point == start || !point.position.is_finite() || !point.tilt_deg.is_finite() {
            return;
        }
        if !matches!(self.gesture, Some(Gesture::Typed { .. })) {
            self.commit();
            let first = if point.tilt_deg != start.tilt_deg {
                self.tilt_channel()
            } else {
                Vec::new()
            };
            self.gesture = Some(Gesture::Typed {
                indices: vec![index],
                before: vec![start],
                first,
                label: format!("type point {index}"),
            });
        }
        self.write(&[index], &[point]);
    }

    /// The panel's number is left: the typing under way is one step.
    fn end_typing(&mut self) {
        if matches!(self.gesture, Some(Gesture::Typed { .. })) {
            self.commit();
        }
    }
}
