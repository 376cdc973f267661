//! The desktop window: eframe's native runner.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Result;
use eframe::egui;

use pathfollow_core::EveryMethod;

use crate::analysis::Analysis;
use crate::files::{Files, Role, Source};
use crate::platform::{self, Platform, Save};
use crate::{EditState, Report, Viewer, ViewerOptions};

/// The environment variable naming a file where the window writes where its editor stands
/// ([`EditState`] as JSON, written anew whenever it changes), for tests and tools: what the
/// page keeps in its status element's attributes.
pub const STATE_FILE_VARIABLE: &str = "PATHFOLLOW_VIEWER_STATE";

/// The window's app: the viewer, and its state written for tests and tools where asked.
struct DesktopApp {
    viewer: Viewer,
    report: Arc<std::sync::Mutex<Report>>,
    state_file: Option<PathBuf>,
    /// The state last written, and when.
    written: EditState,
    written_at: Option<std::time::Instant>,
}

/// The state file is written at most this often, seconds (a drag changes it every frame).
const STATE_INTERVAL_S: f64 = 0.1;

impl eframe::App for DesktopApp {
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        eframe::App::clear_color(&self.viewer, visuals)
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.viewer.ui(ui, frame);
        let Some(file) = &self.state_file else { return };
        let state = self
            .report
            .lock()
            .map(|r| r.edit.clone())
            .unwrap_or_default();
        let due = self
            .written_at
            .is_none_or(|t| t.elapsed().as_secs_f64() >= STATE_INTERVAL_S);
        if due && state != self.written {
            self.written_at = Some(std::time::Instant::now());
            // written whole and renamed, so that a reader never sees half of it (a side
            // channel for tests: no fsync, unlike the outputs)
            let tmp = file.with_extension("tmp");
            if std::fs::write(&tmp, crate::state::json(&state)).is_ok() {
                let _ = std::fs::rename(&tmp, file);
            }
            self.written = state;
        }
    }
}

/// The desktop's analyst: a thread a path.
#[derive(Debug, Default)]
pub(crate) struct Threads;

impl platform::Analyst for Threads {
    fn start(&mut self, methods: &EveryMethod) -> Box<dyn platform::Analysing> {
        let methods = methods.clone();
        let (send, receive) = std::sync::mpsc::channel();
        let started = std::thread::Builder::new()
            .name("analysis".into())
            .spawn(move || {
                let _ = send.send(Analysis::of(&methods));
            });
        Box::new(Thread {
            receive,
            failed: started.err().map(|e| format!("cannot start a thread: {e}")),
        })
    }
}

/// An analysis on its thread.
struct Thread {
    receive: std::sync::mpsc::Receiver<Analysis>,
    failed: Option<String>,
}

impl platform::Analysing for Thread {
    fn take(&mut self) -> Option<Result<Analysis, String>> {
        if let Some(e) = self.failed.take() {
            return Some(Err(e));
        }
        match self.receive.try_recv() {
            Ok(a) => Some(Ok(a)),
            Err(std::sync::mpsc::TryRecvError::Empty) => None,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                Some(Err("the analysis stopped".into()))
            }
        }
    }
}

/// The desktop's way with files: typed names, the system's file dialog, files dropped on
/// the window (read from disk at each load, and reloaded when they change).
#[derive(Debug, Default)]
pub(crate) struct Desktop;

