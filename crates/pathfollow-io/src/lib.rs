//! # pathfollow-io
//!
//! Reading what pathfollow animates, with errors that name the file, the line and what was
//! expected:
//!
//! * [`points`]: control-point files (the course's formats and the ones seen in the wild);
//! * [`model`]: Wavefront OBJ models through `tobj`, merged, triangulated, with normals;
//! * [`plane`]: pathfollow's own default model, a low-poly plane in the canonical pose.

pub mod error;
pub mod model;
pub mod plane;
pub mod points;

pub use error::InputError;
pub use model::Model;
pub use points::ControlPoints;
