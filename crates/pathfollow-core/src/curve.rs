//! The approximating uniform cubic B-spline of the assignment (its equations 1.1 to 1.4).
//!
//! # Parameterisation
//!
//! With control points `r_0 .. r_{n-1}` an open curve has `n - 3` segments. Segment `i`
//! (1-based, as in the assignment) is defined by `r_{i-1}, r_i, r_{i+1}, r_{i+2}` and, for
//! `t` in `[0, 1]`,
//!
//! ```text
//! p_i(t) = [t^3 t^2 t 1] * 1/6 * | -1  3 -3  1 | * [r_{i-1} r_i r_{i+1} r_{i+2}]^T
//!                                |  3 -6  3  0 |
//!                                | -3  0  3  0 |
//!                                |  1  4  1  0 |
//! ```
//!
//! The whole curve is addressed by a global parameter `u` in `[0, n - 3]`: segment `i` covers
//! `u` in `[i - 1, i]` with `t = u - (i - 1)`, so `t = 1` of segment `i` is `t = 0` of segment
//! `i + 1`. Knots are unit spaced, so derivatives with respect to `t` and to `u` are equal.
//! The curve is C2: position, first and second derivative agree where segments meet.
//!
//! A *closed* curve wraps the control polygon (`r_n = r_0`, ...) and has `n` segments; it is a
//! C2 loop with `u` in `[0, n]`.
//!
//! Derivatives are those of the matrix form: (1.3)/(1.4) for the first and its derivative
//! for the second,
//!
//! ```text
//! p_i'(t)  = 1/2 [ -(1-t)^2 r_{i-1} + (3t^2 - 4t) r_i + (-3t^2 + 2t + 1) r_{i+1} + t^2 r_{i+2} ]
//! p_i''(t) = (1-t) r_{i-1} + (3t - 2) r_i + (1 - 3t) r_{i+1} + t r_{i+2}
//! ```
//!
//! Each segment is stored as the coefficients of its power form and evaluated by Horner's
//! rule, which makes evaluation a handful of fused multiply-adds.

use std::sync::OnceLock;

use glam::DVec3;
use thiserror::Error;

use crate::numerics::{PROBES_PER_SEGMENT, TINY_SQUARED_LENGTH, quadratic_roots};

/// The largest absolute control-point coordinate accepted.
///
/// Products of two coordinates (cross products) and squared lengths must stay finite in
/// `f64`; all direction computations are additionally rescaled by [`UniformCubicBSpline::direction_scale`],
/// so coordinates down to the smallest normal `f64` work too.
pub const MAX_ABS_COORDINATE: f64 = 1e150;

/// Why a set of control points does not make a curve.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CurveError {
    /// Too few control points for even one segment.
    #[error(
        "found {found} control point{s}, need at least {needed}: {rule}",
        s = if *found == 1 { "" } else { "s" },
        rule = if *closed { "a closed curve of n points has n segments" } else { "n points make n-3 segments" }
    )]
    TooFewPoints {
        /// How many points were given.
        found: usize,
        /// How many are needed.
        needed: usize,
        /// Whether a closed curve was asked for.
        closed: bool,
    },
    /// A coordinate is NaN or infinite.
    #[error("control point {index} has a coordinate that is not a finite number")]
    NotFinite {
        /// 0-based index of the point.
        index: usize,
    },
    /// A coordinate is too large for the curve math to stay finite.
    #[error(
        "control point {index} has a coordinate of magnitude {value:e}, larger than the {MAX_ABS_COORDINATE:e} supported"
    )]
    TooLarge {
        /// 0-based index of the point.
        index: usize,
        /// The offending coordinate.
        value: f64,
    },
}

/// Where on the curve a global parameter `u` falls: segment (1-based) and local `t` in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentParam {
    /// 1-based segment number, as in the assignment (`p_1` is the first segment).
    pub segment: usize,
    /// Local parameter in `[0, 1]`.
    pub t: f64,
}

/// Position and derivatives at one parameter value. Derivatives are with respect to `t`
/// (equivalently `u`), in the control points' units per unit parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// `p(u)`.
    pub position: DVec3,
    /// `p'(u)`.
    pub d1: DVec3,
    /// `p''(u)`.
    pub d2: DVec3,
}

