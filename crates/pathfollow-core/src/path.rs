//! A curve together with its arc-length parameterisation.
//!
//! # Arc length
//!
//! `s(u) = ∫_0^u |p'(v)| dv`. The integrand is the square root of a quartic per segment:
//! smooth, except near cusps where `p'` vanishes. The table is built by adaptive 8-point
//! Gauss-Legendre quadrature ([`GAUSS_LEGENDRE_8`], Abramowitz and Stegun Table 25.4): each interval is halved until the two halves agree with the
//! whole to `1e-12` of the segment's length per unit parameter (so the total is accurate
//! well beyond `1e-9` of the length), and the accepted break points are kept.
//! Between break points `s(u)` is one more 8-point rule on `[u_j, u]`.
//!
//! The inverse `u(s)` brackets `s` between two break points and runs Newton's method
//! (`u <- u - (s(u) - s) / |p'(u)|`), falling back to bisection whenever a step would leave
//! the bracket or the speed vanishes, so it always converges.

use std::sync::{Arc, OnceLock};

use glam::DVec3;
use serde::Serialize;
use wide::f64x4;

use crate::curve::{CurvePoint, SegmentParam, UniformCubicBSpline};
use crate::lanes::V3;
use crate::numerics::GAUSS_LEGENDRE_8;
use crate::tilt::{Tilt, TiltError};

/// Relative tolerance of one quadrature interval (per unit parameter, relative to the
/// segment's length).
const INTERVAL_TOLERANCE: f64 = 1e-12;
/// Depth limit of the adaptive halving (reached only next to cusps).
const MAX_DEPTH: u32 = 40;

/// Tangent segments drawn a curve segment by default (assignment 3.3).
pub const DEFAULT_TANGENTS_PER_SEGMENT: usize = 4;

/// The default length of a tangent segment as a multiple of `p'` (the assignment's scale
/// factor of 3.3).
pub const DEFAULT_TANGENT_SCALE: f64 = 0.4;

/// Samples a segment where a command samples the curve at even steps of `t` by default.
pub const DEFAULT_SAMPLES_PER_SEGMENT: usize = 10;

/// A curve with its arc-length table: the object that the frame methods and sampling use.
///
/// A `Path` is shared, not copied: cloning it is cheap (a reference count), so an
/// [`Orienter`](crate::Orienter), a scene builder or a viewer can each hold one without
/// borrowing.
#[derive(Debug, Clone)]
pub struct Path {
    data: Arc<PathData>,
}

#[derive(Debug)]
struct PathData {
    curve: UniformCubicBSpline,
    /// The roll about the tangent per control point, if the path has one.
    tilt: Option<Tilt>,
    arc: OnceLock<ArcTable>,
    /// The path this one is an edit of, and its first changed segment: its arc-length
    /// table's knots before that segment are taken over when this one's is made.
    edited_from: std::sync::Mutex<Option<(Path, usize)>>,
}

/// The break points of the adaptive quadrature and the arc length at each.
#[derive(Debug)]
struct ArcTable {
    knots_u: Vec<f64>,
    knots_s: Vec<f64>,
    /// The length from each knot's predecessor to it (0 for the first): what a segment's
    /// knots add, which depends on that segment alone (so an edit keeps the increments of
    /// the segments it left as they were, and only sums them again).
    knots_ds: Vec<f64>,
}

impl ArcTable {
    fn new(curve: &UniformCubicBSpline) -> Self {
        let mut table = ArcTable {
            knots_u: vec![0.0],
            knots_s: vec![0.0],
            knots_ds: vec![0.0],
        };
        table.continue_over(curve, 0..curve.segment_count());
        table
    }

