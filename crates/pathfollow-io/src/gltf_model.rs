//! glTF 2.0 models (`.gltf` with its buffers, or `.glb`), read with the `gltf` crate's
//! document and buffers only: images are never decoded or even fetched.
//!
//! What is read: the default scene (else the first), every node's mesh placed by its world
//! transform (matrix or translation, rotation and scale, through the hierarchy), merged into
//! one mesh in the model's coordinates; a transform with a negative determinant (a mirror)
//! turns its triangles' winding back; TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN
//! primitives, indexed or not, sparse accessors included (POINTS and LINES are left out
//! with a note; a skin or morph targets give the mesh as stored, its bind pose, with a
//! note); normals where a primitive has them (turned by the inverse transpose), else smooth
//! ones made as for OBJ. Positions and normals may be `KHR_mesh_quantization`'s integers,
//! normalized or not (dequantized by glTF's formulas, e.g. `max(c / 127, -1)` for a
//! normalized byte; the node's transform then holds the scale and offset). Colours: a
//! primitive's material's `baseColorFactor` times its `COLOR_0` (RGB or RGBA, float or
//! normalized integers), linear as glTF has them, drawn opaque; a file whose colours are all
//! white (or that has none) gives a mesh of one colour. Buffers come from the GLB's binary
//! chunk, `data:` URIs, or files beside the model (never outside its folder), through the
//! caller's `resolve`. A file that requires an extension not read here
//! (`KHR_draco_mesh_compression`, `EXT_meshopt_compression`, ...) is bad input naming it and
//! what to do. Every accessor is checked against its buffer before it is read; errors name
//! the file and the mesh, primitive or accessor.

use base64::Engine as _;
use glam::{DMat4, DVec3, Vec3, Vec4};
use gltf::accessor::DataType;
use pathfollow_core::mesh::{Mesh, smooth_normals};

use crate::error::InputError;
use crate::model::{Channel, Clip, MAX_MODEL_COORDINATE, Model};

/// The extensions a file may require that are read here.
const READ_EXTENSIONS: [&str; 1] = ["KHR_mesh_quantization"];

/// What to do about an extension a file requires.
fn unsupported(extension: &str) -> String {
    let what = match extension {
        "KHR_draco_mesh_compression" => "re-export without Draco compression",
        "EXT_meshopt_compression" => "re-export without meshopt compression (gltfpack without -c)",
        _ => "re-export without it",
    };
    format!("the file requires the extension {extension}, which pathfollow does not read: {what}")
}

