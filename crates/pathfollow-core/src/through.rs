//! Paths through given points: the control points of the assignment's uniform cubic
//! B-spline (eq. 1.2) that make its curve pass through points a person placed, and back.
//!
//! The curve at its knot `u = k` (the start of segment `k`, 0-based) is
//! `C(k) = (r[k] + 4 r[k+1] + r[k+2]) / 6`, so through points `P[0..=m]` placed at the knots
//! `u = 0, 1, …, m` give one equation each:
//!
//! - **open**: `m + 1` equations for the `m + 3` control points of `m` segments, and two end
//!   conditions: natural ends (`C''(0) = C''(m) = 0`, `r[0] - 2 r[1] + r[2] = 0`, which makes
//!   `r[1] = P[0]`) by default, or given end tangents (`C'(0) = (r[2] - r[0]) / 2`, per unit
//!   of `u`). What is left is tridiagonal in `r[1..=m+1]` and is solved by elimination
//!   (Thomas's algorithm): linear time and memory, and stable, the system being diagonally
//!   dominant.
//! - **closed**: `n` points, `n` control points, `r[k] + 4 r[k+1] + r[k+2] = 6 P[k]` with the
//!   indices wrapped: a cyclic tridiagonal system, solved as a tridiagonal one corrected by
//!   Sherman and Morrison's formula (two eliminations).
//!
//! The parameterization is uniform: each through point is reached at a whole `u`, however
//! far it is from the one before, so very unevenly spaced points make the curve overshoot
//! beside a short gap (a spline through points at the knots is as fast between close points
//! as between far ones); the control points then stray from the through points.
//! [`largest_excursion`] says how far. A tilt channel is solved the same way (natural
//! ends), so a through point's tilt is reached at that point.

use std::ops::{Add, Mul, Sub};

use glam::DVec3;

/// How an open path through points ends.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Ends {
    /// No bending at the ends: `C''` is 0 at the first and the last point.
    #[default]
    Natural,
    /// The curve's derivative `dC/du` at the first and the last point.
    Tangents {
        /// At the first point.
        start: DVec3,
        /// At the last point.
        end: DVec3,
    },
}

/// Why no curve passes through the points.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ThroughError {
    /// Too few points for a curve.
    #[error("found {found} through points, need at least {needed} for {kind} path")]
    TooFew {
        /// Points given.
        found: usize,
        /// The least a path needs (2 open, 3 closed).
        needed: usize,
        /// `an open` or `a closed`.
        kind: &'static str,
    },
    /// A point is NaN or infinite.
    #[error("through point {index} is not finite")]
    NotFinite {
        /// 0-based.
        index: usize,
    },
    /// A point repeats the one before: the curve would stop there.
    #[error(
        "through point {index} is the same as the one before: the curve would stand still between them"
    )]
    Repeated {
        /// 0-based index of the second of the two.
        index: usize,
    },
}

/// The control points of the curve through `points` (reached at `u = 0, 1, 2, …`): `m + 3`
/// for `m + 1` points on an open path, with `ends`; as many as the points on a `closed` one
/// (where `ends` is not used).
///
/// # Errors
///
/// [`ThroughError`] for fewer than 2 points (3 closed), a point not finite, or two equal
/// points in a row (the last and the first, closed, too).
///
/// # Examples
///
/// ```
/// use glam::DVec3;
/// use pathfollow_core::through::{Ends, control_points_through, points_at_knots};
///
/// let through = [DVec3::ZERO, DVec3::new(1.0, 2.0, 0.0), DVec3::new(3.0, 0.0, 1.0)];
/// let control = control_points_through(&through, false, Ends::Natural)?;
/// assert_eq!(control.len(), 5);
/// for (p, q) in points_at_knots(&control, false).iter().zip(&through) {
///     assert!(p.distance(*q) < 1e-12);
/// }
/// # Ok::<(), pathfollow_core::through::ThroughError>(())
/// ```
pub fn control_points_through(
    points: &[DVec3],
    closed: bool,
    ends: Ends,
) -> Result<Vec<DVec3>, ThroughError> {
    let needed = if closed { 3 } else { 2 };
    if points.len() < needed {
        return Err(ThroughError::TooFew {
            found: points.len(),
            needed,
            kind: if closed { "a closed" } else { "an open" },
        });
    }
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        return Err(ThroughError::NotFinite { index });
    }
    let wrap = usize::from(closed);
    if let Some(index) =
        (1..points.len() + wrap).find(|&i| points[i % points.len()] == points[i - 1])
    {
        return Err(ThroughError::Repeated {
            index: index % points.len(),
        });
    }
    Ok(if closed {
        closed_solve(points)
    } else {
        let tangents = match ends {
            Ends::Natural => None,
            Ends::Tangents { start, end } => Some((start, end)),
        };
        open_solve(points, tangents)
    })
}

