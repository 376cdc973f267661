//! How each method turns on a control-point file: its flips, found exactly, its largest
//! angular speed and its total rotation (`cargo run --example turning -- FILE [--closed]`).

use pathfollow_core::flips::{FlipOptions, turning};
use pathfollow_core::{EveryMethod, FrameOptions, Path, UniformCubicBSpline};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let closed = args.iter().any(|a| a == "--closed");
    let Some(file) = args.iter().find(|a| !a.starts_with("--")) else {
        eprintln!("usage: turning FILE [--closed]");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(file).unwrap_or_default();
    let points: Vec<glam::DVec3> = text
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect();
            (v.len() >= 3).then(|| glam::DVec3::new(v[0], v[1], v[2]))
        })
        .collect();
    let Ok(curve) = UniformCubicBSpline::new(points, closed) else {
        eprintln!("{file}: not a curve");
        std::process::exit(2);
    };
    let path = Path::new(curve);
    let methods = EveryMethod::new(&path, &FrameOptions::default());
    for t in turning(&methods, &FlipOptions::default()) {
        println!(
            "{:<10} total {:9.3}° (±{:.1e}), flips {:7.2}°, max speed {:.3}°/unit at u {:.4}, {:.3}°/u at u {:.4}",
            t.method.name(),
            t.total_rotation_deg,
            t.total_tolerance_deg,
            t.flip_rotation_deg,
            t.max_speed_deg_per_length,
            t.max_speed_at.u,
            t.max_speed_deg_per_u,
            t.max_speed_u_at.u,
        );
        for f in &t.flips {
            println!(
                "    flip at u {:.9}: {:.2}° over {:.3e} (u {:.3e}){}",
                f.at.u,
                f.degrees,
                f.width,
                f.width_u,
                f.rule.map_or(String::new(), |r| format!(", {r}"))
            );
        }
    }
}
