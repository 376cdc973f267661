//! How each method turns along the path, found to a stated precision whatever the sampling
//! of the tables: its flips, its largest angular speed and its total rotation.
//!
//! # What a flip is
//!
//! A **flip** is a place where a method's frame turns over about its nose at once: its roll
//! against the rotation-minimizing frame (its *twist*, which the curve's own bending does
//! not change) turns by more than a threshold ([`DEFAULT_FLIP_THRESHOLD_DEG`], 90°) within a
//! stretch shorter than a window of arc length ([`DEFAULT_FLIP_WINDOW`], 1/1000 of the
//! path's length). A true discontinuity of the frame is a flip however narrow; a turn of
//! 90° spread over a tenth of the path is none.
//!
//! # How they are found
//!
//! The twist is sampled at [`DETECTION_SAMPLES_PER_SEGMENT`] a segment, and every interval
//! across which it may turn over is halved, and its halves again, until each turns by at most
//! an eighth of the threshold (or by less than half of it within half a window), or is
//! shorter than [`U_TOLERANCE`] (1e-9 of a segment: a discontinuity of the frame stays
//! large at every scale, so its place is found to that). An interval may turn over where
//! its turn is not what the twist's rates at both ends (from the intervals beside) make of
//! it, or where those rates would turn it by half the threshold within a window; and about
//! every place where the method comes near its own singular place (below), the twist is
//! sampled densely across a window either side first.
//! A window of arc length then slides over the refined samples: wherever the twist's range
//! within it reaches the threshold, that stretch is a flip. Its place is where the twist
//! turns fastest, found by halving towards the steeper half down to [`U_TOLERANCE`]; its
//! angle is the most the twist turns within a window in the stretch (a jump's, the jump); its
//! width is the arc length
//! over which the twist turns faster than the threshold per window. Where the method is
//! near the place its own rule breaks (its [`danger`](Method::danger) at least 0.9:
//! frenet where `p' × p''` vanishes, world-up where the tangent passes the up axis,
//! axis-angle where it passes the nose's opposite), the flip says which rule broke.
//!
//! An interval across which the twist turns by less than a sixteenth of the threshold is
//! taken to turn smoothly: a turn-over and back (or a whole roll) within one interval of
//! the detection grid is not seen. The methods' turn-overs are half turns, which are.
//!
//! # Rates and totals
//!
//! The frame's angular speed (the rotation angle per unit of arc length, and per unit of
//! `u`) and its total rotation (the integral of the angular speed along the path) are found
//! on the same grid by halving every interval until the rotation across it agrees with the
//! sum over its halves to [`ROTATION_TOLERANCE`] of it, the largest speed then by halving
//! the fastest pieces towards their faster half. The flips' windows are left out of both
//! and their jumps counted apart ([`Turning::flip_rotation_deg`]): a jump has no finite
//! speed (nor has any other jump of the frame, which is counted there too).

use glam::DQuat;
use serde::Serialize;

use crate::frames::{EveryMethod, Method, Orientation, Orienter};
use crate::numerics::{rotation_angle_between, signed_angle_about, wrap_angle};
use crate::parallel::map_each;
use crate::path::{Path, Place};

/// The default flip threshold: twist within one window, degrees.
pub const DEFAULT_FLIP_THRESHOLD_DEG: f64 = 90.0;

/// The default window of a flip, as a fraction of the path's length (at most a tenth of a
/// mean segment: see [`FlipOptions::window`]).
pub const DEFAULT_FLIP_WINDOW: f64 = 1e-3;

/// Samples a segment of the grid the refinement starts from.
pub const DETECTION_SAMPLES_PER_SEGMENT: usize = 4;

/// How finely a flip's place is found, in `u` (a fraction of a segment).
pub const U_TOLERANCE: f64 = 1e-9;

/// How closely the rotation across a piece must agree with the sum over its halves, as a
/// fraction of it, for the total rotation to take the halves (with Richardson's
/// correction: the chords of a smooth turn fall short of it by the square of their
/// length).
pub const ROTATION_TOLERANCE: f64 = 3e-3;

/// A piece of [`U_TOLERANCE`] across which the frame still turns by more than this, radians,
/// is a jump of the frame, not a fast turn: it is counted apart, as the flips are.
const JUMP: f64 = 1e-4;

/// The fastest pieces kept as candidates for the largest speed (a jump among them is
/// passed over).
const CANDIDATES: usize = 32;

/// How near its limit a method must come ([`Method::danger`]) for the twist about that
/// place to be sampled densely.
const SINGULAR: f64 = 0.9;

/// Samples of the twist across the two windows about a singular place.
const DENSE: usize = 16;

/// Halvings of one interval of the grid at most, for the rotation (a flip's are bounded by
/// [`U_TOLERANCE`]).
const MAX_DEPTH: u32 = 40;

/// What counts as a flip.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlipOptions {
    /// The twist within one window that makes a flip, degrees.
    pub threshold_deg: f64,
    /// The window, a fraction of the path's length; on a path of more than 100 segments at
    /// most a tenth of its mean segment's length (a long path turns a lot within a
    /// thousandth of it: a random walk of 100,000 points, by 90° in almost every stretch
    /// of 100 segments).
    pub window: f64,
}