    /// The table of `curve`, an edit of `old`'s curve whose first `first_changed_segment`
    /// segments are as they were: `old`'s knots up to that segment, then the changed
    /// segments' made here, then (for a curve of the same segments whose last ones are as
    /// they were, a point moved) the old increments of those last ones summed again: the
    /// same bits as [`new`](Self::new) (a segment's knots and increments depend on that
    /// segment alone, its lengths on the length before it), where the curves share their
    /// direction scale (by which every length is computed); else made whole.
    fn edited(curve: &UniformCubicBSpline, old: &Path, first_changed_segment: usize) -> Self {
        let segments = curve.segment_count();
        let first = first_changed_segment.min(segments);
        if old.curve().direction_scale() != curve.direction_scale() || first == 0 {
            return Self::new(curve);
        }
        let table = old.arc();
        // the knot at the start of the first changed segment ends the segments kept
        let end = table.knots_u.partition_point(|&u| u <= first as f64);
        if end == 0 || table.knots_u[end - 1] != first as f64 {
            return Self::new(curve);
        }
        let mut new = ArcTable {
            knots_u: table.knots_u[..end].to_vec(),
            knots_s: table.knots_s[..end].to_vec(),
            knots_ds: table.knots_ds[..end].to_vec(),
        };
        // segment `s` of an open curve is made of points `s..s + 4`: those after the last
        // point that changed are as they were
        let (before, after) = (old.curve().control_points(), curve.control_points());
        let same_tail = if old.curve().segment_count() == segments
            && !curve.is_closed()
            && !old.curve().is_closed()
        {
            let unchanged = before
                .iter()
                .rev()
                .zip(after.iter().rev())
                .take_while(|(a, b)| a == b)
                .count();
            // the first segment all of whose points are unchanged
            (after.len() - unchanged).clamp(first, segments)
        } else {
            segments
        };
        new.continue_over(curve, first..same_tail);
        if same_tail < segments {
            let from = table.knots_u.partition_point(|&u| u <= same_tail as f64);
            for i in from..table.knots_u.len() {
                let ds = table.knots_ds[i];
                let s = new.knots_s.last().copied().unwrap_or(0.0) + ds;
                new.knots_u.push(table.knots_u[i]);
                new.knots_s.push(s);
                new.knots_ds.push(ds);
            }
        }
        new
    }

    /// Adds the knots of `segments` (consecutive, from the table's last knot on).
    fn continue_over(&mut self, curve: &UniformCubicBSpline, segments: std::ops::Range<usize>) {
        let k = curve.direction_scale();
        for seg in segments {
            let (a, b) = (seg as f64, seg as f64 + 1.0);
            let whole = gl8_scaled(curve, a, b);
            let tol = INTERVAL_TOLERANCE * whole.max(f64::MIN_POSITIVE);
            let m = 0.5 * (a + b);
            for (lo, hi) in [(a, m), (m, b)] {
                let estimate = gl8_scaled(curve, lo, hi);
                adapt(curve, lo, hi, estimate, tol, 0, &mut |u, ds| {
                    let ds = ds / k;
                    let s = self.knots_s.last().copied().unwrap_or(0.0) + ds;
                    self.knots_u.push(u);
                    self.knots_s.push(s);
                    self.knots_ds.push(ds);
                });
            }
        }
    }
}

impl Path {
    /// A path on `curve`; its arc-length table (adaptive Gauss-Legendre, see the module page)
    /// is built the first time a length or an arc-length parameter is asked for: time and
    /// memory grow linearly with the number of segments.
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// assert!((path.length_at(path.u_max()) - path.length()).abs() < 1e-9);
    /// ```
    #[must_use]
    pub fn new(curve: UniformCubicBSpline) -> Self {
        Self {
            data: Arc::new(PathData {
                curve,
                tilt: None,
                arc: OnceLock::new(),
                edited_from: std::sync::Mutex::new(None),
            }),
        }
    }

