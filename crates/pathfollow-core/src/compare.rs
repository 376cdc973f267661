//! Comparing orientation methods along a path (assignment 3.5).
//!
//! For every method, whatever the sampling ([`crate::flips`] finds them to a stated
//! precision):
//!
//! * **flips**: where the method's frame turns over about its nose at once: its twist (below)
//!   turns by more than the threshold (default 90°) within a window of arc length (default
//!   1/1000 of the path), or jumps; each with its place, angle, width and the rule that broke;
//! * **largest angular speed**: the frame's rotation per unit of arc length and per unit of
//!   `u`, outside the flips, and where;
//! * **total rotation**: the integral of the angular speed (how much the object turns in all),
//!   with the flips' jumps counted apart;
//!
//! and over the samples the caller gives (the tables' and plots' sampling):
//!
//! * **twist against the RMF**: the signed angle about the tangent from the rotation-
//!   minimizing frame's up to the method's up. The RMF does not roll by itself, so this is the
//!   roll a method adds;
//! * **nose error**: the largest angle between the model's nose and the tangent (0 for every
//!   method by construction: a check);
//! * **fallbacks**: samples where the method's own rule gave no up vector.
//!
//! And, for the assignment's two methods, the angle between A's and B's orientations along
//! the path.

use glam::DVec3;
use serde::Serialize;

use crate::frames::{EveryMethod, Method, Orientation, Walk};
use crate::numerics::{angle_between_vectors, rotation_angle_between, signed_angle_about};
use crate::parallel::map_each;
pub use crate::path::Place;
use crate::path::{DEFAULT_SAMPLES_PER_SEGMENT, Path};

pub use crate::flips::DEFAULT_FLIP_THRESHOLD_DEG;
use crate::flips::{Flip, FlipOptions, Turning};

/// The metrics of one method.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodReport {
    /// The method.
    pub method: Method,
    /// The largest angular speed outside the flips, degrees per unit of arc length, found
    /// by refinement ([`crate::flips`]): not the largest step of one sampling.
    pub max_speed_deg_per_length: f64,
    /// Where it is.
    pub max_speed_at: Place,
    /// The largest angular speed outside the flips, degrees per unit of `u`.
    pub max_speed_deg_per_u: f64,
    /// Where that one is.
    pub max_speed_u_at: Place,
    /// The rotation along the path outside the flips, degrees: the integral of the angular
    /// speed, its error estimated by [`total_tolerance_deg`](Self::total_tolerance_deg).
    pub total_rotation_deg: f64,
    /// An estimate of the total's error, degrees ([`Turning::total_tolerance_deg`]: of
    /// the error's size, not a bound).
    pub total_tolerance_deg: f64,
    /// The flips' jumps (and any other jump of the frame), degrees, apart from the total.
    pub flip_rotation_deg: f64,
    /// Largest |twist| against the RMF, degrees, and where.
    pub max_twist_deg: f64,
    /// Where the largest twist is.
    pub max_twist_at: Place,
    /// Mean |twist| against the RMF over the samples, degrees.
    pub mean_twist_deg: f64,
    /// Largest angle between nose and tangent, degrees.
    pub max_nose_error_deg: f64,
    /// Samples that used a fallback.
    pub fallbacks: usize,
    /// Where the method flips, found whatever the sampling ([`crate::flips`]).
    pub flips: Vec<Flip>,
}

/// The angle between two methods' orientations along the path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairReport {
    /// First method.
    pub a: Method,
    /// Second method.
    pub b: Method,
    /// Largest angle between their orientations, degrees.
    pub max_deg: f64,
    /// Where.
    pub max_at: Place,
    /// Mean angle, degrees.
    pub mean_deg: f64,
}

/// The full comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Number of samples of the twist, the nose error, the fallbacks and A against B (the
    /// flips, speeds and totals do not depend on them).
    pub samples: usize,
    /// Path length.
    pub length: f64,
    /// The flip threshold used, degrees.
    pub flip_threshold_deg: f64,
    /// The window of a flip, arc length ([`FlipOptions::window_length`]).
    pub flip_window: f64,
    /// One report per method.
    pub methods: Vec<MethodReport>,
    /// Method A (axis-angle) against method B (Frenet).
    pub axis_angle_vs_frenet: PairReport,
}

