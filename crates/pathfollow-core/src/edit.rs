//! Editing a path's control points, with exact undo: the viewer's path editor is built on
//! this module, and a library user can script the same edits.
//!
//! A [`Polygon`] is what an editor changes: the control points, their tilts (degrees, the
//! [`tilt`](crate::tilt) channel, present or not) and whether the polygon is closed. Every
//! change is an [`Edit`], a small command that stores what it changed (the indices and
//! the points before and after, not copies of the polygon) and so knows its inverse
//! exactly, to the bit: undoing a drag gives back the very numbers it started from. A
//! [`Step`] is one gesture (one drag, one typed number, one verb) and may hold several
//! edits; a [`History`] is the list of steps, undone and redone in order.
//!
//! Applying an edit says which control point is the first it changed
//! ([`Edit::apply`]); [`first_changed_segment`] turns that into the first segment of the
//! curve whose shape may differ (a point `r_i` shapes segments `i - 3 ..= i`, 0-based).
//!
//! The verbs:
//! - [`Polygon::subdivide`] doubles the segments without changing the curve (cubic
//!   B-spline subdivision, Lane and Riesenfeld 1980): the vertex points
//!   `(r[i-1] + 6 r[i] + r[i+1]) / 8` and the edge points `(r[i] + r[i+1]) / 2`, tilts
//!   alike; the new curve at `u' = 2u` is the old one at `u`.
//! - [`Polygon::insert_at`] adds the curve's own point at `u` to the polygon, between the
//!   two middle control points of `u`'s segment: the curve passes nearer that point
//!   afterwards, so the shape changes nearby (unlike subdivision).
//! - [`Polygon::extrude`], [`Polygon::delete`], [`Polygon::reverse`],
//!   [`Polygon::set_closed`], [`Polygon::set_tilts`] and [`Polygon::moved`] (positions).
//!
//! A polygon of *through points* ([`Polygon::through`]) holds points the curve passes
//! through, at `u = 0, 1, 2, …` ([`crate::through`]), rather than control points: the same
//! edits apply to them, and [`Polygon::to_path`] solves for the control points. There an
//! inserted point is the curve's own point at `u`, placed between the through points either
//! side of it (the curve passes through it and keeps close to its old shape), and
//! subdivision puts the curve's points at the half knots between the points (the new curve
//! passes through every old point and the new ones, close to the old curve but not equal to
//! it). Any change of a through point moves the whole curve a little (the influence falls off
//! by `2 - √3 ≈ 0.27` a point): [`EditedStretch::between`](crate::influence::EditedStretch::between)
//! with [`Within::through`](crate::influence::Within::through) says where it moved more than
//! a tolerance.

use glam::DVec3;

use crate::curve::{CurveError, UniformCubicBSpline};
use crate::path::Path;
use crate::through::{Ends, ThroughError, control_points_through, tilts_through};
use crate::tilt::TiltError;

/// A control point: its position and its tilt in degrees (0 where the polygon has no tilt).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlPoint {
    /// Position, in the path's units.
    pub position: DVec3,
    /// Roll about the tangent, degrees (see [`crate::tilt`]).
    pub tilt_deg: f64,
}

/// The editable shape of a path: control points (or through points), their tilts if the
/// path has a tilt channel, and whether it is closed.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    points: Vec<DVec3>,
    /// One per point where the path has a tilt channel.
    tilts: Option<Vec<f64>>,
    closed: bool,
    /// The points are points the curve passes through ([`crate::through`]), not control
    /// points.
    through: bool,
}

