//! The `cableloop` command line: a thin layer over the library.

use cableloop::model::interference::Checker;
use cableloop::report;
use cableloop::scene::{ContactModel, Scene};
use cableloop::sim::{Settled, Settler, SimError};
use cableloop::solvers::{approach1, approach2};
use cableloop::study::{self, Models};
use clap::{Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nalgebra::Vector2;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Exit status for a bad scene or bad arguments.
const EXIT_BAD_INPUT: u8 = 2;
/// Exit status when some queried pose has no taut, stable equilibrium.
const EXIT_SLACK: u8 = 3;

#[derive(Parser)]
#[command(
    name = "cableloop",
    version,
    about = "Testbed for cable-driven parallel robots with cable loops (Lessanibahri, Cardou & Caro, CIRP Design 2018)",
    after_help = "Example:\n  cableloop run scenes/cirp2018.toml\n  cableloop solve scenes/cirp2018.toml --at 0,1 --delta-t 20"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The cable–drum contact model (overrides the scene's `simulation.contact`): of the
/// simulation, and of the statics of `map`, `optimize` and `compensate`.
#[derive(Clone, Copy, ValueEnum)]
enum Contact {
    /// The paper's assumption: strands pull at the anchor points B_i.
    Fixed,
    /// The physical drum: strands leave it tangentially; length = free segment + wrapped arc.
    Wrap,
}

impl From<Contact> for ContactModel {
    fn from(c: Contact) -> Self {
        match c {
            Contact::Fixed => ContactModel::Fixed,
            Contact::Wrap => ContactModel::Wrap,
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Runs the scene's whole study along its path, analytic and simulated: writes results.csv,
    /// summary.json, summary.md.
    #[command(
        after_help = "Example:\n  cableloop run scenes/cirp2018.toml --out out/cirp2018\n\n\
        Writes DIR/results.csv (one row per path sample and δt), DIR/summary.json (per via point \
        and δt, plus maxima along the path) and DIR/summary.md (the same as tables). Default \
        DIR: out/<scene file stem>/. The rapier2d simulation settles every sample and via point \
        for every δt (needs the scene's [mechanism]; skipped with a note when it has none). \
        Exit status: 0 done, 2 bad scene or arguments, 1 the simulation failed or I/O."
    )]
    Run {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Output directory [default: out/<scene file stem>].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Skip the simulation (analytic columns only).
        #[arg(long)]
        no_sim: bool,
        /// Cable–drum contact model of the simulation [default: the scene's].
        #[arg(long, value_enum)]
        contact: Option<Contact>,
        /// Do not write DIR/recording.rrd.
        #[arg(long)]
        no_rrd: bool,
    },
    /// Runs the dynamic mode: P travels the path while the end-effector turns out and back;
    /// writes DIR/dynamic.csv.
    #[command(
        after_help = "Example:\n  cableloop simulate scenes/cirp2018.toml --duration 30\n\n\
        Settles the start, then runs the scene's [dynamic] section in the simulation; writes \
        DIR/dynamic.csv (one row per 1/sample_rate s) and DIR/dynamic.rrd (open it with \
        `rerun DIR/dynamic.rrd`). Exit status: 0 done, 2 bad scene or \
        arguments, 1 the simulation failed or I/O."
    )]
    Simulate {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Output directory [default: out/<scene file stem>].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Duration of the run [s] [default: the scene's dynamic.duration].
        #[arg(long, value_name = "S")]
        duration: Option<f64>,
        /// Cable–drum contact model [default: the scene's].
        #[arg(long, value_enum)]
        contact: Option<Contact>,
        /// Do not write DIR/dynamic.rrd.
        #[arg(long)]
        no_rrd: bool,
    },
    /// Maps the workspace: θn, θp, taut/stable, equilibria, Approach 2's error and the loop
    /// capacity over a grid of positions of P; writes DIR/map.csv, map_*.png and map.rrd.
    #[command(
        after_help = "Example:\n  cableloop map scenes/cirp2018.toml --grid 201,121 --delta-t 20\n  \
        cableloop map scenes/cirp2018.toml --region=-1.5,1.5,-0.3,1.6 --grid 1000,1000 --approach2-only\n\n\
        Region, grid and δt default to the scene's [map] section (region: the path's bounding \
        box grown by 0.4 m; grid 121 × 81; δt: the study's). Exit status: 0 done, 2 bad scene \
        or arguments, 1 I/O."
    )]
    Map {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Output directory [default: out/<scene file stem>].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// X0,X1,Y0,Y1 in frame b [m] (write --region=-1.5,… for a negative X0).
        #[arg(long, value_name = "X0,X1,Y0,Y1", allow_hyphen_values = true)]
        region: Option<String>,
        /// NX,NY grid points.
        #[arg(long, value_name = "NX,NY")]
        grid: Option<String>,
        /// Loop tension difference [N]; repeat for more [default: the scene's map.delta_t].
        #[arg(long = "delta-t", value_name = "D", allow_hyphen_values = true)]
        delta_t: Vec<f64>,
        /// Approach 2 only (θn2, θp2): no equilibria, stability or capacity.
        #[arg(long)]
        approach2_only: bool,
        /// Statics model of Approach 1 and the capacity: the paper's anchors or the drum
        /// [default: the scene's simulation.contact].
        #[arg(long, value_enum)]
        contact: Option<Contact>,
        /// Do not write DIR/map.rrd.
        #[arg(long)]
        no_rrd: bool,
    },
    /// Model-based compensation: the motor commands for a desired end-effector orientation,
    /// computed naively, with Approach 2 and with Approach 1, each run in the simulation;
    /// writes DIR/compensation.csv and compensation.png.
    #[command(
        after_help = "Example:\n  cableloop compensate scenes/cirp2018.toml --out out/comp\n\n\
        The desired orientation, the loads and the number of path samples come from the scene's \
        [compensate] section (default: the end-effector held at 0°, the study's δt, 61 samples \
        plus the via points). Each command is held in the simulation with no feedback until the \
        MP settles; the end-effector's error is θ + ψ − ψd and P's error |P − p|. Needs the \
        scene's [mechanism]. Exit status: 0 done, 2 bad scene or arguments, 1 the simulation \
        failed or I/O."
    )]
    Compensate {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Output directory [default: out/<scene file stem>].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Cable–drum contact model of the simulation and of Approach 1's commands
        /// [default: the scene's].
        #[arg(long, value_enum)]
        contact: Option<Contact>,
    },
    /// Design optimisation: the free parameters of the scene's [optimize] section chosen to
    /// minimise the worst parasitic inclination; writes DIR/optimized.toml, optimize.csv,
    /// optimize_trace.csv and two figures.
    #[command(
        after_help = "Example:\n  cableloop optimize scenes/cirp2018.toml --out out/opt\n  \
        cableloop run out/opt/optimized.toml --out out/opt/run\n\n\
        Minimises the worst |θp| along the path at the design δt (Approach 1) subject to every \
        sample being taut and stable with every tension ≥ optimize.tension_margin for every \
        study δt: a seeded particle swarm (argmin) over the bounds, then Nelder–Mead. The \
        best design is re-checked in the simulation at the via points (needs [mechanism]; \
        --no-sim skips it). DIR/optimized.toml is the input scene with the design fields \
        rewritten, comments kept. Exit status: 0 done, 2 bad scene or arguments, 1 no feasible \
        design, the simulation failed or I/O."
    )]
    Optimize {
        /// Scene file (TOML) with an [optimize] section.
        scene: PathBuf,
        /// Output directory [default: out/<scene file stem>].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Skip the simulation's re-check of the design.
        #[arg(long)]
        no_sim: bool,
        /// Statics model of the objective (and contact of the re-check): the paper's anchors or
        /// the drum [default: the scene's simulation.contact].
        #[arg(long, value_enum)]
        contact: Option<Contact>,
    },
    /// Solves given positions of P: one JSON object per point and δt on stdout.
    #[command(
        after_help = "Example:\n  cableloop solve scenes/cirp2018.toml --at 0,1 --at=-1,0.65 --delta-t 0 --delta-t 20\n  \
        cableloop solve scenes/cirp2018.toml --points poses.csv\n\n\
        Exit status: 0 all poses taut and stable, 2 bad scene or arguments (nothing on stdout), \
        3 some pose has no taut, stable equilibrium (its line says \"taut\":false and names the \
        slack cables; the other lines are still printed)."
    )]
    Solve {
        /// Scene file (TOML).
        scene: PathBuf,
        /// A position X,Y of P in frame b [m]; repeat for more (write --at=-1,0 for a negative X).
        #[arg(long = "at", value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true)]
        at: Vec<[f64; 2]>,
        /// A CSV file of `x,y` rows (header optional), positions of P in frame b [m].
        #[arg(long, value_name = "FILE.csv")]
        points: Option<PathBuf>,
        /// Loop tension difference δt = t2 − t1 [N]; repeat for more [default: the scene's study].
        #[arg(long = "delta-t", value_name = "D", allow_hyphen_values = true)]
        delta_t: Vec<f64>,
        /// Also settle each pose in the rapier2d simulation (adds "sim" to each line).
        #[arg(long)]
        sim: bool,
        /// Cable–drum contact model of the simulation [default: the scene's].
        #[arg(long, value_enum)]
        contact: Option<Contact>,
    },
}

