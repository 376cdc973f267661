//! The desktop window: eframe's native runner.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Result;
use eframe::egui;

use crate::files::{Files, Role, Source};
use crate::platform::Platform;
use crate::{Report, Viewer, ViewerOptions};

/// The desktop's way with files: typed names, the system's file dialog, files dropped on
/// the window (read from disk at each load, and reloaded when they change).
#[derive(Debug, Default)]
pub(crate) struct Desktop;

impl Platform for Desktop {
    fn files_ui(&mut self, files: &mut Files, ui: &mut egui::Ui) -> bool {
        let mut reload = false;
        for role in [Role::Path, Role::Model] {
            let (label, title) = match role {
                Role::Model => ("model file (empty: the built-in plane)", "OBJ model"),
                _ => ("path file (empty: the built-in spiral)", "control points"),
            };
            ui.label(label);
            ui.horizontal(|ui| {
                let (path_text, model_text) = files.texts_mut();
                let text = match role {
                    Role::Model => model_text,
                    _ => path_text,
                };
                ui.text_edit_singleline(text);
                let mut dialog = rfd::FileDialog::new().set_title(title);
                if role == Role::Model {
                    dialog = dialog.add_filter("Wavefront OBJ", &["obj", "OBJ"]);
                }
                if ui.button("browse").clicked()
                    && let Some(f) = dialog.pick_file()
                {
                    files.set(role, Some(Source::File(f)));
                    reload = true;
                }
            });
        }
        if ui.button("open the typed files").clicked() {
            let (path_text, model_text) = files.texts_mut();
            let typed = |s: &str| (!s.trim().is_empty()).then(|| Source::File(s.trim().into()));
            let (path, model) = (typed(path_text), typed(model_text));
            files.set(Role::Path, path);
            files.set(Role::Model, model);
            reload = true;
        }
        ui.small(
            "or drop a control-point file or an .obj on the window; files reload when they change",
        );
        reload
    }

    fn take_dropped(
        &mut self,
        files: &mut Files,
        dropped: Vec<Arc<dyn egui::DroppedFile + Send + Sync>>,
    ) -> bool {
        let mut any = false;
        for file in dropped {
            let path: PathBuf = file.path().to_path_buf();
            if !path.as_os_str().is_empty() {
                files.set(Role::ByName, Some(Source::File(path)));
                any = true;
            }
        }
        any
    }
}

/// How the window ended.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// Frames drawn.
    pub frames: u64,
    /// Seconds from the first frame to the last.
    pub seconds: f64,
    /// The graphics adapter.
    pub adapter: String,
    /// The window's picture as PNG, where [`ViewerOptions::screenshot`] asked for one.
    pub screenshot: Option<Vec<u8>>,
}

/// Whether a window can open here (Linux needs an X11 or Wayland display).
#[must_use]
pub fn display_available() -> bool {
    if cfg!(target_os = "linux") {
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some()
    } else {
        true
    }
}

/// Opens the window and runs until it is closed.
///
/// # Errors
///
/// Where the window or its graphics cannot start.
pub fn run(options: ViewerOptions) -> Result<Outcome> {
    let native = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: egui::ViewportBuilder::default()
            .with_title("pathfollow")
            .with_inner_size([1280.0, 720.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    let report = Arc::new(std::sync::Mutex::new(Report::default()));
    let app_report = report.clone();
    eframe::run_native(
        "pathfollow",
        native,
        Box::new(move |_cc| Ok(Box::new(Viewer::new(options, app_report)))),
    )
    .map_err(|e| anyhow::anyhow!("the viewer failed: {e}"))?;
    let r = report.lock().map(|r| r.clone()).unwrap_or_default();
    Ok(Outcome {
        frames: r.frames,
        seconds: r.seconds,
        adapter: r.adapter,
        screenshot: r.screenshot,
    })
}
