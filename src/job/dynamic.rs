//! `simulate`: the dynamic mode, P along the path while the end-effectors turn out and back;
//! dynamic.csv and dynamic.rrd, one job for both dimensions.

use super::Written;
use crate::model::{ContactModel, Loads};
use crate::record::Recording;
use crate::scene::{Scene, SpatialScene};
use crate::study::dynamic::StudyOf;
use crate::study::{self, DynamicStudy, DynamicStudy3, Simulated};
use crate::{Error, record, report};
use std::path::Path;

/// What the job needs of a scene beside its study: the interference at each row, the CSV, the
/// recording.
pub trait Published<const N: usize>: Simulated<N> + Sized {
    /// Each row's interference at its simulated configuration (with `[interference]`).
    fn interference(&self, study: &StudyOf<Self, N>) -> Option<Vec<Vec<String>>>;
    fn csv(
        &self,
        study: &StudyOf<Self, N>,
        interference: Option<&[Vec<String>]>,
    ) -> Result<Vec<u8>, report::ReportError>;
    fn record(
        &self,
        to: &record::Target,
        study: &StudyOf<Self, N>,
    ) -> Result<(), record::RecordError>;
    /// A note for rows where the statics has no answer at the measured P, if this dimension's
    /// CSV gives one.
    fn no_statics_note(&self, _rows: usize) -> Option<String> {
        None
    }
}

/// The dynamic run with its CSV text.
pub struct DynamicOutcome<S: Published<N>, const N: usize = 2> {
    pub study: StudyOf<S, N>,
    /// dynamic.csv.
    pub csv: Vec<u8>,
    pub notes: Vec<String>,
}

/// Runs the scene's `[dynamic]` section in the simulation under `contact` and the loops'
/// `loads`; `progress` is called per [`crate::sim::dynamic::progress_units`].
pub fn run_dynamic<S: Published<N>, const N: usize>(
    scene: &S,
    contact: ContactModel,
    loads: &Loads,
    progress: crate::Progress,
) -> Result<DynamicOutcome<S, N>, Error> {
    let study = study::run_dynamic_study(scene, contact, loads, progress)?;
    let samples = &study.samples;
    let interference = scene.interference(&study);
    let csv = scene.csv(&study, interference.as_deref())?;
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
    let no_statics = samples.iter().filter(|s| s.loaded.is_none()).count();
    if no_statics > 0 {
        notes.extend(scene.no_statics_note(no_statics));
    }
    Ok(DynamicOutcome { study, csv, notes })
}

impl<S: Published<N>, const N: usize> DynamicOutcome<S, N> {
    /// Writes dynamic.csv and dynamic.rrd into `dir`, which must exist, the recording as
    /// `rec` says.
    pub fn write(&self, dir: &Path, scene: &S, rec: &Recording) -> Result<Written, Error> {
        let mut w = Written::default();
        w.file(dir, "dynamic.csv", &self.csv)?;
        if rec.any() {
            let to = rec.target(dir, "dynamic.rrd");
            w.recording(self.record(scene, &to), &to)?;
        }
        Ok(w)
    }

    /// The recording alone, to `to` (a file, a viewer or both).
    pub fn record(&self, scene: &S, to: &record::Target) -> Result<(), record::RecordError> {
        scene.record(to, &self.study)
    }
}

impl Published<2> for Scene {
    fn interference(&self, study: &DynamicStudy) -> Option<Vec<Vec<String>>> {
        self.interference_checker()
            .map(|k| study::dynamic_interference(&k, &study.samples))
    }
    fn csv(
        &self,
        study: &DynamicStudy,
        interference: Option<&[Vec<String>]>,
    ) -> Result<Vec<u8>, report::ReportError> {
        report::dynamic_csv(&self.robot, study, interference)
    }
    fn record(&self, to: &record::Target, study: &DynamicStudy) -> Result<(), record::RecordError> {
        record::write_dynamic_recording(to, self, study)
    }
}

impl Published<3> for SpatialScene {
    fn interference(&self, study: &DynamicStudy3) -> Option<Vec<Vec<String>>> {
        self.interference_checker().map(|k| {
            study
                .samples
                .iter()
                .map(|s| study::spatial::config_interference(&k, &s.row.config))
                .collect()
        })
    }
    fn csv(
        &self,
        study: &DynamicStudy3,
        interference: Option<&[Vec<String>]>,
    ) -> Result<Vec<u8>, report::ReportError> {
        report::spatial_dynamic_csv(&self.robot, study, interference)
    }
    fn record(
        &self,
        to: &record::Target,
        study: &DynamicStudy3,
    ) -> Result<(), record::RecordError> {
        record::write_spatial_dynamic_recording(to, self, study)
    }
    fn no_statics_note(&self, rows: usize) -> Option<String> {
        Some(format!(
            "at {rows} row(s) of dynamic.csv the statics has no taut, stable equilibrium at the \
             measured P (empty `from_statics` cells)"
        ))
    }
}
