//! What `cableloop optimize` writes: `optimized.toml`, `optimize.csv` (before/after),
//! `optimize_trace.csv` and the figures `optimize_thetap.png`, `optimize_trace.png`.

use super::ReportError;
use super::figures::{Drawn, FONT, PALETTE, legend, png, range, series};
use super::num;
use crate::scene::Optimize;
use crate::scene::design::coordinates;
use crate::study::optimize::{DesignMetrics, Designed, Optimized, SimCheck};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The optimised scene text: the input's text with the design fields rewritten (comments and
/// layout kept), under a header that says where it came from.
pub fn optimized_toml<S: Designed>(
    text: &str,
    source: &str,
    before: &S::File,
    result: &Optimized<S>,
) -> Result<String, ReportError> {
    let body = crate::scene::design::rewrite(text, before, &result.file_after)
        .map_err(|e| ReportError::new("optimized.toml", e))?;
    let deg = |m: &DesignMetrics| {
        m.worst_thetap
            .map_or("–".into(), |t| format!("{:.4}°", t.to_degrees()))
    };
    Ok(format!(
        "# Written by `cableloop optimize {source}`: the design fields of [optimize] free set to\n\
         # the best design found (worst |θp| {} → {} at the design δt, {}).\n{body}",
        deg(&result.before),
        deg(&result.after),
        result.statics
    ))
}

/// One before/after quantity.
struct Line {
    quantity: String,
    unit: &'static str,
    before: Option<f64>,
    after: Option<f64>,
}

fn lines<S: Designed>(
    opt: &Optimize,
    r: &Optimized<S>,
    sim: Option<(&SimCheck, &SimCheck)>,
) -> Vec<Line> {
    let d = |v: Option<f64>| v.map(f64::to_degrees);
    let line = |q: &str, unit, before, after| Line {
        quantity: q.to_string(),
        unit,
        before,
        after,
    };
    let (b, a) = (&r.before, &r.after);
    let model = r.statics;
    let mut out = vec![
        line(
            &format!("worst |θp| ({model})"),
            "deg",
            d(b.worst_thetap),
            d(a.worst_thetap),
        ),
        line(
            &format!("mean |θp| ({model})"),
            "deg",
            d(b.mean_thetap),
            d(a.mean_thetap),
        ),
        line(
            &format!("worst |θn| ({model})"),
            "deg",
            d(b.worst_thetan),
            d(a.worst_thetan),
        ),
        line(
            "minimum tension, every δt",
            "N",
            b.min_tension,
            a.min_tension,
        ),
        line("minimum loop capacity", "N", b.min_capacity, a.min_capacity),
        line(
            "(δt, sample) pairs not taut and stable",
            "",
            Some(b.infeasible as f64),
            Some(a.infeasible as f64),
        ),
        line(
            "(δt, sample) pairs with a cable interfering",
            "",
            Some(b.interfering as f64),
            Some(a.interfering as f64),
        ),
        line("objective", "", Some(b.cost()), Some(a.cost())),
    ];
    if let Some((sb, sa)) = sim {
        out.push(line(
            "worst |θp| at the via points (simulation)",
            "deg",
            d(sb.worst()),
            d(sa.worst()),
        ));
        out.push(line(
            "max |θp sim − θp1| at the via points",
            "deg",
            d(sb.gap()),
            d(sa.gap()),
        ));
    }
    for (k, c) in coordinates(opt).iter().enumerate() {
        let f = &opt.free[c.parameter];
        let unit = "m";
        let name = if f.lower.len() == 1 {
            f.name.clone()
        } else {
            format!("{}[{}]", f.name, c.axis)
        };
        out.push(line(&name, unit, Some(r.x_before[k]), Some(r.x_after[k])));
    }
    out
}

/// `optimize.csv`: `quantity,unit,before,after`, the design δt's figures, then each free
/// coordinate.
pub fn optimize_csv<S: Designed>(
    opt: &Optimize,
    r: &Optimized<S>,
    sim: Option<(&SimCheck, &SimCheck)>,
) -> Result<Vec<u8>, ReportError> {
    optimize_rows(opt, r, sim).map_err(|e| ReportError::new("optimize.csv", e))
}

