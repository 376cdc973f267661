//! What to draw, on the CPU: meshes with a transform and a colour, and lines with a colour
//! and a width in pixels. [`SceneBuilder`] makes the pathfollow scene: the curve, control
//! polygon, tangent segments (assignment 3.3), the model at `u` with its frame axes, a ground
//! grid and the world axes.

use std::sync::Arc;

use glam::{DMat4, DQuat, DVec3};
use pathfollow_core::Path;
use pathfollow_core::axes::ModelAxes;
use pathfollow_core::frames::{FrameOptions, Method, Orienter};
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
    /// The ground grid.
    pub const GRID: f32 = 1.0;
    /// The world axes at the origin.
    pub const WORLD_AXES: f32 = 2.0;
}

/// Straight pieces a curve segment is drawn with.
pub const CURVE_PIECES_PER_SEGMENT: usize = 48;

/// The margin kept around the path for the model, as a fraction of the model's size: the
/// model's centre is on the path, so it reaches at most half its size (and a little for a
/// diagonal) beyond it.
const MODEL_REACH: f64 = 0.75;

/// Half the arm of a control point's cross, as a fraction of the scene's diagonal.
const CONTROL_CROSS: f64 = 0.006;

/// Length of the frame axes at the object, as a fraction of the model's size.
const FRAME_AXIS_LENGTH: f64 = 0.8;

/// About how many ground grid lines a side (the spacing is rounded to 1, 2 or 5 times a
/// power of ten).
const GRID_LINES: f64 = 10.0;

/// Where the default camera looks from, for a scene longer along `x` than `z` and the
/// other way round: from the long side, a little from above.
const VIEW_ALONG_Z: DVec3 = DVec3::new(0.35, 0.6, 1.0);
const VIEW_ALONG_X: DVec3 = DVec3::new(1.0, 0.6, 0.35);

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
    /// The model, and the ghost copies of compare mode, one colour a method.
    pub const MODEL: Color = [0.90, 0.45, 0.18, 1.0];
    /// One colour per method in [`pathfollow_core::frames::Method::ALL`] order.
    pub const METHODS: [Color; 5] = [
        [0.90, 0.30, 0.25, 1.0],
        [0.95, 0.70, 0.10, 1.0],
        [0.25, 0.70, 0.35, 1.0],
        [0.30, 0.50, 0.95, 1.0],
        [0.70, 0.35, 0.85, 1.0],
    ];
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

/// Everything one picture shows.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Meshes.
    pub meshes: Vec<MeshInstance>,
    /// Lines.
    pub lines: Vec<Line>,
    /// Background colour.
    pub background: Color,
    /// The camera.
    pub camera: Camera,
}

/// What the pathfollow scene shows.
#[derive(Debug, Clone)]
pub struct SceneOptions {
    /// The methods whose orientation places the model; several give ghost copies in the
    /// method colours (compare mode), one the model in its own colour.
    pub methods: Vec<Method>,
    /// Options of the methods.
    pub frames: FrameOptions,
    /// The model's own axes.
    pub axes: ModelAxes,
    /// Show the control polygon and points.
    pub control_polygon: bool,
    /// Tangent segments per segment (0: none).
    pub tangents_per_segment: usize,
    /// Length factor of the tangent segments: `p'` times this.
    pub tangent_scale: f64,
    /// Show the ground grid and the world axes.
    pub grid: bool,
    /// Show the frame axes at the object.
    pub frame_axes: bool,
    /// Direction from the scene's centre to the camera; `None`: from the side, across the
    /// longer horizontal extent of the scene, a little from above.
    pub view_from: Option<DVec3>,
}

impl Default for SceneOptions {
    fn default() -> Self {
        Self {
            methods: vec![Method::Rmf],
            frames: FrameOptions::default(),
            axes: ModelAxes::default(),
            control_polygon: true,
            tangents_per_segment: pathfollow_core::path::DEFAULT_TANGENTS_PER_SEGMENT,
            tangent_scale: pathfollow_core::path::DEFAULT_TANGENT_SCALE,
            grid: true,
            frame_axes: true,
            view_from: None,
        }
    }
}

/// Builds pathfollow scenes for one path and model; keeps the orienters between frames of
/// an animation so that each method's state carries along.
pub struct SceneBuilder {
    path: Path,
    mesh: Arc<Mesh>,
    /// The mesh's largest extent.
    model_size: f64,
    options: SceneOptions,
    orienters: Vec<Orienter>,
    static_lines: Vec<Line>,
    bounds: (DVec3, DVec3),
}

