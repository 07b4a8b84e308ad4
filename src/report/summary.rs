//! `summary.json` and `summary.md`: figures per via point and δt, and maxima along the path, of
//! the paper's two approaches and of the drum model (`_wrap`).

use super::deg;
use crate::model::angle_diff;
use crate::scene::Scene;
use crate::sim::Settled;
use crate::study::{PathStudy, PoseAnswer, SimStudy, parasitic};
use serde::Serialize;

/// One via point at one δt.
#[derive(Debug, Clone, Serialize)]
pub struct ViaRow {
    pub via: String,
    pub s: f64,
    pub p: [f64; 2],
    pub delta_t: f64,
    pub thetan1_deg: Option<f64>,
    pub thetan2_deg: Option<f64>,
    pub thetam1_deg: Option<f64>,
    pub thetam2_deg: Option<f64>,
    pub thetap1_deg: Option<f64>,
    pub thetap2_deg: Option<f64>,
    pub tensions: Option<Vec<f64>>,
    pub taut: bool,
    pub stable: bool,
    pub slack: Vec<String>,
    pub equilibria: usize,
    /// The drum model (Approach 1 with the strands leaving the drum at their tangent points).
    pub thetan1_wrap_deg: Option<f64>,
    pub thetam1_wrap_deg: Option<f64>,
    pub thetap1_wrap_deg: Option<f64>,
    pub tensions_wrap: Option<Vec<f64>>,
    pub taut_wrap: bool,
    pub stable_wrap: bool,
    pub slack_wrap: Vec<String>,
    /// Strands with no tangent line for some orientation at this P (omitted when none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub no_tangent: Vec<String>,
    /// The settled simulation at this via point, when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sim: Option<SimPose>,
}

/// One settled pose of the simulation.
#[derive(Debug, Clone, Serialize)]
pub struct SimPose {
    /// Settled θ; `None` when the pose did not settle or a cable is slack [deg].
    pub theta_deg: Option<f64>,
    /// θ_sim − θ_sim(δt = 0) [deg].
    pub thetap_deg: Option<f64>,
    /// θ_sim − θ_1 (Approach 1, fixed anchors) [deg].
    pub theta_minus_theta1_deg: Option<f64>,
    /// θ_sim − θ_1 of the drum model [deg].
    pub theta_minus_theta1_wrap_deg: Option<f64>,
    pub p: [f64; 2],
    pub tensions: Vec<f64>,
    /// Measured t_second − t_first [N].
    pub delta_t: f64,
    pub steps: usize,
    pub sim_time_s: f64,
    pub corrections: usize,
    pub settled: bool,
    pub slack: Vec<String>,
}

impl SimPose {
    /// The pose `r`; θ_p against `natural` (the same pose at δt = 0) when given, and the gaps
    /// to Approach 1's `theta1` and the drum model's `theta1_wrap` [rad] when given.
    pub fn new(
        r: &Settled,
        natural: Option<&Settled>,
        theta1: Option<f64>,
        theta1_wrap: Option<f64>,
    ) -> Self {
        let theta = r.ok().then_some(r.config.theta);
        let gap = |a: Option<f64>| theta.zip(a).map(|(t, a)| angle_diff(t, a).to_degrees());
        Self {
            theta_deg: deg(theta),
            thetap_deg: theta
                .zip(natural.filter(|n| n.ok()))
                .map(|(t, n)| angle_diff(t, n.config.theta).to_degrees()),
            theta_minus_theta1_deg: gap(theta1),
            theta_minus_theta1_wrap_deg: gap(theta1_wrap),
            p: [r.config.p_b.x, r.config.p_b.y],
            tensions: r.tensions.clone(),
            delta_t: r.delta_t_measured,
            steps: r.steps,
            sim_time_s: r.sim_time,
            corrections: r.corrections,
            settled: r.settled,
            slack: r.slack.clone(),
        }
    }
}

