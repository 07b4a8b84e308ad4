//! Poses held by the winches: the statics of a robot whose cables fix the MP's pose
//! (determined or redundant, [`crate::model::RobotClass`]), spatial or planar (a planar
//! scene's robot as its lift into z = 0, [`crate::scene::SpatialScene::lift`]; its simulation
//! rapier2d's, [`HeldSettler`]).
//!
//! At a desired pose (P and ^bR_p in frame b, the drums at their reference):
//! 1. **Tension distribution** with δt = 0 on every loop: tensions within the scene's
//!    `[tensions]` bounds that balance the MP and each drum ([`Balance::spatial`]), by the
//!    scene's method.
//! 2. **Winch lengths** that realise it: L_i = ℓ_i − t_i / k_i
//!    ([`SpatialRobot::unstretched`]), ℓ_i the effective length (over its pulley, on the drum
//!    under the drum model).
//! 3. For each of the study's loads: both methods' distributions at the desired pose under
//!    those loads (what a controller that re-distributes would command), and where the MP
//!    rests with the winches **held** at L under the loads — the elasto-geometric statics
//!    ([`elastic::equilibrium`]) started from the desired pose. With δt = 0 that is the desired
//!    pose again (the round trip); with δt ≠ 0 the drum turns until its strands' stretch
//!    carries δt and the MP tilts by the angle between the rest's orientation and the desired
//!    one: the redundant robot's parasitic inclination, set by the cables' stiffness and the
//!    distribution's pretension instead of by gravity and geometry alone.

use crate::model::spatial::SpatialRobot;
use crate::model::{ContactModel, Loads};
use crate::scene::Tensions;
use crate::sim::SimError;
use crate::solvers::distribution::{
    Balance, Distribution, Method, NoDistribution, largest_margin, load_range,
};
use crate::solvers::elastic::{self, ElasticEquilibrium, ElasticError, Pose};
use crate::solvers::spatial::angle_between;
use nalgebra::{Rotation3, Vector3};

/// The winch lengths set at the desired pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Winches {
    /// The method that found the distribution.
    pub method: Method,
    /// The distribution (δt = 0, the scene's method) they realise.
    pub distribution: Distribution,
    /// L_i, what each winch holds [m] (scene order).
    pub lengths: Vec<f64>,
}

/// The answer at the desired pose under one load.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldLoad {
    pub loads: Loads,
    /// Each method's distribution at the desired pose under `loads`, in [`Method::ALL`]'s
    /// order.
    pub distributions: Vec<(Method, Result<Distribution, NoDistribution>)>,
    /// Where the MP rests with the winches held under `loads` (`None` without winch lengths).
    pub rest: Option<Result<ElasticEquilibrium, ElasticError>>,
    /// Every equilibrium found with the winches held ([`elastic::equilibria`], sorted by the
    /// angle from the desired orientation); empty unless asked for ([`every_equilibrium`]).
    pub equilibria: Vec<ElasticEquilibrium>,
}

impl HeldLoad {
    /// The angle from the desired orientation `rot_bp` to the rest's [rad].
    pub fn tilt(&self, rot_bp: &Rotation3<f64>) -> Option<f64> {
        match &self.rest {
            Some(Ok(e)) => Some(angle_between(&e.pose.rot_bp, rot_bp)),
            _ => None,
        }
    }
}

/// The answer at one desired pose under one contact model.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldAnswer {
    pub contact: ContactModel,
    pub p_b: Vector3<f64>,
    pub rot_bp: Rotation3<f64>,
    /// The winches, or why no distribution sets them.
    pub winches: Result<Winches, NoDistribution>,
    /// One per load, in the order given.
    pub loads: Vec<HeldLoad>,
}

impl HeldAnswer {
    /// Whether the winches were set and the MP rests taut and stable under load `k`.
    pub fn held(&self, k: usize) -> bool {
        matches!(
            &self.loads[k].rest,
            Some(Ok(e)) if e.stable && e.slack.is_empty()
        )
    }
}

/// The balance at the pose under `loads`, or why it has none.
fn balance(
    robot: &SpatialRobot,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    rot_bp: &Rotation3<f64>,
    loads: &Loads,
) -> Result<Balance, NoDistribution> {
    Balance::spatial(robot, contact, p_b, rot_bp, loads).ok_or(NoDistribution::Undefined)
}

