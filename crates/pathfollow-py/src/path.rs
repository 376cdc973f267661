//! The `Path` class: an approximating uniform cubic B-spline (the assignment's eq. 1.2) with
//! its arc-length table and, where it has one, its tilt channel.

use pathfollow_core::compare::compare;
use pathfollow_core::flips::FlipOptions;
use std::sync::{Arc, Mutex};

use pathfollow_core::{EveryMethod, FrameOptions, Method, Orienter, UniformCubicBSpline};
use pathfollow_export::output::{OutputFile, write_error};
use pathfollow_io::scene::{NamedBytes, PathRequest, load_model, load_path, sized_mesh};
use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PySlice;

use crate::arrays::{asked, each, shaped};
use crate::frames::Frames;
use crate::options;

/// A path: the curve of control points (a uniform cubic B-spline, open or closed), its arc
/// length and its tilt.
///
/// ``Path(points, closed=False, tilt=None)`` takes the control points as an ``(n, 3)``
/// array or a list of ``[x, y, z]`` (4 at least open, 3 closed) and, where given, a tilt in
/// degrees a control point (the roll about the tangent, ``pathfollow tilt``'s channel).
/// ``Path.read(file)`` reads a control-point file as the binary does.
///
/// The parameter ``u`` runs from 0 to ``u_max`` (the number of segments); segment ``k``
/// (0-based) is ``u`` in ``[k, k + 1]``. Positions are in the points' units, arc lengths
/// ``s`` too.
#[pyclass(frozen, module = "pathfollow")]
pub(crate) struct Path {
    path: pathfollow_core::Path,
    /// The file's name, or `points` where it came from an array.
    name: String,
    /// The file it was read from (an export never writes over it).
    source: Option<std::path::PathBuf>,
    /// The methods prepared on the path so far, with their options: a second `orient` of
    /// the same method and options takes the first's (a method prepares its grid once).
    orienters: Mutex<Vec<(Method, FrameOptions, Arc<Orienter>)>>,
}

impl Path {
    fn of(path: pathfollow_core::Path, name: String) -> Path {
        Path {
            path,
            name,
            source: None,
            orienters: Mutex::new(Vec::new()),
        }
    }

    /// `method` with `options` prepared on the path, once.
    fn orienter(&self, method: Method, options: &FrameOptions) -> Arc<Orienter> {
        let mut kept = self
            .orienters
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((_, _, o)) = kept.iter().find(|(m, f, _)| *m == method && f == options) {
            return o.clone();
        }
        let o = Arc::new(Orienter::new(&self.path, method, options));
        kept.push((method, *options, o.clone()));
        o
    }
}

