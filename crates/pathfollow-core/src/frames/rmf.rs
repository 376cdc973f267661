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
//! steps a segment), and the frame at `u` is one more double reflection from the grid point
//! below `u` (exact at grid points).
//! On an open path the grid is propagated in chunks of segments as far along the path as the
//! queries so far have reached (a picture at one `u` of a 100,000-segment path costs the grid
//! up to `u`), always in order from the start, so every frame is the same bits whichever `u`
//! came first.
//!
//! The batch query ([`RmfTable::rotations_into`]) finds the cells of its queries in order and
//! makes their rotations four at a time in SIMD lanes (`rmf_lanes`), with the same
//! operations in the same order as the single query: the same bits.
//!
//! The first up vector is the world up made normal to the first tangent (see
//! [`initial_up`](super::initial_up)). On a closed curve the transported frame comes back
//! twisted by some angle `θ` about the tangent; that leftover twist is spread linearly in
//! arc length (the up at arc length `s` is turned by `θ s / L`) so that the loop closes
//! exactly.

use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::{DQuat, DVec3};

use super::chunks::{Chunks, WALK_SEGMENTS};
use super::{Frame, rmf_lanes};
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

/// The propagated frames of one path, in chunks ([`Chunks`]) made when first needed and
/// always in order along the path: chunk `k` starts from the state chunk `k - 1` ended in,
/// so every frame is the same, bit for bit, whichever `u` was asked for first (and the same
/// as propagating the whole path in one go). A closed path needs its whole loop at once,
/// for the closing twist.
#[derive(Debug, Clone)]
pub(crate) struct RmfTable {
    /// Where the propagation starts: `u = 0` with the first up.
    start: Carry,
    /// The largest turn of the tangent per grid step, radians.
    max_turn: f64,
    segment_count: usize,
    chunks: Chunks<Chunk>,
}

/// A query of the batch query, located: its chunk, cell `j` there, and its `u`.
#[derive(Debug, Clone, Copy)]
struct Located<'a> {
    chunk: &'a Chunk,
    j: usize,
    u: f64,
}

/// Where the propagation stands at a grid point: what the next step starts from.
#[derive(Debug, Clone, Copy)]
struct Carry {
    u: f64,
    /// The unit tangent the step starts from (the last one the curve had, where it has none).
    tangent: DVec3,
    /// The frame as a rotation, sign continuous along the grid.
    rotation: DQuat,
}

/// The grid of one chunk, stored lean (40 bytes a grid point) because queries stream through
/// it: the grid point's position is recomputed from the curve and its tangent and up are
/// read off its rotation.
#[derive(Debug, Clone)]
struct Chunk {
    /// The chunk's first segment (0-based).
    first_segment: usize,
    /// Grid parameters, increasing, from the start of the chunk's first segment to the end
    /// of its last (the first is the previous chunk's last).
    grid_u: Vec<f64>,
    /// The frame at each grid point as a rotation, sign continuous along the grid.
    rotation: Vec<DQuat>,
    /// Closing-twist correction at each grid point, radians; empty on open curves.
    twist: Vec<f64>,
    /// Index of the grid point at the start of each of the chunk's segments, and of the last.
    segment_start: Vec<usize>,
    /// Where the propagation stands at the chunk's end.
    end: Carry,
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

impl RmfTable {
    pub(crate) fn new(path: &Path, world_up: DVec3) -> Self {
        Self::with_turn_limit(path, world_up, MAX_TURN_PER_STEP)
    }

    pub(crate) fn with_turn_limit(path: &Path, world_up: DVec3, max_turn: f64) -> Self {
        Self::with_chunks(path, world_up, max_turn, super::chunks::CHUNK_SHIFT)
    }

    /// A table whose first chunk holds `2^chunk_shift` segments.
    fn with_chunks(path: &Path, world_up: DVec3, max_turn: f64, chunk_shift: u32) -> Self {
        let curve = path.curve();
        let tangent = curve.unit_tangent(0.0).unwrap_or(DVec3::Z);
        let rotation = Frame {
            forward: tangent,
            up: super::initial_up(path, world_up),
        }
        .rotation();
        let segment_count = curve.segment_count();
        let mut table = Self {
            start: Carry {
                u: 0.0,
                tangent,
                rotation,
            },
            max_turn,
            segment_count,
            chunks: Chunks::new(segment_count, chunk_shift),
        };
        if curve.is_closed() {
            table.close_loop(path);
        }
        table
    }

