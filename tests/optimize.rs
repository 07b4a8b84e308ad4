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

/// The scene text and its file and validated spatial scene.
fn spatial(
    name: &str,
) -> (
    String,
    cableloop::scene::SpatialSceneFile,
    cableloop::scene::SpatialScene,
) {
    let path = format!("{}/scenes/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let (raw, scene) = cableloop::scene::SpatialScene::read(&text, &path).unwrap();
    (text, raw, scene)
}

/// The spatial objective against the planar one on the robot seen in 3-D (`cirp2018_3d`, whose
/// `[optimize]` is the planar scene's in z = 0). The two statics are independent (Approach 1's
/// bracketing in θ against the search over SO(3)); they must give the same worst θp, mean θp,
/// worst θn, smallest tension and infeasible count — except where the planar equilibrium is
/// not stable in space: three coplanar cables hold the MP against turning out of its plane
/// with only their tensions' geometric stiffness, and δt can take that away: with C3's anchor
/// at (0, 0.5) and the drum at (0, 0.406) the smallest eigenvalue of the spatial Hessian is
/// +0.031 at δt = 0 and −0.029 at 5 N, and the loaded MP turns 180° about the vertical (θp =
/// 180° in space against 0.37° in the plane). So at the scene's design, two designs the swarm
/// met where the costs part, and 150 drawn in the bounds (seeded), each design either costs
/// the same to 1e-9 (relative) or has a (δt, sample) pair whose planar physical equilibrium —
/// its θ and tensions put into the spatial robot — the spatial Hessian finds unstable; the two
/// met must be of the second kind. Measured: 151 alike (all 150 random ones), 2 explained, 0
/// unexplained. Then both searches from the same seed end within 1e-3° of each other (the
/// swarm's paths part where the costs do: 0.23698° planar, 0.23707° spatial, both designs
/// re-evaluated in the other dimension to 1e-12).
#[test]
fn the_lifted_robot_is_optimised_as_the_planar_one() {
    use cableloop::model::ContactModel;
    use cableloop::scene::design::{apply, bounds};
    use cableloop::study::Models;
    use cableloop::study::optimize::{Designed, objective_scene};
    use nalgebra::{Rotation3, Vector3};
    use rand_xoshiro::rand_core::{RngCore, SeedableRng};
    let text2 = std::fs::read_to_string(SCENE).unwrap();
    let raw2 = parse(&text2, SCENE).unwrap();
    let plane = Scene::from_file(&raw2, SCENE).unwrap();
    let (_, raw3, space) = spatial("cirp2018_3d.toml");
    let opt2 = plane.optimize.clone().unwrap();
    let opt3 = space.optimize.clone().unwrap();
    let (lo, hi) = bounds(&opt2);
    assert_eq!(
        bounds(&opt3),
        (lo.clone(), hi.clone()),
        "the same free coordinates"
    );
    let alike = |a: &cableloop::study::optimize::DesignMetrics,
                 b: &cableloop::study::optimize::DesignMetrics| {
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(1e-3);
        close(a.cost(), b.cost())
            && a.infeasible == b.infeasible
            && close(a.worst_thetan.unwrap_or(0.0), b.worst_thetan.unwrap_or(0.0))
            && close(a.min_tension.unwrap_or(0.0), b.min_tension.unwrap_or(0.0))
    };
    // Whether some pair's planar physical equilibrium is unstable in space.
    let unstable_in_space = |s2: &Scene, s3: &cableloop::scene::SpatialScene| {
        let study = run_path_study(
            &objective_scene(s2, &opt2),
            Models::approach1(ContactModel::Fixed),
        )
        .unwrap();
        std::iter::once(&study.natural)
            .chain(&study.loaded)
            .flat_map(|t| &t.answers)
            .any(|a| {
                a.equilibrium().is_some_and(|e| {
                    let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), e.theta);
                    let p = Vector3::new(a.p_b.x, a.p_b.y, 0.0);
                    s3.robot
                        .classify(ContactModel::Fixed, &p, &rot, &e.tensions)
                        .is_some_and(|(_, stable)| !stable)
                })
            })
    };
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7);
    let (mut same, mut explained) = (0, 0);
    // The scene's design, two designs the swarm met where the two differ (C3's anchor at the
    // bounds' x = 0), then random ones.
    let met = [
        vec![0.0, 0.5, 0.0, 0.40595796654036104],
        vec![0.0, 0.12041089126571436, 0.0, 0.22405306827031035],
    ];
    for k in 0..153 {
        let x: Vec<f64> = if k == 0 {
            cableloop::scene::design::design_vector(&opt2, &raw2)
        } else if k <= 2 {
            met[k - 1].clone()
        } else {
            let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            lo.iter()
                .zip(&hi)
                .map(|(l, h)| l + (h - l) * unit())
                .collect()
        };
        let (Ok(s2), Ok(s3)) = (
            Scene::from_file(&apply(&raw2, &opt2, &x), "d"),
            cableloop::scene::SpatialScene::from_file(&apply(&raw3, &opt3, &x)),
        ) else {
            panic!("design {x:?} refused in one dimension only or both");
        };
        let m2 = s2.metrics(&opt2, ContactModel::Fixed, false).unwrap();
        let m3 = s3.metrics(&opt3, ContactModel::Fixed, false).unwrap();
        if alike(&m2, &m3) {
            assert!(k == 0 || k > 2, "design {x:?} should differ");
            same += 1;
        } else {
            assert!(
                unstable_in_space(&s2, &s3),
                "design {x:?}: planar cost {} against spatial {}, and no planar equilibrium \
                 is unstable in space",
                m2.cost(),
                m3.cost()
            );
            explained += 1;
        }
    }
    println!("{same} designs alike, {explained} explained by out-of-plane instability");
    assert!(same >= 140, "{same} of 153 alike");
    let a = run_optimize(&raw2, &plane, ContactModel::Fixed, &|| {}).unwrap();
    let b = run_optimize(&raw3, &space, ContactModel::Fixed, &|| {}).unwrap();
    let (ca, cb) = (a.after.cost(), b.after.cost());
    println!("optimum: planar {ca}°, spatial {cb}°");
    assert!(a.after.feasible() && b.after.feasible());
    assert!((ca - cb).abs() < 1e-3, "planar {ca}°, spatial {cb}°");
    // Each optimum costs the same in the other dimension.
    let s3 = cableloop::scene::SpatialScene::from_file(&apply(&raw3, &opt3, &a.x_after)).unwrap();
    let s2 = Scene::from_file(&apply(&raw2, &opt2, &b.x_after), "d").unwrap();
    let c3 = s3
        .metrics(&opt3, ContactModel::Fixed, false)
        .unwrap()
        .cost();
    let c2 = s2
        .metrics(&opt2, ContactModel::Fixed, false)
        .unwrap()
        .cost();
    assert!(
        (c3 - ca).abs() < 1e-12 && (c2 - cb).abs() < 1e-12,
        "{c3} {ca} {c2} {cb}"
    );
}

