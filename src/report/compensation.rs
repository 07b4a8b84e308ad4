//! `compensation.csv` and `compensation.png`: what each model's motor commands did in the
//! simulation.

use super::ReportError;
use super::figures::{Drawn, FONT, PALETTE, png};
use super::num;
use crate::model::Loads;
use crate::study::compensate::Measured;
use crate::study::{Compensation, CompensationRow, Method, Status};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Columns `s,px,py,delta_t,method,ee_error_deg,p_error_m,ee_desired_deg,theta_deg,via,L_C1..,status`:
/// P's target in frame b [m], the load [N], the method (`naive`, `approach2`, `approach1`),
/// the end-effector's absolute orientation error θ + ψ − ψ_d [deg] and |P − p| [m] measured in
/// the simulation, the desired orientation, the support's settled θ, the via point's name at a
/// via point, the commanded winch lengths [m], and `ok`, `unsettled`, `slack C1` or why the
/// method gave no command (then the measured columns are empty).
///
/// In space (`D` = 3): `pz` after `py`, `delta_t_<loop>` per loop (`loops` their names) instead
/// of `delta_t` when a load differs between loops, and `tilt_deg` (the support's settled
/// rotation angle from level) instead of `theta_deg`; `ee_error_deg` is the largest over the
/// end-effectors.
pub fn compensation_csv<const D: usize>(
    comp: &Compensation<D>,
    cables: &[String],
    loops: &[&str],
) -> Result<Vec<u8>, ReportError> {
    compensation_rows(comp, cables, loops).map_err(|e| ReportError::new("compensation.csv", e))
}

