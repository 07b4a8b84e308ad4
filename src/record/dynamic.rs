//! `DIR/dynamic.rrd` of `cableloop simulate`: the timed run on the `sim_time` timeline.

use super::columns::{Columns, Timeline};
use super::draw::{self, xy};
use super::{RecordError, Target, blueprint, save};
use crate::scene::Scene;
use crate::study::DynamicStudy;
use re_sdk_types::archetypes::Points2D;
use re_sdk_types::components::Color;

/// Writes the recording of a dynamic run.
pub fn write_dynamic_recording(
    to: &Target,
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
    save(to, |rec| {
        blueprint::dynamic_blueprint().send(rec)?;
        draw::log_static_scene(rec, robot, &scene.path)?;
        let tension_paths: Vec<_> = (0..robot.cables.len())
            .map(|i| format!("plots/tension/t{}", i + 1))
            .collect();
        let mut cols = Columns::default();
        let mut series = |path: &str, name: &str| draw::series_style(&mut cols, path, name);
        series("plots/theta/sim", "θ simulated [°]");
        series(
            "plots/theta/approach1_quasi_static",
            &format!("θm1 at the measured P ({model}) [°]"),
        );
        series(
            "plots/theta/approach1_natural",
            &format!("θn1 at the measured P ({model}) [°]"),
        );
        for (path, c) in tension_paths.iter().zip(&robot.cables) {
            series(path, &format!("{} [N]", c.name));
        }
        series("plots/tension/delta_t", "δt measured [N]");
        series("plots/ee/psi", "ψ measured [°]");
        series("plots/ee/psi_cmd", "ψ commanded [°]");
        let mp = draw::MpDrawing::new(&mut cols, "world/mp", robot, ee_p);
        draw::cable_style(&mut cols, robot);
        cols.style(
            "world/p_cmd",
            &Points2D::update_fields()
                .with_labels(["p"])
                .with_colors([Color::from_rgb(255, 80, 80)])
                .with_radii([0.01]),
        );
        let cable_paths: Vec<_> = robot.cables.iter().map(draw::cable_path).collect();
        for d in samples.iter() {
            let r = &d.row;
            let c = &r.config;
            let t = r.time;
            mp.push(&mut cols, t, &c.p_b, (c.theta, c.phi, c.psi));
            for (i, cable) in robot.cables.iter().enumerate() {
                let line = (&cable.a_b, &r.pull_points_b[i]);
                let who = (cable_paths[i].as_str(), cable.name.as_str());
                draw::push_cable(&mut cols, who, t, line, Some(r.tensions[i]), t_max);
            }
            cols.point("world/p_cmd", t, xy(&r.p_cmd_b));
            let deg = |v: Option<f64>| v.map(f64::to_degrees);
            cols.scalar("plots/theta/sim", t, Some(c.theta.to_degrees()));
            cols.scalar("plots/theta/approach1_quasi_static", t, deg(d.thetam1));
            cols.scalar("plots/theta/approach1_natural", t, deg(d.thetan1));
            for (path, x) in tension_paths.iter().zip(&r.tensions) {
                cols.scalar(path, t, Some(*x));
            }
            cols.scalar("plots/tension/delta_t", t, Some(r.delta_t_measured));
            cols.scalar("plots/ee/psi", t, Some(c.psi.to_degrees()));
            cols.scalar("plots/ee/psi_cmd", t, Some(r.psi_cmd.to_degrees()));
        }
        cols.send(rec, Timeline::Seconds("sim_time"))?;
        Ok(())
    })
}