    /// A path on `curve` whose control points carry these tilts, degrees (see
    /// [`tilt`](crate::tilt)): every method's frame is turned about the tangent by the
    /// blended tilt.
    ///
    /// # Errors
    ///
    /// [`TiltError`] for a tilt that is not finite, or not one tilt per control point.
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let curve = builtin::spiral();
    /// let level = Orienter::new(&Path::new(curve.clone()), Method::Rmf, &FrameOptions::default());
    /// let tilts = vec![30.0; curve.control_points().len()];
    /// let path = Path::with_tilt(curve, tilts)?;
    /// let tilted = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
    /// // the same nose, the up turned by 30° about it
    /// let (a, b) = (level.at(2.5).frame, tilted.at(2.5).frame);
    /// assert!(a.forward.distance(b.forward) < 1e-15);
    /// assert!((a.up.angle_between(b.up).to_degrees() - 30.0).abs() < 1e-9);
    /// # Ok::<(), pathfollow_core::tilt::TiltError>(())
    /// ```
    pub fn with_tilt(curve: UniformCubicBSpline, degrees: Vec<f64>) -> Result<Self, TiltError> {
        let points = curve.control_points().len();
        if degrees.len() != points {
            return Err(TiltError::Count {
                found: degrees.len(),
                points,
            });
        }
        let tilt = Tilt::new(degrees, curve.is_closed())?;
        Ok(Self {
            data: Arc::new(PathData {
                curve,
                tilt: Some(tilt),
                arc: OnceLock::new(),
                edited_from: std::sync::Mutex::new(None),
            }),
        })
    }

    /// The path's tilt, if its control points carry one.
    #[must_use]
    pub fn tilt(&self) -> Option<&Tilt> {
        self.data.tilt.as_ref()
    }

    /// The tilt at `u`, radians: 0 on a path without one.
    #[inline]
    #[must_use]
    pub fn tilt_at(&self, u: f64) -> f64 {
        self.data.tilt.as_ref().map_or(0.0, |t| t.at(u))
    }

    /// The same curve without its tilt (a new path: its arc-length table is made again
    /// when needed).
    #[must_use]
    pub fn without_tilt(&self) -> Path {
        if self.data.tilt.is_none() {
            return self.clone();
        }
        Path::new(self.data.curve.clone())
    }

    /// The arc-length table, built on first use.
    #[inline]
    fn arc(&self) -> &ArcTable {
        self.data.arc.get_or_init(|| {
            let edited_from = self
                .data
                .edited_from
                .lock()
                .map(|mut e| e.take())
                .unwrap_or(None);
            match edited_from {
                Some((old, first)) => ArcTable::edited(&self.data.curve, &old, first),
                None => ArcTable::new(&self.data.curve),
            }
        })
    }

    /// This path (an edit of `old`'s curve and tilt that left its first
    /// `first_changed_segment` segments as they were,
    /// [`edit::first_changed_segment`](crate::edit::first_changed_segment)), whose
    /// arc-length table takes over `old`'s before that segment when it is made: the same
    /// bits as a table made whole, for the cost of the segments after the edit.
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::edit::{Polygon, first_changed_segment};
    /// use pathfollow_core::{Path, UniformCubicBSpline, builtin};
    ///
    /// let old = Path::new(UniformCubicBSpline::new(builtin::random_walk(503, 3, 1.0), false)?);
    /// let _ = old.length();
    /// let polygon = Polygon::of_path(&old);
    /// let mut edited = polygon.clone();
    /// let first = polygon.moved(&[400], &[glam::DVec3::ONE]).unwrap().apply(&mut edited);
    /// let fresh = edited.to_path().unwrap();
    /// let reused = edited.to_path().unwrap().edit_of(&old, first_changed_segment(first, false));
    /// assert_eq!(reused.length(), fresh.length());
    /// assert_eq!(reused.length_at(450.5), fresh.length_at(450.5));
    /// # Ok::<(), pathfollow_core::CurveError>(())
    /// ```
    #[must_use]
    pub fn edit_of(self, old: &Path, first_changed_segment: usize) -> Path {
        // where `old` never made its table, what it would have taken over (so that a chain
        // of edits holds one earlier path at most)
        let seed = if old.data.arc.get().is_some() {
            Some((old.clone(), first_changed_segment))
        } else {
            old.data
                .edited_from
                .lock()
                .ok()
                .and_then(|e| e.clone())
                .map(|(older, first)| (older, first.min(first_changed_segment)))
        };
        if let Ok(mut e) = self.data.edited_from.lock()
            && self.data.arc.get().is_none()
        {
            *e = seed;
        }
        self
    }

