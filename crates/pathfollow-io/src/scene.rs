//! A scene from what the user gave: a path (control points, or the assignment's spiral) and
//! a model (OBJ or STL, or pathfollow's plane), with the notes and checks every front end shares:
//! the command line, the desktop viewer and the web page all load through here.

use std::path::Path as FilePath;

use pathfollow_core::mesh::{
    MAX_SINGLE_PRECISION_EXTENT, MIN_SINGLE_PRECISION_EXTENT, Mesh, fits_single_precision,
};
use pathfollow_core::{Path, builtin};

use crate::{ControlPoints, InputError, Model};

/// A file's name (as the user named it) and its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NamedBytes {
    /// How to name the file in messages.
    pub name: String,
    /// What it holds.
    pub bytes: Vec<u8>,
}

impl NamedBytes {
    /// Reads the file `path`, named as the user gave it.
    ///
    /// # Errors
    ///
    /// [`InputError::Read`] naming the file and why it cannot be read.
    pub fn read_file(path: &FilePath) -> Result<NamedBytes, InputError> {
        let name = path.display().to_string();
        match std::fs::read(path) {
            Ok(bytes) => Ok(NamedBytes { name, bytes }),
            Err(cause) => Err(InputError::Read { file: name, cause }),
        }
    }
}

/// A loaded path and where it came from.
#[derive(Debug, Clone)]
pub struct LoadedPath {
    /// The curve with its arc-length table.
    pub path: Path,
    /// The control points with their lines; `None` for the built-in spiral.
    pub points: Option<ControlPoints>,
    /// How to name the path to the user.
    pub name: String,
    /// Notes for the user (`FILE:LINE: note: ...`): allowed, but worth knowing.
    pub notes: Vec<String>,
    /// Where the file's points are through points ([`PathRequest::through`]): the largest
    /// distance from one to the control point that carries it
    /// ([`through::largest_excursion`](pathfollow_core::through::largest_excursion)).
    pub through_excursion: Option<f64>,
    /// Where the file's points are through points: those points, as read (with their tilts
    /// unless the request had `no_tilt`); `points` holds the control points solved for.
    pub through_points: Option<ControlPoints>,
}

/// Which path to load and how: the control-point file (the assignment's spiral for
/// `None`), open or closed, with its tilts or without.
#[derive(Debug, Clone, Copy, Default)]
pub struct PathRequest<'a> {
    /// The control-point file; `None`: the built-in spiral.
    pub file: Option<&'a NamedBytes>,
    /// Wrap the control polygon.
    pub closed: bool,
    /// Ignore the file's tilts (a fourth column).
    pub no_tilt: bool,
    /// The file's points are points the curve passes through, at `u = 0, 1, 2, …`, rather
    /// than control points ([`pathfollow_core::through`]); the built-in spiral's too.
    pub through: bool,
}

/// The path `request` names, with the file's tilts where it has a fourth column (unless
/// `no_tilt`). Repeated points are allowed and give a note each: the tangent vanishes near
/// them.
///
/// # Errors
///
/// [`InputError`] naming the file and the line for what is not a control-point file, too
/// few points or coordinates out of range.
///
/// # Examples
///
/// ```
/// use pathfollow_io::scene::{NamedBytes, PathRequest, load_path};
///
/// let file = NamedBytes { name: "p.txt".into(), bytes: b"0 0 0\n1 0 0\n1 0 0\n2 1 0\n3 0 0\n".to_vec() };
/// let loaded = load_path(&PathRequest { file: Some(&file), ..PathRequest::default() })?;
/// assert_eq!(loaded.path.curve().segment_count(), 2);
/// assert_eq!(loaded.notes, ["p.txt:3: note: point repeats the one on line 2; the tangent vanishes near there"]);
/// assert_eq!(load_path(&PathRequest::default())?.name, "the built-in spiral");
/// # Ok::<(), pathfollow_io::InputError>(())
/// ```
pub fn load_path(request: &PathRequest<'_>) -> Result<LoadedPath, InputError> {
    let mut loaded = read_path(request.file, request.closed, request.through)?;
    if request.no_tilt {
        loaded.path = loaded.path.without_tilt();
        if let Some(t) = &mut loaded.through_points {
            t.tilts = None;
        }
    }
    Ok(loaded)
}

