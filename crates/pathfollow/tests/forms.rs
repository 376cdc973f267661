//! The assignment's orientation forms on the command line: `sample --rotation` (each form
//! the same rotation as the quaternion, gimbal lock where the path passes straight up),
//! `compare --keys` (Euler interpolation fails at the lock, slerp is second order), and
//! their usage errors.

mod common;

use common::{pathfollow, stderr, stdout, write};
use glam::{DMat3, DQuat, DVec3};
use pathfollow_core::numerics::rotation_angle_between as angle;

/// A loop whose tangent turns from `+Z` through straight up (`+Y`, at `u = 2`) to `-Z`.
const LOOP: &[u8] = b"0 0 0\n0 0 4\n0 0 8\n0 4 10\n0 8 8\n0 8 4\n0 8 0\n";

use common::csv_numbers as table;

fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

#[test]
fn every_form_is_the_rotation_the_quaternion_is() {
    let dir = tempfile::tempdir().unwrap();
    let mut paths = vec![None];
    if let Some(data) = common::testdata() {
        for name in ["heart.txt", "near-degenerate.txt"] {
            paths.push(Some(data.join("paths").join(name)));
        }
    }
    paths.push(Some(write(dir.path(), "loop.txt", LOOP)));
    for path in &paths {
        for method in ["rmf", "frenet", "axis-angle", "world-up", "banked"] {
            let run = |form: &str| {
                let mut args = vec!["sample", "--method", method, "--rotation", form];
                if let Some(p) = path {
                    args.extend(["--path", p.to_str().unwrap()]);
                }
                let o = pathfollow(&args);
                assert!(o.status.success(), "{}", stderr(&o));
                table(&stdout(&o))
            };
            let (h, quats) = run("quat");
            let q_at = |row: &[f64]| {
                let c = column(&h, "qx");
                DQuat::from_xyzw(row[c], row[c + 1], row[c + 2], row[c + 3])
            };
            let (ha, axis) = run("axis-angle");
            let (hm, matrix) = run("matrix");
            let (he, euler) = run("euler");
            let (hz, zxz) = run("euler:zxz");
            assert_eq!(
                &he[13..],
                ["yaw_deg", "pitch_deg", "roll_deg", "gimbal_lock"]
            );
            assert_eq!(&hz[13..], ["z1_deg", "x2_deg", "z3_deg", "gimbal_lock"]);
            for (i, row) in quats.iter().enumerate() {
                let q = q_at(row);
                // the same columns before the rotation
                assert_eq!(&row[..13], &axis[i][..13]);
                let a = &axis[i][column(&ha, "angle_deg")..];
                assert!((0.0..=180.0).contains(&a[0]));
                let from_axis =
                    DQuat::from_axis_angle(DVec3::new(a[1], a[2], a[3]), a[0].to_radians());
                assert!(
                    angle(from_axis, q) < 1e-9,
                    "{path:?} {method} row {i}: axis-angle {a:?}"
                );
                let m = &matrix[i][column(&hm, "m00")..];
                let from_matrix = DQuat::from_mat3(&DMat3::from_cols_array(&[
                    m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8],
                ]));
                assert!(
                    angle(from_matrix, q) < 1e-9,
                    "{path:?} {method} row {i}: matrix"
                );
                // the matrix's third column is the nose, along the tangent
                let tangent = DVec3::new(row[7], row[8], row[9]).normalize();
                assert!((DVec3::new(m[2], m[5], m[8]) - tangent).length() < 1e-9);
                let e = &euler[i][column(&he, "yaw_deg")..];
                let [yaw, pitch, roll] = [e[0], e[1], e[2]].map(f64::to_radians);
                let from_euler = DQuat::from_rotation_y(yaw)
                    * DQuat::from_rotation_x(pitch)
                    * DQuat::from_rotation_z(roll);
                assert!(
                    angle(from_euler, q) < 1e-9,
                    "{path:?} {method} row {i}: euler {e:?}"
                );
                let z = &zxz[i][column(&hz, "z1_deg")..];
                let [a1, a2, a3] = [z[0], z[1], z[2]].map(f64::to_radians);
                let from_zxz = DQuat::from_rotation_z(a3)
                    * DQuat::from_rotation_x(a2)
                    * DQuat::from_rotation_z(a1);
                assert!(
                    angle(from_zxz, q) < 1e-9,
                    "{path:?} {method} row {i}: zxz {z:?}"
                );
            }
        }
    }
}

