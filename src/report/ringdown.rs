//! `ringdown.csv` of `cableloop simulate --release-from`: the MP released from a mode.

use super::{ReportError, num};
use crate::model::Robot;
use crate::model::spatial::SpatialRobot;
use crate::sim::Energy;
use crate::sim3d::Config3;
use crate::solvers::spatial::rpy;
use crate::study::modes::{RingDown, RingSample};
use crate::study::spatial::SpatialAnswer;
use nalgebra::Vector3;

/// Planar columns `time_s,eta,px,py,theta_deg,phi_deg,psi_deg,t1..tn,kinetic_energy,energy`:
/// time since the release [s], the released mode's modal coordinate η = vᵀ M (q − q_rest)
/// [√kg·m], the configuration (P in frame b [m], θ, φ, ψ [deg]), the tensions [N], the kinetic
/// and the total mechanical energy [J] (see [`crate::sim::Energy`]).
pub fn ringdown_csv(robot: &Robot, ring: &RingDown) -> Result<Vec<u8>, ReportError> {
    let config = ["px", "py", "theta_deg", "phi_deg", "psi_deg"].map(String::from);
    let values = |s: &RingSample| {
        let c = &s.config;
        vec![
            c.p_b.x,
            c.p_b.y,
            c.theta.to_degrees(),
            c.phi.to_degrees(),
            c.psi.to_degrees(),
        ]
    };
    let samples = ring.samples.iter().map(|s| row(s, values(s)));
    table(&config, robot.cables.len(), samples)
}

/// Spatial columns `time_s,eta,px,py,pz,roll_deg,pitch_deg,yaw_deg,<loop>_phi_deg…,
/// <loop>_psi_deg…,t1..tn,kinetic_energy,energy`: as in the plane, the support's orientation
/// as roll, pitch, yaw about the fixed x, y, z axes (`solve`'s `rpy_deg`) and each loop's drum
/// and end-effector angle relative to the support.
pub fn spatial_ringdown_csv(
    robot: &SpatialRobot,
    ring: &RingDown<SpatialAnswer, Config3, Vector3<f64>>,
) -> Result<Vec<u8>, ReportError> {
    let mut config: Vec<String> = ["px", "py", "pz", "roll_deg", "pitch_deg", "yaw_deg"]
        .map(String::from)
        .to_vec();
    config.extend(robot.loops.iter().map(|l| format!("{}_phi_deg", l.name)));
    config.extend(robot.loops.iter().map(|l| format!("{}_psi_deg", l.name)));
    let samples = ring.samples.iter().map(|s| {
        let c = &s.config;
        let mut v = vec![c.p_b.x, c.p_b.y, c.p_b.z];
        v.extend(rpy(&c.rot_bp).map(f64::to_degrees));
        v.extend(c.phi.iter().chain(&c.psi).map(|a| a.to_degrees()));
        row(s, v)
    });
    table(&config, robot.cables.len(), samples)
}

/// One instant: time, η, the configuration's values, tensions, energy.
type Row<'a> = (f64, f64, Vec<f64>, &'a [f64], &'a Energy);

fn row<C, V>(s: &RingSample<C, V>, config: Vec<f64>) -> Row<'_> {
    (s.time, s.eta, config, &s.tensions, &s.energy)
}

fn table<'a>(
    config: &[String],
    cables: usize,
    samples: impl Iterator<Item = Row<'a>>,
) -> Result<Vec<u8>, ReportError> {
    write(config, cables, samples).map_err(|e| ReportError::new("ringdown.csv", e))
}

fn write<'a>(
    config: &[String],
    cables: usize,
    samples: impl Iterator<Item = Row<'a>>,
) -> Result<Vec<u8>, csv::Error> {
    let mut header: Vec<String> = ["time_s", "eta"].map(String::from).to_vec();
    header.extend(config.iter().cloned());
    header.extend((1..=cables).map(|i| format!("t{i}")));
    header.extend(["kinetic_energy", "energy"].map(String::from));
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    for (time, eta, values, tensions, energy) in samples {
        let mut row = vec![num(Some(time)), num(Some(eta))];
        row.extend(values.iter().map(|v| num(Some(*v))));
        row.extend(tensions.iter().map(|t| num(Some(*t))));
        row.push(num(Some(energy.kinetic)));
        row.push(num(Some(energy.total())));
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
