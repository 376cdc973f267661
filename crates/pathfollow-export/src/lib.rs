//! # pathfollow-export
//!
//! The animation of a model along a path as glTF 2.0, for Blender, three.js and game engines.
//!
//! ## What the file holds
//!
//! * node `object`: animated. Its `translation` is the curve point `p(u)` and its `rotation`
//!   the orientation, exactly as `pathfollow sample` reports them: the canonical pose (nose
//!   `+Z`, up `+Y`) to the world, after the model's own axes were mapped onto it. One
//!   animation per method, named after it, each with a LINEAR translation and a LINEAR
//!   rotation channel keyed every `1/fps` seconds from 0 to the duration; consecutive
//!   quaternions lie on the same hemisphere. The animations share one accessor of key
//!   times and one of translations (the same in every method's), so each method adds only
//!   its rotations.
//! * node `model`, a child of `object` with no transform of its own: the mesh (positions,
//!   normals, indices). The model's centring and scaling are in its vertices.
//! * node `path` (optional): the curve as a line strip and the tangent segments of the
//!   assignment's 3.3 as lines.
//! * nodes `car 2` .. `car N` and `camera` (optional, [`shots`]): a train's other cars,
//!   each with the mesh, and a perspective camera, keyed every `1/fps` in each method's
//!   clip as that method turns them.
//!
//! glTF is `+Y` up and right-handed, as pathfollow's canonical pose, so coordinates are
//! written as they are. Floats are `f32`, as glTF requires for these accessors.
//!
//! The JSON is built with the `gltf` crate's `json` types, never by hand.
//!
//! ```
//! use pathfollow_core::{Path, builtin, mesh::Mesh};
//! use pathfollow_export::{Container, ExportOptions, export};
//!
//! let path = Path::new(builtin::spiral());
//! let mesh = Mesh {
//!     positions: vec![[0.0, 0.0, 1.0].into(), [-0.5, 0.0, -0.5].into(), [0.5, 0.0, -0.5].into()],
//!     normals: vec![glam::Vec3::Y; 3],
//!     indices: vec![0, 1, 2],
//!     colors: Vec::new(),
//! };
//! let mut glb = Vec::new();
//! export(&path, &mesh, &ExportOptions::default(), Container::Glb, &mut glb)?;
//! assert_eq!(&glb[..4], b"glTF");
//! # Ok::<(), pathfollow_export::ExportError>(())
//! ```

pub mod keying;
#[cfg(not(target_arch = "wasm32"))]
pub mod output;
pub mod palette;
pub mod points;
pub mod samples;
pub mod shots;

use std::cell::Cell;
use std::collections::BTreeMap;
use std::path::Path as FilePath;

use base64::Engine as _;
use glam::{DQuat, DVec3};
use gltf::json::{self, validation::Checked::Valid, validation::USize64};
use pathfollow_core::Path;
use pathfollow_core::axes::ModelAxes;
use pathfollow_core::compare::{Along, Measure};
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method, Orienter};
use pathfollow_core::mesh::Mesh;
use pathfollow_core::numerics::same_hemisphere;
use pathfollow_core::track::{Timing, key_times, params_at_times};
use thiserror::Error;

pub use palette::Palette;
pub use shots::{ExportCamera, Shots};

/// Straight pieces per segment of the exported curve.
const EXPORT_CURVE_PIECES: usize = 32;

/// What to export.
#[derive(Debug, Clone)]
pub struct ExportOptions {
    /// The orientation methods, one animation clip each; the first is the one the `object`
    /// node rests in.
    pub methods: Vec<Method>,
    /// Options of the methods.
    pub frames: FrameOptions,
    /// The model's own nose and up axes.
    pub axes: ModelAxes,
    /// Length of the animation, seconds.
    pub duration: f64,
    /// Keys per second.
    pub fps: f64,
    /// Even steps of `u`, or constant speed.
    pub timing: Timing,
    /// Add the curve and its tangents as lines.
    pub with_path: bool,
    /// Tangent segments of `with_path`: this many per segment, each `p'(u)` times
    /// `tangent_scale` long (the assignment's "arbitrary factor").
    pub tangents_per_segment: usize,
    /// See `tangents_per_segment`.
    pub tangent_scale: f64,
    /// Colour the curve of `with_path` by where the methods part (vertex colours,
    /// `COLOR_0`), on the same scale as the renderer's; twist and step are the first
    /// method's. `None`: the curve in one colour.
    pub curve_color: Option<Measure>,
    /// With `with_path`: add the [ribbon](pathfollow_core::ribbon) of the first method's
    /// frames as a mesh, this wide (world units), its up side and underside two
    /// single-sided materials; `None`: no ribbon.
    pub ribbon_width: Option<f64>,
    /// Keys placed for this error ([`keying`]) instead of every `1/fps`; `None`: every
    /// `1/fps`, LINEAR.
    pub tolerance: Option<keying::Tolerance>,
    /// The colours of the ribbon and the coloured curve.
    pub palette: Palette,
    /// A train's other cars and a camera, keyed with the object ([`shots`]).
    pub shots: Shots,
}

