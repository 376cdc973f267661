//! Level of detail for big models: a model of many more triangles than the pixels it
//! covers is drawn simplified ([`Mesh::clustered`]), so that a frame's cost follows the
//! picture, not the model. The level is the coarsest whose cubes are at most
//! [`CUBE_PX`] across on screen at the model's nearest point, so the picture stays within
//! about a pixel of the whole mesh's; levels (cube counts a power of two) are made on first
//! use and kept while the model lives. Models under [`DETAIL_MIN_TRIANGLES`], and a model
//! reaching behind the camera, are drawn whole.

use std::sync::{Arc, Mutex};

use glam::{DMat4, DVec3};
use pathfollow_core::mesh::Mesh;

use crate::camera::Camera;

/// Models of fewer triangles are always drawn whole.
pub const DETAIL_MIN_TRIANGLES: usize = 50_000;

/// The largest side of a level's cube on screen, pixels: a vertex moves at most √3 times
/// this.
pub const CUBE_PX: f64 = 0.5;

/// The coarsest level, cubes along the model's largest extent.
const MIN_CUBES: u32 = 16;

/// A model and its simplified levels.
pub(crate) struct ModelDetail {
    full: Arc<Mesh>,
    /// The whole mesh's bounding box.
    bounds: (DVec3, DVec3),
    /// The levels made so far: cubes along the largest extent, and the mesh (the full one
    /// where clustering would not halve its triangles).
    levels: Mutex<Vec<(u32, Arc<Mesh>)>>,
}

impl ModelDetail {
    pub(crate) fn new(full: Arc<Mesh>) -> ModelDetail {
        let (lo, hi) = full.bounding_box();
        ModelDetail {
            bounds: (lo.as_dvec3(), hi.as_dvec3()),
            full,
            levels: Mutex::new(Vec::new()),
        }
    }

    /// The whole mesh.
    pub(crate) fn full(&self) -> &Arc<Mesh> {
        &self.full
    }

    /// The mesh to draw placed by `transform` (model to world) as `camera` sees it in a
    /// picture `height` pixels high.
    pub(crate) fn for_view(&self, camera: &Camera, height: u32, transform: &DMat4) -> Arc<Mesh> {
        let Some(cubes) = self.cubes_needed(camera, height, transform) else {
            return self.full.clone();
        };
        let Ok(mut levels) = self.levels.lock() else {
            return self.full.clone();
        };
        if let Some((_, mesh)) = levels.iter().find(|(c, _)| *c == cubes) {
            return mesh.clone();
        }
        let clustered = self.full.clustered(cubes);
        // a level that keeps most of the triangles is not worth its own buffers
        let mesh = if clustered.triangle_count() * 2 > self.full.triangle_count() {
            self.full.clone()
        } else {
            Arc::new(clustered)
        };
        levels.push((cubes, mesh.clone()));
        mesh
    }

    /// The cubes along the model's largest extent that keep each at most [`CUBE_PX`] on
    /// screen (a power of two); `None` where the whole mesh is drawn.
    fn cubes_needed(&self, camera: &Camera, height: u32, transform: &DMat4) -> Option<u32> {
        if self.full.triangle_count() < DETAIL_MIN_TRIANGLES {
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
        let pixels_per_unit = f64::from(height) / (2.0 * (0.5 * camera.fov_y).tan() * nearest);
        let extent_px = (hi - lo).max_element() * pixels_per_unit;
        let cubes = (extent_px / CUBE_PX).ceil().max(f64::from(MIN_CUBES));
        (cubes < f64::from(1u32 << 20)).then(|| (cubes as u32).next_power_of_two())
    }
}
