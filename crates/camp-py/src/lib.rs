//! The native half of the `camp` Python package (`camp._camp`). Each area of camp is a native
//! submodule that a Python module of the same name re-exports with its stubs: `coord` (the
//! planning facade), `radio`, `stopping`, `timed`, `hybrid` and `mission`.

mod coord;
mod errors;
mod mission;

use pyo3::prelude::*;

/// Adds `name`, filled by `fill`, as a submodule of `parent`.
fn submodule(
    parent: &Bound<'_, PyModule>,
    name: &str,
    fill: impl FnOnce(&Bound<'_, PyModule>) -> PyResult<()>,
) -> PyResult<()> {
    let m = PyModule::new(parent.py(), name)?;
    fill(&m)?;
    parent.add_submodule(&m)
}

/// The native module `camp._camp`.
#[pymodule]
fn _camp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    submodule(m, "coord", coord::fill)?;
    submodule(m, "mission", mission::fill)?;
    Ok(())
}
