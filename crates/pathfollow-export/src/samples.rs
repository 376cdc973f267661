//! Samples along the path as rows of numbers: what `pathfollow sample` writes as CSV (and
//! JSON), and the web page offers as a download. Numbers are in their shortest round-trip
//! form.

use std::fmt::Write as _;

use pathfollow_core::axes::ModelAxes;
use pathfollow_core::{Orienter, Path, SegmentParam};

/// The CSV header, also the JSON field names: `segment` (1-based), `t` in `[0, 1]`,
/// `u = segment - 1 + t`, `s` the arc length from the start, `(x, y, z) = p`,
/// `(dx, dy, dz) = p'` and `(ddx, ddy, ddz) = p''` with respect to `t`, and `q` the rotation
/// `(x, y, z, w)` that takes the model's own coordinates to the world.
pub const COLUMNS: [&str; 17] = [
    "segment", "t", "u", "s", "x", "y", "z", "dx", "dy", "dz", "ddx", "ddy", "ddz", "qx", "qy",
    "qz", "qw",
];

/// One sample: where, and the 14 numbers after `segment, t, u` (see [`COLUMNS`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Segment and local parameter.
    pub at: SegmentParam,
    /// Global parameter.
    pub u: f64,
    /// `s, x, y, z, dx, dy, dz, ddx, ddy, ddz, qx, qy, qz, qw`.
    pub values: [f64; 14],
}

/// The sample at `(at, u)` on `path`, oriented by `orienter` with the model's `axes`.
#[must_use]
pub fn sample(
    path: &Path,
    orienter: &Orienter,
    axes: &ModelAxes,
    at: SegmentParam,
    u: f64,
) -> Sample {
    let p = path.curve().eval_segment(at.segment, at.t);
    let q = orienter.at(u).rotation * axes.to_canonical();
    Sample {
        at,
        u,
        values: [
            path.length_at(u),
            p.position.x,
            p.position.y,
            p.position.z,
            p.d1.x,
            p.d1.y,
            p.d1.z,
            p.d2.x,
            p.d2.y,
            p.d2.z,
            q.x,
            q.y,
            q.z,
            q.w,
        ],
    }
}

/// `(segment, t)` at `t = k/n`, `k = 0..n`, in every segment, then `t = 1` of the last:
/// exact local parameters (`--per-segment`).
#[must_use]
pub fn per_segment_params(path: &Path, n: usize) -> Vec<(SegmentParam, f64)> {
    let curve = path.curve();
    let mut v = Vec::with_capacity(curve.segment_count() * n + 1);
    for segment in 1..=curve.segment_count() {
        for k in 0..n {
            let at = SegmentParam {
                segment,
                t: k as f64 / n as f64,
            };
            v.push((at, curve.global_u(at)));
        }
    }
    let last = SegmentParam {
        segment: curve.segment_count(),
        t: 1.0,
    };
    v.push((last, curve.u_max()));
    v
}

/// Appends `sample` as one CSV row, with its line end.
pub fn csv_row(line: &mut String, sample: &Sample) {
    let _ = write!(line, "{},", sample.at.segment);
    write_number(line, sample.at.t);
    line.push(',');
    write_number(line, sample.u);
    for v in &sample.values {
        line.push(',');
        write_number(line, *v);
    }
    line.push('\n');
}

/// The whole CSV (header and rows) of `samples`.
#[must_use]
pub fn csv(samples: impl IntoIterator<Item = Sample>) -> String {
    let mut out = COLUMNS.join(",");
    out.push('\n');
    for s in samples {
        csv_row(&mut out, &s);
    }
    out
}

/// A number in its shortest round-trip form: plain for ordinary magnitudes, exponent form
/// for very large and very small ones; `-0` is written `0`.
///
/// # Examples
///
/// ```
/// use pathfollow_export::samples::number;
///
/// assert_eq!(number(0.1 + 0.2), "0.30000000000000004");
/// assert_eq!(number(-0.0), "0");
/// assert_eq!(number(1e-300), "1e-300");
/// ```
#[must_use]
pub fn number(v: f64) -> String {
    let mut s = String::new();
    write_number(&mut s, v);
    s
}

/// Appends [`number`]`(v)` to `out`, without a `String` of its own (rows of many numbers
/// are written this way).
pub fn write_number(out: &mut String, v: f64) {
    if v == 0.0 {
        out.push('0');
    } else if (1e-5..1e16).contains(&v.abs()) {
        let _ = write!(out, "{v}");
    } else {
        let _ = write!(out, "{v:e}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for v in [
            1.0 / 3.0,
            5.0,
            -2.5e-7,
            1e300,
            123456789.123,
            0.1 + 0.2,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(number(v).parse::<f64>().unwrap(), v, "{}", number(v));
        }
        assert_eq!(number(5.0), "5");
    }
}
