//! The OBJ reader against `tobj` (the reader it replaced, as an independent reference): the
//! same meshes for the course's models and for generated files of every face form.

use std::io::BufReader;
use std::path::Path;

use glam::Vec3;
use pathfollow_core::mesh::{Mesh, smooth_normals};
use pathfollow_io::Model;
use proptest::prelude::*;

/// The model `tobj` makes of `text`, merged the way pathfollow merged it when it read OBJ
/// through `tobj` (one index per vertex, triangulated; normals kept where every vertex of an
/// object has one, smooth normals otherwise).
fn through_tobj(text: &str) -> (Mesh, usize) {
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _) = tobj::load_obj_buf(&mut BufReader::new(text.as_bytes()), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .expect("tobj reads the file");
    let mut mesh = Mesh::default();
    for m in &models {
        let base = mesh.positions.len() as u32;
        let positions: Vec<Vec3> = m
            .mesh
            .positions
            .chunks_exact(3)
            .map(Vec3::from_slice)
            .collect();
        let normals =
            if !m.mesh.normals.is_empty() && m.mesh.normals.len() == m.mesh.positions.len() {
                m.mesh
                    .normals
                    .chunks_exact(3)
                    .map(|n| Vec3::from_slice(n).normalize_or(Vec3::Y))
                    .collect()
            } else {
                smooth_normals(&positions, &m.mesh.indices)
            };
        mesh.positions.extend(positions);
        mesh.normals.extend(normals);
        mesh.indices.extend(m.mesh.indices.iter().map(|i| i + base));
    }
    (mesh, models.len())
}

fn assert_same(text: &str, name: &str) {
    let ours = Model::parse_obj(text, name, &pathfollow_io::model::no_files)
        .unwrap_or_else(|e| panic!("{e}"));
    let (mesh, objects) = through_tobj(text);
    assert_eq!(ours.objects, objects, "{name}: objects");
    assert_eq!(ours.mesh.indices, mesh.indices, "{name}: indices");
    // bit for bit: the same numbers parsed the same way
    let bits = |v: &[Vec3]| {
        v.iter()
            .map(|p| p.to_array().map(f32::to_bits))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        bits(&ours.mesh.positions),
        bits(&mesh.positions),
        "{name}: positions"
    );
    assert_eq!(
        bits(&ours.mesh.normals),
        bits(&mesh.normals),
        "{name}: normals"
    );
}

#[test]
fn the_course_models_read_as_tobj_reads_them() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/testdata/models");
    let Ok(entries) = std::fs::read_dir(&folder) else {
        eprintln!("SKIPPED: no course models at {}", folder.display());
        return;
    };
    let mut read = 0;
    for entry in entries {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "obj") {
            let text = std::fs::read_to_string(&path).unwrap();
            assert_same(&text, &path.display().to_string());
            read += 1;
        }
    }
    assert!(
        read >= 8,
        "only {read} course models found in {}",
        folder.display()
    );
}

