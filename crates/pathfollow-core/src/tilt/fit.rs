//! The tilt with which `rmf` follows another method's roll about the tangent
//! (`pathfollow tilt --like`, the editor's auto-bank): a least-squares fit of the points'
//! tilts to the roll between the two frames.

use crate::frames::{FrameOptions, Method, Orienter};
use crate::numerics::{BandMatrix, signed_angle_about};
use crate::{Path, UniformCubicBSpline};

/// Fit samples per segment of [`fit_like`].
pub const FIT_SAMPLES_PER_SEGMENT: usize = 16;

/// The check of [`fit_like`]: the fitted frames are compared with the target at twice the
/// fit's density (its samples and the points halfway between).
pub const CHECK_SAMPLES_PER_SEGMENT: usize = 2 * FIT_SAMPLES_PER_SEGMENT;

/// The tilt that makes `rmf` follow another method's roll ([`fit_like`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TiltFit {
    /// The tilt of each control point, degrees.
    pub degrees: Vec<f64>,
    /// The largest angle between `rmf` with the fitted tilt and the target method, degrees,
    /// over [`CHECK_SAMPLES_PER_SEGMENT`] samples a segment.
    pub worst_deg: f64,
    /// Where it is.
    pub worst_u: f64,
    /// The median of those angles, degrees: how close the fit is along most of the path.
    pub median_deg: f64,
    /// On a closed path, how far the target turns round `rmf` over the whole loop, degrees
    /// (a multiple of 360 where the target closes; a tilt that wraps with the points cannot
    /// follow what is not): 0 on an open path.
    pub loop_turn_deg: f64,
}

/// The tilt per control point with which `rmf` follows `target`'s roll about the tangent on
/// `path` (its own tilt ignored): the roll from `rmf`'s frame to `target`'s, sampled at
/// [`FIT_SAMPLES_PER_SEGMENT`] a segment and unwrapped along the path, fitted in the least
/// squares sense by the B-spline blend of the tilts (the normal equations `AᵀA θ = Aᵀr`,
/// a band of width 3, cyclic on a closed path, solved directly by band Cholesky; a closed
/// path by bordering the band with its last three unknowns). The result is checked
/// through the orienters: `rmf` on the path with the fitted tilt against `target`.
///
/// Where `target` flips (a half turn at once) or, on a closed path, winds a whole turn
/// round `rmf` (which a tilt that wraps with the points cannot), the fit cannot follow it
/// there, and [`TiltFit::worst_deg`] says so.
///
/// # Examples
///
/// ```
/// use pathfollow_core::{FrameOptions, Method, Path, builtin, tilt::fit::fit_like};
///
/// let path = Path::new(builtin::spiral());
/// let fit = fit_like(&path, Method::Banked, &FrameOptions::default());
/// assert_eq!(fit.degrees.len(), path.curve().control_points().len());
/// assert!(fit.worst_deg < 5.0, "{}", fit.worst_deg);
/// ```
#[must_use]
pub fn fit_like(path: &Path, target: Method, options: &FrameOptions) -> TiltFit {
    let level = path.without_tilt();
    let curve = level.curve();
    let closed = curve.is_closed();
    let rmf = Orienter::new(&level, Method::Rmf, options);
    let like = Orienter::new(&level, target, options);
    // the roll from rmf to the target at each sample, unwrapped, degrees
    let count = curve.segment_count() * FIT_SAMPLES_PER_SEGMENT + usize::from(!closed);
    let mut us: Vec<f64> = (0..count)
        .map(|j| j as f64 / FIT_SAMPLES_PER_SEGMENT as f64)
        .collect();
    // a closed loop's end, for its turn only: it is the start again
    if closed {
        us.push(curve.u_max());
    }
    let mut roll = rolls(&rmf, &like, &us);
    let loop_turn_deg = if closed {
        us.pop();
        let end = roll.pop().expect("the end's roll");
        end - roll[0]
    } else {
        0.0
    };
    let degrees = least_squares(curve, &us, &roll);
    let tilted = Path::with_tilt(curve.clone(), degrees.clone()).expect("one finite tilt a point");
    let fitted = Orienter::new(&tilted, Method::Rmf, options);
    let checks = curve.segment_count() * CHECK_SAMPLES_PER_SEGMENT + 1;
    let us: Vec<f64> = (0..checks)
        .map(|j| j as f64 / CHECK_SAMPLES_PER_SEGMENT as f64)
        .collect();
    let (mut worst_deg, mut worst_u) = (0.0, 0.0);
    let mut angles = Vec::with_capacity(us.len());
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for part in us.chunks(4096) {
        a.clear();
        b.clear();
        fitted.rotations_into(part, &mut a);
        like.rotations_into(part, &mut b);
        for ((qa, qb), &u) in a.iter().zip(&b).zip(part) {
            let angle = crate::numerics::rotation_angle_between(*qa, *qb).to_degrees();
            angles.push(angle);
            if angle > worst_deg {
                (worst_deg, worst_u) = (angle, u);
            }
        }
    }
    let middle = angles.len() / 2;
    let median_deg = *angles.select_nth_unstable_by(middle, f64::total_cmp).1;
    TiltFit {
        degrees,
        worst_deg,
        worst_u,
        median_deg,
        loop_turn_deg,
    }
}

