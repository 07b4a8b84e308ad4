//! `cableloop simulate`: the dynamic mode, P along the path while the end-effector turns.

use super::args::{ContactArgs, OutArgs, RecordArgs, SceneArgs, parse_duration};
use super::progress::Progress;
use super::{note, recorded, wrote};
use cableloop::scene::values::Positive;
use cableloop::{Error, record, report, study};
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
}

impl SimulateArgs {
    pub fn run(&self) -> Result<ExitCode, Error> {
        let mut scene = self.scene.load()?;
        if let Some(d) = self.duration {
            scene.dynamic.duration = Positive::new(d).map_err(|b| Error::Arguments(b.0))?;
        }
        let timestep = scene.simulation.timestep.get();
        let units = cableloop::sim::dynamic::progress_units(&scene.dynamic, timestep);
        let progress = Progress::new(units, "dynamic run");
        let dynamic =
            study::run_dynamic_study(&scene, self.contact.model(&scene), &|| progress.inc())?;
        progress.finish();
        let samples = &dynamic.samples;
        let interference = scene
            .interference_checker()
            .map(|k| study::dynamic_interference(&k, samples));
        let csv = report::dynamic_csv(&scene.robot, &dynamic, interference.as_deref())?;
        if let Some(w) = interference
            .as_ref()
            .and_then(|rows| report::dynamic_interference_warning(rows, samples))
        {
            note(w);
        }
        let dir = self.out.make(&self.scene.scene)?;
        let path = report::write_file(&dir, "dynamic.csv", &csv)?;
        if !self.record.no_rrd {
            let rrd = dir.join("dynamic.rrd");
            let result = record::write_dynamic_recording(&rrd, &scene, &dynamic);
            if recorded(result, "dynamic.rrd")? {
                wrote(rrd.display());
            }
        }
        let slack_rows = samples
            .iter()
            .filter(|s| s.row.tensions.iter().any(|t| *t <= 0.0))
            .count();
        if slack_rows > 0 {
            note(format!(
                "{slack_rows} row(s) of dynamic.csv have a slack cable (column `slack`)"
            ));
        }
        wrote(format!("{} ({} rows)", path.display(), samples.len()));
        Ok(ExitCode::SUCCESS)
    }
}
