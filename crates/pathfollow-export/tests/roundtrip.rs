//! Export, read the file back with the `gltf` crate, and check the animation against the
//! engine at every key time.

use glam::{DQuat, DVec3};
use pathfollow_core::axes::{ModelAxes, SignedAxis};
use pathfollow_core::frames::{FrameOptions, Method, Orienter};
use pathfollow_core::track::{Timing, key_times, params_at_times};
use pathfollow_core::{Path, UniformCubicBSpline, builtin};
use pathfollow_export::{Container, ExportOptions, export};
use pathfollow_io::Model;

struct ReadBack {
    doc: gltf::Document,
    buffers: Vec<gltf::buffer::Data>,
}

fn read(bytes: &[u8]) -> ReadBack {
    let (doc, buffers, _) = gltf::import_slice(bytes).expect("a valid glTF file");
    ReadBack { doc, buffers }
}

/// Checks every clip of the file against the engine, computed here independently.
fn check_against_engine(path: &Path, file: &ReadBack, options: &ExportOptions) {
    let times = key_times(options.duration, options.fps);
    let us = params_at_times(path, options.timing, &times, options.duration);
    let animations: Vec<_> = file.doc.animations().collect();
    assert_eq!(animations.len(), options.methods.len());
    let to_canonical = options.axes.to_canonical();
    for (animation, &method) in animations.iter().zip(&options.methods) {
        assert_eq!(animation.name(), Some(method.name()));
        let orienter = Orienter::new(path, method, &options.frames);
        let mut translations = None;
        let mut rotations = None;
        let mut inputs = None;
        for channel in animation.channels() {
            assert_eq!(channel.target().node().name(), Some("object"));
            assert_eq!(
                channel.sampler().interpolation(),
                gltf::animation::Interpolation::Linear
            );
            let reader = channel.reader(|b| Some(&file.buffers[b.index()]));
            inputs = Some(reader.read_inputs().unwrap().collect::<Vec<f32>>());
            match reader.read_outputs().unwrap() {
                gltf::animation::util::ReadOutputs::Translations(t) => {
                    translations = Some(t.collect::<Vec<_>>())
                }
                gltf::animation::util::ReadOutputs::Rotations(r) => {
                    rotations = Some(r.into_f32().collect::<Vec<_>>())
                }
                _ => panic!("only translation and rotation channels"),
            }
        }
        let (inputs, translations, rotations) =
            (inputs.unwrap(), translations.unwrap(), rotations.unwrap());
        assert_eq!(inputs.len(), times.len());
        assert!(
            inputs.windows(2).all(|w| w[0] < w[1]),
            "key times strictly increasing"
        );
        for (k, &u) in us.iter().enumerate() {
            assert!((inputs[k] as f64 - times[k]).abs() < 1e-6);
            let want_p = path.position(u);
            let got_p = DVec3::from_array(translations[k].map(f64::from));
            assert!(
                (got_p - want_p).length() <= 1e-6 * want_p.length().max(1.0),
                "{method} key {k}: {got_p} vs {want_p}"
            );
            let want_q = orienter.at(u).rotation * to_canonical;
            let [x, y, z, w] = rotations[k].map(f64::from);
            let got_q = DQuat::from_xyzw(x, y, z, w);
            let angle = pathfollow_core::numerics::rotation_angle_between(got_q, want_q);
            assert!(angle < 1e-6, "{method} key {k}: {angle} rad off");
            if k > 0 {
                let [px, py, pz, pw] = rotations[k - 1].map(f64::from);
                assert!(
                    DQuat::from_xyzw(px, py, pz, pw).dot(got_q) >= 0.0,
                    "same hemisphere"
                );
            }
        }
    }
}

fn options(methods: Vec<Method>) -> ExportOptions {
    ExportOptions {
        methods,
        duration: 4.0,
        fps: 12.5,
        ..ExportOptions::default()
    }
}

