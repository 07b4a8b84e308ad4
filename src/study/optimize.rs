//! Design optimisation (the paper's Sec. 8 future work): the free parameters of the scene's
//! `[optimize]` section chosen to minimise the worst parasitic inclination along the path.
//!
//! **Objective** (Approach 1 on `optimize.samples` path samples, under the contact model asked
//! for — the drum model by default, so that the physical θp is minimised): the worst |θp| at the design
//! δt, in degrees, plus a penalty of 1 (degree) per newton of constraint violation. The
//! constraints: at every sample and for δt = 0 and every study δt, the followed branch is taut
//! and stable with every tension ≥ `tension_margin`; and, with `max_natural_inclination`, the
//! natural inclination |θn| at every sample below it (a design that hangs the MP steeply tilted
//! is no answer even if its θp is small); and, with the scene's `[interference]` shapes, no
//! cable interfering at any (δt, sample). A sample with no physical equilibrium counts as a
//! violation of margin + 10 N, each degree of |θn| over the limit and each interfering
//! (δt, sample) as 1 N; a design the
//! scene rules refuse (e.g. a loop whose strands would turn the drum the wrong way) costs
//! [`REFUSED`].
//!
//! **In space** ([`SpatialScene`]) the same objective and constraints on the statics over SO(3)
//! ([`crate::solvers::spatial`], the contact model asked for): θp is the angle of the
//! parasitic rotation R_loaded R_naturalᵀ and θn the angle of R_natural (so both are ≥ 0; on a
//! planar robot seen in 3-D they are |θp| and |θn| of the plane), the branch followed from
//! sample to sample ([`spatial::follow`]); there is no loop capacity in space.
//!
//! **Search**: argmin's particle swarm over the bounds (seeded, so runs are reproducible), then
//! argmin's Nelder–Mead from the swarm's best, on the cost of the design clamped to the bounds
//! plus a penalty for leaving them.

use super::path::run_path_study;
use super::pose::{Models, parasitic};
use crate::model::{ContactModel, Loads};
use crate::scene::design::{DesignFile, apply, bounds, design_vector};
use crate::scene::{Optimize, Scene, SceneError, SceneFile, SpatialScene, SpatialSceneFile};
use crate::sim::{Settler, SimError};
use crate::solvers::{capacity, spatial};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;
use std::sync::Mutex;

/// Cost of a design that the scene's rules refuse.
pub const REFUSED: f64 = 1e4;
/// Violation charged for a sample with no taut, stable equilibrium [N], on top of the margin.
const NO_EQUILIBRIUM: f64 = 10.0;
/// Violation charged for a (δt, sample) pair where a cable interferes [N].
const INTERFERING: f64 = 1.0;

/// What a design does along the path (Approach 1).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignMetrics {
    /// Normalised arc length of each sample.
    pub s: Vec<f64>,
    /// θp at the design δt per sample [rad] (`None` where it has no physical equilibrium).
    pub thetap: Vec<Option<f64>>,
    /// Largest |θp| over the samples [rad]; `None` if some sample has none.
    pub worst_thetap: Option<f64>,
    /// Mean |θp| over the samples [rad].
    pub mean_thetap: Option<f64>,
    /// Smallest tension over every sample and every δt (0 and the study's) [N].
    pub min_tension: Option<f64>,
    /// Smallest loop capacity along the path [N] (see [`capacity`]); `None` when not computed
    /// or not available for this robot.
    pub min_capacity: Option<f64>,
    /// (δt, sample) pairs with no taut, stable equilibrium.
    pub infeasible: usize,
    /// (δt, sample) pairs where a cable interferes (with the scene's `[interference]`).
    pub interfering: usize,
    /// Largest |θn| over the samples [rad].
    pub worst_thetan: Option<f64>,
    /// Σ of constraint shortfalls [N, and deg of |θn| over its limit].
    pub violation: f64,
}

