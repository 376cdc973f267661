//! Where the viewer's frames spend their time: milliseconds in each phase of a frame (the
//! files and keys, the panel, the readout, the views' preparing, lines and drawing, the
//! edit), summed since the start. The report carries them; the page shows them as
//! `window.pathfollowPhases` for `bench/web.sh`. The drawing phase counts recording and
//! submitting the GPU's work, not the GPU's own time (on the page a separate process).

use web_time::Instant;

/// Milliseconds in each phase, summed over the frames, in the order first met.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Phases(pub Vec<(&'static str, f64)>);

impl Phases {
    /// Adds `ms` milliseconds to phase `name`.
    pub(crate) fn add(&mut self, name: &'static str, ms: f64) {
        match self.0.iter_mut().find(|(n, _)| *n == name) {
            Some((_, total)) => *total += ms,
            None => self.0.push((name, ms)),
        }
    }
}

/// A clock that hands the time since its last lap to a phase.
pub(crate) struct Lap(Instant);

impl Lap {
    /// A clock started now.
    pub(crate) fn start() -> Lap {
        Lap(Instant::now())
    }

    /// Adds the time since the start or the last lap to `name`, and starts again.
    pub(crate) fn lap(&mut self, phases: &mut Phases, name: &'static str) {
        let now = Instant::now();
        phases.add(name, (now - self.0).as_secs_f64() * 1e3);
        self.0 = now;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_phase_met_again_adds_to_its_total_in_its_first_place() {
        let mut p = Phases::default();
        p.add("panel", 1.5);
        p.add("views", 2.0);
        p.add("panel", 0.5);
        assert_eq!(p.0, vec![("panel", 2.0), ("views", 2.0)]);
    }
}
