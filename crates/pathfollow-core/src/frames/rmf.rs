//! Rotation-minimizing frames by the double-reflection method of W. Wang, B. Jüttler,
//! D. Zheng and Y. Liu, "Computation of rotation minimizing frames", ACM Transactions on
//! Graphics 27(1), article 2, 2008, <https://doi.org/10.1145/1330511.1330513>.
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
//! steps per segment), and the frame at `u` is one more double reflection from the grid point
//! below `u` (exact at grid points).
//! The grid is what `rmf` carries along the path ([`Propagation`]): on an open path it is
//! propagated a stretch of segments at a time as far along the path as the queries so far
//! have reached (a picture at one `u` of a 100,000-segment path costs the grid up to about
//! `2u`), always in order from the start, so every frame is the same bits whichever `u`
//! came first.
//!
//! The batch query (`rotations_into` on a stretch) finds the cells of its queries in order
//! and makes their rotations four at a time in SIMD lanes (`rmf_lanes`), with the same
//! operations in the same order as the single query: the same bits. The grid's own
//! propagation computes four steps' geometry at once in the same lanes and chains their
//! rotations in turn; a group with a rare branch goes a step at a time.
//!
//! The first up vector is the world up made normal to the first tangent (see
//! [`initial_up`](super::frenet::initial_up)). On a closed curve the transported frame comes back
//! twisted by some angle `θ` about the tangent; that leftover twist is spread linearly in
//! arc length (the up at arc length `s` is turned by `θ s / L`) so that the loop closes
//! exactly. That needs the whole loop, so a closed path's grid is made whole when `rmf` is
//! prepared.

use std::ops::Range;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::{DQuat, DVec3};

use super::propagation::{Prepared, Propagation, Span, Table};
use super::{Frame, Near, Orientation, Setup, rmf_lanes};
use crate::numerics::{TINY_SQUARED_LENGTH, same_hemisphere};
use crate::path::Path;

/// The largest turn of the tangent, in radians, between two grid points.
pub(super) const MAX_TURN_PER_STEP: f64 = 0.05;
/// The fewest grid steps per segment.
pub(super) const MIN_STEPS_PER_SEGMENT: usize = 8;
/// The most grid steps per segment (reached only at cusps).
const MAX_STEPS_PER_SEGMENT: usize = 4096;
/// Intervals per segment over which the tangent's turn is measured.
const TURN_PROBES: usize = 8;

/// Queries the batch query makes at once (the lanes of [`rmf_lanes`]).
const LANES: usize = 4;

/// The rotation-minimizing frame's propagation: double-reflection steps on a grid from the
/// first frame.
#[derive(Debug, Clone)]
pub(super) struct Rmf {
    /// Where the propagation starts: `u = 0` with the first up.
    start: GridPoint,
    /// The largest turn of the tangent per grid step, radians.
    max_turn: f64,
}

/// Where the propagation stands at a grid point: what the next step starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct GridPoint {
    u: f64,
    /// The unit tangent the step starts from (the last one the curve had, where it has none).
    tangent: DVec3,
    /// The frame as a rotation, sign continuous along the grid.
    rotation: DQuat,
}

/// The grid over a run of segments, stored lean (40 bytes per grid point) because queries
/// stream through it: the grid point's position is recomputed from the curve and its
/// tangent and up are read off its rotation.
#[derive(Debug, Clone)]
pub(super) struct RmfStretch {
    /// The stretch's first segment (0-based).
    first_segment: usize,
    /// Grid parameters, increasing, from the start of the stretch's first segment to the
    /// end of its last (the first is the previous stretch's last).
    grid_u: Vec<f64>,
    /// The frame at each grid point as a rotation, sign continuous along the grid.
    rotation: Vec<DQuat>,
    /// Closing-twist correction at each grid point, radians; empty on open curves.
    twist: Vec<f64>,
    /// Index of the grid point at the start of each of the stretch's segments, and of the
    /// last.
    segment_start: Vec<usize>,
    /// Where the propagation stands at the stretch's end.
    end: GridPoint,
    /// The cell of the last query: increasing queries walk on from it.
    hint: Hint,
}

/// The cell of the last query: a hint only (any value gives the same answers), kept in an
/// atomic so that one table can serve several threads (relaxed loads and stores: plain
/// moves on common hardware).
#[derive(Debug, Default)]
struct Hint(AtomicUsize);

impl Clone for Hint {
    fn clone(&self) -> Self {
        Hint(AtomicUsize::new(self.get()))
    }
}

impl Hint {
    fn get(&self) -> usize {
        self.0.load(Ordering::Relaxed)
    }

