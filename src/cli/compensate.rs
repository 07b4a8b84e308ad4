//! `cableloop compensate`: the motor commands for a desired end-effector orientation, computed
//! three ways (two in space) and each held in the simulation; planar or spatial scenes.

use super::args::{ContactArgs, OutArgs, SceneArgs};
use super::progress::Progress;
use super::{note, wrote};
use cableloop::job::compensate::Named;
use cableloop::scene::AnyScene;
use cableloop::study::Compensated;
use cableloop::{Error, job, study};
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub struct CompensateArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[command(flatten)]
    out: OutArgs,
    #[command(flatten)]
    contact: ContactArgs,
}

impl CompensateArgs {
    pub fn run(&self) -> Result<ExitCode, Error> {
        match AnyScene::load(&self.scene.scene)? {
            AnyScene::Planar(s) => {
                let scene = self.scene.checked(*s)?;
                let contact = self.contact.model(&scene.simulation);
                self.compensate(&scene, contact)
            }
            AnyScene::Spatial(s) => {
                self.scene.spatial_checked(&s)?;
                let contact = self.contact.model(&s.simulation);
                self.compensate(&*s, contact)
            }
        }
    }

    /// The study on a scene of either dimension, its files and its table.
    fn compensate<const D: usize, S: Compensated<D> + Named>(
        &self,
        scene: &S,
        contact: cableloop::model::ContactModel,
    ) -> Result<ExitCode, Error> {
        let progress = Progress::new(study::compensation_rows(scene), "compensation");
        let outcome = job::run_compensate(scene, contact, &|| progress.inc())?;
        progress.finish();
        let dir = self.out.make(&self.scene.scene)?;
        let written = outcome.write(&dir, scene)?;
        println!("{}", outcome.table);
        for n in &outcome.notes {
            note(n);
        }
        wrote(format!(
            "{} ({} rows) and {}",
            dir.join("compensation.csv").display(),
            outcome.compensation.rows.len(),
            dir.join(&written.files[1]).display()
        ));
        Ok(ExitCode::SUCCESS)
    }
}
