//! The desktop window: eframe's native runner.

use std::sync::Arc;

use anyhow::Result;
use eframe::egui;

use crate::{Report, Viewer, ViewerOptions};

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
