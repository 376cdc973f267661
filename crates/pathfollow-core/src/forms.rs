//! The ways the assignment writes an orientation (sections 1.3, 1.4 and 1.6): an axis and an
//! angle for `glRotatef`, the direction cosine matrix, and Euler angles with their gimbal
//! lock; the quaternion `(x, y, z, w)` is the form every other part of pathfollow keeps.
//!
//! Each form is a function of the rotation only: `q` and `-q` give the same numbers. The
//! conventions are pathfollow's (the rotation takes the model's canonical pose, nose `+Z`,
//! up `+Y`, left `+X`, to the world) and, for Euler angles, SciPy's
//! `scipy.spatial.transform.Rotation.as_euler`, which the tests use as the reference.
//!
//! ```
//! use glam::{DQuat, DVec3};
//! use pathfollow_core::forms::{EulerSequence, axis_angle};
//!
//! // a quarter turn about the up axis: the nose turns from +Z to +X
//! let q = DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2);
//! let a = axis_angle(q);
//! assert!((a.angle_deg - 90.0).abs() < 1e-12 && (a.axis - DVec3::Y).length() < 1e-12);
//! // the assignment's roll/pitch/yaw: yaw 90°, no pitch, no roll
//! let e = EulerSequence::YAW_PITCH_ROLL.angles(q);
//! assert!((e.degrees()[0] - 90.0).abs() < 1e-12 && !e.gimbal_lock);
//! ```

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::fmt;
use std::str::FromStr;

use glam::{DMat3, DQuat, DVec3};

/// An orientation as the assignment's OpenGL writes it: the arguments of
/// `glRotatef(angle_deg, axis.x, axis.y, axis.z)`, an angle in degrees and a unit axis (the
/// engine's own axis-angle, in radians, is [`frames::axis_angle::AxisAngle`](crate::frames::axis_angle::AxisAngle)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlRotate {
    /// The angle of the rotation, degrees, in `[0, 180]`.
    pub angle_deg: f64,
    /// The unit axis, right-handed: `+Z` (the nose, the assignment's `s`) at the identity.
    pub axis: DVec3,
}

/// The axis and angle of `q` ([`GlRotate`]). The quaternion is taken with `w >= 0`, so the
/// angle is `2 atan2(|v|, w)` in `[0°, 180°]` and the axis `v / |v|`. At the identity the
/// axis is `+Z`; at exactly 180° (`w = 0`), where `v` and `-v` are the same rotation, the
/// axis is the one whose component of largest magnitude is positive, so that `q` and `-q`
/// give the same answer.
#[must_use]
pub fn axis_angle(q: DQuat) -> GlRotate {
    let mut v = DVec3::new(q.x, q.y, q.z);
    let mut w = q.w;
    let largest_negative = || {
        let a = v.abs();
        let i = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        v[i] < 0.0
    };
    if w < 0.0 || (w == 0.0 && largest_negative()) {
        v = -v;
        w = -w;
    }
    let sin_half = v.length();
    if sin_half == 0.0 {
        return GlRotate {
            angle_deg: 0.0,
            axis: DVec3::Z,
        };
    }
    GlRotate {
        angle_deg: (2.0 * sin_half.atan2(w)).to_degrees(),
        axis: v / sin_half,
    }
}

/// The rotation matrix of `q`, row-major `[m00, m01, m02, m10, .., m22]`: it takes model
/// coordinates to the world, so its columns are the model's `+X` (left), `+Y` (up) and `+Z`
/// (nose) in world coordinates. The assignment's DCM `R = [w u v]` ([`dcm`]) has the same
/// axes in another order and sign: left = `-v`, up = `u`, nose = `w`.
#[must_use]
pub fn matrix(q: DQuat) -> [f64; 9] {
    let m = DMat3::from_quat(q.normalize());
    let (c0, c1, c2) = (m.x_axis, m.y_axis, m.z_axis);
    [c0.x, c1.x, c2.x, c0.y, c1.y, c2.y, c0.z, c1.z, c2.z]
}

/// The assignment's DCM of `q` (section 1.6), `R = [w u v]` as its three columns one after
/// the other, `[w_x, w_y, w_z, u_x, u_y, u_z, v_x, v_y, v_z]`: `w` the nose (the tangent,
/// `q` applied to `+Z`), `u` the up (`+Y`; for the Frenet frame along `p' × p''`) and `v = w
/// × u` (`-X`, the model's right).
#[must_use]
pub fn dcm(q: DQuat) -> [f64; 9] {
    let q = q.normalize();
    let (w, u) = (q * DVec3::Z, q * DVec3::Y);
    let v = w.cross(u);
    [w.x, w.y, w.z, u.x, u.y, u.z, v.x, v.y, v.z]
}

