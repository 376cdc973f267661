//! Four RMF steps side by side, one a lane of [`wide::f64x4`]: the arithmetic of
//! [`RmfTable::rotations_into`](super::rmf::RmfTable::rotations_into) for four `u` at once
//! ([`rotations`]), and of four consecutive steps of the table's propagation
//! ([`grid_steps`]: their geometry in lanes, the rotations then chained in turn).
//!
//! Every operation is the one glam does for the single query, in the same order (its
//! `DQuat * DVec3`, `DQuat * DQuat`, `cross`, `dot` written out), and IEEE arithmetic gives
//! each lane the bits a lone step gets: the batch and the single query agree exactly, and so
//! do the table's steps in lanes and one at a time (the property test
//! `batch_equals_single_queries` and the test `steps_in_lanes_are_the_steps_one_at_a_time`
//! check it). What a lone step does in its rare branches (a curve that stands still, a chord
//! too short to measure, a tangent turned right round) is left to it: such a lane's bit of
//! [`Lanes::usual`] is clear.
//!
//! Four lanes at once let the two square roots and two divisions of each step overlap
//! instead of waiting on each other, and halve the instructions on SSE2.

use glam::{DQuat, DVec3};
use wide::f64x4;

use crate::lanes::V3;
use crate::numerics::TINY_SQUARED_LENGTH;

/// Where a step goes: the cell of the table's grid from local parameter `t0` to `t1` of the
/// cell's segment (the chord of
/// [`UniformCubicBSpline::secant`](crate::UniformCubicBSpline::secant) on its coefficients),
/// and the end's tangent, at local `t` of the segment that locating the end gives.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cell<'a> {
    pub tangent_coeffs: &'a [DVec3; 4],
    pub t: f64,
    pub chord_coeffs: &'a [DVec3; 4],
    pub t0: f64,
    pub t1: f64,
}

/// One query: where it is and the rotation the table holds at its cell's start.
#[derive(Debug, Clone, Copy)]
pub(super) struct Query<'a> {
    pub cell: Cell<'a>,
    pub q0: DQuat,
}

/// Four lanes of quaternions.
#[derive(Debug, Clone, Copy)]
struct Q {
    v: V3,
    w: f64x4,
}

impl Q {
    #[inline(always)]
    fn gather(q: impl Fn(usize) -> DQuat) -> Q {
        let quats = [q(0), q(1), q(2), q(3)];
        Q {
            v: V3::gather(|i| quats[i].xyz()),
            w: f64x4::new([quats[0].w, quats[1].w, quats[2].w, quats[3].w]),
        }
    }

    /// glam's `DQuat::mul_vec3`: `v (w² - b·b) + b (2 v·b) + (b × v) 2w`.
    #[inline(always)]
    fn rotate(self, v: V3) -> V3 {
        let w = self.w;
        let b = self.v;
        let b2 = b.dot(b);
        v.scale(w * w - b2)
            .add(b.scale(v.dot(b) * f64x4::splat(2.0)))
            .add(b.cross(v).scale(w * f64x4::splat(2.0)))
    }

    /// glam's `DQuat::mul_quat`, `self * rhs`.
    #[inline(always)]
    fn mul(self, rhs: Q) -> Q {
        let (x0, y0, z0, w0) = (self.v.x, self.v.y, self.v.z, self.w);
        let (x1, y1, z1, w1) = (rhs.v.x, rhs.v.y, rhs.v.z, rhs.w);
        Q {
            v: V3 {
                x: w0 * x1 + x0 * w1 + y0 * z1 - z0 * y1,
                y: w0 * y1 - x0 * z1 + y0 * w1 + z0 * x1,
                z: w0 * z1 + x0 * y1 - y0 * x1 + z0 * w1,
            },
            w: w0 * w1 - x0 * x1 - y0 * y1 - z0 * z1,
        }
    }

    #[inline(always)]
    fn lanes(self) -> [DQuat; 4] {
        let (v, w) = (self.v.lanes(), self.w.to_array());
        let q = |i: usize| DQuat::from_xyzw(v[i].x, v[i].y, v[i].z, w[i]);
        [q(0), q(1), q(2), q(3)]
    }
}

