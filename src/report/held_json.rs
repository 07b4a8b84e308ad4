//! The JSON lines of `cableloop solve` on a determined or redundant spatial robot
//! ([`crate::study::held`]): one object per desired pose and δt.
//!
//! ```text
//! {"p":[x,y,z],"rpy_deg":[r,p,y],"delta_t":d,"class":"redundant",
//!  "statics":{…},        the fixed anchor points
//!  "statics_wrap":{…},   the drum model (only when the robot has loops)
//!  "sim":{…}}            with --sim: rapier3d holding the same winch lengths
//! ```
//!
//! Each statics object: `contact`, `cables` (names), `winches` (the distribution with δt = 0
//! by the scene's method that set them: `method`, `tensions`, `margin`, `redundancy`, and the
//! winches' `lengths`; or `none`, why no distribution set them), `distributions` (each
//! method's at the desired pose under this δt: `tensions`, `margin` (to the nearer bound),
//! `redundancy` (cables − rank), `residual`; or `none`), and `rest`: where the MP rests with
//! the winches held under this δt — `p`, `rpy_deg`, `quaternion`, `tilt_deg` (the angle from
//! the desired orientation: the parasitic inclination), `displacement` (|P − desired P|, m),
//! `drum_deg` (each drum's angle relative to the support), `tensions`, `taut`, `stable`,
//! `slack`, `residual`; or `error` when the statics has no answer; `null` without winches.
//! With `solve --every-equilibrium`, `equilibria`: every equilibrium found with the winches
//! held (a covering of starts), each as `rest`, sorted by the angle from the desired
//! orientation.

use super::spatial_json::{SimJson, sim_json, wxyz};
use crate::model::ContactModel;
use crate::model::Loads;
use crate::model::spatial::SpatialRobot;
use crate::solvers::distribution::{Distribution, NoDistribution};
use crate::solvers::elastic::{ElasticEquilibrium, ElasticError};
use crate::solvers::spatial;
use crate::study::held::{HeldAnswer, HeldLoad};
use serde::Serialize;
use std::collections::BTreeMap;

#[derive(Serialize)]
#[serde(untagged)]
enum DistributionJson {
    Found {
        tensions: Vec<f64>,
        margin: f64,
        redundancy: usize,
        residual: f64,
    },
    None {
        none: String,
    },
}

impl DistributionJson {
    fn new(d: &Result<Distribution, NoDistribution>) -> Self {
        match d {
            Ok(d) => Self::Found {
                tensions: d.tensions.as_slice().to_vec(),
                margin: d.margin,
                redundancy: d.redundancy,
                residual: d.residual,
            },
            Err(e) => Self::None {
                none: e.to_string(),
            },
        }
    }
}

#[derive(Serialize)]
#[serde(untagged)]
enum WinchesJson {
    Set {
        method: &'static str,
        #[serde(flatten)]
        distribution: DistributionJson,
        lengths: Vec<f64>,
    },
    None {
        none: String,
    },
}

#[derive(Serialize)]
#[serde(untagged)]
enum RestJson {
    Found {
        p: [f64; 3],
        rpy_deg: [f64; 3],
        quaternion: [f64; 4],
        tilt_deg: f64,
        displacement: f64,
        drum_deg: Vec<f64>,
        tensions: Vec<f64>,
        taut: bool,
        stable: bool,
        slack: Vec<String>,
        residual: f64,
    },
    Error {
        error: String,
    },
}

impl RestJson {
    fn new(a: &HeldAnswer, rest: &Result<ElasticEquilibrium, ElasticError>) -> Self {
        match rest {
            Ok(e) => {
                let (p, rot) = (&e.pose.p_b, &e.pose.rot_bp);
                Self::Found {
                    p: [p.x, p.y, p.z],
                    rpy_deg: spatial::rpy(rot).map(f64::to_degrees),
                    quaternion: wxyz(rot),
                    tilt_deg: spatial::angle_between(rot, &a.rot_bp).to_degrees(),
                    displacement: (p - a.p_b).norm(),
                    drum_deg: e.pose.phi.iter().map(|f| f.to_degrees()).collect(),
                    tensions: e.tensions.clone(),
                    taut: e.slack.is_empty(),
                    stable: e.stable,
                    slack: e.slack.clone(),
                    residual: e.residual,
                }
            }
            Err(e) => Self::Error {
                error: e.to_string(),
            },
        }
    }
}

