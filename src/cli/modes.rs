//! `cableloop modes`: the MP's natural frequencies, damping ratios and mode shapes at given
//! positions of P, one JSON object per point and δt on stdout.

use super::args::{ContactArgs, SceneArgs, parse_coords, parse_delta_t};
use cableloop::Error;
use cableloop::error::EXIT_SLACK;
use cableloop::report::{self, ReportError};
use cableloop::study::modes::{ModesError, modes_at};
use clap::Args;
use nalgebra::Vector2;
use rayon::prelude::*;
use std::io::Write;
use std::process::ExitCode;

#[derive(Args)]
pub struct ModesArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// A position X,Y of P in frame b [m] (the scene's dimension); repeat for more (write
    /// --at=-1,0 for a negative X).
    #[arg(long = "at", value_name = "X,Y", value_parser = parse_coords, allow_hyphen_values = true, required = true)]
    at: Vec<Vec<f64>>,
    /// Loop tension difference δt = t2 − t1 [N]; repeat for more [default: the scene's study].
    #[arg(long = "delta-t", value_name = "D", allow_hyphen_values = true, value_parser = parse_delta_t)]
    delta_t: Vec<f64>,
    #[command(flatten)]
    contact: ContactArgs,
}

impl ModesArgs {
    pub fn run(&self) -> Result<ExitCode, Error> {
        let scene = self.scene.load()?;
        if let Some(p) = self.at.iter().find(|p| p.len() != 2) {
            return Err(Error::Arguments(format!(
                "--at: {} coordinates given, but the scene is planar (dimension 2): --at X,Y",
                p.len()
            )));
        }
        let mech = scene.mechanism.ok_or(ModesError::NoMechanism)?;
        let deltas = if self.delta_t.is_empty() {
            scene.study.delta_t.to_vec()
        } else {
            self.delta_t.clone()
        };
        let contact = self.contact.model(&scene.simulation);
        let queries: Vec<(Vector2<f64>, f64)> = self
            .at
            .iter()
            .flat_map(|p| deltas.iter().map(move |&d| (Vector2::new(p[0], p[1]), d)))
            .collect();
        let answers = queries
            .par_iter()
            .map(|(p, d)| modes_at(&scene.robot, &mech, contact, p, *d))
            .collect::<Result<Vec<_>, _>>()?;
        let mut out = std::io::stdout().lock();
        for a in &answers {
            writeln!(out, "{}", report::mode_json(a)).map_err(|e| ReportError::new("stdout", e))?;
        }
        out.flush().map_err(|e| ReportError::new("stdout", e))?;
        Ok(if answers.iter().all(|a| a.modes.is_some()) {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(EXIT_SLACK)
        })
    }
}
