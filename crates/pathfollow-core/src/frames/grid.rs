//! The grid on which `frenet`, `world-up` and `banked` decide what they carry along the
//! path: `frenet`'s up across straight pieces and inflections, `world-up`'s sign over the
//! top of a loop, and their quaternion signs.
//!
//! Each segment is cut into [`CELLS_PER_SEGMENT`] base cells, and a cell is halved while the
//! frame (for `world-up` and `banked`: the tangent) turns by more than the rule's
//! [`MAX_TURN`](Rule::MAX_TURN) across it, down to [`MAX_DEPTH`] halvings, so the
//! continuation is decided where the frame moves little. A grid point (a [`Knot`]) holds the orientation there and the up vector the
//! method continues from; the frame at `u` is one step of the method's [`Rule`] from the
//! last knot at or before `u`, with its quaternion's sign chosen against that knot's.

use std::ops::Range;

use glam::{DQuat, DVec3};

use super::propagation::{Propagation, Span};
use super::{Frame, Orientation};
use crate::numerics::same_hemisphere;
use crate::path::Path;

/// Base cells per segment.
const CELLS_PER_SEGMENT: usize = 4;

/// Halvings of a base cell at most (a cell of `1/(4·2^12)` of a segment): where the frame
/// still turns faster (a Frenet flip at an inflection is a jump), the jump stays in it.
const MAX_DEPTH: u32 = 12;

/// One grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Knot {
    pub(super) u: f64,
    /// The orientation there, sign-continuous along the grid.
    pub(super) rotation: DQuat,
    /// The up vector the method continues from: `frenet`'s and `world-up`'s up (`banked`'s
    /// before its roll).
    pub(super) up: DVec3,
}

/// One step of a method: its frame at `u`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Step {
    pub(super) frame: Frame,
    /// The rotation where the method makes it directly (else it is the frame's).
    pub(super) rotation: Option<DQuat>,
    /// The up vector the method continues from.
    pub(super) up: DVec3,
    pub(super) fallback: bool,
}

/// A method's frame at `u` from the knot before it.
pub(super) trait Rule: std::fmt::Debug + Send + Sync + 'static {
    /// Whether a cell is halved on the tangent's turn alone (else on the whole frame's).
    const REFINES_ON_TANGENT: bool;

    /// A cell is halved while the frame (or the tangent) turns by more than this across
    /// it, radians, so that the continuation (up sign, carried up, quaternion sign) is
    /// decided where the frame moves little.
    const MAX_TURN: f64;

    /// What the frame at `u` is made of before it continues from a knot: the curve there
    /// and what follows from it alone. It is made once per `u`: a cell's end is stepped to
    /// from each knot the cell is halved into.
    type Sample: Copy + std::fmt::Debug;

    /// The sample at `u` (in `[0, u_max]`).
    fn sample(&self, path: &Path, u: f64) -> Self::Sample;

    /// The unit tangent of a sample, `None` where the curve has none.
    fn tangent(sample: &Self::Sample) -> Option<DVec3>;

    /// The frame at `sample`'s `u` whose nose is `forward` (the sample's tangent, or the
    /// knot's nose where the curve has none), continuing from `knot`, the grid point before
    /// it; `first`: `knot` is the path's start and holds only the first up.
    fn step(&self, sample: &Self::Sample, forward: DVec3, knot: &Knot, first: bool) -> Step;

    /// The frame a query at `u` gets: the [`step`](Self::step) unless the method turns it
    /// further (`banked` rolls it).
    #[inline(always)]
    fn query(&self, u: f64, sample: &Self::Sample, forward: DVec3, knot: &Knot) -> Step {
        let _ = u;
        self.step(sample, forward, knot, false)
    }
}

/// The grid of a [`Rule`], started from a first up vector.
#[derive(Debug, Clone)]
pub(super) struct Grid<R> {
    rule: R,
    /// The knot at `u = 0`.
    first: Knot,
}

/// The grid over a run of segments.
#[derive(Debug, Clone)]
pub(super) struct GridStretch {
    /// The stretch's first base cell, of the whole path's.
    first_cell: usize,
    /// `knots[cell_first[c]]` is the knot at the start of the stretch's base cell `c`, and
    /// `knots[cell_first[c + 1]]` the one at its end; the first knot is the last of the
    /// stretch before (or the path's first).
    cell_first: Vec<u32>,
    knots: Vec<Knot>,
}

