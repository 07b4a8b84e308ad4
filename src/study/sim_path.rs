//! The scene's study in the simulation: every path sample and via point, for every δt.
//!
//! Each δt is a track of poses in path order (samples and via points merged by arc length),
//! settled one after another, each warm-started from the one before. A track is cut into
//! chunks that start cold, so that the chunks of all tracks can run in parallel.

use crate::model::PathSample;
use crate::scene::{ContactModel, Scene};
use crate::sim::{Settled, Settler, SimError};
use rayon::prelude::*;
use std::time::Instant;

/// One δt along the path in the simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimTrack {
    pub delta_t: f64,
    /// One per path sample, in path order.
    pub samples: Vec<Settled>,
    /// One per via point, in order.
    pub via: Vec<Settled>,
}

/// Everything the simulation adds to `cableloop run`.
#[derive(Debug, Clone, PartialEq)]
pub struct SimStudy {
    pub contact: ContactModel,
    /// δt = 0, for θ_p of the simulation.
    pub natural: SimTrack,
    /// One per study δt, in study order.
    pub loaded: Vec<SimTrack>,
    /// Wall time of the whole simulation [s].
    pub wall_s: f64,
}

impl SimStudy {
    /// Steps over every pose of every track (the natural track counted once).
    pub fn steps(&self) -> usize {
        let count = |t: &SimTrack| t.samples.iter().chain(&t.via).map(|s| s.steps).sum();
        let natural_in_study = self.loaded.iter().any(|t| t.delta_t == 0.0);
        self.loaded.iter().map(count).sum::<usize>()
            + if natural_in_study {
                0
            } else {
                count(&self.natural)
            }
    }
}

/// Number of chunks each track is cut into.
const CHUNKS_PER_TRACK: usize = 2;

/// A pose of a track: a sample (index) or a via point (index), at arc length `s`.
#[derive(Debug, Clone, Copy)]
enum Stop {
    Sample(usize),
    Via(usize),
}

/// Runs the simulation for δt = 0 and every study δt over `samples` and the via points.
/// `progress` is called once per settled pose (from any thread).
pub fn run_sim_study(
    scene: &Scene,
    samples: &[PathSample],
    contact: ContactModel,
    progress: crate::Progress,
) -> Result<SimStudy, SimError> {
    let mechanism = scene.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
    let started = Instant::now();
    let deltas = sim_deltas(scene);
    // Path order: samples and via points merged by arc length (a via point after the sample
    // at the same s).
    let via_s = scene.path.via_s();
    let mut stops: Vec<(f64, Stop)> = samples
        .iter()
        .enumerate()
        .map(|(k, s)| (s.s, Stop::Sample(k)))
        .chain(via_s.iter().enumerate().map(|(k, &s)| (s, Stop::Via(k))))
        .collect();
    stops.sort_by(|a, b| a.0.total_cmp(&b.0));
    let chunk = stops.len().div_ceil(CHUNKS_PER_TRACK).max(1);
    let jobs: Vec<(usize, &[(f64, Stop)])> = (0..deltas.len())
        .flat_map(|d| stops.chunks(chunk).map(move |c| (d, c)))
        .collect();
    // Check the architecture once, before any thread starts.
    Settler::new(&scene.robot, mechanism, &scene.simulation, contact)?;
    let results: Vec<(usize, Vec<(Stop, Settled)>)> = jobs
        .par_iter()
        .map(|&(d, chunk)| {
            let mut settler = Settler::new(&scene.robot, mechanism, &scene.simulation, contact)?;
            let mut out = Vec::with_capacity(chunk.len());
            for &(_, stop) in chunk {
                let p_b = match stop {
                    Stop::Sample(k) => samples[k].p_b,
                    Stop::Via(k) => scene.path.via_b[k],
                };
                let settled = settler.settle(&p_b, deltas[d])?;
                if !settled.ok() {
                    // Start the next pose afresh from the last good θ.
                    let theta = out
                        .iter()
                        .rev()
                        .find_map(|(_, s): &(Stop, Settled)| s.ok().then_some(s.config.theta))
                        .unwrap_or(0.0);
                    settler.cold_start(theta);
                }
                out.push((stop, settled));
                progress.tick();
                progress.go_on()?;
            }
            Ok((d, out))
        })
        .collect::<Result<_, SimError>>()?;
    let mut tracks: Vec<SimTrack> = deltas
        .iter()
        .map(|&delta_t| SimTrack {
            delta_t,
            samples: Vec::with_capacity(samples.len()),
            via: Vec::with_capacity(via_s.len()),
        })
        .collect();
    let mut via_slots: Vec<Vec<Option<Settled>>> = vec![vec![None; via_s.len()]; deltas.len()];
    for (d, out) in results {
        for (stop, settled) in out {
            match stop {
                Stop::Sample(_) => tracks[d].samples.push(settled),
                Stop::Via(k) => via_slots[d][k] = Some(settled),
            }
        }
    }
    for (track, slots) in tracks.iter_mut().zip(via_slots) {
        track.via = slots.into_iter().flatten().collect();
    }
    let natural = tracks[0].clone();
    let loaded = scene
        .study
        .delta_t
        .values()
        .into_iter()
        .map(|d| {
            let k = deltas.iter().position(|x| *x == d).unwrap_or(0);
            tracks[k].clone()
        })
        .collect();
    Ok(SimStudy {
        contact,
        natural,
        loaded,
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Number of poses [`run_sim_study`] settles (for a progress bar).
pub fn sim_study_poses(scene: &Scene, samples: usize) -> usize {
    sim_deltas(scene).len() * (samples + scene.path.via_b.len())
}

/// The δt tracks the simulation settles: 0 (for θ_p) and the study's, each once.
fn sim_deltas(scene: &Scene) -> Vec<f64> {
    let mut deltas = vec![0.0];
    for d in scene.study.delta_t.values() {
        if !deltas.contains(&d) {
            deltas.push(d);
        }
    }
    deltas
}
