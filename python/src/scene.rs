//! `Scene`: a validated scene (the compiled model of a run); every change is a new one.

use crate::scene_error;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::PathBuf;
use swarmseg_sim::Scene;

/// A validated scene. Immutable: `edit` and `with_seed` return new scenes.
#[pyclass(name = "Scene", module = "swarmseg", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyScene {
    pub(crate) scene: Scene,
}

/// A Python value as the TOML value of a scene key.
fn to_toml(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    // bool before int: Python's bools are ints.
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract::<i64>().map_err(|_| {
            PyTypeError::new_err(format!("`{key}`: {v} does not fit a 64-bit integer"))
        })?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract::<f64>()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.extract::<String>()?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: PyResult<Vec<_>> = v.try_iter()?.map(|x| to_toml(key, &x?)).collect();
        return Ok(toml::Value::Array(items?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut table = toml::map::Map::new();
        for (k, x) in d.iter() {
            let k: String = k.extract().map_err(|_| {
                PyTypeError::new_err(format!("`{key}`: table keys must be strings"))
            })?;
            let value = to_toml(&format!("{key}.{k}"), &x)?;
            table.insert(k, value);
        }
        return Ok(toml::Value::Table(table));
    }
    // NumPy scalars and anything else with a float value.
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "`{key}`: cannot put a {} in a scene (use bool, int, float, str, list or dict)",
        v.get_type().name()?
    )))
}

/// A TOML value as Python's.
fn from_toml<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    Ok(match v {
        toml::Value::Boolean(b) => b.into_bound_py_any(py)?,
        toml::Value::Integer(i) => i.into_bound_py_any(py)?,
        toml::Value::Float(x) => x.into_bound_py_any(py)?,
        toml::Value::String(s) => s.into_bound_py_any(py)?,
        toml::Value::Datetime(d) => d.to_string().into_bound_py_any(py)?,
        toml::Value::Array(items) => {
            let list = PyList::empty(py);
            for x in items {
                list.append(from_toml(py, x)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, from_toml(py, x)?)?;
            }
            d.into_any()
        }
    })
}

#[pymethods]
impl PyScene {
    /// Reads and validates a scene file (TOML, docs/semantics.md §5).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let scene = Scene::load(&path).map_err(|e| scene_error(py, &e))?;
        Ok(Self { scene })
    }

    /// Parses and validates a scene from TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        let scene = Scene::from_toml_str(text).map_err(|e| scene_error(py, &e))?;
        Ok(Self { scene })
    }

    /// A new scene with each dotted key (a sweep's: "robot.max_force", "groups.sizes", …)
    /// set to its value, validated again.
    fn edit(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut edits = Vec::with_capacity(values.len());
        for (k, v) in values.iter() {
            let key: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err("edit keys are dotted strings"))?;
            let value = to_toml(&key, &v)?;
            edits.push((key, value));
        }
        let scene = self
            .scene
            .with_values(&edits)
            .map_err(|e| scene_error(py, &e))?;
        Ok(Self { scene })
    }

    /// A new scene with another seed (topology, placement, offsets and faults drawn anew).
    fn with_seed(&self, py: Python<'_>, seed: u64) -> PyResult<Self> {
        let scene = self
            .scene
            .with_seed(seed)
            .map_err(|e| scene_error(py, &e))?;
        Ok(Self { scene })
    }

    /// The value at a dotted key ("controller.alpha", "groups.sizes", "robot"), every default
    /// filled in; a table comes back as a dict. KeyError if the scene has no such key.
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let root: toml::Value = toml::from_str(&self.scene.to_toml())
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        let mut cur = &root;
        for part in key.split('.') {
            cur = cur
                .get(part)
                .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(key.to_string()))?;
        }
        from_toml(py, cur)
    }

    /// The complete scene as TOML, every default written out (parses back to this scene).
    fn to_toml(&self) -> String {
        self.scene.to_toml()
    }

    /// The scene's name.
    #[getter]
    fn name(&self) -> String {
        self.scene.name().to_string()
    }

    /// 2 or 3.
    #[getter]
    fn dim(&self) -> usize {
        self.scene.dim()
    }

    /// Number of robots.
    #[getter]
    fn robots(&self) -> usize {
        self.scene.robot_count()
    }

    /// Each group's size.
    #[getter]
    fn group_sizes(&self) -> Vec<usize> {
        self.scene.groups().iter().map(|g| g.size).collect()
    }

    /// Control steps a run takes.
    #[getter]
    fn steps(&self) -> u64 {
        self.scene.steps()
    }

    /// The control period, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.scene.dt()
    }

    /// The seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.scene.seed()
    }

    /// "ideal" or "rapier".
    #[getter]
    fn backend(&self) -> &'static str {
        self.scene.backend().name()
    }

    /// The communication radius `c`, m.
    #[getter]
    fn c(&self) -> f64 {
        self.scene.controller().c
    }

    /// The actuators' force limit, N (None: unlimited).
    #[getter]
    fn max_force(&self) -> Option<f64> {
        self.scene.robot().max_force
    }

    /// A robot's mass, kg.
    #[getter]
    fn mass(&self) -> f64 {
        self.scene.robot().mass
    }

    /// A robot's radius `R_b`, m.
    #[getter]
    fn radius(&self) -> f64 {
        self.scene.robot().radius
    }

    /// True for differential-drive robots (`[robot] drive = "unicycle"`).
    #[getter]
    fn unicycle(&self) -> bool {
        self.scene.robot().drive.unicycle().is_some()
    }

    /// What validation warned about (the CLI prints these as `warning:` lines).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.scene.warnings().to_vec()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({:?}, dim={}, robots={}, steps={}, backend={:?}, seed={})",
            self.scene.name(),
            self.scene.dim(),
            self.scene.robot_count(),
            self.scene.steps(),
            self.scene.backend().name(),
            self.scene.seed()
        )
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.scene == other.scene
    }
}
