//! `pathfollow export`: the animation as glTF 2.0.

use anyhow::Result;
use pathfollow_core::frames::Method;
use pathfollow_export::{Container, ExportError, ExportOptions, export_to};

use crate::UsageError;
use crate::cli::ExportArgs;
use crate::input::{input_files, load_model, load_path, require_single_precision};
use crate::output::{OutputFile, is_standard_stream, write_error};

pub(crate) fn run(args: &ExportArgs) -> Result<()> {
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
    let axes = args.axes.model_axes()?;
    let loaded = load_path(&args.path)?;
    require_single_precision(&loaded)?;
    let model = load_model(
        args.model.as_deref(),
        &loaded.path,
        (!args.keep_model_size).then_some(args.model_size),
    )?;
    let mut methods = vec![args.method];
    if args.all_methods {
        methods.extend(Method::ALL.into_iter().filter(|&m| m != args.method));
    }
    let options = ExportOptions {
        methods,
        frames: args.frames.options(),
        axes,
        duration: args.duration,
        fps: args.fps,
        timing: args.timing,
        with_path: args.with_path,
        curve_colour: args.curve_colour.0,
        ..ExportOptions::default()
    };
    let inputs = input_files(&args.path, args.model.as_deref());
    let mut out = OutputFile::create(Some(&args.out), &inputs)?;
    match export_to(&loaded.path, &model, &options, container, &mut out) {
        Ok(()) => out.finish(),
        Err(ExportError::Write(e)) => Err(write_error(&out, &e)),
        Err(e) => Err(e.into()),
    }
}
