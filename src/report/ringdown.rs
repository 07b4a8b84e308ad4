//! `ringdown.csv` of `cableloop simulate --release-from`: the MP released from a mode.

use super::{ReportError, num};
use crate::model::Robot;
use crate::study::modes::RingDown;

/// Columns `time_s,eta,px,py,theta_deg,phi_deg,psi_deg,t1..tn,kinetic_energy,energy`: time since
/// the release [s], the released mode's modal coordinate η = vᵀ M (q − q_rest) [√kg·m], the
/// configuration (P in frame b [m], θ, φ, ψ [deg]), the tensions [N], the kinetic and the total
/// mechanical energy [J] (see [`crate::sim::Energy`]).
pub fn ringdown_csv(robot: &Robot, ring: &RingDown) -> Result<Vec<u8>, ReportError> {
    rows(robot, ring).map_err(|e| ReportError::new("ringdown.csv", e))
}

fn rows(robot: &Robot, ring: &RingDown) -> Result<Vec<u8>, csv::Error> {
    let mut header: Vec<String> = [
        "time_s",
        "eta",
        "px",
        "py",
        "theta_deg",
        "phi_deg",
        "psi_deg",
    ]
    .map(String::from)
    .to_vec();
    header.extend((1..=robot.cables.len()).map(|i| format!("t{i}")));
    header.extend(["kinetic_energy", "energy"].map(String::from));
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    for s in &ring.samples {
        let c = &s.config;
        let mut row = vec![
            num(Some(s.time)),
            num(Some(s.eta)),
            num(Some(c.p_b.x)),
            num(Some(c.p_b.y)),
            num(Some(c.theta.to_degrees())),
            num(Some(c.phi.to_degrees())),
            num(Some(c.psi.to_degrees())),
        ];
        row.extend(s.tensions.iter().map(|t| num(Some(*t))));
        row.push(num(Some(s.energy.kinetic)));
        row.push(num(Some(s.energy.total())));
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
