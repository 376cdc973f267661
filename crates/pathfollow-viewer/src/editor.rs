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

use std::collections::BTreeSet;

use eframe::egui;
use glam::DVec3;
use pathfollow_core::Path;
use pathfollow_core::edit::{ControlPoint, Edit, EditError, History, Polygon, Step};
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::tilt::fit_like;
use pathfollow_render::Camera;
use pathfollow_render::lod::ScreenMap;

/// Pointer distance, points, within which a handle is hit.
const PICK_RADIUS: f32 = 9.0;
/// Handles are drawn at most one per square of this size, points (a long path's points
/// crowd), the selected and the hovered always.
const HANDLE_CELL: f32 = 4.0;
/// Handles drawn at most in one view: where more would show, the squares grow (a
/// 100,000-point path shows its shape by its curve, not by 100,000 circles).
const MAX_HANDLES: usize = 500;
/// Past this many handles in a view, the handles are drawn as dots.
const CROWDED_HANDLES: usize = 100;
/// Tilt steps of `[` and `]`, degrees (with Shift: a tenth of it).
const TILT_STEP_DEG: f64 = 5.0;

/// One 3D view as the editor needs it: where it is in the window and its camera.
#[derive(Debug, Clone, Copy)]
pub(super) struct ViewGeometry {
    /// The view's rectangle in the window, points.
    pub(super) rect: egui::Rect,
    pub(super) camera: Camera,
    /// The size of the picture drawn into the rectangle, pixels.
    pub(super) size: (u32, u32),
    /// Where world points land in that picture (made once: every handle is projected
    /// through it every frame).
    screen: ScreenMap,
}

impl ViewGeometry {
    /// The geometry of a view drawn at `size` pixels into `rect` by `camera`.
    pub(super) fn new(rect: egui::Rect, camera: Camera, size: (u32, u32)) -> ViewGeometry {
        ViewGeometry {
            rect,
            camera,
            size,
            screen: ScreenMap::new(&camera, size.0, size.1),
        }
    }

    /// Where `p` shows in the window, or `None` behind the camera: its pixel in the
    /// picture ([`ScreenMap::project`]), scaled to the rectangle.
    pub(super) fn project(&self, p: DVec3) -> Option<egui::Pos2> {
        let pixel = self.screen.project(p)?;
        let (w, h) = (f64::from(self.size.0), f64::from(self.size.1));
        Some(egui::pos2(
            self.rect.min.x + (pixel.x / w) as f32 * self.rect.width(),
            self.rect.min.y + (pixel.y / h) as f32 * self.rect.height(),
        ))
    }

    /// The ray from the eye through window point `at`.
    fn ray(&self, at: egui::Pos2) -> (DVec3, DVec3) {
        let (w, h) = self.size;
        let x = f64::from((at.x - self.rect.min.x) / self.rect.width()) * f64::from(w);
        let y = f64::from((at.y - self.rect.min.y) / self.rect.height()) * f64::from(h);
        self.camera.ray(x, y, w, h)
    }

    /// The view direction, unit.
    fn forward(&self) -> DVec3 {
        (self.camera.target - self.camera.eye).normalize_or(DVec3::NEG_Z)
    }
}

/// What the editor reads of the scene shown: the path made from its polygon and the
/// methods prepared on it.
#[derive(Clone, Copy)]
pub(super) struct Shown<'a> {
    pub(super) path: &'a Path,
    pub(super) methods: &'a EveryMethod,
    /// The method of the view the gesture is in (the ring shows its frame).
    pub(super) method: Method,
    /// The model's size, world units (the ring's radius follows it).
    pub(super) model_size: f64,
}

/// A world axis a move is locked to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    fn vector(self) -> DVec3 {
        match self {
            Axis::X => DVec3::X,
            Axis::Y => DVec3::Y,
            Axis::Z => DVec3::Z,
        }
    }
    fn name(self) -> &'static str {
        match self {
            Axis::X => "X",
            Axis::Y => "Y",
            Axis::Z => "Z",
        }
    }
    fn color(self) -> egui::Color32 {
        match self {
            Axis::X => egui::Color32::from_rgb(220, 50, 50),
            Axis::Y => egui::Color32::from_rgb(40, 160, 40),
            Axis::Z => egui::Color32::from_rgb(50, 90, 230),
        }
    }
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
    from: egui::Pos2,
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
        from: egui::Pos2,
        to: egui::Pos2,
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

