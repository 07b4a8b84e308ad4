//! `results.csv` and `tilt.png` of `cableloop run` on a determined or redundant spatial robot
//! ([`crate::study::held::run_held_path`]): one row per via point and δt, the MP held level
//! at the via point by winches set from the scene's distribution at δt = 0.
//!
//! Columns: `via,px,py,pz,delta_t` (or `delta_t_<loop>` per loop when a load differs between
//! loops), then for the statics with fixed anchor points
//! `tilt_deg,roll_deg,pitch_deg,yaw_deg,displacement,drum_<loop>_deg…,t1…tm,margin,taut,stable,
//! slack,why` — where the MP rests with the winches held under this load: `tilt_deg` the angle
//! from the desired (level) orientation, the redundant robot's parasitic inclination; roll,
//! pitch, yaw of the rest's ^bR_p (about the fixed x, y, z axes in that order);
//! `displacement` |P − via point| [m]; each drum's angle relative to the support; the tensions;
//! `margin` the rest's smallest distance of a tension to its nearer `[tensions]` bound (< 0:
//! out of the bounds) [N]; `why` empty, or why there is no rest (no distribution set the
//! winches, or the statics' error). The same with the suffix `_wrap` for the drum model when
//! the robot has loops, and with the simulation (rapier3d holding the winches of its contact
//! model) `sim_tilt_deg,sim_error_deg,sim_p_error,sim_t1…sim_tm,sim_steps,sim_slack`
//! (`sim_error_deg` the angle between the settled orientation and the statics' rest under
//! the simulation's contact model, `sim_p_error` the distance between their P [m]). An
//! undefined value is an empty cell.

use super::figures::{FONT, PALETTE, png, range};
use super::spatial_results::{load_cells, load_header};
use super::{ReportError, num};
use crate::model::spatial::SpatialRobot;
use crate::model::{ContactModel, Loads};
use crate::scene::Tensions;
use crate::solvers::spatial;
use crate::study::held::{HeldAnswer, HeldRow};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

fn statics_header(robot: &SpatialRobot, w: &str) -> Vec<String> {
    let mut h: Vec<String> = ["tilt", "roll", "pitch", "yaw"]
        .iter()
        .map(|n| format!("{n}{w}_deg"))
        .collect();
    h.push(format!("displacement{w}"));
    h.extend(
        robot
            .loops
            .iter()
            .map(|l| format!("drum_{}{w}_deg", l.name)),
    );
    h.extend((1..=robot.cables.len()).map(|i| format!("t{i}{w}")));
    h.extend(["margin", "taut", "stable", "slack", "why"].map(|n| format!("{n}{w}")));
    h
}

fn statics_cells(
    robot: &SpatialRobot,
    tensions: &Tensions,
    a: &HeldAnswer,
    k: usize,
) -> Vec<String> {
    let m = robot.cables.len();
    let rest = a.loads[k].rest.as_ref();
    let e = rest.and_then(|r| r.as_ref().ok());
    let rpy = e.map(|e| spatial::rpy(&e.pose.rot_bp));
    let mut c = vec![num(a.loads[k].tilt(&a.rot_bp).map(f64::to_degrees))];
    c.extend((0..3).map(|i| num(rpy.map(|r| r[i].to_degrees()))));
    c.push(num(e.map(|e| (e.pose.p_b - a.p_b).norm())));
    c.extend((0..robot.loops.len()).map(|j| num(e.map(|e| e.pose.phi[j].to_degrees()))));
    c.extend((0..m).map(|i| num(e.map(|e| e.tensions[i]))));
    let bounds = tensions.bounds(m);
    c.push(num(e.map(|e| {
        bounds.margin(&nalgebra::DVector::from_column_slice(&e.tensions))
    })));
    c.push(e.map_or(String::new(), |e| e.slack.is_empty().to_string()));
    c.push(e.map_or(String::new(), |e| e.stable.to_string()));
    c.push(e.map_or(String::new(), |e| e.slack.join(";")));
    c.push(match (&a.winches, rest) {
        (Err(why), _) => format!("no distribution set the winches: {why}"),
        (_, Some(Err(why))) => why.to_string(),
        _ => String::new(),
    });
    c
}

/// The text of `results.csv` for `rows`; `sim` is the simulation's contact model when it ran.
pub fn held_results_csv(
    robot: &SpatialRobot,
    tensions: &Tensions,
    rows: &[HeldRow],
    sim: Option<ContactModel>,
) -> Result<Vec<u8>, ReportError> {
    let fail = |e: csv::Error| ReportError::new("results.csv", e.to_string());
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = ["via", "px", "py", "pz"].map(String::from).to_vec();
    let all: Vec<&Loads> = rows
        .iter()
        .flat_map(|r| r.fixed.loads.iter().map(|l| &l.loads))
        .collect();
    let loads = load_header(robot, &all);
    header.extend(loads.iter().cloned());
    header.extend(statics_header(robot, ""));
    let loops = !robot.loops.is_empty();
    if loops {
        header.extend(statics_header(robot, "_wrap"));
    }
    if sim.is_some() {
        header.extend(["sim_tilt_deg", "sim_error_deg", "sim_p_error"].map(String::from));
        header.extend((1..=robot.cables.len()).map(|i| format!("sim_t{i}")));
        header.extend(["sim_steps", "sim_slack"].map(String::from));
    }
    w.write_record(&header).map_err(fail)?;
    for r in rows {
        for (k, load) in r.fixed.loads.iter().enumerate() {
            let p = r.p_b;
            let mut c = vec![
                r.via.clone(),
                p.x.to_string(),
                p.y.to_string(),
                p.z.to_string(),
            ];
            c.extend(load_cells(&loads, &load.loads));
            c.extend(statics_cells(robot, tensions, &r.fixed, k));
            if let Some(wa) = r.wrap.as_ref().filter(|_| loops) {
                c.extend(statics_cells(robot, tensions, wa, k));
            }
            if let Some(contact) = sim {
                let got = r.sim.as_ref().map(|s| &s[k]);
                let settled = got.and_then(|s| s.as_ref().ok());
                let answer = r.answer(contact);
                let rest = answer.loads[k].rest.as_ref().and_then(|x| x.as_ref().ok());
                c.push(num(settled.map(|s| {
                    spatial::angle_between(&s.config.rot_bp, &answer.rot_bp).to_degrees()
                })));
                c.push(num(settled.zip(rest).map(|(s, e)| {
                    spatial::angle_between(&s.config.rot_bp, &e.pose.rot_bp).to_degrees()
                })));
                c.push(num(settled
                    .zip(rest)
                    .map(|(s, e)| (s.config.p_b - e.pose.p_b).norm())));
                for i in 0..robot.cables.len() {
                    c.push(num(settled.map(|s| s.tensions[i])));
                }
                c.push(settled.map_or(String::new(), |s| s.steps.to_string()));
                c.push(match got {
                    Some(Ok(s)) => s.slack.join(";"),
                    Some(Err(e)) => e.slack().join(";"),
                    None => String::new(),
                });
            }
            w.write_record(&c).map_err(fail)?;
        }
    }
    w.into_inner()
        .map_err(|e| ReportError::new("results.csv", e.to_string()))
}

