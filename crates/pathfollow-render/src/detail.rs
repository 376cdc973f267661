//! Level of detail for big models: a model of many more triangles than the pixels it
//! covers is drawn simplified ([`Clustering`]), so that a frame's cost follows the picture,
//! not the model. At the model's nearest point to the camera, the level drawn is the
//! coarsest (cube counts a power of two) of
//!
//! - any level whose cubes are at most [`CUBE_PX`] across on screen: every vertex moves at
//!   most √3 times that, so the picture stays within about a pixel of the whole mesh's;
//! - a smooth level, whose cubes are at most [`SMOOTH_CUBE_PX`] across, whose merged
//!   normals spread by at most [`SMOOTH_NORMAL_SPREAD_DEGREES`] and colours by at most
//!   [`SMOOTH_COLOR_SPREAD`], and whose vertices moved off the surface by at most
//!   [`SURFACE_PX`] ([`LevelError`]): its vertices slide along a surface that is nearly
//!   flat within a cube, which moves no silhouette, and the light on it changes by what the
//!   spread of its normals allows, over a few pixels.
//!
//! A model whose vertices at one place turn their normals apart (a crease, a coarse
//! flat-shaded facet's edge: [`Clustering::least_error`]) has no smooth level, and goes
//! straight to the first kind. Levels are made on first use and kept while the model lives. Models under
//! [`DETAIL_MIN_TRIANGLES`], and a model reaching behind the camera, are drawn whole.

use std::sync::{Arc, Mutex};

use glam::{DMat4, DVec3};
use pathfollow_core::clustering::{Clustering, LevelError};
use pathfollow_core::mesh::Mesh;

use crate::camera::Camera;

/// Models of fewer triangles are always drawn whole.
pub const DETAIL_MIN_TRIANGLES: usize = 50_000;

/// The largest side of any level's cube on screen, pixels: a vertex moves at most √3 times
/// this.
pub const CUBE_PX: f64 = 0.5;

/// The largest side of a smooth level's cube on screen, pixels. The mesh shader lights
/// each fragment from the interpolated normals, so a triangle this large, on a surface
/// whose normals turn by less than [`SMOOTH_NORMAL_SPREAD_DEGREES`] within a cube, shades
/// as the smaller ones it stands for would.
pub const SMOOTH_CUBE_PX: f64 = 8.0;

/// The farthest a smooth level's vertex may have moved off the surface on screen, pixels.
pub const SURFACE_PX: f64 = 0.5;

/// The largest angle, degrees, between a vertex's normal and its merged vertex's in a
/// smooth level: the light on a surface turned by 10 degrees changes by at most
/// `sin 10° ≈ 0.17` of its diffuse part.
pub const SMOOTH_NORMAL_SPREAD_DEGREES: f32 = 10.0;

/// The largest difference in a colour component (linear, `0..=1`) between a vertex and its
/// merged vertex in a smooth level: one step of an 8-bit colour.
pub const SMOOTH_COLOR_SPREAD: f32 = 1.0 / 255.0;

/// The coarsest level, cubes along the model's largest extent.
const MIN_CUBES: u32 = 16;

/// A model and its simplified levels.
pub(crate) struct ModelDetail {
    clustering: Clustering,
    /// The whole mesh's bounding box.
    bounds: (DVec3, DVec3),
    /// The levels made so far.
    levels: Mutex<Vec<Kept>>,
}

/// A level made: its cubes along the largest extent, the mesh to draw and what it changed
/// (`None`: the whole mesh, where clustering would not halve its triangles).
struct Kept {
    cubes: u32,
    mesh: Arc<Mesh>,
    error: Option<LevelError>,
}

impl Kept {
    /// Whether the level may be drawn as a smooth one where a model unit is
    /// `pixels_per_unit` pixels across.
    fn smooth_enough(&self, pixels_per_unit: f64) -> bool {
        self.error.is_none_or(|e| {
            spreads_smooth(&e) && f64::from(e.off_surface) * pixels_per_unit <= SURFACE_PX
        })
    }
}

/// Whether a level's normals and colours spread little enough for a smooth level.
fn spreads_smooth(e: &LevelError) -> bool {
    e.normal_spread <= SMOOTH_NORMAL_SPREAD_DEGREES.to_radians()
        && e.color_spread <= SMOOTH_COLOR_SPREAD
}

