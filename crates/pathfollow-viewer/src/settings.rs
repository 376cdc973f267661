//! The panel's options of what the views show: the method or the comparison, the curve's
//! colour, the camera, the parts of the scene.

use eframe::egui;
use pathfollow_core::compare::Measure;
use pathfollow_core::frames::Method;
use pathfollow_render::SceneOptions;
use pathfollow_render::drawing::{PathOptions, method_color};
use pathfollow_render::overlay::Layout;

use super::color32;

/// What the user chose to see.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Settings {
    pub(super) method: Method,
    /// One view per method side by side.
    pub(super) compare: bool,
    /// In compare mode: one view with a ghost copy per method instead.
    pub(super) overlay: bool,
    pub(super) chase: bool,
    /// What the static lines show (the curve's colouring among them).
    pub(super) path: PathOptions,
    /// The ribbon of each view's frames along the curve.
    pub(super) ribbon: bool,
    pub(super) antialiasing: bool,
    /// The 3D views' resolution as a fraction of the window's pixels; decided on the first
    /// frame (see `views.rs`).
    pub(super) resolution: Option<f32>,
}

impl Settings {
    /// The settings the viewer starts with.
    pub(super) fn new(method: Method, compare: bool, chase: bool, antialiasing: bool) -> Self {
        Self {
            method,
            compare,
            overlay: false,
            chase,
            path: PathOptions::default(),
            ribbon: false,
            antialiasing,
            resolution: None,
        }
    }

    /// How the views show the methods: every method apart in compare mode, all in one
    /// view with the overlay, else the chosen one.
    pub(super) fn layout(&self) -> Layout {
        match (self.compare, self.overlay) {
            (true, false) => Layout::Grid(Method::ALL.to_vec()),
            (true, true) => Layout::Overlay(Method::ALL.to_vec()),
            _ => Layout::Single(self.method),
        }
    }

    /// The scene options of a view of `methods`.
    pub(super) fn scene_options(&self, methods: Vec<Method>) -> SceneOptions {
        SceneOptions {
            methods,
            path: self.path,
            ribbon: self.ribbon,
            ..SceneOptions::default()
        }
    }

    /// What the scene builders are made from: when it changes they are built again (and
    /// only then; never every frame).
    pub(super) fn scene_key(&self) -> SceneKey {
        SceneKey {
            layout: self.layout(),
            path: self.path,
            ribbon: self.ribbon,
        }
    }

    /// Their part of the panel.
    pub(super) fn ui(&mut self, ui: &mut egui::Ui) {
        ui.add_enabled_ui(!self.compare || self.overlay, |ui| {
            egui::ComboBox::from_label("method")
                .selected_text(self.method.name())
                .show_ui(ui, |ui| {
                    for m in Method::ALL {
                        ui.selectable_value(&mut self.method, m, m.name());
                    }
                });
        });
        ui.checkbox(&mut self.compare, "compare: one view per method");
        if self.compare {
            ui.checkbox(&mut self.overlay, "overlay: ghost copies in one view");
            ui.horizontal_wrapped(|ui| {
                for m in Method::ALL {
                    ui.colored_label(color32(method_color(m)), m.name());
                }
            });
        }
        let path = &mut self.path;
        egui::ComboBox::from_label("curve colour")
            .selected_text(path.curve_color.map_or("none", Measure::name))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut path.curve_color, None, "none");
                for m in [Measure::Ab, Measure::Twist, Measure::Step, Measure::Danger] {
                    ui.selectable_value(&mut path.curve_color, Some(m), m.name())
                        .on_hover_text(m.description());
                }
            });
        ui.checkbox(&mut self.ribbon, "ribbon: each frame's side along the path")
            .on_hover_text("a band across the frames (+X): light on their up side, dark beneath");
        ui.checkbox(&mut self.chase, "chase camera");
        ui.horizontal(|ui| {
            ui.checkbox(&mut path.control_polygon, "control polygon");
            ui.checkbox(&mut path.grid, "grid");
            ui.checkbox(&mut self.antialiasing, "antialiasing");
        });
        let path = &mut self.path;
        ui.checkbox(&mut path.thin, "thin out crowded points and tangents")
            .on_hover_text("draw at most one control point or tangent a few pixels across");
        ui.add(
            egui::Slider::new(&mut path.tangents_per_segment, 0..=16).text("tangents per segment"),
        );
        ui.add(
            egui::Slider::new(&mut path.tangent_scale, 0.02..=2.0)
                .logarithmic(true)
                .text("tangent length (x p')"),
        );
        if let Some(r) = &mut self.resolution {
            ui.add(egui::Slider::new(r, 0.25..=1.0).text("3D resolution"));
        }
    }
}

/// The settings a scene builder depends on: how the views show the methods, what the
/// static lines show and whether the ribbon is drawn.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SceneKey {
    layout: Layout,
    path: PathOptions,
    ribbon: bool,
}
