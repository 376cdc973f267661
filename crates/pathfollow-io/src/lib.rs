//! # pathfollow-io
//!
//! Reading what pathfollow animates, with errors that name the file, the line and what was
//! expected:
//!
//! * [`points`]: control-point files (the course's formats and the ones seen in the wild);
//! * [`model`]: the [`Model`] every reader makes, and what the readers share (the
//!   [`Resolve`](model::Resolve)r of the files a model names);
//! * [`obj`]: Wavefront OBJ models (a reader of their geometry), merged, triangulated, with
//!   normals and the colours of their materials ([`mtl`]);
//! * [`stl`] and [`gltf_model`]: STL and glTF 2.0 models into the same [`Model`];
//! * [`plane`]: pathfollow's own default model, a low-poly plane in the canonical pose;
//! * [`scene`]: a path and a model from what the user gave, with the notes and checks that
//!   the command line, the desktop viewer and the web page share.
//!
//! ```
//! use pathfollow_io::{ControlPoints, InputError, Model};
//!
//! let points = ControlPoints::parse("0 0 0\n0 10 5\n10 10 10\n10 0 15\n", "spiral.txt")?;
//! let curve = points.to_curve(false)?; // one segment
//! assert_eq!(curve.segment_count(), 1);
//!
//! let e = ControlPoints::parse("0 0 0\n1 2\n", "bad.txt").unwrap_err();
//! assert_eq!(e.to_string(), "bad.txt:2: expected 3 numbers, found 2: \"1 2\"");
//!
//! let model = Model::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "tri.obj", &pathfollow_io::model::no_files)?;
//! assert_eq!(model.mesh.triangle_count(), 1);
//! # Ok::<(), InputError>(())
//! ```

pub mod error;
pub mod gltf_model;
pub mod model;
pub mod mtl;
pub mod obj;
pub mod plane;
pub mod points;
pub mod scene;
pub mod stl;

pub use error::{InputError, plain_cause};
pub use model::Model;
pub use points::ControlPoints;
