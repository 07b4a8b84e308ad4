//! `cableloop.equilibria`: every equilibrium of Approach 1 at one pose, with its tensions and
//! stability.

use crate::error::IntoPy;
use crate::input;
use crate::scene::PyScene;
use cableloop::study::{self, Models};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;

/// One equilibrium of the moving platform at a given P and δt (Approach 1).
#[pyclass(name = "Equilibrium", module = "cableloop", frozen, get_all)]
pub struct PyEquilibrium {
    /// Orientation θ of the MP in (−180, 180] [deg].
    theta_deg: f64,
    /// Cable tensions in scene order [N] (a slack cable's is ≤ 0).
    tensions: Py<PyArray1<f64>>,
    /// Straight cable lengths in scene order [m] (a strand on the drum: its free segment).
    lengths: Py<PyArray1<f64>>,
    /// ‖W t + w_e‖ of Eq. (11) [N, N·m].
    residual: f64,
    /// Every tension positive (Eq. 18).
    taut: bool,
    /// The potential's Hessian is positive definite there.
    stable: bool,
    /// The Hessian's smallest eigenvalue [N·m/rad²].
    hessian_min_eig: f64,
    /// The physical one: taut, stable and on the branch followed from θ = 0 at δt = 0.
    physical: bool,
    /// Cables whose tension is not positive.
    slack: Vec<String>,
    /// The statics model: `"fixed"` or `"wrap"`.
    contact: &'static str,
}

#[pymethods]
impl PyEquilibrium {
    fn __repr__(&self) -> String {
        Python::attach(|py| {
            format!(
                "Equilibrium(theta_deg={:.6}, tensions={}, taut={}, stable={}, physical={})",
                self.theta_deg,
                self.tensions.bind(py),
                if self.taut { "True" } else { "False" },
                if self.stable { "True" } else { "False" },
                if self.physical { "True" } else { "False" },
            )
        })
    }
}

/// Every equilibrium of Approach 1 at P = `p` (frame b [m]) under the loop tension difference
/// `delta_t` [N], sorted by θ: a list of `Equilibrium` (theta_deg, tensions, lengths,
/// residual, taut, stable, hessian_min_eig, physical, slack, contact). `contact` is `"fixed"`
/// or `"wrap"` (default: the scene's `simulation.contact`). The physical one is the branch
/// followed from θ = 0 at δt = 0, as in `cableloop solve`.
#[pyfunction]
#[pyo3(signature = (scene, p, delta_t = 0.0, contact = None))]
pub fn equilibria(
    py: Python<'_>,
    scene: &PyScene,
    p: &Bound<'_, PyAny>,
    delta_t: f64,
    contact: Option<&str>,
) -> PyResult<Vec<PyEquilibrium>> {
    let (_, planar) = scene.planar("cableloop.equilibria")?;
    let p_b = input::point(p)?;
    if !delta_t.is_finite() {
        return Err(crate::error::input(format!(
            "delta_t: must be finite, got {delta_t}"
        )));
    }
    let model = input::contact(&planar.simulation, contact)?;
    let robot = &planar.robot;
    let mut queries = py
        .detach(|| study::solve_point(robot, Models::approach1(model), &p_b, &[delta_t]))
        .py_err()?;
    let Some(q) = queries.pop() else {
        return Ok(Vec::new());
    };
    let a = q.loaded;
    Ok(a.equilibria
        .iter()
        .enumerate()
        .map(|(k, e)| PyEquilibrium {
            theta_deg: e.theta.to_degrees(),
            tensions: e.tensions.clone().into_pyarray(py).unbind(),
            lengths: e.lengths.clone().into_pyarray(py).unbind(),
            residual: e.residual,
            taut: e.taut,
            stable: e.stable,
            hessian_min_eig: e.hessian_min_eig,
            physical: a.physical == Some(k),
            slack: e.slack(robot),
            contact: model.name(),
        })
        .collect())
}