fn parse_point(s: &str) -> Result<[f64; 2], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y] = parts.as_slice() else {
        return Err(format!("expected X,Y, got `{s}`"));
    };
    let num = |v: &str| -> Result<f64, String> {
        v.parse::<f64>()
            .ok()
            .filter(|f| f.is_finite())
            .ok_or_else(|| format!("`{v}` is not a finite number"))
    };
    Ok([num(x)?, num(y)?])
}

/// `--delta-t` values must be finite.
fn check_deltas(deltas: &[f64]) -> Result<(), Failure> {
    match deltas.iter().find(|d| !d.is_finite()) {
        Some(d) => Err(bad(format!("--delta-t: must be a finite number, got {d}"))),
        None => Ok(()),
    }
}

/// A failure with its exit status and message.
struct Failure(u8, String);

fn bad(msg: impl ToString) -> Failure {
    Failure(EXIT_BAD_INPUT, msg.to_string())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            scene,
            out,
            no_sim,
            contact,
            no_rrd,
        } => run(&scene, out, !no_sim, contact, !no_rrd),
        Command::Simulate {
            scene,
            out,
            duration,
            contact,
            no_rrd,
        } => simulate(&scene, out, duration, contact, !no_rrd),
        Command::Solve {
            scene,
            at,
            points,
            delta_t,
            sim,
            contact,
        } => solve(&scene, at, points, delta_t, sim, contact),
        Command::Compensate {
            scene,
            out,
            contact,
        } => compensate(&scene, out, contact),
        Command::Optimize {
            scene,
            out,
            no_sim,
            contact,
        } => optimize(&scene, out, !no_sim, contact),
        Command::Map {
            scene,
            out,
            region,
            grid,
            delta_t,
            approach2_only,
            contact,
            no_rrd,
        } => map(
            &scene,
            out,
            MapArgs {
                region,
                grid,
                delta_t,
                approach1: !approach2_only,
                contact,
                with_rrd: !no_rrd,
            },
        ),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(Failure(code, msg)) => {
            eprintln!("cableloop: {msg}");
            ExitCode::from(code)
        }
    }
}