    /// The path this one is an edit of, and the first segment the edit changed, while this
    /// one's arc-length table is not made.
    fn edited_from(&self) -> Option<(Path, usize)> {
        self.data.edited_from.lock().ok().and_then(|e| e.clone())
    }

    /// The curve.
    #[must_use]
    pub fn curve(&self) -> &UniformCubicBSpline {
        &self.data.curve
    }

    /// Total arc length, in the control points' units.
    #[must_use]
    pub fn length(&self) -> f64 {
        *self.arc().knots_s.last().expect("table has a start")
    }

    /// The largest global parameter.
    #[must_use]
    pub fn u_max(&self) -> f64 {
        self.data.curve.u_max()
    }

    /// Speed `|p'(u)|` in units per unit parameter.
    #[must_use]
    pub fn speed(&self, u: f64) -> f64 {
        let k = self.data.curve.direction_scale();
        (self.data.curve.derivative(u) * k).length() / k
    }

    /// Position and derivatives at `u` (see [`UniformCubicBSpline::eval`]).
    #[must_use]
    #[inline]
    pub fn eval(&self, u: f64) -> CurvePoint {
        self.data.curve.eval(u)
    }

    /// Segment and local `t` of `u` (see [`UniformCubicBSpline::locate`]).
    #[must_use]
    pub fn locate(&self, u: f64) -> SegmentParam {
        self.data.curve.locate(u)
    }

    /// `p(u)`.
    #[must_use]
    pub fn position(&self, u: f64) -> DVec3 {
        self.data.curve.position(u)
    }

    /// Arc length from the start to `u` (clamped to the curve).
    #[must_use]
    pub fn length_at(&self, u: f64) -> f64 {
        let u = self.data.curve.clamp_u(u);
        if self.data.arc.get().is_none()
            && let Some((old, first)) = self.edited_from()
            && u < first as f64
        {
            // before an edit, the path it is an edit of has the same knots and lengths
            return old.length_at(u);
        }
        let arc = self.arc();
        let j = arc.knots_u.partition_point(|&x| x <= u).saturating_sub(1);
        let j = j.min(arc.knots_u.len() - 2);
        self.length_in_interval(j, u)
    }

    /// `s(u)` for parameters in increasing order: the first `u`'s interval of the table is
    /// searched for, and each later one walked to from the one before, so a call costs a
    /// search and a walk over the knots it passes (a caller that works in batches along the
    /// path pays for its own stretch only). A `u` below the one before is searched for.
    pub fn lengths_at_sorted(&self, us: impl IntoIterator<Item = f64>) -> Vec<f64> {
        let knots: &[f64] = &self.arc().knots_u;
        let mut at = None;
        us.into_iter()
            .map(|u| {
                let u = self.data.curve.clamp_u(u);
                let j = sorted_interval(knots, &mut at, u, |knot| knot <= u);
                self.length_in_interval(j, u)
            })
            .collect()
    }

    fn length_in_interval(&self, j: usize, u: f64) -> f64 {
        let arc = self.arc();
        let k = self.data.curve.direction_scale();
        arc.knots_s[j] + gl8_scaled(&self.data.curve, arc.knots_u[j], u) / k
    }

    /// The global parameter `u` at arc length `s` from the start (clamped to the length).
    /// Where the curve stands still (a stretch of zero length), the first such `u`.
    ///
    /// # Examples
    ///
    /// Constant speed: the parameter a quarter of the way along, and back.
    ///
    /// ```
    /// use pathfollow_core::{Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let s = 0.25 * path.length();
    /// let u = path.param_at(s);
    /// assert!((path.length_at(u) - s).abs() < 1e-9);
    /// assert_eq!(path.param_at(-1.0), 0.0); // clamped
    /// ```
    #[must_use]
    pub fn param_at(&self, s: f64) -> f64 {
        let arc = self.arc();
        let s = if s > 0.0 { s.min(self.length()) } else { 0.0 };
        let j = arc.knots_s.partition_point(|&x| x < s).saturating_sub(1);
        self.param_in_interval(j.min(arc.knots_u.len() - 2), s)
    }

