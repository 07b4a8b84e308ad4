//! `cableloop map`: θn, θp, stability, equilibria, Approach 2's error, the loop capacity and
//! the interference over a grid of positions of P.

use super::args::{
    ContactArgs, GridArg, OutArgs, RecordArgs, RegionArg, SceneArgs, parse_grid_arg, parse_loads,
    parse_region_arg, planar_loads, spatial_loads,
};
use super::progress::Progress;
use super::{note, wrote};
use cableloop::model::Loads;
use cableloop::scene::DeltaTs;
use cableloop::scene::{AnyScene, SpatialScene};
use cableloop::study::MapSpec;
use cableloop::study::spatial::SpatialMapSpec;
use cableloop::{Error, job};
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub struct MapArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[command(flatten)]
    out: OutArgs,
    /// X0,X1,Y0,Y1 in frame b [m] (X0,X1,Y0,Y1,Z0,Z1 on a spatial scene; write
    /// --region=-1.5,… for a negative X0).
    #[arg(long, value_name = "X0,X1,Y0,Y1[,Z0,Z1]", allow_hyphen_values = true, value_parser = parse_region_arg)]
    region: Option<RegionArg>,
    /// NX,NY grid points (NX,NY,NZ on a spatial scene).
    #[arg(long, value_name = "NX,NY[,NZ]", value_parser = parse_grid_arg)]
    grid: Option<GridArg>,
    /// Loop tension difference [N] (D1,D2,… one per loop on a spatial robot with several);
    /// repeat for more [default: the scene's map.delta_t, on a spatial scene its study's].
    #[arg(long = "delta-t", value_name = "D", allow_hyphen_values = true, value_parser = parse_loads)]
    delta_t: Vec<Loads>,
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
        let scene = match AnyScene::load(&self.scene.scene)? {
            AnyScene::Planar(s) if s.robot.class().fixes_pose() => {
                return self.run_planar_held(&s);
            }
            AnyScene::Planar(s) => self.scene.checked(*s)?,
            AnyScene::Spatial(s) => {
                if !s.robot.class().fixes_pose() {
                    self.scene.spatial_checked(&s)?;
                }
                return self.run_spatial(&s);
            }
        };
        let rec = self.record.recording()?;
        let region = match self.region {
            None => None,
            Some(RegionArg::Planar(r)) => Some(r),
            Some(RegionArg::Box(_)) => {
                return Err(Error::Arguments(
                    "map: --region takes X0,X1,Y0,Y1 on a planar scene".into(),
                ));
            }
        };
        let grid = match self.grid {
            None => None,
            Some(GridArg::Planar(g)) => Some(g),
            Some(GridArg::Spatial(_)) => {
                return Err(Error::Arguments(
                    "map: --grid takes NX,NY on a planar scene".into(),
                ));
            }
        };
        let delta_t = match self.delta_t.is_empty() {
            true => scene.map_delta_t().clone(),
            false => {
                DeltaTs::new(planar_loads(&self.delta_t)?).map_err(|b| Error::Arguments(b.0))?
            }
        };
        let spec = MapSpec {
            region: region.unwrap_or_else(|| scene.map_region()).bounds(),
            grid: grid.unwrap_or(scene.map.grid).size(),
            delta_t: delta_t.values(),
            approach1: !self.approach2_only,
            contact: self.contact.model(&scene.simulation),
            mechanism: scene.mechanism,
        };
        // A robot the map refuses leaves no output directory behind.
        job::map::check(&scene, &spec)?;
        let dir = self.out.make(&self.scene.scene)?;
        let progress = Progress::new(spec.grid[1], "map");
        let (outcome, written) = job::run_map_into(&dir, &scene, spec, &rec, &|| progress.inc())?;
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

