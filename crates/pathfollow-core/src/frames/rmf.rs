//! Rotation-minimizing frames by the double-reflection method of W. Wang, B. Jüttler,
//! D. Zheng and Y. Liu, "Computation of rotation minimizing frames", ACM Transactions on
//! Graphics 27(1), 2008.
//!
//! A rotation-minimizing frame turns about the tangent as little as possible: its up vector
//! is parallel-transported along the curve, so the object never rolls by itself. One step
//! from `(x_i, t_i, r_i)` to `(x_{i+1}, t_{i+1})`:
//!
//! ```text
//! v1 = x_{i+1} - x_i,   c1 = v1·v1
//! rL = r_i - (2/c1)(v1·r_i) v1,     tL = t_i - (2/c1)(v1·t_i) v1    (reflect in the bisector plane)
//! v2 = t_{i+1} - tL,    c2 = v2·v2
//! r_{i+1} = rL - (2/c2)(v2·rL) v2                                     (reflect tL onto t_{i+1})
//! ```
//!
//! The method is fourth-order accurate. To make the frame at any `u` independent of how the
//! caller samples, the frames are propagated once over an internal grid, fine enough to be
//! converged (every step turns the tangent by at most [`MAX_TURN_PER_STEP`], at least
//! [`MIN_STEPS_PER_SEGMENT`] steps a segment), and the frame at `u` is one more double
//! reflection from the grid point below `u` (exact at grid points).
//!
//! The first up vector is the world up made normal to the first tangent (see
//! [`initial_up`](super::initial_up)). On a closed curve the transported frame comes back
//! twisted by some angle `θ` about the tangent; that leftover twist is spread linearly in
//! arc length (the up at arc length `s` is turned by `θ s / L`) so that the loop closes
//! exactly.

use glam::DVec3;

use super::Frame;
use crate::path::Path;

/// The largest turn of the tangent, in radians, between two grid points.
pub const MAX_TURN_PER_STEP: f64 = 0.02;
/// The fewest grid steps per segment.
pub const MIN_STEPS_PER_SEGMENT: usize = 4;
/// The most grid steps per segment (reached only at cusps).
const MAX_STEPS_PER_SEGMENT: usize = 4096;
/// Tangent samples per segment used to measure how far it turns.
const TURN_PROBES: usize = 16;

#[derive(Debug, Clone, Copy)]
struct GridPoint {
    u: f64,
    position: DVec3,
    tangent: DVec3,
    up: DVec3,
    /// Closing-twist correction at this point, radians (0 on open curves).
    twist: f64,
}

/// The propagated frames of one path.
#[derive(Debug, Clone)]
pub(crate) struct RmfTable {
    grid: Vec<GridPoint>,
    /// Index of the last cell used, to make increasing queries O(1).
    hint: usize,
}

/// One double-reflection step: the up vector `r` at `(x0, t0)` carried to `(x1, t1)`.
#[inline]
pub fn double_reflection(x0: DVec3, t0: DVec3, r: DVec3, x1: DVec3, t1: DVec3) -> DVec3 {
    let v1 = x1 - x0;
    let c1 = v1.length_squared();
    let (rl, tl) = if c1 > 0.0 {
        let k = 2.0 / c1;
        (r - v1 * (k * v1.dot(r)), t0 - v1 * (k * v1.dot(t0)))
    } else {
        (r, t0)
    };
    let v2 = t1 - tl;
    let c2 = v2.length_squared();
    if c2 > 0.0 {
        rl - v2 * ((2.0 / c2) * v2.dot(rl))
    } else {
        rl
    }
}

impl RmfTable {
    pub(crate) fn new(path: &Path, world_up: DVec3) -> Self {
        Self::with_turn_limit(path, world_up, MAX_TURN_PER_STEP)
    }