    /// The chunk holding the segment of `u`.
    #[inline]
    fn chunk_index(&self, u: f64) -> usize {
        self.chunks.index_of(u)
    }

    /// Chunk `k`, propagated first (with every chunk before it not yet made) if need be.
    #[inline]
    fn chunk(&self, path: &Path, k: usize) -> &Chunk {
        self.chunks
            .get_or_make(k, |segments, previous: Option<&Chunk>| {
                let start = previous.map_or(self.start, |c| c.end);
                Chunk::propagate(path, segments, start, self.max_turn)
            })
    }

    /// The frame at `u` whose nose is the unit tangent `forward`, with its rotation: one
    /// double-reflection step from the grid point below `u`, as a quaternion
    /// ([`step_rotation`]) applied to the grid point's rotation.
    #[inline]
    pub(crate) fn frame(&self, path: &Path, u: f64, forward: DVec3) -> (Frame, DQuat) {
        let u = path.curve().clamp_u(u);
        let chunk = self.chunk(path, self.chunk_index(u));
        let rotation = chunk.rotation_in_cell(path, u, forward, chunk.cell(u));
        (
            Frame {
                forward,
                up: rotation * DVec3::Y,
            },
            rotation,
        )
    }

    /// The rotations at every `u` of `us`, noses along the unit tangent (`+Z` where the
    /// curve has none), into `out`: bit for bit [`frame`](Self::frame)'s with the tangent
    /// of [`unit_tangent`](crate::UniformCubicBSpline::unit_tangent), without the frame
    /// axes; the cell is found by walking on from the last one while `u` increases, and the
    /// tangent is evaluated in the cell's segment without locating `u` again.
    pub(crate) fn rotations_into(&self, path: &Path, us: &[f64], out: &mut Vec<DQuat>) {
        let curve = path.curve();
        let mut j = 0;
        let mut chunk = self.chunk(path, 0);
        // the chunk's span of u, empty before the first query: a u inside it is in the chunk
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        out.reserve(us.len());
        // the queries located so far that wait for three more
        let mut group = [Located { chunk, j, u: 0.0 }; LANES];
        let mut waiting = 0;
        for &u in us {
            let u = curve.clamp_u(u);
            if !(lo <= u && u < hi) {
                let k = self.chunk_index(u);
                chunk = self.chunk(path, k);
                j = chunk.search(u);
                lo = chunk.grid_u[0];
                hi = if k + 1 == self.chunks.len() {
                    f64::INFINITY
                } else {
                    chunk.end.u
                };
            } else if chunk.grid_u[j] <= u {
                j = walk_forward(&chunk.grid_u, j, u);
            } else {
                j = chunk.search(u);
            }
            // its group's arithmetic comes after three more are located
            prefetch(&chunk.rotation[j]);
            group[waiting] = Located { chunk, j, u };
            waiting += 1;
            if waiting == LANES {
                Self::rotations_of_group(path, &group, out);
                waiting = 0;
            }
        }
        Self::rotations_of_group(path, &group[..waiting], out);
    }

    /// The rotations of up to four located queries, appended to `out`:
    /// four at once in lanes ([`rmf_lanes`]), and each that needs a rare branch (or a group
    /// of fewer) the way a lone query goes, with the same bits.
    fn rotations_of_group(path: &Path, group: &[Located<'_>], out: &mut Vec<DQuat>) {
        let curve = path.curve();
        let last_segment = curve.segment_count() - 1;
        // the segment and local t that locating u gives (u lies in the cell's segment)
        let lone = |&Located { chunk, j, u, .. }: &Located<'_>| {
            let segment = (u as usize).min(last_segment);
            let forward = curve
                .unit_tangent_at(segment, u - segment as f64, u)
                .unwrap_or(DVec3::Z);
            chunk.rotation_in_cell(path, u, forward, j)
        };
        let Ok(group) = <&[_; LANES]>::try_from(group) else {
            out.extend(group.iter().map(lone));
            return;
        };
        let query = |i: usize| {
            let Located { chunk, j, u } = group[i];
            let u0 = chunk.grid_u[j];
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
                q0: chunk.rotation[j],
            }
        };
        // written out: array `map` is not inlined here
        let queries = [query(0), query(1), query(2), query(3)];
        let lanes = rmf_lanes::rotations(&queries, curve.direction_scale());
        if lanes.usual == 0b1111 && group.iter().all(|query| query.chunk.twist.is_empty()) {
            out.extend_from_slice(&lanes.rotation);
            return;
        }
        for (i, query) in group.iter().enumerate() {
            out.push(if lanes.usual & (1 << i) != 0 {
                query
                    .chunk
                    .twisted(query.u, lanes.forward[i], query.j, lanes.rotation[i])
            } else {
                lone(query)
            });
        }
    }

