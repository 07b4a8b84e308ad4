//! `cableloop run`: the scene's whole study along its path, analytic and simulated.

use super::args::{ContactArgs, OutArgs, RecordArgs, SceneArgs};
use super::progress::Progress;
use super::report_written;
use cableloop::scene::{AnyScene, Scene, SpatialScene};
use cableloop::{Error, job, study};
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub struct RunArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[command(flatten)]
    out: OutArgs,
    /// Skip the simulation (analytic columns only).
    #[arg(long)]
    no_sim: bool,
    #[command(flatten)]
    contact: ContactArgs,
    #[command(flatten)]
    record: RecordArgs,
}

impl RunArgs {
    pub fn run(&self) -> Result<ExitCode, Error> {
        let scene = match AnyScene::load(&self.scene.scene)? {
            AnyScene::Planar(s) if s.robot.class().fixes_pose() => {
                return self.run_held(&SpatialScene::lift(&s), Some(&s));
            }
            AnyScene::Planar(s) => self.scene.checked(*s)?,
            AnyScene::Spatial(s) if s.robot.class().fixes_pose() => return self.run_held(&s, None),
            AnyScene::Spatial(s) => {
                self.scene.spatial_checked(&s)?;
                return self.run_spatial(&s);
            }
        };
        let rec = self.record.recording()?;
        let sim = (!self.no_sim).then(|| self.contact.model(&scene.simulation));
        // Only the simulation reports progress.
        let poses = study::sim_study_poses(&scene, scene.path.sample().len());
        let progress = Progress::new(poses, "simulation");
        let source = self.scene.scene.display().to_string();
        let outcome = job::run_path(&scene, &source, sim, &|| progress.inc())?;
        progress.finish();
        let dir = self.out.make(&self.scene.scene)?;
        let written = outcome.write(&dir, &scene, &rec)?;
        report_written(&dir, &outcome.notes, &written);
        Ok(ExitCode::SUCCESS)
    }
}

impl RunArgs {
    /// `run` on a spatial scene: the statics and the rapier3d simulation at every via point
    /// and δt.
    fn run_spatial(&self, scene: &SpatialScene) -> Result<ExitCode, Error> {
        let rec = self.record.recording()?;
        let contact = self.contact.model(&scene.simulation);
        let sim = (!self.no_sim).then_some(contact);
        let poses = if sim.is_some() {
            scene.via_b.len() * scene.study.delta_t.len()
        } else {
            0
        };
        let progress = Progress::new(poses, "simulation");
        let outcome = job::spatial::run_spatial(scene, sim, &|| progress.inc())?;
        progress.finish();
        let dir = self.out.make(&self.scene.scene)?;
        let written = outcome.write(&dir, scene, &rec)?;
        report_written(&dir, &outcome.notes, &written);
        Ok(ExitCode::SUCCESS)
    }

    /// `run` on a determined or redundant spatial robot: at every via point (the MP level)
    /// the winches set from the scene's distribution at δt = 0, the rest under each study δt
    /// (both contact models), and the simulation holding the same winches. A planar robot
    /// runs as its lift into z = 0 (`scene`; `planar` the scene read), simulated in rapier2d.
    fn run_held(&self, scene: &SpatialScene, planar: Option<&Scene>) -> Result<ExitCode, Error> {
        let rec = self.record.recording()?;
        let sim = (!self.no_sim).then(|| self.contact.model(&scene.simulation));
        let poses = if sim.is_some() {
            scene.via_b.len() * scene.study.delta_t.len()
        } else {
            0
        };
        let progress = Progress::new(poses, "simulation");
        let outcome = job::held::run_held(scene, planar, sim, &|| progress.inc())?;
        progress.finish();
        let dir = self.out.make(&self.scene.scene)?;
        let written = outcome.write(&dir, scene, &rec)?;
        report_written(&dir, &outcome.notes, &written);
        Ok(ExitCode::SUCCESS)
    }
}
