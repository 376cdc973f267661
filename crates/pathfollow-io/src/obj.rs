//! Wavefront OBJ models: a reader of the geometry pathfollow draws.
//!
//! What is read, in one pass over the text:
//! * `v x y z` (optionally `w`, which divides x, y and z, or a colour `r g b`, which is
//!   ignored), `vn x y z` and `vt u [v [w]]`; every number must be finite, and a coordinate
//!   at most [`MAX_MODEL_COORDINATE`] in magnitude once rounded to single precision;
//! * `f` with at least three corners `v`, `v/vt`, `v//vn` or `v/vt/vn`, whose 1-based
//!   indices (or negative ones, counted back from the last entry) name entries defined
//!   before the face; polygons are cut into fans `(0, k-1, k)`;
//! * `o` and `g` start a new object; a file's objects are merged into one [`Model`]. Within
//!   an object every distinct corner `(v, vt, vn)` becomes one mesh vertex, in the order of
//!   first use, and only used vertices are kept; an object whose corners all name a normal
//!   keeps those normals (normalized), any other gets smooth, area-weighted normals
//!   ([`smooth_normals`]);
//! * `mtllib` names material libraries, read through the caller's `resolve` (a file beside
//!   the model, never outside its folder) as [`crate::mtl`] reads them; `usemtl` gives the
//!   faces after it that material's `Kd`. Where a used material has a colour, the mesh has
//!   colours: per vertex, the material's, [`UNCOLORED_GREY`] where none applies. A corner
//!   used under two coloured materials becomes two vertices; a library is read where its
//!   `mtllib` stands, so it colours the `usemtl` lines after it (as files write them). A library that cannot be read, and a
//!   material it does not define, are notes ([`Model::notes`]), not errors; `usemtl`
//!   without any `mtllib` is common and silent (the model is drawn in one colour);
//! * everything else (`#` comments, `s`, `l`, `p`, curves) is skipped.
//!
//! Every error names the line and what was expected. For the files `tobj` reads (the crate
//! this reader replaced: 82-94 MiB/s on the million-triangle sphere of `bench/scale.sh`,
//! this one 178-188), the meshes are the ones it makes with `single_index` and
//! `triangulate`, except where tobj also starts an object at a change of material whose
//! library it could open, or makes faces of `l` polylines; `tests/obj_against_tobj.rs`
//! compares the two on the course's models and on generated files.

use glam::{Vec3, Vec4};
use pathfollow_core::mesh::{Mesh, smooth_normals};

use crate::error::{InputError, quote};
use crate::model::{MAX_MODEL_COORDINATE, Model, Resolve, UNCOLORED_GREY};
use crate::mtl::Library;

impl Model {
    /// Parses the bytes of an OBJ file (UTF-8, optional byte-order mark), such as standard
    /// input; `file` names it in errors, `resolve` gives its material libraries.
    pub fn parse_obj_bytes(
        bytes: Vec<u8>,
        file: &str,
        resolve: &Resolve<'_>,
    ) -> Result<Model, InputError> {
        let text = crate::error::text_from_bytes(bytes, file)?;
        Self::parse_obj(&text, file, resolve)
    }

    /// Parses OBJ text; `file` names it in errors and notes, `resolve` gives its material
    /// libraries ([`no_files`](crate::model::no_files) for none).
    pub fn parse_obj(text: &str, file: &str, resolve: &Resolve<'_>) -> Result<Model, InputError> {
        let mut reader = ObjReader {
            ascii: text.is_ascii(),
            colored_material: NONE,
            ..ObjReader::default()
        };
        for (i, raw) in text.lines().enumerate() {
            reader
                .line(raw)
                .map_err(|message| InputError::line(file, i + 1, message))?;
            if let Some(names) = reader.libraries_named.take() {
                reader.read_libraries(&names, file, resolve);
            }
        }
        reader.end_object();
        reader.color_by_materials(file);
        if reader.mesh.indices.is_empty() {
            return Err(InputError::file(
                file,
                "no faces: a model needs at least one polygon",
            ));
        }
        Ok(Model {
            mesh: reader.mesh,
            file_vertices: reader.positions.len(),
            objects: reader.objects,
            notes: reader.notes,
            clips: Vec::new(),
            generator: None,
        })
    }
}

/// "No entry": a corner without a texture coordinate or normal, a file vertex not yet used
/// by the current object.
const NONE: u32 = u32::MAX;

