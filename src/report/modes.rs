//! The JSON lines of `cableloop modes`: one object per queried point and δt.

use super::deg;
use crate::model::dynamics::COORDINATES;
use crate::study::modes::ModeAnswer;
use serde::Serialize;

#[derive(Serialize)]
struct ModesJson<'a> {
    p: [f64; 2],
    delta_t: f64,
    contact: String,
    theta_deg: Option<f64>,
    taut: bool,
    stable: bool,
    slack: &'a [String],
    frequencies_hz: Option<Vec<f64>>,
    damping_ratios: Option<Vec<f64>>,
    modes: Option<Vec<Vec<f64>>>,
    coordinates: [&'static str; 5],
}

/// One JSON object for a pose: the equilibrium (θ, taut, stable, slack cables), then the
/// natural frequencies in ascending order [Hz], each mode's damping ratio and its shape over
/// `coordinates` (scaled so that its largest component is +1), `null` where the pose has no
/// taut, stable equilibrium.
pub fn mode_json(a: &ModeAnswer) -> String {
    let e = a.pose.equilibrium();
    let modes = a.modes.as_ref();
    let json = ModesJson {
        p: [a.pose.p_b.x, a.pose.p_b.y],
        delta_t: a.pose.delta_t,
        contact: a.contact.to_string(),
        theta_deg: deg(a.pose.theta1()),
        taut: e.is_some(),
        stable: e.is_some_and(|e| e.stable),
        slack: &a.pose.slack,
        frequencies_hz: modes.map(|m| m.frequencies_hz().to_vec()),
        damping_ratios: modes.map(|m| m.damping_ratio.to_vec()),
        modes: modes.map(|m| (0..5).map(|i| m.shape_unit(i).to_vec()).collect()),
        coordinates: COORDINATES,
    };
    serde_json::to_string(&json).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}