impl MapArgs {
    /// `map` on a determined or redundant planar robot: its lift into z = 0
    /// ([`SpatialScene::lift`]) mapped as a held spatial robot over the plane's region (the
    /// scene's `[map]` region, grid and δt by default), the MP level.
    fn run_planar_held(&self, scene: &cableloop::scene::Scene) -> Result<ExitCode, Error> {
        if self.approach2_only {
            return Err(Error::Arguments(
                "map: --approach2-only: Approach 2 takes under-constrained robots; this one's \
                 winches fix its pose"
                    .into(),
            ));
        }
        let region = match self.region {
            None => None,
            Some(RegionArg::Planar(r)) => Some(r),
            Some(RegionArg::Box(_)) => {
                return Err(Error::Arguments(
                    "map: --region takes X0,X1,Y0,Y1 on a planar scene".into(),
                ));
            }
        };
        let grid = match self.grid {
            None => None,
            Some(GridArg::Planar(g)) => Some(g),
            Some(GridArg::Spatial(_)) => {
                return Err(Error::Arguments(
                    "map: --grid takes NX,NY on a planar scene".into(),
                ));
            }
        };
        let delta_t = match self.delta_t.is_empty() {
            true => None,
            false => Some(planar_loads(&self.delta_t)?),
        };
        let contact = self.contact.model(&scene.simulation);
        let spec = SpatialMapSpec::in_plane(scene, region, grid, delta_t, contact);
        self.write_spatial(&SpatialScene::lift(scene), spec)
    }

    /// `map` on a spatial scene: the statics' physical equilibrium over a box (or a plane) of
    /// positions of P; on a determined or redundant robot the wrench-feasible layer, each
    /// loop's capacity and the held MP's tilt, the MP level. Default region: the via points' bounding box grown by 0.2 m in x and y
    /// at their mean height; default grid 21,21,1.
    fn run_spatial(&self, scene: &SpatialScene) -> Result<ExitCode, Error> {
        if self.approach2_only {
            return Err(Error::Arguments(
                "map: --approach2-only: Approach 2 is planar; a spatial scene has no ICR map"
                    .into(),
            ));
        }
        let region = match self.region {
            Some(RegionArg::Box(b)) => b,
            Some(RegionArg::Planar(_)) => {
                return Err(Error::Arguments(
                    "map: --region takes X0,X1,Y0,Y1,Z0,Z1 on a spatial scene".into(),
                ));
            }
            None => SpatialMapSpec::default_region(scene),
        };
        let grid = match self.grid {
            Some(GridArg::Spatial(g)) => g,
            Some(GridArg::Planar(_)) => {
                return Err(Error::Arguments(
                    "map: --grid takes NX,NY,NZ on a spatial scene".into(),
                ));
            }
            None => SpatialMapSpec::DEFAULT_GRID,
        };
        let delta_t = if self.delta_t.is_empty() {
            scene.study.delta_t.loads().to_vec()
        } else {
            spatial_loads(self.delta_t.clone(), scene.robot.loops.len())?
        };
        let spec = SpatialMapSpec {
            region,
            grid,
            delta_t,
            contact: self.contact.model(&scene.simulation),
        };
        self.write_spatial(scene, spec)
    }

    /// Maps `spec` over a spatial scene (held or not) into the output directory.
    fn write_spatial(&self, scene: &SpatialScene, spec: SpatialMapSpec) -> Result<ExitCode, Error> {
        let rec = self.record.recording()?;
        let grid = spec.grid;
        let dir = self.out.make(&self.scene.scene)?;
        let progress = Progress::new(grid[1] * grid[2], "map");
        let (written, rows) = if scene.robot.class().fixes_pose() {
            let outcome = job::held::map_held(scene, spec, &|| progress.inc())?;
            progress.finish();
            (outcome.write(&dir, scene, &rec)?, outcome.cells.len())
        } else {
            let outcome = job::spatial::run_spatial_map(scene, spec, &|| progress.inc())?;
            progress.finish();
            (outcome.write(&dir, scene, &rec)?, outcome.cells.len())
        };
        for n in &written.notes {
            note(n);
        }
        let figures = written.files.iter().filter(|f| f.ends_with(".png")).count();
        wrote(format!(
            "{} ({rows} rows), {figures} figure(s){}",
            dir.join("map.csv").display(),
            if written.files.iter().any(|f| f == "map.rrd") {
                ", map.rrd"
            } else {
                ""
            }
        ));
        Ok(ExitCode::SUCCESS)
    }
}