/// A face's corner: 0-based indices into the file's `v`, `vt` and `vn` lists ([`NONE`]
/// where the corner names none).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct Corner {
    v: u32,
    vt: u32,
    vn: u32,
    /// The material in use where it has a colour ([`ObjReader::used`]'s index; [`NONE`]:
    /// none, or one without a colour).
    material: u32,
}

/// The reader's state between lines: the file's entries so far, the object being built and
/// the mesh of the objects before it.
#[derive(Default)]
struct ObjReader {
    /// Every `v` so far (after the division by `w`).
    positions: Vec<Vec3>,
    /// Every `vn` so far, as written.
    normals: Vec<Vec3>,
    /// How many `vt` so far (their values are not used).
    texcoords: usize,
    object: ObjectBuilder,
    /// The objects already ended, merged.
    mesh: Mesh,
    objects: usize,
    /// A face's corners, kept between faces to save allocations.
    corners: Vec<u32>,
    /// Whether the whole text is ASCII (lines are then split by a byte scan).
    ascii: bool,
    /// The material names of `usemtl` lines, each once, and the one in use where a library
    /// read so far gives it a colour ([`NONE`] otherwise).
    used: Vec<String>,
    colored_material: u32,
    /// The material of each vertex of `mesh`.
    vertex_materials: Vec<u32>,
    /// The libraries read so far, and the names of an `mtllib` line still to read.
    libraries: Vec<Library>,
    libraries_named: Option<String>,
    /// The line of each material's first `usemtl`, for notes.
    first_used_on: Vec<usize>,
    /// The line being read (1-based), for notes.
    line_number: usize,
    notes: Vec<String>,
}

/// The object being read: its vertices (one per distinct corner) and triangles.
#[derive(Default)]
struct ObjectBuilder {
    /// The corner each vertex was made from.
    made_from: Vec<Corner>,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    /// Whether a corner so far named no normal.
    missing_normal: bool,
    indices: Vec<u32>,
    /// For each file vertex, the object's vertex first made from it ([`NONE`]: none yet).
    first_use: Vec<u32>,
    /// The vertices made from a corner whose file vertex already has another one (the same
    /// `v` with another `vt` or `vn`, as flat shading has), hashed with foldhash: with std's
    /// SipHash, such files read 10-20% slower (`benches/obj.rs`).
    other_uses: foldhash::HashMap<Corner, u32>,
}

impl ObjectBuilder {
    /// The object's vertex for `corner` (made on first use).
    fn vertex(&mut self, corner: Corner, positions: &[Vec3], normals: &[Vec3]) -> u32 {
        let v = corner.v as usize;
        if self.first_use.len() <= v {
            self.first_use.resize(positions.len(), NONE);
        }
        let first = self.first_use[v];
        if first != NONE && self.made_from[first as usize] == corner {
            return first;
        }
        if first != NONE
            && let Some(&other) = self.other_uses.get(&corner)
        {
            return other;
        }
        let index = self.positions.len() as u32;
        if first == NONE {
            self.first_use[v] = index;
        } else {
            self.other_uses.insert(corner, index);
        }
        self.made_from.push(corner);
        self.positions.push(positions[v]);
        if corner.vn == NONE {
            self.missing_normal = true;
        } else if !self.missing_normal {
            self.normals.push(normals[corner.vn as usize]);
        }
        index
    }
}

