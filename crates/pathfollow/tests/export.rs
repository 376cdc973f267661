//! `pathfollow export` as a user runs it: files the Khronos glTF validator accepts with no
//! errors and no warnings, for every combination of options; clear failures that leave no
//! partial file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn pathfollow(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pathfollow"))
        .args(args)
        .output()
        .expect("runs")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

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

#[test]
fn every_option_combination_validates_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // a model with quads, no normals and a second object, besides the built-in plane
    let quads = d.join("box.obj");
    std::fs::write(
        &quads,
        "o box\nv -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n\
         f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n\
         o fin\nv 0 1 0\nv 0 2 -1\nv 0 1 -1\nf -3 -2 -1\n",
    )
    .unwrap();
    let heart = d.join("loop.txt");
    std::fs::write(
        &heart,
        "1.7 -5.4 -0.2\n-0.6 -6.1 0.3\n-8.0 1.7 -0.1\n-3.9 5.4 0.3\n-2.3 0.7 -1.0\n1.5 4.8 2.0\n",
    )
    .unwrap();
    let mut files = Vec::new();
    let mut n = 0;
    for ext in ["glb", "gltf"] {
        for with_path in [false, true] {
            for all_methods in [false, true] {
                for timing in ["param", "speed"] {
                    for (model, path, closed) in
                        [(None, None, false), (Some(&quads), Some(&heart), true)]
                    {
                        n += 1;
                        let out = d.join(format!("anim{n}.{ext}"));
                        let mut args = vec![
                            "export".to_owned(),
                            "--out".into(),
                            out.display().to_string(),
                        ];
                        args.extend([
                            "--timing".into(),
                            timing.into(),
                            "--duration".into(),
                            "3".into(),
                        ]);
                        if with_path {
                            args.push("--with-path".into());
                        }
                        if all_methods {
                            args.push("--all-methods".into());
                        } else {
                            args.extend(["--method".into(), "frenet".into()]);
                        }
                        if let Some(m) = model {
                            args.extend([
                                "--model".into(),
                                m.display().to_string(),
                                "--forward".into(),
                                "-Z".into(),
                            ]);
                        }
                        if let Some(p) = path {
                            args.extend(["--path".into(), p.display().to_string()]);
                        }
                        if closed {
                            args.push("--closed".into());
                        }
                        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
                        let o = pathfollow(&refs);
                        assert!(
                            o.status.success(),
                            "{args:?}: {}",
                            String::from_utf8_lossy(&o.stderr)
                        );
                        files.push(out);
                    }
                }
            }
        }
    }
    if let Some(data) = course_plane() {
        let out = d.join("f16.glb");
        let o = pathfollow(&[
            "export",
            "--model",
            data.to_str().unwrap(),
            "--all-methods",
            "--with-path",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success());
        files.push(out);
    }
    let Some(mut validate) = validator() else {
        return;
    };
    let o = validate.args(&files).output().unwrap();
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

fn course_plane() -> Option<PathBuf> {
    let f = root().join("../shared/testdata/models/f16.obj");
    if f.is_file() {
        Some(f)
    } else {
        eprintln!("SKIPPED: ../shared/testdata is not there; f16.obj was not exported");
        None
    }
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
