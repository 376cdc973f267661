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
//! The chord `x_{i+1} - x_i` is taken from the curve's secant
//! ([`UniformCubicBSpline::secant`](crate::curve::UniformCubicBSpline::secant)), not from a
//! difference of positions, so that its direction stays exact for steps of any size, down
//! to zero (where it is the tangent).
//!
//! The method is fourth-order accurate. To make the frame at any `u` independent of how the
//! caller samples, the frames are propagated once over an internal grid, fine enough to be
//! converged (to better than 1e-7 rad: refining it sixteenfold moves no frame of the spiral
//! further; every step turns the tangent by at most [`MAX_TURN_PER_STEP`], as measured
//! between probes an eighth of a segment apart, and at least [`MIN_STEPS_PER_SEGMENT`]
//! steps a segment), and the frame at `u` is one more double reflection from the grid point
//! below `u` (exact at grid points).
//!
//! The first up vector is the world up made normal to the first tangent (see
//! [`initial_up`](super::initial_up)). On a closed curve the transported frame comes back
//! twisted by some angle `θ` about the tangent; that leftover twist is spread linearly in
//! arc length (the up at arc length `s` is turned by `θ s / L`) so that the loop closes
//! exactly.

use std::cell::Cell;

use glam::{DQuat, DVec3};

use super::Frame;
use crate::path::Path;

/// The largest turn of the tangent, in radians, between two grid points.
pub const MAX_TURN_PER_STEP: f64 = 0.05;
/// The fewest grid steps per segment.
pub const MIN_STEPS_PER_SEGMENT: usize = 8;
/// The most grid steps per segment (reached only at cusps).
const MAX_STEPS_PER_SEGMENT: usize = 4096;
/// Intervals per segment over which the tangent's turn is measured.
const TURN_PROBES: usize = 8;

/// The propagated frames of one path, stored lean (40 bytes a grid point) because queries
/// stream through the table: the grid point's position is recomputed from the curve and its
/// tangent and up are read off its rotation.
#[derive(Debug, Clone)]
pub(crate) struct RmfTable {
    /// Grid parameters, increasing, from 0 to `u_max`.
    grid_u: Vec<f64>,
    /// The frame at each grid point as a rotation, sign continuous along the grid.
    rotation: Vec<DQuat>,
    /// Closing-twist correction at each grid point, radians; empty on open curves.
    twist: Vec<f64>,
    /// Index of the grid point at the start of each segment, and of the last one.
    segment_start: Vec<usize>,
    /// The cell of the last query: increasing queries walk on from it.
    hint: Cell<usize>,
}

/// The double reflection with the chord given as a unit direction `n1` (the first mirror's
/// normal). Returns the carried up vector and, when the second mirror is defined, its unit
/// normal `n2`, so that the step's rotation is the quaternion `n2 n1`.
///
/// The second mirror's normal is `t1 - tL`, where `tL ≈ -t0` is the first reflection of
/// `t0`: it is well defined except where the tangent turns right round (`t1 = -t0`, a
/// cusp), and then the second reflection is skipped.
#[inline]
fn reflect_twice(n1: DVec3, t0: DVec3, r: DVec3, t1: DVec3) -> (DVec3, Option<DVec3>) {
    let rl = r - n1 * (2.0 * n1.dot(r));
    let tl = t0 - n1 * (2.0 * n1.dot(t0));
    let v2 = t1 - tl;
    let c2 = v2.length_squared();
    if c2 > 1e-24 {
        let n2 = v2 / c2.sqrt();
        (rl - n2 * (2.0 * n2.dot(rl)), Some(n2))
    } else {
        (rl, None)
    }
}

/// The unit chord direction of the cell from `u0` to `u` (both in segment `seg`, 0-based),
/// from the curve's secant; the tangent `t0` where the curve stands still.
#[inline]
fn chord_direction(path: &Path, seg: usize, u0: f64, u: f64, t0: DVec3) -> DVec3 {
    let base = seg as f64;
    let s = path.curve().secant(seg, u0 - base, u - base) * path.curve().direction_scale();
    let len2 = s.length_squared();
    if len2 > 1e-24 && len2.is_finite() {
        s / len2.sqrt()
    } else {
        t0
    }
}

impl RmfTable {
    pub(crate) fn new(path: &Path, world_up: DVec3) -> Self {
        Self::with_turn_limit(path, world_up, MAX_TURN_PER_STEP)
    }

