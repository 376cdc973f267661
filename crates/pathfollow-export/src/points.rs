//! Control-point files written: one point a line, `x y z`, or `x y z tilt` where the path
//! has a tilt channel (degrees), numbers in their shortest round-trip form
//! ([`number`](crate::samples::number)), so that reading the file back
//! (`pathfollow_io::points`) gives the same points, and so the same curve, to the last
//! bit. The viewer's saves and `pathfollow tilt` write them.

use crate::samples::write_number;

/// The text of a control-point file of `points` with their `tilts` in degrees (one per
/// point), if any.
///
/// # Examples
///
/// ```
/// use glam::DVec3;
/// use pathfollow_export::points::control_points_text;
///
/// let points = [DVec3::new(0.1, -2.0, 1e-7), DVec3::new(1.0 / 3.0, 0.0, 5.0)];
/// assert_eq!(
///     control_points_text(&points, Some(&[0.0, 12.5])),
///     "0.1 -2 1e-7 0\n0.3333333333333333 0 5 12.5\n"
/// );
/// assert_eq!(control_points_text(&points[..1], None), "0.1 -2 1e-7\n");
/// ```
#[must_use]
pub fn control_points_text(points: &[glam::DVec3], tilts: Option<&[f64]>) -> String {
    let mut text = String::with_capacity(points.len() * 48);
    for (i, p) in points.iter().enumerate() {
        for (k, v) in p
            .to_array()
            .into_iter()
            .chain(tilts.map(|t| t[i]))
            .enumerate()
        {
            if k > 0 {
                text.push(' ');
            }
            write_number(&mut text, v);
        }
        text.push('\n');
    }
    text
}
