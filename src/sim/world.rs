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
use super::gear::{GearCoupling, GearTorques};
use super::load::LoadMoment;
use crate::convert::{pose, to_glam};
use crate::model::wrap_angle;
use crate::model::{Mechanism, Robot, cross, rot_bp};
use crate::scene::{ContactModel, Simulation};
use nalgebra::Vector2;
use rapier2d_f64::prelude::{
    CCDSolver, ColliderSet, DefaultBroadPhase, ImpulseJointSet, IntegrationParameters,
    IslandManager, MassProperties, MultibodyJointSet, NarrowPhase, PhysicsPipeline,
    RevoluteJointBuilder, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet, Vector,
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

/// Kinetic energy and residual wrench before a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepStatus {
    /// [J]
    pub kinetic_energy: f64,
    /// Largest component of [`StepReport::residual`] [N, N·m].
    pub residual: f64,
}

/// rapier's sets and solvers.
struct Rapier {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    ccd: CCDSolver,
    soft_bodies: SoftBodySet,
    params: IntegrationParameters,
    gravity: Vector,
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
    gravity_b: Vector2<f64>,
    /// Loop drum radius [m].
    radius: f64,
    /// Unwrapped absolute angles of support, drum, end-effector [rad].
    angles: [f64; 3],
    time: f64,
    steps: usize,
    last: Option<StepReport>,
}

/// Largest ω·dt allowed for any mode of the explicit force elements.
const MAX_OMEGA_DT: f64 = 1.5;

/// Checks that the time step resolves the stiffest modes of the force elements, which rapier
/// integrates explicitly (symplectic Euler is stable for ω·dt < 2).
pub fn check_timestep(robot: &Robot, mech: &Mechanism, dt: f64) -> Result<(), SimError> {
    let lp = &robot.loops[0];
    let r2 = lp.radius * lp.radius;
    let n = mech.gear_ratio;
    let (i_d, i_e) = (mech.drum.inertia, mech.end_effector.inertia);
    let gear_mobility = 1.0 / i_e + n * n / i_d;
    let k_strands: f64 = lp.strands.iter().map(|&i| robot.cables[i].stiffness).sum();
    let c_strands: f64 = lp.strands.iter().map(|&i| robot.cables[i].damping).sum();
    let k_all: f64 = robot.cables.iter().map(|c| c.stiffness).sum();
    let c_all: f64 = robot.cables.iter().map(|c| c.damping).sum();
    let h = mech.com_p();
    let i_total: f64 = mech
        .parts()
        .iter()
        .map(|p| p.inertia + p.mass * (p.com_p - h).norm_squared())
        .sum();
    let k_rot: f64 = robot
        .cables
        .iter()
        .map(|c| c.stiffness * (c.b_p - h).norm_squared())
        .sum();
    let m = mech.total_mass();
    let modes = [
        ("gear mesh", (mech.gear_stiffness * gear_mobility).sqrt()),
        ("gear damping", mech.gear_damping * gear_mobility),
        ("drum on the loop strands", (k_strands * r2 / i_d).sqrt()),
        ("strand damping on the drum", c_strands * r2 / i_d),
        ("MP translation on the cables", (k_all / m).sqrt()),
        ("cable damping on the MP", c_all / m),
        ("MP rotation on the cables", (k_rot / i_total).sqrt()),
    ];
    for (mode, omega) in modes {
        if omega * dt > MAX_OMEGA_DT {
            return Err(SimError::TimestepTooLong {
                dt,
                mode,
                omega,
                max: MAX_OMEGA_DT / omega,
            });
        }
    }
    Ok(())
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
                damping: c.damping,
                winch: Winch {
                    rest_length: 0.0,
                    rate: 0.0,
                },
            })
            .collect();
        let mut bodies = RigidBodySet::new();
        let body = |part: &crate::model::Part, origin_p: Vector2<f64>| {
            RigidBodyBuilder::dynamic()
                .can_sleep(false)
                .additional_mass_properties(MassProperties::new(
                    to_glam(&(part.com_p - origin_p)),
                    part.mass,
                    part.inertia,
                ))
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
        let params = IntegrationParameters {
            dt: settings.timestep.get(),
            ..Default::default()
        };
        let rapier = Rapier {
            bodies,
            colliders: ColliderSet::new(),
            impulse_joints,
            multibody_joints: MultibodyJointSet::new(),
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::new(),
            narrow_phase: NarrowPhase::new(),
            ccd: CCDSolver::new(),
            soft_bodies: SoftBodySet::new(),
            params,
            gravity: to_glam(&robot.g_b),
        };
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
            gravity_b: robot.g_b,
            radius: lp.radius,
            angles: [0.0; 3],
            time: 0.0,
            steps: 0,
            last: None,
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
        r.pipeline.step(
            r.gravity,
            &r.params,
            &mut r.islands,
            &mut r.broad_phase,
            &mut r.narrow_phase,
            &mut r.bodies,
            &mut r.colliders,
            &mut r.impulse_joints,
            &mut r.multibody_joints,
            &mut r.soft_bodies,
            &mut r.ccd,
            &(),
            &(),
        );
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
