//! `DIR/dynamic.rrd` of `cableloop simulate`: the timed run on the `sim_time` timeline.

use super::draw::{self, xy};
use super::{RecordError, blueprint, save_atomic};
use crate::report::sketch::sketch;
use crate::scene::Scene;
use crate::study::DynamicStudy;
use rerun::{Color, Points2D, Scalars, SeriesLines};
use std::path::Path;

/// Writes the recording of a dynamic run.
pub fn write_dynamic_recording(
    path: &Path,
    scene: &Scene,
    dynamic: &DynamicStudy,
) -> Result<(), RecordError> {
    let samples = &dynamic.samples;
    let model = dynamic.contact.statics_name();
    let robot = &scene.robot;
    let ee_p = scene.mechanism.map(|m| m.end_effector.com_p);
    let t_max = samples
        .iter()
        .flat_map(|s| s.row.tensions.iter().copied())
        .fold(1.0, f64::max);
    save_atomic(path, |rec| {
        blueprint::dynamic_blueprint()
            .send(rec, rerun::blueprint::BlueprintActivation::default())?;
        draw::log_static_scene(rec, robot, &scene.path)?;
        let series =
            |path: &str, name: &str| rec.log_static(path, &SeriesLines::new().with_names([name]));
        series("plots/theta/sim", "θ simulated [°]")?;
        series(
            "plots/theta/approach1_quasi_static",
            &format!("θm1 at the measured P ({model}) [°]"),
        )?;
        series(
            "plots/theta/approach1_natural",
            &format!("θn1 at the measured P ({model}) [°]"),
        )?;
        for (i, c) in robot.cables.iter().enumerate() {
            series(
                &format!("plots/tension/t{}", i + 1),
                &format!("{} [N]", c.name),
            )?;
        }
        series("plots/tension/delta_t", "δt measured [N]")?;
        series("plots/ee/psi", "ψ measured [°]")?;
        series("plots/ee/psi_cmd", "ψ commanded [°]")?;
        for d in samples.iter() {
            let r = &d.row;
            let c = &r.config;
            rec.set_duration_secs("sim_time", r.time);
            let s = sketch(robot, ee_p, &c.p_b, c.theta, c.phi, c.psi);
            draw::log_mp(rec, "world/mp", &s)?;
            for (i, cable) in robot.cables.iter().enumerate() {
                draw::log_cable(
                    rec,
                    &cable.name,
                    &cable.a_b,
                    &r.pull_points_b[i],
                    Some(r.tensions[i]),
                    t_max,
                )?;
            }
            rec.log(
                "world/p_cmd",
                &Points2D::new([xy(&r.p_cmd_b)])
                    .with_labels(["p"])
                    .with_colors([Color::from_rgb(255, 80, 80)])
                    .with_radii([0.01]),
            )?;
            let scalar = |path: &str, v: Option<f64>| match v.filter(|x| x.is_finite()) {
                Some(x) => rec.log(path, &Scalars::new([x])),
                None => Ok(()),
            };
            scalar("plots/theta/sim", Some(c.theta.to_degrees()))?;
            scalar(
                "plots/theta/approach1_quasi_static",
                d.thetam1.map(f64::to_degrees),
            )?;
            scalar(
                "plots/theta/approach1_natural",
                d.thetan1.map(f64::to_degrees),
            )?;
            for (i, t) in r.tensions.iter().enumerate() {
                scalar(&format!("plots/tension/t{}", i + 1), Some(*t))?;
            }
            scalar("plots/tension/delta_t", Some(r.delta_t_measured))?;
            scalar("plots/ee/psi", Some(c.psi.to_degrees()))?;
            scalar("plots/ee/psi_cmd", Some(r.psi_cmd.to_degrees()))?;
        }
        Ok(())
    })
}
