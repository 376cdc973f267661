//! `pathfollow export` as a user runs it: files the Khronos glTF validator accepts with no
//! errors and no warnings, for every combination of options; clear failures that leave no
//! partial file.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{pathfollow, root};

/// `node tools/validate-gltf.mjs`, when node and the validator (`npm ci --prefix tools`) are
/// there. CI sets PATHFOLLOW_REQUIRE_GLTF_VALIDATOR=1, so that it cannot be skipped there.
fn validator() -> Option<Command> {
    let script = root().join("tools/validate-gltf.mjs");
    let installed = root().join("tools/node_modules/gltf-validator").is_dir();
    let node = Command::new("node")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if installed && node {
        let mut c = Command::new("node");
        c.arg(script);
        return Some(c);
    }
    if std::env::var_os("PATHFOLLOW_REQUIRE_GLTF_VALIDATOR").is_some() {
        panic!("the glTF validator is required but missing: run `npm ci --prefix tools`");
    }
    eprintln!(
        "SKIPPED: the Khronos glTF validator is not installed (npm ci --prefix tools); exported files were not validated"
    );
    None
}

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
    let Some(mut validate) = validator() else {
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
    let Some(mut validate) = validator() else {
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
