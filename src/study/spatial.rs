//! Poses of a spatial scene: at each P, every equilibrium at δt = 0 and at each queried δt,
//! the physical one (taut and stable: nearest the identity at δt = 0, nearest the natural
//! orientation under load) and the parasitic inclination between the two.

use crate::model::interference::space::Checker;
use crate::model::spatial::SpatialRobot;
use crate::model::{ContactModel, Loads};
use crate::solvers::spatial::{self, SpatialEquilibrium};
use nalgebra::{Rotation3, Vector3};

/// The statics of one P and δt under one contact model.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialAnswer {
    pub contact: ContactModel,
    /// P, frame b [m].
    pub p_b: Vector3<f64>,
    /// The loops' δt.
    pub loads: Loads,
    /// Every equilibrium, sorted by rotation angle from the identity.
    pub equilibria: Vec<SpatialEquilibrium>,
    /// Index of the physical equilibrium in `equilibria`.
    pub physical: Option<usize>,
    /// The physical equilibrium at δt = 0 at this P.
    pub natural: Option<Rotation3<f64>>,
}

impl SpatialAnswer {
    /// The physical equilibrium.
    pub fn physical(&self) -> Option<&SpatialEquilibrium> {
        self.physical.map(|k| &self.equilibria[k])
    }

    /// The parasitic inclination R_loaded R_naturalᵀ (frame b), when both are physical.
    pub fn parasitic(&self) -> Option<Rotation3<f64>> {
        Some(self.physical()?.rot_bp * self.natural?.inverse())
    }

    /// The cables slack where there is no physical equilibrium: those of the equilibrium
    /// nearest the natural orientation (the identity without one), none when there is no
    /// equilibrium at all; `None` when there is a physical one.
    pub fn no_physical_slack(&self, robot: &SpatialRobot) -> Option<Vec<String>> {
        self.physical().is_none().then(|| {
            let reference = self.natural.unwrap_or_else(Rotation3::identity);
            self.equilibria
                .iter()
                .min_by(|x, y| {
                    spatial::angle_between(&x.rot_bp, &reference)
                        .total_cmp(&spatial::angle_between(&y.rot_bp, &reference))
                })
                .map(|e| e.slack(robot))
                .unwrap_or_default()
        })
    }
}

/// The answers at `p_b` for each of `deltas` (every loop alike) under `contact`.
pub fn solve_point(
    robot: &SpatialRobot,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    deltas: &[f64],
) -> Vec<SpatialAnswer> {
    let loads: Vec<Loads> = deltas.iter().map(|&d| Loads::every(d)).collect();
    solve_loaded(robot, contact, p_b, &loads)
}

/// The answers at `p_b` for each of `loads` (one δt for every loop, or one per loop) under
/// `contact`.
pub fn solve_loaded(
    robot: &SpatialRobot,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    loads: &[Loads],
) -> Vec<SpatialAnswer> {
    let natural_eqs = spatial::solve(robot, contact, p_b, 0.0);
    let identity = Rotation3::identity();
    let natural = spatial::physical(&natural_eqs, &identity).map(|e| e.rot_bp);
    loads
        .iter()
        .map(|d| {
            let equilibria = if d.is_zero() {
                natural_eqs.clone()
            } else {
                spatial::solve_loaded(robot, contact, p_b, d)
            };
            let reference = natural.unwrap_or(identity);
            let physical = spatial::physical(&equilibria, &reference)
                .and_then(|e| equilibria.iter().position(|o| std::ptr::eq(o, e)));
            SpatialAnswer {
                contact,
                p_b: *p_b,
                loads: d.clone(),
                equilibria,
                physical,
                natural,
            }
        })
        .collect()
}

