//! The JSON lines of `cableloop solve`: one object per queried point and δt.

use super::deg;
use crate::model::Robot;
use crate::solvers::approach1::Equilibrium;
use crate::study::{PoseAnswer, PoseQuery, parasitic};
use serde_json::{Value, json};

fn equilibrium_json(e: &Equilibrium) -> Value {
    json!({
        "theta_deg": e.theta.to_degrees(),
        "tensions": e.tensions,
        "lengths": e.lengths,
        "residual": e.residual,
        "taut": e.taut,
        "stable": e.stable,
        "hessian_min_eig": e.hessian_min_eig,
    })
}

fn approach1_json(robot: &Robot, a: &PoseAnswer) -> Value {
    let e = a.equilibrium();
    json!({
        "theta_deg": deg(a.theta1()),
        "tensions": e.map(|e| e.tensions.clone()),
        "lengths": e.map(|e| e.lengths.clone()),
        "residual": e.map(|e| e.residual),
        "taut": e.is_some(),
        "stable": e.is_some_and(|e| e.stable),
        "slack": a.slack,
        "equilibria": a.equilibria.iter().map(equilibrium_json).collect::<Vec<_>>(),
        "cables": robot.cables.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(),
    })
}

fn approach2_json(a: &PoseAnswer) -> Value {
    match &a.approach2 {
        None => Value::Null,
        Some(sol) => json!({
            "theta_deg": deg(a.theta2()),
            "roots_deg": sol.roots.iter().map(|r| r.theta.to_degrees()).collect::<Vec<_>>(),
            "icr": a.root2().and_then(|r| r.icr_b).map(|i| [i.x, i.y]),
            "coefficients": sol.coefficients,
        }),
    }
}

/// One JSON object for a query (see the README's `cableloop solve`). `parasitic` appears when
/// δt ≠ 0; `natural` carries θ_n of both approaches.
pub fn query_json(robot: &Robot, q: &PoseQuery) -> Value {
    let a = &q.loaded;
    let mut v = json!({
        "p": [a.p_b.x, a.p_b.y],
        "delta_t": a.delta_t,
        "approach1": approach1_json(robot, a),
        "approach2": approach2_json(a),
        "natural": {
            "approach1_deg": deg(q.natural.theta1()),
            "approach2_deg": deg(q.natural.theta2()),
        },
    });
    if a.delta_t != 0.0 {
        let (p1, p2) = parasitic(&q.natural, a);
        v["parasitic"] = json!({ "approach1_deg": deg(p1), "approach2_deg": deg(p2) });
    }
    v
}

/// Every query as one line of JSON text each, and whether all were taut and stable.
pub fn query_lines(robot: &Robot, queries: &[PoseQuery]) -> (String, bool) {
    let mut out = String::new();
    let mut all_ok = true;
    for q in queries {
        all_ok &= q.loaded.equilibrium().is_some();
        out.push_str(&query_json(robot, q).to_string());
        out.push('\n');
    }
    (out, all_ok)
}
