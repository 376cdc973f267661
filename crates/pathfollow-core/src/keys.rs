//! Orientation keys and the ways to interpolate between them (assignment 1.3: "changing
//! orientation means interpolating between given orientations"), measured against the exact
//! frame of the method that gave the keys.
//!
//! [`Keys`] takes a method's orientation at `K` keys a segment (`u = k/K`) and gives back an
//! orientation at any `u` in one of four [`Interpolation`]s: Euler angles linearly, the
//! quaternions normalized-linearly (nlerp), slerp, and Shoemake's squad, a C¹ spherical
//! cubic. [`compare_keys`] reports, per method and way, the worst and mean angle from the
//! exact frame, and where the motion passes by the Euler sequence's gimbal lock.
//!
//! Orders of accuracy, for smooth motion and a key spacing `h`: Euler linear and nlerp and
//! slerp are second order (error `O(h²)`, a quarter when `K` doubles), squad third order
//! (`O(h³)`: its intermediate quaternions make central-difference tangents, and the end
//! keys take their neighbour's second difference). A cubic B-spline is only C² where its
//! segments join, so a frame's angular acceleration may jump there; next to the joins
//! squad's error is second order too (about half of slerp's), third order elsewhere, so its
//! mean error still falls about 8x when `K` doubles. Euler angles move fast near gimbal lock,
//! where the first and third axes line up: their linear interpolation strays far from the
//! motion there, however many keys.
//!
//! ```
//! use pathfollow_core::{builtin, forms::EulerSequence, keys::{Interpolation, Keys},
//!     numerics::rotation_angle_between, FrameOptions, Method, Orienter, Path};
//!
//! let path = Path::new(builtin::spiral());
//! let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
//! let keys = Keys::new(&rmf, 4, EulerSequence::YAW_PITCH_ROLL);
//! let exact = rmf.at(2.3).rotation;
//! let slerp = rotation_angle_between(keys.at(Interpolation::Slerp, 2.3), exact);
//! let squad = rotation_angle_between(keys.at(Interpolation::Squad, 2.3), exact);
//! assert!(squad < slerp && slerp < 0.01);
//! ```

use glam::{DQuat, DVec3};
use serde::Serialize;

use crate::compare::Place;
use crate::flips::{self, FlipOptions};
use crate::forms::EulerSequence;
use crate::frames::{EveryMethod, Method, Orienter};
use crate::numerics::{rotation_angle_between, same_hemisphere};
use crate::parallel::{join, map_each};

/// A way to interpolate between two orientation keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Interpolation {
    /// The three Euler angles of the keys' sequence, each linearly (unwrapped, so that each
    /// angle takes the short way round from one key to the next).
    Euler,
    /// The quaternions linearly, then normalized: slerp's path at an uneven rate.
    Nlerp,
    /// Spherical linear interpolation: the shortest arc at constant angular speed.
    Slerp,
    /// Shoemake's spherical quadrangle (1987): slerp between two slerps, with intermediate
    /// quaternions `s_i = q_i exp(-(log(q_i⁻¹ q_(i+1)) + log(q_i⁻¹ q_(i-1))) / 4)` that make
    /// it C¹ across keys.
    Squad,
}

impl Interpolation {
    /// All four, in the order of the reports.
    pub const ALL: [Interpolation; 4] = [
        Interpolation::Euler,
        Interpolation::Nlerp,
        Interpolation::Slerp,
        Interpolation::Squad,
    ];

    /// The name in reports and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Euler => "euler",
            Interpolation::Nlerp => "nlerp",
            Interpolation::Slerp => "slerp",
            Interpolation::Squad => "squad",
        }
    }
}

/// The logarithm of a unit quaternion: half its angle times its axis.
fn log(q: DQuat) -> DVec3 {
    let q = same_hemisphere(q, DQuat::IDENTITY);
    let v = DVec3::new(q.x, q.y, q.z);
    let sin = v.length();
    if sin < 1e-300 {
        return v;
    }
    v * (sin.atan2(q.w) / sin)
}

