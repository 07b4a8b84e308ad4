//! `DIR/recording.rrd` of `cableloop run`: the path study, one sample per step of the `path`
//! timeline.

use super::columns::{Columns, Timeline};
use super::draw::{self, GHOST_WRAP, GHOST1, GHOST2, ICR, xy};
use super::plot::{Model, Plot, Series, cable_color, delta_t_color, model_color};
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

/// The run recording's plots (`plots/…`), in the order of its blueprint: θ of every model
/// at the shown δt (track `j`), θp per model over every δt of the study, the tensions.
/// Entity paths and series names are those `tests/rrd_roundtrip.py` reads back.
fn run_plots(
    robot: &crate::model::Robot,
    study: &PathStudy,
    drum: &PathStudy,
    sim: Option<&SimStudy>,
    j: usize,
) -> RunPlots {
    let n = study.samples.len();
    let deg = |v: Option<f64>| v.map(f64::to_degrees);
    let track = &study.loaded[j];
    let track_w = &drum.loaded[j];
    let sim_track = sim.map(|s| &s.loaded[j]);
    let mut theta = Plot::new(
        format!("θ [°], δt = {} N", study.display_delta_t()),
        "/plots/theta",
    );
    if let Some(s) = sim_track {
        theta = theta.with(Series::new(
            "plots/theta/sim",
            "θ simulated [°]",
            model_color(Model::Sim),
            along(n, |k| {
                let r = &s.samples[k];
                r.ok().then(|| r.config.theta.to_degrees())
            }),
        ));
    }
    let theta = theta
        .with(Series::new(
            "plots/theta/approach1",
            "θ Approach 1 [°]",
            model_color(Model::Fixed),
            along(n, |k| deg(track.answers[k].theta1())),
        ))
        .with(Series::new(
            "plots/theta/approach2",
            "θ Approach 2 [°]",
            model_color(Model::Approach2),
            along(n, |k| deg(track.answers[k].theta2())),
        ))
        .with(Series::new(
            "plots/theta/approach1_wrap",
            "θ drum model (wrap) [°]",
            model_color(Model::Drum),
            along(n, |k| deg(track_w.answers[k].theta1())),
        ));
    // θp: one plot per model, one colour per δt (the same δt the same colour in each).
    let loaded: Vec<(usize, &crate::study::Track)> = study
        .loaded
        .iter()
        .enumerate()
        .filter(|(_, t)| t.delta_t != 0.0)
        .collect();
    let mut a1 = Plot::new(
        "θp [°], Approach 1 (fixed anchors)",
        "/plots/thetap/approach1",
    );
    let mut a2 = Plot::new("θp [°], Approach 2 (ICR)", "/plots/thetap/approach2");
    let mut wrap = Plot::new("θp [°], drum model", "/plots/thetap/approach1_wrap");
    let mut simulated = Plot::new("θp [°], simulation", "/plots/thetap/sim");
    for (colour, &(jj, t)) in loaded.iter().enumerate() {
        let (d, dt) = (dt_name(t.delta_t), t.delta_t);
        let color = delta_t_color(colour);
        let pair = |k: usize| parasitic(&study.natural.answers[k], &t.answers[k]);
        a1 = a1.with(Series::new(
            format!("plots/thetap/approach1/{d}"),
            format!("θp1, δt = {dt} N [°]"),
            color,
            along(n, |k| deg(pair(k).0)),
        ));
        a2 = a2.with(Series::new(
            format!("plots/thetap/approach2/{d}"),
            format!("θp2, δt = {dt} N [°]"),
            color,
            along(n, |k| deg(pair(k).1)),
        ));
        if let Some(x) = drum.loaded.iter().find(|x| x.delta_t == dt) {
            wrap = wrap.with(Series::new(
                format!("plots/thetap/approach1_wrap/{d}"),
                format!("θp1 wrap, δt = {dt} N [°]"),
                color,
                along(n, |k| {
                    deg(parasitic(&drum.natural.answers[k], &x.answers[k]).0)
                }),
            ));
        }
        if let Some(s) = sim {
            let (loaded, natural) = (&s.loaded[jj].samples, &s.natural.samples);
            simulated = simulated.with(Series::new(
                format!("plots/thetap/sim/{d}"),
                format!("θp sim, δt = {dt} N [°]"),
                color,
                along(n, |k| {
                    let (r, n) = (&loaded[k], &natural[k]);
                    (r.ok() && n.ok())
                        .then(|| angle_diff(r.config.theta, n.config.theta).to_degrees())
                }),
            ));
        }
    }
    let mut tensions =
        Plot::new("tensions [N]", "/plots").contents(["$origin/tension/**", "$origin/delta_t/**"]);
    for (i, name) in robot.cables.iter().map(|c| &c.name).enumerate() {
        tensions = tensions.with(Series::new(
            format!("plots/tension/t{}", i + 1),
            format!("{name} [N]"),
            cable_color(i),
            along(n, |k| match sim_track {
                Some(s) => Some(s.samples[k].tensions[i]),
                None => track.answers[k].equilibrium().map(|e| e.tensions[i]),
            }),
        ));
    }
    if let Some(s) = sim_track {
        tensions = tensions.with(Series::new(
            "plots/delta_t/measured",
            "δt measured [N]",
            model_color(Model::Sim),
            along(n, |k| Some(s.samples[k].delta_t_measured)),
        ));
    }
    RunPlots {
        theta,
        thetap: [a1, wrap, a2, simulated],
        tensions,
    }
}

/// The plots of the run recording.
pub(crate) struct RunPlots {
    pub theta: Plot,
    /// Approach 1, the drum model, Approach 2, the simulation.
    pub thetap: [Plot; 4],
    pub tensions: Plot,
}

impl RunPlots {
    fn iter(&self) -> impl Iterator<Item = &Plot> {
        [&self.theta]
            .into_iter()
            .chain(self.thetap.iter())
            .chain([&self.tensions])
    }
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
    let plots = run_plots(robot, study, drum, sim, j);
    let bounds = draw::view_bounds(robot, &scene.path);
    save(to, |rec| {
        blueprint::run_blueprint(shown, &plots, bounds).send(rec)?;
        draw::log_static_scene(rec, robot, &scene.path)?;
        // The plots first, then the drawn robot: each set is sent as soon as it is complete.
        let mut cols = Columns::default();
        for p in plots.iter() {
            p.log(&mut cols);
        }
        cols.send(rec, Timeline::Sequence("path"))?;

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
                .with_colors([ICR])
                .with_radii([0.015]),
        );
        // I's label to the right of it (H's goes to the left).
        c.style(
            "world/mp/icr/label",
            &Points2D::update_fields()
                .with_labels(["I"])
                .with_colors([ICR])
                .with_radii([0.002]),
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
                let (lines, tensions): (Vec<_>, Vec<_>) = robot
                    .cables
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        let tension = match settled {
                            Some(r) => Some(r.tensions[i]),
                            None => a.equilibrium().map(|e| e.tensions[i]),
                        };
                        let to = robot
                            .anchor(contact, i)
                            .line(&c.a_b, c.pulley.as_ref(), &p, &rot)
                            .map_or_else(|| p + rot * c.b_p, |l| l.at_b);
                        (draw::cable_polyline(c, &to), tension)
                    })
                    .unzip();
                draw::push_cables(&mut cols, robot, tk, &lines, &tensions, t_max);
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
                    let label = i + nalgebra::Vector2::new(draw::LABEL_OFFSET, 0.0);
                    cols.point("world/mp/icr/label", tk, xy(&label));
                }
            }
        }
        cols.send(rec, Timeline::Sequence("path"))?;
        Ok(())
    })
}