impl DesignMetrics {
    /// Every constraint holds.
    pub fn feasible(&self) -> bool {
        self.violation == 0.0
    }

    /// The objective [deg + 1/N · N].
    pub fn cost(&self) -> f64 {
        let worst = self
            .worst_thetap
            .map_or(90.0, |t| t.to_degrees().abs().min(90.0));
        worst + self.violation
    }
}

/// The scene the objective looks at: the optimisation's samples, and the design δt among the
/// study's.
pub fn objective_scene(scene: &Scene, opt: &Optimize) -> Scene {
    let mut s = scene.clone();
    s.path.samples = opt.samples;
    if !s.study.delta_t.contains_every(opt.delta_t) {
        let d = crate::scene::values::Finite::new(opt.delta_t).expect("a validated design δt");
        s.study.delta_t.push(d);
    }
    s
}

/// The physical answer of one (δt, sample) pair as the objective counts it: its smallest
/// tension and whether a cable interferes; `None` where there is none.
type Pair = Option<(f64, bool)>;

/// The metrics from what a design does at each sample: `thetap` at the design δt, `thetan`,
/// and every (δt, sample) pair, the natural track first (one order in both dimensions, so that
/// the sums are the same).
fn assemble(
    opt: &Optimize,
    s: Vec<f64>,
    thetap: Vec<Option<f64>>,
    thetan: &[Option<f64>],
    pairs: impl Iterator<Item = Pair>,
    min_capacity: Option<f64>,
) -> DesignMetrics {
    let worst_thetap = thetap
        .iter()
        .map(|t| t.map(f64::abs))
        .collect::<Option<Vec<_>>>()
        .map(|v| v.into_iter().fold(0.0, f64::max));
    let mean_thetap = worst_thetap
        .map(|_| thetap.iter().flatten().map(|t| t.abs()).sum::<f64>() / thetap.len() as f64);
    let (mut violation, mut infeasible, mut min_tension) = (0.0, 0, f64::INFINITY);
    let mut interfering = 0;
    let worst_thetan = thetan.iter().flatten().map(|t| t.abs()).reduce(f64::max);
    if let Some(limit) = opt.max_natural_inclination {
        for t in thetan.iter().flatten() {
            violation += (t.abs() - limit).max(0.0).to_degrees();
        }
    }
    for pair in pairs {
        match pair {
            Some((t, interferes)) => {
                min_tension = min_tension.min(t);
                violation += (opt.tension_margin - t).max(0.0);
                if interferes {
                    interfering += 1;
                    violation += INTERFERING;
                }
            }
            None => {
                infeasible += 1;
                violation += opt.tension_margin + NO_EQUILIBRIUM;
            }
        }
    }
    DesignMetrics {
        s,
        thetap,
        worst_thetap,
        mean_thetap,
        min_tension: min_tension.is_finite().then_some(min_tension),
        min_capacity,
        infeasible,
        interfering,
        worst_thetan,
        violation,
    }
}

