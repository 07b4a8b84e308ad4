//! The articulated spatial MP in rapier3d: the support, and per loop a drum and a geared
//! end-effector, with the cables as force elements.
//!
//! Bodies (no colliders): the **support**, whose origin is P and which carries the anchors; per
//! loop a **drum** (origin at the drum centre) on a revolute joint about its axis and an
//! **end-effector** (origin on its axis) on a revolute joint about its own. Every step the
//! world clears rapier's user forces, applies the cables' pulls, each gear's mesh torques and
//! each loop's load moment, and steps rapier, whose gravity acts on each part's mass.
//!
//! **Cables** are the planar model's tendon elements ([`crate::sim::cable`]) in 3-D, their
//! geometry computed by this module's own code from the support's pose and the drums'
//! rotations ([`super::cable`]; plain: |A − B|; a `fixed` strand: |A − B| + σ r φ; a strand on
//! the drum: |A − T| − σ r Δγ + σ r φ), never by the statics': the winch's unstretched
//! length L_i, and the one tendon law of both worlds ([`crate::sim::cable::tendon_tension`]):
//! t_i = max(0, k (ℓ − L) + c ℓ̇) while ℓ > L, else 0; ℓ̇ is the backward
//! difference of ℓ over the last step. A `fixed` strand pulls the support at B_i and puts the
//! couple −σ r t on the drum about its axis (its reaction on the support); a strand on the drum
//! pulls at T_i: its force and its moment (T − C) × t u across the axis act on the support at
//! the drum's axis (what the bearing carries), its moment about the axis on the drum.
//!
//! **No steady load through rapier's joints.** A revolute joint that carries a steady force
//! holds it with a steady error of about a·dt² (its velocity-level correction lags a step),
//! and the pair of joint forces then adds a spurious couple (1.35e-6 N·m on GRAB with a loop,
//! above the settling's 1e-6 threshold). So every steady load of a drum or an end-effector
//! that is not about its own axis is applied to the support at the axis: the strands' forces,
//! their transverse moments, and the parts' weights (rapier's gravity acts on the support
//! alone). The joints carry only the parts' inertial loads, zero at rest.
//!
//! **Gear and load** as in the plane ([`crate::sim::gear`], [`crate::sim::load`]): gear error
//! e = ψ − n φ, mesh torque τ = −(k e + c ė) about the end-effector's axis on it, −n τ about the
//! drum's axis on the drum, the reactions on the support; the load τ_ee = m_fr / n with
//! m_fr = −r δt on the end-effector, its opposite on the support.
//!
//! Angles φ (drum) and ψ (end-effector) relative to the support are read from the relative
//! rotation about each axis and tracked unwrapped.

use super::cable::{Cable3, End, Geometry3, Groove};
use super::engine::Rapier;
use crate::convert::dim3::{from_glam, mat_to_glam, pose, rot_from_glam, to_glam};
use crate::model::spatial::{SpatialMechanism, SpatialPart, SpatialRobot};
use crate::model::wrap_angle;
use crate::model::{ContactModel, Loads};
use crate::sim::cable::tendon_tension;
use crate::sim::gear::GearCoupling;
use crate::sim::load::LoadMoment;
use crate::sim::{Energy, SimError};
use nalgebra::{Rotation3, Unit, Vector3};
use rapier3d_f64::prelude::{
    ColliderSet, ImpulseJointSet, IntegrationParameters, MassProperties, RevoluteJointBuilder,
    RigidBodyBuilder, RigidBodyHandle, RigidBodySet, Vector,
};

/// The spatial MP's configuration: the support's pose and each loop's drum and end-effector
/// rotations relative to it (unwrapped).
#[derive(Debug, Clone, PartialEq)]
pub struct Config3 {
    /// P, frame b [m].
    pub p_b: Vector3<f64>,
    /// ^bR_p of the support.
    pub rot_bp: Rotation3<f64>,
    /// φ_j, each drum relative to the support about its axis [rad].
    pub phi: Vec<f64>,
    /// ψ_j, each end-effector relative to the support about its axis [rad].
    pub psi: Vec<f64>,
}

/// One cable's pull at an instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pull3 {
    /// ℓ_i [m].
    pub length: f64,
    /// t_i ≥ 0 [N].
    pub tension: f64,
    /// Where the force acts, frame b [m].
    pub point_b: Vector3<f64>,
    /// Unit vector towards A_i, frame b.
    pub u_b: Vector3<f64>,
    /// A strand's moment about its drum's axis, its arm × t (0 for a plain
    /// cable) [N·m]: on the drum, its opposite on the support.
    pub drum_couple: f64,
}

