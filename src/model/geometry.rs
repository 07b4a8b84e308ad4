//! Loop closure: cable vectors, lengths and unit vectors (Eq. 1–3).

use super::Robot;
use nalgebra::{Matrix2, Vector2};

/// Eq. (2): ^bR_p, the rotation of frame p with respect to frame b by θ [rad].
#[inline]
pub fn rot_bp(theta: f64) -> Matrix2<f64> {
    let (s, c) = theta.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// Anchor point B_i in frame b for the MP at position `p_b` (frame b) and orientation θ.
#[inline]
pub fn anchor_b(robot: &Robot, i: usize, p_b: &Vector2<f64>, theta: f64) -> Vector2<f64> {
    p_b + rot_bp(theta) * robot.cables[i].b_p
}

/// One cable's geometry at a pose; every vector in frame b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableGeometry {
    /// Eq. (1): ^b l_i, from B_i to A_i [m].
    pub l_b: Vector2<f64>,
    /// l_i = ‖^b l_i‖ [m].
    pub length: f64,
    /// Eq. (3): ^b u_i = ^b l_i / l_i, the direction of the tension on the MP.
    pub u_b: Vector2<f64>,
}

/// Eq. (1)–(3): the loop-closure equations for every cable at pose (`p_b`, θ).
///
/// A cable of zero length (B_i on A_i) has no direction; its `u_b` is zero.
pub fn loop_closure(robot: &Robot, p_b: &Vector2<f64>, theta: f64) -> Vec<CableGeometry> {
    let rot = rot_bp(theta);
    robot
        .cables
        .iter()
        .map(|c| {
            let l_b = c.a_b - p_b - rot * c.b_p;
            let length = l_b.norm();
            let u_b = if length > 0.0 {
                l_b / length
            } else {
                Vector2::zeros()
            };
            CableGeometry { l_b, length, u_b }
        })
        .collect()
}
