//! The Python exceptions. One function, [`to_py`], maps [`cableloop::Error`] to them, the same
//! split the CLI makes between exit status 2 (bad input) and 1 (the work failed):
//! - `SceneError(InputError)`: a scene that does not validate; `.file`, `.field` (dotted path,
//!   `platform.mass`, `cables[2].exit`) and `.problem`;
//! - `InputError(ValueError)`: any other bad input (arguments, an unsupported robot, a scene
//!   without `[mechanism]` for a simulation, a non-finite point);
//! - `Error(RuntimeError)`: the work failed (the simulation diverged, a file could not be
//!   written, no feasible design).

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    cableloop,
    InputError,
    PyValueError,
    "Bad input: arguments, an unsupported robot, a scene without what a study needs."
);
pyo3::create_exception!(
    cableloop,
    SceneError,
    InputError,
    "A scene that does not validate: `.file`, `.field` (dotted path) and `.problem`."
);
pyo3::create_exception!(
    cableloop,
    Error,
    PyRuntimeError,
    "The work failed: the simulation diverged, a file could not be written, no feasible design."
);

/// The Python exception of a library error.
pub fn to_py(e: cableloop::Error) -> PyErr {
    use cableloop::error::EXIT_BAD_INPUT;
    match e {
        cableloop::Error::Scene(s) => scene_error(s),
        e if e.exit_code() == EXIT_BAD_INPUT => InputError::new_err(e.to_string()),
        e => Error::new_err(e.to_string()),
    }
}

/// A `SceneError` carrying the file, field and problem as attributes.
pub fn scene_error(s: cableloop::scene::SceneError) -> PyErr {
    let err = SceneError::new_err(s.to_string());
    Python::attach(|py| {
        let value = err.value(py);
        // Setting attributes on a fresh exception object cannot fail but for memory.
        let _ = value.setattr("file", s.file.as_str());
        let _ = value.setattr("field", s.field.as_str());
        let _ = value.setattr("problem", s.problem.as_str());
    });
    err
}

/// Bad input named by its argument.
pub fn input(what: impl Into<String>) -> PyErr {
    InputError::new_err(what.into())
}

/// Library results into Python results.
pub trait IntoPy<T> {
    fn py_err(self) -> PyResult<T>;
}

impl<T, E: Into<cableloop::Error>> IntoPy<T> for Result<T, E> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(|e| to_py(e.into()))
    }
}
