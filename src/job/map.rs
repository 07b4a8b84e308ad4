//! `map`: θn, θp, stability, equilibria, Approach 2's error, the loop capacity and the
//! interference over a grid of positions of P; map.csv, the heatmaps and map.rrd.

use super::Written;
use crate::record::Recording;
use crate::scene::Scene;
use crate::solvers::{approach2, capacity};
use crate::study::{self, MapCell, MapSpec};
use crate::{Error, record, report};
use std::path::Path;

/// The map's cells, in map.csv's order (rows of constant y, x growing, δt innermost).
pub struct MapOutcome {
    pub spec: MapSpec,
    pub cells: Vec<MapCell>,
}

/// Maps `scene` over `spec` (Approach 1 too when `spec.approach1`); `progress` is called once
/// per grid row. The robot is checked first: an error names what Approach 1's capacity or
/// Approach 2 cannot handle.
pub fn run_map(
    scene: &Scene,
    spec: MapSpec,
    progress: crate::Progress,
) -> Result<MapOutcome, Error> {
    check(scene, &spec)?;
    let check = scene.interference_checker();
    let cells = study::run_map(&scene.robot, &spec, check.as_ref(), progress)?;
    Ok(MapOutcome { spec, cells })
}

/// Whether the map can be made of this robot: Approach 2 (but for a robot with pulleys, which
/// Approach 1 maps alone, Approach 2's columns empty), Approach 1's loop capacity when
/// `spec.approach1`; the error names what they cannot handle. [`run_map`] and
/// [`run_map_into`] check it first; a caller can check before it creates the output directory.
pub fn check(scene: &Scene, spec: &MapSpec) -> Result<(), Error> {
    if spec.approach1 {
        capacity::check_architecture(&scene.robot)?;
    }
    match approach2::check_architecture(&scene.robot) {
        Err(_) if spec.approach1 && scene.robot.cables.iter().any(|c| c.pulley.is_some()) => Ok(()),
        r => Ok(r?),
    }
}

/// [`run_map`] writing `dir/map.csv` while it maps (each batch of rows formatted on the
/// mapping's threads, written and handed to the disk by a thread of its own, so that the
/// disk's time hides behind the mapping), then the figures and map.rrd (as `rec` says): what
/// `cableloop map` does. `dir` must exist.
pub fn run_map_into(
    dir: &Path,
    scene: &Scene,
    spec: MapSpec,
    rec: &Recording,
    progress: crate::Progress,
) -> Result<(MapOutcome, Written), Error> {
    check(scene, &spec)?;
    let check = scene.interference_checker();
    let mut file = report::MapCsvFile::create(&dir.join("map.csv"), spec.contact)?;
    // Rows, then `None` once every row is sent: only then is the file published; a map that
    // fails on the way leaves no map.csv (the temporary file is removed).
    let (tx, rx) = std::sync::mpsc::sync_channel::<Option<Vec<Vec<u8>>>>(2);
    let (cells, written) = std::thread::scope(|s| {
        let writer = s.spawn(move || -> Result<bool, Error> {
            for bytes in rx {
                match bytes {
                    Some(chunks) => chunks.iter().try_for_each(|b| file.write(b))?,
                    None => {
                        file.finish()?;
                        return Ok(true);
                    }
                }
            }
            Ok(false)
        });
        let cells = study::run_map_batches(&scene.robot, &spec, check.as_ref(), progress, |b| {
            let bytes = report::map_rows(b);
            // The writer only hangs up on an error, which its join below reports.
            let _ = tx.send(Some(bytes));
            Ok::<(), Error>(())
        });
        if cells.is_ok() {
            let _ = tx.send(None);
        }
        drop(tx);
        let written = writer.join().unwrap_or_else(|_| {
            Err(report::ReportError::new("map.csv", "the writing thread failed").into())
        });
        (cells, written)
    });
    let cells = cells?;
    if !written? {
        return Err(report::ReportError::new("map.csv", "not every row was written").into());
    }
    let outcome = MapOutcome { spec, cells };
    let mut w = Written {
        files: vec!["map.csv".into()],
        ..Written::default()
    };
    let layers = report::map_layers(&outcome.spec, &outcome.cells);
    w.figures(&report::write_map_figures(
        dir,
        scene,
        &outcome.spec,
        &layers,
    )?);
    if rec.any() {
        let to = rec.target(dir, "map.rrd");
        let result = record::write_map_recording(&to, scene, &outcome.spec, &layers);
        w.recording(result, &to)?;
    }
    Ok((outcome, w))
}

impl MapOutcome {
    /// The recording alone (map.rrd's layers), to `to` (a file, a viewer or both).
    pub fn record(&self, scene: &Scene, to: &record::Target) -> Result<(), record::RecordError> {
        let layers = report::map_layers(&self.spec, &self.cells);
        record::write_map_recording(to, scene, &self.spec, &layers)
    }

    /// map.csv as bytes (what [`run_map_into`] writes).
    pub fn csv(&self) -> Result<Vec<u8>, Error> {
        Ok(report::map_csv(&self.cells, self.spec.contact)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `map.csv` as `cableloop map` streams it — the grid mapped in batches of rows, each
    /// batch formatted in runs of 4096 cells and written run by run while the next batch is
    /// mapped — is byte for byte the file formatted in one piece from the grid mapped in one
    /// piece ([`run_map`], [`MapOutcome::csv`]). The grid has 16 batches of two rows, each
    /// batch 6000 cells (two runs of 4096 cells, the second short), so a batch or a run out
    /// of order, lost or repeated changes the bytes.
    #[test]
    fn the_streamed_map_csv_is_the_one_formatted_in_one_piece() {
        let scene =
            Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml")).unwrap();
        let spec = MapSpec {
            region: scene.map_region().bounds(),
            grid: [1500, 32],
            delta_t: vec![5.0, 20.0],
            approach1: false,
            contact: scene.simulation.contact,
            mechanism: None,
        };
        let dir = tempfile::tempdir().unwrap();
        let (streamed, _) = run_map_into(
            dir.path(),
            &scene,
            spec.clone(),
            &Recording::file(false),
            &|| {},
        )
        .unwrap();
        let whole = run_map(&scene, spec, &|| {}).unwrap();
        let written = std::fs::read(dir.path().join("map.csv")).unwrap();
        let formatted = whole.csv().unwrap();
        assert_eq!(streamed.cells.len(), 1500 * 32 * 2);
        assert_eq!(written.len(), formatted.len());
        assert!(written == formatted, "the streamed map.csv differs");
        assert_eq!(streamed.csv().unwrap(), formatted);
        // The rows are distinct (x grows along a row): a repeated run would not go unseen.
        let text = String::from_utf8(written).unwrap();
        assert_eq!(text.lines().count(), 1 + 1500 * 32 * 2);
    }
}
