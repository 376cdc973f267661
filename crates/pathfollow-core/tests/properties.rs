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
            let o = Orienter::new(&path, method, &FrameOptions::default());
            for &u in &us {
                let or = o.at(u);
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
        let orient_all = |us: &[f64]| {
            let o = Orienter::new(&path, Method::Rmf, &options);
            us.iter().map(|&u| o.at(u)).collect::<Vec<_>>()
        };
        let (a, b) = (orient_all(&coarse), orient_all(&dense));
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
        let o = Orienter::new(&path, method, &FrameOptions::default());
        for u in path.curve().uniform_params(4) {
            let or = o.at(u);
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
            let a = Orienter::new(&path, method, &options);
            let b = Orienter::new(&reference, method, &FrameOptions::default());
            for u in path.curve().uniform_params(5) {
                let (x, y) = (a.at(u), b.at(u));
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

/// Control points of a vertical loop in the `x y` plane entered and left along `+X`, with
/// straight pieces before and after (four collinear points each): world-up goes over the
/// top, frenet has straight stretches and inflections.
fn vertical_loop() -> impl Strategy<Value = (Vec<DVec3>, bool)> {
    (1.0..20.0f64, 0.0..0.5f64, point(100.0)).prop_map(|(r, lean, origin)| {
        let mut pts: Vec<DVec3> = (0..4)
            .map(|i| origin + DVec3::new(-r * (4 - i) as f64, -r, 0.0))
            .collect();
        for k in 0..10 {
            let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * k as f64 / 9.0;
            pts.push(origin + DVec3::new(r * a.cos(), r * a.sin(), lean * r * k as f64 / 9.0));
        }
        pts.extend((1..5).map(|i| origin + DVec3::new(r * i as f64, -r, lean * r)));
        (pts, false)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// One frame at every u: walked forwards, backwards, in a random order or asked once,
    /// every method gives the same orientation, bit for bit, with a tilt or without.
    #[test]
    fn the_frame_at_u_does_not_depend_on_what_was_asked_before(
        (points, closed) in prop_oneof![control_points(), vertical_loop()],
        order in prop::collection::vec(any::<u32>(), 64),
        tilts in prop::option::of(prop::collection::vec(-720.0..720.0f64, 64)),
    ) {
        let n = points.len();
        let curve = UniformCubicBSpline::new(points, closed).unwrap();
        let path = match tilts {
            Some(tilts) => {
                let tilts = tilts.iter().cycle().take(n).copied().collect();
                Path::with_tilt(curve, tilts).unwrap()
            }
            None => Path::new(curve),
        };
        let mut us = path.curve().uniform_params(7);
        us.push(path.u_max() * 0.123_456);
        let options = FrameOptions::default();
        for method in Method::ALL {
            let walk = |us: &[f64]| {
                let o = Orienter::new(&path, method, &options);
                us.iter().map(|&u| (u.to_bits(), o.at(u).rotation)).collect::<Vec<_>>()
            };
            let mut forwards = walk(&us);
            forwards.sort_by_key(|(u, _)| *u);
            let mut reversed: Vec<f64> = us.clone();
            reversed.reverse();
            let mut backwards = walk(&reversed);
            backwards.sort_by_key(|(u, _)| *u);
            let mut shuffled = us.clone();
            for (i, k) in order.iter().enumerate() {
                let n = shuffled.len();
                shuffled.swap(i % n, *k as usize % n);
            }
            let mut random = walk(&shuffled);
            random.sort_by_key(|(u, _)| *u);
            prop_assert_eq!(&forwards, &backwards, "{} backwards", method);
            prop_assert_eq!(&forwards, &random, "{} in a random order", method);
            for (u, q) in &forwards {
                let single = Orienter::new(&path, method, &options).at(f64::from_bits(*u)).rotation;
                prop_assert_eq!(*q, single, "{} asked once at {}", method, f64::from_bits(*u));
            }
            // the batch query, in order and shuffled, gives the same rotations
            let o = Orienter::new(&path, method, &options);
            for order in [&us, &shuffled] {
                let mut batch = Vec::new();
                o.rotations_into(order, &mut batch);
                let mut batch: Vec<_> = order.iter().map(|u| u.to_bits()).zip(batch).collect();
                batch.sort_by_key(|(u, _)| *u);
                prop_assert_eq!(&forwards, &batch, "{} in a batch", method);
            }
        }
    }
}

/// On a loop that goes over the top (leaning a little), world-up comes over inverted, asked
/// once or walked, and nearby u have quaternions of the same sign.
#[test]
fn world_up_over_the_top_of_a_loop_is_the_same_asked_once_or_walked() {
    let mut pts: Vec<DVec3> = (0..4)
        .map(|i| DVec3::new(-4.0 + i as f64, -1.0, 0.0))
        .collect();
    for k in 0..10 {
        let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * k as f64 / 9.0;
        pts.push(DVec3::new(a.cos(), a.sin(), 0.001 * k as f64));
    }
    pts.extend((1..5).map(|i| DVec3::new(i as f64, -1.0, 0.01)));
    let path = Path::new(UniformCubicBSpline::new(pts, false).unwrap());
    let options = FrameOptions::default();
    let walked = Orienter::new(&path, Method::WorldUp, &options);
    let us = path.curve().uniform_params(50);
    let along: Vec<_> = us.iter().map(|&u| walked.at(u)).collect();
    // over the top the model is upside down: up points down
    let top = us
        .iter()
        .zip(&along)
        .max_by(|a, b| path.position(*a.0).y.total_cmp(&path.position(*b.0).y))
        .unwrap();
    assert!(
        top.1.frame.up.y < -0.5,
        "inverted over the top: {:?}",
        top.1.frame.up
    );
    let jump = Orienter::new(&path, Method::WorldUp, &options);
    for (u, o) in us.iter().zip(&along) {
        assert_eq!(jump.at(*u).rotation, o.rotation, "at {u}");
    }
    for w in along.windows(2) {
        assert!(w[0].rotation.dot(w[1].rotation) > 0.0);
    }
}
