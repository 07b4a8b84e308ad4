//! The one boundary between glam (rapier2d's and parry2d's math) and our nalgebra types.
//!
//! rapier2d 0.36 and parry2d 0.31 do their math in glam (`DVec2`, `DRot2`, `DPose2` via glamx);
//! everything of ours — geometry, force elements, statics — is nalgebra. Values cross here and
//! nowhere else.

use nalgebra::Vector2;
use parry2d_f64::math::{Pose, Rotation, Vector};

/// nalgebra → glam.
#[inline]
pub fn to_glam(v: &Vector2<f64>) -> Vector {
    Vector::new(v.x, v.y)
}

/// glam → nalgebra.
#[inline]
pub fn from_glam(v: Vector) -> Vector2<f64> {
    Vector2::new(v.x, v.y)
}

/// A glam pose (rapier's and parry's `Pose`) with its origin at `origin_b` (frame b) turned by `angle` [rad].
#[inline]
pub fn pose(origin_b: &Vector2<f64>, angle: f64) -> Pose {
    Pose::from_parts(to_glam(origin_b), Rotation::new(angle))
}
