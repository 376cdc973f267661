//! # pathfollow-core
//!
//! The math of moving an object along a path and orienting it well, with no I/O and no
//! graphics:
//!
//! * [`curve`]: the approximating uniform cubic B-spline of the assignment, open or closed,
//!   with position and first and second derivatives;
//! * [`path`]: the curve with its arc length `s(u)` and inverse `u(s)`, for constant-speed
//!   motion;
//! * [`frames`]: the orientation methods (axis-angle, Frenet, rotation-minimizing,
//!   world-up, banked) and the shared conventions: right-handed, canonical model pose nose
//!   `+Z` and up `+Y`, orientations take that pose to the world, quaternions `(x, y, z, w)`;
//! * [`mesh`]: the triangle mesh of the object (read by `pathfollow-io`, drawn by
//!   `pathfollow-render`, exported by `pathfollow-export`);
//! * [`forms`]: an orientation as the assignment writes it: axis and angle, the direction
//!   cosine matrix, Euler angles in any of the 12 sequences and their gimbal lock;
//! * [`influence`]: what an edit does to each method (the stretch it changed, a tail rolled
//!   or turned over, flips born and gone);
//! * [`keys`]: orientation keys interpolated four ways (Euler angles, nlerp, slerp, squad)
//!   and measured against the exact frames;
//! * [`axes`]: mapping a model whose nose and up are other axes onto the canonical pose;
//! * [`analysis`]: where a path is degenerate (cusps, straight pieces, inflections);
//! * [`compare`]: the metrics that compare methods along a path (assignment 3.5);
//! * [`ribbon`]: the band along the curve across a method's frames (its mesh);
//! * [`shot`]: a camera on the path or watching the object, and a train of copies of it;
//! * [`tilt`]: a roll about the tangent per control point, over every method;
//! * [`track`]: motion over time (even steps of `u`, or constant speed);
//! * [`numerics`]: the numerics they share (stable quadratic roots, Gauss-Legendre,
//!   angles, quaternion sign continuity, thresholds);
//! * [`builtin`]: the assignment's spiral.
//!
//! ```
//! use pathfollow_core::{builtin, frames::{FrameOptions, Method, Orienter}, path::Path};
//!
//! let path = Path::new(builtin::spiral());
//! let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
//! for u in path.equal_arc_params(5) {
//!     let o = rmf.at(u);
//!     // the nose (+Z of the model) points along the tangent
//!     let nose = o.rotation * glam::DVec3::Z;
//!     let tangent = path.curve().unit_tangent(u).unwrap();
//!     assert!(pathfollow_core::numerics::angle_between_vectors(nose, tangent) < 1e-12);
//! }
//! ```

pub mod analysis;
pub mod axes;
pub mod builtin;
pub mod clustering;
pub mod compare;
pub mod curve;
pub mod edit;
pub mod flips;
pub mod forms;
pub mod frames;
pub mod influence;
pub mod keys;
mod lanes;
pub mod mesh;
pub mod numerics;
pub mod parallel;
pub mod path;
pub mod ribbon;
pub mod shot;
pub mod through;
pub mod tilt;
pub mod track;

pub use curve::{CurveError, CurvePoint, SegmentParam, UniformCubicBSpline};
pub use frames::{EveryMethod, Frame, FrameOptions, Method, Orientation, Orienter, Walk};
pub use path::Path;
