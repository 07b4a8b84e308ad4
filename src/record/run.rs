//! `DIR/recording.rrd` of `cableloop run`: the path study, one sample per step of the `path`
//! timeline.

use super::columns::{Columns, Timeline};
use super::draw::{self, GHOST_WRAP, GHOST1, GHOST2, ICR, xy};
use super::{RecordError, Target, blueprint, save};
use crate::model::angle_diff;
use crate::report::sketch::support_outline_p;
use crate::scene::Scene;
use crate::study::{PathStudy, SimStudy, parasitic};
use re_sdk_types::archetypes::Points2D;

/// The rows of a series along the path: `(k, f(k))` for each of the `n` samples.
fn along(n: usize, f: impl Fn(usize) -> Option<f64>) -> impl Iterator<Item = (f64, Option<f64>)> {
    (0..n).map(move |k| (k as f64, f(k)))
}

/// Entity-path-safe name of a δt: `dt20`, `dt2_5`, `dt-5`.
fn dt_name(d: f64) -> String {
    format!("dt{d}").replace('.', "_")
}

/// Writes the recording of a path study, with the drum model (`drum`) beside the paper's two
/// approaches (and the simulation, when it ran).
pub fn write_run_recording(
    to: &Target,
    scene: &Scene,
    study: &PathStudy,
    drum: &PathStudy,
    sim: Option<&SimStudy>,
) -> Result<(), RecordError> {
    let robot = &scene.robot;
    let ee_p = scene.mechanism.map(|m| m.end_effector.com_p);
    let shown = study.display_delta_t();
    let j = study.display_track();
    let track = &study.loaded[j];
    let track_w = &drum.loaded[j];
    let sim_track = sim.map(|s| &s.loaded[j]);
    let t_max = track
        .answers
        .iter()
        .filter_map(|a| a.equilibrium())
        .flat_map(|e| e.tensions.iter().copied())
        .fold(1.0, f64::max);
    save(to, |rec| {
        blueprint::run_blueprint(shown).send(rec)?;
        draw::log_static_scene(rec, robot, &scene.path)?;
        let thetap_paths: Vec<_> = study
            .loaded
            .iter()
            .map(|t| {
                let d = dt_name(t.delta_t);
                [
                    format!("plots/thetap/approach1/{d}"),
                    format!("plots/thetap/approach2/{d}"),
                    format!("plots/thetap/approach1_wrap/{d}"),
                    format!("plots/thetap/sim/{d}"),
                ]
            })
            .collect();
        let tension_paths: Vec<_> = (0..robot.cables.len())
            .map(|i| format!("plots/tension/t{}", i + 1))
            .collect();
        let cable_paths: Vec<_> = robot.cables.iter().map(draw::cable_path).collect();
        // The plots first, then the drawn robot: each set is sent as soon as it is complete, so
        // that the sink's encoders (`record/sink.rs`) take the plots' chunks while the robot is
        // drawn. (Drawing the two sets on two threads with `rayon::join` was measured: no gain
        // on the 2 cores, which the encoders already fill.)
        let mut plots = Columns::default();
        let c = &mut plots;
        draw::series_style(c, "plots/theta/sim", "θ simulated [°]");
        draw::series_style(c, "plots/theta/approach1", "θ Approach 1 [°]");
        draw::series_style(c, "plots/theta/approach2", "θ Approach 2 [°]");
        draw::series_style(c, "plots/theta/approach1_wrap", "θ drum model (wrap) [°]");
        for (path, cable) in tension_paths.iter().zip(&robot.cables) {
            draw::series_style(c, path, &format!("{} [N]", cable.name));
        }
        draw::series_style(c, "plots/delta_t/measured", "δt measured [N]");
        for (t, [p1, p2, pw, ps]) in study.loaded.iter().zip(&thetap_paths) {
            let dt = t.delta_t;
            if dt == 0.0 {
                continue;
            }
            draw::series_style(c, p1, &format!("θp1, δt = {dt} N [°]"));
            draw::series_style(c, p2, &format!("θp2, δt = {dt} N [°]"));
            draw::series_style(c, pw, &format!("θp1 wrap, δt = {dt} N [°]"));
            if sim.is_some() {
                draw::series_style(c, ps, &format!("θp sim, δt = {dt} N [°]"));
            }
        }
        let deg = |v: Option<f64>| v.map(f64::to_degrees);
        // Series by series, each path looked up once (`Columns::series`).
        let n = study.samples.len();
        plots.series(
            "plots/theta/approach1",
            along(n, |k| deg(track.answers[k].theta1())),
        );
        plots.series(
            "plots/theta/approach2",
            along(n, |k| deg(track.answers[k].theta2())),
        );
        plots.series(
            "plots/theta/approach1_wrap",
            along(n, |k| deg(track_w.answers[k].theta1())),
        );
        for (i, path) in tension_paths.iter().enumerate() {
            plots.series(
                path,
                along(n, |k| match sim_track {
                    Some(s) => Some(s.samples[k].tensions[i]),
                    None => track.answers[k].equilibrium().map(|e| e.tensions[i]),
                }),
            );
        }
        if let Some(s) = sim_track {
            plots.series(
                "plots/theta/sim",
                along(n, |k| {
                    let r = &s.samples[k];
                    r.ok().then(|| r.config.theta.to_degrees())
                }),
            );
            plots.series(
                "plots/delta_t/measured",
                along(n, |k| Some(s.samples[k].delta_t_measured)),
            );
        }
        for (jj, t) in study.loaded.iter().enumerate() {
            if t.delta_t == 0.0 {
                continue;
            }
            let [p1_path, p2_path, pw_path, sim_path] = &thetap_paths[jj];
            let pair = |k: usize| parasitic(&study.natural.answers[k], &t.answers[k]);
            plots.series(p1_path, along(n, |k| deg(pair(k).0)));
            plots.series(p2_path, along(n, |k| deg(pair(k).1)));
            if let Some(x) = drum.loaded.iter().find(|x| x.delta_t == t.delta_t) {
                plots.series(
                    pw_path,
                    along(n, |k| {
                        deg(parasitic(&drum.natural.answers[k], &x.answers[k]).0)
                    }),
                );
            }
            if let Some(s) = sim {
                let (loaded, natural) = (&s.loaded[jj].samples, &s.natural.samples);
                plots.series(
                    sim_path,
                    along(n, |k| {
                        let (r, n) = (&loaded[k], &natural[k]);
                        (r.ok() && n.ok())
                            .then(|| angle_diff(r.config.theta, n.config.theta).to_degrees())
                    }),
                );
            }
        }
        plots.send(rec, Timeline::Sequence("path"))?;

        let mut cols = Columns::default();
        let c = &mut cols;
        let outline_p = support_outline_p(robot, ee_p);
        let mp = draw::MpDrawing::new(c, "world/mp", robot, ee_p);
        draw::cable_style(c, robot);
        draw::ghost_style(c, "world/ghosts/approach1_wrap", &outline_p, GHOST_WRAP);
        draw::ghost_style(c, "world/ghosts/approach1", &outline_p, GHOST1);
        draw::ghost_style(c, "world/ghosts/approach2", &outline_p, GHOST2);
        c.style(
            "world/mp/icr",
            &Points2D::update_fields()
                .with_labels(["I"])
                .with_colors([ICR])
                .with_radii([0.015]),
        );
        for k in 0..study.samples.len() {
            let tk = k as f64;
            let a = &track.answers[k];
            let w = &track_w.answers[k];
            let settled = sim_track.map(|s| &s.samples[k]);
            // The drawn MP: the simulation's settled pose, else Approach 1's; each cable drawn
            // to where it pulls (B_i, or the tangent point under `wrap`).
            let pose = match settled {
                Some(r) => Some((r.config.p_b, r.config.theta, r.config.phi, r.config.psi)),
                None => a.branch_equilibrium().map(|e| (a.p_b, e.theta, 0.0, 0.0)),
            };
            if let Some((p, theta, phi, psi)) = pose {
                mp.push(&mut cols, tk, &p, (theta, phi, psi));
                let contact = sim.map_or(crate::model::ContactModel::Fixed, |x| x.contact);
                let rot = crate::model::rot_bp(theta);
                for (i, c) in robot.cables.iter().enumerate() {
                    let tension = match settled {
                        Some(r) => Some(r.tensions[i]),
                        None => a.equilibrium().map(|e| e.tensions[i]),
                    };
                    let to = robot
                        .anchor(contact, i)
                        .line(&c.a_b, &p, &rot)
                        .map_or_else(|| p + rot * c.b_p, |l| l.at_b);
                    draw::push_cable(
                        &mut cols,
                        (cable_paths[i].as_str(), c.name.as_str()),
                        tk,
                        (&c.a_b, &to),
                        tension,
                        t_max,
                    );
                }
            }
            if let Some(e) = w.branch_equilibrium() {
                draw::push_ghost(
                    &mut cols,
                    "world/ghosts/approach1_wrap",
                    tk,
                    &w.p_b,
                    e.theta,
                );
            }
            if let Some(e) = a.branch_equilibrium() {
                draw::push_ghost(&mut cols, "world/ghosts/approach1", tk, &a.p_b, e.theta);
            }
            if let Some(root) = a.root2() {
                draw::push_ghost(&mut cols, "world/ghosts/approach2", tk, &a.p_b, root.theta);
                if let Some(i) = root.icr_b {
                    cols.point("world/mp/icr", tk, xy(&i));
                }
            }
        }
        cols.send(rec, Timeline::Sequence("path"))?;
        Ok(())
    })
}
