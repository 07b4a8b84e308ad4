//! Analytic solvers for the MP orientation (the paper's Sec. 4–5).
//!
//! - [`approach1`]: the geometrico-static model (Eq. 1–18), every equilibrium with its
//!   tensions and stability.
//! - [`approach2`]: the moment balance about the instantaneous centre of rotation (Eq. 19–31),
//!   every real root of the degree-6 polynomial in tan(θ/2).
//! - [`paper_system`]: the paper's seven equations (16a–17c), solved by Levenberg–Marquardt,
//!   an independent check of Approach 1.
//! - [`capacity`]: the loop capacity, the largest δt before a cable goes slack.
//! - [`distribution`]: tension distribution, tensions within bounds that hold a given pose.
//! - [`elastic`]: the elasto-geometric statics of a spatial robot (the pose from the winch
//!   lengths and the cables' stiffness).
//! - [`modes`]: natural frequencies, mode shapes and damping ratios of the linearised MP.
//! - [`poly_roots`]: every real root of a polynomial, isolated where it is monotone.
//! - [`branch`]: choosing the physical branch and following it along a path (Sec. 5).

pub mod approach1;
pub mod approach2;
pub mod branch;
pub mod capacity;
pub mod distribution;
pub mod elastic;
mod halftan;
pub mod modes;
pub mod paper_system;
pub mod poly_roots;
pub mod spatial;

pub use halftan::HalfTan;

/// A robot that a solver cannot handle.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{approach} does not handle this robot: {reason}")]
pub struct ArchitectureError {
    pub approach: &'static str,
    pub reason: String,
}