impl ModelDetail {
    pub(crate) fn new(full: Arc<Mesh>) -> ModelDetail {
        let (lo, hi) = full.bounding_box();
        ModelDetail {
            bounds: (lo.as_dvec3(), hi.as_dvec3()),
            clustering: Clustering::new(full),
            levels: Mutex::new(Vec::new()),
        }
    }

    /// The whole mesh.
    pub(crate) fn full(&self) -> &Arc<Mesh> {
        self.clustering.mesh()
    }

    /// The mesh to draw placed by `transform` (model to world) as `camera` sees it in a
    /// picture `height` pixels high.
    pub(crate) fn for_view(&self, camera: &Camera, height: u32, transform: &DMat4) -> Arc<Mesh> {
        let full = self.full();
        let Some(pixels_per_unit) = self.pixels_per_unit(camera, height, transform) else {
            return full.clone();
        };
        let extent_px = (self.bounds.1 - self.bounds.0).max_element() * pixels_per_unit;
        let Some(fine) = cubes_at_most(extent_px, CUBE_PX) else {
            return full.clone();
        };
        let Ok(mut levels) = self.levels.lock() else {
            return full.clone();
        };
        // a crease or a flat-shaded facet's edge spreads every level's normals: no level
        // of such a model is smooth, and none is made to find that out
        let mut cubes = if spreads_smooth(&self.clustering.least_error()) {
            cubes_at_most(extent_px, SMOOTH_CUBE_PX).unwrap_or(fine)
        } else {
            fine
        };
        while cubes < fine {
            let level = self.level(&mut levels, cubes);
            if level.smooth_enough(pixels_per_unit) {
                return level.mesh.clone();
            }
            cubes *= 2;
        }
        self.level(&mut levels, fine).mesh.clone()
    }

    /// The level of `cubes`, made now if it was not.
    fn level<'a>(&self, levels: &'a mut Vec<Kept>, cubes: u32) -> &'a Kept {
        if let Some(at) = levels.iter().position(|k| k.cubes == cubes) {
            return &levels[at];
        }
        let full = self.full();
        let level = self.clustering.level(cubes);
        // a level that keeps most of the triangles is not worth its own buffers
        let kept = if level.mesh.triangle_count() * 2 > full.triangle_count() {
            Kept {
                cubes,
                mesh: full.clone(),
                error: None,
            }
        } else {
            Kept {
                cubes,
                mesh: Arc::new(level.mesh),
                error: Some(level.error),
            }
        };
        levels.push(kept);
        levels.last().expect("just pushed")
    }

    /// Pixels a model unit is across at the model's nearest point to the camera; `None`
    /// where the whole mesh is drawn (a small model, or one reaching behind the camera).
    fn pixels_per_unit(&self, camera: &Camera, height: u32, transform: &DMat4) -> Option<f64> {
        if self.full().triangle_count() < DETAIL_MIN_TRIANGLES {
            return None;
        }
        let (lo, hi) = self.bounds;
        let centre = transform.transform_point3(0.5 * (lo + hi));
        let radius = 0.5 * (hi - lo).length();
        let forward = (camera.target - camera.eye).normalize_or(DVec3::NEG_Z);
        let nearest = (centre - camera.eye).dot(forward) - radius;
        if !nearest.is_finite() || nearest <= 0.0 {
            return None;
        }
        Some(f64::from(height) / (2.0 * (0.5 * camera.fov_y).tan() * nearest))
    }
}