/// An approximating uniform cubic B-spline, open or closed.
#[derive(Debug, Clone)]
pub struct UniformCubicBSpline {
    points: Vec<DVec3>,
    closed: bool,
    /// Per segment: `p(t) = ((c[3] t + c[2]) t + c[1]) t + c[0]`.
    coeffs: Vec<[DVec3; 4]>,
    direction_scale: f64,
    /// The curve's bounding box, found on first use.
    bounding_box: OnceLock<(DVec3, DVec3)>,
}

impl UniformCubicBSpline {
    /// Builds the curve. An open curve needs at least 4 points, a closed one at least 3.
    /// Every coordinate must be finite and at most [`MAX_ABS_COORDINATE`] in magnitude.
    /// Repeated points are allowed (the tangent may vanish there).
    ///
    /// # Errors
    ///
    /// [`CurveError`] for too few points or a coordinate that is not finite or too large.
    ///
    /// # Examples
    ///
    /// The assignment's formula: `p1(0) = (r0 + 4 r1 + r2) / 6`.
    ///
    /// ```
    /// use glam::DVec3;
    /// use pathfollow_core::UniformCubicBSpline;
    ///
    /// let points = vec![
    ///     DVec3::new(0.0, 0.0, 0.0),
    ///     DVec3::new(0.0, 10.0, 5.0),
    ///     DVec3::new(10.0, 10.0, 10.0),
    ///     DVec3::new(10.0, 0.0, 15.0),
    ///     DVec3::new(0.0, 0.0, 20.0),
    /// ];
    /// let curve = UniformCubicBSpline::new(points.clone(), false)?;
    /// assert_eq!(curve.segment_count(), 2); // n - 3 for an open curve
    /// let start = (points[0] + 4.0 * points[1] + points[2]) / 6.0;
    /// assert!(curve.position(0.0).distance(start) < 1e-12);
    /// assert!(UniformCubicBSpline::new(points[..3].to_vec(), false).is_err());
    /// # Ok::<(), pathfollow_core::CurveError>(())
    /// ```
    pub fn new(points: Vec<DVec3>, closed: bool) -> Result<Self, CurveError> {
        let needed = if closed { 3 } else { 4 };
        if points.len() < needed {
            return Err(CurveError::TooFewPoints {
                found: points.len(),
                needed,
                closed,
            });
        }
        let mut max_abs = 0.0f64;
        for (index, p) in points.iter().enumerate() {
            if !p.is_finite() {
                return Err(CurveError::NotFinite { index });
            }
            for value in p.to_array() {
                if value.abs() > MAX_ABS_COORDINATE {
                    return Err(CurveError::TooLarge { index, value });
                }
            }
            max_abs = max_abs.max(p.abs().max_element());
        }
        let n = points.len();
        let segments = if closed { n } else { n - 3 };
        let coeffs = (0..segments)
            .map(|s| {
                let r = |k: usize| points[(s + k) % n];
                power_form([r(0), r(1), r(2), r(3)])
            })
            .collect();
        Ok(Self {
            points,
            closed,
            coeffs,
            direction_scale: power_of_two_reciprocal(max_abs),
            bounding_box: OnceLock::new(),
        })
    }

    /// The control points as given.
    #[must_use]
    pub fn control_points(&self) -> &[DVec3] {
        &self.points
    }

    /// Whether the control polygon wraps around.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Number of segments: `n - 3` open, `n` closed.
    #[must_use]
    pub fn segment_count(&self) -> usize {
        self.coeffs.len()
    }

    /// The largest global parameter, equal to [`segment_count`](Self::segment_count).
    #[must_use]
    pub fn u_max(&self) -> f64 {
        self.coeffs.len() as f64
    }

    /// A power of two `k` with `k * max|coordinate|` in `[0.5, 1)` (1 when all points are 0).
    ///
    /// Multiplying derivatives by it is exact and keeps cross products and squared lengths of
    /// directions away from overflow and underflow, whatever the units of the file.
    #[must_use]
    pub fn direction_scale(&self) -> f64 {
        self.direction_scale
    }

    /// The four control points of segment `segment` (1-based).
    #[must_use]
    pub fn segment_control_points(&self, segment: usize) -> [DVec3; 4] {
        let n = self.points.len();
        let s = segment.clamp(1, self.segment_count()) - 1;
        [0, 1, 2, 3].map(|k| self.points[(s + k) % n])
    }

