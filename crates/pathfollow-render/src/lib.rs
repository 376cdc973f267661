//! # pathfollow-render
//!
//! One renderer for the viewer and the headless output (wgpu): the model lit and shaded,
//! the curve and its tangent segments as lines of a constant pixel width, the control
//! polygon, the frame axes at the object (x red, y green, z blue), a ground grid and the
//! world axes, with 4x multisampling.
//!
//! * [`scene`]: what to draw, on the CPU, and [`scene::SceneBuilder`] for pathfollow scenes;
//! * [`camera`]: the look-at camera and the default one that frames the scene;
//! * [`lod`]: the path's lines for one camera and picture size: the curve flattened to a
//!   quarter pixel, what is off screen skipped, what would crowd thinned out;
//! * [`detail`]: a big model drawn simplified to what its size on screen shows;
//! * [`gpu`]: the wgpu [`gpu::Renderer`], offscreen, read back as RGBA pixels;
//! * [`overlay`]: 2D drawing into pictures: text with a bundled font, the colour bar and
//!   flip labels, the grid of side-by-side views of the methods;
//! * [`encode`]: PNG, animated GIF and H.264 MP4 files.
//!
//! ```no_run
//! use std::sync::Arc;
//! use pathfollow_core::{EveryMethod, FrameOptions, Path, builtin, mesh::Mesh};
//! use pathfollow_render::{Prepared, Renderer, SceneBuilder, SceneOptions, TargetUse, encode};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let path = Path::new(builtin::spiral());
//! // any mesh in the canonical pose (nose +Z, up +Y), here a triangle
//! let mesh = Mesh {
//!     positions: vec![[0.0, 0.0, 1.0].into(), [-0.5, 0.0, -0.5].into(), [0.5, 0.0, -0.5].into()],
//!     normals: vec![glam::Vec3::Y; 3],
//!     indices: vec![0, 1, 2],
//!     colors: Vec::new(),
//! }
//! .sized_for_path(&path, pathfollow_core::mesh::DEFAULT_MODEL_SIZE);
//! // the caller prepares the methods once; every builder of the path draws from them
//! let methods = EveryMethod::new(&path, &FrameOptions::default());
//! let prepared = Prepared { methods: &methods, along: None, flips: &[] };
//! let builder = SceneBuilder::new(prepared, Arc::new(mesh), SceneOptions::default());
//! let camera = builder.default_camera(640.0 / 480.0);
//! let mut renderer = Renderer::new()?; // headless: any adapter, llvmpipe included
//! let mut target = renderer.target(640, 480, TargetUse::Read)?; // the caller owns it
//! renderer.draw(&builder.scene_at(4.5, camera, (640, 480)), &mut target)?;
//! let picture = target.read()?;
//! std::fs::write("spiral.png", encode::png(&picture)?)?;
//! # Ok(())
//! # }
//! ```

pub mod camera;
pub mod detail;
pub mod drawing;
pub mod encode;
pub mod gpu;
pub mod lod;
pub mod overlay;
pub mod ribbon;
pub mod scene;

pub use camera::Camera;
pub use drawing::Scene;
pub use gpu::{Picture, RenderError, RenderTarget, Renderer, TargetUse};
pub use scene::{Overlays, Prepared, SceneBuilder, SceneOptions};
