//! Control-point files: one point per line, as the course's files and the ones seen in the wild
//! write them.
//!
//! * three numbers per line, separated by spaces, tabs, commas or semicolons, or four: the
//!   fourth is the point's tilt in degrees (see [`pathfollow_core::tilt`]), and then every
//!   point has one (a file that mixes three and four is refused);
//! * `#` starts a comment, to the end of the line; blank lines are skipped;
//! * LF or CRLF line ends, with or without a final newline, an optional byte-order mark;
//! * an optional header row (`x,y,z`) before the first point;
//! * OBJ-style `v x y z` lines (three numbers only);
//! * every number finite, and every coordinate at most [`MAX_ABS_COORDINATE`] in
//!   magnitude.

use std::path::Path as FilePath;

use glam::DVec3;
use pathfollow_core::Path;
use pathfollow_core::curve::{CurveError, MAX_ABS_COORDINATE, UniformCubicBSpline};

use crate::error::{InputError, quote, read_text};

/// Control points with the line each came from.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlPoints {
    /// The file's name as the user gave it (for messages).
    pub file: String,
    /// The points, in file order.
    pub points: Vec<DVec3>,
    /// 1-based source line of each point.
    pub lines: Vec<usize>,
    /// The tilt of each point, degrees, as written, where the file has a fourth column.
    pub tilts: Option<Vec<f64>>,
}

/// A point equal to the one before it: the curve's tangent vanishes near there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RepeatedPoint {
    /// 0-based index of the repeating point.
    pub index: usize,
    /// Its line.
    pub line: usize,
    /// The line of the point it repeats.
    pub previous_line: usize,
}

impl ControlPoints {
    /// Reads and parses a control-point file.
    pub fn read(path: &FilePath) -> Result<Self, InputError> {
        let file = path.display().to_string();
        let text = read_text(path, &file)?;
        Self::parse(&text, &file)
    }

    /// Parses the bytes of a control-point file (UTF-8, optional byte-order mark); `file`
    /// names it in errors.
    pub fn parse_bytes(bytes: Vec<u8>, file: &str) -> Result<Self, InputError> {
        let text = crate::error::text_from_bytes(bytes, file)?;
        Self::parse(&text, file)
    }

