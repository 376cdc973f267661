//! The viewer's orbit camera, as in common 3D tools (the cameras that ride with the object
//! are core's [`CameraRig`](pathfollow_core::shot::CameraRig)s).

use glam::DVec3;
use pathfollow_render::Camera;

/// Orbits `target` at `distance`, `yaw` about world `+Y` and `pitch` above the horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct OrbitCamera {
    /// The point looked at and orbited.
    pub target: DVec3,
    /// Radians about `+Y`.
    pub yaw: f64,
    /// Radians above the horizontal, within ±89°.
    pub pitch: f64,
    /// From the target, world units.
    pub distance: f64,
}

impl OrbitCamera {
    /// The orbit that puts the eye where `camera` has it.
    pub(super) fn from_camera(camera: &Camera) -> OrbitCamera {
        let d = camera.eye - camera.target;
        let distance = d.length().max(1e-9);
        OrbitCamera {
            target: camera.target,
            yaw: d.x.atan2(d.z),
            pitch: (d.y / distance).clamp(-1.0, 1.0).asin(),
            distance,
        }
    }

    /// The look-at camera of this orbit.
    pub(super) fn camera(&self) -> Camera {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let dir = DVec3::new(sy * cp, sp, cy * cp);
        Camera {
            eye: self.target + dir * self.distance,
            target: self.target,
            up: DVec3::Y,
            fov_y: 40f64.to_radians(),
        }
    }

    /// Left drag: turn by `dx, dy` pixels.
    pub(super) fn orbit(&mut self, dx: f64, dy: f64) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-89f64.to_radians(), 89f64.to_radians());
    }

    /// Right or middle drag: move the target in the view plane, `height` pixels tall.
    pub(super) fn pan(&mut self, dx: f64, dy: f64, height: f64) {
        let c = self.camera();
        let forward = (c.target - c.eye).normalize();
        let right = forward.cross(DVec3::Y).normalize_or(DVec3::X);
        let up = right.cross(forward);
        let per_pixel = 2.0 * self.distance * (0.5 * c.fov_y).tan() / height.max(1.0);
        self.target += (-right * dx + up * dy) * per_pixel;
    }

    /// Wheel: zoom by `steps` (positive: closer).
    pub(super) fn zoom(&mut self, steps: f64) {
        self.distance = (self.distance * (-steps * 0.0015).exp()).max(1e-6);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orbit_round_trips_a_camera() {
        let c = Camera {
            eye: DVec3::new(3.0, 4.0, 12.0),
            target: DVec3::new(1.0, 0.0, 0.0),
            up: DVec3::Y,
            fov_y: 40f64.to_radians(),
        };
        let back = OrbitCamera::from_camera(&c).camera();
        assert!(back.eye.abs_diff_eq(c.eye, 1e-9) && back.target == c.target);
    }

    #[test]
    fn zoom_and_orbit_keep_the_target() {
        let mut o = OrbitCamera {
            target: DVec3::ONE,
            yaw: 0.3,
            pitch: 0.2,
            distance: 10.0,
        };
        o.zoom(200.0);
        assert!(o.distance < 10.0);
        o.orbit(50.0, 5000.0);
        assert!(o.pitch <= 89f64.to_radians());
        assert_eq!(o.target, DVec3::ONE);
    }
}
