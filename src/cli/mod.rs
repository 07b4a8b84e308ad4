//! The `cableloop` command line: one module per command, each a `clap::Args` struct with its
//! own `run` (the layout of rerun's `crates/top/rerun/src/commands/` and cargo's
//! `src/bin/cargo/commands/`). Every command returns [`cableloop::Error`], whose
//! [`exit_code`](cableloop::Error::exit_code) decides the exit status; the work itself is the
//! library's (`cableloop::study`, `report`, `record`).
//!
//! - [`args`]: the options several commands share (the scene and its contact model, the
//!   output directory, `--no-rrd`) and the typed value parsers (points, regions, grids,
//!   finite loads);
//! - [`progress`]: the progress bar on stderr;
//! - `run`, `simulate`, `map`, `compensate`, `optimize`, `solve`, `modes`: the commands.

pub mod args;
mod compensate;
mod map;
mod modes;
mod optimize;
pub mod progress;
mod run;
mod simulate;
mod solve;

use cableloop::Error;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "cableloop",
    version,
    about = "Testbed for cable-driven parallel robots with cable loops (Lessanibahri, Cardou & Caro, CIRP Design 2018)",
    after_help = "Example:\n  cableloop run scenes/cirp2018.toml\n  cableloop solve scenes/cirp2018.toml --at 0,1 --delta-t 20"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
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
    Run(run::RunArgs),
    /// Runs the dynamic mode: P travels the path while the end-effector turns out and back;
    /// writes DIR/dynamic.csv.
    #[command(
        after_help = "Example:\n  cableloop simulate scenes/cirp2018.toml --duration 30\n  \
        cableloop simulate scenes/grab33_loop.toml   # a spatial scene (rapier3d)\n\n\
        Settles the start, then runs the scene's [dynamic] section in the simulation; writes \
        DIR/dynamic.csv (one row per 1/sample_rate s) and DIR/dynamic.rrd (open it with \
        `rerun DIR/dynamic.rrd`). Exit status: 0 done, 2 bad scene or \
        arguments, 1 the simulation failed or I/O."
    )]
    Simulate(simulate::SimulateArgs),
    /// Maps the workspace: θn, θp, taut/stable, equilibria, Approach 2's error and the loop
    /// capacity over a grid of positions of P; writes DIR/map.csv, map_*.png and map.rrd.
    #[command(
        after_help = "Example:\n  cableloop map scenes/cirp2018.toml --grid 201,121 --delta-t 20\n  \
        cableloop map scenes/cirp2018.toml --region=-1.5,1.5,-0.3,1.6 --grid 1000,1000 --approach2-only\n\n\
        Region, grid and δt default to the scene's [map] section (region: the path's bounding \
        box grown by 0.4 m; grid 121 × 81; δt: the study's). Exit status: 0 done, 2 bad scene \
        or arguments, 1 I/O."
    )]
    Map(map::MapArgs),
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
    Compensate(compensate::CompensateArgs),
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
    Optimize(optimize::OptimizeArgs),
    /// Solves given positions of P: one JSON object per point and δt on stdout.
    #[command(
        after_help = "Example:\n  cableloop solve scenes/cirp2018.toml --at 0,1 --at=-1,0.65 --delta-t 0 --delta-t 20\n  \
        cableloop solve scenes/cirp2018.toml --points poses.csv\n\n\
        Exit status: 0 all poses taut and stable, 2 bad scene or arguments (nothing on stdout), \
        3 some pose has no taut, stable equilibrium (its line says \"taut\":false and names the \
        slack cables; the other lines are still printed)."
    )]
    Solve(solve::SolveArgs),
    /// The MP's natural frequencies, damping ratios and mode shapes at given positions of P:
    /// one JSON object per point and δt on stdout.
    #[command(
        after_help = "Example:\n  cableloop modes scenes/cirp2018.toml --at 0,1 --at=-1,0 --delta-t 0 --delta-t 20\n\n\
        At the physical equilibrium of the statics model (--contact, default the scene's), with \
        the winches locked: the articulated MP's coordinates (px, py, theta, phi, psi), its mass \
        matrix from [mechanism], the stiffness from the Hessian of the potential (cables, \
        gravity, the gear) and the damping of the cables and the gear. Needs the scene's \
        [mechanism]. Exit status: 0 every pose has its modes, 2 bad scene or arguments, 3 some \
        pose has no taut, stable equilibrium (its line says so; the others are still printed)."
    )]
    Modes(modes::ModesArgs),
}

impl Command {
    /// Runs the command.
    pub fn run(&self) -> Result<ExitCode, Error> {
        match self {
            Self::Run(a) => a.run(),
            Self::Simulate(a) => a.run(),
            Self::Map(a) => a.run(),
            Self::Compensate(a) => a.run(),
            Self::Optimize(a) => a.run(),
            Self::Solve(a) => a.run(),
            Self::Modes(a) => a.run(),
        }
    }
}

/// Says on stderr that the command wrote `what`.
pub fn wrote(what: impl std::fmt::Display) {
    eprintln!("cableloop: wrote {what}");
}

/// A note on stderr.
pub fn note(what: impl std::fmt::Display) {
    eprintln!("cableloop: {what}");
}

/// Prints a job's notes and what it wrote into `dir` (`cableloop: wrote DIR/{a,b,c}`).
pub fn report_written(dir: &std::path::Path, notes: &[String], written: &cableloop::job::Written) {
    for n in notes.iter().chain(&written.notes) {
        note(n);
    }
    wrote(format!("{}/{{{}}}", dir.display(), written.files.join(",")));
}
