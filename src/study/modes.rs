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

use super::dynamic::Simulated;
use super::pose::{Models, PoseAnswer, solve_query};
use super::spatial::{SpatialAnswer, solve_loaded};
use crate::model::dynamics::{self, COORDINATES, DOF};
use crate::model::spatial::{SpatialMechanism, SpatialRobot};
use crate::model::{ContactModel, Loads, Mechanism, Robot};
use crate::sim::dynamic::Drive;
use crate::sim::{Config, Energy, SimError, SimWorld};
use crate::sim3d::{Config3, SpatialWorld};
use crate::solvers::ArchitectureError;
use crate::solvers::modes::{Modes, modes};
use crate::solvers::spatial::rotation_vector;
use nalgebra::{DMatrix, DVector, Rotation3, SVector, Vector2, Vector3};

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
    /// `at` is P written as the scene's dimension has it, "(x, y)" or "(x, y, z)".
    #[error("no taut, stable equilibrium at P = {at}, δt = {delta_t} N: the MP has no modes there")]
    /// `delta_t` as the dimension writes it: `20`, or `10,0` (one per loop).
    NoEquilibrium { at: String, delta_t: String },
    #[error("--release-from: the MP has {count} modes, numbered 1 to {count}; got {asked}")]
    NoSuchMode { asked: usize, count: usize },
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

/// The modes at one pose and δt, planar (`P` = [`PoseAnswer`], `C` = [`Config`]) or spatial
/// (`P` = [`SpatialAnswer`], `C` = [`Config3`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ModeAnswer<P = PoseAnswer, C = Config> {
    /// The statics model of the equilibrium.
    pub contact: ContactModel,
    /// The loaded pose (its equilibria, the physical one, the slack cables).
    pub pose: P,
    /// The equilibrium the modes are at: P and the support's orientation, the drums at their
    /// reference (φ = 0) and each end-effector at its gear's static deflection under the load.
    pub config: Option<C>,
    /// The coordinates of the mass matrix and of the mode shapes, in order.
    pub coordinates: Vec<String>,
    /// The mass matrix there.
    pub mass: Option<DMatrix<f64>>,
    pub modes: Option<Modes>,
}

/// The gear's static deflection ψ = τ / k_g under the load torque on the end-effector
/// τ = m_fr / n, m_fr = −r δt (Eq. 9).
fn gear_deflection(radius: f64, delta_t: f64, ratio: f64, stiffness: f64) -> f64 {
    -radius * delta_t / ratio / stiffness
}

/// The modes of the planar MP with P at `p_b` and loop tension difference `delta_t` [N], at
/// the physical equilibrium of the statics model `contact`. `modes` is `None` where that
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
        coordinates: COORDINATES.map(String::from).to_vec(),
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
    let psi = gear_deflection(
        robot.loops[0].radius,
        delta_t,
        mech.gear_ratio,
        mech.gear_stiffness,
    );
    answer.config = Some(Config {
        p_b: *p_b,
        theta,
        phi: 0.0,
        psi,
    });
    answer.mass = Some(DMatrix::from_column_slice(DOF, DOF, m.as_slice()));
    answer.modes = k.zip(c).and_then(|(k, c)| modes(&m, &k, &c));
    Ok(answer)
}

/// The modes of the spatial MP with P at `p_b` and the loops' tension differences `loads`
/// [N], at the physical equilibrium of `contact` (the one `solve` reports), over the
/// coordinates of [`dynamics::Linearised`]: 6 + 2 per loop.
pub fn modes_at_spatial(
    robot: &SpatialRobot,
    mech: &SpatialMechanism,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    loads: &Loads,
) -> ModeAnswer<SpatialAnswer, Config3> {
    // One load asked, one answer back.
    let pose = solve_loaded(robot, contact, p_b, std::slice::from_ref(loads)).remove(0);
    let mut answer = ModeAnswer {
        contact,
        pose,
        config: None,
        coordinates: dynamics::spatial_coordinates(robot),
        mass: None,
        modes: None,
    };
    let Some(e) = answer.pose.physical() else {
        return answer;
    };
    let psi = robot
        .loops
        .iter()
        .zip(&mech.loops)
        .enumerate()
        .map(|(j, (lp, parts))| {
            gear_deflection(
                lp.radius,
                loads.of(j),
                parts.gear_ratio,
                parts.gear_stiffness,
            )
        })
        .collect();
    let config = Config3 {
        p_b: *p_b,
        rot_bp: e.rot_bp,
        phi: vec![0.0; robot.loops.len()],
        psi,
    };
    if let Some(l) = dynamics::linearise(robot, mech, contact, p_b, &e.rot_bp, &e.tensions) {
        answer.modes = modes(&l.mass, &l.stiffness, &l.damping);
        answer.mass = Some(l.mass);
    }
    answer.config = Some(config);
    answer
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

/// One kept instant of a release (`V` the dimension's vector).
#[derive(Debug, Clone, PartialEq)]
pub struct RingSample<C = Config, V = Vector2<f64>> {
    /// Time since the release [s].
    pub time: f64,
    pub config: C,
    /// The modal coordinate of the released mode [√kg·m].
    pub eta: f64,
    pub energy: Energy,
    /// Tensions [N].
    pub tensions: Vec<f64>,
    /// Where each cable pulls (B_i or the tangent point), frame b [m].
    pub pull_points_b: Vec<V>,
}

/// The MP released from a mode in the simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct RingDown<P = PoseAnswer, C = Config, V = Vector2<f64>> {
    /// The linearised modes at the pose (analytic).
    pub answer: ModeAnswer<P, C>,
    pub mode: usize,
    /// The time step of the release [s].
    pub timestep: f64,
    /// The simulation's own settled state before the release.
    pub rest: C,
    /// η at every step, from the release.
    pub eta: Vec<f64>,
    /// Every `every`-th instant.
    pub samples: Vec<RingSample<C, V>>,
}