    /// Newton's method with a bisection guard on knot interval `j`, which brackets `s`.
    fn param_in_interval(&self, j: usize, s: f64) -> f64 {
        let arc = self.arc();
        let (mut lo, mut hi) = (arc.knots_u[j], arc.knots_u[j + 1]);
        let (s_lo, s_hi) = (arc.knots_s[j], arc.knots_s[j + 1]);
        if s_hi <= s_lo {
            return lo;
        }
        let tol = 1e-14 * self.length().max(f64::MIN_POSITIVE);
        let mut u = lo + (hi - lo) * ((s - s_lo) / (s_hi - s_lo)).clamp(0.0, 1.0);
        for _ in 0..60 {
            let f = self.length_in_interval(j, u) - s;
            if f.abs() <= tol {
                break;
            }
            if f > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let speed = self.speed(u);
            let newton = u - f / speed;
            u = if speed > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= 4.0 * f64::EPSILON * hi.abs().max(1.0) {
                break;
            }
        }
        u
    }

    /// Parameters of `count` points equally spaced in arc length from the start to the end
    /// (both included; one point is the start). On a curve of zero length they are equally
    /// spaced in `u` instead.
    #[must_use]
    pub fn equal_arc_params(&self, count: usize) -> Vec<f64> {
        match count {
            0 => Vec::new(),
            1 => vec![0.0],
            _ => {
                let len = self.length();
                let denom = (count - 1) as f64;
                if len <= 0.0 {
                    return (0..count)
                        .map(|i| self.u_max() * i as f64 / denom)
                        .collect();
                }
                let mut us =
                    self.params_at_sorted_lengths((0..count).map(|i| len * i as f64 / denom));
                *us.last_mut().expect("count >= 2") = self.u_max();
                us
            }
        }
    }

    /// Parameters at arc lengths `0, step, 2 step, ...` up to the length.
    #[must_use]
    pub fn arc_step_params(&self, step: f64) -> Vec<f64> {
        if step.is_nan() || step <= 0.0 || step.is_infinite() {
            return Vec::new();
        }
        let len = self.length();
        let count = (len / step * (1.0 + 1e-12)).floor() as usize + 1;
        self.params_at_sorted_lengths((0..count).map(|i| (i as f64 * step).min(len)))
    }

    /// The tangent segments of the assignment's 3.3: at `per_segment` equal steps of `t` in
    /// every segment (and the end), a segment from `p(u)` to `p(u) + scale · p'(u)` (the
    /// assignment's "arbitrary factor" is `scale`; `p'` is per unit parameter).
    #[must_use]
    pub fn tangent_segments(&self, per_segment: usize, scale: f64) -> Vec<(DVec3, DVec3)> {
        self.data
            .curve
            .uniform_params(per_segment.max(1))
            .into_iter()
            .map(|u| {
                let e = self.data.curve.eval(u);
                (e.position, e.position + e.d1 * scale)
            })
            .collect()
    }

    /// `u(s)` for lengths in increasing order: the first length's interval of the table is
    /// searched for and each later one walked to, as in
    /// [`lengths_at_sorted`](Self::lengths_at_sorted).
    pub fn params_at_sorted_lengths(&self, lengths: impl IntoIterator<Item = f64>) -> Vec<f64> {
        let knots: &[f64] = &self.arc().knots_s;
        let mut at = None;
        lengths
            .into_iter()
            .map(|s| {
                let s = if s > 0.0 { s.min(self.length()) } else { 0.0 };
                let j = sorted_interval(knots, &mut at, s, |knot| knot < s);
                self.param_in_interval(j, s)
            })
            .collect()
    }
}

