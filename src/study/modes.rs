//! The MP's natural frequencies at a pose, and the simulation ringing in one of its modes.
//!
//! **Modes** ([`modes_at`]): at the physical equilibrium of a statics model (the taut, stable
//! one on the branch from θn, as `solve` chooses it), with the winches locked, the linearised
//! articulated MP of [`crate::model::dynamics`] and its modes ([`crate::solvers::modes`]).
//!
//! **Free vibration** ([`ring_down`]): the simulation settles the pose on its own, then is
//! released from that settled state displaced along one mode's shape, with the bodies' damping
//! off (and, if asked, the cables' and the gear's too), at a time step that resolves the mode.
//! The modal coordinate η(t) = vᵀ M (q − q_rest) is recorded at every step; its zero crossings
//! give the simulation's own frequency ([`measured_frequency`]). The simulation is given the
//! mode shape as an initial condition only: what it does next is rapier's integration of the
//! bodies, joints and force elements, an independent code from the eigenproblem.

use super::pose::{Models, PoseAnswer, solve_query};
use crate::model::dynamics::{self, DOF, Matrix5};
use crate::model::{ContactModel, Mechanism, Robot};
use crate::scene::Scene;
use crate::sim::{Config, Energy, Settler, SimError, SimWorld};
use crate::solvers::ArchitectureError;
use crate::solvers::modes::{Modes, modes};
use nalgebra::{SVector, Vector2};

/// Why there are no modes to compute or release.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModesError {
    #[error(
        "the scene has no [mechanism] section: the natural frequencies need the masses and \
         inertias of support, drum and end-effector (see the README's scene schema)"
    )]
    NoMechanism,
    #[error("{0}")]
    Architecture(#[from] ArchitectureError),
    #[error(
        "no taut, stable equilibrium at P = ({x}, {y}), δt = {delta_t} N: the MP has no modes \
         there"
    )]
    NoEquilibrium { x: f64, y: f64, delta_t: f64 },
    #[error("--release-from: the MP has {DOF} modes, numbered 1 to {DOF}; got {0}")]
    NoSuchMode(usize),
    /// The simulation of a ring-down could not run or settle.
    #[error(transparent)]
    Sim(#[from] SimError),
}

impl ModesError {
    /// Whether the error is the user's to fix (exit status 2): all but a simulation that
    /// failed on the way.
    pub fn is_bad_input(&self) -> bool {
        match self {
            Self::Sim(e) => e.is_bad_input(),
            _ => true,
        }
    }
}

/// The modes at one pose and δt.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeAnswer {
    /// The statics model of the equilibrium.
    pub contact: ContactModel,
    /// The loaded pose (its equilibria, the physical one, the slack cables).
    pub pose: PoseAnswer,
    /// The equilibrium the modes are at: P, θ, the drum at its reference (φ = 0) and the
    /// end-effector at the gear's static deflection under the load.
    pub config: Option<Config>,
    /// The mass matrix there.
    pub mass: Option<Matrix5>,
    pub modes: Option<Modes>,
}

/// The modes of the MP with P at `p_b` and loop tension difference `delta_t` [N], at the
/// physical equilibrium of the statics model `contact`. `modes` is `None` where that
/// equilibrium does not exist (the pose is slack).
pub fn modes_at(
    robot: &Robot,
    mech: &Mechanism,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    delta_t: f64,
) -> Result<ModeAnswer, ModesError> {
    let query = solve_query(robot, Models::approach1(contact), p_b, delta_t)?;
    let pose = query.loaded;
    let mut answer = ModeAnswer {
        contact,
        config: None,
        mass: None,
        modes: None,
        pose,
    };
    let Some(e) = answer.pose.equilibrium() else {
        return Ok(answer);
    };
    let (theta, tensions) = (e.theta, e.tensions.clone());
    let m = dynamics::mass_matrix(mech, theta);
    let k = dynamics::stiffness_matrix(robot, mech, contact, p_b, theta, &tensions);
    let c = dynamics::damping_matrix(robot, mech, contact, p_b, theta);
    // The load torque on the end-effector τ = m_fr / n, m_fr = −r δt (Eq. 9), deflects the
    // gear by τ / k_g.
    let tau = -robot.loops[0].radius * delta_t / mech.gear_ratio;
    answer.config = Some(Config {
        p_b: *p_b,
        theta,
        phi: 0.0,
        psi: tau / mech.gear_stiffness,
    });
    answer.mass = Some(m);
    answer.modes = k.zip(c).and_then(|(k, c)| modes(&m, &k, &c));
    Ok(answer)
}

