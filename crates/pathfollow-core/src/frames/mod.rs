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
//! Use an [`Orienter`] for one method on one path: the orientation at any `u`, the same
//! whichever `u` were asked before (what a method carries along the path is decided once,
//! on a grid), and a [`Walk`] for long runs of queries in increasing `u`.
//!
//! # How it is made
//!
//! Each method is a file: its rule and a `prepare` that makes it on a path. `axis-angle` is
//! a closed-form function of the tangent at `u` and carries nothing. What the others carry
//! along the path is a `Propagation` (`propagation.rs`):
//! `rmf`'s transported frames on its own grid (`rmf.rs`, with its SIMD lanes in
//! `rmf_lanes.rs`), and for the others the knots of the shared grid (`grid.rs`)
//! stepped by the method's rule. A propagation is stored in a table made a stretch of
//! segments at a time as far as queries reach (`stretches.rs`), or walked a short stretch
//! at a time; both give the same bits. A new method is one file plus one line in
//! [`Method`] and one in [`Orienter::new`].

pub mod axis_angle;
mod banked;
mod frenet;
mod grid;
mod propagation;
mod rmf;
mod rmf_lanes;
mod stretches;
mod world_up;

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use glam::{DMat3, DQuat, DVec3};

use crate::path::Path;
use propagation::{Prepared, Walker};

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

    /// Its place in [`Method::ALL`] (the order of the declaration).
    pub(crate) fn index(self) -> usize {
        self as usize
    }

    /// The method's colour (RGBA, components in `0..=1`, sRGB) in pictures, plots and
    /// exports: compare mode's views and ghosts, labels, ribbons.
    #[must_use]
    pub fn color(self) -> [f32; 4] {
        match self {
            Method::AxisAngle => [0.90, 0.30, 0.25, 1.0],
            Method::Frenet => [0.95, 0.70, 0.10, 1.0],
            Method::Rmf => [0.25, 0.70, 0.35, 1.0],
            Method::WorldUp => [0.30, 0.50, 0.95, 1.0],
            Method::Banked => [0.70, 0.35, 0.85, 1.0],
        }
    }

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
    /// on the [`Orienter`]'s grid, `w >= 0` at the start; `axis-angle`'s has `w >= 0`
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

/// One method prepared on one path: the orientation at any `u`.
///
/// The orientation at `u` is a function of the path, the method, its options and `u`
/// alone: the same to the last bit whether a caller walks from 0 in any steps, jumps
/// straight to `u`, or goes backwards. `axis-angle` is a closed-form function of the
/// tangent at `u`. What the other methods carry along the path (`rmf`'s
/// transported up, `frenet`'s up across straight stretches and inflections, `world-up`'s
/// sign over the top of a loop, every method's quaternion sign) is decided on a grid of the
/// path made from the start as far as queries reach (`banked`, whose bank profile smooths
/// along the whole path, and `rmf` on a closed loop, for its closing twist, make it whole
/// here); the frame at `u` is one step from the grid point before it. The grid costs time
/// and memory linear in the length of path it covers; a query is `O(1)` plus a short
/// search inside one cell.
///
/// An `Orienter` holds a [`Path`] and its prepared method behind shared handles: it is
/// cheap to clone (clones share the grid made so far), borrows nothing, and is never
/// changed by a query.
#[derive(Debug, Clone)]
pub struct Orienter {
    path: Path,
    method: Method,
    /// The options it was made with.
    options: FrameOptions,
    prepared: Arc<dyn Prepared>,
}

/// What preparing a method starts from.
#[derive(Debug, Clone, Copy)]
struct Setup<'a> {
    path: &'a Path,
    options: &'a FrameOptions,
    /// The options' world up made unit (`+Y` where it has no direction).
    world_up: DVec3,
    /// `log2` of the segments in the first stretch of the method's table.
    first_stretch_shift: u32,
}