/// The tilts, degrees, to give the control points of [`control_points_through`] so that the
/// tilt channel reaches `tilts` (one per through point) at the through points (natural ends
/// on an open path). The counts and finiteness are the points' to check.
#[must_use]
pub fn tilts_through(tilts: &[f64], closed: bool) -> Vec<f64> {
    if closed {
        closed_solve(tilts)
    } else {
        open_solve(tilts, None)
    }
}

/// The curve's points at its knots (`u = 0, 1, …`): `n - 2` of an open curve's `n` control
/// points, `n` of a closed one's; the through points the control points make (the reverse
/// of [`control_points_through`]). Tilts go the same way with `f64`.
#[must_use]
pub fn points_at_knots<T: Blend>(control: &[T], closed: bool) -> Vec<T> {
    let n = control.len();
    let count = if closed { n } else { n.saturating_sub(2) };
    (0..count)
        .map(|k| {
            let [a, b, c] = [k, k + 1, k + 2].map(|i| control[i % n]);
            (a + b * 4.0 + c) * (1.0 / 6.0)
        })
        .collect()
}

/// The largest distance between a through point and the control point that carries it
/// (`r[k + 1]` of `P[k]`): how far the control polygon strays from the points.
#[must_use]
pub fn largest_excursion(through: &[DVec3], control: &[DVec3]) -> f64 {
    let n = control.len();
    through
        .iter()
        .enumerate()
        .map(|(k, p)| p.distance(control[(k + 1) % n]))
        .fold(0.0, f64::max)
}

/// What the solves work on: points and tilts, blended with real weights.
pub trait Blend: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self> {}
impl<T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>> Blend for T {}

/// The open solve: `r[1..=m+1]` from the end rows and `[1 4 1] = 6 P[k]` between, then
/// `r[0]` and `r[m+2]` from the end conditions: natural ends, or the end `tangents`.
fn open_solve<T: Blend>(p: &[T], tangents: Option<(T, T)>) -> Vec<T> {
    let m = p.len() - 1;
    let (first, last) = match tangents {
        None => (([1.0, 0.0], p[0]), ([0.0, 1.0], p[m])),
        Some((start, end)) => (
            ([2.0, 1.0], p[0] * 3.0 + start),
            ([1.0, 2.0], p[m] * 3.0 - end),
        ),
    };
    let rows = m + 1;
    let (mut sub, mut diag, mut sup) = (vec![1.0; rows], vec![4.0; rows], vec![1.0; rows]);
    let mut rhs: Vec<T> = p.iter().map(|&x| x * 6.0).collect();
    (diag[0], sup[0], rhs[0]) = (first.0[0], first.0[1], first.1);
    (sub[m], diag[m], rhs[m]) = (last.0[0], last.0[1], last.1);
    let inner = thomas(&sub, &diag, &sup, rhs);
    let (r0, end) = match tangents {
        None => (
            inner[0] * 2.0 - inner[1.min(m)],
            inner[m] * 2.0 - inner[m.saturating_sub(1)],
        ),
        Some((start, end)) => (
            inner[1.min(m)] - start * 2.0,
            inner[m.saturating_sub(1)] + end * 2.0,
        ),
    };
    let mut control = Vec::with_capacity(m + 3);
    control.push(r0);
    control.extend(inner);
    control.push(end);
    control
}

