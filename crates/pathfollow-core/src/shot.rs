//! The shots people make with path following: a camera that rides with the object or
//! watches it ([`CameraRig`]), and a train of copies of the object one spacing apart along
//! the arc ([`Train`]).
//!
//! A camera's pose is a [`CameraPose`]: its eye and the rotation that takes a camera in
//! glTF's rest pose (looking along its `-Z`, up `+Y`) to the world, so that it can be
//! written into a glTF camera node as it is. Like a frame, a pose depends only on the
//! path, the method, the rig and the moment, never on what was asked before.
//!
//! ```
//! use pathfollow_core::shot::{CameraRig, Moment};
//! use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
//!
//! let path = Path::new(builtin::spiral());
//! let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
//! let u = 4.5;
//! let seat = CameraRig::Seat { above: 0.0 };
//! let pose = seat.pose(&path, Method::Rmf, &Moment::of(&rmf, u, 0.5), 1.0);
//! // the onboard camera looks along the object's nose, up its up
//! let frame = rmf.at(u).frame;
//! assert!(pose.forward().distance(frame.forward) < 1e-12);
//! assert!(pose.up().distance(frame.up) < 1e-12);
//! ```

use std::sync::Arc;

use glam::{DMat3, DQuat, DVec3};

use crate::frames::{EveryMethod, FrameOptions, Method, Orienter};
use crate::mesh::Mesh;
use crate::path::Path;
use crate::track::Timing;

/// The default place of the chase camera: this many model sizes behind the object...
pub const DEFAULT_CHASE_BEHIND: f64 = 3.0;
/// ... and this many above it, in its own frame.
pub const DEFAULT_CHASE_ABOVE: f64 = 1.0;
/// The default height of the onboard (seat) camera above the object's centre, model sizes:
/// over the model's back, so that its nose shows at the bottom of the picture.
pub const DEFAULT_SEAT_ABOVE: f64 = 0.1;
/// The vertical field of view of a rig's camera by default, degrees.
pub const DEFAULT_FOV_DEG: f64 = 50.0;
/// The spacing of a train by default: the model's length along its nose times this (the
/// length plus a tenth).
pub const DEFAULT_SPACING_FACTOR: f64 = 1.1;

/// Where a camera on a second path looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Look {
    /// Along its own path, turned by the chosen method on that path (its nose is the
    /// camera's forward, its up the camera's up).
    Along,
    /// At the object, up as near world `+Y` as the direction allows.
    Object,
    /// At the point this far (path units of arc length) ahead of the object on the
    /// object's path (wrapping on a closed path, the end of an open one at most).
    Ahead(f64),
}

/// A camera as a person names it, on the command line (`--camera`) and in the page's
/// address (`camera=`): `chase[:BEHIND[:ABOVE]]`, `seat[:ABOVE]` (model sizes),
/// `path:FILE[:object|:ahead:S]` or `fixed:X,Y,Z`. A [`CameraRig`] once the file of a
/// `path:` camera is read.
#[derive(Debug, Clone, PartialEq)]
pub enum CameraSpec {
    /// [`CameraRig::Chase`].
    Chase {
        /// Model sizes behind.
        behind: f64,
        /// Model sizes above.
        above: f64,
    },
    /// [`CameraRig::Seat`].
    Seat {
        /// Model sizes above.
        above: f64,
    },
    /// [`CameraRig::Path`], its control-point file not yet read.
    Path {
        /// The file (or the page's address of it).
        file: String,
        /// Where it looks.
        look: Look,
    },
    /// [`CameraRig::Fixed`].
    Fixed(DVec3),
}

impl CameraSpec {
    /// What a camera's name takes, for messages.
    pub const TAKES: &'static str =
        "chase[:BEHIND[:ABOVE]], seat[:ABOVE], path:FILE[:object|:ahead:S] or fixed:X,Y,Z";