impl Model {
    /// Parses a glTF 2.0 model, JSON or binary (GLB); `file` names it in errors, and
    /// `resolve` gives the bytes of a buffer's relative URI (a file beside the model).
    ///
    /// # Errors
    ///
    /// [`InputError`] naming the file and the place: not glTF, an extension it requires
    /// that is not read, a buffer that cannot be had or is shorter than it says, an
    /// accessor outside its buffer, an index past the vertices, a coordinate not a number
    /// or too large, no triangles.
    pub fn parse_gltf_bytes(
        bytes: &[u8],
        file: &str,
        resolve: &crate::model::Resolve<'_>,
    ) -> Result<Model, InputError> {
        let bad = |m: String| InputError::file(file, m);
        // parsed once, then validated here: the crate's validation looks up each POSITION
        // accessor without a bounds check, so such a reference is checked first, and it
        // refuses an extension it does not know before the extension can be named
        let gltf::Gltf { document, mut blob } = gltf::Gltf::from_slice_without_validation(bytes)
            .map_err(|e| bad(format!("not a glTF 2.0 file: {e}")))?;
        let mut json = document.into_json();
        if let Some(extension) = json
            .extensions_required
            .iter()
            .find(|e| !READ_EXTENSIONS.contains(&e.as_str()))
        {
            return Err(bad(unsupported(extension)));
        }
        // the crate's validation refuses every required extension it does not implement,
        // which includes those read here: they are taken off its list first
        json.extensions_required.clear();
        let gltf = gltf::Document::from_json_without_validation(json);
        let root = gltf.as_json();
        let position =
            gltf::json::validation::Checked::Valid(gltf::json::mesh::Semantic::Positions);
        for (m, mesh) in root.meshes.iter().enumerate() {
            for (p, primitive) in mesh.primitives.iter().enumerate() {
                if let Some(index) = primitive.attributes.get(&position)
                    && index.value() >= root.accessors.len()
                {
                    return Err(bad(format!(
                        "mesh {m} primitive {p}: POSITION names accessor {}, but there are {}",
                        index.value(),
                        root.accessors.len()
                    )));
                }
            }
        }
        let mut invalid = Vec::new();
        {
            use gltf::json::validation::Validate as _;
            root.validate(root, gltf::json::Path::new, &mut |path, error| {
                invalid.push(format!("{}: {error}", path()));
            });
        }
        if let Some(first) = invalid.first() {
            return Err(bad(format!("not a valid glTF 2.0 file: {first}")));
        }
        // the binary chunk is the first buffer's, taken rather than copied
        let buffers: Vec<Vec<u8>> = gltf
            .buffers()
            .map(|b| {
                let data = match b.source() {
                    gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                        format!("buffer {}: the GLB has no binary chunk", b.index())
                    })?,
                    gltf::buffer::Source::Uri(uri) => match uri.strip_prefix("data:") {
                        Some(data) => {
                            let (_, encoded) = data.split_once(";base64,").ok_or_else(|| {
                                format!("buffer {}: a data URI that is not base64", b.index())
                            })?;
                            base64::engine::general_purpose::STANDARD
                                .decode(encoded)
                                .map_err(|e| format!("buffer {}: bad base64: {e}", b.index()))?
                        }
                        None => resolve(&decoded_uri(uri))
                            .map_err(|e| format!("buffer {}: {e}", b.index()))?,
                    },
                };
                if data.len() < b.length() {
                    return Err(format!(
                        "buffer {}: it says {} bytes, but holds {}",
                        b.index(),
                        b.length(),
                        data.len()
                    ));
                }
                Ok(data)
            })
            .collect::<Result<_, String>>()
            .map_err(bad)?;
        let scene = gltf
            .default_scene()
            .or_else(|| gltf.scenes().next())
            .ok_or_else(|| bad("no scene: nothing to draw".to_owned()))?;
        let mut reader = Reader {
            buffers: &buffers,
            mesh: Mesh::default(),
            smooth_from: Vec::new(),
            primitives: 0,
            left_out: 0,
            skinned: false,
            morphed: false,
        };
        for node in scene.nodes() {
            reader.node(&node, DMat4::IDENTITY, 0).map_err(&bad)?;
        }
        let Reader {
            mut mesh,
            smooth_from,
            primitives,
            left_out,
            skinned,
            morphed,
            ..
        } = reader;
        let mut notes = Vec::new();
        if left_out > 0 {
            notes.push(format!(
                "{file}: note: {left_out} primitive(s) of points or lines left out (a model is \
                 drawn from its triangles)"
            ));
        }
        if skinned {
            notes.push(format!(
                "{file}: note: a skin is not animated: the mesh is drawn in its bind pose"
            ));
        }
        if morphed {
            notes.push(format!(
                "{file}: note: morph targets are not applied: the mesh is drawn in its base shape"
            ));
        }
        if mesh.colors.iter().all(|&c| c == Vec4::ONE) {
            mesh.colors = Vec::new();
        }
        if mesh.indices.is_empty() {
            return Err(bad("no triangles in the scene".to_owned()));
        }
        // primitives without normals get smooth ones, as an OBJ without `vn`
        if !smooth_from.is_empty() {
            let smooth = smooth_normals(&mesh.positions, &mesh.indices);
            for (first, count) in smooth_from {
                mesh.normals[first..first + count].copy_from_slice(&smooth[first..first + count]);
            }
        }
        let vertices = mesh.positions.len();
        Ok(Model {
            mesh,
            file_vertices: vertices,
            objects: primitives,
            notes,
            clips: clips(&gltf),
            generator: gltf.as_json().asset.generator.clone(),
        })
    }
}