#[pymethods]
impl Path {
    #[new]
    #[pyo3(signature = (points, closed = false, tilt = None))]
    fn new(
        points: &Bound<'_, PyAny>,
        closed: bool,
        tilt: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Path> {
        let points = crate::arrays::points(points, "points")?;
        let n = points.len();
        let curve = UniformCubicBSpline::new(points, closed)
            .map_err(|e| PyValueError::new_err(format!("points: {e}")))?;
        let path = match tilt {
            None => pathfollow_core::Path::new(curve),
            Some(t) => {
                let t = asked(t, "tilt")?;
                if t.shape != [n] {
                    return Err(PyValueError::new_err(format!(
                        "tilt takes one angle in degrees a control point ({n}), not an array of shape {}",
                        crate::arrays::shape_text(&t.shape)
                    )));
                }
                pathfollow_core::Path::with_tilt(curve, t.values)
                    .map_err(|e| PyValueError::new_err(format!("tilt: {e}")))?
            }
        };
        Ok(Path::of(path, "points".to_owned()))
    }

    /// Reads a control-point file as every pathfollow command does: one point a line
    /// (``x y z``, or ``x y z tilt`` with the tilt in degrees), the course's dialects too;
    /// ``closed`` wraps it into a loop, ``through`` reads its points as points the curve
    /// passes through (at ``u = 0, 1, 2, ...``), ``no_tilt`` ignores a fourth column.
    ///
    /// Raises ``InputError`` (a ``ValueError``) naming the file and the line for what is
    /// not a control-point file, too few points or a number out of range.
    #[staticmethod]
    #[pyo3(signature = (file, closed = false, through = false, no_tilt = false))]
    fn read(
        py: Python<'_>,
        file: std::path::PathBuf,
        closed: bool,
        through: bool,
        no_tilt: bool,
    ) -> PyResult<Path> {
        let loaded = py
            .detach(|| {
                let bytes = NamedBytes::read_file(&file)?;
                load_path(&PathRequest {
                    file: Some(&bytes),
                    closed,
                    no_tilt,
                    through,
                })
            })
            .map_err(|e| crate::input_error(&e))?;
        Ok(Path {
            source: Some(file),
            ..Path::of(loaded.path, loaded.name)
        })
    }

    /// The assignment's spiral (its 12 control points, 9 segments), open or ``closed``:
    /// what the viewer opens with.
    #[staticmethod]
    #[pyo3(signature = (closed = false))]
    fn spiral(closed: bool) -> Path {
        Path::of(
            pathfollow_core::Path::new(pathfollow_core::builtin::spiral_curve(closed)),
            "the built-in spiral".to_owned(),
        )
    }

    /// The number of control points.
    fn __len__(&self) -> usize {
        self.path.curve().control_points().len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<pathfollow.Path {}: {} control points, {} segments{}{}>",
            self.name,
            self.__len__(),
            self.segments(),
            if self.closed() { ", closed" } else { "" },
            if self.path.tilt().is_some() {
                ", tilted"
            } else {
                ""
            }
        )
    }

    /// The segments: ``n - 3`` of ``n`` control points open, ``n`` closed.
    #[getter]
    fn segments(&self) -> usize {
        self.path.curve().segment_count()
    }

    /// The largest ``u``: the number of segments.
    #[getter]
    fn u_max(&self) -> f64 {
        self.path.u_max()
    }

    /// The whole arc length, path units.
    #[getter]
    fn length(&self) -> f64 {
        self.path.length()
    }

    /// Whether the path is a closed loop.
    #[getter]
    fn closed(&self) -> bool {
        self.path.curve().is_closed()
    }