    /// The rig, where it needs no file (every camera but `path:`).
    #[must_use]
    pub fn rig(&self) -> Option<CameraRig> {
        match *self {
            CameraSpec::Chase { behind, above } => Some(CameraRig::Chase { behind, above }),
            CameraSpec::Seat { above } => Some(CameraRig::Seat { above }),
            CameraSpec::Fixed(at) => Some(CameraRig::Fixed(at)),
            CameraSpec::Path { .. } => None,
        }
    }
}

impl std::str::FromStr for CameraSpec {
    type Err = String;

    /// Reads a camera's name; what is wrong in words that quote it.
    fn from_str(s: &str) -> Result<CameraSpec, String> {
        let number = |v: &str, what: &str| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("{s:?}: {what}, found {v:?}"))
        };
        let (kind, rest) = s.split_once(':').map_or((s, None), |(k, r)| (k, Some(r)));
        match kind {
            "chase" => {
                let parts: Vec<&str> = rest.map(|r| r.split(':').collect()).unwrap_or_default();
                if parts.len() > 2 {
                    return Err(format!("{s:?}: expected chase[:BEHIND[:ABOVE]]"));
                }
                let part = |i: usize, default: f64, what: &str| match parts.get(i) {
                    None | Some(&"") => Ok(default),
                    Some(v) => number(v, what),
                };
                Ok(CameraSpec::Chase {
                    behind: part(0, DEFAULT_CHASE_BEHIND, "BEHIND is a number of model sizes")?,
                    above: part(1, DEFAULT_CHASE_ABOVE, "ABOVE is a number of model sizes")?,
                })
            }
            "seat" => Ok(CameraSpec::Seat {
                above: match rest {
                    None | Some("") => DEFAULT_SEAT_ABOVE,
                    Some(v) => number(v, "ABOVE is a number of model sizes")?,
                },
            }),
            "path" => {
                let rest = rest.unwrap_or("");
                let (file, look) = if let Some(file) = rest.strip_suffix(":object") {
                    (file, Look::Object)
                } else if let Some((file, ahead)) = rest.rsplit_once(":ahead:") {
                    let d = number(ahead, "ahead:S takes a distance in path units")?;
                    (file, Look::Ahead(d))
                } else {
                    (rest, Look::Along)
                };
                if file.is_empty() {
                    return Err(format!("{s:?}: expected path:FILE[:object|:ahead:S]"));
                }
                Ok(CameraSpec::Path {
                    file: file.to_owned(),
                    look,
                })
            }
            "fixed" => {
                let parts: Vec<&str> = rest.unwrap_or("").split(',').collect();
                if parts.len() != 3 {
                    return Err(format!("{s:?}: expected fixed:X,Y,Z, three numbers"));
                }
                let mut at = [0.0; 3];
                for (slot, p) in at.iter_mut().zip(parts) {
                    *slot = number(p, "X, Y and Z are numbers")?;
                }
                Ok(CameraSpec::Fixed(DVec3::from_array(at)))
            }
            _ => Err(format!("expected {}, found {s:?}", CameraSpec::TAKES)),
        }
    }
}

/// A second path that a camera follows at the object's timing: at the moment the object
/// is a fraction `f` of the way through its run (of its arc length at constant speed, of
/// `u` with even steps), the camera is at the same fraction of its own path, so it keeps
/// its own speed.
#[derive(Debug, Clone)]
pub struct CameraPath {
    /// Every method prepared on the camera's path (the camera turns by the view's one).
    methods: Arc<EveryMethod>,
    /// How the run's fraction maps to the camera path's `u`.
    timing: Timing,
    /// Where it looks.
    look: Look,
}

impl CameraPath {
    /// A camera on `path`, its methods prepared with `options`, moving by `timing`.
    #[must_use]
    pub fn new(path: &Path, options: &FrameOptions, timing: Timing, look: Look) -> CameraPath {
        CameraPath {
            methods: Arc::new(EveryMethod::new(path, options)),
            timing,
            look,
        }
    }

    /// The camera's path.
    #[must_use]
    pub fn path(&self) -> &Path {
        self.methods.path()
    }

