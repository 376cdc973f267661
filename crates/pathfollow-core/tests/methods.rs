//! What each orientation method promises, checked on paths where the answer is known.

use glam::DVec3;
use pathfollow_core::frames::{FrameOptions, Method, Orienter};
use pathfollow_core::numerics::angle_between_vectors as angle_between;
use pathfollow_core::numerics::rotation_angle_between as rotation_angle;
use pathfollow_core::{Path, UniformCubicBSpline, builtin};

fn path(points: &[[f64; 3]], closed: bool) -> Path {
    let pts = points.iter().map(|&p| DVec3::from_array(p)).collect();
    Path::new(UniformCubicBSpline::new(pts, closed).unwrap())
}

/// Control points on a circle of radius `r` about the origin in the plane normal to
/// `normal`-ish (`XZ` plane here), counter-clockwise seen from +Y when `ccw`.
fn circle(n: usize, r: f64, ccw: bool) -> Vec<[f64; 3]> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64 * if ccw { 1.0 } else { -1.0 };
            [r * a.cos(), 0.0, -r * a.sin()]
        })
        .collect()
}

#[test]
fn frenet_up_is_the_binormal() {
    let p = Path::new(builtin::spiral());
    let f = Orienter::new(&p, Method::Frenet, &FrameOptions::default());
    // worked by hand at u = 1.5: p' = (0, -7.5, 5), p'' = (-10, 0, 0),
    // p' x p'' = (0, -50, -75)
    let o = f.at(1.5);
    assert!(
        o.frame
            .up
            .abs_diff_eq(DVec3::new(0.0, -50.0, -75.0).normalize(), 1e-12)
    );
    assert!(
        o.frame
            .forward
            .abs_diff_eq(DVec3::new(0.0, -7.5, 5.0).normalize(), 1e-12)
    );
    assert!(!o.fallback);
}

#[test]
fn frenet_carries_its_up_over_straight_pieces() {
    // bend, straight (four collinear points), bend
    let p = path(
        &[
            [0.0, 0.0, -3.0],
            [0.0, 2.0, -1.0],
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, 2.0],
            [0.0, 0.0, 3.0],
            [1.0, 1.0, 5.0],
        ],
        false,
    );
    let f = Orienter::new(&p, Method::Frenet, &FrameOptions::default());
    let os: Vec<_> = p
        .curve()
        .uniform_params(20)
        .iter()
        .map(|&u| f.at(u))
        .collect();
    assert!(
        os.iter().any(|o| o.fallback),
        "the straight piece has no binormal"
    );
    for (a, b) in os.iter().zip(&os[1..]) {
        assert!(a.rotation.is_finite());
        if a.fallback && b.fallback {
            // carried over: no roll while there is no binormal
            assert!(angle_between(a.frame.up, b.frame.up) < 1e-9);
        }
    }
}

#[test]
fn world_up_keeps_up_as_high_as_possible() {
    let p = Path::new(builtin::spiral());
    let w = Orienter::new(&p, Method::WorldUp, &FrameOptions::default());
    for u in p.curve().uniform_params(10) {
        let o = w.at(u);
        let t = o.frame.forward;
        let want = (DVec3::Y - t * t.dot(DVec3::Y)).normalize();
        assert!(o.frame.up.abs_diff_eq(want, 1e-12), "u {u}");
    }
}

#[test]
fn world_up_flies_a_loop_without_flipping() {
    // a vertical loop in the YZ plane, flown forward along +Z at the bottom
    let pts: Vec<[f64; 3]> = (0..10)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 10.0;
            [0.0, 5.0 - 5.0 * a.cos(), 5.0 * a.sin()]
        })
        .collect();
    let p = path(&pts, true);
    let w = Orienter::new(&p, Method::WorldUp, &FrameOptions::default());
    let us = p.curve().uniform_params(40);
    let os: Vec<_> = us.iter().map(|&u| w.at(u)).collect();
    let largest_step = os
        .windows(2)
        .map(|w| rotation_angle(w[0].rotation, w[1].rotation))
        .fold(0.0, f64::max);
    assert!(
        largest_step.to_degrees() < 20.0,
        "largest step {}°",
        largest_step.to_degrees()
    );
    // at the top of the loop the object is upside down, as in a real loop
    let (i_top, _) = us
        .iter()
        .enumerate()
        .map(|(i, &u)| (i, p.position(u).y))
        .fold((0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
    assert!(
        os[i_top].frame.up.y < -0.9,
        "up at the top: {}",
        os[i_top].frame.up
    );
}

#[test]
fn banked_rolls_into_a_turn_by_the_coordinated_angle() {
    for ccw in [true, false] {
        let r = 50.0;
        let p = path(&circle(12, r, ccw), true);
        let mut options = FrameOptions::default();
        options.bank.speed = Some(20.0);
        options.bank.max_roll = 89f64.to_radians();
        options.bank.smoothing = 0.0;
        let b = Orienter::new(&p, Method::Banked, &options);
        let w = Orienter::new(&p, Method::WorldUp, &options);
        for u in p.curve().uniform_params(4) {
            let (ob, ow) = (b.at(u), w.at(u));
            // curvature of the actual curve at u
            let e = p.eval(u);
            let kappa = e.d1.cross(e.d2).length() / e.d1.length().powi(3);
            let want = (20.0f64 * 20.0 * kappa / 9.81).atan();
            let roll = angle_between(ow.frame.up, ob.frame.up);
            assert!(
                (roll - want).abs() < 0.02,
                "roll {} want {}",
                roll.to_degrees(),
                want.to_degrees()
            );
            // towards the centre of the turn (the origin)
            let to_centre = -p.position(u).normalize();
            assert!(
                ob.frame.up.dot(to_centre) > 0.0,
                "banks into the turn (ccw {ccw})"
            );
        }
    }
}

#[test]
fn banking_is_limited() {
    let p = path(&circle(8, 5.0, true), true);
    let mut options = FrameOptions::default();
    options.bank.speed = Some(100.0);
    options.bank.max_roll = 30f64.to_radians();
    let b = Orienter::new(&p, Method::Banked, &options);
    let w = Orienter::new(&p, Method::WorldUp, &options);
    for u in p.curve().uniform_params(4) {
        let roll = angle_between(w.at(u).frame.up, b.at(u).frame.up);
        assert!(roll <= 30f64.to_radians() + 1e-12);
        assert!(roll > 25f64.to_radians(), "a hard turn nears the limit");
    }
}

#[test]
fn rmf_minimizes_rotation() {
    // the RMF turns less in total than any other method on the spiral
    let p = Path::new(builtin::spiral());
    let us = p.curve().uniform_params(20);
    let total = |m: Method| {
        let o = Orienter::new(&p, m, &FrameOptions::default());
        let os: Vec<_> = us.iter().map(|&u| o.at(u)).collect();
        os.windows(2)
            .map(|w| rotation_angle(w[0].rotation, w[1].rotation))
            .sum::<f64>()
    };
    let rmf = total(Method::Rmf);
    for m in [
        Method::AxisAngle,
        Method::Frenet,
        Method::WorldUp,
        Method::Banked,
    ] {
        assert!(rmf < total(m), "{m}");
    }
}
