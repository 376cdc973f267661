//! Playback: where along the path the object is, and how it moves on.

use eframe::egui;
use pathfollow_core::Path;
use pathfollow_core::track::Timing;

/// Seconds the object takes along the whole path at first.
const SECONDS_PER_RUN: f64 = 10.0;

/// Playback modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum PlayMode {
    Once,
    Loop,
    PingPong,
}

/// Play, pause, the scrubber and the timing.
#[derive(Debug, Clone)]
pub(super) struct Playback {
    pub(super) timing: Timing,
    mode: PlayMode,
    pub(super) playing: bool,
    seconds_per_run: f64,
    /// How far along, 0..1 of the run.
    progress: f64,
    direction: f64,
}

impl Default for Playback {
    fn default() -> Self {
        Self {
            timing: Timing::Speed,
            mode: PlayMode::Loop,
            playing: true,
            seconds_per_run: SECONDS_PER_RUN,
            progress: 0.0,
            direction: 1.0,
        }
    }
}

impl Playback {
    /// Starts at `u` (a fraction of the path by the timing in use).
    pub(super) fn start_at(&mut self, path: &Path, u: f64) {
        let u = u.clamp(0.0, path.u_max());
        self.progress = match self.timing {
            Timing::Param => u / path.u_max().max(1e-300),
            Timing::Speed => path.length_at(u) / path.length().max(1e-300),
        };
    }

    /// Moves on by `dt` seconds.
    pub(super) fn advance(&mut self, dt: f64) {
        if !self.playing {
            return;
        }
        self.progress += self.direction * dt / self.seconds_per_run.max(0.1);
        if self.progress > 1.0 || self.progress < 0.0 {
            match self.mode {
                PlayMode::Once => {
                    self.progress = self.progress.clamp(0.0, 1.0);
                    self.playing = false;
                }
                PlayMode::Loop => self.progress = self.progress.rem_euclid(1.0),
                PlayMode::PingPong => {
                    self.direction = -self.direction;
                    self.progress = self.progress.clamp(0.0, 1.0);
                }
            }
        }
    }

    /// The global parameter now on `path`.
    pub(super) fn u(&self, path: &Path) -> f64 {
        match self.timing {
            Timing::Param => self.progress * path.u_max(),
            Timing::Speed => path.param_at(self.progress * path.length()),
        }
    }

    /// Its part of the panel; `u` where the object is now and the path's largest (on a
    /// path).
    pub(super) fn ui(&mut self, ui: &mut egui::Ui, u: Option<(f64, f64)>) {
        ui.horizontal(|ui| {
            if ui
                .button(if self.playing { "pause" } else { "play" })
                .clicked()
            {
                self.playing = !self.playing;
            }
            ui.radio_value(&mut self.mode, PlayMode::Once, "once");
            ui.radio_value(&mut self.mode, PlayMode::Loop, "loop");
            ui.radio_value(&mut self.mode, PlayMode::PingPong, "ping-pong");
        });
        // the slider is the fraction of the run; the label says of what, and the u it is at
        // (what --at and the page's u= take)
        let of = match self.timing {
            Timing::Speed => "of the length",
            Timing::Param => "of u",
        };
        let label = match u {
            Some((u, u_max)) => {
                // u in figures of one width, as wide as the path's largest: the panel keeps
                // its width while u grows (another width is another size for the views, whose
                // lines and layer are then made again)
                let figures = format!("{u_max:.2}").len();
                let mut job = egui::text::LayoutJob::default();
                let style = ui.style();
                for text in [
                    egui::RichText::new(format!("{of}: u ")),
                    egui::RichText::new(format!("{u:<figures$.2}")).monospace(),
                ] {
                    text.append_to(
                        &mut job,
                        style,
                        egui::FontSelection::Default,
                        egui::Align::Center,
                    );
                }
                egui::WidgetText::from(job)
            }
            None => format!("along the path, {of}").into(),
        };
        // the fraction in four decimals whatever its value (as many as it needs would be a
        // wider number at 0.00001 than at 0.5, and so a wider panel)
        ui.add(
            egui::Slider::new(&mut self.progress, 0.0..=1.0)
                .fixed_decimals(4)
                .text(label),
        );
        ui.add(egui::Slider::new(&mut self.seconds_per_run, 1.0..=60.0).text("seconds a run"));
        ui.horizontal(|ui| {
            ui.label("timing");
            ui.radio_value(&mut self.timing, Timing::Speed, "constant speed");
            ui.radio_value(&mut self.timing, Timing::Param, "even t (assignment)");
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The width the playback's rows take at `progress` on a path whose largest u is
    /// `u_max`, laid out as the side panel lays them out.
    fn width_at(progress: f64, u_max: f64) -> f32 {
        let ctx = egui::Context::default();
        let mut width = 0.0;
        let output = ctx.run_ui(egui::RawInput::default(), |ui| {
            ui.scope(|ui| {
                let mut playback = Playback {
                    progress,
                    ..Playback::default()
                };
                playback.ui(ui, Some((progress * u_max, u_max)));
                width = ui.min_rect().width();
            });
        });
        output.drop_without_applying_deltas();
        width
    }

    #[test]
    fn the_rows_keep_their_width_along_the_run() {
        // a new width would widen the side panel, and the views would be made anew
        for u_max in [9.0, 99_997.0] {
            let widths: Vec<f32> = [0.0, 0.000_005, 0.00001, 0.1858, 0.5, 0.999_99, 1.0]
                .iter()
                .map(|&p| width_at(p, u_max))
                .collect();
            assert!(
                widths
                    .iter()
                    .all(|w| (w - widths[0]).abs() < 0.01 && *w > 100.0),
                "{u_max}: {widths:?}"
            );
        }
    }
}
