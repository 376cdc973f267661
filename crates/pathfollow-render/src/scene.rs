//! What to draw, on the CPU: meshes with a transform and a colour, and lines with a colour
//! and a width in pixels. [`SceneBuilder`] makes the pathfollow scene: the curve, control
//! polygon, tangent segments (assignment 3.3), the model at `u` with its frame axes, a ground
//! grid and the world axes.

use std::sync::Arc;

use glam::{DMat4, DQuat, DVec3, Vec3};
use pathfollow_core::Path;
use pathfollow_core::axes::ModelAxes;
use pathfollow_core::frames::{FrameOptions, Method, Orienter};
use pathfollow_io::Model;

use crate::camera::Camera;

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

/// A triangle mesh in model space, shared between the instances that show it (and the
/// frames of an animation: the renderer keeps its GPU buffers while the `Arc` lives).
#[derive(Debug, Clone, Default)]
pub struct MeshData {
    /// Model-space positions.
    pub positions: Vec<Vec3>,
    /// Model-space unit normals.
    pub normals: Vec<Vec3>,
    /// Triangles.
    pub indices: Vec<u32>,
}

impl MeshData {
    /// The mesh of a model.
    pub fn of(model: &Model) -> Arc<MeshData> {
        Arc::new(MeshData {
            positions: model.positions.clone(),
            normals: model.normals.clone(),
            indices: model.indices.clone(),
        })
    }
}

/// A triangle mesh placed in the world.
#[derive(Debug, Clone)]
pub struct MeshInstance {
    /// The mesh.
    pub mesh: Arc<MeshData>,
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
            tangents_per_segment: 4,
            tangent_scale: 0.4,
            grid: true,
            frame_axes: true,
            view_from: None,
        }
    }
}

/// Builds pathfollow scenes for one path and model; keeps the orienters between frames of
/// an animation so that each method's state carries along.
pub struct SceneBuilder<'p> {
    path: &'p Path,
    model: &'p Model,
    mesh: Arc<MeshData>,
    options: SceneOptions,
    orienters: Vec<Orienter<'p>>,
    static_lines: Vec<Line>,
    bounds: (DVec3, DVec3),
}

impl<'p> SceneBuilder<'p> {
    /// Prepares the static parts (curve, polygon, tangents, grid) once. `model` is already
    /// centred and scaled.
    pub fn new(path: &'p Path, model: &'p Model, options: SceneOptions) -> Self {
        Self::with_mesh(path, model, MeshData::of(model), options)
    }

    /// Like [`SceneBuilder::new`] with the model's mesh already shared (`mesh` must be
    /// `model`'s), so that a renderer drawing many builders' scenes reuses its buffers.
    pub fn with_mesh(
        path: &'p Path,
        model: &'p Model,
        mesh: Arc<MeshData>,
        options: SceneOptions,
    ) -> Self {
        let curve = path.curve();
        let (mut lo, mut hi) = curve.bounding_box();
        if options.control_polygon {
            for p in curve.control_points() {
                lo = lo.min(*p);
                hi = hi.max(*p);
            }
        }
        // room for the model anywhere along the path
        let reach = f64::from(model.size()) * 0.75;
        lo -= DVec3::splat(reach);
        hi += DVec3::splat(reach);
        let mut lines = Vec::new();
        let mut points = Vec::new();
        curve.positions_uniform_into(48, &mut points);
        lines.extend(points.windows(2).map(|w| Line {
            a: w[0],
            b: w[1],
            color: colors::CURVE,
            width: 3.0,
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
                width: 1.0,
            }));
            // control points as small crosses
            let r = (hi - lo).length() * 0.006;
            for p in cp {
                for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
                    lines.push(Line {
                        a: *p - axis * r,
                        b: *p + axis * r,
                        color: colors::CONTROL,
                        width: 2.0,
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
                        width: 1.5,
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
            path,
            model,
            mesh,
            options,
            orienters,
            static_lines: lines,
            bounds: (lo, hi),
        }
    }

    /// The bounding box the default camera frames.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        self.bounds
    }

    /// The default camera for an image of this aspect ratio.
    pub fn default_camera(&self, aspect: f64) -> Camera {
        let (lo, hi) = self.bounds;
        let extent = hi - lo;
        let side = if extent.z > extent.x {
            DVec3::new(1.0, 0.6, 0.35)
        } else {
            DVec3::new(0.35, 0.6, 1.0)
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
        let size = f64::from(self.model.size());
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
                        b: position + frame * axis * (size * 0.8),
                        color: colors::AXES[k],
                        width: 2.5,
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
    let raw = extent / 10.0;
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
        width: 1.0,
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
            width: 2.0,
        });
    }
    lines
}
