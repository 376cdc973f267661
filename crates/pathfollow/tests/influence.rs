//! `pathfollow compare --against OLD_FILE`: what an edit did to each method, from the
//! command line, in every format.

mod common;

use common::{assert_bad_input, pathfollow, stderr, stdout, write};

/// A planar S whose inflection flips frenet at u 2.25, and the same with its last point
/// moved so that the inflection is gone.
const S: &[u8] = b"0 0 0\n2 0 2\n4 0 2.5\n6 0 1\n8 0 -1\n10 0 -1.5\n";
const C: &[u8] = b"0 0 0\n2 0 2\n4 0 2.5\n6 0 1\n8 0 -1\n9 0 -3\n";

#[test]
fn an_edit_that_removes_an_inflection_removes_frenets_flip() {
    let dir = tempfile::tempdir().unwrap();
    let (s, c) = (write(dir.path(), "s.txt", S), write(dir.path(), "c.txt", C));
    let (s, c) = (s.to_str().unwrap(), c.to_str().unwrap());
    let o = pathfollow(&["compare", "--path", c, "--against", s, "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(doc["stretch"]["first_segment"], 2);
    let method = |name: &str| {
        doc["methods"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["method"] == name)
            .unwrap()
            .clone()
    };
    let frenet = method("frenet");
    assert_eq!(
        frenet["flips_gone"].as_array().unwrap().len(),
        1,
        "{frenet}"
    );
    // the inflection of the path before, found exactly (a sampling of 10 a segment put it
    // at the sample after, 2.3)
    let gone = frenet["flips_gone"][0].as_f64().unwrap();
    assert!((gone - 2.25).abs() < 1e-6, "{gone}");
    assert_eq!(frenet["changed"], serde_json::json!([2.0, 3.0]));
    // banked's default speed comes from the length: the whole path
    assert_eq!(method("banked")["whole_path"], true);
    assert_eq!(method("rmf")["whole_path"], false);

    let table = stdout(&pathfollow(&["compare", "--path", c, "--against", s]));
    assert!(
        table.contains("frenet: u 2.00-3.00 changed; flip gone (was u 2.25)"),
        "{table}"
    );
    assert!(table.contains("banked: whole path re-banked"), "{table}");
    let csv = stdout(&pathfollow(&[
        "compare",
        "--path",
        c,
        "--against",
        s,
        "--format",
        "csv",
    ]));
    assert_eq!(csv.lines().count(), 6);
    assert!(
        csv.lines().any(|l| l.starts_with("frenet,2,3,,,0,,2.25")),
        "{csv}"
    );
    // the same file: nothing changed
    let same = stdout(&pathfollow(&["compare", "--path", s, "--against", s]));
    assert!(same.contains("the two paths are the same curve"), "{same}");
}

#[test]
fn moving_the_first_point_rolls_rmfs_tail() {
    let dir = tempfile::tempdir().unwrap();
    let points = |first: [f64; 3]| {
        let mut text = format!("{} {} {}\n", first[0], first[1], first[2]);
        for i in 1..10 {
            let x = f64::from(i);
            text += &format!("{x} {} {}\n", 0.2 * x, (0.9 * x).sin() * 2.0);
        }
        text
    };
    let before = write(dir.path(), "before.txt", points([0.0, 0.0, 0.0]).as_bytes());
    let after = write(dir.path(), "after.txt", points([-0.3, 0.4, 0.6]).as_bytes());
    let o = pathfollow(&[
        "compare",
        "--path",
        after.to_str().unwrap(),
        "--against",
        before.to_str().unwrap(),
        "--speed",
        "3",
        "--format",
        "json",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for m in doc["methods"].as_array().unwrap() {
        let roll = &m["tail_roll_deg"];
        if m["method"] == "rmf" {
            assert!(roll.as_f64().unwrap().abs() > 0.1, "{m}");
        } else {
            assert!(roll.is_null(), "{m}");
            // local: past the edited segment and banked's smoothing window, unchanged
            assert!(m["changed"][1].as_f64().unwrap() < 4.0, "{m}");
        }
    }
}

#[test]
fn a_missing_old_file_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("gone.txt");
    let name = missing.to_str().unwrap();
    let o = pathfollow(&["compare", "--against", name]);
    assert_bad_input(
        &o,
        &format!("{name}: cannot read: No such file or directory"),
    );
}

#[test]
fn a_closed_loop_reports_rmfs_closing_twist() {
    let closed: serde_json::Value = serde_json::from_str(&stdout(&pathfollow(&[
        "compare", "--closed", "--format", "json",
    ])))
    .unwrap();
    let twist = closed["rmf_closing_twist_deg"]
        .as_f64()
        .expect("a closed loop's holonomy");
    assert!(twist.abs() > 1.0 && twist.abs() < 180.0, "{twist}");
    let table = stdout(&pathfollow(&["compare", "--closed"]));
    assert!(table.contains("its holonomy"), "{table}");
    let open: serde_json::Value =
        serde_json::from_str(&stdout(&pathfollow(&["compare", "--format", "json"]))).unwrap();
    assert!(open.get("rmf_closing_twist_deg").is_none());
}

/// A file without tilts is a file of tilts 0: against the same points with a tilt column of
/// zeros nothing changed, and with one tilt of 30° only the segments that point shapes did.
#[test]
fn a_missing_tilt_is_a_tilt_of_zero() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let points: Vec<String> = (0..9)
        .map(|i| format!("{i} {} {}", i % 2, (i / 2) % 2))
        .collect();
    let with = |tilt_of: &dyn Fn(usize) -> u32| {
        points
            .iter()
            .enumerate()
            .map(|(i, p)| format!("{p} {}\n", tilt_of(i)))
            .collect::<String>()
    };
    let plain = write(d, "plain.txt", points.join("\n").as_bytes());
    let zeros = write(d, "zeros.txt", with(&|_| 0).as_bytes());
    let one = write(
        d,
        "one.txt",
        with(&|i| if i == 6 { 30 } else { 0 }).as_bytes(),
    );
    let against = |after: &std::path::Path| {
        let o = pathfollow(&[
            "compare",
            "--path",
            after.to_str().unwrap(),
            "--against",
            plain.to_str().unwrap(),
            "--format",
            "json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_str::<serde_json::Value>(&stdout(&o)).unwrap()
    };
    assert!(against(&zeros)["stretch"].is_null(), "the same curve");
    let stretch = &against(&one)["stretch"];
    // point 6 (0-based) shapes segments 3 to 6
    assert_eq!(
        (
            stretch["first_segment"].as_u64(),
            stretch["after_end"].as_u64()
        ),
        (Some(3), Some(6)),
        "{stretch}"
    );
}