/// Why an edit cannot be made; the message is for the person editing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EditError {
    /// Deleting would leave fewer points than a curve needs.
    #[error(
        "cannot delete {deleting} of {points} points: {} path needs {needed} at least",
        if *closed { "a closed" } else { "an open" }
    )]
    TooFewLeft {
        /// Points that would be deleted.
        deleting: usize,
        /// Points now.
        points: usize,
        /// Points a curve needs (4 open, 3 closed).
        needed: usize,
        /// Whether the path is closed.
        closed: bool,
    },
    /// Opening a closed polygon of too few points to be open.
    #[error("cannot open a closed path of {points} points: an open path needs {needed} at least")]
    TooFewToOpen {
        /// Points now.
        points: usize,
        /// Points an open path needs (4, or 2 through points).
        needed: usize,
    },
    /// Extruding an open path from a point that is not one of its ends.
    #[error("extrude works from an end point of an open path (the first or the last)")]
    NotAnEnd,
    /// No point is selected for a verb that needs one.
    #[error("select a point first")]
    NothingSelected,
    /// An index past the last point.
    #[error("there is no control point {index} (the path has {points})")]
    NoSuchPoint {
        /// 0-based index asked for.
        index: usize,
        /// Points now.
        points: usize,
    },
    /// The points make no curve (a coordinate not finite or too large).
    #[error(transparent)]
    Curve(#[from] CurveError),
    /// A tilt is not finite.
    #[error(transparent)]
    Tilt(#[from] TiltError),
    /// No curve passes through the through points (two equal in a row, too few).
    #[error(transparent)]
    Through(#[from] ThroughError),
}

/// One change to a [`Polygon`] that stores what it changed, so that it can be undone
/// exactly.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// Points at `indices` (increasing) changed from `before` to `after`.
    Set {
        /// 0-based, increasing.
        indices: Vec<usize>,
        /// The points as they were.
        before: Vec<ControlPoint>,
        /// The points as they are.
        after: Vec<ControlPoint>,
    },
    /// Points inserted so that they stand at `indices` (increasing) afterwards.
    Insert {
        /// 0-based positions after the insertion, increasing.
        indices: Vec<usize>,
        /// The points inserted.
        points: Vec<ControlPoint>,
    },
    /// Points at `indices` (increasing) removed.
    Delete {
        /// 0-based positions before the removal, increasing.
        indices: Vec<usize>,
        /// The points removed.
        points: Vec<ControlPoint>,
    },
    /// The whole polygon replaced (subdivision): what it was and what it became.
    Replace {
        /// The points as they were.
        before: Vec<ControlPoint>,
        /// The points as they are.
        after: Vec<ControlPoint>,
    },
    /// The order of the points reversed (its own inverse).
    Reverse,
    /// Closed or opened: the state afterwards.
    SetClosed(bool),
    /// The tilt channel added (all tilts 0) or, undone, removed.
    AddTiltChannel,
}

impl Edit {
    /// Applies the edit to `polygon` (which must be the polygon it was made on, or after
    /// its undo); the index of the first control point it changed.
    pub fn apply(&self, polygon: &mut Polygon) -> usize {
        match self {
            Edit::Set { indices, after, .. } => {
                polygon.write(indices, after);
                indices.first().copied().unwrap_or(0)
            }
            Edit::Insert { indices, points } => {
                polygon.insert(indices, points);
                indices.first().copied().unwrap_or(0)
            }
            Edit::Delete { indices, .. } => {
                polygon.remove(indices);
                indices.first().copied().unwrap_or(0)
            }
            Edit::Replace { after, .. } => {
                polygon.replace(after);
                0
            }
            Edit::Reverse => {
                polygon.points.reverse();
                if let Some(t) = &mut polygon.tilts {
                    t.reverse();
                }
                0
            }
            Edit::SetClosed(closed) => {
                polygon.closed = *closed;
                0
            }
            Edit::AddTiltChannel => {
                polygon.tilts = Some(vec![0.0; polygon.points.len()]);
                0
            }
        }
    }

    /// Undoes the edit on `polygon` (which must be as the edit left it); the index of the
    /// first control point it changed.
    pub fn undo(&self, polygon: &mut Polygon) -> usize {
        match self {
            Edit::Set {
                indices, before, ..
            } => {
                polygon.write(indices, before);
                indices.first().copied().unwrap_or(0)
            }
            Edit::Insert { indices, .. } => {
                polygon.remove(indices);
                indices.first().copied().unwrap_or(0)
            }
            Edit::Delete { indices, points } => {
                polygon.insert(indices, points);
                indices.first().copied().unwrap_or(0)
            }
            Edit::Replace { before, .. } => {
                polygon.replace(before);
                0
            }
            Edit::Reverse => Edit::Reverse.apply(polygon),
            Edit::SetClosed(closed) => {
                polygon.closed = !*closed;
                0
            }
            Edit::AddTiltChannel => {
                polygon.tilts = None;
                0
            }
        }
    }

    /// Control points this edit stores (what its memory grows with).
    #[must_use]
    pub fn stored_points(&self) -> usize {
        match self {
            Edit::Set { before, after, .. } | Edit::Replace { before, after } => {
                before.len() + after.len()
            }
            Edit::Insert { points, .. } | Edit::Delete { points, .. } => points.len(),
            Edit::Reverse | Edit::SetClosed(_) | Edit::AddTiltChannel => 0,
        }
    }
}

/// The first segment (0-based) of an open or closed curve whose shape a change of control
/// point `point` (and of any after it) can alter: `r_i` shapes segments `i - 3 ..= i`, and
/// on a closed curve the first three points also shape the last segments, so the whole
/// loop is made again from 0.
#[must_use]
pub fn first_changed_segment(point: usize, closed: bool) -> usize {
    if closed { 0 } else { point.saturating_sub(3) }
}

impl Polygon {
    /// The polygon of `path`: its control points, its tilts (if it has any) and whether it
    /// is closed.
    #[must_use]
    pub fn of_path(path: &Path) -> Polygon {
        let curve = path.curve();
        Polygon {
            points: curve.control_points().to_vec(),
            tilts: path.tilt().map(|t| t.degrees().to_vec()),
            closed: curve.is_closed(),
            through: false,
        }
    }

    /// A polygon of through points: the curve passes through `points` at `u = 0, 1, 2, …`
    /// (natural ends where open), with their `tilts` (degrees, one per point) reached there.
    ///
    /// # Panics
    ///
    /// Where `tilts` is not one per point.
    #[must_use]
    pub fn through(points: Vec<DVec3>, tilts: Option<Vec<f64>>, closed: bool) -> Polygon {
        assert!(tilts.as_ref().is_none_or(|t| t.len() == points.len()));
        Polygon {
            points,
            tilts,
            closed,
            through: true,
        }
    }

    /// The path of this polygon: of its control points, or of the control points that make
    /// the curve pass through its through points ([`crate::through`], natural ends).
    ///
    /// # Errors
    ///
    /// [`EditError::Curve`] where the points make no curve (too few, not finite, too
    /// large), [`EditError::Tilt`] for a tilt that is not finite, [`EditError::Through`]
    /// for through points no curve passes through.
    pub fn to_path(&self) -> Result<Path, EditError> {
        let (points, tilts) = if self.through {
            (
                control_points_through(&self.points, self.closed, Ends::Natural)?,
                self.tilts.as_deref().map(|t| tilts_through(t, self.closed)),
            )
        } else {
            (self.points.clone(), self.tilts.clone())
        };
        let curve = UniformCubicBSpline::new(points, self.closed)?;
        Ok(match tilts {
            Some(t) => Path::with_tilt(curve, t)?,
            None => Path::new(curve),
        })
    }

    /// Whether the points are through points ([`Polygon::through`]).
    #[must_use]
    pub fn is_through(&self) -> bool {
        self.through
    }

    /// The control points.
    #[must_use]
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }

    /// The tilts in degrees, one per point, where the polygon has a tilt channel.
    #[must_use]
    pub fn tilts(&self) -> Option<&[f64]> {
        self.tilts.as_deref()
    }

    /// Whether the polygon is closed.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Number of control points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether there are no points (never for a polygon of a path).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The fewest points a curve needs: 4 open, 3 closed (through points: 2 open).
    #[must_use]
    pub fn min_points(&self) -> usize {
        self.min_points_if(self.closed)
    }

    fn min_points_if(&self, closed: bool) -> usize {
        match (closed, self.through) {
            (true, _) => 3,
            (false, true) => 2,
            (false, false) => 4,
        }
    }

    /// Point `i` with its tilt.
    ///
    /// # Panics
    ///
    /// Where `i` is out of range.
    #[must_use]
    pub fn point(&self, i: usize) -> ControlPoint {
        ControlPoint {
            position: self.points[i],
            tilt_deg: self.tilts.as_ref().map_or(0.0, |t| t[i]),
        }
    }

    fn check(&self, indices: &[usize]) -> Result<(), EditError> {
        match indices.iter().find(|&&i| i >= self.points.len()) {
            Some(&index) => Err(EditError::NoSuchPoint {
                index,
                points: self.points.len(),
            }),
            None => Ok(()),
        }
    }

    /// Writes `values` at `indices` (their tilts only where the polygon has the channel)
    /// without an [`Edit`]: a gesture's live state, which an editor records as one step
    /// when the gesture ends ([`History::record`]).
    ///
    /// # Panics
    ///
    /// Where an index is out of range.
    pub fn write(&mut self, indices: &[usize], values: &[ControlPoint]) {
        for (&i, v) in indices.iter().zip(values) {
            self.points[i] = v.position;
            if let Some(t) = &mut self.tilts {
                t[i] = v.tilt_deg;
            }
        }
    }

    fn insert(&mut self, indices: &[usize], values: &[ControlPoint]) {
        let mut points = Vec::with_capacity(self.points.len() + values.len());
        let mut tilts = self
            .tilts
            .as_ref()
            .map(|_| Vec::with_capacity(points.capacity()));
        let mut old = 0;
        let mut new = indices.iter().zip(values).peekable();
        for at in 0..self.points.len() + values.len() {
            if let Some((_, v)) = new.next_if(|(i, _)| **i == at) {
                points.push(v.position);
                if let Some(t) = &mut tilts {
                    t.push(v.tilt_deg);
                }
            } else {
                points.push(self.points[old]);
                if let (Some(t), Some(old_t)) = (&mut tilts, &self.tilts) {
                    t.push(old_t[old]);
                }
                old += 1;
            }
        }
        self.points = points;
        self.tilts = tilts;
    }

    fn remove(&mut self, indices: &[usize]) {
        let mut gone = indices.iter().peekable();
        let mut keep = (0..self.points.len()).map(|i| gone.next_if_eq(&&i).is_none());
        let keeps: Vec<bool> = keep.by_ref().collect();
        let mut k = keeps.iter();
        self.points.retain(|_| *k.next().unwrap_or(&true));
        if let Some(t) = &mut self.tilts {
            let mut k = keeps.iter();
            t.retain(|_| *k.next().unwrap_or(&true));
        }
    }

    fn replace(&mut self, values: &[ControlPoint]) {
        self.points = values.iter().map(|v| v.position).collect();
        if let Some(t) = &mut self.tilts {
            *t = values.iter().map(|v| v.tilt_deg).collect();
        }
    }

    fn all(&self) -> Vec<ControlPoint> {
        (0..self.len()).map(|i| self.point(i)).collect()
    }

    /// The points at `indices` (increasing, each once) moved to `positions`, their tilts
    /// kept.
    ///
    /// # Errors
    ///
    /// [`EditError::NoSuchPoint`] for an index out of range.
    pub fn moved(&self, indices: &[usize], positions: &[DVec3]) -> Result<Edit, EditError> {
        self.check(indices)?;
        let before: Vec<ControlPoint> = indices.iter().map(|&i| self.point(i)).collect();
        let after = before
            .iter()
            .zip(positions)
            .map(|(b, &position)| ControlPoint { position, ..*b })
            .collect();
        Ok(Edit::Set {
            indices: indices.to_vec(),
            before,
            after,
        })
    }

    /// The points at `indices` (increasing, each once) given these tilts, degrees; on a
    /// polygon without a tilt channel the channel is added first (all 0), in the same step.
    ///
    /// # Errors
    ///
    /// [`EditError::NoSuchPoint`] for an index out of range, [`EditError::Tilt`] for a
    /// tilt that is not finite.
    pub fn set_tilts(&self, indices: &[usize], degrees: &[f64]) -> Result<Vec<Edit>, EditError> {
        self.check(indices)?;
        if let Some(k) = degrees.iter().position(|d| !d.is_finite()) {
            return Err(TiltError::NotFinite { index: indices[k] }.into());
        }
        let before: Vec<ControlPoint> = indices.iter().map(|&i| self.point(i)).collect();
        let after = before
            .iter()
            .zip(degrees)
            .map(|(b, &tilt_deg)| ControlPoint { tilt_deg, ..*b })
            .collect();
        let mut edits = Vec::new();
        if self.tilts.is_none() {
            edits.push(Edit::AddTiltChannel);
        }
        edits.push(Edit::Set {
            indices: indices.to_vec(),
            before,
            after,
        });
        Ok(edits)
    }

    /// The curve's own point at `u` (and its tilt there) inserted between the two middle
    /// control points of `u`'s segment (through points: between the through points at its
    /// ends); the index the new point has.
    #[must_use]
    pub fn insert_at(&self, path: &Path, u: f64) -> (Edit, usize) {
        let n = self.points.len();
        let at = path.locate(u);
        let s = at.segment - 1; // 0-based
        let index = match (self.through, self.closed) {
            (true, _) => s + 1,
            (false, true) => (s + 1) % n + 1,
            (false, false) => s + 2,
        };
        let point = ControlPoint {
            position: path.position(u),
            tilt_deg: path.tilt().map_or(0.0, |t| t.degrees_at(u)),
        };
        (
            Edit::Insert {
                indices: vec![index],
                points: vec![point],
            },
            index,
        )
    }

    /// A new point beyond `from` (an end of an open polygon, any point of a closed one) as
    /// far from it as its neighbour on the other side, with its tilt; the index the new
    /// point has.
    ///
    /// # Errors
    ///
    /// [`EditError::NotAnEnd`] for an inner point of an open polygon,
    /// [`EditError::NoSuchPoint`] for an index out of range.
    pub fn extrude(&self, from: usize) -> Result<(Edit, usize), EditError> {
        self.check(&[from])?;
        let n = self.points.len();
        let (neighbour, index) = match (self.closed, from) {
            (true, _) => ((from + n - 1) % n, from + 1),
            (false, 0) => (1, 0),
            (false, f) if f == n - 1 => (f - 1, n),
            _ => return Err(EditError::NotAnEnd),
        };
        let p = self.point(from);
        let position = p.position + (p.position - self.points[neighbour]);
        Ok((
            Edit::Insert {
                indices: vec![index],
                points: vec![ControlPoint { position, ..p }],
            },
            index,
        ))
    }

    /// The points at `indices` (increasing, each once) deleted.
    ///
    /// # Errors
    ///
    /// [`EditError::NothingSelected`] for no index, [`EditError::TooFewLeft`] where fewer
    /// points than a curve needs would be left, [`EditError::NoSuchPoint`].
    pub fn delete(&self, indices: &[usize]) -> Result<Edit, EditError> {
        self.check(indices)?;
        if indices.is_empty() {
            return Err(EditError::NothingSelected);
        }
        if self.len() - indices.len() < self.min_points() {
            return Err(EditError::TooFewLeft {
                deleting: indices.len(),
                points: self.len(),
                needed: self.min_points(),
                closed: self.closed,
            });
        }
        Ok(Edit::Delete {
            indices: indices.to_vec(),
            points: indices.iter().map(|&i| self.point(i)).collect(),
        })
    }

    /// Every segment halved without changing the curve (see the module's docs): `2n - 3`
    /// points open, `2n` closed. Through points: the curve's points at the half knots put
    /// between them (`2n - 1` open, `2n` closed); the curve keeps every old point.
    ///
    /// # Errors
    ///
    /// What [`Polygon::to_path`] says of through points that make no curve.
    pub fn subdivide(&self) -> Result<Edit, EditError> {
        let before = self.all();
        if self.through {
            let path = self.to_path()?;
            let n = before.len();
            let halves = if self.closed { n } else { n - 1 };
            let mut after = Vec::with_capacity(n + halves);
            for (k, &p) in before.iter().enumerate() {
                after.push(p);
                if k < halves {
                    let u = k as f64 + 0.5;
                    after.push(ControlPoint {
                        position: path.position(u),
                        tilt_deg: path.tilt().map_or(0.0, |t| t.degrees_at(u)),
                    });
                }
            }
            return Ok(Edit::Replace { before, after });
        }
        let n = before.len();
        let at = |i: usize| before[i % n];
        let blend = |a: ControlPoint, b: ControlPoint, c: ControlPoint, w: [f64; 3]| ControlPoint {
            position: (a.position * w[0] + b.position * w[1] + c.position * w[2]) / 8.0,
            tilt_deg: (a.tilt_deg * w[0] + b.tilt_deg * w[1] + c.tilt_deg * w[2]) / 8.0,
        };
        let edge = |k: usize| blend(at(k), at(k + 1), at(k), [4.0, 4.0, 0.0]);
        let vertex = |k: usize| blend(at(k + n - 1), at(k), at(k + 1), [1.0, 6.0, 1.0]);
        let edges = if self.closed { n } else { n - 1 };
        let mut after = Vec::with_capacity(2 * edges);
        for k in 0..edges {
            after.push(edge(k));
            if self.closed || k + 1 < n - 1 {
                after.push(vertex(k + 1));
            }
        }
        Ok(Edit::Replace { before, after })
    }

    /// The direction of travel reversed.
    #[must_use]
    pub fn reverse(&self) -> Edit {
        Edit::Reverse
    }

    /// Closed or opened.
    ///
    /// # Errors
    ///
    /// [`EditError::TooFewToOpen`] for opening a loop of 3 points.
    pub fn set_closed(&self, closed: bool) -> Result<Option<Edit>, EditError> {
        if closed == self.closed {
            return Ok(None);
        }
        let needed = self.min_points_if(false);
        if !closed && self.len() < needed {
            return Err(EditError::TooFewToOpen {
                points: self.len(),
                needed,
            });
        }
        Ok(Some(Edit::SetClosed(closed)))
    }
}

