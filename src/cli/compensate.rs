//! `cableloop compensate`: the motor commands for a desired end-effector orientation, computed
//! three ways and each held in the simulation.

use super::args::{ContactArgs, OutArgs, SceneArgs};
use super::progress::Progress;
use super::{note, wrote};
use cableloop::sim::SimError;
use cableloop::study::Status;
use cableloop::{Error, report, study};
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
        if scene.mechanism.is_none() {
            return Err(SimError::NoMechanism.into());
        }
        let progress = Progress::new(study::compensation_rows(&scene), "compensation");
        let comp = study::run_compensation(&scene, self.contact.model(&scene), &|| progress.inc())?;
        progress.finish();
        let names: Vec<String> = scene.robot.cables.iter().map(|c| c.name.clone()).collect();
        let csv = report::compensation_csv(&comp, &names)?;
        let dir = self.out.make(&self.scene.scene)?;
        let path = report::write_file(&dir, "compensation.csv", &csv)?;
        let via = scene.path.via_labels();
        let fig = report::write_compensation_figure(&dir, &comp, &via)?;
        println!("{}", report::compensation_table(&comp));
        let failed = comp
            .rows
            .iter()
            .filter(|r| r.status() != Status::Ok)
            .count();
        if failed > 0 {
            note(format!(
                "{failed} row(s) of compensation.csv are not `ok` (column `status`)"
            ));
        }
        wrote(format!(
            "{} ({} rows) and {}",
            path.display(),
            comp.rows.len(),
            fig.display()
        ));
        Ok(ExitCode::SUCCESS)
    }
}
