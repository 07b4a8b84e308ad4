//! The articulated MP in rapier2d: support, drum and end-effector with their force elements.
//!
//! Bodies (no colliders: none are needed between MP parts, and the cables are force elements):
//! - the **support**, a dynamic body whose origin is the MP's reference point P, carrying the
//!   anchors B_i;
//! - the **drum**, origin at the drum centre C, on a revolute joint to the support;
//! - the **end-effector**, origin at its axis E, on a revolute joint to the support, geared to
//!   the drum by [`GearCoupling`].
//!
//! Every step the world clears rapier's accumulated user forces (rapier keeps them across
//! steps), applies the cables' pulls, the gear and the load moment, and steps rapier. Gravity is
//! rapier's, acting on each part's mass. Angles are tracked unwrapped, so the drum and the
//! end-effector turn without limit.

use super::SimError;
use super::body_state::BodyState;
use super::cable::{Attachment, CableElement, Pull, Winch};
use super::engine::Rapier;
use super::gear::{GearCoupling, GearTorques};
use super::load::LoadMoment;
use super::relax::Relaxation;
use crate::convert::{pose, to_glam};
use crate::model::wrap_angle;
use crate::model::{Mechanism, Robot, cross, rot_bp};
use crate::scene::{ContactModel, Simulation};
use crate::sim3d::cable::Groove;
use nalgebra::Vector2;
use rapier2d_f64::prelude::{
    ColliderSet, ImpulseJointSet, IntegrationParameters, MassProperties, RevoluteJointBuilder,
    RigidBodyBuilder, RigidBodyHandle, RigidBodySet, Vector,
};

/// A configuration of the MP: the support's pose and the drum's and end-effector's rotations
/// relative to it (unwrapped) [m, rad].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    /// P, frame b [m].
    pub p_b: Vector2<f64>,
    /// θ, the support's orientation [rad].
    pub theta: f64,
    /// φ, the drum relative to the support [rad].
    pub phi: f64,
    /// ψ, the end-effector relative to the support [rad].
    pub psi: f64,
}

/// The three bodies' states and the unwrapped angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpState {
    pub support: BodyState,
    pub drum: BodyState,
    pub end_effector: BodyState,
    pub config: Config,
}

/// What the force elements did in the last step, evaluated at the state before it.
#[derive(Debug, Clone, PartialEq)]
pub struct StepReport {
    pub pulls: Vec<Pull>,
    pub gear: GearTorques,
    /// Net force and moments that are not balanced: [F_x, F_y] on the whole MP [N], its moment
    /// about P, the drum's about its axis and the end-effector's about its axis [N·m].
    pub residual: [f64; 5],
    /// Total kinetic energy of the three bodies [J].
    pub kinetic_energy: f64,
}

impl StepReport {
    /// Largest component of the residual wrench (N and N·m mixed, as one number).
    pub fn residual_max(&self) -> f64 {
        self.residual.iter().fold(0.0, |m, r| m.max(r.abs()))
    }

    /// Cable tensions [N].
    pub fn tensions(&self) -> Vec<f64> {
        self.pulls.iter().map(|p| p.tension).collect()
    }
}

/// The mechanical energy of a state [J]: what the force elements and gravity store, and the
/// kinetic energy; conserved by the exact dynamics when every damping is off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    pub kinetic: f64,
    /// −Σ m_k g · c_k, the parts' centres of mass in frame b.
    pub gravity: f64,
    /// Σ ½ k_i (ℓ_i − L_i)² over the taut cables.
    pub cables: f64,
    /// ½ k_g e² of the gear mesh.
    pub gear: f64,
    /// −τ ψ: the potential of the constant load torque τ on the end-effector relative to the
    /// support.
    pub load: f64,
}

impl Energy {
    /// The sum [J].
    pub fn total(&self) -> f64 {
        self.kinetic + self.gravity + self.cables + self.gear + self.load
    }
}

/// Kinetic energy and residual wrench before a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepStatus {
    /// [J]
    pub kinetic_energy: f64,
    /// Largest component of [`StepReport::residual`] [N, N·m].
    pub residual: f64,
}

/// A part's mass properties for rapier, on a body whose origin is at `origin_p` (frame p).
fn part_mass_properties(part: &crate::model::Part, origin_p: &Vector2<f64>) -> MassProperties {
    MassProperties::new(to_glam(&(part.com_p - origin_p)), part.mass, part.inertia)
}