/// One gesture's edits, named for the history list.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// What the person did, in a few words ("move 2 points", "subdivide all").
    pub label: String,
    /// The edits, applied in order and undone in reverse.
    pub edits: Vec<Edit>,
}

/// The list of steps with the position in it: steps before it are applied, the rest can be
/// redone. Memory grows with what the steps changed, and the oldest steps are forgotten
/// past [`History::MAX_STORED_POINTS`].
#[derive(Debug, Clone, Default)]
pub struct History {
    steps: Vec<Step>,
    /// Each step's serial number, never reused: [`History::state`] names a state by it.
    serials: Vec<u64>,
    next_serial: u64,
    applied: usize,
    /// Steps forgotten from the front, to keep memory bounded.
    forgotten: usize,
}

impl History {
    /// Control points all steps together store at most (32 bytes each: 64 MiB).
    pub const MAX_STORED_POINTS: usize = 2 << 20;

    /// Applies `step` to `polygon` and records it (dropping the steps that could have been
    /// redone); the first control point it changed.
    pub fn push(&mut self, step: Step, polygon: &mut Polygon) -> usize {
        let first = step
            .edits
            .iter()
            .map(|e| e.apply(polygon))
            .min()
            .unwrap_or(0);
        self.record(step);
        first
    }

    /// Records `step`, already applied to the polygon (a drag moves the points as the
    /// pointer goes and records the whole gesture at its end), dropping the steps that
    /// could have been redone.
    pub fn record(&mut self, step: Step) {
        self.steps.truncate(self.applied);
        self.serials.truncate(self.applied);
        self.steps.push(step);
        self.next_serial += 1;
        self.serials.push(self.next_serial);
        self.applied += 1;
        let mut stored: usize = self.steps.iter().map(Step::stored_points).sum();
        while stored > Self::MAX_STORED_POINTS && self.steps.len() > 1 {
            stored -= self.steps[0].stored_points();
            self.steps.remove(0);
            self.serials.remove(0);
            self.applied -= 1;
            self.forgotten += 1;
        }
    }