/// The signed roll about the tangent from `from`'s frame to `to`'s at each of `us`
/// (increasing), degrees, unwrapped: each within a half turn of the one before.
fn rolls(from: &Orienter, to: &Orienter, us: &[f64]) -> Vec<f64> {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    from.walk().orientations_into(us, &mut a);
    to.walk().orientations_into(us, &mut b);
    let mut roll: Vec<f64> = Vec::with_capacity(us.len());
    for (oa, ob) in a.iter().zip(&b) {
        let raw = signed_angle_about(oa.frame.up, ob.frame.up, oa.frame.forward).to_degrees();
        let value = match roll.last() {
            Some(&before) => before + (raw - before + 180.0).rem_euclid(360.0) - 180.0,
            None => raw,
        };
        roll.push(value);
    }
    roll
}

/// The tilts `θ` whose blend is closest to `roll` at `us` in the least squares sense.
fn least_squares(curve: &UniformCubicBSpline, us: &[f64], roll: &[f64]) -> Vec<f64> {
    let n = curve.control_points().len();
    let closed = curve.is_closed();
    // a small closed loop couples every point with every other: one dense band
    let dense = closed && n < 8;
    let border = if closed && !dense { 3 } else { 0 };
    let m = n - border;
    let width = if dense { n - 1 } else { 3 };
    let mut band = BandMatrix::zeros(m, width);
    let mut c = vec![[0.0; 3]; m];
    let mut d = [[0.0; 3]; 3];
    let mut rhs = vec![0.0; n];
    let mut diagonal_sum = 0.0;
    for (&u, &r) in us.iter().zip(roll) {
        let at = curve.locate(u);
        let s = at.segment - 1;
        let t = at.t;
        let w = [
            (1.0 - t).powi(3) / 6.0,
            (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0,
            (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
            t * t * t / 6.0,
        ];
        // the weight of each distinct point (on a closed loop of three, one comes twice)
        let mut weights: Vec<(usize, f64)> = Vec::with_capacity(4);
        for (k, &wk) in w.iter().enumerate() {
            let i = (s + k) % n;
            match weights.iter_mut().find(|(j, _)| *j == i) {
                Some((_, sum)) => *sum += wk,
                None => weights.push((i, wk)),
            }
        }
        for &(i, wi) in &weights {
            rhs[i] += wi * r;
            diagonal_sum += wi * wi;
            for &(j, wj) in &weights {
                let v = wi * wj;
                match (i < m, j < m) {
                    (true, true) if i >= j => band.add(i, j, v),
                    (true, false) => c[i][j - m] += v,
                    (false, false) => d[i - m][j - m] += v,
                    _ => {}
                }
            }
        }
    }
    // a ridge far below the entries keeps the system definite whatever the samples
    let ridge = 1e-12 * diagonal_sum / n as f64;
    for i in 0..m {
        band.add(i, i, ridge);
    }
    for (k, row) in d.iter_mut().enumerate() {
        row[k] += ridge;
    }
    let factor = band
        .cholesky()
        .expect("the normal equations of a B-spline fit with a ridge are definite");
    if border == 0 {
        factor.solve_factored(&mut rhs);
        return rhs;
    }
    // bordered: [B C; Cᵀ D] [x; z] = [r1; r2], with S = D - Cᵀ B⁻¹ C
    let mut y = rhs[..m].to_vec();
    factor.solve_factored(&mut y);
    let columns: Vec<Vec<f64>> = (0..3)
        .map(|k| {
            let mut x: Vec<f64> = c.iter().map(|row| row[k]).collect();
            factor.solve_factored(&mut x);
            x
        })
        .collect();
    let mut schur = BandMatrix::zeros(3, 2);
    let mut g = [0.0; 3];
    for a in 0..3 {
        let ct_y: f64 = c.iter().zip(&y).map(|(row, yi)| row[a] * yi).sum();
        g[a] = rhs[m + a] - ct_y;
        for b in 0..=a {
            let ct_x: f64 = c.iter().zip(&columns[b]).map(|(row, xi)| row[a] * xi).sum();
            schur.add(a, b, d[a][b] - ct_x);
        }
    }
    schur
        .cholesky()
        .expect("a Schur complement of a definite matrix is definite")
        .solve_factored(&mut g);
    let mut theta: Vec<f64> = (0..m)
        .map(|i| y[i] - (0..3).map(|k| columns[k][i] * g[k]).sum::<f64>())
        .collect();
    theta.extend(g);
    theta
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fit_recovers_a_tilt_that_rmf_with_it_has() {
        // the target is rmf with a known tilt: the fit finds that tilt again
        for closed in [false, true] {
            for n in [6, 9, 40] {
                let points = crate::builtin::random_walk(n, 0x1234_5678, 1.0);
                let curve = UniformCubicBSpline::new(points, closed).unwrap();
                let known: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin() * 80.0).collect();
                let tilted = Path::with_tilt(curve.clone(), known.clone()).unwrap();
                let options = FrameOptions::default();
                let target = Orienter::new(&tilted, Method::Rmf, &options);
                let level = Path::new(curve.clone());
                let rmf = Orienter::new(&level, Method::Rmf, &options);
                let us: Vec<f64> = (0..curve.segment_count() * 16 + usize::from(!closed))
                    .map(|j| j as f64 / 16.0)
                    .collect();
                let roll = rolls(&rmf, &target, &us);
                let theta = least_squares(&curve, &us, &roll);
                // the rolls are the known blend (up to a whole turn), and so the fit is it
                let offset = (theta[0] - known[0]) / 360.0;
                assert!(
                    (offset - offset.round()).abs() < 1e-9,
                    "{closed} {n}: {offset}"
                );
                for (a, b) in theta.iter().zip(&known) {
                    assert!(
                        (a - b - offset.round() * 360.0).abs() < 1e-6,
                        "{closed} {n}: {a} vs {b}"
                    );
                }
            }
        }
    }
}
