//! The gestures of the editor, each one step of the history when it ends: a move of the
//! selection (a drag, or G and E then the pointer), a box, the tilt ring turned, a number of
//! the panel typed; and how each follows the pointer, ends or is cancelled. Window points
//! and world units, no egui.

use std::collections::BTreeSet;

use glam::{DVec3, Vec2};
use pathfollow_core::edit::{ControlPoint, Edit, EditError, Step};

use super::geometry::{
    Axis, PICK_RADIUS, Ring, ScreenRect, ViewGeometry, handle_at, nearest_on_axis, plane_hit,
};
use super::{Edited, Editor, TILT_STEP_DEG};

/// A move of the selection under way.
#[derive(Debug, Clone)]
pub(super) struct Move {
    pub(super) indices: Vec<usize>,
    /// Their positions when it began.
    pub(super) before: Vec<DVec3>,
    /// The grabbed point's position when it began.
    pub(super) anchor: DVec3,
    /// The pointer when it began.
    pub(super) from: Vec2,
    pub(super) axis: Option<Axis>,
    /// Started by a key (G, E): follows the pointer without a button, a click ends it.
    pub(super) by_key: bool,
    pub(super) label: String,
    /// Edits made before the move, part of its step (E's new point).
    pub(super) first: Vec<Edit>,
    pub(super) view: ViewGeometry,
}

/// A gesture under way; each ends as one step of the history.
#[derive(Debug, Clone)]
pub(super) enum Gesture {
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

impl Editor {
    /// Ends the gesture under way as one step.
    pub(super) fn commit(&mut self) {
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
    pub(super) fn cancel(&mut self) {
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
    pub(super) fn record_set(
        &mut self,
        label: String,
        mut edits: Vec<Edit>,
        indices: Vec<usize>,
        before: Vec<ControlPoint>,
    ) {
        let after: Vec<ControlPoint> = indices.iter().map(|&i| self.polygon.point(i)).collect();
        if after == before {
            for e in edits.iter().rev() {
                e.undo(self.polygon.edit());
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
    pub(super) fn restore(&mut self, indices: &[usize], before: &[ControlPoint], first: &[Edit]) {
        self.write(indices, before);
        for e in first.iter().rev() {
            let f = e.undo(self.polygon.edit());
            self.changed_at(f);
        }
    }

    /// A move of the selection (with its `first` edits) that starts at pointer `from` in
    /// `view`, its anchor the point `anchor`.
    pub(super) fn begin_move(
        &mut self,
        from: Vec2,
        view: ViewGeometry,
        by_key: bool,
        first: Vec<Edit>,
    ) {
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
    pub(super) fn begin_key_move(&mut self, at: Vec2, extrude: bool) {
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
                    let f = edit.apply(self.polygon.edit());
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
    pub(super) fn lock_axis(&mut self, axis: Axis) {
        if let Some(Gesture::Move(m)) = &mut self.gesture {
            m.axis = (m.axis != Some(axis)).then_some(axis);
        }
    }

    /// The pointer is over view `index` (`view`), at `at` where it is known.
    pub(super) fn hover(&mut self, index: usize, view: ViewGeometry, at: Option<Vec2>) {
        self.last_view = Some(view);
        self.hovered = at.and_then(|at| handle_at(self.projected(index), at));
    }

    /// A drag of the primary button begins at `from` in view `index`: the tilt ring's knob
    /// turns, a handle moves the selection (taking it in first), empty space boxes.
    pub(super) fn begin_drag(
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
                .is_some_and(|k| k.distance(from) <= PICK_RADIUS)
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
    pub(super) fn drag_to(&mut self, at: Vec2, snap: bool) {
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
    pub(super) fn end_drag(&mut self, index: usize) {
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
    pub(super) fn click(&mut self, index: usize, at: Vec2, add: bool) {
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
    pub(super) fn follow(&mut self, at: Vec2, snap: Option<f64>) {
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
    pub(super) fn turn(&mut self, at: Vec2, snap: bool) {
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
    pub(super) fn ring(&self, shown: &Edited<'_>) -> Option<(usize, Ring)> {
        let [index] = self.selected()[..] else {
            return None;
        };
        Some((index, Ring::of(index, &self.polygon, shown)))
    }

    /// Point `index` typed as `point` in the panel: the live state of a typing gesture,
    /// one step when [`end_typing`](Self::end_typing) is called.
    pub(super) fn type_point(&mut self, index: usize, point: ControlPoint) {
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
    pub(super) fn end_typing(&mut self) {
        if matches!(self.gesture, Some(Gesture::Typed { .. })) {
            self.commit();
        }
    }
}
