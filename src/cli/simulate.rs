//! `cableloop simulate`: the dynamic mode, P along the path while the end-effector turns.

use super::args::{
    ContactArgs, OutArgs, RecordArgs, SceneArgs, parse_coords, parse_duration, parse_loads,
    planar_loads, spatial_loads,
};
use super::progress::Progress;
use super::{note, wrote};
use cableloop::model::Loads;
use cableloop::scene::values::{Finite, Positive};
use cableloop::scene::{AnyScene, Scene, SpatialScene};
use cableloop::solvers::modes::Modes;
use cableloop::study::Simulated;
use cableloop::study::modes::{ModesError, Release, RingOf, ring_down, written};
use cableloop::{Error, job, record, report};
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[command(flatten)]
    out: OutArgs,
    /// Duration of the run [s] [default: the scene's dynamic.duration].
    #[arg(long, value_name = "S", value_parser = parse_duration)]
    duration: Option<f64>,
    #[command(flatten)]
    contact: ContactArgs,
    #[command(flatten)]
    record: RecordArgs,
    /// Instead of the dynamic run: settle one pose, release it displaced along mode K (1 = the
    /// lowest frequency) and let it ring down with the cables' and the gear's damping; writes
    /// DIR/ringdown.csv and DIR/ringdown.rrd.
    #[arg(long, value_name = "K")]
    release_from: Option<usize>,
    /// The pose to release, X,Y (X,Y,Z on a spatial scene) in frame b [m] [default: the path's
    /// first via point].
    #[arg(long = "at", value_name = "X,Y[,Z]", value_parser = parse_coords, allow_hyphen_values = true, requires = "release_from")]
    at: Option<::std::vec::Vec<f64>>,
    /// The load of the run, or while released [N] (D1,D2,… one per loop on a spatial robot
    /// with several) [default: the scene's dynamic.delta_t].
    #[arg(long = "delta-t", value_name = "D", allow_hyphen_values = true, value_parser = parse_loads)]
    delta_t: Option<Loads>,
    /// Displacement along the mode: its largest component [m or rad].
    #[arg(
        long,
        value_name = "A",
        default_value_t = 1e-3,
        requires = "release_from"
    )]
    amplitude: f64,
}

impl SimulateArgs {
    pub fn run(&self) -> Result<ExitCode, Error> {
        match AnyScene::load(&self.scene.scene)? {
            AnyScene::Planar(s) => {
                let mut scene = self.scene.checked(*s)?;
                let rec = self.record.recording()?;
                if let Some(k) = self.release_from {
                    return self.release_planar(k, scene, &rec);
                }
                if let Some(l) = &self.delta_t {
                    let d = planar_loads(std::slice::from_ref(l))?[0];
                    scene.dynamic.delta_t = Finite::new(d).map_err(|b| Error::Arguments(b.0))?;
                }
                let loads = Loads::every(scene.dynamic.delta_t.get());
                self.dynamic(scene, &loads, &rec)
            }
            AnyScene::Spatial(s) => {
                self.scene.spatial_checked(&s)?;
                let rec = self.record.recording()?;
                if let Some(k) = self.release_from {
                    return self.release_spatial(k, *s, &rec);
                }
                let loads = self.spatial_loads(&s)?;
                self.dynamic(*s, &loads, &rec)
            }
        }
    }

    /// The dynamic run (dynamic.csv and dynamic.rrd) of a scene of either dimension under the
    /// loops' `loads`.
    fn dynamic<S: job::dynamic::Published<N>, const N: usize>(
        &self,
        mut scene: S,
        loads: &Loads,
        rec: &record::Recording,
    ) -> Result<ExitCode, Error> {
        if let Some(d) = self.duration {
            scene.dynamic_mut().duration = Positive::new(d).map_err(|b| Error::Arguments(b.0))?;
        }
        let contact = self.contact.model(scene.simulation());
        let progress = Progress::new(scene.dynamic_units(), "dynamic run");
        let outcome = job::run_dynamic(&scene, contact, loads, &|| progress.inc())?;
        progress.finish();
        let dir = self.out.make(&self.scene.scene)?;
        let written = outcome.write(&dir, &scene, rec)?;
        outcome.notes.iter().chain(&written.notes).for_each(note);
        if written.files.iter().any(|f| f == "dynamic.rrd") {
            wrote(dir.join("dynamic.rrd").display());
        }
        let rows = outcome.study.samples.len();
        wrote(format!(
            "{} ({rows} rows)",
            dir.join("dynamic.csv").display()
        ));
        Ok(ExitCode::SUCCESS)
    }
}

impl SimulateArgs {
    /// The release of mode `k` (1-based) of frequency ω: 40 kept instants per period, the
    /// time step resolving the mode; with the number of instants to be kept.
    fn release_settings(
        &self,
        k: usize,
        modes: Option<&Modes>,
        scene_dt: f64,
        (at, delta_t): (String, String),
    ) -> Result<(Release, usize), Error> {
        if !(self.amplitude.is_finite() && self.amplitude > 0.0) {
            return Err(Error::Arguments(format!(
                "--amplitude: must be a number > 0, got {}",
                self.amplitude
            )));
        }
        let modes = modes.ok_or(ModesError::NoEquilibrium { at, delta_t })?;
        let count = modes.omega.len();
        let no_such = ModesError::NoSuchMode { asked: k, count };
        let mode = k.checked_sub(1).ok_or(no_such.clone())?;
        let omega = *modes.omega.get(mode).ok_or(no_such)?;
        let dt = scene_dt.min(0.15 / omega);
        let period = std::f64::consts::TAU / omega;
        let release = Release {
            mode,
            amplitude: self.amplitude,
            duration: self.duration,
            damping: true,
            timestep: Some(dt),
            every: ((period / 40.0 / dt).round() as usize).max(1),
        };
        let kept = (self.duration.unwrap_or(20.0 * period) / (dt * release.every as f64)) as usize;
        Ok((release, kept))
    }

