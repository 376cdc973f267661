//! `pathfollow view` and the bare `pathfollow`: the viewer, or without a display a GIF of
//! the default animation.

use std::path::Path;

use anyhow::Result;
use pathfollow_core::frames::Method;
use pathfollow_core::track::{Timing, params_at_times};
use pathfollow_render::encode::GifWriter;
use pathfollow_render::{Renderer, SceneBuilder, SceneOptions};

use crate::cli::ViewArgs;
use crate::output::write_output;
use crate::viewer::{ViewerOptions, display_available, run as run_viewer};

pub fn run(args: &ViewArgs) -> Result<()> {
    if !display_available() {
        anyhow::bail!(
            "no display: set DISPLAY or WAYLAND_DISPLAY to open the viewer, or use `pathfollow render`"
        );
    }
    run_viewer(ViewerOptions {
        path: args.path.path.clone(),
        closed: args.path.closed,
        model: args.model.clone(),
        quit_after: args.quit_after,
        no_antialiasing: args.no_antialiasing,
        method: args.method,
        compare: args.compare,
        chase: args.chase,
    })
}

/// The file the bare command writes where there is no display.
pub const HEADLESS_FILE: &str = "pathfollow.gif";

/// The bare `pathfollow`: the viewer with the built-in scene; without a display it says so
/// in one line, renders the default animation to `pathfollow.gif` here and names the file.
pub fn bare() -> Result<()> {
    if display_available() {
        return run_viewer(ViewerOptions::default());
    }
    eprintln!("pathfollow: no display, so no viewer: rendering the default animation instead");
    let path = pathfollow_core::Path::new(pathfollow_core::builtin::spiral());
    let (lo, hi) = path.curve().bounding_box();
    let model = pathfollow_io::Model::builtin_plane()
        .centred_and_scaled((0.14 * (hi - lo).length()) as f32);
    let options = SceneOptions {
        methods: vec![Method::Rmf],
        ..SceneOptions::default()
    };
    let (w, h, fps, frames) = (640u32, 480u32, 15.0, 120usize);
    let mut builder = SceneBuilder::new(&path, &model, options);
    let camera = builder.default_camera(f64::from(w) / f64::from(h));
    let mut renderer = Renderer::new()?;
    let times: Vec<f64> = (0..frames).map(|k| k as f64 / fps).collect();
    let span = (frames - 1) as f64 / fps;
    let mut gif = GifWriter::new(w as u16, h as u16, fps).map_err(anyhow::Error::msg)?;
    for u in params_at_times(&path, Timing::Speed, &times, span) {
        gif.add(&renderer.render(&builder.scene_at(u, camera), w, h)?)
            .map_err(anyhow::Error::msg)?;
    }
    let bytes = gif.finish().map_err(anyhow::Error::msg)?;
    write_output(Some(Path::new(HEADLESS_FILE)), &[], &bytes)?;
    println!("{HEADLESS_FILE}");
    Ok(())
}
