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

/// The same boundary for rapier3d and parry3d (glam's `DVec3`, `DQuat`, `DMat3`).
pub mod dim3 {
    use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};
    use parry3d_f64::math::{Matrix, Pose, Rotation, Vector};

    /// nalgebra → glam.
    #[inline]
    pub fn to_glam(v: &Vector3<f64>) -> Vector {
        Vector::new(v.x, v.y, v.z)
    }

    /// glam → nalgebra.
    #[inline]
    pub fn from_glam(v: Vector) -> Vector3<f64> {
        Vector3::new(v.x, v.y, v.z)
    }

    /// A rotation (^bR_p) → glam's unit quaternion.
    #[inline]
    pub fn rot_to_glam(r: &Rotation3<f64>) -> Rotation {
        let q = UnitQuaternion::from_rotation_matrix(r);
        Rotation::from_xyzw(q.i, q.j, q.k, q.w)
    }

    /// glam's unit quaternion → a rotation.
    #[inline]
    pub fn rot_from_glam(q: &Rotation) -> Rotation3<f64> {
        UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z)).to_rotation_matrix()
    }

    /// A symmetric matrix → glam (column-major both).
    #[inline]
    pub fn mat_to_glam(m: &Matrix3<f64>) -> Matrix {
        Matrix::from_cols_array(&[
            m[(0, 0)],
            m[(1, 0)],
            m[(2, 0)],
            m[(0, 1)],
            m[(1, 1)],
            m[(2, 1)],
            m[(0, 2)],
            m[(1, 2)],
            m[(2, 2)],
        ])
    }

    /// A pose with its origin at `origin_b` (frame b) turned by `rot`.
    #[inline]
    pub fn pose(origin_b: &Vector3<f64>, rot: &Rotation3<f64>) -> Pose {
        Pose::from_parts(to_glam(origin_b), rot_to_glam(rot))
    }
}
