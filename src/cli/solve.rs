//! `cableloop solve`: given positions of P, one JSON object per point and δt on stdout.

use super::args::{
    ContactArgs, SceneArgs, parse_coords, parse_loads, parse_point, parse_rpy, planar_loads,
    spatial_loads,
};
use super::progress::Progress;
use cableloop::error::EXIT_SLACK;
use cableloop::model::{ContactModel, Loads};
use cableloop::report::{self, ReportError};
use cableloop::scene::{AnyScene, SpatialScene};
use cableloop::{Error, study};
use clap::Args;
use nalgebra::{SVector, Vector2, Vector3};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub struct SolveArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// A position X,Y of P in frame b [m] (X,Y,Z on a spatial scene); repeat for more (write
    /// --at=-1,0 for a negative X).
    #[arg(long = "at", value_name = "X,Y[,Z]", value_parser = parse_coords, allow_hyphen_values = true)]
    at: Vec<Vec<f64>>,
    /// A CSV file of `x,y` rows (`x,y,z` on a spatial scene; header optional), positions of P
    /// in frame b [m].
    #[arg(long, value_name = "FILE.csv")]
    points: Option<PathBuf>,
    /// Loop tension difference δt = t2 − t1 [N] (D1,D2,… one per loop on a spatial robot with
    /// several); repeat for more [default: the scene's study].
    #[arg(long = "delta-t", value_name = "D", allow_hyphen_values = true, value_parser = parse_loads)]
    delta_t: Vec<Loads>,
    /// The desired orientation of a determined or redundant robot's MP, roll, pitch, yaw about
    /// frame b's fixed x, y, z axes [deg] (its winches fix the pose; an under-constrained
    /// robot's orientation follows from P) [default: 0,0,0, the MP level].
    #[arg(long, value_name = "R,P,Y", value_parser = parse_rpy, allow_hyphen_values = true)]
    rpy: Option<[f64; 3]>,
    /// Also settle each pose in the simulation (adds "sim" to each line): rapier2d or
    /// rapier3d, on a determined or redundant robot holding the winch lengths set there.
    #[arg(long)]
    sim: bool,
    /// On a determined or redundant robot, also every equilibrium with the winches held
    /// (adds "equilibria" to each statics: a covering of starts, 64 orientations in space, 36
    /// turns in the plane); an under-constrained robot's lines list every equilibrium anyway.
    #[arg(long)]
    every_equilibrium: bool,
    #[command(flatten)]
    contact: ContactArgs,
}

impl SolveArgs {
    pub fn run(&self) -> Result<ExitCode, Error> {
        let scene = match AnyScene::load(&self.scene.scene)? {
            AnyScene::Planar(s) if s.robot.class().fixes_pose() => return self.run_planar_held(&s),
            AnyScene::Planar(s) => self.scene.checked(*s)?,
            AnyScene::Spatial(s) => return self.run_spatial(&s),
        };
        let all = self.planar_points()?;
        let deltas = if self.delta_t.is_empty() {
            scene.study.delta_t.values()
        } else {
            planar_loads(&self.delta_t)?
        };
        let sims = if self.sim {
            let progress = Progress::new(all.len() * deltas.len(), "simulation");
            let contact = self.contact.model(&scene.simulation);
            let s = study::settle_points(&scene, &all, &deltas, contact, &|| progress.inc())?;
            progress.finish();
            Some(s)
        } else {
            None
        };
        let check = scene.interference_checker();
        let n = deltas.len();
        let mut stdout = std::io::BufWriter::with_capacity(1 << 20, std::io::stdout());
        let mut all_ok = true;
        study::solve_points(
            &scene.robot,
            &all,
            &deltas,
            |k, answer| {
                let sims = sims.as_deref().map(|s| &s[k * n..(k + 1) * n]);
                report::point_lines(
                    &scene.robot,
                    &answer.paper,
                    &answer.drum,
                    sims,
                    check.as_ref(),
                )
            },
            |lines| -> Result<(), Error> {
                for (text, ok) in lines {
                    all_ok &= ok;
                    stdout
                        .write_all(text.as_bytes())
                        .map_err(|e| ReportError::new("stdout", e))?;
                }
                Ok(())
            },
        )?;
        stdout.flush().map_err(|e| ReportError::new("stdout", e))?;
        Ok(if all_ok {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(EXIT_SLACK)
        })
    }
}

