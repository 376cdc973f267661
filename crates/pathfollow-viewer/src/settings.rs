//! The panel's options of what the views show: the method or the comparison, the curve's
//! colour, the camera, the parts of the scene.

use eframe::egui;
use pathfollow_core::compare::Measure;
use pathfollow_core::frames::Method;
use pathfollow_render::SceneOptions;
use pathfollow_render::drawing::{PathOptions, method_color};
use pathfollow_render::overlay::Layout;

use glam::DVec3;
use pathfollow_core::shot::{
    CameraPath, CameraRig, DEFAULT_CHASE_ABOVE, DEFAULT_CHASE_BEHIND, DEFAULT_FOV_DEG,
    DEFAULT_SEAT_ABOVE, Train,
};

use super::color32;

/// What the user chose to see.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Settings {
    pub(super) method: Method,
    /// One view per method side by side.
    pub(super) compare: bool,
    /// In compare mode: one view with a ghost copy per method instead.
    pub(super) overlay: bool,
    /// The camera the views are seen by, and the train on the path.
    pub(super) shot: Shot,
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
    pub(super) fn new(method: Method, compare: bool, shot: Shot, antialiasing: bool) -> Self {
        Self {
            method,
            compare,
            overlay: false,
            shot,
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
        self.shot.ui(ui);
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

/// The cameras the panel offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum CameraKind {
    /// Orbit, pan and zoom with the mouse.
    Orbit,
    /// Behind and above the object, rolled with it.
    Chase,
    /// At the object looking along its nose: the ride's onboard view.
    Seat,
    /// On the second path the viewer was started with (`--camera path:FILE`).
    Path,
    /// Standing still, turning to keep the object at the centre.
    Fixed,
    /// The orbit, with a small picture from the seat in a corner of each view.
    OrbitWithSeat,
}

impl CameraKind {
    const ALL: [CameraKind; 6] = [
        CameraKind::Orbit,
        CameraKind::Chase,
        CameraKind::Seat,
        CameraKind::Path,
        CameraKind::Fixed,
        CameraKind::OrbitWithSeat,
    ];

    fn name(self) -> &'static str {
        match self {
            CameraKind::Orbit => "orbit",
            CameraKind::Chase => "chase",
            CameraKind::Seat => "seat",
            CameraKind::Path => "path",
            CameraKind::Fixed => "fixed",
            CameraKind::OrbitWithSeat => "orbit, seat inset",
        }
    }
}

/// The camera the views are seen by and the train on the path: the panel's choice, and
/// what each choice stands for (the chase's and the seat's distances, the second path, the
/// fixed camera's place).
#[derive(Debug, Clone)]
pub(super) struct Shot {
    pub(super) camera: CameraKind,
    /// Model sizes behind and above, of the chase.
    chase: (f64, f64),
    /// Model sizes above, of the seat.
    seat: f64,
    /// The second path, where the viewer was started with one.
    path: Option<CameraPath>,
    /// Where the fixed camera stands; `None` until it is chosen, when it takes the orbit's
    /// eye ([`Shot::fix_at`]).
    fixed: Option<DVec3>,
    /// Vertical field of view of every camera but the orbit, degrees.
    pub(super) fov_deg: f64,
    /// Copies of the object on the path (1: just the object).
    pub(super) objects: u32,
    /// Their spacing along the arc, path units; `None` until the model's length gives the
    /// default ([`Shot::space_for`]).
    pub(super) spacing: Option<f64>,
}

impl Default for Shot {
    fn default() -> Self {
        Shot {
            camera: CameraKind::Orbit,
            chase: (DEFAULT_CHASE_BEHIND, DEFAULT_CHASE_ABOVE),
            seat: DEFAULT_SEAT_ABOVE,
            path: None,
            fixed: None,
            fov_deg: DEFAULT_FOV_DEG,
            objects: 1,
            spacing: None,
        }
    }
}

impl PartialEq for Shot {
    fn eq(&self, other: &Shot) -> bool {
        let same_path = match (&self.path, &other.path) {
            (Some(a), Some(b)) => std::ptr::eq(a.path(), b.path()),
            (a, b) => a.is_none() && b.is_none(),
        };
        same_path
            && (self.camera, self.chase, self.seat, self.fixed, self.fov_deg)
                == (
                    other.camera,
                    other.chase,
                    other.seat,
                    other.fixed,
                    other.fov_deg,
                )
            && (self.objects, self.spacing) == (other.objects, other.spacing)
    }
}

