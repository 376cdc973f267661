//! Property tests over random control points, including nearly straight and repeated ones.

use glam::{DMat3, DVec3};
use pathfollow_core::frames::{FrameOptions, Method, Orienter};
use pathfollow_core::numerics::angle_between_vectors as angle_between;
use pathfollow_core::{Path, UniformCubicBSpline};
use proptest::prelude::*;

fn point(range: f64) -> impl Strategy<Value = DVec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

/// Random control points of three kinds: general, nearly straight, with repeats.
fn control_points() -> impl Strategy<Value = (Vec<DVec3>, bool)> {
    let general = prop::collection::vec(point(100.0), 4..12);
    let nearly_straight = (
        point(10.0),
        point(10.0),
        prop::collection::vec(point(1e-6), 4..10),
    )
        .prop_map(|(origin, direction, noise)| {
            noise
                .iter()
                .enumerate()
                .map(|(i, n)| origin + direction * i as f64 + *n)
                .collect::<Vec<_>>()
        });
    let repeated = (
        prop::collection::vec(point(50.0), 4..9),
        prop::collection::vec(0usize..3, 4..9),
    )
        .prop_map(|(pts, repeats)| {
            let mut out = Vec::new();
            for (p, r) in pts.iter().zip(repeats.iter().cycle()) {
                for _ in 0..=*r {
                    out.push(*p);
                }
            }
            out
        });
    (
        prop_oneof![general, nearly_straight, repeated],
        any::<bool>(),
    )
}

fn rotation_is_proper(m: DMat3) -> bool {
    let e = m.transpose() * m - DMat3::IDENTITY;
    let err = e.to_cols_array().iter().fold(0.0f64, |a, b| a.max(b.abs()));
    err < 1e-9 && (m.determinant() - 1.0).abs() < 1e-9
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn every_method_gives_proper_frames_with_the_nose_on_the_tangent((points, closed) in control_points()) {
        let curve = UniformCubicBSpline::new(points, closed).unwrap();
        let path = Path::new(curve);
        let mut us = path.curve().uniform_params(8);
        us.extend(path.equal_arc_params(17));
        us.sort_by(f64::total_cmp);
        for method in Method::ALL {
            let mut o = Orienter::new(&path, method, &FrameOptions::default());
            for &u in &us {
                let or = o.orient(u);
                prop_assert!(or.rotation.is_finite(), "{method} at {u}");
                prop_assert!((or.rotation.length() - 1.0).abs() < 1e-12);
                let m = DMat3::from_quat(or.rotation);
                prop_assert!(rotation_is_proper(m), "{method} at {u}: {m}");
                prop_assert!(rotation_is_proper(or.frame.matrix()), "{method} frame at {u}");
                // the frame and the rotation agree
                prop_assert!(angle_between(m.z_axis, or.frame.forward) < 1e-9);
                prop_assert!(angle_between(m.y_axis, or.frame.up) < 1e-9);
                if let Some(t) = path.curve().unit_tangent(u) {
                    let nose = or.rotation * DVec3::Z;
                    prop_assert!(angle_between(nose, t) < 1e-9, "{method} at {u}: nose {nose} tangent {t}");
                }
            }
        }
    }

    #[test]
    fn segments_join_c2((points, closed) in control_points()) {
        let curve = UniformCubicBSpline::new(points, closed).unwrap();
        let scale = curve.control_points().iter().fold(1.0f64, |a, p| a.max(p.abs().max_element()));
        let n = curve.segment_count();
        let joins = if closed { n } else { n - 1 };
        for i in 1..=joins {
            let a = curve.eval_segment(i, 1.0);
            let b = if i == n { curve.eval_segment(1, 0.0) } else { curve.eval_segment(i + 1, 0.0) };
            prop_assert!((a.position - b.position).abs().max_element() <= 1e-12 * scale);
            prop_assert!((a.d1 - b.d1).abs().max_element() <= 1e-12 * scale);
            prop_assert!((a.d2 - b.d2).abs().max_element() <= 1e-12 * scale);
        }
    }

    #[test]
    fn equal_arc_length_spacing((points, closed) in control_points(), count in 2usize..60) {
        let path = Path::new(UniformCubicBSpline::new(points, closed).unwrap());
        let us = path.equal_arc_params(count);
        prop_assert_eq!(us.len(), count);
        let len = path.length();
        let step = len / (count - 1) as f64;
        for (i, &u) in us.iter().enumerate() {
            prop_assert!((path.length_at(u) - step * i as f64).abs() <= 1e-9 * len.max(1e-300),
                "sample {} at u {}: s {} want {}", i, u, path.length_at(u), step * i as f64);
        }
        prop_assert!(us.windows(2).all(|w| w[0] <= w[1]));
    }

    #[test]
    fn rmf_does_not_depend_on_sampling_density((points, closed) in control_points()) {
        let path = Path::new(UniformCubicBSpline::new(points, closed).unwrap());
        let coarse = path.curve().uniform_params(2);
        let dense = path.curve().uniform_params(50);
        let options = FrameOptions::default();
        let a = Orienter::new(&path, Method::Rmf, &options).orient_all(&coarse);
        let b = Orienter::new(&path, Method::Rmf, &options).orient_all(&dense);
        for (i, o) in a.iter().enumerate() {
            let d = b[i * 25];
            prop_assert!(angle_between(o.frame.up, d.frame.up) < 1e-12, "at u {}", coarse[i]);
        }
        if closed {
            prop_assert!(angle_between(a[0].frame.up, a[a.len() - 1].frame.up) < 1e-9, "loop closes");
        }
    }
}

#[test]
fn a_single_repeated_point_stays_finite() {
    let path = Path::new(UniformCubicBSpline::new(vec![DVec3::splat(3.0); 6], false).unwrap());
    for method in Method::ALL {
        let mut o = Orienter::new(&path, method, &FrameOptions::default());
        for u in path.curve().uniform_params(4) {
            let or = o.orient(u);
            assert!(or.rotation.is_finite() && or.fallback, "{method}");
        }
    }
}

#[test]
fn extreme_coordinates_stay_finite() {
    for scale in [1e-300, 1e-150, 1e-8, 1e8, 1e148] {
        let pts: Vec<DVec3> = pathfollow_core::builtin::spiral_points()
            .iter()
            .map(|p| *p * scale)
            .collect();
        let path = Path::new(UniformCubicBSpline::new(pts, false).unwrap());
        let reference = Path::new(pathfollow_core::builtin::spiral());
        assert!(
            ((path.length() / scale) / reference.length() - 1.0).abs() < 1e-12,
            "{scale}"
        );
        for method in Method::ALL {
            let mut options = FrameOptions::default();
            options.bank.gravity = 9.81 * scale;
            let mut a = Orienter::new(&path, method, &options);
            let mut b = Orienter::new(&reference, method, &FrameOptions::default());
            for u in path.curve().uniform_params(5) {
                let (x, y) = (a.orient(u), b.orient(u));
                assert!(x.rotation.is_finite(), "{method} at scale {scale}");
                // frames do not depend on the units
                assert!(
                    x.rotation.abs_diff_eq(y.rotation, 1e-9),
                    "{method} at scale {scale}, u {u}"
                );
            }
        }
    }
}