/// The simulated robot.
pub struct SimWorld {
    rapier: Rapier,
    support: RigidBodyHandle,
    drum: RigidBodyHandle,
    end_effector: RigidBodyHandle,
    pub cables: Vec<CableElement>,
    pub gear: GearCoupling,
    pub load: LoadMoment,
    mechanism: Mechanism,
    /// The robot the world was built for (for checking a new time step).
    robot: Robot,
    gravity_b: Vector2<f64>,
    /// Loop drum radius [m].
    radius: f64,
    /// Unwrapped absolute angles of support, drum, end-effector [rad].
    angles: [f64; 3],
    time: f64,
    steps: usize,
    last: Option<StepReport>,
    /// The settling's relaxation while it is on (see [`super::relax`]).
    relaxed: Option<Relaxation>,
    /// The physical time step, restored when the relaxation ends [s].
    physical_dt: f64,
    /// The parts' physical rotational inertias (support, drum, end-effector) [kg·m²].
    physical_inertias: [f64; 3],
}

/// Joint-solver iterations per step (see [`integration_parameters`]).
pub const JOINT_ITERATIONS: usize = 8;

/// rapier's integration for the MP: **one** solver step per time step (no substeps) with
/// [`JOINT_ITERATIONS`] iterations of the joint solver.
///
/// The cables, the gear and the load are explicit forces, evaluated once per time step from the
/// state at its start. Integrated as rapier's default does — 4 substeps, each adding a quarter
/// of the velocity change and then moving the bodies — a force held over the step moves the
/// positions by dt·v + (5/8) dt² a instead of the semi-implicit Euler step's dt·v_new
/// = dt·v + dt² a. For a spring a = −ω² x that map has the determinant 1 + (3/8)(ω dt)² > 1: it
/// amplifies every mode, the fast ones fastest (the 155 Hz gear mode e-folds in ~6 ms at
/// dt = 1 ms), and only the cables' and the gear's damping hid it — with the damping off the
/// MP flew apart within 0.2 s. One step per time step is the semi-implicit (symplectic) Euler
/// scheme: stable for ω dt < 2, frequencies off by ≈ (ω dt)²/24, energy within ±½ ω dt of
/// its value (measured in `tests/dynamics.rs`). The joints then need more solver iterations
/// in that one step: with 1–4 the revolute joints' residual error fed energy into the
/// pendulum mode over tens of seconds; with 6 and more the undamped MP stays within the
/// integrator's bound at every via point (8 chosen; this is still 1.4× faster than the
/// default's 4 substeps).
pub fn integration_parameters(dt: f64) -> IntegrationParameters {
    IntegrationParameters {
        dt,
        num_solver_iterations: 1,
        num_internal_pgs_iterations: JOINT_ITERATIONS,
        ..Default::default()
    }
}

/// Largest h² + 4ζh allowed for any mode (h = ω·dt): the semi-implicit Euler step with an
/// explicit viscous force is stable for h² + 4ζh < 4 (its characteristic polynomial
/// z² − (2 − h² − 2ζh) z + (1 − 2ζh) has both roots inside the unit circle); 3.6 keeps 10 % of
/// it (Table 1's gear mesh at 1 ms: ω = 974 rad/s, ζ = 0.62, 3.36).
const MAX_STABILITY: f64 = 3.6;

/// The two modes of the drum and the end-effector with the support held: M = diag(I_d, I_e),
/// K = [[k_s r² + n² k_g, −n k_g], [−n k_g, k_g]] (k_s the strands' stiffness, k_g the gear's)
/// and C of the same form with the dampings; each as (ω, ζ), ζ the modal damping ratio.
fn drum_modes(robot: &Robot, mech: &Mechanism) -> [(f64, f64); 2] {
    let lp = &robot.loops[0];
    let sum = |f: &dyn Fn(&crate::model::Cable) -> f64| -> f64 {
        lp.strands.iter().map(|&i| f(&robot.cables[i])).sum()
    };
    drum_pair_modes(
        (sum(&|c| c.stiffness), sum(&|c| c.damping)),
        lp.radius,
        mech.gear_ratio,
        (mech.gear_stiffness, mech.gear_damping),
        (mech.drum.inertia, mech.end_effector.inertia),
    )
}

