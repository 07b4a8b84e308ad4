//! The JSON lines of `cableloop solve` on a spatial scene: one object per queried P and δt.
//!
//! ```text
//! {"p":[x,y,z],"delta_t":d,"class":"under-constrained",
//!  "statics":{…},        the scene's cables with the paper's fixed anchor points
//!  "statics_wrap":{…}}   the drum model (only when the robot has loops)
//! ```
//!
//! Each statics object gives the physical equilibrium's `rpy_deg` (roll, pitch, yaw: rotations
//! about the fixed x, y and z axes applied in that order), `quaternion` ([w, x, y, z]),
//! `angle_deg` (the rotation's angle), `tensions`, `taut`, `stable` and `slack` (the slack
//! cables of the equilibrium nearest the reference when none is physical), its `parasitic`
//! inclination from the natural pose (`angle_deg` and `rotation_vector_deg`, its components
//! about the frame's axes), then every equilibrium with the same fields; with the scene's
//! `[interference]`, the physical equilibrium's `interference` (`null` without one; the
//! settled pose's in `sim`). With pulleys each equilibrium's `pulleys` gives per cable (`null`
//! for one without) its `exit` B, `wrap_deg` and `swivel_deg`; `lengths` run from the entry
//! point D over the pulley to the pull point.

use crate::model::ContactModel;
use crate::model::interference::space::Checker;
use crate::model::spatial::SpatialRobot;
use crate::solvers::spatial::{self, SpatialEquilibrium};
use crate::study::spatial::{
    SpatialAnswer, answer_interference, config_interference, over_pulleys,
};
use serde::Serialize;

pub(super) use spatial::quaternion_wxyz as wxyz;

#[derive(Serialize)]
struct EquilibriumJson {
    rpy_deg: [f64; 3],
    quaternion: [f64; 4],
    angle_deg: f64,
    tensions: Vec<f64>,
    lengths: Vec<f64>,
    residual: f64,
    taut: bool,
    stable: bool,
    slack: Vec<String>,
    hessian_min_eig: Option<f64>,
    /// With pulleys: per cable (`null` for one without) where it leaves its pulley.
    #[serde(skip_serializing_if = "Option::is_none")]
    pulleys: Option<Vec<Option<PulleyJson>>>,
}

/// Where a cable runs over its pulley at an equilibrium.
#[derive(Serialize)]
struct PulleyJson {
    /// B, where it leaves the groove, frame b [m].
    exit: [f64; 3],
    /// β, the angle it wraps from the entry point D to B [deg].
    wrap_deg: f64,
    /// σ, the pulley's swivel angle about its axis from its reference direction [deg].
    swivel_deg: f64,
}

/// [`PulleyJson`] of each cable at `e` (see [`over_pulleys`]).
fn pulleys(
    robot: &SpatialRobot,
    a: &SpatialAnswer,
    e: &SpatialEquilibrium,
) -> Option<Vec<Option<PulleyJson>>> {
    let states = over_pulleys(robot, a.contact, &a.p_b, &e.rot_bp)?;
    Some(
        states
            .into_iter()
            .map(|s| {
                s.map(|s| PulleyJson {
                    exit: [s.exit_b.x, s.exit_b.y, s.exit_b.z],
                    wrap_deg: s.wrap.to_degrees(),
                    swivel_deg: s.swivel.to_degrees(),
                })
            })
            .collect(),
    )
}

impl EquilibriumJson {
    fn new(robot: &SpatialRobot, a: &SpatialAnswer, e: &SpatialEquilibrium) -> Self {
        Self {
            rpy_deg: spatial::rpy(&e.rot_bp).map(f64::to_degrees),
            quaternion: wxyz(&e.rot_bp),
            angle_deg: spatial::rotation_angle(&e.rot_bp).to_degrees(),
            tensions: e.tensions.clone(),
            lengths: e.lengths.clone(),
            residual: e.residual,
            taut: e.taut,
            stable: e.stable,
            slack: e.slack(robot),
            hessian_min_eig: e.hessian_min_eig.is_finite().then_some(e.hessian_min_eig),
            pulleys: pulleys(robot, a, e),
        }
    }
}

#[derive(Serialize)]
struct ParasiticJson {
    angle_deg: f64,
    rotation_vector_deg: [f64; 3],
}

#[derive(Serialize)]
struct StaticsJson<'a> {
    /// `fixed` or `wrap`.
    contact: &'static str,
    #[serde(flatten)]
    physical: Option<EquilibriumJson>,
    /// Slack cables when no equilibrium is physical (of the taut-or-not one nearest the
    /// reference orientation).
    #[serde(skip_serializing_if = "Option::is_none")]
    no_physical_slack: Option<Vec<String>>,
    parasitic: Option<ParasiticJson>,
    equilibria: Vec<EquilibriumJson>,
    cables: Vec<&'a str>,
    /// With `[interference]`: the physical equilibrium's (`null` without one).
    #[serde(skip_serializing_if = "Option::is_none")]
    interference: Option<Option<Vec<String>>>,
}

