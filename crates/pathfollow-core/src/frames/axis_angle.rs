//! Method A of the assignment (1.4, equations 1.5 and 1.6): rotation as axis and angle.
//!
//! The model's nose `s` (for the canonical pose `s = +Z`) is turned onto the tangent `e`
//! about the axis `os = s × e` by the angle `φ` with `cos φ = s·e / (|s| |e|)`. The rotation
//! takes the shortest way, so the roll about the tangent is whatever that swing leaves:
//! it is not controlled, and it jumps where the tangent passes close to `-s`.
//!
//! As an orientation method its frame is this rotation of the canonical pose
//! ([`AxisAngle::shortest_arc`] from `+Z` to the unit tangent), a closed-form function of
//! the tangent at `u`: it carries nothing along the path. Its quaternion
//! `normalize(s × e, 1 + s·e)` has `w >= 0` everywhere, so its sign is continuous along the
//! path except where the tangent passes through `-Z`, where the rotation itself jumps (the
//! method's own flip).

use std::sync::Arc;

use glam::{DQuat, DVec3};

use super::propagation::{Prepared, Walker};
use super::{Frame, Near, Orientation, Setup};
use crate::numerics::angle_between_vectors;
use crate::path::Path;

/// A rotation as the assignment writes it: an angle about an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisAngle {
    /// Unit rotation axis. For parallel vectors (no rotation) it is `+Y`.
    pub axis: DVec3,
    /// Rotation angle in radians, in `[0, π]`.
    pub angle: f64,
    /// True where `e` points against `s` and the axis had to be chosen (see
    /// [`AxisAngle::between`]).
    pub is_antiparallel: bool,
}

impl AxisAngle {
    /// The rotation that turns direction `s` onto direction `e` by the shortest way.
    ///
    /// The angle is the assignment's `acos(s·e / |s||e|)`, computed as
    /// `atan2(|s × e|, s·e)`: the same angle, but exact near 0 and π, where `acos` of a
    /// rounded cosine loses half the digits, and never outside its domain (the clamp the
    /// assignment needs for `acos` is built in).
    ///
    /// * `e` parallel to `s`: the identity (angle 0).
    /// * `e` exactly against `s`: a half turn about the axis perpendicular to `s` nearest to `+Y`
    ///   (the canonical up), so a model flying backwards along `-Z` stays upright: for
    ///   `s = +Z` that is a half turn about `+Y`.
    /// * A zero `s` or `e` gives the identity.
    ///
    /// # Examples
    ///
    /// Method A for a tangent along `+X`: a quarter turn about `+Y`, `s × e`.
    ///
    /// ```
    /// use glam::DVec3;
    /// use pathfollow_core::frames::axis_angle::AxisAngle;
    ///
    /// let r = AxisAngle::between(DVec3::Z, DVec3::new(2.0, 0.0, 0.0));
    /// assert!(r.axis.distance(DVec3::Y) < 1e-15);
    /// assert!((r.angle - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    /// assert!((r.rotation() * DVec3::Z).distance(DVec3::X) < 1e-15);
    /// ```
    #[must_use]
    pub fn between(s: DVec3, e: DVec3) -> AxisAngle {
        let (Some(s), Some(e)) = (s.try_normalize(), e.try_normalize()) else {
            return AxisAngle::IDENTITY;
        };
        let cross = s.cross(e);
        let sin = cross.length();
        let cos = s.dot(e);
        let angle = sin.atan2(cos);
        if sin > 1e-150 {
            return AxisAngle {
                axis: cross / sin,
                angle,
                is_antiparallel: false,
            };
        }
        if cos > 0.0 {
            return AxisAngle::IDENTITY;
        }
        let axis = crate::frames::Frame::from_forward_up(s, DVec3::Y)
            .map_or_else(|| crate::frames::any_perpendicular(s), |f| f.up);
        AxisAngle {
            axis,
            angle: std::f64::consts::PI,
            is_antiparallel: true,
        }
    }

