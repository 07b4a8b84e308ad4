//! Model-based compensation: the motor commands that put the end-effector at a desired absolute
//! orientation, computed three ways and each run in the simulation.
//!
//! The end-effector's absolute orientation is θ + ψ, ψ being its rotation relative to the
//! support, and the gear gives ψ = n φ + e (φ the drum's rotation relative to the support, e the
//! gear mesh deflection). The commands are the three winch lengths L_i (the loop's differential
//! is in L_1 − L_2: a strand's effective length is its free length + σ r φ). For a desired
//! orientation ψ_d at P = p and a load δt:
//!
//! - **naive**: θ assumed 0, rigid cables and gear: φ = ψ_d / n, L_i = ℓ_i(p, 0, φ);
//! - **approach2**: θ = θ₂ (Approach 2's root on the branch), φ = (ψ_d − θ₂)/n, rigid cables:
//!   L_i = ℓ_i(p, θ₂, φ) — Approach 2 gives no tensions, so it has no stretch to correct;
//! - **approach1**: θ = θ₁ and the tensions t_i of Approach 1, the gear's static deflection
//!   e = τ_L / k_g under the load torque τ_L, so φ = (ψ_d − θ₁ − e)/n, and each cable's stretch
//!   taken off: L_i = ℓ_i(p, θ₁, φ) − t_i / k_i. Approach 1's statics model is the contact
//!   model of the simulation the commands are run in: the paper's fixed anchors, or the drum
//!   (`approach1_wrap`), whose θ₁, tensions and strand lengths (free segment plus wrapped arc)
//!   are those of the physical drum.
//!
//! Each command is then held in the simulation with no correction until the MP settles, and the
//! end-effector's orientation error and P's position error are measured. Every run starts from
//! the same state whatever the method: the MP at rest at p, level, with the drum and the
//! end-effector at the naive angles (φ = ψ_d / n, ψ = ψ_d); so the simulation, not the start,
//! decides where each command puts the MP.
//!
//! **In space** the same study, one implementation ([`Compensated`] gives each dimension's
//! commands and simulation): the end-effector's absolute orientation is its angle about its
//! axis in frame b, τ_j(^bR_p) + ψ_j with τ_j the twist of the support's rotation about the
//! end-effector's axis ([`crate::model::spatial::twist_angle`]; a planar robot lifted into
//! space has τ = θ). `naive` assumes ^bR_p = I; `approach1` takes ^bR_p and the tensions of
//! the statics over SO(3) under the simulation's contact model (Approach 1's model: every
//! tension, not the orientation alone), each loop's gear deflection e_j = τ_L,j / k_g,j and each
//! cable's stretch; there is no Approach 2 in space. Every end-effector is commanded to the same
//! desired angle; a row's error is the largest over the end-effectors, the support's settled
//! tilt its rotation angle from level.

use super::pose::{Models, solve_query};
use crate::model::spatial::twist_angle;
use crate::model::{ContactModel, Loads, Path, angle_diff};
use crate::scene::{Compensate, Scene, SpatialScene};
use crate::sim::{Config, LoadMoment, Settler, SimError};
use crate::sim3d::{Config3, Settler3};
use nalgebra::{Rotation3, SVector, Vector2, Vector3};
use rayon::prelude::*;

/// How the motor commands are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Naive,
    Approach2,
    Approach1,
}

impl Method {
    /// All three, in the order of the report.
    pub const ALL: [Method; 3] = [Method::Naive, Method::Approach2, Method::Approach1];

    /// Name in compensation.csv: `naive`, `approach2`, and `approach1` or, with the drum model
    /// (`contact` = `wrap`), `approach1_wrap`.
    pub fn name(&self, contact: ContactModel) -> &'static str {
        match (self, contact) {
            (Self::Naive, _) => "naive",
            (Self::Approach2, _) => "approach2",
            (Self::Approach1, ContactModel::Fixed) => "approach1",
            (Self::Approach1, ContactModel::Wrap) => "approach1_wrap",
        }
    }
}