/// The winch lengths at (`p_b`, `rot_bp`) from the `tensions` section's method with δt = 0.
pub fn winches(
    robot: &SpatialRobot,
    tensions: &Tensions,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    rot_bp: &Rotation3<f64>,
) -> Result<Winches, NoDistribution> {
    let bounds = tensions.bounds(robot.cables.len());
    let at_rest = balance(robot, contact, p_b, rot_bp, &Loads::every(0.0))?;
    let distribution = tensions.method.distribute(&at_rest, &bounds)?;
    let (_, lengths) = robot
        .unstretched(contact, p_b, rot_bp, distribution.tensions.as_slice())
        .ok_or(NoDistribution::Undefined)?;
    Ok(Winches {
        method: tensions.method,
        distribution,
        lengths,
    })
}

/// The desired pose (`p_b`, `rot_bp`) under `contact`: the winches set there and, for each
/// of `loads`, both distributions and the rest with the winches held (see the module's doc).
pub fn solve_held(
    robot: &SpatialRobot,
    tensions: &Tensions,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    rot_bp: &Rotation3<f64>,
    loads: &[Loads],
) -> HeldAnswer {
    let bounds = tensions.bounds(robot.cables.len());
    let winches = winches(robot, tensions, contact, p_b, rot_bp);
    let start = Pose {
        p_b: *p_b,
        rot_bp: *rot_bp,
        phi: vec![0.0; robot.loops.len()],
    };
    let loads = loads
        .iter()
        .map(|d| {
            let distributions = Method::ALL
                .iter()
                .map(|&m| {
                    let got = balance(robot, contact, p_b, rot_bp, d)
                        .and_then(|b| m.distribute(&b, &bounds));
                    (m, got)
                })
                .collect();
            let rest = winches
                .as_ref()
                .ok()
                .map(|w| elastic::equilibrium(robot, contact, &w.lengths, d, &start));
            HeldLoad {
                loads: d.clone(),
                distributions,
                rest,
                equilibria: Vec::new(),
            }
        })
        .collect();
    HeldAnswer {
        contact,
        p_b: *p_b,
        rot_bp: *rot_bp,
        winches,
        loads,
    }
}

/// Fills each load's [`HeldLoad::equilibria`] of `answer` (a robot's under `answer.contact`):
/// every equilibrium found from `seeds` starts with the winches held
/// ([`elastic::equilibria`]); nothing without winches.
pub fn every_equilibrium(robot: &SpatialRobot, answer: &mut HeldAnswer, seeds: usize) {
    let Ok(w) = &answer.winches else {
        return;
    };
    let at = (&answer.p_b, &answer.rot_bp);
    for load in &mut answer.loads {
        load.equilibria =
            elastic::equilibria(robot, answer.contact, &w.lengths, &load.loads, at, seeds);
    }
}

/// The simulation that holds a robot's winches: rapier3d, or for a planar scene's robot
/// rapier2d (its own world, built from the planar scene; its answers reported in the plane
/// z = 0 of frame b, θ as the rotation about z).
pub enum HeldSettler {
    Space(Box<crate::sim3d::Settler3>),
    Plane(Box<crate::sim::Settler>),
}

impl HeldSettler {
    /// The simulation of `scene` (spatial; its world built with P at `at`), or of `planar`
    /// when the scene is its lift ([`crate::scene::SpatialScene::lift`]), under `contact`.
    pub fn new(
        scene: &crate::scene::SpatialScene,
        planar: Option<&crate::scene::Scene>,
        contact: ContactModel,
        at: &Vector3<f64>,
    ) -> Result<Self, SimError> {
        if let Some(s) = planar {
            let m = s.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
            let settler = crate::sim::Settler::new(&s.robot, m, &s.simulation, contact)?;
            return Ok(Self::Plane(Box::new(settler)));
        }
        let m = scene.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
        let settler = crate::sim3d::Settler3::new(&scene.robot, m, contact, &scene.simulation, at)?;
        Ok(Self::Space(Box::new(settler)))
    }

    /// The MP placed at rest at `start` (the drums and end-effectors at their reference) with
    /// the winches held at `lengths` under `loads`: the settled state and whether it became
    /// quiet.
    fn settle_commanded(
        &mut self,
        lengths: &[f64],
        start: &crate::sim3d::Config3,
        loads: &Loads,
    ) -> Result<(crate::sim3d::Settled3, bool), SimError> {
        match self {
            Self::Space(s) => s.settle_commanded(lengths, start, loads),
            Self::Plane(s) => {
                let (p, rot) = (&start.p_b, &start.rot_bp);
                let at = crate::sim::Config {
                    p_b: nalgebra::Vector2::new(p.x, p.y),
                    theta: rot.scaled_axis().z,
                    phi: 0.0,
                    psi: 0.0,
                };
                let s = s.settle_commanded(lengths, &at, loads.of(0))?;
                let quiet = s.settled;
                Ok((in_space(s, loads), quiet))
            }
        }
    }
}

