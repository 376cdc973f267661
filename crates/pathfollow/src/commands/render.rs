//! `pathfollow render`: headless pictures of the scene: one PNG, a PNG sequence or a GIF.

use std::path::{Path as FilePath, PathBuf};

use anyhow::Result;
use glam::DVec3;
use pathfollow_core::compare::Along;
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::shot::{CameraRig, CameraSpec, Train};
use pathfollow_core::track::{Timing, key_times, params_at_times};
use pathfollow_render::drawing::PathOptions;
use pathfollow_render::encode::{GifWriter, Mp4Writer, png};
use pathfollow_render::overlay::{Grid, Layout, draw_annotations};
use pathfollow_render::{
    Camera, Overlays, Picture, Prepared, RenderTarget, Renderer, SceneBuilder, SceneOptions,
    TargetUse,
};

use crate::cli::{CameraArgs, ModelArgs, PathArgs, RenderArgs, TrainArgs};
use crate::input::{input_files, load_scene};
use crate::shots::{camera_rig, train};
use crate::usage::{OnPath, UsageError, check_on_path, one_standard_input};
use pathfollow_export::output::{is_standard_stream, write_output};

/// What `--out` asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Output {
    Png,
    Sequence,
    Gif,
    Mp4,
}

/// A render, checked: what every argument says, found before any file is read or the GPU
/// started, so that a usage error costs nothing.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RenderPlan {
    path: PathArgs,
    model: ModelArgs,
    model_size: f64,
    /// The options the methods are prepared with (the world up, the bank model).
    frames: FrameOptions,
    /// The scene of every view but for its methods.
    base: SceneOptions,
    layout: Layout,
    size: (u32, u32),
    output: Output,
    out: PathBuf,
    /// The one picture's `u` (a PNG).
    at: Option<f64>,
    /// What is checked once the path is read: the picture's `u`.
    on_path: Vec<OnPath>,
    /// The pictures of an animation: `--frames`, or `--duration` times `--fps`.
    pictures: usize,
    fps: f64,
    timing: Timing,
    /// `--camera` and `--fov`: the rig each view's camera is, instead of the framing one.
    camera: CameraArgs,
    /// `--objects` and `--spacing`.
    train: TrainArgs,
}

impl TryFrom<&RenderArgs> for RenderPlan {
    type Error = anyhow::Error;

    fn try_from(args: &RenderArgs) -> Result<Self> {
        one_standard_input(&args.path, &args.model)?;
        let output = output_kind(&args.out)?;
        if output == Output::Png && args.pictures.is_some() {
            return Err(UsageError(
                "--frames makes an animation: write a .gif or a NAME%04d.png sequence".into(),
            )
            .into());
        }
        let (width, height) = args.size;
        if output == Output::Mp4 && !(width.is_multiple_of(2) && height.is_multiple_of(2)) {
            // an odd size is the user's to fix: bad input
            return Err(UsageError(format!(
                "{}: {}",
                args.out.display(),
                pathfollow_render::encode::EncodeError::OddSize { width, height }
            ))
            .into());
        }
        let base = SceneOptions {
            methods: vec![args.method],
            axes: args.axes.model_axes().map_err(UsageError::from)?,
            path: PathOptions {
                control_polygon: !args.no_control_polygon,
                tangents_per_segment: args.tangents,
                thin: !args.every_line,
                tangent_scale: args.tangent_scale,
                grid: !args.no_grid,
                curve_color: args.curve_color.0,
            },
            view_from: args.view.map(DVec3::from_array),
            ribbon: args.ribbon,
            ribbon_width: args.ribbon_width,
            ..SceneOptions::default()
        };
        let methods = args.methods.clone().unwrap_or_else(|| Method::ALL.to_vec());
        let layout = if args.compare {
            Layout::Grid(methods)
        } else if args.overlay {
            Layout::Overlay(methods)
        } else {
            Layout::Single(args.method)
        };
        let pictures = args.pictures.map_or_else(
            || (args.duration * args.fps).round().max(1.0) as usize,
            |n| n as usize,
        );
        Ok(RenderPlan {
            path: args.path.clone(),
            model: args.model.clone(),
            model_size: args.model_size,
            frames: args.orientation.options(),
            base,
            layout,
            size: args.size,
            output,
            out: args.out.clone(),
            at: args.at,
            on_path: match (output, args.at) {
                (Output::Png, Some(u)) => vec![OnPath::At(vec![u])],
                _ => Vec::new(),
            },
            pictures,
            fps: args.fps,
            timing: args.timing,
            camera: args.camera.clone(),
            train: args.train.clone(),
        })
    }
}