impl FlipOptions {
    /// The window on `path`, arc length: [`window`](Self::window) of its length, at most a
    /// tenth of its mean segment.
    #[must_use]
    pub fn window_length(&self, path: &Path) -> f64 {
        let length = path.length();
        let segment = length / path.curve().segment_count() as f64;
        (self.window * length).min(0.1 * segment)
    }
}

impl Default for FlipOptions {
    fn default() -> Self {
        FlipOptions {
            threshold_deg: DEFAULT_FLIP_THRESHOLD_DEG,
            window: DEFAULT_FLIP_WINDOW,
        }
    }
}

/// One flip of one method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Flip {
    /// The method that flips.
    pub method: Method,
    /// Where its twist turns fastest (to [`U_TOLERANCE`] of a segment).
    pub at: Place,
    /// The most its twist turns within a window there, degrees (at least the threshold; for
    /// a jump, the jump's).
    pub degrees: f64,
    /// The arc length over which it turns faster than the threshold per window (0 to
    /// rounding for a discontinuity of the frame).
    pub width: f64,
    /// The same in `u`.
    pub width_u: f64,
    /// The rule that broke there, where the method is at its own singular place
    /// ([`Method::breaks_at`]).
    pub rule: Option<&'static str>,
}

/// How one method turns along the path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Turning {
    /// The method.
    pub method: Method,
    /// Its flips, in order along the path.
    pub flips: Vec<Flip>,
    /// The largest angular speed outside the flips, degrees per unit of arc length (the
    /// rotation per unit of distance travelled, as the object moves at constant speed).
    pub max_speed_deg_per_length: f64,
    /// Where it is.
    pub max_speed_at: Place,
    /// The largest angular speed outside the flips, degrees per unit of `u` (as the object
    /// moves when every segment takes the same time).
    pub max_speed_deg_per_u: f64,
    /// Where that one is.
    pub max_speed_u_at: Place,
    /// The rotation along the path outside the flips (the integral of the angular
    /// speed), degrees.
    pub total_rotation_deg: f64,
    /// An estimate of the total's error, degrees: the sum of the halvings' Richardson
    /// corrections. It is of the error's size, not a bound on it: on the closed heart rmf's
    /// total is 1.5° (0.18%) from a sum of 36,000 steps, estimated 1.3°.
    pub total_tolerance_deg: f64,
    /// The flips' jumps, degrees, counted apart from the total.
    pub flip_rotation_deg: f64,
}

/// How every method of `methods` turns, in the order of [`Method::ALL`], each on a core of
/// its own where there are cores.
///
/// # Examples
///
/// The assignment's spiral: no method flips there, and the rotation-minimizing frame turns
/// least.
///
/// ```
/// use pathfollow_core::flips::{FlipOptions, turning};
/// use pathfollow_core::{EveryMethod, FrameOptions, Method, Path, builtin};
///
/// let path = Path::new(builtin::spiral());
/// let methods = EveryMethod::new(&path, &FrameOptions::default());
/// let turning = turning(&methods, &FlipOptions::default());
/// assert!(turning.iter().all(|t| t.flips.is_empty()));
/// let total = |m: Method| turning.iter().find(|t| t.method == m).unwrap().total_rotation_deg;
/// assert!(total(Method::Rmf) <= total(Method::Frenet));
/// ```
#[must_use]
pub fn turning(methods: &EveryMethod, options: &FlipOptions) -> Vec<Turning> {
    let rmf = methods.get(Method::Rmf);
    let world_up = methods.get(Method::WorldUp);
    let grid = Grid::new(&[rmf, world_up]);
    map_each(methods.orienters(), |o| {
        Finder::new(o, rmf, world_up, options).turning(&grid)
    })
}

/// The detection grid's parameters and arc lengths, and the orientations of the methods
/// every other one is measured against (rmf's for the twist, world-up's for banked's
/// danger), made once for every method.
struct Grid {
    us: Vec<f64>,
    lengths: Vec<f64>,
    /// rmf's and world-up's orientations at `us`.
    walked: Vec<(Method, Vec<Orientation>)>,
    /// The diagonal of the curve's bounding box.
    diagonal: f64,
}

impl Grid {
    fn new(references: &[&Orienter]) -> Grid {
        let path = references[0].path();
        let us = path.curve().uniform_params(DETECTION_SAMPLES_PER_SEGMENT);
        let lengths = path.lengths_at_sorted(us.iter().copied());
        let walked = map_each(references, |o| {
            let mut orientations = Vec::with_capacity(us.len());
            o.walk().orientations_into(&us, &mut orientations);
            (o.method(), orientations)
        });
        let (lo, hi) = path.curve().bounding_box();
        Grid {
            us,
            lengths,
            walked,
            diagonal: (hi - lo).length(),
        }
    }