/// The physical equilibrium at each of `samples` under one load, each found from the previous
/// sample's ([`spatial::follow`]): the branch followed along the path as Approach 1's is in the
/// plane. The natural track (`natural` = `None`) starts from the identity; a loaded one from the
/// natural orientation of its sample where it starts and after a stretch with none (the last
/// orientation found where the natural one has none either).
pub fn follow_path(
    robot: &SpatialRobot,
    contact: ContactModel,
    samples: &[crate::model::PathSample<3>],
    loads: &Loads,
    natural: Option<&[Option<SpatialEquilibrium>]>,
) -> Vec<Option<SpatialEquilibrium>> {
    let mut reference = Rotation3::identity();
    let mut out: Vec<Option<SpatialEquilibrium>> = Vec::with_capacity(samples.len());
    for (k, at) in samples.iter().enumerate() {
        if let Some(n) = natural
            && out.last().is_none_or(|e| e.is_none())
            && let Some(e) = &n[k]
        {
            reference = e.rot_bp;
        }
        let e = spatial::follow(robot, contact, &at.p_b, loads, &reference);
        if let Some(e) = &e {
            reference = e.rot_bp;
        }
        out.push(e);
    }
    out
}

/// Where a cable runs over its pulley at a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OverPulley {
    /// B, where it leaves the groove, frame b [m].
    pub exit_b: Vector3<f64>,
    /// β, the angle it wraps from the entry point to B [rad].
    pub wrap: f64,
    /// σ, the pulley's swivel angle from its reference direction [rad].
    pub swivel: f64,
}

/// Each cable's pulley with P at `p_b` and the support at `rot_bp` under `contact` (`None`
/// for a cable without one or without a line there); `None` when the robot has no pulley.
pub fn over_pulleys(
    robot: &SpatialRobot,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    rot_bp: &Rotation3<f64>,
) -> Option<Vec<Option<OverPulley>>> {
    robot.cables.iter().any(|c| c.pulley.is_some()).then(|| {
        (0..robot.cables.len())
            .map(|i| {
                let pulley = robot.cables[i].pulley.as_ref()?;
                let line = robot.line(contact, i, p_b, rot_bp)?;
                let w = robot.pulley_wrap(i, &line.at_b)?;
                Some(OverPulley {
                    exit_b: w.exit_b,
                    wrap: w.wrap,
                    swivel: pulley.swivel_angle(&w),
                })
            })
            .collect()
    })
}

/// One row of a spatial path study: a via point and a load.
#[derive(Debug, Clone)]
pub struct SpatialRow {
    /// The via point's name.
    pub via: String,
    pub p_b: Vector3<f64>,
    /// The loops' δt.
    pub loads: Loads,
    /// The statics with fixed anchor points.
    pub fixed: SpatialAnswer,
    /// The drum model (only for a robot with loops).
    pub wrap: Option<SpatialAnswer>,
    /// The rapier3d simulation's settled pose (under `sim_contact`), or why it did not settle.
    pub sim: Option<Result<crate::sim3d::Settled3, crate::sim::SimError>>,
    /// With the scene's `[interference]`: the interferences of the physical equilibrium of
    /// `fixed` and of `wrap` (drums and end-effectors at their reference) and of the settled
    /// configuration (its φ, ψ); `None` where there is no such pose.
    pub interference: Option<[Option<Vec<String>>; 3]>,
}

/// The interferences of `a`'s physical equilibrium (drums and end-effectors at their reference,
/// as in the plane), `None` without one.
pub fn answer_interference(checker: &Checker, a: &SpatialAnswer) -> Option<Vec<String>> {
    a.physical()
        .map(|e| checker.check(&a.p_b, &e.rot_bp, &[], &[]))
}

/// The interferences of a simulated configuration (its P, ^bR_p and each drum's φ and
/// end-effector's ψ).
pub fn config_interference(checker: &Checker, c: &crate::sim3d::Config3) -> Vec<String> {
    checker.check(&c.p_b, &c.rot_bp, &c.phi, &c.psi)
}

impl SpatialRow {
    /// The statics under `contact`.
    pub fn answer(&self, contact: ContactModel) -> &SpatialAnswer {
        match contact {
            ContactModel::Wrap => self.wrap.as_ref().unwrap_or(&self.fixed),
            ContactModel::Fixed => &self.fixed,
        }
    }
}

