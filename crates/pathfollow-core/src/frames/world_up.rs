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
//! [`initial_up`](super::frenet::initial_up).

use std::sync::Arc;

use glam::DVec3;

use super::axis_angle::AxisAngle;
use super::grid::{Grid, Knot, Rule, Step};
use super::propagation::{Prepared, Table};
use super::{Frame, Near, Setup, any_perpendicular};
use crate::numerics::angle_between_vectors;
use crate::path::Path;

/// The world-up frame as a [`Rule`] of the grid.
#[derive(Debug, Clone, Copy)]
pub(super) struct WorldUp {
    /// The world up axis, unit length.
    pub(super) world_up: DVec3,
}

/// The world-up frame's [`Rule::Sample`]: the unit tangent and the world up made normal
/// to it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Projected {
    tangent: Option<DVec3>,
    /// The frame with the tangent's nose and the projected world up (either sign may be
    /// the one taken); `None` where the world up is along the tangent or there is no
    /// tangent.
    frame: Option<Frame>,
}

impl Rule for WorldUp {
    const REFINES_ON_TANGENT: bool = true;
    /// A swing of the projected up within a cell of this much tangent turn is not followed
    /// (see the module's text).
    const MAX_TURN: f64 = 0.25;
    type Sample = Projected;

    #[inline(always)]
    fn sample(&self, path: &Path, u: f64) -> Projected {
        let tangent = path.curve().unit_tangent(u);
        Projected {
            tangent,
            frame: tangent.and_then(|t| Frame::from_forward_up(t, self.world_up)),
        }
    }

    #[inline(always)]
    fn tangent(sample: &Projected) -> Option<DVec3> {
        sample.tangent
    }

    /// The world up made normal to `forward`, its sign kept towards the knot's up carried
    /// along the turn of the tangent since (the shortest rotation from the knot's nose to
    /// `forward`; at the path's start, `first`, the sign is the projection's own); where
    /// the world up is along the tangent, that carried up instead (a fallback).
    #[inline(always)]
    fn step(&self, sample: &Projected, forward: DVec3, knot: &Knot, first: bool) -> Step {
        // the sample's projection where its tangent is the nose, else the knot's nose's
        let projected = match sample.tangent {
            Some(_) => sample.frame,
            None => Frame::from_forward_up(forward, self.world_up),
        };
        let carried = || {
            if first {
                knot.up
            } else {
                let (turn, _) = AxisAngle::shortest_arc(knot.rotation * DVec3::Z, forward);
                turn * knot.up
            }
        };
        let (frame, fallback) = match projected {
            Some(f) if !first && keeps_away_from(f.up, forward, knot, carried) => {
                (Frame { forward, up: -f.up }, false)
            }
            Some(f) => (f, false),
            None => (
                Frame::from_forward_up(forward, carried()).unwrap_or(Frame {
                    forward,
                    up: any_perpendicular(forward),
                }),
                true,
            ),
        };
        Step {
            frame,
            rotation: None,
            up: frame.up,
            fallback,
        }
    }
}

/// Whether the projected up `up` points away from the knot's up carried along the tangent's
/// turn to `forward` (`carried()` makes it): `up · carried() < 0`.
///
/// The carried up is the knot's up turned by the angle `θ` between the knot's nose and
/// `forward`, so it lies within `|2 sin(θ/2)| = √(2 (1 - cos θ))` of the knot's up: where
/// `(up · knot.up)²` exceeds `2 (1 - cos θ)` by a margin far above rounding, the sign of
/// `up · knot.up` is the answer, without carrying. Elsewhere (where the tangent passes near
/// the world up) the up is carried, so the answer is the carried up's, bit for bit, always.
#[inline(always)]
fn keeps_away_from(
    up: DVec3,
    forward: DVec3,
    knot: &Knot,
    carried: impl FnOnce() -> DVec3,
) -> bool {
    const MARGIN: f64 = 1e-8;
    let cos = (knot.rotation * DVec3::Z).dot(forward);
    let along = up.dot(knot.up);
    if along * along > 2.0 * (1.0 - cos) + MARGIN {
        along < 0.0
    } else {
        up.dot(carried()) < 0.0
    }
}

/// The grid of the world-up frame on a path (also what `banked` rolls).
pub(super) fn grid(setup: &Setup<'_>) -> Grid<WorldUp> {
    let rule = WorldUp {
        world_up: setup.world_up,
    };
    Grid::new(
        setup.path,
        rule,
        super::frenet::initial_up(setup.path, setup.world_up),
    )
}

/// The world-up frame prepared on a path.
pub(super) fn prepare(setup: &Setup<'_>) -> Arc<dyn Prepared> {
    Arc::new(Table::new(
        setup.path,
        grid(setup),
        setup.first_stretch_shift,
    ))
}

/// world-up's nearness to breaking: the angle `a` between the tangent and the up axis,
/// `1 - a/90°`, folded so that both poles are 1.
pub(super) fn danger(near: &Near<'_>) -> f64 {
    let a = angle_between_vectors(near.tangent, near.up_axis).to_degrees();
    1.0 - a.min(180.0 - a) / 90.0
}
