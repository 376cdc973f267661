//! `pathfollow export` as a user runs it: files the Khronos glTF validator accepts with no
//! errors and no warnings, for every combination of options; clear failures that leave no
//! partial file.

mod common;

use std::path::{Path, PathBuf};

use common::{gltf_validator, pathfollow, root};
use glam::{DQuat, DVec3};

/// A model with quads, no normals and a second object, and a loop path: the inputs the
/// export test varies besides the built-ins.
fn fixtures(d: &Path) -> (PathBuf, PathBuf) {
    let quads = common::write(
        d,
        "box.obj",
        b"o box\nv -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n\
          f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n\
          o fin\nv 0 1 0\nv 0 2 -1\nv 0 1 -1\nf -3 -2 -1\n",
    );
    let heart = common::write(
        d,
        "loop.txt",
        b"1.7 -5.4 -0.2\n-0.6 -6.1 0.3\n-8.0 1.7 -0.1\n-3.9 5.4 0.3\n-2.3 0.7 -1.0\n1.5 4.8 2.0\n",
    );
    (quads, heart)
}

/// The arguments of one export: to `out`, with these options; `files` is a model and a
/// closed path, or the built-ins.
fn export_args(
    out: &Path,
    timing: &str,
    with_path: bool,
    all_methods: bool,
    files: Option<(&Path, &Path)>,
) -> Vec<String> {
    let mut args: Vec<String> = ["export", "--out"].map(String::from).to_vec();
    args.push(out.display().to_string());
    args.extend(["--timing", timing, "--duration", "3"].map(String::from));
    if with_path {
        args.push("--with-path".into());
    }
    if all_methods {
        args.push("--all-methods".into());
    } else {
        args.extend(["--method", "frenet"].map(String::from));
    }
    if let Some((model, path)) = files {
        args.extend(["--model".to_owned(), model.display().to_string()]);
        args.extend(["--forward", "-Z", "--closed", "--path"].map(String::from));
        args.push(path.display().to_string());
    }
    args
}

/// Runs an export and asserts it worked.
fn assert_exports(args: &[String]) {
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = pathfollow(&refs);
    assert!(o.status.success(), "{args:?}: {}", common::stderr(&o));
}

/// Every file has no validator error and no warning (where the validator is there).
fn assert_validate_cleanly(files: &[PathBuf]) {
    let Some(mut validate) = gltf_validator() else {
        return;
    };
    let o = validate.args(files).output().unwrap();
    let report = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<serde_json::Value> = report
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), files.len(), "{report}");
    for r in &lines {
        assert_eq!(r["errors"], 0, "{r}");
        assert_eq!(r["warnings"], 0, "{r}");
    }
}

#[test]
fn every_option_combination_validates_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (quads, heart) = fixtures(d);
    let mut files = Vec::new();
    for ext in ["glb", "gltf"] {
        for with_path in [false, true] {
            for all_methods in [false, true] {
                for timing in ["param", "speed"] {
                    for inputs in [None, Some((quads.as_path(), heart.as_path()))] {
                        let out = d.join(format!("anim{}.{ext}", files.len()));
                        assert_exports(&export_args(&out, timing, with_path, all_methods, inputs));
                        files.push(out);
                    }
                }
            }
        }
    }
    assert_eq!(files.len(), 32);
    assert_validate_cleanly(&files);
}

/// The course's F-16, where the course's files are there.
fn course_plane() -> Option<PathBuf> {
    Some(common::testdata()?.join("models/f16.obj"))
}

#[test]
fn the_course_plane_with_every_method_validates_cleanly() {
    let Some(data) = course_plane() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f16.glb");
    assert_exports(
        &[
            "export",
            "--model",
            data.to_str().unwrap(),
            "--all-methods",
            "--with-path",
            "--out",
            out.to_str().unwrap(),
        ]
        .map(String::from),
    );
    assert_validate_cleanly(&[out]);
}