/// The spatial objective's continuation ([`cableloop::solvers::spatial::follow`]: Gauss–Newton
/// from the previous sample's orientation) picks what the whole covering of SO(3) picks with
/// the same reference: the physical equilibrium nearest it. Along the objective's samples of
/// GRAB with its loop (both contact models, every study δt) and of the lifted paper robot,
/// every sample's orientation within 1e-9 rad of the covering's.
#[test]
fn the_followed_branch_is_the_coverings_nearest() {
    use cableloop::model::ContactModel;
    use cableloop::solvers::spatial::{angle_between, physical, solve_loaded};
    use cableloop::study::spatial::follow_path;
    let mut checked = 0;
    for name in ["grab33_loop.toml", "cirp2018_3d.toml"] {
        let (_, _, scene) = spatial(name);
        let opt = scene.optimize.clone().unwrap();
        let samples = scene.path(opt.samples).sample();
        for contact in [ContactModel::Fixed, ContactModel::Wrap] {
            let natural = follow_path(
                &scene.robot,
                contact,
                &samples,
                &cableloop::model::Loads::every(0.0),
                None,
            );
            for loads in scene.study.delta_t.loads() {
                let track = follow_path(&scene.robot, contact, &samples, loads, Some(&natural));
                let mut reference = nalgebra::Rotation3::identity();
                for (k, e) in track.iter().enumerate() {
                    if (k == 0 || track[k - 1].is_none())
                        && let Some(n) = &natural[k]
                    {
                        reference = n.rot_bp;
                    }
                    let all = solve_loaded(&scene.robot, contact, &samples[k].p_b, loads);
                    let nearest = physical(&all, &reference);
                    match (e, nearest) {
                        (Some(e), Some(n)) => {
                            let gap = angle_between(&e.rot_bp, &n.rot_bp);
                            assert!(gap < 1e-9, "{name} {contact:?} {loads:?} sample {k}: {gap}");
                            reference = e.rot_bp;
                        }
                        (None, None) => {}
                        (e, n) => panic!(
                            "{name} {contact:?} sample {k}: {:?} vs {:?}",
                            e.is_some(),
                            n.is_some()
                        ),
                    }
                    checked += 1;
                }
            }
        }
    }
    println!("{checked} (δt, sample) pairs checked");
}

