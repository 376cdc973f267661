//! `Path.orient` and the `Frames` it returns: one rotation a parameter, in the forms the
//! binary writes (quaternions, matrices, Euler angles, the assignment's axis and angle).

use glam::DQuat;
use pathfollow_core::axes::ModelAxes;
use pathfollow_core::forms::{axis_angle, matrix};
use pathfollow_core::{Method, Orienter};
use pyo3::prelude::*;

use crate::arrays::{Asked, shaped, shaped_bools};
use crate::options;
use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::types::IntoPyDict;

/// Orientations along a path: the rotations that take the model's own coordinates (its
/// nose and up as ``Path.orient`` was told) to the world, one a parameter, in the shape
/// the parameters were asked in.
///
/// ``quaternions`` are ``x, y, z, w`` as glTF and SciPy write them
/// (``scipy.spatial.transform.Rotation.from_quat(frames.quaternions)`` takes them as they
/// are); ``matrices`` are row-major ``3 x 3``; ``euler(seq)`` and ``axis_angle()`` give the
/// assignment's angle forms; ``fell_back`` marks where the method's own rule did not apply
/// (Frenet where ``p' x p''`` vanishes, world-up along the up axis) and a fallback was used.
#[pyclass(frozen, module = "pathfollow")]
pub(crate) struct Frames {
    /// The quaternions, `x, y, z, w`: a read-only array of the shape asked, then 4 (what
    /// `quaternions` returns, held once).
    quaternions: Py<PyAny>,
    fell_back: Vec<bool>,
    shape: Vec<usize>,
    method: Method,
}

impl Frames {
    /// The frames of `orienter` (its method on its path) at `u`, for a model of `axes`: the
    /// rotations of `pathfollow sample` (the orienter's, times the model's axes turned to
    /// pathfollow's), made with the interpreter released.
    pub(crate) fn of(
        py: Python<'_>,
        orienter: &Orienter,
        method: Method,
        axes: &ModelAxes,
        u: Asked,
    ) -> PyResult<Frames> {
        let (numbers, fell_back) = py.detach(|| {
            let mut rotations = Vec::with_capacity(u.values.len());
            // the orienter's own grid, made on first need and kept with the path (the
            // walk `sample` takes gives the same bits, but makes its stretch anew each call)
            orienter.rotations_into(&u.values, &mut rotations);
            let canonical = axes.to_canonical();
            let numbers: Vec<f64> = rotations
                .into_iter()
                .flat_map(|q| (q * canonical).to_array())
                .collect();
            let fell_back: Vec<bool> = u.values.iter().map(|&u| orienter.falls_back(u)).collect();
            (numbers, fell_back)
        });
        let quaternions = shaped(py, numbers, &u.shape, &[4])?;
        quaternions.call_method("setflags", (), Some(&[("write", false)].into_py_dict(py)?))?;
        Ok(Frames {
            quaternions: quaternions.unbind(),
            fell_back,
            shape: u.shape,
            method,
        })
    }

    /// `f` of every rotation, in order.
    fn each<const N: usize>(
        &self,
        py: Python<'_>,
        mut f: impl FnMut(DQuat) -> [f64; N],
    ) -> PyResult<Vec<f64>> {
        let array = self.quaternions.bind(py).cast::<PyArrayDyn<f64>>()?;
        let numbers = array.readonly();
        let numbers = numbers.as_slice()?;
        Ok(numbers
            .chunks_exact(4)
            .flat_map(|q| f(DQuat::from_xyzw(q[0], q[1], q[2], q[3])))
            .collect())
    }
}

#[pymethods]
impl Frames {
    /// The number of orientations.
    fn __len__(&self) -> usize {
        self.fell_back.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<pathfollow.Frames {}: {} orientations of shape {}>",
            self.method.name(),
            self.fell_back.len(),
            crate::arrays::shape_text(&self.shape)
        )
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> &'static str {
        self.method.name()
    }

    /// Unit quaternions ``x, y, z, w``: the shape asked, then 4 (read-only, the same array
    /// each time: copy it to change it).
    #[getter]
    fn quaternions<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.quaternions.bind(py).clone()
    }

    /// Rotation matrices, row-major (a column is where a model axis goes): the shape
    /// asked, then ``3 x 3``.
    #[getter]
    fn matrices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let values = self.each(py, matrix)?;
        shaped(py, values, &self.shape, &[3, 3])
    }

    /// Where the method's own rule did not apply and it fell back (``bool``, the shape
    /// asked).
    #[getter]
    fn fell_back<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        shaped_bools(py, self.fell_back.clone(), &self.shape)
    }

    /// Euler angles in degrees in the sequence ``seq`` (upper case: intrinsic, as
    /// ``"YXZ"``, yaw about Y, then pitch, then roll; lower case: extrinsic; proper Euler
    /// sequences such as ``"zxz"`` too), and where each is in gimbal lock (its middle angle
    /// within 1e-7 rad of the singular one; the third angle is then 0, as SciPy does).
    /// Returns ``(angles, gimbal_lock)``: the shape asked then 3, and the shape asked.
    #[pyo3(signature = (seq = "YXZ"))]
    fn euler<'py>(
        &self,
        py: Python<'py>,
        seq: &str,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let sequence = options::sequence(seq)?;
        let mut locks = Vec::with_capacity(self.fell_back.len());
        let angles = self.each(py, |q| {
            let a = sequence.angles(q);
            locks.push(a.gimbal_lock);
            a.degrees()
        })?;
        Ok((
            shaped(py, angles, &self.shape, &[3])?,
            shaped_bools(py, locks, &self.shape)?,
        ))
    }

    /// The assignment's axis and angle (``glRotatef(angle, x, y, z)``): the angle in
    /// degrees in ``[0, 180]`` (the shape asked) and the unit axis (the shape asked, then
    /// 3).
    fn axis_angle<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let mut angles = Vec::with_capacity(self.fell_back.len());
        let axes = self.each(py, |q| {
            let r = axis_angle(q);
            angles.push(r.angle_deg);
            r.axis.to_array()
        })?;
        Ok((
            shaped(py, angles, &self.shape, &[])?,
            shaped(py, axes, &self.shape, &[3])?,
        ))
    }
}