/// How many keys a channel of the file has, against the uniform ones.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyCount {
    /// `translation`, or the method whose rotation it is.
    pub channel: String,
    /// The keys in the file.
    pub keys: usize,
    /// The keys every `1/fps` would be.
    pub uniform: usize,
    /// The interpolation in the file.
    pub interpolation: keying::SamplerInterpolation,
    /// With a tolerance, the keys LINEAR and (where tried) CUBICSPLINE need.
    pub linear_keys: usize,
    /// See `linear_keys`.
    pub cubic_keys: Option<usize>,
    /// Where keys as close as `f32` times allow still leave more than the tolerance.
    pub over_tolerance: keying::OverTolerance,
}

impl KeyCount {
    fn of<const N: usize>(channel: &str, keys: &keying::ChannelKeys<N>) -> KeyCount {
        KeyCount {
            channel: channel.to_owned(),
            keys: keys.len(),
            uniform: keys.uniform,
            interpolation: keys.interpolation,
            linear_keys: keys.linear_keys,
            cubic_keys: keys.cubic_keys,
            over_tolerance: keys.over_tolerance,
        }
    }

    fn uniform(channel: &str, keys: usize) -> KeyCount {
        KeyCount {
            channel: channel.to_owned(),
            keys,
            uniform: keys,
            interpolation: keying::SamplerInterpolation::Linear,
            linear_keys: keys,
            cubic_keys: None,
            over_tolerance: keying::OverTolerance::default(),
        }
    }
}

/// Ribbon samples a segment of the export (halved where the frame turns fast).
const EXPORT_RIBBON_PIECES: usize = 8;

/// An indexed triangle list with positions and normals in `material`: the model, and each
/// side of the ribbon.
fn lit_triangles(
    positions: json::Index<json::Accessor>,
    normals: json::Index<json::Accessor>,
    indices: json::Index<json::Accessor>,
    material: json::Index<json::Material>,
) -> json::mesh::Primitive {
    json::mesh::Primitive {
        attributes: BTreeMap::from([
            (Valid(json::mesh::Semantic::Positions), positions),
            (Valid(json::mesh::Semantic::Normals), normals),
        ]),
        indices: Some(indices),
        material: Some(material),
        mode: Valid(json::mesh::Mode::Triangles),
        targets: None,
        extensions: None,
        extras: Default::default(),
    }
}

/// The most materials the model's colours are written as (more colours go as `COLOR_0`).
pub const MAX_MATERIALS: usize = 64;

/// The model's triangles grouped by colour, in the order each colour first appears, where
/// every triangle's corners share one colour and there are at most [`MAX_MATERIALS`]
/// colours; `None` otherwise.
fn triangles_by_color(model: &Mesh) -> Option<Vec<(glam::Vec4, Vec<u32>)>> {
    let mut groups: Vec<(glam::Vec4, Vec<u32>)> = Vec::new();
    let mut last = 0;
    for tri in model.indices.chunks_exact(3) {
        let c = model.colors[tri[0] as usize];
        if tri[1..].iter().any(|&i| model.colors[i as usize] != c) {
            return None;
        }
        // consecutive triangles mostly share their colour
        if groups.get(last).is_none_or(|g| g.0 != c) {
            last = match groups.iter().position(|g| g.0 == c) {
                Some(k) => k,
                None if groups.len() == MAX_MATERIALS => return None,
                None => {
                    groups.push((c, Vec::new()));
                    groups.len() - 1
                }
            };
        }
        groups[last].1.extend_from_slice(tri);
    }
    Some(groups)
}

/// The default length of the animation, seconds.
pub const DEFAULT_DURATION_S: f64 = 10.0;

/// The default keys per second.
pub const DEFAULT_KEYS_PER_SECOND: f64 = 30.0;

/// The default length of an exported tangent segment as a multiple of `p'`: shorter than
/// the renderer's [`DEFAULT_TANGENT_SCALE`](pathfollow_core::path::DEFAULT_TANGENT_SCALE)
/// (0.4). The renderer thins tangents that would crowd on screen; a glTF viewer draws
/// every exported line, so the export's are kept short (at the value they have always had,
/// so that exports stay the same byte for byte).
pub const DEFAULT_TANGENT_SCALE: f64 = 0.15;

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            methods: vec![Method::Rmf],
            frames: FrameOptions::default(),
            axes: ModelAxes::default(),
            duration: DEFAULT_DURATION_S,
            fps: DEFAULT_KEYS_PER_SECOND,
            timing: Timing::default(),
            with_path: false,
            tangents_per_segment: pathfollow_core::path::DEFAULT_TANGENTS_PER_SEGMENT,
            tangent_scale: DEFAULT_TANGENT_SCALE,
            curve_color: None,
            ribbon_width: None,
            tolerance: None,
            palette: Palette::GREY,
            shots: Shots::default(),
        }
    }
}

/// Why an export cannot be made.
#[derive(Debug, Error)]
pub enum ExportError {
    /// The options make no animation.
    #[error("{0}")]
    Options(String),
    /// The container could not be encoded.
    #[error("cannot encode the glTF container: {0}")]
    Encode(String),
    /// Writing the file failed.
    #[error("cannot write: {0}")]
    Write(#[source] std::io::Error),
}

/// The two containers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Container {
    /// `.glb`: one binary file.
    Glb,
    /// `.gltf`: JSON with the buffer embedded as a base64 data URI.
    Gltf,
}

