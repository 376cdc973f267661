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