    /// A name of the state the steps applied lead to: equal for the same state (after an
    /// undo and a redo), different after any other step; 0 as loaded.
    #[must_use]
    pub fn state(&self) -> u64 {
        match self.applied {
            0 if self.forgotten == 0 => 0,
            0 => u64::MAX - self.forgotten as u64, // before the oldest kept step
            k => self.serials[k - 1],
        }
    }

    /// Undoes the last applied step; the first control point it changed, or `None` with
    /// nothing to undo.
    pub fn undo(&mut self, polygon: &mut Polygon) -> Option<usize> {
        let step = self.steps.get(self.applied.checked_sub(1)?)?;
        let first = step.edits.iter().rev().map(|e| e.undo(polygon)).min();
        self.applied -= 1;
        Some(first.unwrap_or(0))
    }

    /// Redoes the next step; the first control point it changed, or `None` with nothing to
    /// redo.
    pub fn redo(&mut self, polygon: &mut Polygon) -> Option<usize> {
        let step = self.steps.get(self.applied)?;
        let first = step.edits.iter().map(|e| e.apply(polygon)).min();
        self.applied += 1;
        Some(first.unwrap_or(0))
    }

    /// Undoes or redoes until `applied` steps are applied; the first control point changed,
    /// or `None` where nothing changed.
    pub fn jump(&mut self, applied: usize, polygon: &mut Polygon) -> Option<usize> {
        let mut first: Option<usize> = None;
        while self.applied > applied {
            let f = self.undo(polygon)?;
            first = Some(first.map_or(f, |g| g.min(f)));
        }
        while self.applied < applied.min(self.steps.len()) {
            let f = self.redo(polygon)?;
            first = Some(first.map_or(f, |g| g.min(f)));
        }
        first
    }

