//! `DIR/ringdown.rrd` of `cableloop simulate --release-from`: the MP released from one of its
//! modes, on the `sim_time` timeline, the linearised frequency in the robot view's title.

use super::draw::{self, xy};
use super::{RecordError, blueprint, save_atomic};
use crate::report::sketch::sketch;
use crate::scene::Scene;
use crate::study::modes::RingDown;
use rerun::{Points2D, Scalars, SeriesLines};
use std::path::Path;

/// Writes the recording of a release; `title` heads the robot view.
pub fn write_ringdown_recording(
    path: &Path,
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
    save_atomic(path, |rec| {
        blueprint::ringdown_blueprint(title)
            .send(rec, rerun::blueprint::BlueprintActivation::default())?;
        draw::log_static_scene(rec, robot, &scene.path)?;
        let series =
            |path: &str, name: &str| rec.log_static(path, &SeriesLines::new().with_names([name]));
        series("plots/mode/eta", "modal coordinate η [√kg·m]")?;
        series("plots/theta/sim", "θ simulated [°]")?;
        for (i, c) in robot.cables.iter().enumerate() {
            series(
                &format!("plots/tension/t{}", i + 1),
                &format!("{} [N]", c.name),
            )?;
        }
        series("plots/energy/total", "energy − energy at release [J]")?;
        let e0 = ring.samples.first().map_or(0.0, |s| s.energy.total());
        rec.log_static(
            "world/rest",
            &Points2D::new([xy(&ring.rest.p_b)])
                .with_labels(["P at rest"])
                .with_radii([0.008]),
        )?;
        for s in &ring.samples {
            let c = &s.config;
            rec.set_duration_secs("sim_time", s.time);
            let sk = sketch(robot, ee_p, &c.p_b, c.theta, c.phi, c.psi);
            draw::log_mp(rec, "world/mp", &sk)?;
            for (i, cable) in robot.cables.iter().enumerate() {
                draw::log_cable(
                    rec,
                    &cable.name,
                    &cable.a_b,
                    &s.pull_points_b[i],
                    Some(s.tensions[i]),
                    t_max,
                )?;
            }
            rec.log("plots/mode/eta", &Scalars::new([s.eta]))?;
            rec.log("plots/theta/sim", &Scalars::new([c.theta.to_degrees()]))?;
            for (i, t) in s.tensions.iter().enumerate() {
                rec.log(format!("plots/tension/t{}", i + 1), &Scalars::new([*t]))?;
            }
            rec.log("plots/energy/total", &Scalars::new([s.energy.total() - e0]))?;
        }
        Ok(())
    })
}
