//! Workspace maps: over a grid of positions of P, θn and θp of both approaches, whether the
//! physical branch is taut and stable, how many equilibria there are, Approach 2's error and
//! the loop capacity, and where the cables interfere with the MP's parts or each other.

use crate::model::angle_diff;
use crate::model::interference::Checker;
use crate::model::{ContactModel, Robot};
use crate::solvers::capacity::{CapacityLimit, loop_capacity};
use crate::solvers::{approach1, approach2, branch};
use nalgebra::Vector2;
use rayon::prelude::*;

/// What to map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    /// [x0, x1, y0, y1], frame b [m].
    pub region: [f64; 4],
    /// [nx, ny] grid points, both ends included.
    pub grid: [usize; 2],
    /// Loop tension differences [N].
    pub delta_t: Vec<f64>,
    /// Approach 1 (equilibria, stability, capacity) as well as Approach 2.
    pub approach1: bool,
    /// Approach 1's statics model (and the capacity's): the paper's anchors or the drum.
    pub contact: ContactModel,
    /// The MP's parts, for the lowest natural frequency (with Approach 1; `None`: not mapped).
    pub mechanism: Option<crate::model::Mechanism>,
}

/// The interference checker a map uses (`None`: the scene has no `[interference]`).
pub type MapChecker<'a> = Option<&'a Checker>;

impl MapSpec {
    /// Position of grid point (i, j), frame b [m].
    pub fn point(&self, i: usize, j: usize) -> Vector2<f64> {
        let [x0, x1, y0, y1] = self.region;
        let f = |k: usize, n: usize| {
            if n > 1 {
                k as f64 / (n - 1) as f64
            } else {
                0.5
            }
        };
        Vector2::new(
            x0 + (x1 - x0) * f(i, self.grid[0]),
            y0 + (y1 - y0) * f(j, self.grid[1]),
        )
    }
}

/// One grid point at one δt. Angles in rad; `None` where there is no answer.
#[derive(Debug, Clone, PartialEq)]
pub struct MapCell {
    pub p_b: Vector2<f64>,
    pub delta_t: f64,
    pub thetan1: Option<f64>,
    pub thetan2: Option<f64>,
    pub thetam1: Option<f64>,
    pub thetam2: Option<f64>,
    /// Approach 1's physical branch is taut (and `stable`).
    pub taut: bool,
    pub stable: bool,
    /// Number of Approach 1 equilibria (0 in the Approach 2-only map).
    pub equilibria: usize,
    /// Loop capacity [N] and what limits it (with Approach 1 only).
    pub capacity: Option<f64>,
    pub capacity_limit: Option<CapacityLimit>,
    /// Interferences at Approach 1's loaded equilibrium (drum and end-effector at their
    /// reference); `None` without shapes or without that equilibrium.
    pub interference: Option<Vec<String>>,
    /// The MP's lowest natural frequency at that equilibrium, winches locked [Hz] (with the
    /// scene's mechanism; see [`crate::study::modes`]).
    pub lowest_frequency: Option<f64>,
}

impl MapCell {
    pub fn thetap1(&self) -> Option<f64> {
        Some(angle_diff(self.thetam1?, self.thetan1?))
    }
    pub fn thetap2(&self) -> Option<f64> {
        Some(angle_diff(self.thetam2?, self.thetan2?))
    }
    pub fn theta2_minus_theta1(&self) -> Option<f64> {
        Some(angle_diff(self.thetam2?, self.thetam1?))
    }
}

/// The lowest natural frequency of the MP at the equilibrium `e` [Hz].
fn lowest_frequency(
    robot: &Robot,
    mech: &crate::model::Mechanism,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    e: &crate::solvers::approach1::Equilibrium,
) -> Option<f64> {
    use crate::model::dynamics;
    let m = dynamics::mass_matrix(mech, e.theta);
    let k = dynamics::stiffness_matrix(robot, mech, contact, p_b, e.theta, &e.tensions)?;
    crate::solvers::modes::lowest_omega(&m, &k).map(|w| w / std::f64::consts::TAU)
}

/// The angle of `roots` nearest to `to` ([`branch::nearest_angle`]).
fn nearest_angle(roots: Option<&[f64]>, to: f64) -> Option<f64> {
    let roots = roots?;
    branch::nearest_angle(roots.iter().copied(), to).map(|k| roots[k])
}

