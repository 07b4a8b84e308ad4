//! `optimize`: the free design parameters of `[optimize]` chosen for the smallest worst
//! parasitic inclination, re-checked in the simulation; optimized.toml, optimize.csv,
//! optimize_trace.csv and two figures.

use super::Written;
use super::compensate::Named;
use crate::model::ContactModel;
use crate::scene::{Optimize, Scene, SceneError};
use crate::study::optimize::{self, Designed, Optimized, SimCheck, check_read_back};
use crate::{Error, report};
use std::path::Path;

/// The optimisation with its files' text.
pub struct OptimizeOutcome<S: Designed = Scene> {
    /// The scene's `[optimize]` section.
    pub optimize: Optimize,
    pub result: Optimized<S>,
    /// The simulation's re-check of the design before and after, when it ran.
    pub checks: Option<(SimCheck, SimCheck)>,
    /// optimized.toml: the input scene's text with the design fields rewritten.
    pub toml: String,
    /// optimize.csv.
    pub csv: Vec<u8>,
    /// optimize_trace.csv.
    pub trace_csv: Vec<u8>,
    /// The table the CLI prints (Markdown).
    pub table: String,
    pub notes: Vec<String>,
}

/// Optimises the scene, planar or spatial (`text` as read, `raw` parsed, `scene` validated;
/// `source` names it) under `contact`; with `sim` the best design and the input are re-checked
/// in the simulation (a note instead when the scene has no `[mechanism]`). `progress` is called
/// once per evaluation (see [`optimize::evaluations`]).
pub fn run_optimize<S: Designed>(
    text: &str,
    raw: &S::File,
    scene: &S,
    source: &str,
    contact: ContactModel,
    sim: bool,
    progress: crate::Progress,
) -> Result<OptimizeOutcome<S>, Error> {
    let Some(opt) = scene.optimize().cloned() else {
        return Err(SceneError {
            file: source.into(),
            field: "optimize".into(),
            problem: "the scene has no [optimize] section (see the README's schema)".into(),
        }
        .into());
    };
    let result = optimize::run_optimize(raw, scene, contact, progress)?;
    let mut notes = Vec::new();
    let checks = if sim && scene.has_mechanism() {
        let before = result.before_scene.sim_check(contact, opt.delta_t)?;
        let after = result.after_scene.sim_check(contact, opt.delta_t)?;
        Some((before, after))
    } else {
        if sim {
            notes.push("note: the scene has no [mechanism]; no simulation re-check".into());
        }
        None
    };
    let pair = checks.as_ref().map(|(b, a)| (b, a));
    let toml = report::optimized_toml(text, source, raw, &result)?;
    // The file must be a scene `cableloop run` accepts, with the design found.
    check_read_back(&toml, &result.after_scene)?;
    let csv = report::optimize_csv(&opt, &result, pair)?;
    let trace_csv = report::optimize_trace_csv(&result)?;
    let table = report::optimize_table(&opt, &result, pair);
    Ok(OptimizeOutcome {
        optimize: opt,
        result,
        checks,
        toml,
        csv,
        trace_csv,
        table,
        notes,
    })
}

impl<S: Designed> OptimizeOutcome<S> {
    /// Writes optimized.toml, optimize.csv, optimize_trace.csv and the figures into `dir`,
    /// which must exist.
    pub fn write(&self, dir: &Path, scene: &impl Named) -> Result<Written, Error> {
        let mut w = Written::default();
        w.file(dir, "optimized.toml", self.toml.as_bytes())?;
        w.file(dir, "optimize.csv", &self.csv)?;
        w.file(dir, "optimize_trace.csv", &self.trace_csv)?;
        let via = scene.via_labels();
        w.figures(&report::write_optimize_figures(
            dir,
            &self.optimize,
            &self.result,
            &via,
        )?);
        Ok(w)
    }
}
