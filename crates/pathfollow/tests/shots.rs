//! Cameras on the path and trains of objects, as a user runs them: `sample --objects`, the
//! camera and cars of `export` read back by glTF's rules, `render --camera` pictures, and
//! the errors of bad values.

mod common;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use common::{csv_numbers, pathfollow, stderr, stdout, testdata, with_renderer};
use glam::{DQuat, DVec3};

/// The paths the checks run on: the built-in spiral and the course's paths, open and
/// closed (`--path FILE`, `--closed`).
fn paths() -> Vec<Vec<String>> {
    let mut all = vec![vec![], vec!["--closed".to_owned()]];
    if let Some(data) = testdata() {
        for name in ["spiral.txt", "heart.txt", "near-degenerate.txt"] {
            let file = data.join("paths").join(name).display().to_string();
            all.push(vec!["--path".into(), file.clone()]);
            all.push(vec!["--path".into(), file, "--closed".into()]);
        }
    }
    all
}

fn run(args: &[String]) -> String {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = pathfollow(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    stdout(&o)
}

/// The path's length, from `sample --format json`.
fn length(path: &[String]) -> f64 {
    let mut args = vec!["sample".to_owned(), "--count".into(), "1".into()];
    args.extend(["--format".into(), "json".into()]);
    args.extend(path.iter().cloned());
    let doc: serde_json::Value = serde_json::from_str(&run(&args)).unwrap();
    doc["length"].as_f64().unwrap()
}

/// Runs `pathfollow export ARGS --out OUT`, which must succeed, and gives back OUT.
fn exported(out: &Path, args: &[&str]) -> PathBuf {
    let out_arg = out.to_str().unwrap();
    let all: Vec<&str> = std::iter::once("export")
        .chain(args.iter().copied())
        .chain(["--out", out_arg])
        .collect();
    let o = pathfollow(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    out.to_path_buf()
}

/// The train's rows: consecutive cars one spacing apart along the arc (wrapping on a
/// closed path, to 1e-9 of its length), and every car's row the very row `sample --at` its
/// own `u` writes (the first car's the plain sample's).
#[test]
fn cars_stand_a_spacing_apart_and_each_is_sampled_at_its_own_u() {
    for path in paths() {
        let closed = path.iter().any(|a| a == "--closed");
        let length = length(&path);
        let spacing = 0.063 * length;
        let mut args: Vec<String> = ["sample", "--per-segment", "3", "--objects", "5"]
            .map(String::from)
            .to_vec();
        args.extend(["--spacing".into(), spacing.to_string()]);
        args.extend(path.iter().cloned());
        let text = run(&args);
        let (header, rows) = csv_numbers(&text);
        assert_eq!(&header[..3], ["object", "segment", "t"]);
        let s = header.iter().position(|c| c == "s").unwrap();
        let lines: Vec<&str> = text.lines().skip(1).collect();
        // the first cars' rows are the plain sample's rows
        let mut plain_args: Vec<String> =
            ["sample", "--per-segment", "3"].map(String::from).to_vec();
        plain_args.extend(path.iter().cloned());
        let plain = run(&plain_args);
        let firsts: Vec<&str> = lines.iter().filter_map(|l| l.strip_prefix("1,")).collect();
        assert_eq!(
            firsts,
            plain.lines().skip(1).collect::<Vec<_>>(),
            "{path:?}"
        );
        // consecutive cars are a spacing apart
        let mut pairs = 0;
        for (a, b) in rows.iter().zip(&rows[1..]) {
            if b[0] != a[0] + 1.0 {
                continue;
            }
            let mut gap = a[s] - b[s];
            if closed && gap < 0.0 {
                gap += length;
            }
            let off = (gap - spacing).abs() / length;
            assert!(
                off < 1e-9,
                "{path:?}: cars {} and {} are {gap} apart",
                a[0],
                b[0]
            );
            pairs += 1;
        }
        assert!(pairs > 10, "{path:?}: {pairs} pairs");
        // on an open path the cars come on one by one: the first row has one car
        if !closed {
            assert_eq!(
                rows[1][0], 1.0,
                "{path:?}: the second row is the next place's first car"
            );
        } else {
            assert_eq!(rows[4][0], 5.0, "{path:?}: every car is on a closed path");
        }
        // every later car's row is `sample --at` its u, to the bit
        let later: Vec<&str> = lines
            .iter()
            .copied()
            .filter(|l| !l.starts_with("1,"))
            .collect();
        let us: Vec<String> = later
            .iter()
            .map(|l| l.split(',').nth(3).unwrap().to_owned())
            .collect();
        let mut at_args: Vec<String> = vec!["sample".into(), "--at".into(), us.join(",")];
        at_args.extend(path.iter().cloned());
        let at = run(&at_args);
        for (car, own) in later.iter().zip(at.lines().skip(1)) {
            let (_, row) = car.split_once(',').unwrap();
            assert_eq!(row, own, "{path:?}");
        }
    }
}

/// One animated node's keys: times and values, LINEAR or STEP.
#[derive(Debug, Default)]
struct Keys {
    times: Vec<f32>,
    values: Vec<Vec<f32>>,
}

impl Keys {
    /// The value at `t` by glTF's rules, at a key's time: that key's value.
    fn at(&self, t: f32) -> &[f32] {
        let i = self
            .times
            .iter()
            .position(|&k| k == t)
            .unwrap_or_else(|| panic!("no key at {t}"));
        &self.values[i]
    }
}

/// Each animation's channels by (node name, property): `translation`, `rotation`, `scale`.
type Clips = HashMap<String, HashMap<(String, &'static str), Keys>>;

fn clips(file: &Path) -> Clips {
    let (doc, buffers, _) = gltf::import(file).unwrap();
    let mut clips = Clips::new();
    for animation in doc.animations() {
        let clip = clips
            .entry(animation.name().unwrap().to_owned())
            .or_default();
        for channel in animation.channels() {
            let reader = channel.reader(|b| Some(&buffers[b.index()]));
            let times: Vec<f32> = reader.read_inputs().unwrap().collect();
            let node = channel.target().node().name().unwrap().to_owned();
            use gltf::animation::util::ReadOutputs;
            let (property, values): (&'static str, Vec<Vec<f32>>) = match reader
                .read_outputs()
                .unwrap()
            {
                ReadOutputs::Translations(t) => ("translation", t.map(|v| v.to_vec()).collect()),
                ReadOutputs::Rotations(r) => {
                    ("rotation", r.into_f32().map(|v| v.to_vec()).collect())
                }
                ReadOutputs::Scales(s) => ("scale", s.map(|v| v.to_vec()).collect()),
                ReadOutputs::MorphTargetWeights(_) => panic!("no morph targets"),
            };
            clip.insert((node, property), Keys { times, values });
        }
    }
    clips
}

fn quat(v: &[f32]) -> DQuat {
    DQuat::from_xyzw(v[0].into(), v[1].into(), v[2].into(), v[3].into())
}

fn vec3(v: &[f32]) -> DVec3 {
    DVec3::new(v[0].into(), v[1].into(), v[2].into())
}

/// `sample`'s rows by column name.
fn sample_rows(args: &[String]) -> (Vec<String>, Vec<Vec<f64>>) {
    csv_numbers(&run(args))
}

fn column_index(header: &[String], name: &str) -> usize {
    header.iter().position(|c| c == name).unwrap()
}

/// One car of a `sample --objects` row: its number (1 the first), place and turn.
struct Car {
    number: u32,
    place: DVec3,
    rotation: DQuat,
}

/// The cars of `sample --count COUNT --method METHOD --objects 3 --spacing SPACING`, a list
/// a place (a key of an export over the same run): its first car, then the others on the
/// path.
fn train_at_keys(count: usize, method: &str, spacing: &str) -> Vec<Vec<Car>> {
    let count = count.to_string();
    let args: Vec<String> = [
        "sample",
        "--count",
        &count,
        "--method",
        method,
        "--objects",
        "3",
    ]
    .into_iter()
    .chain(["--spacing", spacing])
    .map(String::from)
    .collect();
    let (header, rows) = sample_rows(&args);
    let (x, qx) = (column_index(&header, "x"), column_index(&header, "qx"));
    let mut places: Vec<Vec<Car>> = Vec::new();
    for row in &rows {
        if row[0] == 1.0 {
            places.push(Vec::new());
        }
        places.last_mut().expect("a first car first").push(Car {
            number: row[0] as u32,
            place: DVec3::new(row[x], row[x + 1], row[x + 2]),
            rotation: DQuat::from_xyzw(row[qx], row[qx + 1], row[qx + 2], row[qx + 3]),
        });
    }
    places
}

/// The export's camera from the seat, in every method's clip, looks along the object's nose
/// with the object's up, and its cars' poses are `sample --objects`'s, at 100 Hz (each key
/// read by glTF's rules), to f32 precision. The file validates cleanly.
#[test]
fn the_exported_seat_and_cars_are_samples_poses() {
    let dir = tempfile::tempdir().unwrap();
    let spacing = "6";
    let out = exported(
        &dir.path().join("ride.gltf"),
        &[
            "--camera",
            "seat",
            "--objects",
            "3",
            "--spacing",
            spacing,
            "--all-methods",
            "--fps",
            "100",
            "--duration",
            "2",
        ],
    );
    if let Some(mut validate) = common::gltf_validator() {
        let report = validate.arg(&out).output().unwrap();
        assert!(
            report.status.success(),
            "{}",
            String::from_utf8_lossy(&report.stdout)
        );
    }
    let doc = gltf::Gltf::open(&out).unwrap();
    let camera = doc.cameras().next().expect("a camera");
    let gltf::camera::Projection::Perspective(p) = camera.projection() else {
        panic!("a perspective camera")
    };
    assert!((f64::from(p.yfov()) - 50f64.to_radians()).abs() < 1e-6);
    assert_eq!(p.aspect_ratio(), Some(4.0 / 3.0));
    let clips = clips(&out);
    assert_eq!(clips.len(), 5);
    for (method, clip) in &clips {
        // 201 keys at 100 Hz; the object at constant speed is at `sample --count 201`'s u
        let places = train_at_keys(201, method, spacing);
        assert_eq!(places.len(), 201, "{method}: a place a key");
        for (key, cars) in places.iter().enumerate() {
            let t = (key as f64 / 100.0) as f32;
            for car in cars {
                let (position, rotation) = (car.place, car.rotation);
                if car.number == 1 {
                    let eye = vec3(clip[&("camera".to_owned(), "translation")].at(t));
                    let pose = quat(clip[&("camera".to_owned(), "rotation")].at(t));
                    let nose = rotation * DVec3::Z;
                    let up = rotation * DVec3::Y;
                    let forward = pose * DVec3::NEG_Z;
                    assert!(
                        forward.distance(nose) < 1e-6,
                        "{method} at {t}: {forward} {nose}"
                    );
                    assert!((pose * DVec3::Y).distance(up) < 1e-6, "{method} at {t}");
                    // above the object, along its up
                    let lift = eye - position;
                    assert!(
                        lift.cross(up).length() < 1e-5 * lift.length().max(1.0),
                        "{method}"
                    );
                    assert!(lift.dot(up) > 0.0);
                    continue;
                }
                let node = format!("car {}", car.number);
                let at = vec3(clip[&(node.clone(), "translation")].at(t));
                let turned = quat(clip[&(node.clone(), "rotation")].at(t));
                let near = 1e-5 * position.length().max(1.0);
                assert!(at.distance(position) < near, "{method} {node} at {t}");
                assert!(
                    turned.dot(rotation).abs() > 1.0 - 1e-6,
                    "{method} {node} at {t}"
                );
                if let Some(scale) = clip.get(&(node.clone(), "scale")) {
                    assert_eq!(
                        scale.at(t),
                        [1.0; 3],
                        "{method} {node} is on the path at {t}"
                    );
                }
            }
        }
        // a car is hidden (scale 0) exactly while its place is before the path's start
        let hidden = &clip[&("car 3".to_owned(), "scale")];
        let shown = places
            .iter()
            .flatten()
            .filter(|car| car.number == 3)
            .count();
        let zero = hidden.values.iter().filter(|v| v[0] == 0.0).count();
        assert_eq!(zero + shown, 201, "{method}");
    }
}

/// `--camera path:FILE`: the exported camera is where `sample` puts that file's curve at
/// the same fraction of its own length (its own constant speed), to f32 precision; the
/// picture renders.
#[test]
fn a_path_camera_follows_its_file_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let camera_path = common::write(
        dir.path(),
        "dolly.txt",
        b"-20 4 -20\n-10 6 -22\n0 8 -18\n10 9 -20\n20 8 -22\n30 6 -18\n",
    );
    let out = dir.path().join("dolly.glb");
    for look in ["", ":object", ":ahead:5"] {
        let camera = format!("path:{}{look}", camera_path.display());
        exported(
            &out,
            &["--camera", &camera, "--fps", "50", "--duration", "2"],
        );
        let clips = clips(&out);
        let keys = &clips["rmf"][&("camera".to_owned(), "translation")];
        assert_eq!(keys.times.len(), 101);
        let args: Vec<String> = ["sample", "--count", "101", "--path"]
            .map(String::from)
            .into_iter()
            .chain([camera_path.display().to_string()])
            .collect();
        let (header, rows) = sample_rows(&args);
        let x = column_index(&header, "x");
        for (k, row) in rows.iter().enumerate() {
            let at = vec3(keys.at((k as f64 / 50.0) as f32));
            let own = DVec3::new(row[x], row[x + 1], row[x + 2]);
            assert!(
                at.distance(own) < 1e-5 * own.length(),
                "{look} key {k}: {at} against {own}"
            );
        }
        // looking at the object: the camera's forward points at it
        if look == ":object" {
            let (header, rows) = sample_rows(&["sample".into(), "--count".into(), "101".into()]);
            let x = column_index(&header, "x");
            let turns = &clips["rmf"][&("camera".to_owned(), "rotation")];
            for (k, row) in rows.iter().enumerate() {
                let t = (k as f64 / 50.0) as f32;
                let object = DVec3::new(row[x], row[x + 1], row[x + 2]);
                let to = (object - vec3(keys.at(t))).normalize();
                assert!(
                    (quat(turns.at(t)) * DVec3::NEG_Z).distance(to) < 1e-5,
                    "key {k}"
                );
            }
        }
    }
    let png = dir.path().join("dolly.png");
    let camera = format!("path:{}:object", camera_path.display());
    let Some(o) = with_renderer(&[
        "render",
        "--camera",
        &camera,
        "--size",
        "160x120",
        "--out",
        png.to_str().unwrap(),
    ]) else {
        return;
    };
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A UV sphere about the origin as OBJ: `n` rings of `2n` vertices.
fn sphere_obj(dir: &Path, n: usize) -> PathBuf {
    let mut text = String::new();
    text.push_str("v 0 1 0\n");
    for ring in 1..n {
        let theta = std::f64::consts::PI * ring as f64 / n as f64;
        for k in 0..2 * n {
            let phi = std::f64::consts::PI * k as f64 / n as f64;
            let (st, ct) = theta.sin_cos();
            text.push_str(&format!("v {} {} {}\n", st * phi.cos(), ct, st * phi.sin()));
        }
    }
    text.push_str("v 0 -1 0\n");
    let at = |ring: usize, k: usize| 2 + (ring - 1) * 2 * n + k % (2 * n);
    let south = 2 + (n - 1) * 2 * n;
    for k in 0..2 * n {
        text.push_str(&format!("f 1 {} {}\n", at(1, k + 1), at(1, k)));
        text.push_str(&format!(
            "f {south} {} {}\n",
            at(n - 1, k),
            at(n - 1, k + 1)
        ));
        for ring in 1..n - 1 {
            let (a, b, c, d) = (
                at(ring, k),
                at(ring, k + 1),
                at(ring + 1, k + 1),
                at(ring + 1, k),
            );
            text.push_str(&format!("f {a} {b} {c}\nf {a} {c} {d}\n"));
        }
    }
    common::write(dir, "sphere.obj", text.as_bytes())
}

/// `--camera fixed:X,Y,Z`: a sphere riding the path is at the picture's centre, within a
/// pixel, wherever it is (the bounding box of its magenta pixels, centred on the centre).
#[test]
fn a_fixed_camera_keeps_the_object_at_the_pictures_centre() {
    let dir = tempfile::tempdir().unwrap();
    let sphere = sphere_obj(dir.path(), 24);
    for (k, u) in ["0.7", "4.5", "8.2"].into_iter().enumerate() {
        let png = dir.path().join(format!("fixed{k}.png"));
        let Some(o) = with_renderer(&[
            "render",
            "--camera",
            "fixed:30,25,-10",
            "--model",
            sphere.to_str().unwrap(),
            "--model-colour",
            "#ff00ff",
            "--at",
            u,
            "--size",
            "320x240",
            "--no-grid",
            "--no-control-polygon",
            "--tangents",
            "0",
            "--out",
            png.to_str().unwrap(),
        ]) else {
            return;
        };
        assert!(o.status.success(), "{}", stderr(&o));
        let img = image::open(&png).unwrap().to_rgb8();
        let (mut lo, mut hi) = ((u32::MAX, u32::MAX), (0, 0));
        for (x, y, p) in img.enumerate_pixels() {
            let [r, g, b] = p.0.map(i32::from);
            if (r - b).abs() < 40 && r.min(b) > g + 40 {
                lo = (lo.0.min(x), lo.1.min(y));
                hi = (hi.0.max(x), hi.1.max(y));
            }
        }
        assert!(
            hi.0 > lo.0 + 4,
            "u {u}: the sphere shows ({lo:?} to {hi:?})"
        );
        let centre = (
            f64::from(lo.0 + hi.0 + 1) / 2.0,
            f64::from(lo.1 + hi.1 + 1) / 2.0,
        );
        assert!(
            (centre.0 - 160.0).abs() <= 1.0 && (centre.1 - 120.0).abs() <= 1.0,
            "u {u}: the sphere's picture is centred at {centre:?}, not (160, 120)"
        );
    }
}

/// Bad values of the camera and the train: status 2, one plain line naming the flag.
#[test]
fn bad_cameras_and_trains_are_refused_naming_the_flag() {
    for (args, flag) in [
        (
            &["render", "--camera", "seat:x", "--out", "x.png"][..],
            "--camera",
        ),
        (
            &["export", "--camera", "fixed:1,2", "--out", "x.glb"],
            "--camera",
        ),
        (&["render", "--objects", "0", "--out", "x.png"], "--objects"),
        (
            &["sample", "--objects", "2", "--spacing", "-1"],
            "--spacing",
        ),
        (&["view", "--objects", "3", "--spacing", "0"], "--spacing"),
        (
            &[
                "render", "--fov", "200", "--camera", "seat", "--out", "x.png",
            ],
            "--fov",
        ),
    ] {
        let o = pathfollow(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
        assert!(
            err.starts_with("pathfollow: ") && err.contains(flag),
            "{args:?}: {err}"
        );
        assert!(o.stdout.is_empty());
    }
    // a camera path that is not there: the flag, then the file as every input error says it
    let o = pathfollow(&[
        "export",
        "--camera",
        "path:/nonexistent/dolly.txt",
        "--out",
        "x.glb",
    ]);
    common::assert_bad_input(
        &o,
        "--camera path: /nonexistent/dolly.txt: cannot read: No such file or directory",
    );
}

/// Blender imports an export with a seat camera, and its camera's world matrix at every
/// frame is the camera `sample` implies: at the object's place lifted along its up, looking
/// along its nose, with its up (Blender's `+Z` up: glTF's `(x, y, z)` is its `(x, -z, y)`).
/// Runs where Blender is installed (`blender` on the path; Debian's package); says so and
/// skips elsewhere.
#[test]
fn blender_sees_the_seat_camera_where_sample_puts_it() {
    let blender = std::process::Command::new("blender")
        .arg("--version")
        .output();
    if !blender.is_ok_and(|o| o.status.success()) {
        eprintln!("SKIPPED: Blender is not installed; the exported camera was not imported");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let glb = exported(
        &dir.path().join("seat.glb"),
        &[
            "--camera",
            "seat",
            "--method",
            "frenet",
            "--fps",
            "24",
            "--duration",
            "2",
        ],
    );
    let json = dir.path().join("poses.json");
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/blender/camera_poses.py");
    let o = std::process::Command::new("blender")
        .args(["-b", "--python"])
        .arg(&script)
        .arg("--")
        .args([&glb, &json])
        .output()
        .unwrap();
    assert!(
        json.exists(),
        "Blender wrote no poses: {}",
        String::from_utf8_lossy(&o.stdout)
    );
    let doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(doc["fps"].as_f64(), Some(24.0));
    assert!((doc["angle_y"].as_f64().unwrap() - 50f64.to_radians()).abs() < 1e-6);
    let args: Vec<String> = ["sample", "--count", "49", "--method", "frenet"]
        .map(String::from)
        .to_vec();
    let (header, rows) = sample_rows(&args);
    let (x, qx) = (column_index(&header, "x"), column_index(&header, "qx"));
    let blender = |v: DVec3| DVec3::new(v.x, -v.z, v.y);
    let poses = doc["poses"].as_array().unwrap();
    for (k, row) in rows.iter().enumerate().skip(1) {
        // frame F is the time F / fps (the scene starts at frame 1)
        assert_eq!(poses[k - 1]["frame"].as_u64(), Some(k as u64));
        let m = &poses[k - 1]["m"];
        let at = |r: usize, c: usize| m[r][c].as_f64().unwrap();
        let column_of = |c: usize| DVec3::new(at(0, c), at(1, c), at(2, c));
        let rotation = DQuat::from_xyzw(row[qx], row[qx + 1], row[qx + 2], row[qx + 3]);
        let nose = blender(rotation * DVec3::Z);
        let up = blender(rotation * DVec3::Y);
        let place = blender(DVec3::new(row[x], row[x + 1], row[x + 2]));
        assert!(
            (-column_of(2)).distance(nose) < 1e-5,
            "frame {}: forward {} {} {} against {nose} {up}",
            k + 1,
            column_of(0),
            column_of(1),
            column_of(2)
        );
        assert!(column_of(1).distance(up) < 1e-5, "frame {}: up", k + 1);
        let lift = column_of(3) - place;
        assert!(
            lift.cross(up).length() < 1e-4 && lift.dot(up) > 0.0,
            "frame {}: {lift}",
            k + 1
        );
    }
}

/// three.js (`tools/three-play.mjs`: its own GLTFLoader and AnimationMixer) plays an export
/// with a seat camera and a train: at 10 Hz over the clip the object and the second car
/// stand where `sample --objects` puts them, turned as it says, and the camera looks along
/// the object's nose. Needs `npm ci --prefix tools` (CI requires it, as the validator).
#[test]
fn three_js_plays_the_camera_and_the_cars_where_sample_puts_them() {
    let script = common::root().join("tools/three-play.mjs");
    if !common::root().join("tools/node_modules/three").is_dir() {
        if std::env::var_os("PATHFOLLOW_REQUIRE_GLTF_VALIDATOR").is_some() {
            panic!("three.js is required but missing: run `npm ci --prefix tools`");
        }
        eprintln!(
            "SKIPPED: three.js is not installed (npm ci --prefix tools); the export was not played"
        );
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let glb = exported(
        &dir.path().join("train.glb"),
        &[
            "--camera",
            "seat",
            "--objects",
            "3",
            "--spacing",
            "6",
            "--method",
            "frenet",
            "--fps",
            "100",
            "--duration",
            "2",
        ],
    );
    let keys: Vec<usize> = (0..=200).step_by(10).collect();
    let times: Vec<String> = keys
        .iter()
        .map(|&k| (k as f64 / 100.0).to_string())
        .collect();
    let played = std::process::Command::new("node")
        .arg(&script)
        .arg(&glb)
        .args(["frenet", "camera,object,car 2", &times.join(",")])
        .output()
        .unwrap();
    assert!(
        played.status.success(),
        "{}",
        String::from_utf8_lossy(&played.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&played.stdout).unwrap();
    let matrix = |node: &str, i: usize| -> Vec<f64> {
        doc[node][i]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let column = |m: &[f64], c: usize| DVec3::new(m[4 * c], m[4 * c + 1], m[4 * c + 2]);
    let places = train_at_keys(201, "frenet", "6");
    let mut cars_seen = 0;
    for (i, &k) in keys.iter().enumerate() {
        for car in &places[k] {
            let node = match car.number {
                1 => "object",
                2 => "car 2",
                _ => continue,
            };
            let m = matrix(node, i);
            let (place, rotation) = (car.place, car.rotation);
            assert!(
                column(&m, 3).distance(place) < 1e-5 * place.length().max(1.0),
                "{node} at key {k}"
            );
            assert!(
                column(&m, 2).distance(rotation * DVec3::Z) < 1e-5,
                "{node}'s nose at key {k}"
            );
            assert!(
                column(&m, 1).distance(rotation * DVec3::Y) < 1e-5,
                "{node}'s up at key {k}"
            );
            if node == "object" {
                let camera = matrix("camera", i);
                assert!(
                    (-column(&camera, 2)).distance(rotation * DVec3::Z) < 1e-5,
                    "the seat at key {k}"
                );
                assert!(
                    column(&camera, 1).distance(rotation * DVec3::Y) < 1e-5,
                    "the seat's up at key {k}"
                );
            } else {
                cars_seen += 1;
            }
        }
    }
    assert!(
        cars_seen > 10,
        "the second car came on ({cars_seen} of its places)"
    );
}
