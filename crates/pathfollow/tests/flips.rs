//! `compare`'s answers do not depend on its sampling: the flips, the largest angular speed
//! and the total rotation are the same at 4, 10 and 1000 samples a segment, on the course's
//! files (skipped, visibly, where `../shared/testdata` is not there).

mod common;

use common::{pathfollow, stdout, testdata};

/// `compare --format json` of the course file `name` (closed where asked) at
/// `per_segment`.
fn compare(file: &std::path::Path, closed: bool, per_segment: u32) -> serde_json::Value {
    let n = per_segment.to_string();
    let mut args = vec![
        "compare",
        "--path",
        file.to_str().unwrap(),
        "--format",
        "json",
    ];
    args.extend(["--per-segment", &n]);
    if closed {
        args.push("--closed");
    }
    let o = pathfollow(&args);
    assert!(o.status.success(), "{}", common::stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

/// Each method's flips, `(method, u)`.
fn flips(doc: &serde_json::Value) -> Vec<(String, f64)> {
    doc["methods"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|m| {
            let name = m["method"].as_str().unwrap().to_owned();
            m["flips"]
                .as_array()
                .unwrap()
                .iter()
                .map(move |f| (name.clone(), f["at"]["u"].as_f64().unwrap()))
        })
        .collect()
}

#[test]
fn the_flips_speeds_and_totals_are_the_same_at_any_sampling() {
    let Some(data) = testdata() else { return };
    for (name, closed) in [
        ("heart.txt", true),
        ("spiral.txt", false),
        ("near-degenerate.txt", false),
    ] {
        let file = data.join("paths").join(name);
        let docs: Vec<_> = [4, 10, 1000]
            .into_iter()
            .map(|n| compare(&file, closed, n))
            .collect();
        let reference = flips(&docs[0]);
        for doc in &docs[1..] {
            let other = flips(doc);
            assert_eq!(
                reference.len(),
                other.len(),
                "{name}: {reference:?} / {other:?}"
            );
            for ((m, u), (n, v)) in reference.iter().zip(&other) {
                assert_eq!(m, n, "{name}");
                assert!((u - v).abs() < 1e-6, "{name}: {m} at {u} / {v}");
            }
            for (a, b) in docs[0]["methods"]
                .as_array()
                .unwrap()
                .iter()
                .zip(doc["methods"].as_array().unwrap())
            {
                for key in ["max_speed_deg_per_length", "total_rotation_deg"] {
                    let (x, y) = (a[key].as_f64().unwrap(), b[key].as_f64().unwrap());
                    assert!(
                        (x - y).abs() <= 1e-3 * x.abs().max(1e-9),
                        "{name} {key}: {x} / {y}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_hearts_turn_overs_are_reported_at_the_default() {
    let Some(data) = testdata() else { return };
    let file = data.join("paths/heart.txt");
    let o = pathfollow(&["compare", "--path", file.to_str().unwrap(), "--closed"]);
    let table = stdout(&o);
    let found = flips(&compare(&file, true, 10));
    let of = |m: &str| found.iter().filter(|f| f.0 == m).count();
    // world-up turns over near u 1.161 (and banked with it), axis-angle near u 6.66
    assert_eq!(of("world-up"), 1, "{found:?}");
    assert_eq!(of("banked"), 1, "{found:?}");
    assert_eq!(of("axis-angle"), 1, "{found:?}");
    assert_eq!(of("frenet") + of("rmf"), 0, "{found:?}");
    let u = |m: &str| found.iter().find(|f| f.0 == m).unwrap().1;
    assert!((u("world-up") - 1.161).abs() < 0.01, "{}", u("world-up"));
    assert!((u("axis-angle") - 6.66).abs() < 0.01, "{}", u("axis-angle"));
    // the table says what a flip is and which rule broke
    assert!(
        table.contains("A flip is a discontinuity of the frame"),
        "{table}"
    );
    assert!(
        table.contains("tangent near up") && table.contains("tangent near -Z"),
        "{table}"
    );
}

/// A loop in the vertical plane `x = 0`, entered along +Z: over its top the tangent passes
/// -Z, where axis-angle turns over.
const VERTICAL_LOOP: &str = "0 0 -6\n0 0 -3\n0 0 0\n0 0.87868 2.12132\n0 3 3\n\
    0 5.12132 2.12132\n0 6 0\n0 5.12132 -2.12132\n0 3 -3\n0 0.87868 -2.12132\n0 0 0\n\
    0 0 3\n0 0 6\n";

#[test]
fn keys_mark_the_rows_where_the_method_itself_flips() {
    let run = |args: &[&str]| {
        let o = common::pathfollow_with_stdin(args, VERTICAL_LOOP.as_bytes());
        assert!(o.status.success(), "{}", common::stderr(&o));
        stdout(&o)
    };
    let keys: serde_json::Value = serde_json::from_str(&run(&[
        "compare", "--path", "-", "--keys", "4", "--format", "json",
    ]))
    .unwrap();
    let metrics: serde_json::Value =
        serde_json::from_str(&run(&["compare", "--path", "-", "--format", "json"])).unwrap();
    let found = flips(&metrics);
    assert!(found.iter().any(|f| f.0 == "axis-angle"), "{found:?}");
    for m in keys["methods"].as_array().unwrap() {
        let name = m["method"].as_str().unwrap();
        // the keys' flips are compare's
        let theirs: Vec<f64> = found.iter().filter(|f| f.0 == name).map(|f| f.1).collect();
        let ours: Vec<f64> = m["flips_u"]
            .as_array()
            .unwrap()
            .iter()
            .map(|u| u.as_f64().unwrap())
            .collect();
        assert_eq!(ours, theirs, "{name}");
        let marked = m["ways"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|w| w["at_own_flip"].as_bool().unwrap())
            .count();
        match name {
            // nlerp's, slerp's and squad's worst is the jump over the top, not their failing
            // (Euler's is the gimbal lock on the loop's side)
            "axis-angle" => assert_eq!(marked, 3, "{m}"),
            "rmf" => assert_eq!(marked, 0, "{m}"),
            _ => {}
        }
    }
    let table = run(&["compare", "--path", "-", "--keys", "4"]);
    let slerp = table
        .lines()
        .skip_while(|l| !l.starts_with("axis-angle"))
        .find(|l| l.trim_start().starts_with("slerp"))
        .unwrap();
    assert!(slerp.ends_with('*'), "{table}");
    assert!(
        table.contains("the worst place is the method's own doing")
            && table.contains("axis-angle  itself flips at u 5.000"),
        "{table}"
    );
}