/// rapier2d's settled state in the plane z = 0 of frame b (θ about z, the one loop's φ, ψ).
fn in_space(s: crate::sim::Settled, loads: &Loads) -> crate::sim3d::Settled3 {
    let c = &s.config;
    crate::sim3d::Settled3 {
        target_b: Vector3::new(s.target_b.x, s.target_b.y, 0.0),
        loads: loads.clone(),
        config: crate::sim3d::Config3 {
            p_b: Vector3::new(c.p_b.x, c.p_b.y, 0.0),
            rot_bp: Rotation3::from_axis_angle(&Vector3::z_axis(), c.theta),
            phi: vec![c.phi],
            psi: vec![c.psi],
        },
        tensions: s.tensions,
        rest_lengths: s.rest_lengths,
        steps: s.steps,
        corrections: s.corrections,
        kinetic_energy: s.kinetic_energy,
        residual: s.residual,
        position_error: s.position_error,
        slack: s.slack,
    }
}

/// The simulation holding the winches of `answer` under each of its loads, the MP placed at
/// rest at the desired pose (the drums and end-effectors at their reference) each time: the
/// settled states, one per load, in `answer`'s order. A load whose MP does not become quiet
/// within the scene's `max_steps`, or a pose whose winches were not set, is an unsettled pose
/// (in its line); any other failure of the simulation ends the study.
pub fn settle_held(
    settler: &mut HeldSettler,
    answer: &HeldAnswer,
) -> Result<Vec<Result<crate::sim3d::Settled3, SimError>>, SimError> {
    let loops = match settler {
        HeldSettler::Space(s) => s.world().robot().loops.len(),
        HeldSettler::Plane(_) => 1,
    };
    let start = crate::sim3d::Config3 {
        p_b: answer.p_b,
        rot_bp: answer.rot_bp,
        phi: vec![0.0; loops],
        psi: vec![0.0; loops],
    };
    let p = answer.p_b;
    let what = |d: &Loads| format!("P = ({:.4}, {:.4}, {:.4}) m, δt = {d} N", p.x, p.y, p.z);
    answer
        .loads
        .iter()
        .map(|load| {
            let Ok(w) = &answer.winches else {
                return Ok(Err(SimError::Unsettled {
                    what: format!(
                        "{} (no tension distribution set its winches)",
                        what(&load.loads)
                    ),
                    slack: Vec::new(),
                }));
            };
            match settler.settle_commanded(&w.lengths, &start, &load.loads) {
                Ok((s, true)) => Ok(Ok(s)),
                Ok((s, false)) => Ok(Err(SimError::Unsettled {
                    what: what(&load.loads),
                    slack: s.slack,
                })),
                Err(e) if e.is_unsettled() => Ok(Err(e)),
                Err(e) => Err(e),
            }
        })
        .collect()
}

/// One cell of a held robot's map (`cableloop map`): the MP level at P under one load.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldMapCell {
    pub p_b: Vector3<f64>,
    /// Index of the load in the map's `delta_t`.
    pub load: usize,
    /// The largest margin of a distribution under this load ([`largest_margin`]) [N]: ≥ 0
    /// where the pose is wrench-feasible; `None` where no tensions balance it at all.
    pub margin: Option<f64>,
    /// Per loop, the least and largest δt of that loop (the others as in this load) with a
    /// distribution within the bounds ([`load_range`]) [N]; `None` where none is feasible.
    pub load_range: Vec<Option<(f64, f64)>>,
    /// The MP held by the winches set there at δt = 0 (the scene's method), under this load:
    /// `None` without winches or a rest.
    pub rest: Option<HeldRest>,
}

/// The held MP's rest in a map cell.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldRest {
    pub rot_bp: Rotation3<f64>,
    /// The angle from the desired (level) orientation [rad].
    pub tilt: f64,
    /// |P − desired P| [m].
    pub displacement: f64,
    pub min_tension: f64,
    /// Taut and stable.
    pub held: bool,
}

