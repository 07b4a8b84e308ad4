//! `compensate`: the motor commands for a desired end-effector orientation, computed three
//! ways and each held in the simulation; compensation.csv and compensation.png.

use super::Written;
use crate::model::ContactModel;
use crate::scene::Scene;
use crate::sim::SimError;
use crate::study::{self, Compensation, Status};
use crate::{Error, report};
use std::path::Path;

/// The compensation study with its CSV text and table.
pub struct CompensateOutcome {
    pub compensation: Compensation,
    /// compensation.csv.
    pub csv: Vec<u8>,
    /// The summary table the CLI prints (Markdown).
    pub table: String,
    pub notes: Vec<String>,
}

/// Runs the scene's `[compensate]` study under `contact` (needs `[mechanism]`); `progress` is
/// called once per row (see [`study::compensation_rows`]).
pub fn run_compensate(
    scene: &Scene,
    contact: ContactModel,
    progress: crate::Progress,
) -> Result<CompensateOutcome, Error> {
    if scene.mechanism.is_none() {
        return Err(SimError::NoMechanism.into());
    }
    let compensation = study::run_compensation(scene, contact, progress)?;
    let names: Vec<String> = scene.robot.cables.iter().map(|c| c.name.clone()).collect();
    let csv = report::compensation_csv(&compensation, &names)?;
    let table = report::compensation_table(&compensation);
    let failed = compensation
        .rows
        .iter()
        .filter(|r| r.status() != Status::Ok)
        .count();
    let notes = match failed {
        0 => Vec::new(),
        n => vec![format!(
            "{n} row(s) of compensation.csv are not `ok` (column `status`)"
        )],
    };
    Ok(CompensateOutcome {
        compensation,
        csv,
        table,
        notes,
    })
}

impl CompensateOutcome {
    /// Writes compensation.csv and compensation.png into `dir`, which must exist.
    pub fn write(&self, dir: &Path, scene: &Scene) -> Result<Written, Error> {
        let mut w = Written::default();
        w.file(dir, "compensation.csv", &self.csv)?;
        let via = scene.path.via_labels();
        let fig = report::write_compensation_figure(dir, &self.compensation, &via)?;
        w.figures(&[fig]);
        Ok(w)
    }
}
