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
//! on a grid).

pub mod axis_angle;
mod banked;
mod chunks;
mod frenet;
mod rmf;
mod rmf_lanes;
mod world_up;

use std::borrow::Borrow;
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
    /// Canonical pose to world, unit length. The sign is continuous along the path (decided
    /// on the [`Orienter`]'s grid; `w >= 0` at the start), as interpolation and animation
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
/// straight to `u`, or goes backwards. What a method carries along the path (`frenet`'s up
/// across straight stretches and inflections, `world-up`'s sign over the top of a loop,
/// every method's quaternion sign) is decided once, at construction, on a grid of the path
/// (four cells a segment, each halved while the frame turns by more than 0.25 rad across
/// it); the frame at `u` is one step from the grid point before it. `rmf` and `banked`
/// have tables of their own on similar grids. Construction costs time and memory linear in
/// the number of segments; a query is `O(1)` plus a short search inside one cell.
///
/// An `Orienter` holds a [`Path`] (a shared handle, cheap to clone), so it borrows nothing
/// and can live as long as its owner wants.
#[derive(Debug, Clone)]
pub struct Orienter {
    path: Path,
    method: Method,
    /// The options it was made with.
    options: FrameOptions,
    state: State,
    /// The grid of what the method carries; `None` for `rmf`, whose table is its own.
    carried: Option<Carried>,
    fallbacks: usize,
}

#[derive(Debug, Clone)]
enum State {
    AxisAngle,
    Frenet,
    Rmf(Box<rmf::RmfTable>),
    WorldUp {
        world_up: DVec3,
    },
    Banked {
        world_up: DVec3,
        profile: Box<banked::BankProfile>,
    },
}

/// Base cells a segment of the carried grid.
const CARRIED_CELLS_PER_SEGMENT: usize = 4;

/// A cell of the carried grid is halved while the frame (for `world-up` and `banked`: the
/// tangent) turns by more than this across it, radians, so that the continuation (up sign,
/// carried up, quaternion sign) is decided where the frame moves little.
const CARRIED_MAX_TURN: f64 = 0.25;

/// Halvings of a base cell at most (a cell of `1/(4·2^12)` of a segment): where the frame
/// still turns faster (a Frenet flip at an inflection is a jump), the jump stays in it.
const CARRIED_MAX_DEPTH: u32 = 12;

/// One grid point of what a method carries.
#[derive(Debug, Clone, Copy)]
struct Knot {
    u: f64,
    /// The orientation there, sign-continuous along the grid.
    rotation: DQuat,
    /// The vector the method continues from: `frenet`'s and `world-up`'s up (`banked`'s
    /// before its roll).
    carried: DVec3,
}

/// What a method carries along the path, decided on a grid that is made in chunks of
/// segments ([`chunks::Chunks`]) as far along the path as queries have reached: one
/// picture at `u` of a long path costs the grid up to about `2u`.
#[derive(Debug, Clone)]
struct Carried {
    /// The knot at `u = 0`, where the first chunk starts.
    first: Knot,
    chunks: chunks::Chunks<CarriedChunk>,
}

/// The carried grid over the segments of one chunk.
#[derive(Debug, Clone)]
struct CarriedChunk {
    /// The chunk's first base cell, of the whole path's.
    first_cell: usize,
    /// `knots[cell_first[c]]` is the knot at the start of the chunk's base cell `c`, and
    /// `knots[cell_first[c + 1]]` the one at its end; the first knot is the last of the
    /// chunk before (or the path's first).
    cell_first: Vec<u32>,
    knots: Vec<Knot>,
}

/// One step of a method: the frame at `u` from the knot before.
struct Step {
    frame: Frame,
    /// The rotation where the method makes it directly (else from the frame).
    rotation: Option<DQuat>,
    carried: DVec3,
    fallback: bool,
}

impl Orienter {
    /// Prepares `method` on `path`: for `banked` this builds its bank profile and the grid
    /// of what it carries; for the other methods the grid (`rmf`: its table) is made as
    /// queries reach along the path (`rmf` on a closed path: here, for the closing twist).
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let mut walked = Orienter::new(&path, Method::WorldUp, &FrameOptions::default());
    /// let along: Vec<_> = (0..=90).map(|i| walked.orient(i as f64 * 0.1)).collect();
    /// // straight to u = 4.5, or backwards: the same orientation
    /// let jump = Orienter::new(&path, Method::WorldUp, &FrameOptions::default());
    /// assert_eq!(jump.at(4.5).rotation, along[45].rotation);
    /// ```
    #[must_use]
    pub fn new(path: &Path, method: Method, options: &FrameOptions) -> Self {
        Self::with_chunk_shift(path, method, options, chunks::CHUNK_SHIFT)
    }