    fn set(&self, j: usize) {
        self.0.store(j, Ordering::Relaxed);
    }
}

/// The rotation of one double-reflection step, as a unit quaternion.
///
/// Reflecting in the plane with normal `v1` (the chord) and then in the plane with normal
/// `v2 = t1 - tL` (`tL` the first reflection of `t0`) is the rotation by the quaternion
/// `n2 n1 = (n2 × n1, -n2·n1)` of the unit normals; this returns its negative,
/// `(v1 × v2, v1·v2) / (|v1| |v2|)`, the same rotation, whose `w` is near `+1` for small
/// steps. The rotation takes `t0` onto `t1`, and carries the up vector exactly as the two
/// reflections do. `v1` need not be a unit vector.
///
/// `None` where the second mirror is undefined: the tangent turns right round (`t1 = -tL`),
/// at a cusp.
#[inline]
fn step_rotation(v1: DVec3, t0: DVec3, t1: DVec3) -> Option<DQuat> {
    // v2 scaled by c1 = |v1|², which the normalization below divides out again: this keeps
    // the division of the reflection formula off the critical path
    let c1 = v1.length_squared();
    let v2 = (t1 - t0) * c1 + v1 * (2.0 * v1.dot(t0));
    let c2 = v2.length_squared();
    if !(c2 > TINY_SQUARED_LENGTH * c1 * c1 && c1 > 0.0 && (c1 * c2).is_finite()) {
        return None;
    }
    let axis = v1.cross(v2);
    let q = DQuat::from_xyzw(axis.x, axis.y, axis.z, v1.dot(v2));
    Some(q * (1.0 / (c1 * c2).sqrt()))
}

/// `q` brought back to unit length by one Newton step for `1/|q|`, `q (3 - |q|²) / 2`:
/// exact to rounding for the nearly unit products of unit quaternions, and without the
/// square root and division of a normalization on the grid's loop-carried chain.
#[inline]
fn renormalize(q: DQuat) -> DQuat {
    q * (1.5 - 0.5 * q.length_squared())
}

/// The chord direction of the cell from `u0` to `u` (both in segment `seg`, 0-based), from
/// the curve's secant (any length, scaled by the direction scale); the tangent `t0` where
/// the curve stands still.
#[inline]
fn chord(path: &Path, seg: usize, u0: f64, u: f64, t0: DVec3) -> DVec3 {
    let base = seg as f64;
    let s = path.curve().secant(seg, u0 - base, u - base) * path.curve().direction_scale();
    let len2 = s.length_squared();
    if len2 > TINY_SQUARED_LENGTH && len2.is_finite() {
        s
    } else {
        t0
    }
}

/// One step of the propagation in segment `seg` (0-based), from `(u0, t0, q)` (parameter,
/// unit tangent, rotation) to `u`: the tangent and rotation at `u`, before the sign is made
/// continuous. What four steps in lanes ([`rmf_lanes::grid_steps`]) give where they take no
/// rare branch.
fn lone_step(path: &Path, seg: usize, (u0, t0, q): (f64, DVec3, DQuat), u: f64) -> (DVec3, DQuat) {
    let t1 = path.curve().unit_tangent(u).unwrap_or(t0);
    let v1 = chord(path, seg, u0, u, t0);
    let q = match step_rotation(v1, t0, t1) {
        Some(step) => renormalize(step * q),
        None => Frame {
            forward: t1,
            up: carried_up_at_cusp(v1, q * DVec3::Y, t1),
        }
        .rotation(),
    };
    (t1, q)
}

/// The up vector carried by the explicit reflections, where [`step_rotation`] has none:
/// only the first mirror, then made normal to `t1`.
fn carried_up_at_cusp(v1: DVec3, r0: DVec3, t1: DVec3) -> DVec3 {
    let rl = r0 - v1 * (2.0 * v1.dot(r0) / v1.length_squared());
    (rl - t1 * t1.dot(rl)).normalize_or(r0)
}

/// `rmf` prepared on a path: a closed path's grid made whole, with its closing twist.
pub(super) fn prepare(setup: &Setup<'_>) -> Arc<dyn Prepared> {
    Arc::new(table(setup, MAX_TURN_PER_STEP))
}

