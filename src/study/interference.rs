//! Interference along a study: each path sample and δt checked once, for Approach 1's pose and
//! for the simulation's settled pose, and each instant of a dynamic run.

use super::{DynamicSample, PathStudy, SimStudy};
use crate::model::interference::Checker;

/// What interferes, per δt track (study order) and sample (path order).
#[derive(Debug, Clone, PartialEq)]
pub struct PathInterference {
    /// At Approach 1's θ (drum and end-effector at their reference); `None` without a physical
    /// equilibrium.
    pub analytic: Vec<Vec<Option<Vec<String>>>>,
    /// At the simulation's settled configuration (with its φ and ψ), when it ran.
    pub sim: Option<Vec<Vec<Vec<String>>>>,
}

/// One interfering pose: δt [N], sample index and the pairs.
pub type Hit<'a> = (f64, usize, &'a [String]);

impl PathInterference {
    /// Every interfering pose of Approach 1, in study then path order.
    pub fn analytic_hits<'a>(&'a self, study: &PathStudy) -> Vec<Hit<'a>> {
        hits(
            study,
            self.analytic.iter().map(|t| t.iter().map(|c| c.as_deref())),
        )
    }

    /// Every interfering settled pose of the simulation.
    pub fn sim_hits<'a>(&'a self, study: &PathStudy) -> Vec<Hit<'a>> {
        match &self.sim {
            Some(sim) => hits(
                study,
                sim.iter().map(|t| t.iter().map(|c| Some(c.as_slice()))),
            ),
            None => Vec::new(),
        }
    }
}

fn hits<'a, T, C>(study: &PathStudy, tracks: T) -> Vec<Hit<'a>>
where
    T: Iterator<Item = C>,
    C: Iterator<Item = Option<&'a [String]>>,
{
    let mut out = Vec::new();
    for (track, cells) in study.loaded.iter().zip(tracks) {
        for (k, c) in cells.enumerate() {
            if let Some(list) = c.filter(|l| !l.is_empty()) {
                out.push((track.delta_t, k, list));
            }
        }
    }
    out
}

/// Checks every sample of every δt track of a run.
pub fn path_interference(
    checker: &Checker,
    study: &PathStudy,
    sim: Option<&SimStudy>,
) -> PathInterference {
    let analytic = study
        .loaded
        .iter()
        .map(|t| {
            t.answers
                .iter()
                .map(|a| a.theta1().map(|th| checker.check(&a.p_b, th, 0.0, 0.0)))
                .collect()
        })
        .collect();
    let sim = sim.map(|s| {
        s.loaded
            .iter()
            .map(|t| {
                t.samples
                    .iter()
                    .map(|r| {
                        let c = &r.config;
                        checker.check(&c.p_b, c.theta, c.phi, c.psi)
                    })
                    .collect()
            })
            .collect()
    });
    PathInterference { analytic, sim }
}

/// Checks every recorded instant of a dynamic run at its simulated configuration.
pub fn dynamic_interference(checker: &Checker, samples: &[DynamicSample]) -> Vec<Vec<String>> {
    samples
        .iter()
        .map(|d| {
            let c = &d.row.config;
            checker.check(&c.p_b, c.theta, c.phi, c.psi)
        })
        .collect()
}
