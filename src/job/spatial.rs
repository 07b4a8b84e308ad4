//! `run` on a spatial scene: the statics at every via point and δt under both contact models,
//! the rapier3d simulation settled there, `results.csv` and `recording.rrd` (a 3-D view).

use super::Written;
use crate::model::ContactModel;
use crate::record::Recording;
use crate::scene::SpatialScene;
use crate::study::spatial::{SpatialRow, run_spatial_path};
use crate::{Error, record, report};
use std::path::Path;

/// The study and what the user should be told about it.
pub struct SpatialRunOutcome {
    pub rows: Vec<SpatialRow>,
    /// The simulation's contact model, when it ran.
    pub sim: Option<ContactModel>,
    pub notes: Vec<String>,
}

/// Runs the study (`sim`: the simulation's contact model, `None` to skip it).
pub fn run_spatial(
    scene: &SpatialScene,
    sim: Option<ContactModel>,
    progress: crate::Progress,
) -> Result<SpatialRunOutcome, Error> {
    let rows = run_spatial_path(scene, sim, progress)?;
    let mut notes = Vec::new();
    let no_physical: Vec<String> = rows
        .iter()
        .filter(|r| r.fixed.physical().is_none())
        .map(|r| format!("{} at δt = {} N", r.via, r.loads))
        .collect();
    if !no_physical.is_empty() {
        notes.push(format!(
            "{} pose(s) have no taut, stable equilibrium (results.csv `slack`): {}",
            no_physical.len(),
            no_physical.join(", ")
        ));
    }
    let unsettled: Vec<String> = rows
        .iter()
        .filter_map(|r| match &r.sim {
            Some(Err(e)) => Some(format!("{}: {e}", r.via)),
            _ => None,
        })
        .collect();
    notes.extend(unsettled_note(&unsettled));
    Ok(SpatialRunOutcome { rows, sim, notes })
}

/// The note on the poses (`where: why` each) that did not settle in a spatial or held run's
/// simulation, none without any.
pub(super) fn unsettled_note(unsettled: &[String]) -> Option<String> {
    (!unsettled.is_empty()).then(|| {
        format!(
            "{} pose(s) did not settle in the simulation (results.csv `sim_slack` names the \
             slack cables): {}",
            unsettled.len(),
            unsettled.join("; ")
        )
    })
}

impl SpatialRunOutcome {
    /// Writes `dir/results.csv` and `dir/recording.rrd` (as `rec` says); `dir` must exist.
    pub fn write(
        &self,
        dir: &Path,
        scene: &SpatialScene,
        rec: &Recording,
    ) -> Result<Written, Error> {
        let mut w = Written::default();
        let csv = report::spatial_results_csv(&scene.robot, &self.rows, self.sim)?;
        w.file(dir, "results.csv", &csv)?;
        if rec.any() {
            let to = rec.target(dir, "recording.rrd");
            let result = record::write_spatial_recording(&to, scene, &self.rows, self.sim, "θp");
            w.recording(result, &to)?;
        }
        Ok(w)
    }
}

/// `map` on a spatial scene: the cells and map.csv.
pub struct SpatialMapOutcome {
    pub spec: crate::study::spatial::SpatialMapSpec,
    pub cells: Vec<crate::study::spatial::SpatialMapCell>,
    /// map.csv.
    pub csv: Vec<u8>,
}

/// Maps `spec` over the scene's robot; `progress` ticks once per grid row (NY × NZ).
pub fn run_spatial_map(
    scene: &SpatialScene,
    spec: crate::study::spatial::SpatialMapSpec,
    progress: crate::Progress,
) -> Result<SpatialMapOutcome, Error> {
    let checker = scene.interference_checker();
    let cells =
        crate::study::spatial::run_spatial_map(&scene.robot, &spec, checker.as_ref(), progress)?;
    let csv = report::spatial_map_csv(&scene.robot, &cells, &spec.delta_t, spec.contact)?;
    Ok(SpatialMapOutcome { spec, cells, csv })
}

impl SpatialMapOutcome {
    /// Writes `dir/map.csv`, a plane's figure and `dir/map.rrd` (as `rec` says); `dir` must
    /// exist.
    pub fn write(
        &self,
        dir: &Path,
        scene: &SpatialScene,
        rec: &Recording,
    ) -> Result<Written, Error> {
        let (spec, cells) = (&self.spec, &self.cells);
        let mut w = Written::default();
        w.file(dir, "map.csv", &self.csv)?;
        // A plane (one z point) gets the planar map's figure: θp's angle at the last δt.
        let shown = spec.delta_t.len().saturating_sub(1);
        if let Some(last) = spec.delta_t.last()
            && !last.is_zero()
            && spec.is_plane()
        {
            let values = cells
                .iter()
                .filter(|c| c.load == shown)
                .map(|c| c.parasitic.map(f64::to_degrees))
                .collect();
            let tag = match spec.contact {
                ContactModel::Fixed => "",
                ContactModel::Wrap => " (drum model)",
            };
            let z = spec.point(0, 0, 0).z;
            let mut layers = vec![report::Layer {
                name: "thetap".into(),
                title: format!(
                    "parasitic inclination, rotation angle, δt = {last} N, z = {z:.3} m{tag}"
                ),
                unit: "θp [°]".into(),
                values,
            }];
            if scene.interference.is_some() {
                layers.push(report::Layer {
                    name: "interference".into(),
                    title: format!(
                        "cable interferences{tag} at δt = {last} N, z = {z:.3} m: 0 = free \
                         (grey: no equilibrium)"
                    ),
                    unit: "interferences".into(),
                    values: cells
                        .iter()
                        .filter(|c| c.load == shown)
                        .map(|c| {
                            c.interference
                                .as_ref()
                                .and_then(|i| i.as_ref())
                                .map(|l| l.len() as f64)
                        })
                        .collect(),
                });
            }
            w.figures(&plane_figures(dir, scene, spec, &layers)?);
        }
        if rec.any() {
            let to = rec.target(dir, "map.rrd");
            w.recording(self.record(scene, &to), &to)?;
        }
        Ok(w)
    }

    /// The recording alone, to `to`.
    pub fn record(
        &self,
        scene: &SpatialScene,
        to: &record::Target,
    ) -> Result<(), record::RecordError> {
        let s = &self.spec;
        let names = ("parasitic inclination's angle", "θp angle");
        record::write_spatial_map_recording(to, scene, &self.cells, (&s.delta_t, s.contact), names)
    }
}

/// The figures of a plane map's `layers` (`spec` a plane: [`SpatialMapSpec::is_plane`]), the
/// via points drawn over them, into `dir`.
pub(super) fn plane_figures(
    dir: &Path,
    scene: &SpatialScene,
    spec: &crate::study::spatial::SpatialMapSpec,
    layers: &[report::Layer],
) -> Result<Vec<std::path::PathBuf>, Error> {
    let via: Vec<(f64, f64)> = scene.via_b.iter().map(|v| (v.x, v.y)).collect();
    let [x0, x1, y0, y1, _, _] = spec.region;
    let [nx, ny, _] = spec.grid;
    Ok(report::write_layer_figures(
        dir,
        [x0, x1, y0, y1],
        [nx, ny],
        (&via, &scene.via_names),
        layers,
    )?)
}
