//! The dynamic run with the quasi-static answer of Approach 1 beside it.
//!
//! The simulation runs first, alone ([`crate::sim::run_dynamic`]); then, at each row's
//! *measured* P, Approach 1 under the simulation's contact model (the paper's anchors for
//! `fixed`, the drum model for `wrap`) gives θ_n (δt = 0) and θ_m (the run's δt), so that a
//! row shows how far the moving MP is from the quasi-static one, and θ_sim − θ_n the parasitic
//! inclination while the end-effector is driven.

use super::pose::{Models, solve_query};
use crate::scene::{ContactModel, Scene};
use crate::sim::{DynamicRow, SimError, run_dynamic};
use rayon::prelude::*;

/// One row of the dynamic run and Approach 1 at its measured P.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicSample {
    pub row: DynamicRow,
    /// θ_n1 at the measured P (Approach 1 of the run's contact model) [rad].
    pub thetan1: Option<f64>,
    /// θ_m1 at the measured P for the run's δt (the same model) [rad].
    pub thetam1: Option<f64>,
}

/// The dynamic run with Approach 1 of the matching statics model beside each row.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicStudy {
    /// The simulation's contact model, and Approach 1's.
    pub contact: ContactModel,
    pub samples: Vec<DynamicSample>,
}

/// Runs the dynamic mode of `scene` and attaches Approach 1 of the same contact model.
pub fn run_dynamic_study(
    scene: &Scene,
    contact: ContactModel,
    progress: crate::Progress,
) -> Result<DynamicStudy, SimError> {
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
    let delta_t = scene.dynamic.delta_t.get();
    let models = Models::approach1(contact);
    let samples = rows
        .into_par_iter()
        .map(|row| {
            let q = solve_query(&scene.robot, models, &row.config.p_b, delta_t).ok();
            DynamicSample {
                thetan1: q.as_ref().and_then(|q| q.natural.theta1()),
                thetam1: q.as_ref().and_then(|q| q.loaded.theta1()),
                row,
            }
        })
        .collect();
    Ok(DynamicStudy { contact, samples })
}
