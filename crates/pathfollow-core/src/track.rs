//! Motion over time: where along the path the object is at time `τ` of an animation.
//!
//! Two timings, as the assignment and animators use them:
//!
//! * [`Timing::Param`]: `u` advances at an even rate, `u = segments · τ / duration`; every
//!   segment takes the same time (the assignment steps `t` evenly in each segment), so the
//!   object is slower where control points are close together;
//! * [`Timing::Speed`]: constant speed along the arc, `s = length · τ / duration`, `u = u(s)`.

use std::fmt;
use std::str::FromStr;

use crate::path::Path;

/// How time maps to the curve parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Timing {
    /// Even steps of `u`: the same time for every segment.
    Param,
    /// Constant speed along the arc.
    #[default]
    Speed,
}

impl Timing {
    /// Both timings, in the order the command line lists them.
    pub const ALL: [Timing; 2] = [Timing::Speed, Timing::Param];

    /// The name on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Timing::Param => "param",
            Timing::Speed => "speed",
        }
    }
}

impl fmt::Display for Timing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Timing {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Timing::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| format!("unknown timing {s:?}, expected speed or param"))
    }
}

/// Key times of an animation: every `1/fps` seconds from 0, and the duration itself as the
/// last key (so the object reaches the end of the path). Strictly increasing.
#[must_use]
pub fn key_times(duration: f64, fps: f64) -> Vec<f64> {
    if !(duration > 0.0 && fps > 0.0 && duration.is_finite() && fps.is_finite()) {
        return vec![0.0];
    }
    let steps = (duration * fps * (1.0 + 1e-12)).floor() as usize;
    let mut times: Vec<f64> = (0..=steps)
        .map(|k| k as f64 / fps)
        .filter(|&t| t < duration)
        .collect();
    times.push(duration);
    times
}

/// The curve parameters at `times` (seconds, increasing) of an animation of `duration`
/// seconds that runs once over the whole path.
#[must_use]
pub fn params_at_times(path: &Path, timing: Timing, times: &[f64], duration: f64) -> Vec<f64> {
    let fraction = |t: f64| {
        if duration > 0.0 {
            (t / duration).clamp(0.0, 1.0)
        } else {
            0.0
        }
    };
    match timing {
        Timing::Param => times.iter().map(|&t| path.u_max() * fraction(t)).collect(),
        Timing::Speed => {
            if path.length() <= 0.0 {
                return times.iter().map(|&t| path.u_max() * fraction(t)).collect();
            }
            let mut us =
                path.params_at_sorted_lengths(times.iter().map(|&t| path.length() * fraction(t)));
            if let (Some(last), Some(&t)) = (us.last_mut(), times.last())
                && fraction(t) >= 1.0
            {
                *last = path.u_max();
            }
            us
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::spiral;

    #[test]
    fn key_times_cover_the_duration() {
        let t = key_times(10.0, 30.0);
        assert_eq!(t.len(), 301);
        assert_eq!(t[0], 0.0);
        assert_eq!(*t.last().unwrap(), 10.0);
        assert!(t.windows(2).all(|w| w[0] < w[1]));
        let t = key_times(1.0, 4.0 / 3.0); // 0, 0.75, then the end
        assert_eq!(t, vec![0.0, 0.75, 1.0]);
    }

    #[test]
    fn timings() {
        let path = Path::new(spiral());
        let times = key_times(9.0, 2.0);
        let by_param = params_at_times(&path, Timing::Param, &times, 9.0);
        assert!(
            by_param
                .iter()
                .zip(&times)
                .all(|(u, t)| (u - t).abs() < 1e-12),
            "one segment a second"
        );
        let by_speed = params_at_times(&path, Timing::Speed, &times, 9.0);
        for (u, t) in by_speed.iter().zip(&times) {
            assert!((path.length_at(*u) - path.length() * t / 9.0).abs() < 1e-9);
        }
        assert_eq!(*by_speed.last().unwrap(), path.u_max());
    }
}