/// What the simulation did with one method's commands.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// The end-effector's absolute orientation minus the desired one, wrapped to (−π, π] [rad]
    /// (θ + ψ − ψ_d in the plane; in space the largest over the end-effectors).
    pub ee_error: f64,
    /// |P − p| [m].
    pub p_error: f64,
    /// θ of the support in the plane; in space its rotation angle from level (≥ 0) [rad].
    pub theta: f64,
    /// Settled (kinetic energy and residual below the scene's thresholds).
    pub settled: bool,
    /// Cables with no tension at the end.
    pub slack: Vec<String>,
}

/// One path sample, one load, one method.
#[derive(Debug, Clone, PartialEq)]
pub struct CompensationRow<const D: usize = 2> {
    /// Normalised arc length.
    pub s: f64,
    /// Target position of P, frame b [m].
    pub p_b: SVector<f64, D>,
    /// The via point's name when the row is at one.
    pub via: Option<String>,
    /// The loops' δt [N].
    pub loads: Loads,
    pub method: Method,
    /// Desired absolute end-effector orientation [rad].
    pub ee_desired: f64,
    /// The commanded winch lengths [m], when the method has an answer here.
    pub rest_lengths: Option<Vec<f64>>,
    /// The simulation's outcome, or why the method gave no command (no taut equilibrium).
    pub outcome: Result<Measured, String>,
}

/// How one row of the compensation ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Status {
    /// The command settled with every cable taut.
    Ok,
    /// The command did not settle.
    Unsettled,
    /// It settled with these cables slack.
    Slack(Vec<String>),
    /// The method gave no command here, and why (e.g. no taut equilibrium).
    NoCommand(String),
}

impl std::fmt::Display for Status {
    /// `ok`, `unsettled`, `slack C1, C3`, or why there is no command (compensation.csv's
    /// `status` column).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Ok => f.write_str("ok"),
            Self::Unsettled => f.write_str("unsettled"),
            Self::Slack(cables) => write!(f, "slack {}", cables.join(", ")),
            Self::NoCommand(why) => f.write_str(why),
        }
    }
}

impl<const D: usize> CompensationRow<D> {
    /// How the row ended.
    pub fn status(&self) -> Status {
        match &self.outcome {
            Err(why) => Status::NoCommand(why.clone()),
            Ok(m) if !m.slack.is_empty() => Status::Slack(m.slack.clone()),
            Ok(m) if !m.settled => Status::Unsettled,
            Ok(_) => Status::Ok,
        }
    }
}

/// The whole compensation study: one row per path sample or via point, load and method
/// (points inner, in path order).
#[derive(Debug, Clone, PartialEq)]
pub struct Compensation<const D: usize = 2> {
    pub rows: Vec<CompensationRow<D>>,
    /// The simulation's contact model, and the statics model of the `approach1` method.
    pub contact: ContactModel,
    /// The methods compared, in the report's order.
    pub methods: &'static [Method],
}

/// What the compensation needs of a scene in `D` dimensions: its settings and path, each
/// method's commands and the simulation that holds them. The study itself
/// ([`run_compensation`]) is written once for both.
pub trait Compensated<const D: usize>: Sync {
    /// The simulation that holds the commands.
    type Settler;
    /// The methods with an answer in this dimension.
    const METHODS: &'static [Method];
    fn settings(&self) -> &Compensate;
    /// The path, sampled as the settings ask.
    fn path(&self) -> Path<D>;
    /// The loads, each one row block.
    fn loads(&self) -> &[Loads];
    /// A simulation under `contact` (refused without a `[mechanism]`).
    fn settler(&self, contact: ContactModel) -> Result<Self::Settler, SimError>;
    /// One method's winch lengths for the desired orientation `ee_desired` at `p_b` under
    /// `loads`, Approach 1 under the contact model `statics`; why not, when it has none.
    fn command(
        &self,
        statics: ContactModel,
        settler: &Self::Settler,
        p_b: &SVector<f64, D>,
        loads: &Loads,
        ee_desired: f64,
        method: Method,
    ) -> Result<Vec<f64>, String>;
    /// Holds `rest` from the common start (level at `p_b`, drums and end-effectors at the
    /// naive angles) until the MP settles, and measures it.
    fn hold(
        &self,
        settler: &mut Self::Settler,
        rest: &[f64],
        p_b: &SVector<f64, D>,
        loads: &Loads,
        ee_desired: f64,
    ) -> Result<Measured, SimError>;
}