    /// Where it looks.
    #[must_use]
    pub fn look(&self) -> Look {
        self.look
    }

    /// The camera path's `u` at `fraction` (in `[0, 1]`) of the run.
    #[must_use]
    pub fn u_at(&self, fraction: f64) -> f64 {
        param_at_fraction(self.path(), self.timing, fraction)
    }
}

/// A camera: where it stands and where it looks, given the object it shows.
#[derive(Debug, Clone)]
pub enum CameraRig {
    /// Behind and above the object in its own frame, looking past it along its nose, rolled
    /// with it: `eye = p − behind·size·forward + above·size·up`, looking at
    /// `p + size·forward`. Distances in model sizes.
    Chase {
        /// Model sizes behind.
        behind: f64,
        /// Model sizes above.
        above: f64,
    },
    /// At the object (`above` model sizes up its up), looking along its nose, rolled with
    /// its frame: the ride's onboard view.
    Seat {
        /// Model sizes above the object's centre.
        above: f64,
    },
    /// On a second path at the object's timing ([`CameraPath`]).
    Path(CameraPath),
    /// Standing at a point, turning to keep the object at the picture's centre, up as near
    /// world `+Y` as the direction allows.
    Fixed(DVec3),
}

/// Where the object is at one moment of a shot, as a camera needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moment {
    /// The object's global parameter.
    pub u: f64,
    /// How far through its run the object is, in `[0, 1]` (a second path's camera is as
    /// far through its own).
    pub fraction: f64,
    /// The object's orientation (canonical pose to world).
    pub rotation: DQuat,
}

impl Moment {
    /// The moment the object is at `u`, `fraction` of the way through its run, turned by
    /// `orienter`.
    #[must_use]
    pub fn of(orienter: &Orienter, u: f64, fraction: f64) -> Moment {
        Moment {
            u,
            fraction,
            rotation: orienter.at(u).rotation,
        }
    }
}

/// A camera's pose: where its eye is and how it is turned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    /// The eye, world units.
    pub eye: DVec3,
    /// Takes a camera in glTF's rest pose (looking along `-Z`, up `+Y`, right `+X`) to the
    /// world: the rotation of a glTF camera node.
    pub rotation: DQuat,
}

impl CameraPose {
    /// The unit direction it looks in.
    #[must_use]
    pub fn forward(&self) -> DVec3 {
        self.rotation * DVec3::NEG_Z
    }

    /// Its unit up.
    #[must_use]
    pub fn up(&self) -> DVec3 {
        self.rotation * DVec3::Y
    }

    /// A camera at `eye` looking at `target`, its up as near `up_hint` as the direction
    /// allows (world `+Z`, then `+X`, where the hint is along it); looking along `fallback`
    /// where the target is at the eye.
    #[must_use]
    pub fn looking_at(eye: DVec3, target: DVec3, up_hint: DVec3, fallback: DVec3) -> CameraPose {
        let forward = (target - eye)
            .try_normalize()
            .or_else(|| fallback.try_normalize())
            .unwrap_or(DVec3::NEG_Z);
        let up = [up_hint, DVec3::Z, DVec3::X]
            .into_iter()
            .find_map(|hint| (hint - forward * forward.dot(hint)).try_normalize())
            .unwrap_or(DVec3::Y);
        let back = -forward;
        let right = up.cross(back);
        CameraPose {
            eye,
            rotation: DQuat::from_mat3(&DMat3::from_cols(right, up, back)).normalize(),
        }
    }
}

/// The turn that takes glTF's camera rest pose (looking along `-Z`) to the model's
/// canonical pose (nose `+Z`), up `+Y` kept: half a turn about `+Y`.
const CAMERA_TO_CANONICAL: DQuat = DQuat::from_xyzw(0.0, 1.0, 0.0, 0.0);

