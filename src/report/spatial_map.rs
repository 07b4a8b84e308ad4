//! `map.csv` of `cableloop map` on a spatial scene: one row per grid point and δt (z outer,
//! then y, x inner, δt innermost): `x,y,z,delta_t` (`delta_t_<loop>` per loop when a load
//! differs between loops), then `roll_deg,pitch_deg,yaw_deg,angle_deg,
//! parasitic_deg,min_tension,physical,equilibria` (and `interference` with the scene's
//! `[interference]`: `none` or the pairs) (the physical equilibrium: taut and stable,
//! nearest the natural pose; empty cells where there is none). Under the drum model every
//! statics column carries the suffix `_wrap`, as in the planar files.

use super::ReportError;
use super::spatial_results::{load_cells, load_header};
use crate::model::spatial::SpatialRobot;
use crate::model::{ContactModel, Loads};
use crate::solvers::spatial;
use crate::study::spatial::SpatialMapCell;

/// The text of `map.csv`.
pub fn spatial_map_csv(
    robot: &SpatialRobot,
    cells: &[SpatialMapCell],
    delta_t: &[Loads],
    contact: ContactModel,
) -> Result<Vec<u8>, ReportError> {
    let fail = |e: csv::Error| ReportError::new("map.csv", e.to_string());
    let w_ = contact.suffix();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = ["x", "y", "z"].map(String::from).to_vec();
    let loads = load_header(robot, &delta_t.iter().collect::<Vec<_>>());
    header.extend(loads.iter().cloned());
    for n in ["roll", "pitch", "yaw", "angle", "parasitic"] {
        header.push(format!("{n}{w_}_deg"));
    }
    for n in ["min_tension", "physical", "equilibria"] {
        header.push(format!("{n}{w_}"));
    }
    let checks = cells.iter().any(|c| c.interference.is_some());
    if checks {
        header.push(format!("interference{w_}"));
    }
    w.write_record(&header).map_err(fail)?;
    let num = |v: Option<f64>| {
        v.filter(|x| x.is_finite())
            .map_or(String::new(), |x| x.to_string())
    };
    for c in cells {
        let rpy = c.rot_bp.map(|r| spatial::rpy(&r));
        let mut row = vec![
            c.p_b.x.to_string(),
            c.p_b.y.to_string(),
            c.p_b.z.to_string(),
        ];
        row.extend(load_cells(&loads, &delta_t[c.load]));
        row.extend((0..3).map(|k| num(rpy.map(|r| r[k].to_degrees()))));
        row.push(num(c
            .rot_bp
            .map(|r| spatial::rotation_angle(&r).to_degrees())));
        row.push(num(c.parasitic.map(f64::to_degrees)));
        row.push(num(c.min_tension));
        row.push(c.rot_bp.is_some().to_string());
        row.push(c.equilibria.to_string());
        if checks {
            row.push(
                c.interference
                    .as_ref()
                    .and_then(|i| i.as_deref())
                    .map_or(String::new(), super::results::interference_cell),
            );
        }
        w.write_record(&row).map_err(fail)?;
    }
    w.into_inner()
        .map_err(|e| ReportError::new("map.csv", e.to_string()))
}
