//! `map` on a determined or redundant spatial robot: the wrench-feasible layer, each loop's
//! capacity and the held MP's tilt over a box (or a plane) of positions of P, the MP level;
//! `map.csv`, a plane's figures and `map.rrd`.

use super::Written;
use crate::model::ContactModel;
use crate::record::Recording;
use crate::scene::SpatialScene;
use crate::study::held::{HeldMapCell, run_held_map};
use crate::study::spatial::{SpatialMapCell, SpatialMapSpec};
use crate::{Error, record, report};
use std::path::Path;

/// `map` on a held robot: the cells and map.csv.
pub struct HeldMapOutcome {
    pub spec: SpatialMapSpec,
    pub cells: Vec<HeldMapCell>,
    /// map.csv.
    pub csv: Vec<u8>,
}

/// Maps `spec` over the scene's robot (it must have `[tensions]`: the scene's rule for a
/// robot whose winches fix its pose); `progress` ticks once per grid row (NY × NZ).
pub fn map_held(
    scene: &SpatialScene,
    spec: SpatialMapSpec,
    progress: crate::Progress,
) -> Result<HeldMapOutcome, Error> {
    let tensions = scene.tensions.as_ref().ok_or_else(|| {
        Error::Arguments("map: a held robot's map needs the scene's [tensions]".into())
    })?;
    let cells = run_held_map(&scene.robot, tensions, &spec, progress)?;
    let csv = report::held_map_csv(&scene.robot, &cells, &spec.delta_t, spec.contact)?;
    Ok(HeldMapOutcome { spec, cells, csv })
}

impl HeldMapOutcome {
    /// Writes `dir/map.csv`, a plane's figures (the margin, each loop's capacity, the tilt at
    /// the last δt) and `dir/map.rrd` (the tilt, as `rec` says); `dir` must exist.
    pub fn write(
        &self,
        dir: &Path,
        scene: &SpatialScene,
        rec: &Recording,
    ) -> Result<Written, Error> {
        let (spec, cells) = (&self.spec, &self.cells);
        let mut w = Written::default();
        w.file(dir, "map.csv", &self.csv)?;
        let shown = spec.delta_t.len().saturating_sub(1);
        if spec.is_plane()
            && let Some(last) = spec.delta_t.last()
        {
            let tag = match spec.contact {
                ContactModel::Fixed => "",
                ContactModel::Wrap => " (drum model)",
            };
            let z = spec.point(0, 0, 0).z;
            let at = |f: &dyn Fn(&HeldMapCell) -> Option<f64>| -> Vec<Option<f64>> {
                cells.iter().filter(|c| c.load == shown).map(f).collect()
            };
            let mut layers = vec![report::Layer {
                name: "margin".into(),
                title: format!(
                    "wrench-feasible margin (< 0: none), δt = {last} N, z = {z:.3} m{tag}"
                ),
                unit: "margin [N]".into(),
                values: at(&|c| c.margin),
            }];
            for (j, l) in scene.robot.loops.iter().enumerate() {
                layers.push(report::Layer {
                    name: format!("capacity_{}", l.name),
                    title: format!("{}'s capacity (largest δt), z = {z:.3} m{tag}", l.name),
                    unit: "δt [N]".into(),
                    values: at(&|c| c.load_range[j].map(|(_, hi)| hi)),
                });
            }
            if !last.is_zero() {
                layers.push(report::Layer {
                    name: "tilt".into(),
                    title: format!("held MP's tilt, δt = {last} N, z = {z:.3} m{tag}"),
                    unit: "tilt [°]".into(),
                    values: at(&|c| c.rest.as_ref().map(|r| r.tilt.to_degrees())),
                });
            }
            w.figures(&super::spatial::plane_figures(dir, scene, spec, &layers)?);
        }
        if rec.any() {
            let to = rec.target(dir, "map.rrd");
            w.recording(self.record(scene, &to), &to)?;
        }
        Ok(w)
    }

    /// The recording alone, to `to`: the spatial map's recording with the held MP's rest in
    /// place of the equilibrium (its orientation, its tilt as the parasitic angle).
    pub fn record(
        &self,
        scene: &SpatialScene,
        to: &record::Target,
    ) -> Result<(), record::RecordError> {
        let cells: Vec<SpatialMapCell> = self
            .cells
            .iter()
            .map(|c| {
                let rest = c.rest.as_ref().filter(|r| r.held);
                SpatialMapCell {
                    p_b: c.p_b,
                    load: c.load,
                    rot_bp: rest.map(|r| r.rot_bp),
                    parasitic: rest.map(|r| r.tilt),
                    min_tension: rest.map(|r| r.min_tension),
                    equilibria: usize::from(rest.is_some()),
                    interference: None,
                }
            })
            .collect();
        let s = &self.spec;
        let names = ("tilt of the MP held by its winches", "tilt");
        record::write_spatial_map_recording(to, scene, &cells, (&s.delta_t, s.contact), names)
    }
}