    pub(crate) fn with_turn_limit(path: &Path, world_up: DVec3, max_turn: f64) -> Self {
        let curve = path.curve();
        let k = curve.direction_scale();
        // positions are scaled too, so that v1·v1 never overflows or underflows
        let sample = |u: f64, previous: DVec3| {
            let tangent = curve.unit_tangent(u).unwrap_or(previous);
            (curve.position(u) * k, tangent)
        };
        let mut grid = Vec::with_capacity(curve.segment_count() * 16 + 1);
        let (x0, t0) = sample(0.0, DVec3::Z);
        let up0 = super::initial_up(path, world_up);
        grid.push(GridPoint {
            u: 0.0,
            position: x0,
            tangent: t0,
            up: up0,
            twist: 0.0,
        });
        for seg in 0..curve.segment_count() {
            let start = seg as f64;
            let steps = steps_for_segment(path, start, max_turn);
            for i in 1..=steps {
                let u = start + i as f64 / steps as f64;
                let prev = *grid.last().expect("grid has a start");
                let (x, t) = sample(u, prev.tangent);
                let r = double_reflection(prev.position, prev.tangent, prev.up, x, t);
                let up = (r - t * t.dot(r)).normalize_or(prev.up);
                grid.push(GridPoint {
                    u,
                    position: x,
                    tangent: t,
                    up,
                    twist: 0.0,
                });
            }
        }
        if curve.is_closed() {
            close_loop(path, &mut grid);
        }
        Self { grid, hint: 0 }
    }

    fn cell(&mut self, u: f64) -> usize {
        let last = self.grid.len() - 2;
        let h = self.hint.min(last);
        let in_cell = |j: usize| self.grid[j].u <= u && (u < self.grid[j + 1].u || j == last);
        let j = if in_cell(h) {
            h
        } else if h < last && in_cell(h + 1) {
            h + 1
        } else {
            self.grid
                .partition_point(|g| g.u <= u)
                .saturating_sub(1)
                .min(last)
        };
        self.hint = j;
        j
    }

    /// The frame at `u` whose nose is the unit tangent `forward`.
    pub(crate) fn frame(&mut self, path: &Path, u: f64, forward: DVec3) -> Frame {
        let u = path.curve().clamp_u(u);
        let j = self.cell(u);
        let (g0, g1) = (self.grid[j], self.grid[j + 1]);
        let k = path.curve().direction_scale();
        let x = path.position(u) * k;
        let r = double_reflection(g0.position, g0.tangent, g0.up, x, forward);
        let mut up = r - forward * forward.dot(r);
        if g0.twist != 0.0 || g1.twist != 0.0 {
            let f = ((u - g0.u) / (g1.u - g0.u)).clamp(0.0, 1.0);
            let angle = f * (g1.twist - g0.twist);
            let (s, c) = angle.sin_cos();
            up = up * c + forward.cross(up) * s;
        }
        Frame {
            forward,
            up: up.normalize_or(g0.up),
        }
    }

    #[cfg(test)]
    pub(crate) fn grid_len(&self) -> usize {
        self.grid.len()
    }
}

/// Grid steps for the segment starting at `start`: enough that no step turns the tangent by
/// more than `max_turn`.
fn steps_for_segment(path: &Path, start: f64, max_turn: f64) -> usize {
    let curve = path.curve();
    let mut previous = curve.unit_tangent(start);
    let mut largest: f64 = 0.0;
    let mut total = 0.0;
    for i in 1..=TURN_PROBES {
        let t = curve.unit_tangent(start + i as f64 / TURN_PROBES as f64);
        if let (Some(a), Some(b)) = (previous, t) {
            let turn = super::angle_between(a, b);
            largest = largest.max(turn);
            total += turn;
        }
        previous = t;
    }
    // A probe interval that turns much more than the average hides a sharp bend: refine it
    // as if the whole segment turned that fast.
    let needed = (total / max_turn).max(largest * TURN_PROBES as f64 / max_turn);
    (needed.ceil() as usize).clamp(MIN_STEPS_PER_SEGMENT, MAX_STEPS_PER_SEGMENT)
}