/// Compares every method of [`Method::ALL`]: the twist, nose error, fallbacks and A against
/// B at the parameters `us` (increasing), the flips, speeds and totals as [`crate::flips`]
/// finds them with `flips` (whatever `us` are).
///
/// # Panics
///
/// If `us` is empty: a comparison needs at least one sample.
///
/// # Examples
///
/// The assignment's 3.5 on its spiral: method A (axis-angle) against method B (Frenet).
///
/// ```
/// use pathfollow_core::{EveryMethod, FrameOptions, Method, Path, builtin, compare::compare};
///
/// let path = Path::new(builtin::spiral());
/// let us = path.curve().uniform_params(10); // 10 samples per segment
/// let c = compare(&EveryMethod::new(&path, &FrameOptions::default()), &us, &Default::default());
/// assert_eq!(c.samples, us.len());
/// let rmf = c.methods.iter().find(|m| m.method == Method::Rmf).unwrap();
/// assert!(rmf.max_twist_deg < 1e-9, "the RMF does not twist against itself");
/// assert!(c.axis_angle_vs_frenet.max_deg > 0.0, "A and B differ");
/// ```
#[must_use]
pub fn compare(methods: &EveryMethod, us: &[f64], flips: &FlipOptions) -> Comparison {
    assert!(
        !us.is_empty(),
        "compare needs at least one parameter u to sample"
    );
    let path = methods.path();
    let (rmf, a, b) = (
        Method::Rmf.index(),
        Method::AxisAngle.index(),
        Method::Frenet.index(),
    );
    let mut runs: Vec<RunningReport> = Method::ALL.iter().map(|&m| RunningReport::new(m)).collect();
    let mut ab = RunningPair::default();
    // a block of samples at a time: memory stays the same however many samples there are;
    // each method walks along the path (`Orienter::walk`), so that what it carries is made
    // as the blocks go rather than stored
    // the turning is found while the samples are taken: the sampling leaves a core idle
    // while it gathers each block's orientations into the reports
    let (turning, ()) = crate::parallel::join(
        || crate::flips::turning(methods, flips),
        || {
            let walks: Vec<std::sync::Mutex<Walk>> = methods
                .orienters()
                .iter()
                .map(|o| std::sync::Mutex::new(o.walk()))
                .collect();
            for block in us.chunks(COMPARE_BLOCK) {
                let places: Vec<Place> = block.iter().map(|&u| Place::on(path, u)).collect();
                let orientations: Vec<Vec<Orientation>> = map_each(&walks, |walk| {
                    let mut orientations = Vec::with_capacity(block.len());
                    walk.lock()
                        .unwrap_or_else(std::sync::PoisonError::into_inner)
                        .orientations_into(block, &mut orientations);
                    orientations
                });
                for (k, place) in places.iter().enumerate() {
                    let reference = &orientations[rmf][k];
                    for (run, o) in runs.iter_mut().zip(&orientations) {
                        run.push(path, &o[k], reference, *place);
                    }
                    ab.push(&orientations[a][k], &orientations[b][k], *place);
                }
            }
        },
    );
    let reports = runs
        .into_iter()
        .zip(turning)
        .map(|(run, t)| run.finish(path, t))
        .collect();
    Comparison {
        samples: us.len(),
        length: path.length(),
        flip_threshold_deg: flips.threshold_deg,
        flip_window: flips.window_length(path),
        methods: reports,
        axis_angle_vs_frenet: ab.finish(Method::AxisAngle, Method::Frenet, us.len()),
    }
}

/// Samples [`compare`] orients at a time.
const COMPARE_BLOCK: usize = 4096;

/// A [`MethodReport`] being gathered sample by sample, in order.
struct RunningReport {
    method: Method,
    max_twist: f64,
    max_twist_at: Option<Place>,
    twist_sum: f64,
    max_nose_error: f64,
    fallbacks: usize,
    samples: usize,
}

