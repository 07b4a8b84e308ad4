//! `simulate`: the dynamic mode, P along the path while the end-effector turns out and back;
//! dynamic.csv and dynamic.rrd.

use super::Written;
use crate::model::ContactModel;
use crate::record::Recording;
use crate::scene::Scene;
use crate::study::{self, DynamicStudy};
use crate::{Error, record, report};
use std::path::Path;

/// The dynamic run with its CSV text.
pub struct DynamicOutcome {
    pub study: DynamicStudy,
    /// dynamic.csv.
    pub csv: Vec<u8>,
    pub notes: Vec<String>,
}

/// Runs the scene's `[dynamic]` section in the simulation under `contact`; `progress` is
/// called per [`crate::sim::dynamic::progress_units`].
pub fn run_dynamic(
    scene: &Scene,
    contact: ContactModel,
    progress: crate::Progress,
) -> Result<DynamicOutcome, Error> {
    let study = study::run_dynamic_study(scene, contact, progress)?;
    let samples = &study.samples;
    let interference = scene
        .interference_checker()
        .map(|k| study::dynamic_interference(&k, samples));
    let csv = report::dynamic_csv(&scene.robot, &study, interference.as_deref())?;
    let mut notes = Vec::new();
    if let Some(w) = interference.as_ref().and_then(|rows| {
        let times: Vec<f64> = samples.iter().map(|s| s.row.time).collect();
        report::dynamic_interference_warning(rows, &times)
    }) {
        notes.push(w);
    }
    notes.extend(super::slack_rows_note(
        samples.iter().map(|s| s.row.tensions.as_slice()),
    ));
    Ok(DynamicOutcome { study, csv, notes })
}

impl DynamicOutcome {
    /// Writes dynamic.csv and dynamic.rrd into `dir`, which must exist, the recording as
    /// `rec` says.
    pub fn write(&self, dir: &Path, scene: &Scene, rec: &Recording) -> Result<Written, Error> {
        let mut w = Written::default();
        w.file(dir, "dynamic.csv", &self.csv)?;
        if rec.any() {
            let to = rec.target(dir, "dynamic.rrd");
            w.recording(self.record(scene, &to), &to)?;
        }
        Ok(w)
    }

    /// The recording alone, to `to` (a file, a viewer or both).
    pub fn record(&self, scene: &Scene, to: &record::Target) -> Result<(), record::RecordError> {
        record::write_dynamic_recording(to, scene, &self.study)
    }
}