/// Writes `tilt.png` into `dir`: the held MP's tilt at each via point for each non-zero
/// load, the fixed anchor points (solid), the drum model (dashed) and the simulation (dots),
/// on a log axis (the tilt of a redundant robot spans decades over the workspace).
pub fn write_held_figure(
    dir: &Path,
    rows: &[HeldRow],
    sim: Option<ContactModel>,
) -> Result<PathBuf, ReportError> {
    let path = dir.join("tilt.png");
    let n = rows.len();
    let loads: Vec<(usize, Loads)> = rows[0]
        .fixed
        .loads
        .iter()
        .enumerate()
        .filter(|(_, l)| !l.loads.is_zero())
        .map(|(k, l)| (k, l.loads.clone()))
        .collect();
    let deg = |a: &HeldAnswer, k: usize| a.loads[k].tilt(&a.rot_bp).map(f64::to_degrees);
    let curve = |pick: &dyn Fn(&HeldRow) -> Option<f64>| -> Vec<(f64, f64)> {
        rows.iter()
            .enumerate()
            .filter_map(|(i, r)| {
                pick(r)
                    .filter(|v| v.is_finite() && *v > 0.0)
                    .map(|v| (i as f64, v))
            })
            .collect()
    };
    let mut lines = Vec::new();
    for (c, (k, l)) in loads.iter().enumerate() {
        let k = *k;
        lines.push((
            c,
            format!("δt = {l} N, fixed anchors"),
            curve(&|r| deg(&r.fixed, k)),
            0,
        ));
        if rows[0].wrap.is_some() {
            let wrap = curve(&|r| r.wrap.as_ref().and_then(|w| deg(w, k)));
            lines.push((c, format!("δt = {l} N, drum model"), wrap, 1));
        }
        if let Some(contact) = sim {
            let settled = curve(&|r| {
                let s = r.sim.as_ref()?[k].as_ref().ok()?;
                Some(
                    spatial::angle_between(&s.config.rot_bp, &r.answer(contact).rot_bp)
                        .to_degrees(),
                )
            });
            lines.push((c, format!("δt = {l} N, rapier3d ({contact})"), settled, 2));
        }
    }
    let ys = range(lines.iter().flat_map(|l| &l.2).map(|p| p.1.log10()), 0.15);
    let (lo, hi) = (10f64.powf(ys.start), 10f64.powf(ys.end));
    png(&path, |root| {
        let mut c = ChartBuilder::on(root)
            .caption(
                "Tilt of the MP held by its winches (set at δt = 0), at each via point",
                (FONT, 20),
            )
            .margin(12)
            .x_label_area_size(35)
            .y_label_area_size(75)
            .build_cartesian_2d(-0.3f64..(n as f64 - 0.7), (lo..hi).log_scale())?;
        let names: Vec<String> = rows.iter().map(|r| r.via.clone()).collect();
        c.configure_mesh()
            .x_labels(n.max(2))
            .x_label_formatter(&|x| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < names.len() {
                    names[i as usize].clone()
                } else {
                    String::new()
                }
            })
            .x_desc("via point")
            .y_desc("tilt [deg]")
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .draw()?;
        for (colour, name, points, kind) in &lines {
            let colour = PALETTE[*colour % PALETTE.len()];
            match kind {
                0 => {
                    c.draw_series(LineSeries::new(
                        points.iter().copied(),
                        colour.stroke_width(2),
                    ))?
                    .label(name.clone())
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 24, y)], colour.stroke_width(2))
                    });
                }
                1 => {
                    c.draw_series(DashedLineSeries::new(
                        points.iter().copied(),
                        6,
                        4,
                        colour.stroke_width(2),
                    ))?
                    .label(name.clone())
                    .legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new([(0, 0), (10, 0)], colour.stroke_width(2))
                            + PathElement::new([(14, 0), (24, 0)], colour.stroke_width(2))
                    });
                }
                _ => {
                    c.draw_series(
                        points
                            .iter()
                            .map(|p| Circle::new(*p, 5, colour.stroke_width(2))),
                    )?
                    .label(name.clone())
                    .legend(move |(x, y)| Circle::new((x + 12, y), 5, colour.stroke_width(2)));
                }
            }
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .label_font((FONT, 12))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })?;
    Ok(path)
}
