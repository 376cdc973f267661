//! What differs between the desktop window and the web page, behind one small interface:
//! how a person chooses files and drops them, the panel's extras (the page's downloads),
//! and where a long path's analysis is made off the frame ([`Analyst`]: a thread, a
//! worker). `native.rs` and `web/` implement them; only the crate root names them, and the
//! rest of the viewer sees these traits.

use std::sync::Arc;

use eframe::egui;
use pathfollow_core::Path;
use pathfollow_core::compare::Measure;
use pathfollow_core::frames::Method;
use pathfollow_core::mesh::Mesh;

use pathfollow_core::EveryMethod;

use crate::analysis::Analysis;
use crate::files::{Files, Source};

/// Where a long path's analysis is made, off the frame so that the views draw meanwhile:
/// a thread on the desktop, a worker on the page (which has no threads).
pub(crate) trait Analyst {
    /// Starts the analysis of `methods` on their path.
    fn start(&mut self, methods: &EveryMethod) -> Box<dyn Analysing>;
}

/// An analysis under way.
pub(crate) trait Analysing {
    /// The analysis once it is done (handed out once), or why it could not be made.
    fn take(&mut self) -> Option<Result<Analysis, String>>;
}

/// A platform's part of the viewer.
pub(crate) trait Platform {
    /// The part of the panel that chooses `files`; whether to load again.
    fn files_ui(&mut self, files: &mut Files, ui: &mut egui::Ui) -> bool;

    /// Takes files dropped on the window or the page into `files` (an `.obj` is the model,
    /// anything else the path); whether any is there now (on the page their bytes arrive
    /// later, through the files' delivery).
    fn take_dropped(
        &mut self,
        files: &mut Files,
        dropped: Vec<Arc<dyn egui::DroppedFile + Send + Sync>>,
    ) -> bool;

    /// Saves the edited control points: to the file they came from (`to`), or where the
    /// person chooses (`choose`, or no file). Where they are now (`None`: the person
    /// cancelled the choice); an error in one line, the edits kept.
    fn save(&mut self, save: &Save<'_>) -> Result<Option<Source>, String>;

    /// Whether the editor's state ([`crate::EditState`]) is read by tests and tools here
    /// (the page's status attributes; on the desktop, where a state file is named).
    fn reports_edit_state(&self) -> bool;

    /// Parts of the panel of this platform's own, for the scene shown (the page's
    /// downloads); none by default.
    fn extras_ui(&mut self, ui: &mut egui::Ui, shown: &ForDownload<'_>) {
        let _ = (ui, shown);
    }
}

/// What the viewer shows now: the scene and the settings that downloads follow.
#[derive(Debug, Clone, Copy)]
#[allow(
    dead_code,
    reason = "the page's downloads read it; the desktop has none"
)]
pub(crate) struct ForDownload<'a> {
    /// The path.
    pub(crate) path: &'a Path,
    /// The model's mesh, centred and scaled.
    pub(crate) mesh: &'a Mesh,
    /// The method shown (the first of compare mode's).
    pub(crate) method: Method,
    /// Whether every method is shown.
    pub(crate) compare: bool,
    /// What the curve is coloured by, if anything.
    pub(crate) curve_color: Option<Measure>,
}

/// A save asked for: the text of the control-point file, and where.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Save<'a> {
    /// The file's text (`pathfollow_export::points`).
    pub(crate) text: &'a str,
    /// Where the control points came from (`None`: the built-in spiral).
    pub(crate) to: Option<&'a Source>,
    /// Choose the name now ("save as").
    #[cfg_attr(
        target_arch = "wasm32",
        allow(dead_code, reason = "the page's save is always a download")
    )]
    pub(crate) choose: bool,
}