/// The table of `rmf` on a path with at most `max_turn` radians of the tangent's turn per
/// grid step (closed: made whole, with the closing twist).
fn table(setup: &Setup<'_>, max_turn: f64) -> Table<Rmf> {
    let path = setup.path;
    let tangent = path.curve().unit_tangent(0.0).unwrap_or(DVec3::Z);
    let rotation = Frame {
        forward: tangent,
        up: super::frenet::initial_up(setup.path, setup.world_up),
    }
    .rotation();
    let rmf = Rmf {
        start: GridPoint {
            u: 0.0,
            tangent,
            rotation,
        },
        max_turn,
    };
    let mut table = Table::new(path, rmf, setup.first_stretch_shift);
    if path.curve().is_closed() {
        close_loop(&mut table);
    }
    table
}

/// Spreads the leftover twist of a closed loop linearly in arc length: propagates the whole
/// grid, then turns every grid rotation about its tangent and keeps the angle at each grid
/// point.
fn close_loop(table: &mut Table<Rmf>) {
    table.make_whole();
    let path = table.path().clone();
    let first = table.propagation().start.rotation;
    let last = table
        .stretches_mut()
        .last()
        .expect("a whole table has stretches")
        .end
        .rotation;
    // signed angle from the transported up back to the starting up, about the tangent
    let t = first * DVec3::Z;
    let (r0, r_end) = (first * DVec3::Y, last * DVec3::Y);
    let r_end = (r_end - t * t.dot(r_end)).normalize_or(r0);
    let theta = r_end.cross(r0).dot(t).atan2(r_end.dot(r0));
    let length = path.length();
    let stretches = table.stretches_mut();
    if length <= 0.0 || theta == 0.0 {
        for stretch in stretches {
            stretch.twist = vec![0.0; stretch.grid_u.len()];
        }
        return;
    }
    let stretches: Vec<&mut RmfStretch> = stretches.collect();
    let lengths = path.lengths_at_sorted(stretches.iter().flat_map(|c| c.grid_u.iter().copied()));
    let mut lengths = lengths.into_iter();
    for stretch in stretches {
        stretch.twist = stretch
            .rotation
            .iter_mut()
            .zip(lengths.by_ref())
            .map(|(q, s)| {
                let angle = theta * s / length;
                *q = (DQuat::from_axis_angle(*q * DVec3::Z, angle) * *q).normalize();
                angle
            })
            .collect();
    }
}

/// `rmf`'s orientation from its rotation at a place where the curve's unit tangent is
/// `tangent`: the frame's nose is the tangent (`+Z` and a fallback where there is none),
/// its up the rotation's.
#[inline(always)]
fn orientation(tangent: Option<DVec3>, rotation: DQuat) -> Orientation {
    Orientation {
        rotation,
        frame: Frame {
            forward: tangent.unwrap_or(DVec3::Z),
            up: rotation * DVec3::Y,
        },
        fallback: tangent.is_none(),
    }
}

impl Propagation for Rmf {
    type Stretch = RmfStretch;
    type State = GridPoint;

    fn start(&self) -> GridPoint {
        self.start
    }

    fn propagate(&self, path: &Path, segments: Range<usize>, from: GridPoint) -> RmfStretch {
        RmfStretch::propagate(path, segments, from, self.max_turn)
    }

    fn end(stretch: &RmfStretch) -> GridPoint {
        stretch.end
    }

    /// One double-reflection step from the grid point below `u`, as a quaternion
    /// ([`step_rotation`]) applied to the grid point's rotation.
    #[inline]
    fn closing_twist(last: &RmfStretch) -> Option<f64> {
        last.twist.last().copied()
    }

    fn orientation(&self, path: &Path, stretch: &RmfStretch, u: f64) -> Orientation {
        let tangent = path.curve().unit_tangent(u);
        let forward = tangent.unwrap_or(DVec3::Z);
        let rotation = stretch.rotation_in_cell(path, u, forward, stretch.cell(u));
        orientation(tangent, rotation)
    }

    /// The cell of each query found by walking on from the last one while `u` increases
    /// (else by a search), its rotation prefetched, and the tangent evaluated in the cell's
    /// segment without locating `u` again; four queries at a time in lanes.
    fn rotations_into(
        &self,
        path: &Path,
        stretch: &RmfStretch,
        span: Span,
        us: &[f64],
        out: &mut Vec<DQuat>,
    ) -> usize {
        out.reserve(us.len());
        // the cells and parameters of the queries located so far that wait for three more
        let mut group = [(0, 0.0); LANES];
        let mut waiting = 0;
        let mut j = usize::MAX;
        let answered = span.each(path, us, |u| {
            j = if j != usize::MAX && stretch.grid_u[j] <= u {
                walk_forward(&stretch.grid_u, j, u)
            } else {
                stretch.search(u)
            };
            // its group's arithmetic comes after three more are located
            prefetch(&stretch.rotation[j]);
            group[waiting] = (j, u);
            waiting += 1;
            if waiting == LANES {
                stretch.rotations_of_group(path, &group, out);
                waiting = 0;
            }
        });
        stretch.rotations_of_group(path, &group[..waiting], out);
        answered
    }

