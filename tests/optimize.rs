//! Design optimisation: the optimiser lowers the worst θp and its design meets the constraints,
//! checked independently of the objective's own evaluation.
//! Run with `cargo test --release` (the README's test command).

mod common;

use cableloop::scene::{Scene, parse};
use cableloop::study::optimize::run_optimize;
use cableloop::study::{parasitic, run_path_study};

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml");

/// The issue's test, on the default scene's documented bounded set (C3's anchor b_3 and the
/// drum centre, each within ±0.25 m of Table 1). The worst |θp| at δt = 20 N falls by a factor
/// it measures (≥ 1.4 asserted; 1.46 measured: 0.347° → 0.237°), and the optimised design is
/// re-checked on the full 301-sample path, not the objective's 61: every sample taut and
/// stable for every study δt with every tension ≥ the 1 N margin — which Table 1 itself fails
/// (C1 slack near V7 at 40 N) — and |θn| ≤ 12° everywhere.
#[test]
fn optimiser_lowers_the_worst_thetap_within_the_constraints() {
    let text = std::fs::read_to_string(SCENE).unwrap();
    let raw = parse(&text, SCENE).unwrap();
    let scene = Scene::from_file(&raw, SCENE).unwrap();
    let opt = scene.optimize.clone().unwrap();
    let r = run_optimize(&raw, &scene, cableloop::model::ContactModel::Fixed, &|| {}).unwrap();
    let worst = |s: &Scene| {
        let study = run_path_study(s, cableloop::study::Models::PAPER).unwrap();
        let track = study
            .loaded
            .iter()
            .find(|t| t.delta_t == opt.delta_t)
            .unwrap();
        let mut worst: f64 = 0.0;
        for (n, l) in study.natural.answers.iter().zip(&track.answers) {
            worst = worst.max(parasitic(n, l).0.unwrap().abs());
        }
        (worst, study)
    };
    let (before, _) = worst(&scene);
    let (after, study) = worst(&r.after_scene);
    let factor = before / after;
    assert!(
        factor >= 1.4,
        "worst θp {before} → {after} rad: factor {factor}"
    );
    let limit = opt.max_natural_inclination.unwrap();
    for a in &study.natural.answers {
        assert!(
            a.theta1().unwrap().abs() <= limit + 1e-3_f64.to_radians(),
            "{:?}",
            a.p_b
        );
    }
    for track in std::iter::once(&study.natural).chain(&study.loaded) {
        for a in &track.answers {
            let e = a.equilibrium().unwrap_or_else(|| {
                panic!(
                    "δt {} at {:?} has no physical equilibrium",
                    track.delta_t, a.p_b
                )
            });
            let t_min = e.tensions.iter().copied().fold(f64::INFINITY, f64::min);
            assert!(
                t_min >= opt.tension_margin,
                "δt {}: t_min {t_min}",
                track.delta_t
            );
        }
    }
    // The design stays inside its bounds.
    let (lo, hi) = cableloop::scene::design::bounds(&opt);
    for ((x, l), h) in r.x_after.iter().zip(&lo).zip(&hi) {
        assert!(l <= x && x <= h);
    }
    // The objective's trace is monotone in its best-so-far and starts at the scene's design.
    assert!(r.trace.windows(2).all(|w| w[1].best <= w[0].best));
    assert!((r.trace[0].cost - r.before.cost()).abs() < 1e-9);
}

/// The same seed gives the same design; another seed may not, but still a feasible one.
#[test]
fn a_seed_makes_it_reproducible() {
    let text = std::fs::read_to_string(SCENE)
        .unwrap()
        .replace("iterations = 40 ", "iterations = 6 ")
        .replace("polish_iterations = 150", "polish_iterations = 10")
        .replace(
            "samples = 61              # path samples the objective",
            "samples = 21  #",
        );
    let raw = parse(&text, "small").unwrap();
    let scene = Scene::from_file(&raw, "small").unwrap();
    let a = run_optimize(&raw, &scene, cableloop::model::ContactModel::Fixed, &|| {}).unwrap();
    let b = run_optimize(&raw, &scene, cableloop::model::ContactModel::Fixed, &|| {}).unwrap();
    assert_eq!(a.x_after, b.x_after);
    assert_eq!(a.trace.len(), b.trace.len());
}

