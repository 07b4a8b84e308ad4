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

use super::pose::{Models, solve_query};
use crate::model::angle_diff;
use crate::scene::{ContactModel, Scene};
use crate::sim::{Config, LoadMoment, Settler, SimError};
use nalgebra::Vector2;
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
    /// θ + ψ − ψ_d, wrapped to (−π, π] [rad].
    pub ee_error: f64,
    /// |P − p| [m].
    pub p_error: f64,
    /// θ of the support [rad].
    pub theta: f64,
    /// Settled (kinetic energy and residual below the scene's thresholds).
    pub settled: bool,
    /// Cables with no tension at the end.
    pub slack: Vec<String>,
}

/// One path sample, one load, one method.
#[derive(Debug, Clone, PartialEq)]
pub struct CompensationRow {
    /// Normalised arc length.
    pub s: f64,
    /// Target position of P, frame b [m].
    pub p_b: Vector2<f64>,
    /// The via point's name when the row is at one.
    pub via: Option<String>,
    /// [N]
    pub delta_t: f64,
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

impl CompensationRow {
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
pub struct Compensation {
    pub rows: Vec<CompensationRow>,
    /// The simulation's contact model, and the statics model of the `approach1` method.
    pub contact: ContactModel,
}

/// Computes one method's commands and the configuration it predicts; Approach 1 under the
/// contact model `contact` (the simulation's).
fn command(
    scene: &Scene,
    contact: ContactModel,
    settler: &Settler,
    p_b: &Vector2<f64>,
    delta_t: f64,
    ee_desired: f64,
    method: Method,
) -> Result<(Vec<f64>, Config), String> {
    let mech = scene
        .mechanism
        .as_ref()
        .ok_or("the scene has no [mechanism]")?;
    let n = mech.gear_ratio;
    let world = settler.world();
    let rigid = |theta: f64| {
        let phi = (ee_desired - theta) / n;
        let at = Config {
            p_b: *p_b,
            theta,
            phi,
            psi: n * phi,
        };
        (world.lengths(&at), at)
    };
    if method == Method::Naive {
        return Ok(rigid(0.0));
    }
    let query = solve_query(&scene.robot, Models::with_approach2(contact), p_b, delta_t)
        .map_err(|e| e.to_string())?;
    let loaded = &query.loaded;
    let why = || {
        if loaded.slack.is_empty() {
            "no taut stable equilibrium".to_string()
        } else {
            format!("no taut equilibrium ({} slack)", loaded.slack.join(", "))
        }
    };
    match method {
        Method::Approach2 => {
            let theta = loaded.theta2().ok_or_else(why)?;
            Ok(rigid(theta))
        }
        _ => {
            let eq = loaded.equilibrium().ok_or_else(why)?;
            let radius = scene.robot.loops[0].radius;
            let tau = LoadMoment::for_delta_t(delta_t, radius, n).on_end_effector;
            let deflection = tau / mech.gear_stiffness;
            let psi = ee_desired - eq.theta;
            let at = Config {
                p_b: *p_b,
                theta: eq.theta,
                phi: (psi - deflection) / n,
                psi,
            };
            let rest = world
                .lengths(&at)
                .iter()
                .zip(&eq.tensions)
                .zip(&scene.robot.cables)
                .map(|((l, t), c)| l - t / c.stiffness)
                .collect();
            Ok((rest, at))
        }
    }
}

/// Runs the compensation study of the scene's `[compensate]` section: every sample, every
/// load, every method, each command settled in the simulation under `contact`, Approach 1's
/// commands computed with the same contact model. `progress` is called once per row (from any
/// thread).
pub fn run_compensation(
    scene: &Scene,
    contact: ContactModel,
    progress: crate::Progress,
) -> Result<Compensation, SimError> {
    run_compensation_with(scene, contact, contact, progress)
}

/// [`run_compensation`] with Approach 1's commands computed under `statics` while the
/// simulation runs under `contact` (to measure what the wrong model costs: the paper's anchors
/// in a simulation of the real drum). The report names the methods by `contact`.
pub fn run_compensation_with(
    scene: &Scene,
    contact: ContactModel,
    statics: ContactModel,
    progress: crate::Progress,
) -> Result<Compensation, SimError> {
    let mech = scene.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
    let settings = &scene.compensate;
    let path = crate::model::Path {
        samples: settings.samples.get(),
        ..scene.path.clone()
    };
    // The samples and the via points, merged by arc length (a via point that falls on a sample
    // names it).
    let mut stops: Vec<(f64, Vector2<f64>, Option<String>)> =
        path.sample().iter().map(|x| (x.s, x.p_b, None)).collect();
    for ((s, p_b), name) in path.via_s().iter().zip(&path.via_b).zip(&path.via_names) {
        match stops.iter_mut().find(|x| (x.0 - s).abs() < 1e-12) {
            Some(x) => x.2 = Some(name.clone()),
            None => stops.push((*s, *p_b, Some(name.clone()))),
        }
    }
    stops.sort_by(|a, b| a.0.total_cmp(&b.0));
    let tasks: Vec<(f64, Method)> = scene
        .compensate_delta_t()
        .values()
        .into_iter()
        .flat_map(|d| Method::ALL.map(|m| (d, m)))
        .collect();
    // One settler per task; each task settles its samples in path order.
    let per_task = tasks
        .par_iter()
        .map(|&(delta_t, method)| {
            let mut settler = Settler::new(&scene.robot, mech, &scene.simulation, contact)?;
            let mut rows = Vec::with_capacity(stops.len());
            for (s, p_b, via) in &stops {
                let ee_desired = settings.ee_at(*s);
                let cmd = command(scene, statics, &settler, p_b, delta_t, ee_desired, method);
                let (rest_lengths, outcome) = match cmd {
                    Ok((rest, _predicted)) => {
                        let n = mech.gear_ratio;
                        let start = Config {
                            p_b: *p_b,
                            theta: 0.0,
                            phi: ee_desired / n,
                            psi: ee_desired,
                        };
                        let settled = settler.settle_commanded(&rest, &start, delta_t)?;
                        let c = settled.config;
                        let measured = Measured {
                            ee_error: angle_diff(c.theta + c.psi, ee_desired),
                            p_error: (c.p_b - p_b).norm(),
                            theta: c.theta,
                            settled: settled.settled,
                            slack: settled.slack,
                        };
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
                    delta_t,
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
    })
}

/// Rows `cableloop compensate` writes for a scene, at most (for the progress bar).
pub fn compensation_rows(scene: &Scene) -> usize {
    (scene.compensate.samples.get() + scene.path.via_b.len())
        * scene.compensate_delta_t().len()
        * Method::ALL.len()
}
