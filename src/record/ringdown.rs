//! `DIR/ringdown.rrd` of `cableloop simulate --release-from`: the MP released from one of its
//! modes, on the `sim_time` timeline, the linearised frequency in the robot view's title;
//! planar (a 2-D view) or spatial (a 3-D view, the entity tree of the spatial run's
//! recording: `world/mp/…`, `world/cables/<name>`, `world/rest`).

use super::columns::{Columns, Timeline};
use super::draw::{self, xy};
use super::plot::{Model, Plot, Series, model_color};
use super::spatial;
use super::{RecordError, Target, blueprint, save};
use crate::scene::{Scene, SpatialScene};
use crate::sim3d::Config3;
use crate::solvers::spatial::angle_between;
use crate::study::modes::{RingDown, RingSample};
use crate::study::spatial::SpatialAnswer;
use nalgebra::Vector3;
use re_sdk_types::archetypes::{Points2D, Points3D};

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
    let times = |f: &dyn Fn(&RingSample) -> Option<f64>| -> Vec<(f64, Option<f64>)> {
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

/// Writes the recording of a spatial release: the MP in the 3-D view headed `title`, the
/// modal coordinate, the support's rotation angle from its settled orientation, the tensions
/// and the energy beside it, on `sim_time`.
pub fn write_spatial_ringdown_recording(
    to: &Target,
    scene: &SpatialScene,
    ring: &RingDown<SpatialAnswer, Config3, Vector3<f64>>,
    title: &str,
) -> Result<(), RecordError> {
    let robot = &scene.robot;
    let t_max = ring
        .samples
        .iter()
        .flat_map(|s| s.tensions.iter().copied())
        .fold(1.0, f64::max);
    let e0 = ring.samples.first().map_or(0.0, |s| s.energy.total());
    type Sample = RingSample<Config3, Vector3<f64>>;
    let times = |f: &dyn Fn(&Sample) -> f64| -> Vec<(f64, Option<f64>)> {
        ring.samples.iter().map(|s| (s.time, Some(f(s)))).collect()
    };
    let sim = model_color(Model::Sim);
    let eta = Plot::new("modal coordinate η", "/plots/mode").with(Series::new(
        "plots/mode/eta",
        "modal coordinate η [√kg·m]",
        sim,
        times(&|s| s.eta),
    ));
    let rest = ring.rest.rot_bp;
    let angle =
        Plot::new("support's rotation from rest [°]", "/plots/orientation").with(Series::new(
            "plots/orientation/from_rest",
            "rotation angle from the settled orientation [°]",
            sim,
            times(&|s| angle_between(&s.config.rot_bp, &rest).to_degrees()),
        ));
    let tensions = super::plot::tensions(robot.cables.iter().enumerate().map(|(i, c)| {
        (
            format!("plots/tension/{}", c.name),
            c.name.clone(),
            times(&|s| s.tensions[i]),
        )
    }));
    let energy = Plot::new("energy [J]", "/plots/energy").with(Series::new(
        "plots/energy/total",
        "energy − energy at release [J]",
        sim,
        times(&|s| s.energy.total() - e0),
    ));
    let plots = [eta, angle, tensions, energy];
    save(to, |rec| {
        let views = plots.iter().map(|p| p.view().into()).collect();
        spatial::robot_titled_beside(title, spatial::robot_eye(scene), views, "sim_time")
            .send(rec)?;
        spatial::log_static_scene(rec, scene)?;
        let mut cols = Columns::default();
        for p in &plots {
            p.log(&mut cols);
        }
        rec.log_static(
            "world/rest",
            // No label: P at rest sits on the via point, whose label it would cover.
            &Points3D::new([spatial::p3(&ring.rest.p_b)]).with_radii([0.008]),
        )?;
        for s in &ring.samples {
            let c = &s.config;
            rec.set_duration_secs("sim_time", s.time);
            spatial::log_config(rec, scene, c)?;
            spatial::log_cables(rec, scene, &s.pull_points_b, &s.tensions, t_max)?;
        }
        cols.send(rec, Timeline::Seconds("sim_time"))?;
        Ok(())
    })
}
