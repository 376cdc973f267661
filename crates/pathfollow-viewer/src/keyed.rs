//! Interpolated keys in the viewer: each method's orientation taken at `K` keys a segment
//! and interpolated one of four ways ([`pathfollow_core::keys`]); the object is drawn at the
//! interpolated orientation with the exact one as a ghost, and a plot shows the error along
//! the path. The Euler sequence chosen here is also the readout's.

use eframe::egui;
use glam::DQuat;
use pathfollow_core::EveryMethod;
use pathfollow_core::forms::EulerSequence;
use pathfollow_core::frames::Method;
use pathfollow_core::keys::{Interpolation, Keys};
use pathfollow_core::numerics::rotation_angle_between;
use pathfollow_render::drawing::method_color;

use super::color32;

/// What the panel chose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct KeyOptions {
    /// Draw the object at interpolated keys.
    pub(super) on: bool,
    /// Keys a segment.
    pub(super) per_segment: usize,
    pub(super) way: Interpolation,
    /// The Euler sequence of the readout and of Euler interpolation.
    pub(super) sequence: EulerSequence,
}

impl Default for KeyOptions {
    fn default() -> Self {
        KeyOptions {
            on: false,
            per_segment: 2,
            way: Interpolation::Slerp,
            sequence: EulerSequence::YAW_PITCH_ROLL,
        }
    }
}

impl KeyOptions {
    /// The panel's part: on or off, the keys a segment, the way and the sequence.
    pub(super) fn ui(&mut self, ui: &mut egui::Ui) {
        ui.checkbox(&mut self.on, "interpolate keys: the exact frame as a ghost")
            .on_hover_text(
                "each method's orientation at K keys a segment, interpolated between them",
            );
        ui.add_enabled_ui(self.on, |ui| {
            ui.horizontal(|ui| {
                ui.add(egui::Slider::new(&mut self.per_segment, 1..=16).text("keys a segment"));
            });
            ui.horizontal(|ui| {
                for way in Interpolation::ALL {
                    ui.selectable_value(&mut self.way, way, way.name())
                        .on_hover_text(match way {
                            Interpolation::Euler => "the Euler angles linearly",
                            Interpolation::Nlerp => "the quaternions linearly, normalized",
                            Interpolation::Slerp => "the shortest arc at constant speed",
                            Interpolation::Squad => "Shoemake's C1 spherical cubic",
                        });
                }
            });
        });
        egui::ComboBox::from_label("Euler sequence")
            .selected_text(sequence_label(self.sequence))
            .show_ui(ui, |ui| {
                for seq in EulerSequence::all() {
                    ui.selectable_value(&mut self.sequence, seq, sequence_label(seq));
                }
            });
    }
}

/// A sequence as the panel names it.
fn sequence_label(seq: EulerSequence) -> String {
    if seq == EulerSequence::YAW_PITCH_ROLL {
        format!("{seq}: yaw, pitch, roll")
    } else if seq.is_intrinsic() {
        format!("{seq} (intrinsic)")
    } else {
        format!("{seq} (extrinsic)")
    }
}

/// The keys of every method and the error of the chosen way along the path, made for one
/// load or edit and one choice.
pub(super) struct Interpolated {
    /// What they were made for: the scene's generation, the keys a segment, the sequence.
    made_for: (u64, usize, EulerSequence),
    /// One per method, in the order of [`Method::ALL`].
    keys: Vec<Keys>,
    /// The way of `errors`.
    way: Interpolation,
    /// Per method, `[u, degrees]` of the chosen way against the exact frame.
    errors: Vec<(Method, Vec<[f64; 2]>)>,
}

/// Plot samples of the error line.
const ERROR_POINTS: usize = 2000;

impl Interpolated {
    /// `old` where it was made for the same scene and choice, else made again.
    pub(super) fn update(
        old: Option<Interpolated>,
        methods: &EveryMethod,
        generation: u64,
        options: &KeyOptions,
    ) -> Interpolated {
        let made_for = (generation, options.per_segment, options.sequence);
        let mut keyed = match old {
            Some(old) if old.made_for == made_for => old,
            _ => Interpolated {
                made_for,
                keys: methods
                    .orienters()
                    .iter()
                    .map(|o| Keys::new(o, options.per_segment, options.sequence))
                    .collect(),
                way: options.way,
                errors: Vec::new(),
            },
        };
        if keyed.errors.is_empty() || keyed.way != options.way {
            keyed.way = options.way;
            let path = methods.path();
            let n = ERROR_POINTS.min(path.curve().segment_count() * 64).max(2);
            let us: Vec<f64> = (0..n)
                .map(|i| path.u_max() * i as f64 / (n - 1) as f64)
                .collect();
            keyed.errors = methods
                .orienters()
                .iter()
                .zip(&keyed.keys)
                .map(|(o, keys)| {
                    let mut exact = Vec::with_capacity(n);
                    o.rotations_into(&us, &mut exact);
                    let line = us
                        .iter()
                        .zip(&exact)
                        .map(|(&u, &q)| {
                            [
                                u,
                                rotation_angle_between(keys.at(keyed.way, u), q).to_degrees(),
                            ]
                        })
                        .collect();
                    (o.method(), line)
                })
                .collect();
        }
        keyed
    }

    /// The way, keys a segment and Euler sequence these keys were made with.
    pub(super) fn made_with(&self) -> (Interpolation, usize, EulerSequence) {
        (self.way, self.made_for.1, self.made_for.2)
    }

    /// `method`'s interpolated orientation at `u` (canonical pose to world).
    pub(super) fn at(&self, method: Method, u: f64) -> DQuat {
        let i = Method::ALL.iter().position(|&m| m == method).unwrap_or(0);
        self.keys[i].at(self.way, u)
    }

    /// The error plot, with a line at `u_now`: every method in compare mode, else `method`.
    pub(super) fn ui(&self, ui: &mut egui::Ui, u_now: f64, method: Method, compare: bool) {
        ui.label(format!(
            "{} between keys against the exact frame, degrees",
            self.way.name()
        ));
        egui_plot::Plot::new("keys error")
            .height(120.0)
            .allow_scroll(false)
            .show(ui, |p| {
                for (m, line) in &self.errors {
                    if compare || *m == method {
                        p.line(
                            egui_plot::Line::new(m.name(), line.clone())
                                .color(color32(method_color(*m))),
                        );
                    }
                }
                p.vline(egui_plot::VLine::new("now", u_now).color(egui::Color32::GRAY));
            });
    }
}
