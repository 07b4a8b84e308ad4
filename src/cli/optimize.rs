//! `cableloop optimize`: the free design parameters of `[optimize]` chosen for the smallest
//! worst parasitic inclination, re-checked in the simulation.

use super::args::{ContactArgs, OutArgs, SceneArgs};
use super::note;
use super::progress::Progress;
use cableloop::scene::SceneError;
use cableloop::study::optimize::{self, check_read_back, run_optimize, sim_check};
use cableloop::{Error, report};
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
        let Some(opt) = scene.optimize.clone() else {
            return Err(SceneError {
                file: source,
                field: "optimize".into(),
                problem: "the scene has no [optimize] section (see the README's schema)".into(),
            }
            .into());
        };
        let progress = Progress::new(optimize::evaluations(&opt), "optimising");
        let contact = self.contact.model(&scene);
        let result = run_optimize(&raw, &scene, contact, &|| progress.inc())?;
        progress.finish();
        let checks = if !self.no_sim && scene.mechanism.is_some() {
            let before = sim_check(&result.before_scene, contact, opt.delta_t)?;
            let after = sim_check(&result.after_scene, contact, opt.delta_t)?;
            Some((before, after))
        } else {
            if !self.no_sim {
                note("note: the scene has no [mechanism]; no simulation re-check");
            }
            None
        };
        let sim = checks.as_ref().map(|(b, a)| (b, a));
        let toml = report::optimized_toml(&text, &source, &raw, &result)?;
        // The file must be a scene `cableloop run` accepts, with the design found.
        check_read_back(&toml, &result.after_scene)?;
        let dir = self.out.make(&self.scene.scene)?;
        let csv = report::optimize_csv(&opt, &result, sim)?;
        let trace = report::optimize_trace_csv(&result)?;
        for (name, bytes) in [
            ("optimized.toml", toml.as_bytes()),
            ("optimize.csv", &csv[..]),
            ("optimize_trace.csv", &trace[..]),
        ] {
            report::write_file(&dir, name, bytes)?;
        }
        let via = scene.path.via_labels();
        let figs = report::write_optimize_figures(&dir, &opt, &result, &via)?;
        println!("{}", report::optimize_table(&opt, &result, sim));
        note(format!(
            "{} evaluations; wrote {}, optimize.csv, optimize_trace.csv, {}",
            result.trace.len(),
            dir.join("optimized.toml").display(),
            figs.iter()
                .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        Ok(ExitCode::SUCCESS)
    }
}
