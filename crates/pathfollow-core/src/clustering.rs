//! Simplification by vertex clustering (Rossignac and Borrel, "Multi-resolution 3D
//! approximations for rendering complex scenes", 1993), with what each level changes
//! measured, so that a renderer can draw a big model as coarsely as its picture allows.
//!
//! A level cuts the mesh's bounding box into `cells` cubes along its largest extent (as many
//! of the same side along the others), merges the vertices of each cube into one at their
//! mean position with their mean normal and colour, and drops the triangles whose corners
//! fall in fewer than three cubes, and repeats of a triangle (the same three cubes in the
//! same turn). Every vertex moves at most a cube's diagonal, `√3 · size / cells`: the bound
//! that holds for any mesh. A smooth surface moves much less than that, because a vertex
//! that slides along it changes no silhouette, so each [`Level`] also measures
//! ([`LevelError`]) how far the whole mesh's vertices stand off the level's surface (from
//! the planes of the triangles around their merged vertex; the whole move for a vertex on
//! the mesh's open boundary), and how far the normals and the colours merged in one cube
//! spread.
//!
//! Linear in the mesh's size (the vertices' places, found once, are `O(n log n)`); the order of
//! first use keeps a level deterministic.

use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::sync::{Arc, OnceLock};

use glam::{UVec3, Vec3, Vec4};

use crate::mesh::{Mesh, smooth_normals};

/// A mesh ready to be simplified at any number of cubes.
///
/// # Examples
///
/// ```
/// use std::sync::Arc;
/// use pathfollow_core::clustering::Clustering;
/// use pathfollow_core::mesh::Mesh;
///
/// let sphere = Arc::new(Mesh::uv_sphere(200));
/// let level = Clustering::new(sphere.clone()).level(32);
/// assert!(level.mesh.triangle_count() * 5 < sphere.triangle_count());
/// // a closed smooth surface: the vertices slide along it, off it by far less than a cube
/// assert!(level.error.off_surface < 0.1 * level.error.cube);
/// assert!(level.error.normal_spread < 10f32.to_radians());
/// ```
#[derive(Debug, Clone)]
pub struct Clustering {
    mesh: Arc<Mesh>,
    /// Which vertices lie on an open edge, and what every level changes at least; made
    /// with the first level.
    places: OnceLock<Places>,
}

/// A simplified mesh and what it changed.
#[derive(Debug, Clone)]
pub struct Level {
    /// Cubes along the mesh's largest extent.
    pub cells: u32,
    /// The simplified mesh.
    pub mesh: Mesh,
    /// What the simplification changed.
    pub error: LevelError,
}

/// What a level changed, over all of the mesh's vertices; lengths in the model's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevelError {
    /// A cube's side.
    pub cube: f32,
    /// The farthest a vertex of the whole mesh stands off the level's surface: its distance
    /// to the nearest plane of the level's triangles around its merged vertex (to the
    /// merged vertex itself where no triangle is left there), or its whole move for a vertex
    /// on the open boundary (where a slide within the surface shrinks it).
    pub off_surface: f32,
    /// The largest angle between a vertex's normal and its merged vertex's, radians (`π`
    /// for a vertex without a normal).
    pub normal_spread: f32,
    /// The largest difference in any component between a vertex's colour and its merged
    /// vertex's (linear, `0..=1`).
    pub color_spread: f32,
}

impl Clustering {
    /// `mesh`, to be simplified.
    #[must_use]
    pub fn new(mesh: Arc<Mesh>) -> Clustering {
        Clustering {
            mesh,
            places: OnceLock::new(),
        }
    }

    /// The whole mesh.
    #[must_use]
    pub fn mesh(&self) -> &Arc<Mesh> {
        &self.mesh
    }

    /// What every level changes at least, whatever its cubes (`cube` and `off_surface`
    /// 0): vertices at one place always merge, so each level's normals spread by at least
    /// half the largest angle between the normals of two vertices at one place (a crease,
    /// a flat-shaded facet's edge), and its colours by half their largest difference there.
    /// Made with the first level if not before.
    #[must_use]
    pub fn least_error(&self) -> LevelError {
        self.places().least
    }

    fn places(&self) -> &Places {
        self.places.get_or_init(|| Places::of(&self.mesh))
    }

