//! The articulated MP's dynamics linearised at an equilibrium, with the winches locked.
//!
//! **Coordinates** q = (p_x, p_y, θ, φ, ψ): P in frame b [m], the support's orientation, the
//! drum's and the end-effector's rotations relative to the support [rad] (those of the
//! simulation's [`crate::sim::Config`]).
//!
//! **Mass matrix.** With c_k the centre of mass of part k (support, drum, end-effector) in frame
//! p, the drum's and end-effector's on their own axes, the kinetic energy is
//!
//! T = ½ Σ_k m_k |ṗ + θ̇ E R c_k|² + ½ I_s θ̇² + ½ I_d (θ̇ + φ̇)² + ½ I_e (θ̇ + ψ̇)²,
//!
//! so M has m I in the (p, p) block, m E R h in (p, θ) (h the whole MP's centre of mass),
//! Σ m_k |c_k|² + I_s + I_d + I_e in (θ, θ), I_d in (θ, φ) and (φ, φ), I_e in (θ, ψ) and (ψ, ψ).
//!
//! **Stiffness.** The potential is that of [`super::stability`] — cables as springs of their
//! stiffness about the locked winch lengths, gravity, the drum's rotation in the strands'
//! lengths — extended by the gear mesh ½ k_g (ψ − n φ)² and the load, the constant torque τ on
//! the end-effector relative to the support (potential −τ ψ, no stiffness). So K is the
//! stability Hessian in the (p, θ, φ) block plus k_g [[n², −n], [−n, 1]] in the (φ, ψ) block.
//!
//! **Damping.** Rayleigh's dissipation function ½ Σ_i c_i (∇ℓ_i · q̇)² + ½ c_g (ψ̇ − n φ̇)²
//! (each cable's axial damping on the rate of its effective length, the gear mesh's damping on
//! the rate of its error) gives C = Σ c_i ∇ℓ_i ∇ℓ_iᵀ + c_g [[n², −n], [−n, 1]]. The bodies'
//! own damping (the simulation's settling or dynamic body damping) is not in C.

use super::{ContactModel, Mechanism, Robot, perp, rot_bp, stability};
use nalgebra::{SMatrix, Vector2};

/// Number of generalised coordinates of the articulated MP.
pub const DOF: usize = 5;

/// Their names, in order.
pub const COORDINATES: [&str; DOF] = ["px", "py", "theta", "phi", "psi"];

/// A 5 × 5 matrix in q.
pub type Matrix5 = SMatrix<f64, DOF, DOF>;

/// The mass matrix M(θ) of the articulated MP [kg, kg·m, kg·m²].
pub fn mass_matrix(mech: &Mechanism, theta: f64) -> Matrix5 {
    let rot = rot_bp(theta);
    let mut m = Matrix5::zeros();
    let total = mech.total_mass();
    let erh = perp(&(rot * mech.com_p())) * total;
    m[(0, 0)] = total;
    m[(1, 1)] = total;
    m[(0, 2)] = erh.x;
    m[(1, 2)] = erh.y;
    m[(2, 0)] = erh.x;
    m[(2, 1)] = erh.y;
    let (d, e) = (mech.drum.inertia, mech.end_effector.inertia);
    m[(2, 2)] = mech
        .parts()
        .iter()
        .map(|p| p.mass * p.com_p.norm_squared() + p.inertia)
        .sum::<f64>();
    m[(2, 3)] = d;
    m[(3, 2)] = d;
    m[(3, 3)] = d;
    m[(2, 4)] = e;
    m[(4, 2)] = e;
    m[(4, 4)] = e;
    m
}

/// The gear mesh's part of a matrix in q: `g` [[n², −n], [−n, 1]] in the (φ, ψ) block.
fn add_gear(a: &mut Matrix5, mech: &Mechanism, g: f64) {
    let n = mech.gear_ratio;
    a[(3, 3)] += g * n * n;
    a[(3, 4)] -= g * n;
    a[(4, 3)] -= g * n;
    a[(4, 4)] += g;
}

/// The stiffness matrix K at the equilibrium (`p_b`, θ) carrying `tensions` [N] under `contact`
/// (the Hessian of the potential above) [N/m, N, N·m]; `None` where a line of action is
/// undefined or the robot is not one loop's.
pub fn stiffness_matrix(
    robot: &Robot,
    mech: &Mechanism,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta: f64,
    tensions: &[f64],
) -> Option<Matrix5> {
    if robot.loops.len() != 1 {
        return None;
    }
    let h = stability::hessian(robot, contact, p_b, theta, tensions)?;
    let mut k = Matrix5::zeros();
    for a in 0..4 {
        for b in 0..4 {
            k[(a, b)] = h[(a, b)];
        }
    }
    add_gear(&mut k, mech, mech.gear_stiffness);
    Some(k)
}

/// The damping matrix C at (`p_b`, θ) under `contact` (cable and gear damping)
/// [N·s/m, N·s, N·m·s]; `None` where a line of action is undefined or the robot is not one
/// loop's.
pub fn damping_matrix(
    robot: &Robot,
    mech: &Mechanism,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta: f64,
) -> Option<Matrix5> {
    if robot.loops.len() != 1 {
        return None;
    }
    let grads = stability::length_gradients(robot, contact, p_b, theta)?;
    let mut c = Matrix5::zeros();
    for (g, cable) in grads.iter().zip(&robot.cables) {
        for a in 0..4 {
            for b in 0..4 {
                c[(a, b)] += cable.damping * g[a] * g[b];
            }
        }
    }
    add_gear(&mut c, mech, mech.gear_damping);
    Some(c)
}
