//! Any bytes as a control-point file: parsing, building the curve and orienting along it
//! with every method must never panic, and what comes out is finite.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pathfollow_core::frames::{FrameOptions, Method, Orienter};
use pathfollow_core::Path;
use pathfollow_io::ControlPoints;

fuzz_target!(|data: &[u8]| {
    if data.len() > 2048 {
        return;
    }
    let Ok(points) = ControlPoints::parse_bytes(data.to_vec(), "fuzz.txt") else {
        return;
    };
    let closed = data.first().is_some_and(|b| b & 1 == 1);
    let _ = points.repeated(closed);
    let Ok(curve) = points.to_curve(closed) else {
        return;
    };
    if curve.segment_count() > 64 {
        return;
    }
    let path = Path::new(curve);
    assert!(path.length().is_finite());
    let us = path.curve().uniform_params(3);
    for method in Method::ALL {
        let o = Orienter::new(&path, method, &FrameOptions::default());
        for &u in &us {
            let r = o.at(u);
            assert!(r.rotation.is_finite(), "{method} at {u}");
        }
    }
    for u in path.equal_arc_params(5) {
        assert!(u.is_finite());
    }
});
