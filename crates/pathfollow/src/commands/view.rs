//! `pathfollow view` and the bare `pathfollow`: the viewer, or without a display a GIF of
//! the default animation.

use anyhow::Result;

use crate::cli::ViewArgs;
use crate::commands::render;
use pathfollow_viewer::{Source, ViewerOptions, display_available};

use pathfollow_export::output::write_output;

pub(crate) fn run(args: &ViewArgs) -> Result<()> {
    if !display_available() {
        anyhow::bail!(
            "no display: set DISPLAY or WAYLAND_DISPLAY to open the viewer, or use `pathfollow render`"
        );
    }
    run_viewer(ViewerOptions {
        path: args.path.path.clone().map(Source::File),
        closed: args.path.closed,
        model: args.model.file.clone().map(Source::File),
        quit_after: args.quit_after,
        no_antialiasing: args.no_antialiasing,
        method: args.method,
        compare: args.compare,
        chase: args.chase,
        at: args.at,
        curve_color: args.curve_color.0,
        ribbon: args.ribbon,
        no_tilt: args.path.no_tilt,
        screenshot: args.screenshot.is_some(),
        edit: args.edit,
        keys: args.keys.map(|k| (k as usize, args.way)),
        model_color: args.model.color,
        // the desktop reads them beside the model
        companions: Vec::new(),
    })
    .and_then(|png| match (&args.screenshot, png) {
        (Some(file), Some(png)) => Ok(write_output(Some(file), &[], &png)?),
        (Some(file), None) => Err(anyhow::anyhow!(
            "{}: the window's picture did not come",
            file.display()
        )),
        _ => Ok(()),
    })
}

/// Runs the viewer and says how many frames it drew; the window's picture where one was
/// asked for.
fn run_viewer(options: ViewerOptions) -> Result<Option<Vec<u8>>> {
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

/// The length of the bare command's animation where there is no display, seconds: longer
/// than `render`'s default, so that the built-in spiral flies by at an easy pace.
const HEADLESS_DURATION_S: f64 = 8.0;

/// The file the bare command writes where there is no display.
pub(crate) const HEADLESS_FILE: &str = "pathfollow.gif";

/// The bare `pathfollow`: the viewer with the built-in scene; without a display it says so
/// in one line, renders the default animation to `pathfollow.gif` here and names the file.
pub(crate) fn bare() -> Result<()> {
    if display_available() {
        return run_viewer(ViewerOptions::default()).map(|_| ());
    }
    eprintln!("pathfollow: no display, so no viewer: rendering the default animation instead");
    render::RenderPlan::default_animation(HEADLESS_DURATION_S, HEADLESS_FILE).run()?;
    println!("{HEADLESS_FILE}");
    Ok(())
}
