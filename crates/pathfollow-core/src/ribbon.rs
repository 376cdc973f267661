//! The ribbon: a thin band along the curve whose width lies along each frame's side axis
//! (the model's `+X`, its left), so that one picture shows how a method's frame turns along
//! the whole path, not only where the object is. This is its geometry, for the renderer
//! (at the curve's level of detail for a camera) and the glTF export.
//!
//! The band is made of the orienter's frames, the same as the object's at every `u` (the
//! frame at `u` convention holds), at the `u` its caller gives, and between two of them,
//! where the frame turns by more than [`MAX_TURN_DEG`], halved until it does not (at most
//! [`MAX_HALVINGS`] times: a flip, which is a jump, stays one piece). Its triangles wind
//! counter-clockwise seen from the frames' up side, so that the up side and the underside
//! can be told apart (two shades, or two single-sided materials) and a half turn of the
//! frame shows as the band turning over.

use glam::{DQuat, DVec3};

use crate::Orienter;
use crate::mesh::Mesh;
use crate::path::Path;

/// A piece of the ribbon is halved while the frame turns by more than this across it,
/// degrees.
pub const MAX_TURN_DEG: f64 = 12.0;

/// Halvings of a piece at most.
pub const MAX_HALVINGS: u32 = 6;

/// The ribbon's half width by default, as a fraction of the model's size: the band is
/// about half the object's span wide, so that it reads next to the object whatever the
/// path's scale ...
pub const DEFAULT_HALF_WIDTH: f64 = 0.25;

/// ... but at most this fraction of the median segment's chord, so that the bands of a
/// dense, winding path (a long random walk) do not run into each other.
pub const MAX_HALF_WIDTH_PER_SEGMENT: f64 = 0.2;

/// The default half width on `path` with a model of `model_size` (see
/// [`DEFAULT_HALF_WIDTH`] and [`MAX_HALF_WIDTH_PER_SEGMENT`]), world units.
#[must_use]
pub fn default_half_width(path: &Path, model_size: f64) -> f64 {
    let curve = path.curve();
    let mut chords: Vec<f64> = (0..curve.segment_count())
        .map(|s| {
            let a = curve.segment_position(s, 0.0);
            a.distance(curve.segment_position(s, 1.0))
        })
        .collect();
    let middle = chords.len() / 2;
    let median = *chords.select_nth_unstable_by(middle, f64::total_cmp).1;
    let by_model = model_size * DEFAULT_HALF_WIDTH;
    let by_segments = median * MAX_HALF_WIDTH_PER_SEGMENT;
    if by_segments > 0.0 {
        by_model.min(by_segments)
    } else {
        by_model
    }
}

/// The shades of a ribbon of colour `color` (RGBA, `0..=1`): its up side lighter, its
/// underside darker, so that a band that turns over shows it.
#[must_use]
pub fn shades(color: [f32; 4]) -> ([f32; 4], [f32; 4]) {
    let [r, g, b, a] = color;
    let lighter = |c: f32| c + (1.0 - c) * 0.35;
    let darker = |c: f32| c * 0.45;
    (
        [lighter(r), lighter(g), lighter(b), a],
        [darker(r), darker(g), darker(b), a],
    )
}

