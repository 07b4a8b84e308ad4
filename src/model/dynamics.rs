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

/// The spatial MP linearised at an equilibrium: M, K and C over its coordinates, with the
/// winches locked.
///
/// **Coordinates** q = (p_x, p_y, p_z, ω_x, ω_y, ω_z, φ_1 … φ_L, ψ_1 … ψ_L): P in frame b [m], the
/// support's small rotation ω with ^bR_p = exp([ω]×) R_0 (frame b, about the equilibrium's R_0:
/// the coordinates of [`super::spatial`]'s potential), each drum's and end-effector's rotation
/// about its axis relative to the support [rad] (the simulation's `φ_j`, `ψ_j`).
///
/// **Mass matrix.** Part k (the support; per loop its drum and end-effector, each with its
/// centre of mass on its own axis) moves with the twist v_k = ṗ + ω̇ × R c_k, Ω_k = ω̇ (+ φ̇_j R
/// k_d,j for drum j, + ψ̇_j R k_e,j for end-effector j), so T = ½ Σ_k (m_k |v_k|² + Ω_kᵀ R I_k Rᵀ
/// Ω_k) and M = Σ_k J_kᵀ diag(m_k 1, R I_k Rᵀ) J_k with J_k the 6 × n Jacobian of that twist.
/// In the plane (every axis along z) it is [`mass_matrix`] with the out-of-plane rows added.
///
/// **Stiffness** the Hessian of [`super::spatial::SpatialRobot::hessian`] in the (p, ω, φ)
/// block and each gear mesh ½ k_g,j (ψ_j − n_j φ_j)² in its (φ_j, ψ_j) block; the loads are
/// constant torques (no stiffness). **Damping** C = Σ c_i ∇ℓ_i ∇ℓ_iᵀ + each gear's c_g,j in the
/// same pattern, as in the plane.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearised {
    /// Each coordinate's name, in order (`px` … `wz`, `<loop>_phi` …, `<loop>_psi` …).
    pub coordinates: Vec<String>,
    /// M [kg, kg·m, kg·m²].
    pub mass: nalgebra::DMatrix<f64>,
    /// K [N/m, N, N·m].
    pub stiffness: nalgebra::DMatrix<f64>,
    /// C [N·s/m, N·s, N·m·s].
    pub damping: nalgebra::DMatrix<f64>,
}

/// The names of [`Linearised`]'s coordinates for `robot`: `px` … `wz`, `<loop>_phi` …,
/// `<loop>_psi` ….
pub fn spatial_coordinates(robot: &super::spatial::SpatialRobot) -> Vec<String> {
    let mut names: Vec<String> = ["px", "py", "pz", "wx", "wy", "wz"]
        .map(String::from)
        .to_vec();
    names.extend(robot.loops.iter().map(|l| format!("{}_phi", l.name)));
    names.extend(robot.loops.iter().map(|l| format!("{}_psi", l.name)));
    names
}

/// The spatial MP of `robot` with `mech`, under `contact`, linearised at the equilibrium
/// (`p_b`, `rot_bp`) that carries `tensions` [N] (see [`Linearised`]); `None` where a line of
/// action is undefined.
pub fn linearise(
    robot: &super::spatial::SpatialRobot,
    mech: &super::spatial::SpatialMechanism,
    contact: ContactModel,
    p_b: &nalgebra::Vector3<f64>,
    rot_bp: &nalgebra::Rotation3<f64>,
    tensions: &[f64],
) -> Option<Linearised> {
    use nalgebra::{DMatrix, Matrix3, Vector3};
    let loops = robot.loops.len();
    let n = 6 + 2 * loops;
    let (phi, psi) = (|j: usize| 6 + j, |j: usize| 6 + loops + j);
    let coordinates = spatial_coordinates(robot);
    // M: each part's twist Jacobian J (rows v, Ω) and its mass and inertia in frame b.
    let mut mass = DMatrix::zeros(n, n);
    let mut add_part = |part: &super::spatial::SpatialPart, spin: Option<(usize, Vector3<f64>)>| {
        let mut j = DMatrix::zeros(6, n);
        let arm = rot_bp * part.com_p;
        j.view_mut((0, 0), (3, 3)).copy_from(&Matrix3::identity());
        j.view_mut((0, 3), (3, 3)).copy_from(&(-arm.cross_matrix()));
        j.view_mut((3, 3), (3, 3)).copy_from(&Matrix3::identity());
        if let Some((col, axis_b)) = spin {
            j.view_mut((3, col), (3, 1)).copy_from(&axis_b);
        }
        let mut body = DMatrix::zeros(6, 6);
        body.view_mut((0, 0), (3, 3))
            .copy_from(&(Matrix3::identity() * part.mass));
        body.view_mut((3, 3), (3, 3))
            .copy_from(&(rot_bp.matrix() * part.inertia_p * rot_bp.matrix().transpose()));
        mass += j.transpose() * body * j;
    };
    add_part(&mech.support, None);
    for (j, (lp, parts)) in robot.loops.iter().zip(&mech.loops).enumerate() {
        add_part(&parts.drum, Some((phi(j), rot_bp * lp.axis_p.into_inner())));
        add_part(
            &parts.end_effector,
            Some((psi(j), rot_bp * parts.ee_axis_p.into_inner())),
        );
    }
    let mass = (&mass + mass.transpose()) * 0.5;
    // K and C: the statics' Hessian and the cables' length gradients in (p, ω, φ), the gears.
    let h = robot.hessian(contact, p_b, rot_bp, tensions)?;
    let grads = robot.length_gradients(contact, p_b, rot_bp)?;
    let mut stiffness = DMatrix::zeros(n, n);
    let mut damping = DMatrix::zeros(n, n);
    stiffness
        .view_mut((0, 0), (6 + loops, 6 + loops))
        .copy_from(&h);
    for (g, cable) in grads.iter().zip(&robot.cables) {
        let g = g.clone().resize_vertically(n, 0.0);
        damping += &g * g.transpose() * cable.damping;
    }
    for (j, parts) in mech.loops.iter().enumerate() {
        let n_g = parts.gear_ratio;
        for (a, g) in [
            (&mut stiffness, parts.gear_stiffness),
            (&mut damping, parts.gear_damping),
        ] {
            a[(phi(j), phi(j))] += g * n_g * n_g;
            a[(phi(j), psi(j))] -= g * n_g;
            a[(psi(j), phi(j))] -= g * n_g;
            a[(psi(j), psi(j))] += g;
        }
    }
    Some(Linearised {
        coordinates,
        mass,
        stiffness,
        damping,
    })
}