/// The exponential of a pure quaternion `v`: the rotation by `2|v|` about `v`.
fn exp(v: DVec3) -> DQuat {
    let angle = v.length();
    if angle < 1e-300 {
        return DQuat::IDENTITY;
    }
    let axis = v * (angle.sin() / angle);
    DQuat::from_xyzw(axis.x, axis.y, axis.z, angle.cos())
}

/// One method's orientation at `K` keys a segment, ready to be interpolated.
#[derive(Debug, Clone)]
pub struct Keys {
    per_segment: usize,
    /// The keys' rotations, each on the hemisphere of the one before.
    rotations: Vec<DQuat>,
    /// Squad's intermediate quaternion of each key.
    squad: Vec<DQuat>,
    /// The keys' Euler angles, radians, unwrapped along the keys.
    euler: Vec<[f64; 3]>,
    sequence: EulerSequence,
}

impl Keys {
    /// The keys of `orienter` at `u = k / per_segment`, `k = 0 ..= per_segment × segments`,
    /// with Euler angles in `sequence`. `per_segment` is at least 1.
    #[must_use]
    pub fn new(orienter: &Orienter, per_segment: usize, sequence: EulerSequence) -> Keys {
        let per_segment = per_segment.max(1);
        let count = per_segment * orienter.path().curve().segment_count() + 1;
        let us: Vec<f64> = (0..count).map(|k| k as f64 / per_segment as f64).collect();
        let mut rotations = Vec::with_capacity(count);
        orienter.walk().rotations_into(&us, &mut rotations);
        for k in 1..count {
            rotations[k] = same_hemisphere(rotations[k], rotations[k - 1]);
        }
        // body-frame second differences, the end keys taking their neighbour's
        let second: Vec<DVec3> = (0..count)
            .map(|k| {
                let inner = k.clamp(1, count.saturating_sub(2).max(1));
                if count < 3 {
                    return DVec3::ZERO;
                }
                let q = rotations[inner];
                log(q.conjugate() * rotations[inner + 1])
                    + log(q.conjugate() * rotations[inner - 1])
            })
            .collect();
        let squad = rotations
            .iter()
            .zip(&second)
            .map(|(&q, &l)| (q * exp(-l / 4.0)).normalize())
            .collect();
        let mut euler: Vec<[f64; 3]> = Vec::with_capacity(count);
        for &q in &rotations {
            let mut angles = sequence.angles(q).radians;
            if let Some(before) = euler.last() {
                for (a, b) in angles.iter_mut().zip(before) {
                    *a = b + crate::numerics::wrap_angle(*a - b);
                }
            }
            euler.push(angles);
        }
        Keys {
            per_segment,
            rotations,
            squad,
            euler,
            sequence,
        }
    }

    /// Keys a segment.
    #[must_use]
    pub fn per_segment(&self) -> usize {
        self.per_segment
    }

    /// The number of keys.
    #[must_use]
    pub fn len(&self) -> usize {
        self.rotations.len()
    }

    /// Whether there are no keys (never: a path has a segment).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.rotations.is_empty()
    }

    /// The key interval of `u` and the place in it, `t` in `[0, 1]`.
    fn interval(&self, u: f64) -> (usize, f64) {
        let last = self.rotations.len() - 1;
        let x = (u * self.per_segment as f64).clamp(0.0, last as f64);
        let k = (x.floor() as usize).min(last.saturating_sub(1));
        (k, x - k as f64)
    }

    /// The orientation at `u` interpolated `way` between the keys around it.
    #[must_use]
    pub fn at(&self, way: Interpolation, u: f64) -> DQuat {
        let (k, t) = self.interval(u);
        if self.rotations.len() == 1 {
            return self.rotations[0];
        }
        let (a, b) = (self.rotations[k], self.rotations[k + 1]);
        match way {
            Interpolation::Euler => {
                let (e0, e1) = (self.euler[k], self.euler[k + 1]);
                self.sequence
                    .rotation(std::array::from_fn(|i| e0[i] + (e1[i] - e0[i]) * t))
            }
            Interpolation::Nlerp => (a * (1.0 - t) + b * t).normalize(),
            Interpolation::Slerp => a.slerp(b, t),
            Interpolation::Squad => {
                let (sa, sb) = (self.squad[k], self.squad[k + 1]);
                a.slerp(b, t).slerp(sa.slerp(sb, t), 2.0 * t * (1.0 - t))
            }
        }
    }
}