fn load(scene: &Path) -> Result<Scene, Failure> {
    let s = Scene::load(scene).map_err(bad)?;
    check_solvers(scene, s)
}

/// Approach 1 must handle the robot; Approach 2 not handling it is a note.
fn check_solvers(scene: &Path, s: Scene) -> Result<Scene, Failure> {
    approach1::check_architecture(&s.robot)
        .map_err(|e| bad(format!("{}: {e}", scene.display())))?;
    if let Err(e) = approach2::check_architecture(&s.robot) {
        eprintln!("cableloop: note: {e}; its columns stay empty");
    }
    Ok(s)
}

/// A progress bar on stderr that appears only once the work has taken a second, and never when
/// stderr is not a terminal (indicatif hides it then).
struct Progress {
    bar: ProgressBar,
    started: Instant,
    shown: AtomicBool,
}

impl Progress {
    fn new(len: u64, what: &str) -> Self {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({elapsed}, eta {eta})")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(what.to_string());
        Self {
            bar,
            started: Instant::now(),
            shown: AtomicBool::new(false),
        }
    }

    fn set(&self, pos: u64) {
        self.bar.set_position(pos);
        self.reveal();
    }

    fn inc(&self) {
        self.bar.inc(1);
        self.reveal();
    }

    fn reveal(&self) {
        if self.started.elapsed() > Duration::from_secs(1)
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// The scene's interference checker, when it has `[interference]`.
fn checker(scene: &Scene) -> Option<Checker> {
    scene
        .interference
        .as_ref()
        .map(|i| Checker::new(&scene.robot, i))
}

/// Warns on stderr about the first interfering pose of a run, analytic and simulated.
fn warn_interference(i: &study::PathInterference, study: &study::PathStudy) {
    let at = |k: usize| {
        let p = study.samples[k].p_b;
        format!("P = ({:.3}, {:.3})", p.x, p.y)
    };
    let analytic = i.analytic_hits(study);
    if let Some((d, k, list)) = analytic.first() {
        eprintln!(
            "cableloop: warning: {} sample(s) interfere (column `interference`); first at \
             δt = {d} N, {}: {}",
            analytic.len(),
            at(*k),
            list.join(", ")
        );
    }
    let sim = i.sim_hits(study);
    if let Some((d, k, list)) = sim.first() {
        eprintln!(
            "cableloop: warning: in the simulation a cable crosses a body or another cable at \
             {} settled pose(s) (column `sim_interference`; the simulation has no contacts, so \
             it passes through); first at δt = {d} N, {}: {}",
            sim.len(),
            at(*k),
            list.join(", ")
        );
    }
}

fn sim_failure(e: SimError) -> Failure {
    match e {
        SimError::NoMechanism | SimError::Architecture(_) | SimError::TimestepTooLong { .. } => {
            bad(e)
        }
        _ => Failure(1, e.to_string()),
    }
}

fn out_dir(scene_path: &Path, out: Option<PathBuf>) -> PathBuf {
    out.unwrap_or_else(|| {
        let stem = scene_path.file_stem().unwrap_or_default();
        Path::new("out").join(stem)
    })
}

/// Creates the output directory; a failure is an I/O failure (exit status 1).
fn make_dir(dir: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure(1, format!("{}: cannot create: {e}", dir.display())))
}

/// Writes `dir/name` atomically; returns its path.
fn write_out(dir: &Path, name: &str, bytes: &[u8]) -> Result<PathBuf, Failure> {
    let path = dir.join(name);
    report::write_atomic(&path, bytes)
        .map_err(|e| Failure(1, format!("{}: {e}", path.display())))?;
    Ok(path)
}

fn contact_of(scene: &Scene, contact: Option<Contact>) -> ContactModel {
    contact.map_or(scene.simulation.contact, ContactModel::from)
}

/// Writes a recording; a failure is an I/O failure (exit status 1).
#[cfg(feature = "rerun")]
fn record(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), cableloop::record::RecordError>,
) -> Result<(), Failure> {
    write(path).map_err(|e| Failure(1, e.to_string()))
}

