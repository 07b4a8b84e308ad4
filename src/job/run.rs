//! `run`: the scene's whole study along its path, analytic and simulated; results.csv,
//! summary.json, summary.md, the paper's figures and recording.rrd.

use super::Written;
use crate::model::ContactModel;
use crate::record::Recording;
use crate::scene::Scene;
use crate::sim::SimError;
use crate::study::{self, Models, PathInterference, PathStudy, SimStudy};
use crate::{Error, record, report};
use std::path::Path;

/// The path study with its files' text.
pub struct RunOutcome {
    /// The paper's approaches (Approach 1 with fixed anchors, Approach 2).
    pub study: PathStudy,
    /// The drum model (Approach 1 with the strands on the drum).
    pub drum: PathStudy,
    /// The simulation, when it ran.
    pub sim: Option<SimStudy>,
    pub interference: Option<PathInterference>,
    pub summary: report::Summary,
    /// results.csv.
    pub results_csv: Vec<u8>,
    /// summary.json.
    pub summary_json: Vec<u8>,
    /// summary.md.
    pub summary_md: String,
    /// What to tell the user (slack samples, the simulation's figures, interference).
    pub notes: Vec<String>,
}

/// Runs the path study of `scene` (named `source` in the summary); with `sim` the simulation
/// settles every sample under that contact model (a note, and no simulation columns, when
/// the scene has no `[mechanism]`). `progress` is called once per settled pose (see
/// [`study::sim_study_poses`]).
pub fn run_path(
    scene: &Scene,
    source: &str,
    sim: Option<ContactModel>,
    progress: crate::Progress,
) -> Result<RunOutcome, Error> {
    let study = study::run_path_study(scene, Models::PAPER)?;
    let drum = study::run_path_study(scene, Models::approach1(ContactModel::Wrap))?;
    let mut notes = Vec::new();
    let sim = match sim {
        Some(_) if scene.mechanism.is_none() => {
            notes.push(no_mechanism_note());
            None
        }
        Some(contact) => Some(study::run_sim_study(
            scene,
            &study.samples,
            contact,
            progress,
        )?),
        None => None,
    };
    let interference = scene
        .interference_checker()
        .map(|k| study::path_interference(&k, &study, sim.as_ref()));
    let results_csv = report::results_csv(
        &scene.robot,
        &study,
        &drum,
        sim.as_ref(),
        interference.as_ref(),
    )?;
    if let Some(i) = &interference {
        notes.extend(report::path_interference_warnings(i, &study));
    }
    let summary = report::summary(source, scene, &study, &drum, sim.as_ref());
    let summary_json = report::summary_json(&summary)?;
    let summary_md = report::summary_markdown(&summary);
    let slack: usize = summary.path.iter().map(|r| r.slack_samples).sum();
    if slack > 0 {
        notes.push(format!(
            "{slack} path sample(s) have no taut, stable equilibrium (see results.csv `slack`)"
        ));
    }
    if let Some(s) = summary.simulation.as_ref() {
        let off: usize = summary
            .path
            .iter()
            .filter_map(|r| r.sim.as_ref())
            .map(|r| r.slack_samples + r.unsettled_samples)
            .sum();
        notes.push(format!(
            "simulation ({}): {} poses, {} steps in {:.1} s ({:.0} steps/s){}",
            s.contact,
            s.poses,
            s.steps,
            s.wall_s,
            s.steps_per_s,
            if off > 0 {
                format!("; {off} sample(s) slack or unsettled (see results.csv `sim_slack`)")
            } else {
                String::new()
            }
        ));
    }
    Ok(RunOutcome {
        study,
        drum,
        sim,
        interference,
        summary,
        results_csv,
        summary_json,
        summary_md,
        notes,
    })
}

impl RunOutcome {
    /// Writes results.csv, summary.json, summary.md, the figures and recording.rrd into `dir`,
    /// which must exist, the recording as `rec` says (its file, a viewer, both or neither).
    pub fn write(&self, dir: &Path, scene: &Scene, rec: &Recording) -> Result<Written, Error> {
        let mut w = Written::default();
        w.file(dir, "results.csv", &self.results_csv)?;
        w.file(dir, "summary.json", &self.summary_json)?;
        w.file(dir, "summary.md", self.summary_md.as_bytes())?;
        let sim = self.sim.as_ref();
        let figures = report::write_figures(dir, scene, &self.study, &self.drum, sim)?;
        w.figures(&figures);
        if rec.any() {
            let to = rec.target(dir, "recording.rrd");
            w.recording(self.record(scene, &to), &to)?;
        }
        Ok(w)
    }

    /// The recording alone, to `to` (a file, a viewer or both).
    pub fn record(&self, scene: &Scene, to: &record::Target) -> Result<(), record::RecordError> {
        record::write_run_recording(to, scene, &self.study, &self.drum, self.sim.as_ref())
    }
}

/// The note of a run whose scene has no `[mechanism]`: no simulation, the study goes on.
pub(super) fn no_mechanism_note() -> String {
    format!(
        "note: {}; the simulation columns stay out",
        SimError::NoMechanism
    )
}