/// The simulation along the path for one δt.
#[derive(Debug, Clone, Serialize)]
pub struct SimPathRow {
    /// max |θ_sim − θ_1| over the samples where both exist [deg] (Approach 1, fixed anchors).
    pub max_abs_theta_sim_minus_theta1_deg: Option<f64>,
    /// max |θ_sim − θ_1| of the drum model [deg].
    pub max_abs_theta_sim_minus_theta1_wrap_deg: Option<f64>,
    /// The statics model matching the simulation's contact (`Approach 1` for `fixed`,
    /// `Approach 1 on the drum` for `wrap`), against which the tensions are compared.
    pub statics: String,
    /// max |t_sim − t_1| / t_1 over every cable and sample where both exist, t_1 from the
    /// statics model matching the simulation's contact.
    pub max_rel_tension_error: Option<f64>,
    /// max |δt_sim − δt| [N] over the settled, taut samples.
    pub max_abs_delta_t_error: Option<f64>,
    /// Samples that ended with a slack cable, and samples that did not settle otherwise.
    pub slack_samples: usize,
    pub unsettled_samples: usize,
    pub steps: usize,
}

/// The simulation as a whole.
#[derive(Debug, Clone, Serialize)]
pub struct SimSummary {
    pub contact: String,
    pub poses: usize,
    pub steps: usize,
    pub wall_s: f64,
    pub steps_per_s: f64,
}

/// Maxima along the path for one δt.
#[derive(Debug, Clone, Serialize)]
pub struct PathRow {
    pub delta_t: f64,
    /// max |θ_p| of Approach 1 and 2 [deg].
    pub max_abs_thetap1_deg: Option<f64>,
    pub max_abs_thetap2_deg: Option<f64>,
    /// max |θ_1| (= θ_m1) along the path [deg].
    pub max_abs_theta1_deg: Option<f64>,
    /// max |θ_2 − θ_1| [deg]: how far Approach 2 is from Approach 1.
    pub max_abs_theta2_minus_theta1_deg: Option<f64>,
    /// Smallest tension of any cable on the physical branch [N].
    pub min_tension: Option<f64>,
    /// Samples with no taut, stable equilibrium on the branch.
    pub slack_samples: usize,
    pub samples: usize,
    /// The drum model: max |θ_p1|, max |θ_1| and its slack samples, and how far the paper's
    /// model is from it, max |θ_1 − θ_1,wrap| [deg].
    pub max_abs_thetap1_wrap_deg: Option<f64>,
    pub max_abs_theta1_wrap_deg: Option<f64>,
    pub max_abs_theta1_minus_theta1_wrap_deg: Option<f64>,
    pub slack_samples_wrap: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sim: Option<SimPathRow>,
}

/// Everything in `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub scene: String,
    pub robot: String,
    pub cables: Vec<String>,
    pub path_length_m: f64,
    pub samples: usize,
    pub delta_t: Vec<f64>,
    /// max |θ_n1 − θ_n2| along the path [deg].
    pub max_abs_thetan1_minus_thetan2_deg: Option<f64>,
    pub via: Vec<ViaRow>,
    pub path: Vec<PathRow>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simulation: Option<SimSummary>,
}

fn max_abs(values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    values.flatten().map(f64::abs).reduce(f64::max)
}

fn via_row(
    name: &str,
    s: f64,
    (natural, a): (&PoseAnswer, &PoseAnswer),
    (natural_w, w): (&PoseAnswer, &PoseAnswer),
) -> ViaRow {
    let (p1, p2) = parasitic(natural, a);
    let e = a.equilibrium();
    let ew = w.equilibrium();
    ViaRow {
        via: name.to_string(),
        s,
        p: [a.p_b.x, a.p_b.y],
        delta_t: a.delta_t,
        thetan1_deg: deg(natural.theta1()),
        thetan2_deg: deg(natural.theta2()),
        thetam1_deg: deg(a.theta1()),
        thetam2_deg: deg(a.theta2()),
        thetap1_deg: deg(p1),
        thetap2_deg: deg(p2),
        tensions: e.map(|e| e.tensions.clone()),
        taut: e.is_some(),
        stable: e.is_some_and(|e| e.stable),
        slack: a.slack.clone(),
        equilibria: a.equilibria.len(),
        thetan1_wrap_deg: deg(natural_w.theta1()),
        thetam1_wrap_deg: deg(w.theta1()),
        thetap1_wrap_deg: deg(parasitic(natural_w, w).0),
        tensions_wrap: ew.map(|e| e.tensions.clone()),
        taut_wrap: ew.is_some(),
        stable_wrap: ew.is_some_and(|e| e.stable),
        slack_wrap: w.slack.clone(),
        no_tangent: w.no_tangent.clone(),
        sim: None,
    }
}

