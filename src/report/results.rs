//! `results.csv`: one row per path sample and δt.

use super::{ReportError, deg, num};
use crate::model::Robot;
use crate::model::angle_diff;
use crate::study::{PathInterference, PathStudy, SimStudy, parasitic};

/// The CSV text: columns `s,px,py,delta_t,theta1_deg,theta2_deg,thetap1_deg,thetap2_deg,
/// t1..tn,l1..ln,taut,stable,slack,equilibria`, grouped by δt in study order, then by s.
/// θ in degrees, tensions in N, lengths in m. Where the branch has no taut, stable
/// equilibrium, θ1, θp1 and the tensions are left empty, `taut` is false and `slack` names the
/// cables (`C1;C3`). With the scene's `[interference]` shapes, `interference` (at Approach 1's
/// θ, drum and end-effector at their reference) and, with a simulation, `sim_interference` (at
/// the settled configuration) say `none` or name the pairs (`C3×support;C1×C2`).
///
/// The drum model (`drum`, Approach 1 with the strands leaving the drum at their tangent
/// points) follows the paper's columns: `theta1_wrap_deg,thetap1_wrap_deg,t1_wrap..tn_wrap,
/// taut_wrap,stable_wrap`, empty and `false` in the same way where its branch is not taut.
///
/// With a simulation, the columns `theta_sim_deg,thetap_sim_deg,t1_sim..tn_sim,dt_sim,
/// sim_steps,sim_settled,sim_slack` follow: the settled θ (left empty where the pose did not
/// settle or a cable went slack), θ_p of the simulation (θ_sim − θ_sim at δt = 0), the
/// measured tensions and δt = t_second − t_first, the steps spent, and the slack cables.
pub fn results_csv(
    robot: &Robot,
    study: &PathStudy,
    drum: &PathStudy,
    sim: Option<&SimStudy>,
    interference: Option<&PathInterference>,
) -> Result<Vec<u8>, ReportError> {
    rows(robot, study, drum, sim, interference).map_err(|e| ReportError::new("results.csv", e))
}

fn rows(
    robot: &Robot,
    study: &PathStudy,
    drum: &PathStudy,
    sim: Option<&SimStudy>,
    interference: Option<&PathInterference>,
) -> Result<Vec<u8>, csv::Error> {
    let n = robot.cables.len();
    let mut header: Vec<String> = [
        "s",
        "px",
        "py",
        "delta_t",
        "theta1_deg",
        "theta2_deg",
        "thetap1_deg",
        "thetap2_deg",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend((1..=n).map(|i| format!("t{i}")));
    header.extend((1..=n).map(|i| format!("l{i}")));
    header.extend(["taut", "stable", "slack", "equilibria"].map(String::from));
    header.extend(["theta1_wrap_deg", "thetap1_wrap_deg"].map(String::from));
    header.extend((1..=n).map(|i| format!("t{i}_wrap")));
    header.extend(["taut_wrap", "stable_wrap"].map(String::from));
    if sim.is_some() {
        header.extend(["theta_sim_deg", "thetap_sim_deg"].map(String::from));
        header.extend((1..=n).map(|i| format!("t{i}_sim")));
        header.extend(["dt_sim", "sim_steps", "sim_settled", "sim_slack"].map(String::from));
    }
    if let Some(i) = interference {
        header.push("interference".into());
        if i.sim.is_some() {
            header.push("sim_interference".into());
        }
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    for (j, track) in study.loaded.iter().enumerate() {
        for (k, a) in track.answers.iter().enumerate() {
            let natural = &study.natural.answers[k];
            let (p1, p2) = parasitic(natural, a);
            let e = a.equilibrium();
            let shown = a.branch_equilibrium();
            let mut row = vec![
                study.samples[k].s.to_string(),
                a.p_b.x.to_string(),
                a.p_b.y.to_string(),
                a.delta_t.to_string(),
                num(deg(a.theta1())),
                num(deg(a.theta2())),
                num(deg(p1)),
                num(deg(p2)),
            ];
            row.extend((0..n).map(|i| num(e.map(|e| e.tensions[i]))));
            row.extend((0..n).map(|i| num(shown.map(|e| e.lengths[i]))));
            row.push(e.is_some().to_string());
            row.push(shown.is_some_and(|e| e.stable).to_string());
            row.push(a.slack.join(";"));
            row.push(a.equilibria.len().to_string());
            let dw = &drum.loaded[j].answers[k];
            let we = dw.equilibrium();
            row.push(num(deg(dw.theta1())));
            row.push(num(deg(parasitic(&drum.natural.answers[k], dw).0)));
            row.extend((0..n).map(|i| num(we.map(|e| e.tensions[i]))));
            row.push(we.is_some().to_string());
            row.push(
                dw.branch_equilibrium()
                    .is_some_and(|e| e.stable)
                    .to_string(),
            );
            if let Some(sim) = sim {
                let r = &sim.loaded[j].samples[k];
                let n0 = &sim.natural.samples[k];
                let theta = r.ok().then_some(r.config.theta);
                let thetap = theta
                    .filter(|_| n0.ok())
                    .map(|t| angle_diff(t, n0.config.theta));
                row.push(num(deg(theta)));
                row.push(num(deg(thetap)));
                row.extend(r.tensions.iter().map(|t| num(Some(*t))));
                row.push(num(Some(r.delta_t_measured)));
                row.push(r.steps.to_string());
                row.push(r.settled.to_string());
                row.push(r.slack.join(";"));
            }
            if let Some(i) = interference {
                row.push(
                    i.analytic[j][k]
                        .as_deref()
                        .map(interference_cell)
                        .unwrap_or_default(),
                );
                if let Some(sim) = &i.sim {
                    row.push(interference_cell(&sim[j][k]));
                }
            }
            w.write_record(&row)?;
        }
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

/// `none`, or the interfering pairs joined by `;`.
pub(crate) fn interference_cell(list: &[String]) -> String {
    if list.is_empty() {
        "none".into()
    } else {
        list.join(";")
    }
}
