//! `map.csv` of `cableloop map` on a determined or redundant spatial robot
//! ([`crate::study::held::run_held_map`]): one row per grid point (the MP level) and δt (z
//! outer, then y, x inner, δt innermost): `x,y,z,delta_t` (`delta_t_<loop>` per loop when a
//! load differs between loops), then the wrench-feasible layer — `margin` (the largest
//! distance of any distribution to its nearer bound [N]: negative where none within the
//! bounds exists), `feasible` (margin ≥ 0) — each loop's capacity at that pose, `capacity` and
//! `capacity_min` (the largest and least δt of the loop with a distribution within the bounds,
//! the other loops as in the row; `_<loop>` after each with several loops) [N], and the MP
//! held by the winches set there at δt = 0: `tilt_deg`, `displacement` [m], `min_tension`
//! [N], `held` (taut and stable). Empty cells where a value does not exist. Under the drum
//! model every column after the loads carries the suffix `_wrap`, as in the other maps.

use super::ReportError;
use super::spatial_results::{load_cells, load_header};
use crate::model::spatial::SpatialRobot;
use crate::model::{ContactModel, Loads};
use crate::study::held::HeldMapCell;

fn num(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map_or(String::new(), |x| x.to_string())
}

/// The text of `map.csv`.
pub fn held_map_csv(
    robot: &SpatialRobot,
    cells: &[HeldMapCell],
    delta_t: &[Loads],
    contact: ContactModel,
) -> Result<Vec<u8>, ReportError> {
    let fail = |e: csv::Error| ReportError::new("map.csv", e.to_string());
    let w_ = contact.suffix();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = ["x", "y", "z"].map(String::from).to_vec();
    let loads = load_header(robot, &delta_t.iter().collect::<Vec<_>>());
    header.extend(loads.iter().cloned());
    header.push(format!("margin{w_}"));
    header.push(format!("feasible{w_}"));
    let per_loop = |name: &str, l: &str| match robot.loops.len() {
        1 => format!("{name}{w_}"),
        _ => format!("{name}{w_}_{l}"),
    };
    for l in &robot.loops {
        header.push(per_loop("capacity", &l.name));
        header.push(per_loop("capacity_min", &l.name));
    }
    for n in ["tilt", "displacement", "min_tension", "held"] {
        header.push(match n {
            "tilt" => format!("tilt{w_}_deg"),
            n => format!("{n}{w_}"),
        });
    }
    w.write_record(&header).map_err(fail)?;
    for c in cells {
        let mut row = vec![
            c.p_b.x.to_string(),
            c.p_b.y.to_string(),
            c.p_b.z.to_string(),
        ];
        row.extend(load_cells(&loads, &delta_t[c.load]));
        row.push(num(c.margin));
        row.push(c.margin.is_some_and(|m| m >= 0.0).to_string());
        for r in &c.load_range {
            row.push(num(r.map(|(_, hi)| hi)));
            row.push(num(r.map(|(lo, _)| lo)));
        }
        let rest = c.rest.as_ref();
        row.push(num(rest.map(|r| r.tilt.to_degrees())));
        row.push(num(rest.map(|r| r.displacement)));
        row.push(num(rest.map(|r| r.min_tension)));
        row.push(rest.is_some_and(|r| r.held).to_string());
        w.write_record(&row).map_err(fail)?;
    }
    w.into_inner()
        .map_err(|e| ReportError::new("map.csv", e.to_string()))
}