fn run(
    scene_path: &Path,
    out: Option<PathBuf>,
    with_sim: bool,
    contact: Option<Contact>,
    with_rrd: bool,
) -> Result<u8, Failure> {
    let scene = load(scene_path)?;
    let dir = out_dir(scene_path, out);
    let study = study::run_path_study(&scene, Models::PAPER).map_err(bad)?;
    let drum = study::run_path_study(&scene, Models::approach1(ContactModel::Wrap)).map_err(bad)?;
    let sim = if with_sim && scene.mechanism.is_none() {
        eprintln!(
            "cableloop: note: {}; the simulation columns stay out",
            SimError::NoMechanism
        );
        None
    } else if with_sim {
        let poses = study::sim_study_poses(&scene, study.samples.len());
        let progress = Progress::new(poses as u64, "simulation");
        let sim =
            study::run_sim_study(&scene, &study.samples, contact_of(&scene, contact), &|| {
                progress.inc()
            })
            .map_err(sim_failure)?;
        progress.finish();
        Some(sim)
    } else {
        None
    };
    let interference = checker(&scene).map(|k| study::path_interference(&k, &study, sim.as_ref()));
    let csv = report::results_csv(
        &scene.robot,
        &study,
        &drum,
        sim.as_ref(),
        interference.as_ref(),
    )
    .map_err(|e| Failure(1, format!("results.csv: {e}")))?;
    if let Some(i) = &interference {
        warn_interference(i, &study);
    }
    let summary = report::summary(
        &scene_path.display().to_string(),
        &scene,
        &study,
        &drum,
        sim.as_ref(),
    );
    let json = serde_json::to_vec_pretty(&summary).map_err(|e| Failure(1, e.to_string()))?;
    let md = report::summary_markdown(&summary);
    make_dir(&dir)?;
    for (name, bytes) in [
        ("results.csv", csv.as_slice()),
        ("summary.json", json.as_slice()),
        ("summary.md", md.as_bytes()),
    ] {
        write_out(&dir, name, bytes)?;
    }
    let figures = report::write_figures(&dir, &scene, &study, &drum, sim.as_ref())
        .map_err(|e| Failure(1, e))?;
    let mut written: Vec<String> = ["results.csv", "summary.json", "summary.md"]
        .map(String::from)
        .to_vec();
    written.extend(
        figures
            .iter()
            .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned())),
    );
    if with_rrd {
        #[cfg(feature = "rerun")]
        {
            let path = dir.join("recording.rrd");
            record(&path, |p| {
                cableloop::record::write_run_recording(p, &scene, &study, &drum, sim.as_ref())
            })?;
            written.push("recording.rrd".into());
        }
        #[cfg(not(feature = "rerun"))]
        eprintln!("cableloop: note: built without the `rerun` feature; no recording.rrd");
    }
    let slack: usize = summary.path.iter().map(|r| r.slack_samples).sum();
    if slack > 0 {
        eprintln!(
            "cableloop: {slack} path sample(s) have no taut, stable equilibrium (see results.csv `slack`)"
        );
    }
    if let Some(s) = summary.simulation.as_ref() {
        let off: usize = summary
            .path
            .iter()
            .filter_map(|r| r.sim.as_ref())
            .map(|r| r.slack_samples + r.unsettled_samples)
            .sum();
        eprintln!(
            "cableloop: simulation ({}): {} poses, {} steps in {:.1} s ({:.0} steps/s){}",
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
        );
    }
    eprintln!(
        "cableloop: wrote {}/{{{}}}",
        dir.display(),
        written.join(",")
    );
    Ok(0)
}