    /// The steps kept, oldest first.
    #[must_use]
    pub fn steps(&self) -> &[Step] {
        &self.steps
    }

    /// How many of [`steps`](Self::steps) are applied.
    #[must_use]
    pub fn applied(&self) -> usize {
        self.applied
    }

    /// Steps applied since the polygon was loaded, those forgotten included.
    #[must_use]
    pub fn applied_in_all(&self) -> usize {
        self.forgotten + self.applied
    }
}

impl Step {
    fn stored_points(&self) -> usize {
        self.edits.iter().map(Edit::stored_points).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin;

    fn spiral(closed: bool) -> Polygon {
        let curve = builtin::spiral();
        let points = curve.control_points().to_vec();
        let tilts: Vec<f64> = (0..points.len())
            .map(|i| (i as f64 * 17.0) % 40.0)
            .collect();
        let curve = UniformCubicBSpline::new(points, closed).unwrap();
        Polygon::of_path(&Path::with_tilt(curve, tilts).unwrap())
    }

    #[test]
    fn subdivision_keeps_the_curve_and_the_tilt() {
        for closed in [false, true] {
            let before = spiral(closed);
            let mut after = before.clone();
            before.subdivide().unwrap().apply(&mut after);
            let n = before.len();
            assert_eq!(after.len(), if closed { 2 * n } else { 2 * n - 3 });
            let (a, b) = (before.to_path().unwrap(), after.to_path().unwrap());
            assert_eq!(b.u_max(), 2.0 * a.u_max());
            for k in 0..=400 {
                let u = a.u_max() * f64::from(k) / 400.0;
                let d = a.position(u).distance(b.position(2.0 * u));
                assert!(d < 1e-12, "closed {closed} u {u}: {d}");
                let t = (a.tilt_at(u) - b.tilt_at(2.0 * u)).abs();
                assert!(t < 1e-12, "tilt at {u}: {t}");
            }
        }
    }

    #[test]
    fn every_edit_undoes_to_the_bit() {
        for closed in [false, true] {
            let start = spiral(closed);
            let mut p = start.clone();
            let mut h = History::default();
            let mut states = vec![p.clone()];
            for k in 0..5 {
                // each made on the polygon as it is when it is applied
                let e = match k {
                    0 => p
                        .moved(
                            &[1, 4],
                            &[DVec3::new(0.1, 0.2, 0.3), DVec3::splat(1.0 / 3.0)],
                        )
                        .unwrap(),
                    1 => p.insert_at(&p.to_path().unwrap(), 2.7).0,
                    2 => p.delete(&[0, 2]).unwrap(),
                    3 => p.subdivide().unwrap(),
                    _ => p.reverse(),
                };
                h.push(
                    Step {
                        label: format!("{k}"),
                        edits: vec![e],
                    },
                    &mut p,
                );
                states.push(p.clone());
            }
            for e in p.set_tilts(&[3], &[12.5]).unwrap() {
                h.push(
                    Step {
                        label: "tilt".into(),
                        edits: vec![e],
                    },
                    &mut p,
                );
            }
            let (last, last_state) = (p.clone(), h.state());
            h.jump(0, &mut p);
            assert_eq!(p, start, "closed {closed}");
            assert_eq!(h.state(), 0);
            h.jump(3, &mut p);
            assert_eq!(p, states[3]);
            while h.redo(&mut p).is_some() {}
            assert_eq!((&p, h.state()), (&last, last_state));
            // a new step after an undo is another state, though as many steps are applied
            h.undo(&mut p);
            let e = p.reverse();
            h.push(
                Step {
                    label: "again".into(),
                    edits: vec![e],
                },
                &mut p,
            );
            assert_ne!(h.state(), last_state);
        }
    }

    #[test]
    fn a_path_without_tilt_gains_the_channel_in_one_undoable_step() {
        let curve = builtin::spiral();
        let start = Polygon::of_path(&Path::new(curve));
        let mut p = start.clone();
        let mut h = History::default();
        let edits = p.set_tilts(&[2], &[30.0]).unwrap();
        h.push(
            Step {
                label: "tilt".into(),
                edits,
            },
            &mut p,
        );
        assert_eq!(p.tilts().unwrap()[2], 30.0);
        assert_eq!(p.tilts().unwrap()[1], 0.0);
        h.undo(&mut p);
        assert_eq!(p, start);
        assert!(p.tilts().is_none());
    }

    #[test]
    fn verbs_refuse_what_would_break_the_path() {
        let p = Polygon::of_path(&Path::new(
            UniformCubicBSpline::new(vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE], false)
                .unwrap(),
        ));
        assert!(matches!(p.delete(&[1]), Err(EditError::TooFewLeft { .. })));
        assert_eq!(
            p.delete(&[1]).unwrap_err().to_string(),
            "cannot delete 1 of 4 points: an open path needs 4 at least"
        );
        assert!(matches!(p.extrude(1), Err(EditError::NotAnEnd)));
        let (e, i) = p.extrude(3).unwrap();
        let mut q = p.clone();
        e.apply(&mut q);
        assert_eq!(i, 4);
        assert_eq!(q.points()[4], DVec3::ONE + (DVec3::ONE - DVec3::Z));
        let (e, i) = p.extrude(0).unwrap();
        let mut q = p.clone();
        e.apply(&mut q);
        assert_eq!((i, q.points()[0]), (0, DVec3::X + (DVec3::X - DVec3::Y)));
        assert!(p.moved(&[9], &[DVec3::ZERO]).is_err());
        let mut closed = p.clone();
        p.set_closed(true).unwrap().unwrap().apply(&mut closed);
        closed.remove(&[0]);
        assert!(matches!(
            closed.set_closed(false),
            Err(EditError::TooFewToOpen {
                points: 3,
                needed: 4
            })
        ));
    }