impl<'a> Setup<'a> {
    fn new(path: &'a Path, options: &'a FrameOptions, first_stretch_shift: u32) -> Self {
        Setup {
            path,
            options,
            world_up: options.world_up.try_normalize().unwrap_or(DVec3::Y),
            first_stretch_shift,
        }
    }

    /// The first up vector of the methods that start from the world up ([`initial_up`]).
    fn first_up(&self) -> DVec3 {
        initial_up(self.path, self.world_up)
    }
}

impl Orienter {
    /// For `rmf` on a closed path, the leftover twist of the raw transport around the loop
    /// (its holonomy: how far the frame carried once round comes back rolled about the
    /// tangent), radians, which the frames spread linearly in arc length so that the loop
    /// closes; `None` on an open path and for the other methods.
    #[must_use]
    pub fn closing_twist(&self) -> Option<f64> {
        if self.method != Method::Rmf || !self.path.curve().is_closed() {
            return None;
        }
        rmf::closing_twist(self.prepared.as_ref())
    }

    /// Prepares `method` on `path`: for `banked`, and `rmf` on a closed path, this makes
    /// the grid of what the method carries along the whole path; for the others the grid is
    /// made as queries reach along the path.
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let walked = Orienter::new(&path, Method::WorldUp, &FrameOptions::default());
    /// let along: Vec<_> = (0..=90).map(|i| walked.at(i as f64 * 0.1)).collect();
    /// // straight to u = 4.5, or backwards: the same orientation
    /// let jump = Orienter::new(&path, Method::WorldUp, &FrameOptions::default());
    /// assert_eq!(jump.at(4.5).rotation, along[45].rotation);
    /// ```
    #[must_use]
    pub fn new(path: &Path, method: Method, options: &FrameOptions) -> Self {
        Self::with_first_stretch(path, method, options, stretches::FIRST_STRETCH_SHIFT)
    }

    /// [`new`](Self::new) with the first stretch of the method's table of
    /// `2^first_stretch_shift` segments.
    fn with_first_stretch(
        path: &Path,
        method: Method,
        options: &FrameOptions,
        first_stretch_shift: u32,
    ) -> Self {
        let prepared: Arc<dyn Prepared> = match method {
            // its profile needs the whole path's world-up frames: made when first asked
            Method::Banked => Arc::new(Lazy {
                path: path.clone(),
                options: *options,
                first_stretch_shift,
                made: std::sync::OnceLock::new(),
            }),
            _ => prepare(method, &Setup::new(path, options, first_stretch_shift)),
        };
        Self {
            path: path.clone(),
            method,
            options: *options,
            prepared,
        }
    }