    /// Parses the text of a control-point file; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, InputError> {
        let mut points = Vec::new();
        let mut lines = Vec::new();
        let mut tilts = Vec::new();
        // the numbers a line of the file has (3, or 4 with a tilt) and the first such line
        let mut width: Option<(usize, usize)> = None;
        let mut header_allowed = true;
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        for (i, raw) in text.lines().enumerate() {
            let line_no = i + 1;
            let content = raw.split('#').next().unwrap_or("").trim();
            if content.is_empty() {
                continue;
            }
            let vertex = content
                .strip_prefix('v')
                .filter(|rest| rest.starts_with([' ', '\t']));
            let body = vertex.unwrap_or(content);
            let (point, tilt) = match plain_point(body, vertex.is_some()) {
                // the usual line, read without collecting its fields
                Some(found) => found,
                None => {
                    let tokens = split_fields(body);
                    let parsed: Vec<Option<f64>> =
                        tokens.iter().map(|t| t.parse::<f64>().ok()).collect();
                    if header_allowed && parsed.iter().all(Option::is_none) {
                        header_allowed = false;
                        continue;
                    }
                    let line = Line {
                        file,
                        number: line_no,
                        content,
                        vertex: vertex.is_some(),
                        width: width.map(|(n, _)| n),
                    };
                    general_point(&line, &tokens, &parsed)?
                }
            };
            header_allowed = false;
            let numbers = 3 + usize::from(tilt.is_some());
            match width {
                None => width = Some((numbers, line_no)),
                Some((expected, first)) if expected != numbers => {
                    return Err(InputError::line(
                        file,
                        line_no,
                        format!(
                            "{numbers} numbers, but line {first} has {expected}: every point \
                             has a tilt (a fourth number) or none does"
                        ),
                    ));
                }
                Some(_) => {}
            }
            points.push(point);
            lines.push(line_no);
            tilts.extend(tilt);
        }
        let tilts = (width.is_some_and(|(n, _)| n == 4)).then_some(tilts);
        Ok(Self {
            file: file.to_owned(),
            points,
            lines,
            tilts,
        })
    }

    /// Points equal to their predecessor (and, for a closed curve, a last point equal to the
    /// first).
    #[must_use]
    pub fn repeated(&self, closed: bool) -> Vec<RepeatedPoint> {
        let n = self.points.len();
        let mut out: Vec<RepeatedPoint> = (1..n)
            .filter(|&i| self.points[i] == self.points[i - 1])
            .map(|i| RepeatedPoint {
                index: i,
                line: self.lines[i],
                previous_line: self.lines[i - 1],
            })
            .collect();
        if closed && n > 1 && self.points[0] == self.points[n - 1] {
            out.push(RepeatedPoint {
                index: 0,
                line: self.lines[0],
                previous_line: self.lines[n - 1],
            });
        }
        out
    }

    /// The control points whose curve passes through these points (at `u = 0, 1, …`, in
    /// file order; [`pathfollow_core::through`]), with natural ends on an open path, their
    /// tilts made so that each point's tilt is reached at it; each control point keeps the
    /// line of the through point it carries, for messages.
    ///
    /// # Errors
    ///
    /// [`InputError`] naming the file (too few points) or the line (a point the same as
    /// the one before).
    pub fn through(&self, closed: bool) -> Result<ControlPoints, InputError> {
        use pathfollow_core::through::{Ends, ThroughError, control_points_through, tilts_through};
        let control =
            control_points_through(&self.points, closed, Ends::Natural).map_err(|e| match e {
                ThroughError::Repeated { index } | ThroughError::NotFinite { index }
                    if index < self.lines.len() =>
                {
                    InputError::line(&self.file, self.lines[index], e.to_string())
                }
                other => InputError::file(&self.file, other.to_string()),
            })?;
        let last = self.lines.len().saturating_sub(1);
        let lines = (0..control.len())
            .map(|j| {
                let k = if closed {
                    j.checked_sub(1).unwrap_or(last)
                } else {
                    j.saturating_sub(1).min(last)
                };
                self.lines.get(k).copied().unwrap_or(0)
            })
            .collect();
        Ok(ControlPoints {
            file: self.file.clone(),
            points: control,
            lines,
            tilts: self.tilts.as_deref().map(|t| tilts_through(t, closed)),
        })
    }

    /// The path through these points, with the file's tilts where it has them and
    /// `with_tilt` (else without), with errors that name the file.
    pub fn to_path(&self, closed: bool, with_tilt: bool) -> Result<Path, InputError> {
        let curve = self.to_curve(closed)?;
        match &self.tilts {
            Some(tilts) if with_tilt => Path::with_tilt(curve, tilts.clone())
                .map_err(|e| InputError::file(&self.file, e.to_string())),
            _ => Ok(Path::new(curve)),
        }
    }

    /// The curve through these points, with errors that name the file.
    pub fn to_curve(&self, closed: bool) -> Result<UniformCubicBSpline, InputError> {
        UniformCubicBSpline::new(self.points.clone(), closed).map_err(|e| match e {
            CurveError::TooFewPoints { .. } if self.points.is_empty() => {
                InputError::file(&self.file, format!("no control points: {e}"))
            }
            CurveError::NotFinite { index } | CurveError::TooLarge { index, .. } => {
                InputError::line(&self.file, self.lines[index], e.to_string())
            }
            other => InputError::file(&self.file, other.to_string()),
        })
    }
}