/// Spreads the leftover twist of a closed loop linearly in arc length.
fn close_loop(path: &Path, grid: &mut [GridPoint]) {
    let first = grid[0];
    let last = grid[grid.len() - 1];
    // signed angle from the transported up back to the starting up, about the tangent
    let t = first.tangent;
    let r_end = (last.up - t * t.dot(last.up)).normalize_or(first.up);
    let theta = r_end.cross(first.up).dot(t).atan2(r_end.dot(first.up));
    let length = path.length();
    if length <= 0.0 || theta == 0.0 {
        return;
    }
    for g in grid.iter_mut() {
        let angle = theta * path.length_at(g.u) / length;
        let (s, c) = angle.sin_cos();
        g.up = (g.up * c + g.tangent.cross(g.up) * s).normalize();
        g.twist = angle;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::spiral;
    use crate::curve::UniformCubicBSpline;

    fn max_up_difference(path: &Path, a: &mut RmfTable, b: &mut RmfTable) -> f64 {
        (0..=900)
            .map(|i| {
                let u = path.u_max() * i as f64 / 900.0;
                let t = path.curve().unit_tangent(u).unwrap();
                let fa = a.frame(path, u, t);
                let fb = b.frame(path, u, t);
                super::super::angle_between(fa.up, fb.up)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn grid_is_converged() {
        let path = Path::new(spiral());
        let mut coarse = RmfTable::new(&path, DVec3::Y);
        let mut fine = RmfTable::with_turn_limit(&path, DVec3::Y, MAX_TURN_PER_STEP / 8.0);
        assert!(fine.grid_len() > coarse.grid_len() * 4);
        let diff = max_up_difference(&path, &mut coarse, &mut fine);
        assert!(
            diff < 1e-7,
            "refining the grid moved the frame by {diff} rad"
        );
    }

    #[test]
    fn no_twist_on_a_planar_curve() {
        // On a planar curve the RMF keeps the plane's normal as its up (zero torsion).
        let pts = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(4.0, 0.0, 1.0),
            DVec3::new(5.0, 0.0, 6.0),
            DVec3::new(1.0, 0.0, 9.0),
            DVec3::new(-3.0, 0.0, 7.0),
            DVec3::new(-2.0, 0.0, 2.0),
        ];
        let path = Path::new(UniformCubicBSpline::new(pts, false).unwrap());
        let mut table = RmfTable::new(&path, DVec3::Y);
        for i in 0..=100 {
            let u = path.u_max() * i as f64 / 100.0;
            let t = path.curve().unit_tangent(u).unwrap();
            let f = table.frame(&path, u, t);
            assert!(f.up.abs_diff_eq(DVec3::Y, 1e-12), "u = {u}: {}", f.up);
        }
    }

    #[test]
    fn closed_loop_closes() {
        // a closed, twisted loop: the raw transport does not close, the corrected one must
        let pts = vec![
            DVec3::new(3.0, 0.0, 0.0),
            DVec3::new(0.0, 3.0, 2.0),
            DVec3::new(-3.0, 0.0, 0.0),
            DVec3::new(0.0, -3.0, 2.0),
            DVec3::new(2.0, -1.0, -2.0),
        ];
        let path = Path::new(UniformCubicBSpline::new(pts, true).unwrap());
        let mut table = RmfTable::new(&path, DVec3::Y);
        let t0 = path.curve().unit_tangent(0.0).unwrap();
        let t1 = path.curve().unit_tangent(path.u_max()).unwrap();
        let start = table.frame(&path, 0.0, t0);
        let end = table.frame(&path, path.u_max(), t1);
        assert!(
            start.up.abs_diff_eq(end.up, 1e-12),
            "{} vs {}",
            start.up,
            end.up
        );
        assert!(
            table.grid.last().unwrap().twist.abs() > 1e-3,
            "test loop should twist"
        );
    }
}