fn sim_path_row(
    study_track: &crate::study::Track,
    drum_track: &crate::study::Track,
    sim: &crate::study::SimTrack,
    contact: crate::model::ContactModel,
) -> SimPathRow {
    let mut row = SimPathRow {
        max_abs_theta_sim_minus_theta1_deg: None,
        max_abs_theta_sim_minus_theta1_wrap_deg: None,
        statics: contact.statics_name().to_string(),
        max_rel_tension_error: None,
        max_abs_delta_t_error: None,
        slack_samples: 0,
        unsettled_samples: 0,
        steps: 0,
    };
    let up = |m: &mut Option<f64>, v: f64| *m = Some(m.map_or(v, |x: f64| x.max(v)));
    for ((a, w), r) in study_track
        .answers
        .iter()
        .zip(&drum_track.answers)
        .zip(&sim.samples)
    {
        row.steps += r.steps;
        if !r.slack.is_empty() {
            row.slack_samples += 1;
        } else if !r.settled {
            row.unsettled_samples += 1;
        }
        if !r.ok() {
            continue;
        }
        up(
            &mut row.max_abs_delta_t_error,
            (r.delta_t_measured - sim.delta_t).abs(),
        );
        if let Some(e) = a.equilibrium() {
            up(
                &mut row.max_abs_theta_sim_minus_theta1_deg,
                angle_diff(r.config.theta, e.theta).to_degrees().abs(),
            );
        }
        if let Some(e) = w.equilibrium() {
            up(
                &mut row.max_abs_theta_sim_minus_theta1_wrap_deg,
                angle_diff(r.config.theta, e.theta).to_degrees().abs(),
            );
        }
        let matching = match contact {
            crate::model::ContactModel::Fixed => a.equilibrium(),
            crate::model::ContactModel::Wrap => w.equilibrium(),
        };
        if let Some(e) = matching {
            for (t, t1) in r.tensions.iter().zip(&e.tensions) {
                up(&mut row.max_rel_tension_error, ((t - t1) / t1).abs());
            }
        }
    }
    row
}

