//! Samples along the path as rows of numbers: what `pathfollow sample` writes as CSV (and
//! JSON), and the web page offers as a download. Numbers are in their shortest round-trip
//! form.

use pathfollow_core::axes::ModelAxes;
use pathfollow_core::forms::RotationForm;
use pathfollow_core::{Path, SegmentParam, Walk};

/// The CSV header before the rotation, also the JSON field names: `segment` (1-based), `t`
/// in `[0, 1]`, `u = segment - 1 + t`, `s` the arc length from the start, `(x, y, z) = p`,
/// `(dx, dy, dz) = p'` and `(ddx, ddy, ddz) = p''` with respect to `t`. The rotation that
/// takes the model's own coordinates to the world follows in its [`RotationForm`]'s columns
/// (`qx, qy, qz, qw` by default).
pub const COLUMNS: [&str; 13] = [
    "segment", "t", "u", "s", "x", "y", "z", "dx", "dy", "dz", "ddx", "ddy", "ddz",
];

/// The first column of rows of a train's cars ([`Sample::object`]): the car, 1 the first.
pub const OBJECT_COLUMN: &str = "object";

/// The column of a path's [tilt](pathfollow_core::tilt), degrees, after `s` where the path
/// has one ([`columns`]).
pub const TILT_COLUMN: &str = "tilt_deg";

/// The columns of the rows of `path` with the rotation in `form`: [`COLUMNS`], with
/// [`TILT_COLUMN`] after `s` where the path has a tilt (a path without one has the same
/// columns and bytes as ever), then the form's ([`RotationForm::columns`]).
#[must_use]
pub fn columns(path: &Path, form: &RotationForm) -> Vec<String> {
    let mut columns: Vec<String> = COLUMNS.iter().map(|&c| c.to_owned()).collect();
    if path.tilt().is_some() {
        columns.insert(4, TILT_COLUMN.to_owned());
    }
    columns.extend(form.columns());
    columns
}

/// One sample: where, and the 14 numbers after `segment, t, u` (see [`COLUMNS`]: `s`, the
/// position and derivatives, then the quaternion), with the tilt where the path has one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Segment and local parameter.
    pub at: SegmentParam,
    /// Global parameter.
    pub u: f64,
    /// `s, x, y, z, dx, dy, dz, ddx, ddy, ddz, qx, qy, qz, qw`.
    pub values: [f64; 14],
    /// The path's tilt at `u`, degrees (after `s` in the rows), where it has one.
    pub tilt_deg: Option<f64>,
    /// The car of a train this row is of (1 the first), written before `segment` in an
    /// [`OBJECT_COLUMN`]; `None` for rows of the one object.
    pub object: Option<u32>,
}

impl Sample {
    /// The rotation, `(x, y, z, w)`.
    #[must_use]
    pub fn rotation(&self) -> glam::DQuat {
        let [x, y, z, w] = [10, 11, 12, 13].map(|i| self.values[i]);
        glam::DQuat::from_xyzw(x, y, z, w)
    }

    /// The numbers after `segment` in the order of [`columns`]: `t, u, s`, the tilt where
    /// there is one, `x .. ddz`, then the rotation in `form`.
    pub fn numbers(&self, form: &RotationForm) -> impl Iterator<Item = f64> + '_ {
        let rotation = form.numbers(self.rotation());
        [self.at.t, self.u, self.values[0]]
            .into_iter()
            .chain(self.tilt_deg)
            .chain(self.values[1..10].iter().copied())
            .chain(rotation)
    }
}

