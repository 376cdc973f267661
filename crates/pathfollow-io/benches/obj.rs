//! Reading models: pathfollow's OBJ reader against `tobj` alone on the same text (in
//! memory): a UV sphere of about a million triangles (the form `bench/sphere.py 708`
//! writes), and a smaller one flat shaded (`v/vt/vn` faces, a normal each); and the same
//! million-triangle sphere as a GLB (positions, normals, `u32` indices), read by the glTF
//! reader, beside the OBJ of it in the same run. The figures are bytes of the file a second
//! (and the GLB's time against the OBJ's, in its group, for the same mesh).
//!
//!     cargo bench -p pathfollow-io --bench obj
#![allow(missing_docs)] // criterion_group! makes an undocumented function

use std::fmt::Write;
use std::hint::black_box;
use std::io::BufReader;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pathfollow_core::mesh::Mesh;
use pathfollow_io::Model;

/// [`Mesh::uv_sphere`] as OBJ, six decimals a coordinate; `flat`: with a normal for each
/// triangle and a texture coordinate for each vertex, faces `v/vt/vn`, so that each vertex
/// is used with about six normals.
fn sphere(n: u32, flat: bool) -> String {
    let mesh = Mesh::uv_sphere(n);
    let mut text = String::new();
    for p in &mesh.positions {
        writeln!(text, "v {:.6} {:.6} {:.6}", p.x, p.y, p.z).unwrap();
    }
    if !flat {
        for t in mesh.indices.chunks_exact(3) {
            writeln!(text, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1).unwrap();
        }
        return text;
    }
    for i in 0..mesh.positions.len() as u32 {
        writeln!(
            text,
            "vt {:.6} {:.6}",
            (i % n) as f32 / n as f32,
            (i / n) as f32 / n as f32
        )
        .unwrap();
    }
    for _ in 0..mesh.triangle_count() {
        writeln!(text, "vn 0.000000 1.000000 0.000000").unwrap();
    }
    for (k, t) in mesh.indices.chunks_exact(3).enumerate() {
        let [a, b, c] = [t[0] + 1, t[1] + 1, t[2] + 1];
        let k = k + 1;
        writeln!(text, "f {a}/{a}/{k} {b}/{b}/{k} {c}/{c}/{k}").unwrap();
    }
    text
}

fn obj(c: &mut Criterion) {
    for (name, text) in [
        ("obj_sphere_1m_triangles", sphere(708, false)),
        ("obj_flat_sphere_320k_triangles", sphere(400, true)),
    ] {
        read_both(c, name, &text);
    }
}

fn read_both(c: &mut Criterion, name: &str, text: &str) {
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Bytes(text.len() as u64));
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    group.bench_function("pathfollow", |b| {
        b.iter(|| {
            Model::parse_obj(
                black_box(text),
                "sphere.obj",
                &pathfollow_io::model::no_files,
            )
            .unwrap()
        })
    });
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    group.bench_function("tobj", |b| {
        b.iter(|| {
            tobj::load_obj_buf(
                &mut BufReader::new(black_box(text.as_bytes())),
                &options,
                |_| Err(tobj::LoadError::OpenFileFailed),
            )
            .unwrap()
        })
    });
    group.finish();
}

/// [`Mesh::uv_sphere`] as a GLB: one buffer of positions, normals and indices, one mesh,
/// one node (written here, so that the bench needs no writer).
fn sphere_glb(n: u32) -> Vec<u8> {
    let mesh = Mesh::uv_sphere(n);
    let mut bin = Vec::new();
    for v in mesh.positions.iter().chain(&mesh.normals) {
        for c in v.to_array() {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in &mesh.indices {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let (count, vec3_bytes) = (mesh.positions.len(), 12 * mesh.positions.len());
    let (lo, hi) = mesh.bounding_box();
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1}},"indices":2}}]}}],
"buffers":[{{"byteLength":{len}}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{vec3_bytes}}},{{"buffer":0,"byteOffset":{vec3_bytes},"byteLength":{vec3_bytes}}},{{"buffer":0,"byteOffset":{two},"byteLength":{ib}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{count},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}},{{"bufferView":1,"componentType":5126,"count":{count},"type":"VEC3"}},{{"bufferView":2,"componentType":5125,"count":{ic},"type":"SCALAR"}}]}}"#,
        lo.x,
        lo.y,
        lo.z,
        hi.x,
        hi.y,
        hi.z,
        len = bin.len(),
        two = 2 * vec3_bytes,
        ib = 4 * mesh.indices.len(),
        ic = mesh.indices.len(),
    );
    let mut json = json.into_bytes();
    json.resize(json.len().next_multiple_of(4), b' ');
    bin.resize(bin.len().next_multiple_of(4), 0);
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut glb = Vec::with_capacity(total);
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&(total as u32).to_le_bytes());
    glb.extend_from_slice(&(json.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&json);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bin);
    glb
}

/// The million-triangle sphere as GLB and as OBJ, in one group: bytes a second of each, and
/// the time of each for the same mesh.
fn glb_against_obj(c: &mut Criterion) {
    let glb = sphere_glb(708);
    let text = sphere(708, false);
    let model = Model::parse_gltf_bytes(&glb, "sphere.glb", &pathfollow_io::model::no_files)
        .expect("the bench's GLB reads");
    assert_eq!(
        model.mesh.triangle_count(),
        Mesh::uv_sphere(708).triangle_count()
    );
    let mut group = c.benchmark_group("sphere_1m_triangles_glb_against_obj");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    group.throughput(Throughput::Bytes(glb.len() as u64));
    group.bench_function("glb", |b| {
        b.iter(|| {
            Model::parse_gltf_bytes(
                black_box(&glb),
                "sphere.glb",
                &pathfollow_io::model::no_files,
            )
            .unwrap()
        })
    });
    group.throughput(Throughput::Bytes(text.len() as u64));
    group.bench_function("obj", |b| {
        b.iter(|| {
            Model::parse_obj(
                black_box(&text),
                "sphere.obj",
                &pathfollow_io::model::no_files,
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, obj, glb_against_obj);
criterion_main!(benches);
