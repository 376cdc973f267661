//! The files the viewer shows: typed names, the system's file dialog, files dropped on the
//! window, and reloading when they change on disk.

use std::path::PathBuf;
use std::time::{Instant, SystemTime};

use eframe::egui;

/// How often files are checked for changes, seconds.
const WATCH_INTERVAL_S: f64 = 0.5;

/// The control-point file and the model, as chosen and as typed.
#[derive(Debug, Clone)]
pub(super) struct Files {
    /// Control-point file; the built-in spiral without one.
    pub(super) path: Option<PathBuf>,
    /// Wrap the control polygon.
    pub(super) closed: bool,
    /// OBJ model; the built-in plane without one.
    pub(super) model: Option<PathBuf>,
    path_text: String,
    model_text: String,
    stamps: (Option<SystemTime>, Option<SystemTime>),
    last_check: Instant,
}

fn modified(file: &Option<PathBuf>) -> Option<SystemTime> {
    file.as_ref()
        .and_then(|f| std::fs::metadata(f).and_then(|m| m.modified()).ok())
}

fn text(file: &Option<PathBuf>) -> String {
    file.as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_default()
}

impl Files {
    pub(super) fn new(path: Option<PathBuf>, closed: bool, model: Option<PathBuf>) -> Self {
        Self {
            path_text: text(&path),
            model_text: text(&model),
            stamps: (modified(&path), modified(&model)),
            path,
            closed,
            model,
            last_check: Instant::now(),
        }
    }

    /// Remembers the files' times after a load, so that only a later change reloads.
    pub(super) fn loaded(&mut self) {
        self.stamps = (modified(&self.path), modified(&self.model));
    }

    /// Whether a file changed on disk since it was loaded (checked every half second).
    pub(super) fn changed(&mut self) -> bool {
        if self.last_check.elapsed().as_secs_f64() < WATCH_INTERVAL_S {
            return false;
        }
        self.last_check = Instant::now();
        (modified(&self.path), modified(&self.model)) != self.stamps
    }

    /// Takes files dropped on the window: an `.obj` is the model, anything else the path.
    /// Whether any was.
    pub(super) fn dropped(&mut self, files: Vec<PathBuf>) -> bool {
        let any = !files.is_empty();
        for file in files {
            let is_model = file
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("obj"));
            if is_model {
                self.model_text = file.display().to_string();
                self.model = Some(file);
            } else {
                self.path_text = file.display().to_string();
                self.path = Some(file);
            }
        }
        any
    }

    /// Their part of the panel; whether to load again.
    pub(super) fn ui(&mut self, ui: &mut egui::Ui) -> bool {
        let mut reload = false;
        ui.label("path file (empty: the built-in spiral)");
        ui.horizontal(|ui| {
            ui.text_edit_singleline(&mut self.path_text);
            if ui.button("browse").clicked()
                && let Some(f) = rfd::FileDialog::new()
                    .set_title("control points")
                    .pick_file()
            {
                self.path_text = f.display().to_string();
                self.path = Some(f);
                reload = true;
            }
        });
        ui.label("model file (empty: the built-in plane)");
        ui.horizontal(|ui| {
            ui.text_edit_singleline(&mut self.model_text);
            if ui.button("browse").clicked()
                && let Some(f) = rfd::FileDialog::new()
                    .set_title("OBJ model")
                    .add_filter("Wavefront OBJ", &["obj", "OBJ"])
                    .pick_file()
            {
                self.model_text = f.display().to_string();
                self.model = Some(f);
                reload = true;
            }
        });
        ui.horizontal(|ui| {
            reload |= ui.checkbox(&mut self.closed, "closed").changed();
            if ui.button("open").clicked() {
                let name = |s: &str| (!s.trim().is_empty()).then(|| PathBuf::from(s.trim()));
                self.path = name(&self.path_text);
                self.model = name(&self.model_text);
                reload = true;
            }
        });
        ui.small(
            "or drop a control-point file or an .obj on the window; files reload when they change",
        );
        reload
    }
}
