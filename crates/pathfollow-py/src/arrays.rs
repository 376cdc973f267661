//! Numbers in and arrays out: a parameter may be a number or an array of any shape (anything
//! `numpy.asarray` takes), and what comes back has that shape with the value's own axes
//! after it (`positions` of an `(a, b)` array of `u` is `(a, b, 3)`; of a number, `(3,)`).

use glam::DVec3;
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt};

/// Numbers as asked: their values in order (C order) and the shape they came in (`[]`
/// for a number).
pub(crate) struct Asked {
    /// The values, C order.
    pub(crate) values: Vec<f64>,
    /// The shape asked (`[]`: one number).
    pub(crate) shape: Vec<usize>,
}

/// `value` as `float64` numbers, all finite; `name` is the argument's name in messages. A
/// Python number is taken as it is (no array is made for one `u`).
pub(crate) fn asked(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Asked> {
    if value.is_instance_of::<PyFloat>() || value.is_instance_of::<PyInt>() {
        let v: f64 = value.extract()?;
        if !v.is_finite() {
            return Err(PyValueError::new_err(format!(
                "{name} is {v}: {name} takes finite numbers"
            )));
        }
        return Ok(Asked {
            values: vec![v],
            shape: Vec::new(),
        });
    }
    let py = value.py();
    let array = py
        .import("numpy")?
        .call_method1("asarray", (value, "float64"))
        .map_err(|_| {
            PyTypeError::new_err(format!(
                "{name} takes a number or an array of numbers, not {}",
                type_name(value)
            ))
        })?;
    let array = array.cast::<PyArrayDyn<f64>>().map_err(|_| {
        PyTypeError::new_err(format!("{name} takes a number or an array of numbers"))
    })?;
    let shape = array.shape().to_vec();
    let values: Vec<f64> = array.readonly().as_array().iter().copied().collect();
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        // where it is, as numpy indexes it: points[2, 1]
        let mut at = Vec::with_capacity(shape.len());
        let mut rest = k;
        for &n in shape.iter().rev() {
            at.push((rest % n.max(1)).to_string());
            rest /= n.max(1);
        }
        at.reverse();
        let place = if at.is_empty() {
            name.to_owned()
        } else {
            format!("{name}[{}]", at.join(", "))
        };
        return Err(PyValueError::new_err(format!(
            "{place} is {}: {name} takes finite numbers",
            values[k]
        )));
    }
    Ok(Asked { values, shape })
}

/// Points of `value`, an `(n, 3)` array (or a list of `[x, y, z]`).
pub(crate) fn points(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<DVec3>> {
    let a = asked(value, name)?;
    if a.shape.len() != 2 || a.shape[1] != 3 {
        return Err(PyValueError::new_err(format!(
            "{name} takes an (n, 3) array of points (x, y, z a row), not one of shape {}",
            shape_text(&a.shape)
        )));
    }
    Ok(a.values
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0], c[1], c[2]))
        .collect())
}

/// `values` (C order) as an array of shape `shape` followed by `tail`; a plain float where
/// both are empty.
pub(crate) fn shaped<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    shape: &[usize],
    tail: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    if shape.is_empty() && tail.is_empty() {
        return Ok(values[0].into_pyobject(py)?.into_any());
    }
    let full: Vec<usize> = shape.iter().chain(tail).copied().collect();
    Ok(PyArray1::from_vec(py, values).reshape(full)?.into_any())
}

/// `values` as a `bool` array of shape `shape` (a plain bool where it is empty).
pub(crate) fn shaped_bools<'py>(
    py: Python<'py>,
    values: Vec<bool>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    if shape.is_empty() {
        return Ok(pyo3::types::PyBool::new(py, values[0])
            .to_owned()
            .into_any());
    }
    Ok(PyArray1::from_vec(py, values)
        .reshape(shape.to_vec())?
        .into_any())
}

/// A shape as Python writes it: `(4, 2)`, `(5,)`, `()`.
pub(crate) fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The Python type name of `value`, for messages.
fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map_or_else(|_| "that".to_owned(), |n| n.to_string())
}

/// Values made from `us` by `each` (`N` numbers a value), written in place on every core
/// for a long array (the same numbers as on one thread).
pub(crate) fn each<const N: usize>(us: &[f64], each: impl Fn(f64) -> [f64; N] + Sync) -> Vec<f64> {
    const ON_ONE_THREAD: usize = 1 << 16;
    let threads = if us.len() < ON_ONE_THREAD {
        // (asking for the cores reads the system's files: not for a few values)
        1
    } else {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    };
    let mut out = vec![0.0; us.len() * N];
    pathfollow_core::parallel::in_place(&mut out, N, threads, ON_ONE_THREAD, |first, part| {
        for (values, &u) in part.chunks_exact_mut(N).zip(&us[first..]) {
            values.copy_from_slice(&each(u));
        }
    });
    out
}