    /// The cubic Bézier control points of segment `segment` (1-based): the same cubic in
    /// Bernstein form, `p(t) = Σ b_k B_k³(t)`. From the B-spline control points
    /// `r0..r3` (Farin, *Curves and Surfaces for CAGD*, 5th ed., §8.3):
    /// `b0 = (r0 + 4 r1 + r2) / 6`, `b1 = (2 r1 + r2) / 3`, `b2 = (r1 + 2 r2) / 3`,
    /// `b3 = (r1 + 4 r2 + r3) / 6`. The segment lies in their convex hull, and their second
    /// differences bound `|p''|`, which is what a flattening needs.
    #[must_use]
    pub fn segment_bezier(&self, segment: usize) -> [DVec3; 4] {
        let [r0, r1, r2, r3] = self.segment_control_points(segment);
        [
            (r0 + 4.0 * r1 + r2) / 6.0,
            (2.0 * r1 + r2) / 3.0,
            (r1 + 2.0 * r2) / 3.0,
            (r1 + 4.0 * r2 + r3) / 6.0,
        ]
    }

    /// `p` at local parameter `t` in `[0, 1]` of segment `segment` (0-based), without
    /// locating a global parameter: one Horner evaluation.
    #[inline]
    #[must_use]
    pub fn segment_position(&self, segment: usize, t: f64) -> DVec3 {
        horner_position(&self.coeffs[segment.min(self.coeffs.len() - 1)], t)
    }

    /// `p'` at local parameter `t` of segment `segment` (0-based), like
    /// [`segment_position`](Self::segment_position).
    #[inline]
    #[must_use]
    pub fn segment_derivative(&self, segment: usize, t: f64) -> DVec3 {
        horner_d1(&self.coeffs[segment.min(self.coeffs.len() - 1)], t)
    }

    /// Clamps `u` to `[0, u_max]` (NaN becomes 0).
    #[must_use]
    pub fn clamp_u(&self, u: f64) -> f64 {
        if u > 0.0 { u.min(self.u_max()) } else { 0.0 }
    }

    /// Splits a global parameter into segment and local `t`. `u` is clamped to the curve.
    /// Interior integers go to the start of the next segment (`t = 0`); `u = u_max` is
    /// `t = 1` of the last segment.
    #[must_use]
    pub fn locate(&self, u: f64) -> SegmentParam {
        let u = self.clamp_u(u);
        let last = self.segment_count() - 1;
        // u >= 0 here, so truncation is floor (and avoids a libm call on baseline x86-64)
        let index = (u as usize).min(last);
        SegmentParam {
            segment: index + 1,
            t: u - index as f64,
        }
    }

    /// The global parameter of a (segment, t) pair.
    #[must_use]
    pub fn global_u(&self, at: SegmentParam) -> f64 {
        (at.segment as f64 - 1.0) + at.t
    }

    #[inline]
    fn coeffs_at(&self, u: f64) -> (&[DVec3; 4], f64) {
        let at = self.locate(u);
        (&self.coeffs[at.segment - 1], at.t)
    }

    /// `p(u)`.
    #[inline]
    #[must_use]
    pub fn position(&self, u: f64) -> DVec3 {
        let (c, t) = self.coeffs_at(u);
        horner_position(c, t)
    }

    /// `p'(u)`, the tangent of (1.3)/(1.4).
    #[inline]
    #[must_use]
    pub fn derivative(&self, u: f64) -> DVec3 {
        let (c, t) = self.coeffs_at(u);
        horner_d1(c, t)
    }

    /// `p''(u)`.
    #[inline]
    #[must_use]
    pub fn second_derivative(&self, u: f64) -> DVec3 {
        let (c, t) = self.coeffs_at(u);
        horner_d2(c, t)
    }

    /// Position, first and second derivative at `u`.
    #[inline]
    #[must_use]
    pub fn eval(&self, u: f64) -> CurvePoint {
        let (c, t) = self.coeffs_at(u);
        CurvePoint {
            position: horner_position(c, t),
            d1: horner_d1(c, t),
            d2: horner_d2(c, t),
        }
    }

    /// Position and derivatives of segment `segment` (1-based) at local `t` in `[0, 1]`.
    #[must_use]
    pub fn eval_segment(&self, segment: usize, t: f64) -> CurvePoint {
        self.eval(self.global_u(SegmentParam { segment, t }))
    }