fn statics_json<'a>(
    robot: &'a SpatialRobot,
    a: &SpatialAnswer,
    checker: Option<&Checker>,
) -> StaticsJson<'a> {
    let parasitic = a.parasitic().map(|r| {
        let v = spatial::rotation_vector(&r);
        let angle = spatial::rotation_angle(&r);
        ParasiticJson {
            angle_deg: angle.to_degrees(),
            rotation_vector_deg: [v.x, v.y, v.z].map(f64::to_degrees),
        }
    });
    let no_physical_slack = a.no_physical_slack(robot);
    StaticsJson {
        contact: match a.contact {
            ContactModel::Fixed => "fixed",
            ContactModel::Wrap => "wrap",
        },
        physical: a.physical().map(|e| EquilibriumJson::new(robot, a, e)),
        no_physical_slack,
        parasitic,
        equilibria: a
            .equilibria
            .iter()
            .map(|e| EquilibriumJson::new(robot, a, e))
            .collect(),
        cables: robot.cables.iter().map(|c| c.name.as_str()).collect(),
        interference: checker.map(|c| answer_interference(c, a)),
    }
}

#[derive(Serialize)]
pub(super) struct SimJson {
    /// Settled within the scene's thresholds and position tolerance; when not, only `slack`
    /// and `error` are given.
    settled: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
    #[serde(flatten)]
    pose: Option<SimPoseJson>,
    slack: Vec<String>,
}

#[derive(Serialize)]
struct SimPoseJson {
    rpy_deg: [f64; 3],
    quaternion: [f64; 4],
    angle_deg: f64,
    tensions: Vec<f64>,
    /// The angle between the settled orientation and the statics' physical one under the
    /// simulation's contact model.
    error_deg: Option<f64>,
    steps: usize,
    /// With `[interference]`: the settled configuration's (its φ, ψ).
    #[serde(skip_serializing_if = "Option::is_none")]
    interference: Option<Vec<String>>,
}

#[derive(Serialize)]
struct QueryJson<'a> {
    p: [f64; 3],
    /// A number, or one per loop when they differ.
    delta_t: &'a crate::model::Loads,
    /// The robot's class (`under-constrained` here; [`super::held_point_lines`] writes the
    /// others').
    class: &'static str,
    statics: StaticsJson<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    statics_wrap: Option<StaticsJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sim: Option<SimJson>,
}

/// The settled pose `s` against the statics' orientation `analytic`.
pub(super) fn sim_json(
    s: &Result<crate::sim3d::Settled3, crate::sim::SimError>,
    analytic: Option<&nalgebra::Rotation3<f64>>,
    checker: Option<&Checker>,
) -> SimJson {
    let s = match s {
        Ok(s) => s,
        Err(e) => {
            let slack = e.slack().to_vec();
            return SimJson {
                settled: false,
                error: Some(e.to_string()),
                pose: None,
                slack,
            };
        }
    };
    SimJson {
        settled: true,
        error: None,
        pose: Some(SimPoseJson {
            rpy_deg: spatial::rpy(&s.config.rot_bp).map(f64::to_degrees),
            quaternion: wxyz(&s.config.rot_bp),
            angle_deg: spatial::rotation_angle(&s.config.rot_bp).to_degrees(),
            tensions: s.tensions.clone(),
            error_deg: analytic
                .map(|rot| spatial::angle_between(&s.config.rot_bp, rot).to_degrees()),
            steps: s.steps,
            interference: checker.map(|c| config_interference(c, &s.config)),
        }),
        slack: s.slack.clone(),
    }
}

/// One JSON line per δt at one P, and whether its fixed-anchor statics has a physical
/// equilibrium: `fixed[k]` and `wrap[k]` (empty for a robot without loops) are the answers
/// for the k-th δt, `sims` (with `solve --sim`) the settled poses (or why each did not settle)
/// and the simulation's contact model.
pub fn spatial_point_lines(
    robot: &SpatialRobot,
    p_b: &nalgebra::Vector3<f64>,
    fixed: &[SpatialAnswer],
    wrap: &[SpatialAnswer],
    sims: Option<(
        &[Result<crate::sim3d::Settled3, crate::sim::SimError>],
        ContactModel,
    )>,
    checker: Option<&Checker>,
) -> Result<Vec<(String, bool)>, super::ReportError> {
    fixed
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let q = QueryJson {
                p: [p_b.x, p_b.y, p_b.z],
                delta_t: &a.loads,
                class: robot.class().as_str(),
                statics: statics_json(robot, a, checker),
                statics_wrap: wrap.get(k).map(|w| statics_json(robot, w, checker)),
                sim: sims.map(|(s, contact)| {
                    let answer = match contact {
                        ContactModel::Wrap => wrap.get(k).unwrap_or(a),
                        ContactModel::Fixed => a,
                    };
                    sim_json(&s[k], answer.physical().map(|e| &e.rot_bp), checker)
                }),
            };
            let mut text = serde_json::to_string(&q)
                .map_err(|e| super::ReportError::new("stdout", e.to_string()))?;
            text.push('\n');
            Ok((text, a.physical.is_some()))
        })
        .collect()
}
