//! `cableloop run`: the scene's whole study along its path, analytic and simulated.

use super::args::{ContactArgs, OutArgs, RecordArgs, SceneArgs};
use super::progress::Progress;
use super::{note, recorded};
use cableloop::model::ContactModel;
use cableloop::sim::SimError;
use cableloop::study::{self, Models};
use cableloop::{Error, record, report};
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
        let scene = self.scene.load()?;
        let study = study::run_path_study(&scene, Models::PAPER)?;
        let drum = study::run_path_study(&scene, Models::approach1(ContactModel::Wrap))?;
        let sim = if !self.no_sim && scene.mechanism.is_none() {
            note(format!(
                "note: {}; the simulation columns stay out",
                SimError::NoMechanism
            ));
            None
        } else if !self.no_sim {
            let poses = study::sim_study_poses(&scene, study.samples.len());
            let progress = Progress::new(poses, "simulation");
            let contact = self.contact.model(&scene);
            let sim = study::run_sim_study(&scene, &study.samples, contact, &|| progress.inc())?;
            progress.finish();
            Some(sim)
        } else {
            None
        };
        let interference = scene
            .interference_checker()
            .map(|k| study::path_interference(&k, &study, sim.as_ref()));
        let csv = report::results_csv(
            &scene.robot,
            &study,
            &drum,
            sim.as_ref(),
            interference.as_ref(),
        )?;
        if let Some(i) = &interference {
            for w in report::path_interference_warnings(i, &study) {
                note(w);
            }
        }
        let source = self.scene.scene.display().to_string();
        let summary = report::summary(&source, &scene, &study, &drum, sim.as_ref());
        let json = report::summary_json(&summary)?;
        let md = report::summary_markdown(&summary);
        let dir = self.out.make(&self.scene.scene)?;
        let mut written: Vec<String> = Vec::new();
        for (name, bytes) in [
            ("results.csv", csv.as_slice()),
            ("summary.json", json.as_slice()),
            ("summary.md", md.as_bytes()),
        ] {
            report::write_file(&dir, name, bytes)?;
            written.push(name.into());
        }
        let figures = report::write_figures(&dir, &scene, &study, &drum, sim.as_ref())?;
        written.extend(
            figures
                .iter()
                .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned())),
        );
        if !self.record.no_rrd {
            let path = dir.join("recording.rrd");
            let result = record::write_run_recording(&path, &scene, &study, &drum, sim.as_ref());
            if recorded(result, "recording.rrd")? {
                written.push("recording.rrd".into());
            }
        }
        let slack: usize = summary.path.iter().map(|r| r.slack_samples).sum();
        if slack > 0 {
            note(format!(
                "{slack} path sample(s) have no taut, stable equilibrium (see results.csv `slack`)"
            ));
        }
        if let Some(s) = summary.simulation.as_ref() {
            let off: usize = summary
                .path
                .iter()
                .filter_map(|r| r.sim.as_ref())
                .map(|r| r.slack_samples + r.unsettled_samples)
                .sum();
            note(format!(
                "simulation ({}): {} poses, {} steps in {:.1} s ({:.0} steps/s){}",
                s.contact,
                s.poses,
                s.steps,
                s.wall_s,
                s.steps_per_s,
                if off > 0 {
                    format!("; {off} sample(s) slack or unsettled (see results.csv `sim_slack`)")
                } else {
                    String::new()
                }
            ));
        }
        super::wrote(format!("{}/{{{}}}", dir.display(), written.join(",")));
        Ok(ExitCode::SUCCESS)
    }
}
