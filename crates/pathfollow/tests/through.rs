//! Paths through the points a person places: `--through` on the commands that take
//! `--path`, `pathfollow points` both ways, and bad through points as one line.

mod common;

use common::{assert_bad_input, csv_numbers, pathfollow, stderr, stdout, testdata, write};

/// The curve's points at `u = 0, 1, …, count - 1` (`sample --at`) of `args`.
fn knots(args: &[&str], count: usize) -> Vec<[f64; 3]> {
    let at: Vec<String> = (0..count).map(|k| k.to_string()).collect();
    let at = at.join(",");
    let mut all = vec!["sample"];
    all.extend_from_slice(args);
    all.extend(["--at", &at]);
    let o = pathfollow(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = csv_numbers(&stdout(&o));
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    rows.iter()
        .map(|r| [r[col("x")], r[col("y")], r[col("z")]])
        .collect()
}

/// The points of a control-point file, in order.
fn points_of(text: &str) -> Vec<[f64; 3]> {
    text.lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

/// The largest coordinate difference between `a` and `b`, against the points' size.
fn relative_gap(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    assert_eq!(a.len(), b.len());
    let size = b.iter().flatten().fold(1.0_f64, |s, v| s.max(v.abs()));
    a.iter()
        .zip(b)
        .flat_map(|(p, q)| (0..3).map(move |k| (p[k] - q[k]).abs()))
        .fold(0.0, f64::max)
        / size
}

#[test]
fn the_curve_passes_through_every_point_open_and_closed() {
    let dir = tempfile::tempdir().unwrap();
    let hoops = "0 0 0\n4 1 0\n6 5 2\n2 8 3\n-2 6 1\n";
    let file = write(dir.path(), "hoops.txt", hoops.as_bytes());
    let f = file.to_str().unwrap();
    let want = points_of(hoops);
    for closed in [false, true] {
        let mut args = vec!["--path", f, "--through"];
        if closed {
            args.push("--closed");
        }
        let got = knots(&args, want.len());
        assert!(
            relative_gap(&got, &want) < 1e-12,
            "closed {closed}: {got:?}"
        );
    }
    // the course's own paths read as through points
    let Some(data) = testdata() else { return };
    for (name, closed) in [("spiral.txt", false), ("heart.txt", true)] {
        let path = data.join("paths").join(name);
        let text = std::fs::read_to_string(&path).unwrap();
        let want = points_of(&text);
        let mut args = vec!["--path", path.to_str().unwrap(), "--through"];
        if closed {
            args.push("--closed");
        }
        let got = knots(&args, want.len());
        assert!(relative_gap(&got, &want) < 1e-12, "{name}");
    }
}

#[test]
fn points_converts_both_ways_and_its_output_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let hoops = "0 0 0 0\n4 1 0 30\n6 5 2 -10\n2 8 3 45\n-2 6 1 0\n";
    let file = write(d, "hoops.txt", hoops.as_bytes());
    let control = d.join("control.txt");
    let o = pathfollow(&[
        "points",
        "--through",
        file.to_str().unwrap(),
        "--out",
        control.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&control).unwrap();
    assert!(
        text.starts_with("# control points of the curve through"),
        "{text}"
    );
    assert_eq!(
        points_of(&text).len(),
        7,
        "5 through points make 4 segments"
    );
    // the control points' curve, read as a plain path, is the through points' curve
    let plain = knots(&["--path", control.to_str().unwrap()], 5);
    assert!(relative_gap(&plain, &points_of(hoops)) < 1e-12);
    // the reverse gives the points back, and their tilts: each is reached at its point
    let o = pathfollow(&["points", "--to-through", control.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let back = stdout(&o);
    assert!(
        relative_gap(&points_of(&back), &points_of(hoops)) < 1e-12,
        "{back}"
    );
    let tilts = |text: &str| -> Vec<f64> {
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| l.split_whitespace().nth(3).unwrap().parse().unwrap())
            .collect()
    };
    for (got, want) in tilts(&back).iter().zip(tilts(hoops)) {
        assert!((got - want).abs() < 1e-12, "{back}");
    }
    // info says which it is
    let o = pathfollow(&[
        "info",
        "--path",
        file.to_str().unwrap(),
        "--through",
        "--format",
        "json",
    ]);
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(doc["through"]["points"], 5);
    assert!(doc["through"]["largest_excursion"].as_f64().unwrap() > 0.0);
}

#[test]
fn bad_through_points_are_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases: [(&str, &[u8], bool, &str); 3] = [
        (
            "one.txt",
            b"1 2 3\n",
            false,
            "one.txt: found 1 through points, need at least 2 for an open path",
        ),
        (
            "two.txt",
            b"0 0 0\n1 0 0\n",
            true,
            "two.txt: found 2 through points, need at least 3 for a closed path",
        ),
        (
            "same.txt",
            b"0 0 0\n# a comment\n1 0 0\n1 0 0\n2 1 0\n",
            false,
            "same.txt:4: through point 2 is the same as the one before: the curve would stand still between them",
        ),
    ];
    for (name, text, closed, message) in cases {
        let p = write(d, name, text);
        let p = p.to_str().unwrap();
        let mut args = vec!["sample", "--path", p, "--through"];
        if closed {
            args.push("--closed");
        }
        assert_bad_input(&pathfollow(&args), &message.replace(name, p));
        let mut args = vec!["points", "--through", p];
        if closed {
            args.push("--closed");
        }
        assert_bad_input(&pathfollow(&args), &message.replace(name, p));
    }
}
