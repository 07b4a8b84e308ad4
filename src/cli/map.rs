//! `cableloop map`: θn, θp, stability, equilibria, Approach 2's error, the loop capacity and
//! the interference over a grid of positions of P.

use super::args::{
    ContactArgs, OutArgs, RecordArgs, SceneArgs, parse_delta_t, parse_grid, parse_region,
};
use super::progress::Progress;
use super::{note, wrote};
use cableloop::scene::{DeltaTs, Grid, Region};
use cableloop::study::MapSpec;
use cableloop::{Error, job};
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub struct MapArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[command(flatten)]
    out: OutArgs,
    /// X0,X1,Y0,Y1 in frame b [m] (write --region=-1.5,… for a negative X0).
    #[arg(long, value_name = "X0,X1,Y0,Y1", allow_hyphen_values = true, value_parser = parse_region)]
    region: Option<Region>,
    /// NX,NY grid points.
    #[arg(long, value_name = "NX,NY", value_parser = parse_grid)]
    grid: Option<Grid>,
    /// Loop tension difference [N]; repeat for more [default: the scene's map.delta_t].
    #[arg(long = "delta-t", value_name = "D", allow_hyphen_values = true, value_parser = parse_delta_t)]
    delta_t: Vec<f64>,
    /// Approach 2 only (θn2, θp2): no equilibria, stability or capacity.
    #[arg(long)]
    approach2_only: bool,
    #[command(flatten)]
    contact: ContactArgs,
    #[command(flatten)]
    record: RecordArgs,
}

impl MapArgs {
    pub fn run(&self) -> Result<ExitCode, Error> {
        let scene = self.scene.load()?;
        let delta_t = match self.delta_t.is_empty() {
            true => scene.map_delta_t().clone(),
            false => DeltaTs::new(self.delta_t.clone()).map_err(|b| Error::Arguments(b.0))?,
        };
        let spec = MapSpec {
            region: self.region.unwrap_or_else(|| scene.map_region()).bounds(),
            grid: self.grid.unwrap_or(scene.map.grid).size(),
            delta_t: delta_t.to_vec(),
            approach1: !self.approach2_only,
            contact: self.contact.model(&scene),
            mechanism: scene.mechanism,
        };
        // A robot the map refuses leaves no output directory behind.
        job::map::check(&scene, &spec)?;
        let dir = self.out.make(&self.scene.scene)?;
        let progress = Progress::new(spec.grid[1], "map");
        let rrd = !self.record.no_rrd;
        let (outcome, written) = job::run_map_into(&dir, &scene, spec, rrd, &|| progress.inc())?;
        progress.finish();
        for n in &written.notes {
            note(n);
        }
        let figures = written.files.iter().filter(|f| f.ends_with(".png")).count();
        wrote(format!(
            "{} ({} rows), {} figure(s){}",
            dir.join("map.csv").display(),
            outcome.cells.len(),
            figures,
            if written.files.iter().any(|f| f == "map.rrd") {
                ", map.rrd"
            } else {
                ""
            }
        ));
        Ok(ExitCode::SUCCESS)
    }
}
