//! The `banked` frame: the `world-up` frame rolled into turns as an aircraft banks in a
//! coordinated turn.
//!
//! Moving at speed `v` along a curve of curvature vector `κ N`, the object needs the
//! centripetal acceleration `v² κ N`. In a coordinated turn lift provides it together with
//! gravity `g`, which tilts the up vector towards the centre of the turn by
//!
//! ```text
//! φ = atan(v² κ_lat / g),    κ_lat = κ N · left
//! ```
//!
//! (the bank angle of a coordinated, level turn: the lift balances gravity vertically and
//! supplies the centripetal force sideways, `tan φ = v² / (g r)`; see e.g. the FAA's
//! *Pilot's Handbook of Aeronautical Knowledge*, FAA-H-8083-25C, chapter 5,
//! Aerodynamics of Flight, "Forces in Turns", <https://www.faa.gov/regulations_policies/handbooks_manuals/aviation/phak>)
//! where `left` is the world-up frame's left axis, so only the sideways part of the turn
//! banks (pulling up or diving does not). The raw angle is smoothed by a moving average over
//! the distance travelled in [`BankOptions::smoothing`] seconds (applied twice, a triangular
//! window), then limited softly to [`BankOptions::max_roll`]: unchanged up to 3/4 of the
//! limit, compressed by a `tanh` above it so that it approaches the limit smoothly.
//! Positive angles lower the left wing (see [`Frame::rolled`](super::Frame::rolled)).
//!
//! The profile is computed once on a grid of 32 samples per segment and interpolated
//! linearly in `u`. Its smoothing runs along the whole path, so preparing `banked` makes
//! the whole [grid](super::grid) of `world-up` first (the frames whose left axis decides
//! which way a turn banks); a query is that grid's world-up step, rolled.

use std::sync::Arc;

use glam::{DQuat, DVec3};

use super::grid::{Knot, Rule, Step};
use super::propagation::{Prepared, Table, Walker};
use super::world_up::{self, WorldUp};
use super::{BankOptions, Frame, FrameOptions, Near, Orientation, Setup};
use crate::numerics::signed_angle_about;
use crate::path::Path;

const SAMPLES_PER_SEGMENT: usize = 32;

/// The world-up frame rolled by the bank profile, as a [`Rule`] of the grid: its steps
/// along the grid are world-up's (the knots hold the frame before the roll), its queries
/// rolled.
#[derive(Debug, Clone)]
struct Banked {
    world_up: WorldUp,
    profile: BankProfile,
}

impl Rule for Banked {
    const REFINES_ON_TANGENT: bool = WorldUp::REFINES_ON_TANGENT;
    const MAX_TURN: f64 = WorldUp::MAX_TURN;
    type Sample = <WorldUp as Rule>::Sample;

    #[inline(always)]
    fn sample(&self, path: &Path, u: f64) -> Self::Sample {
        self.world_up.sample(path, u)
    }

    #[inline(always)]
    fn tangent(sample: &Self::Sample) -> Option<DVec3> {
        WorldUp::tangent(sample)
    }

    #[inline(always)]
    fn step(&self, sample: &Self::Sample, forward: DVec3, knot: &Knot, first: bool) -> Step {
        self.world_up.step(sample, forward, knot, first)
    }

    #[inline(always)]
    fn query(&self, u: f64, sample: &Self::Sample, forward: DVec3, knot: &Knot) -> Step {
        let step = self.world_up.step(sample, forward, knot, false);
        Step {
            frame: step.frame.rolled(self.profile.roll_at(u)),
            ..step
        }
    }
}

/// `banked` prepared on a path when first asked ([`Lazy`]).
pub(super) fn prepare(setup: &Setup<'_>) -> Arc<dyn Prepared> {
    Arc::new(Lazy {
        path: setup.path.clone(),
        options: *setup.options,
        first_stretch_shift: setup.first_stretch_shift,
        made: std::sync::OnceLock::new(),
    })
}

/// `banked` prepared when first asked: its profile is made from the world-up frames of
/// the whole path, which an orienter that is never asked (the viewer's, while a point of a
/// long path is dragged and only another method is shown) should not cost.
#[derive(Debug)]
struct Lazy {
    path: Path,
    options: FrameOptions,
    first_stretch_shift: u32,
    made: std::sync::OnceLock<Arc<dyn Prepared>>,
}

impl Lazy {
    fn get(&self) -> &Arc<dyn Prepared> {
        self.made.get_or_init(|| {
            prepare_whole(&Setup::new(
                &self.path,
                &self.options,
                self.first_stretch_shift,
            ))
        })
    }
}

