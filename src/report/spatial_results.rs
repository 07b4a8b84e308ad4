//! `results.csv` of `cableloop run` on a spatial scene: one row per via point and δt.
//!
//! Columns: `via,px,py,pz,delta_t` (with a load that differs between loops, `delta_t_<loop>`
//! for each loop in the scene's order instead of `delta_t`), then for the statics with fixed anchor points
//! `roll_deg,pitch_deg,yaw_deg,angle_deg,parasitic_deg,t1…tm,taut,stable,equilibria,slack`
//! (the physical equilibrium: taut and stable, nearest the natural pose; roll, pitch, yaw are
//! rotations about the fixed x, y, z axes applied in that order, `angle_deg` the rotation's
//! angle, `parasitic_deg` the angle of the rotation from the natural pose), the same with the
//! suffix `_wrap` for the drum model when the robot has loops, and with the simulation
//! `sim_roll_deg,sim_pitch_deg,sim_yaw_deg,sim_error_deg,sim_t1…sim_tm,sim_steps,sim_slack`
//! (`sim_error_deg`: the angle between the settled orientation and the statics' physical one
//! under the simulation's contact model), and with the scene's `[interference]`
//! `interference` (the fixed-anchor equilibrium's), `interference_wrap` and `sim_interference`
//! (`none`, or the pairs joined by `;`). An undefined value is an empty cell.

use super::ReportError;
use crate::model::spatial::SpatialRobot;
use crate::model::{ContactModel, Loads};
use crate::solvers::spatial;
use crate::study::spatial::{SpatialAnswer, SpatialRow};

/// The load's columns: `delta_t` when every load of the list is one δt for every loop, else
/// `delta_t_<loop>` per loop in the scene's order.
pub(super) fn load_header(robot: &SpatialRobot, loads: &[&Loads]) -> Vec<String> {
    let names: Vec<&str> = robot.loops.iter().map(|l| l.name.as_str()).collect();
    load_columns(&names, loads)
}

/// [`load_header`] for loops named `loops`.
pub(super) fn load_columns(loops: &[&str], loads: &[&Loads]) -> Vec<String> {
    match loads.iter().all(|l| l.uniform().is_some()) {
        true => vec!["delta_t".into()],
        false => loops.iter().map(|l| format!("delta_t_{l}")).collect(),
    }
}

/// The cells of [`load_header`]'s columns for `l`.
pub(super) fn load_cells(header: &[String], l: &Loads) -> Vec<String> {
    match (header.len(), l.uniform()) {
        (1, Some(d)) if header[0] == "delta_t" => vec![d.to_string()],
        (n, _) => (0..n).map(|j| l.of(j).to_string()).collect(),
    }
}

fn num(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map_or(String::new(), |x| x.to_string())
}

fn statics_header(robot: &SpatialRobot, w: &str) -> Vec<String> {
    let mut h: Vec<String> = ["roll", "pitch", "yaw", "angle", "parasitic"]
        .iter()
        .map(|n| format!("{n}{w}_deg"))
        .collect();
    h.extend((1..=robot.cables.len()).map(|i| format!("t{i}{w}")));
    h.extend(["taut", "stable", "equilibria", "slack"].map(|n| format!("{n}{w}")));
    h
}

fn statics_cells(robot: &SpatialRobot, a: &SpatialAnswer) -> Vec<String> {
    let e = a.physical();
    let rpy = e.map(|e| spatial::rpy(&e.rot_bp));
    let mut c: Vec<String> = (0..3)
        .map(|k| num(rpy.map(|r| r[k].to_degrees())))
        .collect();
    c.push(num(
        e.map(|e| spatial::rotation_angle(&e.rot_bp).to_degrees())
    ));
    c.push(num(a
        .parasitic()
        .map(|r| spatial::rotation_angle(&r).to_degrees())));
    for i in 0..robot.cables.len() {
        c.push(num(e.map(|e| e.tensions[i])));
    }
    // The equilibrium the flags describe: the physical one, else the nearest the reference.
    let reference = a.natural.unwrap_or_else(nalgebra::Rotation3::identity);
    let reported = e.or_else(|| {
        a.equilibria.iter().min_by(|x, y| {
            spatial::angle_between(&x.rot_bp, &reference)
                .total_cmp(&spatial::angle_between(&y.rot_bp, &reference))
        })
    });
    c.push(reported.is_some_and(|x| x.taut).to_string());
    c.push(reported.is_some_and(|x| x.stable).to_string());
    c.push(a.equilibria.len().to_string());
    let slack = reported.map(|x| x.slack(robot)).unwrap_or_default();
    c.push(slack.join(";"));
    c
}

