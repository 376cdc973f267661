//! The tilt channel: a roll about the tangent given at each control point, over every frame
//! method.
//!
//! A control point may carry a tilt `θ_i` in degrees (a file's fourth column). The tilt
//! along the path is the same uniform cubic B-spline blend of the points' tilts as the
//! position is of their coordinates (the assignment's eq. 1.2 with `θ` in place of `r`), so
//! it is as smooth as the curve, and a closed path wraps it as it wraps the points. At `u`
//! the frame of any method is turned about its own forward axis by `tilt(u)`, right-handed
//! about the direction of travel: a positive tilt lowers the right wing (the model's `-X`).
//! Tilts are taken as written, never wrapped: 350° then 370° is a turn of +20°, 0° then
//! 360° a full roll.
//!
//! [`Path`](crate::Path) carries the tilt, and [`Orienter`](crate::Orienter) applies it, in one place
//! ([`Orientation::tilted`](crate::Orientation::tilted)): a path without tilt, or with a
//! tilt of exactly 0 at `u`, gives the method's own orientation to the bit. [`fit`] finds
//! the tilt with which `rmf` follows another method (`pathfollow tilt --like`).

pub mod fit;

use thiserror::Error;

/// What is wrong with a set of tilts.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TiltError {
    /// A tilt is NaN or infinite.
    #[error("tilt {index} is not a finite number")]
    NotFinite {
        /// 0-based index of the control point.
        index: usize,
    },
    /// The tilts are not one per control point.
    #[error("{found} tilts for {points} control points: one per point is needed")]
    Count {
        /// Tilts given.
        found: usize,
        /// Control points of the curve.
        points: usize,
    },
}

/// The tilt of a path: one angle per control point, blended along the curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Tilt {
    /// The tilt at each control point, degrees, as given.
    degrees: Vec<f64>,
    /// Each segment's blend in power form, degrees: `c0 + c1 t + c2 t² + c3 t³`.
    coeffs: Vec<[f64; 4]>,
}

impl Tilt {
    /// The tilt channel of a curve whose control points have these tilts, in degrees, open
    /// or `closed` as the curve is: `n - 3` segments open, `n` closed (segment `s` blends
    /// points `s .. s + 3`, wrapped on a closed curve, as
    /// [`UniformCubicBSpline`](crate::UniformCubicBSpline) does).
    ///
    /// # Errors
    ///
    /// [`TiltError::NotFinite`] for NaN or an infinity, and [`TiltError::Count`] for fewer
    /// tilts than a curve needs (4 open, 3 closed).
    ///
    /// # Examples
    ///
    /// At the start of segment `i` the blend is `(θ[i-1] + 4θ[i] + θ[i+1]) / 6`.
    ///
    /// ```
    /// use pathfollow_core::tilt::Tilt;
    ///
    /// let tilt = Tilt::new(vec![0.0, 30.0, 60.0, 0.0, 90.0], false)?;
    /// assert!((tilt.degrees_at(1.0) - (30.0 + 4.0 * 60.0 + 0.0) / 6.0).abs() < 1e-12);
    /// assert!((tilt.at(1.0) - tilt.degrees_at(1.0).to_radians()).abs() < 1e-15);
    /// # Ok::<(), pathfollow_core::tilt::TiltError>(())
    /// ```
    pub fn new(degrees: Vec<f64>, closed: bool) -> Result<Self, TiltError> {
        if let Some(index) = degrees.iter().position(|d| !d.is_finite()) {
            return Err(TiltError::NotFinite { index });
        }
        let n = degrees.len();
        let needed = if closed { 3 } else { 4 };
        if n < needed {
            return Err(TiltError::Count {
                found: n,
                points: needed,
            });
        }
        let segments = if closed { n } else { n - 3 };
        let coeffs = (0..segments)
            .map(|s| {
                let r = |k: usize| degrees[(s + k) % n];
                let (r0, r1, r2, r3) = (r(0), r(1), r(2), r(3));
                [
                    (r0 + 4.0 * r1 + r2) / 6.0,
                    (r2 - r0) / 2.0,
                    (r0 - 2.0 * r1 + r2) / 2.0,
                    (-r0 + 3.0 * r1 - 3.0 * r2 + r3) / 6.0,
                ]
            })
            .collect();
        Ok(Self { degrees, coeffs })
    }