/// How close to its singularity the middle Euler angle may come before the angles are
/// reported as gimbal locked, radians: `1e-6` (SciPy uses `1e-7`; between the two,
/// pathfollow already zeroes the third angle, which moves the rotation by less than
/// `1e-6` rad).
pub const GIMBAL_LOCK_RAD: f64 = 1e-6;

/// A sequence of three elementary rotations about the axes `X`, `Y`, `Z`, written as SciPy
/// writes it: upper case `"YXZ"` intrinsic (each rotation about the axis as the earlier
/// ones turned it: `R = R_Y(a) R_X(b) R_Z(c)`), lower case `"yxz"` extrinsic (about the
/// fixed world axes: `R = R_z(c) R_x(b) R_y(a)`). Two consecutive axes differ: 6
/// Tait-Bryan sequences (three axes) and 6 proper Euler sequences (first and last the same),
/// each intrinsic or extrinsic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct EulerSequence {
    /// The axes in the order written, `0` for `X`, `1` for `Y`, `2` for `Z`.
    axes: [usize; 3],
    /// Intrinsic (upper case) or extrinsic (lower case).
    intrinsic: bool,
}

/// Euler angles of one rotation in one [`EulerSequence`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerAngles {
    /// The three angles, radians, in the order of the sequence: the first and third in
    /// `[-π, π)`, the middle in `[-π/2, π/2]` (Tait-Bryan) or `[0, π]` (proper Euler).
    pub radians: [f64; 3],
    /// How far the middle angle is from its singularity (`±π/2` Tait-Bryan, `0` or `π`
    /// proper Euler), radians, in `[0, π/2]`.
    pub from_lock_rad: f64,
    /// Whether [`from_lock_rad`](Self::from_lock_rad) is within [`GIMBAL_LOCK_RAD`]: the
    /// first and third axes are then the same line and only their sum (or difference) is
    /// defined, so the third angle is 0 and the first takes the whole turn, as SciPy does.
    pub gimbal_lock: bool,
}

impl EulerAngles {
    /// The angles in degrees.
    #[must_use]
    pub fn degrees(&self) -> [f64; 3] {
        self.radians.map(f64::to_degrees)
    }
}

/// A sequence that is not one of the 12 ([`EulerSequence::from_str`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "`{0}` is not an Euler sequence: it takes three of X, Y, Z with no axis twice in a row, all upper case (intrinsic, such as YXZ) or all lower case (extrinsic, such as zyx)"
)]
pub struct BadSequence(pub String);

impl FromStr for EulerSequence {
    type Err = BadSequence;

    fn from_str(s: &str) -> Result<Self, BadSequence> {
        let bad = || BadSequence(s.to_owned());
        let letters: Vec<char> = s.chars().collect();
        if letters.len() != 3 {
            return Err(bad());
        }
        let intrinsic = letters.iter().all(|c| c.is_ascii_uppercase());
        let extrinsic = letters.iter().all(|c| c.is_ascii_lowercase());
        if !(intrinsic || extrinsic) {
            return Err(bad());
        }
        let mut axes = [0; 3];
        for (axis, c) in axes.iter_mut().zip(&letters) {
            *axis = match c.to_ascii_lowercase() {
                'x' => 0,
                'y' => 1,
                'z' => 2,
                _ => return Err(bad()),
            };
        }
        if axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(bad());
        }
        Ok(EulerSequence { axes, intrinsic })
    }
}

impl fmt::Display for EulerSequence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for &axis in &self.axes {
            let c = [b'x', b'y', b'z'][axis];
            let c = if self.intrinsic {
                c.to_ascii_uppercase()
            } else {
                c
            };
            write!(f, "{}", c as char)?;
        }
        Ok(())
    }
}

impl EulerSequence {
    /// The assignment's roll, pitch and yaw of the object (section 1.3), as the object
    /// feels them: yaw about its up (`Y`), then pitch about its lateral axis (`X`, the
    /// model's left), then roll about its nose (`Z`), intrinsic: SciPy's `"YXZ"`. With the
    /// right-hand rule a positive pitch turns the nose down and a positive yaw turns it
    /// from `+Z` towards `+X` (left).
    pub const YAW_PITCH_ROLL: EulerSequence = EulerSequence {
        axes: [1, 0, 2],
        intrinsic: true,
    };