    /// The orientations of `method` at the grid, where they were walked.
    fn of(&self, method: Method) -> Option<&[Orientation]> {
        self.walked
            .iter()
            .find(|(m, _)| *m == method)
            .map(|(_, o)| o.as_slice())
    }
}

/// Every method's flips ([`turning`]'s), in the order of [`Method::ALL`] and along the path.
#[must_use]
pub fn flips(methods: &EveryMethod, options: &FlipOptions) -> Vec<Flip> {
    turning(methods, options)
        .into_iter()
        .flat_map(|t| t.flips)
        .collect()
}

/// One sample of a method: where, its rotation and its twist against the RMF.
#[derive(Debug, Clone, Copy)]
struct Sample {
    u: f64,
    /// Arc length from the start.
    s: f64,
    rotation: DQuat,
    /// Radians in `(-π, π]`.
    twist: f64,
}

/// What finds one method's flips and rates.
struct Finder<'a> {
    path: &'a Path,
    method: &'a Orienter,
    rmf: &'a Orienter,
    world_up: &'a Orienter,
    /// Radians.
    threshold: f64,
    /// Arc length.
    window: f64,
}

impl<'a> Finder<'a> {
    fn new(
        method: &'a Orienter,
        rmf: &'a Orienter,
        world_up: &'a Orienter,
        options: &FlipOptions,
    ) -> Self {
        let path = method.path();
        Finder {
            path,
            method,
            rmf,
            world_up,
            threshold: options.threshold_deg.to_radians(),
            window: options.window_length(path),
        }
    }

    /// The sample at `u`.
    fn at(&self, u: f64) -> Sample {
        let o = self.method.at(u);
        let r = self.rmf.at(u);
        Sample {
            u,
            s: self.path.length_at(u),
            rotation: o.rotation,
            twist: signed_angle_about(r.frame.up, o.frame.up, o.frame.forward),
        }
    }

    /// The method's samples on `grid`, walked (what the methods carry is made once), and
    /// how near it is to breaking at each ([`Method::danger`]).
    fn samples(&self, grid: &Grid) -> (Vec<Sample>, Vec<f64>) {
        let method = self.method.method();
        let walked;
        let mine = match grid.of(method) {
            Some(mine) => mine,
            None => {
                let mut orientations = Vec::with_capacity(grid.us.len());
                self.method
                    .walk()
                    .orientations_into(&grid.us, &mut orientations);
                walked = orientations;
                &walked
            }
        };
        let rmf = grid.of(self.rmf.method()).unwrap_or(mine);
        let world_up = grid.of(self.world_up.method()).unwrap_or(mine);
        let up_axis = self.method.options().world_up;
        let danger = mine
            .iter()
            .zip(&grid.us)
            .zip(world_up)
            .map(|((o, &u), w)| method.danger(&self.path.eval(u), grid.diagonal, up_axis, o, w))
            .collect();
        let samples = mine
            .iter()
            .zip(&grid.us)
            .zip(&grid.lengths)
            .zip(rmf)
            .map(|(((o, &u), &s), r)| Sample {
                u,
                s,
                rotation: o.rotation,
                twist: signed_angle_about(r.frame.up, o.frame.up, o.frame.forward),
            })
            .collect();
        (samples, danger)
    }

    /// Where the method comes nearest its singular place about `grid[k]` (a local most of
    /// `danger`): the `u` of the most danger in the intervals either side, by golden
    /// section to a 64th of a window, and that danger.
    fn singular_place(&self, grid: &[Sample], k: usize) -> (f64, f64) {
        let method = self.method.method();
        let up_axis = self.method.options().world_up;
        let (lo, hi) = self.path.curve().bounding_box();
        let diagonal = (hi - lo).length();
        let danger = |u: f64| {
            method.danger(
                &self.path.eval(u),
                diagonal,
                up_axis,
                &self.method.at(u),
                &self.world_up.at(u),
            )
        };
        let (mut a, mut b) = (
            grid[k.saturating_sub(1)].u,
            grid[(k + 1).min(grid.len() - 1)].u,
        );
        let golden = 0.5 * (5f64.sqrt() - 1.0);
        let (mut c, mut d) = (b - golden * (b - a), a + golden * (b - a));
        let (mut fc, mut fd) = (danger(c), danger(d));
        // the place is the centre of the dense samples across a window: a 64th of one is
        // enough
        let speed = self.path.speed(grid[k].u).max(f64::MIN_POSITIVE);
        let enough = (self.window / speed / 64.0).max(U_TOLERANCE);
        while b - a > enough {
            if fc >= fd {
                (b, d, fd) = (d, c, fc);
                c = b - golden * (b - a);
                fc = danger(c);
            } else {
                (a, c, fc) = (c, d, fd);
                d = a + golden * (b - a);
                fd = danger(d);
            }
        }
        let u = 0.5 * (a + b);
        (u, danger(u))
    }

