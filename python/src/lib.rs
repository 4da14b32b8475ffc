//! `gvdeploy._native`: the Rust library under the `gvdeploy` Python package (PyO3, numpy in
//! and out). The package's `__init__.py` re-exports it with pure-Python helpers; the `.pyi`
//! stub documents shapes and units.

#![warn(missing_docs)]

mod arrays;
mod cells;
mod design;
mod scenario;
mod simulate;

use pyo3::create_exception;
use pyo3::prelude::*;

create_exception!(
    _native,
    ScenarioError,
    pyo3::exceptions::PyValueError,
    "A scenario that gvdeploy refuses: a file that does not parse, or a value its guarantees do not allow. `key` names the offending key (`controller.gain_rho`, `agents[2].initial`), or is None."
);
create_exception!(
    _native,
    TomlError,
    ScenarioError,
    "A scenario file that is not valid TOML or has an unknown or mistyped key."
);
create_exception!(
    _native,
    InvalidScenario,
    ScenarioError,
    "A scenario the library's validation refuses (its rules, a tube that cannot be designed, an infeasible start)."
);
create_exception!(
    _native,
    DesignError,
    pyo3::exceptions::PyValueError,
    "Tube design data that cannot be designed (infeasible LMIs, a bad gain or set)."
);

/// The module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("TomlError", py.get_type::<TomlError>())?;
    m.add("InvalidScenario", py.get_type::<InvalidScenario>())?;
    m.add("DesignError", py.get_type::<DesignError>())?;
    m.add_function(wrap_pyfunction!(arrays::_input_rows, m)?)?;
    m.add_function(wrap_pyfunction!(cells::cells, m)?)?;
    m.add_function(wrap_pyfunction!(cells::exact_boundary, m)?)?;
    m.add_function(wrap_pyfunction!(design::design, m)?)?;
    m.add_class::<design::Design>()?;
    m.add_class::<scenario::Scenario>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_class::<simulate::SimResult>()?;
    m.add_class::<simulate::Simulation>()?;
    Ok(())
}
