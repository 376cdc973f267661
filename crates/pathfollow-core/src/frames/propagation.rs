//! What a method carries along the path, and the two ways it is made: a stored [`Table`],
//! made a stretch of segments at a time as far as queries reach ([`Stretches`]), and a walk
//! ([`TableWalk`]) that makes a short stretch at a time for queries in increasing order and
//! keeps nothing behind it.
//!
//! A method's frame at `u` may depend on the path before `u`: `rmf` transports its up vector
//! from the start, `frenet` carries its up across straight pieces, `world-up` its sign over
//! the top of a loop, and every method the sign of its quaternion. A [`Propagation`] says
//! what that state is, how it is propagated over a run of segments, and how the frame at
//! `u` follows from the propagated stretch that holds `u`. Both ways of making it start at
//! `u = 0` and propagate the same runs from the same states, so they give the same bits,
//! and the frame at `u` is a function of `u` alone, never of the queries before it.

use std::fmt;
use std::ops::Range;
use std::sync::Arc;

use glam::DQuat;

use super::stretches::{Stretches, WALK_SEGMENTS};
use super::{Frame, Orientation};
use crate::path::Path;

/// What a method carries along the path: a state at `u = 0`, propagated over runs of
/// segments into stretches, each of which answers the queries in its segments.
pub(super) trait Propagation: fmt::Debug + Send + Sync + Sized + 'static {
    /// The propagated state over a run of segments.
    type Stretch: fmt::Debug + Send + Sync;
    /// Where the propagation stands at the end of a stretch: what the next one starts from.
    type State: Copy + PartialEq + fmt::Debug + Send + Sync;

    /// The state at `u = 0`.
    fn start(&self) -> Self::State;

    /// The stretch over `segments` (0-based), propagated from `from`, the state at the start
    /// of its first segment.
    fn propagate(&self, path: &Path, segments: Range<usize>, from: Self::State) -> Self::Stretch;

    /// The state at the end of `stretch`.
    fn end(stretch: &Self::Stretch) -> Self::State;

    /// The orientation at `u` (in `[0, u_max]`, in one of `stretch`'s segments).
    fn orientation(&self, path: &Path, stretch: &Self::Stretch, u: f64) -> Orientation;

    /// The leftover twist around a closed loop that the propagation spread, radians, as its
    /// `last` stretch keeps it; `None` by default (only `rmf` closes a loop so).
    fn closing_twist(last: &Self::Stretch) -> Option<f64> {
        let _ = last;
        None
    }

    /// The rotations at the first queries of `us` that lie in `stretch` once clamped to
    /// `[0, u_max]` (in its `span`), appended to `out`: bit for bit those of
    /// [`orientation`](Self::orientation). Returns how many it answered: it stops at the
    /// first query outside `span`.
    fn rotations_into(
        &self,
        path: &Path,
        stretch: &Self::Stretch,
        span: Span,
        us: &[f64],
        out: &mut Vec<DQuat>,
    ) -> usize {
        span.each(path, us, |u| {
            out.push(self.orientation(path, stretch, u).rotation);
        })
    }

    /// The orientations at the first queries of `us` in `stretch` (as
    /// [`rotations_into`](Self::rotations_into)), appended to `out`; how many.
    fn orientations_into(
        &self,
        path: &Path,
        stretch: &Self::Stretch,
        span: Span,
        us: &[f64],
        out: &mut Vec<Orientation>,
    ) -> usize {
        span.each(path, us, |u| out.push(self.orientation(path, stretch, u)))
    }

    /// The frames at the first queries of `us` in `stretch` (as
    /// [`rotations_into`](Self::rotations_into)), appended to `out`; how many. The
    /// orientations' frames, without their rotations where the method can skip them.
    fn frames_into(
        &self,
        path: &Path,
        stretch: &Self::Stretch,
        span: Span,
        us: &[f64],
        out: &mut Vec<Frame>,
    ) -> usize {
        span.each(path, us, |u| {
            out.push(self.orientation(path, stretch, u).frame)
        })
    }

    /// Whether the orientation at `u` (in `[0, u_max]`) is a fallback: `orientation()`'s
    /// flag, unless the method can tell without its stretches.
    fn falls_back(&self, path: &Path, u: f64, orientation: impl FnOnce() -> Orientation) -> bool {
        let _ = (path, u);
        orientation().fallback
    }
}

