//! Model axes: which way a model's nose and up point in its own file, and the rotation that
//! maps it onto the canonical pose (nose `+Z`, up `+Y`).

use std::fmt;
use std::str::FromStr;

use glam::{DMat3, DQuat, DVec3};
use thiserror::Error;

/// A signed coordinate axis: `+X -X +Y -Y +Z -Z`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SignedAxis {
    /// `+X`
    PosX,
    /// `-X`
    NegX,
    /// `+Y`
    PosY,
    /// `-Y`
    NegY,
    /// `+Z`
    PosZ,
    /// `-Z`
    NegZ,
}

impl SignedAxis {
    /// All six, in the order `+X -X +Y -Y +Z -Z`.
    pub const ALL: [SignedAxis; 6] = [
        SignedAxis::PosX,
        SignedAxis::NegX,
        SignedAxis::PosY,
        SignedAxis::NegY,
        SignedAxis::PosZ,
        SignedAxis::NegZ,
    ];

    /// The unit vector.
    #[must_use]
    pub fn vector(self) -> DVec3 {
        match self {
            SignedAxis::PosX => DVec3::X,
            SignedAxis::NegX => DVec3::NEG_X,
            SignedAxis::PosY => DVec3::Y,
            SignedAxis::NegY => DVec3::NEG_Y,
            SignedAxis::PosZ => DVec3::Z,
            SignedAxis::NegZ => DVec3::NEG_Z,
        }
    }

    /// The name, as written on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        ["+X", "-X", "+Y", "-Y", "+Z", "-Z"][self as usize]
    }
}

impl fmt::Display for SignedAxis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SignedAxis {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_uppercase();
        let t = if t.len() == 1 { format!("+{t}") } else { t };
        SignedAxis::ALL
            .into_iter()
            .find(|a| a.name() == t)
            .ok_or_else(|| format!("unknown axis {s:?}, expected one of +X -X +Y -Y +Z -Z"))
    }
}

/// Nose and up axes of a model perpendicular to each other are needed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
#[error("the model's forward axis {forward} and up axis {up} must be perpendicular")]
pub struct AxesError {
    /// The forward axis given.
    pub forward: SignedAxis,
    /// The up axis given.
    pub up: SignedAxis,
}

/// Where a model's nose and up point in its own coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelAxes {
    forward: SignedAxis,
    up: SignedAxis,
}

impl Default for ModelAxes {
    /// The canonical pose: forward `+Z`, up `+Y`.
    fn default() -> Self {
        Self {
            forward: SignedAxis::PosZ,
            up: SignedAxis::PosY,
        }
    }
}

impl ModelAxes {
    /// Checks that the axes are perpendicular.
    pub fn new(forward: SignedAxis, up: SignedAxis) -> Result<Self, AxesError> {
        if forward.vector().dot(up.vector()) != 0.0 {
            return Err(AxesError { forward, up });
        }
        Ok(Self { forward, up })
    }

    /// The forward (nose) axis.
    #[must_use]
    pub fn forward(&self) -> SignedAxis {
        self.forward
    }

    /// The up axis.
    #[must_use]
    pub fn up(&self) -> SignedAxis {
        self.up
    }

    /// The rotation from the model's own coordinates to the canonical pose: it takes the
    /// model's forward axis to `+Z` and its up axis to `+Y` (identity for the defaults).
    /// Model-to-world is then `orientation * to_canonical()`.
    #[must_use]
    pub fn to_canonical(&self) -> DQuat {
        let f = self.forward.vector();
        let u = self.up.vector();
        let l = u.cross(f);
        // rows: the model's left, up, forward expressed in the model's coordinates
        DQuat::from_mat3(&DMat3::from_cols(l, u, f).transpose())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_every_perpendicular_pair_onto_the_canonical_pose() {
        for f in SignedAxis::ALL {
            for u in SignedAxis::ALL {
                match ModelAxes::new(f, u) {
                    Ok(axes) => {
                        let q = axes.to_canonical();
                        assert!((q * f.vector()).abs_diff_eq(DVec3::Z, 1e-15));
                        assert!((q * u.vector()).abs_diff_eq(DVec3::Y, 1e-15));
                    }
                    Err(e) => assert_eq!(f.vector().dot(u.vector()).abs(), 1.0, "{e}"),
                }
            }
        }
        assert_eq!(ModelAxes::default().to_canonical(), DQuat::IDENTITY);
    }

    #[test]
    fn parses_axis_names() {
        assert_eq!("-x".parse::<SignedAxis>(), Ok(SignedAxis::NegX));
        assert_eq!("Z".parse::<SignedAxis>(), Ok(SignedAxis::PosZ));
        assert!("up".parse::<SignedAxis>().is_err());
    }
}
