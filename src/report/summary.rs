//! `summary.json` and `summary.md`: figures per via point and δt, and maxima along the path.

use super::deg;
use crate::scene::Scene;
use crate::solvers::angle_diff;
use crate::study::{PathStudy, PoseAnswer, parasitic};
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
}

fn max_abs(values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    values.flatten().map(f64::abs).reduce(f64::max)
}

fn via_row(name: &str, s: f64, natural: &PoseAnswer, a: &PoseAnswer) -> ViaRow {
    let (p1, p2) = parasitic(natural, a);
    let e = a.equilibrium();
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
    }
}

/// Builds the summary of a path study.
pub fn summary(scene_file: &str, scene: &Scene, study: &PathStudy) -> Summary {
    let nat = &study.natural.answers;
    let diff = |a: Option<f64>, b: Option<f64>| Some(angle_diff(a?, b?).to_degrees());
    let mut via = Vec::new();
    for v in &study.via {
        for a in &v.loaded {
            via.push(via_row(&v.name, v.s, &v.natural, a));
        }
    }
    let path = study
        .loaded
        .iter()
        .map(|track| {
            let ans = &track.answers;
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
            }
        })
        .collect();
    Summary {
        scene: scene_file.to_string(),
        robot: scene.robot.name.clone(),
        cables: scene.robot.cables.iter().map(|c| c.name.clone()).collect(),
        path_length_m: scene.path.length(),
        samples: study.samples.len(),
        delta_t: scene.study.delta_t.clone(),
        max_abs_thetan1_minus_thetan2_deg: max_abs(
            nat.iter().map(|a| diff(a.theta1(), a.theta2())),
        ),
        via,
        path,
    }
}

fn cell(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.4}"))
        .unwrap_or_else(|| "slack".into())
}

/// A Markdown table per non-zero δt: θ_n, θ_m and θ_p of both approaches at every via point,
/// in degrees, then the path maxima.
pub fn summary_markdown(s: &Summary) -> String {
    let mut md = format!("# {} — {}\n\n", s.robot, s.scene);
    for d in s.delta_t.iter().filter(|d| **d != 0.0) {
        md.push_str(&format!(
            "## δt = {d} N\n\n| via | P [m] | θn1 [°] | θn2 [°] | θm1 [°] | θm2 [°] | θp1 [°] | θp2 [°] |\n\
             |---|---|---:|---:|---:|---:|---:|---:|\n"
        ));
        for r in s.via.iter().filter(|r| r.delta_t == *d) {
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
        md.push('\n');
    }
    md.push_str(
        "## Along the path\n\n| δt [N] | max abs θp1 [°] | max abs θp2 [°] | max abs θ2 − θ1 [°] | min tension [N] | slack samples |\n\
         |---:|---:|---:|---:|---:|---:|\n",
    );
    for r in &s.path {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} / {} |\n",
            r.delta_t,
            cell(r.max_abs_thetap1_deg),
            cell(r.max_abs_thetap2_deg),
            cell(r.max_abs_theta2_minus_theta1_deg),
            cell(r.min_tension),
            r.slack_samples,
            r.samples
        ));
    }
    md.push_str(&format!(
        "\nmax abs θn1 − θn2 along the path: {} °\n",
        cell(s.max_abs_thetan1_minus_thetan2_deg)
    ));
    md
}