/// The study of a spatial scene along its path: at each via point and study δt, the statics
/// under both contact models and (with `sim`, the contact model of the simulation) the
/// rapier3d simulation settled there, warm-started from the previous pose. A pose that does not
/// settle because a cable goes slack is kept as its error; any other failure is returned.
pub fn run_spatial_path(
    scene: &crate::scene::SpatialScene,
    sim: Option<ContactModel>,
    progress: crate::Progress,
) -> Result<Vec<SpatialRow>, crate::sim::SimError> {
    let robot = &scene.robot;
    let deltas = scene.study.delta_t.loads();
    let mut settler = match (sim, &scene.mechanism) {
        (Some(contact), Some(m)) => Some(crate::sim3d::Settler3::new(
            robot,
            m,
            contact,
            &scene.simulation,
            &scene.via_b[0],
        )?),
        (Some(_), None) => return Err(crate::sim::SimError::NoMechanism),
        (None, _) => None,
    };
    let checker = scene.interference_checker();
    let mut rows = Vec::new();
    for (v, name) in scene.via_b.iter().zip(&scene.via_names) {
        let fixed = solve_loaded(robot, ContactModel::Fixed, v, deltas);
        let wrap =
            (!robot.loops.is_empty()).then(|| solve_loaded(robot, ContactModel::Wrap, v, deltas));
        for (k, f) in fixed.into_iter().enumerate() {
            let sim = match settler.as_mut() {
                Some(s) => {
                    let r = s.settle_loaded(v, &deltas[k]);
                    progress.tick();
                    progress.go_on()?;
                    match r {
                        Err(e) if e.is_unsettled() => Some(Err(e)),
                        Err(e) => return Err(e),
                        Ok(x) => Some(Ok(x)),
                    }
                }
                None => None,
            };
            let wrap = wrap.as_ref().map(|w| w[k].clone());
            let interference = checker.as_ref().map(|c| {
                let settled = sim.as_ref().and_then(|s| s.as_ref().ok());
                [
                    answer_interference(c, &f),
                    wrap.as_ref().and_then(|w| answer_interference(c, w)),
                    settled.map(|s| config_interference(c, &s.config)),
                ]
            });
            rows.push(SpatialRow {
                via: name.clone(),
                p_b: *v,
                loads: deltas[k].clone(),
                fixed: f,
                wrap,
                sim,
                interference,
            });
        }
    }
    Ok(rows)
}

/// A map of a spatial scene: a box of positions of P (a plane when one count is 1).
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialMapSpec {
    /// X0, X1, Y0, Y1, Z0, Z1 in frame b [m].
    pub region: [f64; 6],
    /// NX, NY, NZ (each ≥ 1; a count of 1 puts the points at the middle of its range).
    pub grid: [usize; 3],
    /// The loads mapped, each one δt for every loop or one per loop.
    pub delta_t: Vec<Loads>,
    pub contact: ContactModel,
}

