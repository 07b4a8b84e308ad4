//! `dynamic.csv` of `cableloop simulate` on a spatial scene: one row per recorded instant.
//!
//! Columns: `time_s,s,px_cmd,py_cmd,pz_cmd,px,py,pz` (frame b), the support's orientation
//! `roll_deg,pitch_deg,yaw_deg,angle_deg` (rotations about the fixed x, y, z axes applied in
//! that order; the rotation's angle), `from_statics_deg` (the angle of the rotation from the
//! statics' physical equilibrium at the *measured* P under the run's δt: how far the moving MP
//! is from the quasi-static one) and, for a robot with loops, `parasitic_sim_deg` (the angle of
//! the rotation from the statics' natural pose at the measured P, δt = 0); both carry the
//! suffix `_wrap` when the run's contact model is the drum's. Then per loop `<loop>_psi_deg`,
//! `<loop>_psi_cmd_deg`, `<loop>_phi_deg` (the end-effector's and the drum's rotations relative
//! to the support, unwrapped), `<loop>_gear_error_deg`, `<loop>_dt_sim` (t_second − t_first),
//! then `t1…tm`, `kinetic_energy`, `slack` and, with the scene's `[interference]`, the
//! measured configuration's `interference` (`none` or the pairs). An undefined value is an
//! empty cell.

use super::{ReportError, num};
use crate::model::spatial::SpatialRobot;
use crate::solvers::spatial;
use crate::study::DynamicStudy3;

/// The text of `dynamic.csv` for a spatial dynamic study.
pub fn spatial_dynamic_csv(
    robot: &SpatialRobot,
    study: &DynamicStudy3,
    interference: Option<&[Vec<String>]>,
) -> Result<Vec<u8>, ReportError> {
    rows(robot, study, interference).map_err(|e| ReportError::new("dynamic.csv", e))
}

fn rows(
    robot: &SpatialRobot,
    study: &DynamicStudy3,
    interference: Option<&[Vec<String>]>,
) -> Result<Vec<u8>, csv::Error> {
    let w = study.contact.suffix();
    let loops = !robot.loops.is_empty();
    let mut header: Vec<String> = [
        "time_s",
        "s",
        "px_cmd",
        "py_cmd",
        "pz_cmd",
        "px",
        "py",
        "pz",
        "roll_deg",
        "pitch_deg",
        "yaw_deg",
        "angle_deg",
    ]
    .map(String::from)
    .to_vec();
    header.push(format!("from_statics{w}_deg"));
    if loops {
        header.push(format!("parasitic_sim{w}_deg"));
    }
    for lp in &robot.loops {
        for c in [
            "psi_deg",
            "psi_cmd_deg",
            "phi_deg",
            "gear_error_deg",
            "dt_sim",
        ] {
            header.push(format!("{}_{c}", lp.name));
        }
    }
    header.extend((1..=robot.cables.len()).map(|i| format!("t{i}")));
    header.extend(["kinetic_energy", "slack"].map(String::from));
    if interference.is_some() {
        header.push("interference".into());
    }
    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record(&header)?;
    for (k, d) in study.samples.iter().enumerate() {
        let r = &d.row;
        let c = &r.config;
        let mut row: Vec<String> = [r.time, r.s]
            .into_iter()
            .chain(r.p_cmd_b.iter().copied())
            .chain(c.p_b.iter().copied())
            .chain(spatial::rpy(&c.rot_bp).map(f64::to_degrees))
            .chain([spatial::rotation_angle(&c.rot_bp).to_degrees()])
            .map(|x| num(Some(x)))
            .collect();
        let from = |o: Option<nalgebra::Rotation3<f64>>| {
            num(o.map(|o| spatial::angle_between(&c.rot_bp, &o).to_degrees()))
        };
        row.push(from(d.loaded));
        if loops {
            row.push(from(d.natural));
        }
        for j in 0..robot.loops.len() {
            row.extend(
                [
                    c.psi[j].to_degrees(),
                    r.psi_cmd[j].to_degrees(),
                    c.phi[j].to_degrees(),
                    r.gear_error[j].to_degrees(),
                    r.delta_t_measured[j],
                ]
                .map(|x| num(Some(x))),
            );
        }
        row.extend(r.tensions.iter().map(|t| num(Some(*t))));
        row.push(num(Some(r.kinetic_energy)));
        row.push(super::slack_cell(
            &r.tensions,
            robot.cables.iter().map(|c| c.name.as_str()),
        ));
        if let Some(i) = interference {
            row.push(super::results::interference_cell(&i[k]));
        }
        out.write_record(&row)?;
    }
    out.into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))
}
