//! The whole path of a command, without a GPU: arbitrary control-point bytes and OBJ bytes
//! (the input split at the first NUL byte) go through what `sample`, `compare`, `export`
//! and a render's scene build do with them: parse, build the curve and its arc length,
//! orient with every method at per-segment, equal-arc and arc-step samples (every rotation
//! in every form), compare the methods and their interpolated keys, export glTF (binary
//! and JSON, with the path and every method, and with keys for a tolerance) and build the
//! scene at several u for one method and for all. Nothing may panic, and what comes out
//! is finite.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pathfollow_core::Path;
use pathfollow_core::compare::compare;
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method, Orienter};
use pathfollow_core::mesh::DEFAULT_MODEL_SIZE;
use pathfollow_core::forms::{EulerSequence, RotationForm};
use pathfollow_core::keys::compare_keys;
use pathfollow_export::keying::Tolerance;
use pathfollow_export::{Container, ExportOptions, export};
use pathfollow_io::{ControlPoints, Model};
use pathfollow_render::drawing::PathOptions;
use pathfollow_render::{SceneBuilder, SceneOptions};

fuzz_target!(|data: &[u8]| {
    if data.len() > 4096 {
        return;
    }
    let (points_bytes, obj_bytes) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], Some(&data[i + 1..])),
        None => (data, None),
    };
    let closed = data.last().is_some_and(|b| b & 1 == 1);
    let Ok(points) = ControlPoints::parse_bytes(points_bytes.to_vec(), "fuzz.txt") else {
        return;
    };
    let _ = points.repeated(closed);
    let Ok(curve) = points.to_curve(closed) else {
        return;
    };
    if curve.segment_count() > 32 {
        return;
    }
    let path = Path::new(curve);
    assert!(path.length().is_finite());
    // what the commands refuse before drawing or exporting (single precision)
    let drawable = pathfollow_core::mesh::fits_single_precision(&path);
    let model = match obj_bytes {
        Some(b) => match Model::parse_obj_bytes(b.to_vec(), "fuzz.obj", &pathfollow_io::model::no_files) {
            Ok(m) => m,
            Err(_) => return,
        },
        None => Model::builtin_plane(),
    };
    if model.mesh.triangle_count() > 2000 {
        return;
    }
    let mesh = model.mesh.sized_for_path(&path, DEFAULT_MODEL_SIZE);
    let options = FrameOptions::default();

    // sample: --per-segment, --count, --arc-step
    let curve = path.curve();
    let mut params = curve.uniform_params(3);
    params.extend(path.equal_arc_params(7));
    if path.length() > 0.0 {
        params.extend(path.arc_step_params(path.length() / 5.0));
    }
    // and every form of every rotation (sample --rotation)
    let forms = [RotationForm::AxisAngle, RotationForm::Matrix]
        .into_iter()
        .chain(EulerSequence::all().into_iter().map(RotationForm::Euler));
    let forms: Vec<RotationForm> = forms.collect();
    for method in Method::ALL {
        let o = Orienter::new(&path, method, &options);
        for &u in &params {
            let at = curve.locate(u);
            let p = curve.eval_segment(at.segment, at.t);
            assert!(p.position.is_finite() && p.d1.is_finite() && p.d2.is_finite());
            let q = o.at(u).rotation;
            assert!(q.is_finite(), "{method} at {u}");
            assert!(path.length_at(u).is_finite());
            for form in &forms {
                assert!(form.numbers(q).as_slice().iter().all(|v| v.is_finite()), "{form:?}");
            }
        }
    }

    // compare, and compare --keys
    let every = EveryMethod::new(&path, &options);
    let c = compare(&every, &curve.uniform_params(4), 90.0);
    for m in &c.methods {
        assert!(m.total_rotation_deg.is_finite() && m.max_twist_deg.is_finite());
    }
    let keys = compare_keys(&every, 3, EulerSequence::YAW_PITCH_ROLL);
    for m in &keys.methods {
        assert!(m.ways.iter().all(|w| w.max_deg.is_finite() && w.mean_deg.is_finite()));
    }

    if !drawable {
        return;
    }
    // export, both containers, every method, with the path
    for container in [Container::Glb, Container::Gltf] {
        let o = ExportOptions {
            methods: Method::ALL.to_vec(),
            duration: 1.0,
            fps: 8.0,
            with_path: true,
            ..ExportOptions::default()
        };
        let mut bytes = Vec::new();
        export(&path, &mesh, &o, container, &mut bytes).expect("a valid path and mesh export");
        assert!(!bytes.is_empty());
    }
    // export --tolerance-deg, LINEAR and CUBICSPLINE
    for cubic in [false, true] {
        let o = ExportOptions {
            methods: Method::ALL.to_vec(),
            duration: 1.0,
            fps: 8.0,
            tolerance: Some(Tolerance {
                angle_deg: 0.5,
                length: None,
                cubic,
            }),
            ..ExportOptions::default()
        };
        let mut bytes = Vec::new();
        let counts = export(&path, &mesh, &o, Container::Glb, &mut bytes)
            .expect("a valid path and mesh export with a tolerance");
        assert!(counts.iter().all(|c| c.keys >= 2 || c.uniform < 2));
    }

    // a render's scene, one method and compare mode
    let mesh = std::sync::Arc::new(mesh);
    for (methods, thin) in [(vec![Method::Rmf], true), (Method::ALL.to_vec(), false)] {
        let scene_options = SceneOptions {
            methods,
            path: PathOptions {
                thin,
                ..PathOptions::default()
            },
            ..SceneOptions::default()
        };
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        let prepared = pathfollow_render::Prepared {
            methods: &methods,
            along: None,
        flips: &[],
    };
        let b = SceneBuilder::new(prepared, mesh.clone(), scene_options);
        let framing = b.default_camera(4.0 / 3.0);
        // the default view, and one from inside the path (parts behind the camera)
        let inside = pathfollow_render::Camera {
            eye: path.position(0.0),
            target: path.position(path.u_max()),
            ..framing
        };
        for camera in [framing, inside] {
            for u in [0.0, 0.5 * path.u_max(), path.u_max()] {
                let scene = b.scene_at(u, camera, (64, 48));
                let finite =
                    |l: &pathfollow_render::drawing::Line| l.a.is_finite() && l.b.is_finite();
                assert!(scene.lines.iter().all(finite));
                assert!(scene.static_lines.iter().all(finite));
                assert!(scene.meshes.iter().all(|m| m.transform.is_finite()));
            }
        }
    }
});
