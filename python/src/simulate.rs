//! `gvdeploy.simulate` and `gvdeploy.Simulation`: a scenario run in the library, its record as
//! numpy arrays (time-major: `(T, N, 2)` for positions), and `summary.json` as a dict.

use crate::arrays::{points, to_array, Points};
use crate::scenario::{scenario_err, Scenario};
use gvdeploy::agent::{Fallback, StepOutcome};
use gvdeploy::geometry::Vec2;
use gvdeploy::plant::Vehicle;
use gvdeploy::sim::{Simulation as Sim, StepRecord};
use gvdeploy_scenario::steps::StepsLine;
use gvdeploy_scenario::summary::{Progress, Summary};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::time::Instant;

/// A simulation of the vehicles the scenario flies.
type Run = Sim<Vehicle>;

/// The simulation of a scenario file, validated once.
fn new_run(
    file: &gvdeploy_scenario::ScenarioFile,
) -> Result<Run, gvdeploy_scenario::ScenarioFileError> {
    let plan = file.plan()?;
    Sim::flown(plan, |_| 0).map_err(|e| file.explain(&e))
}

/// The next step, with the simulated sensors or with `given` measurements.
fn step_given<'a>(run: &'a mut Run, given: Option<&[Vec2]>) -> Option<&'a StepRecord> {
    match given {
        None => Some(run.step()),
        Some(y) => run.step_measured(y),
    }
}

/// Inner steps with clamped duty cycles over the fleet.
fn clamped(run: &Run) -> usize {
    run.plants().iter().map(Vehicle::clamped_steps).sum()
}

/// The outcome codes of `SimResult.outcome`.
fn outcome_code(o: StepOutcome) -> i8 {
    match o {
        StepOutcome::Optimal => 0,
        StepOutcome::Fallback(Fallback::PlanTail) => 1,
        StepOutcome::Fallback(Fallback::Hold) => 2,
        StepOutcome::Fallback(Fallback::Recover) => 3,
        StepOutcome::Fallback(_) => 4,
    }
}

/// The record of a run, filled step by step without the interpreter.
struct Record {
    t: Vec<f64>,
    /// real, measured, estimate, nominal, chebyshev: `T × N × 2` each, time-major.
    xy: [Vec<f64>; 5],
    margin: Vec<f64>,
    outcome: Vec<i8>,
    coverage: Vec<f64>,
    cells: Option<Vec<Vec<Vec<Vec2>>>>,
    /// `steps.jsonl`'s lines, for `to_mcap` (with the cells).
    steps: Option<Vec<StepsLine>>,
    last: StepRecord,
    progress: Progress,
}

impl Record {
    fn new(total: usize, n: usize, cells: bool) -> Self {
        let xy = std::array::from_fn(|_| Vec::with_capacity(total * n * 2));
        Self {
            t: Vec::with_capacity(total),
            xy,
            margin: Vec::with_capacity(total * n),
            outcome: Vec::with_capacity(total * n),
            coverage: Vec::with_capacity(total),
            cells: cells.then(|| Vec::with_capacity(total)),
            steps: cells.then(|| Vec::with_capacity(total)),
            last: StepRecord::default(),
            progress: Progress::default(),
        }
    }

    fn push(&mut self, rec: &StepRecord) {
        self.t.push(rec.t);
        self.coverage.push(rec.coverage_cost.unwrap_or(f64::NAN));
        let nan = Vec2::new(f64::NAN, f64::NAN);
        for a in &rec.agents {
            let values = [
                a.real,
                a.measured,
                a.estimate,
                a.nominal,
                a.chebyshev.unwrap_or(nan),
            ];
            for (buf, v) in self.xy.iter_mut().zip(values) {
                buf.extend([v.x, v.y]);
            }
            self.margin.push(a.cell_margin);
            self.outcome.push(outcome_code(a.outcome));
        }
        if let Some(c) = self.cells.as_mut() {
            c.push(rec.agents.iter().map(|a| a.cell.clone()).collect());
        }
        if let Some(s) = self.steps.as_mut() {
            let every: Vec<usize> = (0..rec.agents.len()).collect();
            s.push(StepsLine::of(rec, &every));
        }
    }
}