    /// The same method with the same options on `path`, an edit of this orienter's path
    /// that left its first `first_changed_segment` segments as they were
    /// ([`edit::first_changed_segment`](crate::edit::first_changed_segment)): what this
    /// orienter carried along those segments is taken over where it holds the same bits on
    /// the new path (an open path of as many segments; not `banked`, whose frames depend on
    /// the whole path), and only the rest is made again as queries reach it. Every answer is
    /// bit for bit that of [`Orienter::new`] on `path`: moving one point in the middle of a
    /// long path makes again only what comes after it.
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::edit::{Polygon, first_changed_segment};
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, UniformCubicBSpline, builtin};
    ///
    /// let points = builtin::random_walk(2003, 7, 1.0);
    /// let path = Path::new(UniformCubicBSpline::new(points, false)?);
    /// let before = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
    /// let _ = before.at(path.u_max()); // made along the whole path
    /// let polygon = Polygon::of_path(&path);
    /// let moved = polygon.moved(&[1500], &[glam::DVec3::ZERO]).unwrap();
    /// let mut edited = polygon.clone();
    /// let first = moved.apply(&mut edited);
    /// let new_path = edited.to_path().unwrap();
    /// let after = before.after_edit(&new_path, first_changed_segment(first, false));
    /// let fresh = Orienter::new(&new_path, Method::Rmf, &FrameOptions::default());
    /// for u in [0.0, 700.0, 1496.5, 1999.0] {
    ///     assert_eq!(after.at(u).rotation, fresh.at(u).rotation);
    /// }
    /// # Ok::<(), pathfollow_core::CurveError>(())
    /// ```
    #[must_use]
    pub fn after_edit(&self, path: &Path, first_changed_segment: usize) -> Orienter {
        self.after_edit_with_first_stretch(
            path,
            first_changed_segment,
            stretches::FIRST_STRETCH_SHIFT,
        )
    }

    /// [`after_edit`](Self::after_edit) for orienters made with a first stretch of
    /// `2^first_stretch_shift` segments.
    fn after_edit_with_first_stretch(
        &self,
        path: &Path,
        first_changed_segment: usize,
        first_stretch_shift: u32,
    ) -> Orienter {
        let mut fresh =
            Self::with_first_stretch(path, self.method, &self.options, first_stretch_shift);
        if let Some(prepared) = Arc::get_mut(&mut fresh.prepared) {
            prepared.graft(&*self.prepared, first_changed_segment);
        }
        fresh
    }

    /// The method.
    #[must_use]
    pub fn method(&self) -> Method {
        self.method
    }

    /// The path.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The options it was made with.
    #[must_use]
    pub fn options(&self) -> &FrameOptions {
        &self.options
    }

    /// The orientation at global parameter `u` (clamped to `[0, segments]`; not a number
    /// counts as 0): the rotation that takes the canonical pose to the world, its frame
    /// axes, and whether the method's own rule had to be replaced there, turned about the
    /// tangent by the path's [tilt](crate::tilt) where it has one (every method alike). A
    /// pure function of `u` for this orienter.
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
    /// let frenet = Orienter::new(&path, Method::Frenet, &FrameOptions::default());
    /// let o = frenet.at(1.5);
    /// let p = path.curve().eval(1.5);
    /// let binormal = p.d1.cross(p.d2).normalize();
    /// assert!(o.frame.up.distance(binormal) < 1e-12);
    /// assert!((o.rotation * glam::DVec3::Y).distance(binormal) < 1e-12);
    /// assert!(!o.fallback);
    /// ```
    #[must_use]
    pub fn at(&self, u: f64) -> Orientation {
        let u = self.path.curve().clamp_u(u);
        let orientation = self.prepared.at(u);
        match self.path.tilt() {
            Some(tilt) => crate::tilt::tilted(orientation, tilt.at(u)),
            None => orientation,
        }
    }

    /// The path's tilt applied to the rotations appended to `out` since `from`, which were
    /// made at `us` (in order): what [`at`](Self::at) does to each.
    fn tilt_rotations(&self, us: &[f64], out: &mut [DQuat], from: usize) {
        if let Some(tilt) = self.path.tilt() {
            let curve = self.path.curve();
            for (q, &u) in out[from..].iter_mut().zip(us) {
                *q = crate::tilt::tilted_rotation(*q, tilt.at(curve.clamp_u(u)));
            }
        }
    }

    /// The path's tilt applied to the orientations appended to `out` since `from` (as
    /// [`tilt_rotations`](Self::tilt_rotations)).
    fn tilt_orientations(&self, us: &[f64], out: &mut [Orientation], from: usize) {
        if let Some(tilt) = self.path.tilt() {
            let curve = self.path.curve();
            for (o, &u) in out[from..].iter_mut().zip(us) {
                *o = crate::tilt::tilted(*o, tilt.at(curve.clamp_u(u)));
            }
        }
    }

    /// Whether the orientation at `u` is a fallback: [`at`](Self::at)`(u).fallback`, found
    /// without the frame where the method tells it sooner (`rmf`: where the curve has no
    /// tangent), so that counting a table's fallbacks does not build `rmf`'s grid.
    #[must_use]
    pub fn falls_back(&self, u: f64) -> bool {
        self.prepared.falls_back(self.path.curve().clamp_u(u))
    }

    /// The rotations (canonical pose to world) at every `u` of `us`, appended to `out` in
    /// order: bit for bit [`at`](Self::at)`(u).rotation`, the fast way to orient many
    /// samples (keyframes, a sampled table). It skips the frame axes, and for `rmf` walks
    /// the grid's cells while `us` increase instead of searching them, four queries at a
    /// time (any order is right; increasing is fastest).
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
    /// let us = path.curve().uniform_params(100);
    /// let mut rotations = Vec::new();
    /// rmf.rotations_into(&us, &mut rotations);
    /// assert_eq!(rotations.len(), us.len());
    /// assert_eq!(rotations[123], rmf.at(us[123]).rotation);
    /// ```
    pub fn rotations_into(&self, us: &[f64], out: &mut Vec<glam::DQuat>) {
        let from = out.len();
        self.prepared.rotations_into(us, out);
        self.tilt_rotations(us, out, from);
    }

    /// A walk along the path for queries in increasing `u` that come in batches (a long
    /// table written as it is computed): [`at`](Self::at) and
    /// [`rotations_into`](Self::rotations_into), bit for bit, but what the method carries
    /// is made as the queries go, a stretch of 64 segments at a time kept in the cache,
    /// rather than into the orienter's stored grid (`rmf`: 40 bytes per grid point, the
    /// others: 64 bytes per knot), so its memory does not grow with the path. A walk
    /// started at `u = 0` costs the grid up to the queries once; a query behind the walk's
    /// stretch is answered by the orienter, and so is every query where the orienter's
    /// grid is made whole (`banked`, `rmf` on a closed path).
    ///
    /// The walk holds a clone of the orienter (cheap: shared handles), so it can outlive
    /// the borrow it was made from.
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
    /// let us = path.curve().uniform_params(100);
    /// let mut walk = rmf.walk();
    /// let mut rotations = Vec::new();
    /// for batch in us.chunks(256) {
    ///     walk.rotations_into(batch, &mut rotations);
    /// }
    /// assert_eq!(rotations[123], rmf.at(us[123]).rotation);
    /// ```
    #[must_use]
    pub fn walk(&self) -> Walk {
        Walk {
            orienter: self.clone(),
            walker: Arc::clone(&self.prepared).walk(),
        }
    }
}