impl Container {
    /// The container a file name asks for (`.glb` or `.gltf`, any case).
    #[must_use]
    pub fn from_file_name(name: &FilePath) -> Option<Container> {
        match name.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "glb" => Some(Container::Glb),
            "gltf" => Some(Container::Gltf),
            _ => None,
        }
    }
}

/// Writes the glTF file of the `model` mesh (already centred and scaled) moving along
/// `path` into `out`: the document, then the binary chunk straight from the one buffer the
/// accessors were written into (no copy of the file is made on the way; a `Vec<u8>` is a
/// file in memory).
///
/// Returns the key counts of the channels: the translation first, then each method's
/// rotation.
///
/// # Errors
///
/// [`ExportError::Options`] where the options make no animation (no method), and
/// [`ExportError::Write`] where writing to `out` fails.
pub fn export(
    path: &Path,
    model: &Mesh,
    options: &ExportOptions,
    container: Container,
    out: &mut dyn std::io::Write,
) -> Result<Vec<KeyCount>, ExportError> {
    if options.methods.is_empty() {
        return Err(ExportError::Options(
            "no orientation method to export".into(),
        ));
    }
    // every clip's keys are made as the file is written, a method at a time: memory holds
    // the key times and parameters (16 bytes per key), not the clips
    let times = key_times(options.duration, options.fps);
    let us = params_at_times(path, options.timing, &times, options.duration);
    let to_canonical = options.axes.to_canonical();
    // the first method's orienter, made once: for the object's first pose, then used (and
    // dropped) by that method's clip
    let first_orienter = Orienter::new(path, options.methods[0], &options.frames);
    let first_rotation = clip_rotations(&first_orienter, &us[..1], to_canonical)
        .next()
        .unwrap_or(DQuat::IDENTITY);
    let first_orienter = Cell::new(Some(first_orienter));
    let rotations_of = |index: usize, method: Method| {
        let (us, first_orienter) = (&us, &first_orienter);
        move || {
            let orienter = (index == 0)
                .then(|| first_orienter.take())
                .flatten()
                .unwrap_or_else(|| Orienter::new(path, method, &options.frames));
            clip_rotations(&orienter, us, to_canonical)
        }
    };
    let mut b = Builder::default();

    // the model
    let positions: Vec<[f32; 3]> = model.positions.iter().map(|p| p.to_array()).collect();
    let normals: Vec<[f32; 3]> = model.normals.iter().map(|n| n.to_array()).collect();
    let pos = b.vec3(&positions, Some(json::buffer::Target::ArrayBuffer), true);
    let nor = b.vec3(&normals, Some(json::buffer::Target::ArrayBuffer), false);
    let primitives = b.model_primitives(model, pos, nor);
    let mesh = b.root.push(json::Mesh {
        name: Some("model".into()),
        primitives,
        weights: None,
        extensions: None,
        extras: Default::default(),
    });
    let model_node = b.root.push(json::Node {
        name: Some("model".into()),
        mesh: Some(mesh),
        ..Default::default()
    });
    let object = b.root.push(json::Node {
        name: Some("object".into()),
        children: Some(vec![model_node]),
        translation: Some(f32x3(path.position(us[0]))),
        rotation: Some(json::scene::UnitQuaternion(f32_quat(first_rotation))),
        ..Default::default()
    });
    let shot_keys = shots::ShotKeys {
        path,
        shots: &options.shots,
        to_canonical,
        model_size: f64::from(model.size()),
        times: &times,
        us: &us,
        duration: options.duration,
    };
    let shot_nodes = shot_keys.any().then(|| {
        let first = Orienter::new(path, options.methods[0], &options.frames);
        b.shot_nodes(&shot_keys, &first, mesh)
    });
    let mut scene_nodes = vec![object];
    scene_nodes.extend(shot_nodes.iter().flat_map(shots::ShotNodes::all));
    if options.with_path {
        scene_nodes.push(b.path_node(path, options));
        if let Some(width) = options.ribbon_width {
            let method = Method::first_of(&options.methods);
            let orienter = Orienter::new(path, method, &options.frames);
            scene_nodes.push(b.ribbon_node(&orienter, 0.5 * width, options.palette.method));
        }
    }

    let shots = shot_nodes.as_ref().map(|nodes| (&shot_keys, nodes));
    let counts = match options.tolerance {
        None => b.uniform_animations(path, options, object, (&times, &us), &rotations_of, shots),
        Some(tolerance) => b.adaptive_animations(path, options, object, &times, tolerance, shots),
    };

    let scene = b.root.push(json::Scene {
        name: Some("pathfollow".into()),
        nodes: scene_nodes,
        extensions: None,
        extras: Default::default(),
    });
    b.root.scene = Some(scene);
    b.root.asset = json::Asset {
        generator: Some(format!("pathfollow {}", env!("CARGO_PKG_VERSION"))),
        ..Default::default()
    };
    b.finish(container, out)?;
    Ok(counts)
}