fn smallest(tensions: &[f64]) -> f64 {
    tensions.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Evaluates a design (`scene` as [`objective_scene`] made it) with Approach 1 under `contact`;
/// `with_capacity` adds the loop capacity along the path (for the report, not the objective).
pub fn evaluate(
    scene: &Scene,
    opt: &Optimize,
    contact: ContactModel,
    with_capacity: bool,
) -> Option<DesignMetrics> {
    let study = run_path_study(scene, Models::approach1(contact)).ok()?;
    let design = study.loaded.iter().position(|t| t.delta_t == opt.delta_t)?;
    let thetap: Vec<Option<f64>> = study
        .natural
        .answers
        .iter()
        .zip(&study.loaded[design].answers)
        .map(|(n, l)| parasitic(n, l).0)
        .collect();
    let checker = scene.interference_checker();
    let thetan: Vec<Option<f64>> = study.natural.answers.iter().map(|a| a.theta1()).collect();
    let pairs = std::iter::once(&study.natural)
        .chain(&study.loaded)
        .flat_map(|track| &track.answers)
        .map(|a| {
            let e = a.equilibrium()?;
            let interferes = checker
                .as_ref()
                .is_some_and(|k| !k.check(&a.p_b, e.theta, 0.0, 0.0).is_empty());
            Some((smallest(&e.tensions), interferes))
        });
    let min_capacity = if with_capacity && capacity::check_architecture(&scene.robot).is_ok() {
        study
            .natural
            .answers
            .iter()
            .map(|n| {
                n.theta1()
                    .map(|th| capacity::loop_capacity(&scene.robot, contact, &n.p_b, th).delta_t)
            })
            .collect::<Option<Vec<_>>>()
            .map(|v| v.into_iter().fold(f64::INFINITY, f64::min))
    } else {
        None
    };
    let s = study.samples.iter().map(|s| s.s).collect();
    Some(assemble(opt, s, thetap, &thetan, pairs, min_capacity))
}

/// Evaluates a spatial design on `opt`'s samples under `contact`: every study load and the
/// design δt (on every loop), each branch followed along the path ([`super::spatial::follow_path`]).
pub fn evaluate_in_space(
    scene: &SpatialScene,
    opt: &Optimize,
    contact: ContactModel,
) -> Option<DesignMetrics> {
    use rayon::prelude::*;
    let samples = scene.path(opt.samples).sample();
    let mut loads = scene.study.delta_t.loads().to_vec();
    if !scene.study.delta_t.contains_every(opt.delta_t) {
        loads.push(Loads::every(opt.delta_t));
    }
    let design = loads
        .iter()
        .position(|l| l.uniform() == Some(opt.delta_t))?;
    let robot = &scene.robot;
    let natural = super::spatial::follow_path(robot, contact, &samples, &Loads::every(0.0), None);
    let loaded: Vec<_> = loads
        .par_iter()
        .map(|l| super::spatial::follow_path(robot, contact, &samples, l, Some(&natural)))
        .collect();
    let thetap = natural
        .iter()
        .zip(&loaded[design])
        .map(|(n, l)| {
            Some(spatial::angle_between(
                &l.as_ref()?.rot_bp,
                &n.as_ref()?.rot_bp,
            ))
        })
        .collect();
    let thetan: Vec<Option<f64>> = natural
        .iter()
        .map(|n| n.as_ref().map(|e| spatial::rotation_angle(&e.rot_bp)))
        .collect();
    let checker = scene.interference_checker();
    let pairs = std::iter::once(&natural).chain(&loaded).flat_map(|track| {
        track.iter().zip(&samples).map(|(e, at)| {
            let e = e.as_ref()?;
            let interferes = checker
                .as_ref()
                .is_some_and(|k| !k.check(&at.p_b, &e.rot_bp, &[], &[]).is_empty());
            Some((smallest(&e.tensions), interferes))
        })
    });
    let s = samples.iter().map(|s| s.s).collect();
    Some(assemble(opt, s, thetap, &thetan, pairs, None))
}

/// A scene of either dimension as the optimisation sees it: its file, its `[optimize]`, the
/// objective's metrics of its design and the simulation's re-check.
pub trait Designed: Sized + Clone + Send + Sync {
    /// The scene file as written, which the design vector is applied to.
    type File: DesignFile + Send + Sync;
    /// Validates a scene file; `source` names it in errors.
    fn from_design(file: &Self::File, source: &str) -> Result<Self, SceneError>;
    /// Parses and validates scene text.
    fn from_text(text: &str, source: &str) -> Result<Self, SceneError>;
    fn optimize(&self) -> Option<&Optimize>;
    /// The metrics of this design on `opt`'s samples under `contact` (`with_capacity`: the loop
    /// capacity too, where the dimension has one); `None` where it cannot be evaluated.
    fn metrics(
        &self,
        opt: &Optimize,
        contact: ContactModel,
        with_capacity: bool,
    ) -> Option<DesignMetrics>;
    /// Whether `other` is the same robot.
    fn same_robot(&self, other: &Self) -> bool;
    fn has_mechanism(&self) -> bool;
    /// The name reports give the statics under `contact`.
    fn statics_name(contact: ContactModel) -> &'static str;
    /// θp at the via points in the simulation against the statics (see [`sim_check`]).
    fn sim_check(&self, contact: ContactModel, delta_t: f64) -> Result<SimCheck, SimError>;
}

impl Designed for Scene {
    type File = SceneFile;
    fn from_design(file: &SceneFile, source: &str) -> Result<Self, SceneError> {
        Scene::from_file(file, source)
    }
    fn from_text(text: &str, source: &str) -> Result<Self, SceneError> {
        Scene::from_toml(text, source)
    }
    fn optimize(&self) -> Option<&Optimize> {
        self.optimize.as_ref()
    }
    fn metrics(
        &self,
        opt: &Optimize,
        contact: ContactModel,
        with_capacity: bool,
    ) -> Option<DesignMetrics> {
        evaluate(&objective_scene(self, opt), opt, contact, with_capacity)
    }
    fn same_robot(&self, other: &Self) -> bool {
        self.robot == other.robot
    }
    fn has_mechanism(&self) -> bool {
        self.mechanism.is_some()
    }
    fn statics_name(contact: ContactModel) -> &'static str {
        contact.statics_name()
    }
    fn sim_check(&self, contact: ContactModel, delta_t: f64) -> Result<SimCheck, SimError> {
        sim_check(self, contact, delta_t)
    }
}