/// How to release the MP from a mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Release {
    /// Mode number, 0 for the lowest frequency.
    pub mode: usize,
    /// Displacement along the mode, its largest component [m or rad].
    pub amplitude: f64,
    /// Simulated time [s]; default 20 periods of the mode.
    pub duration: Option<f64>,
    /// Keep the cables' and the gear's damping (a ring-down) rather than none (free
    /// vibration). The bodies' own damping is always off.
    pub damping: bool,
    /// Time step [s]; default the scene's, or shorter so that ω·dt ≤ 0.15 for the mode (the
    /// integrator's own frequency error, about (ω·dt)²/24, then stays below 0.1 %).
    pub timestep: Option<f64>,
    /// Keep every `every`-th configuration (η is kept at every step).
    pub every: usize,
}

/// One kept instant of a release.
#[derive(Debug, Clone, PartialEq)]
pub struct RingSample {
    /// Time since the release [s].
    pub time: f64,
    pub config: Config,
    /// The modal coordinate of the released mode [√kg·m].
    pub eta: f64,
    pub energy: Energy,
    /// Tensions [N].
    pub tensions: Vec<f64>,
    /// Where each cable pulls (B_i or the tangent point), frame b [m].
    pub pull_points_b: Vec<Vector2<f64>>,
}

/// The MP released from a mode in the simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct RingDown {
    /// The linearised modes at the pose (analytic).
    pub answer: ModeAnswer,
    pub mode: usize,
    /// The time step of the release [s].
    pub timestep: f64,
    /// The simulation's own settled state before the release.
    pub rest: Config,
    /// η at every step, from the release.
    pub eta: Vec<f64>,
    /// Every `every`-th instant.
    pub samples: Vec<RingSample>,
}

impl RingDown {
    /// The linearised frequency of the released mode [Hz].
    pub fn linearised_hz(&self) -> f64 {
        self.answer
            .modes
            .as_ref()
            .map_or(f64::NAN, |m| m.frequencies_hz()[self.mode])
    }

    /// The simulation's frequency of the released mode, from the zero crossings of η [Hz].
    pub fn measured_hz(&self) -> Option<f64> {
        let times: Vec<f64> = (0..self.eta.len())
            .map(|k| k as f64 * self.timestep)
            .collect();
        measured_frequency(&times, &self.eta)
    }
}

fn to_vector(c: &Config) -> SVector<f64, DOF> {
    SVector::<f64, DOF>::from([c.p_b.x, c.p_b.y, c.theta, c.phi, c.psi])
}

fn to_config(q: &SVector<f64, DOF>) -> Config {
    Config {
        p_b: Vector2::new(q[0], q[1]),
        theta: q[2],
        phi: q[3],
        psi: q[4],
    }
}

