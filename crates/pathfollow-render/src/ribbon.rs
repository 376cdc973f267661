//! The ribbon in the renderer: [`pathfollow_core::ribbon`]'s band at the curve's level
//! of detail for the camera ([`curve_params`](crate::lod::curve_params)), so that a long
//! path's ribbon costs what its curve does, with pieces shorter than [`MIN_HALVED_PX`] on
//! screen left whole, and its two
//! [`shades`](pathfollow_core::ribbon::shades): back faces take an instance's
//! [`back_color`](crate::drawing::MeshInstance::back_color).

use pathfollow_core::Orienter;
use pathfollow_core::mesh::Mesh;

use crate::lod::ScreenMap;

/// Pieces at most this long on screen, pixels, are not halved however their frame turns:
/// what they would show is smaller than a pixel or two.
pub const MIN_HALVED_PX: f64 = 3.0;

/// The ribbon of `orienter`'s frames at the `u` of `runs` (the curve's polylines for
/// `screen`), `half_width` world units either side of the curve.
#[must_use]
pub fn ribbon_mesh(
    orienter: &Orienter,
    runs: &[Vec<f64>],
    half_width: f64,
    screen: &ScreenMap,
) -> Mesh {
    let path = orienter.path();
    let halve = |a: f64, b: f64| match (
        screen.project(path.position(a)),
        screen.project(path.position(b)),
    ) {
        (Some(a), Some(b)) => a.distance(b) > MIN_HALVED_PX,
        _ => true,
    };
    pathfollow_core::ribbon::ribbon_mesh(orienter, runs, half_width, &halve)
}