    /// The power-basis coefficients `[c0, c1, c2, c3]` of segment `segment` (0-based,
    /// clamped to the last), `p(t) = c0 + c1 t + c2 t² + c3 t³`: for the RMF's four-lane
    /// query, which does the arithmetic of [`secant`](Self::secant) and the derivative itself.
    #[inline]
    pub(crate) fn segment_coeffs(&self, segment: usize) -> &[DVec3; 4] {
        &self.coeffs[segment.min(self.coeffs.len() - 1)]
    }

    /// The secant of segment `segment` (0-based) between local parameters `t0` and `t1`:
    /// the vector `S` with `p(t1) - p(t0) = (t1 - t0) S`, computed as
    /// `c1 + c2 (t0 + t1) + c3 (t0² + t0 t1 + t1²)` from the power form, so it has full
    /// precision however close `t1` is to `t0` (where it becomes `p'(t0)`), unlike a
    /// difference of two positions.
    #[inline]
    #[must_use]
    pub fn secant(&self, segment: usize, t0: f64, t1: f64) -> DVec3 {
        let c = &self.coeffs[segment.min(self.coeffs.len() - 1)];
        c[1] + c[2] * (t0 + t1) + c[3] * (t0 * t0 + t0 * t1 + t1 * t1)
    }

    /// The unit tangent direction at `u`, or `None` where the curve has no direction at all
    /// (every control point equal).
    ///
    /// Where `p'` vanishes (a cusp, or a stretch that stands still because of repeated
    /// control points) the direction is the one the curve leaves in: `p'` at the first place
    /// after `u` where it moves (wrapping round a closed curve), or, at the end of an open
    /// curve, the one it arrived in.
    #[inline]
    #[must_use]
    pub fn unit_tangent(&self, u: f64) -> Option<DVec3> {
        let at = self.locate(u);
        self.unit_tangent_at(at.segment - 1, at.t, u)
    }

    /// [`unit_tangent`](Self::unit_tangent) at `u`, which lies at local `t` of segment
    /// `segment` (0-based) as [`locate`](Self::locate) puts it: for callers that know the
    /// segment already (the RMF's batch query).
    #[inline]
    pub(crate) fn unit_tangent_at(&self, segment: usize, t: f64, u: f64) -> Option<DVec3> {
        self.unit_tangent_from(self.segment_derivative(segment, t), u)
    }

    /// [`unit_tangent`](Self::unit_tangent) at `u` from `d1 = p'(u)` (as
    /// [`eval`](Self::eval) gives it): for callers that evaluate the curve there anyway.
    #[inline]
    pub(crate) fn unit_tangent_from(&self, d1: DVec3, u: f64) -> Option<DVec3> {
        let d = d1 * self.direction_scale;
        let len2 = d.length_squared();
        if len2 > TINY_SQUARED_LENGTH && len2.is_finite() {
            return Some(d * (1.0 / len2.sqrt()));
        }
        self.heading_where_stationary(u)
    }

    /// [`unit_tangent`](Self::unit_tangent) where `p'(u)` vanishes: the direction of the
    /// first place after `u` where the curve moves, or the last before it.
    #[cold]
    fn heading_where_stationary(&self, u: f64) -> Option<DVec3> {
        let k = self.direction_scale;
        let moving = |x: f64| {
            let d = self.derivative(x) * k;
            (d.length_squared() > TINY_SQUARED_LENGTH && d.is_finite()).then(|| d.normalize())
        };
        let u = self.clamp_u(u);
        let u_max = self.u_max();
        let step = 1.0 / PROBES_PER_SEGMENT as f64;
        let probes = self.segment_count() * PROBES_PER_SEGMENT;
        let ahead = std::iter::once(1e-6)
            .chain((1..=probes).map(|j| j as f64 * step))
            .map(|d| u + d)
            .map(|x| if self.closed { x % u_max } else { x })
            .take_while(|&x| x <= u_max);
        let behind = std::iter::once(1e-6)
            .chain((1..=probes).map(|j| j as f64 * step))
            .map(|d| u - d)
            .take_while(|&x| x >= 0.0);
        ahead.chain(behind).find_map(moving)
    }