/// A sampler of `input` times and `output` values.
fn sampler(
    input: json::Index<json::Accessor>,
    output: json::Index<json::Accessor>,
    interpolation: keying::SamplerInterpolation,
) -> json::animation::Sampler {
    json::animation::Sampler {
        input,
        interpolation: Valid(match interpolation {
            keying::SamplerInterpolation::Linear => json::animation::Interpolation::Linear,
            keying::SamplerInterpolation::Cubic => json::animation::Interpolation::CubicSpline,
        }),
        output,
        extensions: None,
        extras: Default::default(),
    }
}

/// An animation of `object` named after `method`: translation by sampler 0, rotation by 1.
fn animation(
    object: json::Index<json::Node>,
    method: Method,
    samplers: Vec<json::animation::Sampler>,
) -> json::Animation {
    let channel = |i: u32, property| json::animation::Channel {
        sampler: json::Index::new(i),
        target: json::animation::Target {
            node: object,
            path: Valid(property),
            extensions: None,
            extras: Default::default(),
        },
        extensions: None,
        extras: Default::default(),
    };
    json::Animation {
        name: Some(method.name().into()),
        samplers,
        channels: vec![
            channel(0, json::animation::Property::Translation),
            channel(1, json::animation::Property::Rotation),
        ],
        extensions: None,
        extras: Default::default(),
    }
}

/// A clip's rotations at `us`: the orienter's, after the model's axis map (`to_canonical`),
/// each on the hemisphere of the one before (the axis map can turn a sign over). The keys
/// go along the path, so the orienter is walked ([`Orienter::walk`]): what the method carries is made
/// as the keys go, not stored.
fn clip_rotations<'o>(
    orienter: &Orienter,
    us: &'o [f64],
    to_canonical: DQuat,
) -> impl Iterator<Item = DQuat> + use<'o> {
    let mut walk = orienter.walk();
    let mut previous = DQuat::IDENTITY;
    us.chunks(KEYS_AT_ONCE)
        .flat_map(move |keys| {
            let mut rotations = Vec::with_capacity(keys.len());
            walk.rotations_into(keys, &mut rotations);
            rotations
        })
        .map(move |rotation| {
            previous = same_hemisphere(rotation * to_canonical, previous);
            previous
        })
}

/// Keys whose rotations a clip finds at a time.
const KEYS_AT_ONCE: usize = 1024;

fn f32x3(v: DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}

/// A unit quaternion in `f32`, normalized after the conversion.
fn f32_quat(q: DQuat) -> [f32; 4] {
    q.as_quat().normalize().to_array()
}

/// Writes a part of the binary buffer as the file is written.
type WriteLater<'a> = Box<dyn Fn(&mut dyn std::io::Write) -> std::io::Result<()> + 'a>;

/// A part of the binary buffer: bytes made at once, or bytes of a known length made only
/// as the file is written (the curve's points, the part that grows with the path).
enum Part<'a> {
    Bytes(Vec<u8>),
    Later { len: usize, write: WriteLater<'a> },
}

/// Collects the binary buffer, its views and accessors, and the rest of the document.
#[derive(Default)]
struct Builder<'a> {
    root: json::Root,
    /// The binary buffer in order.
    parts: Vec<Part<'a>>,
    /// Its length so far, bytes.
    len: usize,
}

