//! The spatial dynamic run with the quasi-static answer beside it, as in the plane
//! ([`super::dynamic`]).
//!
//! The simulation runs first, alone ([`crate::sim3d::run_dynamic3`]); then, at each row's
//! *measured* P, the spatial statics under the run's contact model gives the natural
//! orientation (δt = 0) and, for a robot with loops, the loaded one (the run's δt on every
//! loop), so that a row shows how far the moving MP is from the quasi-static one, and its
//! rotation from the natural pose — the parasitic inclination while the end-effectors turn.

use super::spatial::solve_loaded;
use crate::model::{ContactModel, Loads};
use crate::scene::SpatialScene;
use crate::sim::SimError;
use crate::sim3d::{DynamicRow3, run_dynamic3};
use nalgebra::Rotation3;
use rayon::prelude::*;

/// One row of the spatial dynamic run and the statics at its measured P.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialDynamicSample {
    pub row: DynamicRow3,
    /// The physical equilibrium at δt = 0 at the measured P, when there is one.
    pub natural: Option<Rotation3<f64>>,
    /// The physical equilibrium under the run's δt (the natural one for a robot without loops).
    pub loaded: Option<Rotation3<f64>>,
}

/// The spatial dynamic run with the statics of its contact model beside each row.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialDynamicStudy {
    pub contact: ContactModel,
    pub samples: Vec<SpatialDynamicSample>,
}

/// Runs the `[dynamic]` section of a spatial scene under `contact` and the loops' `loads`
/// (`dynamic.delta_t` on every loop, or one δt per loop) and attaches the statics.
pub fn run_spatial_dynamic_study(
    scene: &SpatialScene,
    contact: ContactModel,
    loads: &Loads,
    progress: crate::Progress,
) -> Result<SpatialDynamicStudy, SimError> {
    let mechanism = scene.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
    let (rows, _) = run_dynamic3(
        &scene.robot,
        mechanism,
        &scene.simulation,
        &scene.dynamic,
        &scene.via_b,
        contact,
        loads,
        progress,
    )?;
    let robot = &scene.robot;
    let deltas = if robot.loops.is_empty() {
        vec![Loads::every(0.0)]
    } else {
        vec![Loads::every(0.0), loads.clone()]
    };
    let samples = rows
        .into_par_iter()
        .map(|row| {
            let answers = solve_loaded(robot, contact, &row.config.p_b, &deltas);
            let rot = |k: usize| answers.get(k).and_then(|a| a.physical()).map(|e| e.rot_bp);
            SpatialDynamicSample {
                natural: rot(0),
                loaded: rot(deltas.len() - 1),
                row,
            }
        })
        .collect();
    Ok(SpatialDynamicStudy { contact, samples })
}