impl Designed for SpatialScene {
    type File = SpatialSceneFile;
    fn from_design(file: &SpatialSceneFile, source: &str) -> Result<Self, SceneError> {
        SpatialScene::from_file(file).map_err(|e| e.in_file(source))
    }
    fn from_text(text: &str, source: &str) -> Result<Self, SceneError> {
        SpatialScene::from_toml(text, source)
    }
    fn optimize(&self) -> Option<&Optimize> {
        self.optimize.as_ref()
    }
    fn metrics(&self, opt: &Optimize, contact: ContactModel, _: bool) -> Option<DesignMetrics> {
        evaluate_in_space(self, opt, contact)
    }
    fn same_robot(&self, other: &Self) -> bool {
        self.robot == other.robot
    }
    fn has_mechanism(&self) -> bool {
        self.mechanism.is_some()
    }
    fn statics_name(contact: ContactModel) -> &'static str {
        match contact {
            ContactModel::Fixed => "statics over SO(3)",
            ContactModel::Wrap => "statics over SO(3) on the drum",
        }
    }
    fn sim_check(&self, contact: ContactModel, delta_t: f64) -> Result<SimCheck, SimError> {
        let mech = self.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
        let settler = || {
            crate::sim3d::Settler3::new(
                &self.robot,
                mech,
                contact,
                &self.simulation,
                &self.via_b[0],
            )
        };
        let (mut natural, mut loaded) = (settler()?, settler()?);
        let settled = |r: Result<crate::sim3d::Settled3, SimError>| match r {
            Ok(s) => Ok(Some(s)),
            Err(e) if e.is_unsettled() => Ok(None),
            Err(e) => Err(e),
        };
        let mut via = Vec::with_capacity(self.via_b.len());
        for (p_b, name) in self.via_b.iter().zip(&self.via_names) {
            let n = settled(natural.settle(p_b, 0.0))?;
            let m = settled(loaded.settle(p_b, delta_t))?;
            let sim = n
                .zip(m)
                .map(|(n, m)| spatial::angle_between(&m.config.rot_bp, &n.config.rot_bp));
            let statics = super::spatial::solve_point(&self.robot, contact, p_b, &[delta_t]);
            let a1 = statics
                .first()
                .and_then(|a| a.parasitic())
                .map(|r| spatial::rotation_angle(&r));
            via.push((name.clone(), sim, a1));
        }
        Ok(SimCheck { via })
    }
}