/// Runs `run` to its end without the interpreter, checking for Ctrl-C every 50 steps.
fn run_all(py: Python<'_>, run: &mut Run, rec: &mut Record) -> PyResult<()> {
    py.detach(|| {
        let (mut k, total) = (0usize, run.total_steps());
        while !run.finished() {
            if let Some(r) = step_given(run, None) {
                rec.progress.observe(r);
                rec.push(r);
                if k + 1 == total {
                    rec.last = r.clone();
                }
            }
            k += 1;
            if k % 50 == 0 {
                Python::attach(|py| py.check_signals())?;
            }
        }
        Ok(())
    })
}

/// The result of [`simulate`].
#[pyclass(frozen, module = "gvdeploy")]
pub struct SimResult {
    n: usize,
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    #[pyo3(get)]
    real: Py<PyArray3<f64>>,
    #[pyo3(get)]
    measured: Py<PyArray3<f64>>,
    #[pyo3(get)]
    estimate: Py<PyArray3<f64>>,
    #[pyo3(get)]
    nominal: Py<PyArray3<f64>>,
    #[pyo3(get)]
    chebyshev: Py<PyArray3<f64>>,
    #[pyo3(get)]
    margin: Py<PyArray2<f64>>,
    #[pyo3(get)]
    outcome: Py<PyArray2<i8>>,
    #[pyo3(get)]
    coverage_cost: Py<PyArray1<f64>>,
    #[pyo3(get)]
    summary: Py<PyDict>,
    cells: Option<Vec<Vec<Vec<Vec2>>>>,
    steps: Option<Vec<StepsLine>>,
    fleet: gvdeploy_mcap::Fleet,
}

#[pymethods]
impl SimResult {
    /// Every agent's cell at step `k` (negative from the end), `(k_i, 2)` vertex arrays; needs
    /// `record="full"`.
    fn cells<'py>(&self, py: Python<'py>, k: isize) -> PyResult<Bound<'py, PyList>> {
        let Some(cells) = &self.cells else {
            return Err(PyValueError::new_err(
                "cells were not recorded; simulate(scenario, record=\"full\") keeps them",
            ));
        };
        let len = cells.len() as isize;
        let at = if k < 0 { len + k } else { k };
        let Some(step) = usize::try_from(at).ok().and_then(|i| cells.get(i)) else {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "step {k} of a run of {len} steps"
            )));
        };
        let out = PyList::empty(py);
        for c in step {
            out.append(to_array(py, c))?;
        }
        Ok(out)
    }
    /// Writes the run as an MCAP recording of ROS 2 messages, as `gvdeploy run --mcap` does
    /// (without odometry: `simulate` keeps no 1 ms samples); needs `record="full"`. Its chunks
    /// are compressed by `compression`: `"zstd"` (the default), `"lz4"` or `"none"`.
    #[pyo3(signature = (path, compression = "zstd"))]
    fn to_mcap(&self, py: Python<'_>, path: std::path::PathBuf, compression: &str) -> PyResult<()> {
        let compression = match compression {
            "zstd" => gvdeploy_mcap::Compression::Zstd,
            "lz4" => gvdeploy_mcap::Compression::Lz4,
            "none" => gvdeploy_mcap::Compression::None,
            other => {
                return Err(PyValueError::new_err(format!(
                    "compression {other:?}: allowed: \"zstd\", \"lz4\", \"none\""
                )))
            }
        };
        let Some(steps) = &self.steps else {
            return Err(PyValueError::new_err(
                "to_mcap needs the cells; simulate(scenario, record=\"full\") keeps them",
            ));
        };
        let fleet = self.fleet.clone();
        py.detach(|| write_mcap(&path, (fleet, compression), steps))
            .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("{}: {e}", path.display())))
    }
    /// Agents.
    #[getter]
    fn agents(&self) -> usize {
        self.n
    }
    /// The record as a long pandas DataFrame, one row per (t, agent) (needs pandas).
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let frames = slf.py().import("gvdeploy._frames")?;
        frames.call_method1("to_pandas", (slf,))
    }
    /// The record as an xarray Dataset over (t, agent, axis) (needs xarray).
    fn to_xarray<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let frames = slf.py().import("gvdeploy._frames")?;
        frames.call_method1("to_xarray", (slf,))
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        let s = self.summary.bind(py);
        let margin = s.get_item("min_cell_margin").ok().flatten();
        format!(
            "SimResult({} agents, {} steps, min_cell_margin={})",
            self.n,
            self.t.bind(py).len().unwrap_or(0),
            margin.map_or("?".into(), |m| m.to_string())
        )
    }
}

