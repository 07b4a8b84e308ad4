//! Geometry and statics of the robot (the paper's Sec. 3), free of any solver.
//!
//! - `angle`: wrapping angles to (−π, π];
//! - [`RobotClass`]: under-constrained, determined or redundant, from the cables and loops;
//! - `geometry`: loop closure, Eq. (1)–(3);
//! - [`anchor`]: each cable's line of action under a [`ContactModel`] (B_i fixed, or the
//!   tangent point on the drum);
//! - `statics`: the wrench matrix and Eq. (11);
//! - [`dynamics`]: the articulated MP's mass, stiffness and damping matrices at an equilibrium;
//! - [`stability`]: the potential energy and its Hessian;
//! - the loops' [`Loads`] (one δt for every loop, or one per loop);
//! - the robot, its path, the mechanism's parts, and [`interference`] with parry2d (parry3d
//!   in [`interference::space`]);
//! - a swivel [`pulley`] at an exit (one geometry for both dimensions; the spatial robots take
//!   it, the planar ones not yet).

pub mod anchor;
mod angle;
mod class;
mod contact;
pub mod dynamics;
mod geometry;
pub mod interference;
mod lift;
mod loads;
mod mechanism;
pub mod path;
pub mod pulley;
mod robot;
pub mod spatial;
pub mod stability;
mod statics;

pub use anchor::{Anchor, LineOfAction};
pub use angle::{angle_diff, wrap_angle};
pub use class::RobotClass;
pub use contact::ContactModel;
pub use geometry::{CableGeometry, anchor_b, loop_closure, rot_bp};
pub use loads::Loads;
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
