//! Method B of the assignment (1.6, equations 1.7 to 1.9): the frame of the curve's own
//! derivatives, as a direction cosine matrix.
//!
//! ```text
//! w = p'            (tangent: the nose)
//! u = p' × p''      (the text's "normal", the Frenet binormal: the up)
//! v = w × u         (the text's "binormal")
//! ```
//!
//! The assignment's `R = [w u v]` maps its model's x, y, z to `w, u, v`; our canonical model
//! has its nose on `+Z` and up on `+Y`, so the axes are reordered: `+Z -> w`, `+Y -> u` and
//! `+X -> u × w = -v` (a proper rotation).
//!
//! `u` has no direction where `p' × p''` vanishes: straight pieces (four collinear control
//! points) and inflections. There the up vector before is carried over, made normal to the
//! new tangent, and the sample counts as a fallback; before any good sample the first
//! well-defined binormal further along the path is used, and on a path with none at all the
//! world up. The frame is never NaN. "Before" means on the [`Orienter`](super::Orienter)'s
//! grid, never the previous call, so the frame at `u` does not depend on what was asked
//! before.

use std::sync::Arc;

use glam::DVec3;

use super::grid::{Grid, Knot, Rule, Step};
use super::propagation::{Prepared, Table};
use super::{Frame, Near, Setup, any_perpendicular};
use crate::path::Path;

/// `|p' × p''|` at or below this fraction of `|p'| · max(|p'|, |p''|)` has no usable
/// direction: the angle between `p'` and `p''` is below 1e-9 rad, or the radius of
/// curvature is above 1e9 times the parameter speed.
pub const DEGENERATE_BINORMAL: f64 = 1e-9;

/// The unit binormal `p' × p''` at `u`, or `None` where it is degenerate.
#[must_use]
pub fn binormal(path: &Path, u: f64) -> Option<DVec3> {
    let p = path.eval(u);
    binormal_of(path, p.d1, p.d2)
}

/// [`binormal`] from `p'` and `p''` at a point.
#[inline]
fn binormal_of(path: &Path, d1: DVec3, d2: DVec3) -> Option<DVec3> {
    let k = path.curve().direction_scale();
    let (d1, d2) = (d1 * k, d2 * k);
    let b = d1.cross(d2);
    let len = b.length();
    let d1_len = d1.length();
    (len > DEGENERATE_BINORMAL * d1_len * d1_len.max(d2.length()) && len > 0.0).then(|| b / len)
}

/// The first well-defined binormal along the path, searched at
/// [`PROBES_PER_SEGMENT`](crate::numerics::PROBES_PER_SEGMENT) a segment.
pub(crate) fn first_binormal(path: &Path) -> Option<DVec3> {
    let steps = path.curve().segment_count() * crate::numerics::PROBES_PER_SEGMENT;
    (0..=steps).find_map(|i| binormal(path, path.u_max() * i as f64 / steps as f64))
}

/// Method B as a [`Rule`] of the grid: up along the binormal, else the knot's up carried
/// over.
#[derive(Debug, Clone, Copy)]
struct Binormal;

/// The Frenet frame's [`Rule::Sample`]: the unit tangent and the binormal, from one
/// evaluation of the curve.
#[derive(Debug, Clone, Copy)]
struct Derivatives {
    tangent: Option<DVec3>,
    binormal: Option<DVec3>,
}

impl Rule for Binormal {
    const REFINES_ON_TANGENT: bool = false;
    /// The Frenet frame at `u` is the curve's own wherever it is defined, so its grid
    /// carries only the quaternion's sign and, where the binormal vanishes (straight
    /// pieces, which do not turn and are never halved, and inflections), the up before.
    /// Knots a radian of frame turn apart keep neighbouring quaternions within
    /// `cos(0.5) = 0.88` of each other, far from the sign's ambiguity at 0; at a flip
    /// (a jump), halving goes on to the grid's deepest cells as for any threshold, so
    /// the same knots hold it.
    const MAX_TURN: f64 = 1.0;
    type Sample = Derivatives;

    #[inline(always)]
    fn sample(&self, path: &Path, u: f64) -> Derivatives {
        let p = path.eval(u);
        Derivatives {
            tangent: path.curve().unit_tangent_from(p.d1, u),
            binormal: binormal_of(path, p.d1, p.d2),
        }
    }

    #[inline(always)]
    fn tangent(sample: &Derivatives) -> Option<DVec3> {
        sample.tangent
    }

    /// The Frenet frame at the sample, a fallback where the binormal is undefined: the
    /// knot's up made normal to the tangent.
    #[inline(always)]
    fn step(&self, sample: &Derivatives, forward: DVec3, knot: &Knot, _: bool) -> Step {
        let (frame, fallback) = match sample
            .binormal
            .and_then(|b| Frame::from_forward_up(forward, b))
        {
            Some(frame) => (frame, false),
            None => {
                let frame = Frame::from_forward_up(forward, knot.up).unwrap_or(Frame {
                    forward,
                    up: any_perpendicular(forward),
                });
                (frame, true)
            }
        };
        Step {
            frame,
            rotation: None,
            up: frame.up,
            fallback,
        }
    }
}

/// Method B prepared on a path: the first up is the first well-defined binormal, else the
/// world up.
pub(super) fn prepare(setup: &Setup<'_>) -> Arc<dyn Prepared> {
    let first_up = first_binormal(setup.path).unwrap_or(setup.world_up);
    let grid = Grid::new(setup.path, Binormal, first_up);
    Arc::new(Table::new(setup.path, grid, setup.first_stretch_shift))
}

/// The first up vector for methods that start from the world up: `world_up` made normal to
/// the tangent at `u = 0`; where it is along that tangent, the first well-defined Frenet up
/// of the path; failing that (a straight path along the world up) any perpendicular.
pub(super) fn initial_up(path: &Path, world_up: DVec3) -> DVec3 {
    let forward = path.curve().unit_tangent(0.0).unwrap_or(DVec3::Z);
    if let Some(f) = Frame::from_forward_up(forward, world_up) {
        return f.up;
    }
    first_binormal(path)
        .and_then(|b| Frame::from_forward_up(forward, b))
        .map_or_else(|| any_perpendicular(forward), |f| f.up)
}

/// frenet's nearness to breaking: its curvature `κ = |p' × p''| / |p'|³` against the path's
/// diagonal `D`, `1 - κD/4` (a straight piece is 1, a turn of radius `D/4` or tighter 0).
pub(super) fn danger(near: &Near<'_>) -> f64 {
    let p = near.point;
    let speed = p.d1.length();
    let curvature = if speed > 0.0 {
        p.d1.cross(p.d2).length() / (speed * speed * speed)
    } else {
        0.0
    };
    1.0 - curvature * near.diagonal / 4.0
}
