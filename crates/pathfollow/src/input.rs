//! Loading what a command works on, with the built-in defaults.

use std::io::Read as _;
use std::path::Path as FilePath;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Result;
use pathfollow_core::mesh::Mesh;
use pathfollow_io::scene::{NamedBytes, PathRequest, SceneRequest};
use pathfollow_io::{InputError, Model};

use crate::cli::{ModelArgs, PathArgs};
use pathfollow_export::output::is_standard_stream;

/// How standard input is named in messages (`<stdin>:7: expected 3 numbers`).
pub(crate) const STDIN_NAME: &str = "<stdin>";

/// The files a run reads (`--path`, `--model`), which no output may be written over: built
/// here for every command.
pub(crate) fn input_files<'a>(
    path: &'a PathArgs,
    model: Option<&'a FilePath>,
) -> Vec<&'a FilePath> {
    path.path.as_deref().into_iter().chain(model).collect()
}

/// How to name an input file to the user: as given, or `<stdin>` for `-`.
pub(crate) fn display_name(file: &FilePath) -> String {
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
        // the plans refuse two flags of `-` (`usage::one_standard_input`)
        anyhow::bail!("standard input was read already");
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

pub(crate) use pathfollow_io::scene::LoadedPath;

/// The request of `--path`, `--closed` and `--no-tilt` for `file`, its bytes.
fn path_request<'a>(args: &PathArgs, file: Option<&'a NamedBytes>) -> PathRequest<'a> {
    PathRequest {
        file,
        closed: args.closed,
        no_tilt: args.no_tilt,
        through: args.through,
    }
}

/// Prints `notes` on standard error: allowed, but worth knowing.
fn tell(notes: &[String]) {
    for note in notes {
        eprintln!("pathfollow: {note}");
    }
}

/// Reads `--path` (standard input for `-`, or takes the built-in spiral) and builds the
/// curve. Repeated points are reported on standard error: they are allowed, but the tangent
/// vanishes near them.
pub(crate) fn load_path(args: &PathArgs) -> Result<LoadedPath> {
    let file = args.path.as_deref().map(read_input).transpose()?;
    let loaded = pathfollow_io::scene::load_path(&path_request(args, file.as_ref()))?;
    tell(&loaded.notes);
    Ok(loaded)
}

/// Reads `--path` and `--model` together as every front end does
/// ([`pathfollow_io::scene::load_scene`]): the path refused where single precision cannot
/// draw it, the model (or the built-in plane) in `--model-colour` where one is given, with
/// `relative_size` centred on its bounding box and scaled so that its largest extent is
/// that fraction of the diagonal of the path's bounding box. The notes of both go to
/// standard error.
pub(crate) fn load_scene(
    path: &PathArgs,
    model: &ModelArgs,
    relative_size: Option<f64>,
) -> Result<(LoadedPath, Mesh)> {
    let path_file = path.path.as_deref().map(read_input).transpose()?;
    let model_file = model.file.as_deref().map(read_input).transpose()?;
    let loaded = pathfollow_io::scene::load_scene(&SceneRequest {
        path: path_request(path, path_file.as_ref()),
        model: model_file.as_ref(),
        at_hand: &[],
        model_size: relative_size,
        model_color: model.color,
    })?;
    tell(&loaded.notes);
    Ok((loaded.path, loaded.mesh))
}

/// The bytes of an input file (standard input for `-`), named as the user named it.
pub(crate) fn read_input(file: &FilePath) -> Result<NamedBytes> {
    if is_standard_stream(file) {
        return Ok(NamedBytes {
            name: STDIN_NAME.to_owned(),
            bytes: read_stdin()?,
        });
    }
    Ok(NamedBytes::read_file(file)?)
}

/// Reads `--model` as it is in its file (standard input for `-`), or the built-in plane;
/// its notes (a material library not found, lines left out) go to standard error.
pub(crate) fn read_model(file: Option<&FilePath>) -> Result<Model> {
    let bytes = file.map(read_input).transpose()?;
    let model = pathfollow_io::scene::load_model(bytes.as_ref(), &[])?;
    tell(&model.notes);
    Ok(model)
}