impl SolveArgs {
    /// `solve` on a spatial scene: every equilibrium over SO(3) at each --at X,Y,Z and δt,
    /// under the fixed anchor points and (with loops) the drum model.
    fn run_spatial(&self, scene: &SpatialScene) -> Result<ExitCode, Error> {
        let mut all = Vec::with_capacity(self.at.len());
        for p in &self.at {
            let [x, y, z] = p[..] else {
                return Err(Error::Arguments(format!(
                    "solve: --at takes X,Y,Z on a spatial scene (dimension = 3), got {} numbers",
                    p.len()
                )));
            };
            all.push(Vector3::new(x, y, z));
        }
        if let Some(file) = &self.points {
            all.extend(read_points(file)?);
        }
        if all.is_empty() {
            return Err(Error::Arguments(
                "solve: give at least one --at X,Y,Z or --points FILE.csv".into(),
            ));
        }
        let robot = &scene.robot;
        let checker = scene.interference_checker();
        let deltas = if self.delta_t.is_empty() {
            scene.study.delta_t.loads().to_vec()
        } else {
            spatial_loads(self.delta_t.clone(), robot.loops.len())?
        };
        let contact = self.contact.model(&scene.simulation);
        let held = (scene.tensions.as_ref()).filter(|_| robot.class().fixes_pose());
        if held.is_none() {
            self.scene.spatial_checked(scene)?;
        }
        if held.is_none() && self.every_equilibrium {
            return Err(Error::Arguments(format!(
                "solve: --every-equilibrium is for a robot whose winches fix its pose; this one \
                 is {}: each line lists every equilibrium already",
                robot.class()
            )));
        }
        if held.is_none() && self.rpy.is_some() {
            return Err(Error::Arguments(format!(
                "solve: --rpy sets the desired orientation of a robot whose winches fix its pose; \
                 this one is {}: its orientation follows from P",
                robot.class()
            )));
        }
        if let Some(tensions) = held {
            let settler = self
                .sim
                .then(|| study::held::HeldSettler::new(scene, None, contact, &all[0]))
                .transpose()?;
            return self.run_held(scene, tensions, &all, &deltas, (settler, contact));
        }
        let mut settler = match (&scene.mechanism, self.sim) {
            (Some(m), true) => Some(cableloop::sim3d::Settler3::new(
                robot,
                m,
                contact,
                &scene.simulation,
                &all[0],
            )?),
            (None, true) => return Err(cableloop::sim::SimError::NoMechanism.into()),
            (_, false) => None,
        };
        let mut stdout = std::io::BufWriter::new(std::io::stdout());
        let mut all_ok = true;
        for p in &all {
            // A pose that does not settle (a slack cable, an unreachable P) is reported in its
            // line; any other failure of the simulation ends the command.
            let sims = match settler.as_mut() {
                Some(s) => {
                    let mut out = Vec::with_capacity(deltas.len());
                    for d in &deltas {
                        match s.settle_loaded(p, d) {
                            Err(e) if !e.is_unsettled() => {
                                return Err(e.into());
                            }
                            r => out.push(r),
                        }
                    }
                    Some(out)
                }
                None => None,
            };
            let fixed = study::spatial::solve_loaded(robot, ContactModel::Fixed, p, &deltas);
            let wrap = if robot.loops.is_empty() {
                Vec::new()
            } else {
                study::spatial::solve_loaded(robot, ContactModel::Wrap, p, &deltas)
            };
            let sims = sims.as_deref().map(|s| (s, contact));
            let lines =
                report::spatial_point_lines(robot, p, &fixed, &wrap, sims, checker.as_ref())?;
            for (text, ok) in lines {
                all_ok &= ok;
                stdout
                    .write_all(text.as_bytes())
                    .map_err(|e| ReportError::new("stdout", e))?;
            }
        }
        stdout.flush().map_err(|e| ReportError::new("stdout", e))?;
        Ok(if all_ok {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(EXIT_SLACK)
        })
    }
}

impl SolveArgs {
    /// The positions of P of a planar scene: each --at X,Y, then the rows of --points.
    fn planar_points(&self) -> Result<Vec<Vector2<f64>>, Error> {
        let mut all = Vec::with_capacity(self.at.len());
        for p in &self.at {
            let [x, y] = p[..] else {
                return Err(Error::Arguments(format!(
                    "solve: --at takes X,Y on a planar scene, got {} numbers",
                    p.len()
                )));
            };
            all.push(Vector2::new(x, y));
        }
        if let Some(file) = &self.points {
            all.extend(read_points(file)?);
        }
        if all.is_empty() {
            return Err(Error::Arguments(
                "solve: give at least one --at X,Y or --points FILE.csv".into(),
            ));
        }
        Ok(all)
    }

    /// `solve` on a determined or redundant planar robot: its lift into the plane z = 0
    /// ([`SpatialScene::lift`]) held as a spatial one, in the plane's coordinates; --sim in
    /// rapier2d. The desired orientation is the rotation about z (--rpy 0,0,θ).
    fn run_planar_held(&self, scene: &cableloop::scene::Scene) -> Result<ExitCode, Error> {
        let all: Vec<Vector3<f64>> = (self.planar_points()?.iter())
            .map(|p| Vector3::new(p.x, p.y, 0.0))
            .collect();
        if let Some([r, p, _]) = self.rpy
            && (r != 0.0 || p != 0.0)
        {
            return Err(Error::Arguments(format!(
                "solve: a planar robot's MP turns about z only: --rpy 0,0,THETA, got roll {r} \
                 and pitch {p}"
            )));
        }
        let deltas: Vec<Loads> = if self.delta_t.is_empty() {
            scene.study.delta_t.values()
        } else {
            planar_loads(&self.delta_t)?
        }
        .into_iter()
        .map(Loads::every)
        .collect();
        let lifted = SpatialScene::lift(scene);
        let tensions = lifted.tensions.as_ref().ok_or_else(|| {
            Error::Arguments("solve: a held robot needs the scene's [tensions]".into())
        })?;
        let contact = self.contact.model(&scene.simulation);
        let settler = self
            .sim
            .then(|| study::held::HeldSettler::new(&lifted, Some(scene), contact, &all[0]))
            .transpose()?;
        self.run_held(&lifted, tensions, &all, &deltas, (settler, contact))
    }