/// The `u` a stretch answers, once clamped to the path: from the start of its first segment
/// to the start of the next stretch (`hi` infinite for the path's last stretch, which holds
/// `u_max` too).
#[derive(Debug, Clone, Copy)]
pub(super) struct Span {
    lo: f64,
    hi: f64,
}

impl Span {
    /// The span of `segments` on `path`.
    #[inline(always)]
    fn of(path: &Path, segments: &Range<usize>) -> Span {
        let hi = if segments.end >= path.curve().segment_count() {
            f64::INFINITY
        } else {
            segments.end as f64
        };
        Span {
            lo: segments.start as f64,
            hi,
        }
    }

    /// Whether it holds `u` (clamped to the path).
    #[inline(always)]
    pub(super) fn holds(self, u: f64) -> bool {
        self.lo <= u && u < self.hi
    }

    /// `answer(u)` for each of the first queries of `us` (clamped to `path`) that it holds;
    /// how many.
    #[inline(always)]
    pub(super) fn each(self, path: &Path, us: &[f64], mut answer: impl FnMut(f64)) -> usize {
        let curve = path.curve();
        let mut n = 0;
        for &u in us {
            let u = curve.clamp_u(u);
            if !self.holds(u) {
                break;
            }
            answer(u);
            n += 1;
        }
        n
    }
}

/// A method prepared on a path, whatever it carries: what an
/// [`Orienter`](super::Orienter) asks of it.
pub(super) trait Prepared: fmt::Debug + Send + Sync {
    /// The orientation at `u` (in `[0, u_max]`).
    fn at(&self, u: f64) -> Orientation;

    /// The rotations at every `u` of `us` (clamped to `[0, u_max]`), appended to `out`.
    fn rotations_into(&self, us: &[f64], out: &mut Vec<DQuat>);

    /// Whether the orientation at `u` (in `[0, u_max]`) is a fallback.
    fn falls_back(&self, u: f64) -> bool;

    /// A walk from the path's start.
    fn walk(self: Arc<Self>) -> Box<dyn Walker>;

    /// Itself, to be told apart from other kinds of prepared methods.
    fn as_any(&self) -> &dyn std::any::Any;

    /// On a closed path, the leftover twist of the method's raw frames around the loop,
    /// radians, where the method spreads one to close the loop (`rmf`'s holonomy); `None`
    /// by default.
    fn closing_twist(&self) -> Option<f64> {
        None
    }

    /// Takes from `old`, the same method prepared on the path before an edit that left
    /// its first `first_changed_segment` segments as they were, what it carried along them
    /// that holds the same bits here (see [`Table::graft`]); how many stretches it took.
    /// Nothing by default: a method that carries nothing, or whose every frame depends on
    /// the whole path.
    fn graft(&mut self, old: &dyn Prepared, first_changed_segment: usize) -> usize {
        let _ = (old, first_changed_segment);
        0
    }

    /// How many stretches of the stored table are made.
    #[cfg(test)]
    fn stretches_made(&self) -> usize;
}

/// A walk along a prepared method: what [`Walk`](super::Walk) asks of it.
pub(super) trait Walker: fmt::Debug + Send {
    /// The rotations at every `u` of `us`, appended to `out`.
    fn rotations_into(&mut self, us: &[f64], out: &mut Vec<DQuat>);

    /// The orientations at every `u` of `us`, appended to `out`.
    fn orientations_into(&mut self, us: &[f64], out: &mut Vec<Orientation>);
}

/// A method's propagated state over the whole path, stored: its stretches are made when a
/// query first reaches them, in order from the start.
#[derive(Debug)]
pub(super) struct Table<P: Propagation> {
    path: Path,
    propagation: P,
    stretches: Stretches<P::Stretch>,
}

impl<P: Propagation> Table<P> {
    /// The table of `propagation` on `path`, nothing made yet; its first stretch holds
    /// `2^first_stretch_shift` segments.
    pub(super) fn new(path: &Path, propagation: P, first_stretch_shift: u32) -> Self {
        Self {
            path: path.clone(),
            stretches: Stretches::new(path.curve().segment_count(), first_stretch_shift),
            propagation,
        }
    }

    /// What is propagated.
    pub(super) fn propagation(&self) -> &P {
        &self.propagation
    }

    /// The path.
    pub(super) fn path(&self) -> &Path {
        &self.path
    }

