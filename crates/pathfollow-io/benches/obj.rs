//! Reading OBJ: pathfollow's reader against `tobj` alone on the same text (in memory): a UV
//! sphere of about a million triangles written as `bench/sphere.py 708` writes it, and a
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
use pathfollow_io::Model;

/// `n + 1` rings of `n` vertices, `2 n (n - 1)` triangles, six decimals a coordinate.
fn sphere(n: usize) -> String {
    let mut text = String::new();
    for i in 0..=n {
        let theta = std::f64::consts::PI * i as f64 / n as f64;
        for j in 0..n {
            let phi = std::f64::consts::TAU * j as f64 / n as f64;
            let (x, y, z) = (
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            writeln!(text, "v {x:.6} {y:.6} {z:.6}").unwrap();
        }
    }
    for i in 0..n {
        for j in 0..n {
            let (a, b) = (i * n + j + 1, i * n + (j + 1) % n + 1);
            let (c, d) = (a + n, b + n);
            if i > 0 {
                writeln!(text, "f {a} {c} {b}").unwrap();
            }
            if i < n - 1 {
                writeln!(text, "f {b} {c} {d}").unwrap();
            }
        }
    }
    text
}

/// The same sphere flat shaded: a normal for each triangle and a texture coordinate for
/// each vertex, faces `v/vt/vn`, so each vertex is used with about six normals.
fn flat_sphere(n: usize) -> String {
    let smooth = sphere(n);
    let (vertices, faces): (Vec<&str>, Vec<&str>) =
        smooth.lines().partition(|line| line.starts_with("v "));
    let mut text: String = vertices.iter().map(|v| format!("{v}\n")).collect();
    for i in 0..vertices.len() {
        writeln!(
            text,
            "vt {:.6} {:.6}",
            (i % n) as f64 / n as f64,
            (i / n) as f64 / n as f64
        )
        .unwrap();
    }
    for _ in &faces {
        writeln!(text, "vn 0.000000 1.000000 0.000000").unwrap();
    }
    for (k, face) in faces.iter().enumerate() {
        let corners: Vec<String> = face
            .split_whitespace()
            .skip(1)
            .map(|v| format!("{v}/{v}/{}", k + 1))
            .collect();
        writeln!(text, "f {}", corners.join(" ")).unwrap();
    }
    text
}

fn obj(c: &mut Criterion) {
    for (name, text) in [
        ("obj_sphere_1m_triangles", sphere(708)),
        ("obj_flat_sphere_320k_triangles", flat_sphere(400)),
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
        b.iter(|| Model::parse_obj(black_box(text), "sphere.obj").unwrap())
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
