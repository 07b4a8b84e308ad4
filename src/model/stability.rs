//! Stability of an equilibrium: the Hessian of the potential energy.
//!
//! **Model.** Generalised coordinates q = (p_x, p_y, θ, φ_1 … φ_L): the MP pose in frame b and
//! the rotation φ_j of each loop's drum relative to the support (counter-clockwise positive).
//! Each cable is a linear spring of stiffness k_i whose unstretched length L_i the winch holds
//! fixed. Its effective length ℓ_i is, for a plain cable, l_i(p, θ) = |A_i − B_i|; for a loop
//! strand under `fixed`, l_i + σ_i r_j φ_j with σ = +1 for the first strand and −1 for the
//! second (see [`crate::model::CableLoop`]); for a strand on the drum (`wrap`), the free tangent
//! segment plus the wrapped arc, s_i − σ_i r Δγ_i + σ_i r φ_j (see [`crate::model::anchor`]).
//! The drum turns freely against the constant load moment m_fr,j (Eq. 9). The potential is
//!
//! V(q) = Σ_i ½ k_i (ℓ_i − L_i)² − m g·(p + R h) − Σ_j m_fr,j φ_j,
//!
//! and ∇V = 0 is exactly Eq. (11) of the same contact model with t_i = k_i (ℓ_i − L_i). An
//! equilibrium is **stable** when the Hessian ∇²V is positive definite. Cables are modelled as
//! bilateral springs here; an equilibrium that needs a negative tension is reported slack
//! separately.

use super::{ContactModel, Robot, perp, rot_bp};
use nalgebra::allocator::Allocator;
use nalgebra::{
    DMatrix, DVector, DefaultAllocator, Dim, Dyn, OMatrix, OVector, U3, U4, U5, Vector2,
};

/// Number of generalised coordinates: 3 for the MP plus one per loop drum.
pub fn dof(robot: &Robot) -> usize {
    3 + robot.loops.len()
}

/// σ_i r_j: the rate of change of cable i's effective length with its drum's rotation, and the
/// index of that drum's coordinate in q (the same under both contact models).
fn drum_coupling(robot: &Robot, i: usize) -> Option<(usize, f64)> {
    robot.loop_of(i).map(|(j, side)| {
        let r = robot.loops[j].radius;
        (3 + j, if side == 0 { r } else { -r })
    })
}

/// Potential energy V(q) of the model above under `contact` [J], for given unstretched lengths
/// and load moments; `None` where a cable's length is undefined (a strand with no tangent
/// line). Used to check [`hessian`] by finite differences.
pub fn potential(
    robot: &Robot,
    contact: ContactModel,
    q: &DVector<f64>,
    rest: &[f64],
    m_fr: &[f64],
) -> Option<f64> {
    let p_b = Vector2::new(q[0], q[1]);
    let rot = rot_bp(q[2]);
    let mut v = -robot.mass * robot.g_b.dot(&(p_b + rot * robot.h_p));
    for (i, c) in robot.cables.iter().enumerate() {
        let drum = drum_coupling(robot, i);
        let phi = drum.map_or(0.0, |(k, _)| q[k]);
        let anchor = robot.anchor(contact, i);
        let mut len = anchor.effective_length(&c.a_b, c.pulley.as_ref(), &p_b, q[2], phi)?;
        if let (super::Anchor::Point { .. }, Some((k, sr))) = (anchor, drum) {
            len += sr * q[k];
        }
        v += 0.5 * c.stiffness * (len - rest[i]).powi(2);
    }
    for (j, m) in m_fr.iter().enumerate() {
        v -= m * q[3 + j];
    }
    Some(v)
}

/// ∇²V at the equilibrium pose (`p_b`, θ, φ = 0) carrying `tensions` [N], under `contact`;
/// `None` where a line of action is undefined.
///
/// For each cable with line of action (pivot ρ = R b or R c, direction u, free length l, unit
/// moment about P m = ρ × u + couple; see [`crate::model::anchor`]): ∂ℓ/∂p = −u,
/// ∂ℓ/∂θ = −m, ∂ℓ/∂φ = σ r for a strand, and ∇²ℓ = J_dᵀ (I − u uᵀ) J_d / l + (u · ρ) e_θ e_θᵀ with
/// J_d = [−I, −E ρ, 0]. Then ∇²V = Σ k_i ∇ℓ_i ∇ℓ_iᵀ + Σ t_i ∇²ℓ_i + m g·(R h) e_θ e_θᵀ. Units mix m
/// and rad, as q does.
pub fn hessian(
    robot: &Robot,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta: f64,
    tensions: &[f64],
) -> Option<DMatrix<f64>> {
    hessian_in(robot, contact, p_b, theta, tensions, Dyn(dof(robot)))
}

