//! Orientation along the path: five ways to turn the model so that its nose follows the
//! tangent.
//!
//! # Conventions (shared by every part of pathfollow)
//!
//! * Right-handed world coordinates.
//! * The *canonical model pose* has its nose along `+Z` and its up along `+Y`; its `+X` axis
//!   is therefore the model's **left** (`+X = +Y × +Z`).
//! * An *orientation* is the rotation that takes the canonical pose to the world: the model's
//!   `+Z` goes to [`Frame::forward`], `+Y` to [`Frame::up`] and `+X` to [`Frame::left`].
//!   As a matrix its columns are `[left, up, forward]`.
//! * Quaternions are `glam::DQuat`, written `(x, y, z, w)` as in glTF.
//!
//! # Methods
//!
//! | [`Method`] | idea | source |
//! |---|---|---|
//! | `axis-angle` | shortest rotation of the nose onto the tangent | the assignment's 1.4 |
//! | `frenet` | up along the binormal `p' × p''` | the assignment's 1.6 (DCM) |
//! | `rmf` | rotation-minimizing frame by double reflection | [Wang, Jüttler, Zheng, Liu 2008](https://doi.org/10.1145/1330511.1330513) |
//! | `world-up` | up as close to a fixed world axis as the tangent allows | cameras, vehicles |
//! | `banked` | `world-up` rolled into turns like an aircraft | coordinated turn, `tan φ = v²κ/g` |
//!
//! Every method keeps the nose exactly along the unit tangent. Methods that must choose an
//! up vector where theirs is undefined say so through [`Orientation::fallback`].
//!
//! Use an [`Orienter`] to walk a path: it holds what a method carries from one sample to the
//! next (previous up vectors), and the precomputed tables of `rmf` and `banked`.

pub mod axis_angle;
mod banked;
mod frenet;
mod rmf;
mod world_up;

use std::fmt;
use std::str::FromStr;

use glam::{DMat3, DQuat, DVec3};

use crate::path::Path;

pub use banked::{BankOptions, DEFAULT_GRAVITY, DEFAULT_MAX_ROLL_DEG, DEFAULT_SMOOTHING_S};
pub use frenet::{DEGENERATE_BINORMAL, binormal as frenet_binormal};

/// An orientation method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The assignment's method A (1.4): axis `s × e`, angle between nose `s` and tangent `e`.
    AxisAngle,
    /// The assignment's method B (1.6): `w = p'`, `u = p' × p''`, `v = w × u`.
    Frenet,
    /// Rotation-minimizing frame (double reflection).
    Rmf,
    /// Up kept towards a fixed world axis.
    WorldUp,
    /// `WorldUp` plus a coordinated-turn bank.
    Banked,
}

impl Method {
    /// All methods, in the order reports list them.
    pub const ALL: [Method; 5] = [
        Method::AxisAngle,
        Method::Frenet,
        Method::Rmf,
        Method::WorldUp,
        Method::Banked,
    ];

    /// The name used on the command line and in reports.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Method::AxisAngle => "axis-angle",
            Method::Frenet => "frenet",
            Method::Rmf => "rmf",
            Method::WorldUp => "world-up",
            Method::Banked => "banked",
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Method::ALL.iter().map(|m| m.name()).collect();
                format!("unknown method {s:?}, expected one of {}", names.join(", "))
            })
    }
}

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
    /// Canonical pose to world, unit length. Along one [`Orienter`] the sign is kept
    /// continuous (consecutive quaternions have a non-negative dot product; the first has
    /// `w >= 0`), as interpolation and animation formats want.
    pub rotation: DQuat,
    /// The frame axes of the rotation.
    pub frame: Frame,
    /// True where the method's own rule gave no up vector (or no tangent) and another rule
    /// chose it; see each method.
    pub fallback: bool,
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

/// Walks one path with one method, carrying the method's state between samples.
///
/// Ask for samples in increasing `u` for the methods that carry state (`frenet`'s and
/// `world-up`'s fallbacks); the others are pure functions of `u` after construction.
#[derive(Debug, Clone)]
pub struct Orienter<'p> {
    path: &'p Path,
    method: Method,
    state: State,
    previous: Option<Orientation>,
    fallbacks: usize,
}

#[derive(Debug, Clone)]
enum State {
    AxisAngle,
    Frenet(frenet::Frenet),
    Rmf(Box<rmf::RmfTable>),
    WorldUp(world_up::WorldUp),
    Banked(world_up::WorldUp, Box<banked::BankProfile>),
}

