//! The package's exceptions, and the conversions every wrapper uses. Messages are the CLI's:
//! a bad file is named in front, as `camp` prints it.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

create_exception!(
    _camp,
    CampError,
    PyException,
    "Anything camp reports that is not bad input: a solver that failed, a bug caught by a check."
);
create_exception!(
    _camp,
    InputError,
    PyValueError,
    "Bad input: a file, field or value camp cannot take. The message names it, as the CLI's does."
);

/// Bad input, with the CLI's message.
pub fn input(message: impl std::fmt::Display) -> PyErr {
    InputError::new_err(message.to_string())
}

/// Any other failure, with the CLI's message.
pub fn failure(message: impl std::fmt::Display) -> PyErr {
    CampError::new_err(message.to_string())
}

/// A library error of bad input, named after its `source` (a file's path) when there is one.
pub fn input_in(source: Option<&str>, message: impl std::fmt::Display) -> PyErr {
    match source {
        Some(source) => input(format!("{source}: {message}")),
        None => input(message),
    }
}

/// A serializable result as Python data (dicts, lists, floats, strings), through JSON, so
/// that Python sees exactly the fields and names of the CLI's `--json`.
pub fn to_python<T: serde::Serialize>(py: Python<'_>, value: &T) -> PyResult<Py<PyAny>> {
    let text = serde_json::to_string(value).map_err(failure)?;
    let json = py.import("json")?;
    Ok(json.call_method1("loads", (text,))?.unbind())
}

/// Registers the exceptions on the native module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CampError", m.py().get_type::<CampError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    Ok(())
}