    /// All 12 sequences, intrinsic then extrinsic.
    #[must_use]
    pub fn all() -> Vec<EulerSequence> {
        let mut out = Vec::with_capacity(24);
        for intrinsic in [true, false] {
            for first in 0..3 {
                for middle in 0..3 {
                    for last in 0..3 {
                        if first != middle && middle != last {
                            out.push(EulerSequence {
                                axes: [first, middle, last],
                                intrinsic,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// Whether the rotations are about the axes as they turn (upper case).
    #[must_use]
    pub fn is_intrinsic(&self) -> bool {
        self.intrinsic
    }

    /// Proper Euler (first and last axis the same, middle angle in `[0, π]`) rather than
    /// Tait-Bryan (middle angle in `[-π/2, π/2]`).
    #[must_use]
    pub fn is_proper(&self) -> bool {
        self.axes[0] == self.axes[2]
    }

    /// The names of the three angles' columns: `yaw_deg, pitch_deg, roll_deg` for
    /// [`YAW_PITCH_ROLL`](Self::YAW_PITCH_ROLL), else the axis and place of each, such as
    /// `z1_deg, y2_deg, x3_deg`.
    #[must_use]
    pub fn column_names(&self) -> [String; 3] {
        if *self == Self::YAW_PITCH_ROLL {
            return ["yaw_deg", "pitch_deg", "roll_deg"].map(str::to_owned);
        }
        std::array::from_fn(|k| format!("{}{}_deg", ['x', 'y', 'z'][self.axes[k]], k + 1))
    }

    /// The Euler angles of `q` in this sequence, by the direct quaternion method of
    /// Bernardes and Viollet (2022, "Quaternion to Euler angles conversion: a direct,
    /// general and computationally efficient method", PLoS ONE 17(11)), the one SciPy uses,
    /// with SciPy's ranges and its choice at gimbal lock (third angle 0).
    #[must_use]
    pub fn angles(&self, q: DQuat) -> EulerAngles {
        let q = q.normalize();
        let v = [q.x, q.y, q.z];
        // the method is written for extrinsic sequences; an intrinsic one is the extrinsic
        // sequence reversed, with its first and third angles swapped
        let [i, j, k] = if self.intrinsic {
            [self.axes[2], self.axes[1], self.axes[0]]
        } else {
            self.axes
        };
        let proper = i == k;
        let k = if proper { 3 - i - j } else { k };
        // +1 for an even permutation of (i, j, k), -1 for an odd one
        let sign =
            ((i as i64 - j as i64) * (j as i64 - k as i64) * (k as i64 - i as i64) / 2) as f64;
        let (a, b, c, d) = if proper {
            (q.w, v[i], v[j], v[k] * sign)
        } else {
            (
                q.w - v[j],
                v[i] + v[k] * sign,
                v[j] + q.w,
                v[k] * sign - v[i],
            )
        };
        let middle = 2.0 * c.hypot(d).atan2(a.hypot(b));
        let half_sum = b.atan2(a);
        let half_diff = d.atan2(c);
        let from_lock_rad = middle.min(PI - middle).max(0.0);
        let gimbal_lock = from_lock_rad <= GIMBAL_LOCK_RAD;
        let (mut first, mut third) = if !gimbal_lock {
            (half_sum - half_diff, half_sum + half_diff)
        } else if middle <= FRAC_PI_2 {
            (2.0 * half_sum, 0.0)
        } else {
            let turn = 2.0 * half_diff;
            (if self.intrinsic { turn } else { -turn }, 0.0)
        };
        let mut middle = middle;
        if !proper {
            third *= sign;
            middle -= FRAC_PI_2;
        }
        if self.intrinsic {
            // reversed back; at gimbal lock the turn stays first and the zero third
            if gimbal_lock {
                first *= if proper { 1.0 } else { sign };
            } else {
                std::mem::swap(&mut first, &mut third);
            }
        }
        let wrap = |x: f64| (x + PI).rem_euclid(TAU) - PI;
        EulerAngles {
            radians: [wrap(first), middle, wrap(third)],
            from_lock_rad,
            gimbal_lock,
        }
    }

    /// The rotation of the angles `radians` (in the order of the sequence): intrinsic
    /// `R = R_1(a) R_2(b) R_3(c)`, extrinsic `R = R_3(c) R_2(b) R_1(a)`, where `R_n` turns
    /// about the `n`th axis of the sequence. The inverse of [`angles`](Self::angles).
    #[must_use]
    pub fn rotation(&self, radians: [f64; 3]) -> DQuat {
        let elementary = |k: usize| {
            let axis = [DVec3::X, DVec3::Y, DVec3::Z][self.axes[k]];
            DQuat::from_axis_angle(axis, radians[k])
        };
        let (r1, r2, r3) = (elementary(0), elementary(1), elementary(2));
        if self.intrinsic {
            r1 * r2 * r3
        } else {
            r3 * r2 * r1
        }
    }
}

/// The form an orientation is written in (`sample --rotation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RotationForm {
    /// The quaternion `qx, qy, qz, qw`, as glTF writes it.
    #[default]
    Quaternion,
    /// `angle_deg, ax, ay, az` ([`axis_angle`]).
    AxisAngle,
    /// `m00 .. m22`, row-major ([`matrix`]).
    Matrix,
    /// The assignment's `R = [w u v]`, `w_x .. v_z` column by column ([`dcm`]).
    Dcm,
    /// The three angles in degrees and `gimbal_lock` (0 or 1) ([`EulerSequence::angles`]).
    Euler(EulerSequence),
}

/// A form that is not one of [`RotationForm`]'s ([`RotationForm::from_str`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BadForm {
    /// Not a form's name.
    #[error(
        "`{0}` is not a rotation form: it takes quat, axis-angle, matrix, dcm, euler (yaw, pitch, roll) or euler:SEQ (such as euler:ZYX or euler:zxz)"
    )]
    Name(String),
    /// `euler:` with a bad sequence.
    #[error(transparent)]
    Sequence(#[from] BadSequence),
}

impl FromStr for RotationForm {
    type Err = BadForm;

    /// `quat`, `axis-angle`, `matrix`, `euler` ([`EulerSequence::YAW_PITCH_ROLL`]) or
    /// `euler:SEQ`.
    fn from_str(s: &str) -> Result<Self, BadForm> {
        Ok(match s {
            "quat" => RotationForm::Quaternion,
            "axis-angle" => RotationForm::AxisAngle,
            "matrix" => RotationForm::Matrix,
            "dcm" => RotationForm::Dcm,
            "euler" => RotationForm::Euler(EulerSequence::YAW_PITCH_ROLL),
            _ => match s.strip_prefix("euler:") {
                Some(seq) => RotationForm::Euler(seq.parse()?),
                None => return Err(BadForm::Name(s.to_owned())),
            },
        })
    }
}

impl RotationForm {
    /// The forms' names as [`RotationForm::from_str`] reads them (`euler:SEQ` stands for
    /// any sequence).
    pub const NAMES: [&'static str; 6] =
        ["quat", "axis-angle", "matrix", "dcm", "euler", "euler:SEQ"];

    /// The most numbers a form writes (the matrix's 9).
    pub const MAX_NUMBERS: usize = 9;

    /// The names of the columns this form writes, in order.
    #[must_use]
    pub fn columns(&self) -> Vec<String> {
        let names: &[&str] = match self {
            RotationForm::Quaternion => &["qx", "qy", "qz", "qw"],
            RotationForm::AxisAngle => &["angle_deg", "ax", "ay", "az"],
            RotationForm::Matrix => &[
                "m00", "m01", "m02", "m10", "m11", "m12", "m20", "m21", "m22",
            ],
            RotationForm::Dcm => &[
                "w_x", "w_y", "w_z", "u_x", "u_y", "u_z", "v_x", "v_y", "v_z",
            ],
            RotationForm::Euler(seq) => {
                let mut names = seq.column_names().to_vec();
                names.push("gimbal_lock".to_owned());
                return names;
            }
        };
        names.iter().map(|&n| n.to_owned()).collect()
    }

    /// The numbers of `q` in this form, in the order of [`columns`](Self::columns): the
    /// quaternion's components as they are (its sign included).
    #[must_use]
    pub fn numbers(&self, q: DQuat) -> FormNumbers {
        let mut out = FormNumbers {
            values: [0.0; Self::MAX_NUMBERS],
            len: 0,
        };
        let mut put = |values: &[f64]| {
            out.values[..values.len()].copy_from_slice(values);
            out.len = values.len();
        };
        match self {
            RotationForm::Quaternion => put(&[q.x, q.y, q.z, q.w]),
            RotationForm::AxisAngle => {
                let a = axis_angle(q);
                put(&[a.angle_deg, a.axis.x, a.axis.y, a.axis.z]);
            }
            RotationForm::Matrix => put(&matrix(q)),
            RotationForm::Dcm => put(&dcm(q)),
            RotationForm::Euler(seq) => {
                let e = seq.angles(q);
                let [a, b, c] = e.degrees();
                put(&[a, b, c, f64::from(u8::from(e.gimbal_lock))]);
            }
        }
        out
    }
}

/// The numbers of one rotation in one form, without an allocation ([`RotationForm::numbers`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FormNumbers {
    values: [f64; RotationForm::MAX_NUMBERS],
    len: usize,
}

impl FormNumbers {
    /// The numbers, in the order of the form's columns.
    #[must_use]
    pub fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

impl IntoIterator for FormNumbers {
    type Item = f64;
    type IntoIter = std::iter::Take<std::array::IntoIter<f64, { RotationForm::MAX_NUMBERS }>>;

    fn into_iter(self) -> Self::IntoIter {
        self.values.into_iter().take(self.len)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_rotations(n: usize) -> Vec<DQuat> {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        (0..n)
            .map(|_| DQuat::from_xyzw(next(), next(), next(), next()).normalize())
            .collect()
    }

    #[test]
    fn angles_give_back_the_rotation_in_every_sequence() {
        for seq in EulerSequence::all() {
            for q in random_rotations(200) {
                let e = seq.angles(q);
                let back = seq.rotation(e.radians);
                assert!(
                    crate::numerics::rotation_angle_between(back, q) < 1e-12,
                    "{seq}: {q:?} -> {:?}",
                    e.radians
                );
                let limit = if seq.is_proper() {
                    (0.0, PI)
                } else {
                    (-FRAC_PI_2, FRAC_PI_2)
                };
                assert!((limit.0..=limit.1).contains(&e.radians[1]));
                assert!(e.radians.iter().all(|a| (-PI..PI).contains(a)));
            }
        }
    }

    #[test]
    fn at_gimbal_lock_the_third_angle_is_zero_and_the_rotation_kept() {
        for seq in EulerSequence::all() {
            let middles: &[f64] = if seq.is_proper() {
                &[0.0, PI]
            } else {
                &[FRAC_PI_2, -FRAC_PI_2]
            };
            for &b in middles {
                let q = seq.rotation([0.7, b, -0.4]);
                let e = seq.angles(q);
                assert!(e.gimbal_lock, "{seq} at {b}");
                assert_eq!(e.radians[2], 0.0);
                assert!((e.radians[1] - b).abs() < 1e-7);
                let back = seq.rotation(e.radians);
                assert!(
                    crate::numerics::rotation_angle_between(back, q) < 1e-9,
                    "{seq}"
                );
            }
        }
    }

    #[test]
    fn forms_do_not_depend_on_the_quaternions_sign() {
        for q in random_rotations(50).into_iter().chain([
            DQuat::from_xyzw(0.0, 0.0, 1.0, 0.0),
            DQuat::from_xyzw(0.0, -0.6, 0.8, 0.0),
            DQuat::IDENTITY,
        ]) {
            for form in [RotationForm::AxisAngle, RotationForm::Matrix]
                .into_iter()
                .chain(EulerSequence::all().into_iter().map(RotationForm::Euler))
            {
                let (a, b) = (form.numbers(q), form.numbers(-q));
                for (x, y) in a.as_slice().iter().zip(b.as_slice()) {
                    assert!((x - y).abs() < 1e-12, "{form:?} {q:?}: {a:?} {b:?}");
                }
            }
        }
    }

    #[test]
    fn axis_angle_at_the_identity_is_about_the_nose() {
        let a = axis_angle(DQuat::IDENTITY);
        assert_eq!((a.angle_deg, a.axis), (0.0, DVec3::Z));
        let half_turn = axis_angle(DQuat::from_xyzw(0.0, -1.0, 0.0, 0.0));
        assert_eq!((half_turn.angle_deg, half_turn.axis), (180.0, DVec3::Y));
    }

    #[test]
    fn forms_and_sequences_are_read_and_refused() {
        assert_eq!("quat".parse(), Ok(RotationForm::Quaternion));
        assert_eq!(
            "euler".parse(),
            Ok(RotationForm::Euler(EulerSequence::YAW_PITCH_ROLL))
        );
        assert_eq!(
            "euler:YXZ".parse::<RotationForm>().unwrap().columns()[0],
            "yaw_deg"
        );
        assert_eq!(
            "euler:zxz".parse::<RotationForm>().unwrap().columns(),
            ["z1_deg", "x2_deg", "z3_deg", "gimbal_lock"]
        );
        for bad in [
            "euler:xyzz",
            "euler:xxz",
            "euler:XyZ",
            "euler:abc",
            "eul",
            "euler:",
        ] {
            assert!(bad.parse::<RotationForm>().is_err(), "{bad}");
        }
        assert_eq!(EulerSequence::all().len(), 24);
        for seq in EulerSequence::all() {
            assert_eq!(seq.to_string().parse(), Ok(seq));
        }
    }
}
