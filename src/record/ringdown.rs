//! `DIR/ringdown.rrd` of `cableloop simulate --release-from`: the MP released from one of its
//! modes, on the `sim_time` timeline, the linearised frequency in the robot view's title.

use super::columns::{Columns, Timeline};
use super::draw::{self, xy};
use super::plot::{Model, Plot, Series, model_color};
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
    let e0 = ring.samples.first().map_or(0.0, |s| s.energy.total());
    let times =
        |f: &dyn Fn(&crate::study::modes::RingSample) -> Option<f64>| -> Vec<(f64, Option<f64>)> {
            ring.samples.iter().map(|s| (s.time, f(s))).collect()
        };
    let sim = model_color(Model::Sim);
    let eta = Plot::new("modal coordinate η", "/plots/mode").with(Series::new(
        "plots/mode/eta",
        "modal coordinate η [√kg·m]",
        sim,
        times(&|s| Some(s.eta)),
    ));
    let theta = Plot::new("θ [°]", "/plots/theta").with(Series::new(
        "plots/theta/sim",
        "θ simulated [°]",
        sim,
        times(&|s| Some(s.config.theta.to_degrees())),
    ));
    let tensions = super::plot::tensions(robot.cables.iter().enumerate().map(|(i, c)| {
        (
            format!("plots/tension/t{}", i + 1),
            c.name.clone(),
            times(&|s| Some(s.tensions[i])),
        )
    }));
    let energy = Plot::new("energy [J]", "/plots/energy").with(Series::new(
        "plots/energy/total",
        "energy − energy at release [J]",
        sim,
        times(&|s| Some(s.energy.total() - e0)),
    ));
    let plots = [eta, theta, tensions, energy];
    let bounds = draw::view_bounds(robot, &scene.path);
    save(to, |rec| {
        blueprint::ringdown_blueprint(title, &plots, bounds).send(rec)?;
        draw::log_static_scene(rec, robot, &scene.path)?;
        let mut cols = Columns::default();
        for p in &plots {
            p.log(&mut cols);
        }
        rec.log_static(
            "world/rest",
            &Points2D::new([xy(&ring.rest.p_b)])
                .with_labels(["P at rest"])
                .with_radii([0.008]),
        )?;
        let mp = draw::MpDrawing::new(&mut cols, "world/mp", robot, ee_p);
        draw::cable_style(&mut cols, robot);
        for s in &ring.samples {
            let pulls = (s.pull_points_b.as_slice(), s.tensions.as_slice());
            mp.push_simulated(&mut cols, robot, s.time, &s.config, pulls, t_max);
        }
        cols.send(rec, Timeline::Seconds("sim_time"))?;
        Ok(())
    })
}
