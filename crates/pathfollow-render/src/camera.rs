//! A perspective look-at camera, and the default one that frames a scene.

use glam::{DMat4, DVec3, DVec4};

/// A right-handed perspective camera looking from `eye` at `target`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Where the camera is, world units.
    pub eye: DVec3,
    /// The point it looks at.
    pub target: DVec3,
    /// Which way is up on screen.
    pub up: DVec3,
    /// Vertical field of view, radians.
    pub fov_y: f64,
}

impl Camera {
    /// A camera that sees the whole bounding box `[lo, hi]` from direction `from` (pointing
    /// from the box centre towards the eye) at aspect `width/height`: as close as it can be
    /// with all eight corners inside the picture and a margin of 5%.
    #[must_use]
    pub fn framing(lo: DVec3, hi: DVec3, from: DVec3, aspect: f64) -> Camera {
        let centre = 0.5 * (lo + hi);
        let fov_y = 40f64.to_radians();
        let tan_v = (0.5 * fov_y).tan() * 0.95;
        let tan_h = tan_v * aspect;
        let dir = from
            .try_normalize()
            .unwrap_or(DVec3::new(1.0, 0.7, 1.2).normalize());
        let up = if dir.cross(DVec3::Y).length() < 1e-6 {
            DVec3::Z
        } else {
            DVec3::Y
        };
        // camera axes: right, up on screen, towards the eye
        let right = up.cross(dir).normalize();
        let screen_up = dir.cross(right);
        let mut distance: f64 = 1e-9;
        for i in 0..8 {
            let corner = DVec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            ) - centre;
            let (x, y, z) = (corner.dot(right), corner.dot(screen_up), corner.dot(dir));
            // at distance d the corner is d - z in front of the eye
            distance = distance.max(z + x.abs() / tan_h).max(z + y.abs() / tan_v);
        }
        let radius = (0.5 * (hi - lo).length()).max(1e-9);
        Camera {
            eye: centre + dir * distance.max(radius * 0.2),
            target: centre,
            up,
            fov_y,
        }
    }

    /// Near and far planes that hold a scene of this radius around the target.
    fn depth_range(&self) -> (f64, f64) {
        let d = (self.eye - self.target).length();
        ((d * 0.01).max(1e-6), d * 4.0 + 1.0)
    }

    /// World to clip space (wgpu's depth range 0..1), as `f64`.
    #[must_use]
    pub fn view_projection(&self, aspect: f64) -> DMat4 {
        let (near, far) = self.depth_range();
        DMat4::perspective_rh(self.fov_y, aspect, near, far)
            * DMat4::look_at_rh(self.eye, self.target, self.up)
    }

    /// Where a world point lands in an image of `width x height` pixels (x right, y down,
    /// pixel centres at half-integers), or `None` behind the camera.
    #[must_use]
    pub fn project(&self, p: DVec3, width: u32, height: u32) -> Option<(f64, f64)> {
        let clip =
            self.view_projection(width as f64 / height as f64) * DVec4::new(p.x, p.y, p.z, 1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some((
            (ndc.x * 0.5 + 0.5) * width as f64,
            (0.5 - ndc.y * 0.5) * height as f64,
        ))
    }

    /// The ray through pixel `(x, y)` of an image of `width x height` pixels (the inverse
    /// of [`project`](Self::project)): from the eye, a unit direction into the scene.
    #[must_use]
    pub fn ray(&self, x: f64, y: f64, width: u32, height: u32) -> (DVec3, DVec3) {
        let inverse = self.view_projection(width as f64 / height as f64).inverse();
        let ndc = (2.0 * x / width as f64 - 1.0, 1.0 - 2.0 * y / height as f64);
        let at = |z: f64| inverse.project_point3(DVec3::new(ndc.0, ndc.1, z));
        let direction = (at(1.0) - at(0.0))
            .try_normalize()
            .unwrap_or((self.target - self.eye).normalize_or(DVec3::NEG_Z));
        (self.eye, direction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_through_a_projected_point_passes_through_it() {
        let c = Camera {
            eye: DVec3::new(3.0, 4.0, 12.0),
            target: DVec3::new(1.0, 0.0, 0.0),
            up: DVec3::Y,
            fov_y: 40f64.to_radians(),
        };
        let p = DVec3::new(2.0, -1.0, 0.5);
        let (x, y) = c.project(p, 640, 360).unwrap();
        let (o, d) = c.ray(x, y, 640, 360);
        let along = (p - o).dot(d);
        assert!((o + d * along).distance(p) < 1e-9);
        assert!((d.length() - 1.0).abs() < 1e-12);
    }
}