    fn orientations_into(
        &self,
        path: &Path,
        stretch: &RmfStretch,
        span: Span,
        us: &[f64],
        out: &mut Vec<Orientation>,
    ) -> usize {
        let mut rotations = Vec::with_capacity(us.len());
        let answered = self.rotations_into(path, stretch, span, us, &mut rotations);
        let curve = path.curve();
        out.extend(
            us.iter()
                .zip(rotations)
                .map(|(&u, rotation)| orientation(curve.unit_tangent(curve.clamp_u(u)), rotation)),
        );
        answered
    }

    /// Where the curve has no tangent: told without the grid.
    fn falls_back(&self, path: &Path, u: f64, _: impl FnOnce() -> Orientation) -> bool {
        path.curve().unit_tangent(u).is_none()
    }
}

/// The last cell `k >= j` of the increasing `grid` whose start is at most `u` (cells are
/// `[grid[k], grid[k + 1]]`, the last `grid.len() - 2`): the grid points ahead are counted
/// eight at a time, without a branch on each, as queries a few cells apart need.
#[inline]
fn walk_forward(grid: &[f64], mut j: usize, u: f64) -> usize {
    const AHEAD: usize = 8;
    let last = grid.len() - 2;
    while let Some(ahead) = grid.get(j + 1..j + 1 + AHEAD) {
        let ahead: &[f64; AHEAD] = ahead.try_into().expect("AHEAD grid points");
        // the points passed are a prefix (the grid increases): its length is the first zero
        // bit of the comparisons' mask
        let passed_mask = ahead
            .iter()
            .enumerate()
            .fold(0u32, |mask, (i, &g)| mask | (u32::from(g <= u) << i));
        let passed = (!passed_mask).trailing_zeros() as usize;
        j += passed;
        if passed < AHEAD {
            return j.min(last);
        }
    }
    while j < last && grid[j + 1] <= u {
        j += 1;
    }
    j.min(last)
}

