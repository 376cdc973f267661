//! The 3D views: one per method in compare mode (a grid, as `render --compare` lays it
//! out), else one; their cameras are linked (an orbit, pan or zoom in any view moves them
//! all, and the chase camera rides each view's own object). Each view is drawn by
//! `pathfollow-render` on egui's own wgpu device into a texture, which a paint callback
//! copies into the window ([`super::blit`]).

use std::sync::Arc;

use eframe::egui;
use pathfollow_core::compare::Along;
use pathfollow_core::frames::Method;
use pathfollow_core::mesh::Mesh;
use pathfollow_core::shot::Train;
use pathfollow_core::{EveryMethod, Path};
use pathfollow_render::drawing::{Annotations, color_map, colors, method_color};
use pathfollow_render::overlay::Grid;
use pathfollow_render::{
    Camera, Overlays, Prepared, RenderTarget, Renderer, SceneBuilder, TargetUse,
};

use super::before::BeforeEdit;
use super::blit::Blit;
use super::camera::OrbitCamera;
use super::color32;
use super::editor::{Edited, Editor, ScreenRect, ViewGeometry};
use super::keyed::Interpolated;
use super::phases::{Lap, Phases};
use super::settings::{SceneKey, Settings};

/// The 3D views' resolution as a fraction of the window's pixels on a software rasterizer
/// (every pixel costs CPU time there); 1 on a GPU.
const SOFTWARE_RESOLUTION: f32 = 0.5;

/// A double click puts the camera this many model sizes from the object.
const FOCUS_DISTANCE: f64 = 4.0;

/// What the views show.
#[derive(Clone, Copy)]
pub(super) struct ViewScene<'a> {
    pub(super) path: &'a Path,
    /// The model's mesh, centred and scaled.
    pub(super) mesh: &'a Arc<Mesh>,
    /// The loaded orienters, one per method, shared with the views.
    pub(super) methods: &'a EveryMethod,
    /// Every method's flips (the session's: `compare`'s), marked on a coloured curve.
    pub(super) flips: &'a [pathfollow_core::influence::FlipAt],
    /// The load or edit they came from.
    pub(super) generation: u64,
    /// The load from the files they came from: a new one is framed again.
    pub(super) load: u64,
    /// Where the object is drawn at interpolated keys (the exact pose as a ghost).
    pub(super) keyed: Option<&'a Interpolated>,
    /// The path before the last edit, drawn faint.
    pub(super) before: Option<&'a BeforeEdit>,
    /// Whether a gesture is moving points: the views then draw only the stretch it
    /// changed again ([`SceneBuilder::edited`]), until it ends.
    pub(super) dragging: bool,
    /// Where the object is: the global parameter.
    pub(super) u: f64,
    /// How far through its run the object is, `0..=1` (a second path's camera is as far
    /// through its own).
    pub(super) fraction: f64,
}

/// One view: its scene builder, the target it is drawn into and the copy's binding of that
/// target's picture (made together, at the view's size).
struct View {
    builder: SceneBuilder,
    drawn: Option<Shown>,
    /// The small picture from the seat in the view's corner, where it is shown.
    inset: Option<Shown>,
}

/// The views and their shared camera.
#[derive(Default)]
pub(super) struct Views {
    /// What the builders were made from, for which load or edit, and whether during a
    /// gesture.
    key: Option<(SceneKey, u64, bool)>,
    /// The load from the files the camera framed.
    framed: Option<u64>,
    views: Vec<View>,
    /// One renderer draws every view, each into a target of its own, so that views share
    /// the model's and the path's GPU buffers.
    renderer: Option<Renderer>,
    /// The copy of the views' pictures into the window.
    blit: Option<Blit>,
    orbit: Option<OrbitCamera>,
    /// The aspect ratio the orbit was framed for, while it is the default framing (no
    /// orbit, pan, zoom or focus since): a view of another shape (the window resized, the
    /// panels laid out after the first frame) is framed again.
    framed_for: Option<f64>,
    samples: u32,
    /// The last draw error, shown in the panel.
    pub(super) error: Option<String>,
}

impl Views {
    /// Frames everything again on the next draw.
    pub(super) fn reset_camera(&mut self) {
        self.orbit = None;
    }

