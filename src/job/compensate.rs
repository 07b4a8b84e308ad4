//! `compensate`: the motor commands for a desired end-effector orientation, computed three
//! ways and each held in the simulation; compensation.csv and compensation.png.

use super::Written;
use crate::model::ContactModel;
use crate::scene::{Scene, SpatialScene};
use crate::study::{self, Compensated, Compensation, Status};
use crate::{Error, report};
use std::path::Path;

/// The names a report gives a scene's cables and loops, and its via points' marks.
pub trait Named {
    fn cable_names(&self) -> Vec<String>;
    fn loop_names(&self) -> Vec<&str>;
    /// Each via point's name with its normalised arc length.
    fn via_labels(&self) -> Vec<(String, f64)>;
}

impl Named for Scene {
    fn cable_names(&self) -> Vec<String> {
        self.robot.cables.iter().map(|c| c.name.clone()).collect()
    }
    fn loop_names(&self) -> Vec<&str> {
        self.robot.loops.iter().map(|l| l.name.as_str()).collect()
    }
    fn via_labels(&self) -> Vec<(String, f64)> {
        self.path.via_labels()
    }
}

impl Named for SpatialScene {
    fn cable_names(&self) -> Vec<String> {
        self.robot.cables.iter().map(|c| c.name.clone()).collect()
    }
    fn loop_names(&self) -> Vec<&str> {
        self.robot.loops.iter().map(|l| l.name.as_str()).collect()
    }
    fn via_labels(&self) -> Vec<(String, f64)> {
        self.path(2).via_labels()
    }
}

/// The compensation study with its CSV text and table.
pub struct CompensateOutcome<const D: usize = 2> {
    pub compensation: Compensation<D>,
    /// compensation.csv.
    pub csv: Vec<u8>,
    /// The summary table the CLI prints (Markdown).
    pub table: String,
    pub notes: Vec<String>,
}

/// Runs the scene's `[compensate]` study under `contact` (needs `[mechanism]`), a planar or a
/// spatial scene; `progress` is called once per row (see [`study::compensation_rows`]).
pub fn run_compensate<const D: usize, S: Compensated<D> + Named>(
    scene: &S,
    contact: ContactModel,
    progress: crate::Progress,
) -> Result<CompensateOutcome<D>, Error> {
    let compensation = study::run_compensation(scene, contact, progress)?;
    let csv = report::compensation_csv(&compensation, &scene.cable_names(), &scene.loop_names())?;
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

impl<const D: usize> CompensateOutcome<D> {
    /// Writes compensation.csv and compensation.png into `dir`, which must exist.
    pub fn write(&self, dir: &Path, scene: &impl Named) -> Result<Written, Error> {
        let mut w = Written::default();
        w.file(dir, "compensation.csv", &self.csv)?;
        let via = scene.via_labels();
        let fig = report::write_compensation_figure(dir, &self.compensation, &via)?;
        w.figures(&[fig]);
        Ok(w)
    }
}
