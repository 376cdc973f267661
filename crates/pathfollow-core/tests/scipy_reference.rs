//! The curve and its arc length against SciPy's BSpline (fixture written by
//! `scripts/scipy_reference.py`; CI checks that the fixture still agrees with SciPy).

use glam::DVec3;
use pathfollow_core::{Path, UniformCubicBSpline};
use serde_json::Value;

fn v(x: &Value) -> DVec3 {
    let a: Vec<f64> = x
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_f64().unwrap())
        .collect();
    DVec3::new(a[0], a[1], a[2])
}

#[test]
fn positions_derivatives_and_lengths_match_scipy() {
    let text = include_str!("data/scipy_reference.json");
    let doc: Value = serde_json::from_str(text).unwrap();
    let cases = doc["cases"].as_array().unwrap();
    assert!(cases.len() >= 4);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let points: Vec<DVec3> = case["points"].as_array().unwrap().iter().map(v).collect();
        let closed = case["closed"].as_bool().unwrap();
        let curve = UniformCubicBSpline::new(points, closed).unwrap();
        assert_eq!(
            curve.segment_count() as u64,
            case["segments"].as_u64().unwrap(),
            "{name}"
        );
        for s in case["samples"].as_array().unwrap() {
            let segment = s["segment"].as_u64().unwrap() as usize;
            let t = s["t"].as_f64().unwrap();
            let p = curve.eval_segment(segment, t);
            for (got, key) in [(p.position, "p"), (p.d1, "d1"), (p.d2, "d2")] {
                let want = v(&s[key]);
                let err = (got - want).abs().max_element();
                assert!(
                    err <= 1e-12,
                    "{name} segment {segment} t {t} {key}: {got} vs {want}"
                );
            }
        }
        let path = Path::new(curve);
        let want = case["length"].as_f64().unwrap();
        assert!(
            (path.length() - want).abs() <= 1e-9 * want,
            "{name}: length {} vs SciPy {want}",
            path.length()
        );
        let mut cumulative = 0.0;
        for (i, l) in case["segment_lengths"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
        {
            cumulative += l.as_f64().unwrap();
            let got = path.length_at((i + 1) as f64);
            assert!(
                (got - cumulative).abs() <= 1e-9 * want,
                "{name}: s({}) = {got} vs {cumulative}",
                i + 1
            );
        }
    }
}
