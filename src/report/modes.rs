//! The JSON lines of `cableloop modes`: one object per queried point and δt.
//!
//! Both dimensions share the modal fields (`taut`, `stable`, `slack`, `frequencies_hz`,
//! `damping_ratios`, `modes`, `coordinates`); the pose fields are the dimension's: `theta_deg`
//! in the plane, `rpy_deg`, `quaternion` and `angle_deg` of the support in space (as
//! `solve`'s JSON has them).

use super::deg;
use super::spatial_json::wxyz;
use crate::model::spatial::SpatialRobot;
use crate::sim3d::Config3;
use crate::solvers::modes::Modes;
use crate::solvers::spatial;
use crate::study::modes::ModeAnswer;
use crate::study::spatial::SpatialAnswer;
use serde::Serialize;

#[derive(Serialize)]
struct ModalJson<'a> {
    taut: bool,
    stable: bool,
    slack: &'a [String],
    frequencies_hz: Option<Vec<f64>>,
    damping_ratios: Option<Vec<f64>>,
    modes: Option<Vec<Vec<f64>>>,
    coordinates: &'a [String],
}

impl<'a> ModalJson<'a> {
    /// `taut`: the physical equilibrium exists; `slack`: the cables the pose reports slack.
    fn new(
        taut: bool,
        stable: bool,
        slack: &'a [String],
        modes: Option<&Modes>,
        coordinates: &'a [String],
    ) -> Self {
        Self {
            taut,
            stable,
            slack,
            frequencies_hz: modes.map(|m| m.frequencies_hz()),
            damping_ratios: modes.map(|m| m.damping_ratio.clone()),
            modes: modes.map(|m| {
                (0..m.omega.len())
                    .map(|i| m.shape_unit(i).as_slice().to_vec())
                    .collect()
            }),
            coordinates,
        }
    }
}

#[derive(Serialize)]
struct ModesJson<'a> {
    p: [f64; 2],
    delta_t: f64,
    contact: String,
    theta_deg: Option<f64>,
    #[serde(flatten)]
    modal: ModalJson<'a>,
}

/// One JSON object for a planar pose: the equilibrium (θ, taut, stable, slack cables), then
/// the natural frequencies in ascending order [Hz], each mode's damping ratio and its shape
/// over `coordinates` (scaled so that its largest component is +1), `null` where the pose has
/// no taut, stable equilibrium.
pub fn mode_json(a: &ModeAnswer) -> String {
    let e = a.pose.equilibrium();
    let modal = ModalJson::new(
        e.is_some(),
        e.is_some_and(|e| e.stable),
        &a.pose.slack,
        a.modes.as_ref(),
        &a.coordinates,
    );
    let json = ModesJson {
        p: [a.pose.p_b.x, a.pose.p_b.y],
        delta_t: a.pose.delta_t,
        contact: a.contact.to_string(),
        theta_deg: deg(a.pose.theta1()),
        modal,
    };
    serde_json::to_string(&json).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

#[derive(Serialize)]
struct SpatialModesJson<'a> {
    p: [f64; 3],
    /// A number, or one per loop when they differ.
    delta_t: &'a crate::model::Loads,
    contact: String,
    rpy_deg: Option<[f64; 3]>,
    quaternion: Option<[f64; 4]>,
    angle_deg: Option<f64>,
    #[serde(flatten)]
    modal: ModalJson<'a>,
}

/// One JSON object for a spatial pose, the fields of [`mode_json`] with the support's
/// orientation as `solve` gives it (`rpy_deg`, `quaternion` [w, x, y, z], `angle_deg`) in
/// place of θ, and the coordinates (`px` … `wz`, `<loop>_phi`, `<loop>_psi`).
pub fn spatial_mode_json(robot: &SpatialRobot, a: &ModeAnswer<SpatialAnswer, Config3>) -> String {
    let e = a.pose.physical();
    let slack = a.pose.no_physical_slack(robot).unwrap_or_default();
    let rot = e.map(|e| e.rot_bp);
    let modal = ModalJson::new(
        e.is_some(),
        e.is_some(),
        &slack,
        a.modes.as_ref(),
        &a.coordinates,
    );
    let json = SpatialModesJson {
        p: [a.pose.p_b.x, a.pose.p_b.y, a.pose.p_b.z],
        delta_t: &a.pose.loads,
        contact: a.contact.to_string(),
        rpy_deg: rot.map(|r| spatial::rpy(&r).map(f64::to_degrees)),
        quaternion: rot.as_ref().map(wxyz),
        angle_deg: rot.map(|r| spatial::rotation_angle(&r).to_degrees()),
        modal,
    };
    serde_json::to_string(&json).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}
