//! Static equilibrium of the MP: wrench matrix (Eq. 12), external wrench (Eq. 13) and the
//! residual of Eq. (11), for either contact model of the loop strands.
//!
//! Rows of the wrench: force x, force y (frame b, N), moment about P (N·m, counter-clockwise
//! positive), then one row per cable loop: the moment on the drum about its axis (N·m).

use super::{ContactModel, Robot, rot_bp};
use nalgebra::{DMatrix, DVector, Vector2};

/// Eq. (12): the wrench matrix W, (3 + loops) × cables, at pose (`p_b`, θ) under `contact`.
///
/// Column i is `[u_i; m_i; ±r on its loop's row]`, the wrench of a unit tension in cable i,
/// m_i its moment about P ([`super::LineOfAction::arm`]: (R b_i) × u_i for a point anchor, as
/// printed; (R c) × u_i − σ r for a strand on the drum). The loop row holds −r for the first
/// strand and +r for the second, as in Eq. (12) — under `wrap` that is the exact moment of the
/// strand about the drum centre, under `fixed` the paper's idealisation. `None` where a line of
/// action is undefined (a cable of zero length, or a strand with no tangent line).
pub fn wrench_matrix(
    robot: &Robot,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta: f64,
) -> Option<DMatrix<f64>> {
    let rot = rot_bp(theta);
    let n = robot.cables.len();
    let mut w = DMatrix::zeros(3 + robot.loops.len(), n);
    for (i, c) in robot.cables.iter().enumerate() {
        let line = robot
            .anchor(contact, i)
            .line(&c.a_b, c.pulley.as_ref(), p_b, &rot)?;
        w[(0, i)] = line.u_b.x;
        w[(1, i)] = line.u_b.y;
        w[(2, i)] = line.arm();
        if let Some((j, side)) = robot.loop_of(i) {
            let r = robot.loops[j].radius;
            w[(3 + j, i)] = if side == 0 { -r } else { r };
        }
    }
    Some(w)
}

/// Eq. (9): the load moments m_fr = −r_p δt that make each loop carry the tension
/// difference δt at equilibrium [N·m].
pub fn load_moments(robot: &Robot, delta_t: f64) -> Vec<f64> {
    robot.loops.iter().map(|l| -l.radius * delta_t).collect()
}

/// Eq. (13): the external wrench w_e on the MP: weight and its moment about P, then the load
/// moment m_fr of each loop.
pub fn external_wrench(robot: &Robot, theta: f64, m_fr: &[f64]) -> DVector<f64> {
    let weight = robot.weight_b();
    let mut we = DVector::zeros(3 + robot.loops.len());
    we[0] = weight.x;
    we[1] = weight.y;
    we[2] = super::cross(&(rot_bp(theta) * robot.h_p), &weight);
    for (j, m) in m_fr.iter().enumerate() {
        we[3 + j] = *m;
    }
    we
}

/// Eq. (11): ‖W t + w_e‖ at pose (`p_b`, θ) with tensions `t` and tension difference δt on
/// every loop, under `contact` [N and N·m mixed, as the paper's Eq. 11]; `None` where W is
/// undefined.
pub fn static_residual(
    robot: &Robot,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta: f64,
    tensions: &[f64],
    delta_t: f64,
) -> Option<f64> {
    let w = wrench_matrix(robot, contact, p_b, theta)?;
    let we = external_wrench(robot, theta, &load_moments(robot, delta_t));
    Some((w * DVector::from_column_slice(tensions) + we).norm())
}
