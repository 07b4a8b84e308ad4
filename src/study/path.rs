//! The scene's study: every path sample for every δt, each branch followed continuously, for
//! one statics model of Approach 1 (`cableloop run` makes two: the paper's, with Approach 2,
//! and the drum model).

use super::pose::{Models, PoseAnswer, RawPose, solve_pose, solve_raw};
use crate::model::{ContactModel, PathSample};
use crate::scene::Scene;
use crate::solvers::ArchitectureError;
use rayon::prelude::*;

/// One δt along the whole path.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    pub delta_t: f64,
    /// One answer per path sample, in path order.
    pub answers: Vec<PoseAnswer>,
}

/// One via point, solved at the via point itself (not at the nearest sample).
#[derive(Debug, Clone, PartialEq)]
pub struct ViaResult {
    pub name: String,
    /// Normalised arc length of the via point.
    pub s: f64,
    /// δt = 0.
    pub natural: PoseAnswer,
    /// One per study δt, in study order.
    pub loaded: Vec<PoseAnswer>,
}

/// The path study of one statics model.
#[derive(Debug, Clone, PartialEq)]
pub struct PathStudy {
    /// Approach 1's statics model.
    pub contact: ContactModel,
    pub samples: Vec<PathSample>,
    /// δt = 0, the natural inclination θ_n.
    pub natural: Track,
    /// One per study δt, in study order.
    pub loaded: Vec<Track>,
    pub via: Vec<ViaResult>,
}

/// Follows one δt (column `col` of the raw answers) along the samples. Approach 1's branch
/// starts at θ_n of the first sample (or 0 for δt = 0) and then follows the previous sample's
/// physical θ; after a slack stretch it restarts from θ_n at that sample.
fn follow(scene: &Scene, raw: &[RawPose], col: usize, natural: Option<&Track>) -> Track {
    let delta_t = raw.first().map_or(0.0, |r| r.deltas[col]);
    let mut answers: Vec<PoseAnswer> = Vec::with_capacity(raw.len());
    let (mut ref1, mut ref2) = (0.0, None);
    for (k, r) in raw.iter().enumerate() {
        if let Some(nat) = natural {
            let n = &nat.answers[k];
            if k == 0 || answers.last().and_then(|a| a.theta1()).is_none() {
                ref1 = n.theta1().unwrap_or(ref1);
                ref2 = n.theta2().or(ref2);
            }
        }
        let a = PoseAnswer::select(
            &scene.robot,
            r.contact,
            r.p_b,
            delta_t,
            r.equilibria[col].clone(),
            r.approach2[col].clone(),
            ref1,
            ref2,
        );
        ref1 = a.theta1().unwrap_or(ref1);
        ref2 = a.theta2().or(ref2);
        answers.push(a);
    }
    Track { delta_t, answers }
}

fn nearest_sample(samples: &[PathSample], s: f64) -> usize {
    (0..samples.len())
        .min_by(|&a, &b| {
            (samples[a].s - s)
                .abs()
                .total_cmp(&(samples[b].s - s).abs())
        })
        .unwrap_or(0)
}

/// Runs the scene's study with `models`: δt = 0 and every study δt along the path, and every
/// via point. The solves run in parallel over the samples; the branches are then followed in
/// order.
pub fn run_path_study(scene: &Scene, models: Models) -> Result<PathStudy, ArchitectureError> {
    let samples = scene.path.sample();
    let mut deltas = vec![0.0];
    deltas.extend(scene.study.delta_t.values());
    let raw = samples
        .par_iter()
        .map(|s| solve_raw(&scene.robot, models, &s.p_b, &deltas))
        .collect::<Result<Vec<_>, _>>()?;
    let natural = follow(scene, &raw, 0, None);
    let loaded: Vec<Track> = (1..deltas.len())
        .map(|col| {
            if deltas[col] == 0.0 {
                natural.clone()
            } else {
                follow(scene, &raw, col, Some(&natural))
            }
        })
        .collect();
    let via_s = scene.path.via_s();
    let mut via = Vec::with_capacity(via_s.len());
    for (k, (&s, p_b)) in via_s.iter().zip(&scene.path.via_b).enumerate() {
        let near = nearest_sample(&samples, s);
        let pick = |track: &Track, fallback: f64| {
            let a = &track.answers[near];
            (a.theta1().unwrap_or(fallback), a.theta2())
        };
        let (r1, r2) = pick(&natural, 0.0);
        let nat = solve_pose(&scene.robot, models, p_b, 0.0, r1, r2)?;
        let mut per_dt = Vec::with_capacity(loaded.len());
        for track in &loaded {
            let (r1, r2) = pick(track, nat.theta1().unwrap_or(0.0));
            per_dt.push(solve_pose(
                &scene.robot,
                models,
                p_b,
                track.delta_t,
                r1,
                r2,
            )?);
        }
        via.push(ViaResult {
            name: scene.path.via_names[k].clone(),
            s,
            natural: nat,
            loaded: per_dt,
        });
    }
    Ok(PathStudy {
        contact: models.contact,
        samples,
        natural,
        loaded,
        via,
    })
}

impl PathStudy {
    /// The δt whose robot the recording and the figures draw: the largest study δt at which
    /// every sample is taut in Approach 1 (else the smallest study δt).
    pub fn display_delta_t(&self) -> f64 {
        let taut = |t: &&Track| t.answers.iter().all(|a| a.equilibrium().is_some());
        self.loaded
            .iter()
            .filter(taut)
            .map(|t| t.delta_t)
            .reduce(f64::max)
            .or_else(|| self.loaded.iter().map(|t| t.delta_t).reduce(f64::min))
            .unwrap_or(0.0)
    }

    /// Index in `loaded` of the track of [`Self::display_delta_t`].
    pub fn display_track(&self) -> usize {
        let shown = self.display_delta_t();
        self.loaded
            .iter()
            .position(|t| t.delta_t == shown)
            .unwrap_or(0)
    }
}