/// Asks for the cache line of `value` ahead of its use: on long paths the grid's rotations
/// come from memory, and a query's would otherwise be waited for (a hint only, which changes
/// no result; nothing on targets without the instruction). Worth 5-9% to the batch query.
#[inline(always)]
fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch reads nothing and cannot fault, whatever the address; it needs SSE,
    // which every x86_64 processor has
    unsafe {
        use core::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        _mm_prefetch::<_MM_HINT_T0>(std::ptr::from_ref(value).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}

impl RmfStretch {
    /// Propagates the frames over `segments`, from `start` (at the first segment's start).
    fn propagate(path: &Path, segments: Range<usize>, start: GridPoint, max_turn: f64) -> Self {
        let curve = path.curve();
        let count = segments.len();
        let mut grid_u = Vec::with_capacity(count * 48 + 1);
        let mut rotation = Vec::with_capacity(grid_u.capacity());
        let mut segment_start = Vec::with_capacity(count + 1);
        let GridPoint {
            u: mut u0,
            tangent: mut t0,
            rotation: mut q,
        } = start;
        grid_u.push(u0);
        rotation.push(q);
        let mut cell_ends = Vec::with_capacity(MAX_STEPS_PER_SEGMENT);
        let first_segment = segments.start;
        let last_segment = curve.segment_count() - 1;
        let scale = curve.direction_scale();
        for seg in segments {
            segment_start.push(grid_u.len() - 1);
            segment_grid(path, seg as f64, max_turn, &mut cell_ends);
            let base = seg as f64;
            let mut k = 0;
            while k < cell_ends.len() {
                // four steps' geometry at once in lanes, then their rotations in turn; a
                // group with a rare branch goes a step at a time until it has passed
                if let Some(group) = cell_ends.get(k..k + LANES) {
                    let cell = |i: usize| {
                        let u = group[i];
                        let start = if i == 0 { u0 } else { group[i - 1] };
                        // the segment and local t that locating u gives
                        let index = (u as usize).min(last_segment);
                        rmf_lanes::Cell {
                            tangent_coeffs: curve.segment_coeffs(index),
                            t: u - index as f64,
                            chord_coeffs: curve.segment_coeffs(seg),
                            t0: start - base,
                            t1: u - base,
                        }
                    };
                    let cells = [cell(0), cell(1), cell(2), cell(3)];
                    let lanes = rmf_lanes::grid_steps(&cells, t0, scale);
                    if lanes.usual == 0b1111 {
                        // the loop-carried chain is the product alone: its sign is chosen
                        // beside it, as `same_hemisphere` of `q` chooses it. A product with
                        // `-q` is exactly the negated product, and the test of the sign sees
                        // both signs alike, so `sign * chain` has the bits of
                        // `same_hemisphere(renormalize(step * q), q)`
                        let (mut chain, mut sign) = (q, 1.0f64);
                        for ((&u, step), forward) in
                            group.iter().zip(lanes.rotation).zip(lanes.forward)
                        {
                            let next = renormalize(step * chain);
                            sign *= 1f64.copysign(chain.dot(next));
                            chain = next;
                            (u0, t0) = (u, forward);
                            grid_u.push(u);
                            rotation.push(chain * sign);
                        }
                        q = chain * sign;
                        k += LANES;
                        continue;
                    }
                }
                let u = cell_ends[k];
                k += 1;
                let t1;
                (t1, q) = lone_step(path, seg, (u0, t0, q), u);
                // keep the sign continuous along the grid
                q = same_hemisphere(q, *rotation.last().expect("grid has a start"));
                (u0, t0) = (u, t1);
                grid_u.push(u);
                rotation.push(q);
            }
        }
        segment_start.push(grid_u.len() - 1);
        Self {
            first_segment,
            grid_u,
            rotation,
            twist: Vec::new(),
            segment_start,
            end: GridPoint {
                u: u0,
                tangent: t0,
                rotation: q,
            },
            hint: Hint::default(),
        }
    }

    /// The rotations of up to four located queries (cell, `u`), appended to `out`: four at
    /// once in lanes ([`rmf_lanes`]), and each that needs a rare branch (or a group of
    /// fewer) the way a lone query goes, with the same bits.
    fn rotations_of_group(&self, path: &Path, group: &[(usize, f64)], out: &mut Vec<DQuat>) {
        let curve = path.curve();
        let last_segment = curve.segment_count() - 1;
        // the segment and local t that locating u gives (u lies in the cell's segment)
        let lone = |&(j, u): &(usize, f64)| {
            let segment = (u as usize).min(last_segment);
            let forward = curve
                .unit_tangent_at(segment, u - segment as f64, u)
                .unwrap_or(DVec3::Z);
            self.rotation_in_cell(path, u, forward, j)
        };
        let Ok(group) = <&[_; LANES]>::try_from(group) else {
            out.extend(group.iter().map(lone));
            return;
        };
        let query = |i: usize| {
            let (j, u) = group[i];
            let u0 = self.grid_u[j];
            let segment = (u as usize).min(last_segment);
            let base = (u0 as usize).min(last_segment);
            rmf_lanes::Query {
                cell: rmf_lanes::Cell {
                    tangent_coeffs: curve.segment_coeffs(segment),
                    t: u - segment as f64,
                    chord_coeffs: curve.segment_coeffs(base),
                    t0: u0 - base as f64,
                    t1: u - base as f64,
                },
                q0: self.rotation[j],
            }
        };
        // written out: array `map` is not inlined here
        let queries = [query(0), query(1), query(2), query(3)];
        let lanes = rmf_lanes::rotations(&queries, curve.direction_scale());
        if lanes.usual == 0b1111 && self.twist.is_empty() {
            out.extend_from_slice(&lanes.rotation);
            return;
        }
        for (i, query) in group.iter().enumerate() {
            out.push(if lanes.usual & (1 << i) != 0 {
                let (j, u) = *query;
                self.twisted(u, lanes.forward[i], j, lanes.rotation[i])
            } else {
                lone(query)
            });
        }
    }

    /// The grid cell `[u_j, u_{j+1}]` holding `u` (in the stretch): a few steps on from the
    /// last query's cell when queries increase, else a search among the cells of `u`'s
    /// segment.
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
        let j = self.search(u);
        self.hint.set(j);
        j
    }

    /// The cell holding `u` (in the stretch) among the cells of `u`'s segment: the last grid
    /// point at or before `u` there (the first where there is none), found from a guess
    /// that takes the segment's points as evenly spread, then stepped to, so that a query
    /// far from the last touches few cache lines.
    fn search(&self, u: f64) -> usize {
        let us = &self.grid_u;
        let last = us.len() - 2;
        let segments = self.segment_start.len() - 1;
        let seg = (u.max(0.0) as usize)
            .saturating_sub(self.first_segment)
            .min(segments - 1);
        let (lo, hi) = (self.segment_start[seg], self.segment_start[seg + 1]);
        let (a, b) = (us[lo], us[hi]);
        let share = if b > a { (u - a) / (b - a) } else { 0.0 };
        let guess = lo + ((share.clamp(0.0, 1.0) * (hi - lo) as f64) as usize);
        let mut j = guess.clamp(lo, (hi - 1).max(lo));
        while j > lo && us[j] > u {
            j -= 1;
        }
        while j + 1 < hi && us[j + 1] <= u {
            j += 1;
        }
        j.min(last)
    }

    /// The rotation at `u` in grid cell `j` (the one holding `u`).
    #[inline]
    fn rotation_in_cell(&self, path: &Path, u: f64, forward: DVec3, j: usize) -> DQuat {
        let curve = path.curve();
        let u0 = self.grid_u[j];
        let q0 = self.rotation[j];
        let t0 = q0 * DVec3::Z;
        let seg = (u0 as usize).min(curve.segment_count() - 1);
        let v1 = chord(path, seg, u0, u, t0);
        let rotation = match step_rotation(v1, t0, forward) {
            Some(step) => step * q0,
            None => Frame {
                forward,
                up: carried_up_at_cusp(v1, q0 * DVec3::Y, forward),
            }
            .rotation(),
        };
        self.twisted(u, forward, j, rotation)
    }

    /// `rotation` (at `u` in cell `j`, tangent `forward`) with the closing twist of a
    /// closed loop spread over the cell; unchanged on an open curve.
    #[inline(always)]
    fn twisted(&self, u: f64, forward: DVec3, j: usize, rotation: DQuat) -> DQuat {
        if self.twist.is_empty() {
            return rotation;
        }
        let u0 = self.grid_u[j];
        let (w0, w1) = (self.twist[j], self.twist[j + 1]);
        let f = ((u - u0) / (self.grid_u[j + 1] - u0)).clamp(0.0, 1.0);
        DQuat::from_axis_angle(forward, f * (w1 - w0)) * rotation
    }
}

