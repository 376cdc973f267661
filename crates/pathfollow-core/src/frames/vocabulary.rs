//! The vocabulary every orientation method speaks, and the conventions every part of
//! pathfollow shares: a leaf that the methods import and that imports none of them.
//!
//! * Right-handed world coordinates.
//! * The *canonical model pose* has its nose along `+Z` and its up along `+Y`; its `+X` axis
//!   is therefore the model's **left** (`+X = +Y × +Z`).
//! * An *orientation* is the rotation that takes the canonical pose to the world: the model's
//!   `+Z` goes to [`Frame::forward`], `+Y` to [`Frame::up`] and `+X` to [`Frame::left`].
//!   As a matrix its columns are `[left, up, forward]`.
//! * Quaternions are `glam::DQuat`, written `(x, y, z, w)` as in glTF.
//! * Angles are radians unless a name says degrees (`_deg`).

use glam::{DMat3, DQuat, DVec3};

use crate::curve::CurvePoint;
use crate::path::Path;

/// An orthonormal frame: unit `forward` (the nose, along the tangent) and unit `up`,
/// perpendicular to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Where the model's nose (+Z) points: the unit tangent.
    pub forward: DVec3,
    /// Where the model's up (+Y) points.
    pub up: DVec3,
}

impl Frame {
    /// The canonical pose: forward `+Z`, up `+Y`.
    pub const CANONICAL: Frame = Frame {
        forward: DVec3::Z,
        up: DVec3::Y,
    };

    /// The frame with this forward and the up closest to `up_hint` (Gram-Schmidt), or
    /// `None` when `up_hint` is (nearly) along `forward`. `forward` must be a unit vector.
    #[must_use]
    pub fn from_forward_up(forward: DVec3, up_hint: DVec3) -> Option<Frame> {
        debug_assert!(
            (forward.length_squared() - 1.0).abs() < 1e-9,
            "forward must be a unit vector, got {forward}"
        );
        let up = up_hint - forward * forward.dot(up_hint);
        let len = up.length();
        (len > 1e-9 * up_hint.length() && len > 0.0).then(|| Frame {
            forward,
            up: up / len,
        })
    }

    /// Whether `other` is this frame to the bit (`-0.0` and `0.0` differ).
    #[inline]
    pub(crate) fn same_bits(&self, other: &Frame) -> bool {
        let bits = |f: &Frame| {
            (
                f.forward.to_array().map(f64::to_bits),
                f.up.to_array().map(f64::to_bits),
            )
        };
        bits(self) == bits(other)
    }

    /// The frame of a rotation (canonical pose to world).
    #[must_use]
    pub fn from_rotation(q: DQuat) -> Frame {
        Frame {
            forward: q * DVec3::Z,
            up: q * DVec3::Y,
        }
    }

    /// Where the model's `+X` points: `up × forward`, the model's left.
    #[must_use]
    pub fn left(&self) -> DVec3 {
        self.up.cross(self.forward)
    }

    /// The model's right: `forward × up`.
    #[must_use]
    pub fn right(&self) -> DVec3 {
        self.forward.cross(self.up)
    }

    /// The rotation matrix with columns `[left, up, forward]` (images of model X, Y, Z).
    #[must_use]
    pub fn matrix(&self) -> DMat3 {
        DMat3::from_cols(self.left(), self.up, self.forward)
    }

    /// The unit quaternion of [`matrix`](Self::matrix) (unit to rounding, as the frame is
    /// orthonormal).
    #[inline]
    #[must_use]
    pub fn rotation(&self) -> DQuat {
        DQuat::from_mat3(&self.matrix())
    }

    /// This frame rolled by `angle` radians about its forward axis. Positive angles tilt the
    /// up vector towards the left, lowering the left wing: a rotation by `-angle` about
    /// `forward` in the right-hand sense.
    #[must_use]
    pub fn rolled(&self, angle: f64) -> Frame {
        let (s, c) = angle.sin_cos();
        Frame {
            forward: self.forward,
            up: (self.up * c + self.left() * s).normalize(),
        }
    }
}

/// Any unit vector perpendicular to unit `v`: the world axis least aligned with it, made
/// orthogonal.
#[must_use]
pub fn any_perpendicular(v: DVec3) -> DVec3 {
    debug_assert!(
        (v.length_squared() - 1.0).abs() < 1e-9,
        "any_perpendicular takes a unit vector, got {v}"
    );
    let a = v.abs();
    let axis = if a.x <= a.y && a.x <= a.z {
        DVec3::X
    } else if a.y <= a.z {
        DVec3::Y
    } else {
        DVec3::Z
    };
    (axis - v * v.dot(axis)).normalize()
}

/// The orientation of the model at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    /// Canonical pose to world, unit length. The sign is continuous along the path (decided
    /// on the [`Orienter`](super::Orienter)'s grid, `w >= 0` at the start; `axis-angle`'s has `w >= 0`
    /// everywhere), as interpolation and animation
    /// formats want: nearby `u` give quaternions with a positive dot product, except across
    /// a method's own flip.
    pub rotation: DQuat,
    /// The frame axes of the rotation.
    pub frame: Frame,
    /// True where the method's own rule gave no up vector (or no tangent) and another rule
    /// chose it; see each method.
    pub fallback: bool,
}

impl Orientation {
    /// This orientation turned about its forward axis by `angle` radians, right-handed
    /// about the direction of travel (a positive angle lowers the right wing): the rotation
    /// `q · R_z(angle)` (the turn in the model's own frame, about its nose `+Z`), and the
    /// frame's up turned towards its right, `up cos θ + right sin θ`: how a path's
    /// [tilt](crate::tilt) turns every method. An angle of 0 returns it unchanged, to the
    /// bit.
    #[inline]
    #[must_use]
    pub fn tilted(self, angle: f64) -> Orientation {
        if angle == 0.0 {
            return self;
        }
        Orientation {
            rotation: tilted_rotation(self.rotation, angle),
            frame: Frame {
                forward: self.frame.forward,
                up: self.frame.rolled(-angle).up,
            },
            fallback: self.fallback,
        }
    }
}