fn simulate(
    scene_path: &Path,
    out: Option<PathBuf>,
    duration: Option<f64>,
    contact: Option<Contact>,
    with_rrd: bool,
) -> Result<u8, Failure> {
    let mut scene = load(scene_path)?;
    if let Some(d) = duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(bad(format!("--duration: must be a number > 0, got {d}")));
        }
        scene.dynamic.duration = d;
    }
    let dir = out_dir(scene_path, out);
    let progress = Progress::new(1000, "dynamic run");
    let dynamic = study::run_dynamic_study(&scene, contact_of(&scene, contact), &|f| {
        progress.set((f * 1000.0) as u64)
    })
    .map_err(sim_failure)?;
    progress.finish();
    let samples = &dynamic.samples;
    let interference = checker(&scene).map(|k| study::dynamic_interference(&k, samples));
    let csv = report::dynamic_csv(&scene.robot, &dynamic, interference.as_deref())
        .map_err(|e| Failure(1, format!("dynamic.csv: {e}")))?;
    if let Some(rows) = &interference {
        let hits: Vec<usize> = (0..rows.len()).filter(|&k| !rows[k].is_empty()).collect();
        if let Some(&k) = hits.first() {
            eprintln!(
                "cableloop: warning: in {} row(s) of dynamic.csv a cable crosses a body or \
                 another cable (column `interference`; the simulation has no contacts, so it \
                 passes through); first at t = {:.2} s: {}",
                hits.len(),
                samples[k].row.time,
                rows[k].join(", ")
            );
        }
    }
    make_dir(&dir)?;
    let path = write_out(&dir, "dynamic.csv", &csv)?;
    if with_rrd {
        #[cfg(feature = "rerun")]
        {
            let rrd = dir.join("dynamic.rrd");
            record(&rrd, |p| {
                cableloop::record::write_dynamic_recording(p, &scene, &dynamic)
            })?;
            eprintln!("cableloop: wrote {}", rrd.display());
        }
        #[cfg(not(feature = "rerun"))]
        eprintln!("cableloop: note: built without the `rerun` feature; no dynamic.rrd");
    }
    let slack_rows = samples
        .iter()
        .filter(|s| s.row.tensions.iter().any(|t| *t <= 0.0))
        .count();
    if slack_rows > 0 {
        eprintln!(
            "cableloop: {slack_rows} row(s) of dynamic.csv have a slack cable (column `slack`)"
        );
    }
    eprintln!(
        "cableloop: wrote {} ({} rows)",
        path.display(),
        samples.len()
    );
    Ok(0)
}