/// The coefficients 1 to 3 (of the first derivative's terms) of each lane's segment: one
/// segment's broadcast when the four lanes share it (dense queries do), else gathered.
#[inline(always)]
fn coefficients<'a>(
    cells: [&Cell<'a>; 4],
    segment: impl Fn(&Cell<'a>) -> &'a [DVec3; 4],
) -> [V3; 3] {
    let first = segment(cells[0]);
    if cells.iter().all(|cell| std::ptr::eq(segment(cell), first)) {
        return [
            V3::splat(first[1]),
            V3::splat(first[2]),
            V3::splat(first[3]),
        ];
    }
    let c = |i: usize| V3::gather(|lane| segment(cells[lane])[i]);
    [c(1), c(2), c(3)]
}

/// The unit tangent at each cell's end, `((c3 3t + c2 2) t + c1) k` normalized by one
/// reciprocal, with its squared length before; and the chord `c1 + c2 (a + b) + c3 (a² + ab
/// + b²)` of each cell, scaled like the tangent.
#[inline(always)]
fn tangents_and_chords(cells: [&Cell; 4], direction_scale: f64) -> (V3, f64x4, V3) {
    let k = f64x4::splat(direction_scale);
    // written out: array `map` is not inlined here
    let t = f64x4::new([cells[0].t, cells[1].t, cells[2].t, cells[3].t]);
    let c = coefficients(cells, |cell| cell.tangent_coeffs);
    let d = V3::derivative(c, t).scale(k);
    let tangent_len2 = d.dot(d);
    let forward = d.scale(f64x4::splat(1.0) / tangent_len2.sqrt());
    // most often each chord lies in its end's own segment: the same coefficients
    let s = if cells
        .iter()
        .all(|cell| std::ptr::eq(cell.chord_coeffs, cell.tangent_coeffs))
    {
        c
    } else {
        coefficients(cells, |cell| cell.chord_coeffs)
    };
    let (a, b) = (
        f64x4::new([cells[0].t0, cells[1].t0, cells[2].t0, cells[3].t0]),
        f64x4::new([cells[0].t1, cells[1].t1, cells[2].t1, cells[3].t1]),
    );
    let v1 = s[0]
        .add(s[1].scale(a + b))
        .add(s[2].scale(a * a + a * b + b * b))
        .scale(k);
    (forward, tangent_len2, v1)
}

/// The double reflection from tangent `t0` along chord `v1` to tangent `forward` as one
/// rotation (the table's `step_rotation`, bit for bit), and whether a lane took none of the
/// rare branches of the lone step: both lengths measurable, `c2 > tiny c1²`, `c1 > 0` and
/// `c1 c2` finite.
#[inline(always)]
fn double_reflection(forward: V3, tangent_len2: f64x4, t0: V3, v1: V3) -> (Q, f64x4) {
    let c1 = v1.dot(v1);
    let v2 = forward
        .sub(t0)
        .scale(c1)
        .add(v1.scale(f64x4::splat(2.0) * v1.dot(t0)));
    let c2 = v2.dot(v2);
    let axis = v1.cross(v2);
    let scale = f64x4::splat(1.0) / (c1 * c2).sqrt();
    let step = Q {
        v: axis.scale(scale),
        w: v1.dot(v2) * scale,
    };
    let usual = measurable(tangent_len2)
        & measurable(c1)
        & c2.simd_gt(f64x4::splat(TINY_SQUARED_LENGTH) * c1 * c1)
        & c1.simd_gt(f64x4::splat(0.0))
        & (c1 * c2).abs().simd_lt(f64x4::splat(f64::INFINITY));
    (step, usual)
}

/// Four lanes' results: each one's unit tangent and rotation, good where its bit of
/// `usual` is set.
#[derive(Debug, Clone, Copy)]
pub(super) struct Lanes {
    pub forward: [DVec3; 4],
    pub rotation: [DQuat; 4],
    /// Bit `i`: lane `i` took none of the rare branches, so its result is the lone query's.
    pub usual: u32,
}

/// Whether squared lengths can be divided by: what the single query asks before it
/// normalizes (`x > tiny` and finite).
#[inline(always)]
fn measurable(len2: f64x4) -> f64x4 {
    len2.simd_gt(f64x4::splat(TINY_SQUARED_LENGTH)) & len2.simd_lt(f64x4::splat(f64::INFINITY))
}

/// The unit tangent and the rotation of each query (`direction_scale`: the curve's
/// [`direction_scale`](crate::UniformCubicBSpline::direction_scale)), bit for bit what
/// the single query makes, except where that takes one of its rare branches (see
/// [`Lanes::usual`]).
#[inline]
pub(super) fn rotations(queries: &[Query; 4], direction_scale: f64) -> Lanes {
    let q = queries;
    let cells = [&q[0].cell, &q[1].cell, &q[2].cell, &q[3].cell];
    let (forward, tangent_len2, v1) = tangents_and_chords(cells, direction_scale);
    // the cell's start: its rotation and tangent
    let q0 = Q::gather(|lane| q[lane].q0);
    let t0 = q0.rotate(V3::splat(DVec3::Z));
    let (step, usual) = double_reflection(forward, tangent_len2, t0, v1);
    Lanes {
        forward: forward.lanes(),
        rotation: step.mul(q0).lanes(),
        usual: usual.to_bitmask(),
    }
}

/// Four consecutive steps of the propagation, cell by cell: each end's unit tangent and
/// the step's rotation (the table's `step_rotation`, bit for bit) from the tangent before it
/// (`tangent_before` for the first, the previous lane's for the others), good where their
/// bits of `usual` are set (see [`Lanes::usual`]).
#[inline]
pub(super) fn grid_steps(cells: &[Cell; 4], tangent_before: DVec3, direction_scale: f64) -> Lanes {
    let lanes = [&cells[0], &cells[1], &cells[2], &cells[3]];
    let (forward, tangent_len2, v1) = tangents_and_chords(lanes, direction_scale);
    // each step starts from the tangent the one before it ends with
    let ends = forward.lanes();
    let t0 = V3::gather(|lane| {
        if lane == 0 {
            tangent_before
        } else {
            ends[lane - 1]
        }
    });
    let (step, usual) = double_reflection(forward, tangent_len2, t0, v1);
    Lanes {
        forward: ends,
        rotation: step.lanes(),
        usual: usual.to_bitmask(),
    }
}