/// About how many evaluations [`run_optimize`] makes: the start, the swarm's particles ×
/// (iterations + 1), and about two per Nelder–Mead iteration.
pub fn evaluations(opt: &Optimize) -> usize {
    1 + opt.particles * (opt.iterations + 1) + 2 * opt.polish_iterations
}

/// Which search an evaluation belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    Swarm,
    Polish,
}

impl Stage {
    pub fn name(&self) -> &'static str {
        match self {
            Self::Swarm => "swarm",
            Self::Polish => "polish",
        }
    }
}

/// One evaluation of the objective.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceRow {
    pub evaluation: usize,
    pub stage: Stage,
    pub cost: f64,
    /// Best cost so far.
    pub best: f64,
}

/// Everything `cableloop optimize` reports.
#[derive(Debug, Clone)]
pub struct Optimized<S: Designed = Scene> {
    /// The statics model the objective used.
    pub contact: ContactModel,
    /// Its name in reports ([`Designed::statics_name`]).
    pub statics: &'static str,
    /// The design vectors (free coordinates only, in `[optimize] free` order).
    pub x_before: Vec<f64>,
    pub x_after: Vec<f64>,
    /// The scene file with the best design applied.
    pub file_after: S::File,
    /// The scenes before and after (validated).
    pub before_scene: S,
    pub after_scene: S,
    /// Metrics on the objective's samples, with the loop capacity.
    pub before: DesignMetrics,
    pub after: DesignMetrics,
    pub trace: Vec<TraceRow>,
}

/// Why the optimisation could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimizeError {
    #[error("the scene has no [optimize] section")]
    NoSection,
    #[error("the starting design cannot be evaluated (no branch along the path)")]
    Start,
    #[error("the optimiser failed: {0}")]
    Solver(String),
    #[error("{0}")]
    ReadBack(String),
    /// The caller asked the optimisation to stop ([`crate::Watch::cancelled`]).
    #[error(transparent)]
    Cancelled(#[from] crate::Cancelled),
    #[error(
        "no design within the bounds satisfies the constraints (best: {infeasible} \
         (δt, sample) pair(s) without a taut, stable equilibrium, violation {violation:.3} (N of \
         tension margin, degrees of θn over its limit)); widen the bounds, or lower \
         optimize.tension_margin or raise optimize.max_natural_inclination"
    )]
    Infeasible { infeasible: usize, violation: f64 },
}

struct Objective<'a, S: Designed> {
    raw: &'a S::File,
    opt: &'a Optimize,
    contact: ContactModel,
    lower: Vec<f64>,
    upper: Vec<f64>,
    stage: Mutex<Stage>,
    trace: Mutex<Vec<TraceRow>>,
    progress: crate::Progress<'a>,
}

impl<S: Designed> Objective<'_, S> {
    /// Cost of the design `x` inside the bounds.
    fn inside(&self, x: &[f64]) -> f64 {
        let file = apply(self.raw, self.opt, x);
        let Ok(scene) = S::from_design(&file, "(design)") else {
            return REFUSED;
        };
        scene
            .metrics(self.opt, self.contact, false)
            .map_or(REFUSED, |m| m.cost())
    }

    fn record(&self, cost: f64) {
        let stage = *self.stage.lock().unwrap_or_else(|e| e.into_inner());
        let mut trace = self.trace.lock().unwrap_or_else(|e| e.into_inner());
        let best = trace.last().map_or(cost, |r| r.best.min(cost));
        let evaluation = trace.len() + 1;
        self.progress.tick();
        trace.push(TraceRow {
            evaluation,
            stage,
            cost,
            best,
        });
    }
}

/// The objective as argmin sees it (argmin takes its problem by value; the trace stays ours).
struct Shared<'a, 'b, S: Designed>(&'a Objective<'b, S>);

