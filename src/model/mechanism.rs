//! The articulated moving platform's parts (support, drum, end-effector) for the simulation.
//!
//! The analytic model takes the MP as one rigid body of mass m with centre of mass H
//! ([`super::Robot`]); the simulation needs the three parts. Their masses and centres of mass
//! add up to m and H (checked when the scene is read): the drum's and end-effector's centres of
//! mass sit on their own axes, so turning them moves no mass and the analytic model stays exact.

use nalgebra::Vector2;

/// One rigid part of the MP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Part {
    /// Mass [kg].
    pub mass: f64,
    /// Centre of mass, frame p [m]. For the drum and the end-effector, also their joint axis.
    pub com_p: Vector2<f64>,
    /// Moment of inertia about the part's own centre of mass [kg·m²].
    pub inertia: f64,
}

/// The three parts and the gear between drum and end-effector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mechanism {
    pub support: Part,
    /// The drum of the robot's (single) cable loop; its axis is the loop's drum centre.
    pub drum: Part,
    pub end_effector: Part,
    /// n = ω_ee / ω_drum, both relative to the support (negative for two meshing spur gears).
    pub gear_ratio: f64,
    /// Torsional stiffness of the gear mesh, seen at the end-effector [N·m/rad].
    pub gear_stiffness: f64,
    /// Torsional damping of the gear mesh, seen at the end-effector [N·m·s/rad].
    pub gear_damping: f64,
}

impl Mechanism {
    /// The parts in the order support, drum, end-effector.
    pub fn parts(&self) -> [&Part; 3] {
        [&self.support, &self.drum, &self.end_effector]
    }

    /// Total mass [kg]: the analytic model's m.
    pub fn total_mass(&self) -> f64 {
        self.parts().iter().map(|p| p.mass).sum()
    }

    /// Centre of mass of the whole MP, frame p [m]: the analytic model's ^p h.
    pub fn com_p(&self) -> Vector2<f64> {
        self.parts()
            .iter()
            .map(|p| p.com_p * p.mass)
            .sum::<Vector2<f64>>()
            / self.total_mass()
    }
}