/// Settles every (point, δt) in the simulation, in order, warm-starting along chunks of points.
fn solve_sim(
    scene: &Scene,
    points: &[[f64; 2]],
    deltas: &[f64],
    contact: ContactModel,
) -> Result<Vec<Settled>, Failure> {
    let mechanism = scene
        .mechanism
        .as_ref()
        .ok_or_else(|| bad(SimError::NoMechanism))?;
    Settler::new(&scene.robot, mechanism, &scene.simulation, contact).map_err(sim_failure)?;
    let progress = Progress::new((points.len() * deltas.len()) as u64, "simulation");
    let chunk = points
        .len()
        .div_ceil(rayon::current_num_threads().max(1) * 4)
        .max(1);
    let out: Vec<Vec<Settled>> = points
        .par_chunks(chunk)
        .map(|pts| {
            let mut settler = Settler::new(&scene.robot, mechanism, &scene.simulation, contact)?;
            let mut out = Vec::with_capacity(pts.len() * deltas.len());
            for p in pts {
                for &d in deltas {
                    let p_b = Vector2::new(p[0], p[1]);
                    let mut r = settler.settle(&p_b, d)?;
                    if !r.ok() {
                        // A warm start from a far pose can fail where a cold one does not.
                        settler.cold_start(0.0);
                        r = settler.settle(&p_b, d)?;
                    }
                    out.push(r);
                    progress.inc();
                }
            }
            Ok(out)
        })
        .collect::<Result<_, SimError>>()
        .map_err(sim_failure)?;
    progress.finish();
    Ok(out.into_iter().flatten().collect())
}

/// Reads `x,y` rows; a first row that is not two numbers is taken as a header.
fn read_points(path: &Path) -> Result<Vec<[f64; 2]>, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad(format!("{}: cannot read: {e}", path.display())))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let mut points = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(|e| bad(format!("{}: {e}", path.display())))?;
        if record.iter().all(|f| f.is_empty()) {
            continue;
        }
        let joined = record.iter().collect::<Vec<_>>().join(",");
        match parse_point(&joined) {
            Ok(p) => points.push(p),
            Err(_) if k == 0 => continue,
            Err(e) => return Err(bad(format!("{}: line {}: {e}", path.display(), k + 1))),
        }
    }
    Ok(points)
}

fn solve(
    scene_path: &Path,
    at: Vec<[f64; 2]>,
    points: Option<PathBuf>,
    delta_t: Vec<f64>,
    with_sim: bool,
    contact: Option<Contact>,
) -> Result<u8, Failure> {
    let scene = load(scene_path)?;
    let mut all = at;
    if let Some(file) = points {
        all.extend(read_points(&file)?);
    }
    if all.is_empty() {
        return Err(bad(
            "solve: give at least one --at X,Y or --points FILE.csv",
        ));
    }
    check_deltas(&delta_t)?;
    let deltas = if delta_t.is_empty() {
        scene.study.delta_t.clone()
    } else {
        delta_t
    };
    let sims = if with_sim {
        Some(solve_sim(
            &scene,
            &all,
            &deltas,
            contact_of(&scene, contact),
        )?)
    } else {
        None
    };
    let check = checker(&scene);
    // Solved and printed in ordered batches of points, each batch in parallel (both statics
    // models and the JSON of a point in one task): the output streams out and memory stays
    // bounded however many points there are.
    const BATCH: usize = 2048;
    let drum = Models::approach1(ContactModel::Wrap);
    use std::io::Write;
    let mut stdout = std::io::BufWriter::with_capacity(1 << 20, std::io::stdout());
    let mut all_ok = true;
    let batch = |b: usize, pts: &[[f64; 2]]| -> Result<Vec<(String, bool)>, Failure> {
        pts.par_iter()
            .enumerate()
            .map(|(k, p)| {
                let p_b = Vector2::new(p[0], p[1]);
                let queries = study::solve_point(&scene.robot, Models::PAPER, &p_b, &deltas)?;
                let drums = study::solve_point(&scene.robot, drum, &p_b, &deltas)?;
                let start = (b * BATCH + k) * deltas.len();
                let sims = sims.as_deref().map(|s| &s[start..start + deltas.len()]);
                Ok(report::point_lines(
                    &scene.robot,
                    &queries,
                    &drums,
                    sims,
                    check.as_ref(),
                ))
            })
            .collect::<Result<_, cableloop::solvers::ArchitectureError>>()
            .map_err(bad)
    };
    let mut write = |lines: Vec<(String, bool)>| -> Result<(), Failure> {
        for (text, ok) in lines {
            all_ok &= ok;
            stdout
                .write_all(text.as_bytes())
                .map_err(|e| Failure(1, format!("stdout: {e}")))?;
        }
        Ok(())
    };
    // Each batch is written while the next is solved.
    let mut pending: Option<Vec<(String, bool)>> = None;
    for (b, pts) in all.chunks(BATCH).enumerate() {
        let (written, next) = rayon::join(
            || pending.take().map_or(Ok(()), &mut write),
            || batch(b, pts),
        );
        written?;
        pending = Some(next?);
    }
    if let Some(last) = pending {
        write(last)?;
    }
    stdout
        .flush()
        .map_err(|e| Failure(1, format!("stdout: {e}")))?;
    Ok(if all_ok { 0 } else { EXIT_SLACK })
}