    /// Stretch `k`, made first (with every one before it not made yet) if need be.
    #[inline(always)]
    fn stretch(&self, k: usize) -> &P::Stretch {
        self.stretches.get_or_make(k, |segments, previous| {
            let from = previous.map_or_else(|| self.propagation.start(), P::end);
            self.propagation.propagate(&self.path, segments, from)
        })
    }

    /// The orientation at `u` (in `[0, u_max]`, so that its integer part is its segment,
    /// but at `u_max`, which the stretches clamp to the last).
    #[inline(always)]
    pub(super) fn at(&self, u: f64) -> Orientation {
        let k = self.stretches.index_of_segment(u as usize);
        self.propagation.orientation(&self.path, self.stretch(k), u)
    }

    /// The rotations at every `u` of `us` (any order; clamped to the path), appended to
    /// `out`: each run of queries in one stretch is answered by that stretch at once.
    pub(super) fn rotations_into(&self, us: &[f64], out: &mut Vec<DQuat>) {
        self.runs(us, |stretch, span, rest| {
            self.propagation
                .rotations_into(&self.path, stretch, span, rest, out)
        });
    }

    /// The frames of the orientations at every `u` of `us` (as
    /// [`rotations_into`](Self::rotations_into)).
    pub(super) fn frames_into(&self, us: &[f64], out: &mut Vec<Frame>) {
        self.runs(us, |stretch, span, rest| {
            self.propagation
                .frames_into(&self.path, stretch, span, rest, out)
        });
    }

    /// The orientations at every `u` of `us` (as [`rotations_into`](Self::rotations_into)).
    fn orientations_into(&self, us: &[f64], out: &mut Vec<Orientation>) {
        self.runs(us, |stretch, span, rest| {
            self.propagation
                .orientations_into(&self.path, stretch, span, rest, out)
        });
    }

    /// `answer(stretch, span, rest)` for the stretch of each next query of `us`: it answers
    /// the run of queries from there that lie in its span and says how many.
    fn runs(&self, mut us: &[f64], mut answer: impl FnMut(&P::Stretch, Span, &[f64]) -> usize) {
        while let Some(&first) = us.first() {
            let k = self
                .stretches
                .index_of_segment(segment_of(&self.path, first));
            let span = Span::of(&self.path, &self.stretches.segments(k));
            // at least the first, which lies in the span
            let n = answer(self.stretch(k), span, us).max(1);
            us = &us[n..];
        }
    }

    /// Makes every stretch not made yet.
    pub(super) fn make_whole(&self) {
        self.stretch(self.stretches.len() - 1);
    }

    /// The stretches made so far, in order, to change (a closed loop's closing twist).
    pub(super) fn stretches_mut(&mut self) -> impl Iterator<Item = &mut P::Stretch> {
        self.stretches.made_mut()
    }

    /// The same stretches answered by another propagation of the same kind (`banked`: the
    /// grid of `world-up`, whose frames it rolls).
    pub(super) fn map<Q>(self, f: impl FnOnce(P) -> Q) -> Table<Q>
    where
        Q: Propagation<Stretch = P::Stretch, State = P::State>,
    {
        Table {
            path: self.path,
            propagation: f(self.propagation),
            stretches: self.stretches,
        }
    }

    /// The stretches made so far, in order.
    #[cfg(test)]
    pub(super) fn made(&self) -> impl Iterator<Item = &P::Stretch> {
        self.stretches.made()
    }

    /// The number of stretches of the whole path.
    #[cfg(test)]
    pub(super) fn len(&self) -> usize {
        self.stretches.len()
    }
}

impl<P: Propagation> Prepared for Table<P> {
    fn at(&self, u: f64) -> Orientation {
        Table::at(self, u)
    }

    fn rotations_into(&self, us: &[f64], out: &mut Vec<DQuat>) {
        Table::rotations_into(self, us, out);
    }

    fn falls_back(&self, u: f64) -> bool {
        self.propagation
            .falls_back(&self.path, u, || Table::at(self, u))
    }