/// The ribbon of `orienter`'s frames over `runs` (increasing `u` each), `half_width` world
/// units either side of the curve: one triangle strip a run, in world coordinates, normals
/// along the frames' up. A piece `[a, b]` is halved only where `halve(a, b)` (the renderer:
/// where it is long enough on screen to show it).
#[must_use]
pub fn ribbon_mesh(
    orienter: &Orienter,
    runs: &[Vec<f64>],
    half_width: f64,
    halve: &dyn Fn(f64, f64) -> bool,
) -> Mesh {
    let path = orienter.path();
    let mut mesh = Mesh::default();
    let mut rotations = Vec::new();
    let mut us = Vec::new();
    let mut rs: Vec<DQuat> = Vec::new();
    for run in runs.iter().filter(|run| run.len() >= 2) {
        rotations.clear();
        orienter.rotations_into(run, &mut rotations);
        us.clear();
        rs.clear();
        us.push(run[0]);
        rs.push(rotations[0]);
        let piece = Piece { orienter, halve };
        for (w, q) in run.windows(2).zip(rotations.windows(2)) {
            piece.refine((w[0], q[0]), (w[1], q[1]), 0, (&mut us, &mut rs));
        }
        let first = mesh.positions.len() as u32;
        for (&u, q) in us.iter().zip(&rs) {
            let centre = path.position(u);
            let side = *q * DVec3::X * half_width;
            let up = (*q * DVec3::Y).as_vec3();
            mesh.positions.push((centre + side).as_vec3());
            mesh.positions.push((centre - side).as_vec3());
            mesh.normals.extend([up, up]);
        }
        // (left_i, right_i, left_i+1) and (right_i, right_i+1, left_i+1): counter-clockwise
        // seen from the up side
        for i in 0..us.len() as u32 - 1 {
            let (l0, r0) = (first + 2 * i, first + 2 * i + 1);
            let (l1, r1) = (l0 + 2, r0 + 2);
            mesh.indices.extend([l0, r0, l1, r0, r1, l1]);
        }
    }
    mesh
}

/// What halving a piece needs: the frames, and whether a piece is long enough on screen.
struct Piece<'a> {
    orienter: &'a Orienter,
    halve: &'a dyn Fn(f64, f64) -> bool,
}

impl Piece<'_> {
    /// Appends the samples after `a` up to `b` (`b` last), halving `[a, b]` while the frame
    /// turns by more than [`MAX_TURN_DEG`] across it and it is long enough on screen.
    fn refine(
        &self,
        a: (f64, DQuat),
        b: (f64, DQuat),
        depth: u32,
        (us, rotations): (&mut Vec<f64>, &mut Vec<DQuat>),
    ) {
        let turn = crate::numerics::rotation_angle_between(a.1, b.1).to_degrees();
        if depth < MAX_HALVINGS && turn > MAX_TURN_DEG && (self.halve)(a.0, b.0) {
            let m = 0.5 * (a.0 + b.0);
            let mid = (m, self.orienter.at(m).rotation);
            self.refine(a, mid, depth + 1, (&mut *us, &mut *rotations));
            self.refine(mid, b, depth + 1, (us, rotations));
            return;
        }
        us.push(b.0);
        rotations.push(b.1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin;
    use crate::frames::{FrameOptions, Method};
    use glam::Vec3;

    #[test]
    fn the_band_lies_along_each_frames_side_with_its_up_side_winding_forwards() {
        let path = Path::new(builtin::spiral());
        let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
        let runs = vec![(0..=90).map(|i| f64::from(i) * 0.1).collect::<Vec<_>>()];
        let mesh = ribbon_mesh(&rmf, &runs, 0.5, &|_, _| true);
        assert_eq!(mesh.positions.len(), mesh.normals.len());
        assert!(mesh.positions.len() >= 2 * 91);
        for pair in mesh.positions.chunks(2).zip(mesh.normals.chunks(2)) {
            let ([l, r], [n, _]) = (pair.0, pair.1) else {
                panic!("two vertices a sample")
            };
            // the width is 1 along a unit side perpendicular to the up
            assert!(((*l - *r).length() - 1.0).abs() < 1e-5);
            assert!((*l - *r).normalize().dot(*n).abs() < 1e-5);
        }
        // every triangle's normal (by its winding) points to the frames' up side
        for t in mesh.indices.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[t[k] as usize]);
            let winding: Vec3 = (b - a).cross(c - a);
            let up = mesh.normals[t[0] as usize];
            assert!(winding.dot(up) > 0.0, "{winding} {up}");
        }
    }

    #[test]
    fn a_fast_turn_is_halved_and_a_flip_stays_bounded() {
        let path = Path::new(builtin::spiral());
        let rmf = Orienter::new(&path, Method::AxisAngle, &FrameOptions::default());
        // one run of two samples far apart: halved until the frame turns little
        let mesh = ribbon_mesh(&rmf, &[vec![0.0, 9.0]], 0.5, &|_, _| true);
        let samples = mesh.positions.len() / 2;
        assert!(
            samples > 8 && samples <= (1 << MAX_HALVINGS) + 1,
            "{samples}"
        );
    }
}
