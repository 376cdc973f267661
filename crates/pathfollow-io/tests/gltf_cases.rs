//! The glTF reader on small files made here, one case each: sparse accessors, quantized
//! attributes, colours, what is left out with a note, and bad input as one plain line that
//! names the place.

use base64::Engine as _;
use glam::{Vec3, Vec4};
use pathfollow_io::Model;
use pathfollow_io::model::no_files;

/// A `.gltf` of `bin` (a data URI) and these JSON members (mesh, accessors, views...).
fn gltf(members: &str, bin: &[u8]) -> Vec<u8> {
    let data = base64::engine::general_purpose::STANDARD.encode(bin);
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
        "buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{data}"}}],{members}}}"#,
        bin.len()
    )
    .into_bytes()
}

fn f32s(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// One triangle's three positions (bytes 0..36) and its indices 0 1 2 as u16 (36..42).
fn triangle_bin() -> Vec<u8> {
    let mut bin = f32s(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    bin.extend([0u16, 1, 2].iter().flat_map(|i| i.to_le_bytes()));
    bin.extend([0, 0]);
    bin
}

const TRIANGLE_VIEWS: &str = r#""bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}]"#;

fn read(bytes: &[u8]) -> Result<Model, String> {
    Model::parse_gltf_bytes(bytes, "t.gltf", &no_files).map_err(|e| e.to_string())
}

#[test]
fn a_sparse_accessor_moves_the_vertices_it_names() {
    // vertex 2 moved to (0, 3, 0) by a sparse part: index 2 (u8) at byte 44, value at 48
    let mut bin = triangle_bin();
    bin.extend([2u8, 0, 0, 0]);
    bin.extend(f32s(&[0.0, 3.0, 0.0]));
    let file = gltf(
        &format!(
            r#"{TRIANGLE_VIEWS},"nodes":[{{"mesh":0}}],"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,3,0],
              "sparse":{{"count":1,"indices":{{"bufferView":2,"componentType":5121}},"values":{{"bufferView":3}}}}}},
              {{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}}]"#
        )
        .replace(
            r#"{"buffer":0,"byteOffset":36,"byteLength":6}]"#,
            r#"{"buffer":0,"byteOffset":36,"byteLength":6},{"buffer":0,"byteOffset":44,"byteLength":1},{"buffer":0,"byteOffset":48,"byteLength":12}]"#,
        ),
        &bin,
    );
    let m = read(&file).unwrap();
    assert_eq!(m.mesh.positions[2], Vec3::new(0.0, 3.0, 0.0));
    assert_eq!(m.mesh.positions[1], Vec3::X);
}

#[test]
fn quantized_positions_and_colours_are_dequantized() {
    // positions as normalized i16 (KHR_mesh_quantization), COLOR_0 as normalized u8 RGB,
    // times a baseColorFactor
    let mut bin: Vec<u8> = [0i16, 0, 0, 32767, 0, 0, 0, -32767, 0]
        .iter()
        .flat_map(|c| c.to_le_bytes())
        .collect(); // 18 bytes, padded to 20
    bin.extend([0, 0]);
    bin.extend([255u8, 0, 0, 0, 0, 255, 0, 0, 0, 0, 255, 0]); // 20..32, RGB, stride 4
    let file = gltf(
        r#""extensionsUsed":["KHR_mesh_quantization"],"extensionsRequired":["KHR_mesh_quantization"],
        "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":18},{"buffer":0,"byteOffset":20,"byteLength":12,"byteStride":4}],
        "materials":[{"pbrMetallicRoughness":{"baseColorFactor":[0.5,1,1,1]}}],
        "nodes":[{"mesh":0,"scale":[2,2,2]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0,"COLOR_0":1},"material":0}]}],
        "accessors":[{"bufferView":0,"componentType":5122,"normalized":true,"count":3,"type":"VEC3","min":[0,-32767,0],"max":[32767,0,0]},
          {"bufferView":1,"componentType":5121,"normalized":true,"count":3,"type":"VEC3"}]"#,
        &bin,
    );
    let m = read(&file).unwrap();
    assert_eq!(m.mesh.positions[1], Vec3::new(2.0, 0.0, 0.0));
    assert_eq!(m.mesh.positions[2], Vec3::new(0.0, -2.0, 0.0));
    assert_eq!(m.mesh.colors[0], Vec4::new(0.5, 0.0, 0.0, 1.0));
    assert_eq!(m.mesh.colors[2], Vec4::new(0.0, 0.0, 1.0, 1.0));
}