/// The samples at `params` (`(segment, t)` with its global `u`), appended to `out` in
/// order, oriented by `walk` ([`Orienter::walk`](pathfollow_core::Orienter::walk)) with the model's `axes`: the orientations
/// and arc lengths ([`Path::lengths_at_sorted`]) found for the whole batch at once and the
/// model's axes turned into a rotation once. Batches in increasing order along the path
/// are fastest (the walk then makes what the method carries as it goes, storing nothing);
/// any order gives the same rows.
pub fn samples_into(
    path: &Path,
    walk: &mut Walk,
    axes: &ModelAxes,
    params: &[(SegmentParam, f64)],
    out: &mut Vec<Sample>,
) {
    let us: Vec<f64> = params.iter().map(|&(_, u)| u).collect();
    let mut rotations = Vec::with_capacity(us.len());
    walk.rotations_into(&us, &mut rotations);
    let lengths = path.lengths_at_sorted(us.iter().copied());
    let canonical = axes.to_canonical();
    let curve = path.curve();
    out.extend(params.iter().zip(rotations.iter().zip(&lengths)).map(
        |(&(at, u), (rotation, &s))| {
            let p = curve.eval_segment(at.segment, at.t);
            let q = *rotation * canonical;
            Sample {
                at,
                u,
                object: None,
                tilt_deg: path.tilt().map(|tilt| tilt.degrees_at(u)),
                values: [
                    s,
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
        },
    ));
}

/// Rows made at a time: their orientations and arc lengths are found together.
pub const ROWS_AT_ONCE: usize = 4096;

/// Where the rows are: listed (`--at`, `--count`, `--arc-step`), or `n` per segment at
/// `t = k/n` and the path's end (`--per-segment`), made a batch at a time so that memory
/// does not grow with them.
#[derive(Debug, Clone, PartialEq)]
pub enum Params {
    /// `(segment, t)` with its global `u`, in order.
    Listed(Vec<(SegmentParam, f64)>),
    /// `t = k/n`, `k = 0..n`, in every segment, then `t = 1` of the last: exact local
    /// parameters.
    PerSegment(usize),
}

impl Params {
    /// The segment and local `t` of each of `us`.
    #[must_use]
    pub fn located(path: &Path, us: Vec<f64>) -> Self {
        let curve = path.curve();
        Params::Listed(us.into_iter().map(|u| (curve.locate(u), u)).collect())
    }

    /// The number of rows on `path`.
    #[must_use]
    pub fn len(&self, path: &Path) -> usize {
        match self {
            Params::Listed(list) => list.len(),
            Params::PerSegment(n) => path.curve().segment_count() * n + 1,
        }
    }

    /// Calls `f` with the parameters of each batch of [`ROWS_AT_ONCE`] rows, in order:
    /// listed ones in place, others made into one buffer; stops at `f`'s first error.
    ///
    /// # Errors
    ///
    /// `f`'s first error.
    pub fn for_each_batch<E>(
        &self,
        path: &Path,
        mut f: impl FnMut(&[(SegmentParam, f64)]) -> Result<(), E>,
    ) -> Result<(), E> {
        let len = self.len(path);
        let mut buffer = Vec::with_capacity(ROWS_AT_ONCE.min(len));
        for start in (0..len).step_by(ROWS_AT_ONCE) {
            let range = start..(start + ROWS_AT_ONCE).min(len);
            match self {
                Params::Listed(list) => f(&list[range])?,
                &Params::PerSegment(n) => {
                    buffer.clear();
                    per_segment_params_into(path, n, range, &mut buffer);
                    f(&buffer)?;
                }
            }
        }
        Ok(())
    }
}

/// The rows of a train's cars at `params` (the first car's places, in order), and the car
/// of each: at each place car 1 there, then every later car whose place is on the path at
/// its own `u` ([`Train::cars`](pathfollow_core::shot::Train::cars)).
#[must_use]
pub fn train_params(
    path: &Path,
    train: &pathfollow_core::shot::Train,
    params: &Params,
) -> (Params, Vec<u32>) {
    let curve = path.curve();
    let mut list = Vec::with_capacity(params.len(path) * train.count());
    let mut objects = Vec::with_capacity(list.capacity());
    let Ok(()) = params.for_each_batch(path, |batch| {
        for &(at, u) in batch {
            for (k, car) in train.cars(path, u).into_iter().enumerate() {
                let Some(car) = car else { continue };
                list.push(if k == 0 {
                    (at, u)
                } else {
                    (curve.locate(car), car)
                });
                objects.push(k as u32 + 1);
            }
        }
        Ok::<(), std::convert::Infallible>(())
    });
    (Params::Listed(list), objects)
}

/// The per-segment parameters of `n` per segment at the indices `range`, appended to `out`.
fn per_segment_params_into(
    path: &Path,
    n: usize,
    range: std::ops::Range<usize>,
    out: &mut Vec<(SegmentParam, f64)>,
) {
    let curve = path.curve();
    let last = curve.segment_count() * n;
    out.reserve(range.len());
    out.extend(range.map(|i| {
        if i < last {
            let at = SegmentParam {
                segment: i / n + 1,
                t: (i % n) as f64 / n as f64,
            };
            (at, curve.global_u(at))
        } else {
            let end = SegmentParam {
                segment: curve.segment_count(),
                t: 1.0,
            };
            (end, curve.u_max())
        }
    }));
}

/// Writes the CSV of the rows at `params` into `out`, header first, a batch at a time as
/// the rows are made (memory does not grow with their number): what `pathfollow sample`
/// writes and the web page downloads.
///
/// # Errors
///
/// `out`'s first error.
pub fn write_csv(
    out: &mut impl std::io::Write,
    path: &Path,
    walk: &mut Walk,
    axes: &ModelAxes,
    params: &Params,
    form: &RotationForm,
    objects: Option<&[u32]>,
) -> std::io::Result<()> {
    let mut header = columns(path, form);
    if objects.is_some() {
        header.insert(0, OBJECT_COLUMN.to_owned());
    }
    writeln!(out, "{}", header.join(","))?;
    // the rows of each batch written in one call
    let mut block = Vec::with_capacity(ROWS_AT_ONCE.min(params.len(path)) * 300);
    let mut rows = Vec::with_capacity(ROWS_AT_ONCE);
    let mut done = 0;
    params.for_each_batch(path, |params| {
        rows.clear();
        samples_into(path, walk, axes, params, &mut rows);
        if let Some(objects) = objects {
            for (row, &object) in rows.iter_mut().zip(&objects[done..]) {
                row.object = Some(object);
            }
        }
        done += params.len();
        block.clear();
        csv_rows(&mut block, &rows, form);
        out.write_all(&block)
    })
}

/// Appends `samples` as CSV rows, each with its line end (a train's car first where the
/// rows have one).
fn csv_rows(out: &mut Vec<u8>, samples: &[Sample], form: &RotationForm) {
    let mut row = RowText::default();
    for sample in samples {
        row.len = 0;
        if let Some(object) = sample.object {
            row.push_str(itoa::Buffer::new().format(object));
            row.push_str(",");
        }
        row.push_str(itoa::Buffer::new().format(sample.at.segment));
        for v in sample.numbers(form) {
            row.push_str(",");
            format_number(&mut row, v);
        }
        row.push_str("\n");
        out.extend_from_slice(row.as_bytes());
    }
}

/// Where [`format_number`] writes.
trait Text: std::fmt::Write {
    fn push_str(&mut self, s: &str);
}

impl Text for String {
    fn push_str(&mut self, s: &str) {
        String::push_str(self, s);
    }
}

/// One CSV row being laid out on the stack. Numbers of a few bytes go in by moves of a
/// fixed size, and the row leaves in one copy, instead of a call to `memmove` for each
/// number (a million rows took about 4% longer that way).
struct RowText {
    bytes: [u8; RowText::CAPACITY],
    len: usize,
}

impl RowText {
    /// Room for the longest row: 24 numbers (a car, then the rotation as a matrix) of at
    /// most 24 characters (`segment` at most 20 digits), 23 commas and the line end.
    const CAPACITY: usize = 24 * 24 + 24;

    fn as_bytes(&self) -> &[u8] {
        &self.bytes[..self.len]
    }
}

impl Default for RowText {
    fn default() -> Self {
        RowText {
            bytes: [0; Self::CAPACITY],
            len: 0,
        }
    }
}

impl std::fmt::Write for RowText {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        Text::push_str(self, s);
        Ok(())
    }
}

impl Text for RowText {
    #[inline(always)]
    fn push_str(&mut self, s: &str) {
        let (text, n) = (s.as_bytes(), s.len());
        let start = self.len;
        match self.bytes.get_mut(start..start + 32) {
            // two overlapping moves of 16 or 8 bytes cover 8 to 32
            Some(to) if (16..=32).contains(&n) => {
                to[..16].copy_from_slice(&text[..16]);
                to[n - 16..n].copy_from_slice(&text[n - 16..]);
            }
            Some(to) if (8..16).contains(&n) => {
                to[..8].copy_from_slice(&text[..8]);
                to[n - 8..n].copy_from_slice(&text[n - 8..]);
            }
            Some(to) if n < 8 => {
                for (to, &from) in to.iter_mut().zip(text) {
                    *to = from;
                }
            }
            _ => self.bytes[start..start + n].copy_from_slice(text),
        }
        self.len += n;
    }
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
///
/// The shortest digits come from Żmij (Victor Zverovich's algorithm, the `zmij` crate that
/// serde_json uses too), several times faster than the standard library's formatting, laid
/// out exactly as `{v}` and `{v:e}` lay out the same digits: plain for
/// `1e-5 <= |v| < 1e16`, else `d.ddde±x`. The two differ only where the double lies
/// exactly halfway between two shortest candidates: Żmij takes the even one, the standard
/// library the one above. Such a tie needs a double with few binary places (see
/// `may_tie`), so those few go to the standard library and every number is written as it
/// always was.
pub fn write_number(out: &mut String, v: f64) {
    format_number(out, v);
}

/// [`write_number`] into any [`Text`].
#[inline]
fn format_number<T: Text>(out: &mut T, v: f64) {
    if v == 0.0 {
        out.push_str("0");
        return;
    }
    let plain = (1e-5..1e16).contains(&v.abs());
    let standard = |out: &mut T| {
        let _ = if plain {
            write!(out, "{v}")
        } else {
            write!(out, "{v:e}")
        };
    };
    if !v.is_finite() || v.abs() >= 9e15 {
        // from 2^53 up a tie can fall on whole digits; and near 1e16 the layouts part
        standard(out);
        return;
    }
    let fraction_bits = binary_places(v);
    let mut buffer = zmij::Buffer::new();
    if plain {
        // Żmij writes plain what has its decimal point from 4 places after the first digit
        // to 16 before it: the same range
        if may_tie(fraction_bits, 21) {
            if !write_exact(out, v, fraction_bits) {
                standard(out);
            }
        } else {
            // the same digits in the same places: only Żmij's `.0` after a whole number goes
            let text = buffer.format_finite(v);
            out.push_str(text.strip_suffix(".0").unwrap_or(text));
        }
        return;
    }
    let text = buffer.format_finite(v);
    let (negative, text) = match text.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, text),
    };
    let mut digits = [b'0'; 24];
    let (count, point) = shortest_digits(text, &mut digits);
    // the last digit's place is 10^-(count - point): a tie needs one binary place more
    if i64::from(fraction_bits) == i64::from(count as i32 - point) + 1 {
        standard(out);
        return;
    }
    let digits = std::str::from_utf8(&digits[..count]).expect("ASCII digits");
    if negative {
        out.push_str("-");
    }
    let (first, rest) = digits.split_at(1);
    out.push_str(first);
    if !rest.is_empty() {
        out.push_str(".");
        out.push_str(rest);
    }
    out.push_str("e");
    out.push_str(itoa::Buffer::new().format(point - 1));
}

