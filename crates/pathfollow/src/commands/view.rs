//! `pathfollow view` and the bare `pathfollow`: the viewer, or without a display a GIF of
//! the default animation.

use std::path::PathBuf;

use anyhow::Result;

use crate::cli::{CameraArgs, ViewArgs, defaults};
use crate::commands::render;
use crate::shots::camera_rig;
use crate::usage::UsageError;
use pathfollow_core::FrameOptions;
use pathfollow_core::track::Timing;
use pathfollow_viewer::{Source, ViewerError, ViewerOptions};

use pathfollow_export::output::write_output;

/// A `view`, checked: what the viewer opens and how, and where its picture goes.
#[derive(Debug, Clone)]
struct ViewPlan {
    options: ViewerOptions,
    screenshot: Option<PathBuf>,
    /// `--camera` (its second path read when the viewer starts) and `--fov`.
    camera: CameraArgs,
}

impl From<&ViewArgs> for ViewPlan {
    fn from(args: &ViewArgs) -> Self {
        let options = ViewerOptions {
            path: args.path.path.clone().map(Source::File),
            closed: args.path.closed,
            model: args.model.file.clone().map(Source::File),
            quit_after: args.quit_after,
            no_antialiasing: args.no_antialiasing,
            method: args.method,
            compare: args.compare,
            chase: args.chase,
            // made by `run`: a camera on a second path reads its file
            camera: None,
            fov_deg: Some(args.camera.fov),
            objects: args.train.objects.unwrap_or(1),
            spacing: args.train.spacing,
            at: args.at,
            curve_color: args.curve_color.0,
            ribbon: args.ribbon,
            no_tilt: args.path.no_tilt,
            through: args.path.through,
            screenshot: args.screenshot.is_some(),
            edit: args.edit,
            keys: args.keys.map(|k| (k as usize, args.way)),
            model_color: args.model.color,
            // the desktop reads them beside the model
            companions: Vec::new(),
            // the command line checked every argument already
            notes: Vec::new(),
        };
        ViewPlan {
            options,
            screenshot: args.screenshot.clone(),
            camera: args.camera.clone(),
        }
    }
}

pub(crate) fn run(args: &ViewArgs) -> Result<()> {
    let mut plan = ViewPlan::from(args);
    // the viewer plays at constant speed: a camera on a second path keeps its own
    plan.options.camera = camera_rig(&plan.camera, &FrameOptions::default(), Timing::Speed)?;
    let png = match run_viewer(plan.options) {
        Err(ViewerError::NoDisplay(display)) => {
            // the environment's doing, like a bad argument: one line and status 2
            return Err(UsageError(match display {
                Some(display) => format!(
                    "no display: {display} cannot be opened; start that display, set DISPLAY to one that runs, or use `pathfollow render`"
                ),
                None => "no display: set DISPLAY or WAYLAND_DISPLAY to open the viewer, or use `pathfollow render`".into(),
            })
            .into());
        }
        other => other?,
    };
    match (&plan.screenshot, png) {
        (Some(file), Some(png)) => Ok(write_output(Some(file), &[], &png)?),
        (Some(file), None) => Err(anyhow::anyhow!(
            "{}: the window's picture did not come",
            file.display()
        )),
        _ => Ok(()),
    }
}

/// Runs the viewer and says how many frames it drew; the window's picture where one was
/// asked for.
fn run_viewer(options: ViewerOptions) -> Result<Option<Vec<u8>>, ViewerError> {
    let outcome = pathfollow_viewer::run(options)?;
    if outcome.frames > 0 {
        eprintln!(
            "pathfollow view: drew {} frames in {:.1} s ({:.1} frames/s) on {}",
            outcome.frames,
            outcome.seconds,
            outcome.frames as f64 / outcome.seconds.max(1e-9),
            outcome.adapter
        );
    }
    if outcome.drag_frames > 0 {
        eprintln!(
            "pathfollow view: {} frames while dragging points in {:.1} s ({:.1} frames/s)",
            outcome.drag_frames,
            outcome.drag_seconds,
            outcome.drag_frames as f64 / outcome.drag_seconds.max(1e-9)
        );
    }
    Ok(outcome.screenshot)
}

/// The bare `pathfollow`: the viewer with the built-in scene; where no window can open (no
/// display, or one that cannot be reached) it says why in one line, renders the default
/// animation to `pathfollow.gif` here and names the file.
pub(crate) fn bare() -> Result<()> {
    match run_viewer(ViewerOptions::default()) {
        Err(ViewerError::NoDisplay(display)) => match display {
            Some(display) => eprintln!(
                "pathfollow: no display ({display} cannot be opened): rendering the default animation instead"
            ),
            None => eprintln!(
                "pathfollow: no display, so no viewer: rendering the default animation instead"
            ),
        },
        other => return Ok(other.map(|_| ())?),
    }
    render::run(&crate::cli::headless_render())?;
    println!("{}", defaults::HEADLESS_FILE);
    Ok(())
}
