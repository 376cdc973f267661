//! Wavefront OBJ models, read with `tobj`.
//!
//! Polygons are triangulated (fans), negative (relative) indices and `v/vt/vn` faces are
//! understood, `g`, `o`, `s` and `usemtl` lines are accepted, and all objects of a file are
//! merged into one model. Normals are computed (area-weighted, smooth) for objects that have
//! none. Before `tobj` sees a file, a check pass gives every error a line number: faces that
//! name vertices that don't exist, vertices that aren't three finite numbers. Material
//! libraries (`mtllib`) are read only from the model's own folder, never outside it; their
//! contents are not used.

use std::io::BufReader;
use std::path::{Path, PathBuf};

use glam::Vec3;
use pathfollow_core::mesh::{Mesh, smooth_normals};

use crate::error::{InputError, quote, read_text};

/// A model read from a file: its mesh and what the file held.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The triangles, in the model's own coordinates.
    pub mesh: Mesh,
    /// `v` lines in the file (for [`Model::builtin_plane`], the mesh's own count).
    pub file_vertices: usize,
    /// Objects merged into this model.
    pub objects: usize,
}

impl Model {
    /// Reads an OBJ file.
    pub fn read_obj(path: &Path) -> Result<Model, InputError> {
        let file = path.display().to_string();
        let text = read_text(path, &file)?;
        let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::parse_obj(&text, &file, Some(&folder))
    }

    /// Parses the bytes of an OBJ file (UTF-8, optional byte-order mark), such as standard
    /// input; `file` names it in errors; material libraries are looked up in `folder` only
    /// (none when `None`).
    pub fn parse_obj_bytes(
        bytes: Vec<u8>,
        file: &str,
        folder: Option<&Path>,
    ) -> Result<Model, InputError> {
        let text = crate::error::text_from_bytes(bytes, file)?;
        Self::parse_obj(&text, file, folder)
    }

    /// Parses OBJ text; `file` names it in errors; material libraries are looked up in
    /// `folder` only (none when `None`).
    pub fn parse_obj(text: &str, file: &str, folder: Option<&Path>) -> Result<Model, InputError> {
        let options = tobj::LoadOptions {
            single_index: true,
            triangulate: true,
            ignore_points: true,
            ignore_lines: true,
        };
        let folder: Option<PathBuf> = folder.and_then(|f| {
            let f = if f.as_os_str().is_empty() {
                Path::new(".")
            } else {
                f
            };
            f.canonicalize().ok()
        });
        let read = || {
            let mut reader = BufReader::new(text.as_bytes());
            tobj::load_obj_buf(&mut reader, &options, |name| {
                load_material_inside(folder.as_deref(), name)
            })
        };
        // the check pass (line numbers for every error) and tobj's reading side by side: on
        // two cores a big model loads in the time of the slower of the two
        #[cfg(not(target_arch = "wasm32"))]
        let (counts, read) = std::thread::scope(|scope| {
            let reading = scope.spawn(read);
            let counts = check_obj(text, file);
            (counts, reading.join())
        });
        #[cfg(not(target_arch = "wasm32"))]
        let read = read.unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        #[cfg(target_arch = "wasm32")]
        let (counts, read) = (check_obj(text, file), read());
        let counts = counts?;
        let (models, _materials) =
            read.map_err(|e| InputError::file(file, format!("not a valid OBJ model: {e}")))?;
        let mut model = Model {
            mesh: Mesh::default(),
            file_vertices: counts.vertices,
            objects: models.len(),
        };
        for m in &models {
            let mesh = &m.mesh;
            let base = model.mesh.positions.len() as u32;
            let positions: Vec<Vec3> = mesh
                .positions
                .chunks_exact(3)
                .map(Vec3::from_slice)
                .collect();
            let count = positions.len();
            let indices: Vec<u32> = mesh.indices.clone();
            if indices.iter().any(|&i| i as usize >= count) {
                return Err(InputError::file(
                    file,
                    "a face refers to a vertex that does not exist",
                ));
            }
            let normals = if mesh.normals.len() == mesh.positions.len() && !mesh.normals.is_empty()
            {
                mesh.normals
                    .chunks_exact(3)
                    .map(|n| Vec3::from_slice(n).normalize_or(Vec3::Y))
                    .collect()
            } else {
                smooth_normals(&positions, &indices)
            };
            model.mesh.positions.extend(positions);
            model.mesh.normals.extend(normals);
            model.mesh.indices.extend(indices.iter().map(|i| i + base));
        }
        if model.mesh.indices.is_empty() {
            return Err(InputError::file(
                file,
                "no faces: a model needs at least one polygon",
            ));
        }
        Ok(model)
    }
}

fn load_material_inside(folder: Option<&Path>, name: &Path) -> tobj::MTLLoadResult {
    let folder = folder.ok_or(tobj::LoadError::OpenFileFailed)?;
    let candidate = folder
        .join(name)
        .canonicalize()
        .map_err(|_| tobj::LoadError::OpenFileFailed)?;
    if !candidate.starts_with(folder) {
        return Err(tobj::LoadError::OpenFileFailed);
    }
    tobj::load_mtl(candidate)
}

