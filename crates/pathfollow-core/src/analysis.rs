//! Where a path is degenerate: places where the tangent vanishes (repeated control points
//! make cusps) and where the Frenet frame has no direction (`p' × p''` vanishes on straight
//! pieces and at inflections).

use glam::DVec3;

use crate::frames::frenet_binormal;
use crate::path::Path;

/// Samples a segment used to find where the Frenet frame is undefined.
pub const FRENET_PROBES_PER_SEGMENT: usize = crate::numerics::PROBES_PER_SEGMENT;

/// Parameters where `p'(u) = 0`, found exactly: per segment, the roots in `[0, 1]` of each
/// coordinate's quadratic `p'`, kept where the whole vector vanishes (to `1e-9` of the
/// segment's size). A segment whose four control points coincide is reported by its start
/// and end.
pub fn zero_tangent_params(path: &Path) -> Vec<f64> {
    let curve = path.curve();
    let k = curve.direction_scale();
    let mut out: Vec<f64> = Vec::new();
    for segment in 1..=curve.segment_count() {
        let r = curve.segment_control_points(segment).map(|p| p * k);
        let size = r.iter().map(|p| (*p - r[0]).length()).fold(0.0, f64::max);
        let start = segment as f64 - 1.0;
        if size == 0.0 {
            out.extend([start, start + 1.0]);
            continue;
        }
        // p'(t) = a t^2 + b t + c per coordinate (from the derivative of the matrix form)
        let a = (-r[0] + 3.0 * r[1] - 3.0 * r[2] + r[3]) * 0.5;
        let b = r[0] - 2.0 * r[1] + r[2];
        let c = (r[2] - r[0]) * 0.5;
        let d1 = |t: f64| (a * t + b) * t + c;
        for axis in 0..3 {
            for t in quadratic_roots_unit(a[axis], b[axis], c[axis]) {
                if d1(t).length() <= 1e-9 * size {
                    out.push(start + t);
                }
            }
        }
    }
    out.sort_by(f64::total_cmp);
    out.dedup_by(|x, y| (*x - *y).abs() < 1e-7);
    out
}

fn quadratic_roots_unit(a: f64, b: f64, c: f64) -> Vec<f64> {
    crate::numerics::quadratic_roots(a, b, c)
        .into_iter()
        .filter(|t| (-1e-12..=1.0 + 1e-12).contains(t))
        .map(|t| t.clamp(0.0, 1.0))
        .collect()
}

/// Ranges `[from, to]` of `u` (sampled at [`FRENET_PROBES_PER_SEGMENT`] a segment) where the
/// Frenet binormal is undefined; an isolated sample gives `from == to`.
#[must_use]
pub fn frenet_undefined_ranges(path: &Path) -> Vec<(f64, f64)> {
    let n = path.curve().segment_count() * FRENET_PROBES_PER_SEGMENT;
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<(f64, f64)> = None;
    for i in 0..=n {
        let u = path.u_max() * i as f64 / n as f64;
        if frenet_binormal(path, u).is_none() {
            open = Some(open.map_or((u, u), |(a, _)| (a, u)));
        } else if let Some(r) = open.take() {
            out.push(r);
        }
    }
    out.extend(open);
    out
}

/// The smallest `|p' × p''|` over the Frenet probes (in the path's units squared per unit
/// parameter cubed) and where: how close the Frenet frame comes to being undefined.
#[must_use]
pub fn weakest_binormal(path: &Path) -> (f64, f64) {
    let curve = path.curve();
    let n = curve.segment_count() * FRENET_PROBES_PER_SEGMENT;
    let k = curve.direction_scale();
    (0..=n)
        .map(|i| {
            let u = path.u_max() * i as f64 / n as f64;
            let p = curve.eval(u);
            ((p.d1 * k).cross(p.d2 * k).length() / (k * k), u)
        })
        .fold(
            (f64::INFINITY, 0.0),
            |best, x| if x.0 < best.0 { x } else { best },
        )
}

/// The bounding box of the control points.
#[must_use]
pub fn control_bounding_box(points: &[DVec3]) -> (DVec3, DVec3) {
    points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// Samples a segment of [`principal_axes`], and at most this many in all.
const PRINCIPAL_SAMPLES_PER_SEGMENT: usize = 16;
const PRINCIPAL_MAX_SAMPLES: usize = 1 << 16;

/// The principal axes of the curve: the eigenvectors of the covariance of points spread
/// evenly in `u` along it, with their variances (squared path units), largest first. The
/// first axis is the direction the path extends most along; the last is the normal of the
/// plane that fits it best (the plane's normal for a planar path).
///
/// # Examples
///
/// ```
/// use pathfollow_core::{Path, analysis::principal_axes, builtin};
///
/// // the assignment's spiral climbs along +Z
/// let [(_, axis), _, _] = principal_axes(&Path::new(builtin::spiral()));
/// assert!(axis.z.abs() > 0.9);
/// ```
#[must_use]
pub fn principal_axes(path: &Path) -> [(f64, DVec3); 3] {
    let n = (path.curve().segment_count() * PRINCIPAL_SAMPLES_PER_SEGMENT)
        .clamp(2, PRINCIPAL_MAX_SAMPLES);
    let points: Vec<DVec3> = (0..=n)
        .map(|i| path.position(path.u_max() * i as f64 / n as f64))
        .collect();
    let mean = points.iter().copied().sum::<DVec3>() / points.len() as f64;
    let mut cov = glam::DMat3::ZERO;
    for p in &points {
        let d = *p - mean;
        cov += glam::DMat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    crate::numerics::symmetric_eigen(cov * (1.0 / points.len() as f64))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::UniformCubicBSpline;

    #[test]
    fn finds_the_cusp_of_three_equal_points() {
        // r1 = r2 = r3 = q. Worked by hand from the matrix form: segment 1 has
        // p'(t) = (1-t)^2/2 (q - r0), zero at t = 1, and segment 2 has p'(t) = t^2/2 (r4 - q),
        // zero at t = 0: one cusp at u = 1.
        let q = DVec3::new(1.0, 1.0, 0.0);
        let pts = vec![DVec3::ZERO, q, q, q, DVec3::new(3.0, 0.0, 1.0)];
        let path = Path::new(UniformCubicBSpline::new(pts, false).unwrap());
        let zeros = zero_tangent_params(&path);
        assert_eq!(zeros.len(), 1, "{zeros:?}");
        assert!((zeros[0] - 1.0).abs() < 1e-9, "{zeros:?}");
        assert!(path.curve().derivative(zeros[0]).length() < 1e-12);
    }

    #[test]
    fn spiral_has_no_degenerate_places() {
        let path = Path::new(crate::builtin::spiral());
        assert!(zero_tangent_params(&path).is_empty());
        assert!(frenet_undefined_ranges(&path).is_empty());
        assert!(weakest_binormal(&path).0 > 1.0);
    }

    #[test]
    fn straight_pieces_have_no_frenet_frame() {
        let pts: Vec<_> = (0..6).map(|k| DVec3::new(k as f64, 0.0, 0.0)).collect();
        let path = Path::new(UniformCubicBSpline::new(pts, false).unwrap());
        assert_eq!(frenet_undefined_ranges(&path), vec![(0.0, 3.0)]);
    }
}
