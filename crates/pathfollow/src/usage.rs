//! Usage errors: what a command line asks that cannot be done, found after clap parsed it
//! (exit status 2). Only the commands' checked plans make them: from the arguments alone
//! when the plan is made, and through [`check_on_path`] for the few that need the path.

use pathfollow_core::Path;
use pathfollow_export::samples::number;

use crate::cli::{ModelArgs, PathArgs};
use pathfollow_export::output::is_standard_stream;

/// A usage error found after parsing (exit status 2): one line saying what to give instead.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub(crate) struct UsageError(pub(crate) String);

/// A flag's value that can only be checked once the path is read.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum OnPath {
    /// `--at`: global parameters within the path.
    At(Vec<f64>),
    /// `--tolerance-length`: no finer than the file's f32 positions hold on the path.
    ToleranceLength(f64),
}

/// Checks `checks` against `path`: where a plan's checks meet the path, once it is read.
///
/// # Errors
///
/// The [`UsageError`] of the first check that fails.
pub(crate) fn check_on_path(checks: &[OnPath], path: &Path) -> Result<(), UsageError> {
    for check in checks {
        match check {
            OnPath::At(us) => {
                if let Some(&u) = us.iter().find(|u| !(0.0..=path.u_max()).contains(*u)) {
                    return Err(UsageError(format!(
                        "--at {}: outside the path: u runs from 0 to {}",
                        number(u),
                        path.u_max()
                    )));
                }
            }
            &OnPath::ToleranceLength(length) => {
                let least = pathfollow_export::keying::least_tolerance_length(path);
                if length < least {
                    return Err(UsageError(format!(
                        "--tolerance-length {}: below what the file's f32 positions hold on this path: give at least {least:.3e}",
                        number(length)
                    )));
                }
            }
        }
    }
    Ok(())
}

/// Refuses `--path -` together with `--model -` (or `--against -`): standard input can be
/// read once.
///
/// # Errors
///
/// A [`UsageError`] naming both flags.
pub(crate) fn one_standard_input(path: &PathArgs, model: &ModelArgs) -> Result<(), UsageError> {
    let stdin = |f: &Option<std::path::PathBuf>| f.as_deref().is_some_and(is_standard_stream);
    if stdin(&path.path) && stdin(&model.file) {
        return Err(UsageError(
            "only one of --path and --model can read standard input (-)".to_owned(),
        ));
    }
    Ok(())
}

impl From<pathfollow_core::axes::AxesError> for UsageError {
    fn from(e: pathfollow_core::axes::AxesError) -> Self {
        UsageError(e.to_string())
    }
}