    /// The file's name (``"points"`` for a path made from an array).
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The control points, an ``(n, 3)`` array.
    #[getter]
    fn control_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let p = self.path.curve().control_points();
        shaped(
            py,
            p.iter().flat_map(|q| q.to_array()).collect(),
            &[p.len()],
            &[3],
        )
    }

    /// The tilt of each control point, degrees, or ``None`` for a path without one.
    #[getter]
    fn tilt<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.path
            .tilt()
            .map(|t| shaped(py, t.degrees().to_vec(), &[t.degrees().len()], &[]))
            .transpose()
    }

    /// The curve's points at ``u`` (a number or an array of any shape): the shape of ``u``
    /// followed by 3. A ``u`` outside ``[0, u_max]`` is the nearest end's.
    fn positions<'py>(
        &self,
        py: Python<'py>,
        u: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let u = asked(u, "u")?;
        let path = &self.path;
        let values = py.detach(|| each(&u.values, |u| path.position(u).to_array()));
        shaped(py, values, &u.shape, &[3])
    }

    /// The derivatives ``(p', p'')`` of the curve with respect to ``u`` (the local ``t`` of
    /// each segment: the same rate) at ``u``, each of the shape of ``u`` followed by 3 (the
    /// two halves of one array made in one pass: views, not copies).
    fn derivatives<'py>(
        &self,
        py: Python<'py>,
        u: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let u = asked(u, "u")?;
        let path = &self.path;
        // one pass, one array of both side by side; p' and p'' are its two halves (views)
        let both = py.detach(|| {
            each(&u.values, |u| {
                let p = path.eval(u);
                [p.d1.x, p.d1.y, p.d1.z, p.d2.x, p.d2.y, p.d2.z]
            })
        });
        let both = shaped(py, both, &u.shape, &[6])?;
        let half = |range: (isize, isize)| {
            let index = (py.Ellipsis(), PySlice::new(py, range.0, range.1, 1));
            both.get_item(index)
        };
        Ok((half((0, 3))?, half((3, 6))?))
    }

    /// The arc length from the start to ``u``, path units (the shape of ``u``).
    fn s_of_u<'py>(&self, py: Python<'py>, u: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let u = asked(u, "u")?;
        let path = &self.path;
        let values = py.detach(|| each(&u.values, |u| [path.length_at(u)]));
        shaped(py, values, &u.shape, &[])
    }

    /// The ``u`` where the arc length from the start is ``s`` (the shape of ``s``); an
    /// ``s`` outside ``[0, length]`` is the nearest end's.
    fn u_of_s<'py>(&self, py: Python<'py>, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let s = asked(s, "s")?;
        let path = &self.path;
        let values = py.detach(|| each(&s.values, |s| [path.param_at(s)]));
        shaped(py, values, &s.shape, &[])
    }

    /// Parameters ``u`` along the path, as ``pathfollow sample`` spaces its rows (one of):
    /// ``count`` equally spaced in arc length from start to end, ``per_segment`` at
    /// ``t = k / N`` in each segment and the end, or every ``arc_step`` of arc length.
    /// Without any: 10 a segment, as ``sample``.
    #[pyo3(signature = (*, count = None, per_segment = None, arc_step = None))]
    fn parameters<'py>(
        &self,
        py: Python<'py>,
        count: Option<i64>,
        per_segment: Option<i64>,
        arc_step: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let path = &self.path;
        let us = match (count, per_segment, arc_step) {
            (Some(n), None, None) => {
                let n = at_least_one(n, "count")?;
                py.detach(|| path.equal_arc_params(n))
            }
            (None, Some(n), None) => path.curve().uniform_params(at_least_one(n, "per_segment")?),
            (None, None, Some(step)) => {
                if !(step.is_finite() && step > 0.0) {
                    return Err(PyValueError::new_err(format!(
                        "arc_step={step}: it takes an arc length above 0"
                    )));
                }
                py.detach(|| path.arc_step_params(step))
            }
            (None, None, None) => path
                .curve()
                .uniform_params(pathfollow_core::path::DEFAULT_SAMPLES_PER_SEGMENT),
            _ => {
                return Err(PyTypeError::new_err(
                    "parameters takes one of count, per_segment and arc_step",
                ));
            }
        };
        let n = us.len();
        shaped(py, us, &[n], &[])
    }

    /// The orientation of the model at ``u`` (a number or an array of any shape) by
    /// ``method``: ``"axis-angle"`` (the assignment's 1.4), ``"frenet"`` (its 1.6, the
    /// DCM), ``"rmf"`` (rotation-minimizing frames by double reflection, Wang et al. 2008),
    /// ``"world-up"`` or ``"banked"``. The model's nose is ``forward`` and its up ``up`` in
    /// its own coordinates (``"+z"`` and ``"+y"``: pathfollow's convention); ``world_up``
    /// is the up of world-up and banked and rmf's first up; banked leans by
    /// ``atan(v^2 kappa / gravity)`` at ``speed`` (path units a second; default: the
    /// length in 10 s), at most ``max_roll_deg``, smoothed over ``smoothing`` seconds.
    ///
    /// Returns ``Frames``: the rotations that take the model's own coordinates to the
    /// world, the numbers ``pathfollow sample`` writes, to the bit. The frame at ``u``
    /// depends only on the path, the method, the options and ``u``.
    #[pyo3(signature = (u, method = "rmf", *, forward = "+z", up = "+y", world_up = "+y", speed = None, gravity = 9.81, max_roll_deg = 60.0, smoothing = 0.5))]
    #[allow(clippy::too_many_arguments)]
    fn orient(
        &self,
        py: Python<'_>,
        u: &Bound<'_, PyAny>,
        method: &str,
        forward: &str,
        up: &str,
        world_up: &str,
        speed: Option<f64>,
        gravity: f64,
        max_roll_deg: f64,
        smoothing: f64,
    ) -> PyResult<Frames> {
        let u = asked(u, "u")?;
        let method = options::method(method)?;
        let axes = options::model_axes(forward, up)?;
        let frame_options =
            options::frame_options(world_up, speed, gravity, max_roll_deg, smoothing)?;
        // prepared with the interpreter released (a long path's grid takes a while)
        let orienter = py.detach(|| self.orienter(method, &frame_options));
        Frames::of(py, &orienter, method, &axes, u)
    }

    /// What ``pathfollow compare --format json`` says of this path sampled ``per_segment`` a
    /// segment: per method its largest rate of turn, total rotation, twist against rmf,
    /// nose error, fallbacks and flips (found exactly, whatever the sampling), as Python
    /// values (``flip_threshold_deg`` and ``flip_window``: the binary's ``--flip-threshold``
    /// and ``--flip-window``).
    #[pyo3(signature = (per_segment = 10, *, flip_threshold_deg = None, flip_window = None))]
    fn compare<'py>(
        &self,
        py: Python<'py>,
        per_segment: i64,
        flip_threshold_deg: Option<f64>,
        flip_window: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let per_segment = at_least_one(per_segment, "per_segment")?;
        let mut flips = FlipOptions::default();
        if let Some(t) = flip_threshold_deg {
            if !(t.is_finite() && t > 0.0 && t <= 180.0) {
                return Err(PyValueError::new_err(format!(
                    "flip_threshold_deg={t}: it takes degrees above 0 and at most 180"
                )));
            }
            flips.threshold_deg = t;
        }
        if let Some(w) = flip_window {
            if !(w.is_finite() && w > 0.0 && w <= 1.0) {
                return Err(PyValueError::new_err(format!(
                    "flip_window={w}: it takes a fraction of the length above 0 and at most 1"
                )));
            }
            flips.window = w;
        }
        let path = &self.path;
        let name = self.name.clone();
        let text = py.detach(|| {
            let methods = EveryMethod::new(path, &pathfollow_core::FrameOptions::default());
            let us = path.curve().uniform_params(per_segment);
            let report = compare(&methods, &us, &flips);
            let mut doc = serde_json::to_value(&report).expect("a report is plain data");
            doc["path"] = name.into();
            doc["per_segment"] = (per_segment as u64).into();
            if let Some(twist) = methods.get(pathfollow_core::Method::Rmf).closing_twist() {
                doc["rmf_closing_twist_deg"] = twist.to_degrees().into();
            }
            doc.to_string()
        });
        py.import("json")?.call_method1("loads", (text,))
    }

    /// What ``pathfollow compare --keys K --format json`` says: each method's orientation
    /// keyed ``keys`` times a segment and played back by each interpolation (Euler angles
    /// in ``seq``, nlerp, slerp, squad), against the exact frame between the keys.
    #[pyo3(signature = (keys, *, seq = "YXZ"))]
    fn compare_keys<'py>(
        &self,
        py: Python<'py>,
        keys: i64,
        seq: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let keys = at_least_one(keys, "keys")?;
        if keys > 10_000 {
            return Err(PyValueError::new_err(format!(
                "keys={keys}: it takes 1 to 10000 keys a segment"
            )));
        }
        let sequence = options::sequence(seq)?;
        let path = &self.path;
        let name = self.name.clone();
        let text = py.detach(|| {
            let methods = EveryMethod::new(path, &pathfollow_core::FrameOptions::default());
            let report = pathfollow_core::keys::compare_keys(&methods, keys, sequence);
            let mut doc = serde_json::to_value(&report).expect("a report is plain data");
            doc["path"] = name.into();
            doc.to_string()
        });
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Writes the animation as glTF 2.0 (``.glb`` binary, ``.gltf`` JSON with the buffers
    /// inside), the bytes ``pathfollow export`` writes with the same options: ``model``
    /// (a file; pathfollow's plane without one) sized to ``model_size`` of the path's
    /// diagonal, one animated node a method of ``methods`` (names; the first is the one
    /// shown), ``duration`` seconds at ``fps`` keys a second at constant speed, the path
    /// drawn with it where ``with_path``, and with ``tolerance_deg`` the fewest keys that
    /// keep every frame within that angle. Never writes over the path's or the model's file.
    ///
    /// Raises ``InputError`` for a model that cannot be read, ``ValueError`` for a bad
    /// option, ``OSError`` where the file cannot be written (nothing is left half written).
    #[pyo3(signature = (file, *, model = None, methods = None, duration = 10.0, fps = 30.0, with_path = false, tolerance_deg = None, model_size = 0.14))]
    #[allow(clippy::too_many_arguments)]
    fn export(
        &self,
        py: Python<'_>,
        file: std::path::PathBuf,
        model: Option<std::path::PathBuf>,
        methods: Option<Vec<String>>,
        duration: f64,
        fps: f64,
        with_path: bool,
        tolerance_deg: Option<f64>,
        model_size: f64,
    ) -> PyResult<()> {
        use pathfollow_export::{
            Container, ExportError, ExportOptions, Palette, keying::Tolerance,
        };
        let container = Container::from_file_name(&file).ok_or_else(|| {
            PyValueError::new_err(format!(
                "file={}: it takes a name ending in .glb (binary) or .gltf (JSON)",
                file.display()
            ))
        })?;
        let methods = match methods {
            None => vec![Method::Rmf],
            Some(names) if names.is_empty() => {
                return Err(PyValueError::new_err(
                    "methods takes one method name or more",
                ));
            }
            Some(names) => names
                .iter()
                .map(|n| options::method(n))
                .collect::<PyResult<Vec<_>>>()?,
        };
        let positive = options::positive;
        positive(duration, "duration", "seconds above 0")?;
        positive(fps, "fps", "keys a second above 0")?;
        positive(
            model_size,
            "model_size",
            "a part of the path's diagonal above 0",
        )?;
        if let Some(t) = tolerance_deg {
            positive(t, "tolerance_deg", "degrees above 0")?;
        }
        let options = ExportOptions {
            palette: Palette::PATHFOLLOW,
            methods,
            duration,
            fps,
            with_path,
            tolerance: tolerance_deg.map(|angle_deg| Tolerance {
                angle_deg,
                length: None,
                cubic: false,
            }),
            ..ExportOptions::default()
        };
        let path = &self.path;
        let source = self.source.clone();
        py.detach(|| -> PyResult<()> {
            let read = model
                .as_deref()
                .map(NamedBytes::read_file)
                .transpose()
                .map_err(|e| crate::input_error(&e))?;
            let loaded = load_model(read.as_ref(), &[]).map_err(|e| crate::input_error(&e))?;
            let mesh = sized_mesh(loaded, path, Some(model_size));
            let inputs: Vec<&std::path::Path> = source
                .iter()
                .chain(model.iter())
                .map(|p| p.as_path())
                .collect();
            let os = |e: &dyn std::fmt::Display| PyOSError::new_err(e.to_string());
            let mut out = OutputFile::create(Some(&file), &inputs).map_err(|e| os(&e))?;
            match pathfollow_export::export(path, &mesh, &options, container, &mut out) {
                Ok(_) => out.finish().map_err(|e| os(&e)),
                Err(ExportError::Write(e)) => Err(os(&write_error(&out, &e))),
                Err(e) => Err(PyValueError::new_err(e.to_string())),
            }
        })
    }
}

// the defaults of `orient`, written as numbers so that `help()` shows them, are the
// engine's
const _: () = assert!(pathfollow_core::frames::DEFAULT_GRAVITY == 9.81);
const _: () = assert!(pathfollow_core::frames::DEFAULT_MAX_ROLL_DEG == 60.0);
const _: () = assert!(pathfollow_core::frames::DEFAULT_SMOOTHING_S == 0.5);
// and those of `export`, the binary's
const _: () = assert!(pathfollow_export::DEFAULT_DURATION_S == 10.0);
const _: () = assert!(pathfollow_export::DEFAULT_KEYS_PER_SECOND == 30.0);
const _: () = assert!(pathfollow_core::mesh::DEFAULT_MODEL_SIZE == 0.14);

/// `n` as a count of at least 1, for the argument `name`.
fn at_least_one(n: i64, name: &str) -> PyResult<usize> {
    usize::try_from(n)
        .ok()
        .filter(|&n| n >= 1)
        .ok_or_else(|| PyValueError::new_err(format!("{name}={n}: it takes a count of 1 or more")))
}
