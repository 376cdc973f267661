//! Numerics shared by the curve, the arc length and the frames (as kurbo's `common.rs`):
//! the stable quadratic formula, the Gauss-Legendre table, angles between vectors and
//! rotations, quaternion sign continuity, and the thresholds that say when a vector is
//! zero.

use glam::{DQuat, DVec3};

/// A squared length below which a direction vector counts as zero (a length below
/// `1e-12`). Direction math runs on vectors rescaled by a power of two to order one
/// ([`UniformCubicBSpline::direction_scale`](crate::UniformCubicBSpline::direction_scale)),
/// so this is a relative threshold, the same for a path in millimetres or light years.
pub const TINY_SQUARED_LENGTH: f64 = 1e-24;

/// Probes a segment where a search walks the curve for a place that is well defined
/// (the first binormal, the heading at a stationary point, the stretches where the Frenet
/// frame is undefined): steps of `1/64` in `u`.
pub const PROBES_PER_SEGMENT: usize = 64;

/// The 8-point Gauss-Legendre rule on `[-1, 1]`: the positive nodes `x_i` (the others are
/// `-x_i`) and their weights `w_i`; `∫_{-1}^{1} f ≈ Σ w_i (f(x_i) + f(-x_i))`, exact for
/// polynomials of degree 15. Values from Abramowitz and Stegun, *Handbook of Mathematical
/// Functions*, Table 25.4
/// (<https://personal.math.ubc.ca/~cbm/aands/page_916.htm>), to double precision.
pub const GAUSS_LEGENDRE_8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// Real roots of `a t² + b t + c` (a linear equation too, when `a` vanishes), in no
/// particular order; a double root appears twice.
///
/// Coefficients are normalized by the largest first; a discriminant that is negative by
/// rounding only (a double root) counts as zero. The roots come from the stable form
/// `q = -(b + sign(b) √(b² - 4ac)) / 2`, `t = q / a` and `t = c / q`, which never
/// subtracts nearly equal numbers (Press et al., *Numerical Recipes*, 3rd ed., §5.6;
/// Goldberg, [What every computer scientist should know about floating-point
/// arithmetic](https://doi.org/10.1145/103162.103163), 1991, §1.4).
///
/// # Examples
///
/// ```
/// use pathfollow_core::numerics::quadratic_roots;
///
/// let mut r = quadratic_roots(1.0, -3.0, 2.0); // (t - 1)(t - 2)
/// r.sort_by(f64::total_cmp);
/// assert!((r[0] - 1.0).abs() < 1e-15 && (r[1] - 2.0).abs() < 1e-15);
/// assert_eq!(quadratic_roots(0.0, 2.0, -1.0), [0.5]);
/// assert!(quadratic_roots(1.0, 0.0, 1.0).is_empty());
/// ```
#[must_use]
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return Vec::new();
    }
    let (a, b, c) = (a / scale, b / scale, c / scale);
    if a.abs() < 1e-14 {
        return if b.abs() > 1e-14 {
            vec![-c / b]
        } else {
            Vec::new()
        };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < -1e-12 {
        return Vec::new();
    }
    let q = -0.5 * (b + b.signum() * disc.max(0.0).sqrt());
    if q == 0.0 {
        return vec![0.0];
    }
    vec![q / a, c / q]
}

