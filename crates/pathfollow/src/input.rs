//! Loading what a command works on, with the built-in defaults.

use std::io::Read as _;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Result;
use pathfollow_core::mesh::Mesh;
use pathfollow_core::{Path, builtin};
use pathfollow_io::{ControlPoints, InputError, Model};

use crate::UsageError;
use crate::cli::PathArgs;
use crate::output::is_standard_stream;

/// How standard input is named in messages (`<stdin>:7: expected 3 numbers`).
pub(crate) const STDIN_NAME: &str = "<stdin>";

/// Refuses a path that single precision cannot draw or export (the renderer, the viewer and
/// glTF work in `f32`): bad input, naming the file.
pub(crate) fn require_single_precision(loaded: &LoadedPath) -> Result<()> {
    if pathfollow_core::mesh::fits_single_precision(&loaded.path) {
        return Ok(());
    }
    Err(UsageError(format!(
        "{}: the path's size is outside what can be drawn or exported in single precision \
         (coordinates and extent from {:e} to {:e}): scale the control points",
        loaded.name,
        pathfollow_core::mesh::MIN_SINGLE_PRECISION_EXTENT,
        pathfollow_core::mesh::MAX_SINGLE_PRECISION_EXTENT
    ))
    .into())
}

/// The files a run reads (`--path`, `--model`), which no output may be written over: built
/// here for every command.
pub(crate) fn input_files<'a>(
    path: &'a PathArgs,
    model: Option<&'a std::path::Path>,
) -> Vec<&'a std::path::Path> {
    path.path.as_deref().into_iter().chain(model).collect()
}

/// How to name an input file to the user: as given, or `<stdin>` for `-`.
pub(crate) fn display_name(file: &std::path::Path) -> String {
    if is_standard_stream(file) {
        STDIN_NAME.to_owned()
    } else {
        file.display().to_string()
    }
}

/// Reads all of standard input, once a run: `--path -` and `--model -` cannot both have it.
fn read_stdin() -> Result<Vec<u8>> {
    static TAKEN: AtomicBool = AtomicBool::new(false);
    if TAKEN.swap(true, Ordering::SeqCst) {
        return Err(UsageError(
            "only one of --path and --model can read standard input (-)".to_owned(),
        )
        .into());
    }
    let mut bytes = Vec::new();
    std::io::stdin()
        .lock()
        .read_to_end(&mut bytes)
        .map_err(|cause| InputError::Read {
            file: STDIN_NAME.to_owned(),
            cause,
        })?;
    Ok(bytes)
}

/// A loaded path and where it came from.
pub(crate) struct LoadedPath {
    /// The curve with its arc-length table.
    pub path: Path,
    /// The control points with their lines; `None` for the built-in spiral.
    pub points: Option<ControlPoints>,
    /// How to name the path to the user.
    pub name: String,
}

/// Reads `--path` (standard input for `-`, or takes the built-in spiral) and builds the curve. Repeated points are
/// reported on standard error: they are allowed, but the tangent vanishes near them.
pub(crate) fn load_path(args: &PathArgs) -> Result<LoadedPath> {
    let Some(file) = &args.path else {
        let curve = builtin::spiral_curve(args.closed);
        return Ok(LoadedPath {
            path: Path::new(curve),
            points: None,
            name: "the built-in spiral".to_owned(),
        });
    };
    let points = if is_standard_stream(file) {
        ControlPoints::parse_bytes(read_stdin()?, STDIN_NAME)?
    } else {
        ControlPoints::read(file)?
    };
    let curve = points.to_curve(args.closed)?;
    for r in points.repeated(args.closed) {
        eprintln!(
            "pathfollow: {}:{}: note: point repeats the one on line {}; the tangent vanishes near there",
            points.file, r.line, r.previous_line
        );
    }
    Ok(LoadedPath {
        path: Path::new(curve),
        name: points.file.clone(),
        points: Some(points),
    })
}

/// Reads `--model` (standard input for `-`, or takes the built-in plane). With
/// `relative_size`, the model is centred on its bounding box and scaled so that its largest
/// extent is that fraction of the diagonal of the path's bounding box.
pub(crate) fn load_model(
    file: Option<&std::path::Path>,
    path: &Path,
    relative_size: Option<f64>,
) -> Result<Mesh> {
    let model = read_model(file)?;
    Ok(match relative_size {
        Some(fraction) => model.mesh.sized_for_path(path, fraction),
        None => model.mesh,
    })
}

/// Reads `--model` as it is in its file (standard input for `-`), or the built-in plane.
pub(crate) fn read_model(file: Option<&std::path::Path>) -> Result<Model> {
    Ok(match file {
        Some(f) if is_standard_stream(f) => {
            Model::parse_obj_bytes(read_stdin()?, STDIN_NAME, None)?
        }
        Some(f) => Model::read_obj(f)?,
        None => Model::builtin_plane(),
    })
}
