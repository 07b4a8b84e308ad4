//! `cableloop modes`: the MP's natural frequencies, damping ratios and mode shapes at given
//! positions of P, one JSON object per point and δt on stdout; planar or spatial.

use super::args::{
    ContactArgs, SceneArgs, parse_coords, parse_loads, planar_loads, spatial_loads, wrong_at,
};
use cableloop::Error;
use cableloop::error::EXIT_SLACK;
use cableloop::model::Loads;
use cableloop::report::{self, ReportError};
use cableloop::scene::AnyScene;
use cableloop::study::modes::{ModesError, modes_at, modes_at_spatial};
use clap::Args;
use nalgebra::{Vector2, Vector3};
use rayon::prelude::*;
use std::io::Write;
use std::process::ExitCode;

#[derive(Args)]
pub struct ModesArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// A position of P in frame b [m], X,Y or X,Y,Z (the scene's dimension); repeat for more
    /// (write --at=-1,0 for a negative X).
    #[arg(long = "at", value_name = "X,Y[,Z]", value_parser = parse_coords, allow_hyphen_values = true, required = true)]
    at: Vec<Vec<f64>>,
    /// Loop tension difference δt = t2 − t1 [N] (D1,D2,… one per loop on a spatial robot with
    /// several); repeat for more [default: the scene's study].
    #[arg(long = "delta-t", value_name = "D", allow_hyphen_values = true, value_parser = parse_loads)]
    delta_t: Vec<Loads>,
    #[command(flatten)]
    contact: ContactArgs,
}

impl ModesArgs {
    pub fn run(&self) -> Result<ExitCode, Error> {
        // Each answer's JSON line and whether it has modes.
        let lines: Vec<(String, bool)> = match AnyScene::load(&self.scene.scene)? {
            AnyScene::Planar(s) => {
                let scene = self.scene.checked(*s)?;
                let mech = scene.mechanism.ok_or(ModesError::NoMechanism)?;
                let deltas = if self.delta_t.is_empty() {
                    scene.study.delta_t.values()
                } else {
                    planar_loads(&self.delta_t)?
                };
                let points = self.queries(2, &deltas)?;
                let contact = self.contact.model(&scene.simulation);
                let answers = points
                    .par_iter()
                    .map(|(p, d)| {
                        modes_at(&scene.robot, &mech, contact, &Vector2::new(p[0], p[1]), **d)
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                answers
                    .iter()
                    .map(|a| (report::mode_json(a), a.modes.is_some()))
                    .collect()
            }
            AnyScene::Spatial(s) => {
                self.scene.spatial_checked(&s)?;
                let mech = s.mechanism.as_ref().ok_or(ModesError::NoMechanism)?;
                let deltas = if self.delta_t.is_empty() {
                    s.study.delta_t.loads().to_vec()
                } else {
                    spatial_loads(self.delta_t.clone(), s.robot.loops.len())?
                };
                let points = self.queries(3, &deltas)?;
                let contact = self.contact.model(&s.simulation);
                points
                    .par_iter()
                    .map(|(p, d)| {
                        let a = modes_at_spatial(
                            &s.robot,
                            mech,
                            contact,
                            &Vector3::new(p[0], p[1], p[2]),
                            d,
                        );
                        (report::spatial_mode_json(&s.robot, &a), a.modes.is_some())
                    })
                    .collect()
            }
        };
        let mut out = std::io::stdout().lock();
        for (text, _) in &lines {
            writeln!(out, "{text}").map_err(|e| ReportError::new("stdout", e))?;
        }
        out.flush().map_err(|e| ReportError::new("stdout", e))?;
        Ok(if lines.iter().all(|(_, ok)| *ok) {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(EXIT_SLACK)
        })
    }

    /// Every (P, load) asked, P checked to have the scene's `dim` coordinates.
    fn queries<'a, L: Sync>(
        &'a self,
        dim: usize,
        deltas: &'a [L],
    ) -> Result<Vec<(&'a [f64], &'a L)>, Error> {
        if let Some(p) = self.at.iter().find(|p| p.len() != dim) {
            return Err(wrong_at(p.len(), dim));
        }
        Ok(self
            .at
            .iter()
            .flat_map(|p| deltas.iter().map(move |d| (p.as_slice(), d)))
            .collect())
    }
}