fn output_kind(out: &FilePath) -> Result<Output> {
    if is_standard_stream(out) {
        return Err(UsageError(
            "--out -: render cannot write to standard output, its format comes from the name: give a NAME.png, NAME%04d.png, NAME.gif or NAME.mp4".to_owned(),
        )
        .into());
    }
    let name = out.to_string_lossy();
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") if name.contains('%') => {
            if sequence_name(&name, 0).is_none() {
                return Err(UsageError(format!(
                    "{name}: a sequence name holds one %d or %0Nd, e.g. frame%04d.png"
                ))
                .into());
            }
            Ok(Output::Sequence)
        }
        Some("png") => Ok(Output::Png),
        Some("gif") => Ok(Output::Gif),
        Some("mp4") => Ok(Output::Mp4),
        _ => Err(UsageError(format!(
            "{name}: the output must end in .png, %04d.png, .gif or .mp4"
        ))
        .into()),
    }
}

/// `frame%04d.png` with `index` filled in (`%d` and `%0Nd` are understood).
fn sequence_name(pattern: &str, index: usize) -> Option<String> {
    let start = pattern.find('%')?;
    let rest = &pattern[start + 1..];
    let end = rest.find('d')?;
    let spec = &rest[..end];
    let width: usize = if spec.is_empty() {
        0
    } else {
        spec.strip_prefix('0').unwrap_or(spec).parse().ok()?
    };
    if rest[end + 1..].contains('%') {
        return None;
    }
    Some(format!(
        "{}{:0width$}{}",
        &pattern[..start],
        index,
        &rest[end + 1..]
    ))
}

pub(crate) fn run(args: &RenderArgs) -> Result<()> {
    RenderPlan::try_from(args)?.run()
}

impl RenderPlan {
    /// Reads the files, starts the GPU and writes the picture or animation.
    pub(crate) fn run(&self) -> Result<()> {
        let (loaded, model) = load_scene(&self.path, &self.model, Some(self.model_size))?;
        let path = &loaded.path;
        // every method prepared once, and compare's samples where the curve is coloured
        let methods = EveryMethod::new(path, &self.frames);
        let along = Along::for_curve_color(&methods, self.base.path.curve_color);
        // compare's flips, which a coloured curve marks
        let flips = along
            .as_ref()
            .map(|_| pathfollow_core::influence::flips(&methods))
            .unwrap_or_default();
        let prepared = Prepared {
            methods: &methods,
            along: along.as_ref(),
            flips: &flips,
        };
        let train = train(&self.train, &model, self.base.axes);
        let base = SceneOptions {
            // the frame's axes seen from the seat are lines out of the picture's centre
            frame_axes: !matches!(self.camera.camera, Some(CameraSpec::Seat { .. })),
            ..self.base.clone()
        };
        let rig = camera_rig(&self.camera, &self.frames, self.timing)?;
        let views = Views::new(
            prepared,
            std::sync::Arc::new(model),
            &base,
            &self.layout,
            self.size,
            rig.map(|rig| (rig, self.camera.fov.to_radians())),
            train,
        );
        // the one check that needs the path, made before the GPU starts
        check_on_path(&self.on_path, path)?;
        let at = self.at.unwrap_or(0.5 * path.u_max());
        let mut renderer = Renderer::new()?;
        let (cell_width, cell_height) = views.cell_size();
        let mut target = renderer.target(cell_width, cell_height, TargetUse::Read)?;
        let inputs = input_files(&self.path, self.model.file.as_deref());
        if self.output == Output::Png {
            let fraction = pathfollow_core::shot::fraction_at(path, self.timing, at);
            let picture = views.picture_at(&mut renderer, &mut target, at, fraction)?;
            return Ok(write_output(Some(&self.out), &inputs, &png(&picture)?)?);
        }
        self.animate(path, &views, &mut renderer, &mut target, &inputs)
    }