    /// Builds the scene builders again where the settings or the loaded scene changed (and
    /// only then: a frame reuses them, so its cost does not grow with the path).
    fn prepare(
        &mut self,
        ViewScene {
            mesh,
            methods,
            flips,
            generation,
            load,
            dragging,
            ..
        }: ViewScene<'_>,
        settings: &Settings,
    ) {
        let key = (settings.scene_key(), generation, dragging);
        if self.key.as_ref() == Some(&key) {
            return;
        }
        // a drag frame of the same scene: the builders draw the changed stretch again, over
        // the rest as it was drawn (a long path's lines are most of a frame's cost)
        if dragging
            && self.framed == Some(load)
            && self.key.as_ref().is_some_and(|k| k.0 == key.0)
            && let Some(edited) = self
                .views
                .iter()
                .map(|v| v.builder.edited(methods))
                .collect::<Option<Vec<_>>>()
        {
            for (view, builder) in self.views.iter_mut().zip(edited) {
                view.builder = builder;
            }
            self.key = Some(key);
            return;
        }
        // keep the targets of the views that stay
        let mut drawn: Vec<_> = self.views.drain(..).map(|v| v.drawn).collect();
        let layout = settings.layout();
        drawn.resize_with(layout.views().len(), || None);
        let options = layout
            .views()
            .into_iter()
            .map(|methods| settings.scene_options(methods))
            .collect();
        // compare's samples of the methods the session prepared, where the curve is coloured
        let along = Along::for_curve_color(methods, settings.path.curve_color);
        let prepared = Prepared {
            methods,
            along: along.as_ref(),
            flips,
        };
        self.views = SceneBuilder::for_views(prepared, mesh, options)
            .into_iter()
            .zip(drawn)
            .map(|(builder, drawn)| View {
                builder,
                drawn,
                inset: None,
            })
            .collect();
        if self.framed.is_some_and(|f| f != load) {
            self.orbit = None; // a new scene: frame it (an edit keeps the camera)
        }
        self.framed = Some(load);
        self.key = Some(key);
    }

