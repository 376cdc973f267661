//! The `world-up` frame: nose along the tangent, up as close to a fixed world axis as the
//! tangent allows (the world up made orthogonal to the tangent, Gram-Schmidt).
//!
//! Where the tangent passes through the world up (the top and bottom of a loop, a vertical
//! climb) the projected up turns over by a half turn in an instant. This frame does not
//! flip there: its sign is kept continuous with the previous sample's up, so an object that
//! flies a loop comes over the top inverted and rights itself on the way down, as an
//! aircraft does; and within 1e-9 rad of the world axis, where no projection is defined, the
//! last good up is carried (a fallback). Before any good sample the first up comes from
//! [`initial_up`](super::initial_up).

use glam::DVec3;

use super::{Frame, any_perpendicular};
use crate::path::Path;

#[derive(Debug, Clone)]
pub(crate) struct WorldUp {
    world_up: DVec3,
    previous_up: Option<DVec3>,
    start_up: DVec3,
}

impl WorldUp {
    pub(crate) fn new(path: &Path, world_up: DVec3) -> Self {
        Self {
            world_up,
            previous_up: None,
            start_up: super::initial_up(path, world_up),
        }
    }

    /// The frame with nose `forward`, and whether the world up had to be replaced.
    pub(crate) fn frame(&mut self, forward: DVec3) -> (Frame, bool) {
        let reference = self.previous_up.unwrap_or(self.start_up);
        let (frame, fallback) = match Frame::from_forward_up(forward, self.world_up) {
            Some(f) if f.up.dot(reference) < 0.0 && self.previous_up.is_some() => {
                (Frame { forward, up: -f.up }, false)
            }
            Some(f) => (f, false),
            None => (
                Frame::from_forward_up(forward, reference).unwrap_or(Frame {
                    forward,
                    up: any_perpendicular(forward),
                }),
                true,
            ),
        };
        self.previous_up = Some(frame.up);
        (frame, fallback)
    }
}