/// What one evaluation of the force elements gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Report3 {
    pub pulls: Vec<Pull3>,
    /// The unbalanced wrench: the whole MP's force [N] and moment about P [N·m], then each
    /// drum's and each end-effector's moment about its axis [N·m].
    pub residual: Vec<f64>,
    /// Kinetic energy of every body [J].
    pub kinetic_energy: f64,
}

impl Report3 {
    /// Largest component of the residual (N and N·m mixed).
    pub fn residual_max(&self) -> f64 {
        self.residual.iter().fold(0.0, |m, r| m.max(r.abs()))
    }

    pub fn tensions(&self) -> Vec<f64> {
        self.pulls.iter().map(|p| p.tension).collect()
    }
}

/// The spatial MP's bodies, joints and force elements.
pub struct SpatialWorld {
    robot: SpatialRobot,
    mechanism: SpatialMechanism,
    /// The cables as this world computes them ([`super::cable`]).
    cables: Vec<Cable3>,
    rapier: Rapier,
    support: RigidBodyHandle,
    drums: Vec<RigidBodyHandle>,
    end_effectors: Vec<RigidBodyHandle>,
    /// Unstretched lengths L_i [m].
    rest: Vec<f64>,
    /// The winches' rates L̇_i [m/s] (the cable damping acts on ℓ̇ − L̇).
    winch_rate: Vec<f64>,
    /// ℓ_i at the previous step (for ℓ̇).
    previous_lengths: Option<Vec<f64>>,
    /// The load moment on each end-effector [N·m].
    load: Vec<f64>,
    /// Unwrapped φ_j, ψ_j.
    phi: Vec<f64>,
    psi: Vec<f64>,
    /// The cables' and the gears' damping on (off for free vibration).
    element_damping: bool,
    time: f64,
    steps: usize,
}

fn part_mass(part: &SpatialPart, origin_p: &Vector3<f64>) -> MassProperties {
    MassProperties::with_inertia_matrix(
        to_glam(&(part.com_p - origin_p)),
        part.mass,
        mat_to_glam(&part.inertia_p),
    )
}

/// The angle of the rotation `r` about the unit `axis` (r is taken to be a rotation about it).
fn angle_about(r: &Rotation3<f64>, axis: &Unit<Vector3<f64>>) -> f64 {
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(r);
    2.0 * q.imag().dot(axis).atan2(q.w)
}

