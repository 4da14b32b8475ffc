//! `gvdeploy.Scenario`: a scenario file as a Python value. Its sections read and write as the
//! file's own tables (the keys of `gvdeploy init`'s file, agents and faults counted from 1), and
//! every edit goes through the file's parser, so a wrong key or value raises the same one-line
//! error, naming the key, as `gvdeploy run` would print.

use gvdeploy_scenario::{parse, to_toml, ScenarioFile, ScenarioFileError};
use pyo3::prelude::*;
use pyo3::types::PyString;

/// The Python exception of a scenario error: a `TomlError` for the file's syntax and keys, an
/// `InvalidScenario` for the library's validation; `key` set when the error names one. A
/// scenario whose text was generated (edited from Python) names no line.
pub fn scenario_err(e: &ScenarioFileError, validation: bool, lines: bool) -> PyErr {
    let message = match (&e.file, &e.key) {
        (Some(file), Some(key)) if !lines => format!("{file}: {key}: {}", e.what),
        _ => e.to_string(),
    };
    let err = if validation {
        crate::InvalidScenario::new_err(message)
    } else {
        crate::TomlError::new_err(message)
    };
    Python::attach(|py| {
        let value = err.value(py);
        if value.setattr("key", e.key.clone()).is_err() {
            return crate::ScenarioError::new_err(e.to_string());
        }
        err.clone_ref(py)
    })
}

/// A scenario (the paper's by default): its sections as the file's tables.
#[pyclass(module = "gvdeploy")]
#[derive(Clone)]
pub struct Scenario {
    pub(crate) file: ScenarioFile,
    /// Whether the file is the user's text, unedited (its line numbers mean something).
    pub(crate) own_text: bool,
}

/// The name errors give a scenario built in Python.
const NAME: &str = "scenario";

impl Scenario {
    fn table(&self) -> PyResult<toml::Table> {
        let text = to_toml(&self.file).map_err(|e| scenario_err(&e, false, false))?;
        toml::from_str(&text).map_err(|e| crate::TomlError::new_err(e.to_string()))
    }

    /// Re-reads an edited table through the file's parser.
    fn set_table(&mut self, table: toml::Table) -> PyResult<()> {
        let text = toml::to_string(&table).map_err(|e| crate::TomlError::new_err(e.to_string()))?;
        self.file = parse(&text, NAME).map_err(|e| scenario_err(&e, false, false))?;
        self.own_text = false;
        Ok(())
    }

    fn get(&self, py: Python<'_>, section: &str) -> PyResult<Py<PyAny>> {
        let table = self.table()?;
        let value = table.get(section).cloned();
        to_python(py, value.as_ref())
    }

    /// Replaces `section` (or, with `merge`, updates its keys; a `None` removes a key).
    fn set(&mut self, section: &str, value: &Bound<'_, PyAny>, merge: bool) -> PyResult<()> {
        let new = from_python(value)?;
        let mut table = self.table()?;
        match (merge, new, table.get_mut(section)) {
            (true, Some(toml::Value::Table(new)), Some(toml::Value::Table(old))) => {
                for (k, v) in new {
                    old.insert(k, v);
                }
                remove_nones(old, value)?;
            }
            (_, Some(new), _) => {
                table.insert(section.to_string(), new);
            }
            (_, None, _) => {
                table.remove(section);
            }
        }
        if section == "agents" {
            keep_fig4_within_fleet(&mut table);
        }
        self.set_table(table)
    }
}

/// A fleet set smaller keeps only the agents of `[output] fig4_agents` it still has (the file's
/// parser refuses an agent beyond the fleet; the paper's choice of agents 2 and 4 was never the
/// editor's).
fn keep_fig4_within_fleet(table: &mut toml::Table) {
    let count = match table.get("agents") {
        Some(toml::Value::Array(a)) => a.len() as i64,
        _ => return,
    };
    let Some(toml::Value::Table(output)) = table.get_mut("output") else {
        return;
    };
    if let Some(toml::Value::Array(shown)) = output.get_mut("fig4_agents") {
        shown.retain(|a| a.as_integer().is_some_and(|a| a <= count));
        if shown.is_empty() {
            output.remove("fig4_agents");
        }
    }
}

