//! Control-point files: one point per line, as the course's files and the ones seen in the wild
//! write them.
//!
//! * exactly three numbers per line, separated by spaces, tabs, commas or semicolons;
//! * `#` starts a comment, to the end of the line; blank lines are skipped;
//! * LF or CRLF line ends, with or without a final newline, an optional byte-order mark;
//! * an optional header row (`x,y,z`) before the first point;
//! * OBJ-style `v x y z` lines;
//! * every number finite and at most [`MAX_ABS_COORDINATE`] in magnitude.

use std::path::Path;

use glam::DVec3;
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
    pub fn read(path: &Path) -> Result<Self, InputError> {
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
        let mut header_allowed = true;
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        for (i, raw) in text.lines().enumerate() {
            let line_no = i + 1;
            let content = raw.split('#').next().unwrap_or("").trim();
            if content.is_empty() {
                continue;
            }
            let body = content
                .strip_prefix('v')
                .filter(|rest| rest.starts_with([' ', '\t']))
                .unwrap_or(content);
            if let Some(point) = plain_point(body) {
                // the usual line, read without collecting its fields
                header_allowed = false;
                points.push(point);
                lines.push(line_no);
                continue;
            }
            let tokens = split_fields(body);
            let parsed: Vec<Option<f64>> = tokens.iter().map(|t| t.parse::<f64>().ok()).collect();
            if header_allowed && parsed.iter().all(Option::is_none) {
                header_allowed = false;
                continue;
            }
            header_allowed = false;
            if let Some(bad) = tokens.iter().zip(&parsed).find(|(_, p)| p.is_none()) {
                return Err(InputError::line(
                    file,
                    line_no,
                    format!(
                        "expected a number, found {} in {}",
                        quote(bad.0),
                        quote(content)
                    ),
                ));
            }
            let values: Vec<f64> = parsed.into_iter().flatten().collect();
            if let Some(bad) = tokens.iter().zip(&values).find(|(_, v)| !v.is_finite()) {
                return Err(InputError::line(
                    file,
                    line_no,
                    format!("expected a finite number, found {}", quote(bad.0)),
                ));
            }
            if values.len() != 3 {
                return Err(InputError::line(
                    file,
                    line_no,
                    format!(
                        "expected 3 numbers, found {}: {}",
                        values.len(),
                        quote(content)
                    ),
                ));
            }
            if let Some(v) = values.iter().find(|v| v.abs() > MAX_ABS_COORDINATE) {
                return Err(InputError::line(
                    file,
                    line_no,
                    format!(
                        "coordinate {v:e} is too large: at most {MAX_ABS_COORDINATE:e} is supported"
                    ),
                ));
            }
            points.push(DVec3::new(values[0], values[1], values[2]));
            lines.push(line_no);
        }
        Ok(Self {
            file: file.to_owned(),
            points,
            lines,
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

/// The point of a line of exactly three whitespace-separated finite numbers within
/// [`MAX_ABS_COORDINATE`], the usual line, which the general reading of a line would accept
/// as the same point; `None` for any other line (which that reading then takes).
fn plain_point(body: &str) -> Option<DVec3> {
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
    fields.next().is_none().then_some(point)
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
    fn errors_name_line_and_expectation() {
        assert_eq!(
            parse("0 0 0\n0 10 5\n10 10 10\n10 0 15\n0 0 20\n0 10 25\n0 10\n").unwrap_err(),
            "p.txt:7: expected 3 numbers, found 2: \"0 10\""
        );
        assert_eq!(
            parse("1 2 3\n1 2 3 4\n").unwrap_err(),
            "p.txt:2: expected 3 numbers, found 4: \"1 2 3 4\""
        );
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