impl SceneBuilder {
    /// Prepares the static parts (curve, polygon, tangents, grid) once. `mesh` is already
    /// centred and scaled; sharing it (`Arc`) lets a renderer that draws many builders'
    /// scenes reuse its buffers.
    #[must_use]
    pub fn new(path: &Path, mesh: Arc<Mesh>, options: SceneOptions) -> Self {
        let curve = path.curve();
        let (mut lo, mut hi) = curve.bounding_box();
        if options.control_polygon {
            for p in curve.control_points() {
                lo = lo.min(*p);
                hi = hi.max(*p);
            }
        }
        // room for the model anywhere along the path
        let model_size = f64::from(mesh.size());
        let reach = model_size * MODEL_REACH;
        lo -= DVec3::splat(reach);
        hi += DVec3::splat(reach);
        let mut lines = Vec::new();
        let mut points = Vec::new();
        curve.positions_uniform_into(CURVE_PIECES_PER_SEGMENT, &mut points);
        lines.extend(points.windows(2).map(|w| Line {
            a: w[0],
            b: w[1],
            color: colors::CURVE,
            width: widths::CURVE,
        }));
        if options.control_polygon {
            let cp = curve.control_points();
            let mut polygon: Vec<DVec3> = cp.to_vec();
            if curve.is_closed() {
                polygon.push(cp[0]);
            }
            lines.extend(polygon.windows(2).map(|w| Line {
                a: w[0],
                b: w[1],
                color: colors::CONTROL,
                width: widths::CONTROL_POLYGON,
            }));
            // control points as small crosses
            let r = (hi - lo).length() * CONTROL_CROSS;
            for p in cp {
                for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
                    lines.push(Line {
                        a: *p - axis * r,
                        b: *p + axis * r,
                        color: colors::CONTROL,
                        width: widths::CONTROL_POINT,
                    });
                }
            }
        }
        if options.tangents_per_segment > 0 {
            lines.extend(
                path.tangent_segments(options.tangents_per_segment, options.tangent_scale)
                    .into_iter()
                    .map(|(a, b)| Line {
                        a,
                        b,
                        color: colors::TANGENT,
                        width: widths::TANGENT,
                    }),
            );
        }
        if options.grid {
            lines.extend(ground_grid(lo, hi));
        }
        let orienters = options
            .methods
            .iter()
            .map(|&m| Orienter::new(path, m, &options.frames))
            .collect();
        Self {
            path: path.clone(),
            mesh,
            model_size,
            options,
            orienters,
            static_lines: lines,
            bounds: (lo, hi),
        }
    }

    /// The bounding box the default camera frames.
    #[must_use]
    pub fn bounds(&self) -> (DVec3, DVec3) {
        self.bounds
    }

    /// The default camera for an image of this aspect ratio.
    #[must_use]
    pub fn default_camera(&self, aspect: f64) -> Camera {
        let (lo, hi) = self.bounds;
        let extent = hi - lo;
        let side = if extent.z > extent.x {
            VIEW_ALONG_X
        } else {
            VIEW_ALONG_Z
        };
        Camera::framing(lo, hi, self.options.view_from.unwrap_or(side), aspect)
    }

    /// The scene with the object at `u`, seen by `camera`.
    pub fn scene_at(&mut self, u: f64, camera: Camera) -> Scene {
        let position = self.path.position(u);
        let to_canonical = self.options.axes.to_canonical();
        let mut meshes = Vec::new();
        let mut lines = self.static_lines.clone();
        let compare = self.orienters.len() > 1;
        let size = self.model_size;
        for o in &mut self.orienters {
            let method = o.method();
            let q: DQuat = o.orient(u).rotation * to_canonical;
            let color = if compare {
                colors::METHODS[Method::ALL.iter().position(|&m| m == method).unwrap_or(0)]
            } else {
                colors::MODEL
            };
            meshes.push(MeshInstance {
                mesh: self.mesh.clone(),
                transform: DMat4::from_rotation_translation(q, position),
                color,
            });
            if self.options.frame_axes && !compare {
                let frame = q * to_canonical.inverse();
                for (k, axis) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
                    lines.push(Line {
                        a: position,
                        b: position + frame * axis * (size * FRAME_AXIS_LENGTH),
                        color: colors::AXES[k],
                        width: widths::FRAME_AXES,
                    });
                }
            }
        }
        Scene {
            meshes,
            lines,
            background: colors::BACKGROUND,
            camera,
        }
    }
}

/// A ground grid under the box `[lo, hi]` (at its lowest `y`), spaced by a round number, and
/// the world axes at the origin.
fn ground_grid(lo: DVec3, hi: DVec3) -> Vec<Line> {
    let extent = (hi - lo).max_element().max(1e-9);
    let raw = extent / GRID_LINES;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * magnitude)
        .find(|&s| s >= raw)
        .unwrap_or(raw);
    let y = lo.y;
    let (x0, x1) = ((lo.x / step).floor() * step, (hi.x / step).ceil() * step);
    let (z0, z1) = ((lo.z / step).floor() * step, (hi.z / step).ceil() * step);
    let mut lines = Vec::new();
    let line = |a: DVec3, b: DVec3| Line {
        a,
        b,
        color: colors::GRID,
        width: widths::GRID,
    };
    let mut x = x0;
    while x <= x1 + step * 1e-9 {
        lines.push(line(DVec3::new(x, y, z0), DVec3::new(x, y, z1)));
        x += step;
    }
    let mut z = z0;
    while z <= z1 + step * 1e-9 {
        lines.push(line(DVec3::new(x0, y, z), DVec3::new(x1, y, z)));
        z += step;
    }
    let length = step;
    for (k, axis) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
        lines.push(Line {
            a: DVec3::ZERO,
            b: axis * length,
            color: colors::AXES[k],
            width: widths::WORLD_AXES,
        });
    }
    lines
}