#[test]
fn glb_with_every_method_matches_the_engine() {
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh.centred_and_scaled(3.0);
    for timing in [Timing::Param, Timing::Speed] {
        let mut o = options(Method::ALL.to_vec());
        o.timing = timing;
        o.with_path = true;
        let mut bytes = Vec::new();
        export(&path, &model, &o, Container::Glb, &mut bytes).unwrap();
        assert_eq!(&bytes[..4], b"glTF");
        let file = read(&bytes);
        check_against_engine(&path, &file, &o);
        // the methods' animations share their key times and translations: each method
        // adds only an accessor of rotations
        let accessors = |property| {
            let mut used: Vec<(usize, usize)> = file
                .doc
                .animations()
                .flat_map(|a| a.channels().collect::<Vec<_>>())
                .filter(|c| c.target().property() == property)
                .map(|c| (c.sampler().input().index(), c.sampler().output().index()))
                .collect();
            used.sort_unstable();
            used.dedup();
            used
        };
        assert_eq!(accessors(gltf::animation::Property::Translation).len(), 1);
        let rotations = accessors(gltf::animation::Property::Rotation);
        assert_eq!(rotations.len(), Method::ALL.len());
        assert!(rotations.iter().all(|r| r.0 == rotations[0].0));
        assert_eq!(file.doc.accessors().count(), 2 + Method::ALL.len() + 3 + 2);
        // the model hangs under the animated node, with the mesh as given
        let object = file
            .doc
            .nodes()
            .find(|n| n.name() == Some("object"))
            .unwrap();
        let child = object.children().next().unwrap();
        assert_eq!(child.name(), Some("model"));
        let (t, r, s) = child.transform().decomposed();
        assert_eq!(
            (t, r, s),
            ([0.0; 3], [0.0, 0.0, 0.0, 1.0], [1.0; 3]),
            "no transform of its own"
        );
        let primitive = child.mesh().unwrap().primitives().next().unwrap();
        let reader = primitive.reader(|b| Some(&file.buffers[b.index()]));
        assert_eq!(
            reader.read_positions().unwrap().count(),
            model.positions.len()
        );
        assert_eq!(
            reader.read_indices().unwrap().into_u32().count(),
            model.indices.len()
        );
        // with_path: a line strip and lines
        let path_node = file.doc.nodes().find(|n| n.name() == Some("path")).unwrap();
        let modes: Vec<_> = path_node
            .mesh()
            .unwrap()
            .primitives()
            .map(|p| p.mode())
            .collect();
        assert_eq!(
            modes,
            vec![gltf::mesh::Mode::LineStrip, gltf::mesh::Mode::Lines]
        );
    }
}

#[test]
fn gltf_with_embedded_buffer_closed_path_and_model_axes() {
    let pts = (0..7)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 7.0;
            DVec3::new(30.0 * a.cos(), 4.0 * (2.0 * a).sin(), 30.0 * a.sin())
        })
        .collect();
    let path = Path::new(UniformCubicBSpline::new(pts, true).unwrap());
    let model = Model::builtin_plane().mesh.centred_and_scaled(5.0);
    let mut o = options(vec![Method::Banked, Method::Frenet]);
    o.axes = ModelAxes::new(SignedAxis::PosX, SignedAxis::PosZ).unwrap();
    o.frames = FrameOptions::default();
    let mut bytes = Vec::new();
    export(&path, &model, &o, Container::Gltf, &mut bytes).unwrap();
    let text = std::str::from_utf8(&bytes).unwrap();
    assert!(text.contains("data:application/octet-stream;base64,"));
    check_against_engine(&path, &read(&bytes), &o);
}

#[test]
fn a_tilted_path_exports_the_tilted_rotations() {
    let curve = builtin::spiral();
    let tilts: Vec<f64> = (0..curve.control_points().len())
        .map(|i| 25.0 * i as f64 - 90.0)
        .collect();
    let path = Path::with_tilt(curve.clone(), tilts).unwrap();
    let level = Path::new(curve);
    let model = Model::builtin_plane().mesh.centred_and_scaled(3.0);
    let o = options(Method::ALL.to_vec());
    let mut bytes = Vec::new();
    export(&path, &model, &o, Container::Glb, &mut bytes).unwrap();
    let file = read(&bytes);
    check_against_engine(&path, &file, &o);
    // and, independently of the orienter's own tilting, each key is the level frame turned
    // right-handed about its nose by the blended tilt
    let times = key_times(o.duration, o.fps);
    let us = params_at_times(&path, o.timing, &times, o.duration);
    for (animation, &method) in file.doc.animations().zip(&o.methods) {
        let flat = Orienter::new(&level, method, &o.frames);
        let channel = animation
            .channels()
            .find(|c| c.target().property() == gltf::animation::Property::Rotation)
            .unwrap();
        let reader = channel.reader(|b| Some(&file.buffers[b.index()]));
        let gltf::animation::util::ReadOutputs::Rotations(r) = reader.read_outputs().unwrap()
        else {
            panic!("rotations")
        };
        for (q, &u) in r.into_f32().zip(&us) {
            let [x, y, z, w] = q.map(f64::from);
            let want = flat.at(u).rotation * DQuat::from_rotation_z(path.tilt_at(u));
            let angle = pathfollow_core::numerics::rotation_angle_between(
                DQuat::from_xyzw(x, y, z, w),
                want,
            );
            assert!(angle < 1e-6, "{method} u {u}: {angle} rad off");
        }
    }
}

