//! A Python callable as a run's controller: `f(obs) -> forces`, called once per control step.

use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::IntoPyDict;
use swarmseg_core::Vector;
use swarmseg_sim::any::flat;
use swarmseg_sim::{ControllerFailure, ExternalController, Observation};

/// What a Python controller sees at the start of a control step. Every array is a read-only
/// copy (the controller cannot change the simulation through it).
#[pyclass(name = "Observation", module = "swarmseg", frozen, get_all)]
pub struct PyObservation {
    /// The step being commanded (the first is 1).
    step: u64,
    /// Time at the step's start, s.
    time: f64,
    /// Positions, N × D, m.
    positions: Py<PyAny>,
    /// Velocities, N × D, m/s.
    velocities: Py<PyAny>,
    /// Each robot's group index (N, int).
    groups: Py<PyAny>,
    /// Neighbours within `c` as CSR: robot i's are `indices[indptr[i]:indptr[i+1]]`.
    indptr: Py<PyAny>,
    /// See `indptr`.
    indices: Py<PyAny>,
    /// Headings (N, rad) for unicycles; None for holonomic robots.
    headings: Option<Py<PyAny>>,
    /// The curve controllers' desired points for this step (N × D); None for `santos2014`.
    desired: Option<Py<PyAny>>,
    /// The control period, s.
    dt: f64,
}

#[pymethods]
impl PyObservation {
    fn __repr__(&self) -> String {
        format!("Observation(step={}, time={})", self.step, self.time)
    }
}

/// A read-only `N × D` (or `N`) NumPy array holding `data`.
pub(crate) fn readonly_array<'py, T: numpy::Element>(
    py: Python<'py>,
    data: Vec<T>,
    cols: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let n = data.len();
    let arr = PyArray1::from_vec(py, data);
    let arr: Bound<'py, PyAny> = match cols {
        Some(d) => arr.reshape([n / d.max(1), d])?.into_any(),
        None => arr.into_any(),
    };
    arr.call_method("setflags", (), Some(&[("write", false)].into_py_dict(py)?))?;
    Ok(arr)
}

/// A read-only NumPy array of indices (`int64`, NumPy's index type) holding `xs`.
pub(crate) fn index_array<'py>(py: Python<'py>, xs: &[u32]) -> PyResult<Bound<'py, PyAny>> {
    readonly_array(py, xs.iter().map(|&x| i64::from(x)).collect(), None)
}

/// The callable, and the exception (if any) it raised at the failing step.
pub(crate) struct PyController<'py> {
    pub py: Python<'py>,
    pub f: Bound<'py, PyAny>,
    pub dt: f64,
    /// A robot's mass: the callable returns forces, the run loop takes `u = F / m`.
    pub mass: f64,
}

impl PyController<'_> {
    fn observation<const D: usize>(&self, obs: &Observation<'_, D>) -> PyResult<PyObservation> {
        let py = self.py;
        let (offsets, indices) = obs.neighbors.as_csr();
        Ok(PyObservation {
            step: obs.step,
            time: obs.time,
            positions: readonly_array(py, flat(obs.positions), Some(D))?.unbind(),
            velocities: readonly_array(py, flat(obs.velocities), Some(D))?.unbind(),
            groups: index_array(py, obs.groups)?.unbind(),
            indptr: index_array(py, offsets)?.unbind(),
            indices: index_array(py, indices)?.unbind(),
            headings: obs
                .headings
                .map(|h| readonly_array(py, h.to_vec(), None).map(Bound::unbind))
                .transpose()?,
            desired: obs
                .desired
                .map(|d| readonly_array(py, flat(d), Some(D)).map(Bound::unbind))
                .transpose()?,
            dt: self.dt,
        })
    }

    /// Calls the controller and checks what it returned.
    fn call<const D: usize>(
        &self,
        obs: &Observation<'_, D>,
        u: &mut [Vector<D>],
    ) -> Result<(), ControllerFailure> {
        let py = self.py;
        let raised = |e: PyErr| {
            let what = e
                .get_type(py)
                .name()
                .map(|n| n.to_string())
                .unwrap_or_else(|_| "an exception".into());
            ControllerFailure {
                message: format!("the controller raised {what}: {}", e.value(py)),
                source: Some(Box::new(e)),
            }
        };
        let o = Py::new(py, self.observation(obs).map_err(raised)?).map_err(raised)?;
        let out = self.f.call1((o,)).map_err(raised)?;
        let n = u.len();
        let np = py.import("numpy").map_err(raised)?;
        let arr = np.call_method1("asarray", (&out, "float64")).map_err(|e| {
            ControllerFailure::new(format!(
                "the controller returned {} that is not an array of numbers ({})",
                out.get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_default(),
                e.value(py)
            ))
        })?;
        let arr = arr
            .cast_into::<numpy::PyArrayDyn<f64>>()
            .map_err(|_| ControllerFailure::new("the controller's return is not a float array"))?;
        let shape = arr.shape().to_vec();
        if shape != [n, D] {
            return Err(ControllerFailure::new(format!(
                "the controller returned an array of shape ({}); expected ({n}, {D}) (N \
                 robots × D)",
                shape
                    .iter()
                    .map(|x| x.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let view = arr.readonly();
        let values = view
            .as_slice()
            .map_err(|_| ControllerFailure::new("the controller's return is not contiguous"))?;
        for (i, (ui, row)) in u.iter_mut().zip(values.chunks_exact(D)).enumerate() {
            for (k, &x) in row.iter().enumerate() {
                if !x.is_finite() {
                    return Err(ControllerFailure::new(format!(
                        "the controller returned a non-finite force for robot {i} ({x})"
                    )));
                }
                ui[k] = x / self.mass;
            }
        }
        Ok(())
    }
}

impl<const D: usize> ExternalController<D> for PyController<'_> {
    fn command(
        &mut self,
        obs: &Observation<'_, D>,
        u: &mut [Vector<D>],
    ) -> Result<(), ControllerFailure> {
        self.call(obs, u)
    }
}