impl<'p> Orienter<'p> {
    /// Prepares `method` on `path` (for `rmf` and `banked` this builds their tables).
    #[must_use]
    pub fn new(path: &'p Path, method: Method, options: &FrameOptions) -> Self {
        let world_up = options.world_up.try_normalize().unwrap_or(DVec3::Y);
        let state = match method {
            Method::AxisAngle => State::AxisAngle,
            Method::Frenet => State::Frenet(frenet::Frenet::new(path, world_up)),
            Method::Rmf => State::Rmf(Box::new(rmf::RmfTable::new(path, world_up))),
            Method::WorldUp => State::WorldUp(world_up::WorldUp::new(path, world_up)),
            Method::Banked => State::Banked(
                world_up::WorldUp::new(path, world_up),
                Box::new(banked::BankProfile::new(path, world_up, &options.bank)),
            ),
        };
        Self {
            path,
            method,
            state,
            previous: None,
            fallbacks: 0,
        }
    }

    /// The method.
    #[must_use]
    pub fn method(&self) -> Method {
        self.method
    }

    /// How many samples so far used a fallback.
    #[must_use]
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }

    /// The orientation at global parameter `u` (clamped to `[0, segments]`): the rotation
    /// that takes the canonical pose (nose `+Z`, up `+Y`) to the world, and its frame.
    ///
    /// # Examples
    ///
    /// Method B (Frenet) at `u = 1.5` on the assignment's spiral: the up vector is the
    /// binormal `p' × p''`, normalized.
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let mut frenet = Orienter::new(&path, Method::Frenet, &FrameOptions::default());
    /// let o = frenet.orient(1.5);
    /// let p = path.curve().eval(1.5);
    /// let binormal = p.d1.cross(p.d2).normalize();
    /// assert!(o.frame.up.distance(binormal) < 1e-12);
    /// assert!((o.rotation * glam::DVec3::Y).distance(binormal) < 1e-12);
    /// assert!(!o.fallback);
    /// ```
    pub fn orient(&mut self, u: f64) -> Orientation {
        let previous_forward = self.previous.map(|o| o.frame.forward);
        let (forward, no_tangent) = match self.path.curve().unit_tangent(u) {
            Some(t) => (t, false),
            None => (previous_forward.unwrap_or(DVec3::Z), true),
        };
        let (frame, rotation, fallback) = match &mut self.state {
            State::AxisAngle => {
                let (q, antiparallel) = axis_angle::AxisAngle::shortest_arc(DVec3::Z, forward);
                (
                    Frame {
                        forward,
                        up: q * DVec3::Y,
                    },
                    Some(q),
                    antiparallel,
                )
            }
            State::Frenet(f) => {
                let (frame, fb) = f.frame(self.path, u, forward);
                (frame, None, fb)
            }
            State::Rmf(table) => {
                let (frame, q) = table.frame(self.path, u, forward);
                (frame, Some(q), false)
            }
            State::WorldUp(w) => {
                let (frame, fb) = w.frame(forward);
                (frame, None, fb)
            }
            State::Banked(w, profile) => {
                let (frame, fb) = w.frame(forward);
                (frame.rolled(profile.roll_at(u)), None, fb)
            }
        };
        let rotation = rotation.unwrap_or_else(|| frame.rotation());
        // the sign continuous with the previous sample's (w >= 0 for the first)
        let reference = self.previous.map_or(DQuat::IDENTITY, |p| p.rotation);
        let rotation = crate::numerics::same_hemisphere(rotation, reference);
        let fallback = fallback || no_tangent;
        if fallback {
            self.fallbacks += 1;
        }
        let o = Orientation {
            rotation,
            frame,
            fallback,
        };
        self.previous = Some(o);
        o
    }

    /// Orientations at every `u` of `us`, in order.
    pub fn orient_all(&mut self, us: &[f64]) -> Vec<Orientation> {
        us.iter().map(|&u| self.orient(u)).collect()
    }
}

/// The first up vector for methods that start from the world up: `world_up` made normal to
/// the tangent at `u = 0`; where it is along that tangent, the first well-defined Frenet up
/// of the path; failing that (a straight path along the world up) any perpendicular.
pub(crate) fn initial_up(path: &Path, world_up: DVec3) -> DVec3 {
    let forward = path.curve().unit_tangent(0.0).unwrap_or(DVec3::Z);
    if let Some(f) = Frame::from_forward_up(forward, world_up) {
        return f.up;
    }
    frenet::first_binormal(path)
        .and_then(|b| Frame::from_forward_up(forward, b))
        .map_or_else(|| any_perpendicular(forward), |f| f.up)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_names_round_trip() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>().unwrap(), m);
        }
        assert!("spin".parse::<Method>().unwrap_err().contains("axis-angle"));
    }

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
}