    /// The animation: the object runs once along the path.
    fn animate(
        &self,
        path: &pathfollow_core::Path,
        views: &Views,
        renderer: &mut Renderer,
        target: &mut RenderTarget,
        inputs: &[&FilePath],
    ) -> Result<()> {
        let (width, height) = self.size;
        let (count, fps) = (self.pictures, self.fps);
        let duration = count as f64 / fps;
        let times: Vec<f64> = (0..count).map(|k| k as f64 / fps).collect();
        let times = if count == 1 {
            key_times(0.0, fps)
        } else {
            times
        };
        // the last picture shows the end of the path
        let span = if count > 1 {
            duration * (count - 1) as f64 / count as f64
        } else {
            duration
        };
        let us = params_at_times(path, self.timing, &times, span);
        let bar = progress_bar(count);
        let name = self.out.to_string_lossy().into_owned();
        let mut animation = match self.output {
            Output::Gif => Animation::Gif(GifWriter::new(width as u16, height as u16, fps)?),
            Output::Mp4 => Animation::Mp4(Box::new(Mp4Writer::new(width, height, fps)?)),
            Output::Png => Animation::Sequence { pattern: name },
            Output::Sequence => {
                // a numbered sequence is a folder's worth of files: its folder is made
                if let Some(folder) = self.out.parent().filter(|f| !f.as_os_str().is_empty()) {
                    std::fs::create_dir_all(folder).map_err(|e| {
                        anyhow::anyhow!(
                            "{}: cannot make the folder: {}",
                            folder.display(),
                            pathfollow_io::plain_cause(&e)
                        )
                    })?;
                }
                Animation::Sequence { pattern: name }
            }
        };
        for (k, (&u, &t)) in us.iter().zip(&times).enumerate() {
            let fraction = if span > 0.0 { (t / span).min(1.0) } else { 0.0 };
            let picture = views.picture_at(renderer, target, u, fraction)?;
            animation.add(k, &picture, inputs)?;
            bar.inc(1);
        }
        bar.finish_and_clear();
        if let Some(bytes) = animation.finish()? {
            write_output(Some(&self.out), inputs, &bytes)?;
        }
        Ok(())
    }
}

/// The views of a render: one scene builder each, with its camera, and the grid that puts
/// several side by side.
struct Views {
    builders: Vec<(SceneBuilder, Camera)>,
    /// A camera that moves with the object, with its vertical field of view (radians),
    /// instead of each view's framing camera.
    rig: Option<(CameraRig, f64)>,
    /// The object's followers.
    train: Option<Train>,
    grid: Option<Grid>,
    size: (u32, u32),
}

impl Views {
    fn new(
        prepared: Prepared<'_>,
        mesh: std::sync::Arc<pathfollow_core::mesh::Mesh>,
        base: &SceneOptions,
        layout: &Layout,
        size: (u32, u32),
        rig: Option<(CameraRig, f64)>,
        train: Option<Train>,
    ) -> Views {
        let (width, height) = size;
        let grid = layout.grid(width, height);
        let (w, h) = grid.map_or(size, |g| (g.cell_width, g.cell_height));
        let options = layout
            .views()
            .into_iter()
            .map(|methods| SceneOptions {
                methods,
                ..base.clone()
            })
            .collect();
        let builders = SceneBuilder::for_views(prepared, &mesh, options)
            .into_iter()
            .map(|builder| {
                let camera = builder.default_camera(f64::from(w) / f64::from(h));
                (builder, camera)
            })
            .collect();
        Views {
            builders,
            rig,
            train,
            grid,
            size,
        }
    }

    /// The size of one view's picture: a cell of the grid, or the whole picture.
    fn cell_size(&self) -> (u32, u32) {
        self.grid
            .map_or(self.size, |g| (g.cell_width, g.cell_height))
    }

    /// The picture of every view at `u`, `fraction` of the way through the run, each drawn
    /// into `target` (of the cell's size) in turn: exactly what a single render of each
    /// method at the cell's size gives, labelled and put side by side in a grid. A rig's
    /// camera follows each view's first method.
    fn picture_at(
        &self,
        renderer: &mut Renderer,
        target: &mut RenderTarget,
        u: f64,
        fraction: f64,
    ) -> Result<Picture> {
        let (w, h) = self.cell_size();
        let mut pictures = Vec::with_capacity(self.builders.len());
        for (builder, framing) in &self.builders {
            let camera = match &self.rig {
                Some((rig, fov)) => builder.rig_camera(rig, *fov, u, fraction),
                None => *framing,
            };
            let overlays = Overlays {
                train: self.train,
                ..Overlays::default()
            };
            renderer.draw(&builder.scene_with(u, camera, (w, h), &overlays), target)?;
            let mut picture = target.read()?;
            draw_annotations(&mut picture, builder.annotations(), &camera);
            pictures.push((builder.methods()[0], picture));
        }
        let Some(grid) = self.grid else {
            return Ok(pictures.pop().expect("one view").1);
        };
        let bar = self.builders[0].0.annotations().color_bar;
        Ok(grid.compose(&pictures, self.size.0, self.size.1, bar.as_ref()))
    }
}

/// An animation being written: its pictures go into an encoder, or each to its own PNG.
enum Animation {
    Gif(GifWriter),
    /// Boxed: the MP4 muxer's state is large.
    Mp4(Box<Mp4Writer>),
    /// Numbered PNG files, written as they come.
    Sequence {
        pattern: String,
    },
}

