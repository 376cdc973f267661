//! STL models (stereolithography: 3D printing and engineering), binary and ASCII.
//!
//! * Binary: an 80-byte header, a little-endian `u32` triangle count `n`, then `n` records
//!   of 50 bytes (a normal and three vertices as `f32`, and a 2-byte attribute count). The
//!   file must be exactly `84 + 50 n` bytes long.
//! * ASCII: `solid [name]`, then per triangle `facet normal nx ny nz`, `outer loop`, three
//!   `vertex x y z`, `endloop`, `endfacet`, and `endsolid [name]`; keywords in any case,
//!   any whitespace between words. Several solids in one file are merged.
//!
//! A binary file may begin with the word `solid` too (many exporters write it in the
//! header), so the length decides: a file whose length is `84 + 50 n` for the count it
//! states is binary. Every coordinate must be finite and at most
//! [`MAX_MODEL_COORDINATE`] in magnitude. STL has no
//! shared vertices and no colours: each triangle keeps its own three corners and a flat
//! normal made from them (the file's normal where the triangle has no area), so facets and
//! sharp edges look as the file means them. Errors name the file and the triangle (binary)
//! or the line (ASCII).

use glam::Vec3;
use pathfollow_core::mesh::Mesh;

use crate::error::InputError;
use crate::model::{MAX_MODEL_COORDINATE, Model};

/// Bytes before a binary file's triangles: the header and the count.
const BINARY_HEAD: usize = 84;
/// Bytes of one binary triangle record.
const BINARY_RECORD: usize = 50;

/// Whether `bytes` look like an STL file: a binary one's length for its count, or an ASCII
/// one's `solid` with a `facet` after it.
#[must_use]
pub fn looks_like_stl(bytes: &[u8]) -> bool {
    binary_count(bytes).is_some() || {
        let head = &bytes[..bytes.len().min(1024)];
        let text = String::from_utf8_lossy(head).to_ascii_lowercase();
        text.trim_start().starts_with("solid") && text.contains("facet")
    }
}

/// The triangle count of a binary file whose length agrees with it.
fn binary_count(bytes: &[u8]) -> Option<usize> {
    let count = u32::from_le_bytes(bytes.get(80..84)?.try_into().ok()?) as usize;
    (bytes.len() == BINARY_HEAD + count.checked_mul(BINARY_RECORD)?).then_some(count)
}

impl Model {
    /// Parses the bytes of an STL file, binary or ASCII; `file` names it in errors.
    ///
    /// # Errors
    ///
    /// [`InputError`] naming the file and the triangle or line: a binary file whose
    /// length is not the one its count states, an ASCII file that is not STL's grammar, a
    /// coordinate not a number or too large, no triangle.
    pub fn parse_stl_bytes(bytes: &[u8], file: &str) -> Result<Model, InputError> {
        // a binary file's header may begin with `solid` too: ASCII is text as well
        let ascii = starts_with_solid(bytes) && looks_like_text(bytes);
        let model = if binary_count(bytes).is_some() {
            parse_binary(bytes, file)?
        } else if ascii {
            let text = crate::error::text_from_bytes(bytes.to_vec(), file)?;
            parse_ascii(&text, file)?
        } else if bytes.len() >= BINARY_HEAD {
            let count = u32::from_le_bytes(bytes[80..84].try_into().expect("4 bytes"));
            let needs = BINARY_HEAD as u64 + u64::from(count) * BINARY_RECORD as u64;
            return Err(InputError::file(
                file,
                format!(
                    "a binary STL of {count} triangle{} needs {needs} bytes; the file has {} ({})",
                    if count == 1 { "" } else { "s" },
                    bytes.len(),
                    if (bytes.len() as u64) < needs {
                        "cut short"
                    } else {
                        "with bytes after its last triangle"
                    }
                ),
            ));
        } else {
            return Err(InputError::file(
                file,
                "not an STL file: too short for a binary one, and it does not begin with `solid`",
            ));
        };
        if model.mesh.indices.is_empty() {
            return Err(InputError::file(file, "no triangles in this STL file"));
        }
        Ok(model)
    }
}

/// Whether the file's first kilobyte reads as text (UTF-8, no NUL): an ASCII STL's does, a
/// binary one's (its counts and floats) does not, whatever word its header begins with.
fn looks_like_text(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(1024)];
    let text = match std::str::from_utf8(head) {
        Ok(text) => text,
        // a character cut at the kilobyte's end
        Err(e) if e.error_len().is_none() => {
            std::str::from_utf8(&head[..e.valid_up_to()]).unwrap_or_default()
        }
        Err(_) => return false,
    };
    !text.contains('\0')
}

fn starts_with_solid(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(64)];
    let start = head
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(head.len());
    head[start..].len() >= 5 && head[start..start + 5].eq_ignore_ascii_case(b"solid")
}