    /// Draws the views into the available space.
    pub(super) fn ui(
        &mut self,
        ui: &mut egui::Ui,
        frame: &mut eframe::Frame,
        scene: ViewScene<'_>,
        settings: &mut Settings,
        mut editor: Option<&mut Editor>,
        (phases, lap): (&mut Phases, &mut Lap),
    ) {
        let Some(render_state) = frame.wgpu_render_state() else {
            ui.label("this viewer needs the wgpu renderer");
            return;
        };
        // egui lays the panels out on its first frame before it knows their sizes (the
        // readout's height), so that the views' area changes on the second: they start
        // there, and a long path's lines and layer are made once, at the size they keep (on
        // the page the layer of the 100,000-point walk is about 0.1 s of SwiftShader's time)
        if ui.ctx().cumulative_frame_nr() == 0 {
            ui.ctx().request_repaint();
            return;
        }
        let (path, mesh, methods, u) = (scene.path, scene.mesh, scene.methods, scene.u);
        let fraction = scene.fraction;
        self.prepare(scene, settings);
        lap.lap(phases, "views: prepare");
        let resolution = *settings.resolution.get_or_insert_with(|| {
            if is_software(&render_state.adapter.get_info()) {
                SOFTWARE_RESOLUTION
            } else {
                1.0
            }
        });
        let samples = if settings.antialiasing { 4 } else { 1 };
        if samples != self.samples {
            // a new renderer with the other sample count, and targets for it
            self.renderer = None;
            for v in &mut self.views {
                v.drawn = None;
            }
            self.samples = samples;
        }
        let area = ui.available_rect_before_wrap();
        let compare = self.views.len() > 1;
        let grid = Grid::for_views(self.views.len(), area.width() as u32, area.height() as u32);
        let cell = egui::vec2(grid.cell_width as f32, grid.cell_height as f32);
        let ppp = ui.ctx().pixels_per_point() * resolution;
        let (w, h) = (
            ((cell.x * ppp) as u32).max(16),
            ((cell.y * ppp) as u32).max(16),
        );
        let aspect = f64::from(w) / f64::from(h);
        if self
            .framed_for
            .is_some_and(|a| (a - aspect).abs() > 1e-3 * aspect)
        {
            self.orbit = None;
        }
        if self.orbit.is_none() {
            self.framed_for = Some(aspect);
        }
        let orbit = *self.orbit.get_or_insert_with(|| {
            OrbitCamera::from_camera(&self.views[0].builder.default_camera(aspect))
        });
        // a fixed camera chosen in the panel stands where the orbit is
        settings.shot.fix_at(orbit.camera().eye);
        let rig = settings.shot.rig();
        let inset = settings.shot.inset();
        let train = settings.shot.train(|| {
            Train::default_spacing(
                mesh,
                pathfollow_core::axes::ModelAxes::default().to_canonical(),
            )
        });
        let mut responses = Vec::new();
        for (i, view) in self.views.iter_mut().enumerate() {
            let (x0, y0) = grid.origin(i);
            let rect = egui::Rect::from_min_size(area.min + egui::vec2(x0 as f32, y0 as f32), cell);
            let camera = match &rig {
                Some(rig) => {
                    view.builder
                        .rig_camera(rig, settings.shot.fov_deg.to_radians(), u, fraction)
                }
                None => orbit.camera(),
            };
            let keyed = scene.keyed.map(|keyed| move |method| keyed.at(method, u));
            let view_methods = view.builder.methods();
            let ghosts = scene
                .before
                .map(|b| b.ghosts(view_methods, u))
                .unwrap_or_default();
            let lines = scene
                .before
                .map(|b| b.lines(view_methods))
                .unwrap_or_default();
            let overlays = Overlays {
                keyed: keyed.as_ref().map(|k| k as &dyn Fn(Method) -> glam::DQuat),
                ghosts: &ghosts,
                lines: &lines,
                train,
            };
            lap.lap(phases, "views: overlays");
            let mut scene = view.builder.scene_with(u, camera, (w, h), &overlays);
            scene.line_width_scale = resolution;
            lap.lap(phases, "views: lines");
            let renderer = self.renderer.get_or_insert_with(|| {
                let info = render_state.adapter.get_info();
                Renderer::with_device(
                    render_state.device.clone(),
                    render_state.queue.clone(),
                    format!("{} ({:?})", info.name, info.backend),
                    samples,
                )
            });
            let device = &render_state.device;
            let blit = self
                .blit
                .get_or_insert_with(|| Blit::new(device, render_state.target_format));
            let bound = match draw_shown(&mut view.drawn, (renderer, blit, device), &scene, (w, h))
            {
                Ok(bound) => bound,
                Err(e) => {
                    self.error = Some(e);
                    return;
                }
            };
            lap.lap(phases, "views: draw");
            ui.painter().add(blit.paint(rect, bound));
            if let Some(seat) = &inset {
                // a quarter of the view's width, in its bottom right corner
                let (iw, ih) = ((w / 4).max(16), (h / 4).max(16));
                let size = egui::vec2(rect.width() / 4.0, rect.height() / 4.0);
                let corner =
                    egui::Rect::from_min_size(rect.max - size - egui::vec2(6.0, 6.0), size);
                let seen =
                    view.builder
                        .rig_camera(seat, settings.shot.fov_deg.to_radians(), u, fraction);
                let mut small = view.builder.scene_with(u, seen, (iw, ih), &overlays);
                small.line_width_scale = resolution;
                let bound =
                    match draw_shown(&mut view.inset, (renderer, blit, device), &small, (iw, ih)) {
                        Ok(bound) => bound,
                        Err(e) => {
                            self.error = Some(e);
                            return;
                        }
                    };
                ui.painter().add(blit.paint(corner, bound));
                ui.painter().rect_stroke(
                    corner,
                    0.0,
                    egui::Stroke::new(1.0, egui::Color32::from_gray(120)),
                    egui::StrokeKind::Outside,
                );
                label(
                    ui,
                    corner.min + egui::vec2(4.0, 2.0),
                    "seat",
                    egui::Color32::from_gray(60),
                );
                lap.lap(phases, "views: inset");
            }
            let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
            annotate(ui, rect, view.builder.annotations(), &camera, (w, h));
            let screen = ScreenRect {
                min: glam::Vec2::new(rect.min.x, rect.min.y),
                max: glam::Vec2::new(rect.max.x, rect.max.y),
            };
            let geometry = ViewGeometry::new(screen, camera, (w, h));
            let shown = Edited {
                path,
                methods,
                method: view.builder.methods()[0],
                model_size: view.builder.model_size(),
            };
            if let Some(editor) = editor.as_deref_mut() {
                editor.project(i, &geometry);
                editor.paint(ui, i, &geometry, &shown);
            }
            if compare {
                let m = view.builder.methods()[0];
                label(
                    ui,
                    rect.min + egui::vec2(8.0, 4.0),
                    m.name(),
                    color32(method_color(m)),
                );
            }
            responses.push((response, geometry, shown));
        }
        if compare && self.views.len() < grid.cells() {
            let (x0, y0) = grid.origin(self.views.len());
            let rect = egui::Rect::from_min_size(area.min + egui::vec2(x0 as f32, y0 as f32), cell);
            legend(ui, rect, &self.views, self.views[0].builder.annotations());
        }
        if compare {
            // thin borders between the cells
            let stroke = egui::Stroke::new(1.0, egui::Color32::from_gray(170));
            for c in 1..grid.cols {
                let x = area.min.x + (c * grid.cell_width) as f32;
                ui.painter().vline(x, area.y_range(), stroke);
            }
            for r in 1..grid.rows {
                let y = area.min.y + (r * grid.cell_height) as f32;
                ui.painter().hline(area.x_range(), y, stroke);
            }
        }
        ui.allocate_rect(area, egui::Sense::hover());
        lap.lap(phases, "views: overlays");
        // one camera for all the views: whichever view the pointer moves, all follow
        let before = self.orbit;
        let orbit = self.orbit.as_mut().expect("set above");
        let editing = editor.as_ref().is_some_and(|e| e.on);
        for (i, (response, geometry, shown)) in responses.into_iter().enumerate() {
            // in edit mode the left button edits; with Alt, or the middle button, it orbits
            let took = editor
                .as_deref_mut()
                .is_some_and(|e| e.pointer(ui, i, &response, geometry, &shown));
            let d = response.drag_delta();
            let middle = response.dragged_by(egui::PointerButton::Middle);
            if (response.dragged_by(egui::PointerButton::Primary) && !took) || (editing && middle) {
                orbit.orbit(f64::from(d.x), f64::from(d.y));
                continue;
            }
            if response.dragged_by(egui::PointerButton::Secondary) || middle {
                orbit.pan(f64::from(d.x), f64::from(d.y), f64::from(cell.y));
            }
            if response.hovered() {
                let scroll = ui.input(|i| i.smooth_scroll_delta.y);
                if scroll != 0.0 {
                    orbit.zoom(f64::from(scroll));
                }
            }
            if response.double_clicked() {
                orbit.target = path.position(u);
                orbit.distance = f64::from(mesh.size()) * FOCUS_DISTANCE;
            }
        }
        // a camera the person moved is theirs: no framing again
        if self.orbit != before {
            self.framed_for = None;
        }
    }
}

