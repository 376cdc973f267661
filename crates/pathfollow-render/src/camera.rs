//! A perspective look-at camera, and the default one that frames a scene.

use glam::{DMat4, DVec3, DVec4};
use pathfollow_core::shot::CameraPose;

/// The parts of a view that a framing keeps clear, as fractions of its height (`top`,
/// `bottom`: a view's label, a colour bar) and of its width (`side`, each side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margins {
    /// Clear at the top, a fraction of the height.
    pub top: f64,
    /// Clear at the bottom, a fraction of the height.
    pub bottom: f64,
    /// Clear at the left and at the right, a fraction of the width.
    pub side: f64,
}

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

    /// A camera that frames `points` (each grown by `reach` in every direction, for the
    /// model that rides along them) seen from direction `from` at aspect `width/height`,
    /// as large as the picture allows but for `margins`: the points' picture fills the
    /// part of the view the margins leave, in the direction where it is longest relative
    /// to that part, and is centred in it. Tighter than [`Camera::framing`] of their
    /// bounding box, whose corners lie well outside a curve. Solved by a few rounds of
    /// projecting the points, moving the target to centre their picture and the eye to
    /// scale it, then backing off until every point is inside. A picture of no points
    /// frames the origin.
    #[must_use]
    pub fn framing_points(
        points: &[DVec3],
        reach: f64,
        from: DVec3,
        aspect: f64,
        margins: Margins,
    ) -> Camera {
        let (lo, hi) = points.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        if !(lo.is_finite() && hi.is_finite()) {
            return Camera::framing(DVec3::splat(-1.0), DVec3::ONE, from, aspect);
        }
        let mut camera = Camera::framing(lo - reach, hi + reach, from, aspect);
        let dir = (camera.eye - camera.target).normalize();
        let tan_v = (0.5 * camera.fov_y).tan();
        let tan_h = tan_v * aspect;
        // the window the points go in, in normalized device coordinates
        let (x0, x1) = (-1.0 + 2.0 * margins.side, 1.0 - 2.0 * margins.side);
        let (y0, y1) = (-1.0 + 2.0 * margins.bottom, 1.0 - 2.0 * margins.top);
        let (cx, cy, hx, hy) = (
            0.5 * (x0 + x1),
            0.5 * (y0 + y1),
            0.5 * (x1 - x0),
            0.5 * (y1 - y0),
        );
        let right = camera.up.cross(dir).normalize();
        let screen_up = dir.cross(right);
        // the points' picture: its box in normalized coordinates (grown by the reach)
        let picture = |c: &Camera| {
            let (mut ax, mut ay) = (
                (f64::INFINITY, f64::NEG_INFINITY),
                (f64::INFINITY, f64::NEG_INFINITY),
            );
            let distance = (c.eye - c.target).length();
            for p in points {
                let rel = *p - c.target;
                let depth = distance - rel.dot(dir);
                if depth <= reach {
                    return None; // behind or at the eye
                }
                let (x, y) = (
                    rel.dot(right) / (depth * tan_h),
                    rel.dot(screen_up) / (depth * tan_v),
                );
                let (rx, ry) = (reach / (depth * tan_h), reach / (depth * tan_v));
                ax = (ax.0.min(x - rx), ax.1.max(x + rx));
                ay = (ay.0.min(y - ry), ay.1.max(y + ry));
            }
            Some((ax, ay))
        };
        for _ in 0..6 {
            let Some((ax, ay)) = picture(&camera) else {
                break;
            };
            let distance = (camera.eye - camera.target).length();
            // centre the picture in the window, then scale it to fill it
            let shift = right * ((0.5 * (ax.0 + ax.1) - cx) * distance * tan_h)
                + screen_up * ((0.5 * (ay.0 + ay.1) - cy) * distance * tan_v);
            let fill = (0.5 * (ax.1 - ax.0) / hx).max(0.5 * (ay.1 - ay.0) / hy);
            camera.target += shift;
            camera.eye = camera.target + dir * (distance * fill).max(1e-9);
        }
        // back off until every point is inside the window
        for _ in 0..64 {
            match picture(&camera) {
                Some((ax, ay))
                    if ax.0 >= x0 - 1e-9
                        && ax.1 <= x1 + 1e-9
                        && ay.0 >= y0 - 1e-9
                        && ay.1 <= y1 + 1e-9 =>
                {
                    break;
                }
                _ => {
                    let back = (camera.eye - camera.target) * 1.02;
                    camera.eye = camera.target + back;
                }
            }
        }
        camera
    }

    /// The camera of a [`CameraPose`] (a rig's: the chase, the seat, a camera on a second
    /// path, a fixed one) with a vertical field of view of `fov_y` radians, for a scene that
    /// lies within `reach` of its eye: the target a quarter of it ahead, so that the far
    /// plane is past the scene and the near one at
    /// `reach / 400`, close enough for a camera that rides on the object.
    #[must_use]
    pub fn of_pose(pose: &CameraPose, fov_y: f64, reach: f64) -> Camera {
        Camera {
            eye: pose.eye,
            target: pose.eye + pose.forward() * (0.25 * reach).max(1e-9),
            up: pose.up(),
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
