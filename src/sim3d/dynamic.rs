//! The spatial dynamic mode: the planar run's laws ([`crate::sim::dynamic`], written once) on
//! the rapier3d MP: P along the path at rest at every via point ([`run_phase`]), every
//! end-effector turned `dynamic.ee_turns` out and back relative to the support ([`ee_law`]),
//! the winch lengths from the feed-forward table settled by the simulation itself
//! ([`crate::sim::dynamic::FeedForward`]), each loop's differential σ r ψ/n added to its
//! strands, and the cable damping acting on ℓ̇ − L̇. No analytic orientation enters.
//!
//! [`run_phase`]: crate::sim::dynamic::run_phase
//! [`ee_law`]: crate::sim::dynamic::ee_law

use super::settle::{Settled3, Settler3};
use super::world::{Config3, SpatialWorld};
use crate::model::Loads;
use crate::sim::SimError;
use crate::sim::dynamic::{Drive, Driven, Drives, Entry, Instant};
use nalgebra::{SVector, Vector3};

/// Joint iterations during the run: the planar world's (the parts' inertial loads pass through
/// the joints while the MP accelerates; the settling's 2 are for a body at rest).
const DYNAMIC_JOINT_ITERATIONS: usize = 8;

/// The spatial settler's table: a pose that does not settle, or whose strand has no tangent
/// line, names the table's s and P.
impl Drive for Settler3 {
    type Config = Config3;
    type Settled = Settled3;
    type World = SpatialWorld;
    fn table_entry<const N: usize>(
        &mut self,
        s: f64,
        p_b: &SVector<f64, N>,
        loads: &Loads,
    ) -> Result<(Entry, Settled3), SimError> {
        let p = Vector3::new(p_b[0], p_b[1], p_b[2]);
        let settled = match self.settle_loaded(&p, loads) {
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
                         δt = {loads} N)",
                        p.x, p.y, p.z
                    ),
                    strand,
                });
            }
            r => r?,
        };
        let entry = Entry {
            rest_lengths: settled.rest_lengths.clone(),
            drum_angles: settled.config.phi.clone(),
        };
        Ok((entry, settled))
    }
    fn settle_taut<const N: usize>(
        &mut self,
        p_b: &SVector<f64, N>,
        loads: &Loads,
        what: String,
    ) -> Result<Config3, SimError> {
        let settled = self.settle_loaded(&Vector3::new(p_b[0], p_b[1], p_b[2]), loads)?;
        if !settled.slack.is_empty() {
            let slack = settled.slack;
            return Err(SimError::Unsettled { what, slack });
        }
        Ok(settled.config)
    }
    fn start_psi(start: &Settled3) -> Vec<f64> {
        start.config.psi.clone()
    }
    fn into_settled(self) -> SpatialWorld {
        self.into_world()
    }
    fn into_run(self, body_damping: f64) -> SpatialWorld {
        let mut world = self.into_world();
        world.set_damping(body_damping);
        world.set_joint_iterations(DYNAMIC_JOINT_ITERATIONS);
        world
    }
}

impl Driven for SpatialWorld {
    type Config = Config3;
    type Point = Vector3<f64>;
    fn timestep(&self) -> f64 {
        SpatialWorld::timestep(self)
    }
    fn drives(&self) -> Drives {
        let robot = self.robot();
        Drives {
            strands: (0..robot.cables.len())
                .map(|i| robot.strand_sigma_r(i))
                .collect(),
            gear_ratio: self.gear_ratios(),
            loops: robot.loops.iter().map(|lp| lp.strands).collect(),
        }
    }
    fn set_winches(&mut self, rest: &[f64], rate: &[f64]) {
        SpatialWorld::set_winches(self, rest, rate);
    }
    fn instant(&mut self, record: bool, last: bool) -> Result<Option<Instant<Self>>, SimError> {
        // A step's report is of the state it starts from; the last instant is evaluated
        // without one.
        let config = record.then(|| self.config());
        let report = if last { self.evaluate()? } else { self.step()? };
        Ok(config.map(|config| Instant {
            config,
            tensions: report.tensions(),
            kinetic_energy: report.kinetic_energy,
            pull_points_b: report.pulls.iter().map(|p| p.point_b).collect(),
        }))
    }
    fn gear_errors(&self, config: &Config3) -> Vec<f64> {
        SpatialWorld::gear_errors(self, config)
    }
}