/// The point (and tilt) of a line of three or four whitespace-separated finite numbers
/// (three on a `vertex` line, `v x y z`), coordinates within [`MAX_ABS_COORDINATE`], the
/// usual line, which [`general_point`] would read the same; `None` for any other line
/// (which that reading then takes).
fn plain_point(body: &str, vertex: bool) -> Option<(DVec3, Option<f64>)> {
    if body.contains([',', ';']) {
        return None;
    }
    let mut fields = body.split_whitespace();
    let mut number = || {
        fields
            .next()?
            .parse::<f64>()
            .ok()
            .filter(|v| v.abs() <= MAX_ABS_COORDINATE)
    };
    let point = DVec3::new(number()?, number()?, number()?);
    let tilt = match fields.next() {
        None => return Some((point, None)),
        // a `v` line has three numbers only: the general reading says so
        Some(_) if vertex => return None,
        Some(field) => field.parse::<f64>().ok().filter(|t| t.is_finite())?,
    };
    fields.next().is_none().then_some((point, Some(tilt)))
}

/// The first number of `content` written with a decimal comma (digits, a comma, digits:
/// `3,5`), where blanks separate its fields too (`10 0 3,5`; `10,0,3` is a CSV line).
fn decimal_comma(content: &str) -> Option<&str> {
    if !content.trim().contains([' ', '\t']) {
        return None;
    }
    let bytes = content.as_bytes();
    let comma = (1..bytes.len().saturating_sub(1)).find(|&i| {
        bytes[i] == b',' && bytes[i - 1].is_ascii_digit() && bytes[i + 1].is_ascii_digit()
    })?;
    let start = bytes[..comma]
        .iter()
        .rposition(|b| !b.is_ascii_digit())
        .map_or(0, |i| i + 1);
    let end = bytes[comma + 1..]
        .iter()
        .position(|b| !b.is_ascii_digit())
        .map_or(bytes.len(), |i| comma + 1 + i);
    Some(&content[start..end])
}

/// A line of a control-point file, for [`general_point`] and its messages.
struct Line<'a> {
    file: &'a str,
    /// 1-based.
    number: usize,
    /// Without its comment.
    content: &'a str,
    /// A `v x y z` line (three numbers only).
    vertex: bool,
    /// The numbers the file's points have so far (3, or 4 with tilts), if any.
    width: Option<usize>,
}

/// The point (and tilt) of a line that [`plain_point`] does not take, or the error that
/// names what is wrong with it: `tokens` its fields, `parsed` their numbers.
fn general_point(
    line: &Line<'_>,
    tokens: &[&str],
    parsed: &[Option<f64>],
) -> Result<(DVec3, Option<f64>), InputError> {
    // a line whose numbers do not read or count, where a comma stands between two digits and
    // blanks separate the fields too, may mean decimal commas: say so
    let hinted = |message: String| {
        let message = match decimal_comma(line.content) {
            Some(number) => format!(
                "{message}; a decimal comma? write {} (numbers use a point; commas separate them)",
                number.replace(',', ".")
            ),
            None => message,
        };
        InputError::line(line.file, line.number, message)
    };
    let error = |message: String| InputError::line(line.file, line.number, message);
    if let Some(bad) = tokens.iter().zip(parsed).find(|(_, p)| p.is_none()) {
        return Err(hinted(format!(
            "expected a number, found {} in {}",
            quote(bad.0),
            quote(line.content)
        )));
    }
    let values: Vec<f64> = parsed.iter().flatten().copied().collect();
    if let Some(bad) = tokens.iter().zip(&values).find(|(_, v)| !v.is_finite()) {
        return Err(error(format!(
            "expected a finite number, found {}",
            quote(bad.0)
        )));
    }
    if values.len() != 3 && (line.vertex || values.len() != 4) {
        let expected = match (line.vertex, line.width) {
            (true, _) => "expected 3 numbers after `v`".to_owned(),
            (false, Some(n)) => format!("expected {n} numbers"),
            (false, None) => "expected 3 numbers (or 4, with a tilt)".to_owned(),
        };
        return Err(hinted(format!(
            "{expected}, found {}: {}",
            values.len(),
            quote(line.content)
        )));
    }
    if let Some(v) = values[..3].iter().find(|v| v.abs() > MAX_ABS_COORDINATE) {
        return Err(error(format!(
            "coordinate {v:e} is too large: at most {MAX_ABS_COORDINATE:e} is supported"
        )));
    }
    Ok((
        DVec3::new(values[0], values[1], values[2]),
        values.get(3).copied(),
    ))
}