fn compensation_rows<const D: usize>(
    comp: &Compensation<D>,
    cables: &[String],
    loops: &[&str],
) -> Result<Vec<u8>, csv::Error> {
    let loads = super::spatial_results::load_columns(
        loops,
        &comp.rows.iter().map(|r| &r.loads).collect::<Vec<_>>(),
    );
    let mut header: Vec<String> = ["s", "px", "py", "pz"][..=D]
        .iter()
        .map(|c| c.to_string())
        .collect();
    header.extend(loads.iter().cloned());
    header.extend(
        [
            "method",
            "ee_error_deg",
            "p_error_m",
            "ee_desired_deg",
            if D == 2 { "theta_deg" } else { "tilt_deg" },
            "via",
        ]
        .map(String::from),
    );
    header.extend(cables.iter().map(|c| format!("L_{c}")));
    header.push("status".into());
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    for r in &comp.rows {
        let m = r.outcome.as_ref().ok();
        let mut row = vec![num(Some(r.s))];
        row.extend(r.p_b.iter().map(|v| num(Some(*v))));
        row.extend(super::spatial_results::load_cells(&loads, &r.loads));
        row.extend([
            r.method.name(comp.contact).to_string(),
            num(m.map(|m| m.ee_error.to_degrees())),
            num(m.map(|m| m.p_error)),
            num(Some(r.ee_desired.to_degrees())),
            num(m.map(|m| m.theta.to_degrees())),
            r.via.clone().unwrap_or_default(),
        ]);
        match &r.rest_lengths {
            Some(l) => row.extend(l.iter().map(|v| num(Some(*v)))),
            None => row.extend(cables.iter().map(|_| String::new())),
        }
        row.push(r.status().to_string());
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// The largest load at which every method has a command and a taut, settled answer at every
/// sample (else the smallest load): the one the figure shows.
pub fn display_delta_t<const D: usize>(comp: &Compensation<D>) -> Loads {
    let mut loads: Vec<&Loads> = comp.rows.iter().map(|r| &r.loads).collect();
    let order = |a: &&Loads, b: &&Loads| {
        let (a, b) = (a.values(), b.values());
        a.iter()
            .zip(b)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(a.len().cmp(&b.len()))
    };
    loads.sort_by(order);
    loads.dedup();
    let clean = |d: &Loads| {
        comp.rows
            .iter()
            .filter(|r| &r.loads == d)
            .all(|r| r.status() == Status::Ok)
    };
    loads
        .iter()
        .rev()
        .find(|d| clean(d))
        .or(loads.first())
        .map_or(Loads::every(0.0), |d| (*d).clone())
}

/// Smallest value drawn on the log axes (below the settling tolerance's effect); smaller
/// errors are drawn on it.
const FLOOR_DEG: f64 = 1e-8;
const FLOOR_M: f64 = 1e-11;

/// Writes `compensation.png` into `dir`: |EE error| and |P − p| along the path for each method
/// at [`display_delta_t`], on log axes.
pub fn write_compensation_figure<const D: usize>(
    dir: &Path,
    comp: &Compensation<D>,
    via: &[(String, f64)],
) -> Result<PathBuf, ReportError> {
    let path = dir.join("compensation.png");
    let shown = display_delta_t(comp);
    png(&path, |root| {
        let (top, bottom) = root.split_vertically(280);
        let curves = |pick: &dyn Fn(&CompensationRow<D>) -> Option<f64>, floor: f64| {
            comp.methods
                .iter()
                .map(|m| {
                    let c = comp
                        .rows
                        .iter()
                        .filter(|r| r.method == *m && r.loads == shown)
                        .filter_map(|r| pick(r).map(|v| (r.s, v.abs().max(floor))))
                        .collect::<Vec<_>>();
                    (*m, c)
                })
                .collect::<Vec<_>>()
        };
        let ee = curves(
            &|r| r.outcome.as_ref().ok().map(|m| m.ee_error.to_degrees()),
            FLOOR_DEG,
        );
        let pe = curves(&|r| r.outcome.as_ref().ok().map(|m| m.p_error), FLOOR_M);
        panel(
            &top,
            &format!(
                "End-effector orientation error in the simulation, δt = {shown} N ({} contact)",
                comp.contact
            ),
            if D == 2 {
                "|θ + ψ − ψd| [deg]"
            } else {
                "|τ + ψ − ψd| [deg]"
            },
            &ee,
            FLOOR_DEG,
            via,
            comp.contact,
        )?;
        panel(
            &bottom,
            "Position error of P",
            "|P − p| [m]",
            &pe,
            FLOOR_M,
            via,
            comp.contact,
        )
    })?;
    Ok(path)
}

fn panel(
    area: &super::figures::Area,
    title: &str,
    y_desc: &str,
    curves: &[(Method, Vec<(f64, f64)>)],
    floor: f64,
    via: &[(String, f64)],
    contact: crate::scene::ContactModel,
) -> Drawn {
    let hi = curves
        .iter()
        .flat_map(|c| &c.1)
        .map(|p| p.1)
        .fold(floor * 10.0, f64::max)
        * 3.0;
    let mut c = ChartBuilder::on(area)
        .caption(title, (FONT, 17))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(0f64..1f64, (floor..hi).log_scale())?;
    c.configure_mesh()
        .x_desc("s (normalised arc length)")
        .y_desc(y_desc)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()?;
    for (name, s) in via {
        c.draw_series(LineSeries::new(
            [(*s, floor), (*s, hi)],
            RGBColor(200, 200, 200).stroke_width(1),
        ))?;
        c.draw_series([Text::new(
            name.clone(),
            (*s + 0.005, hi / 2.0),
            (FONT, 13).into_font().color(&RGBColor(120, 120, 120)),
        )])?;
    }
    for (m, curve) in curves {
        // Each method keeps its colour whichever methods a dimension has.
        let k = Method::ALL.iter().position(|x| x == m).unwrap_or(0);
        let colour = PALETTE[k];
        c.draw_series(LineSeries::new(
            curve.iter().copied(),
            colour.stroke_width(2),
        ))?
        .label(m.name(contact))
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], colour.stroke_width(2)));
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::MiddleMiddle)
        .label_font((FONT, 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// The worst errors per load and method, as a Markdown table: max |EE error| along the path
/// and at the via points [deg], max |P − p| [m], and the rows that are not `ok`.
pub fn compensation_table<const D: usize>(comp: &Compensation<D>) -> String {
    let mut loads: Vec<&Loads> = comp.rows.iter().map(|r| &r.loads).collect();
    loads.dedup();
    let mut out = String::from(
        "| δt [N] | method | max EE error, path [deg] | max EE error, via points [deg] | \
         max P error [m] | rows not ok |\n|---|---|---|---|---|---|\n",
    );
    let fmt = |v: Option<f64>, prec: usize| match v {
        Some(x) if x.is_finite() => format!("{x:.prec$e}"),
        _ => "–".into(),
    };
    for d in loads {
        for &m in comp.methods {
            let rows: Vec<&CompensationRow<D>> = comp
                .rows
                .iter()
                .filter(|r| &r.loads == d && r.method == m)
                .collect();
            let worst = |pick: &dyn Fn(&CompensationRow<D>) -> bool,
                         val: &dyn Fn(&Measured) -> f64| {
                rows.iter()
                    .filter(|r| pick(r) && r.status() == Status::Ok)
                    .filter_map(|r| r.outcome.as_ref().ok().map(val))
                    .reduce(f64::max)
            };
            let ee = |x: &Measured| x.ee_error.to_degrees().abs();
            out.push_str(&format!(
                "| {d} | {} | {} | {} | {} | {} |\n",
                m.name(comp.contact),
                fmt(worst(&|_| true, &ee), 2),
                fmt(worst(&|r| r.via.is_some(), &ee), 2),
                fmt(worst(&|_| true, &|x| x.p_error), 2),
                rows.iter().filter(|r| r.status() != Status::Ok).count(),
            ));
        }
    }
    out
}
