//! `dynamic.csv`: one row per recorded instant of the dynamic run.

use super::{ReportError, deg, num};
use crate::model::Robot;
use crate::model::angle_diff;
use crate::study::DynamicStudy;

/// Columns `time_s,s,px_cmd,py_cmd,px,py,theta_deg,thetan1_deg,thetam1_deg,thetap_sim_deg,
/// ee_deg,psi_deg,psi_cmd_deg,phi_deg,gear_error_deg,t1..tn,dt_sim,kinetic_energy,slack`.
/// θ is the support's orientation; ψ and φ the end-effector's and drum's rotations relative to
/// it, unwrapped (ψ grows past 360° as the end-effector turns); `ee_deg` = θ + ψ, the
/// end-effector's orientation in frame b. θ_n1 and θ_m1 are Approach 1 at the *measured* P
/// (δt = 0 and the run's δt) of the statics model matching the run's contact: the paper's for
/// `fixed`, the drum model's for `wrap`, whose columns are then `thetan1_wrap_deg` and
/// `thetam1_wrap_deg`; θp_sim = θ − θ_n1. With the scene's `[interference]` shapes, a last
/// column `interference` (`none` or the pairs) at the simulated configuration.
pub fn dynamic_csv(
    robot: &Robot,
    dynamic: &DynamicStudy,
    interference: Option<&[Vec<String>]>,
) -> Result<Vec<u8>, ReportError> {
    rows(robot, dynamic, interference).map_err(|e| ReportError::new("dynamic.csv", e))
}

fn rows(
    robot: &Robot,
    dynamic: &DynamicStudy,
    interference: Option<&[Vec<String>]>,
) -> Result<Vec<u8>, csv::Error> {
    let samples = &dynamic.samples;
    let suffix = dynamic.contact.suffix();
    let n = robot.cables.len();
    let mut header: Vec<String> = [
        "time_s",
        "s",
        "px_cmd",
        "py_cmd",
        "px",
        "py",
        "theta_deg",
        "thetan1_deg",
        "thetam1_deg",
        "thetap_sim_deg",
        "ee_deg",
        "psi_deg",
        "psi_cmd_deg",
        "phi_deg",
        "gear_error_deg",
    ]
    .map(String::from)
    .to_vec();
    header[7] = format!("thetan1{suffix}_deg");
    header[8] = format!("thetam1{suffix}_deg");
    header.extend((1..=n).map(|i| format!("t{i}")));
    header.extend(["dt_sim", "kinetic_energy", "slack"].map(String::from));
    if interference.is_some() {
        header.push("interference".into());
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    for (row_index, d) in samples.iter().enumerate() {
        let r = &d.row;
        let c = &r.config;
        let mut row = vec![
            num(Some(r.time)),
            num(Some(r.s)),
            num(Some(r.p_cmd_b.x)),
            num(Some(r.p_cmd_b.y)),
            num(Some(c.p_b.x)),
            num(Some(c.p_b.y)),
            num(Some(c.theta.to_degrees())),
            num(deg(d.natural)),
            num(deg(d.loaded)),
            num(deg(d.natural.map(|t| angle_diff(c.theta, t)))),
            num(Some((c.theta + c.psi).to_degrees())),
            num(Some(c.psi.to_degrees())),
            num(Some(r.psi_cmd[0].to_degrees())),
            num(Some(c.phi.to_degrees())),
            num(Some(r.gear_error[0].to_degrees())),
        ];
        row.extend(r.tensions.iter().map(|t| num(Some(*t))));
        row.push(num(Some(r.delta_t_measured[0])));
        row.push(num(Some(r.kinetic_energy)));
        row.push(super::slack_cell(
            &r.tensions,
            robot.cables.iter().map(|c| c.name.as_str()),
        ));
        if let Some(i) = interference {
            row.push(super::results::interference_cell(&i[row_index]));
        }
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
