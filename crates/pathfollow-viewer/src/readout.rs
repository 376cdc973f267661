//! The readout of where the object is and how it is turned, and the live plots of each
//! method's twist against the RMF and rotation step.

use eframe::egui;
use glam::DVec3;
use pathfollow_core::Path;
use pathfollow_core::compare::Along;
use pathfollow_core::frames::{Frame, Method};
use pathfollow_render::drawing::method_color;

use super::color32;

/// Plot samples of a line at most, whatever the path's length: the plots cost the same
/// every frame on any path.
const PLOT_POINTS: usize = 2000;

/// A plot line: `[u, degrees]` points.
type PlotLine = Vec<[f64; 2]>;

/// The plots' series, thinned to at most [`PLOT_POINTS`] each once per load.
#[derive(Debug, Clone)]
pub(super) struct Plots {
    /// Per method: its twist and step lines.
    lines: Vec<(Method, PlotLine, PlotLine)>,
}

impl Plots {
    pub(super) fn new(along: &Along) -> Plots {
        let stride = along.us.len().div_ceil(PLOT_POINTS).max(1);
        let pick = |ys: &[f64]| -> Vec<[f64; 2]> {
            along
                .us
                .iter()
                .zip(ys)
                .step_by(stride)
                .map(|(&u, &y)| [u, y])
                .collect()
        };
        Plots {
            lines: along
                .series
                .iter()
                .map(|s| (s.method, pick(&s.twist_deg), pick(&s.step_deg)))
                .collect(),
        }
    }

    /// The two plots, with a line at `u_now`; every method in compare mode, else `method`
    /// and the RMF it is measured against.
    pub(super) fn ui(&self, ui: &mut egui::Ui, u_now: f64, method: Method, compare: bool) {
        for (title, twist) in [
            ("twist against rmf, degrees", true),
            ("rotation step, degrees", false),
        ] {
            ui.label(title);
            egui_plot::Plot::new(title)
                .height(120.0)
                .allow_scroll(false)
                .show(ui, |p| {
                    for (m, t, s) in &self.lines {
                        if !compare && *m != method && *m != Method::Rmf {
                            continue;
                        }
                        let points = if twist { t.clone() } else { s.clone() };
                        p.line(
                            egui_plot::Line::new(m.name(), points).color(color32(method_color(*m))),
                        );
                    }
                    p.vline(egui_plot::VLine::new("now", u_now).color(egui::Color32::GRAY));
                });
        }
    }
}

/// What the readout shows of one moment.
pub(super) struct Moment<'a> {
    pub(super) path: &'a Path,
    pub(super) u: f64,
    pub(super) frame: Frame,
    pub(super) fallbacks: usize,
    pub(super) samples: usize,
    pub(super) frame_time: f64,
}

/// The readout grid.
pub(super) fn readout(ui: &mut egui::Ui, m: &Moment<'_>) {
    let at = m.path.locate(m.u);
    let e = m.path.eval(m.u);
    let v = |v: DVec3| format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z);
    egui::Grid::new("readout").num_columns(2).show(ui, |ui| {
        let mut row = |k: &str, val: String| {
            ui.label(k);
            ui.monospace(val);
            ui.end_row();
        };
        row("segment, t", format!("{}, {:.4}", at.segment, at.t));
        row("u, s", format!("{:.4}, {:.3}", m.u, m.path.length_at(m.u)));
        row("position", v(e.position));
        row("tangent p'", v(e.d1));
        row("forward", v(m.frame.forward));
        row("up", v(m.frame.up));
        row("left", v(m.frame.left()));
        if let Some(tilt) = m.path.tilt() {
            row("tilt", format!("{:.2}°", tilt.degrees_at(m.u)));
        }
        row(
            "fallbacks",
            format!("{} of {} samples", m.fallbacks, m.samples),
        );
        row(
            "frame time",
            format!(
                "{:.1} ms ({:.0} frames/s)",
                m.frame_time * 1e3,
                1.0 / m.frame_time.max(1e-9)
            ),
        );
    });
}