impl SpatialMapSpec {
    /// The default region of `scene`'s map: the via points' bounding box grown by 0.2 m in x
    /// and y, at their mean height (a plane).
    pub fn default_region(scene: &crate::scene::SpatialScene) -> [f64; 6] {
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for v in &scene.via_b {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        let z = scene.via_b.iter().map(|v| v.z).sum::<f64>() / scene.via_b.len() as f64;
        [lo[0] - 0.2, hi[0] + 0.2, lo[1] - 0.2, hi[1] + 0.2, z, z]
    }

    /// The map of a planar scene's lift ([`crate::scene::SpatialScene::lift`]) over its plane
    /// z = 0: `region` and `grid` (default the scene's `[map]` region and grid), the loads
    /// `delta_t` on every loop (default the scene's `map.delta_t`), under `contact`.
    pub fn in_plane(
        scene: &crate::scene::Scene,
        region: Option<crate::scene::Region>,
        grid: Option<crate::scene::Grid>,
        delta_t: Option<Vec<f64>>,
        contact: ContactModel,
    ) -> Self {
        let [x0, x1, y0, y1] = region.unwrap_or_else(|| scene.map_region()).bounds();
        let [nx, ny] = grid.unwrap_or(scene.map.grid).size();
        let delta_t = delta_t.unwrap_or_else(|| scene.map_delta_t().values());
        Self {
            region: [x0, x1, y0, y1, 0.0, 0.0],
            grid: [nx, ny, 1],
            delta_t: delta_t.into_iter().map(Loads::every).collect(),
            contact,
        }
    }

    /// The default grid: 21 × 21 × 1.
    pub const DEFAULT_GRID: [usize; 3] = [21, 21, 1];

    /// Whether the grid is a plane with an area (one z point, at least 2 × 2 in x and y over
    /// ranges that are not empty): what the maps' figures draw.
    pub fn is_plane(&self) -> bool {
        let [nx, ny, nz] = self.grid;
        nz == 1
            && nx >= 2
            && ny >= 2
            && self.region[0] < self.region[1]
            && self.region[2] < self.region[3]
    }

    /// The grid point (i, j, k), frame b.
    pub fn point(&self, i: usize, j: usize, k: usize) -> Vector3<f64> {
        let at = |lo: f64, hi: f64, n: usize, m: usize| {
            if n == 1 {
                0.5 * (lo + hi)
            } else {
                lo + (hi - lo) * m as f64 / (n - 1) as f64
            }
        };
        let [x0, x1, y0, y1, z0, z1] = self.region;
        let [nx, ny, nz] = self.grid;
        Vector3::new(at(x0, x1, nx, i), at(y0, y1, ny, j), at(z0, z1, nz, k))
    }
}

/// One cell of a spatial map: the statics' physical equilibrium at a P and load.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialMapCell {
    pub p_b: Vector3<f64>,
    /// Index of the load in the map's `delta_t`.
    pub load: usize,
    /// The physical equilibrium's orientation.
    pub rot_bp: Option<Rotation3<f64>>,
    /// The angle of the parasitic inclination [rad].
    pub parasitic: Option<f64>,
    /// The smallest tension of the physical equilibrium [N].
    pub min_tension: Option<f64>,
    pub equilibria: usize,
    /// With `[interference]` (else `None`): the physical equilibrium's interferences (`None`
    /// without one).
    pub interference: Option<Option<Vec<String>>>,
}

/// Maps `spec` in parallel; cells with z outer, then y, x inner, δt innermost. `progress`
/// ticks once per grid row; a stop asked for ends the map before its next rows.
pub fn run_spatial_map(
    robot: &SpatialRobot,
    spec: &SpatialMapSpec,
    checker: Option<&Checker>,
    progress: crate::Progress,
) -> Result<Vec<SpatialMapCell>, crate::Cancelled> {
    use rayon::prelude::*;
    let [nx, ny, nz] = spec.grid;
    let rows: Vec<Vec<SpatialMapCell>> = (0..ny * nz)
        .into_par_iter()
        .map(|row| {
            progress.go_on()?;
            let (j, k) = (row % ny, row / ny);
            let cells: Vec<SpatialMapCell> = (0..nx)
                .flat_map(|i| {
                    let p = spec.point(i, j, k);
                    solve_loaded(robot, spec.contact, &p, &spec.delta_t)
                        .into_iter()
                        .enumerate()
                        .map(move |(load, a)| SpatialMapCell {
                            p_b: p,
                            load,
                            rot_bp: a.physical().map(|e| e.rot_bp),
                            parasitic: a.parasitic().map(|r| spatial::rotation_angle(&r)),
                            min_tension: a
                                .physical()
                                .map(|e| e.tensions.iter().copied().fold(f64::INFINITY, f64::min)),
                            equilibria: a.equilibria.len(),
                            interference: checker.map(|c| answer_interference(c, &a)),
                        })
                })
                .collect();
            progress.tick();
            Ok(cells)
        })
        .collect::<Result<_, crate::Cancelled>>()?;
    Ok(rows.into_iter().flatten().collect())
}
