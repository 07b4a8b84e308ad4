//! The spatial dynamic mode: the planar run ([`crate::sim::dynamic`]) on the rapier3d MP.
//!
//! The same laws, shared with the planar run: P along the path segment by segment at rest at
//! every via point (cycloidal, [`run_phase`], with the scene's `dynamic.dwell`), every
//! end-effector turned `dynamic.ee_turns` out and back relative to the support
//! ([`ee_law`]), the winch lengths from a feed-forward table settled by the simulation itself
//! ([`FeedForward`], [`FEEDFORWARD_POINTS`] poses under the run's δt, from the end back to
//! the start, relabelled to the start's drum angles), each loop's differential σ r ψ/n added to its strands, and the cable damping
//! acting on ℓ̇ − L̇. No analytic orientation enters.

use super::settle::{Settled3, Settler3};
use super::world::Config3;
use crate::model::path;
use crate::model::spatial::{SpatialMechanism, SpatialRobot};
use crate::model::{ContactModel, Loads};
use crate::scene::{Dynamic, Simulation};
use crate::sim::SimError;
use crate::sim::dynamic::{Clock, Entry, FEEDFORWARD_POINTS, FeedForward, ee_law, run_phase};
use nalgebra::Vector3;

/// Joint iterations during the run: the planar world's (the parts' inertial loads pass through
/// the joints while the MP accelerates; the settling's 2 are for a body at rest).
const DYNAMIC_JOINT_ITERATIONS: usize = 8;

/// One recorded instant of the spatial dynamic run.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicRow3 {
    /// Simulated time [s].
    pub time: f64,
    /// Commanded normalised arc length.
    pub s: f64,
    /// P is resting at a via point.
    pub resting: bool,
    /// Commanded P, frame b [m].
    pub p_cmd_b: Vector3<f64>,
    /// Each end-effector's commanded rotation relative to the support, counted like the
    /// measured ψ (from the settled start's) [rad].
    pub psi_cmd: Vec<f64>,
    /// Measured configuration (P, ^bR_p, φ, ψ).
    pub config: Config3,
    /// Tensions [N].
    pub tensions: Vec<f64>,
    /// Each loop's measured t_second − t_first [N].
    pub delta_t_measured: Vec<f64>,
    /// Each loop's gear error ψ − n φ [rad].
    pub gear_error: Vec<f64>,
    /// Kinetic energy [J].
    pub kinetic_energy: f64,
    /// Unstretched winch lengths [m].
    pub rest_lengths: Vec<f64>,
    /// Where each cable pulls on the MP, frame b [m].
    pub pull_points_b: Vec<Vector3<f64>>,
}

/// Runs the dynamic mode of a spatial robot along the polyline `via_b` (at least 2 via
/// points) under each loop's δt `loads` (the scene's `dynamic.delta_t` on every loop, or one
/// per loop); `progress` is called once per feed-forward pose and once per recorded instant
/// ([`crate::sim::dynamic::progress_units`]). Returns the rows and the settled start.
#[allow(clippy::too_many_arguments)]
pub fn run_dynamic3(
    robot: &SpatialRobot,
    mechanism: &SpatialMechanism,
    settings: &Simulation,
    dynamic: &Dynamic,
    via_b: &[Vector3<f64>],
    contact: ContactModel,
    loads: &Loads,
    progress: crate::Progress,
) -> Result<(Vec<DynamicRow3>, Settled3), SimError> {
    if via_b.len() < 2 {
        return Err(SimError::Architecture(
            "path.via: the dynamic run needs at least 2 via points".into(),
        ));
    }
    let acc = path::cumulative(via_b);
    let point_at = |s: f64| path::point_on(via_b, &acc, s);
    let delta_t = loads;
    let mut settler = Settler3::new(robot, mechanism, contact, settings, &point_at(1.0))?;
    let mut entries = Vec::with_capacity(FEEDFORWARD_POINTS);
    let mut start = None;
    for j in (0..FEEDFORWARD_POINTS).rev() {
        let s = j as f64 / (FEEDFORWARD_POINTS - 1) as f64;
        let p = point_at(s);
        let settled = match settler.settle_loaded(&p, delta_t) {
            Err(SimError::Unsettled { slack, .. }) => {
                return Err(SimError::Unsettled {
                    what: format!(
                        "the dynamic run's start table at s = {s:.3} (P = [{:.4}, {:.4}, {:.4}])",
                        p.x, p.y, p.z
                    ),
                    slack,
                });
            }
            Err(SimError::NoTangent {
                strand,
                over_pulley,
                ..
            }) => {
                return Err(SimError::NoTangent {
                    over_pulley,
                    what: format!(
                        "the dynamic run's start table at s = {s:.3} (P = [{:.4}, {:.4}, {:.4}], \
                         δt = {delta_t} N)",
                        p.x, p.y, p.z
                    ),
                    strand,
                });
            }
            r => r?,
        };
        entries.push(Entry {
            rest_lengths: settled.rest_lengths.clone(),
            drum_angles: settled.config.phi.clone(),
        });
        progress.tick();
        progress.go_on()?;
        start = Some(settled);
    }
    entries.reverse();
    let start = start.expect("FEEDFORWARD_POINTS > 0");
    let mut world = settler.into_world();
    world.set_damping(dynamic.body_damping.get());
    world.set_joint_iterations(DYNAMIC_JOINT_ITERATIONS);
    let dt = world.timestep();
    let strands: Vec<Option<(usize, f64)>> = (0..robot.cables.len())
        .map(|i| robot.strand_sigma_r(i))
        .collect();
    let gear_ratio: Vec<f64> = mechanism.loops.iter().map(|l| l.gear_ratio).collect();
    let mut feed = FeedForward::new(entries, &strands, &start.config.phi, &gear_ratio, dt);
    let clock = Clock::new(dynamic, via_b.len(), dt);
    let via_s = path::normalised(via_b);
    let mut rows = Vec::with_capacity(clock.rows());
    for k in 0..=clock.steps {
        let time = clock.time(k);
        let phase = run_phase(time, dynamic.duration.get(), dynamic.dwell.get(), &via_s);
        let psi = ee_law(phase.tau, dynamic.ee_turns.get());
        let (rest, rate) = feed.winches(phase.s, psi);
        world.set_winches(&rest, &rate);
        // A row is the state an instant starts from: the report a step returns is of that
        // state; the last instant is evaluated without a step.
        let config = clock.recorded(k).then(|| world.config());
        let report = if k < clock.steps {
            world.step()?
        } else {
            world.evaluate()?
        };
        if let Some(config) = config {
            let tensions = report.tensions();
            rows.push(DynamicRow3 {
                time,
                s: phase.s,
                resting: phase.resting,
                p_cmd_b: point_at(phase.s),
                psi_cmd: start.config.psi.iter().map(|p0| p0 + psi).collect(),
                delta_t_measured: robot
                    .loops
                    .iter()
                    .map(|lp| tensions[lp.strands[1]] - tensions[lp.strands[0]])
                    .collect(),
                gear_error: world.gear_errors(&config),
                kinetic_energy: report.kinetic_energy,
                pull_points_b: report.pulls.iter().map(|p| p.point_b).collect(),
                tensions,
                rest_lengths: rest,
                config,
            });
            progress.tick();
            progress.go_on()?;
        }
    }
    Ok((rows, start))
}
