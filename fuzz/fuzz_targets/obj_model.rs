//! Any bytes as an OBJ model, an STL model and a glTF (or GLB) model: loading must never
//! panic; a loaded model's indices name existing vertices and every normal is finite.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pathfollow_io::Model;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let check = |m: Model| {
        assert!(m.mesh.indices.iter().all(|&i| (i as usize) < m.mesh.positions.len()));
        assert!(m.mesh.normals.iter().all(|n| n.is_finite()));
        assert_eq!(m.mesh.positions.len(), m.mesh.normals.len());
    };
    if let Ok(m) = Model::parse_obj(&text, "fuzz.obj", &pathfollow_io::model::no_files) {
        check(m);
    }
    if let Ok(m) = Model::parse_stl_bytes(data, "fuzz.stl") {
        assert!(m.mesh.positions.iter().all(|p| p.is_finite()));
        check(m);
    }
    if let Ok(m) = Model::parse_gltf_bytes(data, "fuzz.glb", &|uri| Err(format!("no {uri}"))) {
        assert!(m.mesh.positions.iter().all(|p| p.is_finite()));
        check(m);
    }
});
