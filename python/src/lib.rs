//! `cableloop._cableloop`: the Python extension module of cableloop (pyo3 + numpy).
//!
//! A thin layer over the `cableloop` crate's library, which knows nothing of Python:
//! - [`error`]: the Python exceptions, chosen in one place from [`cableloop::Error`] the way the
//!   CLI chooses its exit status;
//! - [`scene`]: `Scene` (load, from_toml, the fields, design changes);
//! - [`solve`]: `Scene.solve`, many positions of P at once into NumPy arrays;
//! - [`equilibria`]: every equilibrium at one pose, as `Equilibrium` objects;
//! - [`studies`]: `run`, `simulate`, `map`, `compensate`, `optimize` through
//!   [`cableloop::job`], the same calls the CLI makes;
//! - [`spatial`]: `solve`, `run` and `simulate` on a spatial scene; [`modes`]: `Scene.modes`
//!   in both dimensions;
//! - [`columns`]: a CSV the library wrote, read back as a dict of NumPy columns.
//!
//! Every long computation releases the GIL (`Python::detach`) and runs on rayon's threads.

mod columns;
mod equilibria;
mod error;
mod held;
mod input;
mod modes;
mod scene;
mod solve;
mod spatial;
mod studies;
mod watch;

use pyo3::prelude::*;

#[pymodule]
fn _cableloop(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    // NumPy's C API is looked up once, here: looked up for the first time after a long call
    // with a Ctrl-C pending, the lookup's import raised the KeyboardInterrupt and the numpy
    // crate panicked ("Failed to access NumPy array API capsule").
    let _ = numpy::PyArray1::<f64>::zeros(py, 0, false);
    m.add_class::<scene::PyScene>()?;
    m.add_class::<equilibria::PyEquilibrium>()?;
    m.add_function(wrap_pyfunction!(equilibria::equilibria, m)?)?;
    m.add_function(wrap_pyfunction!(solve::rust_solve_seconds, m)?)?;
    m.add("Error", py.get_type::<error::Error>())?;
    m.add("SceneError", py.get_type::<error::SceneError>())?;
    m.add("InputError", py.get_type::<error::InputError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
