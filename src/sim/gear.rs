//! The drum–end-effector gear: a torsional spring–damper on the gear error, with internal
//! torques that sum to zero.
//!
//! rapier has no gear joint. With φ the drum's and ψ the end-effector's rotation relative to
//! the support (unwrapped, so the end-effector turns without limit), the gear error is
//! e = ψ − n φ, and the mesh is the potential ½ k e² with damping c ė. Its generalised torques
//! on the absolute angles (θ_support, θ_drum, θ_ee) are τ ∂e/∂θ with τ = −(k e + c ė):
//!
//! τ_ee = τ, τ_drum = −n τ, τ_support = −(1 − n) τ,
//!
//! which sum to zero, so the gear changes no angular momentum.

/// Torques of the gear on the three bodies [N·m], counter-clockwise positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearTorques {
    pub support: f64,
    pub drum: f64,
    pub end_effector: f64,
}

/// The gear between the drum and the end-effector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearCoupling {
    /// n = ω_ee / ω_drum relative to the support.
    pub ratio: f64,
    /// k [N·m/rad], at the end-effector.
    pub stiffness: f64,
    /// c [N·m·s/rad], at the end-effector.
    pub damping: f64,
}

impl GearCoupling {
    /// Gear error e = ψ − n φ [rad].
    pub fn error(&self, psi: f64, phi: f64) -> f64 {
        psi - self.ratio * phi
    }

    /// The torques for relative angles ψ, φ and their rates [rad, rad/s].
    pub fn torques(&self, psi: f64, phi: f64, psi_rate: f64, phi_rate: f64) -> GearTorques {
        let tau = -(self.stiffness * self.error(psi, phi)
            + self.damping * self.error(psi_rate, phi_rate));
        GearTorques {
            support: -(1.0 - self.ratio) * tau,
            drum: -self.ratio * tau,
            end_effector: tau,
        }
    }
}