    /// The mesh simplified into `cells` cubes along its largest extent (at least one).
    #[must_use]
    pub fn level(&self, cells: u32) -> Level {
        let full = &*self.mesh;
        let cells = cells.max(1);
        let (lo, hi) = full.bounding_box();
        let side = ((hi - lo).max_element() / cells as f32).max(f32::MIN_POSITIVE);
        let cube = |p: Vec3| {
            let c = ((p - lo) / side)
                .floor()
                .as_uvec3()
                .min(UVec3::splat(cells - 1));
            u64::from(c.x) + u64::from(cells) * (u64::from(c.y) + u64::from(cells) * u64::from(c.z))
        };
        let colored = !full.colors.is_empty();
        let mut of_cube: HashMap<u64, u32> = HashMap::new();
        // per merged vertex: sums of position, normal and colour, and the count
        let mut sums: Vec<(Vec3, Vec3, Vec4, u32)> = Vec::new();
        let merged: Vec<u32> = full
            .positions
            .iter()
            .enumerate()
            .map(|(i, &p)| {
                let k = match of_cube.entry(cube(p)) {
                    Entry::Occupied(e) => *e.get(),
                    Entry::Vacant(e) => {
                        sums.push((Vec3::ZERO, Vec3::ZERO, Vec4::ZERO, 0));
                        *e.insert(sums.len() as u32 - 1)
                    }
                };
                let s = &mut sums[k as usize];
                s.0 += p;
                s.1 += full.normals.get(i).copied().unwrap_or(Vec3::ZERO);
                if colored {
                    s.2 += full.colors[i];
                }
                s.3 += 1;
                k
            })
            .collect();
        let mut seen = std::collections::HashSet::new();
        let mut indices = Vec::new();
        for t in full.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| merged[i as usize]);
            if a == b || b == c || a == c {
                continue;
            }
            // the same turn from its smallest corner
            let turn = if a < b && a < c {
                [a, b, c]
            } else if b < c {
                [b, c, a]
            } else {
                [c, a, b]
            };
            if seen.insert(turn) {
                indices.extend(turn);
            }
        }
        let positions: Vec<Vec3> = sums.iter().map(|s| s.0 / s.3 as f32).collect();
        let mut normals: Vec<Vec3> = sums.iter().map(|s| s.1.normalize_or_zero()).collect();
        if normals.contains(&Vec3::ZERO) {
            let smooth = smooth_normals(&positions, &indices);
            for (n, s) in normals.iter_mut().zip(smooth) {
                if *n == Vec3::ZERO {
                    *n = s;
                }
            }
        }
        let colors: Vec<Vec4> = if colored {
            sums.iter().map(|s| s.2 / s.3 as f32).collect()
        } else {
            Vec::new()
        };
        let mesh = Mesh {
            positions,
            normals,
            indices,
            colors,
        };
        let error = self.measure(&merged, &mesh, side);
        Level { cells, mesh, error }
    }

    /// What merging vertex `i` of the whole mesh into `level`'s vertex `merged[i]` changed.
    fn measure(&self, merged: &[u32], level: &Mesh, cube: f32) -> LevelError {
        let full = &*self.mesh;
        let open = &self.places().open;
        let fans = Fans::of(level);
        let mut error = LevelError {
            cube,
            off_surface: 0.0,
            normal_spread: 0.0,
            color_spread: 0.0,
        };
        for (i, (&p, &k)) in full.positions.iter().zip(merged).enumerate() {
            let k = k as usize;
            let moved = level.positions[k] - p;
            let off = if open[i] {
                moved.length()
            } else {
                fans.planes(k)
                    .map(|n| moved.dot(n).abs())
                    .reduce(f32::min)
                    .unwrap_or_else(|| moved.length())
            };
            let normal = full.normals.get(i).copied().unwrap_or(Vec3::ZERO);
            let spread = if normal == Vec3::ZERO {
                std::f32::consts::PI
            } else {
                normal.angle_between(level.normals[k])
            };
            error.off_surface = error.off_surface.max(off);
            error.normal_spread = error.normal_spread.max(spread);
            if let (Some(c), Some(m)) = (full.colors.get(i), level.colors.get(k)) {
                error.color_spread = error.color_spread.max((*c - *m).abs().max_element());
            }
        }
        error
    }
}

