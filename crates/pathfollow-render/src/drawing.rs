//! What a picture is made of, on the CPU, whoever makes it: meshes with a transform and a
//! colour, lines with a colour and a width in pixels, the [`Scene`] that holds them with
//! its camera, the 2D [`Annotations`] drawn over it, and the colours and widths everything
//! shares. A leaf: the path's lines (`lod`), the pathfollow scene (`scene`), the GPU
//! (`gpu`) and the 2D overlay (`overlay`) all build on it, and it on none of them.

use std::sync::Arc;

use glam::{DMat4, DVec3};
use pathfollow_core::compare::Measure;
use pathfollow_core::mesh::Mesh;

use crate::camera::Camera;

/// Line widths in pixels.
pub mod widths {
    /// The curve.
    pub const CURVE: f32 = 3.0;
    /// The control polygon.
    pub const CONTROL_POLYGON: f32 = 1.0;
    /// The crosses that mark the control points.
    pub const CONTROL_POINT: f32 = 2.0;
    /// Tangent segments.
    pub const TANGENT: f32 = 1.5;
    /// The frame axes at the object.
    pub const FRAME_AXES: f32 = 2.5;
    /// The crosses that mark flips.
    pub const FLIP_MARK: f32 = 2.5;
    /// The ground grid.
    pub const GRID: f32 = 1.0;
    /// The world axes at the origin.
    pub const WORLD_AXES: f32 = 2.0;
}

/// What a scene's static lines show apart from the camera: the control polygon, the
/// tangent segments, the ground grid and the curve's colouring. Equal options give equal
/// lines, so this one value is what views share their lines (and their GPU buffer) by,
/// and what the viewer makes its scene builders again on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathOptions {
    /// Show the control polygon and the marks (crosses) of the control points.
    pub control_polygon: bool,
    /// Tangent segments per segment (0: none), as
    /// [`Path::tangent_segments`](pathfollow_core::Path::tangent_segments).
    pub tangents_per_segment: usize,
    /// Length factor of the tangent segments: `p'` times this.
    pub tangent_scale: f64,
    /// Thin out control polygon vertices, control point marks and tangent segments that
    /// would stand closer than a few pixels on screen ([`crate::lod`]); `false` draws every
    /// one.
    pub thin: bool,
    /// Show the ground grid and the world axes.
    pub grid: bool,
    /// Colour the curve by where the methods part (with a colour bar, and the flips of the
    /// shown methods marked with their `u`); `None`: the curve in its own colour.
    pub curve_color: Option<Measure>,
}

impl Default for PathOptions {
    fn default() -> Self {
        Self {
            control_polygon: true,
            tangents_per_segment: pathfollow_core::path::DEFAULT_TANGENTS_PER_SEGMENT,
            tangent_scale: pathfollow_core::path::DEFAULT_TANGENT_SCALE,
            thin: true,
            grid: true,
            curve_color: None,
        }
    }
}

/// An RGBA colour, components in `0..=1` (sRGB).
pub type Color = [f32; 4];

/// Colours of the scene's parts.
pub mod colors {
    use super::Color;
    /// Background.
    pub const BACKGROUND: Color = [0.965, 0.968, 0.975, 1.0];
    /// The curve.
    pub const CURVE: Color = [0.10, 0.32, 0.78, 1.0];
    /// The control polygon and points.
    pub const CONTROL: Color = [0.55, 0.55, 0.60, 1.0];
    /// Tangent segments.
    pub const TANGENT: Color = [0.05, 0.62, 0.62, 1.0];
    /// The ground grid.
    pub const GRID: Color = [0.84, 0.85, 0.87, 1.0];
    /// Axis colours: x red, y green, z blue.
    pub const AXES: [Color; 3] = [
        [0.85, 0.15, 0.15, 1.0],
        [0.15, 0.65, 0.2, 1.0],
        [0.15, 0.3, 0.9, 1.0],
    ];
    /// The model of one colour (a mesh without colours of its own).
    pub const MODEL: Color = [0.90, 0.45, 0.18, 1.0];
    /// What a model with colours of its own is drawn in: they show as they are.
    pub const WHITE: Color = [1.0, 1.0, 1.0, 1.0];
    /// The exact pose behind a model drawn at interpolated keys: translucent, drawn last.
    pub const EXACT_GHOST: Color = [0.25, 0.30, 0.40, 0.28];
    /// The object as it was before the last edit: faint.
    pub const BEFORE_GHOST: Color = [0.55, 0.45, 0.75, 0.30];
    /// The curve as it was before the last edit (over the edited stretch).
    pub const BEFORE_CURVE: Color = [0.62, 0.40, 0.85, 0.75];
}

/// A triangle mesh placed in the world.
#[derive(Debug, Clone)]
pub struct MeshInstance {
    /// The mesh, shared between the instances that show it and the frames of an animation:
    /// the renderer keeps its GPU buffers while the `Arc` lives.
    pub mesh: Arc<Mesh>,
    /// Model to world.
    pub transform: DMat4,
    /// Colour.
    pub color: Color,
    /// The colour of the triangles' back faces (clockwise on screen), where it differs:
    /// the ribbon's underside; `None`: [`color`](Self::color) both sides.
    pub back_color: Option<Color>,
}

/// A line segment with a width in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Start, world units.
    pub a: DVec3,
    /// End.
    pub b: DVec3,
    /// Colour.
    pub color: Color,
    /// Width on screen, pixels (the same at any zoom).
    pub width: f32,
}

impl Line {
    /// Three lines along the world axes through `at`, each `2 half` long: the cross that
    /// marks a point (control points, flips).
    #[must_use]
    pub fn cross(at: DVec3, half: f64, color: Color, width: f32) -> [Line; 3] {
        [DVec3::X, DVec3::Y, DVec3::Z].map(|axis| Line {
            a: at - axis * half,
            b: at + axis * half,
            color,
            width,
        })
    }
}

/// Everything one picture shows.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Meshes.
    pub meshes: Vec<MeshInstance>,
    /// The lines that stay while the camera and the picture size do (curve, polygon,
    /// tangents, grid), shared: the renderer keeps their GPU buffer while the `Arc` lives,
    /// so a frame does not pay for the path again.
    pub static_lines: Arc<Vec<Line>>,
    /// The lines of this frame (the frame axes at the object), drawn after the static ones.
    pub lines: Vec<Line>,
    /// Factor on every line width (at least 1 pixel after it): the viewer draws at a lower
    /// resolution than the screen and keeps lines as wide as they look.
    pub line_width_scale: f32,
    /// Background colour.
    pub background: Color,
    /// The camera.
    pub camera: Camera,
}

/// The colour scale of a coloured curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColorBar {
    /// What the colours show.
    pub measure: Measure,
    /// The values at the ends of the scale, degrees (per path unit for the step).
    pub range: (f64, f64),
}

/// A labelled place in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// Where, world coordinates.
    pub at: DVec3,
    /// The label.
    pub text: String,
    /// Its colour.
    pub color: Color,
}

/// What a scene shows in 2D over its picture.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Annotations {
    /// The colour scale of the curve, where it is coloured.
    pub color_bar: Option<ColorBar>,
    /// Labelled places (the flips).
    pub marks: Vec<Mark>,
}

pub use pathfollow_export::palette::{color_map, method_color};
