//! The methods, and what pathfollow knows of each, in one table: a new method is its file
//! (a rule, a `prepare` and a `danger`) plus one line in [`methods!`]'s call below.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use glam::DVec3;

use super::propagation::Prepared;
use super::vocabulary::{Near, Orientation, Setup};
use crate::curve::CurvePoint;

/// Declares [`Method`] from one line per method: its doc, its variant, its name on the
/// command line, the module whose `prepare` makes it on a path (and whose `danger` says how
/// near it is to breaking), and what breaks it in a few words.
macro_rules! methods {
    ($($(#[$attr:meta])* $variant:ident = $name:literal, in $module:ident, breaks at $breaks:literal;)*) => {
        /// An orientation method.
        #[derive(
            Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
        )]
        #[serde(rename_all = "kebab-case")]
        pub enum Method {
            $($(#[$attr])* $variant,)*
        }

        impl Method {
            /// All methods, in the order reports list them.
            pub const ALL: [Method; [$($name),*].len()] = [$(Method::$variant),*];

            /// The name used on the command line and in reports.
            #[must_use]
            pub fn name(self) -> &'static str {
                match self {
                    $(Method::$variant => $name,)*
                }
            }

            /// What breaks the method, in a few words (the viewer's readout).
            #[must_use]
            pub fn breaks_at(self) -> &'static str {
                match self {
                    $(Method::$variant => $breaks,)*
                }
            }

            /// The method prepared as `setup` says.
            pub(super) fn prepare(self, setup: &Setup<'_>) -> Arc<dyn Prepared> {
                match self {
                    $(Method::$variant => super::$module::prepare(setup),)*
                }
            }

            /// How near the method is to breaking at `near`, unclamped ([`Method::danger`]).
            fn danger_near(self, near: &Near<'_>) -> f64 {
                match self {
                    $(Method::$variant => super::$module::danger(near),)*
                }
            }
        }
    };
}

methods! {
    /// The assignment's method A (1.4): axis `s × e`, angle between nose `s` and tangent `e`.
    AxisAngle = "axis-angle", in axis_angle, breaks at "tangent near -Z";
    /// The assignment's method B (1.6): `w = p'`, `u = p' × p''`, `v = w × u`.
    Frenet = "frenet", in frenet, breaks at "low curvature";
    /// Rotation-minimizing frame (double reflection); the default.
    #[default]
    Rmf = "rmf", in rmf, breaks at "none (open)";
    /// Up kept towards a fixed world axis.
    WorldUp = "world-up", in world_up, breaks at "tangent near up";
    /// `WorldUp` plus a coordinated-turn bank.
    Banked = "banked", in banked, breaks at "bank 90° or tangent up";
}

impl Method {
    /// How close the method is to its limit at a sample, 0 (far) to 1 (broken), from the
    /// quantity that breaks it: frenet's curvature `κ = |p' × p''| / |p'|³` against the
    /// path's diagonal `D` (`1 - κD/4`: a straight piece is 1, a turn of radius `D/4` or
    /// tighter 0); world-up's angle `a` between the tangent and the up axis (`1 - a/90°`,
    /// folded so that both poles are 1); banked's bank angle `b` against 90° (`|b|/90°`), or
    /// world-up's where that is nearer;
    /// axis-angle's angle `r` between the tangent and the reversed nose `-Z`
    /// (`1 - r/180°`); rmf has no such limit on an open path (0). `point` is the curve's
    /// there, `diagonal` its bounding box's, `up_axis` the world up (unit); `orientation` is
    /// the method's, `world_up` the world-up method's at the same sample (banked's bank is
    /// measured against it; no other method reads it). Each method's file holds its formula.
    #[must_use]
    pub fn danger(
        self,
        point: &CurvePoint,
        diagonal: f64,
        up_axis: DVec3,
        orientation: &Orientation,
        world_up: &Orientation,
    ) -> f64 {
        let speed = point.d1.length();
        let tangent = if speed > 0.0 {
            point.d1 / speed
        } else {
            orientation.frame.forward
        };
        let near = Near {
            point,
            tangent,
            diagonal,
            up_axis,
            orientation,
            world_up,
        };
        self.danger_near(&near).clamp(0.0, 1.0)
    }

    /// The first of `methods`: the one a scene or an export of several shows first (the
    /// model's own colour, the coloured curve, the clip the model rests in); the default
    /// method ([`Method::Rmf`]) where there is none.
    #[must_use]
    pub fn first_of(methods: &[Method]) -> Method {
        methods.first().copied().unwrap_or_default()
    }

    /// Its place in [`Method::ALL`] (the order of the declaration).
    pub(crate) fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = String;

    /// A method's name ([`Method::name`]), or the assignment's letter for its two methods
    /// (`A` for axis-angle, 1.4; `B` for frenet, 1.6), in either case.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "A" | "a" => return Ok(Method::AxisAngle),
            "B" | "b" => return Ok(Method::Frenet),
            _ => {}
        }
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Method::ALL.iter().map(|m| m.name()).collect();
                format!(
                    "unknown method {s:?}, expected one of {} (or A, B: the assignment's)",
                    names.join(", ")
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_names_round_trip() {
        for (i, m) in Method::ALL.into_iter().enumerate() {
            assert_eq!(m.index(), i);
            assert_eq!(m.name().parse::<Method>().unwrap(), m);
        }
        assert!("spin".parse::<Method>().unwrap_err().contains("axis-angle"));
    }
}