/// Appends one triangle with its flat normal (`given` where its corners make no area).
fn push_triangle(mesh: &mut Mesh, corners: [Vec3; 3], given: Vec3) {
    let normal = (corners[1] - corners[0])
        .cross(corners[2] - corners[0])
        .try_normalize()
        .or_else(|| given.try_normalize())
        .unwrap_or(Vec3::Y);
    let first = mesh.positions.len() as u32;
    mesh.positions.extend(corners);
    mesh.normals.extend([normal; 3]);
    mesh.indices.extend([first, first + 1, first + 2]);
}

/// A coordinate checked: finite and within [`MAX_MODEL_COORDINATE`].
fn checked(v: Vec3) -> Result<Vec3, String> {
    if !v.is_finite() {
        return Err(format!(
            "a coordinate is not a number: ({}, {}, {})",
            v.x, v.y, v.z
        ));
    }
    if v.abs().max_element() > MAX_MODEL_COORDINATE as f32 {
        return Err(format!(
            "a coordinate is larger than {MAX_MODEL_COORDINATE:e}: ({}, {}, {})",
            v.x, v.y, v.z
        ));
    }
    Ok(v)
}

fn parse_binary(bytes: &[u8], file: &str) -> Result<Model, InputError> {
    let count = binary_count(bytes).expect("checked by the caller");
    let mut mesh = Mesh {
        positions: Vec::with_capacity(3 * count),
        normals: Vec::with_capacity(3 * count),
        indices: Vec::with_capacity(3 * count),
        colors: Vec::new(),
    };
    for (i, record) in bytes[BINARY_HEAD..].chunks_exact(BINARY_RECORD).enumerate() {
        let f =
            |k: usize| f32::from_le_bytes(record[4 * k..4 * k + 4].try_into().expect("4 bytes"));
        let v = |k: usize| Vec3::new(f(3 * k), f(3 * k + 1), f(3 * k + 2));
        let corner = |k: usize| {
            checked(v(k)).map_err(|m| InputError::file(file, format!("triangle {}: {m}", i + 1)))
        };
        let corners = [corner(1)?, corner(2)?, corner(3)?];
        // a normal that is not a number is the file's to get wrong: the corners decide
        push_triangle(&mut mesh, corners, v(0));
    }
    Ok(Model {
        mesh,
        file_vertices: 3 * count,
        objects: 1,
        notes: Vec::new(),
        clips: Vec::new(),
        generator: None,
    })
}

/// Where an ASCII file is in a facet.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Expect {
    Solid,
    FacetOrEnd,
    OuterLoop,
    Vertex(usize),
    EndLoop,
    EndFacet,
}