impl<R: Rule> Grid<R> {
    /// The grid of `rule` on `path`, whose up at `u = 0` is chosen from `first_up`.
    pub(super) fn new(path: &Path, rule: R, first_up: DVec3) -> Self {
        let origin = Knot {
            u: 0.0,
            rotation: DQuat::IDENTITY,
            up: first_up,
        };
        let mut grid = Grid {
            rule,
            first: origin,
        };
        let step = grid.step(&grid.rule.sample(path, 0.0), &origin, true);
        grid.first = Knot {
            u: 0.0,
            rotation: same_hemisphere(step.rotation(), DQuat::IDENTITY),
            up: step.up,
        };
        grid
    }

    /// The same grid answered by another rule (which must make the same steps).
    pub(super) fn with_rule<S: Rule>(self, f: impl FnOnce(R) -> S) -> Grid<S> {
        Grid {
            rule: f(self.rule),
            first: self.first,
        }
    }

    /// The nose of `sample` and whether the curve has no tangent there (the knot's nose
    /// then).
    #[inline(always)]
    fn forward(sample: &R::Sample, knot: &Knot) -> (DVec3, bool) {
        match R::tangent(sample) {
            Some(t) => (t, false),
            None => (knot.rotation * DVec3::Z, true),
        }
    }

    /// The rule's step to `sample` from `knot`, a fallback where the curve has no tangent.
    #[inline(always)]
    fn step(&self, sample: &R::Sample, knot: &Knot, first: bool) -> Step {
        let (forward, no_tangent) = Self::forward(sample, knot);
        let step = self.rule.step(sample, forward, knot, first);
        Step {
            fallback: step.fallback || no_tangent,
            ..step
        }
    }

    /// The knot at `b` (whose sample is `at_b`) continued from `a`, halving `[a, b]` while
    /// the frame turns by more than [`MAX_TURN`](Rule::MAX_TURN) across it; pushes the
    /// knots in order,
    /// `b`'s last. `made`: a frame at `b` and its rotation made before (by the cell this
    /// one halves), whose rotation is taken again where the step gives the same frame.
    fn refine(
        &self,
        path: &Path,
        a: Knot,
        (b, at_b): (f64, &R::Sample),
        depth: u32,
        made: Option<(Frame, DQuat)>,
        knots: &mut Vec<Knot>,
    ) {
        let step = self.step(at_b, &a, false);
        let rotation = match made {
            Some((frame, rotation)) if frame.same_bits(&step.frame) && step.rotation.is_none() => {
                rotation
            }
            _ => step.rotation(),
        };
        let knot = Knot {
            u: b,
            rotation: same_hemisphere(rotation, a.rotation),
            up: step.up,
        };
        // world-up decides its sign against the up carried along the tangent, so only the
        // tangent's turn refines its grid (refining on its roll would follow the swing of
        // the projected up near the vertical into a half roll); the others refine on the
        // whole frame's turn
        let small = if R::REFINES_ON_TANGENT {
            (a.rotation * DVec3::Z).dot(step.frame.forward) >= R::MAX_TURN.cos()
        } else {
            a.rotation.dot(knot.rotation).abs() >= (0.5 * R::MAX_TURN).cos()
        };
        if depth >= MAX_DEPTH || small {
            knots.push(knot);
            return;
        }
        let m = 0.5 * (a.u + b);
        let at_m = self.rule.sample(path, m);
        self.refine(path, a, (m, &at_m), depth + 1, None, knots);
        let mid = *knots.last().expect("just pushed");
        let made = Some((step.frame, rotation));
        self.refine(path, mid, (b, at_b), depth + 1, made, knots);
    }
}

impl Step {
    /// The step's rotation: the method's own, else its frame's.
    #[inline(always)]
    fn rotation(&self) -> DQuat {
        self.rotation.unwrap_or_else(|| self.frame.rotation())
    }
}

impl<R: Rule> Propagation for Grid<R> {
    type Stretch = GridStretch;
    type State = Knot;

    fn start(&self) -> Knot {
        self.first
    }

    /// Each base cell of `segments` refined from the knot before it.
    fn propagate(&self, path: &Path, segments: Range<usize>, from: Knot) -> GridStretch {
        let cells = path.curve().segment_count() * CELLS_PER_SEGMENT;
        let first_cell = segments.start * CELLS_PER_SEGMENT;
        let end_cell = segments.end * CELLS_PER_SEGMENT;
        let mut knots = vec![from];
        let mut cell_first = Vec::with_capacity(end_cell - first_cell + 1);
        cell_first.push(0);
        let u_max = path.u_max();
        for c in first_cell..end_cell {
            let b = if c + 1 == cells {
                u_max
            } else {
                (c + 1) as f64 / CELLS_PER_SEGMENT as f64
            };
            let a = *knots.last().expect("starts with one");
            let at_b = self.rule.sample(path, b);
            self.refine(path, a, (b, &at_b), 0, None, &mut knots);
            cell_first.push((knots.len() - 1) as u32);
        }
        GridStretch {
            first_cell,
            cell_first,
            knots,
        }
    }