/// Reads the meshes of a scene into one.
struct Reader<'a> {
    buffers: &'a [Vec<u8>],
    mesh: Mesh,
    /// Vertex ranges (first, count) whose normals are to be made smooth.
    smooth_from: Vec<(usize, usize)>,
    primitives: usize,
    /// Primitives of points or lines, not read.
    left_out: usize,
    /// Whether a node read has a skin, a primitive read morph targets.
    skinned: bool,
    morphed: bool,
}

/// The deepest node hierarchy read (a cycle is not glTF, but a file may have one).
const MAX_DEPTH: usize = 64;

impl Reader<'_> {
    fn node(&mut self, node: &gltf::Node<'_>, parent: DMat4, depth: usize) -> Result<(), String> {
        if depth > MAX_DEPTH {
            return Err(format!(
                "node {}: nodes nested deeper than {MAX_DEPTH}",
                node.index()
            ));
        }
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let world = parent * local;
        if let Some(mesh) = node.mesh() {
            self.skinned |= node.skin().is_some();
            for primitive in mesh.primitives() {
                self.primitive(&primitive, world).map_err(|e| {
                    format!("mesh {} primitive {}: {e}", mesh.index(), primitive.index())
                })?;
            }
        }
        for child in node.children() {
            self.node(&child, world, depth + 1)?;
        }
        Ok(())
    }

    /// Checks that `accessor` lies within its buffer view and the view within its buffer.
    fn check(&self, accessor: &gltf::Accessor<'_>) -> Result<(), String> {
        if let Some(sparse) = accessor.sparse() {
            let within = |view: gltf::buffer::View<'_>, offset: usize, bytes: usize| {
                offset + bytes <= view.length()
                    && view.offset() + view.length() <= self.buffers[view.buffer().index()].len()
            };
            let count = sparse.count();
            let index_size = match sparse.indices().index_type() {
                gltf::accessor::sparse::IndexType::U8 => 1,
                gltf::accessor::sparse::IndexType::U16 => 2,
                gltf::accessor::sparse::IndexType::U32 => 4,
            };
            let (indices, values) = (sparse.indices(), sparse.values());
            if !within(indices.view(), indices.offset(), count * index_size)
                || !within(values.view(), values.offset(), count * accessor.size())
            {
                return Err(format!(
                    "accessor {}: its sparse part reaches past the end of its buffer",
                    accessor.index()
                ));
            }
        }
        let Some(view) = accessor.view() else {
            return if accessor.sparse().is_some() {
                Ok(())
            } else {
                Err(format!("accessor {}: no buffer view", accessor.index()))
            };
        };
        let buffer = &self.buffers[view.buffer().index()];
        let size = accessor.size();
        let stride = view.stride().unwrap_or(size);
        let end = accessor.offset()
            + accessor.count().saturating_sub(1) * stride
            + if accessor.count() > 0 { size } else { 0 };
        if end > view.length() || view.offset() + view.length() > buffer.len() {
            return Err(format!(
                "accessor {}: its {} elements reach past the end of their buffer",
                accessor.index(),
                accessor.count()
            ));
        }
        Ok(())
    }

    fn primitive(&mut self, primitive: &gltf::Primitive<'_>, world: DMat4) -> Result<(), String> {
        use gltf::mesh::Mode;
        let mode = primitive.mode();
        if !matches!(
            mode,
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
        ) {
            self.left_out += 1;
            return Ok(());
        }
        self.morphed |= primitive.morph_targets().next().is_some();
        for (_, accessor) in primitive.attributes() {
            self.check(&accessor)?;
        }
        if let Some(indices) = primitive.indices() {
            self.check(&indices)?;
        }
        let buffer = |b: gltf::Buffer<'_>| self.buffers.get(b.index()).map(Vec::as_slice);
        let reader = primitive.reader(buffer);
        let positions = vec3s(
            &primitive
                .get(&gltf::Semantic::Positions)
                .ok_or("no POSITION")?,
            &buffer,
        )
        .map_err(|e| format!("POSITION: {e}"))?;
        let count = positions.len();
        let corners: Vec<u32> = match primitive.indices() {
            Some(indices) => match packed(&indices, &buffer) {
                Some(p) => match indices.data_type() {
                    DataType::U8 => p.elements(|b| u32::from(b[0])).collect(),
                    DataType::U16 => p.elements(|b| u32::from(le_u16(b))).collect(),
                    _ => p.elements(le_u32).collect(),
                },
                None => reader
                    .read_indices()
                    .ok_or_else(|| format!("accessor {}: its data cannot be had", indices.index()))?
                    .into_u32()
                    .collect(),
            },
            None => (0..count as u32).collect(),
        };
        if let Some(&i) = corners.iter().find(|&&i| i as usize >= count) {
            return Err(format!("index {i} past the {count} vertices"));
        }
        let triangles: Vec<[u32; 3]> = match mode {
            Mode::Triangles => corners
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect(),
            // every other strip triangle is turned so that all keep the first's winding
            Mode::TriangleStrip => (2..corners.len())
                .map(|k| {
                    let (a, b, c) = (corners[k - 2], corners[k - 1], corners[k]);
                    if k % 2 == 0 { [a, b, c] } else { [b, a, c] }
                })
                .collect(),
            _ => (2..corners.len())
                .map(|k| [corners[0], corners[k - 1], corners[k]])
                .collect(),
        };
        let first = self.mesh.positions.len();
        for p in &positions {
            let q = world.transform_point3(DVec3::new(
                f64::from(p[0]),
                f64::from(p[1]),
                f64::from(p[2]),
            ));
            let q = q.as_vec3();
            if !q.is_finite() || q.abs().max_element() > MAX_MODEL_COORDINATE as f32 {
                return Err(format!("a position is not a number or too large: {q}"));
            }
            self.mesh.positions.push(q);
        }
        let normals = primitive
            .get(&gltf::Semantic::Normals)
            .map(|a| vec3s(&a, &buffer))
            .transpose()
            .map_err(|e| format!("NORMAL: {e}"))?;
        match normals {
            Some(normals) => {
                let turn = world.inverse().transpose();
                self.mesh.normals.extend(normals.into_iter().map(|n| {
                    let n = turn.transform_vector3(DVec3::new(
                        f64::from(n[0]),
                        f64::from(n[1]),
                        f64::from(n[2]),
                    ));
                    n.normalize_or(DVec3::Y).as_vec3()
                }));
                if self.mesh.normals.len() != self.mesh.positions.len() {
                    return Err("NORMAL and POSITION have different counts".to_owned());
                }
            }
            None => {
                self.mesh
                    .normals
                    .extend(std::iter::repeat_n(Vec3::Y, count));
                self.smooth_from.push((first, count));
            }
        }
        self.colors(primitive, &reader, count)?;
        let mirror = world.determinant() < 0.0;
        let base = first as u32;
        for [a, b, c] in triangles {
            let (b, c) = if mirror { (c, b) } else { (b, c) };
            self.mesh.indices.extend([base + a, base + b, base + c]);
        }
        self.primitives += 1;
        Ok(())
    }
}