/// Keys set to `None` in a merged dict: removed (an optional key back to its default).
fn remove_nones(table: &mut toml::Table, value: &Bound<'_, PyAny>) -> PyResult<()> {
    if let Ok(d) = value.cast::<pyo3::types::PyDict>() {
        for (k, v) in d.iter() {
            if v.is_none() {
                table.remove(&k.extract::<String>()?);
            }
        }
    }
    Ok(())
}

/// A TOML value as a Python object (through JSON: tables are dicts, arrays lists).
fn to_python(py: Python<'_>, v: Option<&toml::Value>) -> PyResult<Py<PyAny>> {
    let Some(v) = v else {
        return Ok(py.None());
    };
    let json = serde_json::to_string(v).map_err(|e| crate::TomlError::new_err(e.to_string()))?;
    Ok(py.import("json")?.call_method1("loads", (json,))?.unbind())
}

/// A Python object (dicts, lists, numbers, strings, booleans, numpy arrays) as a TOML value;
/// `None` becomes absence (in a dict: the key is left out).
fn from_python(v: &Bound<'_, PyAny>) -> PyResult<Option<toml::Value>> {
    if v.is_none() {
        return Ok(None);
    }
    let py = v.py();
    // numpy arrays and scalars to plain lists and numbers first
    let plain = py
        .import("gvdeploy._convert")?
        .call_method1("plain", (v,))?;
    let json: String = py
        .import("json")?
        .call_method1("dumps", (plain,))?
        .extract()?;
    let value: serde_json::Value = serde_json::from_str(&json)
        .map_err(|e| crate::TomlError::new_err(format!("not a scenario value: {e}")))?;
    Ok(json_to_toml(value))
}