/// The winch lengths that hold cables of `lengths` at `tensions`: each cable's stretch
/// t_i / k_i taken off [m].
fn unstretched(
    lengths: &[f64],
    tensions: &[f64],
    stiffness: impl Iterator<Item = f64>,
) -> Vec<f64> {
    lengths
        .iter()
        .zip(tensions)
        .zip(stiffness)
        .map(|((l, t), k)| l - t / k)
        .collect()
}

/// Why a statics answer gives no command.
fn no_command(slack: &[String]) -> String {
    if slack.is_empty() {
        "no taut stable equilibrium".to_string()
    } else {
        format!("no taut equilibrium ({} slack)", slack.join(", "))
    }
}

impl Compensated<2> for Scene {
    type Settler = Settler;
    const METHODS: &'static [Method] = &Method::ALL;

    fn settings(&self) -> &Compensate {
        &self.compensate
    }

    fn path(&self) -> Path<2> {
        Path {
            samples: self.compensate.samples.get(),
            ..self.path.clone()
        }
    }

    fn loads(&self) -> &[Loads] {
        self.compensate_delta_t().loads()
    }

    fn settler(&self, contact: ContactModel) -> Result<Settler, SimError> {
        let mech = self.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
        Settler::new(&self.robot, mech, &self.simulation, contact)
    }

    fn command(
        &self,
        statics: ContactModel,
        settler: &Settler,
        p_b: &Vector2<f64>,
        loads: &Loads,
        ee_desired: f64,
        method: Method,
    ) -> Result<Vec<f64>, String> {
        let delta_t = loads.of(0);
        let mech = self
            .mechanism
            .as_ref()
            .ok_or("the scene has no [mechanism]")?;
        let n = mech.gear_ratio;
        let world = settler.world();
        let rigid = |theta: f64| {
            let phi = (ee_desired - theta) / n;
            world.lengths(&Config {
                p_b: *p_b,
                theta,
                phi,
                psi: n * phi,
            })
        };
        if method == Method::Naive {
            return Ok(rigid(0.0));
        }
        let query = solve_query(&self.robot, Models::with_approach2(statics), p_b, delta_t)
            .map_err(|e| e.to_string())?;
        let loaded = &query.loaded;
        let why = || no_command(&loaded.slack);
        match method {
            Method::Approach2 => Ok(rigid(loaded.theta2().ok_or_else(why)?)),
            _ => {
                let eq = loaded.equilibrium().ok_or_else(why)?;
                let radius = self.robot.loops[0].radius;
                let tau = LoadMoment::for_delta_t(delta_t, radius, n).on_end_effector;
                let deflection = tau / mech.gear_stiffness;
                let psi = ee_desired - eq.theta;
                let at = Config {
                    p_b: *p_b,
                    theta: eq.theta,
                    phi: (psi - deflection) / n,
                    psi,
                };
                let stiffness = self.robot.cables.iter().map(|c| c.stiffness);
                Ok(unstretched(&world.lengths(&at), &eq.tensions, stiffness))
            }
        }
    }

    fn hold(
        &self,
        settler: &mut Settler,
        rest: &[f64],
        p_b: &Vector2<f64>,
        loads: &Loads,
        ee_desired: f64,
    ) -> Result<Measured, SimError> {
        let n = self
            .mechanism
            .as_ref()
            .ok_or(SimError::NoMechanism)?
            .gear_ratio;
        let start = Config {
            p_b: *p_b,
            theta: 0.0,
            phi: ee_desired / n,
            psi: ee_desired,
        };
        let settled = settler.settle_commanded(rest, &start, loads.of(0))?;
        let c = settled.config;
        Ok(Measured {
            ee_error: angle_diff(c.theta + c.psi, ee_desired),
            p_error: (c.p_b - p_b).norm(),
            theta: c.theta,
            settled: settled.settled,
            slack: settled.slack,
        })
    }
}