impl<'a> Builder<'a> {
    /// One animation per method keyed every `1/fps` (`times`, at `us`), LINEAR. The key
    /// times and the positions are the same in each, so every animation's samplers share
    /// their accessors; the rotations are made as the file is written.
    fn uniform_animations<R, G>(
        &mut self,
        path: &'a Path,
        options: &ExportOptions,
        object: json::Index<json::Node>,
        (times, us): (&'a [f64], &'a [f64]),
        rotations_of: &impl Fn(usize, Method) -> G,
        shots: Option<(&shots::ShotKeys<'_>, &shots::ShotNodes)>,
    ) -> Vec<KeyCount>
    where
        R: Iterator<Item = DQuat>,
        G: Fn() -> R + 'a,
    {
        let key_times = || times.iter().map(|&t| [t as f32]);
        let input = self.floats_later(
            times.len(),
            key_times,
            json::accessor::Type::Scalar,
            None,
            Some(bounds(key_times())),
        );
        let translations = || us.iter().map(|&u| f32x3(path.position(u)));
        let t_out = self.floats_later(
            us.len(),
            translations,
            json::accessor::Type::Vec3,
            None,
            None,
        );
        let linear = keying::SamplerInterpolation::Linear;
        let mut counts = vec![KeyCount::uniform("translation", times.len())];
        for (index, &method) in options.methods.iter().enumerate() {
            let rotations = rotations_of(index, method);
            let rotations = move || rotations().map(f32_quat);
            let r_out =
                self.floats_later(us.len(), rotations, json::accessor::Type::Vec4, None, None);
            let mut clip = animation(
                object,
                method,
                vec![sampler(input, t_out, linear), sampler(input, r_out, linear)],
            );
            if let Some((keys, nodes)) = shots {
                let orienter = Orienter::new(path, method, &options.frames);
                self.shot_channels(&mut clip, input, keys, &orienter, nodes);
            }
            self.root.push(clip);
            counts.push(KeyCount::uniform(method.name(), times.len()));
        }
        counts
    }

    /// One animation per method with keys placed for `tolerance` ([`keying`]): the
    /// translation keyed once and shared, each method's rotation keyed on its own.
    fn adaptive_animations(
        &mut self,
        path: &Path,
        options: &ExportOptions,
        object: json::Index<json::Node>,
        grid: &[f64],
        tolerance: keying::Tolerance,
        shots: Option<(&shots::ShotKeys<'_>, &shots::ShotNodes)>,
    ) -> Vec<KeyCount> {
        let (lo, hi) = path.curve().bounding_box();
        let length = tolerance.length.unwrap_or_else(|| {
            (keying::DEFAULT_LENGTH_FRACTION * (hi - lo).length())
                .max(keying::least_tolerance_length(path))
        });
        let moving = (options.timing, options.duration);
        let translation = keying::translation_keys(
            path,
            options.timing,
            options.duration,
            grid,
            length,
            tolerance.cubic,
        );
        let times_of = |b: &mut Self, times: &[f32]| {
            let items: Vec<[f32; 1]> = times.iter().map(|&t| [t]).collect();
            b.floats(&items, json::accessor::Type::Scalar, None, true)
        };
        let t_in = times_of(self, &translation.times);
        let mut counts = vec![KeyCount::of("translation", &translation)];
        let translation_interpolation = translation.interpolation;
        let t_out = self.held_later(translation.values, json::accessor::Type::Vec3);
        let rotations = pathfollow_core::parallel::map_each(&options.methods, |&method| {
            let orienter = Orienter::new(path, method, &options.frames);
            keying::rotation_keys(
                &orienter,
                options.axes.to_canonical(),
                moving,
                grid,
                tolerance.angle_deg,
                tolerance.cubic,
            )
        });
        // what rides with the object is keyed every 1/fps (the grid)
        let uniform = shots.map(|_| {
            let grid: Vec<f32> = grid.iter().map(|&t| t as f32).collect();
            times_of(self, &grid)
        });
        for (&method, rotation) in options.methods.iter().zip(rotations) {
            let r_in = times_of(self, &rotation.times);
            let count = KeyCount::of(method.name(), &rotation);
            let r_out = self.held_later(rotation.values, json::accessor::Type::Vec4);
            let mut clip = animation(
                object,
                method,
                vec![
                    sampler(t_in, t_out, translation_interpolation),
                    sampler(r_in, r_out, rotation.interpolation),
                ],
            );
            if let (Some((keys, nodes)), Some(input)) = (shots, uniform) {
                let orienter = Orienter::new(path, method, &options.frames);
                self.shot_channels(&mut clip, input, keys, &orienter, nodes);
            }
            self.root.push(clip);
            counts.push(count);
        }
        counts
    }

    /// `values` written only as the file is written, from where they are held (not copied
    /// into the buffer first: a long animation's keys are not held twice).
    fn held_later<const N: usize>(
        &mut self,
        values: Vec<[f32; N]>,
        kind: json::accessor::Type,
    ) -> json::Index<json::Accessor> {
        let values = std::rc::Rc::new(values);
        let count = values.len();
        self.floats_later(
            count,
            move || {
                let values = values.clone();
                (0..values.len()).map(move |i| values[i])
            },
            kind,
            None,
            None,
        )
    }

    /// Appends bytes to the buffer.
    fn push_bytes(&mut self, bytes: &[u8]) {
        match self.parts.last_mut() {
            Some(Part::Bytes(v)) => v.extend_from_slice(bytes),
            _ => self.parts.push(Part::Bytes(bytes.to_vec())),
        }
        self.len += bytes.len();
    }

    /// Pads the buffer to a multiple of 4 bytes (where every view starts).
    fn align(&mut self) {
        let padding = (4 - self.len % 4) % 4;
        self.push_bytes(&[0; 3][..padding]);
    }

    /// Appends `bytes` as a new buffer view (4-byte aligned) and returns it.
    fn view(
        &mut self,
        bytes: &[u8],
        target: Option<json::buffer::Target>,
    ) -> json::Index<json::buffer::View> {
        self.align();
        let offset = self.len;
        self.push_bytes(bytes);
        self.view_at(offset, bytes.len(), target)
    }

    /// A new buffer view of `len` bytes that `write` makes as the file is written.
    fn view_later(
        &mut self,
        len: usize,
        write: WriteLater<'a>,
        target: Option<json::buffer::Target>,
    ) -> json::Index<json::buffer::View> {
        self.align();
        let offset = self.len;
        self.parts.push(Part::Later { len, write });
        self.len += len;
        self.view_at(offset, len, target)
    }

    /// The buffer view of `len` bytes from `offset` (4-byte aligned).
    fn view_at(
        &mut self,
        offset: usize,
        len: usize,
        target: Option<json::buffer::Target>,
    ) -> json::Index<json::buffer::View> {
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64(len as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: None,
            target: target.map(Valid),
            name: None,
            extensions: None,
            extras: Default::default(),
        })
    }

    fn accessor(
        &mut self,
        view: json::Index<json::buffer::View>,
        count: usize,
        component: json::accessor::ComponentType,
        type_: json::accessor::Type,
        min_max: Option<(Vec<f32>, Vec<f32>)>,
    ) -> json::Index<json::Accessor> {
        let (min, max) = match min_max {
            Some((lo, hi)) => (Some(json::Value::from(lo)), Some(json::Value::from(hi))),
            None => (None, None),
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64(count as u64),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
            extensions: None,
            extras: Default::default(),
        })
    }