impl<S: Designed> CostFunction for Shared<'_, '_, S> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        self.0.cost(x)
    }
}

impl<S: Designed> Objective<'_, S> {
    fn cost(&self, x: &[f64]) -> Result<f64, argmin::core::Error> {
        // A stop asked for ends the solver's run with an error ([`run_optimize`] says why).
        self.progress.go_on()?;
        // Nelder–Mead does not know the bounds: clamp, and charge for the distance outside
        // (relative to each coordinate's span).
        let mut outside = 0.0;
        let clamped: Vec<f64> = x
            .iter()
            .zip(self.lower.iter().zip(&self.upper))
            .map(|(v, (lo, hi))| {
                let c = v.clamp(*lo, *hi);
                outside += (v - c).abs() / (hi - lo);
                c
            })
            .collect();
        let cost = self.inside(&clamped) + 100.0 * outside;
        self.record(cost);
        Ok(cost)
    }
}

/// Runs the optimisation of the scene's `[optimize]` section with the statics under `contact`
/// (Approach 1 in the plane). `raw` is the parsed scene file `scene` was validated from.
/// `progress` is called once per evaluation of the objective (about [`evaluations`] of them).
pub fn run_optimize<S: Designed>(
    raw: &S::File,
    scene: &S,
    contact: ContactModel,
    progress: crate::Progress,
) -> Result<Optimized<S>, OptimizeError> {
    let opt = scene.optimize().ok_or(OptimizeError::NoSection)?;
    let (lower, upper) = bounds(opt);
    let x_before = design_vector(opt, raw);
    let objective = Objective::<S> {
        raw,
        opt,
        contact,
        lower: lower.clone(),
        upper: upper.clone(),
        stage: Mutex::new(Stage::Swarm),
        trace: Mutex::new(Vec::new()),
        progress,
    };
    let solver_err = |e: argmin::core::Error| match e.downcast::<crate::Cancelled>() {
        Ok(c) => OptimizeError::Cancelled(c),
        Err(e) => OptimizeError::Solver(e.to_string()),
    };
    // The starting design is evaluated first: it is part of the trace and of the best so far.
    let start_cost = objective.cost(&x_before).map_err(solver_err)?;
    let swarm = ParticleSwarm::new((lower.clone(), upper.clone()), opt.particles)
        .with_rng_generator(Xoshiro256PlusPlus::seed_from_u64(opt.seed));
    let result = Executor::new(Shared(&objective), swarm)
        .configure(|s| s.max_iters(opt.iterations as u64))
        .run()
        .map_err(solver_err)?;
    let state = result.state();
    let mut best = (x_before.clone(), start_cost);
    if let Some(p) = state.best_individual.as_ref()
        && state.get_best_cost() < best.1
    {
        best = (p.position.clone(), state.get_best_cost());
    }
    if opt.polish_iterations > 0 {
        *objective.stage.lock().unwrap_or_else(|e| e.into_inner()) = Stage::Polish;
        let mut simplex = vec![best.0.clone()];
        for k in 0..best.0.len() {
            let mut v = best.0.clone();
            let step = 0.05 * (upper[k] - lower[k]);
            v[k] = if v[k] + step <= upper[k] {
                v[k] + step
            } else {
                v[k] - step
            };
            simplex.push(v);
        }
        let nm = NelderMead::new(simplex)
            .with_sd_tolerance(1e-7)
            .map_err(solver_err)?;
        let result = Executor::new(Shared(&objective), nm)
            .configure(|s| s.max_iters(opt.polish_iterations as u64))
            .run()
            .map_err(solver_err)?;
        let state = result.state();
        if let Some(p) = state.get_best_param()
            && state.get_best_cost() < best.1
        {
            best = (p.clone(), state.get_best_cost());
        }
    }
    let x_after: Vec<f64> = best
        .0
        .iter()
        .zip(lower.iter().zip(&upper))
        .map(|(v, (lo, hi))| v.clamp(*lo, *hi))
        .collect();
    let file_after = apply(raw, opt, &x_after);
    let after_scene = S::from_design(&file_after, "(optimised design)")
        .map_err(|e| OptimizeError::Solver(format!("the best design is refused: {e}")))?;
    let before = scene
        .metrics(opt, contact, true)
        .ok_or(OptimizeError::Start)?;
    let after = after_scene
        .metrics(opt, contact, true)
        .ok_or(OptimizeError::Start)?;
    if !after.feasible() {
        return Err(OptimizeError::Infeasible {
            infeasible: after.infeasible,
            violation: after.violation,
        });
    }
    let trace = objective
        .trace
        .into_inner()
        .unwrap_or_else(|e| e.into_inner());
    Ok(Optimized {
        contact,
        statics: S::statics_name(contact),
        x_before,
        x_after,
        file_after,
        before_scene: scene.clone(),
        after_scene,
        before,
        after,
        trace,
    })
}

