//! Method and option names checked once into the engine's values, as the command line
//! checks its flags (the same names: `rmf`, `+z`, `euler:YXZ`); a bad one is a `ValueError`
//! naming the argument and what it takes.

use std::str::FromStr;

use pathfollow_core::Method;
use pathfollow_core::axes::{ModelAxes, SignedAxis};
use pathfollow_core::forms::EulerSequence;
use pathfollow_core::frames::{BankOptions, FrameOptions};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The method named `name`.
pub(crate) fn method(name: &str) -> PyResult<Method> {
    Method::from_str(name).map_err(|_| {
        PyValueError::new_err(format!(
            "method={name:?} is not a method: it takes {}",
            Method::ALL
                .iter()
                .map(|m| format!("{:?}", m.name()))
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })
}

/// The signed axis `value` names (`"+z"`, `"-y"`), for the argument `name`.
pub(crate) fn axis(value: &str, name: &str) -> PyResult<SignedAxis> {
    SignedAxis::from_str(value).map_err(|e| PyValueError::new_err(format!("{name}={value:?}: {e}")))
}

/// The model's axes: its nose along `forward`, its up along `up`.
pub(crate) fn model_axes(forward: &str, up: &str) -> PyResult<ModelAxes> {
    ModelAxes::new(axis(forward, "forward")?, axis(up, "up")?)
        .map_err(|e| PyValueError::new_err(format!("forward={forward:?}, up={up:?}: {e}")))
}

/// The Euler sequence `seq` (`"YXZ"`, `"zxz"`).
pub(crate) fn sequence(seq: &str) -> PyResult<EulerSequence> {
    EulerSequence::from_str(seq).map_err(|e| PyValueError::new_err(format!("seq={seq:?}: {e}")))
}

/// `v` where it is a finite number above 0; else a `ValueError` naming the argument `name`
/// and what it `takes`.
pub(crate) fn positive(v: f64, name: &str, takes: &str) -> PyResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "{name}={v}: it takes {takes}"
        )))
    }
}

/// What the methods share, from the options of `Path.orient` (the binary's `--world-up`,
/// `--speed`, `--gravity`, `--max-roll`, `--bank-smoothing`).
pub(crate) fn frame_options(
    world_up: &str,
    speed: Option<f64>,
    gravity: f64,
    max_roll_deg: f64,
    smoothing: f64,
) -> PyResult<FrameOptions> {
    let speed = speed
        .map(|s| positive(s, "speed", "a speed above 0, path units per second"))
        .transpose()?;
    positive(
        gravity,
        "gravity",
        "a gravity above 0, path units per second squared",
    )?;
    if !(max_roll_deg.is_finite() && max_roll_deg > 0.0 && max_roll_deg <= 90.0) {
        return Err(PyValueError::new_err(format!(
            "max_roll_deg={max_roll_deg}: it takes degrees above 0 and at most 90"
        )));
    }
    if !(smoothing.is_finite() && smoothing >= 0.0) {
        return Err(PyValueError::new_err(format!(
            "smoothing={smoothing}: it takes seconds of travel, 0 or more"
        )));
    }
    Ok(FrameOptions {
        world_up: axis(world_up, "world_up")?.vector(),
        bank: BankOptions {
            speed,
            gravity,
            max_roll: max_roll_deg.to_radians(),
            smoothing,
        },
    })
}
