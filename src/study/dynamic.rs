//! The dynamic run with the quasi-static answer of Approach 1 beside it.
//!
//! The simulation runs first, alone ([`crate::sim::run_dynamic`]); then, at each row's
//! *measured* P, Approach 1 gives θ_n (δt = 0) and θ_m (the run's δt), so that a row shows how
//! far the moving MP is from the quasi-static one, and θ_sim − θ_n the parasitic inclination
//! while the end-effector is driven.

use super::pose::solve_query;
use crate::scene::{ContactModel, Scene};
use crate::sim::{DynamicRow, SimError, run_dynamic};
use rayon::prelude::*;

/// One row of the dynamic run and Approach 1 at its measured P.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicSample {
    pub row: DynamicRow,
    /// θ_n1 at the measured P [rad].
    pub thetan1: Option<f64>,
    /// θ_m1 at the measured P for the run's δt [rad].
    pub thetam1: Option<f64>,
}

/// Runs the dynamic mode of `scene` and attaches Approach 1.
pub fn run_dynamic_study(
    scene: &Scene,
    contact: ContactModel,
    progress: &dyn Fn(f64),
) -> Result<Vec<DynamicSample>, SimError> {
    let mechanism = scene.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
    let (rows, _) = run_dynamic(
        &scene.robot,
        mechanism,
        &scene.simulation,
        &scene.dynamic,
        &scene.path,
        contact,
        progress,
    )?;
    let delta_t = scene.dynamic.delta_t;
    Ok(rows
        .into_par_iter()
        .map(|row| {
            let q = solve_query(&scene.robot, &row.config.p_b, delta_t).ok();
            DynamicSample {
                thetan1: q.as_ref().and_then(|q| q.natural.theta1()),
                thetam1: q.as_ref().and_then(|q| q.loaded.theta1()),
                row,
            }
        })
        .collect())
}
