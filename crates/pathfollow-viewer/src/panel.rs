//! The side panel: the editor's part (at the top in edit mode), playback, the settings and
//! keys, the files with their controls (the platform's way of choosing them), errors and
//! notes, the platform's extras and the plots; and the readout of the object, the strip
//! under the views.

use eframe::egui;
use pathfollow_core::frames::Method;
use pathfollow_core::numerics::rotation_angle_between;

use crate::files::Files;
use crate::platform::{self, Platform};
use crate::{Viewer, color32, readout};

/// The red of errors in the panel.
const ERROR_RED: egui::Color32 = egui::Color32::from_rgb(200, 40, 40);

/// The files' part of the panel, through `platform`'s way of choosing them, and the
/// options of loading; whether to load again. The options load the file again, so with
/// edits not saved (`dirty`) they wait (an edit is never lost to a checkbox).
fn files_ui(
    files: &mut Files,
    ui: &mut egui::Ui,
    platform: &mut dyn Platform,
    dirty: bool,
) -> bool {
    let mut reload = platform.files_ui(files, ui);
    let waits = "save or undo your edits first: this loads the file again";
    let option = |ui: &mut egui::Ui, value: &mut bool, label: &str, hover: &str| {
        let response = ui.add_enabled(!dirty, egui::Checkbox::new(value, label));
        let response = if dirty {
            response.on_disabled_hover_text(waits)
        } else if hover.is_empty() {
            response
        } else {
            response.on_hover_text(hover)
        };
        response.changed()
    };
    ui.horizontal(|ui| {
        reload |= option(ui, &mut files.closed, "closed loop", "");
        reload |= option(
            ui,
            &mut files.through,
            "points on the curve",
            "the file's points are points the curve passes through (at u = 0, 1, 2, ...), \
             not control points; the editor moves them on the curve",
        );
    });
    reload |= option(
        ui,
        &mut files.no_tilt,
        "ignore the file's tilt",
        "a fourth number a line: the point's roll about the tangent, degrees",
    );
    reload
}

/// What the readout says breaks the method shown: its closing twist where it spreads one
/// round a closed loop (`closing_twist`, radians: rmf's), else what breaks it
/// ([`Method::breaks_at`]), short so that the readout's rows keep the panel's width.
fn breaks_where(method: Method, closing_twist: Option<f64>) -> String {
    match closing_twist {
        Some(twist) => format!("closing twist {:.2}°", twist.to_degrees()),
        None => method.breaks_at().to_owned(),
    }
}

impl Viewer {
    /// The panel, top to bottom.
    pub(crate) fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("pathfollow");
        if self.session.editing() {
            self.editor_ui(ui);
            self.influence_ui(ui);
            ui.separator();
        }
        let u = self
            .session
            .loaded
            .as_ref()
            .map(|l| (self.session.u(&l.path, &self.playback), l.path.u_max()));
        self.playback.ui(ui, u);
        ui.separator();
        self.settings.ui(ui);
        self.key_options.ui(ui);
        ui.separator();
        let dirty = self.session.dirty();
        if files_ui(&mut self.session.files, ui, &mut *self.platform, dirty) {
            self.reload();
        }
        if self.session.conflict {
            ui.colored_label(
                ERROR_RED,
                "the file changed on disk, and your edits are not saved",
            );
            ui.horizontal(|ui| {
                if ui.button("keep mine").clicked() {
                    self.session.conflict = false;
                }
                if ui.button("take theirs").clicked() {
                    self.reload();
                }
            });
        }
        for e in [&self.session.error, &self.views.error]
            .into_iter()
            .flatten()
        {
            ui.colored_label(ERROR_RED, e);
        }
        for note in self.start_notes.iter().chain(&self.session.notes) {
            ui.small(note);
        }
        let Some(l) = &self.session.loaded else {
            return;
        };
        self.platform.extras_ui(
            ui,
            &platform::ForDownload {
                path: &l.path,
                mesh: &l.mesh,
                method: self.settings.method,
                compare: self.settings.compare,
                curve_color: self.settings.path.curve_color,
            },
        );
        if !self.session.editing() {
            ui.separator();
            self.editor_ui(ui);
        }
        ui.separator();
        self.plots_ui(ui);
    }

    /// What the last gesture did to each method, and the flips born and gone while editing.
    fn influence_ui(&self, ui: &mut egui::Ui) {
        let session = &self.session;
        if session.influence.is_none() && session.announcements.is_empty() {
            return;
        }
        ui.label("what the last edit did to each method:");
        if let Some(r) = &session.influence {
            for m in &r.methods {
                ui.colored_label(
                    color32(pathfollow_render::drawing::method_color(m.method)),
                    m.sentence(),
                );
            }
        }
        for a in &session.announcements {
            ui.small(a);
        }
    }

    /// The editor's part of the panel: at the top in edit mode, else below the files.
    fn editor_ui(&mut self, ui: &mut egui::Ui) {
        let session = &mut self.session;
        if let (Some(editor), Some(l)) = (&mut session.editor, &session.loaded)
            && let Some(ask) = editor.ui(ui, &l.edit_shown(self.settings.method))
        {
            session.save(&mut *self.platform, ask);
        }
    }

    /// Where the object is and how it is turned, then the plots.
    /// The readout of the object now (the strip under the views).
    pub(crate) fn readout_ui(&self, ui: &mut egui::Ui) {
        let Some(l) = &self.session.loaded else {
            return;
        };
        let u = self.session.u(&l.path, &self.playback);
        let method = self.settings.method;
        let orientation = l.methods.get(method).at(u);
        let keyed = self.interpolated.as_ref().filter(|_| self.key_options.on);
        // world-up's frame only for banked, the one method measured against it (it is
        // carried along the path: dear after a point dragged)
        let world_up = if method == Method::Banked {
            l.methods.get(Method::WorldUp).at(u)
        } else {
            orientation
        };
        let nearness = method.danger(
            &l.path.eval(u),
            l.analysis.diagonal,
            l.methods.get(method).options().world_up,
            &orientation,
            &world_up,
        );
        let closing_twist = l.methods.get(method).closing_twist();
        readout::readout(
            ui,
            &readout::Moment {
                path: &l.path,
                u,
                frame: orientation.frame,
                rotation: orientation.rotation,
                sequence: self.key_options.sequence,
                danger: (nearness, breaks_where(method, closing_twist)),
                keyed: keyed.map(|k| {
                    let error = rotation_angle_between(k.at(method, u), orientation.rotation);
                    (k.made_with().0.name(), error.to_degrees())
                }),
                fallbacks: l.analysis.fallbacks_of(method),
                samples: l.analysis.samples,
                frame_time: self.frame_time,
            },
        );
    }

    /// The plots along the path, and the keys' error where they are on.
    fn plots_ui(&self, ui: &mut egui::Ui) {
        let Some(l) = &self.session.loaded else {
            return;
        };
        let u = self.session.u(&l.path, &self.playback);
        let method = self.settings.method;
        let keyed = self.interpolated.as_ref().filter(|_| self.key_options.on);
        if l.stale && l.analysis.samples == 0 {
            ui.small("analysing the methods along the path: the plots and flips follow");
        } else if l.stale {
            ui.small("the plots show the path before this edit: they follow");
        }
        l.analysis.plots.ui(
            ui,
            (u, method, self.settings.compare),
            &l.analysis.flips,
            self.session.before_edit.as_ref().map(|b| &b.plots),
        );
        if let Some(k) = keyed {
            k.ui(ui, u, method, self.settings.compare);
        }
    }
}