/// One orienter per method, in the order of [`Method::ALL`], on one path: what the
/// comparisons of methods take ([`compare`](crate::compare::compare),
/// [`Along`](crate::compare::Along)).
#[derive(Debug, Clone)]
pub struct EveryMethod {
    orienters: [Orienter; Method::ALL.len()],
}

impl EveryMethod {
    /// Every method prepared on `path` with `options`, each on a core of its own where
    /// there are cores ([`map_each`](crate::parallel::map_each)).
    #[must_use]
    pub fn new(path: &Path, options: &FrameOptions) -> Self {
        let mut prepared =
            crate::parallel::map_each(&Method::ALL, |&m| Orienter::new(path, m, options))
                .into_iter();
        Self::from_fn(|_| prepared.next().expect("one orienter per method"))
    }

    /// The orienters `orienter(method)` gives for each method of [`Method::ALL`], in
    /// order (orienters a caller has already made); they must be on one path.
    #[must_use]
    pub fn from_fn(mut orienter: impl FnMut(Method) -> Orienter) -> Self {
        let orienters = Method::ALL.map(|m| {
            let o = orienter(m);
            debug_assert_eq!(o.method(), m, "EveryMethod::from_fn gave another method");
            o
        });
        EveryMethod { orienters }
    }

    /// Every method on `path`, an edit of theirs that left its first
    /// `first_changed_segment` segments as they were: each from its orienter here
    /// ([`Orienter::after_edit`]).
    #[must_use]
    pub fn after_edit(&self, path: &Path, first_changed_segment: usize) -> Self {
        let mut orienters = self.orienters.iter();
        Self::from_fn(|_| {
            orienters
                .next()
                .expect("one orienter per method")
                .after_edit(path, first_changed_segment)
        })
    }

