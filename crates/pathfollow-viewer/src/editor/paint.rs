//! The editor drawn over a view: the handles (thinned where they crowd), the selection,
//! the box, the axis of a locked move, the insert preview and the tilt ring.

use eframe::egui;
use glam::Vec2;

use super::geometry::{Axis, ScreenRect, thinned};
use super::{Edited, Editor, Gesture, ViewGeometry};

/// Past this many handles in a view, the handles are drawn as dots.
const CROWDED_HANDLES: usize = 100;

/// The editor's window point as egui's.
fn pos(p: Vec2) -> egui::Pos2 {
    egui::pos2(p.x, p.y)
}

/// The editor's rectangle as egui's.
fn rect(r: ScreenRect) -> egui::Rect {
    egui::Rect::from_min_max(pos(r.min), pos(r.max))
}

/// The colour an axis is drawn in: X red, Y green, Z blue.
fn axis_color(axis: Axis) -> egui::Color32 {
    match axis {
        Axis::X => egui::Color32::from_rgb(220, 50, 50),
        Axis::Y => egui::Color32::from_rgb(40, 160, 40),
        Axis::Z => egui::Color32::from_rgb(50, 90, 230),
    }
}

impl Editor {
    /// Draws the handles, the box, the axis of a locked move, the insert preview and the
    /// tilt ring over view `index`.
    pub(crate) fn paint(
        &self,
        ui: &egui::Ui,
        index: usize,
        view: &ViewGeometry,
        shown: &Edited<'_>,
    ) {
        if !self.on {
            return;
        }
        let painter = ui.painter().with_clip_rect(rect(view.rect));
        let dark = egui::Color32::from_gray(30);
        let selected = egui::Color32::from_rgb(255, 140, 0);
        let places = self.projected(index);
        let all = places
            .iter()
            .enumerate()
            .filter_map(|(i, p)| p.map(|p| (i, p)));
        let plain = thinned(all, view.rect);
        // crowded handles are one shape each (a path of many points shows its shape by its
        // curve; the handles say where a click lands)
        let crowded = plain.len() > CROWDED_HANDLES;
        for &(i, p) in &plain {
            if self.selected.contains(&i) {
                continue;
            }
            if crowded {
                painter.circle_filled(pos(p), 2.5, dark);
            } else {
                painter.circle_filled(pos(p), 4.0, egui::Color32::from_gray(250));
                painter.circle_stroke(pos(p), 4.0, egui::Stroke::new(1.5, dark));
            }
        }
        // the selection over them, thinned alike (A on a long path selects every point)
        let chosen = self
            .selected
            .iter()
            .filter_map(|&i| places.get(i).copied().flatten().map(|p| (i, p)));
        for (_, p) in thinned(chosen, view.rect) {
            painter.circle_filled(pos(p), 5.5, selected);
            painter.circle_stroke(pos(p), 5.5, egui::Stroke::new(1.5, dark));
        }
        if let Some(p) = self.hovered.and_then(|i| places.get(i).copied().flatten()) {
            painter.circle_stroke(pos(p), 8.5, egui::Stroke::new(1.5, selected));
        }
        match &self.gesture {
            Some(Gesture::Box { from, to, .. }) => {
                let area = rect(ScreenRect::from_corners(*from, *to));
                painter.rect_filled(
                    area,
                    0.0,
                    egui::Color32::from_rgba_unmultiplied(255, 140, 0, 30),
                );
                painter.rect_stroke(
                    area,
                    0.0,
                    egui::Stroke::new(1.0, selected),
                    egui::StrokeKind::Middle,
                );
            }
            Some(Gesture::Move(m)) => {
                if let Some(axis) = m.axis {
                    let at = self.polygon.points()[m.indices[m.indices.len() - 1]];
                    let reach = shown.model_size * 1e3;
                    let color = axis_color(axis);
                    if let (Some(a), Some(b)) = (
                        view.project(at - axis.vector() * reach),
                        view.project(at + axis.vector() * reach),
                    ) {
                        painter.line_segment([pos(a), pos(b)], egui::Stroke::new(1.5, color));
                    }
                    if let Some(p) = view.project(at) {
                        painter.text(
                            pos(p) + egui::vec2(10.0, -18.0),
                            egui::Align2::LEFT_TOP,
                            format!("along {}", axis.name()),
                            egui::FontId::proportional(14.0),
                            color,
                        );
                    }
                }
            }
            _ => {}
        }
        if let Some(u) = self.insert_preview
            && let Some(p) = view.project(shown.path.position(u))
        {
            let p = pos(p);
            let green = egui::Color32::from_rgb(20, 150, 60);
            painter.circle_stroke(p, 7.0, egui::Stroke::new(2.0, green));
            painter.line_segment(
                [p - egui::vec2(5.0, 0.0), p + egui::vec2(5.0, 0.0)],
                egui::Stroke::new(2.0, green),
            );
            painter.line_segment(
                [p - egui::vec2(0.0, 5.0), p + egui::vec2(0.0, 5.0)],
                egui::Stroke::new(2.0, green),
            );
            painter.text(
                p + egui::vec2(10.0, 6.0),
                egui::Align2::LEFT_TOP,
                format!("insert at u {u:.2} (release I)"),
                egui::FontId::proportional(14.0),
                green,
            );
        }
        if !matches!(self.gesture, Some(Gesture::Move(_)))
            && let Some((i, ring)) = self.ring(shown)
        {
            let purple = egui::Color32::from_rgb(150, 60, 200);
            let points: Vec<egui::Pos2> = (0..=64)
                .filter_map(|k| {
                    view.project(ring.point(f64::from(k) / 64.0 * std::f64::consts::TAU))
                })
                .map(pos)
                .collect();
            painter.add(egui::Shape::line(points, egui::Stroke::new(1.5, purple)));
            if let (Some(c), Some(k)) = (view.project(ring.center), view.project(ring.knob())) {
                let (c, k) = (pos(c), pos(k));
                painter.line_segment([c, k], egui::Stroke::new(1.0, purple));
                painter.circle_filled(k, 6.0, purple);
                painter.text(
                    k + egui::vec2(9.0, -8.0),
                    egui::Align2::LEFT_TOP,
                    format!("tilt {:.1}°", self.polygon.point(i).tilt_deg),
                    egui::FontId::proportional(14.0),
                    purple,
                );
            }
        }
    }
}
