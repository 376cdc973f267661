//! The files the viewer shows. On the desktop: typed names, the system's file dialog, files
//! dropped on the window, reloaded when they change on disk. In the browser: the file
//! picker, files dropped on the page, and files fetched from the page's own site.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use eframe::egui;
use pathfollow_io::InputError;
use pathfollow_io::scene::NamedBytes;

/// How often files on disk are checked for changes, seconds.
const WATCH_INTERVAL_S: f64 = 0.5;

/// Where a control-point file or a model comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// A file on disk (the desktop), read at each load.
    File(PathBuf),
    /// Bytes already there (dropped, picked or fetched in the browser).
    Bytes(NamedBytes),
}

impl Source {
    /// The bytes, named as the user named the file.
    ///
    /// # Errors
    ///
    /// [`InputError::Read`] where a file cannot be read.
    pub fn read(&self) -> Result<NamedBytes, InputError> {
        match self {
            Source::Bytes(b) => Ok(b.clone()),
            Source::File(f) => NamedBytes::read_file(f),
        }
    }

    fn modified(&self) -> Option<std::time::SystemTime> {
        match self {
            Source::File(f) if cfg!(not(target_arch = "wasm32")) => {
                std::fs::metadata(f).and_then(|m| m.modified()).ok()
            }
            _ => None,
        }
    }

    fn text(&self) -> String {
        match self {
            Source::File(f) => f.display().to_string(),
            Source::Bytes(b) => b.name.clone(),
        }
    }
}

/// Files given while the app runs by something that finishes later (the browser's file
/// picker, a fetch): the next frame takes them.
pub type Delivery = Arc<Mutex<Vec<(Role, NamedBytes)>>>;

/// What a delivered file is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Control points.
    Path,
    /// An OBJ model.
    Model,
    /// Whichever its name says (`.obj`: the model).
    ByName,
}

/// The control points and the model, as chosen and as typed.
#[derive(Debug, Clone)]
pub struct Files {
    /// Control points; the built-in spiral without them.
    path: Option<Source>,
    /// Wrap the control polygon.
    pub closed: bool,
    /// OBJ model; the built-in plane without one.
    model: Option<Source>,
    path_text: String,
    model_text: String,
    stamps: (Option<std::time::SystemTime>, Option<std::time::SystemTime>),
    last_check: f64,
    delivery: Delivery,
}

fn is_obj(name: &str) -> bool {
    name.rsplit('.')
        .next()
        .is_some_and(|e| e.eq_ignore_ascii_case("obj"))
}

impl Files {
    pub(crate) fn new(path: Option<Source>, closed: bool, model: Option<Source>) -> Self {
        let text = |s: &Option<Source>| s.as_ref().map(Source::text).unwrap_or_default();
        Self {
            path_text: text(&path),
            model_text: text(&model),
            stamps: (None, None),
            path,
            closed,
            model,
            last_check: 0.0,
            delivery: Delivery::default(),
        }
    }

    /// Where files that arrive later are handed in.
    #[must_use]
    pub fn delivery(&self) -> Delivery {
        self.delivery.clone()
    }

    /// Sets a file: the control points or the model, or by its name.
    pub fn set(&mut self, role: Role, source: Source) {
        let name = source.text();
        let model = match role {
            Role::Model => true,
            Role::Path => false,
            Role::ByName => is_obj(&name),
        };
        if model {
            self.model_text = name;
            self.model = Some(source);
        } else {
            self.path_text = name;
            self.path = Some(source);
        }
    }

    /// Takes the files delivered since the last frame; whether there were any.
    pub(crate) fn take_delivered(&mut self) -> bool {
        let files: Vec<_> = self
            .delivery
            .lock()
            .map(|mut d| d.drain(..).collect())
            .unwrap_or_default();
        let any = !files.is_empty();
        for (role, bytes) in files {
            self.set(role, Source::Bytes(bytes));
        }
        any
    }

    /// The bytes of the control points and the model (`None`: the built-ins).
    pub(crate) fn read(&self) -> Result<(Option<NamedBytes>, Option<NamedBytes>), InputError> {
        Ok((
            self.path.as_ref().map(Source::read).transpose()?,
            self.model.as_ref().map(Source::read).transpose()?,
        ))
    }

    /// Remembers the files' times after a load, so that only a later change reloads.
    pub(crate) fn loaded(&mut self) {
        self.stamps = (
            self.path.as_ref().and_then(Source::modified),
            self.model.as_ref().and_then(Source::modified),
        );
    }