/// The grid parameters in `(start, start + 1]`: the segment is cut into [`TURN_PROBES`]
/// intervals, and each interval into as many equal steps as keep the tangent's turn per step
/// below `max_turn` (at least one; [`MIN_STEPS_PER_SEGMENT`] for the whole segment).
fn segment_grid(path: &Path, start: f64, max_turn: f64, out: &mut Vec<f64>) {
    let curve = path.curve();
    let probe = |i: usize| start + i as f64 / TURN_PROBES as f64;
    let mut previous = curve.unit_tangent(start);
    out.clear();
    let min_per_interval = MIN_STEPS_PER_SEGMENT.div_ceil(TURN_PROBES);
    let max_per_interval = MAX_STEPS_PER_SEGMENT / TURN_PROBES;
    for i in 0..TURN_PROBES {
        let next = curve.unit_tangent(probe(i + 1));
        let turn = match (previous, next) {
            (Some(a), Some(b)) => turn_angle(a, b),
            _ => 0.0,
        };
        previous = next;
        let needed = turn / max_turn;
        let steps = ((needed as usize) + usize::from(needed.fract() > 0.0))
            .clamp(min_per_interval, max_per_interval);
        let (a, b) = (probe(i), probe(i + 1));
        out.extend((1..=steps).map(|k| {
            if k == steps {
                b
            } else {
                a + (b - a) * k as f64 / steps as f64
            }
        }));
    }
}

/// The angle between unit vectors for step counting: from the chord `c = |a - b|` as
/// `2 asin(c/2) ≈ c (1 + c²/24)` (good to 3e-4 rad below 0.5), exactly beyond.
#[inline]
fn turn_angle(a: DVec3, b: DVec3) -> f64 {
    let c = (a - b).length();
    if c < 0.5 {
        c * (1.0 + c * c / 24.0)
    } else {
        crate::numerics::angle_between_vectors(a, b)
    }
}