impl RunningReport {
    fn new(method: Method) -> Self {
        Self {
            method,
            max_twist: 0.0,
            max_twist_at: None,
            twist_sum: 0.0,
            max_nose_error: 0.0,
            fallbacks: 0,
            samples: 0,
        }
    }

    /// The next sample: the method's orientation `o` and the RMF's `rmf` at `place`.
    fn push(&mut self, path: &Path, o: &Orientation, rmf: &Orientation, place: Place) {
        let twist = signed_angle_about(rmf.frame.up, o.frame.up, o.frame.forward);
        self.max_twist_at.get_or_insert(place);
        if twist.abs() > self.max_twist {
            self.max_twist = twist.abs();
            self.max_twist_at = Some(place);
        }
        self.twist_sum += twist.abs();
        if let Some(tangent) = path.curve().unit_tangent(place.u) {
            self.max_nose_error = self
                .max_nose_error
                .max(angle_between_vectors(o.rotation * DVec3::Z, tangent));
        }
        self.samples += 1;
        self.fallbacks += usize::from(o.fallback);
    }

    /// The report, with how the method turns (`turning`, found apart from the samples).
    fn finish(self, path: &Path, turning: Turning) -> MethodReport {
        MethodReport {
            method: self.method,
            max_speed_deg_per_length: turning.max_speed_deg_per_length,
            max_speed_at: turning.max_speed_at,
            max_speed_deg_per_u: turning.max_speed_deg_per_u,
            max_speed_u_at: turning.max_speed_u_at,
            total_rotation_deg: turning.total_rotation_deg,
            total_tolerance_deg: turning.total_tolerance_deg,
            flip_rotation_deg: turning.flip_rotation_deg,
            max_twist_deg: self.max_twist.to_degrees(),
            max_twist_at: self.max_twist_at.unwrap_or(Place::on(path, 0.0)),
            mean_twist_deg: (self.twist_sum / self.samples.max(1) as f64).to_degrees(),
            max_nose_error_deg: self.max_nose_error.to_degrees(),
            fallbacks: self.fallbacks,
            flips: turning.flips,
        }
    }
}

/// A [`PairReport`] being gathered sample by sample.
#[derive(Default)]
struct RunningPair {
    max: f64,
    max_at: Option<Place>,
    sum: f64,
}

impl RunningPair {
    fn push(&mut self, a: &Orientation, b: &Orientation, place: Place) {
        let d = rotation_angle_between(a.rotation, b.rotation);
        self.max_at.get_or_insert(place);
        self.sum += d;
        if d > self.max {
            self.max = d;
            self.max_at = Some(place);
        }
    }

    fn finish(self, a: Method, b: Method, samples: usize) -> PairReport {
        PairReport {
            a,
            b,
            max_deg: self.max.to_degrees(),
            max_at: self.max_at.expect("at least one sample"),
            mean_deg: (self.sum / samples.max(1) as f64).to_degrees(),
        }
    }
}

/// Per-sample curves of one method for plotting and for colouring the curve: the twist
/// against the RMF, the rotation step from the previous sample (0 at the first) and that
/// step per unit of arc length, all in degrees.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The method.
    pub method: Method,
    /// Twist about the tangent against the RMF at each sample, degrees.
    pub twist_deg: Vec<f64>,
    /// Rotation since the previous sample, degrees.
    pub step_deg: Vec<f64>,
    /// Rotation since the previous sample per unit of arc length travelled, degrees per
    /// path unit (0 at the first sample and where the curve stands still).
    pub step_per_length_deg: Vec<f64>,
    /// Samples where the method used a fallback.
    pub fallbacks: usize,
    /// How close the method is to breaking at each sample, 0 (far) to 1 (at its limit):
    /// [`Method::danger`].
    pub danger: Vec<f64>,
}