    /// The twist sampled densely across a window either side of `u` (a singular place),
    /// each piece refined: samples between `a` and `b` (the grid's, about it), in order.
    fn dense_about(
        &self,
        u: f64,
        a: Sample,
        b: Sample,
        out: &mut Vec<Sample>,
        jumps: &mut Vec<(f64, f64, f64)>,
    ) {
        let s = self.path.length_at(u);
        let (from, to) = (
            self.path.param_at(s - self.window).max(a.u),
            self.path.param_at(s + self.window).min(b.u),
        );
        let mut left = a;
        for k in 0..=DENSE {
            let x = from + (to - from) * k as f64 / DENSE as f64;
            if x <= left.u || x >= b.u {
                continue;
            }
            let next = self.at(x);
            self.refine_twist(left, next, out, jumps);
            left = next;
        }
        self.refine_twist(left, b, out, jumps);
    }

    /// Whether the twist can turn by the threshold within a window between `grid[k]` and
    /// `grid[k + 1]`: where its turn across them is not what its rates at both ends (from
    /// the intervals beside) make of it, or those rates would turn it by half the threshold
    /// within a window. Where neither holds, the twist turns smoothly and slowly there.
    fn may_flip(&self, grid: &[Sample], k: usize) -> bool {
        let (a, b) = (grid[k], grid[k + 1]);
        let turn = wrap_angle(b.twist - a.twist);
        let signed_rate = |p: Sample, q: Sample| {
            let ds = q.s - p.s;
            if ds > 0.0 {
                wrap_angle(q.twist - p.twist) / ds
            } else {
                0.0
            }
        };
        let here = signed_rate(a, b);
        let before = if k > 0 {
            signed_rate(grid[k - 1], a)
        } else {
            here
        };
        let after = if k + 2 < grid.len() {
            signed_rate(b, grid[k + 2])
        } else {
            here
        };
        let predicted = 0.5 * (before + after) * (b.s - a.s);
        let quiet = self.threshold / 16.0;
        let fastest = before.abs().max(after.abs()).max(here.abs());
        (turn - predicted).abs() > quiet || fastest * self.window > 0.5 * self.threshold
    }

    /// `a` to `b` halved until the twist turns by at most an eighth of the threshold
    /// across each piece, or by less than half of it across a piece shorter than a quarter
    /// window, or the piece is shorter than [`U_TOLERANCE`]; the samples after `a`, up to
    /// `b`, appended to `out` in order.
    fn refine_twist(
        &self,
        a: Sample,
        b: Sample,
        out: &mut Vec<Sample>,
        jumps: &mut Vec<(f64, f64, f64)>,
    ) {
        let quiet = self.threshold / 8.0;
        let mut stack = vec![b];
        let mut left = a;
        while let Some(right) = stack.pop() {
            let turn = wrap_angle(right.twist - left.twist).abs();
            let resolved = right.s - left.s <= 0.5 * self.window && turn <= 0.5 * self.threshold;
            if turn > quiet && !resolved && right.u - left.u > U_TOLERANCE {
                stack.push(right);
                stack.push(self.at(0.5 * (left.u + right.u)));
            } else {
                if turn > quiet && right.u - left.u <= U_TOLERANCE {
                    jumps.push((left.u, right.u, turn));
                }
                out.push(right);
                left = right;
            }
        }
    }

    /// The method's flips on the refined samples `refined` with their unwrapped twist
    /// `twist`.
    fn flips(&self, refined: &[Sample], twist: &[f64]) -> Vec<Flip> {
        let mut flips = Vec::new();
        for (first, last, range) in self.flip_stretches(refined, twist) {
            // the steepest piece of the stretch, halved towards its steeper half
            let steepest = (first..last)
                .max_by(|&i, &j| {
                    rate(refined[i], refined[i + 1]).total_cmp(&rate(refined[j], refined[j + 1]))
                })
                .unwrap_or(first);
            let (a, b) = toward_steepest(
                (refined[steepest], refined[steepest + 1]),
                |u| self.at(u),
                |s| s.u,
                rate,
            );
            let u = 0.5 * (a.u + b.u);
            // the run of pieces about the steepest turning faster than a flip's rate
            let fast = |i: usize| rate(refined[i], refined[i + 1]) * self.window >= self.threshold;
            let (mut lo, mut hi) = (steepest, steepest);
            while lo > 0 && fast(lo - 1) {
                lo -= 1;
            }
            while hi + 2 < refined.len() && fast(hi + 1) {
                hi += 1;
            }
            let (width, width_u) = if fast(steepest) {
                (
                    refined[hi + 1].s - refined[lo].s,
                    refined[hi + 1].u - refined[lo].u,
                )
            } else {
                (b.s - a.s, b.u - a.u)
            };
            // a jump's angle is the jump's, not the window's (the frame may turn on either side)
            let degrees = if width_u <= 2.0 * U_TOLERANCE {
                wrap_angle(b.twist - a.twist).abs()
            } else {
                range
            }
            .to_degrees();
            flips.push(Flip {
                method: self.method.method(),
                at: Place::on(self.path, u),
                degrees,
                width,
                width_u,
                rule: self.rule_at(u),
            });
        }
        flips
    }