/// The path of `file` as [`load_path`] reads it, with its tilts; its points through points
/// where `through`.
fn read_path(
    file: Option<&NamedBytes>,
    closed: bool,
    through: bool,
) -> Result<LoadedPath, InputError> {
    let points = match file {
        Some(file) => ControlPoints::parse_bytes(file.bytes.clone(), &file.name)?,
        None if through => ControlPoints {
            file: "the built-in spiral".to_owned(),
            points: builtin::spiral_curve(closed).control_points().to_vec(),
            lines: Vec::new(),
            tilts: None,
        },
        None => {
            return Ok(LoadedPath {
                path: Path::new(builtin::spiral_curve(closed)),
                points: None,
                name: "the built-in spiral".to_owned(),
                notes: Vec::new(),
                through_excursion: None,
                through_points: None,
            });
        }
    };
    let (points, through_excursion, through_points) = if through {
        let control = points.through(closed)?;
        let excursion =
            pathfollow_core::through::largest_excursion(&points.points, &control.points);
        (control, Some(excursion), Some(points))
    } else {
        (points, None, None)
    };
    let path = points.to_path(closed, true)?;
    let notes = points
        .repeated(closed)
        .iter()
        .map(|r| {
            format!(
                "{}:{}: note: point repeats the one on line {}; the tangent vanishes near there",
                points.file, r.line, r.previous_line
            )
        })
        .collect();
    Ok(LoadedPath {
        path,
        name: points.file.clone(),
        points: Some(points),
        notes,
        through_excursion,
        through_points,
    })
}

/// The model of `file` (pathfollow's plane for `None`), as it is in its file, in the format
/// its name says ([`model_format`]); a name that says none (standard input) is STL or glTF
/// where its bytes are, else OBJ. The files it names (a glTF's buffers, an OBJ's material
/// libraries) are taken from `at_hand` by their file name (the page's dropped files), else
/// read from its folder, never outside it (not on the web).
///
/// # Errors
///
/// [`InputError`] naming the file and the line.
pub fn load_model(file: Option<&NamedBytes>, at_hand: &[NamedBytes]) -> Result<Model, InputError> {
    let Some(f) = file else {
        return Ok(Model::builtin_plane());
    };
    let resolve = |uri: &str| {
        let name = uri.rsplit('/').next().unwrap_or(uri);
        match at_hand.iter().find(|h| base_name(&h.name) == name) {
            Some(h) => Ok(h.bytes.clone()),
            None if cfg!(target_arch = "wasm32") => Err(format!(
                "needs {uri}: open it together with the model (both in one drop or pick)"
            )),
            None => beside(&f.name, uri),
        }
    };
    // by its name, else by its content (standard input): STL's or a GLB's, else OBJ; a
    // file of another kind, or of control points, is named as such
    if f.bytes.is_empty() {
        return Err(InputError::file(
            &f.name,
            "an empty file, not a model; pathfollow reads OBJ, STL, glTF and GLB",
        ));
    }
    if matches!(model_format(&f.name), None | Some(ModelFormat::Obj)) {
        if let Some(kind) = other_kind(&f.bytes) {
            return Err(InputError::file(
                &f.name,
                format!("not a model ({kind}); pathfollow reads OBJ, STL, glTF and GLB"),
            ));
        }
        if holds_control_points(&f.bytes) {
            return Err(InputError::file(
                &f.name,
                "not a model: it holds control points (numbers only, no `v` or `f` lines); give it as the path",
            ));
        }
    }
    match model_format(&f.name) {
        Some(ModelFormat::Stl) => Model::parse_stl_bytes(&f.bytes, &f.name),
        Some(ModelFormat::Gltf) => Model::parse_gltf_bytes(&f.bytes, &f.name, &resolve),
        Some(ModelFormat::Obj) => Model::parse_obj_bytes(f.bytes.clone(), &f.name, &resolve),
        None if crate::stl::looks_like_stl(&f.bytes) => Model::parse_stl_bytes(&f.bytes, &f.name),
        None if f.bytes.starts_with(b"glTF") => {
            Model::parse_gltf_bytes(&f.bytes, &f.name, &crate::model::no_files)
        }
        None => Model::parse_obj_bytes(f.bytes.clone(), &f.name, &crate::model::no_files),
    }
}