/// rmf's nearness to breaking: none (0); on a closed loop its closing twist is spread along
/// the loop instead.
pub(super) fn danger(near: &Near<'_>) -> f64 {
    let _ = near;
    0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::spiral;
    use crate::curve::UniformCubicBSpline;
    use crate::frames::FrameOptions;
    use crate::frames::stretches::FIRST_STRETCH_SHIFT;

    /// The table of `rmf` on `path` with the default options.
    fn table_on(path: &Path, max_turn: f64, first_stretch_shift: u32) -> Table<Rmf> {
        let options = FrameOptions::default();
        table(&Setup::new(path, &options, first_stretch_shift), max_turn)
    }

    /// The grid points of the whole table (each stretch after the first repeats the last
    /// grid point of the one before).
    fn grid_len(table: &Table<Rmf>) -> usize {
        table.make_whole();
        let points: usize = table.made().map(|c| c.grid_u.len()).sum();
        points - (table.len() - 1)
    }

    /// The closing twist at the end of a closed loop's table.
    fn final_twist(table: &Table<Rmf>) -> f64 {
        let last = table.made().last();
        last.and_then(|c| c.twist.last().copied()).unwrap_or(0.0)
    }

    #[test]
    fn walking_forward_finds_the_cell_a_step_at_a_time_finds() {
        // grids of 2 to 40 points with steps of varied sizes, u's from before the start of
        // the cell to past the end of the grid
        for n in 2..40usize {
            let grid: Vec<f64> = (0..n).map(|i| (i * i) as f64 * 0.25 + i as f64).collect();
            let last = n - 2;
            for j in 0..=last {
                for k in 0..=(4 * n) {
                    let u = grid[j] + k as f64 * 0.37;
                    let mut expected = j;
                    while expected < last && grid[expected + 1] <= u {
                        expected += 1;
                    }
                    assert_eq!(walk_forward(&grid, j, u), expected, "n {n}, j {j}, u {u}");
                }
                // exactly on grid points
                for (i, &u) in grid.iter().enumerate().skip(j) {
                    assert_eq!(
                        walk_forward(&grid, j, u),
                        i.min(last),
                        "n {n}, j {j}, u {u}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_guessed_search_and_the_hint_find_the_bisected_cell() {
        let points = crate::builtin::random_walk(80, 0x7f4a_7c15, 1.0);
        let path = Path::new(crate::UniformCubicBSpline::new(points, false).unwrap());
        let table = table_on(&path, MAX_TURN_PER_STEP, 10);
        table.make_whole();
        let stretch = table.made().next().expect("one stretch");
        let us = &stretch.grid_u;
        let bisected = |u: f64| {
            let segments = stretch.segment_start.len() - 1;
            let seg = (u.max(0.0) as usize).min(segments - 1);
            let (lo, hi) = (stretch.segment_start[seg], stretch.segment_start[seg + 1]);
            (lo + us[lo..hi].partition_point(|&x| x <= u).saturating_sub(1)).min(us.len() - 2)
        };
        // grid points themselves, the points just either side, and scattered u, in a
        // random order (the hint jumps) and in increasing order (the hint walks)
        let mut queries: Vec<f64> = us
            .iter()
            .flat_map(|&x| [x, x - 1e-12, x + 1e-12])
            .chain((0..5000).map(|i| path.u_max() * f64::from(i) / 5000.0))
            .map(|u| u.clamp(0.0, path.u_max()))
            .collect();
        let mut seed = 0x9e37_79b9_u64;
        for i in (1..queries.len()).rev() {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            queries.swap(i, (seed % (i as u64 + 1)) as usize);
        }
        for &u in &queries {
            assert_eq!(stretch.search(u), bisected(u), "u {u}");
            assert_eq!(stretch.cell(u), bisected(u), "u {u}");
        }
        queries.sort_by(f64::total_cmp);
        for &u in &queries {
            assert_eq!(stretch.cell(u), bisected(u), "u {u}");
        }
    }

    #[test]
    fn steps_in_lanes_are_the_steps_one_at_a_time() {
        // a winding path, one that stops (cusps, a stretch standing still: the rare
        // branches), and a straight line
        // a path that turns every way, points a unit or so apart
        let walk: Vec<DVec3> = (0..60)
            .map(|i| {
                let x = f64::from(i);
                DVec3::new((1.3 * x).sin() + 0.2 * x, (0.7 * x).cos(), (2.1 * x).sin())
            })
            .collect();
        // three equal points: a cusp at a knot (so at the end of some group of four
        // steps); four: a segment that stands still
        let mut stops: Vec<DVec3> = walk[..30].iter().flat_map(|&p| [p, p, p]).collect();
        stops.splice(10..10, [stops[10]; 2]);
        let line: Vec<DVec3> = (0..8).map(|i| DVec3::X * i as f64).collect();
        for (name, points) in [("walk", walk), ("stops", stops), ("line", line)] {
            let path = Path::new(UniformCubicBSpline::new(points, false).unwrap());
            let start = table_on(&path, MAX_TURN_PER_STEP, FIRST_STRETCH_SHIFT)
                .propagation()
                .start;
            let segments = 0..path.curve().segment_count();
            let stretch = RmfStretch::propagate(&path, segments.clone(), start, MAX_TURN_PER_STEP);
            // the same grid, a lone step at a time
            let (mut u0, mut t0, mut q) = (start.u, start.tangent, start.rotation);
            let mut rotations = vec![q];
            let mut cell_ends = Vec::new();
            for seg in segments {
                segment_grid(&path, seg as f64, MAX_TURN_PER_STEP, &mut cell_ends);
                for &u in &cell_ends {
                    let (t1, q1) = lone_step(&path, seg, (u0, t0, q), u);
                    q = same_hemisphere(q1, q);
                    (u0, t0) = (u, t1);
                    rotations.push(q);
                }
            }
            let bits = |r: &[DQuat]| {
                r.iter()
                    .map(|q| q.to_array().map(f64::to_bits))
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&stretch.rotation), bits(&rotations), "{name}");
            assert_eq!(
                stretch.end.tangent.to_array().map(f64::to_bits),
                t0.to_array().map(f64::to_bits),
                "{name}"
            );
        }
    }

    fn max_up_difference(path: &Path, a: &Table<Rmf>, b: &Table<Rmf>) -> f64 {
        (0..=900)
            .map(|i| {
                let u = path.u_max() * i as f64 / 900.0;
                let (fa, fb) = (a.at(u).frame, b.at(u).frame);
                crate::numerics::angle_between_vectors(fa.up, fb.up)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn a_table_made_in_stretches_has_the_whole_grid_and_closing_twist() {
        // (that their frames have the same bits is the orienters' test, in `frames`)
        for closed in [false, true] {
            let points = crate::builtin::random_walk(700, 0x2545_f491_4f6c_dd1d, 1.0);
            let path = Path::new(UniformCubicBSpline::new(points, closed).unwrap());
            let whole = table_on(&path, MAX_TURN_PER_STEP, 10);
            // stretches of 16, 16, 32, 64, 128, 256, 512 segments
            let stretched = table_on(&path, MAX_TURN_PER_STEP, 4);
            assert_eq!((whole.len(), stretched.len()), (1, 7));
            assert_eq!(grid_len(&whole), grid_len(&stretched));
            assert_eq!(
                final_twist(&whole).to_bits(),
                final_twist(&stretched).to_bits()
            );
            assert_eq!(final_twist(&whole) == 0.0, !closed);
        }
    }

    #[test]
    fn grid_is_converged() {
        let path = Path::new(spiral());
        let coarse = table_on(&path, MAX_TURN_PER_STEP, FIRST_STRETCH_SHIFT);
        let fine = table_on(&path, MAX_TURN_PER_STEP / 16.0, FIRST_STRETCH_SHIFT);
        assert!(grid_len(&fine) > grid_len(&coarse) * 8);
        let diff = max_up_difference(&path, &coarse, &fine);
        assert!(
            diff < 1e-7,
            "refining the grid moved the frame by {diff} rad"
        );
    }

    #[test]
    fn the_orienter_tells_a_closed_loops_closing_twist() {
        let points: Vec<DVec3> = (0..7)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 7.0;
                DVec3::new(a.cos() * 3.0, (2.0 * a).sin(), a.sin() * 3.0)
            })
            .collect();
        let closed = Path::new(crate::UniformCubicBSpline::new(points.clone(), true).unwrap());
        let options = FrameOptions::default();
        let rmf = crate::Orienter::new(&closed, crate::Method::Rmf, &options);
        let twist = rmf.closing_twist().expect("a closed loop's rmf has one");
        let table = table_on(
            &closed,
            MAX_TURN_PER_STEP,
            crate::frames::stretches::FIRST_STRETCH_SHIFT,
        );
        assert_eq!(twist.to_bits(), final_twist(&table).to_bits());
        let open = Path::new(crate::UniformCubicBSpline::new(points, false).unwrap());
        assert_eq!(
            crate::Orienter::new(&open, crate::Method::Rmf, &options).closing_twist(),
            None
        );
        assert_eq!(
            crate::Orienter::new(&closed, crate::Method::Frenet, &options).closing_twist(),
            None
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
        let table = table_on(&path, MAX_TURN_PER_STEP, FIRST_STRETCH_SHIFT);
        for i in 0..=100 {
            let u = path.u_max() * i as f64 / 100.0;
            let Orientation {
                frame: f,
                rotation: q,
                ..
            } = table.at(u);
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
        let table = table_on(&path, MAX_TURN_PER_STEP, FIRST_STRETCH_SHIFT);
        let start = table.at(0.0).frame;
        let end = table.at(path.u_max()).frame;
        assert!(
            start.up.abs_diff_eq(end.up, 1e-12),
            "{} vs {}",
            start.up,
            end.up
        );
        assert!(final_twist(&table).abs() > 1e-3, "test loop should twist");
    }
}