    /// Writes `p(u)` at `per_segment` equal steps of `t` in every segment (t = k/N,
    /// k = 0..N-1) and the end point `t = 1` of the last segment (on a closed curve the
    /// start again, so that the loop is drawn closed).
    ///
    /// This is the fast path for dense sampling: no parameter lookups, one Horner
    /// evaluation per point.
    pub fn positions_uniform_into(&self, per_segment: usize, out: &mut Vec<DVec3>) {
        out.clear();
        if per_segment == 0 {
            return;
        }
        out.reserve(self.coeffs.len() * per_segment + 1);
        let step = 1.0 / per_segment as f64;
        for c in &self.coeffs {
            for k in 0..per_segment {
                out.push(horner_position(c, k as f64 * step));
            }
        }
        out.push(horner_position(
            self.coeffs.last().expect("has segments"),
            1.0,
        ));
    }

    /// Like [`positions_uniform_into`](Self::positions_uniform_into) for position and both
    /// derivatives.
    pub fn eval_uniform_into(&self, per_segment: usize, out: &mut Vec<CurvePoint>) {
        out.clear();
        if per_segment == 0 {
            return;
        }
        out.reserve(self.coeffs.len() * per_segment + 1);
        let step = 1.0 / per_segment as f64;
        let point = |c: &[DVec3; 4], t: f64| CurvePoint {
            position: horner_position(c, t),
            d1: horner_d1(c, t),
            d2: horner_d2(c, t),
        };
        for c in &self.coeffs {
            for k in 0..per_segment {
                out.push(point(c, k as f64 * step));
            }
        }
        out.push(point(self.coeffs.last().expect("has segments"), 1.0));
    }

    /// The global parameters that [`positions_uniform_into`](Self::positions_uniform_into)
    /// samples, in order.
    #[must_use]
    pub fn uniform_params(&self, per_segment: usize) -> Vec<f64> {
        let mut us = Vec::with_capacity(self.coeffs.len() * per_segment.max(1) + 1);
        for s in 0..self.coeffs.len() {
            for k in 0..per_segment {
                us.push(s as f64 + k as f64 / per_segment as f64);
            }
        }
        us.push(self.u_max());
        us
    }

    /// The axis-aligned bounding box of the curve itself (not of its control polygon),
    /// exact: per segment and axis, the cubic's extremes lie at the ends or at the roots of
    /// its derivative. Found once (in time linear in the segments), then kept.
    #[must_use]
    pub fn bounding_box(&self) -> (DVec3, DVec3) {
        *self.bounding_box.get_or_init(|| self.find_bounding_box())
    }

    fn find_bounding_box(&self) -> (DVec3, DVec3) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for c in &self.coeffs {
            let mut include = |t: f64| {
                let p = horner_position(c, t);
                lo = lo.min(p);
                hi = hi.max(p);
            };
            include(0.0);
            include(1.0);
            // d/dt (c3 t^3 + c2 t^2 + c1 t + c0) = 3 c3 t^2 + 2 c2 t + c1, per axis
            let (a, b, cc) = (
                (3.0 * c[3]).to_array(),
                (2.0 * c[2]).to_array(),
                c[1].to_array(),
            );
            for axis in 0..3 {
                for t in quadratic_roots(a[axis], b[axis], cc[axis]) {
                    if (0.0..=1.0).contains(&t) {
                        include(t);
                    }
                }
            }
        }
        (lo, hi)
    }
}

/// The power-form coefficients `[c0, c1, c2, c3]` of the segment over `r`, from the basis
/// matrix of (1.2): row `k` of `M/6` weighs `r` for `t^(3-k)`.
fn power_form(r: [DVec3; 4]) -> [DVec3; 4] {
    let [r0, r1, r2, r3] = r;
    [
        (r0 + 4.0 * r1 + r2) / 6.0,
        (r2 - r0) / 2.0,
        (r0 - 2.0 * r1 + r2) / 2.0,
        (-r0 + 3.0 * r1 - 3.0 * r2 + r3) / 6.0,
    ]
}

#[inline(always)]
fn horner_position(c: &[DVec3; 4], t: f64) -> DVec3 {
    ((c[3] * t + c[2]) * t + c[1]) * t + c[0]
}

#[inline(always)]
fn horner_d1(c: &[DVec3; 4], t: f64) -> DVec3 {
    (c[3] * (3.0 * t) + c[2] * 2.0) * t + c[1]
}