/// What kind of file `bytes` are by their first bytes, where that is one people give as a
/// model by mistake (a picture, a document, an archive).
fn other_kind(bytes: &[u8]) -> Option<&'static str> {
    const KINDS: [(&[u8], &str); 7] = [
        (b"\x89PNG", "a PNG image"),
        (b"\xFF\xD8\xFF", "a JPEG image"),
        (b"GIF8", "a GIF image"),
        (b"BM", "a BMP image"),
        (b"%PDF", "a PDF document"),
        (b"PK\x03\x04", "a ZIP archive"),
        (b"\x1F\x8B", "a gzip archive"),
    ];
    KINDS
        .iter()
        .find(|(magic, _)| bytes.starts_with(magic))
        .map(|(_, kind)| *kind)
}

/// Whether `bytes` read as a file of control points: text whose every line (but comments and
/// blank ones) is three or four numbers, at least one such line.
fn holds_control_points(bytes: &[u8]) -> bool {
    let Ok(text) = std::str::from_utf8(&bytes[..bytes.len().min(64 * 1024)]) else {
        return false;
    };
    let mut lines = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .peekable();
    lines.peek().is_some()
        && lines.all(|l| {
            let fields: Vec<&str> = l
                .split([' ', '\t', ',', ';'])
                .filter(|f| !f.is_empty())
                .collect();
            (3..=4).contains(&fields.len()) && fields.iter().all(|f| f.parse::<f64>().is_ok())
        })
}

/// The relative addresses of the files a model names, for a front end that must fetch them
/// before [`load_model`] (the page, from the model's site): a `.gltf`'s external buffers
/// (not `data:` URIs), an OBJ's `mtllib` libraries; none for others, or where the model
/// cannot be read (loading it then says why). Addresses that leave the model's folder are
/// left out ([`load_model`] refuses them by name).
///
/// # Examples
///
/// ```
/// use pathfollow_io::scene::{NamedBytes, files_named_by};
///
/// let obj = NamedBytes { name: "m/plane.obj".into(), bytes: b"mtllib a.mtl b.mtl\nmtllib ../x.mtl\n".to_vec() };
/// assert_eq!(files_named_by(&obj), ["a.mtl", "b.mtl"]);
/// ```
#[must_use]
pub fn files_named_by(model: &NamedBytes) -> Vec<String> {
    let named: Vec<String> = match model_format(&model.name) {
        Some(ModelFormat::Gltf) => gltf::Gltf::from_slice_without_validation(&model.bytes)
            .map(|g| {
                g.buffers()
                    .filter_map(|b| match b.source() {
                        gltf::buffer::Source::Uri(uri) if !uri.starts_with("data:") => {
                            Some(crate::gltf_model::decoded_uri(uri))
                        }
                        _ => None,
                    })
                    .collect()
            })
            .unwrap_or_default(),
        Some(ModelFormat::Obj) => String::from_utf8_lossy(&model.bytes)
            .lines()
            .filter_map(|l| l.trim_start().strip_prefix("mtllib"))
            .filter(|rest| rest.starts_with(char::is_whitespace))
            .flat_map(|rest| {
                rest.split_whitespace()
                    .map(str::to_owned)
                    .collect::<Vec<_>>()
            })
            .collect(),
        _ => Vec::new(),
    };
    named.into_iter().filter(|u| is_confined(u)).collect()
}

/// The last part of a file's name (after its folders).
fn base_name(name: &str) -> &str {
    name.rsplit(['/', '\\']).next().unwrap_or(name)
}

/// Whether a file of this name is one a model names rather than a model or a path: a glTF
/// buffer (`.bin`) or an OBJ material library (`.mtl`).
#[must_use]
pub fn is_model_companion(name: &str) -> bool {
    FilePath::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("bin") || e.eq_ignore_ascii_case("mtl"))
}

/// The bytes of `uri`, a glTF buffer's or an OBJ material library's relative address, read
/// from the folder of the model `model` (a file name): never outside it (no absolute
/// address, no `..`).
pub(crate) fn beside(model: &str, uri: &str) -> Result<Vec<u8>, String> {
    if !is_confined(uri) {
        return Err(format!(
            "{uri}: a file the model needs must be beside it, not outside its folder"
        ));
    }
    let path = FilePath::new(model)
        .parent()
        .unwrap_or(FilePath::new(""))
        .join(uri);
    std::fs::read(&path).map_err(|e| {
        format!(
            "needs {}, beside it: cannot read it: {}",
            path.display(),
            crate::plain_cause(&e)
        )
    })
}

