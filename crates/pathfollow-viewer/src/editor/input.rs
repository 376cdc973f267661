//! egui's keys and pointer turned into the editor's verbs: the only part of the editor
//! that reads input.

use eframe::egui;
use glam::Vec2;

use super::geometry::Axis;
use super::{Ask, Edited, Editor, Gesture, ViewGeometry};

/// A window point of egui as the editor's.
pub(super) fn point(p: egui::Pos2) -> Vec2 {
    Vec2::new(p.x, p.y)
}

impl Editor {
    /// The shortcuts of edit mode (and Tab, which turns it on and off); `typing`: a text
    /// field has the keyboard. Ctrl+Z, Ctrl+Shift+Z, Ctrl+Y and Ctrl+S work in and out of
    /// edit mode. What it asks of the app (a save).
    pub(crate) fn keys(
        &mut self,
        ctx: &egui::Context,
        typing: bool,
        shown: &Edited<'_>,
    ) -> Option<Ask> {
        if typing {
            return None;
        }
        let mut ask = None;
        let (pressed, i_down, released_i, hover) = ctx.input(|i| {
            // each key with the modifiers of its own event: a Ctrl pressed in the same
            // frame is not yet in the frame's modifiers
            let pressed: Vec<(egui::Key, egui::Modifiers)> = i
                .events
                .iter()
                .filter_map(|e| match e {
                    egui::Event::Key {
                        key,
                        pressed: true,
                        repeat: false,
                        modifiers,
                        ..
                    } => Some((*key, *modifiers)),
                    _ => None,
                })
                .collect();
            (
                pressed,
                i.key_down(egui::Key::I),
                i.key_released(egui::Key::I),
                i.pointer.hover_pos().map(point),
            )
        });
        for (key, modifiers) in pressed {
            let moving = matches!(self.gesture, Some(Gesture::Move(_)));
            let (shift, command, alt) = (modifiers.shift, modifiers.command, modifiers.alt);
            match key {
                egui::Key::Tab => {
                    self.toggle_on();
                    // the Tab is the editor's: egui's focus stays where it is (it would move
                    // to the panel's first field, which would then keep the keyboard)
                    ctx.memory_mut(|m| m.move_focus(egui::FocusDirection::None));
                }
                egui::Key::Z if command && shift => self.redo(),
                egui::Key::Z if command => self.undo(),
                egui::Key::Y if command => self.redo(),
                egui::Key::S if command && shift => ask = Some(Ask::SaveAs),
                egui::Key::S if command => ask = Some(Ask::Save),
                _ if !self.on || command => {}
                egui::Key::Escape => self.cancel(),
                egui::Key::A if alt => self.select_none(),
                egui::Key::A => self.select_all(),
                egui::Key::X if moving => self.lock_axis(Axis::X),
                egui::Key::Y if moving => self.lock_axis(Axis::Y),
                egui::Key::Z if moving => self.lock_axis(Axis::Z),
                egui::Key::G | egui::Key::E => {
                    if let Some(at) = hover {
                        self.begin_key_move(at, key == egui::Key::E);
                    }
                }
                egui::Key::X | egui::Key::Delete | egui::Key::Backspace => self.delete(),
                egui::Key::OpenBracket => self.step_tilt(if shift { -0.1 } else { -1.0 }),
                egui::Key::CloseBracket => self.step_tilt(if shift { 0.1 } else { 1.0 }),
                _ => {}
            }
        }
        self.insert_preview = None;
        if self.on && (i_down || released_i) && self.gesture.is_none() {
            let u = hover
                .zip(self.last_view)
                .and_then(|(at, view)| view.nearest_u(at, shown.path));
            if let Some(u) = u {
                if released_i {
                    self.insert_at(shown.path, u);
                } else {
                    self.insert_preview = Some(u);
                }
            }
        }
        ask
    }

    /// The pointer in view `index` (`response` is its area): selection, moves, the box and
    /// the tilt ring. Whether the editor took the primary button (else it orbits, with Alt).
    pub(crate) fn pointer(
        &mut self,
        ui: &egui::Ui,
        index: usize,
        response: &egui::Response,
        view: ViewGeometry,
        shown: &Edited<'_>,
    ) -> bool {
        if !self.on {
            return false;
        }
        let (hover, press, alt, shift, ctrl, secondary) = ui.input(|i| {
            (
                i.pointer.hover_pos().map(point),
                i.pointer.press_origin().map(point),
                i.modifiers.alt,
                i.modifiers.shift,
                i.modifiers.command,
                i.pointer.button_pressed(egui::PointerButton::Secondary),
            )
        });
        if response.hovered() {
            self.hover(index, view, hover);
        }
        // a move started by a key follows the pointer; a click ends it
        if let Some(Gesture::Move(m)) = &self.gesture
            && m.by_key
        {
            if !response.hovered() {
                return false;
            }
            if let Some(at) = hover {
                self.follow(at, ctrl.then_some(self.grid_step));
            }
            if secondary {
                self.cancel();
            } else if response.clicked_by(egui::PointerButton::Primary) {
                self.commit();
            }
            return true;
        }
        if secondary && self.gesture.is_some() {
            self.cancel();
            return true;
        }
        if alt {
            return false;
        }
        if response.drag_started_by(egui::PointerButton::Primary) {
            self.begin_drag(index, press.unwrap_or_default(), shift, view, shown);
        }
        if response.dragged_by(egui::PointerButton::Primary)
            && let Some(at) = hover
        {
            self.drag_to(at, ctrl);
        }
        if response.drag_stopped() {
            self.end_drag(index);
        }
        if response.clicked_by(egui::PointerButton::Primary) {
            self.click(index, press.or(hover).unwrap_or_default(), shift);
        }
        true
    }
}