    /// The stretches (first and last index of `refined`) within which the twist's range
    /// over some window reaches the threshold, overlapping ones joined, each with the
    /// largest range within a window there (radians): a window slides over the samples, the
    /// range within it kept by two monotonic queues.
    fn flip_stretches(&self, refined: &[Sample], twist: &[f64]) -> Vec<(usize, usize, f64)> {
        let mut stretches: Vec<(usize, usize, f64)> = Vec::new();
        let (mut highs, mut lows) = (
            std::collections::VecDeque::new(),
            std::collections::VecDeque::new(),
        );
        let mut start = 0;
        for j in 0..refined.len() {
            while highs.back().is_some_and(|&k| twist[k] <= twist[j]) {
                highs.pop_back();
            }
            highs.push_back(j);
            while lows.back().is_some_and(|&k| twist[k] >= twist[j]) {
                lows.pop_back();
            }
            lows.push_back(j);
            while refined[j].s - refined[start].s > self.window {
                start += 1;
                while highs.front().is_some_and(|&k| k < start) {
                    highs.pop_front();
                }
                while lows.front().is_some_and(|&k| k < start) {
                    lows.pop_front();
                }
            }
            let (Some(&high), Some(&low)) = (highs.front(), lows.front()) else {
                continue;
            };
            let range = twist[high] - twist[low];
            if range >= self.threshold {
                let (first, last) = (high.min(low), high.max(low));
                match stretches.last_mut() {
                    Some(stretch) if first <= stretch.1 => {
                        stretch.1 = stretch.1.max(last);
                        stretch.2 = stretch.2.max(range);
                    }
                    _ => stretches.push((first, last, range)),
                }
            }
        }
        stretches
    }