impl SpatialScene {
    /// The configuration with the support at ^bR_p = `rot` and every end-effector at the
    /// absolute angle `ee_desired` about its axis, each drum where the gear puts it with the
    /// mesh deflected by `deflection[j]` (ψ_j = ee_desired − τ_j(rot), φ_j = (ψ_j − e_j)/n_j).
    fn aimed(
        &self,
        p_b: &Vector3<f64>,
        rot: Rotation3<f64>,
        ee_desired: f64,
        deflection: &[f64],
    ) -> Result<Config3, String> {
        let mech = self
            .mechanism
            .as_ref()
            .ok_or("the scene has no [mechanism]")?;
        let psi: Vec<f64> = mech
            .loops
            .iter()
            .map(|l| ee_desired - twist_angle(&rot, &l.ee_axis_p))
            .collect();
        let phi = mech
            .loops
            .iter()
            .zip(&psi)
            .zip(deflection)
            .map(|((l, psi), e)| (psi - e) / l.gear_ratio)
            .collect();
        Ok(Config3 {
            p_b: *p_b,
            rot_bp: rot,
            phi,
            psi,
        })
    }
}

impl Compensated<3> for SpatialScene {
    type Settler = Settler3;
    /// No Approach 2 in space.
    const METHODS: &'static [Method] = &[Method::Naive, Method::Approach1];

    fn settings(&self) -> &Compensate {
        &self.compensate
    }

    fn path(&self) -> Path<3> {
        SpatialScene::path(self, self.compensate.samples.get())
    }

    fn loads(&self) -> &[Loads] {
        self.compensate_delta_t().loads()
    }

    fn settler(&self, contact: ContactModel) -> Result<Settler3, SimError> {
        if self.robot.loops.is_empty() {
            return Err(SimError::Architecture(
                "compensate needs a cable loop: this robot has no end-effector to orient \
                 (add [[loops]])"
                    .into(),
            ));
        }
        let mech = self.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
        Settler3::new(&self.robot, mech, contact, &self.simulation, &self.via_b[0])
    }

    fn command(
        &self,
        statics: ContactModel,
        settler: &Settler3,
        p_b: &Vector3<f64>,
        loads: &Loads,
        ee_desired: f64,
        method: Method,
    ) -> Result<Vec<f64>, String> {
        let world = settler.world();
        let loops = self.robot.loops.len();
        let lengths = |c: &Config3| world.lengths(c).map_err(|e| e.to_string());
        if method != Method::Approach1 {
            // Naive (no Approach 2 in space: not among METHODS).
            let at = self.aimed(p_b, Rotation3::identity(), ee_desired, &vec![0.0; loops])?;
            return lengths(&at);
        }
        let mech = self
            .mechanism
            .as_ref()
            .ok_or("the scene has no [mechanism]")?;
        let answer =
            super::spatial::solve_loaded(&self.robot, statics, p_b, std::slice::from_ref(loads))
                .swap_remove(0);
        let Some(eq) = answer.physical() else {
            let slack = answer.no_physical_slack(&self.robot).unwrap_or_default();
            return Err(no_command(&slack));
        };
        let deflection: Vec<f64> = self
            .robot
            .loops
            .iter()
            .zip(&mech.loops)
            .enumerate()
            .map(|(j, (lp, parts))| {
                let tau = LoadMoment::for_delta_t(loads.of(j), lp.radius, parts.gear_ratio)
                    .on_end_effector;
                tau / parts.gear_stiffness
            })
            .collect();
        let at = self.aimed(p_b, eq.rot_bp, ee_desired, &deflection)?;
        let lengths = lengths(&at)?;
        let cables = self
            .robot
            .cables
            .iter()
            .zip(lengths.iter().zip(&eq.tensions));
        Ok(cables.map(|(c, (l, t))| c.unstretched(*l, *t)).collect())
    }