/// [`drum_modes`] from its numbers: the strands' total stiffness and damping, the drum radius,
/// the gear ratio, the gear's stiffness and damping, and the drum's and end-effector's
/// inertias about their axes (the planar and the spatial simulation alike).
pub(crate) fn drum_pair_modes(
    (k_s, c_s): (f64, f64),
    radius: f64,
    n: f64,
    (k_g, c_g): (f64, f64),
    (i_d, i_e): (f64, f64),
) -> [(f64, f64); 2] {
    use nalgebra::{Matrix2, Vector2 as V2};
    let r2 = radius * radius;
    let pair = |strands: f64, gear: f64| {
        Matrix2::new(strands * r2 + n * n * gear, -n * gear, -n * gear, gear)
    };
    let (k, c) = (pair(k_s, k_g), pair(c_s, c_g));
    let m_half = V2::new(i_d.sqrt(), i_e.sqrt());
    let a = Matrix2::from_fn(|i, j| k[(i, j)] / (m_half[i] * m_half[j]));
    let eig = a.symmetric_eigen();
    std::array::from_fn(|i| {
        let omega = eig.eigenvalues[i].max(0.0).sqrt();
        let v = eig.eigenvectors.column(i).component_div(&m_half);
        let vm = v[0] * v[0] * i_d + v[1] * v[1] * i_e;
        (omega, v.dot(&(c * v)) / (2.0 * omega * vm))
    })
}

/// A spring–damper oscillator's (ω, ζ).
pub(crate) fn oscillator(k: f64, c: f64, inertia: f64) -> (f64, f64) {
    let omega = (k / inertia).sqrt();
    (omega, c / (2.0 * inertia * omega))
}