    /// The same rotation as [`between`](Self::between), straight as a unit quaternion and
    /// without trigonometry, by the half-angle construction: for unit `s` and `e`,
    /// `q ∝ (s × e, 1 + s·e)`. Where `s·e < -1/2`, `1 + s·e` is computed as
    /// `|s × e|² / (1 - s·e)` (equal for unit vectors) to avoid cancellation. Returns the
    /// quaternion and whether `e` points against `s` (then the half turn of `between`).
    ///
    /// # Examples
    ///
    /// ```
    /// use glam::DVec3;
    /// use pathfollow_core::frames::axis_angle::AxisAngle;
    ///
    /// let e = DVec3::new(1.0, 2.0, -2.0) / 3.0;
    /// let (q, antiparallel) = AxisAngle::shortest_arc(DVec3::Z, e);
    /// assert!(!antiparallel);
    /// assert!((q * DVec3::Z).distance(e) < 1e-15);
    /// assert!((q.angle_between(AxisAngle::between(DVec3::Z, e).rotation())) < 1e-7);
    /// ```
    #[inline]
    #[must_use]
    pub fn shortest_arc(s: DVec3, e: DVec3) -> (DQuat, bool) {
        debug_assert!(
            s.is_normalized() && e.is_normalized(),
            "shortest_arc takes unit vectors, got {s} and {e}"
        );
        let cross = s.cross(e);
        let cos = s.dot(e);
        let sin2 = cross.length_squared();
        if sin2 <= 1e-300 && cos < 0.0 {
            let a = AxisAngle::between(s, e);
            return (DQuat::from_xyzw(a.axis.x, a.axis.y, a.axis.z, 0.0), true);
        }
        let w = if cos > -0.5 {
            1.0 + cos
        } else {
            sin2 / (1.0 - cos)
        };
        let q = DQuat::from_xyzw(cross.x, cross.y, cross.z, w);
        (q * (1.0 / q.length()), false)
    }

    /// No rotation.
    pub const IDENTITY: AxisAngle = AxisAngle {
        axis: DVec3::Y,
        angle: 0.0,
        is_antiparallel: false,
    };

    /// The unit quaternion of this rotation.
    #[must_use]
    pub fn rotation(&self) -> DQuat {
        DQuat::from_axis_angle(self.axis, self.angle)
    }

    /// The arguments of OpenGL's `glRotatef(angle, x, y, z)`: the angle in **degrees**
    /// (`acos` gives radians, glRotate wants degrees) and the axis.
    #[must_use]
    pub fn gl_rotate(&self) -> (f64, DVec3) {
        (self.angle.to_degrees(), self.axis)
    }
}

/// Method A at `u` (in `[0, u_max]`): the shortest arc from the nose `+Z` to the unit
/// tangent; where the tangent points straight back, the half turn of
/// [`AxisAngle::between`] (a fallback), and on a curve that never moves, the canonical pose
/// (a fallback).
#[inline]
fn orientation(path: &Path, u: f64) -> Orientation {
    let Some(forward) = path.curve().unit_tangent(u) else {
        return Orientation {
            rotation: DQuat::IDENTITY,
            frame: Frame::CANONICAL,
            fallback: true,
        };
    };
    let (rotation, antiparallel) = AxisAngle::shortest_arc(DVec3::Z, forward);
    Orientation {
        rotation,
        frame: Frame {
            forward,
            up: rotation * DVec3::Y,
        },
        fallback: antiparallel,
    }
}

/// Method A prepared on a path: nothing to prepare, every query answered in closed form.
#[derive(Debug)]
struct ClosedForm {
    path: Path,
}

impl Prepared for ClosedForm {
    fn at(&self, u: f64) -> Orientation {
        orientation(&self.path, u)
    }

    fn rotations_into(&self, us: &[f64], out: &mut Vec<DQuat>) {
        let curve = self.path.curve();
        out.extend(
            us.iter()
                .map(|&u| orientation(&self.path, curve.clamp_u(u)).rotation),
        );
    }

    fn falls_back(&self, u: f64) -> bool {
        orientation(&self.path, u).fallback
    }

    fn walk(self: Arc<Self>) -> Box<dyn Walker> {
        Box::new(ClosedFormWalk(self))
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    #[cfg(test)]
    fn stretches_made(&self) -> usize {
        0
    }
}

/// A walk of method A: every query answered in closed form, nothing carried.
#[derive(Debug)]
struct ClosedFormWalk(Arc<ClosedForm>);

impl Walker for ClosedFormWalk {
    fn rotations_into(&mut self, us: &[f64], out: &mut Vec<DQuat>) {
        self.0.rotations_into(us, out);
    }

