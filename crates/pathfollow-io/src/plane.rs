//! pathfollow's own default model: a low-poly aeroplane built here from a few lofted and
//! slab-shaped parts, in the canonical pose (nose `+Z`, up `+Y`, left wing `+X`), about one
//! unit long (nose at `z = +0.5`, tail at `z = -0.5`).
//!
//! Flat-shaded: every face has its own vertices and normal, which is what makes a low-poly
//! model read well. All faces are wound counter-clockwise seen from outside.

use glam::Vec3;

use pathfollow_core::mesh::Mesh;

use crate::model::Model;

/// Collects triangles with flat normals.
#[derive(Default)]
struct MeshBuilder {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    indices: Vec<u32>,
}

impl MeshBuilder {
    /// Adds triangle `a b c`, turned if needed so that it faces away from `inside`.
    fn triangle(&mut self, a: Vec3, b: Vec3, c: Vec3, inside: Vec3) {
        let n = (b - a).cross(c - a);
        if n.length_squared() < 1e-14 {
            return;
        }
        let (b, c, n) = if n.dot((a + b + c) / 3.0 - inside) < 0.0 {
            (c, b, -n)
        } else {
            (b, c, n)
        };
        let n = n.normalize();
        let base = self.positions.len() as u32;
        self.positions.extend([a, b, c]);
        self.normals.extend([n; 3]);
        self.indices.extend([base, base + 1, base + 2]);
    }

    fn quad(&mut self, a: Vec3, b: Vec3, c: Vec3, d: Vec3, inside: Vec3) {
        self.triangle(a, b, c, inside);
        self.triangle(a, c, d, inside);
    }

    /// A body of revolution-like loft along `z`: at each station `(z, half_width,
    /// half_height, y_offset)` an octagon; a zero-size station is a point (nose or tail).
    fn loft(&mut self, stations: &[(f32, f32, f32, f32)]) {
        const SIDES: usize = 8;
        let ring = |&(z, w, h, y): &(f32, f32, f32, f32)| -> Vec<Vec3> {
            (0..SIDES)
                .map(|k| {
                    let a = (k as f32 + 0.5) * std::f32::consts::TAU / SIDES as f32;
                    Vec3::new(w * a.cos(), y + h * a.sin(), z)
                })
                .collect()
        };
        for pair in stations.windows(2) {
            let (r0, r1) = (ring(&pair[0]), ring(&pair[1]));
            // inside: a point on the axis between the two stations
            let inside = Vec3::new(
                0.0,
                0.5 * (pair[0].3 + pair[1].3),
                0.5 * (pair[0].0 + pair[1].0),
            );
            for k in 0..SIDES {
                let j = (k + 1) % SIDES;
                self.quad(r0[k], r0[j], r1[j], r1[k], inside);
            }
        }
        // caps at the ends where the station has a size
        for (station, next) in [
            (stations[0], stations[1]),
            (stations[stations.len() - 1], stations[stations.len() - 2]),
        ] {
            let r = ring(&station);
            let centre = Vec3::new(0.0, station.3, station.0);
            let inside = Vec3::new(0.0, next.3, next.0);
            for k in 0..SIDES {
                self.triangle(centre, r[k], r[(k + 1) % SIDES], inside);
            }
        }
    }

    /// A slab: the quadrilateral `outline` (in order) thickened by `thickness` along
    /// `normal` (a wing, a fin), as a closed hexahedron.
    fn slab(&mut self, outline: [Vec3; 4], normal: Vec3, thickness: f32) {
        let h = normal.normalize() * (0.5 * thickness);
        let top = outline.map(|p| p + h);
        let bottom = outline.map(|p| p - h);
        let inside = outline.iter().copied().sum::<Vec3>() / 4.0;
        self.quad(top[0], top[1], top[2], top[3], inside);
        self.quad(bottom[0], bottom[1], bottom[2], bottom[3], inside);
        for k in 0..4 {
            let j = (k + 1) % 4;
            self.quad(top[k], top[j], bottom[j], bottom[k], inside);
        }
    }

