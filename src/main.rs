//! The `cableloop` command line: a thin layer over the library.

use cableloop::report;
use cableloop::scene::Scene;
use cableloop::solvers::{approach1, approach2};
use cableloop::study::{self, PoseQuery};
use clap::{Parser, Subcommand};
use nalgebra::Vector2;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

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

#[derive(Subcommand)]
enum Command {
    /// Runs the scene's whole study along its path: writes results.csv, summary.json, summary.md.
    #[command(
        after_help = "Example:\n  cableloop run scenes/cirp2018.toml --out out/cirp2018\n\n\
        Writes DIR/results.csv (one row per path sample and δt), DIR/summary.json (per via point \
        and δt, plus maxima along the path) and DIR/summary.md (the same as tables). Default \
        DIR: out/<scene file stem>/. Exit status: 0 done, 2 bad scene or arguments."
    )]
    Run {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Output directory [default: out/<scene file stem>].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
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

/// A failure with its exit status and message.
struct Failure(u8, String);

fn bad(msg: impl ToString) -> Failure {
    Failure(EXIT_BAD_INPUT, msg.to_string())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run { scene, out } => run(&scene, out),
        Command::Solve {
            scene,
            at,
            points,
            delta_t,
        } => solve(&scene, at, points, delta_t),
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
    approach1::check_architecture(&s.robot)
        .map_err(|e| bad(format!("{}: {e}", scene.display())))?;
    if let Err(e) = approach2::check_architecture(&s.robot) {
        eprintln!("cableloop: note: {e}; its columns stay empty");
    }
    Ok(s)
}

fn run(scene_path: &Path, out: Option<PathBuf>) -> Result<u8, Failure> {
    let scene = load(scene_path)?;
    let dir = out.unwrap_or_else(|| {
        let stem = scene_path.file_stem().unwrap_or_default();
        Path::new("out").join(stem)
    });
    let study = study::run_path_study(&scene).map_err(bad)?;
    let csv = report::results_csv(&scene.robot, &study)
        .map_err(|e| Failure(1, format!("results.csv: {e}")))?;
    let summary = report::summary(&scene_path.display().to_string(), &scene, &study);
    let json = serde_json::to_vec_pretty(&summary).map_err(|e| Failure(1, e.to_string()))?;
    let md = report::summary_markdown(&summary);
    std::fs::create_dir_all(&dir)
        .map_err(|e| Failure(1, format!("{}: cannot create: {e}", dir.display())))?;
    for (name, bytes) in [
        ("results.csv", csv.as_slice()),
        ("summary.json", json.as_slice()),
        ("summary.md", md.as_bytes()),
    ] {
        let path = dir.join(name);
        report::write_atomic(&path, bytes)
            .map_err(|e| Failure(1, format!("{}: {e}", path.display())))?;
    }
    let slack: usize = summary.path.iter().map(|r| r.slack_samples).sum();
    if slack > 0 {
        eprintln!(
            "cableloop: {slack} path sample(s) have no taut, stable equilibrium (see results.csv `slack`)"
        );
    }
    eprintln!(
        "cableloop: wrote {}/{{results.csv,summary.json,summary.md}}",
        dir.display()
    );
    Ok(0)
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
    if let Some(d) = delta_t.iter().find(|d| !d.is_finite()) {
        return Err(bad(format!("--delta-t: must be a finite number, got {d}")));
    }
    let deltas = if delta_t.is_empty() {
        scene.study.delta_t.clone()
    } else {
        delta_t
    };
    let queries: Vec<Vec<PoseQuery>> = all
        .par_iter()
        .map(|p| study::solve_point(&scene.robot, &Vector2::new(p[0], p[1]), &deltas))
        .collect::<Result<_, _>>()
        .map_err(bad)?;
    let flat: Vec<PoseQuery> = queries.into_iter().flatten().collect();
    let (text, all_ok) = report::query_lines(&scene.robot, &flat);
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|_| stdout.flush())
        .map_err(|e| Failure(1, format!("stdout: {e}")))?;
    Ok(if all_ok { 0 } else { EXIT_SLACK })
}
