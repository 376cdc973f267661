//! The files the viewer shows: the control points and the model, where each comes from, as
//! typed, and whether they changed on disk. How a person chooses them is the platform's
//! (`platform::Platform`): on the desktop typed names, the system's file dialog and files dropped
//! on the window, reloaded when they change on disk; in the browser the file picker, files
//! dropped on the page, and files fetched from the page's own site.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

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

    /// When a file on disk last changed (`None` for bytes, and where the platform has no
    /// files: the page).
    fn modified(&self) -> Option<std::time::SystemTime> {
        match self {
            Source::File(f) => std::fs::metadata(f).and_then(|m| m.modified()).ok(),
            Source::Bytes(_) => None,
        }
    }

    /// The name to show: a file's as typed, or the name given to the bytes.
    pub(crate) fn name(&self) -> String {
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
    /// Ignore the tilts of the control-point file (its fourth column).
    pub no_tilt: bool,
    /// The file's points are through points ([`pathfollow_core::through`]).
    pub through: bool,
    /// OBJ model; the built-in plane without one.
    model: Option<Source>,
    /// The files a model names (a glTF's `.bin`, an OBJ's `.mtl`) given with it by name
    /// (dropped or picked on the page), the latest of each name.
    companions: Vec<NamedBytes>,
    /// The one colour to draw the model in (`--model-colour`), linear.
    pub model_color: Option<glam::Vec4>,
    path_text: String,
    model_text: String,
    /// The files on disk the model named when it was last loaded (an OBJ's `.mtl`
    /// libraries, a glTF's `.bin` buffers), watched with it.
    named: Vec<PathBuf>,
    /// When the path, the model and each of `named` last changed, as of the last load.
    stamps: Vec<Option<std::time::SystemTime>>,
    last_check: f64,
    delivery: Delivery,
}

impl Files {
    pub(crate) fn new(path: Option<Source>, closed: bool, model: Option<Source>) -> Self {
        let text = |s: &Option<Source>| s.as_ref().map(Source::name).unwrap_or_default();
        Self {
            path_text: text(&path),
            model_text: text(&model),
            named: Vec::new(),
            stamps: Vec::new(),
            path,
            closed,
            no_tilt: false,
            through: false,
            model,
            companions: Vec::new(),
            model_color: None,
            last_check: 0.0,
            delivery: Delivery::default(),
        }
    }

    /// Where files that arrive later are handed in.
    #[must_use]
    pub fn delivery(&self) -> Delivery {
        self.delivery.clone()
    }

    /// Sets a file: the control points or the model, or either by its name (an `.obj` is
    /// the model); `None`: the built-in one (of a role that names it).
    pub fn set(&mut self, role: Role, source: Option<Source>) {
        let name = source.as_ref().map(Source::name).unwrap_or_default();
        if role == Role::ByName
            && pathfollow_io::scene::is_model_companion(&name)
            && let Some(Source::Bytes(bytes)) = source
        {
            self.add_companion(bytes);
            return;
        }
        let (slot, text) = match role {
            Role::Model => (&mut self.model, &mut self.model_text),
            Role::Path => (&mut self.path, &mut self.path_text),
            Role::ByName if source.is_none() => return,
            Role::ByName if pathfollow_io::scene::model_format(&name).is_some() => {
                (&mut self.model, &mut self.model_text)
            }
            Role::ByName => (&mut self.path, &mut self.path_text),
        };
        *text = name;
        *slot = source;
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
            self.set(role, Some(Source::Bytes(bytes)));
        }
        any
    }

    /// Keeps a file the model may name (the latest of its name).
    pub fn add_companion(&mut self, bytes: NamedBytes) {
        self.companions.retain(|c| c.name != bytes.name);
        self.companions.push(bytes);
    }

    /// The files given by name that the model may name (a `.bin`, an `.mtl`).
    pub(crate) fn companions(&self) -> &[NamedBytes] {
        &self.companions
    }

    /// The bytes of the control points and the model (`None`: the built-ins).
    pub(crate) fn read(&self) -> Result<(Option<NamedBytes>, Option<NamedBytes>), InputError> {
        Ok((
            self.path.as_ref().map(Source::read).transpose()?,
            self.model.as_ref().map(Source::read).transpose()?,
        ))
    }

    /// The files on disk that `model` (the model's bytes as read) names, beside it: what
    /// [`Files::loaded`] watches with it.
    pub(crate) fn named_by(&self, model: &NamedBytes) -> Vec<PathBuf> {
        let Some(Source::File(file)) = &self.model else {
            return Vec::new();
        };
        let folder = file.parent().unwrap_or_else(|| std::path::Path::new(""));
        pathfollow_io::scene::files_named_by(model)
            .into_iter()
            .map(|name| folder.join(name))
            .collect()
    }

    /// Remembers the files' times after a load, with the files the model named (`named`,
    /// [`Files::named_by`]; `None`: the same as before), so that only a later change of any
    /// of them reloads.
    pub(crate) fn loaded(&mut self, named: Option<Vec<PathBuf>>) {
        if let Some(named) = named {
            self.named = named;
        }
        self.stamps = self.stamps_now();
    }

    /// When each watched file last changed.
    fn stamps_now(&self) -> Vec<Option<std::time::SystemTime>> {
        let on_disk = |f: &PathBuf| std::fs::metadata(f).and_then(|m| m.modified()).ok();
        [
            self.path.as_ref().and_then(Source::modified),
            self.model.as_ref().and_then(Source::modified),
        ]
        .into_iter()
        .chain(self.named.iter().map(on_disk))
        .collect()
    }

    /// Whether a file changed on disk since it was loaded (checked every half second of
    /// egui's clock `now`).
    pub(crate) fn changed(&mut self, now: f64) -> bool {
        if now - self.last_check < WATCH_INTERVAL_S {
            return false;
        }
        self.last_check = now;
        self.stamps_now() != self.stamps
    }

    /// Where the control points come from (`None`: the built-in spiral).
    pub(crate) fn path_source(&self) -> Option<&Source> {
        self.path.as_ref()
    }

    /// The control points' name for the title: the file's name without its folder.
    pub(crate) fn path_name(&self) -> String {
        match &self.path {
            None => "the built-in spiral".to_owned(),
            Some(s) => {
                let name = s.name();
                name.rsplit(['/', '\\']).next().unwrap_or(&name).to_owned()
            }
        }
    }

    /// The control points were saved to `saved`: they come from there now, and the save
    /// itself is no change on disk to reload.
    pub(crate) fn saved(&mut self, saved: Source) {
        self.path_text = saved.name();
        self.path = Some(saved);
        self.loaded(None);
    }

    /// The names typed or shown for the control points and the model.
    pub(crate) fn texts_mut(&mut self) -> (&mut String, &mut String) {
        (&mut self.path_text, &mut self.model_text)
    }
}