/// Whether the adapter rasterizes on the CPU: Mesa's llvmpipe and lavapipe say so, WebGL on
/// SwiftShader in a browser only by its name.
fn is_software(info: &eframe::wgpu::AdapterInfo) -> bool {
    let name = info.name.to_ascii_lowercase();
    info.device_type == eframe::wgpu::DeviceType::Cpu
        || ["swiftshader", "llvmpipe", "lavapipe", "software"]
            .iter()
            .any(|s| name.contains(s))
}

/// Text with a thin dark shadow, so that light colours read on the light background.
fn label(ui: &egui::Ui, at: egui::Pos2, text: &str, color: egui::Color32) {
    let font = egui::FontId::proportional(16.0);
    let painter = ui.painter();
    painter.text(
        at + egui::vec2(1.0, 1.0),
        egui::Align2::LEFT_TOP,
        text,
        font.clone(),
        egui::Color32::from_black_alpha(90),
    );
    painter.text(at, egui::Align2::LEFT_TOP, text, font, color);
}

/// The scene's annotations over its view: the flip labels and the colour bar.
fn annotate(ui: &egui::Ui, rect: egui::Rect, a: &Annotations, camera: &Camera, (w, h): (u32, u32)) {
    let scale = egui::vec2(rect.width() / w as f32, rect.height() / h as f32);
    for mark in &a.marks {
        if let Some((x, y)) = camera.project(mark.at, w, h) {
            let at = rect.min + egui::vec2(x as f32 * scale.x + 10.0, y as f32 * scale.y + 4.0);
            if rect.contains(at) {
                label(ui, at, &mark.text, color32(mark.color));
            }
        }
    }
    if let Some(bar) = &a.color_bar {
        let at = egui::pos2(rect.min.x + 10.0, rect.max.y - 40.0);
        color_bar(ui, at, (rect.width() * 0.35).clamp(80.0, 280.0), bar);
    }
}