    /// The rule that broke at `u`: where the method is at least 0.9 of the way to its
    /// limit.
    fn rule_at(&self, u: f64) -> Option<&'static str> {
        let method = self.method.method();
        let (lo, hi) = self.path.curve().bounding_box();
        let danger = method.danger(
            &self.path.eval(u),
            (hi - lo).length(),
            self.method.options().world_up,
            &self.method.at(u),
            &self.world_up.at(u),
        );
        (danger >= 0.9).then(|| method.breaks_at())
    }

    /// The flips, then the rates and the total outside them.
    fn turning(&self, grid: &Grid) -> Turning {
        let (grid, danger) = self.samples(grid);
        let mut refined = Vec::with_capacity(grid.len());
        let mut jumps = Vec::new();
        refined.push(grid[0]);
        // where the method comes near its singular place: the intervals about the place
        let mut singular: Vec<(usize, f64)> = Vec::new();
        for k in 0..grid.len() {
            let (before, after) = (
                danger[k.saturating_sub(1)],
                danger[(k + 1).min(grid.len() - 1)],
            );
            // a most between the samples may be higher than theirs
            if danger[k] >= 0.5 * SINGULAR && danger[k] >= before && danger[k] >= after {
                let (u, most) = self.singular_place(&grid, k);
                if most >= SINGULAR {
                    singular.push((k, u));
                }
            }
        }
        let mut next = singular.iter().peekable();
        for k in 0..grid.len() - 1 {
            let (a, b) = (grid[k], grid[k + 1]);
            match next.peek() {
                Some(&&(_, u)) if a.u <= u && u < b.u => {
                    next.next();
                    self.dense_about(u, a, b, &mut refined, &mut jumps);
                }
                _ if self.may_flip(&grid, k) => {
                    self.refine_twist(a, b, &mut refined, &mut jumps);
                }
                _ => refined.push(b),
            }
            while next.peek().is_some_and(|&&(_, u)| u < b.u) {
                next.next();
            }
        }
        let mut twist = Vec::with_capacity(refined.len());
        let mut unwrapped = refined[0].twist;
        twist.push(unwrapped);
        for pair in refined.windows(2) {
            unwrapped += wrap_angle(pair[1].twist - pair[0].twist);
            twist.push(unwrapped);
        }
        let flips = self.flips(&refined, &twist);
        // the flips' windows (in u), and the frame's other jumps, left out of the rates and
        // the total, which count the jumps apart
        let half = 0.5 * self.window;
        let mut cuts: Vec<(f64, f64)> = flips
            .iter()
            .map(|f| {
                (
                    self.path.param_at(f.at.s - half),
                    self.path.param_at(f.at.s + half),
                )
            })
            .collect();
        let in_flip = |u: f64| cuts.iter().any(|&(lo, hi)| lo <= u && u <= hi);
        let other: Vec<(f64, f64, f64)> = jumps.into_iter().filter(|j| !in_flip(j.0)).collect();
        let jumped: f64 = other.iter().map(|j| j.2).sum();
        cuts.extend(other.iter().map(|&(lo, hi, _)| (lo, hi)));
        cuts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut gaps: Vec<(f64, f64)> = Vec::with_capacity(cuts.len());
        for (lo, hi) in cuts {
            match gaps.last_mut() {
                Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                _ => gaps.push((lo, hi)),
            }
        }
        let mut rates = Rates::default();
        let turns: Vec<Turn> = grid.iter().map(|&g| g.into()).collect();
        for run in self.outside(&turns, &gaps) {
            // the grid's pairs of intervals, checked against the interval of both
            let mut pieces = run.windows(3).step_by(2);
            for w in pieces.by_ref() {
                self.rotation_of_halves(w[0], w[1], w[2], 0, &mut rates);
            }
            if run.len() % 2 == 0 && run.len() >= 2 {
                let n = run.len();
                self.rotation(run[n - 2], run[n - 1], 0, &mut rates);
            }
        }
        // the fastest place of the fastest pieces, a jump of the frame passed over
        let ((length_at, per_length), jumps) = self.fastest(&rates.fastest_length, false);
        let ((u_at, per_u), _) = self.fastest(&rates.fastest_u, true);
        Turning {
            method: self.method.method(),
            flip_rotation_deg: flips.iter().map(|f| f.degrees).sum::<f64>()
                + (jumped + jumps).to_degrees(),
            flips,
            max_speed_deg_per_length: per_length.to_degrees(),
            max_speed_at: Place::on(self.path, length_at),
            max_speed_deg_per_u: per_u.to_degrees(),
            max_speed_u_at: Place::on(self.path, u_at),
            total_rotation_deg: (rates.total - jumps).to_degrees(),
            total_tolerance_deg: rates.error.to_degrees(),
        }
    }

    /// The runs of `turns` (the grid, in order) outside the stretches `gaps` (of `u`, in
    /// order, apart), each run with the gaps' ends where it begins or ends at one.
    fn outside(&self, turns: &[Turn], gaps: &[(f64, f64)]) -> Vec<Vec<Turn>> {
        let mut runs = Vec::with_capacity(gaps.len() + 1);
        let mut run = Vec::new();
        let mut next = 0;
        for &t in turns {
            while next < gaps.len() && gaps[next].1 <= t.u {
                // a gap ends before this sample: close the run at its start, open one at its end
                let (lo, hi) = gaps[next];
                if run.last().is_some_and(|r: &Turn| r.u < lo) {
                    run.push(self.turn_at(lo));
                }
                if run.len() >= 2 {
                    runs.push(std::mem::take(&mut run));
                }
                run.clear();
                if hi < t.u {
                    run.push(self.turn_at(hi));
                }
                next += 1;
            }
            if next < gaps.len() && t.u > gaps[next].0 {
                continue; // inside a gap
            }
            run.push(t);
        }
        if next < gaps.len() && run.last().is_some_and(|r| r.u < gaps[next].0) {
            run.push(self.turn_at(gaps[next].0));
        }
        if run.len() >= 2 {
            runs.push(run);
        }
        runs
    }

    /// The rotation at `u`.
    fn turn_at(&self, u: f64) -> Turn {
        Turn {
            u,
            rotation: self.method.at(u).rotation,
        }
    }

    /// The rotation from `a` to `b` added to `rates`, halved until it agrees with the sum
    /// over its halves.
    fn rotation(&self, a: Turn, b: Turn, depth: u32, rates: &mut Rates) {
        let m = self.turn_at(0.5 * (a.u + b.u));
        self.rotation_of_halves(a, m, b, depth, rates);
    }

    /// The rotation from `a` to `b` through `m` added to `rates`: the sum over the halves,
    /// corrected as Richardson would (the chords fall short of the turn by their length
    /// squared: by a third of what halving gained), where the correction is within
    /// [`ROTATION_TOLERANCE`] of it; else each half again.
    fn rotation_of_halves(&self, a: Turn, m: Turn, b: Turn, depth: u32, rates: &mut Rates) {
        let whole = rotation_angle_between(a.rotation, b.rotation);
        let (first, second) = (
            rotation_angle_between(a.rotation, m.rotation),
            rotation_angle_between(m.rotation, b.rotation),
        );
        let halves = first + second;
        let correction = (halves - whole) / 3.0;
        if correction.abs() <= ROTATION_TOLERANCE * halves || depth >= MAX_DEPTH {
            rates.total += halves + correction;
            rates.error += correction.abs();
            for (p, q, angle) in [(a, m, first), (m, b, second)] {
                let (per_length, per_u) = self.speeds(p.u, q.u, angle);
                rates.offer((p, q), per_length, per_u);
            }
            return;
        }
        self.rotation(a, m, depth + 1, rates);
        self.rotation(m, b, depth + 1, rates);
    }

    /// The frame's rotation by `angle` (radians) from `a` to `b` (in `u`) per unit of arc
    /// length and per unit of `u` (the arc length of a short piece from the curve's speed
    /// at its middle).
    fn speeds(&self, a: f64, b: f64, angle: f64) -> (f64, f64) {
        let du = b - a;
        if du <= 0.0 {
            return (0.0, 0.0);
        }
        let per_u = angle / du;
        let speed = self.path.speed(0.5 * (a + b));
        (if speed > 0.0 { per_u / speed } else { 0.0 }, per_u)
    }

    /// The largest of `speed` (`speeds`' first or second) about the piece `a` to `b`,
    /// halved towards the faster half to [`U_TOLERANCE`]: where (`u`) and how fast
    /// (radians a unit); `None` where the frame jumps there.
    fn peak(&self, a: Turn, b: Turn, per_u: bool) -> Option<(f64, f64)> {
        let speed = |p: Turn, q: Turn| {
            let angle = rotation_angle_between(p.rotation, q.rotation);
            let (length, u) = self.speeds(p.u, q.u, angle);
            if per_u { u } else { length }
        };
        let (a, b) = toward_steepest((a, b), |u| self.turn_at(u), |t| t.u, speed);
        (rotation_angle_between(a.rotation, b.rotation) <= JUMP)
            .then(|| (0.5 * (a.u + b.u), speed(a, b)))
    }

    /// The largest speed per unit of arc length (`per_u` false) or of `u` of the
    /// `candidates`: where and how fast (radians a unit), and the jumps of the frame passed
    /// over on the way (radians).
    fn fastest(&self, candidates: &[(f64, Turn, Turn)], per_u: bool) -> ((f64, f64), f64) {
        let mut jumps = 0.0;
        for &(_, a, b) in candidates {
            match self.peak(a, b, per_u) {
                Some(peak) => return (peak, jumps),
                None => jumps += rotation_angle_between(a.rotation, b.rotation),
            }
        }
        ((0.0, 0.0), jumps)
    }
}

