//! The error of every input file: it names the file, the line where there is one, and what
//! was expected, in one line (`spiral.txt:7: expected 3 numbers, found 2: "0 10"`).

use std::path::Path;

use thiserror::Error;

/// Bad input: a file that cannot be read or does not hold what it should.
#[derive(Debug, Error)]
pub enum InputError {
    /// The file cannot be read.
    #[error("{file}: cannot read: {}", plain_cause(.cause))]
    Read {
        /// The file, as the user named it.
        file: String,
        /// Why.
        cause: std::io::Error,
    },
    /// A line of the file is wrong.
    #[error("{file}:{line}: {message}")]
    Line {
        /// The file, as the user named it.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What was expected and what was found.
        message: String,
    },
    /// The file as a whole is wrong.
    #[error("{file}: {message}")]
    File {
        /// The file, as the user named it.
        file: String,
        /// What is wrong.
        message: String,
    },
}

impl InputError {
    pub(crate) fn line(file: &str, line: usize, message: impl Into<String>) -> Self {
        InputError::Line {
            file: file.to_owned(),
            line,
            message: message.into(),
        }
    }

    pub(crate) fn file(file: &str, message: impl Into<String>) -> Self {
        InputError::File {
            file: file.to_owned(),
            message: message.into(),
        }
    }
}

/// An I/O error's message in plain words, without the "(os error N)" tail the standard
/// library adds (`No such file or directory`).
#[must_use]
pub fn plain_cause(e: &std::io::Error) -> String {
    let cause = e.to_string();
    match cause.rfind(" (os error ") {
        Some(i) => cause[..i].to_owned(),
        None => cause,
    }
}

/// A line quoted in an error message: trimmed, cut at 60 characters.
pub(crate) fn quote(line: &str) -> String {
    let line = line.trim();
    let mut out: String = line.chars().take(60).collect();
    if out.len() < line.len() {
        out.push('…');
    }
    format!("{out:?}")
}

/// Reads a file as UTF-8 text (a leading byte-order mark removed); invalid UTF-8 is an error
/// naming the line.
pub(crate) fn read_text(path: &Path, file: &str) -> Result<String, InputError> {
    let bytes = std::fs::read(path).map_err(|cause| InputError::Read {
        file: file.to_owned(),
        cause,
    })?;
    text_from_bytes(bytes, file)
}

pub(crate) fn text_from_bytes(bytes: Vec<u8>, file: &str) -> Result<String, InputError> {
    match String::from_utf8(bytes) {
        Ok(mut s) => {
            if s.starts_with('\u{feff}') {
                s.drain(..3);
            }
            Ok(s)
        }
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
            Err(InputError::line(file, line, "not UTF-8 text"))
        }
    }
}