/// The angle between two vectors in radians, in `[0, π]`: `atan2(|a × b|, a·b)`, accurate
/// for small and nearly opposite angles, where `acos` of the dot product loses half its
/// digits. Neither vector needs to be a unit vector.
///
/// # Examples
///
/// ```
/// use glam::DVec3;
/// use pathfollow_core::numerics::angle_between_vectors;
///
/// let a = angle_between_vectors(DVec3::X, DVec3::new(1.0, 1.0, 0.0));
/// assert!((a - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
/// ```
#[must_use]
pub fn angle_between_vectors(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// The angle of the rotation `a⁻¹ b` in radians, in `[0, π]`: how far apart two
/// orientations are, whichever sign either unit quaternion has.
///
/// # Examples
///
/// ```
/// use glam::{DQuat, DVec3};
/// use pathfollow_core::numerics::rotation_angle_between;
///
/// let a = DQuat::from_axis_angle(DVec3::Y, 0.2);
/// let b = DQuat::from_axis_angle(DVec3::Y, 0.9);
/// assert!((rotation_angle_between(a, b) - 0.7).abs() < 1e-14);
/// assert!((rotation_angle_between(a, -b) - 0.7).abs() < 1e-14);
/// ```
#[must_use]
pub fn rotation_angle_between(a: DQuat, b: DQuat) -> f64 {
    let d = a.conjugate() * b;
    2.0 * d.xyz().length().atan2(d.w.abs())
}

/// `angle` (radians) as the same turn in `(-π, π]`.
///
/// # Examples
///
/// ```
/// use pathfollow_core::numerics::wrap_angle;
/// use std::f64::consts::PI;
///
/// assert!((wrap_angle(1.5 * PI) + 0.5 * PI).abs() < 1e-15);
/// assert_eq!(wrap_angle(PI), PI);
/// ```
#[must_use]
pub fn wrap_angle(angle: f64) -> f64 {
    let a = angle.rem_euclid(std::f64::consts::TAU);
    if a > std::f64::consts::PI {
        a - std::f64::consts::TAU
    } else {
        a
    }
}

/// The signed angle from `a` to `b` about the unit `axis`, radians in `(-π, π]`: positive
/// where turning `a` towards `b` is a right-handed turn about `axis`. Meant for `a` and `b`
/// perpendicular to `axis` (the parts along it are ignored).
///
/// # Examples
///
/// ```
/// use glam::DVec3;
/// use pathfollow_core::numerics::signed_angle_about;
///
/// let quarter = std::f64::consts::FRAC_PI_2;
/// assert!((signed_angle_about(DVec3::X, DVec3::Y, DVec3::Z) - quarter).abs() < 1e-15);
/// assert!((signed_angle_about(DVec3::Y, DVec3::X, DVec3::Z) + quarter).abs() < 1e-15);
/// ```
#[must_use]
pub fn signed_angle_about(a: DVec3, b: DVec3, axis: DVec3) -> f64 {
    debug_assert!(
        (axis.length_squared() - 1.0).abs() < 1e-9,
        "the axis must be a unit vector, got {axis}"
    );
    a.cross(b).dot(axis).atan2(a.dot(b))
}

/// `q` or `-q` (the same rotation), whichever lies on the hemisphere of `reference`
/// (`q · reference >= 0`): consecutive keys of an animation must agree in sign for
/// interpolation to take the short way. Branch-free, as the sign changes unpredictably on
/// curvy paths.
///
/// # Examples
///
/// ```
/// use glam::{DQuat, DVec3};
/// use pathfollow_core::numerics::same_hemisphere;
///
/// let q = DQuat::from_axis_angle(DVec3::Z, 0.3);
/// assert_eq!(same_hemisphere(-q, q), q);
/// assert_eq!(same_hemisphere(q, q), q);
/// ```
#[must_use]
#[inline]
pub fn same_hemisphere(q: DQuat, reference: DQuat) -> DQuat {
    q * 1f64.copysign(reference.dot(q))
}

/// A symmetric positive definite band matrix: `n` rows, entries `a[i][j]` zero where
/// `|i - j| > width`, stored by rows as the lower band (`width + 1` numbers a row, the
/// diagonal last). Solved directly by its Cholesky factor `L Lᵀ` (Golub and Van Loan,
/// *Matrix Computations*, 4th ed., §4.3.5, the band Cholesky algorithm): time
/// `O(n · width²)`, no memory beyond the band.
#[derive(Debug, Clone, PartialEq)]
pub struct BandMatrix {
    n: usize,
    width: usize,
    /// Row `i`, column `j` (`i - width <= j <= i`) at `i * (width + 1) + width - (i - j)`.
    lower: Vec<f64>,
}

impl BandMatrix {
    /// The `n × n` zero matrix of band `width`.
    #[must_use]
    pub fn zeros(n: usize, width: usize) -> Self {
        Self {
            n,
            width,
            lower: vec![0.0; n * (width + 1)],
        }
    }

    #[inline]
    fn index(&self, i: usize, j: usize) -> usize {
        debug_assert!(j <= i && i - j <= self.width, "({i}, {j}) outside the band");
        i * (self.width + 1) + self.width - (i - j)
    }

    /// Adds `value` to entries `(i, j)` and `(j, i)` (once on the diagonal); `|i - j|` must
    /// be within the band.
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        let k = self.index(i, j);
        self.lower[k] += value;
    }

    /// Entry `(i, j)`.
    #[must_use]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j > self.width {
            return 0.0;
        }
        self.lower[self.index(i, j)]
    }

    /// The Cholesky factor, in place; `None` where the matrix is not (numerically)
    /// positive definite.
    #[must_use]
    pub fn cholesky(mut self) -> Option<Self> {
        let w = self.width;
        for i in 0..self.n {
            let lo = i.saturating_sub(w);
            for j in lo..=i {
                let mut sum = self.lower[self.index(i, j)];
                for k in lo.max(j.saturating_sub(w))..j {
                    sum -= self.lower[self.index(i, k)] * self.lower[self.index(j, k)];
                }
                let k = self.index(i, j);
                if i == j {
                    if sum.is_nan() || sum <= 0.0 || sum.is_infinite() {
                        return None;
                    }
                    self.lower[k] = sum.sqrt();
                } else {
                    self.lower[k] = sum / self.lower[self.index(j, j)];
                }
            }
        }
        Some(self)
    }

    /// Solves `L Lᵀ x = b` in place, `self` being a factor from
    /// [`cholesky`](Self::cholesky).
    pub fn solve_factored(&self, b: &mut [f64]) {
        let w = self.width;
        for i in 0..self.n {
            let lo = i.saturating_sub(w);
            let sum = (lo..i).fold(b[i], |sum, k| sum - self.lower[self.index(i, k)] * b[k]);
            b[i] = sum / self.lower[self.index(i, i)];
        }
        for i in (0..self.n).rev() {
            let hi = (i + w + 1).min(self.n);
            let sum = (i + 1..hi).fold(b[i], |sum, k| sum - self.lower[self.index(k, i)] * b[k]);
            b[i] = sum / self.lower[self.index(i, i)];
        }
    }
}

