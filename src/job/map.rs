//! `map`: θn, θp, stability, equilibria, Approach 2's error, the loop capacity and the
//! interference over a grid of positions of P; map.csv, the heatmaps and map.rrd.

use super::Written;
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
    if spec.approach1 {
        capacity::check_architecture(&scene.robot)?;
    }
    approach2::check_architecture(&scene.robot)?;
    let check = scene.interference_checker();
    let cells = study::run_map(&scene.robot, &spec, check.as_ref(), progress);
    Ok(MapOutcome { spec, cells })
}

impl MapOutcome {
    /// map.csv as bytes (what [`MapOutcome::write`] writes).
    pub fn csv(&self) -> Result<Vec<u8>, Error> {
        Ok(report::map_csv(&self.cells, self.spec.contact)?)
    }

    /// Writes map.csv, the heatmaps and (with `rrd`) map.rrd into `dir`, which must exist. The
    /// CSV (formatting, then a synced write that mostly waits on the disk) and the figures and
    /// recording run side by side.
    pub fn write(&self, dir: &Path, scene: &Scene, rrd: bool) -> Result<Written, Error> {
        let spec = &self.spec;
        let (csv, rest) = rayon::join(
            || report::write_map_csv(&dir.join("map.csv"), &self.cells, spec.contact),
            || -> Result<Written, Error> {
                let mut w = Written::default();
                let layers = report::map_layers(spec, &self.cells);
                w.figures(&report::write_map_figures(dir, scene, spec, &layers)?);
                if rrd {
                    let path = dir.join("map.rrd");
                    let result = record::write_map_recording(&path, scene, spec, &layers);
                    w.recording(result, "map.rrd")?;
                }
                Ok(w)
            },
        );
        csv?;
        let mut w = rest?;
        w.files.insert(0, "map.csv".into());
        Ok(w)
    }
}