    /// Three floats an element (positions, normals, translations); `min_max`: with the
    /// bounds the specification asks of positions.
    fn vec3(
        &mut self,
        data: &[[f32; 3]],
        target: Option<json::buffer::Target>,
        min_max: bool,
    ) -> json::Index<json::Accessor> {
        self.floats(data, json::accessor::Type::Vec3, target, min_max)
    }

    /// [`vec3`](Self::vec3) of the items `data()` makes, made twice instead of held: once
    /// now for their count and bounds, once as the file is written.
    fn vec3_later<I>(
        &mut self,
        data: impl Fn() -> I + 'a,
        target: Option<json::buffer::Target>,
    ) -> json::Index<json::Accessor>
    where
        I: Iterator<Item = [f32; 3]>,
    {
        // one pass for both
        let mut count = 0;
        let bounds = bounds(data().inspect(|_| count += 1));
        self.floats_later(
            count,
            data,
            json::accessor::Type::Vec3,
            target,
            Some(bounds),
        )
    }

    /// `count` items of `N` floats that `data()` makes only as the file is written, of
    /// accessor type `kind`, in a view of their own; `bounds`: the min and max the accessor
    /// states, where the specification asks for them.
    fn floats_later<const N: usize, I>(
        &mut self,
        count: usize,
        data: impl Fn() -> I + 'a,
        kind: json::accessor::Type,
        target: Option<json::buffer::Target>,
        bounds: Option<(Vec<f32>, Vec<f32>)>,
    ) -> json::Index<json::Accessor>
    where
        I: Iterator<Item = [f32; N]>,
    {
        let write = Box::new(move |out: &mut dyn std::io::Write| {
            let mut block = Vec::with_capacity(WRITE_BLOCK + 4 * N);
            for item in data() {
                for v in item {
                    block.extend_from_slice(&v.to_le_bytes());
                }
                if block.len() >= WRITE_BLOCK {
                    out.write_all(&block)?;
                    block.clear();
                }
            }
            out.write_all(&block)
        });
        let view = self.view_later(count * 4 * N, write, target);
        self.accessor(
            view,
            count,
            json::accessor::ComponentType::F32,
            kind,
            bounds,
        )
    }

    /// Four floats an element: rotations (no target) or vertex colours (`ArrayBuffer`).
    fn vec4(
        &mut self,
        data: &[[f32; 4]],
        target: Option<json::buffer::Target>,
    ) -> json::Index<json::Accessor> {
        self.floats(data, json::accessor::Type::Vec4, target, false)
    }

    /// `N` floats an element, of accessor type `kind`, in a view of their own.
    fn floats<const N: usize>(
        &mut self,
        data: &[[f32; N]],
        kind: json::accessor::Type,
        target: Option<json::buffer::Target>,
        min_max: bool,
    ) -> json::Index<json::Accessor> {
        let bytes: Vec<u8> = data
            .iter()
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let view = self.view(&bytes, target);
        let bounds = min_max.then(|| bounds(data.iter().copied()));
        self.accessor(
            view,
            data.len(),
            json::accessor::ComponentType::F32,
            kind,
            bounds,
        )
    }