    pub(crate) fn with_turn_limit(path: &Path, world_up: DVec3, max_turn: f64) -> Self {
        let curve = path.curve();
        let mut grid_u = Vec::with_capacity(curve.segment_count() * 24 + 1);
        let mut ups = Vec::with_capacity(grid_u.capacity());
        let mut tangents = Vec::with_capacity(grid_u.capacity());
        let mut segment_start = Vec::with_capacity(curve.segment_count() + 1);
        let mut u0 = 0.0;
        let mut t = curve.unit_tangent(0.0).unwrap_or(DVec3::Z);
        let mut r = super::initial_up(path, world_up);
        grid_u.push(0.0);
        tangents.push(t);
        ups.push(r);
        for seg in 0..curve.segment_count() {
            segment_start.push(grid_u.len() - 1);
            for u in segment_grid(path, seg as f64, max_turn) {
                let t1 = curve.unit_tangent(u).unwrap_or(t);
                let n1 = chord_direction(path, seg, u0, u, t);
                let (r1, _) = reflect_twice(n1, t, r, t1);
                r = (r1 - t1 * t1.dot(r1)).normalize_or(r);
                (u0, t) = (u, t1);
                grid_u.push(u);
                tangents.push(t);
                ups.push(r);
            }
        }
        segment_start.push(grid_u.len() - 1);
        let twist = if curve.is_closed() {
            closing_twist(path, &grid_u, &tangents, &mut ups)
        } else {
            Vec::new()
        };
        let mut previous = DQuat::IDENTITY;
        let rotation = tangents
            .iter()
            .zip(&ups)
            .map(|(&forward, &up)| {
                let q = Frame { forward, up }.rotation();
                previous = q * 1f64.copysign(q.dot(previous));
                previous
            })
            .collect();
        Self {
            grid_u,
            rotation,
            twist,
            segment_start,
            hint: Cell::new(0),
        }
    }

    /// The grid cell `[u_j, u_{j+1}]` holding `u`: a few steps on from the last query's cell
    /// when queries increase, else a search among the cells of `u`'s segment.
    #[inline]
    fn cell(&self, u: f64) -> usize {
        let us = &self.grid_u;
        let last = us.len() - 2;
        let mut j = self.hint.get().min(last);
        if us[j] <= u {
            for _ in 0..8 {
                if j == last || u < us[j + 1] {
                    self.hint.set(j);
                    return j;
                }
                j += 1;
            }
        }
        let segments = self.segment_start.len() - 1;
        let seg = (u.max(0.0) as usize).min(segments - 1);
        let (lo, hi) = (self.segment_start[seg], self.segment_start[seg + 1]);
        let j = (lo + us[lo..hi].partition_point(|&x| x <= u).saturating_sub(1)).min(last);
        self.hint.set(j);
        j
    }

    /// The frame at `u` whose nose is the unit tangent `forward`, with its rotation.
    ///
    /// The two reflections of the step from the grid point below `u` compose to a rotation:
    /// reflecting in the planes with unit normals `n1` then `n2` is the rotation by the
    /// quaternion `n2 n1 = (n2 × n1, -n2·n1)`, so the rotation at `u` is that quaternion
    /// times the grid point's, with no matrix-to-quaternion conversion. (Where the second
    /// reflection is skipped, at a cusp, the frame is converted instead.)
    #[inline]
    pub(crate) fn frame(&self, path: &Path, u: f64, forward: DVec3) -> (Frame, DQuat) {
        let curve = path.curve();
        let u = curve.clamp_u(u);
        let j = self.cell(u);
        let u0 = self.grid_u[j];
        let q0 = self.rotation[j];
        let (t0, r0) = (q0 * DVec3::Z, q0 * DVec3::Y);
        let seg = (u0 as usize).min(curve.segment_count() - 1);
        let n1 = chord_direction(path, seg, u0, u, t0);
        let (mut up, mut rotation) = match reflect_twice(n1, t0, r0, forward) {
            // The reflections map t0 onto `forward` and are orthogonal, so `up` is a unit
            // vector normal to `forward` up to rounding.
            (up, Some(n2)) => {
                let cross = n2.cross(n1);
                (
                    up,
                    DQuat::from_xyzw(cross.x, cross.y, cross.z, -n2.dot(n1)) * q0,
                )
            }
            (up, None) => {
                let up = (up - forward * forward.dot(up)).normalize_or(r0);
                (up, Frame { forward, up }.rotation())
            }
        };
        if !self.twist.is_empty() {
            let (w0, w1) = (self.twist[j], self.twist[j + 1]);
            let f = ((u - u0) / (self.grid_u[j + 1] - u0)).clamp(0.0, 1.0);
            let angle = f * (w1 - w0);
            let (s, c) = angle.sin_cos();
            up = up * c + forward.cross(up) * s;
            rotation = DQuat::from_axis_angle(forward, angle) * rotation;
        }
        (Frame { forward, up }, rotation)
    }

    #[cfg(test)]
    pub(crate) fn grid_len(&self) -> usize {
        self.grid_u.len()
    }