/// A colour bar at `at` (top-left of its text), `width` points wide.
fn color_bar(
    ui: &egui::Ui,
    at: egui::Pos2,
    width: f32,
    bar: &pathfollow_render::drawing::ColorBar,
) {
    let painter = ui.painter();
    let font = egui::FontId::proportional(12.0);
    let dark = egui::Color32::from_gray(40);
    painter.text(
        at,
        egui::Align2::LEFT_TOP,
        bar.measure.description(),
        font.clone(),
        dark,
    );
    let top = at.y + 15.0;
    let steps = 48;
    for i in 0..steps {
        let x = at.x + width * i as f32 / steps as f32;
        let r = egui::Rect::from_min_max(
            egui::pos2(x, top),
            egui::pos2(x + width / steps as f32 + 0.5, top + 8.0),
        );
        painter.rect_filled(
            r,
            0.0,
            color32(color_map(bar.measure, (i as f64 + 0.5) / steps as f64)),
        );
    }
    let (lo, hi) = bar.range;
    painter.text(
        egui::pos2(at.x, top + 9.0),
        egui::Align2::LEFT_TOP,
        format!("{lo:.1}"),
        font.clone(),
        dark,
    );
    painter.text(
        egui::pos2(at.x + width, top + 9.0),
        egui::Align2::RIGHT_TOP,
        format!("{hi:.1}"),
        font,
        dark,
    );
}

/// The spare cell of the grid: the methods in their colours, and the colour bar.
fn legend(ui: &egui::Ui, rect: egui::Rect, views: &[View], a: &Annotations) {
    ui.painter()
        .rect_filled(rect, 0.0, color32(colors::BACKGROUND));
    let mut at = rect.min + egui::vec2(12.0, 10.0);
    label(ui, at, "methods", egui::Color32::from_gray(40));
    for v in views {
        at.y += 22.0;
        let m = v.builder.methods()[0];
        let c = color32(method_color(m));
        ui.painter().rect_filled(
            egui::Rect::from_min_size(at + egui::vec2(0.0, 4.0), egui::vec2(12.0, 12.0)),
            2.0,
            c,
        );
        label(ui, at + egui::vec2(18.0, 0.0), m.name(), c);
    }
    if let Some(bar) = &a.color_bar {
        color_bar(
            ui,
            at + egui::vec2(0.0, 34.0),
            (rect.width() - 30.0).clamp(60.0, 280.0),
            bar,
        );
    }
}

/// A picture shown in the window: its target, drawn by the renderer, and the blit's binding
/// of it.
type Shown = (RenderTarget, eframe::wgpu::BindGroup);

/// Draws `scene` into `shown`'s target, made anew (and bound for the blit) where there is
/// none of `size` pixels yet; the binding to paint, or what went wrong in words.
fn draw_shown<'s>(
    shown: &'s mut Option<Shown>,
    (renderer, blit, device): (&mut Renderer, &Blit, &eframe::wgpu::Device),
    scene: &pathfollow_render::Scene,
    (width, height): (u32, u32),
) -> Result<&'s eframe::wgpu::BindGroup, String> {
    let kept = shown.take().filter(|(t, _)| t.size() == (width, height));
    let drawn = match kept {
        Some(drawn) => drawn,
        None => {
            let target = renderer
                .target(width, height, TargetUse::Show)
                .map_err(|e| e.to_string())?;
            let bound = blit.bind(device, target.view());
            (target, bound)
        }
    };
    let (target, bound) = shown.insert(drawn);
    renderer.draw(scene, target).map_err(|e| e.to_string())?;
    Ok(bound)
}