    /// [`new`](Self::new) with the carried grid's first chunk of `2^chunk_shift` segments.
    fn with_chunk_shift(
        path: &Path,
        method: Method,
        options: &FrameOptions,
        chunk_shift: u32,
    ) -> Self {
        let world_up = options.world_up.try_normalize().unwrap_or(DVec3::Y);
        let state = match method {
            Method::AxisAngle => State::AxisAngle,
            Method::Frenet => State::Frenet,
            Method::Rmf => State::Rmf(Box::new(rmf::RmfTable::new(path, world_up))),
            Method::WorldUp | Method::Banked => State::WorldUp { world_up },
        };
        let start = match method {
            Method::Frenet => frenet::first_binormal(path).unwrap_or(world_up),
            _ => initial_up(path, world_up),
        };
        let mut orienter = Self {
            path: path.clone(),
            method,
            options: *options,
            state,
            carried: None,
            fallbacks: 0,
        };
        if method == Method::Rmf {
            return orienter;
        }
        orienter.carried = Some(orienter.carry(start, chunk_shift));
        if method == Method::Banked {
            // the grid is made whole while the state is still world-up's: its knots hold
            // the frame before the roll
            if let Some(carried) = &orienter.carried {
                orienter.knot_before(carried, path.u_max());
            }
            // the roll turns the world-up frame of this very grid
            let profile = banked::BankProfile::new(path, |u| orienter.at(u).frame, &options.bank);
            orienter.state = State::Banked {
                world_up,
                profile: Box::new(profile),
            };
        }
        orienter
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

    /// How many calls of [`orient`](Self::orient) so far gave a fallback.
    #[must_use]
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }

    /// The orientation at global parameter `u` (clamped to `[0, segments]`): the rotation
    /// that takes the canonical pose (nose `+Z`, up `+Y`) to the world, and its frame. As
    /// [`at`](Self::at), and counts the fallbacks of a walk.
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
        let o = self.at(u);
        if o.fallback {
            self.fallbacks += 1;
        }
        o
    }

    /// The orientation at global parameter `u` (clamped to `[0, segments]`; not a number
    /// counts as 0). A pure function of `u` for this orienter.
    #[must_use]
    pub fn at(&self, u: f64) -> Orientation {
        let u = self.clamped(u);
        if let State::Rmf(table) = &self.state {
            let tangent = self.path.curve().unit_tangent(u);
            let (_, rotation) = table.frame(&self.path, u, tangent.unwrap_or(DVec3::Z));
            return rmf_orientation(tangent, rotation);
        }
        let carried = self
            .carried
            .as_ref()
            .expect("built for every method but rmf");
        let knot = self.knot_before(carried, u);
        self.orientation_from(u, &knot)
    }

    /// Whether the orientation at `u` is a fallback: [`at`](Self::at)`(u).fallback`, found
    /// without the frame where the method tells it sooner (`rmf`: where the curve has no
    /// tangent), so that counting a table's fallbacks does not build `rmf`'s table.
    #[must_use]
    pub fn falls_back(&self, u: f64) -> bool {
        match &self.state {
            State::Rmf(_) => self.path.curve().unit_tangent(self.clamped(u)).is_none(),
            _ => self.at(u).fallback,
        }
    }

    /// `u` clamped to `[0, segments]`; not a number counts as 0.
    fn clamped(&self, u: f64) -> f64 {
        if u >= 0.0 {
            u.min(self.path.u_max())
        } else {
            0.0
        }
    }

    /// Orientations at every `u` of `us`, in order.
    pub fn orient_all(&mut self, us: &[f64]) -> Vec<Orientation> {
        us.iter().map(|&u| self.orient(u)).collect()
    }

    /// The rotations (canonical pose to world) at every `u` of `us`, appended to `out` in
    /// order: bit for bit [`at`](Self::at)`(u).rotation`, the fast way to orient many
    /// samples (keyframes, a sampled table). It skips the frame axes, and for `rmf` walks
    /// the table's cells while `us` increase instead of searching them (any order is
    /// right; increasing is fastest).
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
        match &self.state {
            State::Rmf(table) => table.rotations_into(&self.path, us, out),
            _ => out.extend(us.iter().map(|&u| self.at(u).rotation)),
        }
    }

    /// A walk along the path for queries in increasing `u` that come in batches (a long
    /// table written as it is computed): [`at`](Self::at) and
    /// [`rotations_into`](Self::rotations_into), bit for bit, but what the method carries
    /// is made as the queries go, a stretch of 64 segments at a time kept in the cache,
    /// rather than into the orienter's stored grid: `rmf`'s frames on an open path (40
    /// bytes a grid point, 122 MB for a winding path of 100,000 segments), and the carried
    /// grid of `axis-angle`, `frenet` and `world-up` (64 bytes a knot). A walk started at
    /// `u = 0` costs the grid up to the queries once; a query behind the walk's stretch is
    /// answered by the orienter. `banked` (whose grid is made whole with its profile) and
    /// `rmf` on a closed path are answered by the orienter throughout.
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
    ///
    /// [`Walk::new`] makes a walk that owns its orienter.
    #[must_use]
    pub fn walk(&self) -> Walk<&Orienter> {
        Walk::new(self)
    }

    /// The method's frame at `u`, continuing from `knot` (`first`: `knot` is the path's
    /// start, and carries only the first up).
    fn step(&self, u: f64, knot: &Knot, first: bool) -> Step {
        let (forward, no_tangent) = match self.path.curve().unit_tangent(u) {
            Some(t) => (t, false),
            None => (knot.rotation * DVec3::Z, true),
        };
        let world_up_step = |world_up: DVec3| {
            // the up before, carried along the turn of the tangent since (the shortest
            // rotation from the knot's tangent to this one): the sign is decided against it
            let reference = if first {
                knot.carried
            } else {
                let (turn, _) =
                    axis_angle::AxisAngle::shortest_arc(knot.rotation * DVec3::Z, forward);
                turn * knot.carried
            };
            let (frame, fallback) = world_up::frame(forward, world_up, reference, first);
            (frame, fallback || no_tangent)
        };
        match &self.state {
            State::AxisAngle => {
                let (q, antiparallel) = axis_angle::AxisAngle::shortest_arc(DVec3::Z, forward);
                let frame = Frame {
                    forward,
                    up: q * DVec3::Y,
                };
                Step {
                    frame,
                    rotation: Some(q),
                    carried: frame.up,
                    fallback: antiparallel || no_tangent,
                }
            }
            State::Frenet => {
                let (frame, fallback) = frenet::frame(&self.path, u, forward, knot.carried);
                Step {
                    frame,
                    rotation: None,
                    carried: frame.up,
                    fallback: fallback || no_tangent,
                }
            }
            State::WorldUp { world_up } => {
                let (frame, fallback) = world_up_step(*world_up);
                Step {
                    frame,
                    rotation: None,
                    carried: frame.up,
                    fallback,
                }
            }
            State::Banked { world_up, profile } => {
                let (frame, fallback) = world_up_step(*world_up);
                Step {
                    frame: frame.rolled(profile.roll_at(u)),
                    rotation: None,
                    carried: frame.up,
                    fallback,
                }
            }
            State::Rmf(_) => unreachable!("rmf has its own table"),
        }
    }

    /// The grid of what the method carries, from the path's start (`start`: the first up),
    /// its chunks not made yet.
    fn carry(&self, start: DVec3, chunk_shift: u32) -> Carried {
        let origin = Knot {
            u: 0.0,
            rotation: DQuat::IDENTITY,
            carried: start,
        };
        let first = self.step(0.0, &origin, true);
        Carried {
            first: Knot {
                u: 0.0,
                rotation: crate::numerics::same_hemisphere(
                    first.rotation.unwrap_or_else(|| first.frame.rotation()),
                    DQuat::IDENTITY,
                ),
                carried: first.carried,
            },
            chunks: chunks::Chunks::new(self.path.curve().segment_count(), chunk_shift),
        }
    }

    /// The carried grid over `segments`, continued from `start`: each base cell refined
    /// from the knot before it.
    fn carry_chunk(&self, start: Knot, segments: std::ops::Range<usize>) -> CarriedChunk {
        let cells = self.path.curve().segment_count() * CARRIED_CELLS_PER_SEGMENT;
        let first_cell = segments.start * CARRIED_CELLS_PER_SEGMENT;
        let end_cell = segments.end * CARRIED_CELLS_PER_SEGMENT;
        let mut knots = vec![start];
        let mut cell_first = Vec::with_capacity(end_cell - first_cell + 1);
        cell_first.push(0);
        let u_max = self.path.u_max();
        for c in first_cell..end_cell {
            let b = if c + 1 == cells {
                u_max
            } else {
                (c + 1) as f64 / CARRIED_CELLS_PER_SEGMENT as f64
            };
            let a = *knots.last().expect("starts with one");
            self.refine(a, b, 0, &mut knots);
            cell_first.push((knots.len() - 1) as u32);
        }
        CarriedChunk {
            first_cell,
            cell_first,
            knots,
        }
    }

    /// The last knot at or before `u` (in `[0, u_max]`), its chunk made first if need be.
    fn knot_before(&self, carried: &Carried, u: f64) -> Knot {
        let c = self.carried_cell(u);
        let k = carried
            .chunks
            .index_of_segment(c / CARRIED_CELLS_PER_SEGMENT);
        let chunk = carried.chunks.get_or_make(k, |segments, previous| {
            let start = previous.map_or(carried.first, |p: &CarriedChunk| {
                *p.knots.last().expect("a chunk has knots")
            });
            self.carry_chunk(start, segments)
        });
        chunk.knot_before(c, u)
    }

    /// The base cell of the carried grid that holds `u` (in `[0, u_max]`), of the path's.
    fn carried_cell(&self, u: f64) -> usize {
        let cells = self.path.curve().segment_count() * CARRIED_CELLS_PER_SEGMENT;
        ((u * CARRIED_CELLS_PER_SEGMENT as f64) as usize).min(cells - 1)
    }

    /// The orientation at `u` (in `[0, u_max]`), one step of the method from `knot`, the
    /// last knot of the carried grid at or before `u`.
    #[inline(always)]
    fn orientation_from(&self, u: f64, knot: &Knot) -> Orientation {
        let step = self.step(u, knot, false);
        Orientation {
            rotation: crate::numerics::same_hemisphere(
                step.rotation.unwrap_or_else(|| step.frame.rotation()),
                knot.rotation,
            ),
            frame: step.frame,
            fallback: step.fallback,
        }
    }

    /// The knot at `b` continued from `a`, halving `[a, b]` while the frame turns by more
    /// than [`CARRIED_MAX_TURN`] across it; pushes the knots in order, `b`'s last.
    fn refine(&self, a: Knot, b: f64, depth: u32, knots: &mut Vec<Knot>) {
        let step = self.step(b, &a, false);
        let knot = Knot {
            u: b,
            rotation: crate::numerics::same_hemisphere(
                step.rotation.unwrap_or_else(|| step.frame.rotation()),
                a.rotation,
            ),
            carried: step.carried,
        };
        // world-up decides its sign against the up carried along the tangent, so only the
        // tangent's turn refines its grid (refining on its roll would follow the swing of
        // the projected up near the vertical into a half roll); the others refine on the
        // whole frame's turn
        let small = match self.method {
            Method::WorldUp | Method::Banked => {
                (a.rotation * DVec3::Z).dot(step.frame.forward) >= CARRIED_MAX_TURN.cos()
            }
            _ => a.rotation.dot(knot.rotation).abs() >= (0.5 * CARRIED_MAX_TURN).cos(),
        };
        if depth >= CARRIED_MAX_DEPTH || small {
            knots.push(knot);
            return;
        }
        let m = 0.5 * (a.u + b);
        self.refine(a, m, depth + 1, knots);
        let mid = *knots.last().expect("just pushed");
        self.refine(mid, b, depth + 1, knots);
    }
}