#[test]
fn straight_up_is_gimbal_lock_in_csv_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "loop.txt", LOOP);
    let path = path.to_str().unwrap();
    let o = pathfollow(&[
        "sample",
        "--path",
        path,
        "--rotation",
        "euler",
        "--at",
        "1.5,2,2.5",
    ]);
    let (h, rows) = table(&stdout(&o));
    let (pitch, roll, lock) = (
        column(&h, "pitch_deg"),
        column(&h, "roll_deg"),
        column(&h, "gimbal_lock"),
    );
    assert_eq!(
        rows.iter().map(|r| r[lock]).collect::<Vec<_>>(),
        [0.0, 1.0, 0.0]
    );
    // nose up is a negative pitch (right-handed about the model's left, +X)
    assert!((rows[1][pitch] + 90.0).abs() < 1e-9, "{:?}", rows[1]);
    assert_eq!(rows[1][roll], 0.0);
    assert!(rows[0][pitch] > -90.0 && rows[0][pitch] < -45.0);

    let o = pathfollow(&[
        "sample",
        "--path",
        path,
        "--rotation",
        "euler",
        "--at",
        "2",
        "--format",
        "json",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let sample = &doc["samples"][0];
    assert_eq!(sample["gimbal_lock"], 1);
    assert!((sample["pitch_deg"].as_f64().unwrap() + 90.0).abs() < 1e-9);
    assert!(sample.get("qx").is_none());
}

#[test]
fn compare_keys_shows_euler_failing_at_gimbal_lock() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "loop.txt", LOOP);
    let path = path.to_str().unwrap();
    let o = pathfollow(&["compare", "--path", path, "--keys", "4", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(doc["keys_per_segment"], 4);
    assert_eq!(doc["euler"], "YXZ");
    let rmf = doc["methods"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["method"] == "rmf")
        .unwrap();
    let worst = |way: &str| {
        let w = rmf["ways"]
            .as_array()
            .unwrap()
            .iter()
            .find(|w| w["way"] == way)
            .unwrap();
        w["max_deg"].as_f64().unwrap()
    };
    assert!(worst("euler") > 50.0 * worst("slerp"), "{rmf}");
    assert!(worst("squad") < worst("slerp"));
    let lock = rmf["gimbal_lock_u"].as_array().unwrap();
    assert_eq!(lock.len(), 1);
    assert!((lock[0].as_f64().unwrap() - 2.0).abs() < 1e-9);

    let table = stdout(&pathfollow(&["compare", "--path", path, "--keys", "4"]));
    assert!(table.contains("Gimbal lock of YXZ"), "{table}");
    assert!(table.contains("squad"));
    let csv = stdout(&pathfollow(&[
        "compare", "--path", path, "--keys", "4", "--format", "csv",
    ]));
    assert!(csv.starts_with(
        "method,way,max_deg,max_u,mean_deg,at_own_flip,gimbal_lock_u,flips_u,fallbacks\n"
    ));
    assert_eq!(csv.lines().count(), 1 + 5 * 4);
    // slerp's worst error falls about 4x when the keys double (second order)
    let slerp_worst = |k: &str| -> f64 {
        let csv = stdout(&pathfollow(&["compare", "--keys", k, "--format", "csv"]));
        let row = csv
            .lines()
            .find(|l| l.starts_with("rmf,slerp,"))
            .unwrap()
            .to_owned();
        row.split(',').nth(2).unwrap().parse().unwrap()
    };
    let ratio = slerp_worst("8") / slerp_worst("16");
    assert!((3.5..4.5).contains(&ratio), "{ratio}");
}

#[test]
fn bad_forms_and_keys_are_usage_errors() {
    for (args, flag) in [
        (&["sample", "--rotation", "euler:xyzz"][..], "--rotation"),
        (&["sample", "--rotation", "euler:XyZ"], "--rotation"),
        (&["sample", "--rotation", "dcm:wuv"], "--rotation"),
        (&["compare", "--keys", "0"], "--keys"),
        (&["compare", "--keys", "nan"], "--keys"),
        (&["compare", "--keys", "4", "--euler", "xx"], "--euler"),
        (&["view", "--keys", "2", "--way", "cubic"], "--way"),
    ] {
        let o = pathfollow(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = stderr(&o);
        let first = err.lines().next().unwrap_or_default();
        assert!(
            first.contains(flag) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    // the message says what the flag takes
    let err = stderr(&pathfollow(&["sample", "--rotation", "euler:xyzz"]));
    assert!(err.contains("three of X, Y, Z"), "{err}");
}

/// `--rotation dcm --method frenet` is the assignment's `R = [w u v]` of section 1.6, as a
/// student computes it from `sample`'s own derivative columns: `w = p'`, `u = p' × p''`,
/// `v = w × u`, each made unit.
#[test]
fn the_dcm_is_w_u_v_as_section_1_6_defines_them() {
    let o = pathfollow(&["sample", "--rotation", "dcm", "--method", "frenet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = table(&stdout(&o));
    let col = |name: String| header.iter().position(|h| *h == name).unwrap();
    let vector =
        |row: &[f64], [x, y, z]: [String; 3]| DVec3::new(row[col(x)], row[col(y)], row[col(z)]);
    let named = |name: &str| ["x", "y", "z"].map(|axis| format!("{name}_{axis}"));
    assert!(rows.len() > 50);
    for row in &rows {
        let d1 = vector(row, ["dx", "dy", "dz"].map(String::from));
        let d2 = vector(row, ["ddx", "ddy", "ddz"].map(String::from));
        let w = d1.normalize();
        let u = d1.cross(d2).normalize();
        let v = w.cross(u);
        for (name, expected) in [("w", w), ("u", u), ("v", v)] {
            let got = vector(row, named(name));
            assert!(
                (got - expected).length() < 1e-12,
                "u {}: {name} is {got}, section 1.6 gives {expected}",
                row[col("u".into())]
            );
        }
    }
}
