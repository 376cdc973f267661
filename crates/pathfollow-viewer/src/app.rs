//! One frame of the app, in order: files changed or dropped, keys, the close dialog,
//! playback, the interpolated keys, the panel, the readout under the views, the views, the
//! edit of this frame made into the scene, and the report to the platform.

use eframe::egui;

use crate::phases::Lap;
use crate::{Viewer, keyed, views};

impl Viewer {
    /// The keys pressed outside the editor: space plays and pauses, F frames everything;
    /// then the editor's (and Ctrl+S), unless a text field has the keyboard.
    fn keys(&mut self, ctx: &egui::Context) {
        let typing = ctx.egui_wants_keyboard_input();
        let (space, f_key) = ctx.input(|i| {
            let space = i.key_pressed(egui::Key::Space) && !i.focused;
            (space, i.key_pressed(egui::Key::F))
        });
        let session = &mut self.session;
        if let (Some(editor), Some(l)) = (&mut session.editor, &session.loaded)
            && let Some(ask) = editor.keys(ctx, typing, &l.edit_shown(self.settings.method))
        {
            session.save(&mut *self.platform, ask);
        }
        if space {
            self.playback.playing = !self.playback.playing;
        }
        if f_key && !typing {
            self.views.reset_camera();
        }
    }

    /// Files changed on disk, dropped or delivered: loaded again (never over unsaved
    /// edits: the panel asks).
    fn take_files(&mut self, ctx: &egui::Context, now: f64) {
        if self.session.files.changed(now) {
            if self.session.dirty() {
                self.session.conflict = true;
                self.session.files.loaded(None);
            } else {
                self.reload();
            }
        }
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        let files = &mut self.session.files;
        if self.platform.take_dropped(files, dropped) || files.take_delivered() {
            self.reload();
        }
    }

    /// The 3D views of what the session prepared, or a word where nothing is loaded.
    fn views_ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame, lap: &mut Lap) {
        let session = &mut self.session;
        let Some(l) = &session.loaded else {
            ui.centered_and_justified(|ui| ui.label("nothing loaded"));
            return;
        };
        let u = session.u(&l.path, &self.playback);
        let dragging = session.editor.as_ref().is_some_and(|e| e.dragging());
        self.views.ui(
            ui,
            frame,
            views::ViewScene {
                path: &l.path,
                mesh: &l.mesh,
                methods: &l.methods,
                flips: &l.analysis.flips,
                generation: l.generation,
                load: l.load,
                keyed: self.interpolated.as_ref(),
                before: session.before_edit.as_ref(),
                dragging,
                u,
                fraction: pathfollow_core::shot::fraction_at(&l.path, self.playback.timing, u),
            },
            &mut self.settings,
            session.editor.as_mut(),
            (&mut self.phases, lap),
        );
    }
}

impl eframe::App for Viewer {
    /// The panels' colour: the clear paints their background, and they paint none of their
    /// own (`unfilled`).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let (now, dt) = ui.input(|i| (i.time, f64::from(i.unstable_dt).min(0.25)));
        let mut lap = Lap::start();
        let started = *self.started.get_or_insert(now);
        self.frame_time = if self.frame_time == 0.0 {
            dt
        } else {
            0.9 * self.frame_time + 0.1 * dt
        };
        self.take_files(ui.ctx(), now);
        if self.session.take_analysis() {
            self.publish_status();
        }
        self.keys(ui.ctx());
        self.close_or_ask(ui.ctx());
        if !self.session.dragging() {
            self.playback.advance(dt);
        }
        lap.lap(&mut self.phases, "input");
        // the keys of what is shown, made again when the scene or the choice changes
        self.interpolated = match (&self.session.loaded, self.key_options.on) {
            (Some(l), true) => Some(keyed::Interpolated::update(
                self.interpolated.take(),
                &l.methods,
                l.generation,
                &self.key_options,
            )),
            _ => None,
        };
        egui::Panel::right("controls")
            .frame(unfilled(egui::Frame::side_top_panel(ui.style())))
            .resizable(true)
            .default_size(340.0)
            .show(ui, |ui| {
                // what the panel stands on, for the scroll area's fades at its edges
                let background = egui::UiStackInfo::new(egui::UiKind::GenericArea)
                    .with_frame(egui::Frame::NONE.fill(ui.visuals().panel_fill));
                ui.scope_builder(egui::UiBuilder::new().ui_stack_info(background), |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| self.side_panel(ui));
                });
            });
        lap.lap(&mut self.phases, "panel");
        // the readout under the views, where it shows whatever the window's height
        egui::Panel::bottom("readout")
            .resizable(false)
            .frame(unfilled(
                egui::Frame::side_top_panel(ui.style()).inner_margin(egui::Margin {
                    left: 8,
                    right: 8,
                    top: 4,
                    bottom: 4,
                }),
            ))
            .show(ui, |ui| {
                // rows close together: the strip takes as little of the views as it can
                ui.spacing_mut().item_spacing.y = 1.0;
                ui.spacing_mut().interact_size.y = 16.0;
                self.readout_ui(ui);
                self.readout_shown = ui.min_rect().max.y <= ui.ctx().content_rect().max.y;
            });
        lap.lap(&mut self.phases, "readout");
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.views_ui(ui, frame, &mut lap));
        if self.session.apply_edit(&mut self.playback) {
            self.publish_status();
        }
        lap.lap(&mut self.phases, "edit");
        let elapsed = now - started;
        self.report_frame(ui.ctx(), frame, elapsed, dt);
        lap.lap(&mut self.phases, "report");
        self.quit_when_due(ui.ctx(), elapsed);
        ui.ctx().request_repaint();
    }
}

/// `frame` without its fill: the window's clear is the panels' colour
/// ([`eframe::App::clear_color`]), so that a frame does not paint their area twice. On a
/// software rasterizer every pixel of a fill costs: on the page (SwiftShader) egui's shader
/// took 18 ms a frame for the side panel's background and 10 ms for the readout's, of 78.
fn unfilled(frame: egui::Frame) -> egui::Frame {
    frame.fill(egui::Color32::TRANSPARENT)
}
