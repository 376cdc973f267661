//! The `world-up` frame: nose along the tangent, up as close to a fixed world axis as the
//! tangent allows (the world up made orthogonal to the tangent, Gram-Schmidt).
//!
//! Where the tangent passes through the world up (the top and bottom of a loop, a vertical
//! climb) the projected up turns over by a half turn in an instant. This frame does not
//! flip there: its sign is chosen to agree with the up before (the last point of the
//! orienter's grid, never the previous call), carried along the tangent's turn since, so an
//! object that flies a loop comes over the top inverted and rights itself on the way down,
//! as an aircraft does. A loop that leans a little, whose tangent passes near the vertical
//! but not through it, behaves the same where the projected up swings round the tangent
//! within one cell of the grid (cells of at most 0.25 rad of tangent turn): the sign keeps
//! the up on the side of the carried one instead of following the swing into a half roll.
//! A slower swing, spread over several cells, is followed as the roll it is. Within 1e-9
//! rad of the world axis, where no projection is defined, the carried up is used (a
//! fallback). Before any good sample the first up comes from
//! [`initial_up`](super::initial_up).

use glam::DVec3;

use super::{Frame, any_perpendicular};

/// The world-up frame with nose `forward`, and whether the world up had to be replaced.
/// `reference` is the up of the frame before (on the orienter's grid) carried to this
/// tangent: the projected up keeps its sign towards it (unless `first`, the start of the
/// path), and where the world up is along the tangent, `reference` is used instead.
pub(crate) fn frame(
    forward: DVec3,
    world_up: DVec3,
    reference: DVec3,
    first: bool,
) -> (Frame, bool) {
    match Frame::from_forward_up(forward, world_up) {
        Some(f) if !first && f.up.dot(reference) < 0.0 => (Frame { forward, up: -f.up }, false),
        Some(f) => (f, false),
        None => (
            Frame::from_forward_up(forward, reference).unwrap_or(Frame {
                forward,
                up: any_perpendicular(forward),
            }),
            true,
        ),
    }
}