/// The closed solve: `s[k-1] + 4 s[k] + s[k+1] = 6 P[k]` wrapped (`s[k] = r[k+1]`), by
/// Sherman and Morrison's formula over a tridiagonal solve, then `r` from `s`.
fn closed_solve<T: Blend>(p: &[T]) -> Vec<T> {
    let n = p.len();
    // the corners (1, top right and bottom left) moved into the diagonal: A = T + u vᵀ with
    // u = (γ, 0, …, 0, 1) and v = (1, 0, …, 0, 1/γ)
    let gamma = -4.0;
    let (sub, sup) = (vec![1.0; n], vec![1.0; n]);
    let mut diag = vec![4.0; n];
    diag[0] -= gamma;
    diag[n - 1] -= 1.0 / gamma;
    let x = thomas(&sub, &diag, &sup, p.iter().map(|&v| v * 6.0).collect());
    let mut u = vec![0.0; n];
    (u[0], u[n - 1]) = (gamma, 1.0);
    let z = thomas(&sub, &diag, &sup, u);
    let factor = (x[0] + x[n - 1] * (1.0 / gamma)) * (1.0 / (1.0 + z[0] + z[n - 1] / gamma));
    let s: Vec<T> = x
        .iter()
        .zip(&z)
        .map(|(&xi, &zi)| xi - factor * zi)
        .collect();
    (0..n).map(|k| s[(k + n - 1) % n]).collect()
}