    /// The orienter of `method`.
    #[must_use]
    pub fn get(&self, method: Method) -> &Orienter {
        &self.orienters[method.index()]
    }

    /// The orienters, in the order of [`Method::ALL`].
    #[must_use]
    pub fn orienters(&self) -> &[Orienter] {
        &self.orienters
    }

    /// The path they are on.
    #[must_use]
    pub fn path(&self) -> &Path {
        self.orienters[0].path()
    }
}

/// `method` prepared as `setup` says.
fn prepare(method: Method, setup: &Setup<'_>) -> Arc<dyn Prepared> {
    match method {
        Method::AxisAngle => axis_angle::prepare(setup),
        Method::Frenet => frenet::prepare(setup),
        Method::Rmf => rmf::prepare(setup),
        Method::WorldUp => world_up::prepare(setup),
        Method::Banked => banked::prepare(setup),
    }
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
            prepare(
                Method::Banked,
                &Setup::new(&self.path, &self.options, self.first_stretch_shift),
            )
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

    #[cfg(test)]
    fn stretches_made(&self) -> usize {
        self.get().stretches_made()
    }
}

/// The first up vector for methods that start from the world up: `world_up` made normal to
/// the tangent at `u = 0`; where it is along that tangent, the first well-defined Frenet up
/// of the path; failing that (a straight path along the world up) any perpendicular.
fn initial_up(path: &Path, world_up: DVec3) -> DVec3 {
    let forward = path.curve().unit_tangent(0.0).unwrap_or(DVec3::Z);
    if let Some(f) = Frame::from_forward_up(forward, world_up) {
        return f.up;
    }
    frenet::first_binormal(path)
        .and_then(|b| Frame::from_forward_up(forward, b))
        .map_or_else(|| any_perpendicular(forward), |f| f.up)
}

/// The orientations of queries in increasing order, batch after batch: see
/// [`Orienter::walk`].
#[derive(Debug)]
pub struct Walk {
    orienter: Orienter,
    walker: Box<dyn Walker>,
}

impl Walk {
    /// The orienter walked.
    #[must_use]
    pub fn orienter(&self) -> &Orienter {
        &self.orienter
    }

    /// The rotations at every `u` of `us`, appended to `out`: bit for bit
    /// [`Orienter::rotations_into`]'s (any order is right; increasing along the whole walk
    /// is fastest).
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let mut walk = Orienter::new(&path, Method::Frenet, &FrameOptions::default()).walk();
    /// let mut rotations = Vec::new();
    /// walk.rotations_into(&[0.5, 4.25, 8.0], &mut rotations);
    /// assert_eq!(rotations[1], walk.orienter().at(4.25).rotation);
    /// ```
    pub fn rotations_into(&mut self, us: &[f64], out: &mut Vec<glam::DQuat>) {
        let from = out.len();
        self.walker.rotations_into(us, out);
        self.orienter.tilt_rotations(us, out, from);
    }