    /// The tilt at each control point, degrees, as given.
    #[must_use]
    pub fn degrees(&self) -> &[f64] {
        &self.degrees
    }

    /// The blended tilt at global parameter `u`, degrees (`u` clamped to the curve, NaN
    /// counts as 0, as [`UniformCubicBSpline::locate`](crate::UniformCubicBSpline::locate)
    /// has it).
    #[must_use]
    pub fn degrees_at(&self, u: f64) -> f64 {
        let last = self.coeffs.len() - 1;
        let u = if u > 0.0 {
            u.min(self.coeffs.len() as f64)
        } else {
            0.0
        };
        let index = (u as usize).min(last);
        let t = u - index as f64;
        let [c0, c1, c2, c3] = self.coeffs[index];
        ((c3 * t + c2) * t + c1) * t + c0
    }

    /// The blended tilt at `u`, radians.
    #[must_use]
    pub fn at(&self, u: f64) -> f64 {
        self.degrees_at(u).to_radians()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. 1.2 evaluated directly, with the tilts in place of the coordinates.
    fn blend(degrees: &[f64], closed: bool, u: f64) -> f64 {
        let n = degrees.len();
        let segments = if closed { n } else { n - 3 };
        let i = (u.floor() as usize).min(segments - 1);
        let t = u - i as f64;
        let r = |k: usize| degrees[(i + k) % n];
        let b = [
            (1.0 - t).powi(3) / 6.0,
            (3.0 * t.powi(3) - 6.0 * t * t + 4.0) / 6.0,
            (-3.0 * t.powi(3) + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
            t.powi(3) / 6.0,
        ];
        b[0] * r(0) + b[1] * r(1) + b[2] * r(2) + b[3] * r(3)
    }

    #[test]
    fn the_tilt_is_the_b_spline_blend_of_the_points_tilts() {
        let degrees = vec![0.0, 350.0, 370.0, -45.0, 10.0, 360.0, 720.0];
        for closed in [false, true] {
            let tilt = Tilt::new(degrees.clone(), closed).unwrap();
            let u_max = if closed { 7.0 } else { 4.0 };
            for k in 0..=700 {
                let u = u_max * f64::from(k) / 700.0;
                let want = blend(&degrees, closed, u);
                assert!((tilt.degrees_at(u) - want).abs() < 1e-10, "{closed} {u}");
            }
            // at the knots: (θ[i-1] + 4θ[i] + θ[i+1]) / 6, wrapped on a closed path
            for i in 1..degrees.len() - 1 {
                let u = (i - 1) as f64;
                let want = (degrees[i - 1] + 4.0 * degrees[i] + degrees[i + 1]) / 6.0;
                if u <= u_max {
                    assert!((tilt.degrees_at(u) - want).abs() < 1e-10);
                }
            }
        }
        let closed = Tilt::new(degrees.clone(), true).unwrap();
        let wrap = (degrees[6] + 4.0 * degrees[0] + degrees[1]) / 6.0;
        assert!((closed.degrees_at(6.0) - wrap).abs() < 1e-10);
        // a closed loop comes back to where it started
        assert!((closed.degrees_at(7.0) - closed.degrees_at(0.0)).abs() < 1e-10);
    }

    #[test]
    fn bad_tilts_are_refused() {
        assert_eq!(
            Tilt::new(vec![0.0, f64::NAN, 0.0, 0.0], false),
            Err(TiltError::NotFinite { index: 1 })
        );
        assert!(Tilt::new(vec![0.0, 1.0, f64::INFINITY], true).is_err());
        assert!(Tilt::new(vec![0.0; 3], false).is_err());
    }
}