impl ObjReader {
    /// Reads one line (without its line end); the error is the message for its line.
    fn line(&mut self, raw: &str) -> Result<(), String> {
        self.line_number += 1;
        let content = raw.find('#').map_or(raw, |k| &raw[..k]);
        let mut words = Words::new(content, self.ascii);
        let Some(keyword) = words.next() else {
            return Ok(());
        };
        match keyword {
            "v" => {
                // x y z, then w (which divides them) or a colour (not used)
                let mut xyzw = [0.0, 0.0, 0.0, 1.0];
                let count = numbers(words, keyword, content, 3, &mut xyzw)?;
                if count == 4 && xyzw[3] == 0.0 {
                    return Err(format!(
                        "expected a nonzero w (the fourth number) in {}",
                        quote(content.trim())
                    ));
                }
                if !matches!(count, 3 | 4 | 6) {
                    return Err(format!(
                        "expected x y z, x y z w or x y z r g b after \"v\", found {count} numbers: {}",
                        quote(content.trim())
                    ));
                }
                if self.positions.len() >= NONE as usize {
                    return Err("more vertices than a model may hold (4,294,967,294)".into());
                }
                let w = if count == 4 { xyzw[3] } else { 1.0 };
                let position = Vec3::new(xyzw[0] / w, xyzw[1] / w, xyzw[2] / w);
                if position.abs().max_element() > MAX_MODEL_COORDINATE as f32 {
                    return Err(format!(
                        "expected x/w, y/w and z/w of at most {MAX_MODEL_COORDINATE:e} in magnitude (single precision), found {} in {}",
                        position.abs().max_element(),
                        quote(content.trim())
                    ));
                }
                self.positions.push(position);
            }
            "vn" => {
                let mut xyz = [0.0f32; 3];
                numbers(words, keyword, content, 3, &mut xyz)?;
                self.normals.push(Vec3::from_array(xyz));
            }
            "vt" => {
                numbers(words, keyword, content, 1, &mut [])?;
                self.texcoords += 1;
            }
            "f" => self.face(words, content)?,
            "o" | "g" => self.end_object(),
            "usemtl" => {
                let name = content.trim_start()["usemtl".len()..].trim();
                let k = match self.used.iter().position(|n| n == name) {
                    Some(k) => k,
                    None => {
                        self.used.push(name.to_owned());
                        self.first_used_on.push(self.line_number);
                        self.used.len() - 1
                    }
                };
                let colored = self.libraries.iter().any(|l| l.color(name).is_some());
                self.colored_material = if colored { k as u32 } else { NONE };
            }
            "mtllib" => {
                self.libraries_named = Some(content.trim_start()["mtllib".len()..].to_owned());
            }
            _ => {}
        }
        Ok(())
    }

    /// Reads a face's corners, makes its vertices and its fan of triangles.
    fn face(&mut self, words: Words, content: &str) -> Result<(), String> {
        let counts = [
            ("vertex", self.positions.len()),
            ("texture coordinate", self.texcoords),
            ("normal", self.normals.len()),
        ];
        let too_few = |count: usize| {
            format!(
                "a face needs at least 3 vertices, found {count}: {}",
                quote(content.trim())
            )
        };
        let corners = &mut self.corners;
        corners.clear();
        for word in words {
            let corner = parse_corner(word, counts).map_err(|message| {
                // a face of too few corners is that error first
                let count = Words::new(content, self.ascii).count() - 1;
                if count < 3 { too_few(count) } else { message }
            })?;
            // corners split by material only where its colour is to be drawn
            let corner = Corner {
                material: self.colored_material,
                ..corner
            };
            corners.push(self.object.vertex(corner, &self.positions, &self.normals));
        }
        if corners.len() < 3 {
            return Err(too_few(corners.len()));
        }
        for k in 2..corners.len() {
            self.object
                .indices
                .extend([corners[0], corners[k - 1], corners[k]]);
        }
        Ok(())
    }

    /// Ends the current object: its vertices and triangles join the mesh.
    fn end_object(&mut self) {
        let object = &mut self.object;
        if object.indices.is_empty() {
            return;
        }
        let normals = if !object.missing_normal {
            object
                .normals
                .iter()
                .map(|n| n.normalize_or(Vec3::Y))
                .collect()
        } else {
            smooth_normals(&object.positions, &object.indices)
        };
        let base = self.mesh.positions.len() as u32;
        self.mesh.positions.append(&mut object.positions);
        self.mesh.normals.extend(normals);
        self.mesh
            .indices
            .extend(object.indices.drain(..).map(|i| i + base));
        for corner in object.made_from.drain(..) {
            object.first_use[corner.v as usize] = NONE;
            self.vertex_materials.push(corner.material);
        }
        object.normals.clear();
        object.missing_normal = false;
        object.other_uses.clear();
        self.objects += 1;
    }

    /// Reads the libraries of the `mtllib` line just read (of `file`): every word a
    /// library's relative address. One that cannot be had is a note.
    fn read_libraries(&mut self, names: &str, file: &str, resolve: &Resolve<'_>) {
        let line = self.line_number;
        for name in names.split_whitespace() {
            match resolve(name) {
                Ok(bytes) => {
                    let text = String::from_utf8_lossy(&bytes);
                    let library = Library::parse(&text, name);
                    self.notes.extend(library.notes.iter().cloned());
                    self.libraries.push(library);
                }
                Err(why) => self.notes.push(format!(
                    "{file}:{line}: note: material library {name}: {why}; its materials are drawn without their colours"
                )),
            }
        }
    }