/// Settles the pose (`p_b`, `delta_t`) in the simulation under `contact` and releases it from a
/// mode (see [`Release`]). `progress` is called once per kept instant.
pub fn ring_down(
    scene: &Scene,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    delta_t: f64,
    release: &Release,
    progress: crate::Progress,
) -> Result<RingDown, ModesError> {
    let mech = scene.mechanism.as_ref().ok_or(ModesError::NoMechanism)?;
    if release.mode >= DOF {
        return Err(ModesError::NoSuchMode(release.mode + 1));
    }
    let answer = modes_at(&scene.robot, mech, contact, p_b, delta_t)?;
    let (Some(modes), Some(m)) = (answer.modes.clone(), answer.mass) else {
        return Err(ModesError::NoEquilibrium {
            x: p_b.x,
            y: p_b.y,
            delta_t,
        });
    };
    let omega = modes.omega[release.mode];
    let scene_dt = scene.simulation.timestep.get();
    let dt = release.timestep.unwrap_or(scene_dt.min(0.15 / omega));
    let mut settler = Settler::new(&scene.robot, mech, &scene.simulation, contact)?;
    let settled = settler.settle(p_b, delta_t)?;
    if !settled.ok() {
        return Err(SimError::Unsettled {
            what: format!("the pose P = ({}, {}) at δt = {delta_t} N", p_b.x, p_b.y),
            slack: settled.slack,
        }
        .into());
    }
    let mut world: SimWorld = settler.into_world();
    world.set_body_damping(0.0);
    world.set_element_damping(release.damping);
    world.set_timestep(dt)?;
    let rest = settled.config;
    let q_rest = to_vector(&rest);
    let shape = SVector::<f64, DOF>::from(modes.shape_unit(release.mode));
    world.place(&to_config(&(q_rest + shape * release.amplitude)));
    let duration = release
        .duration
        .unwrap_or(20.0 * std::f64::consts::TAU / omega);
    let steps = (duration / dt).round() as usize;
    let every = release.every.max(1);
    let mut eta = Vec::with_capacity(steps + 1);
    let mut samples = Vec::with_capacity(steps / every + 1);
    for k in 0..=steps {
        let state = world.state();
        let dq = to_vector(&state.config) - q_rest;
        eta.push(modes.coordinate(&m, release.mode, &dq));
        if k % every == 0 {
            let report = world.evaluate(&state);
            samples.push(RingSample {
                time: k as f64 * dt,
                config: state.config,
                eta: *eta.last().unwrap_or(&0.0),
                energy: world.energy(),
                tensions: report.tensions(),
                pull_points_b: report.pulls.iter().map(|p| p.geometry.point_b).collect(),
            });
            progress.tick();
            progress.go_on().map_err(SimError::from)?;
        }
        if k < steps {
            world.step()?;
        }
    }
    Ok(RingDown {
        answer,
        mode: release.mode,
        timestep: dt,
        rest,
        eta,
        samples,
    })
}

/// The frequency of a signal oscillating about its mean, from its zero crossings (linearly
/// interpolated between samples): (crossings − 1) half periods between the first and the last
/// [Hz]. `None` with fewer than three crossings.
pub fn measured_frequency(times: &[f64], signal: &[f64]) -> Option<f64> {
    let n = signal.len().min(times.len());
    if n < 2 {
        return None;
    }
    let mean = signal[..n].iter().sum::<f64>() / n as f64;
    let mut crossings = Vec::new();
    for k in 1..n {
        let (a, b) = (signal[k - 1] - mean, signal[k] - mean);
        if a == 0.0 || a * b < 0.0 {
            let f = if a == 0.0 { 0.0 } else { a / (a - b) };
            crossings.push(times[k - 1] + f * (times[k] - times[k - 1]));
        }
    }
    if crossings.len() < 3 {
        return None;
    }
    let span = crossings[crossings.len() - 1] - crossings[0];
    Some((crossings.len() - 1) as f64 / (2.0 * span))
}

#[cfg(test)]
mod tests {
    use super::measured_frequency;

    #[test]
    fn the_frequency_of_a_sampled_sine() {
        let (f, dt) = (3.7, 1e-3);
        let times: Vec<f64> = (0..5000).map(|k| k as f64 * dt).collect();
        let signal: Vec<f64> = times
            .iter()
            .map(|t| 0.2 + (std::f64::consts::TAU * f * t + 0.3).sin())
            .collect();
        let measured = measured_frequency(&times, &signal).unwrap();
        assert!((measured / f - 1.0).abs() < 1e-4, "{measured}");
        assert!(measured_frequency(&times[..10], &signal[..10]).is_none());
    }
}
