//! A rapier body's pose and velocity, read into nalgebra (through [`crate::convert`]).

use crate::convert::from_glam;
use nalgebra::Vector2;
use rapier2d_f64::prelude::RigidBody;

/// Pose and velocity of one rigid body, read from rapier; every vector in frame b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// The body's origin (for the support: the MP's reference point P) [m].
    pub origin_b: Vector2<f64>,
    /// Orientation in (−π, π] as rapier keeps it [rad]; see [`super::MpState`] for the
    /// unwrapped angles.
    pub angle: f64,
    /// Velocity of the body's origin [m/s].
    pub vel_b: Vector2<f64>,
    /// Angular velocity, counter-clockwise positive [rad/s].
    pub angvel: f64,
    /// Centre of mass [m].
    pub com_b: Vector2<f64>,
}

impl BodyState {
    /// Reads a rapier body.
    pub fn read(body: &RigidBody) -> Self {
        let origin_b = from_glam(body.translation());
        let com_b = from_glam(body.center_of_mass());
        let angvel = body.angvel();
        let v_com = from_glam(body.linvel());
        // v_origin = v_com + ω × (origin − com).
        let r = origin_b - com_b;
        Self {
            origin_b,
            angle: body.rotation().angle(),
            vel_b: v_com + Vector2::new(-angvel * r.y, angvel * r.x),
            angvel,
            com_b,
        }
    }

    /// Position in frame b of the body-fixed point `local` [m].
    pub fn point_b(&self, local: &Vector2<f64>) -> Vector2<f64> {
        self.origin_b + crate::model::rot_bp(self.angle) * local
    }

    /// Velocity of the point at `point_b` moving with the body [m/s].
    pub fn velocity_at(&self, point_b: &Vector2<f64>) -> Vector2<f64> {
        let r = point_b - self.origin_b;
        self.vel_b + Vector2::new(-self.angvel * r.y, self.angvel * r.x)
    }
}