    #[test]
    fn an_insert_puts_the_curve_point_between_the_middle_points_of_its_segment() {
        for closed in [false, true] {
            let p = spiral(closed);
            let path = p.to_path().unwrap();
            for u in [0.0, 0.5, 3.25, path.u_max() - 0.1, path.u_max()] {
                let (e, i) = p.insert_at(&path, u);
                let mut q = p.clone();
                e.apply(&mut q);
                assert_eq!(q.len(), p.len() + 1);
                assert_eq!(q.points()[i], path.position(u));
                let s = path.locate(u).segment - 1;
                let n = p.len();
                assert_eq!(q.points()[i - 1], p.points()[(s + 1) % n], "u {u}");
            }
        }
    }

    #[test]
    fn memory_is_what_the_steps_changed() {
        let points: Vec<DVec3> = (0..100_000)
            .map(|i| DVec3::new(f64::from(i), 0.0, 0.0))
            .collect();
        let mut p = Polygon::of_path(&Path::new(UniformCubicBSpline::new(points, false).unwrap()));
        let mut h = History::default();
        for k in 0..1000 {
            let e = p.moved(&[k * 7], &[DVec3::splat(1.0)]).unwrap();
            h.push(
                Step {
                    label: "move".into(),
                    edits: vec![e],
                },
                &mut p,
            );
        }
        let stored: usize = h.steps().iter().map(Step::stored_points).sum();
        assert_eq!(stored, 2000, "two points a step, not copies of the path");
        // whole-path steps are forgotten from the oldest past the bound
        for _ in 0..30 {
            let e = p.moved(
                &(0..p.len()).collect::<Vec<_>>(),
                &vec![DVec3::ZERO; p.len()],
            );
            h.push(
                Step {
                    label: "move all".into(),
                    edits: vec![e.unwrap()],
                },
                &mut p,
            );
        }
        let stored: usize = h.steps().iter().map(Step::stored_points).sum();
        assert!(stored <= History::MAX_STORED_POINTS, "{stored}");
        assert_eq!(h.applied_in_all(), 1030);
    }

