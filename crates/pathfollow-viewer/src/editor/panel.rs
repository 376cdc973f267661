//! The editor's part of the side panel: edit mode, save, undo and redo, the last message,
//! the selected point's numbers, the grid step, the verbs of the whole path, tilts and the
//! history.

use eframe::egui;
use pathfollow_core::frames::Method;

use super::{Ask, Edited, Editor};

impl Editor {
    /// The panel's part of edit mode; what it asks of the app.
    pub(crate) fn ui(&mut self, ui: &mut egui::Ui, shown: &Edited<'_>) -> Option<Ask> {
        let mut ask = None;
        ui.horizontal(|ui| {
            let mut on = self.on;
            ui.checkbox(&mut on, "edit path (Tab)");
            if on != self.on {
                self.toggle_on();
            }
            ui.weak(if self.dirty() {
                "unsaved changes"
            } else {
                "saved"
            });
        });
        ui.horizontal(|ui| {
            if ui.button("save (Ctrl+S)").clicked() {
                ask = Some(Ask::Save);
            }
            if ui.button("save as…").clicked() {
                ask = Some(Ask::SaveAs);
            }
            if ui
                .add_enabled(self.history.applied() > 0, egui::Button::new("undo"))
                .clicked()
            {
                self.undo();
            }
            let redoable = self.history.applied() < self.history.steps().len();
            if ui
                .add_enabled(redoable, egui::Button::new("redo"))
                .clicked()
            {
                self.redo();
            }
        });
        // the message's line is always there, so that the panel below it stays in place
        match &self.message {
            Some((m, error)) => {
                let text = egui::RichText::new(m.as_str()).small();
                let text = if *error {
                    text.color(egui::Color32::from_rgb(200, 40, 40))
                } else {
                    text
                };
                ui.add(egui::Label::new(text).truncate())
                    .on_hover_text(m.as_str());
            }
            None => {
                ui.small(" ");
            }
        }
        if !self.on {
            return ask;
        }
        ui.small(
            "click selects, Shift+click adds, drag on empty space boxes; A all, Alt+A none; \
             drag or G moves (X/Y/Z lock, Ctrl snaps, Esc cancels); I inserts, E extrudes, \
             X deletes; [ ] tilt; Alt+drag or the middle button orbits",
        );
        self.numbers_ui(ui);
        ui.horizontal(|ui| {
            ui.label("grid step");
            let speed = self.grid_step * 0.05;
            ui.add(
                egui::DragValue::new(&mut self.grid_step)
                    .speed(speed)
                    .range(1e-9..=1e12),
            );
        });
        ui.horizontal_wrapped(|ui| {
            if ui
                .button("subdivide all")
                .on_hover_text("doubles the segments; exact: the curve does not change")
                .clicked()
            {
                self.subdivide();
            }
            ui.add_enabled(false, egui::Label::new("insert: I"))
                .on_disabled_hover_text(
                    "adds the curve point under the pointer: changes the shape nearby",
                );
            if ui.button("delete").clicked() {
                self.delete();
            }
            let closed = self.polygon.is_closed();
            if ui.button(if closed { "open" } else { "close" }).clicked() {
                self.toggle_closed();
            }
            if ui.button("reverse").clicked() {
                self.reverse();
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("tilt");
            if ui.button("−5°").clicked() {
                self.step_tilt(-1.0);
            }
            if ui.button("+5°").clicked() {
                self.step_tilt(1.0);
            }
            if ui.button("= 0").clicked() {
                self.zero_tilts();
            }
            if ui
                .button("auto-bank the selection")
                .on_hover_text(
                    "the tilt with which rmf follows the method chosen (pathfollow tilt --like)",
                )
                .clicked()
            {
                self.auto_bank(shown.path);
            }
            egui::ComboBox::from_id_salt("bank like")
                .selected_text(self.bank_like.name())
                .show_ui(ui, |ui| {
                    for m in Method::ALL {
                        ui.selectable_value(&mut self.bank_like, m, m.name());
                    }
                });
        });
        self.history_ui(ui);
        ask
    }

    /// The history's steps; a click on one goes back (or forward) to it.
    fn history_ui(&mut self, ui: &mut egui::Ui) {
        egui::CollapsingHeader::new(format!("history ({} steps)", self.history.steps().len()))
            .default_open(false)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .max_height(140.0)
                    .show(ui, |ui| {
                        let applied = self.history.applied();
                        let mut jump = None;
                        if ui.selectable_label(applied == 0, "as loaded").clicked() {
                            jump = Some(0);
                        }
                        for (k, step) in self.history.steps().iter().enumerate() {
                            if ui.selectable_label(applied == k + 1, &step.label).clicked() {
                                jump = Some(k + 1);
                            }
                        }
                        if let Some(k) = jump {
                            self.jump(k);
                        }
                    });
            });
    }
}

/// The names of a point's numbers in the panel ([`Editor::shared_numbers`]'s order).
const NUMBER_NAMES: [&str; 4] = ["x", "y", "z", "tilt°"];

impl Editor {
    /// The selected point's numbers: typing one is one step.
    fn numbers_ui(&mut self, ui: &mut egui::Ui) {
        // two lines whatever is selected, so that the panel below stays in place
        let indices = self.selected();
        let one = match indices[..] {
            [index] => Some(index),
            _ => None,
        };
        ui.label(match one {
            Some(index) => format!("point {index} of {}", self.polygon.len()),
            None => format!(
                "{} points selected of {}",
                indices.len(),
                self.polygon.len()
            ),
        });
        let Some(index) = one else {
            // nothing to type into: what the selection shares, a dash where it differs
            let shared = self.shared_numbers();
            ui.add_enabled_ui(false, |ui| {
                for row in [[0, 1], [2, 3]] {
                    ui.horizontal(|ui| {
                        for k in row {
                            ui.add_sized([30.0, 18.0], egui::Label::new(NUMBER_NAMES[k]));
                            let text =
                                shared[k].map_or_else(|| "—".to_owned(), |v| format!("{v:.2}"));
                            ui.add_sized([110.0, 18.0], egui::Button::new(text));
                        }
                    });
                }
            });
            return;
        };
        let mut p = self.polygon.point(index);
        let mut active = false;
        let speed = self.grid_step * 0.1;
        let [x, y, z] = [&mut p.position.x, &mut p.position.y, &mut p.position.z];
        let rows: [[(&str, &mut f64, f64); 2]; 2] = [
            [(NUMBER_NAMES[0], x, speed), (NUMBER_NAMES[1], y, speed)],
            [
                (NUMBER_NAMES[2], z, speed),
                (NUMBER_NAMES[3], &mut p.tilt_deg, 0.5),
            ],
        ];
        for row in rows {
            ui.horizontal(|ui| {
                for (name, v, speed) in row {
                    ui.add_sized([30.0, 18.0], egui::Label::new(name));
                    let value = egui::DragValue::new(v).speed(speed).max_decimals(12);
                    let r = ui.add_sized([110.0, 18.0], value);
                    active |= r.has_focus() || r.dragged();
                }
            });
        }
        self.type_point(index, p);
        if !active {
            self.end_typing();
        }
    }
}