#[test]
fn points_lines_and_skins_are_notes() {
    let file = gltf(
        &format!(
            r#"{TRIANGLE_VIEWS},"nodes":[{{"mesh":0,"skin":0}},{{}}],"skins":[{{"joints":[1]}}],
            "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}},{{"attributes":{{"POSITION":0}},"mode":1}},{{"attributes":{{"POSITION":0}},"mode":0}}]}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
              {{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}}]"#
        ),
        &triangle_bin(),
    );
    let m = read(&file).unwrap();
    assert_eq!(m.mesh.triangle_count(), 1);
    assert_eq!(
        m.notes,
        [
            "t.gltf: note: 2 primitive(s) of points or lines left out (a model is drawn from its triangles)",
            "t.gltf: note: a skin is not animated: the mesh is drawn in its bind pose",
        ]
    );
}

/// Bad input: one plain line naming the file and the place.
#[test]
fn bad_files_name_the_place() {
    let mesh = |positions_view: u32, index_count: u32, min_max: &str| {
        format!(
            r#"{TRIANGLE_VIEWS},"nodes":[{{"mesh":0}}],"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
            "accessors":[{{"bufferView":{positions_view},"componentType":5126,"count":3,"type":"VEC3",{min_max}}},
              {{"bufferView":1,"componentType":5123,"count":{index_count},"type":"SCALAR"}}]"#
        )
    };
    let bounds = r#""min":[0,0,0],"max":[1,1,0]"#;
    // an index past the vertices
    let mut bin = triangle_bin();
    bin[40] = 7;
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (
            gltf(&mesh(0, 3, bounds), &bin),
            "mesh 0 primitive 0: index 7 past the 3 vertices",
        ),
        // a position that is not a number
        (
            {
                let mut bin = triangle_bin();
                bin[0..4].copy_from_slice(&f32::NAN.to_le_bytes());
                gltf(&mesh(0, 3, bounds), &bin)
            },
            "mesh 0 primitive 0: a position is not a number or too large",
        ),
        // indices reaching past their view
        (
            gltf(&mesh(0, 6, bounds), &triangle_bin()),
            "mesh 0 primitive 0: accessor 1: its 6 elements reach past the end of their buffer",
        ),
        // a scene of no triangles
        (
            gltf(
                &format!(
                    r#"{TRIANGLE_VIEWS},"nodes":[{{"mesh":0}}],"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"mode":0}}]}}],
                    "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",{bounds}}}]"#
                ),
                &triangle_bin(),
            ),
            "no triangles in the scene",
        ),
    ];
    for (file, message) in cases {
        let err = read(&file).unwrap_err();
        assert!(
            err.starts_with("t.gltf: ") && err.contains(message),
            "{err}\nexpected {message}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(!err.contains("os error"), "{err}");
    }
}

/// A GLB whose header's length or first chunk's type is wrong is refused in one line.
#[test]
fn a_glb_with_a_wrong_length_or_chunk_type_is_refused() {
    let json = br#"{"asset":{"version":"2.0"}}    "#;
    let glb = |length: u32, kind: &[u8; 4]| {
        let mut b = b"glTF".to_vec();
        b.extend(2u32.to_le_bytes());
        b.extend(length.to_le_bytes());
        b.extend((json.len() as u32).to_le_bytes());
        b.extend(kind);
        b.extend(json);
        b
    };
    let whole = 12 + 8 + json.len() as u32;
    for bytes in [glb(whole + 40, b"JSON"), glb(whole, b"BIN\0")] {
        let err = Model::parse_gltf_bytes(&bytes, "t.glb", &no_files)
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("t.glb: not a glTF 2.0 file: "), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
}
