//! The methods, and what pathfollow knows of each, in one table: a new method is its file
//! (a rule and a `prepare`) plus one line in [`methods!`]'s call below.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use super::propagation::Prepared;
use super::vocabulary::Setup;

/// Declares [`Method`] from one line per method: its doc, its variant, its name on the
/// command line and the module whose `prepare` makes it on a path.
macro_rules! methods {
    ($($(#[$attr:meta])* $variant:ident = $name:literal, prepared by $module:ident;)*) => {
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

            /// The method prepared as `setup` says.
            pub(super) fn prepare(self, setup: &Setup<'_>) -> Arc<dyn Prepared> {
                match self {
                    $(Method::$variant => super::$module::prepare(setup),)*
                }
            }
        }
    };
}

methods! {
    /// The assignment's method A (1.4): axis `s × e`, angle between nose `s` and tangent `e`.
    AxisAngle = "axis-angle", prepared by axis_angle;
    /// The assignment's method B (1.6): `w = p'`, `u = p' × p''`, `v = w × u`.
    Frenet = "frenet", prepared by frenet;
    /// Rotation-minimizing frame (double reflection); the default.
    #[default]
    Rmf = "rmf", prepared by rmf;
    /// Up kept towards a fixed world axis.
    WorldUp = "world-up", prepared by world_up;
    /// `WorldUp` plus a coordinated-turn bank.
    Banked = "banked", prepared by banked;
}

impl Method {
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
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Method::ALL.iter().map(|m| m.name()).collect();
                format!("unknown method {s:?}, expected one of {}", names.join(", "))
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