/// What the curve can be coloured by, so that it shows where the methods part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Measure {
    /// The angle between method A (axis-angle) and method B (Frenet), degrees.
    Ab,
    /// A method's twist about the tangent against the RMF, degrees.
    Twist,
    /// A method's rotation per unit of arc length, degrees per path unit.
    Step,
    /// How close a method is to breaking, 0 to 1 ([`Method::danger`]).
    Danger,
}

impl Measure {
    /// Every measure, in the order the command line lists them.
    pub const ALL: [Measure; 4] = [Measure::Ab, Measure::Twist, Measure::Step, Measure::Danger];

    /// The name used on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Measure::Ab => "ab",
            Measure::Twist => "twist",
            Measure::Step => "step",
            Measure::Danger => "danger",
        }
    }

    /// What the values are, for a legend.
    #[must_use]
    pub fn description(self) -> &'static str {
        match self {
            Measure::Ab => "A against B, degrees",
            Measure::Twist => "twist against rmf, degrees",
            Measure::Step => "rotation per unit length, degrees",
            Measure::Danger => "nearness to breaking, 0 to 1",
        }
    }
}

impl std::str::FromStr for Measure {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "ab" => Ok(Measure::Ab),
            "twist" => Ok(Measure::Twist),
            "step" => Ok(Measure::Step),
            "danger" => Ok(Measure::Danger),
            _ => Err(format!("expected ab, twist, step or danger, found {s:?}")),
        }
    }
}

/// Every method's [`Series`] and the angle between A and B at the same samples: the one
/// computation behind the viewer's plots and the coloured curve (and the same formulas as
/// [`compare`]'s report).
#[derive(Debug, Clone, PartialEq)]
pub struct Along {
    /// The samples, global parameter `u` (increasing).
    pub us: Vec<f64>,
    /// One series per method of [`Method::ALL`], in that order.
    pub series: Vec<Series>,
    /// The angle between method A (axis-angle) and method B (Frenet) at each sample,
    /// degrees.
    pub ab_deg: Vec<f64>,
}

impl Along {
    /// Every method at the parameters `us` (increasing).
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::compare::{Along, Measure};
    /// use pathfollow_core::{EveryMethod, FrameOptions, Method, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let methods = EveryMethod::new(&path, &FrameOptions::default());
    /// let along = Along::new(&methods, &path.curve().uniform_params(8));
    /// assert!(along.values(Measure::Twist, Method::Rmf).iter().all(|t| t.abs() < 1e-9));
    /// let (lo, hi) = along.range(Measure::Ab);
    /// assert!(lo >= 0.0 && hi > lo);
    /// ```
    #[must_use]
    pub fn new(methods: &EveryMethod, us: &[f64]) -> Along {
        let path = methods.path();
        let (orientations, fallbacks): (Vec<Vec<Orientation>>, Vec<usize>) = methods
            .orienters()
            .iter()
            .map(|o| {
                let v: Vec<Orientation> = us.iter().map(|&u| o.at(u)).collect();
                let fallbacks = v.iter().filter(|x| x.fallback).count();
                (v, fallbacks)
            })
            .unzip();
        let of = |m: Method| &orientations[m.index()];
        let rmf = of(Method::Rmf);
        let lengths: Vec<f64> = us.iter().map(|&u| path.length_at(u)).collect();
        let points: Vec<crate::curve::CurvePoint> = us.iter().map(|&u| path.eval(u)).collect();
        let diagonal = {
            let (lo, hi) = path.curve().bounding_box();
            (hi - lo).length()
        };
        let up_axis = methods.orienters()[0].options().world_up;
        let series = Method::ALL
            .iter()
            .zip(fallbacks)
            .map(|(&method, fallbacks)| {
                let (twist, steps) = twist_and_steps(of(method), rmf);
                let per_length = steps
                    .iter()
                    .enumerate()
                    .map(|(i, step)| {
                        let ds = if i == 0 {
                            0.0
                        } else {
                            lengths[i] - lengths[i - 1]
                        };
                        if ds > 0.0 {
                            step.to_degrees() / ds
                        } else {
                            0.0
                        }
                    })
                    .collect();
                let danger = points
                    .iter()
                    .zip(of(method).iter().zip(of(Method::WorldUp)))
                    .map(|(p, (o, w))| method.danger(p, diagonal, up_axis, o, w))
                    .collect();
                Series {
                    method,
                    danger,
                    twist_deg: twist.into_iter().map(f64::to_degrees).collect(),
                    step_deg: steps.into_iter().map(f64::to_degrees).collect(),
                    step_per_length_deg: per_length,
                    fallbacks,
                }
            })
            .collect();
        let ab_deg = angles_between(of(Method::AxisAngle), of(Method::Frenet))
            .map(f64::to_degrees)
            .collect();
        Along {
            us: us.to_vec(),
            series,
            ab_deg,
        }
    }