/// Where the motion counts as passing by gimbal lock: its middle Euler angle within this
/// much of the singularity, degrees.
pub const NEAR_LOCK_DEG: f64 = 1.0;

/// Samples between two keys where the interpolations are measured.
pub const SAMPLES_BETWEEN_KEYS: usize = 16;

/// How one way of interpolating keys does against the exact frames.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WayReport {
    /// The way.
    pub way: Interpolation,
    /// The largest angle between the interpolated and the exact orientation, degrees.
    pub max_deg: f64,
    /// Where it is.
    pub max_at: Place,
    /// The mean angle over the samples, degrees.
    pub mean_deg: f64,
    /// Whether the worst place is the method's own doing: within a key's spacing of one
    /// of its flips ([`MethodKeys::flips_u`]) or where it falls back. No interpolation of
    /// keys follows a frame that jumps between them.
    pub at_own_flip: bool,
}

/// One method's keys, each way.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodKeys {
    /// The method.
    pub method: Method,
    /// One report per [`Interpolation`], in the order of [`Interpolation::ALL`].
    pub ways: Vec<WayReport>,
    /// Where the exact motion passes within [`NEAR_LOCK_DEG`] of the Euler sequence's gimbal
    /// lock (the closest sample of each pass), `u`.
    pub gimbal_lock_u: Vec<f64>,
    /// Where the method itself flips ([`crate::flips`], at the default threshold and
    /// window), `u`.
    pub flips_u: Vec<f64>,
    /// How many of the measured samples the method falls back at (its rule undefined
    /// there).
    pub fallbacks: usize,
}

/// Every method's keys compared ([`compare_keys`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyComparison {
    /// Keys a segment.
    pub keys_per_segment: usize,
    /// Samples measured between two keys.
    pub samples_between_keys: usize,
    /// The Euler sequence of [`Interpolation::Euler`], as SciPy writes it.
    pub euler: String,
    /// One entry per method, in the order of [`Method::ALL`].
    pub methods: Vec<MethodKeys>,
}

/// Each method's keys at `per_segment` a segment, interpolated each way and measured against
/// the method's exact frames at [`SAMPLES_BETWEEN_KEYS`] places between every two keys (the
/// methods on threads of their own), with the method's own flips, which no way can follow.
#[must_use]
pub fn compare_keys(
    methods: &EveryMethod,
    per_segment: usize,
    sequence: EulerSequence,
) -> KeyComparison {
    let path = methods.path();
    let (flips, measured) = join(
        || flips::flips(methods, &FlipOptions::default()),
        || map_each(methods.orienters(), |o| measure(o, per_segment, sequence)),
    );
    let spacing = 1.0 / per_segment as f64;
    let reports = measured
        .into_iter()
        .map(|m| {
            let flips_u: Vec<f64> = flips
                .iter()
                .filter(|f| f.method == m.method)
                .map(|f| f.at.u)
                .collect();
            let at_flip = |u: f64| flips_u.iter().any(|&f| (f - u).abs() <= spacing);
            MethodKeys {
                method: m.method,
                ways: Interpolation::ALL
                    .into_iter()
                    .enumerate()
                    .map(|(w, way)| {
                        let (error, u) = m.worst[w];
                        WayReport {
                            way,
                            max_deg: error.to_degrees(),
                            max_at: Place::on(path, u),
                            mean_deg: (m.sums[w] / m.samples as f64).to_degrees(),
                            at_own_flip: at_flip(u) || m.fallback_u.contains(&u),
                        }
                    })
                    .collect(),
                gimbal_lock_u: m.lock_passes,
                flips_u,
                fallbacks: m.fallbacks,
            }
        })
        .collect();
    KeyComparison {
        keys_per_segment: per_segment,
        samples_between_keys: SAMPLES_BETWEEN_KEYS,
        euler: sequence.to_string(),
        methods: reports,
    }
}

