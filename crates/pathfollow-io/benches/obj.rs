//! Reading OBJ: pathfollow's reader against `tobj` alone on the same text (in memory): a UV
//! sphere of about a million triangles (the form `bench/sphere.py 708` writes), and a
//! smaller one flat shaded (`v/vt/vn` faces, a normal each). The figures are bytes of OBJ a
//! second.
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

criterion_group!(benches, obj);
criterion_main!(benches);