    /// Whether a file changed on disk since it was loaded (checked every half second of
    /// egui's clock `now`).
    pub(crate) fn changed(&mut self, now: f64) -> bool {
        if now - self.last_check < WATCH_INTERVAL_S {
            return false;
        }
        self.last_check = now;
        let now_stamps = (
            self.path.as_ref().and_then(Source::modified),
            self.model.as_ref().and_then(Source::modified),
        );
        now_stamps != self.stamps
    }

    /// Takes files dropped on the window or the page: an `.obj` is the model, anything
    /// else the path. Whether any is there now (in the browser their bytes arrive later,
    /// through the delivery).
    pub(crate) fn dropped(&mut self, files: Vec<Arc<dyn egui::DroppedFile + Send + Sync>>) -> bool {
        #[cfg_attr(target_arch = "wasm32", allow(unused_mut))]
        let mut any = false;
        for file in files {
            #[cfg(not(target_arch = "wasm32"))]
            {
                let path = file.path().to_path_buf();
                if !path.as_os_str().is_empty() {
                    self.set(Role::ByName, Source::File(path));
                    any = true;
                }
            }
            #[cfg(target_arch = "wasm32")]
            {
                let delivery = self.delivery();
                wasm_bindgen_futures::spawn_local(async move {
                    let name = file.path().display().to_string();
                    if let Ok(bytes) = file.bytes_async().await
                        && let Ok(mut d) = delivery.lock()
                    {
                        d.push((Role::ByName, NamedBytes { name, bytes }));
                    }
                });
            }
        }
        any
    }

    /// Their part of the panel; whether to load again.
    pub(crate) fn ui(&mut self, ui: &mut egui::Ui) -> bool {
        let mut reload = false;
        #[cfg(not(target_arch = "wasm32"))]
        {
            reload |= self.desktop_ui(ui);
        }
        #[cfg(target_arch = "wasm32")]
        {
            self.web_ui(ui);
        }
        reload |= ui.checkbox(&mut self.closed, "closed loop").changed();
        reload
    }

    /// Typed names, the system's file dialog, drop; files reload when they change.
    #[cfg(not(target_arch = "wasm32"))]
    fn desktop_ui(&mut self, ui: &mut egui::Ui) -> bool {
        let mut reload = false;
        for role in [Role::Path, Role::Model] {
            let (label, title) = match role {
                Role::Model => ("model file (empty: the built-in plane)", "OBJ model"),
                _ => ("path file (empty: the built-in spiral)", "control points"),
            };
            ui.label(label);
            ui.horizontal(|ui| {
                let text = match role {
                    Role::Model => &mut self.model_text,
                    _ => &mut self.path_text,
                };
                ui.text_edit_singleline(text);
                let mut dialog = rfd::FileDialog::new().set_title(title);
                if role == Role::Model {
                    dialog = dialog.add_filter("Wavefront OBJ", &["obj", "OBJ"]);
                }
                if ui.button("browse").clicked()
                    && let Some(f) = dialog.pick_file()
                {
                    self.set(role, Source::File(f));
                    reload = true;
                }
            });
        }
        if ui.button("open the typed files").clicked() {
            let name =
                |s: &str| (!s.trim().is_empty()).then(|| Source::File(PathBuf::from(s.trim())));
            self.path = name(&self.path_text);
            self.model = name(&self.model_text);
            reload = true;
        }
        ui.small(
            "or drop a control-point file or an .obj on the window; files reload when they change",
        );
        reload
    }

    /// The browser's file picker (its result arrives through the delivery), drop.
    #[cfg(target_arch = "wasm32")]
    fn web_ui(&mut self, ui: &mut egui::Ui) {
        let shown = |s: &str, none: &str| {
            if s.is_empty() {
                none.to_owned()
            } else {
                s.to_owned()
            }
        };
        ui.label(format!(
            "path: {}",
            shown(&self.path_text, "the built-in spiral")
        ));
        ui.label(format!(
            "model: {}",
            shown(&self.model_text, "the built-in plane")
        ));
        ui.horizontal(|ui| {
            if ui.button("open control points…").clicked() {
                crate::web::pick_file(self.delivery(), Role::Path);
            }
            if ui.button("open a model (.obj)…").clicked() {
                crate::web::pick_file(self.delivery(), Role::Model);
            }
        });
        ui.small("or drop a control-point file or an .obj on the page");
    }
}