/// Eigenvalues and unit eigenvectors of the symmetric 3×3 matrix `m`, largest eigenvalue
/// first, by the cyclic Jacobi method (Golub and Van Loan, *Matrix Computations*, 4th ed.,
/// §8.5): plane rotations zero the off-diagonal entries one by one until they vanish to
/// rounding. The eigenvectors are orthonormal and right-handed (`v0 × v1 = v2`).
///
/// # Examples
///
/// ```
/// use glam::{DMat3, DVec3};
/// use pathfollow_core::numerics::symmetric_eigen;
///
/// let m = DMat3::from_cols(DVec3::new(2.0, 1.0, 0.0), DVec3::new(1.0, 2.0, 0.0), DVec3::Z);
/// let [(l0, v0), (l1, _), (l2, _)] = symmetric_eigen(m);
/// assert!((l0 - 3.0).abs() < 1e-12 && (l1 - 1.0).abs() < 1e-12 && (l2 - 1.0).abs() < 1e-12);
/// assert!((m * v0 - v0 * l0).length() < 1e-12);
/// ```
#[must_use]
#[allow(clippy::needless_range_loop)] // the rotation reads two rows of `a` at each index
pub fn symmetric_eigen(m: glam::DMat3) -> [(f64, DVec3); 3] {
    let mut a = m.to_cols_array_2d(); // a[col][row], symmetric
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]; // columns
    for _sweep in 0..32 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let scale = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= f64::EPSILON * scale * 1e-3 || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            // the rotation that zeroes a[p][q]: tan 2θ = 2 a_pq / (a_qq - a_pp)
            let theta = 0.5 * (2.0 * a[p][q]).atan2(a[q][q] - a[p][p]);
            let (s, c) = theta.sin_cos();
            for k in 0..3 {
                let (akp, akq) = (a[p][k], a[q][k]);
                a[p][k] = c * akp - s * akq;
                a[q][k] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[k][p], a[k][q]);
                a[k][p] = c * apk - s * aqk;
                a[k][q] = s * apk + c * aqk;
            }
            for col in &mut v {
                let (vp, vq) = (col[p], col[q]);
                col[p] = c * vp - s * vq;
                col[q] = s * vp + c * vq;
            }
        }
    }
    // v holds the rotation's rows: the eigenvectors are its rows, read by columns
    let mut pairs: Vec<(f64, DVec3)> = (0..3)
        .map(|i| (a[i][i], DVec3::new(v[0][i], v[1][i], v[2][i]).normalize()))
        .collect();
    pairs.sort_by(|x, y| y.0.total_cmp(&x.0));
    let (l0, v0) = pairs[0];
    let (l1, v1) = pairs[1];
    let v1 = (v1 - v0 * v0.dot(v1)).normalize();
    [(l0, v0), (l1, v1), (pairs[2].0, v0.cross(v1))]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_cholesky_solves_what_a_dense_solve_solves() {
        // a random SPD band matrix: B Bᵀ of a random lower band, plus the identity
        let n = 40;
        let w = 3;
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let b: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| if j <= i && i - j <= w { next() } else { 0.0 })
                    .collect()
            })
            .collect();
        let mut a = BandMatrix::zeros(n, w);
        let mut dense = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..n {
                let v: f64 =
                    (0..n).map(|k| b[i][k] * b[j][k]).sum::<f64>() + if i == j { 1.0 } else { 0.0 };
                dense[i][j] = v;
                if j <= i && i - j <= w {
                    a.add(i, j, v);
                }
            }
        }
        let x_true: Vec<f64> = (0..n).map(|_| next()).collect();
        let mut rhs: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| dense[i][j] * x_true[j]).sum())
            .collect();
        assert_eq!(a.get(5, 2), dense[5][2]);
        assert_eq!(a.get(0, 9), 0.0);
        a.cholesky().unwrap().solve_factored(&mut rhs);
        for (x, t) in rhs.iter().zip(&x_true) {
            assert!((x - t).abs() < 1e-12, "{x} vs {t}");
        }
        // not positive definite
        let mut bad = BandMatrix::zeros(2, 1);
        bad.add(0, 0, 1.0);
        bad.add(1, 0, 2.0);
        bad.add(1, 1, 1.0);
        assert!(bad.cholesky().is_none());
    }

    #[test]
    fn gauss_legendre_is_exact_for_degree_15() {
        let w: f64 = GAUSS_LEGENDRE_8.iter().map(|(_, w)| w).sum::<f64>() * 2.0;
        assert!((w - 2.0).abs() < 1e-15);
        // ∫_{-1}^{1} x^14 dx = 2/15
        let s: f64 = GAUSS_LEGENDRE_8
            .iter()
            .map(|(x, w)| 2.0 * w * x.powi(14))
            .sum();
        assert!((s - 2.0 / 15.0).abs() < 1e-15);
    }

    #[test]
    fn symmetric_eigen_decomposes() {
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..200 {
            let (a, b, c, d, e, f) = (rnd(), rnd(), rnd(), rnd(), rnd(), rnd());
            let m = glam::DMat3::from_cols(
                DVec3::new(a * 10.0, b, c),
                DVec3::new(b, d * 5.0, e),
                DVec3::new(c, e, f),
            );
            let pairs = symmetric_eigen(m);
            for (l, v) in pairs {
                assert!((m * v - v * l).length() < 1e-10, "{m:?} {l} {v}");
                assert!((v.length() - 1.0).abs() < 1e-12);
            }
            assert!(pairs[0].0 >= pairs[1].0 && pairs[1].0 >= pairs[2].0);
            assert!((pairs[0].1.cross(pairs[1].1) - pairs[2].1).length() < 1e-12);
        }
    }

    #[test]
    fn quadratic_roots_are_stable() {
        // roots 1e-8 and 1e8: the naive formula loses the small one entirely
        let mut r = quadratic_roots(1.0, -(1e8 + 1e-8), 1.0);
        r.sort_by(f64::total_cmp);
        assert!((r[0] - 1e-8).abs() < 1e-22, "{r:?}");
        assert!((r[1] - 1e8).abs() < 1e-6, "{r:?}");
        // a double root, negative discriminant by rounding
        let r = quadratic_roots(1.0, -0.2, 0.01);
        assert_eq!(r.len(), 2);
        assert!(r.iter().all(|t| (t - 0.1).abs() < 1e-8), "{r:?}");
        assert!(quadratic_roots(0.0, 0.0, 1.0).is_empty());
        assert!(quadratic_roots(0.0, 0.0, 0.0).is_empty());
    }
}
