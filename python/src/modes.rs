//! `Scene.modes`: the MP's natural frequencies, damping ratios and mode shapes at many
//! positions of P, as `cableloop modes` computes them, into NumPy arrays.

use crate::error::IntoPy;
use crate::input;
use crate::scene::{Body, PyScene};
use crate::solve::put;
use crate::watch::watched;
use cableloop::Watch;
use cableloop::solvers::modes::Modes;
use cableloop::solvers::spatial::{quaternion_wxyz, rotation_angle, rpy};
use cableloop::study::modes::{ModesError, modes_at, modes_at_spatial};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

const NAN: f64 = f64::NAN;

/// One pose's modal fields, flat: frequencies, damping ratios, shapes (row i mode i).
fn modal(modes: Option<&Modes>, n: usize, out: &mut (Vec<f64>, Vec<f64>, Vec<f64>)) {
    match modes {
        Some(m) => {
            out.0.extend(m.frequencies_hz());
            out.1.extend(&m.damping_ratio);
            for i in 0..n {
                out.2.extend(m.shape_unit(i).iter());
            }
        }
        None => {
            out.0.extend(std::iter::repeat_n(NAN, n));
            out.1.extend(std::iter::repeat_n(NAN, n));
            out.2.extend(std::iter::repeat_n(NAN, n * n));
        }
    }
}

#[pymethods]
impl PyScene {
    /// The MP's modes at positions of P, like `cableloop modes`: at the physical equilibrium
    /// of the statics model `contact` (default the scene's), winches locked, the linearised
    /// articulated MP (the scene's `[mechanism]`). `points` is (N, 2), or (N, 3) on a spatial
    /// scene; `delta_t` a number or a sequence [N] (default the scene's study; on a spatial
    /// robot with several loops an item may be one δt per loop, as in `solve`).
    ///
    /// Returns a dict, D = len(delta_t), n coordinates (5 in the plane, 6 + 2 per loop in
    /// space): `p`, `delta_t`, `coordinates` (names), `frequencies_hz` and `damping_ratios`
    /// (N, D, n) ascending, `modes` (N, D, n, n) (`modes[i, k, j]` is mode j's shape, its
    /// largest component +1), `taut`, `stable` (N, D); the pose: `theta_deg` (N, D) in the
    /// plane, `rpy_deg` (N, D, 3), `quaternion` (N, D, 4), `angle_deg` (N, D) in space. NaN
    /// where a pose has no taut, stable equilibrium (the CLI's `null`).
    #[pyo3(signature = (points, delta_t = None, contact = None, progress = true))]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        delta_t: Option<&Bound<'py, PyAny>>,
        contact: Option<&str>,
        progress: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (study, settings) = self.settings();
        let contact = input::contact(settings, contact)?;
        let out = PyDict::new(py);
        let mut modal_arrays = (Vec::new(), Vec::new(), Vec::new());
        let mut taut = Vec::new();
        let mut stable = Vec::new();
        let (n, count, d, coordinates) = match &self.body {
            Body::Planar { scene, .. } => {
                let mech = scene.mechanism.ok_or(ModesError::NoMechanism).py_err()?;
                let deltas = input::delta_t(study, delta_t)?;
                let d = deltas.len();
                let pts = input::points(py, points)?;
                let answers = watched(py, progress, Some(pts.len()), "points", |w| {
                    pts.par_iter()
                        .map(|p| {
                            w.go_on()?;
                            w.tick();
                            deltas
                                .iter()
                                .map(|&dt| modes_at(&scene.robot, &mech, contact, p, dt))
                                .collect::<Result<Vec<_>, _>>()
                                .map_err(cableloop::Error::from)
                        })
                        .collect::<Result<Vec<_>, cableloop::Error>>()
                })?
                .py_err()?;
                let n = cableloop::model::dynamics::DOF;
                let mut theta = Vec::new();
                for a in answers.iter().flatten() {
                    let e = a.pose.equilibrium();
                    taut.push(e.is_some());
                    stable.push(e.is_some_and(|e| e.stable));
                    theta.push(a.pose.theta1().map_or(NAN, f64::to_degrees));
                    modal(a.modes.as_ref(), n, &mut modal_arrays);
                }
                let flat: Vec<f64> = pts.iter().flat_map(|p| [p.x, p.y]).collect();
                put(py, &out, "p", flat, &[pts.len(), 2])?;
                put(py, &out, "theta_deg", theta, &[pts.len(), d])?;
                put(py, &out, "delta_t", deltas, &[d])?;
                let names = cableloop::model::dynamics::COORDINATES.map(String::from);
                (n, pts.len(), d, names.to_vec())
            }
            Body::Spatial { scene, .. } => {
                crate::spatial::under_constrained(scene)?;
                let mech = scene
                    .mechanism
                    .as_ref()
                    .ok_or(ModesError::NoMechanism)
                    .py_err()?;
                let deltas = input::loads(study, delta_t, scene.robot.loops.len())?;
                let d = deltas.len();
                let pts = input::points3(py, points)?;
                let answers = watched(py, progress, Some(pts.len()), "points", |w| {
                    pts.par_iter()
                        .map(|p| {
                            w.go_on()?;
                            w.tick();
                            Ok(deltas
                                .iter()
                                .map(|l| modes_at_spatial(&scene.robot, mech, contact, p, l))
                                .collect::<Vec<_>>())
                        })
                        .collect::<Result<Vec<_>, cableloop::Error>>()
                })?
                .py_err()?;
                let names = cableloop::model::dynamics::spatial_coordinates(&scene.robot);
                let n = names.len();
                let (mut rpys, mut quats, mut angles) = (Vec::new(), Vec::new(), Vec::new());
                for a in answers.iter().flatten() {
                    let e = a.pose.physical();
                    taut.push(e.is_some());
                    stable.push(e.is_some());
                    match e {
                        Some(e) => {
                            rpys.extend(rpy(&e.rot_bp).map(f64::to_degrees));
                            quats.extend(quaternion_wxyz(&e.rot_bp));
                            angles.push(rotation_angle(&e.rot_bp).to_degrees());
                        }
                        None => {
                            rpys.extend([NAN; 3]);
                            quats.extend([NAN; 4]);
                            angles.push(NAN);
                        }
                    }
                    modal(a.modes.as_ref(), n, &mut modal_arrays);
                }
                let flat: Vec<f64> = pts.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
                let np = pts.len();
                put(py, &out, "p", flat, &[np, 3])?;
                put(py, &out, "rpy_deg", rpys, &[np, d, 3])?;
                put(py, &out, "quaternion", quats, &[np, d, 4])?;
                put(py, &out, "angle_deg", angles, &[np, d])?;
                crate::spatial::put_loads(py, &out, &deltas, scene.robot.loops.len())?;
                (n, np, d, names)
            }
        };
        out.set_item("coordinates", coordinates)?;
        let (f, z, shapes) = modal_arrays;
        put(py, &out, "frequencies_hz", f, &[count, d, n])?;
        put(py, &out, "damping_ratios", z, &[count, d, n])?;
        put(py, &out, "modes", shapes, &[count, d, n, n])?;
        put(py, &out, "taut", taut, &[count, d])?;
        put(py, &out, "stable", stable, &[count, d])?;
        Ok(out)
    }
}
