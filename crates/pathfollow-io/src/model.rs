//! [`Model`]: a model read from a file, whichever format it came in (OBJ in `obj.rs`, STL
//! in `stl.rs`, glTF in `gltf_model.rs`), and what the readers share: the [`Resolve`]r of
//! the files a model names, the largest coordinate a model may have, the grey of faces
//! without a colour.

use glam::Vec4;
use pathfollow_core::mesh::Mesh;

/// The linear colour of faces under no material with a colour, in a model that has others
/// (Blender's default material's base colour).
pub const UNCOLORED_GREY: Vec4 = Vec4::new(0.8, 0.8, 0.8, 1.0);

/// Gives the bytes of a file a model names (a glTF buffer, an OBJ material library) by the
/// relative address written in the model, or says in plain words why it cannot.
pub type Resolve<'a> = dyn Fn(&str) -> Result<Vec<u8>, String> + 'a;

/// A [`Resolve`] that has no files (a model read alone, as from standard input).
///
/// # Errors
///
/// Always: names `uri` as not at hand.
pub fn no_files(uri: &str) -> Result<Vec<u8>, String> {
    Err(format!(
        "needs {uri}, which is not at hand (the model was read alone)"
    ))
}

/// A model read from a file: its mesh and what the file held.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The triangles, in the model's own coordinates.
    pub mesh: Mesh,
    /// `v` lines in the file (for [`Model::builtin_plane`], the mesh's own count).
    pub file_vertices: usize,
    /// Objects (with at least one face) merged into this model.
    pub objects: usize,
    /// Notes for the user (`FILE[:LINE]: note: ...`): what was left out or could not be
    /// had (a material library, glTF points and lines, a skin's animation).
    pub notes: Vec<String>,
    /// The animations the file holds (glTF's; none in OBJ and STL), which pathfollow does
    /// not play but `info` lists.
    pub clips: Vec<Clip>,
    /// The program that wrote the file, where it says (glTF's `asset.generator`).
    pub generator: Option<String>,
}

/// One animation of a file: its name and channels.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Clip {
    /// Its name, where it has one.
    pub name: Option<String>,
    /// What it moves, each channel with its keys.
    pub channels: Vec<Channel>,
    /// The time of its last key, seconds (the largest of its channels').
    pub duration_s: f64,
}

/// One channel of a [`Clip`]: a property of a node, keyed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Channel {
    /// The node's name, or `node N` without one.
    pub node: String,
    /// `translation`, `rotation`, `scale` or `weights`.
    pub property: &'static str,
    /// Its keys (the sampler's input times).
    pub keys: usize,
    /// `LINEAR`, `STEP` or `CUBICSPLINE`.
    pub interpolation: &'static str,
    /// The time of its last key, seconds (0 where the file does not say).
    pub last_s: f64,
}

/// The largest coordinate a model may have: single precision holds 3.4e38, and centring and
/// scaling must not overflow it.
pub const MAX_MODEL_COORDINATE: f64 = 1e30;