fn optimize_rows<S: Designed>(
    opt: &Optimize,
    r: &Optimized<S>,
    sim: Option<(&SimCheck, &SimCheck)>,
) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["quantity", "unit", "before", "after"])?;
    for l in lines(opt, r, sim) {
        w.write_record([l.quantity, l.unit.into(), num(l.before), num(l.after)])?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// The same as a Markdown table (for stdout and the README).
pub fn optimize_table<S: Designed>(
    opt: &Optimize,
    r: &Optimized<S>,
    sim: Option<(&SimCheck, &SimCheck)>,
) -> String {
    let limit = opt.max_natural_inclination.map_or(String::new(), |l| {
        format!(", |θn| ≤ {:.1}°", l.to_degrees())
    });
    let mut out = format!(
        "design δt = {} N, tension margin {} N{limit}\n\n| quantity | unit | before | after |\n|---|---|---|---|\n",
        opt.delta_t, opt.tension_margin
    );
    let f = |v: Option<f64>| match v {
        None => "–".into(),
        Some(x) if x.fract() == 0.0 && x.abs() < 1e6 => format!("{x}"),
        Some(x) if x.abs() < 1e-3 => format!("{x:.2e}"),
        Some(x) => format!("{x:.4}"),
    };
    for l in lines(opt, r, sim) {
        out.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            l.quantity,
            l.unit,
            f(l.before),
            f(l.after)
        ));
    }
    out
}

/// `optimize_trace.csv`: `evaluation,stage,cost,best_cost` (stage `swarm` or `polish`; the
/// first evaluation is the starting design).
pub fn optimize_trace_csv<S: Designed>(r: &Optimized<S>) -> Result<Vec<u8>, ReportError> {
    trace_rows(r).map_err(|e| ReportError::new("optimize_trace.csv", e))
}

fn trace_rows<S: Designed>(r: &Optimized<S>) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["evaluation", "stage", "cost", "best_cost"])?;
    for t in &r.trace {
        w.write_record([
            t.evaluation.to_string(),
            t.stage.name().to_string(),
            num(Some(t.cost)),
            num(Some(t.best)),
        ])?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// Writes `optimize_thetap.png` (θp along the path, before and after) and
/// `optimize_trace.png` (the objective per evaluation and the best so far).
pub fn write_optimize_figures<S: Designed>(
    dir: &Path,
    opt: &Optimize,
    r: &Optimized<S>,
    via: &[(String, f64)],
) -> Result<Vec<PathBuf>, ReportError> {
    let thetap = dir.join("optimize_thetap.png");
    png(&thetap, |root| {
        let deg = |m: &DesignMetrics| -> Vec<Option<f64>> {
            m.thetap.iter().map(|t| t.map(f64::to_degrees)).collect()
        };
        let (b, a) = (deg(&r.before), deg(&r.after));
        let y = range(b.iter().chain(&a).flatten().copied().chain([0.0]), 0.08);
        let mut c = ChartBuilder::on(root)
            .caption(
                format!(
                    "Parasitic inclination θp along the path, δt = {} N ({})",
                    opt.delta_t, r.statics
                ),
                (FONT, 20),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..1f64, y.clone())?;
        c.configure_mesh()
            .x_desc("s (normalised arc length)")
            .y_desc("θp [deg]")
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()?;
        super::figures::via_marks(&mut c, via, y)?;
        for (k, (name, v)) in [("before (scene)", &b), ("after (optimized.toml)", &a)]
            .into_iter()
            .enumerate()
        {
            let colour = PALETTE[k];
            c.draw_series(LineSeries::new(
                series(&r.before.s, v),
                colour.stroke_width(2),
            ))?
            .label(name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], colour.stroke_width(2)));
        }
        legend(&mut c, 15)
    })?;
    let trace = dir.join("optimize_trace.png");
    png(&trace, |root| trace_chart(root, r))?;
    Ok(vec![thetap, trace])
}

fn trace_chart<S: Designed>(root: &super::figures::Area, r: &Optimized<S>) -> Drawn {
    let n = r.trace.len().max(2) as f64;
    let lo = r
        .trace
        .iter()
        .map(|t| t.best)
        .fold(f64::INFINITY, f64::min)
        .max(1e-6)
        / 1.5;
    let hi = r.trace.iter().map(|t| t.cost).fold(lo * 10.0, f64::max) * 1.5;
    let mut c = ChartBuilder::on(root)
        .caption(
            "Objective per evaluation: worst |θp| [deg] + violation [N]",
            (FONT, 20),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(1f64..n, (lo..hi).log_scale())?;
    c.configure_mesh()
        .x_desc("evaluation")
        .y_desc("objective")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.2e}"))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .draw()?;
    for (k, stage) in ["swarm", "polish"].into_iter().enumerate() {
        let colour = PALETTE[k + 2].mix(0.5);
        c.draw_series(
            r.trace
                .iter()
                .filter(|t| t.stage.name() == stage)
                .map(|t| Circle::new((t.evaluation as f64, t.cost.max(lo)), 2, colour.filled())),
        )?
        .label(format!("{stage} evaluations"))
        .legend(move |(x, y)| Circle::new((x + 12, y), 3, colour.filled()));
    }
    c.draw_series(LineSeries::new(
        r.trace.iter().map(|t| (t.evaluation as f64, t.best)),
        BLACK.stroke_width(2),
    ))?
    .label("best so far")
    .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLACK.stroke_width(2)));
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}