impl CameraRig {
    /// The camera's pose when the object on `path`, turned by `method`, is at `moment`;
    /// `model_size` is the model's size (world units; the chase's and the seat's distances
    /// are in it).
    #[must_use]
    pub fn pose(
        &self,
        path: &Path,
        method: Method,
        moment: &Moment,
        model_size: f64,
    ) -> CameraPose {
        let position = path.position(moment.u);
        let forward = moment.rotation * DVec3::Z;
        let up = moment.rotation * DVec3::Y;
        match self {
            &CameraRig::Chase { behind, above } => CameraPose::looking_at(
                position - forward * (behind * model_size) + up * (above * model_size),
                position + forward * model_size,
                up,
                forward,
            ),
            &CameraRig::Seat { above } => CameraPose {
                eye: position + up * (above * model_size),
                rotation: moment.rotation * CAMERA_TO_CANONICAL,
            },
            &CameraRig::Fixed(eye) => CameraPose::looking_at(eye, position, DVec3::Y, forward),
            CameraRig::Path(camera) => {
                let u = camera.u_at(moment.fraction);
                let eye = camera.path().position(u);
                match camera.look {
                    Look::Along => CameraPose {
                        eye,
                        rotation: camera.methods.get(method).at(u).rotation * CAMERA_TO_CANONICAL,
                    },
                    Look::Object => CameraPose::looking_at(eye, position, DVec3::Y, forward),
                    Look::Ahead(distance) => {
                        let target = path.position(ahead(path, moment.u, distance));
                        CameraPose::looking_at(eye, target, DVec3::Y, forward)
                    }
                }
            }
        }
    }
}

/// The `u` `distance` ahead of `u` along the arc: wrapping on a closed path, at most the
/// end of an open one.
fn ahead(path: &Path, u: f64, distance: f64) -> f64 {
    let s = path.length_at(u) + distance;
    let length = path.length();
    if path.curve().is_closed() && length > 0.0 {
        path.param_at(s.rem_euclid(length))
    } else {
        path.param_at(s)
    }
}

/// The fraction of the run (in `[0, 1]`) at which the object is at `u`: its share of the
/// arc length at constant speed, of `u` with even steps.
#[must_use]
pub fn fraction_at(path: &Path, timing: Timing, u: f64) -> f64 {
    let of = |part: f64, whole: f64| {
        if whole > 0.0 {
            (part / whole).clamp(0.0, 1.0)
        } else {
            0.0
        }
    };
    match timing {
        Timing::Speed if path.length() > 0.0 => of(path.length_at(u), path.length()),
        _ => of(u, path.u_max()),
    }
}

/// The `u` at `fraction` of the run: [`fraction_at`]'s inverse, as
/// [`params_at_times`](crate::track::params_at_times) maps a time.
#[must_use]
pub fn param_at_fraction(path: &Path, timing: Timing, fraction: f64) -> f64 {
    let fraction = fraction.clamp(0.0, 1.0);
    match timing {
        Timing::Speed if path.length() > 0.0 => {
            if fraction >= 1.0 {
                path.u_max()
            } else {
                path.param_at(fraction * path.length())
            }
        }
        _ => fraction * path.u_max(),
    }
}

/// Copies of the object following the first one along the path, one `spacing` apart along
/// the arc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Train {
    count: usize,
    spacing: f64,
}

impl Train {
    /// `count` cars (at least 1) `spacing` apart (path units of arc length, above 0); `None`
    /// where either is out of range.
    #[must_use]
    pub fn new(count: usize, spacing: f64) -> Option<Train> {
        (count >= 1 && spacing.is_finite() && spacing > 0.0).then_some(Train { count, spacing })
    }

    /// The number of cars.
    #[must_use]
    pub fn count(&self) -> usize {
        self.count
    }

