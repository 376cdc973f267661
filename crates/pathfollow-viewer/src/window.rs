//! The window's own business: its title, closing with unsaved edits (save, discard or keep
//! editing), and the picture a test asks for before the window closes by itself.

use std::sync::{Arc, Mutex};

use anyhow::Result;
use eframe::egui;

use crate::Viewer;
use crate::editor::Ask;

/// Where the window's picture stands.
#[derive(Debug, Default)]
enum Screenshot {
    /// Not asked for yet.
    #[default]
    NotAsked,
    /// Asked for, not there yet.
    Coming,
    /// Taken.
    Taken(Arc<egui::ColorImage>),
}

/// The window's picture as PNG.
fn screenshot_png(image: &egui::ColorImage) -> Result<Vec<u8>> {
    let [w, h] = image.size;
    let picture = pathfollow_render::Picture {
        width: w as u32,
        height: h as u32,
        rgba: image.pixels.iter().flat_map(|c| c.to_array()).collect(),
    };
    Ok(pathfollow_render::encode::png(&picture)?)
}

/// The window's closing and its picture.
#[derive(Default)]
pub(crate) struct Window {
    /// Closing was asked with unsaved edits: the dialog shows.
    confirm_quit: bool,
    /// Closing is allowed now (the dialog's answer, or a test's `quit_after`).
    allow_close: bool,
    /// The title last sent to the window.
    title: String,
    /// Close after this many seconds (tests).
    quit_after: Option<f64>,
    /// The picture of the window to take before quitting, where one is asked for.
    screenshot: Option<Arc<Mutex<Screenshot>>>,
}

impl Window {
    /// The window of a run that closes after `quit_after` seconds (tests), with a picture
    /// first where `screenshot`.
    pub(crate) fn new(quit_after: Option<f64>, screenshot: bool) -> Window {
        Window {
            quit_after,
            screenshot: screenshot.then(Default::default),
            ..Default::default()
        }
    }
}

impl Viewer {
    /// Closing the window with unsaved edits asks first: save, discard or keep editing.
    pub(crate) fn close_or_ask(&mut self, ctx: &egui::Context) {
        let window = &mut self.window;
        if ctx.input(|i| i.viewport().close_requested())
            && self.session.dirty()
            && !window.allow_close
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            window.confirm_quit = true;
        }
        if !window.confirm_quit {
            return;
        }
        egui::Window::new("unsaved changes")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .show(ctx, |ui| {
                ui.label("The path has edits that are not saved.");
                ui.horizontal(|ui| {
                    if ui.button("save and quit").clicked() {
                        self.session.save(&mut *self.platform, Ask::Save);
                        if !self.session.dirty() {
                            self.window.allow_close = true;
                            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                        }
                        self.window.confirm_quit = false;
                    }
                    if ui.button("quit without saving").clicked() {
                        self.window.allow_close = true;
                        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                    }
                    if ui.button("keep editing").clicked() {
                        self.window.confirm_quit = false;
                    }
                });
            });
    }

    /// The window's title: the path's file name, and a mark while edits are unsaved; sent
    /// to the window when it changes.
    pub(crate) fn title(&mut self, ctx: &egui::Context) -> String {
        let name = self.session.files.path_name();
        let mark = if self.session.dirty() {
            " • unsaved"
        } else {
            ""
        };
        let title = format!("pathfollow — {name}{mark}");
        if title != self.window.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.window.title = title.clone();
        }
        title
    }

    /// At `quit_after`: the picture, if asked for, then close.
    pub(crate) fn quit_when_due(&mut self, ctx: &egui::Context, elapsed: f64) {
        let window = &mut self.window;
        if !window.quit_after.is_some_and(|q| elapsed >= q) {
            return;
        }
        window.allow_close = true;
        let Some(slot) = &window.screenshot else {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            return;
        };
        let taken = slot
            .lock()
            .map(|mut s| std::mem::take(&mut *s))
            .unwrap_or_default();
        match taken {
            Screenshot::Taken(image) => {
                match screenshot_png(&image) {
                    Ok(png) => {
                        if let Ok(mut r) = self.report.lock() {
                            r.screenshot = Some(png);
                        }
                    }
                    Err(e) => self.session.error = Some(format!("{e:#}")),
                }
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            Screenshot::Coming => {
                // asked, not yet there
                if let Ok(mut s) = slot.lock() {
                    *s = Screenshot::Coming;
                }
            }
            Screenshot::NotAsked => {
                if let Ok(mut s) = slot.lock() {
                    *s = Screenshot::Coming;
                }
                let slot = slot.clone();
                ctx.request_screenshot(move |image| {
                    if let Ok(mut s) = slot.lock() {
                        *s = Screenshot::Taken(image);
                    }
                });
            }
        }
    }
}
