//! `results.csv`: one row per path sample and δt.

use super::deg;
use crate::model::Robot;
use crate::study::{PathStudy, parasitic};

fn num(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map(|x| x.to_string())
        .unwrap_or_default()
}

/// The CSV text: columns `s,px,py,delta_t,theta1_deg,theta2_deg,thetap1_deg,thetap2_deg,
/// t1..tn,l1..ln,taut,stable,slack,equilibria`, grouped by δt in study order, then by s.
/// θ in degrees, tensions in N, lengths in m. Where the branch has no taut, stable
/// equilibrium, θ1, θp1 and the tensions are left empty, `taut` is false and `slack` names the
/// cables (`C1;C3`).
pub fn results_csv(robot: &Robot, study: &PathStudy) -> Result<Vec<u8>, csv::Error> {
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
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    for track in &study.loaded {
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
            w.write_record(&row)?;
        }
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