impl Reader<'_> {
    /// The colours of a primitive's `count` vertices just read: its material's
    /// `baseColorFactor` times its `COLOR_0`, opaque. Kept only once one is not white (the
    /// vertices before then are white).
    fn colors<'a, 's, F>(
        &mut self,
        primitive: &gltf::Primitive<'a>,
        reader: &gltf::mesh::Reader<'a, 's, F>,
        count: usize,
    ) -> Result<(), String>
    where
        F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
    {
        let factor = Vec4::from_array(
            primitive
                .material()
                .pbr_metallic_roughness()
                .base_color_factor(),
        )
        .with_w(1.0);
        let per_vertex = reader.read_colors(0);
        if per_vertex.is_none() && factor == Vec4::ONE && self.mesh.colors.is_empty() {
            return Ok(());
        }
        let first = self.mesh.positions.len() - count;
        self.mesh.colors.resize(first, Vec4::ONE);
        match per_vertex {
            Some(colors) => {
                self.mesh.colors.extend(colors.into_rgba_f32().map(|c| {
                    (Vec4::from_array(c).with_w(1.0) * factor).clamp(Vec4::ZERO, Vec4::ONE)
                }));
                if self.mesh.colors.len() != self.mesh.positions.len() {
                    return Err("COLOR_0 and POSITION have different counts".to_owned());
                }
            }
            None => self
                .mesh
                .colors
                .resize(first + count, factor.clamp(Vec4::ZERO, Vec4::ONE)),
        }
        Ok(())
    }
}

