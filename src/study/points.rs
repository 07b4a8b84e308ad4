//! Many positions of P at once (`cableloop solve`): both statics models at every point, solved
//! in ordered batches in parallel, and the simulation settling the points in chunks.

use super::pose::{Models, PoseQuery, solve_point};
use crate::model::{ContactModel, Robot};
use crate::scene::Scene;
use crate::sim::{Settled, Settler, SimError};
use crate::solvers::ArchitectureError;
use nalgebra::Vector2;
use rayon::prelude::*;

/// One point's answers, one query per δt: the paper's two approaches, and the drum model.
#[derive(Debug, Clone, PartialEq)]
pub struct PointAnswer {
    pub paper: Vec<PoseQuery>,
    pub drum: Vec<PoseQuery>,
}

/// Points solved per batch.
const BATCH: usize = 2048;

/// Solves every point of `points` for `deltas` with the paper's approaches and the drum model,
/// in batches of points solved in parallel; each answer goes through `format` (in parallel,
/// with the point's index) and each batch's results, in point order, to `sink`, which runs
/// while the next batch is solved. Memory stays bounded however many points there are.
pub fn solve_points<T, E>(
    robot: &Robot,
    points: &[Vector2<f64>],
    deltas: &[f64],
    format: impl Fn(usize, &PointAnswer) -> T + Sync,
    mut sink: impl FnMut(Vec<T>) -> Result<(), E> + Send,
) -> Result<(), E>
where
    T: Send,
    E: From<ArchitectureError> + Send,
{
    let drum = Models::approach1(ContactModel::Wrap);
    let batch = |b: usize, pts: &[Vector2<f64>]| -> Result<Vec<T>, ArchitectureError> {
        pts.par_iter()
            .enumerate()
            .map(|(k, p)| {
                let answer = PointAnswer {
                    paper: solve_point(robot, Models::PAPER, p, deltas)?,
                    drum: solve_point(robot, drum, p, deltas)?,
                };
                Ok(format(b * BATCH + k, &answer))
            })
            .collect()
    };
    let mut pending: Option<Vec<T>> = None;
    for (b, pts) in points.chunks(BATCH).enumerate() {
        let (written, next) = rayon::join(
            || pending.take().map_or(Ok(()), &mut sink),
            || batch(b, pts),
        );
        written?;
        pending = Some(next?);
    }
    match pending {
        Some(last) => sink(last),
        None => Ok(()),
    }
}

/// Settles every (point, δt) in the simulation under `contact`, in point order then δt order:
/// the points are cut into chunks (four per thread) settled in parallel, each chunk
/// warm-starting every pose from the one before and retrying a pose cold when the warm start
/// fails. `progress` is called once per settled pose.
pub fn settle_points(
    scene: &Scene,
    points: &[Vector2<f64>],
    deltas: &[f64],
    contact: ContactModel,
    progress: crate::Progress,
) -> Result<Vec<Settled>, SimError> {
    let mechanism = scene.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
    // Check the architecture once, before any thread starts.
    Settler::new(&scene.robot, mechanism, &scene.simulation, contact)?;
    let chunk = points
        .len()
        .div_ceil(rayon::current_num_threads().max(1) * 4)
        .max(1);
    let out: Vec<Vec<Settled>> = points
        .par_chunks(chunk)
        .map(|pts| {
            let mut settler = Settler::new(&scene.robot, mechanism, &scene.simulation, contact)?;
            let mut out = Vec::with_capacity(pts.len() * deltas.len());
            for p_b in pts {
                for &d in deltas {
                    let mut r = settler.settle(p_b, d)?;
                    if !r.ok() {
                        // A warm start from a far pose can fail where a cold one does not.
                        settler.cold_start(0.0);
                        r = settler.settle(p_b, d)?;
                    }
                    out.push(r);
                    progress.tick();
                    progress.go_on()?;
                }
            }
            Ok(out)
        })
        .collect::<Result<_, SimError>>()?;
    Ok(out.into_iter().flatten().collect())
}