    /// The mesh's colours from its materials' `Kd`, where a material in use has one; a note
    /// for each material used that no library read defines (when some library was read).
    fn color_by_materials(&mut self, file: &str) {
        let colors: Vec<Option<Vec4>> = self
            .used
            .iter()
            .map(|name| self.libraries.iter().rev().find_map(|l| l.color(name)))
            .collect();
        if !self.libraries.is_empty() {
            for (k, name) in self.used.iter().enumerate() {
                if !self.libraries.iter().any(|l| l.defines(name)) {
                    self.notes.push(format!(
                        "{file}:{}: note: material \"{name}\" is in no library read; its \
                         faces are drawn grey",
                        self.first_used_on[k]
                    ));
                }
            }
        }
        if colors.iter().all(Option::is_none) {
            return;
        }
        self.mesh.colors = self
            .vertex_materials
            .iter()
            .map(|&m| {
                colors
                    .get(m as usize)
                    .copied()
                    .flatten()
                    .unwrap_or(UNCOLORED_GREY)
            })
            .collect();
    }
}

/// Checks the numbers after `keyword`: at least `needed`, every one finite and at most
/// [`MAX_MODEL_COORDINATE`] in magnitude in single precision; the first `out.len()` go to
/// `out`. Returns how many there are.
fn numbers<'a>(
    words: impl Iterator<Item = &'a str>,
    keyword: &str,
    content: &str,
    needed: usize,
    out: &mut [f32],
) -> Result<usize, String> {
    // one look at each number: how many, the first that is not a finite number, the first
    // too large for single precision
    let (mut count, mut bad, mut big) = (0, None, None);
    for word in words {
        match word.parse::<f32>() {
            Ok(x) if x.abs() <= MAX_MODEL_COORDINATE as f32 => {
                if let Some(slot) = out.get_mut(count) {
                    *slot = x;
                }
            }
            // meshes are single precision (GPUs, glTF): what f32 cannot hold, or hold
            // through centring and scaling, is refused
            Ok(x) if x.is_finite() || word.parse::<f64>().is_ok_and(f64::is_finite) => {
                big.get_or_insert(word);
            }
            _ => {
                bad.get_or_insert(word);
            }
        }
        count += 1;
    }
    if count < needed {
        return Err(format!(
            "expected {needed} numbers after {keyword:?}, found {count}: {}",
            quote(content.trim())
        ));
    }
    if let Some(bad) = bad {
        return Err(format!(
            "expected a finite number, found {} in {}",
            quote(bad),
            quote(content.trim())
        ));
    }
    if let Some(big) = big {
        return Err(format!(
            "expected a coordinate of at most {MAX_MODEL_COORDINATE:e} in magnitude (single precision), found {} in {}",
            quote(big),
            quote(content.trim())
        ));
    }
    Ok(count)
}

/// A face's corner `v`, `v/vt`, `v//vn` or `v/vt/vn`, its indices resolved among the
/// `(kind, count)` entries defined before the face.
fn parse_corner(word: &str, counts: [(&str, usize); 3]) -> Result<Corner, String> {
    let mut indices = [NONE; 3];
    let mut rest = Some(word);
    for (k, ((kind, count), index)) in counts.into_iter().zip(&mut indices).enumerate() {
        let Some(text) = rest else {
            break;
        };
        let (part, after) = match text.bytes().position(|b| b == b'/') {
            Some(slash) => (&text[..slash], Some(&text[slash + 1..])),
            None => (text, None),
        };
        rest = after;
        // `v//vn`: no texture coordinate
        if part.is_empty() && k > 0 {
            continue;
        }
        *index = resolve_index(part, kind, count, word)?;
    }
    if rest.is_some() {
        return Err(format!(
            "expected v, v/vt, v//vn or v/vt/vn, found {}",
            quote(word)
        ));
    }
    let [v, vt, vn] = indices;
    Ok(Corner {
        v,
        vt,
        vn,
        material: NONE,
    })
}

/// The words of a line, split at whitespace as [`str::split_whitespace`] splits them: by a
/// byte scan where the whole text is ASCII (as OBJ files are), by characters otherwise.
struct Words<'a> {
    rest: &'a str,
    ascii: bool,
}