/// The interval `[knots[j], knots[j + 1]]` (`j` at most `knots.len() - 2`) of the
/// increasing `knots` for `x`: the last knot that `passed` (a prefix of the knots passes),
/// walked to from the interval `at` of the query before while `x` does not go below its
/// start, else searched for; `at` becomes this one. The walks of
/// [`Path::lengths_at_sorted`] and [`Path::params_at_sorted_lengths`].
fn sorted_interval(
    knots: &[f64],
    at: &mut Option<usize>,
    x: f64,
    passed: impl Fn(f64) -> bool,
) -> usize {
    let last = knots.len() - 2;
    let j = match *at {
        Some(mut j) if knots[j] <= x => {
            while j < last && passed(knots[j + 1]) {
                j += 1;
            }
            j
        }
        _ => knots
            .partition_point(|&knot| passed(knot))
            .saturating_sub(1)
            .min(last),
    };
    *at = Some(j);
    j
}

/// `∫_a^b |k p'(u)| du` by the 8-point Gauss-Legendre rule (`k` the direction scale).
fn gl8_scaled(curve: &UniformCubicBSpline, a: f64, b: f64) -> f64 {
    let k = curve.direction_scale();
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    // [a, b] lies in one segment: its nodes are evaluated there without locating each one
    // (the same local t that locating gives, so the same bits), four speeds at once in
    // lanes with the arithmetic of `(segment_derivative(t) * k).length()`, summed in the
    // order of the nodes
    let seg = (a.max(0.0) as usize).min(curve.segment_count() - 1);
    let base = seg as f64;
    let c = curve.segment_coeffs(seg);
    let coeffs = [V3::splat(c[1]), V3::splat(c[2]), V3::splat(c[3])];
    let mut sum = 0.0;
    for pair in GAUSS_LEGENDRE_8.chunks_exact(2) {
        let [(x0, w0), (x1, w1)] = [pair[0], pair[1]];
        let t = f64x4::new([
            (mid - half * x0) - base,
            (mid + half * x0) - base,
            (mid - half * x1) - base,
            (mid + half * x1) - base,
        ]);
        let f = V3::derivative(coeffs, t)
            .scale(f64x4::splat(k))
            .length()
            .to_array();
        sum += w0 * (f[0] + f[1]);
        sum += w1 * (f[2] + f[3]);
    }
    sum * half
}

/// Adaptive halving of `[a, b]`; reports each accepted interval's end and (scaled) length.
fn adapt(
    curve: &UniformCubicBSpline,
    a: f64,
    b: f64,
    whole: f64,
    tol_per_unit: f64,
    depth: u32,
    accept: &mut impl FnMut(f64, f64),
) {
    let m = 0.5 * (a + b);
    let left = gl8_scaled(curve, a, m);
    let right = gl8_scaled(curve, m, b);
    if depth >= MAX_DEPTH || (left + right - whole).abs() <= tol_per_unit * (b - a) {
        accept(m, left);
        accept(b, right);
        return;
    }
    adapt(curve, a, m, left, tol_per_unit, depth + 1, accept);
    adapt(curve, m, b, right, tol_per_unit, depth + 1, accept);
}

/// A place on the path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Place {
    /// Global parameter.
    pub u: f64,
    /// 1-based segment.
    pub segment: usize,
    /// Local parameter in the segment.
    pub t: f64,
    /// Arc length from the start.
    pub s: f64,
}