    fn build(self) -> Model {
        Model {
            file_vertices: self.positions.len(),
            mesh: Mesh {
                positions: self.positions,
                normals: self.normals,
                indices: self.indices,
                colors: Vec::new(),
            },
            objects: 1,
            notes: Vec::new(),
            clips: Vec::new(),
            generator: None,
        }
    }
}

/// The built-in plane (about 250 triangles).
#[must_use]
pub fn builtin_plane() -> Model {
    let mut m = MeshBuilder::default();
    // fuselage: (z, half width, half height, centre y)
    m.loft(&[
        (0.50, 0.0, 0.0, -0.005),
        (0.44, 0.030, 0.028, 0.0),
        (0.30, 0.055, 0.055, 0.0),
        (0.05, 0.062, 0.062, 0.0),
        (-0.25, 0.048, 0.050, 0.008),
        (-0.42, 0.026, 0.030, 0.018),
        (-0.50, 0.010, 0.014, 0.025),
    ]);
    // canopy
    m.loft(&[
        (0.32, 0.0, 0.0, 0.045),
        (0.26, 0.030, 0.030, 0.055),
        (0.14, 0.034, 0.036, 0.058),
        (0.04, 0.0, 0.0, 0.05),
    ]);
    // wings: swept, tapered, slightly raised at the tips (dihedral)
    for side in [1.0f32, -1.0] {
        let x = |v: f32| v * side;
        m.slab(
            [
                Vec3::new(x(0.04), -0.01, 0.14),
                Vec3::new(x(0.48), 0.03, -0.10),
                Vec3::new(x(0.48), 0.03, -0.18),
                Vec3::new(x(0.04), -0.01, -0.16),
            ],
            Vec3::Y,
            0.018,
        );
        // horizontal stabilisers
        m.slab(
            [
                Vec3::new(x(0.02), 0.02, -0.34),
                Vec3::new(x(0.19), 0.025, -0.44),
                Vec3::new(x(0.19), 0.025, -0.49),
                Vec3::new(x(0.02), 0.02, -0.48),
            ],
            Vec3::Y,
            0.012,
        );
    }
    // vertical fin
    m.slab(
        [
            Vec3::new(0.0, 0.04, -0.28),
            Vec3::new(0.0, 0.22, -0.42),
            Vec3::new(0.0, 0.22, -0.48),
            Vec3::new(0.0, 0.04, -0.49),
        ],
        Vec3::X,
        0.014,
    );
    m.build()
}

impl Model {
    /// pathfollow's default model, see [`builtin_plane`].
    #[must_use]
    pub fn builtin_plane() -> Model {
        builtin_plane()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signed volume by the divergence theorem: positive when faces wind outwards.
    fn signed_volume(m: &Model) -> f32 {
        m.mesh
            .indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.mesh.positions[i as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    #[test]
    fn plane_is_in_the_canonical_pose() {
        let m = builtin_plane();
        let (lo, hi) = m.mesh.bounding_box();
        assert!(
            (hi.z - 0.5).abs() < 1e-6 && (lo.z + 0.5).abs() < 1e-6,
            "nose +Z, one unit long"
        );
        assert!((hi.x + lo.x).abs() < 1e-6, "symmetric left/right");
        assert!(hi.x > 0.45, "wings span along X");
        assert!(hi.y > 0.2 && lo.y > -0.1, "the fin points up, +Y");
        assert!(signed_volume(&m) > 0.0);
        assert!(m.mesh.triangle_count() > 100 && m.mesh.triangle_count() < 1000);
        // every face normal points away from the part it belongs to: check with the normals
        for (t, tri) in m.mesh.indices.chunks_exact(3).enumerate() {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| m.mesh.positions[i as usize]);
            let n = (b - a).cross(c - a).normalize();
            assert!(
                n.dot(m.mesh.normals[tri[0] as usize]) > 0.999,
                "triangle {t}"
            );
        }
    }
}