#[test]
fn the_ribbon_is_a_mesh_of_two_single_sided_sides_across_the_frames() {
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh.centred_and_scaled(3.0);
    let mut o = options(vec![Method::Frenet]);
    o.with_path = true;
    o.ribbon_width = Some(1.0);
    let mut bytes = Vec::new();
    export(&path, &model, &o, Container::Glb, &mut bytes).unwrap();
    let file = read(&bytes);
    let mesh = file
        .doc
        .meshes()
        .find(|m| m.name() == Some("ribbon (frenet)"))
        .expect("the ribbon's mesh");
    let sides: Vec<_> = mesh.primitives().collect();
    assert_eq!(sides.len(), 2);
    let frenet = Orienter::new(&path, Method::Frenet, &o.frames);
    for (side, primitive) in sides.iter().enumerate() {
        let material = primitive.material();
        assert!(!material.double_sided());
        let reader = primitive.reader(|b| Some(&file.buffers[b.index()]));
        let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        let normals: Vec<[f32; 3]> = reader.read_normals().unwrap().collect();
        // two vertices a sample, a width apart across the frame at the nearest curve point
        for (pair, n) in positions.chunks(2).zip(normals.chunks(2)) {
            let (a, b) = (
                DVec3::from_array(pair[0].map(f64::from)),
                DVec3::from_array(pair[1].map(f64::from)),
            );
            assert!((a.distance(b) - 1.0).abs() < 1e-5);
            let normal = DVec3::from_array(n[0].map(f64::from));
            assert!((a - b).normalize().dot(normal).abs() < 1e-4);
        }
        // the up side's normals are the frames' up, the underside's the opposite
        let centre = (DVec3::from_array(positions[0].map(f64::from))
            + DVec3::from_array(positions[1].map(f64::from)))
            / 2.0;
        assert!(centre.distance(path.position(0.0)) < 1e-5);
        let up = frenet.at(0.0).frame.up;
        let n0 = DVec3::from_array(normals[0].map(f64::from));
        let sign = if side == 0 { 1.0 } else { -1.0 };
        assert!(n0.distance(up * sign) < 1e-5, "side {side}: {n0} vs {up}");
    }
}

#[test]
fn no_methods_is_an_error() {
    let path = Path::new(builtin::spiral());
    let o = options(vec![]);
    assert!(
        export(
            &path,
            &Model::builtin_plane().mesh,
            &o,
            Container::Glb,
            &mut Vec::new()
        )
        .is_err()
    );
}

/// pathfollow's own `.glb` comes back in as a model: the same triangles, placed by the
/// `object` node's rest pose (the first key) over the `model` node's mesh.
#[test]
fn an_exported_glb_reads_back_as_a_model() {
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh;
    let options = ExportOptions::default();
    let mut bytes = Vec::new();
    export(&path, &model, &options, Container::Glb, &mut bytes).unwrap();
    let back =
        Model::parse_gltf_bytes(&bytes, "spiral.glb", &|uri| Err(format!("no {uri}"))).unwrap();
    assert_eq!(back.mesh.triangle_count(), model.triangle_count());
    let rest = Orienter::new(&path, Method::Rmf, &options.frames)
        .at(0.0)
        .rotation;
    let at = path.position(0.0);
    for (read, original) in back.mesh.positions.iter().zip(&model.positions) {
        let expected = (rest * original.as_dvec3() + at).as_vec3();
        assert!(
            (*read - expected).length() < 1e-4,
            "{read} against {expected}"
        );
    }
    assert_eq!(back.mesh.indices, model.indices);
}