    /// Every method at `compare`'s default samples, [`DEFAULT_SAMPLES_PER_SEGMENT`]
    /// a segment: the samples of the coloured curve.
    #[must_use]
    pub fn at_compare_samples(methods: &EveryMethod) -> Along {
        let us = methods
            .path()
            .curve()
            .uniform_params(DEFAULT_SAMPLES_PER_SEGMENT);
        Along::new(methods, &us)
    }

    /// [`at_compare_samples`](Self::at_compare_samples) where a curve is coloured by a
    /// measure (`curve_color`), which is what the samples are for; `None` where it is not.
    #[must_use]
    pub fn for_curve_color(methods: &EveryMethod, curve_color: Option<Measure>) -> Option<Along> {
        curve_color.map(|_| Along::at_compare_samples(methods))
    }

    /// The series of `method`.
    #[must_use]
    pub fn of(&self, method: Method) -> &Series {
        self.series
            .iter()
            .find(|s| s.method == method)
            .expect("every method has a series")
    }

    /// The values of `measure` at the samples: for [`Measure::Ab`] the same whatever
    /// `method`, for the others `method`'s own.
    #[must_use]
    pub fn values(&self, measure: Measure, method: Method) -> &[f64] {
        match measure {
            Measure::Ab => &self.ab_deg,
            Measure::Twist => &self.of(method).twist_deg,
            Measure::Step => &self.of(method).step_per_length_deg,
            Measure::Danger => &self.of(method).danger,
        }
    }

    /// The range a colour scale of `measure` spans, the same for every method so that
    /// views of different methods compare: `[0, max]` for A against B and for the step,
    /// `[-m, m]` with `m` the largest |twist| of any method for the twist (at least 1° wide).
    #[must_use]
    pub fn range(&self, measure: Measure) -> (f64, f64) {
        let max_of = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let hi = match measure {
            Measure::Ab => max_of(&self.ab_deg),
            Measure::Twist => self
                .series
                .iter()
                .map(|s| max_of(&s.twist_deg))
                .fold(0.0, f64::max),
            Measure::Step => self
                .series
                .iter()
                .map(|s| max_of(&s.step_per_length_deg))
                .fold(0.0, f64::max),
            // a fixed scale: 1 is the limit
            Measure::Danger => 1.0,
        }
        .max(1.0);
        match measure {
            Measure::Twist => (-hi, hi),
            _ => (0.0, hi),
        }
    }
}

/// The rotation angle between `a[i]` and `b[i]` at each sample, radians.
fn angles_between<'a>(
    a: &'a [Orientation],
    b: &'a [Orientation],
) -> impl Iterator<Item = f64> + 'a {
    a.iter()
        .zip(b)
        .map(|(x, y)| rotation_angle_between(x.rotation, y.rotation))
}

