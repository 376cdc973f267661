//! pathfollow in Python: the engine as a module with numpy arrays in and out (pyo3, abi3,
//! the numpy crate; built by maturin from `pyproject.toml`).
//!
//! The rooms: `path` (the `Path` class: reading, positions, arc length, parameters),
//! `frames` (`Path.orient` and the `Frames` it returns: quaternions, matrices, the angle
//! forms), `arrays` (parameters in as a number or an array of any shape, arrays out in that
//! shape), `options` (method and option names checked once into the engine's values, as the
//! command line checks its flags) and `model` (`read_model`). The numbers are the engine's,
//! computed by the same functions as `pathfollow sample`, `compare` and `info`, so they are
//! the binary's to the bit. Long work runs with the interpreter released
//! (`Python::detach`); `Path` and `Frames` are immutable and may be shared between threads.
//!
//! Errors: a file's is `pathfollow.InputError` (a `ValueError`) whose message names the
//! file and the line as the binary's does; a bad argument is a `ValueError` or `TypeError`
//! naming the argument and what it takes. Nothing aborts the interpreter.

mod arrays;
mod frames;
mod model;
mod options;
mod path;

use pyo3::prelude::*;

pyo3::create_exception!(
    pathfollow,
    InputError,
    pyo3::exceptions::PyValueError,
    "A file that is not what it should be: the message names the file, and the line where \
     there is one, as the pathfollow binary says it (`FILE:LINE: what was expected`)."
);

/// The message of an input error as a Python `InputError`.
fn input_error(e: &pathfollow_io::InputError) -> PyErr {
    InputError::new_err(e.to_string())
}

/// The module `pathfollow`.
#[pymodule]
fn pathfollow(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "METHODS",
        pathfollow_core::Method::ALL
            .iter()
            .map(|m| m.name())
            .collect::<Vec<_>>(),
    )?;
    m.add_class::<path::Path>()?;
    m.add_class::<frames::Frames>()?;
    m.add_function(wrap_pyfunction!(model::read_model, m)?)?;
    Ok(())
}