#[derive(Serialize)]
struct HeldStaticsJson<'a> {
    contact: &'static str,
    cables: Vec<&'a str>,
    winches: WinchesJson,
    distributions: BTreeMap<&'static str, DistributionJson>,
    rest: Option<RestJson>,
    /// With `solve --every-equilibrium`: every equilibrium found with the winches held.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    equilibria: Vec<RestJson>,
}

fn statics_json<'a>(robot: &'a SpatialRobot, a: &HeldAnswer, k: usize) -> HeldStaticsJson<'a> {
    let load: &HeldLoad = &a.loads[k];
    HeldStaticsJson {
        contact: match a.contact {
            ContactModel::Fixed => "fixed",
            ContactModel::Wrap => "wrap",
        },
        cables: robot.cables.iter().map(|c| c.name.as_str()).collect(),
        winches: match &a.winches {
            Ok(w) => WinchesJson::Set {
                method: w.method.as_str(),
                distribution: DistributionJson::new(&Ok(w.distribution.clone())),
                lengths: w.lengths.clone(),
            },
            Err(e) => WinchesJson::None {
                none: e.to_string(),
            },
        },
        distributions: load
            .distributions
            .iter()
            .map(|(m, d)| (m.as_str(), DistributionJson::new(d)))
            .collect(),
        rest: load.rest.as_ref().map(|r| RestJson::new(a, r)),
        equilibria: (load.equilibria.iter())
            .map(|e| RestJson::new(a, &Ok(e.clone())))
            .collect(),
    }
}

#[derive(Serialize)]
struct HeldQueryJson<'a> {
    p: [f64; 3],
    rpy_deg: [f64; 3],
    /// A number, or one per loop when they differ.
    delta_t: &'a Loads,
    class: &'static str,
    statics: HeldStaticsJson<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    statics_wrap: Option<HeldStaticsJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sim: Option<SimJson>,
}

/// One JSON line per δt at one desired pose, and whether the fixed-anchor statics holds it
/// (winches set, the rest taut and stable): `fixed` and `wrap` (`None` for a robot without
/// loops) the answers, `sims` (with `solve --sim`) rapier3d holding the winches of the
/// simulation's contact model, each against that model's rest.
pub fn held_point_lines(
    robot: &SpatialRobot,
    fixed: &HeldAnswer,
    wrap: Option<&HeldAnswer>,
    sims: Option<(
        &[Result<crate::sim3d::Settled3, crate::sim::SimError>],
        ContactModel,
    )>,
) -> Result<Vec<(String, bool)>, super::ReportError> {
    let (p, rot) = (&fixed.p_b, &fixed.rot_bp);
    (0..fixed.loads.len())
        .map(|k| {
            let q = HeldQueryJson {
                p: [p.x, p.y, p.z],
                rpy_deg: spatial::rpy(rot).map(f64::to_degrees),
                delta_t: &fixed.loads[k].loads,
                class: robot.class().as_str(),
                statics: statics_json(robot, fixed, k),
                statics_wrap: wrap.map(|w| statics_json(robot, w, k)),
                sim: sims.map(|(s, contact)| {
                    let answer = match contact {
                        ContactModel::Wrap => wrap.unwrap_or(fixed),
                        ContactModel::Fixed => fixed,
                    };
                    let rest = match &answer.loads[k].rest {
                        Some(Ok(e)) => Some(&e.pose.rot_bp),
                        _ => None,
                    };
                    sim_json(&s[k], rest, None)
                }),
            };
            let mut text = serde_json::to_string(&q)
                .map_err(|e| super::ReportError::new("stdout", e.to_string()))?;
            text.push('\n');
            Ok((text, fixed.held(k)))
        })
        .collect()
}