/// Options of `cableloop map`.
struct MapArgs {
    region: Option<String>,
    grid: Option<String>,
    delta_t: Vec<f64>,
    approach1: bool,
    contact: Option<Contact>,
    with_rrd: bool,
}

fn numbers<T: std::str::FromStr>(flag: &str, text: &str, n: usize) -> Result<Vec<T>, Failure> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != n {
        return Err(bad(format!(
            "{flag}: expected {n} comma-separated numbers, got `{text}`"
        )));
    }
    parts
        .iter()
        .map(|p| {
            p.parse::<T>()
                .map_err(|_| bad(format!("{flag}: `{p}` is not a valid number")))
        })
        .collect()
}

fn map(scene_path: &Path, out: Option<PathBuf>, args: MapArgs) -> Result<u8, Failure> {
    let scene = load(scene_path)?;
    let mut settings = scene.map.clone();
    if let Some(r) = &args.region {
        let v: Vec<f64> = numbers("--region", r, 4)?;
        settings.region = cableloop::scene::map_region("--region", [v[0], v[1], v[2], v[3]])
            .map_err(|(f, p)| bad(format!("{f}: {p}")))?;
    }
    if let Some(g) = &args.grid {
        let v: Vec<usize> = numbers("--grid", g, 2)?;
        settings.grid = cableloop::scene::map_grid("--grid", [v[0], v[1]])
            .map_err(|(f, p)| bad(format!("{f}: {p}")))?;
    }
    check_deltas(&args.delta_t)?;
    if !args.delta_t.is_empty() {
        settings.delta_t = args.delta_t.clone();
    }
    if args.approach1 {
        cableloop::solvers::capacity::check_architecture(&scene.robot).map_err(bad)?;
    }
    approach2::check_architecture(&scene.robot).map_err(bad)?;
    let spec = study::MapSpec {
        region: settings.region,
        grid: settings.grid,
        delta_t: settings.delta_t,
        approach1: args.approach1,
        contact: contact_of(&scene, args.contact),
    };
    let dir = out_dir(scene_path, out);
    let progress = Progress::new(spec.grid[1] as u64, "map");
    let check = checker(&scene);
    let cells = study::run_map(&scene.robot, &spec, check.as_ref(), &|| progress.inc());
    progress.finish();
    make_dir(&dir)?;
    let path = dir.join("map.csv");
    // The CSV (formatting, then a synced write that mostly waits on the disk) and the figures
    // and recording run side by side.
    let (written, pngs) = rayon::join(
        || report::write_map_csv(&path, &cells, spec.contact).map_err(|e| Failure(1, e)),
        || {
            let layers = report::map_layers(&spec, &cells);
            let pngs = report::write_map_figures(&dir, &scene, &spec, &layers)
                .map_err(|e| Failure(1, e))?;
            if args.with_rrd {
                #[cfg(feature = "rerun")]
                record(&dir.join("map.rrd"), |p| {
                    cableloop::record::write_map_recording(p, &scene, &spec, &layers)
                })?;
                #[cfg(not(feature = "rerun"))]
                eprintln!("cableloop: note: built without the `rerun` feature; no map.rrd");
            }
            Ok::<_, Failure>(pngs)
        },
    );
    written?;
    let pngs = pngs?;
    eprintln!(
        "cableloop: wrote {} ({} rows), {} figure(s){}",
        path.display(),
        cells.len(),
        pngs.len(),
        if args.with_rrd && cfg!(feature = "rerun") {
            ", map.rrd"
        } else {
            ""
        }
    );
    Ok(0)
}

