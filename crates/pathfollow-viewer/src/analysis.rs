//! What the panel shows of the methods on a path (the plots, the fallbacks, every flip),
//! made once per load or edit: on the frame for a short path, off it for a long one (a
//! thread on the desktop, a worker on the page: [`crate::platform::Analyst`]). For the
//! worker, which shares no memory with the page, a path and an analysis travel as arrays
//! of numbers ([`path_numbers`], [`Analysis::numbers`]), decoded to the same values.

use std::sync::Arc;

use pathfollow_core::compare::Along;
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::{Path, UniformCubicBSpline};

use crate::readout::{PlotLine, Plots};
use crate::state::Flips;

/// Samples a segment of the plots of twist and rotation step, at most.
const PLOT_SAMPLES_PER_SEGMENT: usize = 24;

/// Samples of the plots in all, about, where the path is long: one per segment at least
/// (the plots show 2000 of them; what a load costs must not grow 24 times the path).
const PLOT_SAMPLES: usize = 50_000;

/// The plots, fallbacks and flips of the methods on a path.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Analysis {
    pub(crate) plots: Plots,
    /// Samples of the plots.
    pub(crate) samples: usize,
    /// Fallbacks per method at the plot samples.
    pub(crate) fallbacks: Vec<(Method, usize)>,
    /// Every method's flips, as `pathfollow compare` reports them (found whatever the
    /// sampling: [`pathfollow_core::flips`]).
    pub(crate) flips: Flips,
    /// The diagonal of the curve's bounding box, the readout's scale of nearness to
    /// breaking.
    pub(crate) diagonal: f64,
}

impl Analysis {
    /// The plots, fallbacks and flips of `methods`.
    pub(crate) fn of(methods: &EveryMethod) -> Analysis {
        let path = methods.path();
        let segments = path.curve().segment_count();
        let per_segment = (PLOT_SAMPLES / segments).clamp(1, PLOT_SAMPLES_PER_SEGMENT);
        let us = path.curve().uniform_params(per_segment);
        let along = Along::new(methods, &us);
        let fallbacks = along
            .series
            .iter()
            .map(|s| (s.method, s.fallbacks))
            .collect();
        Analysis {
            plots: Plots::new(&along),
            samples: us.len(),
            fallbacks,
            flips: Arc::new(pathfollow_core::influence::flips(methods)),
            diagonal: diagonal(path),
        }
    }

    /// What a path shows before its analysis is made: no plots, fallbacks or flips.
    pub(crate) fn none_yet(path: &Path) -> Analysis {
        Analysis {
            plots: Plots::from_lines(Vec::new()),
            samples: 0,
            fallbacks: Vec::new(),
            flips: Arc::default(),
            diagonal: diagonal(path),
        }
    }

    /// `method`'s fallbacks at the plot samples.
    pub(crate) fn fallbacks_of(&self, method: Method) -> usize {
        self.fallbacks
            .iter()
            .find(|(m, _)| *m == method)
            .map_or(0, |f| f.1)
    }

    /// The analysis as numbers: the diagonal, the samples, the methods (for each: its
    /// place in [`Method::ALL`], its fallbacks, its twist line and its step line, each a
    /// count and `u, degrees` pairs), then the flips (a count and `method, u` pairs).
    #[cfg_attr(
        not(target_arch = "wasm32"),
        allow(dead_code, reason = "the page's worker sends it")
    )]
    pub(crate) fn numbers(&self) -> Vec<f64> {
        let index = |m: Method| Method::ALL.iter().position(|&a| a == m).unwrap_or(0) as f64;
        let mut out = vec![self.diagonal, self.samples as f64];
        let lines = self.plots.lines();
        out.push(lines.len() as f64);
        for (m, twist, step) in lines {
            out.push(index(*m));
            out.push(self.fallbacks_of(*m) as f64);
            for line in [twist, step] {
                out.push(line.len() as f64);
                out.extend(line.iter().flatten());
            }
        }
        out.push(self.flips.len() as f64);
        for &(m, u) in self.flips.iter() {
            out.extend([index(m), u]);
        }
        out
    }

    /// The analysis that [`Analysis::numbers`] wrote; `None` for numbers it did not write.
    #[cfg_attr(
        not(target_arch = "wasm32"),
        allow(dead_code, reason = "the page takes it from its worker")
    )]
    pub(crate) fn from_numbers(numbers: &[f64]) -> Option<Analysis> {
        let mut at = Numbers(numbers.iter());
        let (diagonal, samples) = (at.next()?, at.count()?);
        let mut lines = Vec::new();
        let mut fallbacks = Vec::new();
        for _ in 0..at.count()? {
            let m = at.method()?;
            fallbacks.push((m, at.count()?));
            let twist = at.line()?;
            let step = at.line()?;
            lines.push((m, twist, step));
        }
        let flips = (0..at.count()?)
            .map(|_| Some((at.method()?, at.next()?)))
            .collect::<Option<Vec<_>>>()?;
        Some(Analysis {
            plots: Plots::from_lines(lines),
            samples,
            fallbacks,
            flips: Arc::new(flips),
            diagonal,
        })
    }
}