    /// Spreads the leftover twist of a closed loop linearly in arc length: propagates every
    /// chunk, then turns every grid rotation about its tangent and keeps the angle at each
    /// grid point.
    fn close_loop(&mut self, path: &Path) {
        let last = self.chunk(path, self.chunks.len() - 1).end.rotation;
        let first = self.start.rotation;
        // signed angle from the transported up back to the starting up, about the tangent
        let t = first * DVec3::Z;
        let (r0, r_end) = (first * DVec3::Y, last * DVec3::Y);
        let r_end = (r_end - t * t.dot(r_end)).normalize_or(r0);
        let theta = r_end.cross(r0).dot(t).atan2(r_end.dot(r0));
        let length = path.length();
        let chunks = self.chunks.made_mut();
        if length <= 0.0 || theta == 0.0 {
            for chunk in chunks {
                chunk.twist = vec![0.0; chunk.grid_u.len()];
            }
            return;
        }
        let chunks: Vec<&mut Chunk> = chunks.collect();
        let lengths = path.lengths_at_sorted(chunks.iter().flat_map(|c| c.grid_u.iter().copied()));
        let mut lengths = lengths.into_iter();
        for chunk in chunks {
            chunk.twist = chunk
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

    #[cfg(test)]
    fn chunks_made(&self) -> usize {
        self.chunks.made().count()
    }

    #[cfg(test)]
    pub(crate) fn grid_len(&self, path: &Path) -> usize {
        self.chunk(path, self.chunks.len() - 1);
        let points: usize = self.chunks.made().map(|c| c.grid_u.len()).sum();
        // each chunk after the first repeats the last grid point of the one before
        points - (self.chunks.len() - 1)
    }

    #[cfg(test)]
    pub(crate) fn final_twist(&self) -> f64 {
        let last = self.chunks.made().nth(self.chunks.len() - 1);
        last.and_then(|c| c.twist.last().copied()).unwrap_or(0.0)
    }
}

/// The rotations of queries in increasing order on an open path, propagated as the queries
/// go instead of from a stored table: a stretch of [`WALK_SEGMENTS`] segments is propagated,
/// the queries in it are answered, and the next stretch starts where it ended. The
/// propagation and the queries are the table's (the same steps from the same start, and
/// [`RmfTable::rotations_of_group`]), so every rotation has the bits of
/// [`RmfTable::rotations_into`]; memory stays one stretch whatever the path's length. A
/// query below the stretch is answered by the table. A closed path, whose frames need the
/// whole loop for its closing twist, is answered by the table throughout.
/// The walk holds no borrow of its table, which each call is given, so that a walk can
/// live beside the orienter that owns the table.
#[derive(Debug, Default)]
pub(crate) struct RmfWalk {
    /// The stretch the last query was in, and that query's cell; `None` before the first.
    stretch: Option<(Chunk, usize)>,
}

impl RmfWalk {
    /// The rotations at every `u` of `us` on `table`'s path, appended to `out`: those of
    /// [`RmfTable::rotations_into`], bit for bit.
    pub(crate) fn rotations_into(
        &mut self,
        table: &RmfTable,
        path: &Path,
        us: &[f64],
        out: &mut Vec<DQuat>,
    ) {
        let curve = path.curve();
        if curve.is_closed() {
            return table.rotations_into(path, us, out);
        }
        let segments = table.segment_count;
        out.reserve(us.len());
        // the cells and parameters of the queries that wait for more of their group, all
        // in the current stretch
        let mut group = [(0, 0.0); LANES];
        let mut waiting = 0;
        let flush = |stretch: &Chunk, group: &[(usize, f64)], out: &mut Vec<DQuat>| {
            let mut located = [Located {
                chunk: stretch,
                j: 0,
                u: 0.0,
            }; LANES];
            for (to, &(j, u)) in located.iter_mut().zip(group) {
                (to.j, to.u) = (j, u);
            }
            RmfTable::rotations_of_group(path, &located[..group.len()], out);
        };
        for &u in us {
            let u = curve.clamp_u(u);
            let (stretch, j) = match &mut self.stretch {
                Some((stretch, j))
                    if stretch.grid_u[0] <= u && u < stretch_end(stretch, segments) =>
                {
                    (&*stretch, j)
                }
                _ => {
                    if let Some((stretch, _)) = &self.stretch {
                        flush(stretch, &group[..waiting], out);
                        waiting = 0;
                        if u < stretch.grid_u[0] {
                            // back before the stretch: the table has it
                            table.rotations_into(path, &[u], out);
                            continue;
                        }
                    }
                    self.advance_to(table, path, u);
                    let (stretch, j) = self.stretch.as_mut().expect("just made");
                    *j = stretch.search(u);
                    (&*stretch, j)
                }
            };
            *j = if stretch.grid_u[*j] <= u {
                walk_forward(&stretch.grid_u, *j, u)
            } else {
                stretch.search(u)
            };
            group[waiting] = (*j, u);
            waiting += 1;
            if waiting == LANES {
                flush(stretch, &group, out);
                waiting = 0;
            }
        }
        if let Some((stretch, _)) = &self.stretch {
            flush(stretch, &group[..waiting], out);
        }
    }

    /// Propagates stretch after stretch, from the current one's end (or the path's start),
    /// until one holds `u` (at least `0`, below the end of the current stretch's successor
    /// or the path's end).
    fn advance_to(&mut self, table: &RmfTable, path: &Path, u: f64) {
        let segment = (u as usize).min(table.segment_count - 1);
        loop {
            let (first, start) = match &self.stretch {
                None => (0, table.start),
                Some((stretch, _)) => (stretch.segments_end(), stretch.end),
            };
            let end = (first + WALK_SEGMENTS).min(table.segment_count);
            let stretch = Chunk::propagate(path, first..end, start, table.max_turn);
            self.stretch = Some((stretch, 0));
            if segment < end {
                return;
            }
        }
    }
}

/// Where the queries of a stretch of [`RmfWalk`] end: at the start of the next stretch, or
/// past the end of a path of `segments` segments.
fn stretch_end(stretch: &Chunk, segments: usize) -> f64 {
    if stretch.segments_end() >= segments {
        f64::INFINITY
    } else {
        stretch.end.u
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

impl Chunk {
    /// Propagates the frames over `segments`, from `start` (at the first segment's start).
    fn propagate(path: &Path, segments: Range<usize>, start: Carry, max_turn: f64) -> Self {
        let curve = path.curve();
        let count = segments.len();
        let mut grid_u = Vec::with_capacity(count * 48 + 1);
        let mut rotation = Vec::with_capacity(grid_u.capacity());
        let mut segment_start = Vec::with_capacity(count + 1);
        let Carry {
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
            end: Carry {
                u: u0,
                tangent: t0,
                rotation: q,
            },
            hint: Hint::default(),
        }
    }

    /// The grid cell `[u_j, u_{j+1}]` holding `u` (in the chunk): a few steps on from the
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

    /// One past the chunk's last segment (0-based).
    fn segments_end(&self) -> usize {
        self.first_segment + self.segment_start.len() - 1
    }

    /// The cell holding `u` (in the chunk), searched among the cells of `u`'s segment.
    fn search(&self, u: f64) -> usize {
        let us = &self.grid_u;
        let last = us.len() - 2;
        let segments = self.segment_start.len() - 1;
        let seg = (u.max(0.0) as usize)
            .saturating_sub(self.first_segment)
            .min(segments - 1);
        let (lo, hi) = (self.segment_start[seg], self.segment_start[seg + 1]);
        (lo + us[lo..hi].partition_point(|&x| x <= u).saturating_sub(1)).min(last)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::spiral;
    use crate::curve::UniformCubicBSpline;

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
            let start = RmfTable::new(&path, DVec3::Y).start;
            let segments = 0..path.curve().segment_count();
            let chunk = Chunk::propagate(&path, segments.clone(), start, MAX_TURN_PER_STEP);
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
            assert_eq!(bits(&chunk.rotation), bits(&rotations), "{name}");
            assert_eq!(
                chunk.end.tangent.to_array().map(f64::to_bits),
                t0.to_array().map(f64::to_bits),
                "{name}"
            );
        }
    }

    fn max_up_difference(path: &Path, a: &RmfTable, b: &RmfTable) -> f64 {
        (0..=900)
            .map(|i| {
                let u = path.u_max() * i as f64 / 900.0;
                let t = path.curve().unit_tangent(u).unwrap();
                let (fa, _) = a.frame(path, u, t);
                let (fb, _) = b.frame(path, u, t);
                crate::numerics::angle_between_vectors(fa.up, fb.up)
            })
            .fold(0.0, f64::max)
    }

    /// A random walk of `n` control points (a twisty path: many grid steps a segment).
    fn walk(n: usize, closed: bool) -> Path {
        let points = crate::builtin::random_walk(n, 0x2545_f491_4f6c_dd1d, 1.0);
        Path::new(UniformCubicBSpline::new(points, closed).unwrap())
    }

    #[test]
    fn chunks_are_made_as_far_as_queries_reach_and_give_the_same_bits() {
        for closed in [false, true] {
            let path = walk(700, closed);
            let whole = RmfTable::with_chunks(&path, DVec3::Y, MAX_TURN_PER_STEP, 10);
            // chunks of 16, 16, 32, 64, 128, 256, 512 segments
            let chunked = RmfTable::with_chunks(&path, DVec3::Y, MAX_TURN_PER_STEP, 4);
            let chunks = 7;
            assert_eq!(chunked.chunks.len(), chunks);
            assert_eq!(whole.chunks.len(), 1);
            let expected_made = if closed { chunks } else { 1 };
            let frame = |t: &RmfTable, u: f64| {
                let forward = path.curve().unit_tangent(u).unwrap_or(DVec3::Z);
                t.frame(&path, u, forward).1
            };
            // far from the start first, then backwards, then in order
            let _ = frame(&chunked, 5.5);
            assert_eq!(chunked.chunks_made(), expected_made, "closed: {closed}");
            let _ = frame(&chunked, 300.25);
            assert_eq!(chunked.chunks_made(), if closed { chunks } else { 6 });
            let us: Vec<f64> = (0..=7000)
                .map(|i| path.u_max() * f64::from(i) / 7000.0)
                .collect();
            for &u in us.iter().rev().chain(&us) {
                let (a, b) = (frame(&whole, u), frame(&chunked, u));
                assert_eq!(a.to_array(), b.to_array(), "closed: {closed}, u = {u}");
            }
            let (mut a, mut b) = (Vec::new(), Vec::new());
            whole.rotations_into(&path, &us, &mut a);
            RmfTable::with_chunks(&path, DVec3::Y, MAX_TURN_PER_STEP, 4)
                .rotations_into(&path, &us, &mut b);
            assert!(a.iter().zip(&b).all(|(p, q)| p.to_array() == q.to_array()));
            assert_eq!(whole.grid_len(&path), chunked.grid_len(&path));
            assert_eq!(whole.final_twist(), chunked.final_twist());
        }
    }

    #[test]
    fn a_walk_gives_the_tables_bits_in_batches_of_any_size() {
        for closed in [false, true] {
            let path = walk(300, closed);
            let us = crate::frames::chunks::walk_test_queries(path.u_max());
            let table = RmfTable::new(&path, DVec3::Y);
            let mut expected = Vec::new();
            RmfTable::new(&path, DVec3::Y).rotations_into(&path, &us, &mut expected);
            for batch in [1, 3, 4, 5, 97, us.len()] {
                let mut walk = RmfWalk::default();
                let mut rotations = Vec::new();
                for part in us.chunks(batch) {
                    walk.rotations_into(&table, &path, part, &mut rotations);
                }
                assert_eq!(rotations.len(), us.len());
                for ((a, b), u) in rotations.iter().zip(&expected).zip(&us) {
                    assert_eq!(
                        a.to_array(),
                        b.to_array(),
                        "closed {closed}, batch {batch}, u {u}"
                    );
                }
                if !closed {
                    // nothing was stored
                    assert_eq!(table.chunks_made(), 0, "batch {batch}");
                }
            }
            // going back: the table answers what is behind the walk
            let back = [250.5, 250.75, 10.0, 10.0, 299.0, 3.0, 3.5, 280.0];
            let mut walk = RmfWalk::default();
            let (mut a, mut b) = (Vec::new(), Vec::new());
            walk.rotations_into(&table, &path, &back[..2], &mut a);
            walk.rotations_into(&table, &path, &back[2..], &mut a);
            table.rotations_into(&path, &back, &mut b);
            assert!(a.iter().zip(&b).all(|(p, q)| p.to_array() == q.to_array()));
            assert_eq!(a.len(), back.len());
        }
    }

    #[test]
    fn grid_is_converged() {
        let path = Path::new(spiral());
        let coarse = RmfTable::new(&path, DVec3::Y);
        let fine = RmfTable::with_turn_limit(&path, DVec3::Y, MAX_TURN_PER_STEP / 16.0);
        assert!(fine.grid_len(&path) > coarse.grid_len(&path) * 8);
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