impl Shot {
    /// The shot a start with `rig` (the command line's `--camera`, the page's `camera=`)
    /// and a train of `objects`, `spacing` apart, asks for.
    pub(super) fn starting(
        rig: Option<CameraRig>,
        fov_deg: f64,
        objects: u32,
        spacing: Option<f64>,
    ) -> Shot {
        let mut shot = Shot {
            fov_deg,
            objects: objects.max(1),
            spacing,
            ..Shot::default()
        };
        match rig {
            None => {}
            Some(CameraRig::Chase { behind, above }) => {
                shot.camera = CameraKind::Chase;
                shot.chase = (behind, above);
            }
            Some(CameraRig::Seat { above }) => {
                shot.camera = CameraKind::Seat;
                shot.seat = above;
            }
            Some(CameraRig::Path(path)) => {
                shot.camera = CameraKind::Path;
                shot.path = Some(path);
            }
            Some(CameraRig::Fixed(at)) => {
                shot.camera = CameraKind::Fixed;
                shot.fixed = Some(at);
            }
        }
        shot
    }

    /// The rig of the camera chosen; `None` for the orbit (and for a fixed camera not yet
    /// placed).
    pub(super) fn rig(&self) -> Option<CameraRig> {
        match self.camera {
            CameraKind::Orbit | CameraKind::OrbitWithSeat => None,
            CameraKind::Chase => Some(CameraRig::Chase {
                behind: self.chase.0,
                above: self.chase.1,
            }),
            CameraKind::Seat => Some(CameraRig::Seat { above: self.seat }),
            CameraKind::Path => self.path.clone().map(CameraRig::Path),
            CameraKind::Fixed => self.fixed.map(CameraRig::Fixed),
        }
    }

    /// The rig of the small picture in a corner of each view: the seat's, with the orbit
    /// camera where it is chosen; else `None`.
    pub(super) fn inset(&self) -> Option<CameraRig> {
        (self.camera == CameraKind::OrbitWithSeat).then_some(CameraRig::Seat { above: self.seat })
    }

    /// Places a fixed camera that has no place yet at `eye` (the orbit camera's).
    pub(super) fn fix_at(&mut self, eye: DVec3) {
        if self.camera == CameraKind::Fixed && self.fixed.is_none() {
            self.fixed = Some(eye);
        }
    }

    /// The train on the path, its spacing `default` where none was chosen; `None` for the
    /// one object.
    pub(super) fn train(&mut self, default: impl FnOnce() -> f64) -> Option<Train> {
        if self.objects <= 1 {
            return None;
        }
        let spacing = *self.spacing.get_or_insert_with(default);
        Train::new(self.objects as usize, spacing)
    }

    /// Its part of the panel: the camera and the train in one row (so that the panel keeps
    /// its rows), the field of view below it for a camera other than the orbit.
    fn ui(&mut self, ui: &mut egui::Ui) {
        let before = self.camera;
        ui.horizontal(|ui| {
            egui::ComboBox::from_label("camera")
                .selected_text(self.camera.name())
                .show_ui(ui, |ui| {
                    for kind in CameraKind::ALL {
                        let offered = kind != CameraKind::Path || self.path.is_some();
                        ui.add_enabled_ui(offered, |ui| {
                            ui.selectable_value(&mut self.camera, kind, kind.name())
                                .on_disabled_hover_text("start with --camera path:FILE");
                        });
                    }
                });
            ui.add(
                egui::DragValue::new(&mut self.objects)
                    .range(1..=10_000)
                    .prefix("objects "),
            )
            .on_hover_text("copies of the object one spacing apart along the path");
            if self.objects > 1
                && let Some(spacing) = &mut self.spacing
            {
                let speed = 0.01 * *spacing;
                ui.add(
                    egui::DragValue::new(spacing)
                        .speed(speed)
                        .range(1e-6..=f64::MAX)
                        .prefix("apart "),
                )
                .on_hover_text("their spacing along the arc, path units");
            }
        });
        if self.camera == CameraKind::Fixed && before != CameraKind::Fixed {
            // it stands where the orbit camera is now
            self.fixed = None;
        }
        if self.camera != CameraKind::Orbit {
            ui.add(
                egui::Slider::new(&mut self.fov_deg, 10.0..=120.0).text("field of view (degrees)"),
            );
        }
    }

    /// The camera's name in the panel, for tests and tools.
    pub(super) fn camera_name(&self) -> &'static str {
        self.camera.name()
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