    fn end(stretch: &GridStretch) -> Knot {
        *stretch.knots.last().expect("a stretch has knots")
    }

    #[inline(always)]
    fn orientation(&self, path: &Path, stretch: &GridStretch, u: f64) -> Orientation {
        let (knot, step) = self.query(path, stretch, u);
        Orientation {
            rotation: same_hemisphere(step.rotation(), knot.rotation),
            frame: step.frame,
            fallback: step.fallback,
        }
    }

    fn frames_into(
        &self,
        path: &Path,
        stretch: &GridStretch,
        span: Span,
        us: &[f64],
        out: &mut Vec<Frame>,
    ) -> usize {
        span.each(path, us, |u| out.push(self.query(path, stretch, u).1.frame))
    }
}

impl<R: Rule> Grid<R> {
    /// The knot before `u` (in `stretch`) and the rule's query there, a fallback where the
    /// curve has no tangent.
    #[inline(always)]
    fn query(&self, path: &Path, stretch: &GridStretch, u: f64) -> (Knot, Step) {
        let cells = path.curve().segment_count() * CELLS_PER_SEGMENT;
        let cell = ((u * CELLS_PER_SEGMENT as f64) as usize).min(cells - 1);
        let knot = stretch.knot_before(cell, u);
        let sample = self.rule.sample(path, u);
        let (forward, no_tangent) = Self::forward(&sample, &knot);
        let step = self.rule.query(u, &sample, forward, &knot);
        let fallback = step.fallback || no_tangent;
        (knot, Step { fallback, ..step })
    }
}

impl GridStretch {
    /// The last knot at or before `u`, in base cell `c` of the path's (one of the
    /// stretch's).
    #[inline(always)]
    fn knot_before(&self, c: usize, u: f64) -> Knot {
        let c = c - self.first_cell;
        let (lo, hi) = (self.cell_first[c] as usize, self.cell_first[c + 1] as usize);
        let cell = &self.knots[lo..=hi];
        // most cells hold a few knots: stepped through; a deep one is bisected
        let i = if cell.len() <= 8 {
            cell[1..].iter().take_while(|k| k.u <= u).count()
        } else {
            cell.partition_point(|k| k.u <= u).saturating_sub(1)
        };
        cell[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::{FrameOptions, Setup};

    #[test]
    fn the_knot_before_u_is_the_bisected_one_in_cells_shallow_and_deep() {
        // a winding walk (cells of a few knots) and a path with a cusp (three equal
        // points: the tangent turns right round at once, so its cell is halved to the
        // grid's deepest, many knots in one base cell)
        let walk = crate::builtin::random_walk(30, 0x5bd1_e995, 1.0);
        let cusp: Vec<DVec3> = [
            [0.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [4.0, 0.0, 1.0],
            [4.0, 0.0, 1.0],
            [4.0, 0.0, 1.0],
            [6.0, 2.0, 0.0],
            [8.0, 0.0, 0.0],
        ]
        .map(DVec3::from_array)
        .to_vec();
        let mut deepest = 0;
        for points in [walk, cusp] {
            let path = Path::new(crate::UniformCubicBSpline::new(points, false).unwrap());
            let options = FrameOptions::default();
            let setup = Setup::new(&path, &options, 8);
            let grid = crate::frames::world_up::grid(&setup);
            let segments = path.curve().segment_count();
            let stretch = grid.propagate(&path, 0..segments, grid.start());
            let cells = segments * CELLS_PER_SEGMENT;
            for c in 0..cells {
                let (lo, hi) = (
                    stretch.cell_first[c] as usize,
                    stretch.cell_first[c + 1] as usize,
                );
                deepest = deepest.max(hi - lo);
                let cell = &stretch.knots[lo..=hi];
                for k in 0..=64 {
                    let a = c as f64 / CELLS_PER_SEGMENT as f64;
                    let u =
                        (a + f64::from(k) / (64.0 * CELLS_PER_SEGMENT as f64)).min(path.u_max());
                    let want = cell[cell.partition_point(|k| k.u <= u).saturating_sub(1)];
                    let got = stretch.knot_before(c.min(cells - 1), u);
                    assert_eq!(got.u.to_bits(), want.u.to_bits(), "cell {c} u {u}");
                }
                // at the knots themselves
                for knot in cell {
                    let want = cell[cell.partition_point(|k| k.u <= knot.u).saturating_sub(1)];
                    let got = stretch.knot_before(c, knot.u);
                    assert_eq!(got.u.to_bits(), want.u.to_bits(), "cell {c} u {}", knot.u);
                }
            }
        }
        assert!(deepest > 8, "a cell deep enough to be bisected: {deepest}");
    }
}