impl<P, C, V> RingDown<P, C, V> {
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

/// What a release records at a kept instant besides the configuration.
pub struct Measured<V> {
    energy: Energy,
    tensions: Vec<f64>,
    pull_points_b: Vec<V>,
}

/// A simulated MP that can be released from a mode: what the ring-down needs of the planar
/// and the spatial world, in the modes' coordinates.
pub trait Ringing {
    type Config: Clone;
    type Point;
    /// q(`at`) − q(`rest`) in the modes' coordinates.
    fn displacement(rest: &Self::Config, at: &Self::Config) -> DVector<f64>;
    /// The configuration `rest` moved by `dq`.
    fn displaced(rest: &Self::Config, dq: &DVector<f64>) -> Self::Config;
    /// The bodies' damping off, the elements' on or off, the time step.
    fn release(&mut self, element_damping: bool, dt: f64) -> Result<(), SimError>;
    fn put(&mut self, at: &Self::Config);
    fn now(&self) -> Self::Config;
    /// The energy, tensions and pull points of the current state.
    #[doc(hidden)]
    fn measure(&self) -> Result<Measured<Self::Point>, SimError>;
    fn advance(&mut self) -> Result<(), SimError>;
}

impl Ringing for SimWorld {
    type Config = Config;
    type Point = Vector2<f64>;
    fn displacement(rest: &Config, at: &Config) -> DVector<f64> {
        DVector::from_column_slice(&[
            at.p_b.x - rest.p_b.x,
            at.p_b.y - rest.p_b.y,
            at.theta - rest.theta,
            at.phi - rest.phi,
            at.psi - rest.psi,
        ])
    }
    fn displaced(rest: &Config, dq: &DVector<f64>) -> Config {
        Config {
            p_b: Vector2::new(rest.p_b.x + dq[0], rest.p_b.y + dq[1]),
            theta: rest.theta + dq[2],
            phi: rest.phi + dq[3],
            psi: rest.psi + dq[4],
        }
    }
    fn release(&mut self, element_damping: bool, dt: f64) -> Result<(), SimError> {
        self.set_body_damping(0.0);
        self.set_element_damping(element_damping);
        self.set_timestep(dt)
    }
    fn put(&mut self, at: &Config) {
        self.place(at);
    }
    fn now(&self) -> Config {
        self.state().config
    }
    fn measure(&self) -> Result<Measured<Vector2<f64>>, SimError> {
        let report = self.evaluate(&self.state());
        Ok(Measured {
            energy: self.energy(),
            tensions: report.tensions(),
            pull_points_b: report.pulls.iter().map(|p| p.geometry.point_b).collect(),
        })
    }
    fn advance(&mut self) -> Result<(), SimError> {
        self.step().map(|_| ())
    }
}

impl Ringing for SpatialWorld {
    type Config = Config3;
    type Point = Vector3<f64>;
    /// (p, ω, φ, ψ) with ω the rotation vector of R_at R_restᵀ (frame b), as the linearised
    /// MP's ω.
    fn displacement(rest: &Config3, at: &Config3) -> DVector<f64> {
        let dp = at.p_b - rest.p_b;
        let w = rotation_vector(&(at.rot_bp * rest.rot_bp.inverse()));
        let mut q: Vec<f64> = vec![dp.x, dp.y, dp.z, w.x, w.y, w.z];
        q.extend(at.phi.iter().zip(&rest.phi).map(|(a, b)| a - b));
        q.extend(at.psi.iter().zip(&rest.psi).map(|(a, b)| a - b));
        DVector::from_vec(q)
    }
    fn displaced(rest: &Config3, dq: &DVector<f64>) -> Config3 {
        let loops = rest.phi.len();
        let w = Vector3::new(dq[3], dq[4], dq[5]);
        Config3 {
            p_b: rest.p_b + Vector3::new(dq[0], dq[1], dq[2]),
            rot_bp: Rotation3::new(w) * rest.rot_bp,
            phi: (0..loops).map(|j| rest.phi[j] + dq[6 + j]).collect(),
            psi: (0..loops)
                .map(|j| rest.psi[j] + dq[6 + loops + j])
                .collect(),
        }
    }
    fn release(&mut self, element_damping: bool, dt: f64) -> Result<(), SimError> {
        self.set_damping(0.0);
        self.set_element_damping(element_damping);
        self.set_timestep(dt);
        Ok(())
    }
    fn put(&mut self, at: &Config3) {
        self.place(at);
    }
    fn now(&self) -> Config3 {
        self.config()
    }
    fn measure(&self) -> Result<Measured<Vector3<f64>>, SimError> {
        let report = self.evaluate()?;
        Ok(Measured {
            energy: self.energy()?,
            tensions: report.tensions(),
            pull_points_b: report.pulls.iter().map(|p| p.point_b).collect(),
        })
    }
    fn advance(&mut self) -> Result<(), SimError> {
        self.step().map(|_| ())
    }
}

/// The mode to release: the modes and M at the pose, its ω and the time step.
struct Plan {
    modes: Modes,
    mass: DMatrix<f64>,
    omega: f64,
    dt: f64,
}

/// The [`Plan`] of `release` at the pose P = `at` (as the scene's dimension writes it).
fn released_mode<P, C>(
    answer: &ModeAnswer<P, C>,
    release: &Release,
    scene_dt: f64,
    at: String,
    delta_t: String,
) -> Result<Plan, ModesError> {
    let (Some(modes), Some(mass)) = (answer.modes.clone(), answer.mass.clone()) else {
        return Err(ModesError::NoEquilibrium { at, delta_t });
    };
    let omega = *modes
        .omega
        .get(release.mode)
        .ok_or(ModesError::NoSuchMode {
            asked: release.mode + 1,
            count: modes.omega.len(),
        })?;
    let dt = release.timestep.unwrap_or(scene_dt.min(0.15 / omega));
    Ok(Plan {
        modes,
        mass,
        omega,
        dt,
    })
}

/// The release itself, for either world: from the settled `rest`, displaced along the mode,
/// η recorded at every step and every `every`-th instant kept.
fn ring<W: Ringing, P>(
    mut world: W,
    answer: ModeAnswer<P, W::Config>,
    rest: W::Config,
    release: &Release,
    plan: Plan,
    progress: crate::Progress,
) -> Result<RingDown<P, W::Config, W::Point>, ModesError> {
    let Plan {
        modes,
        mass: m,
        omega,
        dt,
    } = plan;
    world.release(release.damping, dt)?;
    let shape = modes.shape_unit(release.mode);
    world.put(&W::displaced(&rest, &(shape * release.amplitude)));
    let duration = release
        .duration
        .unwrap_or(20.0 * std::f64::consts::TAU / omega);
    let steps = (duration / dt).round() as usize;
    let every = release.every.max(1);
    let mut eta = Vec::with_capacity(steps + 1);
    let mut samples = Vec::with_capacity(steps / every + 1);
    for k in 0..=steps {
        let config = world.now();
        let dq = W::displacement(&rest, &config);
        eta.push(modes.coordinate(&m, release.mode, &dq));
        if k % every == 0 {
            let Measured {
                energy,
                tensions,
                pull_points_b,
            } = world.measure()?;
            samples.push(RingSample {
                time: k as f64 * dt,
                config,
                eta: *eta.last().unwrap_or(&0.0),
                energy,
                tensions,
                pull_points_b,
            });
            progress.tick();
            progress.go_on().map_err(SimError::from)?;
        }
        if k < steps {
            world.advance()?;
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

/// The ring-down of a scene in `N` dimensions.
pub type RingOf<S, const N: usize> =
    RingDown<<S as Simulated<N>>::Pose, <S as Simulated<N>>::Config, SVector<f64, N>>;

/// P as the scene's dimension writes it in messages: `(x, y)` or `(x, y, z)`.
pub fn written<const N: usize>(p_b: &SVector<f64, N>) -> String {
    let v: Vec<String> = p_b.iter().map(f64::to_string).collect();
    format!("({})", v.join(", "))
}

/// Settles the pose (`p_b`, `loads`) in the scene's own simulation under `answer`'s contact
/// model and releases it from one of `answer`'s modes (see [`Release`]); `answer` is
/// [`Simulated::modes`] there (the caller has it already: the release's time step comes from
/// its frequencies). `progress` is called once per kept instant.
pub fn ring_down<S: Simulated<N>, const N: usize>(
    scene: &S,
    answer: ModeAnswer<S::Pose, S::Config>,
    p_b: &SVector<f64, N>,
    loads: &Loads,
    release: &Release,
    progress: crate::Progress,
) -> Result<RingOf<S, N>, ModesError> {
    let at = written(p_b);
    let plan = released_mode(
        &answer,
        release,
        scene.simulation().timestep.get(),
        at.clone(),
        loads.to_string(),
    )?;
    let what = format!("the pose P = {at} at δt = {loads} N");
    let mut settler = scene.settler(answer.contact, p_b)?;
    let rest = settler.settle_taut(p_b, loads, what)?;
    ring(
        settler.into_settled(),
        answer,
        rest,
        release,
        plan,
        progress,
    )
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