    /// `solve` on a determined or redundant spatial robot: at each desired pose (--at P and
    /// --rpy) the tension distribution, the winch lengths it sets, and where the MP rests with
    /// them held under each δt ([`study::held`]), under the fixed anchor points and (with
    /// loops) the drum model; with --sim, `settler` (rapier3d under `contact`) holding the same
    /// winch lengths.
    fn run_held(
        &self,
        scene: &SpatialScene,
        tensions: &cableloop::scene::Tensions,
        points: &[Vector3<f64>],
        deltas: &[Loads],
        (mut settler, contact): (Option<study::held::HeldSettler>, ContactModel),
    ) -> Result<ExitCode, Error> {
        let robot = &scene.robot;
        let rot_bp = {
            let [r, p, y] = self.rpy.unwrap_or([0.0; 3]).map(f64::to_radians);
            nalgebra::Rotation3::from_euler_angles(r, p, y)
        };
        let mut stdout = std::io::BufWriter::new(std::io::stdout());
        let mut all_ok = true;
        for p in points {
            let seeds = cableloop::solvers::elastic::default_seeds(robot);
            let held = |c| {
                let mut a = study::held::solve_held(robot, tensions, c, p, &rot_bp, deltas);
                if self.every_equilibrium {
                    study::held::every_equilibrium(robot, &mut a, seeds);
                }
                a
            };
            let fixed = held(ContactModel::Fixed);
            let wrap = (!robot.loops.is_empty()).then(|| held(ContactModel::Wrap));
            let sims = match settler.as_mut() {
                Some(s) => {
                    let answer = match contact {
                        ContactModel::Wrap => wrap.as_ref().unwrap_or(&fixed),
                        ContactModel::Fixed => &fixed,
                    };
                    Some(study::held::settle_held(s, answer)?)
                }
                None => None,
            };
            let sims = sims.as_deref().map(|s| (s, contact));
            for (text, ok) in report::held_point_lines(robot, &fixed, wrap.as_ref(), sims)? {
                all_ok &= ok;
                stdout
                    .write_all(text.as_bytes())
                    .map_err(|e| ReportError::new("stdout", e))?;
            }
        }
        stdout.flush().map_err(|e| ReportError::new("stdout", e))?;
        Ok(if all_ok {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(EXIT_SLACK)
        })
    }
}

/// Reads rows of N coordinates (`x,y` or `x,y,z`); a first row that is not N numbers is taken
/// as a header.
fn read_points<const N: usize>(path: &Path) -> Result<Vec<SVector<f64, N>>, Error> {
    let bad = |e: String| Error::Arguments(format!("{}: {e}", path.display()));
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    points_of(&text).map_err(bad)
}

/// The points of CSV text, rows of N coordinates (header optional, blank rows skipped); the
/// error names the line.
fn points_of<const N: usize>(text: &str) -> Result<Vec<SVector<f64, N>>, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let mut points = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(|e| e.to_string())?;
        if record.iter().all(|f| f.is_empty()) {
            continue;
        }
        let joined = record.iter().collect::<Vec<_>>().join(",");
        match parse_point::<N>(&joined) {
            Ok(p) => points.push(SVector::from(p)),
            Err(_) if k == 0 => continue,
            Err(e) => return Err(format!("line {}: {e}", k + 1)),
        }
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_with_or_without_a_header() {
        let p = points_of::<2>("x,y\n0.0,1.0\n0.5, 0.8\n\n").unwrap();
        assert_eq!(p, vec![Vector2::new(0.0, 1.0), Vector2::new(0.5, 0.8)]);
        assert_eq!(
            points_of::<2>("1,2\n").unwrap(),
            vec![Vector2::new(1.0, 2.0)]
        );
        assert_eq!(
            points_of::<2>("x,y\n0,1\n2,abc\n").unwrap_err(),
            "line 3: `abc` is not a finite number"
        );
        assert_eq!(
            points_of::<2>("0,1\n1;2\n").unwrap_err(),
            "line 2: expected X,Y, got `1;2`"
        );
        let p = points_of::<3>("x,y,z\n0.1,0.2,0.3\n").unwrap();
        assert_eq!(p, vec![Vector3::new(0.1, 0.2, 0.3)]);
        assert_eq!(
            points_of::<3>("0,1,2\n0.5,0.8\n").unwrap_err(),
            "line 2: expected X,Y,Z, got `0.5,0.8`"
        );
    }
}