    /// `--release-from K` on a planar scene.
    fn release_planar(
        &self,
        k: usize,
        scene: Scene,
        rec: &record::Recording,
    ) -> Result<ExitCode, Error> {
        let p_b = match self.at.as_deref() {
            None => scene.path.via_b[0],
            Some(&[x, y]) => nalgebra::Vector2::new(x, y),
            Some(p) => return Err(super::args::wrong_at(p.len(), 2)),
        };
        let loads = match &self.delta_t {
            Some(l) => Loads::every(planar_loads(std::slice::from_ref(l))?[0]),
            None => Loads::every(scene.dynamic.delta_t.get()),
        };
        self.release(
            k,
            &scene,
            &p_b,
            &loads,
            rec,
            |ring| report::ringdown_csv(&scene.robot, ring),
            |to, ring, title| record::write_ringdown_recording(to, &scene, ring, title),
        )
    }

    /// `--delta-t` checked against the spatial robot's loops, or `dynamic.delta_t` on every
    /// loop.
    fn spatial_loads(&self, scene: &SpatialScene) -> Result<Loads, Error> {
        Ok(match &self.delta_t {
            Some(l) => spatial_loads(vec![l.clone()], scene.robot.loops.len())?.remove(0),
            None => Loads::every(scene.dynamic.delta_t.get()),
        })
    }

    /// `--release-from K` on a spatial scene.
    fn release_spatial(
        &self,
        k: usize,
        scene: SpatialScene,
        rec: &record::Recording,
    ) -> Result<ExitCode, Error> {
        let p_b = match self.at.as_deref() {
            None => scene.via_b[0],
            Some(&[x, y, z]) => nalgebra::Vector3::new(x, y, z),
            Some(p) => return Err(super::args::wrong_at(p.len(), 3)),
        };
        let loads = self.spatial_loads(&scene)?;
        self.release(
            k,
            &scene,
            &p_b,
            &loads,
            rec,
            |ring| report::spatial_ringdown_csv(&scene.robot, ring),
            |to, ring, title| record::write_spatial_ringdown_recording(to, &scene, ring, title),
        )
    }

    /// The release of mode `k` at (`p_b`, `loads`) on a scene of either dimension, ringdown.csv
    /// by `csv` and ringdown.rrd by `recording`.
    #[allow(clippy::too_many_arguments)]
    fn release<S: Simulated<N>, const N: usize>(
        &self,
        k: usize,
        scene: &S,
        p_b: &nalgebra::SVector<f64, N>,
        loads: &Loads,
        rec: &record::Recording,
        csv: impl FnOnce(&RingOf<S, N>) -> Result<Vec<u8>, report::ReportError>,
        recording: impl FnOnce(&record::Target, &RingOf<S, N>, &str) -> Result<(), record::RecordError>,
    ) -> Result<ExitCode, Error> {
        let contact = self.contact.model(scene.simulation());
        let probe = scene.modes(contact, p_b, loads)?;
        let at = written(p_b);
        let (release, kept) = self.release_settings(
            k,
            probe.modes.as_ref(),
            scene.simulation().timestep.get(),
            (at.clone(), loads.to_string()),
        )?;
        let progress = Progress::new(kept + 1, "ring-down");
        let ring = ring_down(scene, probe, p_b, loads, &release, &|| progress.inc())?;
        progress.finish();
        let title = ring_title(k, &ring, &at, loads, contact)?;
        let csv = csv(&ring)?;
        self.publish(
            &csv,
            rec,
            &title,
            ring.measured_hz(),
            ring.samples.len(),
            |to| recording(to, &ring, &title),
        )
    }

    /// Writes ringdown.csv and (when asked) ringdown.rrd and tells the user.
    fn publish(
        &self,
        csv: &[u8],
        rec: &record::Recording,
        title: &str,
        measured: Option<f64>,
        rows: usize,
        recording: impl FnOnce(&record::Target) -> Result<(), record::RecordError>,
    ) -> Result<ExitCode, Error> {
        let dir = self.out.make(&self.scene.scene)?;
        let path = report::write_file(&dir, "ringdown.csv", csv)?;
        if rec.any() {
            let to = rec.target(&dir, "ringdown.rrd");
            let mut w = job::Written::default();
            w.recording(recording(&to), &to)?;
            w.notes.iter().for_each(note);
            if !w.files.is_empty() {
                wrote(dir.join("ringdown.rrd").display());
            }
        }
        let measured = measured.map_or("–".into(), |f| format!("{f:.3} Hz"));
        note(format!(
            "{title}; the simulation rings at {measured} (with damping)"
        ));
        wrote(format!("{} ({rows} rows)", path.display()));
        Ok(ExitCode::SUCCESS)
    }
}

/// The ring-down's heading: the mode, its linearised frequency and damping, the pose.
fn ring_title<P, C, V>(
    k: usize,
    ring: &cableloop::study::modes::RingDown<P, C, V>,
    at: &str,
    delta_t: &dyn std::fmt::Display,
    contact: cableloop::model::ContactModel,
) -> Result<String, Error> {
    let modes = ring
        .answer
        .modes
        .as_ref()
        .ok_or(ModesError::NoSuchMode { asked: k, count: 0 })?;
    Ok(format!(
        "mode {k}: {:.3} Hz linearised (ζ = {:.3}), P = {at}, δt = {delta_t} N, {contact}",
        modes.frequencies_hz()[ring.mode],
        modes.damping_ratio[ring.mode],
    ))
}