/// The cells of one grid point with Approach 1: the branches chosen as
/// [`super::pose::solve_point`] chooses them ([`PoseAnswer::select`](super::PoseAnswer)) — the
/// natural equilibrium nearest θ = 0, each loaded one nearest θn1, Approach 2's root nearest
/// Approach 1's θ (else θn2, else θn1) — but from Approach 2's angles alone, without the ICRs,
/// the slack names and the copies of every answer that a pose report needs.
fn cells_approach1(
    robot: &Robot,
    spec: &MapSpec,
    checker: MapChecker,
    p_b: Vector2<f64>,
) -> Vec<MapCell> {
    let mut all = Vec::with_capacity(spec.delta_t.len() + 1);
    all.push(0.0);
    all.extend_from_slice(&spec.delta_t);
    let Ok(eqs) = approach1::solve_many_with(robot, spec.contact, &p_b, &all) else {
        return Vec::new();
    };
    let roots = |d: f64| approach2::angles(robot, &p_b, d).ok();
    let natural = branch::physical(&eqs[0], 0.0);
    let thetan1 = natural.map(|e| e.theta);
    let thetan2 = nearest_angle(
        roots(0.0).as_deref(),
        branch::approach2_target(natural, 0.0, None),
    );
    let reference1 = thetan1.unwrap_or(0.0);
    let cap = thetan1.map(|tn| loop_capacity(robot, spec.contact, &p_b, tn));
    spec.delta_t
        .iter()
        .zip(&eqs[1..])
        .map(|(&d, loaded)| {
            let (list, e, thetam2) = if d == 0.0 {
                (&eqs[0], natural, thetan2)
            } else {
                let e = branch::physical(loaded, reference1);
                let target = branch::approach2_target(e, reference1, thetan2);
                (loaded, e, nearest_angle(roots(d).as_deref(), target))
            };
            MapCell {
                p_b,
                delta_t: d,
                thetan1,
                thetan2,
                thetam1: e.map(|e| e.theta),
                thetam2,
                taut: e.is_some(),
                stable: e.is_some_and(|e| e.stable),
                equilibria: list.len(),
                capacity: cap.as_ref().map(|c| c.delta_t),
                capacity_limit: cap.as_ref().map(|c| c.limit.clone()),
                interference: checker
                    .zip(e)
                    .map(|(k, e)| k.check(&p_b, e.theta, 0.0, 0.0)),
                lowest_frequency: spec
                    .mechanism
                    .as_ref()
                    .zip(e)
                    .and_then(|(m, e)| lowest_frequency(robot, m, spec.contact, &p_b, e)),
            }
        })
        .collect()
}

fn cells_at(robot: &Robot, spec: &MapSpec, checker: MapChecker, p_b: Vector2<f64>) -> Vec<MapCell> {
    if spec.approach1 {
        cells_approach1(robot, spec, checker, p_b)
    } else {
        let nearest =
            |d: f64, to: f64| nearest_angle(approach2::angles(robot, &p_b, d).ok().as_deref(), to);
        let thetan2 = nearest(0.0, 0.0);
        spec.delta_t
            .iter()
            .map(|&d| MapCell {
                p_b,
                delta_t: d,
                thetan1: None,
                thetan2,
                thetam1: None,
                thetam2: if d == 0.0 {
                    thetan2
                } else {
                    thetan2.and_then(|tn| nearest(d, tn))
                },
                taut: false,
                stable: false,
                equilibria: 0,
                capacity: None,
                capacity_limit: None,
                interference: None,
                lowest_frequency: None,
            })
            .collect()
    }
}

/// Maps the grid (in parallel); cells in row-major order (y outer, x inner), δt innermost.
/// `progress` ticks once per grid row; a stop asked for ends the map before its next rows.
pub fn run_map(
    robot: &Robot,
    spec: &MapSpec,
    checker: MapChecker,
    progress: crate::Progress,
) -> Result<Vec<MapCell>, crate::Cancelled> {
    Ok(map_rows(robot, spec, checker, progress, 0..spec.grid[1])?
        .into_iter()
        .flatten()
        .collect())
}

/// [`run_map`] in batches of grid rows, each batch (in order) handed to `sink` once mapped —
/// so that a caller can write it while the next is mapped. Every cell is also returned.
pub fn run_map_batches<E: From<crate::Cancelled>>(
    robot: &Robot,
    spec: &MapSpec,
    checker: MapChecker,
    progress: crate::Progress,
    mut sink: impl FnMut(&[MapCell]) -> Result<(), E>,
) -> Result<Vec<MapCell>, E> {
    // About a million cells per batch at most, and at least 16 batches on a large grid.
    let [nx, ny] = spec.grid;
    let most = ((1 << 20) / (nx * spec.delta_t.len()).max(1)).max(1);
    let rows = (ny / 16).clamp(1, most);
    let mut cells = Vec::with_capacity(nx * ny * spec.delta_t.len());
    for start in (0..ny).step_by(rows) {
        let before = cells.len();
        // Each grid row mapped on its own (in parallel), then moved once into `cells`: a
        // batch collected on its own and then appended was two more copies of every cell.
        let mapped = map_rows(
            robot,
            spec,
            checker,
            progress,
            start..(start + rows).min(ny),
        )?;
        mapped.into_iter().for_each(|row| cells.extend(row));
        sink(&cells[before..])?;
    }
    Ok(cells)
}

/// The cells of grid row `j` (x growing, δt innermost).
fn map_row(
    robot: &Robot,
    spec: &MapSpec,
    checker: MapChecker,
    progress: crate::Progress,
    j: usize,
) -> Vec<MapCell> {
    let row = (0..spec.grid[0])
        .flat_map(|i| cells_at(robot, spec, checker, spec.point(i, j)))
        .collect();
    progress.tick();
    row
}

/// The grid rows `rows`, each mapped on its own (in parallel), in order; none is started once
/// the caller asked the work to stop.
fn map_rows(
    robot: &Robot,
    spec: &MapSpec,
    checker: MapChecker,
    progress: crate::Progress,
    rows: std::ops::Range<usize>,
) -> Result<Vec<Vec<MapCell>>, crate::Cancelled> {
    rows.into_par_iter()
        .map(|j| {
            progress.go_on()?;
            Ok(map_row(robot, spec, checker, progress, j))
        })
        .collect()
}
