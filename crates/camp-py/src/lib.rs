//! The native half of the `camp` Python package (`camp._camp`). Each area of camp is a native
//! submodule that a Python module of the same name re-exports with its stubs: `coord` (the
//! planning facade), `radio`, `stopping`, `timed`, `hybrid` and `mission`.

mod args;
mod coord;
mod errors;
mod hybrid;
mod mission;
mod radio;
mod stopping;
mod timed;

use pyo3::prelude::*;

/// Adds `name`, filled by `fill`, as a submodule of `parent`.
fn submodule(
    parent: &Bound<'_, PyModule>,
    name: &str,
    fill: impl FnOnce(&Bound<'_, PyModule>) -> PyResult<()>,
) -> PyResult<()> {
    let m = PyModule::new(parent.py(), name)?;
    // Functions take their `__module__` from this name: the full one lets pickle find them
    // (the package registers the submodule in `sys.modules` under it), so they can be sent to
    // other processes and Dask workers.
    m.setattr("__name__", format!("camp._camp.{name}"))?;
    fill(&m)?;
    parent.add(name, m)
}

/// The native module `camp._camp`.
#[pymodule]
fn _camp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    submodule(m, "coord", coord::fill)?;
    submodule(m, "mission", mission::fill)?;
    submodule(m, "radio", radio::fill)?;
    submodule(m, "stopping", stopping::fill)?;
    submodule(m, "timed", timed::fill)?;
    submodule(m, "hybrid", hybrid::fill)?;
    Ok(())
}