/// Solves the tridiagonal system `sub[i] x[i-1] + diag[i] x[i] + sup[i] x[i+1] = rhs[i]`
/// (`sub[0]` and `sup[n-1]` unused) by forward elimination and back substitution.
fn thomas<T: Blend>(sub: &[f64], diag: &[f64], sup: &[f64], mut rhs: Vec<T>) -> Vec<T> {
    let n = rhs.len();
    let mut c = vec![0.0; n];
    c[0] = sup[0] / diag[0];
    rhs[0] = rhs[0] * (1.0 / diag[0]);
    for i in 1..n {
        let denominator = diag[i] - sub[i] * c[i - 1];
        c[i] = sup[i] / denominator;
        rhs[i] = (rhs[i] - rhs[i - 1] * sub[i]) * (1.0 / denominator);
    }
    for i in (0..n - 1).rev() {
        rhs[i] = rhs[i] - rhs[i + 1] * c[i];
    }
    rhs
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dense system's solution, by Gaussian elimination with partial pivoting: the
    /// reference the banded solves are checked against.
    fn dense(mut a: Vec<Vec<f64>>, mut b: Vec<DVec3>) -> Vec<DVec3> {
        let n = b.len();
        for col in 0..n {
            let pivot = (col..n)
                .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
                .unwrap();
            a.swap(col, pivot);
            b.swap(col, pivot);
            let (above, below) = a.split_at_mut(col + 1);
            let pivot_row = &above[col];
            for (offset, row) in below.iter_mut().enumerate() {
                let f = row[col] / pivot_row[col];
                for (x, p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                    *x -= f * p;
                }
                b[col + 1 + offset] = b[col + 1 + offset] - b[col] * f;
            }
        }
        let mut x = vec![DVec3::ZERO; n];
        for row in (0..n).rev() {
            let sum = (row + 1..n).fold(b[row], |sum, k| sum - x[k] * a[row][k]);
            x[row] = sum / a[row][row];
        }
        x
    }

    fn walk(n: usize, seed: u64) -> Vec<DVec3> {
        let mut state = seed;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut p = DVec3::ZERO;
        (0..n)
            .map(|_| {
                p += DVec3::new(next(), next(), next()) * 4.0 + DVec3::X;
                p
            })
            .collect()
    }

    #[test]
    fn the_open_solve_is_the_dense_one_and_its_ends_are_natural() {
        let p = walk(9, 1);
        let (m, n) = (p.len() - 1, p.len() + 2);
        // all n control points: m + 1 knot rows and two rows of C'' = 0
        let mut a = vec![vec![0.0; n]; n];
        let mut b = vec![DVec3::ZERO; n];
        for k in 0..=m {
            (a[k][k], a[k][k + 1], a[k][k + 2]) = (1.0, 4.0, 1.0);
            b[k] = p[k] * 6.0;
        }
        (a[m + 1][0], a[m + 1][1], a[m + 1][2]) = (1.0, -2.0, 1.0);
        (a[m + 2][m], a[m + 2][m + 1], a[m + 2][m + 2]) = (1.0, -2.0, 1.0);
        let reference = dense(a, b);
        let control = control_points_through(&p, false, Ends::Natural).unwrap();
        for (x, y) in control.iter().zip(&reference) {
            assert!(x.distance(*y) < 1e-12, "{x} / {y}");
        }
        let second = |k: usize| control[k] - control[k + 1] * 2.0 + control[k + 2];
        assert!(second(0).length() < 1e-12 && second(m).length() < 1e-12);
    }

    #[test]
    fn given_end_tangents_are_the_curves() {
        let p = walk(6, 2);
        let (start, end) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(-2.0, 0.5, 1.0));
        let control = control_points_through(&p, false, Ends::Tangents { start, end }).unwrap();
        let m = p.len() - 1;
        let tangent = |k: usize| (control[k + 2] - control[k]) * 0.5;
        assert!(tangent(0).distance(start) < 1e-12 && tangent(m).distance(end) < 1e-12);
        for (q, want) in points_at_knots(&control, false).iter().zip(&p) {
            assert!(q.distance(*want) < 1e-12);
        }
    }

    #[test]
    fn the_closed_solve_is_the_dense_cyclic_one() {
        for n in [3, 4, 7, 12] {
            let p = walk(n, n as u64);
            let mut a = vec![vec![0.0; n]; n];
            for k in 0..n {
                a[k][k] += 1.0;
                a[k][(k + 1) % n] += 4.0;
                a[k][(k + 2) % n] += 1.0;
            }
            let reference = dense(a, p.iter().map(|&x| x * 6.0).collect());
            let control = control_points_through(&p, true, Ends::Natural).unwrap();
            for (x, y) in control.iter().zip(&reference) {
                assert!(x.distance(*y) < 1e-11, "n {n}: {x} / {y}");
            }
        }
    }

    #[test]
    fn a_long_walk_is_reproduced_to_rounding() {
        let p = walk(100_000, 7);
        let size = p.iter().fold(0.0_f64, |s, q| s.max(q.length()));
        for closed in [false, true] {
            let control = control_points_through(&p, closed, Ends::Natural).unwrap();
            let back = points_at_knots(&control, closed);
            assert_eq!(back.len(), p.len());
            let worst = back
                .iter()
                .zip(&p)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0, f64::max);
            assert!(worst < 1e-12 * size, "closed {closed}: {worst} of {size}");
        }
    }

    #[test]
    fn tilts_are_reached_at_their_points() {
        let tilts = [0.0, 30.0, -10.0, 90.0, 45.0];
        for closed in [false, true] {
            let control = tilts_through(&tilts, closed);
            for (got, want) in points_at_knots(&control, closed).iter().zip(&tilts) {
                assert!((got - want).abs() < 1e-12, "{got} / {want}");
            }
        }
    }

    #[test]
    fn bad_points_say_which() {
        let p = [DVec3::ZERO, DVec3::X, DVec3::X, DVec3::Y];
        assert_eq!(
            control_points_through(&p, false, Ends::Natural),
            Err(ThroughError::Repeated { index: 2 })
        );
        assert!(matches!(
            control_points_through(&p[..1], false, Ends::Natural),
            Err(ThroughError::TooFew { needed: 2, .. })
        ));
        let loop_back = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::ZERO];
        assert_eq!(
            control_points_through(&loop_back, true, Ends::Natural),
            Err(ThroughError::Repeated { index: 0 })
        );
        let nan = [DVec3::ZERO, DVec3::splat(f64::NAN)];
        assert_eq!(
            control_points_through(&nan, false, Ends::Natural),
            Err(ThroughError::NotFinite { index: 1 })
        );
    }
}
