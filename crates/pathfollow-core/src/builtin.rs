//! The built-in path: the spiral of the assignment (section 1.7, task 4).

use glam::DVec3;

use crate::curve::UniformCubicBSpline;

/// The twelve control points V1..V12 of the assignment's spiral.
pub const SPIRAL_POINTS: [[f64; 3]; 12] = [
    [0.0, 0.0, 0.0],
    [0.0, 10.0, 5.0],
    [10.0, 10.0, 10.0],
    [10.0, 0.0, 15.0],
    [0.0, 0.0, 20.0],
    [0.0, 10.0, 25.0],
    [10.0, 10.0, 30.0],
    [10.0, 0.0, 35.0],
    [0.0, 0.0, 40.0],
    [0.0, 10.0, 45.0],
    [10.0, 10.0, 50.0],
    [10.0, 0.0, 55.0],
];

/// The spiral's control points as vectors.
#[must_use]
pub fn spiral_points() -> Vec<DVec3> {
    SPIRAL_POINTS
        .iter()
        .map(|&p| DVec3::from_array(p))
        .collect()
}

/// The assignment's spiral as an open curve (9 segments).
#[must_use]
pub fn spiral() -> UniformCubicBSpline {
    spiral_curve(false)
}

/// The assignment's spiral, open (9 segments) or wrapped into a closed loop (12 segments).
#[must_use]
pub fn spiral_curve(closed: bool) -> UniformCubicBSpline {
    UniformCubicBSpline::new(spiral_points(), closed).expect("the built-in spiral is valid")
}

/// `count` control points of a reproducible random walk from the origin, each step uniform in
/// `[-scale, scale)³` (xorshift64 from `seed`, which must not be 0): a long, twisty path for
/// tests and benchmarks, the same on every machine.
///
/// # Examples
///
/// ```
/// use pathfollow_core::builtin::random_walk;
///
/// let points = random_walk(1000, 7, 1.0);
/// assert_eq!(points.len(), 1000);
/// assert_eq!(points, random_walk(1000, 7, 1.0));
/// assert!(points.windows(2).all(|w| (w[1] - w[0]).abs().max_element() <= 1.0));
/// ```
#[must_use]
pub fn random_walk(count: usize, seed: u64, scale: f64) -> Vec<DVec3> {
    let mut state = seed.max(1);
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale
    };
    let mut p = DVec3::ZERO;
    (0..count)
        .map(|_| {
            p += DVec3::new(next(), next(), next());
            p
        })
        .collect()
}