/// The first of `modes` that the time step `dt` does not integrate stably ([`MAX_STABILITY`]).
pub(crate) fn check_modes(dt: f64, modes: &[(&'static str, (f64, f64))]) -> Result<(), SimError> {
    for &(mode, (omega, zeta)) in modes {
        let x = omega * dt;
        let stability = x * x + 4.0 * zeta * x;
        if stability > MAX_STABILITY {
            let h_max = -2.0 * zeta + (4.0 * zeta * zeta + MAX_STABILITY).sqrt();
            return Err(SimError::TimestepTooLong {
                dt,
                mode,
                omega,
                zeta,
                stability,
                max: h_max / omega,
            });
        }
    }
    Ok(())
}

/// Checks that the time step integrates the stiffest modes of the force elements stably (see
/// [`MAX_STABILITY`] and [`integration_parameters`]): the drum and end-effector on the strands
/// and the gear (two coupled modes, the faster of which is the gear mesh's), and the MP's
/// translation and rotation on the cables, each with its damping.
pub fn check_timestep(robot: &Robot, mech: &Mechanism, dt: f64) -> Result<(), SimError> {
    let h = mech.com_p();
    let i_total: f64 = mech
        .parts()
        .iter()
        .map(|p| p.inertia + p.mass * (p.com_p - h).norm_squared())
        .sum();
    let lever = |c: &crate::model::Cable| (c.b_p - h).norm_squared();
    let k_rot: f64 = robot.cables.iter().map(|c| c.stiffness * lever(c)).sum();
    let c_rot: f64 = robot.cables.iter().map(|c| c.damping * lever(c)).sum();
    let k_all: f64 = robot.cables.iter().map(|c| c.stiffness).sum();
    let c_all: f64 = robot.cables.iter().map(|c| c.damping).sum();
    let m = mech.total_mass();
    let [slow, fast] = {
        let d = drum_modes(robot, mech);
        if d[0].0 <= d[1].0 { d } else { [d[1], d[0]] }
    };
    check_modes(
        dt,
        &[
            (
                "gear mesh (drum and end-effector on the gear and the strands)",
                fast,
            ),
            ("drum on the loop strands (with the gear)", slow),
            ("MP translation on the cables", oscillator(k_all, c_all, m)),
            (
                "MP rotation on the cables",
                oscillator(k_rot, c_rot, i_total),
            ),
        ],
    )
}

impl SimWorld {
    /// Builds the world for `robot` and its `mechanism` (one loop), cable contact `contact`,
    /// at the configuration `at` with every winch at the cable's effective length there (no
    /// stretch) and no load.
    pub fn new(
        robot: &Robot,
        mechanism: &Mechanism,
        settings: &Simulation,
        contact: ContactModel,
        at: &Config,
    ) -> Result<Self, SimError> {
        if robot.loops.len() != 1 {
            return Err(SimError::Architecture(format!(
                "the simulation models one cable loop; the robot has {}",
                robot.loops.len()
            )));
        }
        check_timestep(robot, mechanism, settings.timestep.get())?;
        let lp = &robot.loops[0];
        let cables: Vec<CableElement> = robot
            .cables
            .iter()
            .enumerate()
            .map(|(i, c)| CableElement {
                name: c.name.clone(),
                a_b: c.a_b,
                b_p: c.b_p,
                attachment: match robot.loop_of(i) {
                    Some((_, side)) => Attachment::Strand {
                        sigma: if side == 0 { 1.0 } else { -1.0 },
                        c_p: lp.c_p,
                        radius: lp.radius,
                        contact,
                    },
                    None => Attachment::Support,
                },
                stiffness: c.stiffness,
                axial: c.axial,
                damping: c.damping,
                winch: Winch {
                    rest_length: 0.0,
                    rate: 0.0,
                },
                pulley: c.pulley.as_ref().map(|p| {
                    let lift = |v: Vector2<f64>| nalgebra::Vector3::new(v.x, v.y, 0.0);
                    Groove::new(lift(p.axis_b), lift(p.reference_b), p.radius)
                }),
            })
            .collect();
        let mut bodies = RigidBodySet::new();
        let body = |part: &crate::model::Part, origin_p: Vector2<f64>| {
            RigidBodyBuilder::dynamic()
                .can_sleep(false)
                .additional_mass_properties(part_mass_properties(part, &origin_p))
                .build()
        };
        let support = bodies.insert(body(&mechanism.support, Vector2::zeros()));
        let drum = bodies.insert(body(&mechanism.drum, mechanism.drum.com_p));
        let end_effector =
            bodies.insert(body(&mechanism.end_effector, mechanism.end_effector.com_p));
        let mut impulse_joints = ImpulseJointSet::new();
        for (child, axis_p) in [
            (drum, mechanism.drum.com_p),
            (end_effector, mechanism.end_effector.com_p),
        ] {
            let joint = RevoluteJointBuilder::new()
                .local_anchor1(to_glam(&axis_p))
                .local_anchor2(Vector::ZERO)
                .contacts_enabled(false);
            impulse_joints.insert(support, child, joint, true);
        }
        // rapier fills in the mass properties at the next step; do it now so that the bodies
        // are complete from the start (mass, centre of mass, for reading and for velocities).
        let no_colliders = ColliderSet::new();
        for h in [support, drum, end_effector] {
            bodies[h].recompute_mass_properties_from_colliders(&no_colliders);
        }
        let params = integration_parameters(settings.timestep.get());
        let rapier = Rapier::new(bodies, impulse_joints, params, to_glam(&robot.g_b));
        let mut world = Self {
            rapier,
            support,
            drum,
            end_effector,
            cables,
            gear: GearCoupling {
                ratio: mechanism.gear_ratio,
                stiffness: mechanism.gear_stiffness,
                damping: mechanism.gear_damping,
            },
            load: LoadMoment {
                on_end_effector: 0.0,
            },
            mechanism: *mechanism,
            robot: robot.clone(),
            gravity_b: robot.g_b,
            radius: lp.radius,
            angles: [0.0; 3],
            time: 0.0,
            steps: 0,
            last: None,
            relaxed: None,
            physical_dt: settings.timestep.get(),
            physical_inertias: [
                mechanism.support.inertia,
                mechanism.drum.inertia,
                mechanism.end_effector.inertia,
            ],
        };
        world.place(at);
        let lengths = world.lengths(at);
        for (c, l) in world.cables.iter_mut().zip(lengths) {
            c.winch.rest_length = l;
        }
        Ok(world)
    }

    /// Effective cable lengths ℓ_i at a configuration (the inverse model of a winch) [m].
    pub fn lengths(&self, at: &Config) -> Vec<f64> {
        self.cables
            .iter()
            .map(|c| c.geometry(&at.p_b, at.theta, at.phi).length)
            .collect()
    }

    /// Puts the MP at `at` at rest (every body placed, every velocity zero).
    pub fn place(&mut self, at: &Config) {
        let rot = rot_bp(at.theta);
        let m = &self.mechanism;
        let placements = [
            (self.support, at.p_b, at.theta),
            (self.drum, at.p_b + rot * m.drum.com_p, at.theta + at.phi),
            (
                self.end_effector,
                at.p_b + rot * m.end_effector.com_p,
                at.theta + at.psi,
            ),
        ];
        for (k, (h, origin, angle)) in placements.into_iter().enumerate() {
            let b = &mut self.rapier.bodies[h];
            b.set_position(pose(&origin, angle), true);
            b.set_linvel(Vector::ZERO, true);
            b.set_angvel(0.0, true);
            self.angles[k] = angle;
        }
        self.last = None;
    }

    /// Zeroes every velocity, keeping the positions.
    pub fn stop(&mut self) {
        for h in [self.support, self.drum, self.end_effector] {
            let b = &mut self.rapier.bodies[h];
            b.set_linvel(Vector::ZERO, true);
            b.set_angvel(0.0, true);
        }
    }

    /// Sets the damping of every body [1/s] (rapier's linear and angular damping).
    pub fn set_body_damping(&mut self, damping: f64) {
        for h in [self.support, self.drum, self.end_effector] {
            let b = &mut self.rapier.bodies[h];
            b.set_linear_damping(damping);
            b.set_angular_damping(damping);
        }
    }

    /// Loads the end-effector so that the loop must carry `delta_t` [N] at equilibrium.
    pub fn set_delta_t(&mut self, delta_t: f64) {
        self.load = LoadMoment::for_delta_t(delta_t, self.radius, self.gear.ratio);
    }

    /// The time step [s].
    pub fn timestep(&self) -> f64 {
        self.rapier.params.dt
    }

    /// Sets the time step of the physical dynamics [s] (refused, as at construction, when it
    /// does not resolve the stiffest mode of the force elements). While the settling's
    /// relaxation is on, it takes effect when the relaxation ends.
    pub fn set_timestep(&mut self, dt: f64) -> Result<(), SimError> {
        let mut physical = self.mechanism;
        [
            physical.support.inertia,
            physical.drum.inertia,
            physical.end_effector.inertia,
        ] = self.physical_inertias;
        check_timestep(&self.robot, &physical, dt)?;
        self.physical_dt = dt;
        if self.relaxed.is_none() {
            self.rapier.params.dt = dt;
        }
        Ok(())
    }

    /// Enters the settling's relaxation (`Some`: its inertias and time step, the force
    /// elements' damping off) or returns to the physical dynamics (`None`: the physical
    /// inertias, time step and damping); see [`super::relax`]. Positions and velocities are
    /// kept (the bodies' momenta are not).
    pub fn set_relaxation(&mut self, relaxation: Option<&Relaxation>) {
        if self.relaxed.as_ref() == relaxation {
            return;
        }
        let (inertias, dt, scale) = match relaxation {
            Some(r) => (r.inertias, r.timestep, r.stiffness_scale),
            None => (self.physical_inertias, self.physical_dt, 1.0),
        };
        self.set_element_damping(relaxation.is_none());
        // New stiffnesses with the tensions of the current state kept: each taut cable's
        // stretch ℓ − L scaled by k_old / k_new.
        let config = self.state().config;
        let lengths = self.lengths(&config);
        for ((c, scene), l) in self.cables.iter_mut().zip(&self.robot.cables).zip(lengths) {
            if c.axial.is_some() {
                // E·A / L: left as it is (its tension, E·A / L times the stretch, unscaled).
                continue;
            }
            let k = scene.stiffness * scale;
            let stretch = l - c.winch.rest_length;
            if stretch > 0.0 {
                c.winch.rest_length = l - stretch * c.stiffness / k;
            }
            c.stiffness = k;
        }
        // The gear mesh likewise: its torque kept by scaling the gear error, the end-effector
        // turned to match (it is the only body that carries the mesh error alone).
        let k_g = self.mechanism.gear_stiffness * scale;
        let error = self.gear.error(config.psi, config.phi);
        let turn = error * (self.gear.stiffness / k_g - 1.0);
        self.gear.stiffness = k_g;
        if turn != 0.0 {
            let b = &mut self.rapier.bodies[self.end_effector];
            let origin = crate::convert::from_glam(b.translation());
            self.angles[2] += turn;
            b.set_position(pose(&origin, self.angles[2]), true);
        }
        let m = &mut self.mechanism;
        [m.support.inertia, m.drum.inertia, m.end_effector.inertia] = inertias;
        let m = self.mechanism;
        let no_colliders = ColliderSet::new();
        for (h, part, origin_p) in [
            (self.support, &m.support, Vector2::zeros()),
            (self.drum, &m.drum, m.drum.com_p),
            (self.end_effector, &m.end_effector, m.end_effector.com_p),
        ] {
            let b = &mut self.rapier.bodies[h];
            b.set_additional_mass_properties(part_mass_properties(part, &origin_p), true);
            b.recompute_mass_properties_from_colliders(&no_colliders);
        }
        self.rapier.params.dt = dt;
        self.relaxed = relaxation.copied();
    }

    /// Turns the dissipation of the force elements off or back to the scene's: every cable's
    /// axial damping and the gear mesh's damping (the bodies' own damping is
    /// [`Self::set_body_damping`]).
    pub fn set_element_damping(&mut self, on: bool) {
        for (c, scene) in self.cables.iter_mut().zip(&self.robot.cables) {
            c.damping = if on { scene.damping } else { 0.0 };
        }
        self.gear.damping = if on { self.mechanism.gear_damping } else { 0.0 };
    }

    /// The mechanical energy of the state (see [`Energy`]).
    pub fn energy(&self) -> Energy {
        let state = self.state();
        let c = &state.config;
        let b = &self.rapier.bodies;
        let kinetic = [self.support, self.drum, self.end_effector]
            .iter()
            .map(|&h| b[h].kinetic_energy())
            .sum();
        let gravity = -[self.support, self.drum, self.end_effector]
            .iter()
            .map(|&h| {
                let body = &b[h];
                body.mass()
                    * self
                        .gravity_b
                        .dot(&crate::convert::from_glam(body.center_of_mass()))
            })
            .sum::<f64>();
        let cables = self
            .cables
            .iter()
            .map(|e| {
                let stretch = e.geometry(&c.p_b, c.theta, c.phi).length - e.winch.rest_length;
                if stretch > 0.0 {
                    0.5 * e.stiffness_now() * stretch * stretch
                } else {
                    0.0
                }
            })
            .sum();
        let error = self.gear.error(c.psi, c.phi);
        Energy {
            kinetic,
            gravity,
            cables,
            gear: 0.5 * self.gear.stiffness * error * error,
            load: -self.load.on_end_effector * c.psi,
        }
    }

    /// Simulated time since the world was built [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps since the world was built.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The last step's report (forces at the state before that step).
    pub fn last(&self) -> Option<&StepReport> {
        self.last.as_ref()
    }

    /// The current state.
    pub fn state(&self) -> MpState {
        let b = &self.rapier.bodies;
        let [ts, td, te] = self.angles;
        MpState {
            support: BodyState::read(&b[self.support]),
            drum: BodyState::read(&b[self.drum]),
            end_effector: BodyState::read(&b[self.end_effector]),
            config: Config {
                p_b: crate::convert::from_glam(b[self.support].translation()),
                theta: ts,
                phi: td - ts,
                psi: te - ts,
            },
        }
    }

    /// The forces of every element at `state`, and the residual wrench.
    pub fn evaluate(&self, state: &MpState) -> StepReport {
        let c = &state.config;
        let pulls: Vec<Pull> = self
            .cables
            .iter()
            .map(|e| e.pull(&state.support, &state.drum, c.theta, c.phi))
            .collect();
        let ws = state.support.angvel;
        let gear = self.gear.torques(
            c.psi,
            c.phi,
            state.end_effector.angvel - ws,
            state.drum.angvel - ws,
        );
        // The balance is taken in the support's frame: drum and end-effector where their joints
        // put them (rapier's joints hold them to ~1e-7 m, which would otherwise show up as a
        // residual moment of that lever arm times the joint force).
        let p = state.support.origin_b;
        let rot = rot_bp(c.theta);
        let mut force = Vector2::zeros();
        let mut moment_p = 0.0;
        let mut moment_drum = gear.drum;
        for pull in &pulls {
            let f = pull.geometry.u_b * pull.tension;
            force += f;
            moment_p += cross(&(pull.geometry.point_b - p), &f);
            moment_drum += pull.drum_couple;
        }
        for part in self.mechanism.parts() {
            let w = self.gravity_b * part.mass;
            force += w;
            moment_p += cross(&(rot * part.com_p), &w);
        }
        let b = &self.rapier.bodies;
        let kinetic_energy = [self.support, self.drum, self.end_effector]
            .iter()
            .map(|&h| b[h].kinetic_energy())
            .sum();
        StepReport {
            pulls,
            gear,
            residual: [
                force.x,
                force.y,
                moment_p,
                moment_drum,
                gear.end_effector + self.load.on_end_effector,
            ],
            kinetic_energy,
        }
    }

    /// One time step; returns the kinetic energy [J] and the largest residual component of the
    /// state it started from. Fails when the state stops being finite.
    pub fn step(&mut self) -> Result<StepStatus, SimError> {
        let state = self.state();
        let report = self.evaluate(&state);
        let (s, d, e) = (self.support, self.drum, self.end_effector);
        let bodies = &mut self.rapier.bodies;
        for h in [s, d, e] {
            bodies[h].reset_forces(true);
            bodies[h].reset_torques(true);
        }
        for pull in &report.pulls {
            let f = to_glam(&(pull.geometry.u_b * pull.tension));
            if pull.on_drum {
                // At the drum's own axis plus the exact couple, so that rapier's small joint
                // error does not change the drum's moment.
                bodies[d].add_force(f, true);
                bodies[d].add_torque(pull.drum_couple, true);
            } else {
                bodies[s].add_force_at_point(f, to_glam(&pull.geometry.point_b), true);
                if pull.drum_couple != 0.0 {
                    bodies[d].add_torque(pull.drum_couple, true);
                    bodies[s].add_torque(-pull.drum_couple, true);
                }
            }
        }
        let g = &report.gear;
        bodies[s].add_torque(g.support - self.load.on_end_effector, true);
        bodies[d].add_torque(g.drum, true);
        bodies[e].add_torque(g.end_effector + self.load.on_end_effector, true);
        let r = &mut self.rapier;
        r.step();
        for (k, h) in [s, d, e].into_iter().enumerate() {
            let a = r.bodies[h].rotation().angle();
            self.angles[k] += wrap_angle(a - wrap_angle(self.angles[k]));
        }
        self.time += r.params.dt;
        self.steps += 1;
        let finite = self.angles.iter().all(|a| a.is_finite())
            && r.bodies[s].translation().is_finite()
            && report.kinetic_energy.is_finite()
            && report.residual.iter().all(|x| x.is_finite());
        if !finite {
            return Err(SimError::Diverged {
                time: self.time,
                step: self.steps,
            });
        }
        let status = StepStatus {
            kinetic_energy: report.kinetic_energy,
            residual: report.residual_max(),
        };
        self.last = Some(report);
        Ok(status)
    }

    /// Total angular momentum of the three bodies about the origin of frame b [kg·m²/s].
    pub fn angular_momentum(&self) -> f64 {
        let parts = self.mechanism.parts();
        [self.support, self.drum, self.end_effector]
            .iter()
            .zip(parts)
            .map(|(&h, part)| {
                let b = &self.rapier.bodies[h];
                let com = crate::convert::from_glam(b.center_of_mass());
                let v = crate::convert::from_glam(b.linvel());
                part.mass * cross(&com, &v) + part.inertia * b.angvel()
            })
            .sum()
    }

    /// Turns gravity off or on (for conservation tests).
    pub fn set_gravity(&mut self, g_b: Vector2<f64>) {
        self.rapier.gravity = to_glam(&g_b);
        self.gravity_b = g_b;
    }

    /// Sets the velocities of the three bodies' origins and their angular velocities.
    pub fn set_velocities(&mut self, v_b: [Vector2<f64>; 3], omega: [f64; 3]) {
        for (k, h) in [self.support, self.drum, self.end_effector]
            .into_iter()
            .enumerate()
        {
            let b = &mut self.rapier.bodies[h];
            let r = crate::convert::from_glam(b.center_of_mass() - b.translation());
            let v_com = v_b[k] + Vector2::new(-omega[k] * r.y, omega[k] * r.x);
            b.set_linvel(to_glam(&v_com), true);
            b.set_angvel(omega[k], true);
        }
    }

    /// Total mass [kg] and centre of mass in frame b [m] as rapier has them.
    pub fn mass_and_com(&self) -> (f64, Vector2<f64>) {
        let mut m = 0.0;
        let mut mc = Vector2::zeros();
        for h in [self.support, self.drum, self.end_effector] {
            let b = &self.rapier.bodies[h];
            m += b.mass();
            mc += crate::convert::from_glam(b.center_of_mass()) * b.mass();
        }
        (m, mc / m)
    }
}
