//! `cableloop optimize`: the free design parameters of `[optimize]` chosen for the smallest
//! worst parasitic inclination, re-checked in the simulation; planar or spatial scenes.

use super::args::{ContactArgs, OutArgs, SceneArgs};
use super::note;
use super::progress::Progress;
use cableloop::job::compensate::Named;
use cableloop::model::ContactModel;
use cableloop::scene::{self, SpatialScene};
use cableloop::study::optimize::{self, Designed};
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
        let (text, source) = scene::read_text(&self.scene.scene)?;
        if scene::dimension(&text, &source)? == 3 {
            let (raw, scene) = SpatialScene::read(&text, &source)?;
            self.scene.spatial_checked(&scene)?;
            let contact = self.contact.model(&scene.simulation);
            return self.optimize(&text, &raw, &scene, contact);
        }
        let (text, raw, scene) = self.scene.read()?;
        let contact = self.contact.model(&scene.simulation);
        self.optimize(&text, &raw, &scene, contact)
    }

    /// The optimisation of a scene of either dimension, its files and its table.
    fn optimize<S: Designed + Named>(
        &self,
        text: &str,
        raw: &S::File,
        scene: &S,
        contact: ContactModel,
    ) -> Result<ExitCode, Error> {
        let source = self.scene.scene.display().to_string();
        let evaluations = scene.optimize().map_or(0, optimize::evaluations);
        let progress = Progress::new(evaluations, "optimising");
        let outcome = job::run_optimize(text, raw, scene, &source, contact, !self.no_sim, &|| {
            progress.inc()
        })?;
        progress.finish();
        let dir = self.out.make(&self.scene.scene)?;
        let written = outcome.write(&dir, scene)?;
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
