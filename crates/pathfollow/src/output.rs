//! Where results go: standard output, or a file written atomically (a temporary file in the
//! same folder, renamed over the target only when complete), so a failed run leaves no
//! half-written file.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::UsageError;

/// Writes `contents` to `out`, or to standard output when `out` is `None`. `inputs` are the
/// files this run reads: writing over one of them is refused.
pub fn write_output(out: Option<&Path>, inputs: &[&Path], contents: &[u8]) -> Result<()> {
    let Some(out) = out else {
        let mut stdout = std::io::stdout().lock();
        return match stdout.write_all(contents).and_then(|()| stdout.flush()) {
            // a closed pipe (`| head`) is the reader's choice, not a failure
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
            other => other.context("cannot write to standard output"),
        };
    };
    refuse_overwriting_inputs(out, inputs)?;
    let folder = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".pathfollow-")
        .suffix(".tmp")
        .tempfile_in(&folder)
        .with_context(|| {
            format!(
                "{}: cannot create a file in {}",
                out.display(),
                folder.display()
            )
        })?;
    tmp.write_all(contents)
        .and_then(|()| tmp.as_file().sync_all())
        .with_context(|| format!("{}: cannot write", out.display()))?;
    // a temporary file is private (0600): give the result the permissions of the file it
    // replaces, or those of an ordinary new file
    let permissions = match std::fs::metadata(out) {
        Ok(m) => Some(m.permissions()),
        Err(_) => new_file_permissions(),
    };
    if let Some(p) = permissions {
        tmp.as_file()
            .set_permissions(p)
            .with_context(|| format!("{}: cannot set permissions", out.display()))?;
    }
    tmp.persist(out)
        .map_err(|e| e.error)
        .with_context(|| format!("{}: cannot write", out.display()))?;
    Ok(())
}

/// The permissions of an ordinary new file: `rw-r--r--` on Unix; elsewhere nothing to fix.
fn new_file_permissions() -> Option<std::fs::Permissions> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        Some(std::fs::Permissions::from_mode(0o644))
    }
    #[cfg(not(unix))]
    {
        None
    }
}

fn refuse_overwriting_inputs(out: &Path, inputs: &[&Path]) -> Result<()> {
    let Ok(target) = out.canonicalize() else {
        return Ok(()); // does not exist yet, so it is no input
    };
    for input in inputs {
        if input.canonicalize().is_ok_and(|i| i == target) {
            return Err(UsageError(format!(
                "{}: refusing to write the output over an input file",
                out.display()
            ))
            .into());
        }
    }
    Ok(())
}

/// A number in its shortest round-trip form: plain for ordinary magnitudes, exponent form
/// for very large and very small ones; `-0` is written `0`.
pub fn number(v: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    let a = v.abs();
    if (1e-5..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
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
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(5.0), "5");
        assert_eq!(number(1e-300), "1e-300");
    }
}