impl Platform for Desktop {
    fn files_ui(&mut self, files: &mut Files, ui: &mut egui::Ui) -> bool {
        let mut reload = false;
        for role in [Role::Path, Role::Model] {
            let (label, title) = match role {
                Role::Model => (
                    "model file (empty: the built-in plane)",
                    "OBJ, STL or glTF model",
                ),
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
                    dialog = dialog.add_filter(
                        "Models (OBJ, STL, glTF)",
                        &["obj", "OBJ", "stl", "STL", "gltf", "glb", "GLB"],
                    );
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
            "or drop a control-point file or a model (.obj, .stl, .gltf, .glb) on the window; files reload when they change",
        );
        reload
    }

    fn reports_edit_state(&self) -> bool {
        std::env::var_os(STATE_FILE_VARIABLE).is_some()
    }

    /// Through the output rules of the command line (`pathfollow_export::output`): a
    /// temporary file renamed over the old one, its mode kept, a symlink written through.
    fn save(&mut self, save: &Save<'_>) -> Result<Option<Source>, String> {
        let target = match save.to {
            Some(Source::File(f)) if !save.choose => f.clone(),
            _ => {
                let mut dialog = rfd::FileDialog::new()
                    .set_title("save the control points")
                    .add_filter("control points", &["txt", "csv", "dat"]);
                if let Some(Source::File(f)) = save.to {
                    if let Some(folder) = f.parent() {
                        dialog = dialog.set_directory(folder);
                    }
                    if let Some(name) = f.file_name() {
                        dialog = dialog.set_file_name(name.to_string_lossy());
                    }
                } else {
                    dialog = dialog.set_file_name("path.txt");
                }
                match dialog.save_file() {
                    Some(f) => f,
                    None => return Ok(None),
                }
            }
        };
        pathfollow_export::output::write_output(Some(&target), &[], save.text.as_bytes())
            .map_err(|e| e.to_string())?;
        Ok(Some(Source::File(target)))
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
    /// Frames drawn while points were dragged, and their seconds.
    pub drag_frames: u64,
    /// Seconds of those frames.
    pub drag_seconds: f64,
}

/// Whether a display is named here (Linux needs an X11 or Wayland display: `DISPLAY` or
/// `WAYLAND_DISPLAY` set and not empty). One that is named may still not open
/// ([`ViewerError::NoDisplay`]).
fn display_available() -> bool {
    if cfg!(target_os = "linux") {
        named_display().is_some()
    } else {
        true
    }
}

/// The display the environment names, as `NAME=value` (Wayland's first).
fn named_display() -> Option<String> {
    ["WAYLAND_DISPLAY", "DISPLAY"].into_iter().find_map(|name| {
        let value = std::env::var_os(name)?;
        (!value.is_empty()).then(|| format!("{name}={}", value.to_string_lossy()))
    })
}

/// Why the viewer did not run.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// No window can open: the display named cannot be reached, or none is named.
    #[error("no display ({}): no window can open", .0.as_deref().map_or("none is set".to_owned(), |d| format!("{d} cannot be opened")))]
    NoDisplay(Option<String>),
    /// The window's graphics could not start.
    #[error("the viewer's graphics could not start: {0}")]
    Graphics(String),
}

/// Opens the window and runs until it is closed.
///
/// # Errors
///
/// [`ViewerError::NoDisplay`] where no window can open (no display, or one that cannot be
/// reached), [`ViewerError::Graphics`] where its graphics cannot start.
pub fn run(options: ViewerOptions) -> Result<Outcome, ViewerError> {
    if !display_available() {
        return Err(ViewerError::NoDisplay(None));
    }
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
    let state_file = std::env::var_os(STATE_FILE_VARIABLE).map(PathBuf::from);
    eframe::run_native(
        "pathfollow",
        native,
        Box::new(move |_cc| {
            Ok(Box::new(DesktopApp {
                viewer: Viewer::new(options, app_report.clone()),
                report: app_report,
                state_file,
                written: EditState::default(),
                written_at: None,
            }))
        }),
    )
    .map_err(|e| match e {
        // the windowing library's own words name its source files: say what happened
        eframe::Error::Winit(_) | eframe::Error::WinitEventLoop(_) => {
            ViewerError::NoDisplay(named_display())
        }
        other => ViewerError::Graphics(other.to_string()),
    })?;
    let r = report.lock().map(|r| r.clone()).unwrap_or_default();
    Ok(Outcome {
        frames: r.frames,
        seconds: r.seconds,
        adapter: r.adapter,
        screenshot: r.screenshot,
        drag_frames: r.drag_frames,
        drag_seconds: r.drag_seconds,
    })
}
