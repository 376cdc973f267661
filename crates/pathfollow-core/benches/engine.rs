//! Criterion benchmarks of the engine: curve evaluation, arc length, every orientation method.
#![allow(missing_docs)] // criterion_group! makes an undocumented function
//! Engine throughput on a random 10,000-segment curve: positions, derivatives, arc-length
//! sampling and every frame method. `bench/run.sh` runs this together with the SciPy and
//! tinyspline references and prints the ratios.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use glam::DVec3;
use pathfollow_core::frames::{FrameOptions, Method, Orienter};
use pathfollow_core::{Path, UniformCubicBSpline};
use rand::{Rng, SeedableRng, rngs::StdRng};

const SEGMENTS: usize = 10_000;

fn random_curve() -> UniformCubicBSpline {
    let mut rng = StdRng::seed_from_u64(7);
    let pts = (0..SEGMENTS + 3)
        .map(|_| {
            DVec3::new(
                rng.gen_range(-100.0..100.0),
                rng.gen_range(-100.0..100.0),
                rng.gen_range(-100.0..100.0),
            )
        })
        .collect();
    UniformCubicBSpline::new(pts, false).unwrap()
}

fn curve_benches(c: &mut Criterion) {
    let curve = random_curve();
    let mut g = c.benchmark_group("curve");
    let per_segment = 100;
    let n = (SEGMENTS * per_segment + 1) as u64;
    g.throughput(Throughput::Elements(n));
    let mut positions = Vec::new();
    g.bench_function("positions", |b| {
        b.iter(|| {
            curve.positions_uniform_into(per_segment, &mut positions);
            black_box(&positions);
        })
    });
    let mut points = Vec::new();
    g.bench_function("positions_and_derivatives", |b| {
        b.iter(|| {
            curve.eval_uniform_into(per_segment, &mut points);
            black_box(&points);
        })
    });
    let us = curve.uniform_params(per_segment);
    g.bench_function("position_at_u", |b| {
        b.iter(|| {
            let mut acc = DVec3::ZERO;
            for &u in &us {
                acc += curve.position(u);
            }
            black_box(acc)
        })
    });
    g.finish();

    let mut g = c.benchmark_group("arc_length");
    g.throughput(Throughput::Elements(SEGMENTS as u64));
    g.bench_function("table", |b| {
        b.iter_batched(
            || curve.clone(),
            // the arc-length table is made when first needed: ask for the length
            |c| black_box(Path::new(c).length()),
            BatchSize::LargeInput,
        )
    });
    let path = Path::new(curve.clone());
    let count = 100_000;
    g.throughput(Throughput::Elements(count as u64));
    g.bench_function("equal_arc_params", |b| {
        b.iter(|| black_box(path.equal_arc_params(count)))
    });
    g.finish();
}

fn frame_benches(c: &mut Criterion) {
    let path = Path::new(random_curve());
    let options = FrameOptions::default();
    let us = path.curve().uniform_params(10);
    let mut g = c.benchmark_group("frames");
    g.throughput(Throughput::Elements(us.len() as u64));
    for method in Method::ALL {
        // end to end: preparing the method (rmf and banked build tables) and orienting
        g.bench_function(format!("{method}"), |b| {
            b.iter(|| {
                let o = Orienter::new(&path, method, &options);
                let mut acc = 0.0;
                for &u in &us {
                    acc += o.at(u).rotation.w;
                }
                black_box(acc)
            })
        });
    }
    let prepared = Orienter::new(&path, Method::Rmf, &options);
    // the batch query on the same table: rotations only, cells walked in order
    let mut rotations = Vec::with_capacity(us.len());
    g.bench_function("rmf_batch", |b| {
        b.iter(|| {
            rotations.clear();
            prepared.rotations_into(&us, &mut rotations);
            black_box(rotations.last().map(|q| q.w))
        })
    });
    g.finish();

    // single queries on a prepared orienter (its grid made whole first): in increasing `u`,
    // and in a random order of the same `u`
    let mut shuffled = us.clone();
    let mut rng = StdRng::seed_from_u64(11);
    for i in (1..shuffled.len()).rev() {
        shuffled.swap(i, rng.gen_range(0..=i));
    }
    for (group, queries) in [("frames_at", &us), ("frames_at_random", &shuffled)] {
        let mut g = c.benchmark_group(group);
        g.throughput(Throughput::Elements(queries.len() as u64));
        for method in Method::ALL {
            let o = Orienter::new(&path, method, &options);
            let _ = o.at(path.u_max());
            g.bench_function(format!("{method}"), |b| {
                b.iter(|| {
                    let mut acc = 0.0;
                    for &u in queries {
                        acc += o.at(u).rotation.w;
                    }
                    black_box(acc)
                })
            });
        }
        g.finish();
    }
}

/// The control points through 100,000 points (issue 34: under 20 ms), open and closed,
/// against the points at the knots of as many control points (the reverse, a blend a
/// point: the floor any solve stands on).
fn through_benches(c: &mut Criterion) {
    use pathfollow_core::through::{Ends, control_points_through, points_at_knots};
    let mut rng = StdRng::seed_from_u64(11);
    let mut p = DVec3::ZERO;
    let points: Vec<DVec3> = (0..100_000)
        .map(|_| {
            p += DVec3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            );
            p
        })
        .collect();
    let mut g = c.benchmark_group("through_100k");
    g.throughput(Throughput::Elements(points.len() as u64));
    for closed in [false, true] {
        let name = if closed { "solve_closed" } else { "solve_open" };
        g.bench_function(name, |b| {
            b.iter(|| black_box(control_points_through(&points, closed, Ends::Natural).unwrap()))
        });
    }
    g.bench_function("knots_reference", |b| {
        b.iter(|| black_box(points_at_knots(&points, false)))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    targets = curve_benches, frame_benches, through_benches
}
criterion_main!(benches);