/// The tilt ring of a point: a circle about the tangent at the curve point it pulls most.
#[derive(Debug, Clone, Copy)]
struct Ring {
    center: DVec3,
    /// The frame's left and up there (the ring's plane), and the tangent (its axis).
    x: DVec3,
    y: DVec3,
    forward: DVec3,
    radius: f64,
}

impl Ring {
    /// The ring of point `index` on `shown`'s path.
    fn of(index: usize, polygon: &Polygon, shown: &Shown<'_>) -> Ring {
        let path = shown.path;
        let n = polygon.len();
        // r_i weighs most (2/3) at the start of the segment it is the second point of
        let u = if polygon.is_closed() {
            ((index + n - 1) % n) as f64
        } else {
            (index as f64 - 1.0).clamp(0.0, path.u_max())
        };
        let frame = shown.methods.get(shown.method).at(u).frame;
        Ring {
            center: path.position(u),
            x: frame.left(),
            y: frame.up,
            forward: frame.forward,
            radius: shown.model_size * 0.9,
        }
    }

    /// The angle about the tangent of the pointer's ray, radians from the frame's left
    /// towards its up, where the ray meets the ring's plane.
    fn angle(&self, (origin, dir): (DVec3, DVec3)) -> Option<f64> {
        let hit = plane_hit(origin, dir, self.center, self.forward)?;
        let d = hit - self.center;
        Some(d.dot(self.y).atan2(d.dot(self.x)))
    }

    fn point(&self, angle: f64) -> DVec3 {
        self.center + (self.x * angle.cos() + self.y * angle.sin()) * self.radius
    }
}

/// Where the ray meets the plane through `at` with normal `normal`.
fn plane_hit(origin: DVec3, dir: DVec3, at: DVec3, normal: DVec3) -> Option<DVec3> {
    let denom = dir.dot(normal);
    if denom.abs() < 1e-12 {
        return None;
    }
    let t = (at - origin).dot(normal) / denom;
    (t > 0.0).then(|| origin + dir * t)
}

/// The point of the line `at + s * axis` nearest the ray.
fn nearest_on_axis(origin: DVec3, dir: DVec3, at: DVec3, axis: DVec3) -> DVec3 {
    // closest points of two lines
    let w = at - origin;
    let (a, b, c) = (axis.dot(axis), axis.dot(dir), dir.dot(dir));
    let (d, e) = (axis.dot(w), dir.dot(w));
    let denom = a * c - b * b;
    if denom.abs() < 1e-12 {
        return at;
    }
    let s = (b * e - c * d) / denom;
    at + axis * s
}

/// The path editor: the document, the selection and the gesture under way.
pub(super) struct Editor {
    /// Whether edit mode is on.
    pub(super) on: bool,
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
    projected: Vec<Vec<Option<egui::Pos2>>>,
    /// The step Ctrl snaps positions to, world units.
    grid_step: f64,
    /// The last message: what a verb could not do, or a save's outcome.
    message: Option<(String, bool)>,
    /// The first control point changed since the app last made the path.
    changed: Option<usize>,
    /// While I is held: the `u` a point would be inserted at.
    insert_preview: Option<f64>,
    /// The method auto-bank fits the tilt to.
    pub(super) bank_like: Method,
}