/// optimized.toml is the input with only the design fields changed: it reads back as the
/// optimised robot, keeps the comments, and the strands' anchors moved with the drum.
#[test]
fn optimized_toml_reads_back() {
    let text = std::fs::read_to_string(SCENE)
        .unwrap()
        .replace("iterations = 40 ", "iterations = 4 ")
        .replace("polish_iterations = 150", "polish_iterations = 0");
    let raw = parse(&text, "s").unwrap();
    let scene = Scene::from_file(&raw, "s").unwrap();
    let r = run_optimize(&raw, &scene, cableloop::model::ContactModel::Fixed, &|| {}).unwrap();
    let out = cableloop::report::optimized_toml(&text, "s", &raw, &r).unwrap();
    let back = Scene::from_toml(&out, "optimized.toml").unwrap();
    assert_eq!(back.robot, r.after_scene.robot);
    assert!(out.contains("# ^p b_3 [m]") && out.contains("# Eq. (33), frame b [m]"));
    let l = &back.robot.loops[0];
    for &i in &l.strands {
        assert!(((back.robot.cables[i].b_p - l.c_p).norm() - l.radius).abs() < 1e-9);
    }
    // The parts still add up to Table 1's CoM (the support's CoM took up the drum's move).
    let m = back.mechanism.unwrap();
    assert!((m.com_p() - back.robot.h_p).norm() < 1e-9);
}

/// A drum radius as a design parameter: the strands' anchors stay on the rim, on their sides,
/// and the changed scene is valid; the design vector reads back what was applied.
#[test]
fn drum_radius_keeps_the_strands_on_the_rim() {
    let text = std::fs::read_to_string(SCENE)
        .unwrap()
        .replace(
            "parameter = \"loops[0].drum_centre\"",
            "parameter = \"loops[0].drum_radius\"",
        )
        .replace("lower = [-0.5, 0.0]", "lower = [0.02]")
        .replace("upper = [0.0, 0.5]", "upper = [0.06]");
    let raw = parse(&text, "r").unwrap();
    let scene = Scene::from_file(&raw, "r").unwrap();
    let opt = scene.optimize.unwrap();
    let x = vec![0.3, 0.2, 0.05];
    let file = cableloop::scene::design::apply(&raw, &opt, &x);
    assert_eq!(cableloop::scene::design::design_vector(&opt, &file), x);
    let s = Scene::from_file(&file, "r").unwrap();
    let l = &s.robot.loops[0];
    assert_eq!(l.radius, 0.05);
    // Table 1: b_1 = c − (r, 0), b_2 = c + (r, 0).
    assert!((s.robot.cables[0].b_p - (l.c_p - nalgebra::Vector2::new(0.05, 0.0))).norm() < 1e-12);
    assert!((s.robot.cables[1].b_p - (l.c_p + nalgebra::Vector2::new(0.05, 0.0))).norm() < 1e-12);
}

/// With the drum model (`wrap`) the optimiser minimises the physical θp: on the default bounded
/// set it falls by at least a quarter (measured 0.410° → 0.297°, factor 1.38), and the
/// simulation of the real drum — which the objective never runs — confirms it at the via
/// points: its worst θp falls as much, and equals the drum model's within 1e-4° (measured
/// ≤ 4e-7°) before and after.
#[test]
fn optimiser_with_the_drum_model_lowers_the_physical_thetap() {
    use cableloop::model::ContactModel;
    use cableloop::study::optimize::sim_check;
    let text = std::fs::read_to_string(SCENE).unwrap();
    let raw = parse(&text, SCENE).unwrap();
    let scene = Scene::from_file(&raw, SCENE).unwrap();
    let opt = scene.optimize.clone().unwrap();
    let r = run_optimize(&raw, &scene, ContactModel::Wrap, &|| {}).unwrap();
    assert_eq!(r.contact, ContactModel::Wrap);
    let before = sim_check(&r.before_scene, ContactModel::Wrap, opt.delta_t).unwrap();
    let after = sim_check(&r.after_scene, ContactModel::Wrap, opt.delta_t).unwrap();
    let (wb, wa) = (before.worst().unwrap(), after.worst().unwrap());
    assert!(wb / wa >= 1.25, "simulated worst θp {wb} → {wa} rad");
    for c in [&before, &after] {
        assert!(c.gap().unwrap() < 1e-4_f64.to_radians(), "{c:?}");
    }
    let objective = r.after.worst_thetap.unwrap();
    assert!(r.before.worst_thetap.unwrap() / objective >= 1.25);
    assert!(r.after.feasible());
}
