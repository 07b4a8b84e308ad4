//! `DIR/dynamic.rrd` of `cableloop simulate`: the timed run on the `sim_time` timeline.

use super::columns::{Columns, Timeline};
use super::draw::{self, xy};
use super::plot::{GREY, Model, Plot, Series, model_color};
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
    let statics = match dynamic.contact {
        crate::model::ContactModel::Fixed => Model::Fixed,
        crate::model::ContactModel::Wrap => Model::Drum,
    };
    let times =
        |f: &dyn Fn(&crate::study::DynamicSample) -> Option<f64>| -> Vec<(f64, Option<f64>)> {
            samples.iter().map(|d| (d.row.time, f(d))).collect()
        };
    let deg = |v: Option<f64>| v.map(f64::to_degrees);
    let theta = Plot::new("θ [°]", "/plots/theta")
        .with(Series::new(
            "plots/theta/sim",
            "θ simulated [°]",
            model_color(Model::Sim),
            times(&|d| Some(d.row.config.theta.to_degrees())),
        ))
        .with(Series::new(
            "plots/theta/approach1_quasi_static",
            format!("θm1 at the measured P ({model}) [°]"),
            model_color(statics),
            times(&|d| deg(d.loaded)),
        ))
        .with(Series::new(
            "plots/theta/approach1_natural",
            format!("θn1 at the measured P ({model}) [°]"),
            GREY,
            times(&|d| deg(d.natural)),
        ));
    let tensions = super::plot::tensions(robot.cables.iter().enumerate().map(|(i, c)| {
        (
            format!("plots/tension/t{}", i + 1),
            c.name.clone(),
            times(&|d| Some(d.row.tensions[i])),
        )
    }))
    .with(Series::new(
        "plots/tension/delta_t",
        "δt measured [N]",
        model_color(Model::Sim),
        times(&|d| Some(d.row.delta_t_measured[0])),
    ));
    let ee = Plot::new("end-effector ψ [°]", "/plots/ee")
        .with(Series::new(
            "plots/ee/psi",
            "ψ measured [°]",
            model_color(Model::Sim),
            times(&|d| Some(d.row.config.psi.to_degrees())),
        ))
        .with(Series::new(
            "plots/ee/psi_cmd",
            "ψ commanded [°]",
            model_color(Model::Approach2),
            times(&|d| Some(d.row.psi_cmd[0].to_degrees())),
        ));
    let plots = [theta, tensions, ee];
    let bounds = draw::view_bounds(robot, &scene.path);
    save(to, |rec| {
        blueprint::dynamic_blueprint(&plots, bounds).send(rec)?;
        draw::log_static_scene(rec, robot, &scene.path)?;
        let mut cols = Columns::default();
        for p in &plots {
            p.log(&mut cols);
        }
        let mp = draw::MpDrawing::new(&mut cols, "world/mp", robot, ee_p);
        draw::cable_style(&mut cols, robot);
        cols.style(
            "world/p_cmd",
            &Points2D::update_fields()
                .with_labels(["p"])
                .with_colors([Color::from_rgb(255, 80, 80)])
                .with_radii([0.01]),
        );
        for d in samples.iter() {
            let r = &d.row;
            let pulls = (r.pull_points_b.as_slice(), r.tensions.as_slice());
            mp.push_simulated(&mut cols, robot, r.time, &r.config, pulls, t_max);
            cols.point("world/p_cmd", r.time, xy(&r.p_cmd_b));
        }
        cols.send(rec, Timeline::Seconds("sim_time"))?;
        Ok(())
    })
}
