//! `cableloop optimize`: the free design parameters of `[optimize]` chosen for the smallest
//! worst parasitic inclination, re-checked in the simulation.

use super::args::{ContactArgs, OutArgs, SceneArgs};
use super::note;
use super::progress::Progress;
use cableloop::study::optimize;
use cableloop::{Error, job};
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub struct OptimizeArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[command(flatten)]
    out: OutArgs,
    /// Skip the simulation's re-check of the design.
    #[arg(long)]
    no_sim: bool,
    #[command(flatten)]
    contact: ContactArgs,
}

impl OptimizeArgs {
    pub fn run(&self) -> Result<ExitCode, Error> {
        let (text, raw, scene) = self.scene.read()?;
        let source = self.scene.scene.display().to_string();
        let evaluations = scene.optimize.as_ref().map_or(0, optimize::evaluations);
        let progress = Progress::new(evaluations, "optimising");
        let contact = self.contact.model(&scene.simulation);
        let outcome =
            job::run_optimize(&text, &raw, &scene, &source, contact, !self.no_sim, &|| {
                progress.inc()
            })?;
        progress.finish();
        let dir = self.out.make(&self.scene.scene)?;
        let written = outcome.write(&dir, &scene)?;
        println!("{}", outcome.table);
        for n in &outcome.notes {
            note(n);
        }
        note(format!(
            "{} evaluations; wrote {}, {}",
            outcome.result.trace.len(),
            dir.join("optimized.toml").display(),
            written.files[1..].join(", ")
        ));
        Ok(ExitCode::SUCCESS)
    }
}