#[inline(always)]
fn horner_d2(c: &[DVec3; 4], t: f64) -> DVec3 {
    c[3] * (6.0 * t) + c[2] * 2.0
}

/// The power of two closest below `1 / x` (so that `x * k` is in `[0.5, 1)`), 1 for `x = 0`.
fn power_of_two_reciprocal(x: f64) -> f64 {
    if x == 0.0 {
        return 1.0;
    }
    let exp = x.log2().floor() as i32 + 1;
    2f64.powi(-exp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bezier_form_is_the_same_cubic() {
        let points: Vec<DVec3> = (0..7)
            .map(|i| {
                let x = f64::from(i);
                DVec3::new(x.sin() * 3.0, x * x * 0.1, (x * 1.7).cos())
            })
            .collect();
        for closed in [false, true] {
            let curve = UniformCubicBSpline::new(points.clone(), closed).unwrap();
            for s in 0..curve.segment_count() {
                let [b0, b1, b2, b3] = curve.segment_bezier(s + 1);
                for k in 0..=10 {
                    let t = f64::from(k) / 10.0;
                    let m = 1.0 - t;
                    let bernstein = b0 * (m * m * m)
                        + b1 * (3.0 * m * m * t)
                        + b2 * (3.0 * m * t * t)
                        + b3 * (t * t * t);
                    let exact = curve.position(s as f64 + t);
                    assert!(bernstein.distance(exact) < 1e-12, "{closed} {s} {t}");
                    assert!(curve.segment_position(s, t).distance(exact) < 1e-12);
                }
            }
        }
    }

    fn spiral() -> UniformCubicBSpline {
        crate::builtin::spiral()
    }

    fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
        (a - b).abs().max_element() <= tol
    }

    #[test]
    fn assignment_reference_values() {
        // The assignment's reference values (checked against SciPy by its authors) and the
        // matrix forms worked out by hand: p = (r0 + 4 r1 + r2)/6, p' = (r2 - r0)/2,
        // p'' = r0 - 2 r1 + r2 at t = 0.
        let c = spiral();
        let p = c.eval_segment(1, 0.0);
        assert!(close(
            p.position,
            DVec3::new(10.0 / 6.0, 50.0 / 6.0, 5.0),
            1e-12
        ));
        assert!(close(p.d1, DVec3::new(5.0, 5.0, 5.0), 1e-12));
        assert!(close(p.d2, DVec3::new(10.0, -10.0, 0.0), 1e-12));
        // t = 1 of segment 1 by hand: (r1 + 4 r2 + r3)/6, (r3 - r1)/2, r1 - 2 r2 + r3.
        let q = c.eval_segment(1, 1.0);
        let [_, r1, r2, r3] = c.segment_control_points(1);
        assert!(close(q.position, (r1 + 4.0 * r2 + r3) / 6.0, 1e-12));
        assert!(close(q.d1, (r3 - r1) / 2.0, 1e-12));
        assert!(close(q.d2, r1 - 2.0 * r2 + r3, 1e-12));
    }

    #[test]
    fn segments_and_locate() {
        let c = spiral();
        assert_eq!(c.segment_count(), 9);
        assert_eq!(c.locate(0.0), SegmentParam { segment: 1, t: 0.0 });
        assert_eq!(c.locate(2.0), SegmentParam { segment: 3, t: 0.0 });
        assert_eq!(c.locate(9.0), SegmentParam { segment: 9, t: 1.0 });
        assert_eq!(c.locate(99.0), SegmentParam { segment: 9, t: 1.0 });
        assert_eq!(c.locate(f64::NAN), SegmentParam { segment: 1, t: 0.0 });
        // t = 1 of segment i is t = 0 of segment i + 1
        for i in 1..9 {
            let a = c.eval_segment(i, 1.0);
            let b = c.eval_segment(i + 1, 0.0);
            assert!(close(a.position, b.position, 1e-12));
            assert!(close(a.d1, b.d1, 1e-12));
            assert!(close(a.d2, b.d2, 1e-12));
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let c = spiral();
        for &u in &[0.3, 1.7, 4.5, 8.9] {
            let h = 1e-5;
            let fd1 = (c.position(u + h) - c.position(u - h)) / (2.0 * h);
            let fd2 = (c.derivative(u + h) - c.derivative(u - h)) / (2.0 * h);
            assert!(close(c.derivative(u), fd1, 1e-6), "p' at {u}");
            assert!(close(c.second_derivative(u), fd2, 1e-6), "p'' at {u}");
        }
    }

    #[test]
    fn reproduces_straight_lines() {
        // A B-spline reproduces linear functions: equally spaced collinear points give
        // p(u) = r0 + (u + 1) d.
        let d = DVec3::new(1.0, 2.0, -2.0);
        let pts: Vec<_> = (0..7).map(|k| k as f64 * d).collect();
        let c = UniformCubicBSpline::new(pts, false).unwrap();
        for k in 0..=40 {
            let u = k as f64 * 0.1;
            assert!(close(c.position(u), (u + 1.0) * d, 1e-12));
            assert!(close(c.derivative(u), d, 1e-12));
            assert!(close(c.second_derivative(u), DVec3::ZERO, 1e-12));
        }
    }

    #[test]
    fn closed_curve_wraps_c2() {
        let pts = vec![
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(-1.0, 0.0, 0.5),
            DVec3::new(0.0, -1.0, 0.0),
        ];
        let c = UniformCubicBSpline::new(pts, true).unwrap();
        assert_eq!(c.segment_count(), 4);
        let a = c.eval(0.0);
        let b = c.eval(4.0);
        assert!(close(a.position, b.position, 1e-12));
        assert!(close(a.d1, b.d1, 1e-12));
        assert!(close(a.d2, b.d2, 1e-12));
    }

    #[test]
    fn secant_is_the_chord_over_the_step() {
        let c = spiral();
        for (seg, t0, t1) in [(0, 0.1, 0.7), (4, 0.0, 1.0), (8, 0.5, 0.25)] {
            let chord = c.eval_segment(seg + 1, t1).position - c.eval_segment(seg + 1, t0).position;
            assert!(close(c.secant(seg, t0, t1) * (t1 - t0), chord, 1e-12));
        }
        assert!(close(
            c.secant(2, 0.3, 0.3),
            c.eval_segment(3, 0.3).d1,
            1e-12
        ));
    }

    #[test]
    fn uniform_sampling_matches_pointwise() {
        let c = spiral();
        let mut out = Vec::new();
        c.positions_uniform_into(7, &mut out);
        let us = c.uniform_params(7);
        assert_eq!(out.len(), us.len());
        assert_eq!(out.len(), 9 * 7 + 1);
        for (p, &u) in out.iter().zip(&us) {
            assert!(close(*p, c.position(u), 1e-12));
        }
    }

    #[test]
    fn bounding_box_contains_dense_samples_and_is_tight() {
        let c = spiral();
        let (lo, hi) = c.bounding_box();
        let mut dense_lo = DVec3::splat(f64::INFINITY);
        let mut dense_hi = DVec3::splat(f64::NEG_INFINITY);
        for k in 0..=90_000 {
            let p = c.position(k as f64 * 1e-4);
            assert!(p.cmpge(lo - 1e-9).all() && p.cmple(hi + 1e-9).all());
            dense_lo = dense_lo.min(p);
            dense_hi = dense_hi.max(p);
        }
        assert!(close(lo, dense_lo, 1e-6) && close(hi, dense_hi, 1e-6));
    }

    #[test]
    fn rejects_bad_point_sets() {
        let p = DVec3::ONE;
        assert_eq!(
            UniformCubicBSpline::new(vec![p; 3], false)
                .unwrap_err()
                .to_string(),
            "found 3 control points, need at least 4: n points make n-3 segments"
        );
        let mut pts = vec![p; 5];
        pts[2].y = f64::NAN;
        assert_eq!(
            UniformCubicBSpline::new(pts.clone(), false).unwrap_err(),
            CurveError::NotFinite { index: 2 }
        );
        pts[2].y = 1e200;
        assert!(matches!(
            UniformCubicBSpline::new(pts, false),
            Err(CurveError::TooLarge { index: 2, .. })
        ));
    }

    #[test]
    fn direction_scale_is_power_of_two() {
        for x in [1e-300, 1e-5, 0.7, 1.0, 3.0, 1e150] {
            let k = power_of_two_reciprocal(x);
            assert!((0.5..1.0).contains(&(x * k)), "{x} * {k}");
            assert_eq!(k.log2().fract(), 0.0);
        }
    }
}