impl<'a> Words<'a> {
    fn new(line: &'a str, ascii: bool) -> Self {
        Words { rest: line, ascii }
    }
}

impl<'a> Iterator for Words<'a> {
    type Item = &'a str;

    fn next(&mut self) -> Option<&'a str> {
        let rest = self.rest;
        let (start, end) = if self.ascii {
            let bytes = rest.as_bytes();
            let start = bytes.iter().position(|&b| !is_ascii_space(b))?;
            let end = bytes[start..]
                .iter()
                .position(|&b| is_ascii_space(b))
                .map_or(bytes.len(), |n| start + n);
            (start, end)
        } else {
            let start = rest.find(|c: char| !c.is_whitespace())?;
            let end = rest[start..]
                .find(char::is_whitespace)
                .map_or(rest.len(), |n| start + n);
            (start, end)
        };
        self.rest = &rest[end..];
        Some(&rest[start..end])
    }
}

/// The ASCII characters that [`char::is_whitespace`] counts (unlike
/// [`u8::is_ascii_whitespace`], it includes the vertical tab).
fn is_ascii_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t'..=b'\r')
}

/// The 0-based entry that a face's index names among `count` defined before it (1-based,
/// or negative: -1 is the last one).
fn resolve_index(index: &str, kind: &str, count: usize, corner: &str) -> Result<u32, String> {
    let Ok(i) = index.parse::<i64>() else {
        return Err(format!("expected a {kind} index, found {}", quote(corner)));
    };
    let defined = count as i64;
    if (1..=defined).contains(&i) {
        return Ok((i - 1) as u32);
    }
    if (-defined..=-1).contains(&i) {
        return Ok((defined + i) as u32);
    }
    let kinds = match (kind, count) {
        (_, 1) => kind.to_owned(),
        ("vertex", _) => "vertices".to_owned(),
        _ => format!("{kind}s"),
    };
    let verb = if count == 1 { "is" } else { "are" };
    Err(if i == 0 {
        format!(
            "{kind} index 0 in {}: OBJ indices start at 1",
            quote(corner)
        )
    } else {
        format!("face refers to {kind} {i}, but only {count} {kinds} {verb} defined before it")
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::no_files;

    /// Two materials of a library beside the model: faces take their `Kd`, the corner both
    /// use becomes two vertices, faces before any `usemtl` are grey.
    #[test]
    fn materials_colour_their_faces() {
        let text = "mtllib paint.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\n\
                    usemtl red\nf 2 4 3\nusemtl blue\nf 3 4 1\n";
        let resolve = |uri: &str| -> Result<Vec<u8>, String> {
            assert_eq!(uri, "paint.mtl");
            Ok(b"newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n".to_vec())
        };
        let m = Model::parse_obj(text, "m.obj", &resolve).unwrap();
        assert!(m.notes.is_empty(), "{:?}", m.notes);
        let color_of = |t: usize| {
            let c: Vec<Vec4> = m.mesh.indices[3 * t..3 * t + 3]
                .iter()
                .map(|&i| m.mesh.colors[i as usize])
                .collect();
            assert!(c.iter().all(|&x| x == c[0]), "one colour a face");
            c[0]
        };
        assert_eq!(color_of(0), UNCOLORED_GREY);
        assert_eq!(color_of(1), Vec4::new(1.0, 0.0, 0.0, 1.0));
        assert_eq!(color_of(2), Vec4::new(0.0, 0.0, 1.0, 1.0));
        // 4 file vertices; 3 under no material, 3 red, 3 blue
        assert_eq!(m.mesh.positions.len(), 9);
        assert_eq!(m.mesh.colors.len(), 9);
    }

    /// What cannot be had is a note, and the model is read: a library that is not there,
    /// a material it does not define; `usemtl` with no `mtllib` at all is silent and draws
    /// one colour.
    #[test]
    fn missing_libraries_and_materials_are_notes() {
        let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        let m = Model::parse_obj(
            &format!("mtllib gone.mtl\n{tri}usemtl a\nf 1 2 3\n"),
            "m.obj",
            &no_files,
        )
        .unwrap();
        assert_eq!(m.notes.len(), 1, "{:?}", m.notes);
        assert!(
            m.notes[0].starts_with("m.obj:1: note: material library gone.mtl: needs gone.mtl"),
            "{}",
            m.notes[0]
        );
        assert!(m.mesh.colors.is_empty());
        let lib = |_: &str| -> Result<Vec<u8>, String> {
            Ok(b"newmtl b\nKd 0.2 0.4 0.6\nKd x\n".to_vec())
        };
        let m = Model::parse_obj(
            &format!("mtllib lib.mtl\n{tri}usemtl a\nf 1 2 3\nusemtl b\nf 3 2 1\n"),
            "m.obj",
            &lib,
        )
        .unwrap();
        assert_eq!(
            m.notes,
            [
                "lib.mtl:3: note: expected Kd r g b (numbers from 0 to 1), found \"Kd x\"; the material is drawn without its colour",
                "m.obj:5: note: material \"a\" is in no library read; its faces are drawn grey",
            ]
        );
        assert_eq!(m.mesh.colors[m.mesh.indices[0] as usize], UNCOLORED_GREY);
        assert_eq!(
            m.mesh.colors[m.mesh.indices[3] as usize],
            Vec4::new(0.2, 0.4, 0.6, 1.0)
        );
        let m = Model::parse_obj(&format!("{tri}usemtl a\nf 1 2 3\n"), "m.obj", &no_files).unwrap();
        assert!(m.notes.is_empty() && m.mesh.colors.is_empty());
    }

    fn parse(text: &str) -> Result<Model, String> {
        Model::parse_obj(text, "m.obj", &no_files).map_err(|e| e.to_string())
    }

    #[test]
    fn triangulates_and_merges() {
        let m = parse(
            "o a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n\
             o b\ng part\ns off\nusemtl red\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf -3 -2 -1\n",
        )
        .unwrap();
        assert_eq!(m.mesh.triangle_count(), 3);
        assert_eq!(m.objects, 2);
        assert_eq!(m.file_vertices, 7);
        assert_eq!(m.mesh.positions.len(), 7);
        // normals computed: the square lies in z = 0, wound counter-clockwise about +z
        assert!(m.mesh.normals[0].abs_diff_eq(Vec3::Z, 1e-6));
    }

    #[test]
    fn reads_slashed_faces_and_given_normals() {
        let m = parse(
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 -1\n\
             f 1/1/1 2/2/1 3/3/1\nf 1//1 3//1 2//1\n",
        )
        .unwrap();
        assert_eq!(m.mesh.triangle_count(), 2);
        assert!(m.mesh.normals.iter().all(|n| n.abs_diff_eq(-Vec3::Z, 1e-6)));
    }

    #[test]
    fn errors_carry_line_numbers() {
        assert_eq!(
            parse("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n").unwrap_err(),
            "m.obj:5: face refers to vertex 4, but only 3 vertices are defined before it"
        );
        assert_eq!(
            parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n").unwrap_err(),
            "m.obj:4: face refers to vertex -4, but only 3 vertices are defined before it"
        );
        assert_eq!(
            parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").unwrap_err(),
            "m.obj:4: vertex index 0 in \"0\": OBJ indices start at 1"
        );
        assert_eq!(
            parse("v 0 0\n").unwrap_err(),
            "m.obj:1: expected 3 numbers after \"v\", found 2: \"v 0 0\""
        );
        assert_eq!(
            parse("v 0 nan 0\n").unwrap_err(),
            "m.obj:1: expected a finite number, found \"nan\" in \"v 0 nan 0\""
        );
        assert_eq!(
            parse("v 0 1e48 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap_err(),
            "m.obj:1: expected a coordinate of at most 1e30 in magnitude (single precision), found \"1e48\" in \"v 0 1e48 0\""
        );
        assert_eq!(
            parse("v 0 0 0\nv 1 1 1\nf 1 2\n").unwrap_err(),
            "m.obj:3: a face needs at least 3 vertices, found 2: \"f 1 2\""
        );
        assert_eq!(
            parse("v 0 0 0\n# only points\n").unwrap_err(),
            "m.obj: no faces: a model needs at least one polygon"
        );
        assert_eq!(
            parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/2 2 3\n").unwrap_err(),
            "m.obj:4: face refers to texture coordinate 2, but only 0 texture coordinates are defined before it"
        );
    }

    #[test]
    fn w_colors_comments_and_what_is_skipped() {
        let m = parse(
            "mtllib /etc/passwd\nusemtl red\nv 2 4 6 2 # w divides\nv 1 0 0 0.5 0.5 0.5\n\
             v 0 1 0#glued comment\nl 1 2 3\np 1\ncstype bspline\ns 1\nf 1 2 3\n",
        )
        .unwrap();
        assert_eq!(m.mesh.positions[0], Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(m.mesh.positions[1], Vec3::X);
        assert_eq!(m.mesh.triangle_count(), 1);
        assert_eq!(
            parse("v 1 2 3 0\n").unwrap_err(),
            "m.obj:1: expected a nonzero w (the fourth number) in \"v 1 2 3 0\""
        );
        assert_eq!(
            parse("v 1e20 0 0 1e-20\n").unwrap_err(),
            "m.obj:1: expected x/w, y/w and z/w of at most 1e30 in magnitude (single precision), found inf in \"v 1e20 0 0 1e-20\""
        );
        assert_eq!(
            parse("v 0 0 0\nv 1 2 3 4 5\n").unwrap_err(),
            "m.obj:2: expected x y z, x y z w or x y z r g b after \"v\", found 5 numbers: \"v 1 2 3 4 5\""
        );
        assert_eq!(
            parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1 2 3/1/1/1\n").unwrap_err(),
            "m.obj:6: expected v, v/vt, v//vn or v/vt/vn, found \"3/1/1/1\""
        );
        // too few corners is said before a corner that does not exist
        assert_eq!(
            parse("v 0 0 0\nv 1 0 0\n f 1 5 \n").unwrap_err(),
            "m.obj:3: a face needs at least 3 vertices, found 2: \"f 1 5\""
        );
    }

    #[test]
    fn words_split_at_whitespace_as_rust_splits_it() {
        // a vertical tab in an ASCII file, a no-break space in another
        for text in [
            "v 0\u{b}0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            "v 0\u{a0}0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        ] {
            let m = parse(text).unwrap();
            assert_eq!(m.mesh.positions[0], Vec3::ZERO, "{text:?}");
        }
        assert_eq!(
            parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1\u{2003}2\n").unwrap_err(),
            "m.obj:4: a face needs at least 3 vertices, found 2: \"f 1\\u{2003}2\""
        );
    }

    #[test]
    fn vertices_and_normals_per_object() {
        // a corner without a normal: the object's normals are computed (+z for this winding)
        let m = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 -1\nf 1//1 2//1 3\n").unwrap();
        assert!(m.mesh.normals.iter().all(|n| n.abs_diff_eq(Vec3::Z, 1e-6)));
        // two objects on the same vertices get a copy each; one vertex with two normals is
        // two vertices
        let m = parse(
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 1 0 0\no a\nf 1//1 2//1 3//1\n\
             o b\nf 1//1 2//1 3//2\n",
        )
        .unwrap();
        assert_eq!(m.objects, 2);
        assert_eq!(m.mesh.positions.len(), 6);
        assert_eq!(m.mesh.indices, [0, 1, 2, 3, 4, 5]);
        assert_eq!(m.mesh.normals[5], Vec3::X);
        let m = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 1 0 0\nf 1//1 2//1 3//1 1//2\n")
            .unwrap();
        assert_eq!(m.mesh.positions.len(), 4);
        assert_eq!(m.mesh.indices, [0, 1, 2, 0, 2, 3]);
    }

    #[test]
    fn sized_for_a_path() {
        let m = parse("v 0 0 0\nv 4 0 0\nv 0 2 0\nf 1 2 3\n").unwrap();
        let pts: Vec<glam::DVec3> = (0..5)
            .map(|k| glam::DVec3::new(3.0 * k as f64, 4.0 * k as f64, 0.0))
            .collect();
        let path = pathfollow_core::Path::new(
            pathfollow_core::UniformCubicBSpline::new(pts, false).unwrap(),
        );
        // the curve runs from (3, 4) to (9, 12): diagonal 10
        assert!((m.mesh.sized_for_path(&path, 0.1).size() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn centring_and_scaling() {
        let m = parse("v 0 0 0\nv 4 0 0\nv 0 2 0\nf 1 2 3\n").unwrap();
        let c = m.mesh.centred_and_scaled(1.0);
        let (lo, hi) = c.bounding_box();
        assert!(lo.abs_diff_eq(Vec3::new(-0.5, -0.25, 0.0), 1e-6));
        assert!(hi.abs_diff_eq(Vec3::new(0.5, 0.25, 0.0), 1e-6));
    }
}