/// Writes a plain number (`1e-5 <= |v| < 9e15`) of `places` binary places, `1..=22`, in its
/// exact decimal form where that has at most 15 significant digits, and returns whether it
/// did. Such a number is `m / 2^places = m 5^places / 10^places` (`m` odd), so its exact
/// decimal form has `places` decimal places and ends in a digit other than 0. With 15
/// digits or fewer it is the shortest round-trip form, and the only one of its length: two
/// different decimals of at most 15 significant digits never round to the same double
/// (`f64::DIGITS`), so no shorter one rounds to `v` and there is no tie to settle. These are
/// the numbers like `0.5`, `0.25` and `1234.75` that would otherwise go to the standard
/// library (see [`write_number`]).
fn write_exact<T: Text>(out: &mut T, v: f64, places: i32) -> bool {
    let significand = (v.to_bits() & ((1 << 52) - 1)) | (1 << 52);
    let odd = significand >> significand.trailing_zeros();
    let Some(digits) = 5u64
        .checked_pow(places.unsigned_abs())
        .and_then(|five| odd.checked_mul(five))
        .filter(|&d| d < 1_000_000_000_000_000)
    else {
        return false;
    };
    let scale = 10u128.pow(places.unsigned_abs());
    let (whole, fraction) = (
        (u128::from(digits) / scale) as u64,
        (u128::from(digits) % scale) as u64,
    );
    if v < 0.0 {
        out.push_str("-");
    }
    out.push_str(itoa::Buffer::new().format(whole));
    out.push_str(".");
    let mut buffer = itoa::Buffer::new();
    let fraction = buffer.format(fraction);
    const ZEROS: &str = "0000000000000000000000";
    out.push_str(&ZEROS[..places as usize - fraction.len()]);
    out.push_str(fraction);
    true
}