impl Prepared for Lazy {
    fn at(&self, u: f64) -> Orientation {
        self.get().at(u)
    }

    fn rotations_into(&self, us: &[f64], out: &mut Vec<DQuat>) {
        self.get().rotations_into(us, out);
    }

    fn falls_back(&self, u: f64) -> bool {
        self.get().falls_back(u)
    }

    fn walk(self: Arc<Self>) -> Box<dyn Walker> {
        self.get().clone().walk()
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn closing_twist(&self) -> Option<f64> {
        self.get().closing_twist()
    }

    #[cfg(test)]
    fn stretches_made(&self) -> usize {
        self.get().stretches_made()
    }
}

/// `banked` prepared on a path now: the world-up grid made whole, the profile from its
/// frames, and the same grid answering with the roll.
fn prepare_whole(setup: &Setup<'_>) -> Arc<dyn Prepared> {
    let world = Table::new(setup.path, world_up::grid(setup), setup.first_stretch_shift);
    world.make_whole();
    let us = BankProfile::params(setup.path);
    let mut frames = Vec::with_capacity(us.len());
    world.frames_into(&us, &mut frames);
    let profile = BankProfile::new(setup.path, &us, &frames, &setup.options.bank);
    Arc::new(world.map(|grid| grid.with_rule(|world_up| Banked { world_up, profile })))
}

/// Roll angle as a function of `u`, sampled uniformly in `u`.
#[derive(Debug, Clone)]
struct BankProfile {
    per_unit: f64,
    roll: Vec<f64>,
}

impl BankProfile {
    /// Where the profile is sampled on `path`: [`SAMPLES_PER_SEGMENT`] a segment, from 0
    /// to `u_max`.
    fn params(path: &Path) -> Vec<f64> {
        let n = path.curve().segment_count() * SAMPLES_PER_SEGMENT;
        (0..=n)
            .map(|i| i as f64 / SAMPLES_PER_SEGMENT as f64)
            .collect()
    }

    /// The profile on `path` sampled at `us` ([`params`](Self::params)), where the
    /// world-up frames the roll turns are `world_frames` (their left axes decide which way
    /// a turn banks).
    fn new(path: &Path, us: &[f64], world_frames: &[Frame], options: &BankOptions) -> Self {
        let curve = path.curve();
        let per_unit = SAMPLES_PER_SEGMENT as f64;
        let v = options.speed_on(path);
        let g = options.gravity;
        let k = curve.direction_scale();
        let s = path.lengths_at_sorted(us.iter().copied());
        let mut raw = Vec::with_capacity(us.len());
        for (&u, frame) in us.iter().zip(world_frames) {
            let p = curve.eval(u);
            let forward = curve.unit_tangent_from(p.d1, u).unwrap_or(DVec3::Z);
            let (d1, d2) = (p.d1 * k, p.d2 * k);
            let speed2 = d1.length_squared();
            // κN = (p'' - T (T·p'')) / |p'|^2, in world units: the scale k comes back once
            let kappa = if speed2 > crate::numerics::TINY_SQUARED_LENGTH {
                (d2 - forward * forward.dot(d2)) * (k / speed2)
            } else {
                DVec3::ZERO
            };
            let lateral = v * (v * kappa.dot(frame.left())); // this order keeps tiny units from underflowing
            let phi = if g > 0.0 && lateral.is_finite() {
                lateral.atan2(g)
            } else {
                0.0
            };
            raw.push(phi);
        }
        let window = v * options.smoothing;
        let period = curve.is_closed().then(|| path.length());
        let mut roll = raw;
        if window > 0.0 && window.is_finite() {
            roll = moving_average(&s, &roll, window, period);
            roll = moving_average(&s, &roll, window, period);
        }
        let max = options.max_roll.abs();
        for r in &mut roll {
            *r = soft_limit(*r, max);
        }
        Self { per_unit, roll }
    }