/// The recording of `steps` in `path`, written beside it and renamed into place.
fn write_mcap(
    path: &std::path::Path,
    (fleet, compression): (gvdeploy_mcap::Fleet, gvdeploy_mcap::Compression),
    steps: &[StepsLine],
) -> Result<(), String> {
    use std::io::Write;
    let name = path.file_name().ok_or("not a file path")?;
    let tmp = path.with_file_name(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> Result<(), String> {
        let f = std::fs::File::create(&tmp).map_err(|e| e.to_string())?;
        let w = std::io::BufWriter::new(f);
        let mut rec = gvdeploy_mcap::record(w, fleet, compression).map_err(|e| e.to_string())?;
        for s in steps {
            rec.step(s).map_err(|e| e.to_string())?;
        }
        let mut w = gvdeploy_mcap::finish(rec).map_err(|e| e.to_string())?;
        w.flush().map_err(|e| e.to_string())?;
        std::fs::rename(&tmp, path).map_err(|e| e.to_string())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn summary_dict<'py>(
    py: Python<'py>,
    run: &Run,
    (progress, last): (&Progress, &StepRecord),
    wall: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let s = Summary::new(
        run.scenario(),
        run.monitor(),
        progress,
        last,
        run.total_steps(),
        clamped(run),
        wall,
    );
    let json = serde_json::to_string(&s).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let d = py.import("json")?.call_method1("loads", (json,))?;
    Ok(d.cast_into::<PyDict>()?)
}

fn array3<'py>(
    py: Python<'py>,
    v: Vec<f64>,
    t: usize,
    n: usize,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let a =
        Array3::from_shape_vec((t, n, 2), v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(PyArray3::from_owned_array(py, a))
}

/// `simulate(scenario, record="full")`: runs the scenario (validated first) to its end.
/// `record="positions"` keeps the arrays but not the cells.
#[pyfunction]
#[pyo3(signature = (scenario, record="full"))]
pub fn simulate(py: Python<'_>, scenario: &Scenario, record: &str) -> PyResult<SimResult> {
    let keep_cells = match record {
        "full" => true,
        "positions" => false,
        other => {
            return Err(PyValueError::new_err(format!(
                "record={other:?}; allowed: \"full\", \"positions\""
            )))
        }
    };
    let started = Instant::now();
    let file = scenario.file.clone();
    let mut run = py
        .detach(|| new_run(&file))
        .map_err(|e| scenario_err(&e, true, scenario.own_text))?;
    let n = run.scenario().agents.len();
    let mut rec = Record::new(run.total_steps(), n, keep_cells);
    rec.progress = Progress::new(run.scenario().controller.ts());
    run_all(py, &mut run, &mut rec)?;
    let wall = started.elapsed().as_secs_f64();
    let t = rec.t.len();
    let [real, measured, estimate, nominal, chebyshev] = rec.xy;
    fn shape2<T>(v: Vec<T>, t: usize, n: usize) -> PyResult<Array2<T>> {
        Array2::from_shape_vec((t, n), v).map_err(|e| PyValueError::new_err(e.to_string()))
    }
    Ok(SimResult {
        n,
        t: PyArray1::from_owned_array(py, Array1::from(rec.t)).unbind(),
        real: array3(py, real, t, n)?.unbind(),
        measured: array3(py, measured, t, n)?.unbind(),
        estimate: array3(py, estimate, t, n)?.unbind(),
        nominal: array3(py, nominal, t, n)?.unbind(),
        chebyshev: array3(py, chebyshev, t, n)?.unbind(),
        margin: PyArray2::from_owned_array(py, shape2(rec.margin, t, n)?).unbind(),
        outcome: PyArray2::from_owned_array(py, shape2(rec.outcome, t, n)?).unbind(),
        coverage_cost: PyArray1::from_owned_array(py, Array1::from(rec.coverage)).unbind(),
        summary: summary_dict(py, &run, (&rec.progress, &rec.last), wall)?.unbind(),
        cells: rec.cells,
        steps: rec.steps,
        fleet: gvdeploy_mcap::Fleet::of(
            run.scenario(),
            (run.agents().iter())
                .map(|a| a.design().tube().clone())
                .collect(),
        ),
    })
}

/// A scenario stepped from Python, for closed-loop experiments.
#[pyclass(unsendable, module = "gvdeploy")]
pub struct Simulation {
    run: Run,
    started: Instant,
    last: StepRecord,
    progress: Progress,
}

#[pymethods]
impl Simulation {
    /// Validates `scenario` and builds its fleet.
    #[new]
    fn new(py: Python<'_>, scenario: &Scenario) -> PyResult<Self> {
        let file = scenario.file.clone();
        let run = py
            .detach(|| new_run(&file))
            .map_err(|e| scenario_err(&e, true, scenario.own_text))?;
        let progress = Progress::new(run.scenario().controller.ts());
        Ok(Self {
            run,
            started: Instant::now(),
            last: StepRecord::default(),
            progress,
        })
    }

    /// Whether the run is over.
    #[getter]
    fn finished(&self) -> bool {
        self.run.finished()
    }

    /// One control step. `measurement`, an `(N, 2)` array, replaces the simulated sensors'
    /// `y(k)` (e.g. your own estimator's output); returns the step as a dict of arrays: `t`,
    /// `real`, `measured`, `estimate`, `nominal`, `chebyshev`, `command` `(N, 2)`, `margin`
    /// `(N,)`, `outcome` `(N,)` codes, `cells` (a list of `(k, 2)` arrays).
    #[pyo3(signature = (measurement=None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        measurement: Option<Points<'py>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if self.run.finished() {
            return Err(PyValueError::new_err(
                "the run is over (every step was taken)",
            ));
        }
        let given = measurement.map(|m| points(&m, "measurement")).transpose()?;
        let n = self.run.scenario().agents.len();
        if let Some(g) = &given {
            if g.len() != n {
                return Err(PyValueError::new_err(format!(
                    "measurement has {} rows; allowed: one per agent ({n})",
                    g.len()
                )));
            }
        }
        let rec = py
            .detach(|| step_given(&mut self.run, given.as_deref()).cloned())
            .ok_or_else(|| PyValueError::new_err("measurement: one row per agent"))?;
        let d = PyDict::new(py);
        d.set_item("t", rec.t)?;
        let col = |f: &dyn Fn(&gvdeploy::sim::AgentRecord) -> Vec2| -> Vec<Vec2> {
            rec.agents.iter().map(f).collect()
        };
        let nan = Vec2::new(f64::NAN, f64::NAN);
        d.set_item("real", to_array(py, &col(&|a| a.real)))?;
        d.set_item("measured", to_array(py, &col(&|a| a.measured)))?;
        d.set_item("estimate", to_array(py, &col(&|a| a.estimate)))?;
        d.set_item("nominal", to_array(py, &col(&|a| a.nominal)))?;
        d.set_item(
            "chebyshev",
            to_array(py, &col(&|a| a.chebyshev.unwrap_or(nan))),
        )?;
        d.set_item("command", to_array(py, &col(&|a| a.command)))?;
        let margin: Vec<f64> = rec.agents.iter().map(|a| a.cell_margin).collect();
        d.set_item("margin", PyArray1::from_vec(py, margin))?;
        let codes: Vec<i8> = rec.agents.iter().map(|a| outcome_code(a.outcome)).collect();
        d.set_item("outcome", PyArray1::from_vec(py, codes))?;
        let cells = PyList::empty(py);
        for a in &rec.agents {
            cells.append(to_array(py, &a.cell))?;
        }
        d.set_item("cells", cells)?;
        self.progress.observe(&rec);
        self.last = rec;
        Ok(d)
    }

    /// `summary.json` of the steps taken so far, as a dict.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        summary_dict(
            py,
            &self.run,
            (&self.progress, &self.last),
            self.started.elapsed().as_secs_f64(),
        )
    }
}