    fn walk(self: Arc<Self>) -> Box<dyn Walker> {
        Box::new(TableWalk {
            table: self,
            stretch: None,
        })
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn closing_twist(&self) -> Option<f64> {
        self.stretches.made().last().and_then(P::closing_twist)
    }

    /// The stretches of `old`'s table wholly before the edit, where they hold the same bits
    /// here: both tables are of an open path of as many segments, their propagations start
    /// from the same state, and neither was made whole when it was prepared (a method whose
    /// frames depend on the whole path: `banked`'s profile, a closed loop's closing twist).
    /// A stretch is made from the one before it and the segments it covers (and the one
    /// after it, which its last step may read), so those are the same.
    fn graft(&mut self, old: &dyn Prepared, first_changed_segment: usize) -> usize {
        let Some(old) = old.as_any().downcast_ref::<Table<P>>() else {
            return 0;
        };
        let (mine, theirs) = (self.path.curve(), old.path.curve());
        if mine.is_closed()
            || theirs.is_closed()
            || mine.segment_count() != theirs.segment_count()
            || self.stretches.is_complete()
            || self.propagation.start() != old.propagation.start()
        {
            return 0;
        }
        self.stretches.graft(&old.stretches, first_changed_segment)
    }

    #[cfg(test)]
    fn stretches_made(&self) -> usize {
        self.stretches.made().count()
    }
}

/// The segment (0-based) of `u` on `path`, `u` clamped to the path (not a number counts as 0).
#[inline(always)]
fn segment_of(path: &Path, u: f64) -> usize {
    let curve = path.curve();
    (curve.clamp_u(u) as usize).min(curve.segment_count() - 1)
}

/// A walk of a [`Table`]'s method: stretches of [`WALK_SEGMENTS`] segments propagated in
/// turn from the path's start as the queries pass their ends, the queries in each answered
/// by it, nothing kept behind. Its stretches are the table's propagation over the same
/// segments from the same states, so the answers have the table's bits. A query behind the
/// walk's stretch is answered by the table. A table made whole (a method whose frames need
/// the whole path: `banked`'s profile, the closing twist of `rmf` on a closed loop) answers
/// every query itself.
#[derive(Debug)]
struct TableWalk<P: Propagation> {
    table: Arc<Table<P>>,
    /// The segments of the walk's stretch and the stretch; `None` before the first query.
    stretch: Option<(Range<usize>, P::Stretch)>,
}

impl<P: Propagation> TableWalk<P> {
    /// `answer(propagation, path, stretch, span, rest, out)` while the next queries of `us`
    /// lie in the walk's stretch (it answers those and says how many), and
    /// `behind(table, run, out)` for each run behind it (or, on a table made whole, for
    /// all).
    fn runs<T: ?Sized>(
        &mut self,
        mut us: &[f64],
        out: &mut T,
        answer: impl Fn(&P, &Path, &P::Stretch, Span, &[f64], &mut T) -> usize,
        behind: impl Fn(&Table<P>, &[f64], &mut T),
    ) {
        let table = &*self.table;
        if table.stretches.is_complete() {
            return behind(table, us, out);
        }
        let path = &table.path;
        let segment_count = path.curve().segment_count();
        while let Some(&first) = us.first() {
            let segment = segment_of(path, first);
            match &self.stretch {
                Some((segments, stretch)) if segments.contains(&segment) => {
                    let span = Span::of(path, segments);
                    // at least the first, which lies in the span
                    let n = answer(&table.propagation, path, stretch, span, us, out).max(1);
                    us = &us[n..];
                }
                Some((segments, _)) if segment < segments.start => {
                    let n = us
                        .iter()
                        .position(|&u| segment_of(path, u) >= segments.start)
                        .unwrap_or(us.len());
                    behind(table, &us[..n], out);
                    us = &us[n..];
                }
                _ => {
                    // the next stretch, from where this one ended (or the path's start)
                    let (first, from) = match &self.stretch {
                        Some((segments, stretch)) => (segments.end, P::end(stretch)),
                        None => (0, table.propagation.start()),
                    };
                    let segments = first..(first + WALK_SEGMENTS).min(segment_count);
                    let stretch = table.propagation.propagate(path, segments.clone(), from);
                    self.stretch = Some((segments, stretch));
                }
            }
        }
    }
}

impl<P: Propagation> Walker for TableWalk<P> {
    fn rotations_into(&mut self, us: &[f64], out: &mut Vec<DQuat>) {
        self.runs(
            us,
            out,
            |propagation, path, stretch, span, rest, out| {
                propagation.rotations_into(path, stretch, span, rest, out)
            },
            Table::rotations_into,
        );
    }

    fn orientations_into(&mut self, us: &[f64], out: &mut Vec<Orientation>) {
        self.runs(
            us,
            out,
            |propagation, path, stretch, span, rest, out| {
                propagation.orientations_into(path, stretch, span, rest, out)
            },
            Table::orientations_into,
        );
    }
}