/// The fewest cubes along an extent of `extent_px` pixels that keep each at most
/// `cube_px` across (a power of two, at least [`MIN_CUBES`]); `None` past `2^20`.
fn cubes_at_most(extent_px: f64, cube_px: f64) -> Option<u32> {
    let cubes = (extent_px / cube_px).ceil().max(f64::from(MIN_CUBES));
    (cubes < f64::from(1u32 << 20)).then(|| (cubes as u32).next_power_of_two())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// A box of side 2 about the origin, each face `n x n` quads with its own normals, so
    /// the box's edges are creases.
    fn tiled_box(n: u32) -> Mesh {
        let mut mesh = Mesh::default();
        for axis in 0..3 {
            for sign in [1.0f32, -1.0] {
                let normal =
                    Vec3::from_array(std::array::from_fn(|k| if k == axis { sign } else { 0.0 }));
                let (u, v) = (
                    Vec3::from_array(std::array::from_fn(|k| f32::from(k == (axis + 1) % 3))),
                    Vec3::from_array(std::array::from_fn(|k| f32::from(k == (axis + 2) % 3))),
                );
                let base = mesh.positions.len() as u32;
                for i in 0..=n {
                    for j in 0..=n {
                        let (a, b) = (
                            2.0 * i as f32 / n as f32 - 1.0,
                            2.0 * j as f32 / n as f32 - 1.0,
                        );
                        mesh.positions.push(normal + a * u + b * v);
                        mesh.normals.push(normal);
                    }
                }
                for i in 0..n {
                    for j in 0..n {
                        let a = base + i * (n + 1) + j;
                        let (b, c, d) = (a + 1, a + n + 1, a + n + 2);
                        // counter-clockwise seen from outside: u x v is the normal for +
                        if sign > 0.0 {
                            mesh.indices.extend([a, c, d, a, d, b]);
                        } else {
                            mesh.indices.extend([a, d, c, a, b, d]);
                        }
                    }
                }
            }
        }
        mesh
    }

    /// `mesh` with three vertices of its own a triangle, each with the triangle's normal.
    fn flat_shaded(mesh: &Mesh) -> Mesh {
        let mut flat = Mesh::default();
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.positions[i as usize]);
            let n = (b - a).cross(c - a).normalize_or(Vec3::Y);
            let base = flat.positions.len() as u32;
            flat.positions.extend([a, b, c]);
            flat.normals.extend([n; 3]);
            flat.indices.extend([base, base + 1, base + 2]);
        }
        flat
    }

    #[test]
    fn a_creased_model_keeps_half_pixel_cubes_where_a_smooth_one_takes_larger() {
        let sphere = Arc::new(Mesh::uv_sphere(400));
        let tiled = Arc::new(tiled_box(100));
        assert!(tiled.triangle_count() >= DETAIL_MIN_TRIANGLES);
        let height = 300;
        // both models are 2 units across, framed from the same side
        let camera = Camera::framing(DVec3::splat(-8.0), DVec3::splat(8.0), DVec3::ONE, 1.0);
        let drawn = |mesh: &Arc<Mesh>| {
            ModelDetail::new(mesh.clone()).for_view(&camera, height, &DMat4::IDENTITY)
        };
        let detail = ModelDetail::new(sphere.clone());
        let ppu = detail
            .pixels_per_unit(&camera, height, &DMat4::IDENTITY)
            .expect("seen");
        let fine = cubes_at_most(2.0 * ppu, CUBE_PX).expect("measurable");
        assert!(fine >= 64, "{fine} cubes");
        // the box's edges merge normals at right angles: the level of half-pixel cubes
        let half_pixel = Clustering::new(tiled.clone()).level(fine).mesh;
        let boxed = ModelDetail::new(tiled.clone());
        let shown = boxed.for_view(&camera, height, &DMat4::IDENTITY);
        assert_eq!(shown.indices, half_pixel.indices);
        // and no coarser level was made to find that out
        let made: Vec<u32> = boxed
            .levels
            .lock()
            .expect("levels")
            .iter()
            .map(|k| k.cubes)
            .collect();
        assert_eq!(made, [fine]);
        // the sphere's normals turn little within a cube: larger cubes, fewer triangles,
        // and the surface still within half a pixel
        let smooth = drawn(&sphere);
        let sphere_half_pixel = Clustering::new(sphere.clone()).level(fine).mesh;
        assert!(
            smooth.triangle_count() * 4 <= sphere_half_pixel.triangle_count(),
            "{} against {}",
            smooth.triangle_count(),
            sphere_half_pixel.triangle_count()
        );
        // flat-shaded (as STL files are: three vertices and the facet's normal a
        // triangle), the facets of a fine sphere meet at small angles: smooth too
        let flat = Arc::new(flat_shaded(&sphere));
        let flat_drawn = drawn(&flat);
        assert!(
            flat_drawn.triangle_count() * 4 <= sphere_half_pixel.triangle_count(),
            "{} against {}",
            flat_drawn.triangle_count(),
            sphere_half_pixel.triangle_count()
        );
        let off_px = smooth
            .positions
            .iter()
            .map(|p| f64::from((p.length() - 1.0).abs()) * ppu)
            .fold(0.0, f64::max);
        assert!(off_px <= SURFACE_PX, "{off_px} px off the sphere");
    }
}
