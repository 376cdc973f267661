//! `--camera`, `--objects` and `--spacing` made into core's rig and train once the files
//! are read: the camera path's file loaded as `--path` is, the train's spacing from the
//! model.

use anyhow::{Context as _, Result};
use pathfollow_core::FrameOptions;
use pathfollow_core::axes::ModelAxes;
use pathfollow_core::mesh::Mesh;
use pathfollow_core::shot::{CameraPath, CameraRig, CameraSpec, Train};
use pathfollow_core::track::Timing;

use crate::cli::{CameraArgs, PathArgs, TrainArgs};
use crate::input::load_path;

/// The rig `--camera` names, its second path (if any) read and its methods prepared with
/// `options`, moving by `timing`; `None` without `--camera`.
pub(crate) fn camera_rig(
    args: &CameraArgs,
    options: &FrameOptions,
    timing: Timing,
) -> Result<Option<CameraRig>> {
    let Some(choice) = &args.camera else {
        return Ok(None);
    };
    let CameraSpec::Path { file, look } = choice else {
        return Ok(choice.rig());
    };
    let loaded = load_path(&PathArgs {
        path: Some(file.into()),
        ..PathArgs::default()
    })
    .context("--camera path")?;
    let camera = CameraPath::new(&loaded.path, options, timing, *look);
    Ok(Some(CameraRig::Path(camera)))
}

/// The train `--objects` and `--spacing` ask for, of `mesh` (as it is drawn, its own
/// `axes`); `None` without `--objects`.
pub(crate) fn train(args: &TrainArgs, mesh: &Mesh, axes: ModelAxes) -> Option<Train> {
    let count = args.objects? as usize;
    let spacing = args
        .spacing
        .unwrap_or_else(|| Train::default_spacing(mesh, axes.to_canonical()));
    Train::new(count, spacing)
}