/// The design rules in space, by hand on GRAB with its loop: moving the drum by d = (0.01,
/// −0.02, 0.005) moves both strands' anchors, the end-effector's centre and the drum's and
/// end-effector's shapes by d, leaves C3, C4 and the support's shape, and moves the support's
/// CoM by −(m_drum + m_ee)/m_support · d = −(0.3 + 0.5)/7.2064 · d, so that the parts still
/// add up to platform.com; optimized.toml's rewrite keeps the comments and reads back. A wider
/// drum moves the strands' anchors out along their radii.
#[test]
fn a_spatial_design_moves_what_rides_on_the_drum() {
    use cableloop::scene::DesignField;
    use cableloop::scene::design::{rewrite, set_fields};
    let (text, _, _) = spatial("grab33_loop.toml");
    // Without [optimize], whose closed z bounds would refuse the drum's move in z.
    let text = text
        .split("\n# `cableloop optimize`")
        .next()
        .unwrap()
        .to_string();
    let (raw, before) = cableloop::scene::SpatialScene::read(&text, "grab").unwrap();
    let d = [0.01, -0.02, 0.005];
    let c = [-0.15, -0.24, 0.26];
    let moved: Vec<f64> = c.iter().zip(d).map(|(c, d)| c + d).collect();
    let after = set_fields(&raw, &[(DesignField::DrumCentre(0), moved)]);
    let new = rewrite(&text, &raw, &after).unwrap();
    let (_, back) = cableloop::scene::SpatialScene::read(&new, "moved").unwrap();
    let shift = nalgebra::Vector3::from(d);
    for i in 0..4 {
        let expected = if i < 2 {
            shift
        } else {
            nalgebra::Vector3::zeros()
        };
        let got = back.robot.cables[i].b_p - before.robot.cables[i].b_p;
        assert!((got - expected).norm() < 1e-12, "cable {i}: {got:?}");
    }
    let (m0, m1) = (
        before.mechanism.as_ref().unwrap(),
        back.mechanism.as_ref().unwrap(),
    );
    let k = (0.3 + 0.5) / 7.2064;
    let support = m1.support.com_p - m0.support.com_p;
    assert!((support + k * shift).norm() < 1e-12, "{support:?}");
    assert!(
        new.contains("# the loop's first strand")
            && new.contains("ee_centre = [-0.14, -0.26, 0.145]")
    );
    assert!(
        new.contains("centre = [-0.14, -0.26, 0.265]"),
        "the drum's shape moved"
    );
    assert!(
        new.contains("hull = [[-0.1296, -0.2042, 0.17]"),
        "the support's did not"
    );
    // The drum's radius 0.03 → 0.045: each strand's anchor 1.5 times as far from the centre,
    // on the same side (the scene's rim rule then holds: it reads back).
    let wider = set_fields(&raw, &[(DesignField::DrumRadius(0), vec![0.045])]);
    let wide_text = rewrite(&text, &raw, &wider).unwrap();
    let (_, wide) = cableloop::scene::SpatialScene::read(&wide_text, "w").unwrap();
    let c = before.robot.loops[0].c_p;
    for i in 0..2 {
        let (b0, b1) = (before.robot.cables[i].b_p - c, wide.robot.cables[i].b_p - c);
        assert!((b1 - b0 * 1.5).norm() < 1e-12, "strand {i}: {b1:?}");
    }
}
