//! The triangle mesh of the object that follows the path: one type for the file reader
//! (`pathfollow-io` fills it from OBJ), the renderer and the glTF export.
//!
//! Coordinates are the model's own, `f32` as GPUs and glTF want them; placing the mesh in
//! the world (orientation and position along the path) is done in `f64` by its users.

use glam::{Vec3, Vec4};

use crate::path::Path;

/// The size of the object relative to its path by default: its largest extent is this
/// fraction of the diagonal of the curve's bounding box (see [`Mesh::sized_for_path`]).
/// The viewer, `render` and `export` all use it, so the object looks the same in each.
pub const DEFAULT_MODEL_SIZE: f64 = 0.14;

/// The largest extent of a scene that single precision (GPUs, glTF) can carry with room to
/// spare: `f32` holds 3.4e38, and products of coordinates must stay finite too.
pub const MAX_SINGLE_PRECISION_EXTENT: f64 = 1e30;

/// The smallest nonzero extent single precision carries without losing the shape (`f32`'s
/// normal numbers reach down to 1.2e-38).
pub const MIN_SINGLE_PRECISION_EXTENT: f64 = 1e-30;

/// Whether the path (and an object sized for it) can be drawn and exported in single
/// precision: its bounding box's diagonal is 0 or within
/// [`MIN_SINGLE_PRECISION_EXTENT`]..=[`MAX_SINGLE_PRECISION_EXTENT`], and every coordinate
/// at most the largest. The engine's own `f64` math goes much further (to 1e150).
#[must_use]
pub fn fits_single_precision(path: &Path) -> bool {
    let (lo, hi) = path.curve().bounding_box();
    let diagonal = (hi - lo).length();
    let far = lo.abs().max(hi.abs()).max_element();
    far <= MAX_SINGLE_PRECISION_EXTENT
        && (diagonal == 0.0
            || (MIN_SINGLE_PRECISION_EXTENT..=MAX_SINGLE_PRECISION_EXTENT).contains(&diagonal))
}

/// A triangle mesh in the model's own coordinates.
///
/// # Examples
///
/// ```
/// use glam::Vec3;
/// use pathfollow_core::mesh::Mesh;
///
/// let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
/// let indices = vec![0, 1, 2];
/// let normals = pathfollow_core::mesh::smooth_normals(&positions, &indices);
/// let mesh = Mesh { positions, normals, indices, colors: Vec::new() };
/// assert_eq!(mesh.triangle_count(), 1);
/// assert_eq!(mesh.normals[0], Vec3::Z); // counter-clockwise seen from +Z
/// assert_eq!(mesh.centred_and_scaled(2.0).bounding_box(), (Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0)));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Three indices per triangle, counter-clockwise seen from outside where the file says so.
    pub indices: Vec<u32>,
    /// The model's own colours: linear RGBA in `0..=1` (glTF's `COLOR_0` and
    /// `baseColorFactor`, OBJ's `Kd`), one per position; empty for a mesh of one colour,
    /// which its user chooses (the renderer's model colour). A renderer multiplies them by
    /// the colour it draws the mesh in, so a coloured model is drawn in white to show them.
    pub colors: Vec<Vec4>,
}

