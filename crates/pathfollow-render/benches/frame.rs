//! The viewer's CPU work a frame against the path's length: for 100, 10,000 and 100,000
//! segments (random walks), the scene of every compare view at a new u (its static lines
//! are shared, not rebuilt), each view's orientation for the chase camera and readout, and
//! the u of constant-speed playback. The scene builders are made once, outside the
//! measurement, as the viewer makes them once per load. Flat is the goal: the time should
//! not grow with the path. (Drawing on the GPU is not in it: that is the rasterizer's.) The
//! second group measures what the viewer did before, a fresh builder every frame. The third
//! measures what orbiting costs: the path's lines made anew for a camera that moved
//! ([`pathfollow_render::lod`]), at 1280x720, and prints how many lines that gives against
//! the 48 pieces per segment of the fixed tessellation before it.
#![allow(missing_docs)] // criterion_group! makes an undocumented function

use std::sync::Arc;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use glam::DVec3;
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::mesh::Mesh;
use pathfollow_core::{Path, UniformCubicBSpline};
use pathfollow_render::{Prepared, SceneBuilder, SceneOptions};

/// A random walk of `segments + 3` control points (a fixed seed).
fn random_walk(segments: usize) -> Path {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut p = DVec3::ZERO;
    let points = (0..segments + 3)
        .map(|_| {
            p += DVec3::new(next(), next(), next()) * 2.0;
            p
        })
        .collect();
    Path::new(UniformCubicBSpline::new(points, false).expect("enough points"))
}

fn triangle() -> Arc<Mesh> {
    Arc::new(Mesh {
        positions: vec![
            [0.0, 0.0, 1.0].into(),
            [-0.5, 0.0, -0.5].into(),
            [0.5, 0.0, -0.5].into(),
        ],
        normals: vec![glam::Vec3::Y; 3],
        indices: vec![0, 1, 2],
        colors: Vec::new(),
    })
}

/// The scene builder of one compare view, of `methods` prepared on the path.
fn view(methods: &EveryMethod, mesh: &Arc<Mesh>, method: Method) -> SceneBuilder {
    let prepared = Prepared {
        methods,
        along: None,
        flips: &[],
    };
    SceneBuilder::new(
        prepared,
        mesh.clone(),
        SceneOptions {
            methods: vec![method],
            ..SceneOptions::default()
        },
    )
}

fn viewer_frame(c: &mut Criterion) {
    let mut group = c.benchmark_group("viewer frame, 5 compare views");
    for segments in [100usize, 10_000, 100_000] {
        let path = random_walk(segments);
        let mesh = triangle();
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        let builders: Vec<SceneBuilder> = Method::ALL
            .iter()
            .map(|&m| view(&methods, &mesh, m))
            .collect();
        let camera = builders[0].default_camera(16.0 / 9.0);
        let mut progress = 0.0f64;
        group.bench_function(BenchmarkId::from_parameter(segments), |b| {
            b.iter(|| {
                progress = (progress + 0.618_034) % 1.0;
                let u = path.param_at(progress * path.length());
                let mut lines = 0;
                for builder in &builders {
                    let scene = builder.scene_at(u, camera, (1280, 720));
                    let o = builder.orientation_at(u);
                    lines += scene.lines.len() + usize::from(o.fallback);
                }
                std::hint::black_box(lines)
            });
        });
    }
    group.finish();
    // what the viewer did before: a fresh scene builder (static lines, orienters) every
    // frame, for comparison in the same run
    let mut before = c.benchmark_group("viewer frame, rebuilt every frame (before)");
    for segments in [100usize, 10_000] {
        let path = random_walk(segments);
        let mesh = triangle();
        let mut progress = 0.0f64;
        before.bench_function(BenchmarkId::from_parameter(segments), |b| {
            b.iter(|| {
                progress = (progress + 0.618_034) % 1.0;
                let u = path.param_at(progress * path.length());
                let mut lines = 0;
                let methods = EveryMethod::new(&path, &FrameOptions::default());
                for &m in &Method::ALL {
                    let builder = view(&methods, &mesh, m);
                    let camera = builder.default_camera(16.0 / 9.0);
                    lines += builder.scene_at(u, camera, (1280, 720)).static_lines.len();
                }
                std::hint::black_box(lines)
            });
        });
    }
    before.finish();
}

fn orbit_frame(c: &mut Criterion) {
    let mut group = c.benchmark_group("path lines for a moved camera, 1280x720");
    for segments in [100usize, 10_000, 100_000] {
        let path = random_walk(segments);
        let methods = EveryMethod::new(&path, &FrameOptions::default());
        let builder = view(&methods, &triangle(), Method::Rmf);
        let camera = builder.default_camera(16.0 / 9.0);
        let lines = builder
            .scene_at(0.0, camera, (1280, 720))
            .static_lines
            .len();
        eprintln!(
            "{segments} segments: {lines} lines for the default camera (fixed tessellation: {} curve pieces alone)",
            48 * segments
        );
        let mut angle = 0.0f64;
        group.bench_function(BenchmarkId::from_parameter(segments), |b| {
            b.iter(|| {
                angle += 0.01;
                let offset = camera.eye - camera.target;
                let (s, c) = angle.sin_cos();
                let moved = pathfollow_render::Camera {
                    eye: camera.target
                        + DVec3::new(
                            offset.x * c - offset.z * s,
                            offset.y,
                            offset.x * s + offset.z * c,
                        ),
                    ..camera
                };
                std::hint::black_box(builder.scene_at(0.0, moved, (1280, 720)).static_lines.len())
            });
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    targets = viewer_frame, orbit_frame
}
criterion_main!(benches);
