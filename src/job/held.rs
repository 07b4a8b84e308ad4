//! `map` on a determined or redundant spatial robot: the wrench-feasible layer, each loop's
//! capacity and the held MP's tilt over a box (or a plane) of positions of P, the MP level;
//! `map.csv`, a plane's figures and `map.rrd`.

use super::Written;
use crate::model::ContactModel;
use crate::record::Recording;
use crate::scene::SpatialScene;
use crate::solvers::spatial::SpatialEquilibrium;
use crate::study::held::{HeldAnswer, HeldMapCell, HeldRow, run_held_map, run_held_path};
use crate::study::spatial::{SpatialAnswer, SpatialRow};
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

/// `run` on a held robot: the study and what the user should be told about it.
pub struct HeldRunOutcome {
    pub rows: Vec<HeldRow>,
    /// The scene's tension bounds the rows were held within.
    pub tensions: crate::scene::Tensions,
    /// The simulation's contact model, when it ran.
    pub sim: Option<ContactModel>,
    pub notes: Vec<String>,
}

/// Runs the held robot's study at every via point and study δt (`sim`: the simulation's
/// contact model, `None` to skip it; `planar`: the planar scene `scene` lifts, simulated in
/// rapier2d); `progress` ticks once per simulated load.
pub fn run_held(
    scene: &SpatialScene,
    planar: Option<&crate::scene::Scene>,
    sim: Option<ContactModel>,
    progress: crate::Progress,
) -> Result<HeldRunOutcome, Error> {
    let tensions = scene.tensions.as_ref().ok_or_else(|| {
        Error::Arguments("run: a held robot's study needs the scene's [tensions]".into())
    })?;
    let mut notes = Vec::new();
    // As the planar run: without the parts there is no simulation, and the study goes on.
    let sim = match sim {
        Some(_) if scene.mechanism.is_none() => {
            notes.push(super::run::no_mechanism_note());
            None
        }
        s => s,
    };
    let rows = run_held_path(scene, planar, tensions, sim, progress)?;
    let mut not_held = Vec::new();
    let mut unsettled = Vec::new();
    for r in &rows {
        for (k, l) in r.fixed.loads.iter().enumerate() {
            if !r.fixed.held(k) {
                not_held.push(format!("{} at δt = {} N", r.via, l.loads));
            }
            if let Some(Err(e)) = r.sim.as_ref().map(|s| &s[k]) {
                unsettled.push(format!("{}: {e}", r.via));
            }
        }
    }
    if !not_held.is_empty() {
        notes.push(format!(
            "{} pose(s) are not held taut and stable by the winches (results.csv `why`, \
             `slack`): {}",
            not_held.len(),
            not_held.join(", ")
        ));
    }
    notes.extend(super::spatial::unsettled_note(&unsettled));
    Ok(HeldRunOutcome {
        rows,
        tensions: *tensions,
        sim,
        notes,
    })
}

impl HeldRunOutcome {
    /// Writes `dir/results.csv`, `dir/tilt.png` and `dir/recording.rrd` (as `rec` says);
    /// `dir` must exist.
    pub fn write(
        &self,
        dir: &Path,
        scene: &SpatialScene,
        rec: &Recording,
    ) -> Result<Written, Error> {
        let mut w = Written::default();
        let csv = report::held_results_csv(&scene.robot, &self.tensions, &self.rows, self.sim)?;
        w.file(dir, "results.csv", &csv)?;
        w.figures(&[report::write_held_figure(dir, &self.rows, self.sim)?]);
        if rec.any() {
            let to = rec.target(dir, "recording.rrd");
            let rows = self.spatial_rows();
            let result = record::write_spatial_recording(&to, scene, &rows, self.sim, "tilt");
            w.recording(result, &to)?;
        }
        Ok(w)
    }

    /// The rows as the spatial run's recording takes them: per via point and load, the held
    /// rest as the one equilibrium (physical when taut and stable) and the desired (level)
    /// orientation as the natural one, so that its parasitic rotation is the tilt.
    fn spatial_rows(&self) -> Vec<SpatialRow> {
        let answer = |a: &HeldAnswer, k: usize| {
            let rest = a.loads[k].rest.as_ref().and_then(|r| r.as_ref().ok());
            SpatialAnswer {
                contact: a.contact,
                p_b: a.p_b,
                loads: a.loads[k].loads.clone(),
                equilibria: rest
                    .map(|e| SpatialEquilibrium {
                        rot_bp: e.pose.rot_bp,
                        tensions: e.tensions.clone(),
                        // Not drawn: the recording draws each cable from the bodies.
                        lengths: Vec::new(),
                        residual: e.residual,
                        taut: e.slack.is_empty(),
                        stable: e.stable,
                        hessian_min_eig: f64::NAN,
                    })
                    .into_iter()
                    .collect(),
                physical: a.held(k).then_some(0),
                natural: Some(a.rot_bp),
            }
        };
        let mut rows = Vec::new();
        for r in &self.rows {
            for (k, l) in r.fixed.loads.iter().enumerate() {
                rows.push(SpatialRow {
                    via: r.via.clone(),
                    p_b: r.p_b,
                    loads: l.loads.clone(),
                    fixed: answer(&r.fixed, k),
                    wrap: r.wrap.as_ref().map(|w| answer(w, k)),
                    sim: r.sim.as_ref().map(|s| s[k].clone()),
                    interference: None,
                });
            }
        }
        rows
    }
}