impl Editor {
    /// The editor of `path`'s polygon, in edit mode or not.
    pub(super) fn new(path: &Path, on: bool) -> Editor {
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
    pub(super) fn reset(&mut self, path: &Path) {
        let on = self.on;
        let bank = self.bank_like;
        *self = Editor::new(path, on);
        self.bank_like = bank;
    }

    /// The polygon edited.
    pub(super) fn polygon(&self) -> &Polygon {
        &self.polygon
    }

    /// Whether there are edits not saved.
    pub(super) fn dirty(&self) -> bool {
        self.history.state() != self.saved_state
    }

    /// Steps applied (undo lowers it).
    pub(super) fn edits(&self) -> usize {
        self.history.applied_in_all()
    }

    /// The selected indices, increasing.
    pub(super) fn selected(&self) -> Vec<usize> {
        self.selected.iter().copied().collect()
    }

    /// Whether a gesture moves points now (playback pauses meanwhile).
    pub(super) fn dragging(&self) -> bool {
        matches!(
            self.gesture,
            Some(Gesture::Move(_) | Gesture::Tilt { .. } | Gesture::Typed { .. })
        )
    }

    /// Marks the polygon saved as it is now.
    pub(super) fn saved(&mut self, message: String) {
        self.saved_state = self.history.state();
        self.message = Some((message, false));
    }

    /// Shows `message` in the panel (an error in red).
    pub(super) fn tell(&mut self, message: String, error: bool) {
        self.message = Some((message, error));
    }

    /// The first control point changed since the last call, if any: the app makes the
    /// path again from [`polygon`](Self::polygon).
    pub(super) fn take_changed(&mut self) -> Option<usize> {
        self.changed.take()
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

    /// Undoes the last step (a gesture under way is cancelled instead).
    pub(super) fn undo(&mut self) {
        if self.gesture.is_some() {
            self.cancel();
            return;
        }
        if let Some(first) = self.history.undo(&mut self.polygon) {
            self.changed_at(first);
        }
    }

    /// Redoes the next step.
    pub(super) fn redo(&mut self) {
        if self.gesture.is_none()
            && let Some(first) = self.history.redo(&mut self.polygon)
        {
            self.changed_at(first);
        }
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

    /// Moves points without recording, their tilts kept (a move's live state).
    fn set_positions(&mut self, indices: &[usize], positions: &[DVec3]) {
        let points: Vec<ControlPoint> = indices
            .iter()
            .zip(positions)
            .map(|(&i, &position)| ControlPoint {
                position,
                ..self.polygon.point(i)
            })
            .collect();
        self.write(indices, &points);
    }

    /// The shortcuts of edit mode (and Tab, which turns it on and off); `typing`: a text
    /// field has the keyboard. Ctrl+Z, Ctrl+Shift+Z, Ctrl+Y and Ctrl+S work in and out of
    /// edit mode. What it asks of the app (a save).
    pub(super) fn keys(
        &mut self,
        ctx: &egui::Context,
        typing: bool,
        shown: &Shown<'_>,
    ) -> Option<Ask> {
        if typing {
            return None;
        }
        let mut ask = None;
        let (pressed, i_down, released_i) = ctx.input(|i| {
            // each key with the modifiers of its own event: a Ctrl pressed in the same
            // frame is not yet in the frame's modifiers
            let pressed: Vec<(egui::Key, egui::Modifiers)> = i
                .events
                .iter()
                .filter_map(|e| match e {
                    egui::Event::Key {
                        key,
                        pressed: true,
                        repeat: false,
                        modifiers,
                        ..
                    } => Some((*key, *modifiers)),
                    _ => None,
                })
                .collect();
            (
                pressed,
                i.key_down(egui::Key::I),
                i.key_released(egui::Key::I),
            )
        });
        for (key, modifiers) in pressed {
            let (shift, command, alt) = (modifiers.shift, modifiers.command, modifiers.alt);
            match key {
                egui::Key::Tab => {
                    self.commit();
                    self.on = !self.on;
                }
                egui::Key::Z if command && shift => self.redo(),
                egui::Key::Z if command => self.undo(),
                egui::Key::Y if command => self.redo(),
                egui::Key::S if command && shift => ask = Some(Ask::SaveAs),
                egui::Key::S if command => ask = Some(Ask::Save),
                _ if !self.on || command => {}
                egui::Key::Escape => self.cancel(),
                egui::Key::A if alt => self.selected.clear(),
                egui::Key::A => self.selected = (0..self.polygon.len()).collect(),
                egui::Key::X | egui::Key::Y | egui::Key::Z
                    if matches!(self.gesture, Some(Gesture::Move(_))) =>
                {
                    let axis = match key {
                        egui::Key::X => Axis::X,
                        egui::Key::Y => Axis::Y,
                        _ => Axis::Z,
                    };
                    if let Some(Gesture::Move(m)) = &mut self.gesture {
                        // pressed again: free again, as in Blender
                        m.axis = (m.axis != Some(axis)).then_some(axis);
                    }
                }
                egui::Key::G => self.key_move(ctx, false),
                egui::Key::X | egui::Key::Delete | egui::Key::Backspace => self.delete(),
                egui::Key::E => self.key_move(ctx, true),
                egui::Key::OpenBracket => self.step_tilt(if shift { -0.1 } else { -1.0 }),
                egui::Key::CloseBracket => self.step_tilt(if shift { 0.1 } else { 1.0 }),
                _ => {}
            }
        }
        self.insert_preview = None;
        if self.on && (i_down || released_i) && self.gesture.is_none() {
            let at = ctx.input(|i| i.pointer.hover_pos());
            if let Some(u) = at.and_then(|p| self.nearest_u(p, shown)) {
                if released_i {
                    let (edit, index) = self.polygon.insert_at(shown.path, u);
                    self.push(format!("insert a point at u {u:.3}"), vec![edit]);
                    self.selected = BTreeSet::from([index]);
                    self.message = Some((
                        format!("inserted point {index}: the curve changes shape nearby"),
                        false,
                    ));
                } else {
                    self.insert_preview = Some(u);
                }
            }
        }
        ask
    }

    /// G (the selection) or E (a new point beyond the selected end): a move that follows
    /// the pointer until a click.
    fn key_move(&mut self, ctx: &egui::Context, extrude: bool) {
        let (Some(view), Some(at)) = (self.last_view, ctx.input(|i| i.pointer.hover_pos())) else {
            return;
        };
        self.commit();
        let mut first = Vec::new();
        let mut label = format!("move {} points", self.selected.len());
        if extrude {
            let [from] = self.selected.iter().copied().collect::<Vec<_>>()[..] else {
                self.fail(&EditError::NothingSelected);
                return;
            };
            match self.polygon.extrude(from) {
                Ok((edit, index)) => {
                    let f = edit.apply(&mut self.polygon);
                    self.changed_at(f);
                    first.push(edit);
                    self.selected = BTreeSet::from([index]);
                    label = format!("extrude point {index}");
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
        let indices = self.selected();
        let before: Vec<DVec3> = indices.iter().map(|&i| self.polygon.points()[i]).collect();
        self.gesture = Some(Gesture::Move(Move {
            anchor: before[before.len() - 1],
            indices,
            before,
            from: at,
            axis: None,
            by_key: true,
            label,
            first,
            view,
        }));
    }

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

    /// The `u` of the curve point nearest `at` on the screen, in the view last used.
    fn nearest_u(&self, at: egui::Pos2, shown: &Shown<'_>) -> Option<f64> {
        let view = self.last_view?;
        let path = shown.path;
        let segments = path.curve().segment_count();
        let per = (200_000 / segments).clamp(2, 64);
        let mut best: Option<(f32, f64)> = None;
        for k in 0..=segments * per {
            let u = k as f64 / per as f64;
            if let Some(p) = view.project(path.position(u)) {
                let d = p.distance_sq(at);
                if best.is_none_or(|(b, _)| d < b) {
                    best = Some((d, u));
                }
            }
        }
        // refine about the best sample
        let (mut lo, mut hi) = best.map(|(_, u)| (u - 1.0 / per as f64, u + 1.0 / per as f64))?;
        lo = lo.max(0.0);
        hi = hi.min(path.u_max());
        let dist = |u: f64| {
            view.project(path.position(u))
                .map_or(f32::INFINITY, |p| p.distance_sq(at))
        };
        for _ in 0..40 {
            let (a, b) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if dist(a) < dist(b) {
                hi = b;
            } else {
                lo = a;
            }
        }
        let u = 0.5 * (lo + hi);
        (dist(u).sqrt() < 40.0).then_some(u)
    }
}

/// What the panel or a key asks of the app: saving goes through the platform.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Ask {
    /// Save to the file the path came from (or ask where, without one).
    Save,
    /// Save under a name chosen now.
    SaveAs,
}

impl Editor {
    /// Where the handles show in view `view` (0: the first) this frame.
    pub(super) fn projected(&self, view: usize) -> &[Option<egui::Pos2>] {
        self.projected.get(view).map_or(&[], Vec::as_slice)
    }

    /// Projects the handles into view `index` (call once a frame per view, first view
    /// first).
    pub(super) fn project(&mut self, index: usize, view: &ViewGeometry) {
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

    /// The handle under `at` in view `index`, nearest first.
    fn handle_at(&self, index: usize, at: egui::Pos2) -> Option<usize> {
        let mut best: Option<(f32, usize)> = None;
        for (i, p) in self.projected(index).iter().enumerate() {
            if let Some(p) = p {
                let d = p.distance(at);
                if d <= PICK_RADIUS && best.is_none_or(|(b, _)| d < b) {
                    best = Some((d, i));
                }
            }
        }
        best.map(|(_, i)| i)
    }

    /// The tilt ring's knob of the one selected point, where it shows in `view`.
    fn ring(&self, shown: &Shown<'_>) -> Option<(usize, Ring)> {
        let [index] = self.selected.iter().copied().collect::<Vec<_>>()[..] else {
            return None;
        };
        Some((index, Ring::of(index, &self.polygon, shown)))
    }

    /// The pointer in view `index` (`response` is its area): selection, moves, the box and
    /// the tilt ring. Whether the editor took the primary button (else it orbits, with Alt).
    pub(super) fn pointer(
        &mut self,
        ui: &egui::Ui,
        index: usize,
        response: &egui::Response,
        view: ViewGeometry,
        shown: &Shown<'_>,
    ) -> bool {
        if !self.on {
            return false;
        }
        let (hover, press, alt, shift, ctrl, secondary) = ui.input(|i| {
            (
                i.pointer.hover_pos(),
                i.pointer.press_origin(),
                i.modifiers.alt,
                i.modifiers.shift,
                i.modifiers.command,
                i.pointer.button_pressed(egui::PointerButton::Secondary),
            )
        });
        if response.hovered() {
            self.last_view = Some(view);
            self.hovered = hover.and_then(|at| self.handle_at(index, at));
        }
        let snap = ctrl.then_some(self.grid_step);
        // a move started by a key follows the pointer; a click ends it
        if let Some(Gesture::Move(m)) = &self.gesture
            && m.by_key
        {
            if !response.hovered() {
                return false;
            }
            if let Some(at) = hover {
                self.follow(at, snap);
            }
            if secondary {
                self.cancel();
            } else if response.clicked_by(egui::PointerButton::Primary) {
                self.commit();
            }
            return true;
        }
        if secondary && self.gesture.is_some() {
            self.cancel();
            return true;
        }
        if alt {
            return false;
        }
        if response.drag_started_by(egui::PointerButton::Primary) {
            let from = press.unwrap_or_default();
            self.commit();
            let knob = self.ring(shown).filter(|(_, ring)| {
                view.project(ring.point(std::f64::consts::FRAC_PI_2))
                    .is_some_and(|k| k.distance(from) <= PICK_RADIUS)
            });
            if let Some((index, ring)) = knob {
                let before = self.polygon.point(index);
                let first = if self.polygon.tilts().is_none() {
                    let e = Edit::AddTiltChannel;
                    e.apply(&mut self.polygon);
                    vec![e]
                } else {
                    Vec::new()
                };
                let from_angle = ring.angle(view.ray(from)).unwrap_or(0.0);
                self.gesture = Some(Gesture::Tilt {
                    index,
                    before,
                    first,
                    from_angle,
                    ring,
                    view,
                });
            } else if let Some(hit) = self.handle_at(index, from) {
                if !self.selected.contains(&hit) {
                    if !shift {
                        self.selected.clear();
                    }
                    self.selected.insert(hit);
                }
                let indices = self.selected();
                let before: Vec<DVec3> =
                    indices.iter().map(|&i| self.polygon.points()[i]).collect();
                self.gesture = Some(Gesture::Move(Move {
                    label: if indices.len() == 1 {
                        format!("move point {hit}")
                    } else {
                        format!("move {} points", indices.len())
                    },
                    anchor: self.polygon.points()[hit],
                    indices,
                    before,
                    from,
                    axis: None,
                    by_key: false,
                    first: Vec::new(),
                    view,
                }));
            } else {
                self.gesture = Some(Gesture::Box {
                    from,
                    to: from,
                    add: shift,
                });
            }
        }
        if response.dragged_by(egui::PointerButton::Primary)
            && let Some(at) = hover
        {
            match &mut self.gesture {
                Some(Gesture::Move(_)) => self.follow(at, snap),
                Some(Gesture::Box { to, .. }) => *to = at,
                Some(Gesture::Tilt { .. }) => self.turn(at, ctrl),
                _ => {}
            }
        }
        if response.drag_stopped() {
            if let Some(Gesture::Box { from, to, add }) = self.gesture.clone() {
                let area = egui::Rect::from_two_pos(from, to);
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
            } else {
                self.commit();
            }
        }
        if response.clicked_by(egui::PointerButton::Primary) {
            let at = press.or(hover).unwrap_or_default();
            match self.handle_at(index, at) {
                Some(hit) if shift && !self.selected.remove(&hit) => {
                    self.selected.insert(hit);
                }
                Some(_) if shift => {}
                Some(hit) => self.selected = BTreeSet::from([hit]),
                None if !shift => self.selected.clear(),
                None => {}
            }
        }
        true
    }

    /// Moves the selection of the move under way to follow the pointer at `at`.
    fn follow(&mut self, at: egui::Pos2, snap: Option<f64>) {
        let Some(Gesture::Move(m)) = &self.gesture else {
            return;
        };
        let target = |at: egui::Pos2| {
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
        let positions: Vec<DVec3> = m.before.iter().map(|&b| b + delta).collect();
        let indices = m.indices.clone();
        self.set_positions(&indices, &positions);
    }

    /// Turns the tilt of the ring under way to follow the pointer at `at` (Ctrl: to whole
    /// multiples of the tilt step).
    fn turn(&mut self, at: egui::Pos2, snap: bool) {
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

    /// Draws the handles, the box, the axis of a locked move, the insert preview and the
    /// tilt ring over view `index`.
    pub(super) fn paint(
        &self,
        ui: &egui::Ui,
        index: usize,
        view: &ViewGeometry,
        shown: &Shown<'_>,
    ) {
        if !self.on {
            return;
        }
        let painter = ui.painter().with_clip_rect(view.rect);
        let dark = egui::Color32::from_gray(30);
        let selected = egui::Color32::from_rgb(255, 140, 0);
        let places = self.projected(index);
        let all = places
            .iter()
            .enumerate()
            .filter_map(|(i, p)| p.map(|p| (i, p)));
        let plain = thinned(all, view.rect);
        // crowded handles are one shape each (a path of many points shows its shape by its
        // curve; the handles say where a click lands)
        let crowded = plain.len() > CROWDED_HANDLES;
        for &(i, p) in &plain {
            if self.selected.contains(&i) {
                continue;
            }
            if crowded {
                painter.circle_filled(p, 2.5, dark);
            } else {
                painter.circle_filled(p, 4.0, egui::Color32::from_gray(250));
                painter.circle_stroke(p, 4.0, egui::Stroke::new(1.5, dark));
            }
        }
        // the selection over them, thinned alike (A on a long path selects every point)
        let chosen = self
            .selected
            .iter()
            .filter_map(|&i| places.get(i).copied().flatten().map(|p| (i, p)));
        for (_, p) in thinned(chosen, view.rect) {
            painter.circle_filled(p, 5.5, selected);
            painter.circle_stroke(p, 5.5, egui::Stroke::new(1.5, dark));
        }
        if let Some(p) = self.hovered.and_then(|i| places.get(i).copied().flatten()) {
            painter.circle_stroke(p, 8.5, egui::Stroke::new(1.5, selected));
        }
        match &self.gesture {
            Some(Gesture::Box { from, to, .. }) => {
                let area = egui::Rect::from_two_pos(*from, *to);
                painter.rect_filled(
                    area,
                    0.0,
                    egui::Color32::from_rgba_unmultiplied(255, 140, 0, 30),
                );
                painter.rect_stroke(
                    area,
                    0.0,
                    egui::Stroke::new(1.0, selected),
                    egui::StrokeKind::Middle,
                );
            }
            Some(Gesture::Move(m)) => {
                if let Some(axis) = m.axis {
                    let at = self.polygon.points()[m.indices[m.indices.len() - 1]];
                    let reach = shown.model_size * 1e3;
                    if let (Some(a), Some(b)) = (
                        view.project(at - axis.vector() * reach),
                        view.project(at + axis.vector() * reach),
                    ) {
                        painter.line_segment([a, b], egui::Stroke::new(1.5, axis.color()));
                    }
                    if let Some(p) = view.project(at) {
                        painter.text(
                            p + egui::vec2(10.0, -18.0),
                            egui::Align2::LEFT_TOP,
                            format!("along {}", axis.name()),
                            egui::FontId::proportional(14.0),
                            axis.color(),
                        );
                    }
                }
            }
            _ => {}
        }
        if let Some(u) = self.insert_preview
            && let Some(p) = view.project(shown.path.position(u))
        {
            let green = egui::Color32::from_rgb(20, 150, 60);
            painter.circle_stroke(p, 7.0, egui::Stroke::new(2.0, green));
            painter.line_segment(
                [p - egui::vec2(5.0, 0.0), p + egui::vec2(5.0, 0.0)],
                egui::Stroke::new(2.0, green),
            );
            painter.line_segment(
                [p - egui::vec2(0.0, 5.0), p + egui::vec2(0.0, 5.0)],
                egui::Stroke::new(2.0, green),
            );
            painter.text(
                p + egui::vec2(10.0, 6.0),
                egui::Align2::LEFT_TOP,
                format!("insert at u {u:.2} (release I)"),
                egui::FontId::proportional(14.0),
                green,
            );
        }
        if !matches!(self.gesture, Some(Gesture::Move(_)))
            && let Some((i, ring)) = self.ring(shown)
        {
            let purple = egui::Color32::from_rgb(150, 60, 200);
            let points: Vec<egui::Pos2> = (0..=64)
                .filter_map(|k| {
                    view.project(ring.point(f64::from(k) / 64.0 * std::f64::consts::TAU))
                })
                .collect();
            painter.add(egui::Shape::line(points, egui::Stroke::new(1.5, purple)));
            if let (Some(c), Some(k)) = (
                view.project(ring.center),
                view.project(ring.point(std::f64::consts::FRAC_PI_2)),
            ) {
                painter.line_segment([c, k], egui::Stroke::new(1.0, purple));
                painter.circle_filled(k, 6.0, purple);
                painter.text(
                    k + egui::vec2(9.0, -8.0),
                    egui::Align2::LEFT_TOP,
                    format!("tilt {:.1}°", self.polygon.point(i).tilt_deg),
                    egui::FontId::proportional(14.0),
                    purple,
                );
            }
        }
    }

    /// The panel's part of edit mode; what it asks of the app.
    pub(super) fn ui(&mut self, ui: &mut egui::Ui, shown: &Shown<'_>) -> Option<Ask> {
        let mut ask = None;
        ui.horizontal(|ui| {
            let was = self.on;
            ui.checkbox(&mut self.on, "edit path (Tab)");
            if was && !self.on {
                self.commit();
            }
            let dirty = if self.dirty() {
                "unsaved changes"
            } else {
                "saved"
            };
            ui.weak(dirty);
        });
        ui.horizontal(|ui| {
            if ui.button("save (Ctrl+S)").clicked() {
                ask = Some(Ask::Save);
            }
            if ui.button("save as…").clicked() {
                ask = Some(Ask::SaveAs);
            }
            if ui
                .add_enabled(self.history.applied() > 0, egui::Button::new("undo"))
                .clicked()
            {
                self.undo();
            }
            if ui
                .add_enabled(
                    self.history.applied() < self.history.steps().len(),
                    egui::Button::new("redo"),
                )
                .clicked()
            {
                self.redo();
            }
        });
        // the message's line is always there, so that the panel below it stays in place
        match &self.message {
            Some((m, error)) => {
                let text = egui::RichText::new(m.as_str()).small();
                let text = if *error {
                    text.color(egui::Color32::from_rgb(200, 40, 40))
                } else {
                    text
                };
                ui.add(egui::Label::new(text).truncate())
                    .on_hover_text(m.as_str());
            }
            None => {
                ui.small(" ");
            }
        }
        if !self.on {
            return ask;
        }
        ui.small(
            "click selects, Shift+click adds, drag on empty space boxes; A all, Alt+A none; \
             drag or G moves (X/Y/Z lock, Ctrl snaps, Esc cancels); I inserts, E extrudes, \
             X deletes; [ ] tilt; Alt+drag or the middle button orbits",
        );
        self.numbers_ui(ui);
        ui.horizontal(|ui| {
            ui.label("grid step");
            let speed = self.grid_step * 0.05;
            ui.add(
                egui::DragValue::new(&mut self.grid_step)
                    .speed(speed)
                    .range(1e-9..=1e12),
            );
        });
        ui.horizontal_wrapped(|ui| {
            if ui
                .button("subdivide all")
                .on_hover_text("doubles the segments; exact: the curve does not change")
                .clicked()
            {
                self.commit();
                let e = self.polygon.subdivide();
                self.push("subdivide all (exact)", vec![e]);
                self.selected.clear();
            }
            ui.add_enabled(false, egui::Label::new("insert: I"))
                .on_disabled_hover_text(
                    "adds the curve point under the pointer: changes the shape nearby",
                );
            if ui.button("delete").clicked() {
                self.delete();
            }
            let closed = self.polygon.is_closed();
            if ui.button(if closed { "open" } else { "close" }).clicked() {
                match self.polygon.set_closed(!closed) {
                    Ok(Some(e)) => self.push(if closed { "open" } else { "close" }, vec![e]),
                    Ok(None) => {}
                    Err(e) => self.fail(&e),
                }
            }
            if ui.button("reverse").clicked() {
                let e = self.polygon.reverse();
                self.push("reverse", vec![e]);
                let n = self.polygon.len();
                self.selected = self.selected.iter().map(|&i| n - 1 - i).collect();
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("tilt");
            if ui.button("−5°").clicked() {
                self.step_tilt(-1.0);
            }
            if ui.button("+5°").clicked() {
                self.step_tilt(1.0);
            }
            if ui.button("= 0").clicked() {
                let indices = self.selected();
                let zeros = vec![0.0; indices.len()];
                self.set_tilts(&indices, &zeros, "tilt = 0".to_owned());
            }
            if ui
                .button("auto-bank the selection")
                .on_hover_text(
                    "the tilt with which rmf follows the method chosen (pathfollow tilt --like)",
                )
                .clicked()
            {
                self.auto_bank(shown);
            }
            egui::ComboBox::from_id_salt("bank like")
                .selected_text(self.bank_like.name())
                .show_ui(ui, |ui| {
                    for m in Method::ALL {
                        ui.selectable_value(&mut self.bank_like, m, m.name());
                    }
                });
        });
        egui::CollapsingHeader::new(format!("history ({} steps)", self.history.steps().len()))
            .default_open(false)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .max_height(140.0)
                    .show(ui, |ui| {
                        let applied = self.history.applied();
                        let mut jump = None;
                        if ui.selectable_label(applied == 0, "as loaded").clicked() {
                            jump = Some(0);
                        }
                        for (k, step) in self.history.steps().iter().enumerate() {
                            if ui.selectable_label(applied == k + 1, &step.label).clicked() {
                                jump = Some(k + 1);
                            }
                        }
                        if let Some(k) = jump {
                            self.commit();
                            if let Some(first) = self.history.jump(k, &mut self.polygon) {
                                self.changed_at(first);
                            }
                        }
                    });
            });
        ask
    }

    /// The selected point's numbers: typing one is one step.
    fn numbers_ui(&mut self, ui: &mut egui::Ui) {
        // two lines whatever is selected, so that the panel below stays in place
        let indices = self.selected();
        let one = match indices[..] {
            [index] => Some(index),
            _ => None,
        };
        ui.label(match one {
            Some(index) => format!("point {index} of {}", self.polygon.len()),
            None => format!(
                "{} points selected of {}",
                indices.len(),
                self.polygon.len()
            ),
        });
        let index = one.unwrap_or(0);
        let mut p = self.polygon.point(index);
        let start = p;
        let mut active = false;
        let speed = self.grid_step * 0.1;
        ui.add_enabled_ui(one.is_some(), |ui| {
            let [x, y, z] = [&mut p.position.x, &mut p.position.y, &mut p.position.z];
            let rows: [[(&str, &mut f64, f64); 2]; 2] = [
                [("x", x, speed), ("y", y, speed)],
                [("z", z, speed), ("tilt°", &mut p.tilt_deg, 0.5)],
            ];
            for row in rows {
                ui.horizontal(|ui| {
                    for (name, v, speed) in row {
                        ui.add_sized([30.0, 18.0], egui::Label::new(name));
                        let value = egui::DragValue::new(v).speed(speed).max_decimals(12);
                        let r = ui.add_sized([110.0, 18.0], value);
                        active |= r.has_focus() || r.dragged();
                    }
                });
            }
        });
        if one.is_none() {
            return;
        }
        if p != start && p.position.is_finite() && p.tilt_deg.is_finite() {
            if !matches!(self.gesture, Some(Gesture::Typed { .. })) {
                self.commit();
                let first = if self.polygon.tilts().is_none() && p.tilt_deg != start.tilt_deg {
                    let e = Edit::AddTiltChannel;
                    e.apply(&mut self.polygon);
                    vec![e]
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
            self.write(&[index], &[p]);
        }
        if !active && matches!(self.gesture, Some(Gesture::Typed { .. })) {
            self.commit();
        }
    }

    /// The tilt with which rmf follows [`bank_like`](Self::bank_like), on the selected points.
    fn auto_bank(&mut self, shown: &Shown<'_>) {
        let indices = self.selected();
        let fit = fit_like(shown.path, self.bank_like, &FrameOptions::default());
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
}

/// The handles to draw of `places` (index and place) in `rect`: one per square of
/// [`HANDLE_CELL`] points, the squares doubled until at most [`MAX_HANDLES`] are left
/// (cost: a pass over the points per doubling, a few at most).
fn thinned(
    places: impl Iterator<Item = (usize, egui::Pos2)> + Clone,
    rect: egui::Rect,
) -> Vec<(usize, egui::Pos2)> {
    let mut cell = HANDLE_CELL;
    loop {
        let cols = (rect.width() / cell) as usize + 1;
        let rows = (rect.height() / cell) as usize + 1;
        let mut taken = vec![false; cols * rows];
        let mut out = Vec::new();
        for (i, p) in places.clone() {
            let c = ((p.x - rect.min.x).max(0.0) / cell) as usize;
            let r = ((p.y - rect.min.y).max(0.0) / cell) as usize;
            let k = r.min(rows - 1) * cols + c.min(cols - 1);
            if !taken[k] {
                taken[k] = true;
                out.push((i, p));
                if out.len() > MAX_HANDLES {
                    break;
                }
            }
        }
        if out.len() <= MAX_HANDLES || cell > 256.0 {
            return out;
        }
        cell *= 2.0;
    }
}

/// A round grid step near `x`: 1, 2 or 5 times a power of ten.
fn nice_step(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}