/// Numbers read in order, each as what it stands for.
struct Numbers<'a>(std::slice::Iter<'a, f64>);

impl Numbers<'_> {
    fn next(&mut self) -> Option<f64> {
        self.0.next().copied()
    }

    fn count(&mut self) -> Option<usize> {
        let c = self.next()?;
        (c >= 0.0 && c.fract() == 0.0).then_some(c as usize)
    }

    fn method(&mut self) -> Option<Method> {
        Method::ALL.get(self.count()?).copied()
    }

    fn line(&mut self) -> Option<PlotLine> {
        (0..self.count()?)
            .map(|_| Some([self.next()?, self.next()?]))
            .collect()
    }
}

/// The diagonal of `path`'s curve's bounding box.
fn diagonal(path: &Path) -> f64 {
    let (lo, hi) = path.curve().bounding_box();
    (hi - lo).length()
}

/// `path` as numbers for the worker: closed (0 or 1), the count of control points, whether
/// they are tilted, their coordinates, then their tilts (degrees).
#[cfg_attr(
    not(target_arch = "wasm32"),
    allow(dead_code, reason = "the page sends it to its worker")
)]
pub(crate) fn path_numbers(path: &Path) -> Vec<f64> {
    let curve = path.curve();
    let points = curve.control_points();
    let tilt = path.tilt().map(|t| t.degrees());
    let mut out = vec![
        f64::from(u8::from(curve.is_closed())),
        points.len() as f64,
        f64::from(u8::from(tilt.is_some())),
    ];
    out.extend(points.iter().flat_map(|p| p.to_array()));
    out.extend(tilt.unwrap_or_default());
    out
}

/// The analysis of the path that [`path_numbers`] wrote (the worker's job); `None` for
/// numbers it did not write.
#[cfg_attr(
    not(target_arch = "wasm32"),
    allow(dead_code, reason = "the page's worker runs it")
)]
pub(crate) fn analyse_numbers(numbers: &[f64]) -> Option<Analysis> {
    let path = path_from_numbers(numbers)?;
    Some(Analysis::of(&EveryMethod::new(
        &path,
        &FrameOptions::default(),
    )))
}

fn path_from_numbers(numbers: &[f64]) -> Option<Path> {
    let (&closed, &n, &tilted) = (numbers.first()?, numbers.get(1)?, numbers.get(2)?);
    let n = n as usize;
    let coords = numbers.get(3..3 + 3 * n)?;
    let points = coords
        .chunks_exact(3)
        .map(|c| glam::DVec3::new(c[0], c[1], c[2]))
        .collect();
    let curve = UniformCubicBSpline::new(points, closed != 0.0).ok()?;
    if tilted != 0.0 {
        let tilts = numbers.get(3 + 3 * n..3 + 4 * n)?.to_vec();
        Path::with_tilt(curve, tilts).ok()
    } else {
        Some(Path::new(curve))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_and_its_analysis_come_back_from_their_numbers_as_they_were() {
        for (closed, tilted) in [(false, false), (true, true)] {
            let points = pathfollow_core::builtin::spiral().control_points().to_vec();
            let n = points.len();
            let curve = UniformCubicBSpline::new(points, closed).unwrap();
            let path = if tilted {
                Path::with_tilt(curve, (0..n).map(|i| i as f64 * 7.5).collect()).unwrap()
            } else {
                Path::new(curve)
            };
            let back = path_from_numbers(&path_numbers(&path)).unwrap();
            assert_eq!(back.curve().control_points(), path.curve().control_points());
            assert_eq!(back.curve().is_closed(), closed);
            assert_eq!(
                back.tilt().map(|t| t.degrees().to_vec()),
                path.tilt().map(|t| t.degrees().to_vec())
            );
            let analysis = analyse_numbers(&path_numbers(&path)).unwrap();
            assert_eq!(
                analysis,
                Analysis::of(&EveryMethod::new(&path, &FrameOptions::default()))
            );
            assert_eq!(analysis.plots.lines().len(), Method::ALL.len());
            assert_eq!(Analysis::from_numbers(&analysis.numbers()), Some(analysis));
        }
        assert_eq!(Analysis::from_numbers(&[1.0, 2.5]), None);
        assert!(path_from_numbers(&[0.0, 5.0, 0.0, 1.0]).is_none());
    }
}