/// A model's colours go out and come back: one material a colour where each triangle has
/// one (an OBJ's materials), `COLOR_0` where they vary across a triangle; linear both ways.
#[test]
fn an_exported_model_keeps_its_colours() {
    let path = Path::new(builtin::spiral());
    let plane = Model::builtin_plane().mesh;
    let triangles = plane.triangle_count();
    let read_back = |model: &pathfollow_core::mesh::Mesh| {
        let mut bytes = Vec::new();
        export(
            &path,
            model,
            &ExportOptions::default(),
            Container::Glb,
            &mut bytes,
        )
        .unwrap();
        let doc = gltf::Gltf::from_slice(&bytes).unwrap();
        let back = Model::parse_gltf_bytes(&bytes, "c.glb", &|uri| Err(format!("no {uri}")))
            .unwrap()
            .mesh;
        (
            doc.materials().count(),
            doc.meshes().next().unwrap().primitives().count(),
            back,
        )
    };
    // faces of the first half red, the rest a blue of linear 0.25
    let (red, blue) = (
        glam::Vec4::new(1.0, 0.0, 0.0, 1.0),
        glam::Vec4::new(0.0, 0.0, 0.25, 1.0),
    );
    // own vertices for each triangle, so that each may have its colour
    let mut split = pathfollow_core::mesh::Mesh::default();
    for (t, tri) in plane.indices.chunks_exact(3).enumerate() {
        for &i in tri {
            split.indices.push(split.positions.len() as u32);
            split.positions.push(plane.positions[i as usize]);
            split.normals.push(plane.normals[i as usize]);
            split
                .colors
                .push(if t < triangles / 2 { red } else { blue });
        }
    }
    let (materials, primitives, back) = read_back(&split);
    assert_eq!((materials, primitives), (2, 2), "a material a colour");
    assert_eq!(back.triangle_count(), triangles);
    let count = |c| {
        back.indices
            .chunks_exact(3)
            .filter(|t| t.iter().all(|&i| back.colors[i as usize] == c))
            .count()
    };
    assert_eq!(
        (count(red), count(blue)),
        (triangles / 2, triangles - triangles / 2)
    );
    // a colour that varies along the model: COLOR_0
    let (lo, hi) = plane.bounding_box();
    let mut graded = plane.clone();
    graded.colors = plane
        .positions
        .iter()
        .map(|p| {
            let t = (p.z - lo.z) / (hi.z - lo.z);
            glam::Vec4::new(t, 0.5, 1.0 - t, 1.0)
        })
        .collect();
    let (materials, primitives, back) = read_back(&graded);
    assert_eq!(
        (materials, primitives),
        (1, 1),
        "COLOR_0 in one white material"
    );
    assert_eq!(back.colors, graded.colors);
    // a model of one colour goes out in the export's grey material, and comes back in it
    let (materials, _, back) = read_back(&plane);
    assert_eq!(materials, 1);
    let grey = glam::Vec4::new(0.78, 0.80, 0.84, 1.0);
    assert!(
        back.colors
            .iter()
            .all(|&c| (c - grey).abs().max_element() < 1e-6)
    );
}

/// A `.glb` damaged anywhere (bytes changed, cut short) is bad input or a model, never a
/// panic.
#[test]
fn a_damaged_glb_never_panics() {
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh;
    let mut bytes = Vec::new();
    export(
        &path,
        &model,
        &ExportOptions::default(),
        Container::Glb,
        &mut bytes,
    )
    .unwrap();
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for round in 0..3000 {
        let mut damaged = bytes.clone();
        if round % 10 == 0 {
            damaged.truncate((next() as usize) % bytes.len());
        } else {
            for _ in 0..1 + round % 4 {
                let at = (next() as usize) % damaged.len();
                damaged[at] = next() as u8;
            }
        }
        let result = std::panic::catch_unwind(|| {
            let _ =
                Model::parse_gltf_bytes(&damaged, "damaged.glb", &|uri| Err(format!("no {uri}")));
        });
        assert!(result.is_ok(), "round {round} panicked");
    }
}
