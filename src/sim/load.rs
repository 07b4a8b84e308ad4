//! The load moment: how a study's δt enters the simulation.
//!
//! Eq. (9): the drum feels the moment m_fr = −r δt from the end-effector side, so that at
//! equilibrium the loop carries r (t2 − t1) = r δt. The simulation applies the load where it
//! acts, on the end-effector relative to the support: τ_ee = m_fr / n on the end-effector and
//! −τ_ee on the support, n being the gear ratio. Through the gear (whose static torque on the
//! drum is −n times its torque on the end-effector) the drum then feels exactly m_fr.

/// A constant torque between the end-effector and the support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadMoment {
    /// Torque on the end-effector, the opposite on the support [N·m].
    pub on_end_effector: f64,
}

impl LoadMoment {
    /// The load that makes a loop of drum radius `radius` carry `delta_t` through a gear of
    /// ratio `gear_ratio`.
    pub fn for_delta_t(delta_t: f64, radius: f64, gear_ratio: f64) -> Self {
        let m_fr = -radius * delta_t;
        Self {
            on_end_effector: m_fr / gear_ratio,
        }
    }
}