/// The three-component elements of `accessor` (a POSITION or NORMAL) as floats: `f32`
/// as they are, `KHR_mesh_quantization`'s integers dequantized (normalized: glTF's
/// `c / 255`, `max(c / 127, -1)`, `c / 65535`, `max(c / 32767, -1)`; else their values).
fn vec3s<'a, 's>(
    accessor: &gltf::Accessor<'a>,
    buffer: &(impl Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>),
) -> Result<Vec<[f32; 3]>, String> {
    use gltf::accessor::{Dimensions, Iter};
    if accessor.dimensions() != Dimensions::Vec3 {
        return Err(format!(
            "accessor {} is {:?}, expected Vec3",
            accessor.index(),
            accessor.dimensions()
        ));
    }
    /// Read straight from the buffer where the accessor is plain (the crate's iterator,
    /// which reads a component at a time, takes twice as long), by the crate where sparse.
    fn read<'a, 's, T: gltf::accessor::Item + Copy>(
        accessor: &gltf::Accessor<'a>,
        buffer: &(impl Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>),
        to_f32: impl Fn(T) -> f32,
    ) -> Result<Vec<[f32; 3]>, String> {
        let size = std::mem::size_of::<T>();
        if let Some(p) = packed(accessor, buffer) {
            return Ok(p
                .elements(|b| [0, 1, 2].map(|k| to_f32(T::from_slice(&b[k * size..]))))
                .collect());
        }
        Iter::<[T; 3]>::new(accessor.clone(), buffer.clone())
            .map(|it| it.map(|v| v.map(&to_f32)).collect())
            .ok_or_else(|| format!("accessor {}: its data cannot be had", accessor.index()))
    }
    let normalized = accessor.normalized();
    match (accessor.data_type(), normalized) {
        // decoded here where plain: the crate's reader of one float is not inlined
        (DataType::F32, _) => match packed(accessor, buffer) {
            Some(p) => Ok(p
                .elements(|b| [0, 4, 8].map(|k| f32::from_bits(le_u32(&b[k..]))))
                .collect()),
            None => read::<f32>(accessor, buffer, |c| c),
        },
        (DataType::I8, true) => read::<i8>(accessor, buffer, |c| (f32::from(c) / 127.0).max(-1.0)),
        (DataType::U8, true) => read::<u8>(accessor, buffer, |c| f32::from(c) / 255.0),
        (DataType::I16, true) => {
            read::<i16>(accessor, buffer, |c| (f32::from(c) / 32767.0).max(-1.0))
        }
        (DataType::U16, true) => read::<u16>(accessor, buffer, |c| f32::from(c) / 65535.0),
        (DataType::I8, false) => read::<i8>(accessor, buffer, f32::from),
        (DataType::U8, false) => read::<u8>(accessor, buffer, f32::from),
        (DataType::I16, false) => read::<i16>(accessor, buffer, f32::from),
        (DataType::U16, false) => read::<u16>(accessor, buffer, f32::from),
        (other, _) => Err(format!(
            "accessor {} holds {other:?}, which is no position or normal type",
            accessor.index()
        )),
    }
}