/// Builds the summary of a path study, and of its simulation when it ran.
pub fn summary(
    scene_file: &str,
    scene: &Scene,
    study: &PathStudy,
    drum: &PathStudy,
    sim: Option<&SimStudy>,
) -> Summary {
    let nat = &study.natural.answers;
    let nat_w = &drum.natural.answers;
    let diff = |a: Option<f64>, b: Option<f64>| Some(angle_diff(a?, b?).to_degrees());
    let mut via = Vec::new();
    for (k, (v, vw)) in study.via.iter().zip(&drum.via).enumerate() {
        for (j, (a, w)) in v.loaded.iter().zip(&vw.loaded).enumerate() {
            let mut row = via_row(&v.name, v.s, (&v.natural, a), (&vw.natural, w));
            row.sim = sim.map(|s| {
                SimPose::new(
                    &s.loaded[j].via[k],
                    Some(&s.natural.via[k]),
                    a.theta1(),
                    w.theta1(),
                )
            });
            via.push(row);
        }
    }
    let path = study
        .loaded
        .iter()
        .zip(&drum.loaded)
        .map(|(track, track_w)| {
            let ans = &track.answers;
            let ans_w = &track_w.answers;
            PathRow {
                delta_t: track.delta_t,
                max_abs_thetap1_deg: max_abs(
                    ans.iter().zip(nat).map(|(a, n)| deg(parasitic(n, a).0)),
                ),
                max_abs_thetap2_deg: max_abs(
                    ans.iter().zip(nat).map(|(a, n)| deg(parasitic(n, a).1)),
                ),
                max_abs_theta1_deg: max_abs(ans.iter().map(|a| deg(a.theta1()))),
                max_abs_theta2_minus_theta1_deg: max_abs(
                    ans.iter().map(|a| diff(a.theta2(), a.theta1())),
                ),
                min_tension: ans
                    .iter()
                    .filter_map(|a| a.equilibrium())
                    .flat_map(|e| e.tensions.iter().copied())
                    .reduce(f64::min),
                slack_samples: ans.iter().filter(|a| a.equilibrium().is_none()).count(),
                samples: ans.len(),
                max_abs_thetap1_wrap_deg: max_abs(
                    ans_w.iter().zip(nat_w).map(|(a, n)| deg(parasitic(n, a).0)),
                ),
                max_abs_theta1_wrap_deg: max_abs(ans_w.iter().map(|a| deg(a.theta1()))),
                max_abs_theta1_minus_theta1_wrap_deg: max_abs(
                    ans.iter()
                        .zip(ans_w)
                        .map(|(a, w)| diff(a.theta1(), w.theta1())),
                ),
                slack_samples_wrap: ans_w.iter().filter(|a| a.equilibrium().is_none()).count(),
                sim: None,
            }
        })
        .collect();
    let mut path: Vec<PathRow> = path;
    if let Some(s) = sim {
        for (row, ((track, track_w), sim_track)) in path
            .iter_mut()
            .zip(study.loaded.iter().zip(&drum.loaded).zip(&s.loaded))
        {
            row.sim = Some(sim_path_row(track, track_w, sim_track, s.contact));
        }
    }
    let simulation = sim.map(|s| {
        let steps = s.steps();
        SimSummary {
            contact: s.contact.to_string(),
            poses: s.loaded.iter().map(|t| t.samples.len() + t.via.len()).sum(),
            steps,
            wall_s: s.wall_s,
            steps_per_s: steps as f64 / s.wall_s.max(1e-9),
        }
    });
    Summary {
        scene: scene_file.to_string(),
        robot: scene.robot.name.clone(),
        cables: scene.robot.cables.iter().map(|c| c.name.clone()).collect(),
        path_length_m: scene.path.length(),
        samples: study.samples.len(),
        delta_t: scene.study.delta_t.values(),
        max_abs_thetan1_minus_thetan2_deg: max_abs(
            nat.iter().map(|a| diff(a.theta1(), a.theta2())),
        ),
        via,
        path,
        simulation,
    }
}

/// `summary.json`: the summary as pretty-printed JSON.
pub fn summary_json(s: &Summary) -> Result<Vec<u8>, super::ReportError> {
    serde_json::to_vec_pretty(s).map_err(|e| super::ReportError::new("summary.json", e))
}

fn cell(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.4}"))
        .unwrap_or_else(|| "slack".into())
}