    /// The arc length between consecutive cars.
    #[must_use]
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Each car's `u` when the first is at `lead`: car `k` stands `k·spacing` behind it
    /// along the arc. On a closed path the cars wrap round; on an open one a car whose place
    /// is before the path's start is `None` (it comes on once the train has moved up).
    #[must_use]
    pub fn cars(&self, path: &Path, lead: f64) -> Vec<Option<f64>> {
        let s = path.length_at(lead);
        let length = path.length();
        let closed = path.curve().is_closed() && length > 0.0;
        (0..self.count)
            .map(|k| {
                if k == 0 {
                    return Some(lead);
                }
                let at = s - k as f64 * self.spacing;
                if closed {
                    Some(path.param_at(at.rem_euclid(length)))
                } else {
                    (at >= 0.0).then(|| path.param_at(at))
                }
            })
            .collect()
    }

    /// The default spacing for `mesh` (in the world's size) whose model coordinates
    /// `to_canonical` takes to the canonical pose: its length along the nose plus a tenth.
    #[must_use]
    pub fn default_spacing(mesh: &Mesh, to_canonical: DQuat) -> f64 {
        let (lo, hi) = mesh
            .positions
            .iter()
            .map(|p| (to_canonical * p.as_dvec3()).z)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
                (lo.min(z), hi.max(z))
            });
        let length = if hi > lo { hi - lo } else { 0.0 };
        DEFAULT_SPACING_FACTOR * length.max(f64::MIN_POSITIVE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin;

    fn spiral(closed: bool) -> Path {
        Path::new(builtin::spiral_curve(closed))
    }

    #[test]
    fn cars_stand_a_spacing_apart_along_the_arc() {
        for closed in [false, true] {
            let path = spiral(closed);
            let train = Train::new(6, 0.07 * path.length()).unwrap();
            for lead in [0.0, 0.3, 4.5, path.u_max()] {
                let cars = train.cars(&path, lead);
                assert_eq!(cars[0], Some(lead));
                for pair in cars.windows(2) {
                    let (Some(a), Some(b)) = (pair[0], pair[1]) else {
                        assert!(!closed && pair[1].is_none());
                        continue;
                    };
                    let mut gap = path.length_at(a) - path.length_at(b);
                    if closed && gap < 0.0 {
                        gap += path.length();
                    }
                    let off = (gap - train.spacing()).abs() / path.length();
                    assert!(off < 1e-9, "closed {closed} lead {lead}: {off}");
                }
                if !closed {
                    // on an open path a car is there exactly when its place is on it
                    for (k, car) in cars.iter().enumerate() {
                        let place = path.length_at(lead) - k as f64 * train.spacing();
                        assert_eq!(car.is_some(), place >= 0.0);
                    }
                }
            }
        }
    }

    #[test]
    fn camera_names_read_as_the_help_says() {
        let read = |s: &str| s.parse::<CameraSpec>();
        assert_eq!(
            read("chase"),
            Ok(CameraSpec::Chase {
                behind: DEFAULT_CHASE_BEHIND,
                above: DEFAULT_CHASE_ABOVE
            })
        );
        assert_eq!(
            read("chase:5"),
            Ok(CameraSpec::Chase {
                behind: 5.0,
                above: DEFAULT_CHASE_ABOVE
            })
        );
        assert_eq!(
            read("chase:5:2"),
            Ok(CameraSpec::Chase {
                behind: 5.0,
                above: 2.0
            })
        );
        assert_eq!(
            read("seat"),
            Ok(CameraSpec::Seat {
                above: DEFAULT_SEAT_ABOVE
            })
        );
        assert_eq!(read("seat:0.5"), Ok(CameraSpec::Seat { above: 0.5 }));
        assert_eq!(
            read("path:a:b.txt:ahead:2.5"),
            Ok(CameraSpec::Path {
                file: "a:b.txt".into(),
                look: Look::Ahead(2.5)
            })
        );
        assert_eq!(
            read("path:cam.txt:object"),
            Ok(CameraSpec::Path {
                file: "cam.txt".into(),
                look: Look::Object
            })
        );
        assert_eq!(
            read("path:cam.txt"),
            Ok(CameraSpec::Path {
                file: "cam.txt".into(),
                look: Look::Along
            })
        );
        assert_eq!(
            read("fixed:1,-2,3e1"),
            Ok(CameraSpec::Fixed(DVec3::new(1.0, -2.0, 30.0)))
        );
        for bad in [
            "seat:x",
            "chase:1:2:3",
            "fixed:1,2",
            "fixed:1,2,z",
            "path:",
            "orbit",
            "path:c.txt:ahead:x",
            "seat:inf",
        ] {
            let e = read(bad).unwrap_err();
            assert!(e.contains(&format!("{bad:?}")), "{bad}: {e}");
        }
    }

    #[test]
    fn a_train_takes_a_count_and_a_spacing_above_0() {
        assert!(Train::new(0, 1.0).is_none());
        assert!(Train::new(2, 0.0).is_none());
        assert!(Train::new(2, -1.0).is_none());
        assert!(Train::new(2, f64::NAN).is_none());
        assert!(Train::new(1, 1.0).is_some());
    }

    #[test]
    fn the_seat_looks_along_the_nose_for_every_method() {
        let path = spiral(false);
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        for o in methods.orienters() {
            for u in [0.0, 1.7, 4.5, 8.9] {
                let rig = CameraRig::Seat { above: 0.3 };
                let pose = rig.pose(&path, o.method(), &Moment::of(o, u, 0.5), 2.0);
                let frame = o.at(u).frame;
                assert!(pose.forward().distance(frame.forward) < 1e-12);
                assert!(pose.up().distance(frame.up) < 1e-12);
                assert!(pose.eye.distance(path.position(u) + frame.up * 0.6) < 1e-12);
            }
        }
    }

    #[test]
    fn a_fixed_camera_looks_at_the_object() {
        let path = spiral(false);
        let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
        let eye = DVec3::new(10.0, 40.0, -3.0);
        for u in [0.0, 2.2, 9.0] {
            let pose =
                CameraRig::Fixed(eye).pose(&path, Method::Rmf, &Moment::of(&rmf, u, 0.0), 1.0);
            let to = (path.position(u) - eye).normalize();
            assert!(pose.forward().distance(to) < 1e-12);
            // no roll: the camera's right is level
            assert!((pose.rotation * DVec3::X).y.abs() < 1e-12);
        }
    }

    #[test]
    fn a_path_camera_is_on_its_own_path_at_the_same_fraction() {
        let path = spiral(false);
        let second = Path::new(
            crate::UniformCubicBSpline::new(
                builtin::spiral_points()
                    .iter()
                    .map(|p| *p * 1.5 + DVec3::new(0.0, 3.0, 0.0))
                    .collect(),
                false,
            )
            .unwrap(),
        );
        let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
        for timing in Timing::ALL {
            let camera = CameraPath::new(&second, &FrameOptions::default(), timing, Look::Along);
            let rig = CameraRig::Path(camera);
            for f in [0.0, 0.25, 0.5, 1.0] {
                let u = param_at_fraction(&path, timing, f);
                let pose = rig.pose(&path, Method::Frenet, &Moment::of(&rmf, u, f), 1.0);
                let own = param_at_fraction(&second, timing, f);
                assert_eq!(pose.eye, second.position(own));
                assert!((fraction_at(&second, timing, own) - f).abs() < 1e-12);
                let frenet = Orienter::new(&second, Method::Frenet, &FrameOptions::default());
                assert!(pose.forward().distance(frenet.at(own).frame.forward) < 1e-12);
            }
        }
    }

    #[test]
    fn ahead_wraps_on_a_closed_path_and_stops_at_an_open_ones_end() {
        let open = spiral(false);
        assert_eq!(ahead(&open, 8.5, open.length()), open.u_max());
        let closed = spiral(true);
        let u = ahead(&closed, closed.u_max() - 0.01, 0.5 * closed.length());
        let expected =
            closed.length_at(closed.u_max() - 0.01) + 0.5 * closed.length() - closed.length();
        assert!((closed.length_at(u) - expected).abs() < 1e-9 * closed.length());
    }
}