/// The rotation of [`Orientation::tilted`]: `rotation · R_z(angle)`, `rotation` itself for
/// 0.
#[inline]
#[must_use]
pub fn tilted_rotation(rotation: DQuat, angle: f64) -> DQuat {
    if angle == 0.0 {
        return rotation;
    }
    rotation * DQuat::from_rotation_z(angle)
}

/// Options shared by the methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameOptions {
    /// The world up axis of `world-up` and `banked`, and the first up vector of `rmf`.
    /// Unit length; default `+Y`.
    pub world_up: DVec3,
    /// The bank model of `banked`.
    pub bank: BankOptions,
}

impl Default for FrameOptions {
    fn default() -> Self {
        Self {
            world_up: DVec3::Y,
            bank: BankOptions::default(),
        }
    }
}

/// Parameters of the bank model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BankOptions {
    /// Speed along the path, in path units per second. `None`: the path's length covered in
    /// 10 seconds.
    pub speed: Option<f64>,
    /// Gravity, in path units per second squared. Default 9.81 (metres).
    pub gravity: f64,
    /// Largest roll angle, radians. Default 60°.
    pub max_roll: f64,
    /// Smoothing window, in seconds of travel. Default 0.5 s; 0 disables smoothing.
    pub smoothing: f64,
}

/// Standard gravity, m/s² (path units per second squared when the path is in metres).
pub const DEFAULT_GRAVITY: f64 = 9.81;

/// The default largest bank angle, degrees.
pub const DEFAULT_MAX_ROLL_DEG: f64 = 60.0;

/// The default smoothing window of the bank angle, seconds of travel.
pub const DEFAULT_SMOOTHING_S: f64 = 0.5;

impl Default for BankOptions {
    fn default() -> Self {
        Self {
            speed: None,
            gravity: DEFAULT_GRAVITY,
            max_roll: DEFAULT_MAX_ROLL_DEG.to_radians(),
            smoothing: DEFAULT_SMOOTHING_S,
        }
    }
}

impl BankOptions {
    /// The speed in use on `path`.
    #[must_use]
    pub fn speed_on(&self, path: &Path) -> f64 {
        self.speed.unwrap_or(path.length() / 10.0)
    }
}

/// What preparing a method starts from.
#[derive(Debug, Clone, Copy)]
pub(super) struct Setup<'a> {
    pub(super) path: &'a Path,
    pub(super) options: &'a FrameOptions,
    /// The options' world up made unit (`+Y` where it has no direction).
    pub(super) world_up: DVec3,
    /// `log2` of the segments in the first stretch of the method's table.
    pub(super) first_stretch_shift: u32,
}

impl<'a> Setup<'a> {
    pub(super) fn new(path: &'a Path, options: &'a FrameOptions, first_stretch_shift: u32) -> Self {
        Setup {
            path,
            options,
            world_up: options.world_up.try_normalize().unwrap_or(DVec3::Y),
            first_stretch_shift,
        }
    }
}

/// Where a method's nearness to breaking is read, at one sample of the path
/// ([`Method::danger`](super::Method::danger)): each method reads the quantity that breaks
/// it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Near<'a> {
    /// The curve's point and derivatives.
    pub(super) point: &'a CurvePoint,
    /// The unit tangent (the frame's forward where the curve stands still).
    pub(super) tangent: DVec3,
    /// The diagonal of the curve's bounding box, path units.
    pub(super) diagonal: f64,
    /// The world up axis, unit.
    pub(super) up_axis: DVec3,
    /// The method's orientation there.
    pub(super) orientation: &'a Orientation,
    /// The world-up method's orientation there (banked's bank is measured against it).
    pub(super) world_up: &'a Orientation,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn canonical_frame_is_identity() {
        let q = Frame::CANONICAL.rotation();
        assert!(q.abs_diff_eq(DQuat::IDENTITY, 1e-15));
        assert_eq!(Frame::CANONICAL.left(), DVec3::X);
        assert_eq!(Frame::CANONICAL.right(), -DVec3::X);
    }

    #[test]
    fn frame_round_trips_through_rotation() {
        let f = Frame::from_forward_up(DVec3::new(1.0, 2.0, 3.0).normalize(), DVec3::Y).unwrap();
        let g = Frame::from_rotation(f.rotation());
        assert!(f.forward.abs_diff_eq(g.forward, 1e-14));
        assert!(f.up.abs_diff_eq(g.up, 1e-14));
    }

    #[test]
    fn roll_turns_up_towards_left() {
        let f = Frame::CANONICAL.rolled(std::f64::consts::FRAC_PI_2);
        assert!(f.up.abs_diff_eq(DVec3::X, 1e-15));
    }

    #[test]
    fn a_positive_tilt_lowers_the_right_wing() {
        let level = Orientation {
            rotation: DQuat::IDENTITY,
            frame: Frame::CANONICAL,
            fallback: false,
        };
        let o = level.tilted(30f64.to_radians());
        // the right wing (-X) goes down, the up leans to the right
        assert!((o.rotation * -DVec3::X).y < -0.49);
        assert!(o.frame.up.abs_diff_eq(o.rotation * DVec3::Y, 1e-15));
        assert!(o.frame.up.dot(Frame::CANONICAL.right()) > 0.49);
        assert_eq!(o.frame.forward, DVec3::Z);
        assert_eq!(level.tilted(0.0), level);
    }
}