/// The text of `results.csv` for `rows`; `sim` is the simulation's contact model when it ran.
pub fn spatial_results_csv(
    robot: &SpatialRobot,
    rows: &[SpatialRow],
    sim: Option<ContactModel>,
) -> Result<Vec<u8>, ReportError> {
    let fail = |e: csv::Error| ReportError::new("results.csv", e.to_string());
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = ["via", "px", "py", "pz"].map(String::from).to_vec();
    let loads = load_header(robot, &rows.iter().map(|r| &r.loads).collect::<Vec<_>>());
    header.extend(loads.iter().cloned());
    header.extend(statics_header(robot, ""));
    let loops = !robot.loops.is_empty();
    if loops {
        header.extend(statics_header(robot, "_wrap"));
    }
    if sim.is_some() {
        header.extend(
            [
                "sim_roll_deg",
                "sim_pitch_deg",
                "sim_yaw_deg",
                "sim_error_deg",
            ]
            .map(String::from),
        );
        header.extend((1..=robot.cables.len()).map(|i| format!("sim_t{i}")));
        header.extend(["sim_steps", "sim_slack"].map(String::from));
    }
    let checks = rows.iter().any(|r| r.interference.is_some());
    if checks {
        header.push("interference".into());
        if loops {
            header.push("interference_wrap".into());
        }
        if sim.is_some() {
            header.push("sim_interference".into());
        }
    }
    w.write_record(&header).map_err(fail)?;
    for r in rows {
        let mut c = vec![
            r.via.clone(),
            r.p_b.x.to_string(),
            r.p_b.y.to_string(),
            r.p_b.z.to_string(),
        ];
        c.extend(load_cells(&loads, &r.loads));
        c.extend(statics_cells(robot, &r.fixed));
        if let Some(wa) = r.wrap.as_ref().filter(|_| loops) {
            c.extend(statics_cells(robot, wa));
        }
        if let Some(contact) = sim {
            let settled = r.sim.as_ref().and_then(|s| s.as_ref().ok());
            let rpy = settled.map(|s| spatial::rpy(&s.config.rot_bp));
            c.extend((0..3).map(|k| num(rpy.map(|x| x[k].to_degrees()))));
            let analytic = r.answer(contact).physical();
            c.push(num(settled.zip(analytic).map(|(s, e)| {
                spatial::angle_between(&s.config.rot_bp, &e.rot_bp).to_degrees()
            })));
            for i in 0..robot.cables.len() {
                c.push(num(settled.map(|s| s.tensions[i])));
            }
            c.push(settled.map_or(String::new(), |s| s.steps.to_string()));
            let slack = match r.sim.as_ref() {
                Some(Ok(s)) => s.slack.join(";"),
                Some(Err(e)) => e.slack().join(";"),
                _ => String::new(),
            };
            c.push(slack);
        }
        if checks {
            let cell = |k: usize| {
                r.interference
                    .as_ref()
                    .and_then(|i| i[k].as_deref())
                    .map_or(String::new(), super::results::interference_cell)
            };
            c.push(cell(0));
            if loops {
                c.push(cell(1));
            }
            if sim.is_some() {
                c.push(cell(2));
            }
        }
        w.write_record(&c).map_err(fail)?;
    }
    w.into_inner()
        .map_err(|e| ReportError::new("results.csv", e.to_string()))
}