    #[cfg(test)]
    pub(crate) fn final_twist(&self) -> f64 {
        self.twist.last().copied().unwrap_or(0.0)
    }
}

/// The grid parameters in `(start, start + 1]`: the segment is cut into [`TURN_PROBES`]
/// intervals, and each interval into as many equal steps as keep the tangent's turn per step
/// below `max_turn` (at least one; [`MIN_STEPS_PER_SEGMENT`] for the whole segment).
fn segment_grid(path: &Path, start: f64, max_turn: f64) -> Vec<f64> {
    let curve = path.curve();
    let probe = |i: usize| start + i as f64 / TURN_PROBES as f64;
    let mut previous = curve.unit_tangent(start);
    let mut out = Vec::with_capacity(TURN_PROBES * 2);
    let min_per_interval = MIN_STEPS_PER_SEGMENT.div_ceil(TURN_PROBES);
    let max_per_interval = MAX_STEPS_PER_SEGMENT / TURN_PROBES;
    for i in 0..TURN_PROBES {
        let next = curve.unit_tangent(probe(i + 1));
        let turn = match (previous, next) {
            (Some(a), Some(b)) => super::angle_between(a, b),
            _ => 0.0,
        };
        previous = next;
        let steps = ((turn / max_turn).ceil() as usize).clamp(min_per_interval, max_per_interval);
        let (a, b) = (probe(i), probe(i + 1));
        out.extend((1..=steps).map(|k| {
            if k == steps {
                b
            } else {
                a + (b - a) * k as f64 / steps as f64
            }
        }));
    }
    out
}

/// Spreads the leftover twist of a closed loop linearly in arc length: turns every grid up
/// about its tangent and returns the angle at each grid point.
fn closing_twist(path: &Path, grid_u: &[f64], tangents: &[DVec3], ups: &mut [DVec3]) -> Vec<f64> {
    let (first, last) = (ups[0], ups[ups.len() - 1]);
    // signed angle from the transported up back to the starting up, about the tangent
    let t = tangents[0];
    let r_end = (last - t * t.dot(last)).normalize_or(first);
    let theta = r_end.cross(first).dot(t).atan2(r_end.dot(first));
    let length = path.length();
    if length <= 0.0 || theta == 0.0 {
        return vec![0.0; grid_u.len()];
    }
    let lengths = path.lengths_at_sorted(grid_u.iter().copied());
    lengths
        .iter()
        .zip(tangents)
        .zip(ups.iter_mut())
        .map(|((&s, &t), up)| {
            let angle = theta * s / length;
            let (s, c) = angle.sin_cos();
            *up = (*up * c + t.cross(*up) * s).normalize();
            angle
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::spiral;
    use crate::curve::UniformCubicBSpline;

    fn max_up_difference(path: &Path, a: &RmfTable, b: &RmfTable) -> f64 {
        (0..=900)
            .map(|i| {
                let u = path.u_max() * i as f64 / 900.0;
                let t = path.curve().unit_tangent(u).unwrap();
                let (fa, _) = a.frame(path, u, t);
                let (fb, _) = b.frame(path, u, t);
                super::super::angle_between(fa.up, fb.up)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn grid_is_converged() {
        let path = Path::new(spiral());
        let coarse = RmfTable::new(&path, DVec3::Y);
        let fine = RmfTable::with_turn_limit(&path, DVec3::Y, MAX_TURN_PER_STEP / 16.0);
        assert!(fine.grid_len() > coarse.grid_len() * 8);
        let diff = max_up_difference(&path, &coarse, &fine);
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
        let table = RmfTable::new(&path, DVec3::Y);
        for i in 0..=100 {
            let u = path.u_max() * i as f64 / 100.0;
            let t = path.curve().unit_tangent(u).unwrap();
            let (f, q) = table.frame(&path, u, t);
            assert!(f.up.abs_diff_eq(DVec3::Y, 1e-12), "u = {u}: {}", f.up);
            let g = Frame::from_rotation(q);
            assert!(g.up.abs_diff_eq(f.up, 1e-12) && g.forward.abs_diff_eq(f.forward, 1e-12));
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
        let table = RmfTable::new(&path, DVec3::Y);
        let t0 = path.curve().unit_tangent(0.0).unwrap();
        let t1 = path.curve().unit_tangent(path.u_max()).unwrap();
        let (start, _) = table.frame(&path, 0.0, t0);
        let (end, _) = table.frame(&path, path.u_max(), t1);
        assert!(
            start.up.abs_diff_eq(end.up, 1e-12),
            "{} vs {}",
            start.up,
            end.up
        );
        assert!(table.final_twist().abs() > 1e-3, "test loop should twist");
    }
}
