//! Stability of an equilibrium: the Hessian of the potential energy.
//!
//! **Model.** Generalised coordinates q = (p_x, p_y, θ, φ_1 … φ_L): the MP pose in frame b and
//! the rotation φ_j of each loop's drum relative to the support (counter-clockwise positive).
//! Each cable is a linear spring of stiffness k_i whose unstretched length L_i the winch holds
//! fixed; a loop strand's effective length is l_i(p, θ) + σ_i r_j φ_j with σ = +1 for the first
//! strand and −1 for the second (see [`crate::model::CableLoop`]). The drum turns freely against
//! the constant load moment m_fr,j (Eq. 9). The potential energy is
//!
//! V(q) = Σ_i ½ k_i (l_i + σ_i r φ − L_i)² − m g·(p + R h) − Σ_j m_fr,j φ_j,
//!
//! and ∇V = 0 is exactly Eq. (11) with t_i = k_i (l_i + σ_i r φ − L_i). An equilibrium is
//! **stable** when the Hessian ∇²V is positive definite. Cables are modelled as bilateral
//! springs here; an equilibrium that needs a negative tension is reported slack separately.

use super::{Robot, cross, perp, rot_bp};
use nalgebra::{DMatrix, DVector, Vector2};

/// Number of generalised coordinates: 3 for the MP plus one per loop drum.
pub fn dof(robot: &Robot) -> usize {
    3 + robot.loops.len()
}

/// σ_i r_j: the rate of change of cable i's effective length with its drum's rotation, and the
/// index of that drum's coordinate in q.
fn drum_coupling(robot: &Robot, i: usize) -> Option<(usize, f64)> {
    robot.loop_of(i).map(|(j, side)| {
        let r = robot.loops[j].radius;
        (3 + j, if side == 0 { r } else { -r })
    })
}

/// Potential energy V(q) of the model above [J], for given unstretched lengths and load
/// moments. Used to check [`hessian`] by finite differences.
pub fn potential(robot: &Robot, q: &DVector<f64>, rest: &[f64], m_fr: &[f64]) -> f64 {
    let p_b = Vector2::new(q[0], q[1]);
    let rot = rot_bp(q[2]);
    let mut v = -robot.mass * robot.g_b.dot(&(p_b + rot * robot.h_p));
    for (i, c) in robot.cables.iter().enumerate() {
        let mut len = (c.a_b - p_b - rot * c.b_p).norm();
        if let Some((k, sr)) = drum_coupling(robot, i) {
            len += sr * q[k];
        }
        v += 0.5 * c.stiffness * (len - rest[i]).powi(2);
    }
    for (j, m) in m_fr.iter().enumerate() {
        v -= m * q[3 + j];
    }
    v
}

/// ∇²V at the equilibrium pose (`p_b`, θ, φ = 0) carrying `tensions` [N].
///
/// ∇²V = Σ k_i ∇e_i ∇e_iᵀ + Σ t_i ∇²l_i + ∇²(−m g·h), with, for d_i = a_i − p − R b_i,
/// ∂d_i/∂q = [−I, −E R b_i, 0], ∇²l_i = J_dᵀ (I − u uᵀ) J_d / l_i + (u_i · R b_i) e_θ e_θᵀ and
/// ∂²(−m g·R h)/∂θ² = m g·(R h). Units mix m and rad, as q does.
pub fn hessian(robot: &Robot, p_b: &Vector2<f64>, theta: f64, tensions: &[f64]) -> DMatrix<f64> {
    let n = dof(robot);
    let rot = rot_bp(theta);
    let mut h = DMatrix::zeros(n, n);
    h[(2, 2)] = robot.mass * robot.g_b.dot(&(rot * robot.h_p));
    for (i, c) in robot.cables.iter().enumerate() {
        let rb = rot * c.b_p;
        let d = c.a_b - p_b - rb;
        let l = d.norm();
        let u = d / l;
        // ∇l_i: ∂l/∂p = −u, ∂l/∂θ = −u·(E R b) = −(R b × u).
        let mut grad = DVector::zeros(n);
        grad[0] = -u.x;
        grad[1] = -u.y;
        grad[2] = -cross(&rb, &u);
        // J_d columns for p_x, p_y, θ.
        let jd = [Vector2::new(-1.0, 0.0), Vector2::new(0.0, -1.0), -perp(&rb)];
        let proj = |v: &Vector2<f64>| v - u * u.dot(v);
        let t = tensions[i];
        for a in 0..3 {
            for b in 0..3 {
                h[(a, b)] += t * jd[a].dot(&proj(&jd[b])) / l;
            }
        }
        h[(2, 2)] += t * u.dot(&rb);
        if let Some((k, sr)) = drum_coupling(robot, i) {
            grad[k] = sr;
        }
        h += c.stiffness * &grad * grad.transpose();
    }
    h
}

/// Smallest eigenvalue of ∇²V and whether the equilibrium is stable (∇²V positive definite,
/// the smallest eigenvalue above 1e-9 times the largest in magnitude).
pub fn classify(robot: &Robot, p_b: &Vector2<f64>, theta: f64, tensions: &[f64]) -> (f64, bool) {
    let eig = hessian(robot, p_b, theta, tensions).symmetric_eigenvalues();
    let min = eig.min();
    let scale = eig.amax();
    (min, min > 1e-9 * scale)
}