impl CarriedChunk {
    /// The last knot at or before `u`, in base cell `c` of the path's (one of the chunk's).
    #[inline(always)]
    fn knot_before(&self, c: usize, u: f64) -> Knot {
        let c = c - self.first_cell;
        let (lo, hi) = (self.cell_first[c] as usize, self.cell_first[c + 1] as usize);
        let cell = &self.knots[lo..=hi];
        let i = cell.partition_point(|k| k.u <= u).saturating_sub(1);
        cell[i]
    }

    /// One past the chunk's last base cell, of the path's.
    fn end_cell(&self) -> usize {
        self.first_cell + self.cell_first.len() - 1
    }

    /// Whether base cell `c` of the path's is one of the chunk's.
    fn holds(&self, c: usize) -> bool {
        (self.first_cell..self.end_cell()).contains(&c)
    }
}

/// `rmf`'s orientation from its rotation at a place where the curve's unit tangent is
/// `tangent`: the frame's nose is the tangent (`+Z` and a fallback where there is none),
/// its up the rotation's.
fn rmf_orientation(tangent: Option<DVec3>, rotation: DQuat) -> Orientation {
    Orientation {
        rotation,
        frame: Frame {
            forward: tangent.unwrap_or(DVec3::Z),
            up: rotation * DVec3::Y,
        },
        fallback: tangent.is_none(),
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

/// The orientations of queries in increasing order, batch after batch: see
/// [`Orienter::walk`]. `O` is how the walk holds its orienter: borrowed (`&Orienter`) or
/// owned (`Orienter`).
#[derive(Debug)]
pub struct Walk<O: Borrow<Orienter>> {
    orienter: O,
    stretch: Stretch,
}

/// What a [`Walk`] keeps of the stretch its last query was in.
#[derive(Debug)]
enum Stretch {
    /// `rmf`'s frames.
    Rmf(rmf::RmfWalk),
    /// The carried grid (`None` before the first query).
    Carried(Option<CarriedChunk>),
    /// Nothing: the orienter's own grid answers (`banked`, whose grid is made whole).
    Orienter,
}

impl<O: Borrow<Orienter>> Walk<O> {
    /// A walk of `orienter` from the path's start (see [`Orienter::walk`]).
    ///
    /// # Examples
    ///
    /// A walk that owns its orienter, as an iterator that outlives the caller's borrows
    /// needs:
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, Walk, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let mut walk = Walk::new(Orienter::new(&path, Method::Frenet, &FrameOptions::default()));
    /// let mut orientations = Vec::new();
    /// walk.orientations_into(&[0.5, 4.25, 8.0], &mut orientations);
    /// assert_eq!(orientations[1], walk.orienter().at(4.25));
    /// ```
    pub fn new(orienter: O) -> Self {
        let stretch = match orienter.borrow().state {
            State::Rmf(_) => Stretch::Rmf(rmf::RmfWalk::default()),
            State::AxisAngle | State::Frenet | State::WorldUp { .. } => Stretch::Carried(None),
            State::Banked { .. } => Stretch::Orienter,
        };
        Walk { orienter, stretch }
    }

    /// The orienter walked.
    pub fn orienter(&self) -> &Orienter {
        self.orienter.borrow()
    }

    /// The rotations at every `u` of `us`, appended to `out`: bit for bit
    /// [`Orienter::rotations_into`]'s (any order is right; increasing along the whole walk
    /// is fastest).
    pub fn rotations_into(&mut self, us: &[f64], out: &mut Vec<glam::DQuat>) {
        let orienter = self.orienter.borrow();
        match (&mut self.stretch, &orienter.state) {
            (Stretch::Rmf(walk), State::Rmf(table)) => {
                walk.rotations_into(table, &orienter.path, us, out);
            }
            (Stretch::Carried(stretch), _) => {
                for &u in us {
                    out.push(walked_orientation(orienter, stretch, u).rotation);
                }
            }
            _ => orienter.rotations_into(us, out),
        }
    }

    /// The orientations at every `u` of `us`, appended to `out`: bit for bit
    /// [`Orienter::at`]'s.
    pub fn orientations_into(&mut self, us: &[f64], out: &mut Vec<Orientation>) {
        let orienter = self.orienter.borrow();
        match (&mut self.stretch, &orienter.state) {
            (Stretch::Rmf(walk), State::Rmf(table)) => {
                let mut rotations = Vec::with_capacity(us.len());
                walk.rotations_into(table, &orienter.path, us, &mut rotations);
                out.extend(us.iter().zip(rotations).map(|(&u, rotation)| {
                    let tangent = orienter.path.curve().unit_tangent(orienter.clamped(u));
                    rmf_orientation(tangent, rotation)
                }));
            }
            (Stretch::Carried(stretch), _) => {
                for &u in us {
                    out.push(walked_orientation(orienter, stretch, u));
                }
            }
            _ => out.extend(us.iter().map(|&u| orienter.at(u))),
        }
    }
}

/// The orientation at `u` of a method with a carried grid, from a walk's `stretch` of that
/// grid: made from the stretch before it as the queries pass its end; a query behind it is
/// answered by [`Orienter::at`].
fn walked_orientation(
    orienter: &Orienter,
    stretch: &mut Option<CarriedChunk>,
    u: f64,
) -> Orientation {
    let Some(carried) = &orienter.carried else {
        return orienter.at(u);
    };
    let u = orienter.clamped(u);
    let c = orienter.carried_cell(u);
    let segments = orienter.path.curve().segment_count();
    loop {
        match stretch {
            Some(chunk) if chunk.holds(c) => {
                return orienter.orientation_from(u, &chunk.knot_before(c, u));
            }
            // behind the stretch: the orienter's own grid has it
            Some(chunk) if c < chunk.first_cell => return orienter.at(u),
            _ => {
                // the next stretch, from where this one ended (or the path's start)
                let (first, start) = match stretch {
                    Some(chunk) => (
                        chunk.end_cell() / CARRIED_CELLS_PER_SEGMENT,
                        *chunk.knots.last().expect("a chunk has knots"),
                    ),
                    None => (0, carried.first),
                };
                let end = (first + chunks::WALK_SEGMENTS).min(segments);
                *stretch = Some(orienter.carry_chunk(start, first..end));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_orienter_can_be_shared_between_threads() {
        fn shared<T: Send + Sync>() {}
        shared::<Orienter>();
    }

    #[test]
    fn carried_grids_are_made_as_far_as_queries_reach_and_give_the_same_bits() {
        for closed in [false, true] {
            let points = crate::builtin::random_walk(400, 0x9e37_79b9_7f4a_7c15, 1.0);
            let path = Path::new(crate::UniformCubicBSpline::new(points, closed).unwrap());
            let options = FrameOptions::default();
            for method in Method::ALL.into_iter().filter(|&m| m != Method::Rmf) {
                // one chunk for the whole path, and chunks of 16, 16, 32, 64, 128, 256
                let whole = Orienter::with_chunk_shift(&path, method, &options, 10);
                let chunked = Orienter::with_chunk_shift(&path, method, &options, 4);
                let made = |o: &Orienter| o.carried.as_ref().unwrap().chunks.made().count();
                let all = if method == Method::Banked { 6 } else { 0 };
                assert_eq!(made(&chunked), all, "{method}");
                // far from the start first, then backwards, then in order
                let _ = chunked.at(5.5);
                assert_eq!(made(&chunked), all.max(1), "{method}");
                let _ = chunked.at(100.25);
                assert_eq!(made(&chunked), all.max(4), "{method}");
                let us: Vec<f64> = (0..=4000)
                    .map(|i| path.u_max() * f64::from(i) / 4000.0)
                    .collect();
                for &u in us.iter().rev().chain(&us) {
                    let (a, b) = (whole.at(u), chunked.at(u));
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
                assert_eq!(made(&chunked), 6);
            }
        }
    }

    #[test]
    fn walks_give_the_orienters_bits_in_batches_and_store_nothing() {
        for closed in [false, true] {
            let points = crate::builtin::random_walk(300, 0x2545_f491_4f6c_dd1d, 1.0);
            let path = Path::new(crate::UniformCubicBSpline::new(points, closed).unwrap());
            let us = chunks::walk_test_queries(path.u_max());
            for method in Method::ALL {
                let o = Orienter::new(&path, method, &FrameOptions::default());
                let expected: Vec<Orientation> = us.iter().map(|&u| o.at(u)).collect();
                let fresh = Orienter::new(&path, method, &FrameOptions::default());
                for batch in [1, 5, 97, us.len()] {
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
                if matches!(method, Method::AxisAngle | Method::Frenet | Method::WorldUp) {
                    // the walks kept their stretches: the orienter's grid was never made
                    assert_eq!(fresh.carried.as_ref().unwrap().chunks.made().count(), 0);
                }
            }
            // going back: the orienter answers what is behind the walk
            let o = Orienter::new(&path, Method::Frenet, &FrameOptions::default());
            let back = [250.5, 250.75, 10.0, 10.0, 299.0, 3.0, 3.5, 280.0];
            let mut walk = o.walk();
            let mut got = Vec::new();
            walk.orientations_into(&back[..2], &mut got);
            walk.orientations_into(&back[2..], &mut got);
            for (g, &u) in got.iter().zip(&back) {
                assert_eq!(g.rotation.to_array(), o.at(u).rotation.to_array(), "u {u}");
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
