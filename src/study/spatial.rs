//! Poses of a spatial scene: at each P, every equilibrium at δt = 0 and at each queried δt,
//! the physical one (taut and stable: nearest the identity at δt = 0, nearest the natural
//! orientation under load) and the parasitic inclination between the two.

use crate::model::ContactModel;
use crate::model::spatial::SpatialRobot;
use crate::solvers::spatial::{self, SpatialEquilibrium};
use nalgebra::{Rotation3, Vector3};

/// The statics of one P and δt under one contact model.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialAnswer {
    pub contact: ContactModel,
    pub delta_t: f64,
    /// Every equilibrium, sorted by rotation angle from the identity.
    pub equilibria: Vec<SpatialEquilibrium>,
    /// Index of the physical equilibrium in `equilibria`.
    pub physical: Option<usize>,
    /// The physical equilibrium at δt = 0 at this P.
    pub natural: Option<Rotation3<f64>>,
}

impl SpatialAnswer {
    /// The physical equilibrium.
    pub fn physical(&self) -> Option<&SpatialEquilibrium> {
        self.physical.map(|k| &self.equilibria[k])
    }

    /// The parasitic inclination R_loaded R_naturalᵀ (frame b), when both are physical.
    pub fn parasitic(&self) -> Option<Rotation3<f64>> {
        Some(self.physical()?.rot_bp * self.natural?.inverse())
    }
}

/// The answers at `p_b` for each of `deltas` under `contact`.
pub fn solve_point(
    robot: &SpatialRobot,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    deltas: &[f64],
) -> Vec<SpatialAnswer> {
    let natural_eqs = spatial::solve(robot, contact, p_b, 0.0);
    let identity = Rotation3::identity();
    let natural = spatial::physical(&natural_eqs, &identity).map(|e| e.rot_bp);
    deltas
        .iter()
        .map(|&d| {
            let equilibria = if d == 0.0 {
                natural_eqs.clone()
            } else {
                spatial::solve(robot, contact, p_b, d)
            };
            let reference = natural.unwrap_or(identity);
            let physical = spatial::physical(&equilibria, &reference)
                .and_then(|e| equilibria.iter().position(|o| std::ptr::eq(o, e)));
            SpatialAnswer {
                contact,
                delta_t: d,
                equilibria,
                physical,
                natural,
            }
        })
        .collect()
}