/// One line of a generated OBJ file.
#[derive(Debug, Clone)]
enum Line {
    /// `v`, with a `w` when told (and the file has no colours).
    Vertex([f32; 3], Option<f32>),
    Normal([f32; 3]),
    TexCoord([f32; 2]),
    /// A face: for each corner, which vertex/texcoord/normal (taken modulo what exists, as
    /// a positive or a negative index) and the corner's form (0: v, 1: v/vt, 2: v//vn,
    /// 3: v/vt/vn).
    Face(Vec<(u16, bool)>, u8),
    Object(bool),
    Other(&'static str),
}

fn line() -> impl Strategy<Value = Line> {
    let coord = || -100.0f32..100.0;
    prop_oneof![
        4 => ([coord(), coord(), coord()], prop::option::weighted(0.1, 0.5f32..4.0))
            .prop_map(|(p, w)| Line::Vertex(p, w)),
        2 => [coord(), coord(), coord()].prop_map(Line::Normal),
        1 => [0.0f32..1.0, 0.0f32..1.0].prop_map(Line::TexCoord),
        4 => (prop::collection::vec((any::<u16>(), any::<bool>()), 3..7), 0u8..4)
            .prop_map(|(c, form)| Line::Face(c, form)),
        1 => any::<bool>().prop_map(Line::Object),
        1 => prop::sample::select(vec!["s off", "s 1", "usemtl red", "# a comment", "", "  \t"])
            .prop_map(Line::Other),
    ]
}

/// The text of `lines`, only faces whose corners can exist kept; an object line never last
/// (tobj counts an empty object at the end). With `colors`, every vertex has one (tobj
/// refuses a file where only some have).
fn obj_text(lines: &[Line], colors: bool) -> String {
    let (mut v, mut vt, mut vn) = (0usize, 0usize, 0usize);
    let mut text = String::new();
    let index = |pick: u16, negative: bool, count: usize| {
        let i = usize::from(pick) % count;
        if negative {
            format!("-{}", count - i)
        } else {
            (i + 1).to_string()
        }
    };
    for line in lines {
        match line {
            Line::Vertex(p, w) => {
                v += 1;
                text += &format!("v {} {} {}", p[0], p[1], p[2]);
                if colors {
                    text += " 0.5 0.25 1";
                } else if let Some(w) = w {
                    text += &format!(" {w}");
                }
            }
            Line::Normal(n) => {
                vn += 1;
                text += &format!("vn {} {} {}", n[0], n[1], n[2]);
            }
            Line::TexCoord(t) => {
                vt += 1;
                text += &format!("vt {} {}", t[0], t[1]);
            }
            Line::Face(corners, form) => {
                let needs_vt = matches!(form, 1 | 3);
                let needs_vn = matches!(form, 2 | 3);
                if v == 0 || (needs_vt && vt == 0) || (needs_vn && vn == 0) {
                    continue;
                }
                text += "f";
                for (k, &(pick, negative)) in corners.iter().enumerate() {
                    // the same pick for all three: corners that share a vertex share the
                    // rest too, sometimes
                    let other = pick.wrapping_add(k as u16 % 2);
                    text += &format!(" {}", index(pick, negative, v));
                    match form {
                        1 => text += &format!("/{}", index(other, negative, vt)),
                        2 => text += &format!("//{}", index(other, negative, vn)),
                        3 => {
                            text += &format!(
                                "/{}/{}",
                                index(other, negative, vt),
                                index(pick, !negative, vn)
                            );
                        }
                        _ => {}
                    }
                }
            }
            Line::Object(group) => text += if *group { "g part" } else { "o thing" },
            Line::Other(other) => text += other,
        }
        text.push('\n');
    }
    let color = if colors { " 1 1 1" } else { "" };
    for p in ["0 0 0", "1 0 0", "0 1 0"] {
        text += &format!("v {p}{color}\n");
    }
    text + "f -3 -2 -1\n"
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn generated_files_read_as_tobj_reads_them(
        lines in prop::collection::vec(line(), 0..60),
        colors in prop::bool::weighted(0.1),
    ) {
        assert_same(&obj_text(&lines, colors), "generated.obj");
    }
}

/// A big file of one object, the form of the benchmark's sphere: a grid of quads.
#[test]
fn a_grid_of_quads_reads_as_tobj_reads_it() {
    let n = 120;
    let mut text = String::new();
    for i in 0..=n {
        for j in 0..=n {
            let (x, y) = (i as f32 / n as f32, j as f32 / n as f32);
            text += &format!("v {x} {y} {}\n", (x * 7.0).sin() * (y * 5.0).cos());
        }
    }
    for i in 0..n {
        for j in 0..n {
            let a = i * (n + 1) + j + 1;
            text += &format!("f {a} {} {} {}\n", a + n + 1, a + n + 2, a + 1);
        }
    }
    assert_same(&text, "grid.obj");
}

/// A line for the soup: mostly well formed, sometimes words in any order.
fn soup_line() -> impl Strategy<Value = String> {
    let word = prop::sample::select(vec![
        "v",
        "vn",
        "vt",
        "f",
        "o",
        "g",
        "l",
        "#",
        " ",
        "\t",
        "1",
        "2",
        "-1",
        "-3",
        "0",
        "1/1",
        "1//1",
        "1/1/1",
        "2/",
        "/",
        "//",
        "1e39",
        "-0",
        "nan",
        "inf",
        "0.5",
        "99999999999999999999",
        "\u{a0}",
        "\u{b}",
        "é",
    ]);
    let line = prop::sample::select(vec![
        "v 0 0 0",
        "v 1 0 0",
        "v 0 1 0",
        "v 1 1 1 2",
        "v 0 0 1 0.5 0.5 0.5",
        "v 1e-30 -1e30 0",
        "vn 0 0 1",
        "vn 0 0 0",
        "vn 3 4 0",
        "vt 0 0",
        "vt 1",
        "f 1 2 3",
        "f -1 -2 -3",
        "f 1//1 2//1 3//1",
        "f 1/1/1 2/1/1 3/1/1 4/1/1",
        "f 1 2 3 4 5",
        "f 1 1 1",
        "o a",
        "g",
        "s 1",
        "# c",
        "",
        "l 1 2",
        "usemtl x",
    ]);
    prop_oneof![
        6 => line.prop_map(str::to_owned),
        1 => prop::collection::vec(word, 0..8).prop_map(|w| w.join(" ")),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Lines of a soup, some nonsense: reading never panics, and a model read has indices
    /// that name its vertices, finite positions and finite unit normals.
    #[test]
    fn any_text_reads_or_fails_cleanly(
        lines in prop::collection::vec(soup_line(), 0..40),
        crlf in any::<bool>(),
    ) {
        let text = lines.join(if crlf { "\r\n" } else { "\n" });
        if let Ok(m) = Model::parse_obj(&text, "soup.obj", &pathfollow_io::model::no_files) {
            let n = m.mesh.positions.len();
            prop_assert!(m.mesh.indices.iter().all(|&i| (i as usize) < n));
            prop_assert_eq!(m.mesh.normals.len(), n);
            prop_assert!(m.mesh.normals.iter().all(|v| v.is_finite() && (v.length() - 1.0).abs() < 1e-5));
            prop_assert!(m.mesh.positions.iter().all(|p| p.is_finite()));
        }
    }
}
