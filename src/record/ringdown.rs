//! `DIR/ringdown.rrd` of `cableloop simulate --release-from`: the MP released from one of its
//! modes, on the `sim_time` timeline, the linearised frequency in the robot view's title.

use super::columns::{Columns, Timeline};
use super::draw::{self, xy};
use super::{RecordError, Target, blueprint, save};
use crate::scene::Scene;
use crate::study::modes::RingDown;
use re_sdk_types::archetypes::Points2D;

/// Writes the recording of a release; `title` heads the robot view.
pub fn write_ringdown_recording(
    to: &Target,
    scene: &Scene,
    ring: &RingDown,
    title: &str,
) -> Result<(), RecordError> {
    let robot = &scene.robot;
    let ee_p = scene.mechanism.map(|m| m.end_effector.com_p);
    let t_max = ring
        .samples
        .iter()
        .flat_map(|s| s.tensions.iter().copied())
        .fold(1.0, f64::max);
    save(to, |rec| {
        blueprint::ringdown_blueprint(title).send(rec)?;
        draw::log_static_scene(rec, robot, &scene.path)?;
        let tension_paths: Vec<_> = (0..robot.cables.len())
            .map(|i| format!("plots/tension/t{}", i + 1))
            .collect();
        let mut cols = Columns::default();
        let mut series = |path: &str, name: &str| draw::series_style(&mut cols, path, name);
        series("plots/mode/eta", "modal coordinate η [√kg·m]");
        series("plots/theta/sim", "θ simulated [°]");
        for (path, c) in tension_paths.iter().zip(&robot.cables) {
            series(path, &format!("{} [N]", c.name));
        }
        series("plots/energy/total", "energy − energy at release [J]");
        let e0 = ring.samples.first().map_or(0.0, |s| s.energy.total());
        rec.log_static(
            "world/rest",
            &Points2D::new([xy(&ring.rest.p_b)])
                .with_labels(["P at rest"])
                .with_radii([0.008]),
        )?;
        let mp = draw::MpDrawing::new(&mut cols, "world/mp", robot, ee_p);
        draw::cable_style(&mut cols, robot);
        let cable_paths: Vec<_> = robot.cables.iter().map(draw::cable_path).collect();
        for s in &ring.samples {
            let c = &s.config;
            let t = s.time;
            mp.push(&mut cols, t, &c.p_b, (c.theta, c.phi, c.psi));
            for (i, cable) in robot.cables.iter().enumerate() {
                let line = (&cable.a_b, &s.pull_points_b[i]);
                let who = (cable_paths[i].as_str(), cable.name.as_str());
                draw::push_cable(&mut cols, who, t, line, Some(s.tensions[i]), t_max);
            }
            cols.scalar("plots/mode/eta", t, Some(s.eta));
            cols.scalar("plots/theta/sim", t, Some(c.theta.to_degrees()));
            for (path, x) in tension_paths.iter().zip(&s.tensions) {
                cols.scalar(path, t, Some(*x));
            }
            cols.scalar("plots/energy/total", t, Some(s.energy.total() - e0));
        }
        cols.send(rec, Timeline::Seconds("sim_time"))?;
        Ok(())
    })
}