impl SpatialWorld {
    /// The world of `robot` with `mechanism` under `contact`, time step `dt` [s]; place it
    /// with [`Self::place`] and set its winches and loads before stepping.
    pub fn new(
        robot: &SpatialRobot,
        mechanism: &SpatialMechanism,
        contact: ContactModel,
        dt: f64,
    ) -> Self {
        let mut bodies = RigidBodySet::new();
        // The drum's and the end-effector's weights are applied on the support at their axes
        // (see the module doc and `step`); the parts keep their mass and inertia.
        let body = |part: &SpatialPart, origin: &Vector3<f64>, gravity: f64| {
            RigidBodyBuilder::dynamic()
                .can_sleep(false)
                .gravity_scale(gravity)
                .additional_mass_properties(part_mass(part, origin))
                .build()
        };
        let support = bodies.insert(body(&mechanism.support, &Vector3::zeros(), 1.0));
        let mut impulse_joints = ImpulseJointSet::new();
        let mut drums = Vec::new();
        let mut end_effectors = Vec::new();
        for (lp, parts) in robot.loops.iter().zip(&mechanism.loops) {
            let d = bodies.insert(body(&parts.drum, &lp.c_p, 0.0));
            let e = bodies.insert(body(&parts.end_effector, &parts.end_effector.com_p, 0.0));
            for (child, at_p, axis) in [
                (d, lp.c_p, lp.axis_p),
                (e, parts.end_effector.com_p, parts.ee_axis_p),
            ] {
                let joint = RevoluteJointBuilder::new(to_glam(&axis.into_inner()))
                    .local_anchor1(to_glam(&at_p))
                    .local_anchor2(Vector::ZERO)
                    .contacts_enabled(false);
                impulse_joints.insert(support, child, joint, true);
            }
            drums.push(d);
            end_effectors.push(e);
        }
        let no_colliders = ColliderSet::new();
        for h in std::iter::once(support)
            .chain(drums.iter().copied())
            .chain(end_effectors.iter().copied())
        {
            bodies[h].recompute_mass_properties_from_colliders(&no_colliders);
        }
        let params = IntegrationParameters {
            dt,
            num_solver_iterations: 1,
            // The joints carry only the parts' inertial loads (see the module doc): 2 joint
            // iterations settle every scene's poses as closely as 8 (tests/spatial_sim.rs),
            // in 0.9 of the time. The dynamic run sets the planar world's 8
            // ([`Self::set_joint_iterations`]).
            num_internal_pgs_iterations: 2,
            ..Default::default()
        };
        let n = robot.loops.len();
        let cables = robot
            .cables
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let strand = robot.loops.iter().enumerate().find_map(|(j, lp)| {
                    let side = lp.strands.iter().position(|&s| s == i)?;
                    Some((j, lp, if side == 0 { 1.0 } else { -1.0 }))
                });
                let end = match (strand, contact) {
                    (None, _) => End::Support,
                    (Some((drum, lp, sigma)), ContactModel::Fixed) => End::FixedStrand {
                        drum,
                        sigma_r: sigma * lp.radius,
                    },
                    (Some((drum, lp, sigma)), ContactModel::Wrap) => End::OnDrum {
                        drum,
                        sigma,
                        c_p: lp.c_p,
                        axis_p: lp.axis_p,
                        radius: lp.radius,
                    },
                };
                Cable3 {
                    name: c.name.clone(),
                    a_b: c.a_b,
                    b_p: c.b_p,
                    end,
                    // The pulley's numbers from the scene; its geometry is this module's.
                    pulley: c
                        .pulley
                        .as_ref()
                        .map(|p| Groove::new(p.axis_b, p.reference_b, p.radius)),
                }
            })
            .collect();
        Self {
            robot: robot.clone(),
            mechanism: mechanism.clone(),
            cables,
            rapier: Rapier::new(bodies, impulse_joints, params, to_glam(&robot.g_b)),
            support,
            drums,
            end_effectors,
            rest: vec![0.0; robot.cables.len()],
            winch_rate: vec![0.0; robot.cables.len()],
            previous_lengths: None,
            load: vec![0.0; n],
            phi: vec![0.0; n],
            psi: vec![0.0; n],
            element_damping: true,
            time: 0.0,
            steps: 0,
        }
    }

    /// Places every body at `config`, at rest.
    pub fn place(&mut self, config: &Config3) {
        let rot = config.rot_bp;
        let handles = self.handles();
        let b = &mut self.rapier.bodies;
        b[self.support].set_position(pose(&config.p_b, &rot), true);
        for (j, (lp, parts)) in self
            .robot
            .loops
            .iter()
            .zip(&self.mechanism.loops)
            .enumerate()
        {
            let phi = config.phi.get(j).copied().unwrap_or(0.0);
            let psi = config.psi.get(j).copied().unwrap_or(0.0);
            let rd = rot * Rotation3::from_axis_angle(&lp.axis_p, phi);
            let re = rot * Rotation3::from_axis_angle(&parts.ee_axis_p, psi);
            b[self.drums[j]].set_position(pose(&(config.p_b + rot * lp.c_p), &rd), true);
            let ee_b = config.p_b + rot * parts.end_effector.com_p;
            b[self.end_effectors[j]].set_position(pose(&ee_b, &re), true);
            self.phi[j] = phi;
            self.psi[j] = psi;
        }
        for h in handles {
            b[h].set_linvel(Vector::ZERO, true);
            b[h].set_angvel(Vector::ZERO, true);
        }
        self.previous_lengths = None;
    }

    fn handles(&self) -> Vec<RigidBodyHandle> {
        std::iter::once(self.support)
            .chain(self.drums.iter().copied())
            .chain(self.end_effectors.iter().copied())
            .collect()
    }

    /// Sets every body's linear and angular damping [1/s].
    pub fn set_damping(&mut self, damping: f64) {
        for h in self.handles() {
            self.rapier.bodies[h].set_linear_damping(damping);
            self.rapier.bodies[h].set_angular_damping(damping);
        }
    }

    /// Stops every body (kinetic damping).
    pub fn stop(&mut self) {
        for h in self.handles() {
            self.rapier.bodies[h].set_linvel(Vector::ZERO, true);
            self.rapier.bodies[h].set_angvel(Vector::ZERO, true);
        }
    }

    /// The winches' unstretched lengths, the winches at rest.
    pub fn set_rest_lengths(&mut self, rest: &[f64]) {
        self.rest = rest.to_vec();
        self.winch_rate.iter_mut().for_each(|r| *r = 0.0);
    }

    /// The winches' unstretched lengths L_i [m] and their rates L̇_i [m/s] while they run.
    pub fn set_winches(&mut self, rest: &[f64], rate: &[f64]) {
        self.rest = rest.to_vec();
        self.winch_rate = rate.to_vec();
    }

    /// The joints' solver iterations (2 by default; see [`Self::new`]).
    pub fn set_joint_iterations(&mut self, iterations: usize) {
        self.rapier.params.num_internal_pgs_iterations = iterations;
    }

    /// The time step [s].
    pub fn timestep(&self) -> f64 {
        self.rapier.params.dt
    }

    /// Sets the time step [s].
    pub fn set_timestep(&mut self, dt: f64) {
        self.rapier.params.dt = dt;
    }

    /// Turns the cables' and the gears' damping on (as the scene gives it) or off.
    pub fn set_element_damping(&mut self, on: bool) {
        self.element_damping = on;
    }

    /// The mechanical energy of the current state ([`Energy`], as in the plane).
    pub fn energy(&self) -> Result<Energy, SimError> {
        let config = self.config();
        let b = &self.rapier.bodies;
        let kinetic = self.handles().iter().map(|h| b[*h].kinetic_energy()).sum();
        let s = &b[self.support];
        let mut gravity = -s.mass() * self.robot.g_b.dot(&from_glam(s.center_of_mass()));
        for parts in &self.mechanism.loops {
            for part in [&parts.drum, &parts.end_effector] {
                let at_b = config.p_b + config.rot_bp * part.com_p;
                gravity -= part.mass * self.robot.g_b.dot(&at_b);
            }
        }
        let cables = self
            .lengths(&config)?
            .iter()
            .zip(&self.rest)
            .zip(&self.robot.cables)
            .map(|((l, rest), c)| {
                let stretch = l - rest;
                if stretch > 0.0 {
                    0.5 * tendon_stiffness(c, *rest) * stretch * stretch
                } else {
                    0.0
                }
            })
            .sum();
        let errors = self.gear_errors(&config);
        let gear = errors
            .iter()
            .zip(&self.mechanism.loops)
            .map(|(e, parts)| 0.5 * parts.gear_stiffness * e * e)
            .sum();
        let load = -self
            .load
            .iter()
            .zip(&config.psi)
            .map(|(tau, psi)| tau * psi)
            .sum::<f64>();
        Ok(Energy {
            kinetic,
            gravity,
            cables,
            gear,
            load,
        })
    }

    /// Each loop's gear error ψ_j − n_j φ_j at `config` [rad].
    pub fn gear_errors(&self, config: &Config3) -> Vec<f64> {
        self.mechanism
            .loops
            .iter()
            .enumerate()
            .map(|(j, parts)| config.psi[j] - parts.gear_ratio * config.phi[j])
            .collect()
    }

    /// Each loop's gear ratio n_j.
    pub fn gear_ratios(&self) -> Vec<f64> {
        self.mechanism.loops.iter().map(|l| l.gear_ratio).collect()
    }

    pub fn rest_lengths(&self) -> &[f64] {
        &self.rest
    }

    /// The loop loads: δt for every loop (through the load moment on its end-effector).
    pub fn set_delta_t(&mut self, delta_t: f64) {
        self.set_loads(&Loads::every(delta_t));
    }

    /// Each loop's own δt_j (`loads`), through the load moment on its end-effector.
    pub fn set_loads(&mut self, loads: &Loads) {
        for (j, lp) in self.robot.loops.iter().enumerate() {
            let n = self.mechanism.loops[j].gear_ratio;
            self.load[j] = LoadMoment::for_delta_t(loads.of(j), lp.radius, n).on_end_effector;
        }
    }

    /// The current configuration.
    pub fn config(&self) -> Config3 {
        let b = &self.rapier.bodies[self.support];
        Config3 {
            p_b: from_glam(b.translation()),
            rot_bp: rot_from_glam(b.rotation()),
            phi: self.phi.clone(),
            psi: self.psi.clone(),
        }
    }

    /// ℓ_i of every cable at `config`; [`SimError::NoTangent`] (its pose left for the caller
    /// to name) where a drum strand has no tangent line.
    pub fn lengths(&self, config: &Config3) -> Result<Vec<f64>, SimError> {
        Ok(self.lines(config)?.iter().map(|g| g.length).collect())
    }

    /// Where each cable pulls and which way with the support level at `p_b` and the drums at
    /// their reference (`None` for a strand without a tangent line there).
    pub fn lines_at(&self, p_b: &Vector3<f64>) -> Vec<Option<(Vector3<f64>, Vector3<f64>)>> {
        let phi = vec![0.0; self.robot.loops.len()];
        self.cables
            .iter()
            .map(|c| {
                c.geometry(p_b, &Rotation3::identity(), &phi)
                    .map(|g| (g.point_b, g.u_b))
            })
            .collect()
    }

    /// Each cable's geometry at `config`, or the strand that has no tangent line.
    fn lines(&self, config: &Config3) -> Result<Vec<Geometry3>, SimError> {
        self.cables
            .iter()
            .map(|c| {
                c.geometry(&config.p_b, &config.rot_bp, &config.phi)
                    .ok_or_else(|| SimError::NoTangent {
                        what: "a pose".into(),
                        strand: c.name.clone(),
                        over_pulley: c.pulley.is_some(),
                    })
            })
            .collect()
    }

    /// The force elements at the current state (no step).
    pub fn evaluate(&self) -> Result<Report3, SimError> {
        self.evaluate_at(&self.config())
    }

    /// The force elements at `config`, the current configuration.
    fn evaluate_at(&self, config: &Config3) -> Result<Report3, SimError> {
        let dt = self.rapier.params.dt;
        let lines = self.lines(config)?;
        let lengths: Vec<f64> = lines.iter().map(|g| g.length).collect();
        let tensions: Vec<f64> = self
            .robot
            .cables
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let rate = self
                    .previous_lengths
                    .as_ref()
                    .map_or(0.0, |prev| (lengths[i] - prev[i]) / dt)
                    - self.winch_rate[i];
                let stretch = lengths[i] - self.rest[i];
                let damping = if self.element_damping { c.damping } else { 0.0 };
                tendon_tension(tendon_stiffness(c, self.rest[i]), damping, stretch, rate)
            })
            .collect();
        let pulls: Vec<Pull3> = lines
            .iter()
            .zip(&tensions)
            .map(|(g, &tension)| Pull3 {
                length: g.length,
                tension,
                point_b: g.point_b,
                u_b: g.u_b,
                drum_couple: g.drum_arm * tension,
            })
            .collect();
        let bodies = &self.rapier.bodies;
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for (m, at_b) in self.weights(config) {
            force += self.robot.g_b * m;
            moment += (at_b - config.p_b).cross(&(self.robot.g_b * m));
        }
        for p in &pulls {
            force += p.u_b * p.tension;
            moment += (p.point_b - config.p_b).cross(&(p.u_b * p.tension));
        }
        let mut residual = vec![force.x, force.y, force.z, moment.x, moment.y, moment.z];
        let (drum_moments, ee_moments) = self.axial_moments(config, &pulls);
        residual.extend(drum_moments);
        residual.extend(ee_moments);
        let kinetic_energy = self
            .handles()
            .iter()
            .map(|h| bodies[*h].kinetic_energy())
            .sum();
        Ok(Report3 {
            pulls,
            residual,
            kinetic_energy,
        })
    }

    /// Each part's mass and where its weight acts, frame b: the support's at its centre of mass
    /// (rapier's gravity), each drum's and end-effector's on the support at its axis.
    fn weights(&self, config: &Config3) -> Vec<(f64, Vector3<f64>)> {
        let s = &self.rapier.bodies[self.support];
        let mut w = vec![(s.mass(), from_glam(s.center_of_mass()))];
        for parts in &self.mechanism.loops {
            for part in [&parts.drum, &parts.end_effector] {
                w.push((part.mass, config.p_b + config.rot_bp * part.com_p));
            }
        }
        w
    }

    /// Each drum's and end-effector's moment about its axis from the strands, the gear (static
    /// part) and the load [N·m].
    fn axial_moments(&self, config: &Config3, pulls: &[Pull3]) -> (Vec<f64>, Vec<f64>) {
        let mut drum = Vec::new();
        let mut ee = Vec::new();
        for (j, (lp, parts)) in self
            .robot
            .loops
            .iter()
            .zip(&self.mechanism.loops)
            .enumerate()
        {
            let m: f64 = lp.strands.iter().map(|&i| pulls[i].drum_couple).sum();
            let e = config.psi[j] - parts.gear_ratio * config.phi[j];
            let tau = -parts.gear_stiffness * e;
            drum.push(m - parts.gear_ratio * tau);
            ee.push(tau + self.load[j]);
        }
        (drum, ee)
    }

    /// One time step; returns the report of the state it started from.
    pub fn step(&mut self) -> Result<Report3, SimError> {
        let config = self.config();
        let report = self.evaluate_at(&config)?;
        let handles = self.handles();
        let dt = self.rapier.params.dt;
        let weights = self.weights(&config);
        {
            let bodies = &mut self.rapier.bodies;
            for &h in &handles {
                bodies[h].reset_forces(true);
                bodies[h].reset_torques(true);
            }
            let s = self.support;
            for (m, at_b) in weights.iter().skip(1) {
                let w = self.robot.g_b * *m;
                bodies[s].add_force_at_point(to_glam(&w), to_glam(at_b), true);
            }
            // Every pull acts on the support where the cable pulls (B_i, or T_i on the drum:
            // the bearing at the axis carries its force and its moment across the axis), and
            // a strand's moment about its drum's axis moves to the drum — no steady load
            // through rapier's joint.
            for (i, p) in report.pulls.iter().enumerate() {
                let f = p.u_b * p.tension;
                bodies[s].add_force_at_point(to_glam(&f), to_glam(&p.point_b), true);
                if let Some(j) = self.cables[i].drum() {
                    let k_b = config.rot_bp * self.robot.loops[j].axis_p.into_inner();
                    let couple = k_b * p.drum_couple;
                    bodies[self.drums[j]].add_torque(to_glam(&couple), true);
                    bodies[s].add_torque(to_glam(&(-couple)), true);
                }
            }
            for (j, (lp, parts)) in self
                .robot
                .loops
                .iter()
                .zip(&self.mechanism.loops)
                .enumerate()
            {
                let kd = config.rot_bp * lp.axis_p.into_inner();
                let ke = config.rot_bp * parts.ee_axis_p.into_inner();
                let (d, e) = (self.drums[j], self.end_effectors[j]);
                let wd = from_glam(bodies[d].angvel()) - from_glam(bodies[s].angvel());
                let we = from_glam(bodies[e].angvel()) - from_glam(bodies[s].angvel());
                let gear = GearCoupling {
                    ratio: parts.gear_ratio,
                    stiffness: parts.gear_stiffness,
                    damping: if self.element_damping {
                        parts.gear_damping
                    } else {
                        0.0
                    },
                };
                let torques = gear.torques(config.psi[j], config.phi[j], we.dot(&ke), wd.dot(&kd));
                let on_ee = ke * (torques.end_effector + self.load[j]);
                let on_drum = kd * torques.drum;
                bodies[e].add_torque(to_glam(&on_ee), true);
                bodies[d].add_torque(to_glam(&on_drum), true);
                bodies[s].add_torque(to_glam(&(-on_ee - on_drum)), true);
            }
        }
        self.previous_lengths = Some(report.pulls.iter().map(|p| p.length).collect());
        let r = &mut self.rapier;
        r.step();
        // Unwrapped relative angles.
        let rs = rot_from_glam(r.bodies[self.support].rotation());
        for (j, (lp, parts)) in self
            .robot
            .loops
            .iter()
            .zip(&self.mechanism.loops)
            .enumerate()
        {
            let rd = rs.inverse() * rot_from_glam(r.bodies[self.drums[j]].rotation());
            let re = rs.inverse() * rot_from_glam(r.bodies[self.end_effectors[j]].rotation());
            let a = angle_about(&rd, &lp.axis_p);
            self.phi[j] += wrap_angle(a - wrap_angle(self.phi[j]));
            let a = angle_about(&re, &parts.ee_axis_p);
            self.psi[j] += wrap_angle(a - wrap_angle(self.psi[j]));
        }
        self.time += dt;
        self.steps += 1;
        let p = r.bodies[self.support].translation();
        if !(p.is_finite() && report.kinetic_energy.is_finite()) {
            return Err(SimError::Diverged {
                time: self.time,
                step: self.steps,
            });
        }
        Ok(report)
    }

    pub fn steps(&self) -> usize {
        self.steps
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn robot(&self) -> &SpatialRobot {
        &self.robot
    }
}

/// The tendon's stiffness with its winch at `rest` [N/m]: the cable's, or E·A / `rest` for one
/// given by its modulus and section (written here, not taken from the statics' cable, so that
/// the simulation's constitutive law is its own).
fn tendon_stiffness(c: &crate::model::spatial::SpatialCable, rest: f64) -> f64 {
    c.axial.map_or(c.stiffness, |ea| ea / rest)
}
