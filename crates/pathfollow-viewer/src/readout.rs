//! The readout of where the object is and how it is turned, and the live plots of each
//! method's twist against the RMF and rotation step.

use eframe::egui;
use glam::{DQuat, DVec3};
use pathfollow_core::Path;
use pathfollow_core::compare::Along;
use pathfollow_core::forms::{EulerSequence, axis_angle, dcm};
use pathfollow_core::frames::{Frame, Method};
use pathfollow_render::drawing::method_color;

use super::color32;

/// Plot samples of a line at most, whatever the path's length: the plots cost the same
/// every frame on any path.
const PLOT_POINTS: usize = 2000;

/// Flip markers on the twist plot at most (a long path has thousands).
const FLIP_MARKS: usize = 300;

/// A plot line: `[u, degrees]` points.
pub(super) type PlotLine = Vec<[f64; 2]>;

/// The plots' series, thinned to at most [`PLOT_POINTS`] each once per load.
#[derive(Debug, Clone, PartialEq)]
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

    /// Plots of these lines: per method, its twist and step lines.
    pub(super) fn from_lines(lines: Vec<(Method, PlotLine, PlotLine)>) -> Plots {
        Plots { lines }
    }

    /// Per method, its twist and step lines.
    pub(super) fn lines(&self) -> &[(Method, PlotLine, PlotLine)] {
        &self.lines
    }

    /// The two plots, with a line at `u_now`; every method in compare mode, else `method`
    /// and the RMF it is measured against, and the shown methods' `flips` marked on the
    /// twist plot (`compare`'s: [`pathfollow_core::influence::flips`]).
    /// `before`: the plots before the last edit, their twist drawn faint beside the new.
    pub(super) fn ui(
        &self,
        ui: &mut egui::Ui,
        (u_now, method, compare): (f64, Method, bool),
        flips: &[pathfollow_core::influence::FlipAt],
        before: Option<&Plots>,
    ) {
        for (title, twist) in [
            ("twist against rmf, degrees", true),
            ("rotation step, degrees", false),
        ] {
            ui.label(title);
            egui_plot::Plot::new(title)
                .height(120.0)
                .allow_scroll(false)
                .show(ui, |p| {
                    let shown = |m: &Method| compare || *m == method || *m == Method::Rmf;
                    if twist && let Some(before) = before {
                        for (m, t, _) in before.lines.iter().filter(|l| shown(&l.0)) {
                            let faint = color32(method_color(*m)).gamma_multiply(0.35);
                            p.line(
                                egui_plot::Line::new(format!("{} before", m.name()), t.clone())
                                    .color(faint),
                            );
                        }
                    }
                    for (m, t, s) in &self.lines {
                        if !shown(m) {
                            continue;
                        }
                        let points = if twist { t.clone() } else { s.clone() };
                        p.line(
                            egui_plot::Line::new(m.name(), points).color(color32(method_color(*m))),
                        );
                    }
                    if twist {
                        // the flips as markers on the axis, a few hundred at most
                        let marks: Vec<&(Method, f64)> =
                            flips.iter().filter(|(m, _)| shown(m)).collect();
                        let stride = marks.len().div_ceil(FLIP_MARKS).max(1);
                        for &&(m, u) in marks.iter().step_by(stride) {
                            p.points(
                                egui_plot::Points::new(
                                    format!("{} flips", m.name()),
                                    vec![[u, 0.0]],
                                )
                                .shape(egui_plot::MarkerShape::Diamond)
                                .radius(5.0)
                                .color(color32(method_color(m))),
                            );
                        }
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
    /// The orientation (canonical pose to world), written in every form.
    pub(super) rotation: DQuat,
    /// The Euler sequence of the readout.
    pub(super) sequence: EulerSequence,
    /// Where the object is drawn at interpolated keys: the way and its angle from the
    /// exact frame here, degrees.
    pub(super) keyed: Option<(&'static str, f64)>,
    /// How close the method shown is to breaking here, 0 to 1, and what breaks it.
    pub(super) danger: (f64, String),
    pub(super) fallbacks: usize,
    pub(super) samples: usize,
    pub(super) frame_time: f64,
}

/// One row of the readout grid: its name, and its value in a narrow fixed-width type (the
/// strip holds three columns of them beside each other).
fn row(ui: &mut egui::Ui, key: &str, value: String) {
    ui.label(key);
    ui.label(egui::RichText::new(value).monospace().size(11.5));
    ui.end_row();
}

/// The readout, in three columns side by side (a strip under the views): where the object
/// is and its frame; its orientation as a quaternion, an axis-angle and the DCM; the Euler
/// angles with their nearness to gimbal lock, how near the method is to breaking, the keys,
/// the fallbacks and the frame time.
pub(super) fn readout(ui: &mut egui::Ui, m: &Moment<'_>) {
    let at = m.path.locate(m.u);
    let e = m.path.eval(m.u);
    let v = |v: DVec3| format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z);
    // each column as wide as its rows; a window too narrow for the three scrolls sideways
    egui::ScrollArea::horizontal().show(ui, |ui| {
        ui.horizontal_top(|ui| {
            readout_columns(ui, m, &v, &at, &e);
        });
    });
}

/// The readout's three grids, side by side in `ui`.
fn readout_columns(
    ui: &mut egui::Ui,
    m: &Moment<'_>,
    v: &dyn Fn(DVec3) -> String,
    at: &pathfollow_core::SegmentParam,
    e: &pathfollow_core::CurvePoint,
) {
    let q = m.rotation;
    let gap = 24.0;
    egui::Grid::new("readout where")
        .num_columns(2)
        .show(ui, |ui| {
            row(ui, "segment, t", format!("{}, {:.4}", at.segment, at.t));
            row(
                ui,
                "u, s",
                format!("{:.4}, {:.3}", m.u, m.path.length_at(m.u)),
            );
            row(ui, "position", v(e.position));
            row(ui, "tangent p'", v(e.d1));
            if let Some(tilt) = m.path.tilt() {
                row(ui, "tilt", format!("{:.2}°", tilt.degrees_at(m.u)));
            }
            row(ui, "forward", v(m.frame.forward));
            row(ui, "up", v(m.frame.up));
            row(ui, "left", v(m.frame.left()));
        });
    ui.add_space(gap);
    egui::Grid::new("readout forms")
        .num_columns(2)
        .show(ui, |ui| {
            row(
                ui,
                "quaternion",
                format!("({:.3}, {:.3}, {:.3}, {:.3})", q.x, q.y, q.z, q.w),
            );
            let a = axis_angle(q);
            row(ui, "axis-angle", format!("{:.2}°", a.angle_deg));
            row(ui, "  about", v(a.axis));
            // the assignment's R = [w u v]: its row i is (w_i, u_i, v_i)
            let r = dcm(q);
            for (i, name) in ["DCM [w u v]", "", ""].into_iter().enumerate() {
                row(
                    ui,
                    name,
                    format!("{:6.3} {:6.3} {:6.3}", r[i], r[3 + i], r[6 + i]),
                );
            }
        });
    ui.add_space(gap);
    egui::Grid::new("readout method")
        .num_columns(2)
        .show(ui, |ui| {
            euler_row(ui, m.sequence, q);
            row(ui, "near its limit", format!("{:.2}", m.danger.0));
            row(ui, "  what breaks it", m.danger.1.clone());
            if let Some((way, error)) = m.keyed {
                row(
                    ui,
                    &format!("{way} keys"),
                    format!("{error:.3}° from the exact frame"),
                );
            }
            row(
                ui,
                "fallbacks",
                format!("{} of {} samples", m.fallbacks, m.samples),
            );
            row(
                ui,
                "frame time",
                format!(
                    "{:.1} ms ({:.0} frames/s)",
                    m.frame_time * 1e3,
                    1.0 / m.frame_time.max(1e-9)
                ),
            );
        });
}

/// How far from gimbal lock the middle angle may come before the readout warns, degrees:
/// amber within the first, red within the second.
const LOCK_WARNING_DEG: [f64; 2] = [15.0, 2.0];

/// The Euler angles of `q` in `sequence`, a row each, and how near gimbal lock they are, in
/// colour: amber as the middle angle nears its singularity, red near it and at the lock.
fn euler_row(ui: &mut egui::Ui, sequence: EulerSequence, q: DQuat) {
    let e = sequence.angles(q);
    let names = sequence.column_names();
    for (k, (name, angle)) in names.iter().zip(e.degrees()).enumerate() {
        let label = if k == 0 {
            format!("Euler {sequence}: {}", name.trim_end_matches("_deg"))
        } else {
            format!("  {}", name.trim_end_matches("_deg"))
        };
        row(ui, &label, format!("{angle:.2}°"));
    }
    let from_lock = e.from_lock_rad.to_degrees();
    let (color, text) = if e.gimbal_lock {
        (
            egui::Color32::from_rgb(200, 40, 40),
            "locked: third angle 0".to_owned(),
        )
    } else if from_lock < LOCK_WARNING_DEG[1] {
        (
            egui::Color32::from_rgb(200, 40, 40),
            format!("{from_lock:.2}° away"),
        )
    } else if from_lock < LOCK_WARNING_DEG[0] {
        (
            egui::Color32::from_rgb(200, 130, 0),
            format!("{from_lock:.1}° away"),
        )
    } else {
        (
            ui.visuals().weak_text_color(),
            format!("{from_lock:.0}° away"),
        )
    };
    ui.label("  gimbal lock");
    ui.colored_label(color, text)
        .on_hover_text("where the middle angle reaches its singularity, the first and third axes are one line and only their sum is defined: the third angle is set to 0");
    ui.end_row();
}
