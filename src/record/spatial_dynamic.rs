//! `DIR/dynamic.rrd` of `cableloop simulate` on a spatial scene: the timed run in a 3-D view
//! on the `sim_time` timeline, with the plots beside it.
//!
//! Entity tree (frame b, metres), as in the run's recording ([`super::spatial`]):
//! - `world`, `world/frame/exits`, `world/path`, `world/path/via` — static;
//! - `world/p_cmd` — the commanded P;
//! - `world/mp/{support,com,drums,end_effectors}` — the simulated MP, its drums and
//!   end-effectors turning;
//! - `world/cables/<name>` — coloured by tension;
//! - `world/ghosts/statics` — the statics' physical equilibrium at the measured P under the
//!   run's δt (the quasi-static pose);
//! - `plots/orientation/{from_statics,parasitic_sim}`, `plots/tension/<name>`,
//!   `plots/ee/<loop>/{psi,psi_cmd}` — scalars, sent column-wise.

use super::columns::{Columns, Timeline};
use super::draw::GHOST1;
use super::plot::{Model, Plot, Series, model_color};
use super::spatial::{log_cables, log_config, log_static_scene, p3, robot_beside, support_polygon};
use super::{RecordError, Target, save};
use crate::scene::SpatialScene;
use crate::solvers::spatial;
use crate::study::{DynamicSample, DynamicStudy3};
use re_sdk_types::archetypes::{LineStrips3D, Points3D};
use re_sdk_types::components::Color;

/// Writes the recording of a spatial dynamic run.
pub fn write_spatial_dynamic_recording(
    to: &Target,
    scene: &SpatialScene,
    study: &DynamicStudy3,
) -> Result<(), RecordError> {
    let robot = &scene.robot;
    let model = match study.contact {
        crate::model::ContactModel::Fixed => "spatial statics, fixed anchors",
        crate::model::ContactModel::Wrap => "spatial statics, drum model",
    };
    let samples = &study.samples;
    let t_max = samples
        .iter()
        .flat_map(|s| s.row.tensions.iter().copied())
        .fold(1.0, f64::max);
    let loops = !robot.loops.is_empty();
    type Sample =
        DynamicSample<nalgebra::Rotation3<f64>, crate::sim3d::Config3, nalgebra::Vector3<f64>>;
    let times = |f: &dyn Fn(&Sample) -> Option<f64>| -> Vec<(f64, Option<f64>)> {
        samples.iter().map(|d| (d.row.time, f(d))).collect()
    };
    let angle = |d: &Sample, o: Option<nalgebra::Rotation3<f64>>| {
        o.map(|o| spatial::angle_between(&d.row.config.rot_bp, &o).to_degrees())
    };
    let statics = match study.contact {
        crate::model::ContactModel::Fixed => Model::Fixed,
        crate::model::ContactModel::Wrap => Model::Drum,
    };
    let mut orientation =
        Plot::new("orientation: rotation angle [°]", "/plots/orientation").with(Series::new(
            "plots/orientation/from_statics",
            format!("from the quasi-static pose at the measured P ({model})"),
            model_color(statics),
            times(&|d| angle(d, d.loaded)),
        ));
    if loops {
        orientation = orientation.with(Series::new(
            "plots/orientation/parasitic_sim",
            format!("from the natural pose at the measured P ({model})"),
            model_color(Model::Sim),
            times(&|d| angle(d, d.natural)),
        ));
    }
    let tensions = super::plot::tensions(robot.cables.iter().enumerate().map(|(i, c)| {
        (
            format!("plots/tension/{}", c.name),
            c.name.clone(),
            times(&|d| Some(d.row.tensions[i])),
        )
    }));
    let mut plots = vec![orientation, tensions];
    if loops {
        let mut ee = Plot::new("end-effector ψ [°]", "/plots/ee");
        for (j, lp) in robot.loops.iter().enumerate() {
            let n = &lp.name;
            ee = ee
                .with(Series::new(
                    format!("plots/ee/{n}/psi"),
                    format!("{n} ψ measured"),
                    model_color(Model::Sim),
                    times(&|d| Some(d.row.config.psi[j].to_degrees())),
                ))
                .with(Series::new(
                    format!("plots/ee/{n}/psi_cmd"),
                    format!("{n} ψ commanded"),
                    model_color(Model::Approach2),
                    times(&|d| Some(d.row.psi_cmd[j].to_degrees())),
                ));
        }
        plots.push(ee);
    }
    save(to, |rec| {
        let views = plots.iter().map(|p| p.view().into()).collect();
        robot_beside(super::spatial::robot_eye(scene), views, "sim_time").send(rec)?;
        log_static_scene(rec, scene)?;
        let mut cols = Columns::default();
        for p in &plots {
            p.log(&mut cols);
        }
        for d in samples {
            let r = &d.row;
            let c = &r.config;
            let t = r.time;
            rec.set_duration_secs("sim_time", t);
            rec.log(
                "world/p_cmd",
                &Points3D::new([p3(&r.p_cmd_b)])
                    .with_labels(["p"])
                    .with_colors([Color::from_rgb(255, 80, 80)])
                    .with_radii([0.01]),
            )?;
            log_config(rec, scene, c)?;
            log_cables(rec, scene, &r.pull_points_b, &r.tensions, t_max)?;
            if let Some(q) = d.loaded {
                rec.log(
                    "world/ghosts/statics",
                    &LineStrips3D::new([support_polygon(scene, &c.p_b, &q)])
                        .with_colors([Color::from_unmultiplied_rgba(
                            GHOST1[0], GHOST1[1], GHOST1[2], GHOST1[3],
                        )])
                        .with_radii([0.003]),
                )?;
            }
        }
        cols.send(rec, Timeline::Seconds("sim_time"))?;
        Ok(())
    })
}