/// The rotation of a method at one `u`.
#[derive(Debug, Clone, Copy)]
struct Turn {
    u: f64,
    rotation: DQuat,
}

impl From<Sample> for Turn {
    fn from(s: Sample) -> Turn {
        Turn {
            u: s.u,
            rotation: s.rotation,
        }
    }
}

/// The total rotation being summed and the fastest pieces so far.
#[derive(Default)]
struct Rates {
    /// Radians.
    total: f64,
    /// Radians.
    error: f64,
    /// The fastest pieces by their speed per unit of arc length, fastest first, at most
    /// [`CANDIDATES`].
    fastest_length: Vec<(f64, Turn, Turn)>,
    /// The same by their speed per unit of `u`.
    fastest_u: Vec<(f64, Turn, Turn)>,
}

impl Rates {
    /// The piece `a` to `b`, turning at `per_length` and `per_u` radians a unit, a candidate
    /// for the fastest.
    fn offer(&mut self, (a, b): (Turn, Turn), per_length: f64, per_u: f64) {
        for (list, speed) in [
            (&mut self.fastest_length, per_length),
            (&mut self.fastest_u, per_u),
        ] {
            if list.len() == CANDIDATES && list.last().is_some_and(|(s, _, _)| *s >= speed) {
                continue;
            }
            let at = list.partition_point(|(s, _, _)| *s >= speed);
            list.insert(at, (speed, a, b));
            list.truncate(CANDIDATES);
        }
    }
}

/// The twist's turn from `a` to `b` per unit of arc length, radians (0 where they stand at
/// one place).
fn rate(a: Sample, b: Sample) -> f64 {
    let ds = b.s - a.s;
    if ds > 0.0 {
        wrap_angle(b.twist - a.twist).abs() / ds
    } else {
        0.0
    }
}