fn parse_ascii(text: &str, file: &str) -> Result<Model, InputError> {
    let mut mesh = Mesh::default();
    let (mut expect, mut normal, mut corners) = (Expect::Solid, Vec3::ZERO, [Vec3::ZERO; 3]);
    let mut solids = 0;
    let numbers = |words: &mut std::str::SplitAsciiWhitespace<'_>| -> Result<Vec3, String> {
        let mut v = [0.0f32; 3];
        for c in &mut v {
            let w = words.next().ok_or("expected three numbers")?;
            *c = w
                .parse::<f32>()
                .map_err(|_| format!("expected a number, found {w:?}"))?;
        }
        if words.next().is_some() {
            return Err("expected three numbers, found more".to_owned());
        }
        Ok(Vec3::from_array(v))
    };
    for (i, line) in text.lines().enumerate() {
        let at = |m: String| InputError::line(file, i + 1, m);
        let mut words = line.split_ascii_whitespace();
        let Some(word) = words.next() else { continue };
        let word = word.to_ascii_lowercase();
        expect = match (expect, word.as_str()) {
            (Expect::Solid, "solid") => {
                solids += 1;
                Expect::FacetOrEnd
            }
            (Expect::FacetOrEnd, "facet") => {
                if !words
                    .next()
                    .is_some_and(|w| w.eq_ignore_ascii_case("normal"))
                {
                    return Err(at("expected `facet normal nx ny nz`".to_owned()));
                }
                normal = numbers(&mut words).map_err(at)?;
                Expect::OuterLoop
            }
            (Expect::FacetOrEnd, "endsolid") => Expect::Solid,
            (Expect::OuterLoop, "outer") => {
                if !words.next().is_some_and(|w| w.eq_ignore_ascii_case("loop")) {
                    return Err(at("expected `outer loop`".to_owned()));
                }
                Expect::Vertex(0)
            }
            (Expect::Vertex(k), "vertex") => {
                corners[k] = numbers(&mut words).and_then(checked).map_err(at)?;
                if k == 2 {
                    Expect::EndLoop
                } else {
                    Expect::Vertex(k + 1)
                }
            }
            (Expect::EndLoop, "endloop") => Expect::EndFacet,
            (Expect::EndFacet, "endfacet") => {
                push_triangle(&mut mesh, corners, normal);
                Expect::FacetOrEnd
            }
            (expected, found) => {
                let wanted = match expected {
                    Expect::Solid => "`solid`",
                    Expect::FacetOrEnd => "`facet normal` or `endsolid`",
                    Expect::OuterLoop => "`outer loop`",
                    Expect::Vertex(_) => "`vertex x y z`",
                    Expect::EndLoop => "`endloop` after three vertices",
                    Expect::EndFacet => "`endfacet`",
                };
                return Err(at(format!("expected {wanted}, found {found:?}")));
            }
        };
    }
    if expect != Expect::Solid {
        return Err(InputError::file(
            file,
            "the STL file ends inside a solid: `endsolid` is missing (a truncated file?)",
        ));
    }
    let vertices = mesh.positions.len();
    Ok(Model {
        mesh,
        file_vertices: vertices,
        objects: solids,
        notes: Vec::new(),
        clips: Vec::new(),
        generator: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TETRA: &str = "solid t\n facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n  endloop\n endfacet\n facet normal 0 -1 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 0 1\n  endloop\n endfacet\nendsolid t\n";

    fn binary(triangles: &[[[f32; 3]; 3]], header: &[u8]) -> Vec<u8> {
        let mut b = header.to_vec();
        b.resize(80, b' ');
        b.extend((triangles.len() as u32).to_le_bytes());
        for t in triangles {
            b.extend([0u8; 12]);
            for v in t {
                for c in v {
                    b.extend(c.to_le_bytes());
                }
            }
            b.extend([0u8; 2]);
        }
        b
    }

    #[test]
    fn a_binary_file_headed_solid_that_is_cut_or_padded_says_its_size() {
        let tris = [[[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]; 5];
        let whole = binary(&tris, b"solid part exported by a CAD program");
        assert_eq!(whole.len(), 334);
        let err = |bytes: &[u8]| {
            Model::parse_stl_bytes(bytes, "trunc.stl")
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            err(&whole[..184]),
            "trunc.stl: a binary STL of 5 triangles needs 334 bytes; the file has 184 (cut short)"
        );
        let mut padded = whole.clone();
        padded.extend([0u8; 16]);
        assert_eq!(
            err(&padded),
            "trunc.stl: a binary STL of 5 triangles needs 334 bytes; the file has 350 (with bytes after its last triangle)"
        );
    }

    #[test]
    fn ascii_and_binary_give_the_same_triangles() {
        let a = Model::parse_stl_bytes(TETRA.as_bytes(), "t.stl").unwrap();
        let tris = [
            [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
        ];
        // a binary header that begins with "solid", as many exporters write it
        let b =
            Model::parse_stl_bytes(&binary(&tris, b"solid from a CAD program"), "t.stl").unwrap();
        assert_eq!(a.mesh.positions, b.mesh.positions);
        assert_eq!(a.mesh.triangle_count(), 2);
        // flat normals from the corners' winding
        assert!((a.mesh.normals[0] - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6);
        assert!((a.mesh.normals[3] - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-6);
    }

    #[test]
    fn bad_files_say_where_and_what() {
        let err = |bytes: &[u8]| {
            Model::parse_stl_bytes(bytes, "m.stl")
                .unwrap_err()
                .to_string()
        };
        let tris = [[[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]];
        let mut cut = binary(&tris, b"bin");
        cut.truncate(cut.len() - 7);
        assert_eq!(
            err(&cut),
            "m.stl: a binary STL of 1 triangle needs 134 bytes; the file has 127 (cut short)"
        );
        let nan = binary(
            &[[[0.0, f32::NAN, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]],
            b"bin",
        );
        assert!(
            err(&nan).starts_with("m.stl: triangle 1: a coordinate is not a number"),
            "{}",
            err(&nan)
        );
        assert_eq!(
            err(&binary(&[], b"bin")),
            "m.stl: no triangles in this STL file"
        );
        let bad = TETRA.replace(
            "   vertex 1 0 0\n  endloop\n endfacet\n facet",
            "   vertex 1 zero 0\n  endloop\n endfacet\n facet",
        );
        assert_eq!(
            err(bad.as_bytes()),
            "m.stl:6: expected a number, found \"zero\""
        );
        let short = &TETRA[..TETRA.len() - 11];
        assert_eq!(
            err(short.as_bytes()),
            "m.stl: the STL file ends inside a solid: `endsolid` is missing (a truncated file?)"
        );
        let swapped = TETRA.replacen("  endloop\n endfacet", " endfacet\n  endloop", 1);
        assert_eq!(
            err(swapped.as_bytes()),
            "m.stl:7: expected `endloop` after three vertices, found \"endfacet\""
        );
        assert!(err(b"hello").contains("does not begin with `solid`"));
    }

    #[test]
    fn stl_is_told_by_name_and_by_content() {
        use crate::scene::{ModelFormat, model_format};
        assert_eq!(model_format("part.STL"), Some(ModelFormat::Stl));
        assert_eq!(model_format("part.obj"), Some(ModelFormat::Obj));
        assert!(looks_like_stl(TETRA.as_bytes()));
        assert!(looks_like_stl(&binary(&[[[0.0; 3]; 3]], b"")));
        assert!(!looks_like_stl(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    }
}