/// Checks that `toml`, the text of `optimized.toml`, is a scene `cableloop run` accepts and
/// that it holds the optimised robot (`after`).
pub fn check_read_back<S: Designed>(toml: &str, after: &S) -> Result<(), OptimizeError> {
    let reread = S::from_text(toml, "optimized.toml")
        .map_err(|e| OptimizeError::ReadBack(format!("optimized.toml does not read back: {e}")))?;
    if !reread.same_robot(after) {
        return Err(OptimizeError::ReadBack(
            "optimized.toml does not read back as the optimised robot".into(),
        ));
    }
    Ok(())
}

/// θp at the via points in the simulation, for the design δt (in space the angles of the
/// parasitic rotations).
#[derive(Debug, Clone, PartialEq)]
pub struct SimCheck {
    /// Per via point: name, θp of the simulation and of Approach 1 [rad] (`None` if it did not
    /// settle taut).
    pub via: Vec<(String, Option<f64>, Option<f64>)>,
}

impl SimCheck {
    /// Largest |θp| of the simulation over the via points [rad].
    pub fn worst(&self) -> Option<f64> {
        self.via
            .iter()
            .map(|v| v.1.map(f64::abs))
            .collect::<Option<Vec<_>>>()
            .map(|v| v.into_iter().fold(0.0, f64::max))
    }

    /// Largest |θp_sim − θp1| over the via points [rad].
    pub fn gap(&self) -> Option<f64> {
        self.via
            .iter()
            .map(|v| Some((v.1? - v.2?).abs()))
            .collect::<Option<Vec<_>>>()
            .map(|v| v.into_iter().fold(0.0, f64::max))
    }
}

/// Settles every via point of `scene` at δt = 0 and at `delta_t` in the simulation under
/// `contact` and compares θp with Approach 1 of the same contact model.
pub fn sim_check(scene: &Scene, contact: ContactModel, delta_t: f64) -> Result<SimCheck, SimError> {
    let mech = scene.mechanism.as_ref().ok_or(SimError::NoMechanism)?;
    let mut natural = Settler::new(&scene.robot, mech, &scene.simulation, contact)?;
    let mut loaded = Settler::new(&scene.robot, mech, &scene.simulation, contact)?;
    let mut via = Vec::with_capacity(scene.path.via_b.len());
    for (p_b, name) in scene.path.via_b.iter().zip(&scene.path.via_names) {
        let n = natural.settle(p_b, 0.0)?;
        let m = loaded.settle(p_b, delta_t)?;
        let sim =
            (n.ok() && m.ok()).then(|| crate::model::angle_diff(m.config.theta, n.config.theta));
        let q =
            super::pose::solve_query(&scene.robot, Models::approach1(contact), p_b, delta_t).ok();
        let a1 = q.and_then(|q| parasitic(&q.natural, &q.loaded).0);
        via.push((name.clone(), sim, a1));
    }
    Ok(SimCheck { via })
}