    fn hold(
        &self,
        settler: &mut Settler3,
        rest: &[f64],
        p_b: &Vector3<f64>,
        loads: &Loads,
        ee_desired: f64,
    ) -> Result<Measured, SimError> {
        let mech = self.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
        let start = Config3 {
            p_b: *p_b,
            rot_bp: Rotation3::identity(),
            phi: mech
                .loops
                .iter()
                .map(|l| ee_desired / l.gear_ratio)
                .collect(),
            psi: vec![ee_desired; mech.loops.len()],
        };
        let (settled, quiet) = settler.settle_commanded(rest, &start, loads)?;
        let c = &settled.config;
        let ee_error = mech
            .loops
            .iter()
            .zip(&c.psi)
            .map(|(l, psi)| angle_diff(twist_angle(&c.rot_bp, &l.ee_axis_p) + psi, ee_desired))
            .fold(
                0.0,
                |worst: f64, e| if e.abs() > worst.abs() { e } else { worst },
            );
        Ok(Measured {
            ee_error,
            p_error: (c.p_b - p_b).norm(),
            theta: crate::solvers::spatial::rotation_angle(&c.rot_bp),
            settled: quiet,
            slack: settled.slack,
        })
    }
}

/// Runs the compensation study of the scene's `[compensate]` section: every sample, every
/// load, every method, each command settled in the simulation under `contact`, Approach 1's
/// commands computed with the same contact model. `progress` is called once per row (from any
/// thread).
pub fn run_compensation<const D: usize, S: Compensated<D>>(
    scene: &S,
    contact: ContactModel,
    progress: crate::Progress,
) -> Result<Compensation<D>, SimError> {
    run_compensation_with(scene, contact, contact, progress)
}

/// [`run_compensation`] with Approach 1's commands computed under `statics` while the
/// simulation runs under `contact` (to measure what the wrong model costs: the paper's anchors
/// in a simulation of the real drum). The report names the methods by `contact`.
pub fn run_compensation_with<const D: usize, S: Compensated<D>>(
    scene: &S,
    contact: ContactModel,
    statics: ContactModel,
    progress: crate::Progress,
) -> Result<Compensation<D>, SimError> {
    let settings = scene.settings();
    let stops = scene.path().stops();
    let tasks: Vec<(&Loads, Method)> = scene
        .loads()
        .iter()
        .flat_map(|d| S::METHODS.iter().map(move |m| (d, *m)))
        .collect();
    // One settler per task; each task settles its samples in path order.
    let per_task = tasks
        .par_iter()
        .map(|&(loads, method)| {
            let mut settler = scene.settler(contact)?;
            let mut rows = Vec::with_capacity(stops.len());
            for (s, p_b, via) in &stops {
                let ee_desired = settings.ee_at(*s);
                let cmd = scene.command(statics, &settler, p_b, loads, ee_desired, method);
                let (rest_lengths, outcome) = match cmd {
                    Ok(rest) => {
                        let measured = scene.hold(&mut settler, &rest, p_b, loads, ee_desired)?;
                        (Some(rest), Ok(measured))
                    }
                    Err(why) => (None, Err(why)),
                };
                progress.tick();
                progress.go_on()?;
                rows.push(CompensationRow {
                    s: *s,
                    p_b: *p_b,
                    via: via.clone(),
                    loads: loads.clone(),
                    method,
                    ee_desired,
                    rest_lengths,
                    outcome,
                });
            }
            Ok(rows)
        })
        .collect::<Result<Vec<_>, SimError>>()?;
    Ok(Compensation {
        rows: per_task.into_iter().flatten().collect(),
        contact,
        methods: S::METHODS,
    })
}

/// Rows `cableloop compensate` writes for a scene, at most (for the progress bar).
pub fn compensation_rows<const D: usize, S: Compensated<D>>(scene: &S) -> usize {
    let path = scene.path();
    (path.samples + path.via_b.len()) * scene.loads().len() * S::METHODS.len()
}