fn compensate(
    scene_path: &Path,
    out: Option<PathBuf>,
    contact: Option<Contact>,
) -> Result<u8, Failure> {
    let scene = load(scene_path)?;
    if scene.mechanism.is_none() {
        return Err(sim_failure(SimError::NoMechanism));
    }
    let dir = out_dir(scene_path, out);
    let progress = Progress::new(study::compensation_rows(&scene) as u64, "compensation");
    let comp = study::run_compensation(&scene, contact_of(&scene, contact), &|| progress.inc())
        .map_err(sim_failure)?;
    progress.finish();
    let names: Vec<String> = scene.robot.cables.iter().map(|c| c.name.clone()).collect();
    let csv = report::compensation_csv(&comp, &names)
        .map_err(|e| Failure(1, format!("compensation.csv: {e}")))?;
    make_dir(&dir)?;
    let path = write_out(&dir, "compensation.csv", &csv)?;
    let via = scene.path.via_labels();
    let fig = report::write_compensation_figure(&dir, &comp, &via).map_err(|e| Failure(1, e))?;
    println!("{}", report::compensation_table(&comp));
    let failed = comp
        .rows
        .iter()
        .filter(|r| report::compensation_status(r) != "ok")
        .count();
    if failed > 0 {
        eprintln!("cableloop: {failed} row(s) of compensation.csv are not `ok` (column `status`)");
    }
    eprintln!(
        "cableloop: wrote {} ({} rows) and {}",
        path.display(),
        comp.rows.len(),
        fig.display()
    );
    Ok(0)
}

fn optimize(
    scene_path: &Path,
    out: Option<PathBuf>,
    with_sim: bool,
    contact: Option<Contact>,
) -> Result<u8, Failure> {
    let source = scene_path.display().to_string();
    let text = std::fs::read_to_string(scene_path)
        .map_err(|e| bad(format!("{source}: (file): cannot read: {e}")))?;
    let raw = cableloop::scene::parse(&text, &source).map_err(bad)?;
    let scene = check_solvers(scene_path, Scene::from_file(&raw, &source).map_err(bad)?)?;
    let Some(opt) = scene.optimize.clone() else {
        return Err(bad(format!(
            "{source}: optimize: the scene has no [optimize] section (see the README's schema)"
        )));
    };
    let dir = out_dir(scene_path, out);
    // Swarm: particles × (iterations + 1); polish: about 2 per iteration.
    let estimate = 1 + opt.particles * (opt.iterations + 1) + 2 * opt.polish_iterations;
    let progress = Progress::new(estimate as u64, "optimising");
    let contact = contact_of(&scene, contact);
    let result = study::optimize::run_optimize(&raw, &scene, contact, &|n| {
        progress.set(n.min(estimate) as u64)
    })
    .map_err(|e| Failure(1, e.to_string()))?;
    progress.finish();
    let checks = if with_sim && scene.mechanism.is_some() {
        let before = study::optimize::sim_check(&result.before_scene, contact, opt.delta_t)
            .map_err(sim_failure)?;
        let after = study::optimize::sim_check(&result.after_scene, contact, opt.delta_t)
            .map_err(sim_failure)?;
        Some((before, after))
    } else {
        if with_sim {
            eprintln!("cableloop: note: the scene has no [mechanism]; no simulation re-check");
        }
        None
    };
    let sim = checks.as_ref().map(|(b, a)| (b, a));
    let toml = report::optimized_toml(&text, &source, &raw, &result)
        .map_err(|e| Failure(1, format!("optimized.toml: {e}")))?;
    // The file must be a scene `cableloop run` accepts, with the design found.
    let reread = Scene::from_toml(&toml, "optimized.toml")
        .map_err(|e| Failure(1, format!("optimized.toml does not read back: {e}")))?;
    if reread.robot != result.after_scene.robot {
        return Err(Failure(
            1,
            "optimized.toml does not read back as the optimised robot".into(),
        ));
    }
    make_dir(&dir)?;
    let csv = report::optimize_csv(&opt, &result, sim)
        .map_err(|e| Failure(1, format!("optimize.csv: {e}")))?;
    let trace = report::optimize_trace_csv(&result)
        .map_err(|e| Failure(1, format!("optimize_trace.csv: {e}")))?;
    for (name, bytes) in [
        ("optimized.toml", toml.as_bytes()),
        ("optimize.csv", &csv[..]),
        ("optimize_trace.csv", &trace[..]),
    ] {
        write_out(&dir, name, bytes)?;
    }
    let via = scene.path.via_labels();
    let figs =
        report::write_optimize_figures(&dir, &opt, &result, &via).map_err(|e| Failure(1, e))?;
    println!("{}", report::optimize_table(&opt, &result, sim));
    eprintln!(
        "cableloop: {} evaluations; wrote {}, optimize.csv, optimize_trace.csv, {}",
        result.trace.len(),
        dir.join("optimized.toml").display(),
        figs.iter()
            .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(0)
}