impl Place {
    /// The place of parameter `u` on `path`.
    #[must_use]
    pub fn on(path: &Path, u: f64) -> Place {
        let at = path.locate(u);
        Place {
            u,
            segment: at.segment,
            t: at.t,
            s: path.length_at(u),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::spiral;

    #[test]
    fn an_edited_path_takes_over_the_table_before_the_edit_with_its_bits() {
        use crate::edit::{Polygon, first_changed_segment};
        let old = Path::new(
            UniformCubicBSpline::new(crate::builtin::random_walk(803, 5, 1.0), false).unwrap(),
        );
        let _ = old.length();
        let polygon = Polygon::of_path(&old);
        for (moved, to) in [
            (0, DVec3::ONE),
            (300, DVec3::splat(0.5)),
            (802, DVec3::ZERO),
            (400, DVec3::splat(1e3)),
        ] {
            let mut edited = polygon.clone();
            let first = polygon.moved(&[moved], &[to]).unwrap().apply(&mut edited);
            let fresh = edited.to_path().unwrap();
            // an edit of an edit whose table was never made takes over from the first
            let between = edited
                .to_path()
                .unwrap()
                .edit_of(&old, first_changed_segment(first, false));
            let reused = edited
                .to_path()
                .unwrap()
                .edit_of(&between, first_changed_segment(first, false));
            // before the edit, lengths come from the path before it until the table is made
            for u in [
                0.0,
                0.5 * first as f64,
                first as f64 - 1e-9,
                first as f64 + 0.5,
            ] {
                assert_eq!(
                    reused.length_at(u),
                    fresh.length_at(u),
                    "moved {moved}, u {u}"
                );
            }
            let (a, b) = (fresh.arc(), reused.arc());
            assert_eq!(a.knots_u, b.knots_u, "moved {moved}");
            assert_eq!(a.knots_s, b.knots_s, "moved {moved}");
        }
    }

    #[test]
    fn quadrature_in_lanes_has_the_bits_of_the_scalar_rule() {
        // the 8-point rule node by node, as a lone speed is computed
        let scalar = |curve: &UniformCubicBSpline, a: f64, b: f64| {
            let k = curve.direction_scale();
            let (half, mid) = (0.5 * (b - a), 0.5 * (a + b));
            let seg = (a.max(0.0) as usize).min(curve.segment_count() - 1);
            let base = seg as f64;
            let mut sum = 0.0;
            for &(x, w) in &GAUSS_LEGENDRE_8 {
                let f1 = (curve.segment_derivative(seg, (mid - half * x) - base) * k).length();
                let f2 = (curve.segment_derivative(seg, (mid + half * x) - base) * k).length();
                sum += w * (f1 + f2);
            }
            sum * half
        };
        let points = crate::builtin::random_walk(50, 0x9e37_79b9, 3.0);
        let curve = UniformCubicBSpline::new(points, false).unwrap();
        for i in 0..4000 {
            let a = f64::from(i) * 47.0 / 4000.0;
            let b = a.floor() + (a.fract() + f64::from(i % 7 + 1) * 0.1).min(1.0);
            assert_eq!(
                gl8_scaled(&curve, a, b).to_bits(),
                scalar(&curve, a, b).to_bits(),
                "[{a}, {b}]"
            );
        }
    }

    #[test]
    fn straight_line_length_is_exact() {
        let d = DVec3::new(3.0, 4.0, 12.0); // |d| = 13
        let pts: Vec<_> = (0..8).map(|k| k as f64 * d).collect();
        let path = Path::new(UniformCubicBSpline::new(pts, false).unwrap());
        assert!((path.length() - 13.0 * 5.0).abs() < 1e-12);
        assert!((path.length_at(2.5) - 13.0 * 2.5).abs() < 1e-12);
        assert!((path.param_at(13.0 * 1.25) - 1.25).abs() < 1e-12);
    }

    /// Composite 8-point Gauss-Legendre on a very fine uniform grid, as an independent
    /// reference for the adaptive table.
    fn brute_force_length(curve: &UniformCubicBSpline, u: f64) -> f64 {
        let n = 4000;
        let k = curve.direction_scale();
        (0..n)
            .map(|i| {
                let a = u * i as f64 / n as f64;
                let b = u * (i + 1) as f64 / n as f64;
                gl8_scaled(curve, a, b) / k
            })
            .sum()
    }

    #[test]
    fn spiral_length_matches_brute_force() {
        let path = Path::new(spiral());
        let reference = brute_force_length(path.curve(), path.u_max());
        assert!((path.length() - reference).abs() <= 1e-11 * reference);
        for u in [0.25, 3.0, 4.75, 8.5] {
            let r = brute_force_length(path.curve(), u);
            assert!((path.length_at(u) - r).abs() <= 1e-11 * reference, "s({u})");
        }
    }

    #[test]
    fn cusp_length_is_accurate() {
        // Three equal points make p' vanish at a cusp; the table must still be accurate.
        let pts = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(3.0, 3.0, 1.0),
            DVec3::new(4.0, 3.0, 1.0),
        ];
        let path = Path::new(UniformCubicBSpline::new(pts, false).unwrap());
        let reference = brute_force_length(path.curve(), path.u_max());
        assert!((path.length() - reference).abs() <= 1e-9 * reference);
        for s in [0.1, 1.0, 2.0, path.length() * 0.5, path.length() - 1e-3] {
            let u = path.param_at(s);
            assert!((path.length_at(u) - s).abs() < 1e-10, "s = {s}");
        }
    }

    #[test]
    fn inverse_round_trips() {
        let path = Path::new(spiral());
        for i in 0..=200 {
            let s = path.length() * i as f64 / 200.0;
            let u = path.param_at(s);
            assert!((path.length_at(u) - s).abs() < 1e-10 * path.length());
        }
        assert_eq!(path.param_at(-5.0), 0.0);
        assert_eq!(path.param_at(1e9), path.u_max());
    }

    #[test]
    fn equal_arc_params_are_equally_spaced() {
        let path = Path::new(spiral());
        let us = path.equal_arc_params(101);
        assert_eq!(us.len(), 101);
        assert_eq!(us[0], 0.0);
        assert_eq!(us[100], path.u_max());
        let step = path.length() / 100.0;
        for (i, &u) in us.iter().enumerate() {
            assert!((path.length_at(u) - step * i as f64).abs() < 1e-9 * path.length());
        }
        let walked = path.lengths_at_sorted(us.iter().copied());
        for (&u, s) in us.iter().zip(&walked) {
            assert_eq!(*s, path.length_at(u));
        }
        let stepped = path.arc_step_params(step);
        assert_eq!(stepped.len(), 101);
    }

    #[test]
    fn sorted_queries_in_batches_are_the_single_queries() {
        // batches that start anywhere along the path, one that goes back, repeated values
        // and values on the table's knots
        let path = Path::new(spiral());
        let us: Vec<f64> = (0..=700).map(|i| path.u_max() * i as f64 / 700.0).collect();
        let lengths: Vec<f64> = us.iter().map(|&u| path.length_at(u)).collect();
        let knot_us = path.arc().knots_u.clone();
        let knot_ss = path.arc().knots_s.clone();
        for batch in [1, 3, 64, 701] {
            for (u_batch, s_batch) in us.chunks(batch).zip(lengths.chunks(batch)).rev() {
                let walked = path.lengths_at_sorted(u_batch.iter().copied());
                assert!(
                    walked
                        .iter()
                        .zip(s_batch)
                        .all(|(a, b)| a.to_bits() == b.to_bits())
                );
                let params = path.params_at_sorted_lengths(s_batch.iter().copied());
                let searched: Vec<f64> = s_batch.iter().map(|&s| path.param_at(s)).collect();
                assert_eq!(params, searched, "batch of {batch} from u {}", u_batch[0]);
            }
        }
        let back = [3.0, 3.0, 1.0, knot_us[20], knot_us[20], knot_us[19], 5.5];
        let walked = path.lengths_at_sorted(back);
        for (u, s) in back.into_iter().zip(walked) {
            assert_eq!(s.to_bits(), path.length_at(u).to_bits(), "u {u}");
        }
        let back = [knot_ss[30], knot_ss[30], knot_ss[29], 0.0, knot_ss[7] * 1.5];
        let params = path.params_at_sorted_lengths(back);
        for (s, u) in back.into_iter().zip(params) {
            assert_eq!(u.to_bits(), path.param_at(s).to_bits(), "s {s}");
        }
    }

    #[test]
    fn zero_length_curve_is_finite() {
        let path = Path::new(UniformCubicBSpline::new(vec![DVec3::ONE; 5], false).unwrap());
        assert_eq!(path.length(), 0.0);
        assert_eq!(path.param_at(1.0), 0.0);
        assert_eq!(path.equal_arc_params(3), vec![0.0, 1.0, 2.0]);
    }
}
