//! # pathfollow-render
//!
//! One renderer for the viewer and the headless output (wgpu): the model lit and shaded,
//! the curve and its tangent segments as lines of a constant pixel width, the control
//! polygon, the frame axes at the object (x red, y green, z blue), a ground grid and the
//! world axes, with 4x multisampling.
//!
//! * [`scene`]: what to draw, on the CPU, and [`scene::SceneBuilder`] for pathfollow scenes;
//! * [`camera`]: the look-at camera and the default one that frames the scene;
//! * [`gpu`]: the wgpu [`gpu::Renderer`], offscreen, read back as RGBA pixels;
//! * [`encode`]: PNG and animated GIF files.

pub mod camera;
pub mod encode;
pub mod gpu;
pub mod scene;

pub use camera::Camera;
pub use gpu::{Picture, RenderError, Renderer};
pub use scene::{Scene, SceneBuilder, SceneOptions};
