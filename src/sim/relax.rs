//! Settling by dynamic relaxation: a fictitious dynamics with the real equilibria.
//!
//! A settled pose is a fixed point of the integrator: every velocity zero, every body's force
//! and moment balanced. Dynamic relaxation (Day 1965; Underwood 1983) reaches it by integrating
//! a fictitious dynamics that has the same fixed point and is chosen for the speed of
//! convergence, not for fidelity. Which parts of the model may change without moving the
//! answer of [`super::Settler::settle`] — P held at p by the winch corrections, θ and the
//! tensions free:
//! - the parts' **rotational inertias** (not their masses, which gravity acts on);
//! - the **stiffness** of every cable and of the gear mesh, if each force element's force at
//!   the switch is kept: a cable's stretch ℓ − L is scaled by k_old / k_new (its winch length
//!   changes), the gear error by the same ratio (the end-effector turns). At P = p the balance
//!   of the forces fixes θ and the tensions whatever the stiffness (it is Approach 1's
//!   problem, which has no stiffness in it); only the drum's φ and the winch lengths that hold
//!   P there depend on it, and the switch back to the physical stiffness recomputes those;
//! - the **time step**, and the force elements' own **damping** (off: the bodies' implicit
//!   damping does the work, with no stability limit of its own).
//!
//! Why it matters: Table 1's robot has stiff modes (the gear mesh at 155 Hz, the cables at
//! 12–25 Hz) that set a 1 ms step, and a slow one — the MP swinging under gravity on
//! cables of constant length, ~1 Hz — that sets how long a settling takes. The relaxation
//! softens the cables and the gear until the MP's translation on them is
//! ω_T = √([`SOFTENING`] · |g| / ℓ̄) (ℓ̄ the pose's mean cable length: [`SOFTENING`] times
//! the stiffness of a pendulum of that length), raises the rotational inertias until no
//! rotational mode is faster than ω_T, and steps at ω_T·dt = [`STEP`]: the slow swing is
//! gravity's and hardly changes, the fast modes come down to a few times its frequency, and a
//! settling takes some hundred steps instead of thousands.
//!
//! [`super::Settler::settle_commanded`] holds the winches at given lengths, where the stiffness
//! does change the equilibrium (the stretches do): it relaxes with the inertias and the time
//! step only ([`Relaxation::new`] with a stiffness scale of 1).
//!
//! Either way the settled state is then confirmed with the physical model: every velocity set
//! to zero, the physical stiffnesses, inertias, damping and time step put back (forces kept,
//! as above), and stepped until the kinetic energy and the residual wrench are below the
//! scene's thresholds — the same test as without the relaxation; an equilibrium passes it at
//! the first step.

use crate::model::{Mechanism, Robot};

/// ω_T · dt of the relaxation's step: the semi-implicit Euler step is stable below 2 for an
/// undamped mode; 1 leaves room for the modes the estimates of [`Relaxation::new`] do not bound
/// exactly (the rotational ones coupled to the translation).
pub const STEP: f64 = 1.0;

/// The softened cables' total stiffness in units of m|g|/ℓ̄, the stiffness of a pendulum of the
/// mean cable length: 200 measured best of 50–400 on Table 1's 14 via-point cases (softer
/// cables settle in fewer steps but need more winch corrections).
pub const SOFTENING: f64 = 200.0;

/// The fictitious inertias, stiffness scale and time step of a settling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relaxation {
    /// Rotational inertias of support, drum and end-effector about their centres of mass
    /// [kg·m²], each at least the physical one.
    pub inertias: [f64; 3],
    /// Time step [s], at least the scene's.
    pub timestep: f64,
    /// Factor on every cable's stiffness and on the gear mesh's, in (0, 1] (1: the physical
    /// ones).
    pub stiffness_scale: f64,
}

impl Relaxation {
    /// The relaxation for `robot` and `mechanism` (one loop) with every stiffness scaled by
    /// `stiffness_scale`: inertias raised until each rotational mode estimate is at most ω_T =
    /// √(Σ k_i / m) of the scaled cables, and dt = [`STEP`] / ω_T, never shorter than
    /// `scene_dt`.
    ///
    /// The estimates (winches locked, element damping off, scaled stiffnesses):
    /// - the drum and the end-effector with the support held: M = diag(I_d, I_e), K = [[k_s r² +
    ///   n² k_g, −n k_g], [−n k_g, k_g]] (k_s the strands' stiffness, k_g the gear's); the
    ///   larger eigenvalue of M⁻¹K is below its trace (k_s r² + n² k_g)/I_d + k_g/I_e, each
    ///   term kept at most ω_T²/2;
    /// - the MP turning about its centre of mass h on the cables: Σ k_i |b_i − h|² / I_h, with
    ///   I_h the whole MP's inertia about h, kept at most ω_T² by the support's inertia.
    pub fn new(robot: &Robot, mech: &Mechanism, scene_dt: f64, stiffness_scale: f64) -> Self {
        let s = stiffness_scale;
        let k_all: f64 = robot.cables.iter().map(|c| s * c.stiffness).sum();
        let omega2 = k_all / mech.total_mass();
        let lp = &robot.loops[0];
        let k_s: f64 = lp
            .strands
            .iter()
            .map(|&i| s * robot.cables[i].stiffness)
            .sum();
        let n = mech.gear_ratio;
        let k_g = s * mech.gear_stiffness;
        let drum = mech
            .drum
            .inertia
            .max(2.0 * (k_s * lp.radius * lp.radius + n * n * k_g) / omega2);
        let end_effector = mech.end_effector.inertia.max(2.0 * k_g / omega2);
        let h = mech.com_p();
        let k_rot: f64 = robot
            .cables
            .iter()
            .map(|c| s * c.stiffness * (c.b_p - h).norm_squared())
            .sum();
        // I_h without the support's own inertia, which is then raised to make up the rest.
        let others: f64 = mech
            .parts()
            .iter()
            .map(|p| p.mass * (p.com_p - h).norm_squared())
            .sum::<f64>()
            + drum
            + end_effector;
        let support = mech.support.inertia.max(k_rot / omega2 - others);
        Self {
            inertias: [support, drum, end_effector],
            timestep: (STEP / omega2.sqrt()).max(scene_dt),
            stiffness_scale,
        }
    }

    /// The softened relaxation for a pose whose cables have the effective lengths `lengths`
    /// [m]: Σ s k_i = [`SOFTENING`] · m |g| / ℓ̄, s at most 1 (never stiffer than the physical
    /// cables) and at least 1e-3 (a robot without gravity is not softened to nothing).
    pub fn softened(robot: &Robot, mech: &Mechanism, scene_dt: f64, lengths: &[f64]) -> Self {
        let mean = lengths.iter().sum::<f64>() / lengths.len().max(1) as f64;
        let k_all: f64 = robot.cables.iter().map(|c| c.stiffness).sum();
        let weight = mech.total_mass() * robot.g_b.norm();
        let s = SOFTENING * weight / (mean * k_all);
        let s = if s.is_finite() {
            s.clamp(1e-3, 1.0)
        } else {
            1.0
        };
        Self::new(robot, mech, scene_dt, s)
    }
}