    /// The spiral's points as through points, with tilts.
    fn through_spiral(closed: bool) -> Polygon {
        let Polygon { points, tilts, .. } = spiral(closed);
        Polygon::through(points, tilts, closed)
    }

    /// The largest distance from a through point to the curve at its knot, as a part of
    /// the points' extent; the same for the tilts, degrees.
    fn through_error(p: &Polygon) -> (f64, f64) {
        let path = p.to_path().unwrap();
        let extent = p
            .points()
            .iter()
            .fold(0.0_f64, |m, q| m.max(q.abs().max_element()));
        let mut worst = (0.0_f64, 0.0_f64);
        for (k, q) in p.points().iter().enumerate() {
            let u = k as f64;
            worst.0 = worst.0.max(path.position(u).distance(*q) / extent);
            let tilt = path.tilt().map_or(0.0, |t| t.degrees_at(u));
            worst.1 = worst.1.max((tilt - p.point(k).tilt_deg).abs());
        }
        worst
    }

    #[test]
    fn through_points_stay_on_the_curve_through_every_edit_and_undo() {
        for closed in [false, true] {
            let mut p = through_spiral(closed);
            let original = p.clone();
            assert!(p.is_through() && p.min_points() == if closed { 3 } else { 2 });
            let mut h = History::default();
            let path = p.to_path().unwrap();
            // a move, an insert on the curve, a tilt, an extrude, a delete
            let moved = p.moved(&[4], &[DVec3::new(3.0, -2.0, 5.0)]).unwrap();
            h.push(
                Step {
                    label: "move".into(),
                    edits: vec![moved],
                },
                &mut p,
            );
            let (insert, at) = p.insert_at(&path, 6.25);
            assert_eq!(at, 7, "between the through points at u 6 and 7");
            h.push(
                Step {
                    label: "insert".into(),
                    edits: vec![insert],
                },
                &mut p,
            );
            // the inserted point is the curve's own point at 6.25 of the path before
            assert_eq!(p.point(7).position, path.position(6.25));
            let tilt = p.set_tilts(&[2], &[33.0]).unwrap();
            h.push(
                Step {
                    label: "tilt".into(),
                    edits: tilt,
                },
                &mut p,
            );
            let (extrude, _) = p.extrude(if closed { 3 } else { 0 }).unwrap();
            h.push(
                Step {
                    label: "extrude".into(),
                    edits: vec![extrude],
                },
                &mut p,
            );
            let delete = p.delete(&[1, 5]).unwrap();
            h.push(
                Step {
                    label: "delete".into(),
                    edits: vec![delete],
                },
                &mut p,
            );
            let (position, tilt) = through_error(&p);
            assert!(position < 1e-12 && tilt < 1e-9, "{position:e} {tilt:e}");
            while h.undo(&mut p).is_some() {}
            assert_eq!(p, original, "undone to the bit");
        }
    }