    /// The roll angle at `u`, radians.
    fn roll_at(&self, u: f64) -> f64 {
        let x = (u * self.per_unit).max(0.0);
        let last = self.roll.len() - 1;
        let i = (x.floor() as usize).min(last.saturating_sub(1));
        let f = (x - i as f64).clamp(0.0, 1.0);
        if last == 0 {
            return self.roll[0];
        }
        self.roll[i] * (1.0 - f) + self.roll[i + 1] * f
    }
}

/// The share of the limit below which angles pass unchanged.
const KNEE: f64 = 0.75;

/// Limits `angle` to `[-max, max]` smoothly: unchanged up to `KNEE * max`, then compressed by
/// a `tanh` that meets the identity with slope 1 (C1) and approaches `max`.
fn soft_limit(angle: f64, max: f64) -> f64 {
    if max <= 0.0 {
        return 0.0;
    }
    let knee = KNEE * max;
    let a = angle.abs();
    if a <= knee {
        return angle;
    }
    let room = max - knee;
    angle.signum() * (knee + room * ((a - knee) / room).tanh())
}

/// Moving average of samples `y` at increasing positions `s` over a centred window of width
/// `w`, using the trapezoid integral of `y`. Open ends average over the part of the window
/// that lies on the path; with `period` the samples wrap around.
fn moving_average(s: &[f64], y: &[f64], w: f64, period: Option<f64>) -> Vec<f64> {
    // Extend periodic data by one period on each side (the last sample repeats the first).
    let (xs, ys): (Vec<f64>, Vec<f64>) = match period {
        Some(l) if l > 0.0 => {
            let mut xs = Vec::with_capacity(s.len() * 3);
            let mut ys = Vec::with_capacity(s.len() * 3);
            for shift in [-l, 0.0, l] {
                for (a, b) in s.iter().zip(y) {
                    xs.push(a + shift);
                    ys.push(*b);
                }
            }
            (xs, ys)
        }
        _ => (s.to_vec(), y.to_vec()),
    };
    let mut cumulative = vec![0.0; xs.len()];
    for i in 1..xs.len() {
        cumulative[i] = cumulative[i - 1] + 0.5 * (ys[i] + ys[i - 1]) * (xs[i] - xs[i - 1]);
    }
    // ∫ y up to x, by the trapezoid rule, with a cursor that only moves forward: the window
    // ends increase with the samples, so each cursor walks the data once
    let integral = |x: f64, cursor: &mut usize| -> f64 {
        while *cursor < xs.len() && xs[*cursor] <= x {
            *cursor += 1;
        }
        let j = *cursor;
        if j == 0 {
            return cumulative[0];
        }
        if j >= xs.len() {
            return cumulative[xs.len() - 1];
        }
        let (x0, x1) = (xs[j - 1], xs[j]);
        let f = if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.0 };
        let y_at = ys[j - 1] + (ys[j] - ys[j - 1]) * f;
        cumulative[j - 1] + 0.5 * (ys[j - 1] + y_at) * (x - x0)
    };
    let (lo_end, hi_end) = (xs[0], xs[xs.len() - 1]);
    let (mut lo_cursor, mut hi_cursor) = (0, 0);
    s.iter()
        .zip(y)
        .map(|(&x, &yv)| {
            let a = (x - 0.5 * w).max(lo_end);
            let b = (x + 0.5 * w).min(hi_end);
            if b - a > 0.0 {
                (integral(b, &mut hi_cursor) - integral(a, &mut lo_cursor)) / (b - a)
            } else {
                yv
            }
        })
        .collect()
}

/// banked's nearness to breaking: its bank angle `b` (against the world-up frame) over 90°,
/// or world-up's where that is nearer (banked is world-up rolled: it breaks where world-up
/// does too).
pub(super) fn danger(near: &Near<'_>) -> f64 {
    let frame = &near.orientation.frame;
    let bank = signed_angle_about(near.world_up.frame.up, frame.up, frame.forward)
        .to_degrees()
        .abs()
        / 90.0;
    bank.max(world_up::danger(near))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn soft_limit_is_identity_below_the_knee_and_bounded_above() {
        let max = 1.0;
        assert_eq!(soft_limit(0.5, max), 0.5);
        assert_eq!(soft_limit(-0.75, max), -0.75);
        for a in [0.8, 1.0, 2.0, 10.0, 1e6] {
            let l = soft_limit(a, max);
            assert!(l <= max && l > 0.75 && l <= a, "{a} -> {l}");
            assert_eq!(soft_limit(-a, max), -l);
        }
        // slope 1 at the knee
        let h = 1e-7;
        assert!(((soft_limit(0.75 + h, max) - 0.75) / h - 1.0).abs() < 1e-6);
    }

    #[test]
    fn moving_average_keeps_constants_and_lines() {
        let s: Vec<f64> = (0..50).map(|i| (i as f64).powf(1.3)).collect();
        let c = moving_average(&s, &vec![2.0; 50], 5.0, None);
        assert!(c.iter().all(|v| (v - 2.0).abs() < 1e-12));
        // a linear function is reproduced away from the ends
        let y: Vec<f64> = s.iter().map(|x| 3.0 * x + 1.0).collect();
        let l = moving_average(&s, &y, 4.0, None);
        for i in 10..40 {
            assert!((l[i] - y[i]).abs() < 1e-9, "{i}: {} vs {}", l[i], y[i]);
        }
    }
}
