//! The JSON lines of `cableloop solve`: one object per queried point and δt.

use super::SimPose;
use super::deg;
use crate::model::Robot;
use crate::model::interference::Checker;
use crate::sim::Settled;
use crate::solvers::approach1::Equilibrium;
use crate::study::{PoseAnswer, PoseQuery, parasitic};
use serde::Serialize;

#[derive(Serialize)]
struct EquilibriumJson<'a> {
    theta_deg: f64,
    tensions: &'a [f64],
    lengths: &'a [f64],
    residual: f64,
    taut: bool,
    stable: bool,
    hessian_min_eig: f64,
    /// With pulleys: per cable (`null` for one without) where it leaves its pulley.
    #[serde(skip_serializing_if = "Option::is_none")]
    pulleys: Option<Vec<Option<PulleyJson>>>,
}

/// Where a cable leaves its pulley: the tangent point B (frame b) and the angle wrapped.
#[derive(Serialize)]
struct PulleyJson {
    exit: [f64; 2],
    wrap_deg: f64,
}

/// The equilibrium's `pulleys` (`None` for a robot without).
fn pulleys(e: &Equilibrium) -> Option<Vec<Option<PulleyJson>>> {
    (!e.pulleys.is_empty()).then(|| {
        e.pulleys
            .iter()
            .map(|p| {
                p.map(|(b, wrap)| PulleyJson {
                    exit: [b.x, b.y],
                    wrap_deg: wrap.to_degrees(),
                })
            })
            .collect()
    })
}

impl<'a> From<&'a Equilibrium> for EquilibriumJson<'a> {
    fn from(e: &'a Equilibrium) -> Self {
        Self {
            theta_deg: e.theta.to_degrees(),
            tensions: &e.tensions,
            lengths: &e.lengths,
            residual: e.residual,
            taut: e.taut,
            stable: e.stable,
            hessian_min_eig: e.hessian_min_eig,
            pulleys: pulleys(e),
        }
    }
}

#[derive(Serialize)]
struct Approach1Json<'a> {
    theta_deg: Option<f64>,
    tensions: Option<&'a [f64]>,
    lengths: Option<&'a [f64]>,
    residual: Option<f64>,
    taut: bool,
    stable: bool,
    slack: &'a [String],
    /// The physical equilibrium's (see [`EquilibriumJson`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pulleys: Option<Vec<Option<PulleyJson>>>,
    equilibria: Vec<EquilibriumJson<'a>>,
    cables: Vec<&'a str>,
    /// Drum model: strands with no tangent line for some orientation at this P.
    #[serde(skip_serializing_if = "<[String]>::is_empty")]
    no_tangent: &'a [String],
}

#[derive(Serialize)]
struct Approach2Json {
    theta_deg: Option<f64>,
    roots_deg: Vec<f64>,
    icr: Option<[f64; 2]>,
    coefficients: [f64; 7],
}

#[derive(Serialize)]
struct PairJson {
    approach1_deg: Option<f64>,
    approach2_deg: Option<f64>,
    approach1_wrap_deg: Option<f64>,
}

#[derive(Serialize)]
struct QueryJson<'a> {
    p: [f64; 2],
    delta_t: f64,
    /// The robot's class (`under-constrained`: every planar robot the statics takes).
    class: &'static str,
    approach1: Approach1Json<'a>,
    /// The drum model: Approach 1 with the strands leaving the drum at their tangent points.
    approach1_wrap: Approach1Json<'a>,
    approach2: Option<Approach2Json>,
    natural: PairJson,
    #[serde(skip_serializing_if = "Option::is_none")]
    parasitic: Option<PairJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sim: Option<SimPose>,
    /// With the scene's `[interference]` shapes: at Approach 1's θ (drum and end-effector at
    /// their reference); `null` without that equilibrium.
    #[serde(skip_serializing_if = "Option::is_none")]
    interference: Option<Option<Vec<String>>>,
    /// The same at the simulation's settled configuration (with its φ and ψ).
    #[serde(skip_serializing_if = "Option::is_none")]
    sim_interference: Option<Vec<String>>,
}

