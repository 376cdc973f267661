//! The path as it was before the last edit, kept until the next one: its curve over the
//! edited stretch and the object at the same place drawn faint, each method's changed
//! stretch shaded on the curve, and its plots beside the new ones.

use glam::{DMat4, DVec3};
use pathfollow_core::EveryMethod;
use pathfollow_core::frames::Method;
use pathfollow_core::influence::{EditedStretch, Influence};
use pathfollow_render::drawing::{Line, colors, method_color};

use super::readout::Plots;

/// Pieces a segment of the curve before, drawn over the edited stretch.
const GHOST_PIECES_PER_SEGMENT: usize = 16;

/// Pieces of a shaded stretch at most, whatever its length.
const SHADE_PIECES: usize = 2000;

/// The before of the last edit.
pub(super) struct BeforeEdit {
    methods: EveryMethod,
    stretch: Option<EditedStretch>,
    /// The curve before over the edited stretch, faint.
    curve: Vec<Line>,
    /// Per method, its changed stretch on the curve now, shaded in its colour.
    shaded: Vec<(Method, Vec<Line>)>,
    /// The plots before.
    pub(super) plots: Plots,
}

/// A polyline of `path` from `from` to `to` in `pieces`, as lines.
fn polyline(
    path: &pathfollow_core::Path,
    (from, to): (f64, f64),
    pieces: usize,
    color: [f32; 4],
    width: f32,
) -> Vec<Line> {
    let points: Vec<DVec3> = (0..=pieces)
        .map(|k| path.position(from + (to - from) * k as f64 / pieces as f64))
        .collect();
    points
        .windows(2)
        .map(|w| Line {
            a: w[0],
            b: w[1],
            color,
            width,
        })
        .collect()
}

impl BeforeEdit {
    /// What `before` (the methods before the gesture, with its plots) was, against what
    /// the gesture made (`now`) and what it did (`influence`).
    pub(super) fn new(
        before: EveryMethod,
        plots: Plots,
        now: &EveryMethod,
        influence: &Influence,
    ) -> BeforeEdit {
        let old = before.path().clone();
        let stretch = influence.stretch;
        let curve = stretch.map_or_else(Vec::new, |s| {
            // a segment either side, where the curves meet again
            let from = s.first_segment.saturating_sub(1) as f64;
            let to = (s.before_end + 1).min(old.curve().segment_count()) as f64;
            let pieces = ((to - from) as usize * GHOST_PIECES_PER_SEGMENT).clamp(1, SHADE_PIECES);
            polyline(&old, (from, to), pieces, colors::BEFORE_CURVE, 2.5)
        });
        let path = now.path();
        let shaded = influence
            .methods
            .iter()
            .filter_map(|m| {
                let (from, to) = if m.whole_path {
                    (0.0, path.u_max())
                } else if m.tail_roll_deg.is_some() || m.tail_inverted_from.is_some() {
                    // the tail changed too, by one roll: shaded to the end
                    (m.changed?.0, path.u_max())
                } else {
                    m.changed?
                };
                let pieces = (((to - from) * 16.0) as usize).clamp(1, SHADE_PIECES);
                let [r, g, b, _] = method_color(m.method);
                Some((
                    m.method,
                    polyline(path, (from, to), pieces, [r, g, b, 0.28], 11.0),
                ))
            })
            .collect();
        BeforeEdit {
            methods: before,
            stretch,
            curve,
            shaded,
            plots,
        }
    }

    /// The object as it was at the place of `u` (now) on the path before, for each of
    /// `methods`: the model's transforms (canonical pose to world).
    pub(super) fn ghosts(&self, methods: &[Method], u: f64) -> Vec<DMat4> {
        let old = self.methods.path();
        let u = self
            .stretch
            .and_then(|s| s.before_u(u))
            .unwrap_or(u)
            .clamp(0.0, old.u_max());
        methods
            .iter()
            .map(|&m| {
                let o = self.methods.get(m).at(u);
                DMat4::from_rotation_translation(o.rotation, old.position(u))
            })
            .collect()
    }

    /// The lines of a view of `methods`: the curve before and their changed stretches.
    pub(super) fn lines(&self, methods: &[Method]) -> Vec<Line> {
        let mut lines = self.curve.clone();
        for (m, shade) in &self.shaded {
            if methods.contains(m) {
                lines.extend_from_slice(shade);
            }
        }
        lines
    }
}