/// One method's keys measured: the worst error (radians) and its `u` and the sum of the
/// errors each way, the samples, the passes by gimbal lock, and the fallbacks (with the
/// worst places among them).
struct Measured {
    method: Method,
    worst: [(f64, f64); 4],
    sums: [f64; 4],
    samples: usize,
    lock_passes: Vec<f64>,
    fallbacks: usize,
    fallback_u: Vec<f64>,
}

/// `orienter`'s keys at `per_segment` a segment measured each way ([`compare_keys`]).
fn measure(orienter: &Orienter, per_segment: usize, sequence: EulerSequence) -> Measured {
    let keys = Keys::new(orienter, per_segment, sequence);
    let intervals = keys.len() - 1;
    let samples = intervals * SAMPLES_BETWEEN_KEYS + 1;
    let mut worst = [(0.0_f64, 0.0_f64); 4];
    let mut sums = [0.0_f64; 4];
    let mut lock_passes = Vec::new();
    // (u, distance) of the closest sample of the pass under way
    let mut pass: Option<(f64, f64)> = None;
    let near = NEAR_LOCK_DEG.to_radians();
    let (mut fallbacks, mut fallback_u) = (0, Vec::new());
    let mut walk = orienter.walk();
    let (mut us, mut exact) = (Vec::new(), Vec::new());
    let batch = 4096;
    for start in (0..samples).step_by(batch) {
        us.clear();
        us.extend(
            (start..(start + batch).min(samples))
                .map(|i| i as f64 / (SAMPLES_BETWEEN_KEYS * keys.per_segment) as f64),
        );
        exact.clear();
        walk.orientations_into(&us, &mut exact);
        for (&u, o) in us.iter().zip(&exact) {
            let q = o.rotation;
            if o.fallback {
                fallbacks += 1;
            }
            for (w, way) in Interpolation::ALL.into_iter().enumerate() {
                let error = rotation_angle_between(keys.at(way, u), q);
                sums[w] += error;
                if error > worst[w].0 {
                    worst[w] = (error, u);
                    if o.fallback {
                        fallback_u.push(u);
                    }
                }
            }
            let from_lock = sequence.angles(q).from_lock_rad;
            match (&mut pass, from_lock < near) {
                (Some(p), true) if from_lock < p.1 => *p = (u, from_lock),
                (None, true) => pass = Some((u, from_lock)),
                (Some(p), false) => {
                    lock_passes.push(p.0);
                    pass = None;
                }
                _ => {}
            }
        }
    }
    lock_passes.extend(pass.map(|p| p.0));
    Measured {
        method: orienter.method(),
        worst,
        sums,
        samples,
        lock_passes,
        fallbacks,
        fallback_u,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FrameOptions, Path, builtin};

    #[test]
    fn every_way_passes_through_the_keys() {
        let path = Path::new(builtin::spiral());
        let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
        let keys = Keys::new(&rmf, 3, EulerSequence::YAW_PITCH_ROLL);
        for k in 0..keys.len() {
            let u = k as f64 / 3.0;
            for way in Interpolation::ALL {
                let error = rotation_angle_between(keys.at(way, u), rmf.at(u).rotation);
                assert!(error < 1e-9, "{way:?} at key {k}: {error}");
            }
        }
    }

    #[test]
    fn squad_is_c1_across_keys() {
        let path = Path::new(builtin::spiral());
        let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
        let keys = Keys::new(&rmf, 2, EulerSequence::YAW_PITCH_ROLL);
        let h = 1e-6;
        // the angular velocity in the world, radians per unit of u
        let spin = |way, from: f64, to: f64| {
            let (a, b) = (keys.at(way, from), keys.at(way, to));
            log(same_hemisphere(b, a) * a.conjugate()) * (2.0 / (to - from))
        };
        for k in 1..keys.len() - 1 {
            let u = k as f64 / 2.0;
            let (before, after) = (
                spin(Interpolation::Squad, u - h, u),
                spin(Interpolation::Squad, u, u + h),
            );
            assert!(
                (before - after).length() < 1e-4 * before.length(),
                "key {k}: {before} {after}"
            );
            let (before, after) = (
                spin(Interpolation::Slerp, u - h, u),
                spin(Interpolation::Slerp, u, u + h),
            );
            assert!(
                (before - after).length() > 1e-2 * before.length(),
                "slerp is not C1"
            );
        }
    }

    fn path_of(points: &[[f64; 3]]) -> Path {
        let points = points.iter().map(|&p| DVec3::from_array(p)).collect();
        Path::new(crate::UniformCubicBSpline::new(points, false).unwrap())
    }

    fn rmf_report(path: &Path, per_segment: usize) -> MethodKeys {
        let methods = EveryMethod::new(path, &FrameOptions::default());
        let c = compare_keys(&methods, per_segment, EulerSequence::YAW_PITCH_ROLL);
        c.methods
            .into_iter()
            .find(|m| m.method == Method::Rmf)
            .unwrap()
    }

    fn way(report: &MethodKeys, way: Interpolation) -> &WayReport {
        report.ways.iter().find(|w| w.way == way).unwrap()
    }

    #[test]
    fn slerp_converges_at_second_order_and_squad_at_third() {
        // one segment: the frames are smooth everywhere
        let one = path_of(&[
            [0.0, 0.0, 0.0],
            [4.0, 1.0, 2.0],
            [6.0, 5.0, -1.0],
            [9.0, 3.0, 4.0],
        ]);
        let [k16, k32, k64] = [16, 32, 64].map(|k| rmf_report(&one, k));
        let slerp =
            way(&k16, Interpolation::Slerp).max_deg / way(&k32, Interpolation::Slerp).max_deg;
        assert!(
            (3.5..4.5).contains(&slerp),
            "slerp's worst error fell {slerp}x"
        );
        let squad =
            way(&k32, Interpolation::Squad).max_deg / way(&k64, Interpolation::Squad).max_deg;
        assert!(squad > 6.5, "squad's worst error fell {squad}x");
        // on the spiral the segment joins, where the curve's third derivative jumps, hold
        // squad's worst error to second order; its mean is still third order
        let spiral = Path::new(builtin::spiral());
        let [k8, k16] = [8, 16].map(|k| rmf_report(&spiral, k));
        let mean =
            way(&k8, Interpolation::Squad).mean_deg / way(&k16, Interpolation::Squad).mean_deg;
        assert!(mean > 7.0, "squad's mean error fell {mean}x");
        for report in [&k8, &k16] {
            assert!(
                way(report, Interpolation::Squad).max_deg
                    < way(report, Interpolation::Slerp).max_deg
            );
        }
    }

    #[test]
    fn euler_interpolation_fails_at_gimbal_lock() {
        // a loop whose tangent turns from +Z through straight up (+Y) to -Z
        let rows = [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 4.0],
            [0.0, 0.0, 8.0],
            [0.0, 4.0, 10.0],
            [0.0, 8.0, 8.0],
            [0.0, 8.0, 4.0],
            [0.0, 8.0, 0.0],
        ];
        let report = rmf_report(&path_of(&rows), 4);
        let (euler, slerp) = (
            way(&report, Interpolation::Euler),
            way(&report, Interpolation::Slerp),
        );
        assert!(
            euler.max_deg > 90.0 && slerp.max_deg < 1.0,
            "{euler:?} {slerp:?}"
        );
        assert!((euler.max_at.u - 2.0).abs() < 0.25, "{euler:?}");
        assert_eq!(report.gimbal_lock_u.len(), 1);
        assert!(
            (report.gimbal_lock_u[0] - 2.0).abs() < 1e-9,
            "{:?}",
            report.gimbal_lock_u
        );
    }

    #[test]
    fn quaternion_log_and_exp_are_inverse() {
        for (axis, angle) in [
            (DVec3::X, 0.3),
            (DVec3::new(1.0, 2.0, -1.0).normalize(), 2.9),
        ] {
            let q = DQuat::from_axis_angle(axis, angle);
            assert!(rotation_angle_between(exp(log(q)), q) < 1e-14);
            assert!((log(q).length() - angle / 2.0).abs() < 1e-14);
        }
        assert_eq!(exp(DVec3::ZERO), DQuat::IDENTITY);
    }
}
