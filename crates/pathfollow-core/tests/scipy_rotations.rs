//! The orientation forms against SciPy's `Rotation` (fixture written by
//! `scripts/scipy_rotations.py`; CI checks that the fixture still agrees with SciPy): the
//! matrix and the axis-angle to 1e-12, the Euler angles of all 12 sequences, intrinsic and
//! extrinsic, to 1e-9 rad away from gimbal lock, and SciPy's angles at the lock itself.

use std::f64::consts::{PI, TAU};

use glam::{DQuat, DVec3};
use pathfollow_core::forms::{EulerSequence, GIMBAL_LOCK_RAD, axis_angle, matrix};
use serde_json::Value;

fn numbers(x: &Value) -> Vec<f64> {
    x.as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_f64().unwrap())
        .collect()
}

/// The difference of two angles, radians, as the shortest turn (SciPy writes `-π` where we
/// may write `π`).
fn angle_difference(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

#[test]
fn every_form_matches_scipy() {
    let doc: Value = serde_json::from_str(include_str!("data/scipy_rotations.json")).unwrap();
    let cases = doc["cases"].as_array().unwrap();
    let (mut locked, mut euler_checked, mut course) = (0, 0, 0);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        course += usize::from(name.starts_with("course"));
        let q = numbers(&case["q"]);
        let q = DQuat::from_xyzw(q[0], q[1], q[2], q[3]).normalize();

        let m = matrix(q);
        for (got, want) in m.iter().zip(numbers(&case["matrix"])) {
            assert!((got - want).abs() < 1e-12, "{name}: matrix {m:?}");
        }

        let a = axis_angle(q);
        assert!((0.0..=180.0).contains(&a.angle_deg), "{name}");
        assert!((a.axis.length() - 1.0).abs() < 1e-12, "{name}");
        let rotvec = numbers(&case["rotvec"]);
        let rotvec = DVec3::new(rotvec[0], rotvec[1], rotvec[2]);
        let ours = a.axis * a.angle_deg.to_radians();
        // at a half turn v and -v are the same rotation; SciPy keeps the sign it was given
        let same = (ours - rotvec).length() < 1e-12
            || (a.angle_deg == 180.0 && (ours + rotvec).length() < 1e-12);
        assert!(
            same,
            "{name}: axis-angle {a:?}, SciPy's rotation vector {rotvec}"
        );

        for (seq, want) in case["euler"].as_object().unwrap() {
            let seq: EulerSequence = seq.parse().unwrap();
            let want = numbers(want);
            let e = seq.angles(q);
            // SciPy locks within 1e-7 rad, pathfollow within 1e-6: between the two they differ
            if e.from_lock_rad > 1e-7 && e.from_lock_rad <= GIMBAL_LOCK_RAD {
                continue;
            }
            if e.gimbal_lock {
                locked += 1;
                assert_eq!(e.radians[2], 0.0, "{name} {seq}");
                // near the lock the first angle carries the rounding of the whole turn
                for (got, want) in e.radians.iter().zip(&want) {
                    assert!(
                        angle_difference(*got, *want) < 1e-6,
                        "{name} {seq}: {e:?} {want:?}"
                    );
                }
            } else {
                euler_checked += 1;
                let tolerance = 1e-9;
                for (got, want) in e.radians.iter().zip(&want) {
                    assert!(
                        angle_difference(*got, *want) < tolerance,
                        "{name} {seq}: {:?}, SciPy {want:?}",
                        e.radians
                    );
                }
            }
            let middle = e.radians[1];
            let range = if seq.is_proper() {
                0.0..=PI
            } else {
                -PI / 2.0..=PI / 2.0
            };
            assert!(range.contains(&middle), "{name} {seq}: {middle}");
        }
    }
    assert!(locked >= 48, "{locked} gimbal-locked cases");
    assert!(
        euler_checked >= 2400,
        "{euler_checked} Euler angles checked"
    );
    if std::path::Path::new("../../../shared/testdata/paths").is_dir() {
        assert!(course > 100, "the fixture has {course} course orientations");
    }
}

#[test]
fn a_path_straight_up_has_pitch_90_and_gimbal_lock() {
    use pathfollow_core::{FrameOptions, Method, Orienter, Path, UniformCubicBSpline};
    // up the y axis: the nose points along +Y, the yaw/pitch/roll's up axis
    let points: Vec<DVec3> = (0..6).map(|i| DVec3::new(0.0, f64::from(i), 0.0)).collect();
    let path = Path::new(UniformCubicBSpline::new(points, false).unwrap());
    let o = Orienter::new(&path, Method::AxisAngle, &FrameOptions::default()).at(1.5);
    let e = EulerSequence::YAW_PITCH_ROLL.angles(o.rotation);
    assert!(e.gimbal_lock);
    // the right-hand rule about the left axis: nose up is a negative pitch
    assert!((e.degrees()[1] + 90.0).abs() < 1e-9, "{e:?}");
    assert_eq!(e.radians[2], 0.0);
    let back = EulerSequence::YAW_PITCH_ROLL.rotation(e.radians);
    assert!(pathfollow_core::numerics::rotation_angle_between(back, o.rotation) < 1e-9);
}