/// The unit normals of the triangles around each vertex of a mesh (degenerate triangles
/// left out), in one array a vertex after another.
struct Fans {
    /// `normals[starts[v]..starts[v + 1]]` are vertex `v`'s.
    starts: Vec<u32>,
    normals: Vec<Vec3>,
}

impl Fans {
    fn of(mesh: &Mesh) -> Fans {
        let faces: Vec<([u32; 3], Vec3)> = mesh
            .indices
            .chunks_exact(3)
            .filter_map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]];
                let [pa, pb, pc] = [a, b, c].map(|i| mesh.positions[i as usize]);
                let n = (pb - pa).cross(pc - pa).try_normalize()?;
                Some(([a, b, c], n))
            })
            .collect();
        let mut starts = vec![0u32; mesh.positions.len() + 1];
        for (corners, _) in &faces {
            for &v in corners {
                starts[v as usize + 1] += 1;
            }
        }
        for v in 0..mesh.positions.len() {
            starts[v + 1] += starts[v];
        }
        let mut filled = starts.clone();
        let mut normals = vec![Vec3::ZERO; faces.len() * 3];
        for (corners, n) in &faces {
            for &v in corners {
                normals[filled[v as usize] as usize] = *n;
                filled[v as usize] += 1;
            }
        }
        Fans { starts, normals }
    }

    /// The normals of the triangles around vertex `v`.
    fn planes(&self, v: usize) -> impl Iterator<Item = Vec3> + '_ {
        self.normals[self.starts[v] as usize..self.starts[v + 1] as usize]
            .iter()
            .copied()
    }
}

/// What the places of a mesh's vertices say: vertices within a millionth of the mesh's size
/// of each other are at one place (a seam of split normals or colours, a pole made of many
/// vertices, is not an edge of the surface).
#[derive(Debug, Clone)]
struct Places {
    /// Whether each vertex lies on an edge that one triangle alone uses.
    open: Vec<bool>,
    /// See [`Clustering::least_error`].
    least: LevelError,
}

impl Places {
    /// Where the surface closes around a vertex, the far ends of the edges that leave it
    /// (`v` to `x` in a triangle's turn) are the far ends of the edges that reach it (`y`
    /// to `v`), one each; at an open edge, or where neighbouring triangles turn opposite
    /// ways, they are not. So each place sums a hash of each end both ways (wrapping) and
    /// is open where the sums differ: linear in the mesh, and a vertex wrongly taken for
    /// closed would need two sums of 64-bit hashes to agree by chance. Finding the places
    /// sorts the positions, `O(n log n)`.
    fn of(mesh: &Mesh) -> Places {
        let n = mesh.positions.len();
        // positions rounded to a grid of a millionth of the size: a point made twice in
        // single precision (a pole, a seam) lands on the same grid point
        let (lo, hi) = mesh.bounding_box();
        let step = f64::from((hi - lo).max_element()).max(f64::from(f32::MIN_POSITIVE))
            / f64::from(1u32 << 20);
        let mut keyed: Vec<([i64; 3], u32)> = mesh
            .positions
            .iter()
            .zip(0..)
            .map(|(p, i)| {
                (
                    p.to_array().map(|c| (f64::from(c) / step).round() as i64),
                    i,
                )
            })
            .collect();
        keyed.sort_unstable();
        let mut place = vec![0u32; n];
        let mut least = LevelError {
            cube: 0.0,
            off_surface: 0.0,
            normal_spread: 0.0,
            color_spread: 0.0,
        };
        let normal = |i: u32| mesh.normals.get(i as usize).copied().unwrap_or(Vec3::ZERO);
        for run in keyed.chunk_by(|a, b| a.0 == b.0) {
            let first = run[0].1;
            for &(_, i) in run {
                place[i as usize] = first;
                // for any merged normal m, angle(a, b) <= angle(a, m) + angle(m, b)
                let (a, b) = (normal(first), normal(i));
                let spread = if a == Vec3::ZERO || b == Vec3::ZERO {
                    std::f32::consts::PI
                } else {
                    0.5 * a.angle_between(b)
                };
                least.normal_spread = least.normal_spread.max(spread);
                if let (Some(a), Some(b)) =
                    (mesh.colors.get(first as usize), mesh.colors.get(i as usize))
                {
                    least.color_spread =
                        least.color_spread.max(0.5 * (*a - *b).abs().max_element());
                }
            }
        }
        // SplitMix64's finalizer: neighbouring numbers get unrelated hashes
        let hash = |x: u32| {
            let mut z = u64::from(x).wrapping_add(0x9e37_79b9_7f4a_7c15);
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        let mut leaving = vec![0u64; n];
        let mut reaching = vec![0u64; n];
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| place[i as usize]);
            for (from, to) in [(a, b), (b, c), (c, a)] {
                if from != to {
                    leaving[from as usize] = leaving[from as usize].wrapping_add(hash(to));
                    reaching[to as usize] = reaching[to as usize].wrapping_add(hash(from));
                }
            }
        }
        let open = place
            .iter()
            .map(|&w| leaving[w as usize] != reaching[w as usize])
            .collect();
        Places { open, least }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn level(mesh: Mesh, cells: u32) -> Level {
        Clustering::new(Arc::new(mesh)).level(cells)
    }