/// Splits a line into fields: on commas and semicolons when it has any (a trailing one is
/// allowed), otherwise on runs of whitespace.
fn split_fields(line: &str) -> Vec<&str> {
    if line.contains([',', ';']) {
        let mut fields: Vec<&str> = line.split([',', ';']).map(str::trim).collect();
        if fields.last() == Some(&"") {
            fields.pop();
        }
        fields
    } else {
        line.split_whitespace().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<ControlPoints, String> {
        ControlPoints::parse(text, "p.txt").map_err(|e| e.to_string())
    }

    #[test]
    fn accepts_every_dialect() {
        let want = vec![DVec3::new(0.0, 10.0, 5.0), DVec3::new(1.5, -2.0, 3e2)];
        for text in [
            "0 10 5\n1.5 -2 300\n",
            "0 10 5\r\n1.5 -2 300",
            "0\t10\t5\n  1.5   -2  3E2  \n",
            "0, 10, 5\n1.5,-2,300,\n",
            "0;10;5\n1.5; -2; 300\n",
            "x,y,z\n0,10,5\n1.5,-2,300\n",
            "# spiral\n\nv 0 10 5 # first\nv 1.5 -2 300\n\n",
            "\u{feff}0 10 5\n1.5 -2 300",
        ] {
            let got = parse(text).unwrap_or_else(|e| panic!("{text:?}: {e}"));
            assert_eq!(got.points, want, "{text:?}");
        }
        let p = parse("# c\n\n0 10 5\n\n1.5 -2 300").unwrap();
        assert_eq!(p.lines, vec![3, 5]);
    }

    #[test]
    fn a_decimal_comma_gets_a_hint_and_a_comma_separated_line_none() {
        let hint = "a decimal comma? write";
        let e = parse("1 2 3\n10 0 3,5\n").unwrap_err();
        assert!(
            e.ends_with("; a decimal comma? write 3.5 (numbers use a point; commas separate them)"),
            "{e}"
        );
        let e = parse("1 2 3\n0,5 1,5 2,5\n").unwrap_err();
        assert!(e.contains(&format!("{hint} 0.5 ")), "{e}");
        // a real CSV line reads, and a bad line without a comma between digits gets no hint
        assert_eq!(
            parse("1 2 3\n10,0,3.5\n").unwrap().points[1],
            DVec3::new(10.0, 0.0, 3.5)
        );
        assert!(!parse("1 2 3\n1 abc 3\n").unwrap_err().contains(hint));
        assert!(!parse("1 2 3\n1,2,3,4,5\n").unwrap_err().contains(hint));
        assert!(!parse("1,2,3,0\n2,0,0,inf\n").unwrap_err().contains(hint));
        assert!(!parse("1 2 3\n1, 2\n").unwrap_err().contains(hint));
    }

    #[test]
    fn errors_name_line_and_expectation() {
        assert_eq!(
            parse("0 0 0\n0 10 5\n10 10 10\n10 0 15\n0 0 20\n0 10 25\n0 10\n").unwrap_err(),
            "p.txt:7: expected 3 numbers, found 2: \"0 10\""
        );
        assert_eq!(
            parse("1 2 3\n1 2 3 4\n").unwrap_err(),
            "p.txt:2: 4 numbers, but line 1 has 3: every point has a tilt (a fourth number) or none does"
        );
        assert_eq!(
            parse("# tilted\n1 2 3 4\n\n1 2 3 4\n1,2,3\n").unwrap_err(),
            "p.txt:5: 3 numbers, but line 2 has 4: every point has a tilt (a fourth number) or none does"
        );
        assert_eq!(
            parse("1 2 3 4 5\n").unwrap_err(),
            "p.txt:1: expected 3 numbers (or 4, with a tilt), found 5: \"1 2 3 4 5\""
        );
        assert_eq!(
            parse("v 1 2 3 4\n").unwrap_err(),
            "p.txt:1: expected 3 numbers after `v`, found 4: \"v 1 2 3 4\""
        );
        for bad in ["nan", "inf", "-inf", "NaN"] {
            assert_eq!(
                parse(&format!("1 2 3 0\n1 2 3 {bad}\n")).unwrap_err(),
                format!("p.txt:2: expected a finite number, found \"{bad}\"")
            );
        }
        assert_eq!(
            parse("1 2 3\n1 abc 3\n").unwrap_err(),
            "p.txt:2: expected a number, found \"abc\" in \"1 abc 3\""
        );
        assert_eq!(
            parse("1 2 3\nnan 1 2\n").unwrap_err(),
            "p.txt:2: expected a finite number, found \"nan\""
        );
        assert_eq!(
            parse("1 2 3\n1 inf 2\n").unwrap_err(),
            "p.txt:2: expected a finite number, found \"inf\""
        );
        assert!(
            parse("1 2 3\n1 2 1e300\n")
                .unwrap_err()
                .starts_with("p.txt:2: coordinate 1e300 is too large")
        );
        // a header is only allowed before the first point
        assert!(
            parse("1 2 3\nx y z\n")
                .unwrap_err()
                .starts_with("p.txt:2: expected a number")
        );
    }

    #[test]
    fn a_fourth_column_is_the_tilt_in_every_dialect() {
        let want = vec![DVec3::new(0.0, 10.0, 5.0), DVec3::new(1.5, -2.0, 3e2)];
        for text in [
            "0 10 5 350\n1.5 -2 300 370\n",
            "0 10 5 350\r\n1.5 -2 300 370",
            "0\t10\t5\t350\n  1.5   -2  3E2 3.7e2 \n",
            "0, 10, 5, 350\n1.5,-2,300,370,\n",
            "0;10;5;350\n1.5; -2; 300; 370\n",
            "x,y,z,tilt\n0,10,5,350\n1.5,-2,300,370\n",
            "# tilted\n\n0 10 5 350 # first\n1.5 -2 300 370\n\n",
            "\u{feff}0 10 5 350\n1.5 -2 300 370",
        ] {
            let got = parse(text).unwrap_or_else(|e| panic!("{text:?}: {e}"));
            assert_eq!(got.points, want, "{text:?}");
            // as written, never wrapped
            assert_eq!(got.tilts, Some(vec![350.0, 370.0]), "{text:?}");
        }
        assert_eq!(parse("0 10 5\n1.5 -2 300\n").unwrap().tilts, None);
        // a tilt is an angle, not a coordinate: no coordinate limit
        assert_eq!(parse("1 2 3 1e300\n").unwrap().tilts, Some(vec![1e300]));
    }

    #[test]
    fn too_few_points_say_how_segments_come() {
        let p = parse("1 2 3\n4 5 6\n7 8 9\n").unwrap();
        assert_eq!(
            p.to_curve(false).unwrap_err().to_string(),
            "p.txt: found 3 control points, need at least 4: n points make n-3 segments"
        );
        assert!(p.to_curve(true).is_ok());
        assert_eq!(
            parse("# nothing\n")
                .unwrap()
                .to_curve(false)
                .unwrap_err()
                .to_string(),
            "p.txt: no control points: found 0 control points, need at least 4: n points make n-3 segments"
        );
    }

    #[test]
    fn reports_repeated_points() {
        let p = parse("0 0 0\n1 1 1\n1 1 1\n2 0 0\n0 0 0\n").unwrap();
        let r = p.repeated(false);
        assert_eq!(
            r,
            vec![RepeatedPoint {
                index: 2,
                line: 3,
                previous_line: 2
            }]
        );
        assert_eq!(p.repeated(true).len(), 2);
    }
}