#[test]
fn a_tilted_path_and_its_ribbon_validate_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let tilted = common::write(
        d,
        "tilted.txt",
        b"0 0 0 0\n0 10 5 30\n10 10 10 60\n10 0 15 90\n0 0 20 120\n0 10 25 150\n10 10 30 400\n",
    );
    let mut files = Vec::new();
    for (name, closed) in [("open.glb", false), ("closed.gltf", true)] {
        let out = d.join(name);
        let mut args: Vec<String> = ["export", "--all-methods", "--with-path", "--path"]
            .map(String::from)
            .to_vec();
        args.push(tilted.display().to_string());
        args.extend(["--out".to_owned(), out.display().to_string()]);
        if closed {
            // and the ribbon, its two sides two materials
            args.extend(["--closed", "--ribbon"].map(String::from));
        }
        assert_exports(&args);
        files.push(out);
    }
    assert_validate_cleanly(&files);
}

#[test]
fn the_validator_catches_a_broken_file() {
    // a file whose key-time minimum lies: the validation above would notice such mistakes
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.gltf");
    assert!(
        pathfollow(&["export", "--out", out.to_str().unwrap()])
            .status
            .success()
    );
    let mut doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    for a in doc["accessors"].as_array_mut().unwrap() {
        if a["type"] == "SCALAR" && a.get("min").is_some() {
            a["min"] = serde_json::json!([0.5]);
        }
    }
    let broken = dir.path().join("broken.gltf");
    std::fs::write(&broken, serde_json::to_vec(&doc).unwrap()).unwrap();
    let Some(mut validate) = gltf_validator() else {
        return;
    };
    let o = validate.arg(&broken).output().unwrap();
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(r["errors"].as_u64().unwrap() > 0, "{r}");
}