    #[test]
    fn clustering_keeps_the_shape_within_a_cube_and_drops_triangles() {
        let sphere = Mesh::uv_sphere(200).painted(Vec4::new(0.2, 0.4, 0.6, 1.0));
        let full = sphere.triangle_count();
        let clustering = Clustering::new(Arc::new(sphere.clone()));
        let mut last = 0;
        for cells in [8, 32, 128] {
            let Level { mesh: c, error, .. } = clustering.level(cells);
            let reach = 3f32.sqrt() * sphere.size() / cells as f32;
            // on the unit sphere every merged vertex is within a cube of the surface, and
            // within the measured error of it
            for p in &c.positions {
                assert!((p.length() - 1.0).abs() <= reach, "{p} at {cells} cells");
                assert!(
                    (p.length() - 1.0).abs() <= error.off_surface + 1e-6,
                    "{p} at {cells} cells: {error:?}"
                );
            }
            for n in &c.normals {
                assert!((n.length() - 1.0).abs() < 1e-5);
            }
            assert_eq!(c.colors.len(), c.positions.len());
            let paint = Vec4::new(0.2, 0.4, 0.6, 1.0);
            assert!(
                c.colors
                    .iter()
                    .all(|k| (*k - paint).abs().max_element() < 1e-4)
            );
            assert!(error.color_spread < 1e-4);
            assert!(c.indices.iter().all(|&i| (i as usize) < c.positions.len()));
            let n = c.triangle_count();
            assert!(
                n > last && n < full,
                "{n} triangles at {cells} cells ({full} in all)"
            );
            last = n;
        }
        // fine enough cubes keep every triangle (only the poles' coincident vertices merge)
        let small = Mesh::uv_sphere(8);
        let same = level(small.clone(), 1 << 16);
        assert_eq!(same.mesh.triangle_count(), small.triangle_count());
    }

    #[test]
    fn a_smooth_closed_surface_moves_off_itself_by_its_sag_not_its_cubes() {
        // the sphere's curvature is 1: a point within w of a vertex stands at most w² / 2 off
        // its tangent plane, and every vertex of a cube is within its diagonal w of the mean
        for cells in [16, 64] {
            let e = level(Mesh::uv_sphere(300), cells).error;
            let w = 3f32.sqrt() * e.cube;
            assert!(e.off_surface <= w * w / 2.0, "{cells}: {e:?}");
            assert!(e.off_surface < 0.1 * e.cube, "{cells}: {e:?}");
            // normals turn by about the patch's width in radians
            assert!(e.normal_spread <= 1.5 * w, "{cells}: {e:?}");
        }
    }

