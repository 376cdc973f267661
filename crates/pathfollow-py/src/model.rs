//! `read_model`: a model file's triangles as arrays, read as every command reads it.

use numpy::PyArrayMethods;
use pathfollow_io::scene::{NamedBytes, load_model};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::shaped;

/// Reads a model as ``pathfollow`` does (OBJ with its materials, STL binary or ASCII,
/// glTF with its buffers beside it, or GLB) and returns a dict: ``vertices`` ``(n, 3)``,
/// ``triangles`` ``(m, 3)`` (indices into the vertices, counter-clockwise seen from outside
/// where the file says so), ``normals`` ``(n, 3)`` (unit), ``colors`` ``(n, 4)`` (linear
/// RGBA, or ``None`` for a model of one colour), and ``notes`` (what was left out or
/// could not be had, one line each, as the binary prints them).
///
/// Raises ``InputError`` naming the file and the line.
#[pyfunction]
pub(crate) fn read_model<'py>(
    py: Python<'py>,
    file: std::path::PathBuf,
) -> PyResult<Bound<'py, PyDict>> {
    let model = py
        .detach(|| {
            let bytes = NamedBytes::read_file(&file)?;
            load_model(Some(&bytes), &[])
        })
        .map_err(|e| crate::input_error(&e))?;
    let mesh = &model.mesh;
    let n = mesh.positions.len();
    let floats = |v: &[glam::Vec3]| -> Vec<f64> {
        v.iter().flat_map(|p| p.to_array()).map(f64::from).collect()
    };
    let dict = PyDict::new(py);
    dict.set_item("vertices", shaped(py, floats(&mesh.positions), &[n], &[3])?)?;
    dict.set_item("normals", shaped(py, floats(&mesh.normals), &[n], &[3])?)?;
    let triangles: Vec<i64> = mesh.indices.iter().map(|&i| i64::from(i)).collect();
    let m = triangles.len() / 3;
    dict.set_item(
        "triangles",
        numpy::PyArray1::from_vec(py, triangles).reshape([m, 3])?,
    )?;
    if mesh.colors.is_empty() {
        dict.set_item("colors", py.None())?;
    } else {
        let colors: Vec<f64> = mesh
            .colors
            .iter()
            .flat_map(|c| c.to_array())
            .map(f64::from)
            .collect();
        dict.set_item("colors", shaped(py, colors, &[n], &[4])?)?;
    }
    dict.set_item("notes", model.notes.clone())?;
    Ok(dict)
}