#[derive(Debug, Default)]
struct ObjCounts {
    vertices: usize,
}

/// The largest coordinate a model may have: single precision holds 3.4e38, and centring and
/// scaling must not overflow it.
pub const MAX_MODEL_COORDINATE: f64 = 1e30;

/// The check pass: every `v` holds at least three finite numbers, every face at least three
/// corners whose indices name existing `v`, `vt` and `vn` entries (indices refer to entries
/// defined before the face, as OBJ readers expect).
fn check_obj(text: &str, file: &str) -> Result<ObjCounts, InputError> {
    let (mut v, mut vt, mut vn) = (0usize, 0usize, 0usize);
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let content = raw.find('#').map_or(raw, |k| &raw[..k]).trim();
        let mut words = content.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        let err = |message: String| InputError::line(file, line_no, message);
        match keyword {
            "v" | "vn" | "vt" => {
                let needed = if keyword == "vt" { 1 } else { 3 };
                // one look at each number: how many, the first that is not a finite
                // number, the first too large for single precision
                let (mut count, mut bad, mut big) = (0, None, None);
                for w in words {
                    count += 1;
                    match w.parse::<f64>() {
                        Ok(x) if x.is_finite() => {
                            // meshes are single precision (GPUs, glTF): what f32 cannot
                            // hold is refused
                            if x.abs() > MAX_MODEL_COORDINATE && big.is_none() {
                                big = Some(w);
                            }
                        }
                        _ => {
                            bad.get_or_insert(w);
                        }
                    }
                }
                if count < needed {
                    return Err(err(format!(
                        "expected {needed} numbers after {keyword:?}, found {count}: {}",
                        quote(content)
                    )));
                }
                if let Some(bad) = bad {
                    return Err(err(format!(
                        "expected a finite number, found {} in {}",
                        quote(bad),
                        quote(content)
                    )));
                }
                if let Some(big) = big {
                    return Err(err(format!(
                        "expected a coordinate of at most {MAX_MODEL_COORDINATE:e} in magnitude (single precision), found {} in {}",
                        quote(big),
                        quote(content)
                    )));
                }
                match keyword {
                    "v" => v += 1,
                    "vt" => vt += 1,
                    _ => vn += 1,
                }
            }
            "f" => {
                let corners = words.clone().count();
                if corners < 3 {
                    return Err(err(format!(
                        "a face needs at least 3 vertices, found {corners}: {}",
                        quote(content)
                    )));
                }
                for corner in words {
                    let mut parts = corner.split('/');
                    for (kind, count) in [("vertex", v), ("texture coordinate", vt), ("normal", vn)]
                    {
                        // `kind` is singular; check_index makes the plural
                        match parts.next() {
                            None => break,
                            Some("") if kind != "vertex" => continue,
                            Some(index) => check_index(index, kind, count, corner).map_err(&err)?,
                        }
                    }
                    if parts.next().is_some() {
                        return Err(err(format!(
                            "expected v, v/vt, v//vn or v/vt/vn, found {}",
                            quote(corner)
                        )));
                    }
                }
            }
            _ => {}
        }
    }
    Ok(ObjCounts { vertices: v })
}

fn check_index(index: &str, kind: &str, count: usize, corner: &str) -> Result<(), String> {
    let Ok(i) = index.parse::<i64>() else {
        return Err(format!("expected a {kind} index, found {}", quote(corner)));
    };
    let defined = count as i64;
    let ok = (1..=defined).contains(&i) || (-defined..=-1).contains(&i);
    if ok {
        return Ok(());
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

    fn parse(text: &str) -> Result<Model, String> {
        Model::parse_obj(text, "m.obj", None).map_err(|e| e.to_string())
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
    fn material_libraries_are_read_only_inside_the_model_folder() {
        let dir = tempfile::tempdir().unwrap();
        let inner = dir.path().join("models");
        std::fs::create_dir(&inner).unwrap();
        let mtl = b"newmtl red\nKd 1 0 0\n";
        std::fs::write(dir.path().join("outside.mtl"), mtl).unwrap();
        std::fs::write(inner.join("inside.mtl"), mtl).unwrap();
        let folder = inner.canonicalize().unwrap();
        let (materials, _) = load_material_inside(Some(&folder), Path::new("inside.mtl")).unwrap();
        assert_eq!(materials[0].diffuse, Some([1.0, 0.0, 0.0]));
        for name in ["../outside.mtl", "/etc/passwd"] {
            assert!(
                load_material_inside(Some(&folder), Path::new(name)).is_err(),
                "{name}"
            );
        }
        // and a model naming the outside file still loads
        let obj = "mtllib ../outside.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let m = Model::parse_obj(obj, "m.obj", Some(&inner)).unwrap();
        assert_eq!(m.mesh.triangle_count(), 1);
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