/// The twist against the RMF at each sample and the rotation since the previous sample (0
/// at the first), both in radians: what [`Series`] and [`MethodReport`] are made of.
fn twist_and_steps(o: &[Orientation], rmf: &[Orientation]) -> (Vec<f64>, Vec<f64>) {
    let twist = o
        .iter()
        .zip(rmf)
        .map(|(a, r)| signed_angle_about(r.frame.up, a.frame.up, a.frame.forward))
        .collect();
    let steps = std::iter::once(0.0)
        .chain(
            o.windows(2)
                .map(|w| rotation_angle_between(w[0].rotation, w[1].rotation)),
        )
        .collect();
    (twist, steps)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::spiral;
    use crate::frames::FrameOptions;

    #[test]
    fn danger_is_one_at_each_methods_limit() {
        // a straight piece up the y axis, then a turn back down towards -z
        let points: Vec<DVec3> = [
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 2.0, 0.0],
            [0.0, 3.0, 0.0],
            [0.0, 4.0, 0.0],
            [0.0, 5.0, -1.0],
            [0.0, 4.0, -3.0],
            [0.0, 2.0, -4.0],
            [0.0, 0.0, -5.0],
            [0.0, -2.0, -6.0],
        ]
        .iter()
        .map(|&p| DVec3::from_array(p))
        .collect();
        let path = Path::new(crate::UniformCubicBSpline::new(points, false).unwrap());
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        let along = Along::new(&methods, &[0.5, 1.0]);
        // straight and vertical: frenet and world-up at their limits, banked too (no bank,
        // but it is world-up rolled), rmf calm
        for (method, want) in [
            (Method::Frenet, 1.0),
            (Method::WorldUp, 1.0),
            (Method::Banked, 1.0),
            (Method::Rmf, 0.0),
        ] {
            let d = along.values(Measure::Danger, method)[0];
            assert!((d - want).abs() < 1e-9, "{method}: {d}");
        }
        // axis-angle: the tangent +Y is a quarter turn from the reversed nose
        let d = along.values(Measure::Danger, Method::AxisAngle)[0];
        assert!((d - 0.5).abs() < 1e-9, "{d}");
        assert_eq!(along.range(Measure::Danger), (0.0, 1.0));
        assert_eq!("danger".parse(), Ok(Measure::Danger));
    }

    #[test]
    fn series_agree_with_the_report() {
        let path = Path::new(spiral());
        let us = path.curve().uniform_params(10);
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        let c = compare(&methods, &us, &FlipOptions::default());
        let along = Along::new(&methods, &us);
        for (s, m) in along.series.iter().zip(&c.methods) {
            let max_twist = s.twist_deg.iter().fold(0.0f64, |a, t| a.max(t.abs()));
            assert!((max_twist - m.max_twist_deg).abs() < 1e-9);
            // the sum of the steps falls short of the integral by the chords' shortfall
            let steps: f64 = s.step_deg.iter().sum();
            assert!(steps <= m.total_rotation_deg + m.total_tolerance_deg);
            assert!((steps - m.total_rotation_deg).abs() < 1e-2 * m.total_rotation_deg);
        }
    }

    #[test]
    fn the_answers_do_not_depend_on_the_sampling() {
        let path = Path::new(spiral());
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        let options = FlipOptions {
            threshold_deg: 5.0,
            ..FlipOptions::default()
        };
        let at = |n: usize| compare(&methods, &path.curve().uniform_params(n), &options);
        let (coarse, fine) = (at(4), at(1000));
        for (a, b) in coarse.methods.iter().zip(&fine.methods) {
            assert_eq!(a.flips, b.flips, "{}", a.method);
            assert_eq!(a.total_rotation_deg, b.total_rotation_deg);
            assert_eq!(a.max_speed_deg_per_length, b.max_speed_deg_per_length);
        }
    }

    #[test]
    fn spiral_comparison_is_sane() {
        let path = Path::new(spiral());
        let us = path.curve().uniform_params(10);
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        let c = compare(&methods, &us, &FlipOptions::default());
        assert_eq!(c.methods.len(), Method::ALL.len());
        for m in &c.methods {
            assert!(m.max_nose_error_deg < 1e-6, "{:?}", m);
        }
        let rmf = c.methods.iter().find(|m| m.method == Method::Rmf).unwrap();
        assert_eq!(rmf.max_twist_deg, 0.0);
        assert!(rmf.flips.is_empty());
        // methods A and B differ on the spiral (A leaves the roll to chance)
        assert!(c.axis_angle_vs_frenet.max_deg > 1.0);
    }
}