/// [`hessian`] in a matrix of dimension `n` (= [`dof`]): fixed-size for the common robots, so
/// the stability test of every equilibrium allocates nothing.
fn hessian_in<D: Dim>(
    robot: &Robot,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta: f64,
    tensions: &[f64],
    n: D,
) -> Option<OMatrix<f64, D, D>>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    let rot = rot_bp(theta);
    let mut h = OMatrix::<f64, D, D>::zeros_generic(n, n);
    h[(2, 2)] = robot.mass * robot.g_b.dot(&(rot * robot.h_p));
    for (i, c) in robot.cables.iter().enumerate() {
        let line = robot
            .anchor(contact, i)
            .line(&c.a_b, c.pulley.as_ref(), p_b, &rot)?;
        let (u, rho, l) = (line.u_b, line.pivot_b, line.free_length);
        let grad = gradient(robot, i, &line, n);
        // J_d columns for p_x, p_y, θ.
        let jd = [
            Vector2::new(-1.0, 0.0),
            Vector2::new(0.0, -1.0),
            -perp(&rho),
        ];
        let proj = |v: &Vector2<f64>| v - u * u.dot(v);
        let t = tensions[i];
        for a in 0..3 {
            for b in 0..3 {
                h[(a, b)] += t * jd[a].dot(&proj(&jd[b])) / l;
            }
        }
        h[(2, 2)] += t * u.dot(&rho);
        h.ger(c.stiffness, &grad, &grad, 1.0);
    }
    Some(h)
}

/// ∇ℓ_i in q (dimension `n`) for cable `i` with line of action `line`: ∂ℓ/∂p = −u,
/// ∂ℓ/∂θ = −m, ∂ℓ/∂φ = σ r for a strand.
fn gradient<D: Dim>(robot: &Robot, i: usize, line: &super::LineOfAction, n: D) -> OVector<f64, D>
where
    DefaultAllocator: Allocator<D>,
{
    let mut grad = OVector::<f64, D>::zeros_generic(n, nalgebra::Const::<1>);
    grad[0] = -line.u_b.x;
    grad[1] = -line.u_b.y;
    grad[2] = -line.arm();
    if let Some((k, sr)) = drum_coupling(robot, i) {
        grad[k] = sr;
    }
    grad
}

/// ∇ℓ_i of every cable at (`p_b`, θ) under `contact`, in q = (p_x, p_y, θ, φ_1 … φ_L): the rates
/// at which the cables' effective lengths change with the coordinates (what a cable's axial
/// damping acts on). `None` where a line of action is undefined.
pub fn length_gradients(
    robot: &Robot,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta: f64,
) -> Option<Vec<DVector<f64>>> {
    let rot = rot_bp(theta);
    let n = Dyn(dof(robot));
    robot
        .cables
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let line = robot
                .anchor(contact, i)
                .line(&c.a_b, c.pulley.as_ref(), p_b, &rot)?;
            Some(gradient(robot, i, &line, n))
        })
        .collect()
}

/// Smallest and largest-magnitude eigenvalue of the Hessian.
fn extremes<D>(h: OMatrix<f64, D, D>) -> (f64, f64)
where
    D: nalgebra::DimSub<nalgebra::U1>,
    DefaultAllocator:
        Allocator<D, D> + Allocator<D> + Allocator<nalgebra::DimDiff<D, nalgebra::U1>>,
{
    let eig = h.symmetric_eigenvalues();
    (eig.min(), eig.amax())
}

/// Smallest eigenvalue of ∇²V and whether the equilibrium is stable (∇²V positive definite,
/// the smallest eigenvalue above 1e-9 times the largest in magnitude); `None` where the
/// Hessian is undefined.
pub fn classify(
    robot: &Robot,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta: f64,
    tensions: &[f64],
) -> Option<(f64, bool)> {
    let (min, scale) = match dof(robot) {
        3 => extremes(hessian_in(robot, contact, p_b, theta, tensions, U3)?),
        4 => extremes(hessian_in(robot, contact, p_b, theta, tensions, U4)?),
        5 => extremes(hessian_in(robot, contact, p_b, theta, tensions, U5)?),
        n => extremes(hessian_in(robot, contact, p_b, theta, tensions, Dyn(n))?),
    };
    Some((min, min > 1e-9 * scale))
}