/// The number of binary places of `v` after the point: `v = m 2^-places` with `m` odd
/// (negative for a whole number with trailing zero bits).
fn binary_places(v: f64) -> i32 {
    let bits = v.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (m, q) = if exponent == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), exponent - 1075)
    };
    -(q + m.trailing_zeros() as i32)
}

/// Whether a plain number with `places` binary places can lie halfway between two
/// shortest decimals of at most `max_decimals` decimal places: the halfway point of the
/// `k`th decimal place has exactly `k + 1` binary places, and a whole number below 2^53 is
/// written exactly.
fn may_tie(places: i32, max_decimals: i32) -> bool {
    (1..=max_decimals + 1).contains(&places)
}

/// The significant digits of Żmij's output for a positive finite number (`1.5e300`,
/// `123.45`, `0.0012`, `5.0`), written into `digits`, and the place of the decimal point:
/// returns `(count, point)` with the value `0.DIGITS × 10^point`.
fn shortest_digits(text: &str, digits: &mut [u8; 24]) -> (usize, i32) {
    let (mantissa, exponent) = match text.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (text, 0),
    };
    let whole = mantissa.find('.').unwrap_or(mantissa.len());
    let mut count = 0;
    let mut leading = 0;
    for b in mantissa.bytes().filter(u8::is_ascii_digit) {
        if count == 0 && b == b'0' {
            leading += 1;
        } else if count < digits.len() {
            digits[count] = b;
            count += 1;
        }
    }
    while count > 1 && digits[count - 1] == b'0' {
        count -= 1;
    }
    (count, whole as i32 - leading + exponent)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batched_rows_are_the_rows_of_single_queries_in_any_order() {
        use pathfollow_core::axes::SignedAxis as Axis;
        use pathfollow_core::{FrameOptions, Method, builtin};
        let path = Path::new(builtin::spiral());
        let axes = ModelAxes::new(Axis::NegX, Axis::PosY).unwrap();
        let mut params = Vec::new();
        Params::PerSegment(7)
            .for_each_batch(&path, |batch| {
                params.extend_from_slice(batch);
                Ok::<(), ()>(())
            })
            .unwrap();
        // a reversed stretch in the middle: the batch falls back to searching
        params[20..40].reverse();
        for method in Method::ALL {
            let orienter = pathfollow_core::Orienter::new(&path, method, &FrameOptions::default());
            let mut rows = Vec::new();
            samples_into(&path, &mut orienter.walk(), &axes, &params, &mut rows);
            assert_eq!(rows.len(), params.len());
            let mut walked = Vec::new();
            let mut walk = orienter.walk();
            for batch in params.chunks(13) {
                samples_into(&path, &mut walk, &axes, batch, &mut walked);
            }
            assert!(walked == rows, "{method}");
            for (row, &(at, u)) in rows.iter().zip(&params) {
                let p = path.curve().eval_segment(at.segment, at.t);
                let q = orienter.at(u).rotation * axes.to_canonical();
                assert_eq!((row.at, row.u), (at, u));
                assert_eq!(
                    row.values[0].to_bits(),
                    path.length_at(u).to_bits(),
                    "{method} u {u}"
                );
                assert_eq!(row.values[1..4], p.position.to_array());
                assert_eq!(row.values[4..7], p.d1.to_array());
                assert_eq!(row.values[7..10], p.d2.to_array());
                assert_eq!(row.values[10..], q.to_array(), "{method} u {u}");
            }
        }
    }

    #[test]
    fn per_segment_params_in_batches_are_the_whole_list() {
        let path = Path::new(pathfollow_core::builtin::spiral());
        let n = 3;
        let all = |n: usize| {
            let mut v = Vec::new();
            per_segment_params_into(&path, n, 0..Params::PerSegment(n).len(&path), &mut v);
            v
        };
        let whole = all(n);
        assert_eq!(whole.len(), Params::PerSegment(n).len(&path));
        for (i, &(at, u)) in whole.iter().enumerate().take(whole.len() - 1) {
            assert_eq!((at.segment, at.t), (i / n + 1, (i % n) as f64 / n as f64));
            assert_eq!(u, (i / n) as f64 + at.t);
        }
        let &(last, u) = whole.last().unwrap();
        assert_eq!((last.segment, last.t, u), (9, 1.0, path.u_max()));
        let mut batched = Vec::new();
        for start in (0..whole.len()).step_by(4) {
            per_segment_params_into(&path, n, start..(start + 4).min(whole.len()), &mut batched);
        }
        assert_eq!(batched, whole);
        assert_eq!(all(0), [(last, u)]);
    }

    #[test]
    fn csv_rows_hold_the_numbers_as_number_writes_them() {
        // every length a number can have, 1 to 24 characters, in every column
        let mut values: Vec<f64> = vec![0.0, 5.0, -0.5, 0.1 + 0.2, 1e300, -1.2345678901234567e-308];
        values.extend((0..40).map(|k| -(1.0 / 3.0) * 10f64.powi(k - 20)));
        values.extend((1..18).map(|k| 10f64.powi(k) / 7.0));
        values.extend((0..16).map(|k| 10f64.powi(k) + 3.0));
        values.extend((0..15).map(|k| -(10f64.powi(k) + 0.5)));
        let mut samples = Vec::new();
        for (i, window) in values.windows(16).enumerate() {
            let mut row = [0.0; 14];
            row.copy_from_slice(&window[2..]);
            samples.push(Sample {
                at: SegmentParam {
                    segment: usize::MAX - i,
                    t: window[0],
                },
                u: window[1],
                values: row,
                // every other row the longest: with a tilt, and a car of a train
                tilt_deg: (i % 2 == 1).then_some(window[15 - i % 16]),
                object: (i % 2 == 1).then_some(u32::MAX - i as u32),
            });
        }
        let mut out = Vec::new();
        csv_rows(&mut out, &samples, &RotationForm::Quaternion);
        let expected: String = samples
            .iter()
            .map(|s| {
                let numbers = [s.at.t, s.u, s.values[0]]
                    .into_iter()
                    .chain(s.tilt_deg)
                    .chain(s.values[1..].iter().copied())
                    .map(number);
                let fields: Vec<String> = s
                    .object
                    .map(|o| o.to_string())
                    .into_iter()
                    .chain(std::iter::once(s.at.segment.to_string()))
                    .chain(numbers)
                    .collect();
                fields.join(",") + "\n"
            })
            .collect();
        assert_eq!(String::from_utf8(out).unwrap(), expected);
        let lengths: std::collections::BTreeSet<usize> =
            values.iter().map(|&v| number(v).len()).collect();
        assert!((1..=24).all(|n| lengths.contains(&n)), "{lengths:?}");
        // the widest form, the matrix, row by row as the form gives its numbers
        let mut out = Vec::new();
        csv_rows(&mut out, &samples, &RotationForm::Matrix);
        let expected: String = samples
            .iter()
            .map(|s| {
                let fields: Vec<String> = s
                    .object
                    .map(|o| o.to_string())
                    .into_iter()
                    .chain(std::iter::once(s.at.segment.to_string()))
                    .chain(s.numbers(&RotationForm::Matrix).map(number))
                    .collect();
                let longest = usize::from(s.tilt_deg.is_some()) + usize::from(s.object.is_some());
                assert_eq!(fields.len(), 13 + 9 + longest);
                fields.join(",") + "\n"
            })
            .collect();
        assert_eq!(String::from_utf8(out).unwrap(), expected);
    }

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

    /// What the standard library writes, the form the files had before Żmij.
    fn standard(v: f64) -> String {
        if v == 0.0 {
            "0".into()
        } else if (1e-5..1e16).contains(&v.abs()) {
            format!("{v}")
        } else {
            format!("{v:e}")
        }
    }

    #[test]
    fn numbers_are_written_as_the_standard_library_writes_them() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut checked = 0;
        let edges = [
            1e-5,
            1e16,
            f64::from_bits(1e16f64.to_bits() - 1),
            1e15,
            0.1,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            123_456.0,
            1e21,
            -1e-7,
            2f64.powi(53),
        ];
        for i in 0..400_000 {
            let bits = next();
            let v = match i % 5 {
                // any bit pattern
                0 => f64::from_bits(bits),
                // ordinary magnitudes, as coordinates and quaternions are
                1 => (bits >> 11) as f64 / (1u64 << 53) as f64 * 200.0 - 100.0,
                // few digits: ties and short forms
                2 => ((bits % 2_000_001) as f64 - 1e6) / 1000.0,
                // few binary places, many decimal ones: where halfway cases live; and
                // few of both (`1234.75`), written exactly
                3 => {
                    let m = if bits & 1 << 63 != 0 {
                        bits >> 11
                    } else {
                        bits >> (bits % 50 + 11)
                    };
                    m as f64 / f64::powi(2.0, (bits % 23) as i32 + 1)
                }
                _ => {
                    edges[(bits % edges.len() as u64) as usize]
                        * if bits & 1 << 40 != 0 { -1.0 } else { 1.0 }
                }
            };
            if !v.is_finite() {
                continue;
            }
            assert_eq!(number(v), standard(v), "bits {:#x}", v.to_bits());
            checked += 1;
        }
        assert!(checked > 390_000, "{checked}");
    }
}