impl Animation {
    /// Adds picture number `index`.
    fn add(&mut self, index: usize, picture: &Picture, inputs: &[&FilePath]) -> Result<()> {
        match self {
            Animation::Gif(g) => g.add(picture)?,
            Animation::Mp4(m) => m.add(picture)?,
            Animation::Sequence { pattern } => {
                let file = sequence_name(pattern, index).expect("checked by output_kind");
                write_output(Some(FilePath::new(&file)), inputs, &png(picture)?)?;
            }
        }
        Ok(())
    }

    /// The encoded file of a GIF or MP4; `None` for a sequence, whose files are written.
    fn finish(self) -> Result<Option<Vec<u8>>> {
        Ok(match self {
            Animation::Gif(g) => Some(g.finish()?),
            Animation::Mp4(m) => Some((*m).finish()?),
            Animation::Sequence { .. } => None,
        })
    }
}

/// A progress bar on standard error for renders of many pictures (hidden when it is not a
/// terminal).
fn progress_bar(count: usize) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(count as u64);
    if count < 10 {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "rendering {bar:40} {pos}/{len} pictures, {eta} left",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

#[cfg(test)]
mod tests {
    use clap::Parser as _;

    use pathfollow_core::compare::Measure;

    use super::*;
    use crate::cli::{Cli, Command, defaults};

    /// The plan of `pathfollow render ARGS...`.
    fn plan(args: &[&str]) -> Result<RenderPlan> {
        let cli = Cli::try_parse_from(["pathfollow", "render"].iter().chain(args))?;
        let Some(Command::Render(args)) = cli.command else {
            anyhow::bail!("not a render")
        };
        RenderPlan::try_from(&args)
    }

    #[test]
    fn the_headless_animation_is_render_with_its_duration_and_file() {
        let headless = RenderPlan::try_from(&crate::cli::headless_render()).unwrap();
        let duration = defaults::HEADLESS_DURATION_S.to_string();
        let typed = plan(&["--duration", &duration, "--out", defaults::HEADLESS_FILE]);
        assert_eq!(headless, typed.unwrap());
        let pictures = (defaults::HEADLESS_DURATION_S * defaults::RENDER_FPS).round() as usize;
        assert_eq!(headless.pictures, pictures);
        assert_eq!(headless.out, PathBuf::from(defaults::HEADLESS_FILE));
        assert_eq!(headless.size, (640, 480));
        assert_eq!(headless.output, Output::Gif);
    }

    #[test]
    fn usage_errors_are_found_in_the_plan() {
        // the path named is never read: the plan fails first
        let missing = "/nonexistent/path.txt";
        for (args, says) in [
            (
                vec!["--frames", "3", "--out", "x.png"],
                "--frames makes an animation",
            ),
            (vec!["--size", "641x480", "--out", "x.mp4"], "even"),
            (vec!["--out", "x.jpg"], "must end in .png"),
            (vec!["--out", "f%s.png"], "one %d or %0Nd"),
            (vec!["--out", "-"], "cannot write to standard output"),
            (
                vec!["--forward", "+Y", "--up", "-Y", "--out", "x.png"],
                "axis",
            ),
        ] {
            let mut all = vec!["--path", missing];
            all.extend(args);
            let e = plan(&all).unwrap_err();
            assert!(e.is::<UsageError>(), "{all:?}: {e}");
            assert!(e.to_string().contains(says), "{all:?}: {e}");
        }
    }

    #[test]
    fn curve_colour_is_also_spelled_color() {
        let british = plan(&["--curve-colour", "twist", "--out", "x.png"]).unwrap();
        let american = plan(&["--curve-color", "twist", "--out", "x.png"]).unwrap();
        assert_eq!(british, american);
        assert_eq!(british.base.path.curve_color, Some(Measure::Twist));
    }

    #[test]
    fn the_default_size_is_the_size_flags_default() {
        assert_eq!(plan(&["--out", "x.png"]).unwrap().size, (640, 480));
    }

    #[test]
    fn sequence_names() {
        assert_eq!(sequence_name("f%04d.png", 7).as_deref(), Some("f0007.png"));
        assert_eq!(
            sequence_name("out/f%d.png", 12).as_deref(),
            Some("out/f12.png")
        );
        assert_eq!(sequence_name("f%4d.png", 3).as_deref(), Some("f0003.png"));
        assert_eq!(sequence_name("f%s.png", 3), None);
        assert_eq!(sequence_name("f%d%d.png", 3), None);
    }
}
