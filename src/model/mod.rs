//! Geometry and statics of the robot (the paper's Sec. 3), free of any solver.

mod geometry;
pub mod interference;
mod mechanism;
mod path;
mod robot;
pub mod stability;
mod statics;

pub use geometry::{CableGeometry, anchor_b, loop_closure, rot_bp};
pub use mechanism::{Mechanism, Part};
pub use path::{Path, PathSample};
pub use robot::{Cable, CableLoop, Robot};
pub use statics::{external_wrench, load_moments, static_residual, wrench_matrix};

/// Cross product z-component of two planar vectors: `a × b = aᵀ Eᵀ b` with E of Eq. (6).
#[inline]
pub fn cross(a: &nalgebra::Vector2<f64>, b: &nalgebra::Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Eq. (6): E, the rotation by +90°; `E·v` is v turned counter-clockwise.
#[inline]
pub fn perp(v: &nalgebra::Vector2<f64>) -> nalgebra::Vector2<f64> {
    nalgebra::Vector2::new(-v.y, v.x)
}