    #[test]
    fn subdividing_through_points_keeps_every_one_on_the_curve() {
        for closed in [false, true] {
            let before = through_spiral(closed);
            let mut after = before.clone();
            before.subdivide().unwrap().apply(&mut after);
            let n = before.len();
            assert_eq!(after.len(), if closed { 2 * n } else { 2 * n - 1 });
            for k in 0..n {
                assert_eq!(after.point(2 * k), before.point(k), "old point {k} kept");
            }
            let (position, _) = through_error(&after);
            assert!(position < 1e-12, "{position:e}");
            // the new points are the old curve's at the half knots
            let old = before.to_path().unwrap();
            assert_eq!(after.point(1).position, old.position(0.5));
        }
    }

    #[test]
    fn two_through_points_make_an_open_path_and_three_a_closed_one() {
        let two = Polygon::through(vec![DVec3::ZERO, DVec3::X], None, false);
        assert_eq!(two.to_path().unwrap().curve().segment_count(), 1);
        assert_eq!(
            two.delete(&[0]),
            Err(EditError::TooFewLeft {
                deleting: 1,
                points: 2,
                needed: 2,
                closed: false
            })
        );
        let three = Polygon::through(vec![DVec3::ZERO, DVec3::X, DVec3::Y], None, true);
        assert_eq!(three.set_closed(false), Ok(Some(Edit::SetClosed(false))));
        let repeated = Polygon::through(vec![DVec3::ZERO, DVec3::ZERO, DVec3::X], None, false);
        assert!(matches!(
            repeated.to_path(),
            Err(EditError::Through(ThroughError::Repeated { index: 1 }))
        ));
    }
}
