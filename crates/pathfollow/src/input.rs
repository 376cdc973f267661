//! Loading what a command works on, with the built-in defaults.

use anyhow::Result;
use pathfollow_core::{Path, builtin};
use pathfollow_io::{ControlPoints, Model};

use crate::cli::PathArgs;

/// A loaded path and where it came from.
pub struct LoadedPath {
    /// The curve with its arc-length table.
    pub path: Path,
    /// The control points with their lines; `None` for the built-in spiral.
    pub points: Option<ControlPoints>,
    /// How to name the path to the user.
    pub name: String,
}

/// Reads `--path` (or takes the built-in spiral) and builds the curve. Repeated points are
/// reported on standard error: they are allowed, but the tangent vanishes near them.
pub fn load_path(args: &PathArgs) -> Result<LoadedPath> {
    let Some(file) = &args.path else {
        let curve = if args.closed {
            pathfollow_core::UniformCubicBSpline::new(builtin::spiral_points(), true)?
        } else {
            builtin::spiral()
        };
        return Ok(LoadedPath {
            path: Path::new(curve),
            points: None,
            name: "the built-in spiral".to_owned(),
        });
    };
    let points = ControlPoints::read(file)?;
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

/// Reads `--model` (or takes the built-in plane). With `relative_size`, the model is centred
/// on its bounding box and scaled so that its largest extent is that fraction of the
/// diagonal of the path's bounding box.
pub fn load_model(
    file: Option<&std::path::Path>,
    path: &Path,
    relative_size: Option<f64>,
) -> Result<Model> {
    let model = match file {
        Some(f) => Model::read_obj(f)?,
        None => Model::builtin_plane(),
    };
    Ok(match relative_size {
        Some(fraction) => model.sized_for_path(path, fraction),
        None => model,
    })
}