fn json_to_toml(v: serde_json::Value) -> Option<toml::Value> {
    use serde_json::Value as J;
    Some(match v {
        J::Null => return None,
        J::Bool(b) => toml::Value::Boolean(b),
        J::Number(n) => match n.as_i64() {
            Some(i) => toml::Value::Integer(i),
            None => toml::Value::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        J::String(s) => toml::Value::String(s),
        J::Array(a) => toml::Value::Array(a.into_iter().filter_map(json_to_toml).collect()),
        J::Object(o) => toml::Value::Table(
            o.into_iter()
                .filter_map(|(k, v)| json_to_toml(v).map(|v| (k, v)))
                .collect(),
        ),
    })
}

#[pymethods]
impl Scenario {
    /// The paper's scenario (Section IV: four quadrotors, agent 4's sensor fault at 13 s).
    #[new]
    fn new() -> Self {
        Self::paper()
    }

    /// The paper's scenario.
    #[staticmethod]
    fn paper() -> Self {
        Self {
            file: ScenarioFile::paper().named(NAME),
            own_text: false,
        }
    }

    /// A scenario from a file path (`str` or `os.PathLike`) or from TOML text.
    #[staticmethod]
    fn from_toml(source: &Bound<'_, PyAny>) -> PyResult<Self> {
        let path: Option<std::path::PathBuf> = if source.is_instance_of::<PyString>() {
            let s: String = source.extract()?;
            let p = std::path::PathBuf::from(&s);
            (!s.contains('\n') && p.is_file()).then_some(p)
        } else {
            Some(source.extract()?)
        };
        let file = match path {
            Some(p) => gvdeploy_scenario::load(&p),
            None => parse(&source.extract::<String>()?, "<string>"),
        };
        let file = file.map_err(|e| scenario_err(&e, false, true))?;
        Ok(Self {
            file,
            own_text: true,
        })
    }

    /// The scenario as a TOML file's text (every key explicit; reads back to the same scenario).
    fn to_toml(&self) -> PyResult<String> {
        to_toml(&self.file).map_err(|e| scenario_err(&e, false, false))
    }

    /// Checks every rule the guarantees rest on (as `gvdeploy validate`); raises
    /// `InvalidScenario` naming the key at fault.
    fn validate(&self, py: Python<'_>) -> PyResult<()> {
        let file = self.file.clone();
        py.detach(|| file.plan().map(|_| ()))
            .map_err(|e| scenario_err(&e, true, self.own_text))
    }

    /// Simulated time (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.file.scenario.duration
    }
    #[setter]
    fn set_duration(&mut self, d: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set("duration", d, false)
    }
    /// The seed of the random start and of sensor noise.
    #[getter]
    fn seed(&self) -> u64 {
        self.file.scenario.seed
    }
    #[setter]
    fn set_seed(&mut self, s: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set("seed", s, false)
    }
    /// The workspace: `{"vertices": [[x, y], ...]}` (m).
    #[getter]
    fn workspace(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.get(py, "workspace")
    }
    #[setter]
    fn set_workspace(&mut self, w: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set("workspace", w, false)
    }
    /// The agents: `[{"initial": [x, y] (absent: a random feasible start), "half_extent":
    /// [rx, ry]}, ...]` (m). Setting fewer agents drops those of `output["fig4_agents"]` beyond
    /// the new fleet.
    #[getter]
    fn agents(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.get(py, "agents")
    }
    #[setter]
    fn set_agents(&mut self, a: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set("agents", a, false)
    }
    /// The sensor faults: `[{"agent": 1-based, "start": s, "kind": "constant_bias" | "drift" |
    /// "noise", "bias" | "rate" + "limit" | "half_extent": [x, y]}, ...]`; `"kind": "trace"`
    /// with `"file"` (a CSV of `t, r_x, r_y`, relative to the current directory) or `"errors"`
    /// (`[[t, r_x, r_y], ...]`); `"kind": "worst_case"` (the agent's own worst-case sequence).
    #[getter]
    fn faults(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.get(py, "faults")
    }
    #[setter]
    fn set_faults(&mut self, f: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set("faults", f, false)
    }
    /// The obstacles: `[{"vertices": [[x, y], ...]}, ...]` (m), convex polygons inside the
    /// workspace that every agent's cell keeps out.
    #[getter]
    fn obstacles(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.get(py, "obstacles")
    }
    #[setter]
    fn set_obstacles(&mut self, o: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set("obstacles", o, false)
    }
    /// The controller's keys (`Ts`, `horizon`, `Q`, `R`, `L`, `v_max`, `gain_rho`, ...);
    /// assigning a dict updates the keys it names (`None` resets one to its default).
    #[getter]
    fn controller(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.get(py, "controller")
    }
    #[setter]
    fn set_controller(&mut self, c: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set("controller", c, true)
    }
    /// The plant: `{"kind": "quadrotor" | "integrator", "quadrotor": {mass, ...}}`; assigning a
    /// string sets the kind.
    #[getter]
    fn plant(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.get(py, "plant")
    }
    #[setter]
    fn set_plant(&mut self, p: &Bound<'_, PyAny>) -> PyResult<()> {
        if p.is_instance_of::<PyString>() {
            let d = pyo3::types::PyDict::new(p.py());
            d.set_item("kind", p)?;
            return self.set("plant", d.as_any(), true);
        }
        self.set("plant", p, true)
    }
    /// The importance density (`[density]`): `{"kind": "gaussians", "floor": f, "gaussians":
    /// [{"mean": [x, y], "sigma": [sx, sy] or "covariance": 2×2, "weight": w, "velocity":
    /// [vx, vy]}, ...]}`, or `{"kind": "grid", "values": (rows, cols) array, the northmost row
    /// first, "extent": [[xmin, ymin], [xmax, ymax]]}`; numpy arrays welcome; `None` removes it.
    #[getter]
    fn density(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.get(py, "density")
    }
    #[setter]
    fn set_density(&mut self, d: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set("density", d, false)
    }
    /// The outputs a file run writes (`directory`, `steps`, ...): used by the command line.
    #[getter]
    fn output(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.get(py, "output")
    }
    #[setter]
    fn set_output(&mut self, o: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set("output", o, true)
    }
    /// Agents in the fleet.
    fn __len__(&self) -> usize {
        self.file.scenario.agents.len()
    }
    fn __repr__(&self) -> String {
        let sc = &self.file.scenario;
        format!(
            "Scenario({} agents, {} plant, {} s, seed {})",
            sc.agents.len(),
            sc.plant.name(),
            sc.duration,
            sc.seed
        )
    }
    fn __copy__(&self) -> Self {
        self.clone()
    }
    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }
}