impl Mesh {
    /// A unit UV sphere about the origin: `n + 1` rings of `n` vertices from the north pole
    /// (`+Y`) to the south, `2 n (n - 1)` triangles (none degenerate at the poles),
    /// counter-clockwise seen from outside, normals equal to positions. The benchmarks' big
    /// model (`n = 708`: 1,001,112 triangles; `bench/sphere.py` writes it as OBJ).
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::mesh::Mesh;
    ///
    /// let sphere = Mesh::uv_sphere(8);
    /// assert_eq!(sphere.triangle_count(), 2 * 8 * 7);
    /// assert!(sphere.positions.iter().all(|p| (p.length() - 1.0).abs() < 1e-6));
    /// ```
    #[must_use]
    pub fn uv_sphere(n: u32) -> Mesh {
        let mut positions = Vec::with_capacity(((n + 1) * n) as usize);
        for i in 0..=n {
            let theta = std::f32::consts::PI * i as f32 / n as f32;
            for j in 0..n {
                let phi = std::f32::consts::TAU * j as f32 / n as f32;
                positions.push(Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                ));
            }
        }
        let mut indices = Vec::with_capacity((6 * n * (n - 1)) as usize);
        for i in 0..n {
            for j in 0..n {
                let (a, b) = (i * n + j, i * n + (j + 1) % n);
                let (c, d) = (a + n, b + n);
                if i > 0 {
                    indices.extend([a, c, b]);
                }
                if i < n - 1 {
                    indices.extend([b, c, d]);
                }
            }
        }
        Mesh {
            normals: positions.clone(),
            positions,
            indices,
            colors: Vec::new(),
        }
    }

    /// The mesh in one colour, `linear` RGBA in `0..=1`, whatever colours it had (what
    /// `--model-colour` does).
    #[must_use]
    pub fn painted(mut self, linear: Vec4) -> Mesh {
        self.colors = vec![linear; self.positions.len()];
        self
    }

    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The axis-aligned bounding box of the positions (`+∞` to `-∞` for no positions).
    #[must_use]
    pub fn bounding_box(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        )
    }

    /// The largest extent of the bounding box.
    #[must_use]
    pub fn size(&self) -> f32 {
        let (lo, hi) = self.bounding_box();
        (hi - lo).max_element()
    }

    /// The mesh moved so that its bounding box is centred on the origin and scaled
    /// uniformly so that its largest extent is `size`. A mesh of no extent is only centred.
    #[must_use]
    pub fn centred_and_scaled(&self, size: f32) -> Mesh {
        let (lo, hi) = self.bounding_box();
        let centre = 0.5 * (lo + hi);
        let extent = (hi - lo).max_element();
        // a mesh of no extent (or one so small that the factor overflows) is only centred
        let k = if extent > 0.0 && (size / extent).is_finite() {
            size / extent
        } else {
            1.0
        };
        Mesh {
            positions: self.positions.iter().map(|&p| (p - centre) * k).collect(),
            ..self.clone()
        }
    }

    /// The mesh centred and scaled so that its largest extent is `fraction` of the diagonal
    /// of the curve's bounding box (`fraction` itself on a path of no extent): the size of
    /// the object relative to the path it follows.
    #[must_use]
    pub fn sized_for_path(&self, path: &Path, fraction: f64) -> Mesh {
        let (lo, hi) = path.curve().bounding_box();
        let diagonal = (hi - lo).length();
        let size = if diagonal > 0.0 {
            fraction * diagonal
        } else {
            fraction
        };
        self.centred_and_scaled(size as f32)
    }
}

/// sRGB's transfer function (IEC 61966-2-1) between linear colour components, as a mesh
/// holds them, and the encoded ones that pictures and colour codes (`#e67330`) are written
/// in; alpha stays linear. Components are clamped to `0..=1`.
///
/// # Examples
///
/// ```
/// use glam::Vec4;
/// use pathfollow_core::mesh::{linear_from_srgb, srgb_from_linear};
///
/// let mid = linear_from_srgb(Vec4::new(0.5, 0.5, 0.5, 1.0));
/// assert!((mid.x - 0.2140).abs() < 1e-4);
/// assert!((srgb_from_linear(mid) - Vec4::new(0.5, 0.5, 0.5, 1.0)).abs().max_element() < 1e-6);
/// ```
#[must_use]
pub fn srgb_from_linear(linear: Vec4) -> Vec4 {
    let encode = |c: f32| {
        let c = c.clamp(0.0, 1.0);
        if c <= 0.003_130_8 {
            12.92 * c
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        }
    };
    Vec4::new(
        encode(linear.x),
        encode(linear.y),
        encode(linear.z),
        linear.w.clamp(0.0, 1.0),
    )
}

/// The inverse of [`srgb_from_linear`]: an encoded colour (a colour code's) made linear.
#[must_use]
pub fn linear_from_srgb(encoded: Vec4) -> Vec4 {
    let decode = |c: f32| {
        let c = c.clamp(0.0, 1.0);
        if c <= 0.040_45 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    Vec4::new(
        decode(encoded.x),
        decode(encoded.y),
        decode(encoded.z),
        encoded.w.clamp(0.0, 1.0),
    )
}

/// Area-weighted vertex normals: the sum of the (unnormalized) normals of the triangles
/// around each vertex, normalized; `+Y` where that sum vanishes.
///
/// # Panics
///
/// If an index is not below `positions.len()`.
#[must_use]
pub fn smooth_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        let n = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        for i in [a, b, c] {
            sums[i] += n;
        }
    }
    sums.into_iter().map(|n| n.normalize_or(Vec3::Y)).collect()
}