/// The piece `(a, b)` halved towards its steeper half (by `steepness`, larger first) until
/// it is shorter than [`U_TOLERANCE`] in `u`: the place where a turn is fastest. `at` makes
/// the sample at a `u`, `u_of` reads it back.
fn toward_steepest<T: Copy>(
    (mut a, mut b): (T, T),
    at: impl Fn(f64) -> T,
    u_of: impl Fn(&T) -> f64,
    steepness: impl Fn(T, T) -> f64,
) -> (T, T) {
    while u_of(&b) - u_of(&a) > U_TOLERANCE {
        let m = at(0.5 * (u_of(&a) + u_of(&b)));
        if steepness(a, m) >= steepness(m, b) {
            b = m;
        } else {
            a = m;
        }
    }
    (a, b)
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::frames::FrameOptions;
    use crate::{Path, UniformCubicBSpline};

    fn turning_of(path: &Path, method: Method) -> Turning {
        let methods = EveryMethod::new(path, &FrameOptions::default());
        turning(&methods, &FlipOptions::default())
            .into_iter()
            .find(|t| t.method == method)
            .expect("every method")
    }

    /// A planar S in the plane `z = 0`, not symmetric, so that its inflection falls
    /// between the detection grid's samples.
    fn s_curve() -> Path {
        let points = [
            [0.0, 0.0],
            [1.0, 1.3],
            [2.2, 1.6],
            [3.1, 0.4],
            [4.3, -1.1],
            [5.0, -1.2],
            [6.4, 0.0],
        ]
        .map(|[x, y]| DVec3::new(x, y, 0.0))
        .to_vec();
        Path::new(UniformCubicBSpline::new(points, false).unwrap())
    }

    #[test]
    fn frenet_turns_over_at_the_inflection_found_to_the_tolerance() {
        let path = s_curve();
        // the inflection, independently: where (p' × p'')·z changes sign
        let bend = |u: f64| {
            let p = path.eval(u);
            p.d1.cross(p.d2).z
        };
        let (mut lo, mut hi) = (0.5, 3.5);
        assert!(bend(lo) * bend(hi) < 0.0);
        while hi - lo > 1e-13 {
            let m = 0.5 * (lo + hi);
            if bend(lo) * bend(m) <= 0.0 {
                hi = m
            } else {
                lo = m
            }
        }
        let inflection = 0.5 * (lo + hi);
        let grid = DETECTION_SAMPLES_PER_SEGMENT as f64;
        let nearest = (inflection * grid).round() / grid;
        assert!(
            (inflection - nearest).abs() > 0.01,
            "between two samples: {inflection}"
        );
        let frenet = turning_of(&path, Method::Frenet);
        let [flip] = frenet.flips[..] else {
            panic!("one flip: {:?}", frenet.flips);
        };
        assert!(
            (flip.at.u - inflection).abs() < 1e-8,
            "{} vs {inflection}",
            flip.at.u
        );
        assert!(
            (flip.degrees - 180.0).abs() < 1.0,
            "a half turn: {}",
            flip.degrees
        );
        assert!(
            flip.width_u <= 2.0 * U_TOLERANCE,
            "a discontinuity: {}",
            flip.width_u
        );
        assert_eq!(flip.rule, Some(Method::Frenet.breaks_at()));
        // the others have none on a flat S, and rmf never does
        for m in [Method::Rmf, Method::AxisAngle, Method::WorldUp] {
            assert!(turning_of(&path, m).flips.is_empty(), "{m}");
        }
    }

    #[test]
    fn a_smooth_roll_of_90_degrees_a_tenth_of_the_path_is_no_flip() {
        // a helix: frenet rolls against rmf at its torsion, 90° over each tenth of it
        let c = 1.5f64;
        let points: Vec<DVec3> = (0..=60)
            .map(|k| {
                let t = f64::from(k) * std::f64::consts::TAU * 3.0 / 60.0;
                DVec3::new(t.cos(), t.sin(), c * t)
            })
            .collect();
        let path = Path::new(UniformCubicBSpline::new(points, false).unwrap());
        let frenet = turning_of(&path, Method::Frenet);
        assert!(frenet.flips.is_empty(), "{:?}", frenet.flips);
        // the roll there, measured here: the twist against rmf across the middle tenth
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        let twist = |u: f64| {
            let (o, r) = (
                methods.get(Method::Frenet).at(u),
                methods.get(Method::Rmf).at(u),
            );
            signed_angle_about(r.frame.up, o.frame.up, o.frame.forward)
        };
        let (from, to) = (
            path.param_at(0.45 * path.length()),
            path.param_at(0.55 * path.length()),
        );
        let mut turned = 0.0;
        for k in 0..1000 {
            let (a, b) = (
                from + (to - from) * f64::from(k) / 1000.0,
                from + (to - from) * f64::from(k + 1) / 1000.0,
            );
            turned += wrap_angle(twist(b) - twist(a));
        }
        assert!(turned.abs().to_degrees() > 80.0, "{}", turned.to_degrees());
        // and the total: the rotation summed finely, here, agrees with the one found
        let (n, rotation) = (20_000, methods.get(Method::Frenet));
        let mut total = 0.0;
        for k in 0..n {
            let (a, b) = (
                path.u_max() * f64::from(k) / f64::from(n),
                path.u_max() * f64::from(k + 1) / f64::from(n),
            );
            total += rotation_angle_between(rotation.at(a).rotation, rotation.at(b).rotation);
        }
        let found = frenet.total_rotation_deg;
        assert!(
            (found - total.to_degrees()).abs() < 1e-3 * found,
            "{found} vs {}",
            total.to_degrees()
        );
        assert!(frenet.total_tolerance_deg < 1e-3 * found);
    }

    #[test]
    fn the_largest_speed_is_where_the_fine_sampling_finds_it() {
        let path = s_curve();
        let rmf = turning_of(&path, Method::Rmf);
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        let o = methods.get(Method::Rmf);
        let n = 200_000;
        let mut best = (0.0, 0.0);
        for k in 0..n {
            let (a, b) = (
                path.u_max() * f64::from(k) / f64::from(n),
                path.u_max() * f64::from(k + 1) / f64::from(n),
            );
            let speed = rotation_angle_between(o.at(a).rotation, o.at(b).rotation) / (b - a);
            if speed > best.0 {
                best = (speed, 0.5 * (a + b));
            }
        }
        let found = rmf.max_speed_deg_per_u.to_radians();
        assert!(
            (found - best.0).abs() < 1e-3 * best.0,
            "{found} vs {}",
            best.0
        );
        assert!(
            (rmf.max_speed_u_at.u - best.1).abs() < 1e-3,
            "{} vs {}",
            rmf.max_speed_u_at.u,
            best.1
        );
    }
}
