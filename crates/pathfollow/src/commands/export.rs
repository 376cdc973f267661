//! `pathfollow export`: the animation as glTF 2.0.

use std::path::PathBuf;

use anyhow::Result;
use pathfollow_core::frames::Method;
use pathfollow_export::Palette;
use pathfollow_export::keying::{SamplerInterpolation, Tolerance};
use pathfollow_export::{
    Container, ExportCamera, ExportError, ExportOptions, KeyCount, Shots, export,
};

use crate::cli::{CameraArgs, ExportArgs, ModelArgs, PathArgs, TrainArgs};
use crate::input::{input_files, load_scene};
use crate::shots::{camera_rig, train};
use crate::usage::{OnPath, UsageError, check_on_path, one_standard_input};
use pathfollow_export::output::{OutputFile, is_standard_stream, write_error};

/// The aspect of the exported camera: `render`'s default picture, 640x480.
const CAMERA_ASPECT: f64 = 4.0 / 3.0;

/// An `export`, checked: what every argument says, before any file is read.
#[derive(Debug, Clone)]
struct ExportPlan {
    path: PathArgs,
    model: ModelArgs,
    /// The model's size as a fraction of the path's diagonal; `None`: its own coordinates.
    model_size: Option<f64>,
    options: ExportOptions,
    /// The ribbon, and its width where given (else from the model as drawn).
    ribbon: Option<Option<f64>>,
    container: Container,
    out: PathBuf,
    /// What is checked once the path is read: `--tolerance-length`.
    on_path: Vec<OnPath>,
    /// `--camera`, `--fov`, `--objects`, `--spacing`.
    camera: CameraArgs,
    train: TrainArgs,
}

impl TryFrom<&ExportArgs> for ExportPlan {
    type Error = anyhow::Error;

    fn try_from(args: &ExportArgs) -> Result<Self> {
        one_standard_input(&args.path, &args.model)?;
        if is_standard_stream(&args.out) {
            return Err(UsageError(
                "--out -: export cannot write to standard output, its format comes from the name: give a NAME.glb or NAME.gltf".to_owned(),
            )
            .into());
        }
        let container = Container::from_file_name(&args.out).ok_or_else(|| {
            UsageError(format!(
                "{}: the output must end in .glb (binary) or .gltf (JSON)",
                args.out.display()
            ))
        })?;
        let mut methods = vec![args.method];
        if args.all_methods {
            methods.extend(Method::ALL.into_iter().filter(|&m| m != args.method));
        }
        let options = ExportOptions {
            // the colours of pathfollow's pictures
            palette: Palette::PATHFOLLOW,
            methods,
            frames: args.orientation.options(),
            axes: args.axes.model_axes().map_err(UsageError::from)?,
            duration: args.duration,
            fps: args.fps,
            timing: args.timing,
            with_path: args.with_path,
            curve_color: args.curve_color.0,
            tolerance: args.tolerance_deg.map(|angle_deg| Tolerance {
                angle_deg,
                length: args.tolerance_length,
                cubic: args.cubic,
            }),
            ..ExportOptions::default()
        };
        Ok(ExportPlan {
            ribbon: args.ribbon.then_some(args.ribbon_width),
            path: args.path.clone(),
            model: args.model.clone(),
            model_size: (!args.keep_model_size).then_some(args.model_size),
            options,
            container,
            out: args.out.clone(),
            camera: args.camera.clone(),
            train: args.train.clone(),
            on_path: args
                .tolerance_deg
                .and(args.tolerance_length)
                .map(OnPath::ToleranceLength)
                .into_iter()
                .collect(),
        })
    }
}

pub(crate) fn run(args: &ExportArgs) -> Result<()> {
    let plan = ExportPlan::try_from(args)?;
    let (loaded, model) = load_scene(&plan.path, &plan.model, plan.model_size)?;
    let mut options = plan.options.clone();
    // the ribbon's default width follows the model as it is drawn
    options.ribbon_width = plan.ribbon.map(|width| {
        width.unwrap_or_else(|| {
            2.0 * pathfollow_core::ribbon::default_half_width(&loaded.path, f64::from(model.size()))
        })
    });
    check_on_path(&plan.on_path, &loaded.path)?;
    options.shots = Shots {
        train: train(&plan.train, &model, options.axes),
        camera: camera_rig(&plan.camera, &options.frames, options.timing)?.map(|rig| {
            ExportCamera {
                rig,
                fov_y: plan.camera.fov.to_radians(),
                aspect: CAMERA_ASPECT,
            }
        }),
    };
    let inputs = input_files(&plan.path, plan.model.file.as_deref());
    let mut out = OutputFile::create(Some(&plan.out), &inputs)?;
    match export(&loaded.path, &model, &options, plan.container, &mut out) {
        Ok(counts) => {
            out.finish()?;
            if options.tolerance.is_some() {
                for count in &counts {
                    eprintln!("{}", key_line(count));
                }
            }
            Ok(())
        }
        Err(ExportError::Write(e)) => Err(write_error(&out, &e).into()),
        Err(e) => Err(e.into()),
    }
}

/// One channel's keys as the export reports them.
fn key_line(c: &KeyCount) -> String {
    let kind = match c.interpolation {
        SamplerInterpolation::Linear => "LINEAR",
        SamplerInterpolation::Cubic => "CUBICSPLINE",
    };
    let channel = if c.channel == "translation" {
        "translation".to_owned()
    } else {
        format!("{} rotation", c.channel)
    };
    let mut line = format!(
        "keys: {channel}: {} {kind} of {} uniform ({:.1}x fewer)",
        c.keys,
        c.uniform,
        c.uniform as f64 / c.keys as f64
    );
    if let Some(cubic) = c.cubic_keys {
        line += &format!("; LINEAR needs {}, CUBICSPLINE {}", c.linear_keys, cubic);
    }
    if let Some(first) = c.over_tolerance.first_s {
        line += &format!(
            "; over the tolerance at {} where keys as close as f32 times allow still leave more (a flip, or a turn too fast for the key times), the first at {first:.3} s",
            match c.over_tolerance.places {
                1 => "1 place".to_owned(),
                n => format!("{n} places"),
            }
        );
    }
    line
}