#[test]
fn failures_are_clear_and_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let bad = d.join("bad.txt");
    std::fs::write(&bad, "0 0 0\n1 1\n").unwrap();
    let out = d.join("a.glb");
    let o = pathfollow(&[
        "export",
        "--path",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr).trim_end(),
        format!(
            "pathfollow: {}:2: expected 3 numbers, found 2: \"1 1\"",
            bad.display()
        )
    );
    let bad_obj = d.join("bad.obj");
    std::fs::write(&bad_obj, "v 0 0 0\nf 1 2 3\n").unwrap();
    let o = pathfollow(&[
        "export",
        "--model",
        bad_obj.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.obj:2: face refers to vertex 2"));
    let o = pathfollow(&["export", "--out", d.join("a.obj").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("must end in .glb"));
    let o = pathfollow(&[
        "export",
        "--out",
        d.join("missing/dir/a.glb").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        std::fs::read_dir(d).unwrap().count(),
        2,
        "only the two inputs: no partial output"
    );
}

/// `--curve-colour` gives the exported curve vertex colours (`COLOR_0`, one a vertex of
/// the line strip) that vary along it, and the files still validate cleanly.
#[test]
fn the_colored_curve_has_vertex_colors_and_validates() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for measure in ["ab", "twist", "step"] {
        let out = dir.path().join(format!("{measure}.gltf"));
        let args = [
            "export",
            "--with-path",
            "--curve-colour",
            measure,
            "--method",
            "frenet",
            "--out",
            out.to_str().unwrap(),
        ]
        .map(String::from);
        assert_exports(&args);
        let doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        let path_mesh = doc["meshes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == "path")
            .unwrap();
        let strip = &path_mesh["primitives"][0];
        let colors = &doc["accessors"][strip["attributes"]["COLOR_0"].as_u64().unwrap() as usize];
        let positions =
            &doc["accessors"][strip["attributes"]["POSITION"].as_u64().unwrap() as usize];
        assert_eq!(colors["type"], "VEC4", "{measure}");
        assert_eq!(colors["count"], positions["count"], "{measure}");
        files.push(out);
    }
    let plain = dir.path().join("plain.gltf");
    assert_exports(&["export", "--with-path", "--out", plain.to_str().unwrap()].map(String::from));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plain).unwrap()).unwrap();
    assert!(doc["meshes"].to_string().contains("POSITION"));
    assert!(!doc["meshes"].to_string().contains("COLOR_0"));
    files.push(plain);
    assert_validate_cleanly(&files);
}

/// One glTF animation sampler read back: key times, values and interpolation.
struct Sampler {
    times: Vec<f64>,
    /// LINEAR: a value a key; CUBICSPLINE: in-tangent, value, out-tangent a key.
    values: Vec<Vec<f64>>,
    cubic: bool,
}

impl Sampler {
    /// The channel at time `t`, as the glTF 2.0 specification defines its interpolation
    /// (appendix C): lerp or slerp between LINEAR keys, the cubic Hermite spline between
    /// CUBICSPLINE keys; rotations normalized. Written here from the specification, apart
    /// from the export's code.
    fn at(&self, t: f64, rotation: bool) -> Vec<f64> {
        let n = self.times.len();
        let value = |k: usize| &self.values[if self.cubic { 3 * k + 1 } else { k }];
        if t <= self.times[0] {
            return value(0).clone();
        }
        if t >= self.times[n - 1] {
            return value(n - 1).clone();
        }
        let k = self.times.partition_point(|&x| x <= t) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let (td, s) = (t1 - t0, (t - t0) / (t1 - t0));
        let (a, b) = (value(k), value(k + 1));
        let mut out: Vec<f64> = if self.cubic {
            let (out_tangent, in_tangent) = (&self.values[3 * k + 2], &self.values[3 * (k + 1)]);
            let (s2, s3) = (s * s, s * s * s);
            (0..a.len())
                .map(|i| {
                    (2.0 * s3 - 3.0 * s2 + 1.0) * a[i]
                        + td * (s3 - 2.0 * s2 + s) * out_tangent[i]
                        + (-2.0 * s3 + 3.0 * s2) * b[i]
                        + td * (s3 - s2) * in_tangent[i]
                })
                .collect()
        } else if rotation {
            let qa = DQuat::from_xyzw(a[0], a[1], a[2], a[3]);
            let mut qb = DQuat::from_xyzw(b[0], b[1], b[2], b[3]);
            if qa.dot(qb) < 0.0 {
                qb = -qb;
            }
            let angle = qa.dot(qb).clamp(-1.0, 1.0).acos();
            let q = if angle < 1e-12 {
                qa
            } else {
                qa * ((1.0 - s) * angle).sin() / angle.sin() + qb * (s * angle).sin() / angle.sin()
            };
            q.to_array().to_vec()
        } else {
            (0..a.len()).map(|i| a[i] + (b[i] - a[i]) * s).collect()
        };
        if rotation {
            let len = out.iter().map(|v| v * v).sum::<f64>().sqrt();
            out.iter_mut().for_each(|v| *v /= len);
        }
        out
    }
}

/// The translation and rotation samplers of each animation of a file, by name.
fn samplers(file: &std::path::Path) -> Vec<(String, Sampler, Sampler)> {
    let (doc, buffers, _) = gltf::import(file).unwrap();
    doc.animations()
        .map(|animation| {
            let mut translation = None;
            let mut rotation = None;
            for channel in animation.channels() {
                let reader = channel.reader(|b| Some(&buffers[b.index()]));
                let times = reader.read_inputs().unwrap().map(f64::from).collect();
                let cubic = channel.sampler().interpolation()
                    == gltf::animation::Interpolation::CubicSpline;
                match reader.read_outputs().unwrap() {
                    gltf::animation::util::ReadOutputs::Translations(t) => {
                        let values = t.map(|v| v.map(f64::from).to_vec()).collect();
                        translation = Some(Sampler {
                            times,
                            values,
                            cubic,
                        });
                    }
                    gltf::animation::util::ReadOutputs::Rotations(r) => {
                        let values = r.into_f32().map(|v| v.map(f64::from).to_vec()).collect();
                        rotation = Some(Sampler {
                            times,
                            values,
                            cubic,
                        });
                    }
                    _ => panic!("only translations and rotations"),
                }
            }
            (
                animation.name().unwrap().to_owned(),
                translation.unwrap(),
                rotation.unwrap(),
            )
        })
        .collect()
}

/// `export --tolerance-deg`: the file validates cleanly, a reference evaluation of it at
/// 100 times a second stays within the tolerances of `sample`'s exact frames, and it needs
/// far fewer keys than one every 1/fps.
#[test]
fn exports_with_a_tolerance_stay_within_it() {
    let dir = tempfile::tempdir().unwrap();
    let tolerance_deg = 0.05;
    let mut paths = vec![None];
    if let Some(data) = common::testdata() {
        paths.push(Some(data.join("paths/heart.txt")));
    }
    let mut files = Vec::new();
    for path in &paths {
        for cubic in [false, true] {
            let out = dir.path().join(format!("keys{}.glb", files.len()));
            let mut args = vec![
                "export",
                "--all-methods",
                "--fps",
                "60",
                "--tolerance-deg",
                "0.05",
            ];
            let path_arg;
            if let Some(p) = path {
                path_arg = p.to_str().unwrap().to_owned();
                args.extend(["--path", &path_arg, "--closed"]);
            }
            if cubic {
                args.push("--cubic");
            }
            args.extend(["--out", out.to_str().unwrap()]);
            let o = pathfollow(&args);
            assert!(o.status.success(), "{}", common::stderr(&o));
            let report = common::stderr(&o);
            assert_eq!(report.lines().count(), 6, "{report}");
            // the export says where a flip leaves even one step over the tolerance
            let over: Vec<String> = report
                .lines()
                .filter(|l| l.contains("over the tolerance"))
                .map(|l| l.split(':').nth(1).unwrap().trim().replace(" rotation", ""))
                .collect();
            let keys_of = |channel: &str| -> usize {
                let line = report
                    .lines()
                    .find(|l| l.starts_with(&format!("keys: {channel}:")))
                    .unwrap();
                line.split(": ")
                    .nth(2)
                    .unwrap()
                    .split(' ')
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap()
            };
            if path.is_none() {
                // the spiral: 601 keys every 1/60 s
                let most = if cubic { 601 / 5 } else { 601 / 3 };
                for channel in [
                    "translation",
                    "rmf rotation",
                    "frenet rotation",
                    "axis-angle rotation",
                ] {
                    assert!(keys_of(channel) <= most, "{channel}: {report}");
                }
            }

            let length = {
                let mut args = vec!["info", "--format", "json"];
                if let Some(p) = path {
                    args.extend(["--path", p.to_str().unwrap(), "--closed"]);
                }
                let info: serde_json::Value =
                    serde_json::from_str(&common::stdout(&pathfollow(&args))).unwrap();
                let (lo, hi) = (&info["bbox_min"], &info["bbox_max"]);
                let d: f64 = (0..3)
                    .map(|i| (hi[i].as_f64().unwrap() - lo[i].as_f64().unwrap()).powi(2))
                    .sum::<f64>()
                    .sqrt();
                1e-4 * d
            };
            for (method, translation, rotation) in samplers(&out) {
                // 10 s at 100 times a second: sample's rows equally spaced in arc length are
                // the times of constant speed
                let mut args = vec!["sample", "--count", "1001", "--method", &method];
                if let Some(p) = path {
                    args.extend(["--path", p.to_str().unwrap(), "--closed"]);
                }
                let rows = common::stdout(&pathfollow(&args));
                let (mut worst_deg, mut worst_len) = (0.0_f64, 0.0_f64);
                for (i, row) in rows.lines().skip(1).enumerate() {
                    let v: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
                    let t = i as f64 / 100.0;
                    let p = translation.at(t, false);
                    let q = rotation.at(t, true);
                    let exact_p = DVec3::new(v[4], v[5], v[6]);
                    let exact_q = DQuat::from_xyzw(v[13], v[14], v[15], v[16]);
                    worst_len = worst_len.max((DVec3::new(p[0], p[1], p[2]) - exact_p).length());
                    let q = DQuat::from_xyzw(q[0], q[1], q[2], q[3]);
                    worst_deg = worst_deg.max(
                        2.0_f64.to_degrees()
                            * (q.conjugate() * exact_q)
                                .xyz()
                                .length()
                                .atan2((q.conjugate() * exact_q).w.abs()),
                    );
                }
                assert!(
                    worst_len <= length * 1.001 + 1e-6,
                    "{method} cubic {cubic}: {worst_len} > {length}"
                );
                if !over.contains(&method) {
                    assert!(
                        worst_deg <= tolerance_deg + 1e-4,
                        "{method} cubic {cubic} on {path:?}: {worst_deg}° > {tolerance_deg}°"
                    );
                }
            }
            files.push(out);
        }
    }
    assert_validate_cleanly(&files);
}

#[test]
fn bad_tolerances_are_usage_errors() {
    for (args, flag) in [
        (&["--tolerance-deg", "-1"][..], "--tolerance-deg"),
        (&["--tolerance-deg", "nan"], "--tolerance-deg"),
        (&["--tolerance-deg", "0"], "--tolerance-deg"),
        (&["--tolerance-deg", "1e-9"], "--tolerance-deg"),
        (
            &["--tolerance-deg", "1", "--tolerance-length", "1e-12"],
            "--tolerance-length",
        ),
        (
            &["--tolerance-deg", "1", "--tolerance-length", "inf"],
            "--tolerance-length",
        ),
        (&["--cubic"], "--tolerance-deg"),
    ] {
        let mut all = vec!["export", "--out", "x.glb"];
        all.extend(args);
        let o = pathfollow(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        // the first line names the flag (clap lists a missing one on the next)
        let err = common::stderr(&o);
        let named = err.lines().take(2).any(|l| l.contains(flag));
        assert!(named && !err.contains("panicked"), "{args:?}: {err}");
    }
}

/// A model with colours of its own (Blender's OBJ with its two materials, Blender's `.glb`)
/// is exported with them, a material a colour, and the validator stays clean; with
/// `--model-colour` in that one colour.
#[test]
fn a_coloured_model_exports_its_colours_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let writers = root().join("crates/pathfollow-io/tests/data/writers");
    let mut files = Vec::new();
    for (model, extra) in [
        ("blender.obj", None),
        ("blender.glb", None),
        ("blender.obj", Some("#2a9d8f")),
    ] {
        let out = dir.path().join(format!("{model}-{}.glb", extra.is_some()));
        let model = writers.join(model);
        let mut args = vec![
            "export",
            "--out",
            out.to_str().unwrap(),
            "--model",
            model.to_str().unwrap(),
        ];
        if let Some(colour) = extra {
            args.extend(["--model-colour", colour]);
        }
        let o = pathfollow(&args);
        assert!(o.status.success(), "{}", common::stderr(&o));
        let doc = gltf::Gltf::open(&out).unwrap();
        let colours: Vec<[f32; 4]> = doc
            .materials()
            .filter(|m| m.name().is_some_and(|n| n.starts_with("model")))
            .map(|m| m.pbr_metallic_roughness().base_color_factor())
            .collect();
        match extra {
            None => assert_eq!(
                colours,
                [[0.8, 0.05, 0.02, 1.0], [0.02, 0.1, 0.7, 1.0]],
                "{model:?}"
            ),
            // #2a9d8f made linear
            Some(_) => {
                assert_eq!(colours.len(), 1);
                let expected = [0.0231, 0.3372, 0.2747];
                assert!(
                    (0..3).all(|k| (colours[0][k] - expected[k]).abs() < 1e-3),
                    "{colours:?}"
                );
            }
        }
        files.push(out);
    }
    assert_validate_cleanly(&files);
}

/// `info --model` of `export --all-methods` lists the five clips, each with its keys, and
/// names the file as pathfollow's export.
#[test]
fn info_lists_the_clips_of_an_export() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("anim.glb");
    let o = pathfollow(&[
        "export",
        "--all-methods",
        "--duration",
        "4",
        "--fps",
        "5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let o = pathfollow(&["info", "--model", out.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(doc["generator"].as_str().unwrap().starts_with("pathfollow"));
    let clips = doc["animations"].as_array().unwrap();
    let names: Vec<&str> = clips.iter().map(|c| c["name"].as_str().unwrap()).collect();
    let mut expected: Vec<&str> = pathfollow_core::Method::ALL
        .iter()
        .map(|m| m.name())
        .collect();
    let mut sorted = names.clone();
    sorted.sort_unstable();
    expected.sort_unstable();
    assert_eq!(sorted, expected);
    for clip in clips {
        assert_eq!(clip["duration_s"], 4.0, "{clip}");
        let channels = clip["channels"].as_array().unwrap();
        let properties: Vec<&str> = channels
            .iter()
            .map(|c| c["property"].as_str().unwrap())
            .collect();
        assert_eq!(properties, ["translation", "rotation"], "{clip}");
        // a key every 1/5 s from 0 to 4 s
        assert!(channels.iter().all(|c| c["keys"] == 21), "{clip}");
    }
    let text =
        String::from_utf8(pathfollow(&["info", "--model", out.to_str().unwrap()]).stdout).unwrap();
    assert!(text.contains("5 clips, pathfollow's export"), "{text}");
}