/// Maps `spec` (the MP level at each grid point) over a held robot, in parallel; cells with z
/// outer, then y, x inner, the loads innermost. `progress` ticks once per grid row.
pub fn run_held_map(
    robot: &SpatialRobot,
    tensions: &Tensions,
    spec: &super::spatial::SpatialMapSpec,
    progress: crate::Progress,
) -> Result<Vec<HeldMapCell>, crate::Cancelled> {
    use rayon::prelude::*;
    let [nx, ny, nz] = spec.grid;
    let bounds = tensions.bounds(robot.cables.len());
    let level = Rotation3::identity();
    let directions: Vec<_> = (0..robot.loops.len())
        .map(|j| Balance::spatial_load_direction(robot, j))
        .collect();
    let rows: Vec<Vec<HeldMapCell>> = (0..ny * nz)
        .into_par_iter()
        .map(|row| {
            progress.go_on()?;
            let (j, k) = (row % ny, row / ny);
            let mut cells = Vec::with_capacity(nx * spec.delta_t.len());
            for i in 0..nx {
                let p = spec.point(i, j, k);
                let answer = solve_held(robot, tensions, spec.contact, &p, &level, &spec.delta_t);
                for (load, (d, held)) in spec.delta_t.iter().zip(&answer.loads).enumerate() {
                    let balance = balance(robot, spec.contact, &p, &level, d);
                    let margin = balance
                        .as_ref()
                        .ok()
                        .and_then(|b| largest_margin(b, &bounds).ok())
                        .map(|(m, _)| m);
                    let load_range = directions
                        .iter()
                        .enumerate()
                        .map(|(l, e)| {
                            let b = balance.as_ref().ok()?;
                            let (lo, hi) = load_range(b, &bounds, e).ok()??;
                            Some((d.of(l) + lo, d.of(l) + hi))
                        })
                        .collect();
                    let rest = match &held.rest {
                        Some(Ok(e)) => Some(HeldRest {
                            rot_bp: e.pose.rot_bp,
                            tilt: angle_between(&e.pose.rot_bp, &level),
                            displacement: (e.pose.p_b - p).norm(),
                            min_tension: e.tensions.iter().copied().fold(f64::INFINITY, f64::min),
                            held: e.stable && e.slack.is_empty(),
                        }),
                        _ => None,
                    };
                    cells.push(HeldMapCell {
                        p_b: p,
                        load,
                        margin,
                        load_range,
                        rest,
                    });
                }
            }
            progress.tick();
            Ok(cells)
        })
        .collect::<Result<_, crate::Cancelled>>()?;
    Ok(rows.into_iter().flatten().collect())
}

/// One via point of a held robot's `run`: the desired pose (P at the via point, the MP level)
/// under both contact models, and the simulation holding the same winches.
#[derive(Debug, Clone)]
pub struct HeldRow {
    /// The via point's name.
    pub via: String,
    /// P at the via point, frame b [m].
    pub p_b: Vector3<f64>,
    /// The statics with fixed anchor points, one [`HeldLoad`] per study load.
    pub fixed: HeldAnswer,
    /// The drum model (only for a robot with loops).
    pub wrap: Option<HeldAnswer>,
    /// With the simulation: rapier3d holding the winches of its contact model's answer, one
    /// settled state (or why it did not settle) per load.
    pub sim: Option<Vec<Result<crate::sim3d::Settled3, SimError>>>,
}

impl HeldRow {
    /// The statics under `contact`.
    pub fn answer(&self, contact: ContactModel) -> &HeldAnswer {
        match contact {
            ContactModel::Wrap => self.wrap.as_ref().unwrap_or(&self.fixed),
            ContactModel::Fixed => &self.fixed,
        }
    }
}

/// `run` on a held robot: at each via point (the MP level) the winches set from the scene's
/// distribution at δt = 0 and the rest under each study load (both contact models), and with
/// `sim` (the simulation's contact model) the simulation holding the same winches (rapier2d
/// on `planar`, the planar scene `scene` lifts, else rapier3d). `progress` ticks once per
/// simulated load.
pub fn run_held_path(
    scene: &crate::scene::SpatialScene,
    planar: Option<&crate::scene::Scene>,
    tensions: &Tensions,
    sim: Option<ContactModel>,
    progress: crate::Progress,
) -> Result<Vec<HeldRow>, SimError> {
    let robot = &scene.robot;
    let deltas = scene.study.delta_t.loads();
    let level = Rotation3::identity();
    let mut settler = match sim {
        Some(contact) => Some(HeldSettler::new(scene, planar, contact, &scene.via_b[0])?),
        None => None,
    };
    let mut rows = Vec::with_capacity(scene.via_b.len());
    for (p, name) in scene.via_b.iter().zip(&scene.via_names) {
        let held = |c| solve_held(robot, tensions, c, p, &level, deltas);
        let fixed = held(ContactModel::Fixed);
        let wrap = (!robot.loops.is_empty()).then(|| held(ContactModel::Wrap));
        let mut row = HeldRow {
            via: name.clone(),
            p_b: *p,
            fixed,
            wrap,
            sim: None,
        };
        if let (Some(s), Some(contact)) = (settler.as_mut(), sim) {
            let settled = settle_held(s, row.answer(contact))?;
            for _ in &settled {
                progress.tick();
            }
            progress.go_on()?;
            row.sim = Some(settled);
        }
        rows.push(row);
    }
    Ok(rows)
}