fn approach1_json<'a>(robot: &'a Robot, a: &'a PoseAnswer) -> Approach1Json<'a> {
    let e = a.equilibrium();
    Approach1Json {
        theta_deg: deg(a.theta1()),
        tensions: e.map(|e| e.tensions.as_slice()),
        lengths: e.map(|e| e.lengths.as_slice()),
        residual: e.map(|e| e.residual),
        taut: e.is_some(),
        stable: e.is_some_and(|e| e.stable),
        slack: &a.slack,
        pulleys: e.and_then(pulleys),
        equilibria: a.equilibria.iter().map(EquilibriumJson::from).collect(),
        cables: robot.cables.iter().map(|c| c.name.as_str()).collect(),
        no_tangent: &a.no_tangent,
    }
}

fn approach2_json(a: &PoseAnswer) -> Option<Approach2Json> {
    a.approach2.as_ref().map(|sol| Approach2Json {
        theta_deg: deg(a.theta2()),
        roots_deg: sol.roots.iter().map(|r| r.theta.to_degrees()).collect(),
        icr: a.root2().and_then(|r| r.icr_b).map(|i| [i.x, i.y]),
        coefficients: sol.coefficients,
    })
}

fn query<'a>(
    robot: &'a Robot,
    q: &'a PoseQuery,
    drum: &'a PoseQuery,
    sim: Option<&Settled>,
    checker: Option<&Checker>,
) -> QueryJson<'a> {
    let a = &q.loaded;
    let w = &drum.loaded;
    QueryJson {
        p: [a.p_b.x, a.p_b.y],
        delta_t: a.delta_t,
        class: robot.class().as_str(),
        approach1: approach1_json(robot, a),
        approach1_wrap: approach1_json(robot, w),
        approach2: approach2_json(a),
        natural: PairJson {
            approach1_deg: deg(q.natural.theta1()),
            approach2_deg: deg(q.natural.theta2()),
            approach1_wrap_deg: deg(drum.natural.theta1()),
        },
        parasitic: (a.delta_t != 0.0).then(|| {
            let (p1, p2) = parasitic(&q.natural, a);
            PairJson {
                approach1_deg: deg(p1),
                approach2_deg: deg(p2),
                approach1_wrap_deg: deg(parasitic(&drum.natural, w).0),
            }
        }),
        sim: sim.map(|r| SimPose::new(r, None, a.theta1(), w.theta1())),
        interference: checker.map(|k| a.theta1().map(|th| k.check(&a.p_b, th, 0.0, 0.0))),
        sim_interference: checker.zip(sim).map(|(k, r)| {
            let c = &r.config;
            k.check(&c.p_b, c.theta, c.phi, c.psi)
        }),
    }
}

/// One JSON object for a query (see the README's `cableloop solve`): `q` of the paper's
/// approaches, `drum` of the drum model at the same point and δt. `parasitic` appears when
/// δt ≠ 0; `natural` carries θ_n of every model. Non-finite numbers become `null`.
pub fn query_json(
    robot: &Robot,
    q: &PoseQuery,
    drum: &PoseQuery,
    sim: Option<&Settled>,
    checker: Option<&Checker>,
) -> String {
    serde_json::to_string(&query(robot, q, drum, sim, checker))
        .unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

/// The JSON lines of one point: `queries` (the paper's approaches, one per δt) and `drums`
/// (the drum model, the same δt), `sims` (one per δt) when the simulation ran; and whether all
/// were taut and stable in both statics models (and settled with every cable taut).
pub fn point_lines(
    robot: &Robot,
    queries: &[PoseQuery],
    drums: &[PoseQuery],
    sims: Option<&[Settled]>,
    checker: Option<&Checker>,
) -> (String, bool) {
    let ok = queries.iter().all(|q| q.loaded.equilibrium().is_some())
        && drums.iter().all(|q| q.loaded.equilibrium().is_some())
        && sims.is_none_or(|s| s.iter().all(Settled::ok));
    let mut out = String::with_capacity(queries.len() * 2048);
    for (k, (q, w)) in queries.iter().zip(drums).enumerate() {
        let sim = sims.and_then(|s| s.get(k));
        out.push_str(&query_json(robot, q, w, sim, checker));
        out.push('\n');
    }
    (out, ok)
}
