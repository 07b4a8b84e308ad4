//! `cableloop compensate`: the motor commands for a desired end-effector orientation, computed
//! three ways and each held in the simulation.

use super::args::{ContactArgs, OutArgs, SceneArgs};
use super::progress::Progress;
use super::{note, wrote};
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
        let scene = self.scene.load()?;
        let progress = Progress::new(study::compensation_rows(&scene), "compensation");
        let outcome = job::run_compensate(&scene, self.contact.model(&scene.simulation), &|| {
            progress.inc()
        })?;
        progress.finish();
        let dir = self.out.make(&self.scene.scene)?;
        let written = outcome.write(&dir, &scene)?;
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
