//! The command line as a user drives it: outputs, errors, exit statuses, atomic writes.

mod common;

use common::{
    assert_bad_input, command, pathfollow, pathfollow_with_stdin, stderr, stdout, testdata, write,
};

use glam::{DQuat, DVec3};

struct Row(Vec<f64>);

/// What `pathfollow ARGS` printed, asserting that it succeeded.
fn output_of(args: &[&str]) -> String {
    let o = pathfollow(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    stdout(&o)
}

fn parse_csv(text: &str) -> (Vec<String>, Vec<Row>) {
    let (header, rows) = common::csv_numbers(text);
    (header, rows.into_iter().map(Row).collect())
}

#[test]
fn sample_default_is_the_spiral_with_rmf() {
    let (header, rows) = parse_csv(&output_of(&["sample"]));
    assert_eq!(
        header.join(","),
        "segment,t,u,s,x,y,z,dx,dy,dz,ddx,ddy,ddz,qx,qy,qz,qw"
    );
    assert_eq!(rows.len(), 9 * 10 + 1);
    // the assignment's reference values at p_1(0)
    let r = &rows[0].0;
    assert_eq!(&r[..4], &[1.0, 0.0, 0.0, 0.0]);
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
    assert!(close(&r[4..7], &[10.0 / 6.0, 50.0 / 6.0, 5.0]));
    assert!(close(&r[7..10], &[5.0, 5.0, 5.0]));
    assert!(close(&r[10..13], &[10.0, -10.0, 0.0]));
    // last row is t = 1 of segment 9
    let last = &rows[rows.len() - 1].0;
    assert_eq!(&last[..3], &[9.0, 1.0, 9.0]);
    let mut previous_s = -1.0;
    for Row(r) in &rows {
        let q = DQuat::from_xyzw(r[13], r[14], r[15], r[16]);
        assert!((q.length() - 1.0).abs() < 1e-12);
        let nose = q * DVec3::Z;
        let tangent = DVec3::new(r[7], r[8], r[9]).normalize();
        assert!(nose.abs_diff_eq(tangent, 1e-9), "nose along the tangent");
        assert!(r[3] > previous_s, "s increases");
        previous_s = r[3];
        // u = segment - 1 + t
        assert!((r[2] - (r[0] - 1.0 + r[1])).abs() < 1e-15);
    }
}

#[test]
fn sample_count_and_arc_step_are_equal_in_arc_length() {
    let o = pathfollow(&["sample", "--count", "21"]);
    assert!(o.status.success());
    let (_, rows) = parse_csv(&stdout(&o));
    assert_eq!(rows.len(), 21);
    let length = rows[20].0[3];
    for (i, Row(r)) in rows.iter().enumerate() {
        assert!((r[3] - length * i as f64 / 20.0).abs() < 1e-9 * length);
    }
    let o = pathfollow(&["sample", "--arc-step", "10"]);
    let (_, rows) = parse_csv(&stdout(&o));
    assert_eq!(rows.len(), (length / 10.0).floor() as usize + 1);
    assert!(
        rows.iter()
            .enumerate()
            .all(|(i, Row(r))| (r[3] - 10.0 * i as f64).abs() < 1e-9)
    );
}

#[test]
fn sample_json_and_axes() {
    let o = pathfollow(&[
        "sample",
        "--per-segment",
        "2",
        "--method",
        "frenet",
        "--format",
        "json",
    ]);
    assert!(o.status.success());
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(doc["method"], "frenet");
    let samples = doc["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 19);
    assert_eq!(samples[0]["x"].as_f64().unwrap(), 10.0 / 6.0);
    // a model whose nose is +X: its +X goes along the tangent
    let o = pathfollow(&[
        "sample",
        "--per-segment",
        "1",
        "--forward",
        "+X",
        "--up",
        "+Y",
    ]);
    let (_, rows) = parse_csv(&stdout(&o));
    for Row(r) in &rows {
        let q = DQuat::from_xyzw(r[13], r[14], r[15], r[16]);
        let tangent = DVec3::new(r[7], r[8], r[9]).normalize();
        assert!((q * DVec3::X).abs_diff_eq(tangent, 1e-9));
    }
}

#[test]
fn every_method_and_closed_paths() {
    for m in ["axis-angle", "frenet", "rmf", "world-up", "banked"] {
        for closed in [false, true] {
            let mut args = vec!["sample", "--method", m, "--per-segment", "3"];
            if closed {
                args.push("--closed");
            }
            let o = pathfollow(&args);
            assert!(o.status.success(), "{m}: {}", stderr(&o));
            let (_, rows) = parse_csv(&stdout(&o));
            let segments = if closed { 12 } else { 9 };
            assert_eq!(rows.len(), segments * 3 + 1, "{m}");
        }
    }
}

#[test]
fn out_is_written_atomically_and_never_over_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.csv");
    let o = pathfollow(&["sample", "--out", out.to_str().unwrap()]);
    assert!(o.status.success() && o.stdout.is_empty());
    assert!(
        std::fs::read_to_string(&out)
            .unwrap()
            .starts_with("segment,t,u")
    );

    // a failing run leaves the old file as it was and no temporary files
    let bad = write(dir.path(), "bad.txt", b"1 2 3\n");
    let before = std::fs::read(&out).unwrap();
    let o = pathfollow(&[
        "sample",
        "--path",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(&out).unwrap(), before);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");

    // writing over the input is refused, and the input is untouched
    let spiral = write(
        dir.path(),
        "spiral.txt",
        b"0 0 0\n0 10 5\n10 10 10\n10 0 15\n",
    );
    let o = pathfollow(&[
        "sample",
        "--path",
        spiral.to_str().unwrap(),
        "--out",
        spiral.to_str().unwrap(),
    ]);
    assert_bad_input(
        &o,
        &format!(
            "{}: refusing to write the output over an input file",
            spiral.display()
        ),
    );
    assert_eq!(
        std::fs::read(&spiral).unwrap(),
        b"0 0 0\n0 10 5\n10 10 10\n10 0 15\n"
    );

    // an output folder that does not exist: exit 1, a clear message
    let o = pathfollow(&[
        "sample",
        "--out",
        dir.path().join("no/such/dir/x.csv").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("cannot create a file in"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn bad_control_point_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases: Vec<(&str, &[u8], String)> = vec![
        (
            "short-line.txt",
            b"0 0 0\n0 10 5\n10 10 10\n10 0 15\n0 0 20\n0 10 25\n0 10\n",
            "short-line.txt:7: expected 3 numbers, found 2: \"0 10\"".into(),
        ),
        ("nan.txt", b"0 0 0\n1 nan 1\n2 2 2\n3 3 3\n", "nan.txt:2: expected a finite number, found \"nan\"".into()),
        ("inf.txt", b"0 0 0\n1 1 1\n2 -inf 2\n3 3 3\n", "inf.txt:3: expected a finite number, found \"-inf\"".into()),
        ("word.txt", b"0 0 0\n1 one 1\n", "word.txt:2: expected a number, found \"one\" in \"1 one 1\"".into()),
        (
            "three.txt",
            b"0 0 0\n1 1 1\n2 2 2\n",
            "three.txt: found 3 control points, need at least 4: n points make n-3 segments".into(),
        ),
        (
            "empty.txt",
            b"",
            "empty.txt: no control points: found 0 control points, need at least 4: n points make n-3 segments".into(),
        ),
        (
            "huge.txt",
            b"0 0 0\n1 1 1\n2 2 2\n3 3 1e200\n",
            "huge.txt:4: coordinate 1e200 is too large: at most 1e150 is supported".into(),
        ),
        ("binary.txt", b"0 0 0\n1 1 \xff\n", "binary.txt:2: not UTF-8 text".into()),
        // the tilt column (a fourth number): every point or none, finite, no fifth
        (
            "mixed.txt",
            b"0 0 0 10\n1 1 0 20\n2 0 0 30\n3 1 0\n4 0 0 50\n",
            "mixed.txt:4: 3 numbers, but line 1 has 4: every point has a tilt (a fourth number) or none does".into(),
        ),
        (
            "late.txt",
            b"# x y z\n0 0 0\n1 1 0\n2 0 0\n3 1 0 40\n",
            "late.txt:5: 4 numbers, but line 2 has 3: every point has a tilt (a fourth number) or none does".into(),
        ),
        (
            "nan-tilt.txt",
            b"0 0 0 0\n1 1 0 nan\n2 0 0 0\n3 1 0 0\n",
            "nan-tilt.txt:2: expected a finite number, found \"nan\"".into(),
        ),
        (
            "inf-tilt.txt",
            b"0,0,0,0\n1,1,0,0\n2,0,0,inf\n3,1,0,0\n",
            "inf-tilt.txt:3: expected a finite number, found \"inf\"".into(),
        ),
        (
            "five.txt",
            b"0 0 0 0\n1 1 0 0 7\n2 0 0 0\n3 1 0 0\n",
            "five.txt:2: expected 4 numbers, found 5: \"1 1 0 0 7\"".into(),
        ),
    ];
    let out = d.join("out.csv");
    for (name, text, message) in cases {
        let p = write(d, name, text);
        for command in ["sample", "compare", "info"] {
            let o = pathfollow(&[command, "--path", p.to_str().unwrap()]);
            assert_bad_input(&o, &message.replace(name, p.to_str().unwrap()));
        }
        let o = pathfollow(&[
            "sample",
            "--path",
            p.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_bad_input(&o, &message.replace(name, p.to_str().unwrap()));
        assert!(!out.exists(), "{name}: no output written");
    }
    let o = pathfollow(&["info", "--path", d.join("missing.txt").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("missing.txt: cannot read: "),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("os error"), "{}", stderr(&o));
}

/// The spiral's control points as lines of text, with a fourth column from `tilt(i)`.
fn spiral_with_tilt(tilt: impl Fn(usize) -> Option<f64>) -> String {
    let spiral = pathfollow_core::builtin::spiral();
    spiral
        .control_points()
        .iter()
        .enumerate()
        .map(|(i, p)| match tilt(i) {
            Some(t) => format!("{} {} {} {t}\n", p.x, p.y, p.z),
            None => format!("{} {} {}\n", p.x, p.y, p.z),
        })
        .collect()
}

/// [`spiral_with_tilt`] written to `dir/name`.
fn spiral_file(
    dir: &std::path::Path,
    name: &str,
    tilt: impl Fn(usize) -> Option<f64>,
) -> std::path::PathBuf {
    write(dir, name, spiral_with_tilt(tilt).as_bytes())
}

#[test]
fn a_tilt_column_of_zeros_or_ignored_changes_no_orientation() {
    let dir = tempfile::tempdir().unwrap();
    let plain = spiral_file(dir.path(), "plain.txt", |_| None);
    let zeros = spiral_file(dir.path(), "zeros.txt", |_| Some(0.0));
    let tilted = spiral_file(dir.path(), "tilted.txt", |i| Some(40.0 * i as f64));
    let [plain, zeros, tilted] = [&plain, &zeros, &tilted].map(|p| p.to_str().unwrap());
    for method in ["axis-angle", "frenet", "rmf", "world-up", "banked"] {
        for closed in [false, true] {
            let run = |path: &str, extra: &[&str]| {
                let mut args = vec![
                    "sample",
                    "--path",
                    path,
                    "--method",
                    method,
                    "--per-segment",
                    "9",
                ];
                if closed {
                    args.push("--closed");
                }
                args.extend(extra);
                output_of(&args)
            };
            let want = run(plain, &[]);
            // the same bytes once the tilt column (all zeros) is taken out
            let zero_rows = run(zeros, &[]);
            let (header, _) = parse_csv(&zero_rows);
            assert_eq!(header[4], "tilt_deg");
            let without_column: String = zero_rows
                .lines()
                .map(|line| {
                    let mut fields: Vec<&str> = line.split(',').collect();
                    assert!(matches!(fields[4], "0" | "tilt_deg"), "{line}");
                    fields.remove(4);
                    fields.join(",") + "\n"
                })
                .collect();
            assert_eq!(without_column, want, "{method} closed {closed}");
            // --no-tilt reads the file as if it had three numbers a line
            assert_eq!(
                run(tilted, &["--no-tilt"]),
                want,
                "{method} closed {closed}"
            );
            assert_ne!(run(tilted, &[]), want);
        }
    }
}

#[test]
fn info_names_the_tilts_of_a_file_that_has_them() {
    let dir = tempfile::tempdir().unwrap();
    let tilted = spiral_file(dir.path(), "tilted.txt", |i| Some(10.0 * i as f64 - 40.0));
    let level = spiral_file(dir.path(), "level.txt", |_| None);
    let info = |p: &std::path::Path, json: bool| {
        let mut args = vec!["info", "--path", p.to_str().unwrap()];
        if json {
            args.extend(["--format", "json"]);
        }
        output_of(&args)
    };
    assert!(info(&tilted, false).contains("tilt:            -40° to 70° at the points"));
    assert!(!info(&level, false).contains("tilt"));
    let doc: serde_json::Value = serde_json::from_str(&info(&tilted, true)).unwrap();
    assert_eq!(doc["tilt_deg"], serde_json::json!([-40.0, 70.0]));
    let doc: serde_json::Value = serde_json::from_str(&info(&level, true)).unwrap();
    assert!(doc.get("tilt_deg").is_none());
}

#[test]
fn a_constant_tilt_changes_no_measure_of_compare() {
    // the same turn after every method's frame: the steps between samples, the twists
    // against rmf and A against B stay what they are (where a maximum ties, its place may
    // be the other one of the tie)
    let dir = tempfile::tempdir().unwrap();
    let level = spiral_file(dir.path(), "level.txt", |_| None);
    let tilted = spiral_file(dir.path(), "tilted.txt", |_| Some(30.0));
    let report = |p: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&output_of(&[
            "compare",
            "--path",
            p.to_str().unwrap(),
            "--format",
            "json",
        ]))
        .unwrap()
    };
    let (a, b) = (report(&level), report(&tilted));
    fn measures(v: &serde_json::Value, key: &str, out: &mut Vec<(String, f64)>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    if !matches!(k.as_str(), "from" | "to" | "at" | "path") {
                        measures(x, &format!("{key}.{k}"), out);
                    }
                }
            }
            serde_json::Value::Array(xs) => {
                for (i, x) in xs.iter().enumerate() {
                    measures(x, &format!("{key}[{i}]"), out);
                }
            }
            serde_json::Value::Number(n) => out.push((key.to_owned(), n.as_f64().unwrap())),
            _ => {}
        }
    }
    let (mut ma, mut mb) = (Vec::new(), Vec::new());
    measures(&a, "", &mut ma);
    measures(&b, "", &mut mb);
    assert_eq!(ma.len(), mb.len());
    assert!(ma.len() > 30, "{ma:?}");
    for ((ka, va), (kb, vb)) in ma.iter().zip(&mb) {
        assert_eq!(ka, kb);
        // what is found by refinement (the speeds, the totals, the flips) agrees to its
        // own precision, the sampled measures to rounding
        let refined = ["max_speed", "total_", "flip_rotation", "flips"]
            .iter()
            .any(|k| ka.contains(k));
        let tolerance = if refined { 1e-5 } else { 1e-9 };
        if ka.contains("max_speed") && ka.contains("_at.") {
            continue; // where the largest speed is: one of equal peaks (this path has two)
        }
        assert!(
            (va - vb).abs() <= tolerance * va.abs().max(1.0),
            "{ka}: {va} vs {vb}"
        );
    }
}

#[test]
fn the_tilt_column_turns_the_frame_about_the_tangent_by_the_blend() {
    let dir = tempfile::tempdir().unwrap();
    let tilts: Vec<f64> = (0..12).map(|i| f64::from(i * i) * 10.0 - 200.0).collect();
    let file = write(
        dir.path(),
        "tilted.csv",
        format!(
            "x,y,z,tilt\n{}",
            spiral_with_tilt(|i| Some(tilts[i])).replace(' ', ",")
        )
        .as_bytes(),
    );
    let sample = |args: &[&str]| {
        let mut all = vec![
            "sample",
            "--path",
            file.to_str().unwrap(),
            "--per-segment",
            "4",
        ];
        all.extend(args);
        parse_csv(&output_of(&all))
    };
    for method in ["frenet", "rmf", "world-up"] {
        let (header, tilted) = sample(&["--method", method]);
        let (_, level) = sample(&["--method", method, "--no-tilt"]);
        let q =
            |r: &Row, at: usize| DQuat::from_xyzw(r.0[at], r.0[at + 1], r.0[at + 2], r.0[at + 3]);
        for (t, l) in tilted.iter().zip(&level) {
            let u = t.0[2];
            // the blend of eq. 1.2 at u, by hand
            let i = (u.floor() as usize).min(8);
            let f = u - i as f64;
            let b = [
                (1.0 - f).powi(3) / 6.0,
                (3.0 * f.powi(3) - 6.0 * f * f + 4.0) / 6.0,
                (-3.0 * f.powi(3) + 3.0 * f * f + 3.0 * f + 1.0) / 6.0,
                f.powi(3) / 6.0,
            ];
            let blend: f64 = (0..4).map(|k| b[k] * tilts[i + k]).sum();
            assert!(
                (t.0[4] - blend).abs() < 1e-9,
                "u {u}: {} vs {blend}",
                t.0[4]
            );
            assert_eq!(header[4], "tilt_deg");
            // the level frame turned right-handed about its nose by the tilt
            let (qt, ql) = (q(t, 14), q(l, 13));
            let turned = ql * DQuat::from_rotation_z(blend.to_radians());
            assert!(qt.dot(turned).abs() > 1.0 - 1e-12, "{method} u {u}");
            assert!((qt * DVec3::Z).distance(ql * DVec3::Z) < 1e-12);
        }
    }
}

/// The worst and median differences `tilt` reports on standard error.
fn reported_fit(o: &std::process::Output) -> (f64, f64) {
    let err = stderr(o);
    let within = err.split("within ").nth(1).expect("a report");
    let worst: f64 = within.split('°').next().unwrap().parse().unwrap();
    let median = err.split("median ").nth(1).unwrap();
    let median: f64 = median.split('°').next().unwrap().parse().unwrap();
    (worst, median)
}

#[test]
fn tilt_like_a_method_makes_rmf_follow_its_roll() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // the spiral, and a random walk of 60 points with sharp turns
    let mut walk = String::from("# a walk\n");
    let (mut p, mut seed) = (DVec3::ZERO, 7u64);
    for _ in 0..60 {
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        p += DVec3::new(next(), next(), next());
        walk.push_str(&format!("{} {} {}\n", p.x, p.y, p.z));
    }
    let spiral = spiral_file(d, "spiral.txt", |_| None);
    let walk = write(d, "walk.txt", walk.as_bytes());
    for (input, smooth) in [(&spiral, true), (&walk, false)] {
        let input = input.to_str().unwrap();
        let out = d.join("tilted.txt");
        let o = pathfollow(&[
            "tilt",
            "--like",
            "banked",
            "--path",
            input,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(o.stdout.is_empty());
        let (worst, median) = reported_fit(&o);
        // the points read back to the last bit, each with a tilt, no comment
        let written = std::fs::read_to_string(&out).unwrap();
        let original = std::fs::read_to_string(input).unwrap();
        let points = |text: &str| -> Vec<[f64; 3]> {
            text.lines()
                .filter(|l| !l.starts_with('#'))
                .map(|l| {
                    let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
                    [v[0], v[1], v[2]]
                })
                .collect()
        };
        assert_eq!(points(&written), points(&original));
        assert!(
            written.lines().all(|l| l.split_whitespace().count() == 4),
            "{written}"
        );
        // rmf with the written tilt against banked on the original: within what was said
        let rows = |path: &str, method: &str| {
            parse_csv(&output_of(&[
                "sample",
                "--path",
                path,
                "--method",
                method,
                "--per-segment",
                "8",
            ]))
            .1
        };
        let fitted = rows(out.to_str().unwrap(), "rmf");
        let banked = rows(input, "banked");
        let mut angles: Vec<f64> = fitted
            .iter()
            .zip(&banked)
            .map(|(f, b)| {
                let q = |r: &Row, at: usize| {
                    DQuat::from_xyzw(r.0[at], r.0[at + 1], r.0[at + 2], r.0[at + 3])
                };
                q(f, 14).angle_between(q(b, 13)).to_degrees()
            })
            .collect();
        angles.sort_by(f64::total_cmp);
        let max = *angles.last().unwrap();
        assert!(
            max <= worst + 1e-3,
            "{input}: {max} beyond the reported {worst}"
        );
        if smooth {
            assert!(worst < 3.0, "{input}: {worst}");
        }
        // most of the way it follows closely
        assert!(angles[angles.len() / 2] < median.max(0.5) * 2.0, "{input}");
    }
    // like rmf itself: no tilt at all
    let o = pathfollow(&["tilt", "--like", "rmf", "--path", spiral.to_str().unwrap()]);
    assert!(o.status.success());
    for line in stdout(&o).lines() {
        let tilt: f64 = line.split_whitespace().nth(3).unwrap().parse().unwrap();
        assert!(tilt.abs() < 1e-6, "{line}");
    }
    assert!(reported_fit(&o).0 < 1e-3);
}

#[test]
fn repeated_points_are_accepted_and_reported() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "rep.txt",
        b"0 0 0\n1 0 0\n1 0 0\n1 0 0\n2 1 0\n3 3 1\n",
    );
    let o = pathfollow(&[
        "sample",
        "--path",
        p.to_str().unwrap(),
        "--method",
        "frenet",
    ]);
    assert!(o.status.success());
    assert!(
        stderr(&o).contains("rep.txt:3: note: point repeats the one on line 2"),
        "{}",
        stderr(&o)
    );
    assert!(!stdout(&o).contains("NaN"));
    let o = pathfollow(&["info", "--path", p.to_str().unwrap(), "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let kinds: Vec<&str> = doc["degenerate"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["kind"].as_str().unwrap())
        .collect();
    assert!(
        kinds.contains(&"repeated-point") && kinds.contains(&"zero-tangent"),
        "{kinds:?}"
    );
}

#[test]
fn bad_models() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cut = binary_stl(&[[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]);
    let cases: Vec<(&str, &[u8], &str)> = vec![
        (
            "idx.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
            "idx.obj:4: face refers to vertex 9, but only 3 vertices are defined before it",
        ),
        (
            "nofaces.obj",
            b"# nothing but points\nv 0 0 0\n",
            "nofaces.obj: no faces: a model needs at least one polygon",
        ),
        (
            "badv.obj",
            b"v 0 0\n",
            "badv.obj:1: expected 3 numbers after \"v\", found 2: \"v 0 0\"",
        ),
        (
            "cut.stl",
            &cut[..120],
            "cut.stl: a binary STL of 1 triangle needs 134 bytes; the file has 120 (cut short)",
        ),
        (
            "empty.stl",
            b"solid nothing\nendsolid nothing\n",
            "empty.stl: no triangles in this STL file",
        ),
        // files that are no models at all say what they are and what is read
        (
            "f30.png",
            b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR",
            "f30.png: not a model (a PNG image); pathfollow reads OBJ, STL, glTF and GLB",
        ),
        (
            "spiral.txt",
            b"# x y z\n0 0 0\n10 0 5\n10 10 10\n0 10 15\n",
            "spiral.txt: not a model: it holds control points (numbers only, no `v` or `f` lines); give it as the path",
        ),
        (
            "nothing.obj",
            b"",
            "nothing.obj: an empty file, not a model; pathfollow reads OBJ, STL, glTF and GLB",
        ),
    ];
    for (name, text, message) in cases {
        let p = write(d, name, text);
        let o = pathfollow(&["info", "--model", p.to_str().unwrap()]);
        assert_bad_input(&o, &message.replace(name, p.to_str().unwrap()));
    }
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        &["sample", "--method", "spin"][..],
        &["sample", "--count", "0"],
        &["sample", "--count", "3", "--per-segment", "3"],
        &["sample", "--forward", "+Z", "--up", "-Z"],
        &["sample", "--format", "xml"],
        &["compare", "--flip-threshold", "500"],
        &["frobnicate"],
    ] {
        let o = pathfollow(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

#[test]
fn help_has_examples() {
    for command in [
        &["--help"][..],
        &["sample", "--help"],
        &["compare", "--help"],
        &["info", "--help"],
        &["export", "--help"],
    ] {
        let o = pathfollow(command);
        assert!(o.status.success());
        assert!(stdout(&o).contains("Examples:"), "{command:?}");
    }
}

#[test]
fn compare_reports_in_three_formats() {
    let o = pathfollow(&["compare"]);
    assert!(o.status.success());
    let table = stdout(&o);
    for m in ["axis-angle", "frenet", "rmf", "world-up", "banked"] {
        assert!(table.contains(m), "{m}");
    }
    assert!(table.contains("A (axis-angle) against B (frenet)"));

    let o = pathfollow(&["compare", "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(doc["methods"].as_array().unwrap().len(), 5);
    assert_eq!(doc["samples"], 91);
    let o = pathfollow(&["compare", "--format", "csv"]);
    let text = stdout(&o);
    assert_eq!(text.lines().count(), 6);
    assert!(text.starts_with("method,max_speed_deg_per_length,"));
}

#[test]
fn bare_command_without_a_display_renders_the_default_animation() {
    without_a_display(None);
}

#[test]
fn bare_command_with_an_empty_display_renders_the_default_animation() {
    without_a_display(Some(""));
}

#[test]
fn bare_command_with_a_stale_display_renders_the_default_animation() {
    // one that names no X server: a stale DISPLAY over SSH, or one a container inherited
    without_a_display(Some(":nonexistent"));
}

/// The bare command and `view` where `DISPLAY` is `display` (unset for `None`) and no
/// Wayland display is named: the bare one renders the default animation, `view` refuses.
fn without_a_display(display: Option<&str>) {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let mut c = command(args);
        c.current_dir(dir.path()).env_remove("WAYLAND_DISPLAY");
        match display {
            Some(d) => c.env("DISPLAY", d),
            None => c.env_remove("DISPLAY"),
        };
        c.output().unwrap()
    };
    let o = run(&[]);
    let err = stderr(&o);
    if err.contains("no graphics adapter")
        && std::env::var_os("PATHFOLLOW_REQUIRE_RENDERER").is_none()
    {
        eprintln!("SKIPPED: no graphics adapter, the headless default animation was not tried");
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{display:?}: {err}");
    assert_eq!(err.lines().count(), 1, "says so in one line: {err}");
    assert!(err.contains("no display"), "{err}");
    if display == Some(":nonexistent") {
        assert!(
            err.contains("DISPLAY=:nonexistent cannot be opened"),
            "{err}"
        );
    }
    assert!(!err.contains(".cargo") && !err.contains("src/"), "{err}");
    assert_eq!(stdout(&o), "pathfollow.gif\n", "prints the file's name");
    let bytes = std::fs::read(dir.path().join("pathfollow.gif")).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");

    // `view` cannot fall back: it says why in one line, as bad input does
    let o = run(&["view"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{display:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("pathfollow: no display"), "{err}");
    assert!(!err.contains(".cargo") && !err.contains("src/"), "{err}");
}

#[test]
fn frenet_flips_at_the_inflection_of_the_near_degenerate_path() {
    let Some(data) = testdata() else { return };
    let p = data.join("paths/near-degenerate.txt");
    let o = pathfollow(&["compare", "--path", p.to_str().unwrap(), "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for m in doc["methods"].as_array().unwrap() {
        let flips = m["flips"].as_array().unwrap().len();
        match m["method"].as_str().unwrap() {
            "frenet" => assert_eq!(flips, 1, "the binormal turns over at the inflection"),
            other => assert_eq!(flips, 0, "{other}"),
        }
    }
    let o = pathfollow(&["info", "--path", p.to_str().unwrap(), "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let weakest = doc["weakest_binormal"]["cross_length"].as_f64().unwrap();
    assert!(
        (weakest - 0.005).abs() < 1e-3,
        "the README says about 0.005: {weakest}"
    );
}

#[test]
fn course_files_load() {
    let Some(data) = testdata() else { return };
    let expected = [
        ("f16.obj", 2344, 4592),
        ("aircraft747.obj", 2986, 5706),
        ("porsche.obj", 4099, 7322),
        ("bird.obj", 699, 1394),
        ("teapot.obj", 3644, 6320),
        ("teddy.obj", 1598, 3192),
        ("kocka.obj", 8, 12),
        ("tetrahedron.obj", 4, 4),
    ];
    for (name, vertices, triangles) in expected {
        let o = pathfollow(&[
            "info",
            "--model",
            data.join("models").join(name).to_str().unwrap(),
            "--format",
            "json",
        ]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert_eq!(doc["vertices"], vertices, "{name}");
        assert_eq!(doc["triangles"], triangles, "{name}");
    }
    let spiral = pathfollow(&[
        "sample",
        "--path",
        data.join("paths/spiral.txt").to_str().unwrap(),
    ]);
    let no_newline = pathfollow(&[
        "sample",
        "--path",
        data.join("paths/spiral-no-final-newline.txt")
            .to_str()
            .unwrap(),
    ]);
    let builtin = pathfollow(&["sample"]);
    assert_eq!(
        spiral.stdout, builtin.stdout,
        "the file and the built-in spiral agree"
    );
    assert_eq!(no_newline.stdout, builtin.stdout);
    let heart = pathfollow(&[
        "info",
        "--path",
        data.join("paths/heart.txt").to_str().unwrap(),
        "--closed",
        "--format",
        "json",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&stdout(&heart)).unwrap();
    assert_eq!(doc["points"], 9);
    assert_eq!(doc["segments"], 9);
}

#[test]
fn info_path_json_has_the_promised_keys() {
    let o = pathfollow(&["info", "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in [
        "points",
        "segments",
        "length",
        "bbox_min",
        "bbox_max",
        "degenerate",
    ] {
        assert!(!doc[key].is_null(), "{key}");
    }
    assert_eq!(doc["points"], 12);
    assert_eq!(doc["segments"], 9);
    let text = stdout(&pathfollow(&["info"]));
    assert!(text.contains("segments:        9"), "{text}");
}

/// `sample --at` gives, at each u asked (in the order asked, repeats and all), exactly the
/// row a walk from the start gives there: for every method, on a closed loop whose world-up
/// frame goes over the top.
#[test]
fn sample_at_matches_the_walked_rows() {
    for method in ["axis-angle", "frenet", "rmf", "world-up", "banked"] {
        for closed in [false, true] {
            let mut walk_args = vec!["sample", "--count", "41", "--method", method];
            if closed {
                walk_args.push("--closed");
            }
            let walked = stdout(&pathfollow(&walk_args));
            let rows: Vec<&str> = walked.lines().skip(1).collect();
            // backwards, with the first row twice at the end
            let mut picked: Vec<&str> = rows.iter().rev().step_by(3).copied().collect();
            picked.push(rows[0]);
            let us: Vec<&str> = picked
                .iter()
                .map(|r| r.split(',').nth(2).unwrap())
                .collect();
            let list = us.join(",");
            let mut at_args = vec!["sample", "--at", &list, "--method", method];
            if closed {
                at_args.push("--closed");
            }
            let o = pathfollow(&at_args);
            assert!(o.status.success(), "{}", stderr(&o));
            let text = stdout(&o);
            let got: Vec<&str> = text.lines().skip(1).collect();
            assert_eq!(got, picked, "{method} closed={closed}");
        }
    }
}

#[test]
fn sample_at_rejects_what_is_not_on_the_path() {
    assert_bad_input(
        &pathfollow(&["sample", "--at", "1,9.5"]),
        "--at 9.5: outside the path: u runs from 0 to 9",
    );
    let o = pathfollow(&["sample", "--at", "1,x"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("expected a number, found \"x\""));
    let o = pathfollow(&["sample", "--at", "1", "--per-segment", "3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot be used with"));
}

/// The engine takes coordinates up to 1e150, but pictures and glTF are single precision:
/// render and export refuse what f32 cannot carry, as bad input naming the file, and sample
/// still works.
#[test]
fn paths_too_large_for_single_precision_are_refused_where_drawn_or_exported() {
    let dir = tempfile::tempdir().unwrap();
    let huge = write(
        dir.path(),
        "huge.txt",
        b"0 0 0\n0 1e99 5\n10 10 10\n10 0 15\n",
    );
    let message = format!(
        "{}: the path's size is outside what can be drawn or exported in single precision (coordinates and extent from 1e-30 to 1e30): scale the control points",
        huge.display()
    );
    for command in ["render", "export"] {
        let out = dir.path().join(format!(
            "x.{}",
            if command == "render" { "png" } else { "glb" }
        ));
        let o = pathfollow(&[
            command,
            "--path",
            huge.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_bad_input(&o, &message);
        assert!(!out.exists());
    }
    output_of(&["sample", "--path", huge.to_str().unwrap()]);
}

#[test]
fn usage_errors_come_before_any_file_is_read() {
    // the path does not exist: each command's arguments are checked first, so the usage
    // error is what the user hears (and no GPU is started for it)
    let missing = "/nonexistent/pathfollow-test/path.txt";
    for (args, message) in [
        (
            vec!["render", "--frames", "3", "--out", "x.png"],
            "--frames makes an animation: write a .gif or a NAME%04d.png sequence",
        ),
        (
            vec!["render", "--size", "641x480", "--out", "x.mp4"],
            "x.mp4: an MP4 needs an even width and height, not 641x480",
        ),
        (
            vec!["render", "--out", "x.jpg"],
            "x.jpg: the output must end in .png, %04d.png, .gif or .mp4",
        ),
        (
            vec!["export", "--out", "x.txt"],
            "x.txt: the output must end in .glb (binary) or .gltf (JSON)",
        ),
        (
            vec!["sample", "--forward", "+Y", "--up", "+Y"],
            "the model's forward axis +Y and up axis +Y must be perpendicular",
        ),
    ] {
        let mut all = args.clone();
        all.extend(["--path", missing]);
        assert_bad_input(&pathfollow(&all), message);
    }
}

/// A binary STL of `triangles`, written here byte by byte (80-byte header, count, records).
fn binary_stl(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![b' '; 80];
    b.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        b.extend([0u8; 12]);
        for c in t.iter().flatten() {
            b.extend(c.to_le_bytes());
        }
        b.extend([0u8; 2]);
    }
    b
}

#[test]
fn stl_models_work_wherever_a_model_is_taken() {
    let dir = tempfile::tempdir().unwrap();
    let tetra = [
        [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
        [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    ];
    let stl = write(dir.path(), "tetra.stl", &binary_stl(&tetra));
    let stl = stl.to_str().unwrap();
    let info: serde_json::Value =
        serde_json::from_str(&output_of(&["info", "--model", stl, "--format", "json"])).unwrap();
    assert_eq!(info["triangles"], 4, "{info}");
    // from standard input, told by its content
    let o = pathfollow_with_stdin(
        &["info", "--model", "-", "--format", "json"],
        &binary_stl(&tetra),
    );
    let piped: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(piped["triangles"], 4, "{}", stderr(&o));
    // exported with the animation: the file holds its 12 corners
    let out = dir.path().join("tetra.glb");
    let o = pathfollow(&["export", "--model", stl, "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (doc, _, _) = gltf::import(&out).unwrap();
    let mesh = doc.meshes().find(|m| m.name() == Some("model")).unwrap();
    let count = mesh.primitives().next().unwrap().indices().unwrap().count();
    assert_eq!(count, 12);
}

#[test]
fn gltf_models_come_back_in_with_their_buffers_beside_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let gltf_file = d.join("plane.gltf");
    let o = pathfollow(&["export", "--out", gltf_file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let glb = d.join("plane.glb");
    assert!(
        pathfollow(&["export", "--out", glb.to_str().unwrap()])
            .status
            .success()
    );
    let triangles = |file: &std::path::Path| {
        let o = pathfollow(&[
            "info",
            "--model",
            file.to_str().unwrap(),
            "--format",
            "json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        doc["triangles"].as_u64().unwrap()
    };
    let n = triangles(&glb);
    assert!(n > 10);
    assert_eq!(triangles(&gltf_file), n);
    // the same buffer as a file beside the JSON
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&gltf_file).unwrap()).unwrap();
    let uri = doc["buffers"][0]["uri"].as_str().unwrap().to_owned();
    let encoded = uri.split_once(";base64,").unwrap().1;
    let bytes = base64_decode(encoded);
    std::fs::write(d.join("plane.bin"), &bytes).unwrap();
    doc["buffers"][0]["uri"] = "plane.bin".into();
    let beside = write(d, "beside.gltf", doc.to_string().as_bytes());
    assert_eq!(triangles(&beside), n);
    // never outside the model's folder, and a missing one named
    doc["buffers"][0]["uri"] = "../plane.bin".into();
    let outside = write(d, "outside.gltf", doc.to_string().as_bytes());
    let o = pathfollow(&["info", "--model", outside.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("buffer 0: ../plane.bin: a file the model needs must be beside it"),
        "{}",
        stderr(&o)
    );
    doc["buffers"][0]["uri"] = "gone.bin".into();
    let missing = write(d, "missing.gltf", doc.to_string().as_bytes());
    let o = pathfollow(&["info", "--model", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("gone.bin, beside it: cannot read it"),
        "{}",
        stderr(&o)
    );
    assert_eq!(stderr(&o).lines().count(), 1);
    // an extension the file requires and we do not read
    doc["buffers"][0]["uri"] = "plane.bin".into();
    doc["extensionsUsed"] = serde_json::json!(["KHR_draco_mesh_compression"]);
    doc["extensionsRequired"] = serde_json::json!(["KHR_draco_mesh_compression"]);
    let draco = write(d, "draco.gltf", doc.to_string().as_bytes());
    let o = pathfollow(&["info", "--model", draco.to_str().unwrap()]);
    assert_bad_input(
        &o,
        &format!(
            "{}: the file requires the extension KHR_draco_mesh_compression, which pathfollow does not read: re-export without Draco compression",
            draco.to_str().unwrap()
        ),
    );
    // a GLB cut short
    let cut = std::fs::read(&glb).unwrap();
    let short = write(d, "short.glb", &cut[..cut.len() / 2]);
    let o = pathfollow(&["info", "--model", short.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        !stderr(&o).contains("panicked") && stderr(&o).lines().count() == 1,
        "{}",
        stderr(&o)
    );
}

/// Standard base64 (the test's own decoder, apart from the reader's).
fn base64_decode(text: &str) -> Vec<u8> {
    let alphabet = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = Vec::new();
    let (mut acc, mut bits) = (0u32, 0);
    for c in text.bytes().filter(|&c| c != b'=') {
        let v = alphabet.iter().position(|&a| a == c).unwrap() as u32;
        acc = (acc << 6) | v;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    out
}

/// The text of `flag`'s entry in `help` (from its line to the next flag's).
fn flag_help<'a>(help: &'a str, flag: &str) -> &'a str {
    let start = help
        .find(&format!("{flag} "))
        .unwrap_or_else(|| panic!("{flag} is in the help:\n{help}"));
    let rest = &help[start..];
    let end = rest[1..]
        .find("\n  -")
        .or_else(|| rest[1..].find("\n\n\n"))
        .map_or(rest.len(), |e| e + 1);
    &rest[..end]
}

#[test]
fn every_flag_help_lists_every_value_the_code_accepts() {
    use pathfollow_core::Method;
    use pathfollow_core::compare::Measure;
    use pathfollow_core::forms::RotationForm;
    use pathfollow_core::keys::Interpolation;
    use pathfollow_core::track::Timing;

    let methods: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
    let mut colours: Vec<&str> = Measure::ALL.iter().map(|m| m.name()).collect();
    colours.push("none");
    let ways: Vec<&str> = Interpolation::ALL.iter().map(|w| w.name()).collect();
    let timings: Vec<&str> = Timing::ALL.iter().map(|t| t.name()).collect();
    let forms: Vec<&str> = RotationForm::NAMES.to_vec();
    let axes: Vec<&str> = pathfollow_core::axes::SignedAxis::ALL
        .iter()
        .map(|a| a.name())
        .collect();
    let flags: [(&[&str], &str, &[&str]); 10] = [
        (&["sample", "render", "export"], "--forward", &axes),
        (&["sample", "render", "export"], "--up", &axes),
        (&["sample", "compare", "render"], "--world-up", &axes),
        (
            &["sample", "export", "view", "render"],
            "--method",
            &methods,
        ),
        (&["tilt"], "--like", &methods),
        (&["render"], "--methods", &methods),
        (&["render", "view", "export"], "--curve-colour", &colours),
        (&["view"], "--way", &ways),
        (&["export", "render"], "--timing", &timings),
        (&["sample"], "--rotation", &forms),
    ];
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    for (commands, flag, values) in flags {
        for command in commands {
            let help = stdout(&pathfollow(&[command, "--help"]));
            let entry = flag_help(&help, flag);
            for value in values {
                assert!(
                    entry.contains(value),
                    "`{command} --help` names {value} for {flag}:\n{entry}"
                );
            }
        }
        for value in values {
            assert!(
                readme.contains(&format!("`{value}`"))
                    || readme.contains(&format!("{flag} {value}"))
                    || readme.contains(&values.join(" ")),
                "the README names {value} of {flag}"
            );
        }
    }
    // the assignment's letters name its two methods
    for (letter, name) in [("A", "axis-angle"), ("b", "frenet")] {
        let o = pathfollow(&["sample", "--count", "2", "--method", letter]);
        let same = pathfollow(&["sample", "--count", "2", "--method", name]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(stdout(&o), stdout(&same), "--method {letter}");
    }
}

/// Every kind of failure the binary reports for bad input, read or written, or a bad
/// combination of arguments: one line, exit status 2, and nothing of the machinery (no
/// `os error`, no source path, no debug form or Rust type name).
#[test]
fn every_failure_is_one_plain_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let file = |name: &str, bytes: &[u8]| {
        let p = d.join(name);
        std::fs::write(&p, bytes).unwrap();
        p.to_str().unwrap().to_owned()
    };
    let good = file("good.txt", b"0 0 0\n1 1 0\n2 0 1\n3 1 1\n4 0 0\n");
    let missing = d.join("missing.txt").to_str().unwrap().to_owned();
    let folder = d.to_str().unwrap().to_owned();
    let bad_line = file("bad.txt", b"0 0 0\n1 x 1\n");
    let too_few = file("few.txt", b"0 0 0\n1 1 1\n");
    let comma = file("comma.txt", b"0 0 0\n1 1 1\n10 0 3,5\n3 3 3\n");
    let png = file("picture.png", b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR");
    let not_obj = file("words.obj", b"this is not a model\n");
    let bad_json = file("broken.gltf", b"{\"asset\": ");
    let no_bin = file(
        "alone.gltf",
        br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":4,"uri":"gone.bin"}]}"#,
    );
    let outside = file(
        "outside.gltf",
        br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":4,"uri":"%2e%2e/x.bin"}]}"#,
    );
    let mut cut = vec![0u8; 84 + 50];
    cut[..5].copy_from_slice(b"solid");
    cut[80] = 5;
    let cut = file("cut.stl", &cut);
    let into_missing = d
        .join("no/such/folder/out.csv")
        .to_str()
        .unwrap()
        .to_owned();
    let cases: Vec<Vec<&str>> = vec![
        vec!["sample", "--path", &missing],
        vec!["sample", "--path", &folder],
        vec!["sample", "--path", &bad_line],
        vec!["compare", "--path", &too_few],
        vec!["info", "--path", &comma],
        vec!["info", "--model", &missing],
        vec!["info", "--model", &png],
        vec!["info", "--model", &not_obj],
        vec!["info", "--model", &bad_json],
        vec!["info", "--model", &no_bin],
        vec!["info", "--model", &outside],
        vec!["info", "--model", &cut],
        vec!["sample", "--path", &good, "--at", "9"],
        vec!["compare", "--path", "-", "--against", "-"],
        vec!["export", "--path", &good, "--out", "-"],
        vec!["export", "--path", &good, "--out", "x.obj"],
        vec!["render", "--path", &good, "--out", "x.bmp"],
        vec!["render", "--path", &good, "--out", "f%q.png"],
    ];
    // a write that fails is the machine's trouble, not the input's: status 1 (output.rs)
    let failed_writes: Vec<Vec<&str>> =
        vec![vec!["sample", "--path", &good, "--out", &into_missing]];
    let machinery = [
        "os error", "src/", ".rs:", ".cargo", "JsValue", "Error {", "Some(", "Os {", "kind:",
        "panicked", "\\n",
    ];
    let expected = cases
        .into_iter()
        .map(|c| (c, 2))
        .chain(failed_writes.into_iter().map(|c| (c, 1)));
    for (args, status) in expected {
        let o = pathfollow(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(status), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
        assert!(err.starts_with("pathfollow: "), "{args:?}: {err}");
        for word in machinery {
            assert!(!err.contains(word), "{args:?}: {word:?} in {err}");
        }
    }
}

/// A bad value of any flag is one plain line naming the flag and what it takes, with the
/// possible values where there is a list: no "For more information" hint after it.
#[test]
fn bad_values_of_flags_are_one_plain_line() {
    for (args, says) in [
        (&["sample", "--method", "spin"][..], "--method <M>"),
        (&["sample", "--count", "0"], "--count <N>"),
        (
            &["sample", "--format", "xml"],
            "[possible values: csv, json]",
        ),
        (
            &["compare", "--flip-threshold", "500"],
            "--flip-threshold <DEG>",
        ),
        (
            &["render", "--size", "641", "--out", "x.png"],
            "expected WIDTHxHEIGHT",
        ),
    ] {
        let o = pathfollow(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("pathfollow: invalid value ") && err.contains(says),
            "{args:?}: {err}"
        );
    }
}
