//! Models written by independent writers read as their writer made them: Blender 4.2
//! (`scripts/blender_fixtures.py`: a mesh under a rotated, mirrored parent, two coloured
//! materials; as `.glb`, `.gltf` with its `.bin`, and OBJ with its `.mtl`) and gltfpack
//! (quantized with `KHR_mesh_quantization`; meshopt-compressed, which is refused by name).
//! Blender's own triangle count, world-space bounding box and colours are the expected
//! values (`tests/data/writers/blender.json`).

use std::path::{Path, PathBuf};

use glam::{Vec3, Vec4};
use pathfollow_io::Model;
use pathfollow_io::scene::{NamedBytes, load_model};

fn writers() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/writers")
}

/// What Blender said of the scene it wrote.
struct Expected {
    triangles: usize,
    red_triangles: usize,
    lo: Vec3,
    hi: Vec3,
    red: Vec4,
    blue: Vec4,
}

fn expected() -> Expected {
    let text = std::fs::read_to_string(writers().join("blender.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let vec3 = |v: &serde_json::Value| {
        Vec3::new(
            v[0].as_f64().unwrap() as f32,
            v[1].as_f64().unwrap() as f32,
            v[2].as_f64().unwrap() as f32,
        )
    };
    Expected {
        triangles: v["triangles"].as_u64().unwrap() as usize,
        red_triangles: v["red_triangles"].as_u64().unwrap() as usize,
        lo: vec3(&v["bounding_box"][0]),
        hi: vec3(&v["bounding_box"][1]),
        red: vec3(&v["red_linear"]).extend(1.0),
        blue: vec3(&v["blue_linear"]).extend(1.0),
    }
}

/// The model of `name`, loaded as every front end loads it (its files beside it).
fn load(name: &str) -> Result<Model, String> {
    let file = NamedBytes::read_file(&writers().join(name)).unwrap();
    load_model(Some(&file), &[]).map_err(|e| e.to_string())
}

/// The triangle count, the bounding box (within `tolerance`), the colours of the two
/// materials, and triangles wound outwards (the mirror undone).
fn assert_as_blender_wrote_it(name: &str, tolerance: f32) {
    let e = expected();
    let m = load(name).unwrap_or_else(|err| panic!("{err}"));
    assert!(m.notes.is_empty(), "{name}: {:?}", m.notes);
    let mesh = &m.mesh;
    assert_eq!(mesh.triangle_count(), e.triangles, "{name}: triangles");
    let (lo, hi) = mesh.bounding_box();
    assert!(
        (lo - e.lo).abs().max_element() < tolerance && (hi - e.hi).abs().max_element() < tolerance,
        "{name}: box {lo} {hi}, Blender's {} {}",
        e.lo,
        e.hi
    );
    let centre = 0.5 * (lo + hi);
    let (mut red, mut blue, mut outward) = (0, 0, 0);
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.positions[i as usize]);
        if (b - a).cross(c - a).dot((a + b + c) / 3.0 - centre) > 0.0 {
            outward += 1;
        }
        let colours = [t[0], t[1], t[2]].map(|i| mesh.colors[i as usize]);
        let near = |x: Vec4, y: Vec4| (x - y).abs().max_element() < 1e-6;
        if colours.iter().all(|&c| near(c, e.red)) {
            red += 1;
        } else if colours.iter().all(|&c| near(c, e.blue)) {
            blue += 1;
        }
    }
    assert_eq!(
        (red, blue),
        (e.red_triangles, e.triangles - e.red_triangles),
        "{name}: the materials' colours"
    );
    assert_eq!(
        outward, e.triangles,
        "{name}: every triangle wound outwards"
    );
}

#[test]
fn blenders_glb_reads_as_blender_wrote_it() {
    assert_as_blender_wrote_it("blender.glb", 1e-5);
}

#[test]
fn blenders_gltf_with_its_bin_beside_it_reads_as_blender_wrote_it() {
    assert_as_blender_wrote_it("blender-separate.gltf", 1e-5);
}

#[test]
fn blenders_obj_with_its_mtl_reads_as_blender_wrote_it() {
    assert_as_blender_wrote_it("blender.obj", 1e-5);
}

/// gltfpack's default output: positions and normals as integers (`KHR_mesh_quantization`),
/// the dequantization in the node's transform; within its quantization step.
#[test]
fn gltfpacks_quantized_glb_reads_within_its_quantization() {
    assert_as_blender_wrote_it("gltfpack-quantized.glb", 2e-4);
}

#[test]
fn a_meshopt_compressed_glb_is_refused_by_name() {
    let err = load("gltfpack-meshopt.glb").unwrap_err();
    assert!(
        err.contains(
            "gltfpack-meshopt.glb: the file requires the extension EXT_meshopt_compression"
        ) && err.contains("re-export without meshopt compression"),
        "{err}"
    );
}

/// The `.gltf` given with its `.bin` by name (as the page gets dropped files) reads alone;
/// without the `.bin` at hand it names the file it needs.
#[test]
fn a_gltf_takes_its_bin_from_the_files_at_hand() {
    let gltf = std::fs::read(writers().join("blender-separate.gltf")).unwrap();
    let bin = std::fs::read(writers().join("blender-separate.bin")).unwrap();
    // named without the folder, so that nothing beside it can be read from disk
    let model = NamedBytes {
        name: "dropped/blender-separate.gltf".into(),
        bytes: gltf,
    };
    let at_hand = [NamedBytes {
        name: "blender-separate.bin".into(),
        bytes: bin,
    }];
    let m = load_model(Some(&model), &at_hand).unwrap();
    assert_eq!(m.mesh.triangle_count(), expected().triangles);
    let err = load_model(Some(&model), &[]).unwrap_err().to_string();
    assert!(err.contains("blender-separate.bin"), "{err}");
}

/// glTF's URIs are percent-encoded: a buffer `my%20model.bin` is the file `my model.bin`
/// beside the model, and `%2e%2e/` (`../`) still may not leave the model's folder.
#[test]
fn a_gltf_buffer_address_is_percent_decoded() {
    let dir = tempfile::tempdir().unwrap();
    let inner = dir.path().join("inner");
    std::fs::create_dir(&inner).unwrap();
    let gltf = std::fs::read_to_string(writers().join("blender-separate.gltf")).unwrap();
    let bin = std::fs::read(writers().join("blender-separate.bin")).unwrap();
    let with_uri = |uri: &str| {
        gltf.replace(
            r#""uri":"blender-separate.bin""#,
            &format!(r#""uri":"{uri}""#),
        )
    };
    std::fs::write(inner.join("my model.bin"), &bin).unwrap();
    std::fs::write(dir.path().join("outside.bin"), &bin).unwrap();
    let load_from = |text: String| {
        let file = inner.join("model.gltf");
        std::fs::write(&file, text).unwrap();
        let model = NamedBytes::read_file(&file).unwrap();
        load_model(Some(&model), &[]).map_err(|e| e.to_string())
    };
    let m = load_from(with_uri("my%20model.bin")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.mesh.triangle_count(), expected().triangles);
    let err = load_from(with_uri("%2e%2e/outside.bin")).unwrap_err();
    assert!(err.contains("not outside its folder"), "{err}");
    assert!(!err.contains('\n'), "one line: {err}");
}