/// The bytes of a plain (not sparse) accessor's elements: `count` of them, `stride` apart
/// from the start of `bytes` (checked against the buffer by `Reader::check` before).
struct Packed<'s> {
    bytes: &'s [u8],
    stride: usize,
    count: usize,
}

impl<'s> Packed<'s> {
    /// Each element decoded from its bytes.
    fn elements<T>(&self, decode: impl Fn(&'s [u8]) -> T + 's) -> impl Iterator<Item = T> + 's {
        let (bytes, stride) = (self.bytes, self.stride);
        (0..self.count).map(move |k| decode(&bytes[k * stride..]))
    }
}

/// `accessor`'s elements where it is plain, within its buffer; `None` where it is sparse or
/// has no view (the crate's iterator then reads it).
fn packed<'a, 's>(
    accessor: &gltf::Accessor<'a>,
    buffer: &impl Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
) -> Option<Packed<'s>> {
    if accessor.sparse().is_some() {
        return None;
    }
    let view = accessor.view()?;
    let data = buffer(view.buffer())?;
    let start = view.offset() + accessor.offset();
    let stride = view.stride().unwrap_or(accessor.size());
    let count = accessor.count();
    let end = start
        + count
            .checked_sub(1)
            .map_or(0, |last| last * stride + accessor.size());
    Some(Packed {
        bytes: data.get(start..end)?,
        stride,
        count,
    })
}

fn le_u16(b: &[u8]) -> u16 {
    u16::from_le_bytes([b[0], b[1]])
}

fn le_u32(b: &[u8]) -> u32 {
    u32::from_le_bytes([b[0], b[1], b[2], b[3]])
}

/// A glTF buffer's relative address as the file name it stands for: glTF's URIs are
/// percent-encoded (RFC 3986: `my%20model.bin` is `my model.bin`), so the escapes are
/// decoded before the file is looked up (and before it is checked to stay in the model's
/// folder: `%2e%2e/` is `../`). An escape that makes no UTF-8 is left as written.
#[must_use]
pub fn decoded_uri(uri: &str) -> String {
    percent_encoding::percent_decode_str(uri)
        .decode_utf8()
        .map_or_else(|_| uri.to_owned(), std::borrow::Cow::into_owned)
}

/// The animations of `gltf`: each channel's node, property, key count and interpolation,
/// read from the JSON alone (a sampler's input accessor gives its count, and its `max`,
/// which glTF requires of animation inputs, the time of its last key).
fn clips(gltf: &gltf::Document) -> Vec<Clip> {
    use gltf::animation::{Interpolation, Property};
    gltf.animations()
        .map(|animation| {
            let channels: Vec<Channel> = animation
                .channels()
                .map(|channel| {
                    let target = channel.target();
                    let node = target.node();
                    let input = channel.sampler().input();
                    let last_s = input
                        .max()
                        .and_then(|max| max.as_array()?.first()?.as_f64())
                        .unwrap_or(0.0);
                    Channel {
                        node: node
                            .name()
                            .map_or_else(|| format!("node {}", node.index()), str::to_owned),
                        property: match target.property() {
                            Property::Translation => "translation",
                            Property::Rotation => "rotation",
                            Property::Scale => "scale",
                            Property::MorphTargetWeights => "weights",
                        },
                        keys: input.count(),
                        interpolation: match channel.sampler().interpolation() {
                            Interpolation::Linear => "LINEAR",
                            Interpolation::Step => "STEP",
                            Interpolation::CubicSpline => "CUBICSPLINE",
                        },
                        last_s,
                    }
                })
                .collect();
            Clip {
                name: animation.name().map(str::to_owned),
                duration_s: channels.iter().map(|c| c.last_s).fold(0.0, f64::max),
                channels,
            }
        })
        .collect()
}
