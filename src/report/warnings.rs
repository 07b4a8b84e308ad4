//! What the commands say on stderr when a cable interferes (the simulation has no contacts, so
//! a cable crossing a body passes through it: this is how that is reported).

use crate::study::{PathInterference, PathStudy};

/// The warnings of a run: the first interfering sample of Approach 1, and of the simulation.
pub fn path_interference_warnings(i: &PathInterference, study: &PathStudy) -> Vec<String> {
    let at = |k: usize| {
        let p = study.samples[k].p_b;
        format!("P = ({:.3}, {:.3})", p.x, p.y)
    };
    let mut out = Vec::new();
    let analytic = i.analytic_hits(study);
    if let Some((d, k, list)) = analytic.first() {
        out.push(format!(
            "warning: {} sample(s) interfere (column `interference`); first at δt = {d} N, {}: \
             {}",
            analytic.len(),
            at(*k),
            list.join(", ")
        ));
    }
    let sim = i.sim_hits(study);
    if let Some((d, k, list)) = sim.first() {
        out.push(format!(
            "warning: in the simulation a cable crosses a body or another cable at {} settled \
             pose(s) (column `sim_interference`; the simulation has no contacts, so it passes \
             through); first at δt = {d} N, {}: {}",
            sim.len(),
            at(*k),
            list.join(", ")
        ));
    }
    out
}

/// The warning of a dynamic run whose rows (`rows`, one per sample) name interferences.
pub fn dynamic_interference_warning(rows: &[Vec<String>], times: &[f64]) -> Option<String> {
    let hits: Vec<usize> = (0..rows.len()).filter(|&k| !rows[k].is_empty()).collect();
    let &k = hits.first()?;
    Some(format!(
        "warning: in {} row(s) of dynamic.csv a cable crosses a body or another cable (column \
         `interference`; the simulation has no contacts, so it passes through); first at t = \
         {:.2} s: {}",
        hits.len(),
        times[k],
        rows[k].join(", ")
    ))
}