    /// The orientations at every `u` of `us`, appended to `out`: bit for bit
    /// [`Orienter::at`]'s.
    pub fn orientations_into(&mut self, us: &[f64], out: &mut Vec<Orientation>) {
        let from = out.len();
        self.walker.orientations_into(us, out);
        self.orienter.tilt_orientations(us, out, from);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An orienter after an edit answers bit for bit as one made afresh on the edited
    /// path, for every method, for edits near the start, in the middle and near the end,
    /// with what it took over from the orienter before the edit (small stretches, so that
    /// there are many).
    #[test]
    fn an_orienter_after_an_edit_is_one_made_afresh() {
        use crate::edit::{Polygon, first_changed_segment};
        let points = crate::builtin::random_walk(603, 11, 1.0);
        let path = Path::new(crate::UniformCubicBSpline::new(points, false).unwrap());
        let options = FrameOptions::default();
        let polygon = Polygon::of_path(&path);
        let us: Vec<f64> = (0..=6000)
            .map(|k| path.u_max() * f64::from(k) / 6000.0)
            .collect();
        for method in Method::ALL {
            let before = Orienter::with_first_stretch(&path, method, &options, 3);
            let _ = before.at(path.u_max());
            for moved in [2, 40, 300, 590, 602] {
                let mut edited = polygon.clone();
                let at = polygon.points()[moved] + DVec3::new(0.3, -0.2, 0.5);
                let first = polygon.moved(&[moved], &[at]).unwrap().apply(&mut edited);
                let new_path = edited.to_path().unwrap();
                let segment = first_changed_segment(first, false);
                let after = before.after_edit_with_first_stretch(&new_path, segment, 3);
                let fresh = Orienter::with_first_stretch(&new_path, method, &options, 3);
                for &u in &us {
                    let (a, b) = (after.at(u), fresh.at(u));
                    assert_eq!(
                        (a.rotation, a.fallback),
                        (b.rotation, b.fallback),
                        "{method} after moving point {moved}, at u {u}"
                    );
                }
                let (mut a, mut b) = (Vec::new(), Vec::new());
                after.walk().rotations_into(&us, &mut a);
                fresh.walk().rotations_into(&us, &mut b);
                assert_eq!(a, b, "{method}: walks after moving point {moved}");
            }
        }
        // what was taken over: the stretches before a late edit, for the carried methods
        let before = Orienter::with_first_stretch(&path, Method::Rmf, &options, 3);
        let _ = before.at(path.u_max());
        let mut fresh = Orienter::with_first_stretch(&path, Method::Rmf, &options, 3);
        let taken = Arc::get_mut(&mut fresh.prepared)
            .unwrap()
            .graft(&*before.prepared, 580);
        assert!(taken > 5, "{taken} stretches taken");
        assert_eq!(fresh.prepared.stretches_made(), taken);
    }

    #[test]
    fn an_orienter_can_be_shared_between_threads() {
        fn shared<T: Send + Sync>() {}
        shared::<Orienter>();
    }

    /// Whether `method`'s grid on a path is made whole when it is prepared.
    fn made_whole(method: Method, closed: bool) -> bool {
        method == Method::Banked || (method == Method::Rmf && closed)
    }

    /// Whether `method` carries nothing along the path (no grid: closed form at every `u`).
    fn carries_nothing(method: Method) -> bool {
        method == Method::AxisAngle
    }

    #[test]
    fn grids_are_made_as_far_as_queries_reach_and_give_the_same_bits() {
        for closed in [false, true] {
            let points = crate::builtin::random_walk(400, 0x9e37_79b9_7f4a_7c15, 1.0);
            let path = Path::new(crate::UniformCubicBSpline::new(points, closed).unwrap());
            let options = FrameOptions::default();
            for method in Method::ALL {
                // one stretch for the whole path, and stretches of 16, 16, 32, 64, 128, 256
                let whole = Orienter::with_first_stretch(&path, method, &options, 10);
                let stretched = Orienter::with_first_stretch(&path, method, &options, 4);
                let made = |o: &Orienter| o.prepared.stretches_made();
                // what a method makes: none without a grid, else 1, 4 and 6 of 6 stretches
                let of = |n: usize| {
                    if carries_nothing(method) {
                        0
                    } else if made_whole(method, closed) {
                        6
                    } else {
                        n
                    }
                };
                assert_eq!(made(&stretched), of(0), "{method}");
                // far from the start first, then backwards, then in order
                let _ = stretched.at(5.5);
                assert_eq!(made(&stretched), of(1), "{method}");
                let _ = stretched.at(100.25);
                assert_eq!(made(&stretched), of(4), "{method}");
                let us: Vec<f64> = (0..=4000)
                    .map(|i| path.u_max() * f64::from(i) / 4000.0)
                    .collect();
                for &u in us.iter().rev().chain(&us) {
                    let (a, b) = (whole.at(u), stretched.at(u));
                    assert_eq!(
                        a.rotation.to_array(),
                        b.rotation.to_array(),
                        "{method} u {u}"
                    );
                    assert_eq!(
                        a.frame.up.to_array(),
                        b.frame.up.to_array(),
                        "{method} u {u}"
                    );
                    assert_eq!(a.fallback, b.fallback);
                }
                assert_eq!(made(&stretched), of(6), "{method}");
            }
        }
    }

    #[test]
    fn walks_give_the_orienters_bits_in_batches_and_store_nothing() {
        for closed in [false, true] {
            let points = crate::builtin::random_walk(300, 0x2545_f491_4f6c_dd1d, 1.0);
            let path = Path::new(crate::UniformCubicBSpline::new(points, closed).unwrap());
            let us = stretches::walk_test_queries(path.u_max());
            for method in Method::ALL {
                let o = Orienter::new(&path, method, &FrameOptions::default());
                let expected: Vec<Orientation> = us.iter().map(|&u| o.at(u)).collect();
                let fresh = Orienter::new(&path, method, &FrameOptions::default());
                for batch in [1, 3, 4, 5, 97, us.len()] {
                    let mut walk = fresh.walk();
                    let (mut got, mut rotations) = (Vec::new(), Vec::new());
                    for part in us.chunks(batch) {
                        walk.orientations_into(part, &mut got);
                    }
                    let mut walk = fresh.walk();
                    for part in us.chunks(batch) {
                        walk.rotations_into(part, &mut rotations);
                    }
                    assert_eq!(got.len(), us.len());
                    for ((a, b), (u, r)) in got.iter().zip(&expected).zip(us.iter().zip(&rotations))
                    {
                        let bits = |o: &Orientation| {
                            (
                                o.rotation.to_array(),
                                o.frame.forward.to_array(),
                                o.frame.up.to_array(),
                            )
                        };
                        assert_eq!(
                            bits(a),
                            bits(b),
                            "{method} closed {closed} batch {batch} u {u}"
                        );
                        assert_eq!(a.fallback, b.fallback);
                        assert_eq!(r.to_array(), b.rotation.to_array());
                    }
                }
                if !made_whole(method, closed) {
                    // the walks kept their stretches: the orienter's grid was never made
                    assert_eq!(fresh.prepared.stretches_made(), 0, "{method}");
                }
                // going back: the orienter answers what is behind the walk
                let back = [250.5, 250.75, 10.0, 10.0, 299.0, 3.0, 3.5, 280.0];
                let mut walk = fresh.walk();
                let (mut got, mut rotations) = (Vec::new(), Vec::new());
                walk.orientations_into(&back[..2], &mut got);
                walk.orientations_into(&back[2..], &mut got);
                let mut walk = fresh.walk();
                walk.rotations_into(&back[..2], &mut rotations);
                walk.rotations_into(&back[2..], &mut rotations);
                assert_eq!(got.len(), back.len());
                for ((g, r), &u) in got.iter().zip(&rotations).zip(&back) {
                    let want = o.at(u).rotation.to_array();
                    assert_eq!(g.rotation.to_array(), want, "{method} u {u}");
                    assert_eq!(r.to_array(), want, "{method} u {u}");
                }
            }
        }
    }

    #[test]
    fn a_tilt_turns_every_method_about_its_nose_and_zeros_change_no_bit() {
        for closed in [false, true] {
            let points = crate::builtin::random_walk(40, 0x5851_f42d, 1.0);
            let n = points.len();
            let curve = crate::UniformCubicBSpline::new(points, closed).unwrap();
            let level = Path::new(curve.clone());
            let theta = 37.5f64;
            let constant = Path::with_tilt(curve.clone(), vec![theta; n]).unwrap();
            let zeros = Path::with_tilt(curve.clone(), vec![0.0; n]).unwrap();
            let varying: Vec<f64> = (0..n).map(|i| (i * i) as f64 * 7.0 - 300.0).collect();
            let varying = Path::with_tilt(curve, varying).unwrap();
            // at the knots and between them
            let us: Vec<f64> = (0..=level.u_max() as usize * 8)
                .map(|i| i as f64 / 8.0 + if i % 3 == 0 { 0.0 } else { 0.013 })
                .filter(|&u| u <= level.u_max())
                .collect();
            for method in Method::ALL {
                let options = FrameOptions::default();
                let [a, b, z, v] = [&level, &constant, &zeros, &varying]
                    .map(|p| Orienter::new(p, method, &options));
                let (mut walked, mut rotations) = (Vec::new(), Vec::new());
                v.walk().orientations_into(&us, &mut walked);
                v.rotations_into(&us, &mut rotations);
                for (i, &u) in us.iter().enumerate() {
                    let (o, t) = (a.at(u), b.at(u));
                    assert_eq!(o.frame.forward, t.frame.forward, "{method} u {u}");
                    // the frame turned about its nose by θ, right-handed
                    let want = o.frame.up * theta.to_radians().cos()
                        + o.frame.right() * theta.to_radians().sin();
                    assert!(t.frame.up.distance(want) < 1e-12, "{method} u {u}");
                    assert!(
                        (t.rotation * DVec3::Y).distance(want) < 1e-12,
                        "{method} u {u}"
                    );
                    assert_eq!(t.fallback, o.fallback);
                    // a tilt of zeros is no tilt, to the bit
                    assert_eq!(z.at(u), o, "{method} u {u}");
                    // walks and batches tilt as `at` does
                    let single = v.at(u);
                    assert_eq!(walked[i], single, "{method} u {u}");
                    assert_eq!(rotations[i], single.rotation, "{method} u {u}");
                    let angle = varying.tilt_at(u);
                    let expect = o.frame.up * angle.cos() + o.frame.right() * angle.sin();
                    assert!(single.frame.up.distance(expect) < 1e-12, "{method} u {u}");
                }
            }
        }
    }

    #[test]
    fn falls_back_where_the_orientation_does() {
        // a winding path with cusps at its knots (points in threes), a straight line
        // (no Frenet frame) and a curve that never moves (no tangent)
        let cusps: Vec<DVec3> = crate::builtin::random_walk(12, 7, 1.0)
            .into_iter()
            .flat_map(|p| [p, p, p])
            .collect();
        let line: Vec<DVec3> = (0..6).map(|i| DVec3::X * f64::from(i)).collect();
        let still = vec![DVec3::ONE; 5];
        for (name, points, fall_back) in [
            ("cusps", cusps, vec![]),
            ("line", line, vec![Method::Frenet]),
            ("still", still, Method::ALL.to_vec()),
        ] {
            let path = Path::new(crate::UniformCubicBSpline::new(points, false).unwrap());
            for method in Method::ALL {
                let o = Orienter::new(&path, method, &FrameOptions::default());
                let mut fallbacks = 0;
                for i in -4..=(path.u_max() as i32 * 8 + 4) {
                    let u = f64::from(i) / 8.0;
                    assert_eq!(o.falls_back(u), o.at(u).fallback, "{name} {method} u {u}");
                    fallbacks += usize::from(o.falls_back(u));
                }
                assert_eq!(o.falls_back(f64::NAN), o.at(f64::NAN).fallback);
                if fall_back.contains(&method) {
                    assert!(fallbacks > 0, "{name} {method}");
                }
            }
        }
    }

    #[test]
    fn method_names_round_trip() {
        for (i, m) in Method::ALL.into_iter().enumerate() {
            assert_eq!(m.index(), i);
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