/// Whether `uri` names a file in the model's folder or below it: relative, no `..`, no
/// scheme.
fn is_confined(uri: &str) -> bool {
    !uri.contains("://")
        && FilePath::new(uri)
            .components()
            .all(|c| matches!(c, std::path::Component::Normal(_)))
}

/// The model formats read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelFormat {
    /// Wavefront OBJ (`.obj`).
    Obj,
    /// STL, binary or ASCII (`.stl`).
    Stl,
    /// glTF 2.0 (`.gltf`, `.glb`).
    Gltf,
}

/// The model format a file's name says (its extension, any case); `None` for another name.
#[must_use]
pub fn model_format(name: &str) -> Option<ModelFormat> {
    let extension = FilePath::new(name)
        .extension()?
        .to_str()?
        .to_ascii_lowercase();
    match extension.as_str() {
        "obj" => Some(ModelFormat::Obj),
        "stl" => Some(ModelFormat::Stl),
        "gltf" | "glb" => Some(ModelFormat::Gltf),
        _ => None,
    }
}

/// What a front end shows: a path and a model, loaded together.
#[derive(Debug, Clone, Copy, Default)]
pub struct SceneRequest<'a> {
    /// The path.
    pub path: PathRequest<'a>,
    /// The model file; `None`: pathfollow's plane.
    pub model: Option<&'a NamedBytes>,
    /// The files the model names, at hand (the page's dropped or fetched files).
    pub at_hand: &'a [NamedBytes],
    /// The model's largest extent as a fraction of the diagonal of the path's bounding
    /// box; `None`: as it is in its file.
    pub model_size: Option<f64>,
    /// The model drawn in this one colour (linear RGBA) instead of its own.
    pub model_color: Option<glam::Vec4>,
}

/// A path and a model loaded together ([`load_scene`]).
#[derive(Debug, Clone)]
pub struct LoadedScene {
    /// The path and where it came from.
    pub path: LoadedPath,
    /// The model's mesh, centred and sized as asked, painted where asked.
    pub mesh: Mesh,
    /// The path's notes, then the model's.
    pub notes: Vec<String>,
}

/// The scene `request` names, as every front end loads it: the path ([`load_path`]),
/// refused where single precision cannot draw it ([`require_single_precision`]), then the
/// model ([`load_model`]), sized for the path ([`sized_mesh`]) and painted in
/// `model_color` where one is given.
///
/// # Errors
///
/// [`InputError`] naming the file and the line, the path's first.
pub fn load_scene(request: &SceneRequest<'_>) -> Result<LoadedScene, InputError> {
    let path = load_path(&request.path)?;
    require_single_precision(&path)?;
    let model = load_model(request.model, request.at_hand)?;
    let mut notes = path.notes.clone();
    notes.extend(model.notes.iter().cloned());
    let mesh = sized_mesh(model, &path.path, request.model_size);
    let mesh = match request.model_color {
        Some(color) => mesh.painted(color),
        None => mesh,
    };
    Ok(LoadedScene { path, mesh, notes })
}

/// `model`'s mesh sized for `path` (`Some(fraction)` of its bounding-box diagonal), or as it
/// is (`None`).
#[must_use]
pub fn sized_mesh(model: Model, path: &Path, relative_size: Option<f64>) -> Mesh {
    match relative_size {
        Some(fraction) => model.mesh.sized_for_path(path, fraction),
        None => model.mesh,
    }
}

/// Refuses a path that single precision cannot draw or export (renderers and glTF work in
/// `f32`; the engine's own `f64` math goes much further).
///
/// # Errors
///
/// [`InputError::File`] naming the path.
pub fn require_single_precision(loaded: &LoadedPath) -> Result<(), InputError> {
    if fits_single_precision(&loaded.path) {
        return Ok(());
    }
    Err(InputError::File {
        file: loaded.name.clone(),
        message: format!(
            "the path's size is outside what can be drawn or exported in single precision \
             (coordinates and extent from {MIN_SINGLE_PRECISION_EXTENT:e} to \
             {MAX_SINGLE_PRECISION_EXTENT:e}): scale the control points"
        ),
    })
}