    fn indices(&mut self, data: &[u32]) -> json::Index<json::Accessor> {
        let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(json::buffer::Target::ElementArrayBuffer));
        self.accessor(
            view,
            data.len(),
            json::accessor::ComponentType::U32,
            json::accessor::Type::Scalar,
            None,
        )
    }

    /// The model's triangles: in one grey material for a mesh of one colour; one primitive
    /// and material a colour where each triangle has one colour (an OBJ's materials, glTF's
    /// `baseColorFactor`s: [`MAX_MATERIALS`] at most), sharing the vertices; else one
    /// primitive with the colours as `COLOR_0` in a white material. Colours stay linear.
    fn model_primitives(
        &mut self,
        model: &Mesh,
        positions: json::Index<json::Accessor>,
        normals: json::Index<json::Accessor>,
    ) -> Vec<json::mesh::Primitive> {
        if model.colors.is_empty() {
            let idx = self.indices(&model.indices);
            let material = self.material("model", [0.78, 0.80, 0.84, 1.0], true);
            return vec![lit_triangles(positions, normals, idx, material)];
        }
        if let Some(groups) = triangles_by_color(model) {
            return groups
                .into_iter()
                .enumerate()
                .map(|(k, (color, indices))| {
                    let idx = self.indices(&indices);
                    let material =
                        self.material(&format!("model colour {k}"), color.to_array(), true);
                    lit_triangles(positions, normals, idx, material)
                })
                .collect();
        }
        let colors: Vec<[f32; 4]> = model.colors.iter().map(|c| c.to_array()).collect();
        let colors = self.vec4(&colors, Some(json::buffer::Target::ArrayBuffer));
        let idx = self.indices(&model.indices);
        let material = self.material("model", [1.0; 4], true);
        let mut primitive = lit_triangles(positions, normals, idx, material);
        primitive
            .attributes
            .insert(Valid(json::mesh::Semantic::Colors(0)), colors);
        vec![primitive]
    }

    fn material(
        &mut self,
        name: &str,
        color: [f32; 4],
        double_sided: bool,
    ) -> json::Index<json::Material> {
        self.root.push(json::Material {
            name: Some(name.into()),
            double_sided,
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor(color),
                metallic_factor: json::material::StrengthFactor(0.1),
                roughness_factor: json::material::StrengthFactor(0.6),
                ..Default::default()
            },
            ..Default::default()
        })
    }

    /// The curve (a line strip, [`EXPORT_CURVE_PIECES`] a segment) and its tangent
    /// segments (lines).
    fn path_node(&mut self, path: &'a Path, options: &ExportOptions) -> json::Index<json::Node> {
        let curve = path.curve();
        // the points of `positions_uniform_into`, made as the file is written
        let step = 1.0 / EXPORT_CURVE_PIECES as f64;
        let segments = curve.segment_count();
        let strip = move || {
            (0..segments)
                .flat_map(move |s| (0..EXPORT_CURVE_PIECES).map(move |k| (s, k as f64 * step)))
                .chain(std::iter::once((segments - 1, 1.0)))
                .map(|(s, t)| f32x3(curve.segment_position(s, t)))
        };
        let strip_acc = self.vec3_later(strip, Some(json::buffer::Target::ArrayBuffer));
        let lines: Vec<[f32; 3]> = path
            .tangent_segments(options.tangents_per_segment, options.tangent_scale)
            .into_iter()
            .flat_map(|(a, b)| [f32x3(a), f32x3(b)])
            .collect();
        // vertex colours of the curve, on the renderer's scale (the material stays white so
        // that they show as they are)
        let colors = options.curve_color.map(|measure| {
            let methods = EveryMethod::new(path, &options.frames);
            let along = Along::new(&methods, &curve.uniform_params(EXPORT_CURVE_PIECES));
            let method = Method::first_of(&options.methods);
            let (lo, hi) = along.range(measure);
            let colors: Vec<[f32; 4]> = along
                .values(measure, method)
                .iter()
                .map(|v| (options.palette.measure)(measure, (v - lo) / (hi - lo)))
                .collect();
            self.vec4(&colors, Some(json::buffer::Target::ArrayBuffer))
        });
        let lines_acc = self.vec3(&lines, Some(json::buffer::Target::ArrayBuffer), true);
        let curve_color = if colors.is_some() {
            [1.0, 1.0, 1.0, 1.0]
        } else {
            [0.95, 0.75, 0.15, 1.0]
        };
        let curve_material = self.material("curve", curve_color, false);
        let tangent_material = self.material("tangents", [0.2, 0.75, 0.95, 1.0], false);
        let primitive = |positions, colors: Option<_>, material, mode| json::mesh::Primitive {
            attributes: BTreeMap::from_iter(
                std::iter::once((Valid(json::mesh::Semantic::Positions), positions))
                    .chain(colors.map(|c| (Valid(json::mesh::Semantic::Colors(0)), c))),
            ),
            indices: None,
            material: Some(material),
            mode: Valid(mode),
            targets: None,
            extensions: None,
            extras: Default::default(),
        };
        let mesh = self.root.push(json::Mesh {
            name: Some("path".into()),
            primitives: vec![
                primitive(
                    strip_acc,
                    colors,
                    curve_material,
                    json::mesh::Mode::LineStrip,
                ),
                primitive(lines_acc, None, tangent_material, json::mesh::Mode::Lines),
            ],
            weights: None,
            extensions: None,
            extras: Default::default(),
        });
        self.root.push(json::Node {
            name: Some("path".into()),
            mesh: Some(mesh),
            ..Default::default()
        })
    }

    /// The ribbon of `orienter`'s frames ([`EXPORT_RIBBON_PIECES`] a segment, halved where
    /// they turn fast), `half_width` either side of the curve: the up side and, wound the
    /// other way, the underside, each with a single-sided material of its shade (of the
    /// method's `color`).
    fn ribbon_node(
        &mut self,
        orienter: &Orienter,
        half_width: f64,
        color: fn(Method) -> [f32; 4],
    ) -> json::Index<json::Node> {
        let us = orienter.path().curve().uniform_params(EXPORT_RIBBON_PIECES);
        let mesh = pathfollow_core::ribbon::ribbon_mesh(orienter, &[us], half_width, &|_, _| true);
        let positions: Vec<[f32; 3]> = mesh.positions.iter().map(|p| p.to_array()).collect();
        let normals: Vec<[f32; 3]> = mesh.normals.iter().map(|n| n.to_array()).collect();
        let under_normals: Vec<[f32; 3]> = mesh.normals.iter().map(|n| (-*n).to_array()).collect();
        let under_indices: Vec<u32> = mesh
            .indices
            .chunks_exact(3)
            .flat_map(|t| [t[0], t[2], t[1]])
            .collect();
        let pos = self.vec3(&positions, Some(json::buffer::Target::ArrayBuffer), true);
        let nor = self.vec3(&normals, Some(json::buffer::Target::ArrayBuffer), false);
        let under_nor = self.vec3(
            &under_normals,
            Some(json::buffer::Target::ArrayBuffer),
            false,
        );
        let up_idx = self.indices(&mesh.indices);
        let under_idx = self.indices(&under_indices);
        let (up, under) = pathfollow_core::ribbon::shades(color(orienter.method()));
        let up = self.material("ribbon up side", up, false);
        let under = self.material("ribbon underside", under, false);
        let mesh = self.root.push(json::Mesh {
            name: Some(format!("ribbon ({})", orienter.method())),
            primitives: vec![
                lit_triangles(pos, nor, up_idx, up),
                lit_triangles(pos, under_nor, under_idx, under),
            ],
            weights: None,
            extensions: None,
            extras: Default::default(),
        });
        self.root.push(json::Node {
            name: Some("ribbon".into()),
            mesh: Some(mesh),
            ..Default::default()
        })
    }

    fn finish(
        mut self,
        container: Container,
        out: &mut dyn std::io::Write,
    ) -> Result<(), ExportError> {
        self.align();
        let bin_len = self.len;
        let mut embedded = None;
        if container == Container::Gltf {
            // a data URI holds the whole buffer
            let mut bin = Vec::with_capacity(bin_len);
            self.write_parts(&mut bin).map_err(ExportError::Write)?;
            embedded = Some(format!(
                "data:application/octet-stream;base64,{}",
                base64::engine::general_purpose::STANDARD.encode(&bin)
            ));
        }
        self.root.buffers = vec![json::Buffer {
            byte_length: USize64(bin_len as u64),
            name: None,
            uri: embedded,
            extensions: None,
            extras: Default::default(),
        }];
        let text = json::serialize::to_string(&self.root)
            .map_err(|e| ExportError::Encode(e.to_string()))?;
        match container {
            Container::Gltf => out.write_all(text.as_bytes()).map_err(ExportError::Write),
            Container::Glb => self.write_glb(text.as_bytes(), out),
        }
    }

    /// The binary buffer, part after part, into `out`.
    fn write_parts(&self, out: &mut dyn std::io::Write) -> std::io::Result<()> {
        for part in &self.parts {
            match part {
                Part::Bytes(bytes) => out.write_all(bytes)?,
                Part::Later { len, write } => {
                    let mut counted = Counted { out, bytes: 0 };
                    write(&mut counted)?;
                    if counted.bytes != *len {
                        return Err(std::io::Error::other(format!(
                            "a buffer view made {} bytes where {len} were announced",
                            counted.bytes
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    /// The GLB container (glTF 2.0, section 4.4): a 12-byte header, the JSON chunk padded
    /// with spaces to 4 bytes, the BIN chunk, the buffer itself written part by part.
    fn write_glb(&self, json: &[u8], out: &mut dyn std::io::Write) -> Result<(), ExportError> {
        let json_padded = json.len().div_ceil(4) * 4;
        let total = 12 + 8 + json_padded + 8 + self.len;
        let total = u32::try_from(total).map_err(|_| {
            ExportError::Encode(format!(
                "the GLB would be {total} bytes; the format holds at most 4 GiB"
            ))
        })?;
        let mut write = || -> std::io::Result<()> {
            out.write_all(b"glTF")?;
            out.write_all(&2u32.to_le_bytes())?;
            out.write_all(&total.to_le_bytes())?;
            out.write_all(&(json_padded as u32).to_le_bytes())?;
            out.write_all(b"JSON")?;
            out.write_all(json)?;
            out.write_all(&b"   "[..json_padded - json.len()])?;
            out.write_all(&(self.len as u32).to_le_bytes())?;
            out.write_all(b"BIN\0")?;
            self.write_parts(out)
        };
        write().map_err(ExportError::Write)
    }
}

/// A writer that counts what goes through it.
struct Counted<'w> {
    out: &'w mut dyn std::io::Write,
    bytes: usize,
}

impl std::io::Write for Counted<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.out.write(buf)?;
        self.bytes += n;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// Bytes of the curve's points written at a time.
const WRITE_BLOCK: usize = 64 * 1024;

/// Component-wise min and max of `N`-component items.
fn bounds<const N: usize>(items: impl Iterator<Item = [f32; N]>) -> (Vec<f32>, Vec<f32>) {
    let (mut lo, mut hi) = ([f32::INFINITY; N], [f32::NEG_INFINITY; N]);
    for item in items {
        for k in 0..N {
            lo[k] = lo[k].min(item[k]);
            hi[k] = hi[k].max(item[k]);
        }
    }
    (lo.to_vec(), hi.to_vec())
}