    /// A square sheet in the plane `y = 0` of `n x n` quads, normals `+Y`.
    fn sheet(n: u32) -> Mesh {
        let mut positions = Vec::new();
        for i in 0..=n {
            for j in 0..=n {
                positions.push(Vec3::new(i as f32 / n as f32, 0.0, j as f32 / n as f32));
            }
        }
        let mut indices = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let a = i * (n + 1) + j;
                let (b, c, d) = (a + 1, a + n + 1, a + n + 2);
                indices.extend([a, b, c, b, d, c]);
            }
        }
        Mesh {
            normals: vec![Vec3::Y; positions.len()],
            positions,
            indices,
            colors: Vec::new(),
        }
    }

    #[test]
    fn an_open_edge_counts_its_whole_move() {
        // a flat sheet's vertices slide within its plane: inside it that changes nothing,
        // but its edge draws in, which a picture shows
        let e = level(sheet(100), 8).error;
        assert_eq!(e.normal_spread, 0.0);
        assert!(
            e.off_surface > 0.25 * e.cube && e.off_surface <= 3f32.sqrt() * e.cube,
            "{e:?}"
        );
        // a seam of split vertices is no edge: two sheets facing away from each other
        // closed into a thin box would be; here the same sheet is cut in two halves whose
        // touching vertices are repeated, and the seam's vertices must not count as open
        let whole = sheet(4);
        let open = Places::of(&whole).open;
        let inner = (0..whole.positions.len())
            .filter(|&i| {
                let p = whole.positions[i];
                p.x > 0.0 && p.x < 1.0 && p.z > 0.0 && p.z < 1.0
            })
            .collect::<Vec<_>>();
        assert!(inner.iter().all(|&i| !open[i]));
        assert_eq!(open.iter().filter(|&&o| o).count(), 16);
        let mut split = whole.clone();
        // repeat the vertices of the column x = 0.5 for the triangles right of it
        let column: Vec<u32> = (0..split.positions.len() as u32)
            .filter(|&i| split.positions[i as usize].x == 0.5)
            .collect();
        let mut twin = HashMap::new();
        for &i in &column {
            twin.insert(i, split.positions.len() as u32);
            split.positions.push(split.positions[i as usize]);
            split.normals.push(Vec3::Y);
        }
        for t in split.indices.chunks_exact_mut(3) {
            let right = t.iter().any(|&i| whole.positions[i as usize].x > 0.5);
            if right {
                for i in t.iter_mut() {
                    if let Some(&j) = twin.get(i) {
                        *i = j;
                    }
                }
            }
        }
        let open = Places::of(&split).open;
        let seam_open = column
            .iter()
            .chain(column.iter().map(|i| &twin[i]))
            .filter(|&&i| {
                let z = split.positions[i as usize].z;
                z > 0.0 && z < 1.0 && open[i as usize]
            })
            .count();
        assert_eq!(seam_open, 0);
    }

    #[test]
    fn a_crease_spreads_the_normals_it_merges() {
        // a box's faces meet at right angles: a cube that takes in an edge merges normals
        // 45 degrees or more from their mean
        let mut positions = Vec::new();
        let mut normals = Vec::new();
        let mut indices = Vec::new();
        for (axis, sign) in [0, 1, 2].into_iter().flat_map(|a| [(a, 1.0), (a, -1.0)]) {
            let n = Vec3::from_array(std::array::from_fn(|k| if k == axis { sign } else { 0.0 }));
            let (u, v) = (
                Vec3::from_array(std::array::from_fn(|k| f32::from(k == (axis + 1) % 3))),
                Vec3::from_array(std::array::from_fn(|k| f32::from(k == (axis + 2) % 3))),
            );
            let base = positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                positions.push(n + a * u + b * v);
                normals.push(n);
            }
            let quad = if sign > 0.0 {
                [0, 1, 2, 0, 2, 3]
            } else {
                [0, 2, 1, 0, 3, 2]
            };
            indices.extend(quad.map(|k| base + k));
        }
        let cube = Mesh {
            positions,
            normals,
            indices,
            colors: Vec::new(),
        };
        let clustering = Clustering::new(Arc::new(cube));
        let e = clustering.level(2).error;
        assert_eq!(e.cube, 1.0);
        assert!(e.normal_spread >= 45f32.to_radians(), "{e:?}");
        // every level: the corners' three normals at right angles always merge
        let least = clustering.least_error().normal_spread;
        assert!((least - 45f32.to_radians()).abs() < 1e-5, "{least}");
        for cells in [1, 8, 1 << 12] {
            assert!(clustering.level(cells).error.normal_spread >= least);
        }
        // a smooth sphere has no such places
        let sphere = Clustering::new(Arc::new(Mesh::uv_sphere(50)));
        assert!(sphere.least_error().normal_spread < 1f32.to_radians());
    }
}