/// A Markdown table per non-zero δt: θ_n, θ_m and θ_p of both approaches at every via point,
/// in degrees, then θ_p of the paper's two approaches beside the drum model's (and the
/// simulation's, when it ran); then the path maxima, and the simulation.
pub fn summary_markdown(s: &Summary) -> String {
    let mut md = format!("# {} — {}\n\n", s.robot, s.scene);
    let sim_contact = s.simulation.as_ref().map(|x| x.contact.clone());
    for d in s.delta_t.iter().filter(|d| **d != 0.0) {
        md.push_str(&format!(
            "## δt = {d} N\n\n| via | P [m] | θn1 [°] | θn2 [°] | θm1 [°] | θm2 [°] | θp1 [°] | θp2 [°] |\n\
             |---|---|---:|---:|---:|---:|---:|---:|\n"
        ));
        let rows: Vec<&ViaRow> = s.via.iter().filter(|r| r.delta_t == *d).collect();
        for r in &rows {
            md.push_str(&format!(
                "| {} | ({}, {}) | {} | {} | {} | {} | {} | {} |\n",
                r.via,
                r.p[0],
                r.p[1],
                cell(r.thetan1_deg),
                cell(r.thetan2_deg),
                cell(r.thetam1_deg),
                cell(r.thetam2_deg),
                cell(r.thetap1_deg),
                cell(r.thetap2_deg)
            ));
        }
        md.push_str(&format!(
            "\n### θp at δt = {d} N: the paper's two approaches, the drum model{}\n\n\
             | via | θn1 wrap [°] | θm1 wrap [°] | θp1 [°] | θp2 [°] | θp1 wrap [°]{} |\n\
             |---|---:|---:|---:|---:|---:{}|\n",
            if sim_contact.is_some() {
                " and the simulation"
            } else {
                ""
            },
            sim_contact
                .as_ref()
                .map_or(String::new(), |c| format!(" | θp sim ({c}) [°]")),
            if sim_contact.is_some() { "|---:" } else { "" },
        ));
        for r in &rows {
            md.push_str(&format!(
                "| {} | {} | {} | {} | {} | {}{} |\n",
                r.via,
                cell(r.thetan1_wrap_deg),
                cell(r.thetam1_wrap_deg),
                cell(r.thetap1_deg),
                cell(r.thetap2_deg),
                cell(r.thetap1_wrap_deg),
                r.sim
                    .as_ref()
                    .map_or(String::new(), |p| format!(" | {}", cell(p.thetap_deg))),
            ));
        }
        md.push('\n');
    }
    md.push_str(
        "## Along the path\n\n| δt [N] | max abs θp1 [°] | max abs θp2 [°] | max abs θp1 wrap [°] | max abs θ2 − θ1 [°] | max abs θ1 − θ1 wrap [°] | min tension [N] | slack samples | slack samples wrap |\n\
         |---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in &s.path {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} / {} | {} / {} |\n",
            r.delta_t,
            cell(r.max_abs_thetap1_deg),
            cell(r.max_abs_thetap2_deg),
            cell(r.max_abs_thetap1_wrap_deg),
            cell(r.max_abs_theta2_minus_theta1_deg),
            cell(r.max_abs_theta1_minus_theta1_wrap_deg),
            cell(r.min_tension),
            r.slack_samples,
            r.samples,
            r.slack_samples_wrap,
            r.samples
        ));
    }
    md.push_str(&format!(
        "\nmax abs θn1 − θn2 along the path: {} °\n",
        cell(s.max_abs_thetan1_minus_thetan2_deg)
    ));
    if let Some(sim) = &s.simulation {
        md.push_str(&format!(
            "\n## Simulation (rapier2d, contact `{}`)\n\n\
             | via | δt [N] | θ_sim [°] | θ_sim − θ1 [°] | θ_sim − θ1 wrap [°] | θp_sim [°] | δt measured [N] | steps |\n\
             |---|---:|---:|---:|---:|---:|---:|---:|\n",
            sim.contact
        ));
        for r in &s.via {
            if let Some(p) = &r.sim {
                let sci =
                    |v: Option<f64>| v.map_or_else(|| "slack".to_string(), |x| format!("{x:.2e}"));
                md.push_str(&format!(
                    "| {} | {} | {} | {} | {} | {} | {:.4} | {} |\n",
                    r.via,
                    r.delta_t,
                    cell(p.theta_deg),
                    sci(p.theta_minus_theta1_deg),
                    sci(p.theta_minus_theta1_wrap_deg),
                    cell(p.thetap_deg),
                    p.delta_t,
                    p.steps
                ));
            }
        }
        md.push_str(&format!(
            "\n{} poses, {} steps in {:.2} s wall ({:.0} steps/s).\n",
            sim.poses, sim.steps, sim.wall_s, sim.steps_per_s
        ));
    }
    md
}
