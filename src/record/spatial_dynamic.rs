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

use super::blueprint::{Blueprint, View};
use super::columns::{Columns, Timeline};
use super::draw::{GHOST1, series_style};
use super::spatial::{log_cables, log_mp, log_static_scene, p3, robot_beside, support_polygon};
use super::{RecordError, Target, save};
use crate::scene::SpatialScene;
use crate::solvers::spatial;
use crate::study::spatial_dynamic::SpatialDynamicStudy;
use re_sdk_types::archetypes::{LineStrips3D, Points3D};
use re_sdk_types::components::Color;

/// The blueprint: the 3-D view beside the orientation, the tensions and (with loops) the
/// end-effectors' rotations.
fn blueprint(loops: bool, eye: ([f32; 3], [f32; 3])) -> Blueprint {
    let mut plots = vec![
        View::time_series("orientation: rotation angle [°]")
            .origin("/plots/orientation")
            .into(),
        View::time_series("tensions [N]")
            .origin("/plots/tension")
            .into(),
    ];
    if loops {
        plots.push(
            View::time_series("end-effector ψ [°]")
                .origin("/plots/ee")
                .into(),
        );
    }
    robot_beside(eye, plots, "sim_time")
}

/// Writes the recording of a spatial dynamic run.
pub fn write_spatial_dynamic_recording(
    to: &Target,
    scene: &SpatialScene,
    study: &SpatialDynamicStudy,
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
    save(to, |rec| {
        blueprint(loops, super::spatial::eye(scene, &scene.via_b)).send(rec)?;
        log_static_scene(rec, scene)?;
        let mut cols = Columns::default();
        series_style(
            &mut cols,
            "plots/orientation/from_statics",
            &format!("from the quasi-static pose at the measured P ({model})"),
        );
        if loops {
            series_style(
                &mut cols,
                "plots/orientation/parasitic_sim",
                &format!("from the natural pose at the measured P ({model})"),
            );
        }
        for c in &robot.cables {
            series_style(
                &mut cols,
                &format!("plots/tension/{}", c.name),
                &format!("{} [N]", c.name),
            );
        }
        for lp in &robot.loops {
            let n = &lp.name;
            series_style(
                &mut cols,
                &format!("plots/ee/{n}/psi"),
                &format!("{n} ψ measured"),
            );
            series_style(
                &mut cols,
                &format!("plots/ee/{n}/psi_cmd"),
                &format!("{n} ψ commanded"),
            );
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
            log_mp(
                rec,
                scene,
                scene.mechanism.as_ref(),
                &c.p_b,
                &c.rot_bp,
                &c.phi,
                &c.psi,
            )?;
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
            let angle = |o: Option<nalgebra::Rotation3<f64>>| {
                o.map(|o| spatial::angle_between(&c.rot_bp, &o).to_degrees())
            };
            cols.scalar("plots/orientation/from_statics", t, angle(d.loaded));
            if loops {
                cols.scalar("plots/orientation/parasitic_sim", t, angle(d.natural));
            }
            for (cable, x) in robot.cables.iter().zip(&r.tensions) {
                cols.scalar(&format!("plots/tension/{}", cable.name), t, Some(*x));
            }
            for (j, lp) in robot.loops.iter().enumerate() {
                let n = &lp.name;
                cols.scalar(&format!("plots/ee/{n}/psi"), t, Some(c.psi[j].to_degrees()));
                cols.scalar(
                    &format!("plots/ee/{n}/psi_cmd"),
                    t,
                    Some(r.psi_cmd[j].to_degrees()),
                );
            }
        }
        cols.send(rec, Timeline::Seconds("sim_time"))?;
        Ok(())
    })
}