    fn orientations_into(&mut self, us: &[f64], out: &mut Vec<Orientation>) {
        let path = &self.0.path;
        out.extend(
            us.iter()
                .map(|&u| orientation(path, path.curve().clamp_u(u))),
        );
    }
}

/// Method A prepared on a path.
pub(super) fn prepare(setup: &Setup<'_>) -> Arc<dyn Prepared> {
    Arc::new(ClosedForm {
        path: setup.path.clone(),
    })
}

/// axis-angle's nearness to breaking: the angle `r` between the tangent and the reversed
/// nose `-Z` (where its shortest arc turns over), `1 - r/180°`.
pub(super) fn danger(near: &Near<'_>) -> f64 {
    1.0 - angle_between_vectors(near.tangent, -DVec3::Z).to_degrees() / 180.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_nose_onto_tangent() {
        let e = DVec3::new(5.0, 5.0, 5.0);
        let a = AxisAngle::between(DVec3::Z, e);
        // worked by hand: axis z × (1,1,1)/√3 = (-1, 1, 0)/√3 → unit (-1, 1, 0)/√2,
        // cos φ = 1/√3 → φ = 54.7356°
        assert!(
            a.axis
                .abs_diff_eq(DVec3::new(-1.0, 1.0, 0.0).normalize(), 1e-15)
        );
        let (deg, _) = a.gl_rotate();
        assert!((deg - (1.0f64 / 3.0f64.sqrt()).acos().to_degrees()).abs() < 1e-12);
        assert!((a.rotation() * DVec3::Z).abs_diff_eq(e.normalize(), 1e-15));
    }

    #[test]
    fn parallel_and_antiparallel() {
        let a = AxisAngle::between(DVec3::Z, DVec3::new(0.0, 0.0, 3.0));
        assert_eq!(a, AxisAngle::IDENTITY);
        let b = AxisAngle::between(DVec3::Z, -DVec3::Z);
        assert!(b.is_antiparallel);
        assert_eq!(b.axis, DVec3::Y);
        let q = b.rotation();
        assert!((q * DVec3::Z).abs_diff_eq(-DVec3::Z, 1e-15));
        assert!((q * DVec3::Y).abs_diff_eq(DVec3::Y, 1e-15));
        assert_eq!(
            AxisAngle::between(DVec3::ZERO, DVec3::X),
            AxisAngle::IDENTITY
        );
    }

    #[test]
    fn shortest_arc_agrees_with_axis_angle() {
        let s = DVec3::Z;
        for e in [
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(0.3, -0.2, -5.0),
            DVec3::new(1e-7, 0.0, -1.0),
            DVec3::new(0.0, 1e-13, -1.0),
            DVec3::X,
            DVec3::Z,
            -DVec3::Z,
        ] {
            let e = e.normalize();
            let a = AxisAngle::between(s, e);
            let (q, anti) = AxisAngle::shortest_arc(s, e);
            assert_eq!(anti, a.is_antiparallel, "{e}");
            assert!(
                q.abs_diff_eq(a.rotation(), 1e-12) || q.abs_diff_eq(-a.rotation(), 1e-12),
                "{e}"
            );
            assert!((q * s).abs_diff_eq(e, 1e-15), "{e}: {}", q * s);
        }
    }

    #[test]
    fn the_sign_is_continuous_but_where_the_tangent_points_back() {
        // out along +Z, a wobbling U-turn, and back along -Z, near enough for the shortest
        // arc's axis to swing round fast; then a winding walk that passes by -Z too
        let u_turn = [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 2.0],
            [0.0, 0.0, 4.0],
            [2.0, 0.3, 5.0],
            [4.0, 0.0, 4.0],
            [4.0, -0.02, 2.0],
            [4.0, 0.01, 0.0],
            [4.0, 0.0, -2.0],
            [2.0, 1.0, -3.0],
        ]
        .map(DVec3::from_array)
        .to_vec();
        let walk = crate::builtin::random_walk(60, 0x51_7cc1_b727_220a, 1.0);
        for (points, closed) in [(u_turn.clone(), false), (u_turn, true), (walk, false)] {
            let path = Path::new(crate::UniformCubicBSpline::new(points, closed).unwrap());
            let n = path.curve().segment_count() as u32 * 4000;
            let (mut nearly_back, mut before) = (false, orientation(&path, 0.0).rotation);
            for i in 1..=n {
                let q = orientation(&path, path.u_max() * f64::from(i) / f64::from(n)).rotation;
                assert!(q.w >= 0.0 && q.is_normalized(), "{q}");
                if before.dot(q) < 0.0 {
                    // both turn the nose by more than 168° (w = cos(φ/2) < 0.1): where the
                    // tangent passes by -Z, the shortest arc itself jumps
                    assert!(before.w < 0.1 && q.w < 0.1, "{before} {q}");
                }
                nearly_back |= q.w < 0.1;
                before = q;
            }
            assert!(nearly_back, "the path passes by -Z");
        }
    }

    #[test]
    fn tiny_angles_keep_their_digits() {
        let e = DVec3::new(1e-10, 0.0, 1.0);
        let a = AxisAngle::between(DVec3::Z, e);
        assert!((a.angle - 1e-10).abs() < 1e-22);
    }
}
