//! Redundant robots (`study::held` on `scenes/cogiro_loop.toml`, CoGiRo with a cable loop):
//! the scene's class and rules, the round trip (winch lengths from the distribution give the
//! desired pose back), the loop's law under load, the stretch law of the tilt, and rapier3d
//! holding the same winch lengths against the elasto-geometric statics.

mod common;

use cableloop::model::{ContactModel, Loads, RobotClass};
use cableloop::scene::{SpatialScene, Tensions};
use cableloop::solvers::distribution::Method;
use cableloop::solvers::spatial::angle_between;
use cableloop::study::held::{HeldAnswer, HeldSettler, settle_held, solve_held};
use nalgebra::Rotation3;

fn cogiro() -> SpatialScene {
    common::spatial_scene("cogiro_loop.toml")
}

/// The answers at every via point of the scene, level MP, for every study δt.
fn answers(scene: &SpatialScene, contact: ContactModel) -> Vec<HeldAnswer> {
    let tensions = scene
        .tensions
        .as_ref()
        .expect("a redundant scene has [tensions]");
    let loads = scene.study.delta_t.loads().to_vec();
    scene
        .via_b
        .iter()
        .map(|p| {
            solve_held(
                &scene.robot,
                tensions,
                contact,
                p,
                &Rotation3::identity(),
                &loads,
            )
        })
        .collect()
}

#[test]
fn cogiro_with_a_loop_is_redundant_and_needs_its_tension_bounds() {
    let scene = cogiro();
    // 9 cables, 1 loop: 8 hold 6 degrees of freedom.
    assert_eq!(scene.robot.class(), RobotClass::Redundant);
    let t = scene.tensions.unwrap();
    assert_eq!((t.min.get(), t.max.get()), (100.0, 5000.0));
    assert_eq!(t.method, Method::MinimumNorm);

    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/cogiro_loop.toml"
    ))
    .unwrap();
    let start = text.find("\n[tensions]").unwrap();
    let end = start + text[start..].find("\n\n").unwrap();
    let without = format!("{}{}", &text[..start], &text[end..]);
    let e = SpatialScene::from_toml(&without, "x.toml").unwrap_err();
    assert_eq!(e.field, "tensions");
    assert!(e.problem.contains("redundant"), "{}", e.problem);
    let inverted = text.replace("max = 5000.0", "max = 50.0");
    let e = SpatialScene::from_toml(&inverted.replace("min = 100.0", "min = 60.0"), "x.toml")
        .unwrap_err();
    assert_eq!(e.field, "tensions.max");
    let closed = text.replace("method = \"minimum-norm\"", "method = \"closed-form\"");
    let c = SpatialScene::from_toml(&closed, "x.toml").unwrap();
    assert_eq!(c.tensions.unwrap().method, Method::ClosedForm);
    let bad = text.replace("method = \"minimum-norm\"", "method = \"least-squares\"");
    let e = SpatialScene::from_toml(&bad, "x.toml").unwrap_err();
    assert_eq!(e.field, "tensions.method");

    // A cable's stiffness, or its modulus and section, not both, not one of the pair.
    let both = text.replacen("stiffness = 2e5", "stiffness = 2e5\nmodulus = 1e11", 1);
    let e = SpatialScene::from_toml(&both, "x.toml").unwrap_err();
    assert_eq!(e.field, "cables[0].stiffness");
    let half = text.replacen("stiffness = 2e5", "modulus = 1e11", 1);
    let e = SpatialScene::from_toml(&half, "x.toml").unwrap_err();
    assert_eq!(e.field, "cables[0].section");
    let half = text.replacen("stiffness = 2e5", "section = 1e-5", 1);
    let e = SpatialScene::from_toml(&half, "x.toml").unwrap_err();
    assert_eq!(e.field, "cables[0].modulus");
    let bad = text.replacen("stiffness = 2e5", "modulus = -1.0\nsection = 1e-5", 1);
    let e = SpatialScene::from_toml(&bad, "x.toml").unwrap_err();
    assert!(e.field.starts_with("cables[0].modulus"), "{}", e.field);

    // An under-constrained robot needs none (GRAB with its loop: 4 cables, 1 loop).
    let grab = common::spatial_scene("grab33_loop.toml");
    assert_eq!(grab.robot.class(), RobotClass::UnderConstrained);
    assert!(grab.tensions.is_none());
}

/// The winch lengths set from the distribution with δt = 0 hold the MP at the desired pose:
/// the elasto-geometric statics started there stays (pose to 1e-12), carrying the
/// distribution's tensions (to 1e-7 N); the distribution balances the pose and stays within
/// the bounds with its margin; the redundancy is 9 cables − rank 7 = 2.
#[test]
fn winches_from_the_distribution_hold_the_desired_pose() {
    let scene = cogiro();
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        for a in answers(&scene, contact) {
            let w = a
                .winches
                .as_ref()
                .expect("every via point has a distribution");
            assert_eq!(w.distribution.redundancy, 2);
            assert!(
                w.distribution.margin > 50.0,
                "margin {}",
                w.distribution.margin
            );
            let t = &w.distribution.tensions;
            assert!(
                t.iter()
                    .all(|&x| (100.0 - 1e-6..=5000.0 + 1e-6).contains(&x))
            );
            let zero = &a.loads[0];
            assert_eq!(zero.loads, Loads::every(0.0));
            let rest = zero.rest.as_ref().unwrap().as_ref().unwrap();
            assert!(
                (rest.pose.p_b - a.p_b).norm() < 1e-12,
                "{contact:?} {:?}",
                rest.pose
            );
            assert!(angle_between(&rest.pose.rot_bp, &a.rot_bp) < 1e-12);
            for (x, y) in rest.tensions.iter().zip(t.iter()) {
                assert!((x - y).abs() < 1e-7, "{contact:?}: {x} vs {y}");
            }
            assert!(rest.stable && rest.slack.is_empty());
        }
    }
}

/// With fixed anchor points each strand pulls on its anchor at the rim, ±r from the drum's
/// centre along e ⊥ the drum axis, so the drum's balance about its axis is r (t2 − t1) = r δt
/// whatever the strands' directions when they lie in the drum's plane — and off it by the
/// fleet angle, t2 cos β2 − t1 cos β1 = δt. At the workspace's centre the strands lie in the
/// drum's plane (the scene's construction): t(C1b) − t(C1a) = δt to 1e-6 N at rest, so the
/// drum turned until the strands' stretch carried the load; and each tilt is > 0 under load.
#[test]
fn the_held_mp_carries_the_loop_load_in_its_strands() {
    let scene = cogiro();
    let a = &answers(&scene, ContactModel::Fixed)[0];
    for load in &a.loads {
        let rest = load.rest.as_ref().unwrap().as_ref().unwrap();
        let d = load.loads.of(0);
        let (t1, t2) = (rest.tensions[0], rest.tensions[1]);
        assert!((t2 - t1 - d).abs() < 1e-6, "δt {d}: {t2} − {t1}");
        if d != 0.0 {
            assert!(load.tilt(&a.rot_bp).unwrap() > 1e-6, "δt {d}");
            assert!(rest.pose.phi[0].abs() > 1e-4, "the drum turns under {d} N");
        }
    }
}

/// The tilt of a redundant robot comes from the cables' stretch: the MP's stiffness is
/// Σ k_i ∇ℓ_i ∇ℓ_iᵀ plus the tensions' geometric term, which for the rotations is of order
/// t |b| / (k |b|²) ≈ 300 N · 0.5 m / (2e5 N/m · 0.25 m²) ≈ 3e-3 of the elastic one. So ten
/// times stiffer cables (the same distribution) tilt the MP ten times less, to within
/// 9 × 3e-3 ≈ 0.03 (measured 9.9888 at the centre). An MP held rigidly by its winches — the
/// stretch left out — would not tilt at all; a tilt set by gravity and geometry, as on an
/// under-constrained robot, would not scale.
#[test]
fn ten_times_stiffer_cables_tilt_the_mp_ten_times_less() {
    let scene = cogiro();
    let mut stiff = cogiro();
    for c in &mut stiff.robot.cables {
        c.stiffness *= 10.0;
    }
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        for (a, b) in answers(&scene, contact)
            .iter()
            .zip(answers(&stiff, contact))
        {
            for (la, lb) in a.loads.iter().zip(&b.loads).skip(1) {
                let (ta, tb) = (la.tilt(&a.rot_bp).unwrap(), lb.tilt(&b.rot_bp).unwrap());
                let ratio = ta / tb;
                assert!(
                    (ratio - 10.0).abs() < 0.03,
                    "{contact:?} {:?}: ratio {ratio}",
                    a.p_b
                );
            }
        }
    }
}

/// rapier3d holding the same winch lengths (its own cable, pulley and drum geometry from the
/// bodies' transforms) settles where the elasto-geometric statics rests, within 1e-5° and
/// 1e-6 m at every via point and study δt, the tensions within 1e-3 N. The tilts are
/// 5e-4–3.6e-3°: a simulation without the loop's load, or without the drum's turn, fails.
#[test]
fn rapier3d_holding_the_winches_rests_on_the_elastic_statics() {
    let scene = cogiro();
    let contact = scene.simulation.contact;
    let mut settler = HeldSettler::new(&scene, None, contact, &scene.via_b[0]).unwrap();
    let mut worst = (0.0_f64, 0.0_f64, 0.0_f64);
    for a in answers(&scene, contact) {
        let sims = settle_held(&mut settler, &a).unwrap();
        for (load, sim) in a.loads.iter().zip(&sims) {
            let rest = load.rest.as_ref().unwrap().as_ref().unwrap();
            let s = sim.as_ref().unwrap_or_else(|e| panic!("{:?}: {e}", a.p_b));
            let angle = angle_between(&s.config.rot_bp, &rest.pose.rot_bp).to_degrees();
            let shift = (s.config.p_b - rest.pose.p_b).norm();
            let dt = s
                .tensions
                .iter()
                .zip(&rest.tensions)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            worst = (worst.0.max(angle), worst.1.max(shift), worst.2.max(dt));
            assert!(angle < 1e-5, "{:?} δt {}: {angle}°", a.p_b, load.loads);
            assert!(shift < 1e-6, "{:?} δt {}: {shift} m", a.p_b, load.loads);
            assert!(dt < 1e-3, "{:?} δt {}: {dt} N", a.p_b, load.loads);
        }
    }
    eprintln!(
        "worst: {:.2e}°, {:.2e} m, {:.2e} N",
        worst.0, worst.1, worst.2
    );
}

/// A pose no distribution within the bounds holds is a per-pose condition: the winches are not
/// set, and no rest is computed. With bounds [100, 150] N the MP's 893 N weight cannot be held
/// at the workspace's centre (its minimum-norm distribution within [100, 5000] N carries
/// 203–391 N).
#[test]
fn a_pose_without_a_distribution_is_a_condition() {
    let scene = cogiro();
    let tight = Tensions {
        max: cableloop::scene::values::Positive::new(150.0).unwrap(),
        ..scene.tensions.unwrap()
    };
    let loads = [Loads::every(0.0)];
    let a = solve_held(
        &scene.robot,
        &tight,
        ContactModel::Fixed,
        &scene.via_b[0],
        &Rotation3::identity(),
        &loads,
    );
    assert!(a.winches.is_err(), "{:?}", a.winches);
    assert!(a.loads[0].rest.is_none());
    assert!(!a.held(0));
    for (_, d) in &a.loads[0].distributions {
        assert!(d.is_err());
    }
}

/// The map's wrench-feasible layer against the distribution solved alone: at every via point
/// and study δt (one-point maps), the largest margin m (a linear programme) is where the least-
/// norm programme on bounds shrunk by s turns infeasible (feasible at s = m − 1e-4 N, not at
/// m + 1e-4 N), and the loop's capacity range [δ_lo, δ_hi] (two more linear programmes) where
/// the least-norm programme on the balance under δt turns infeasible (feasible 1e-4 N inside
/// each end, not 1e-4 N outside); a cell is feasible exactly when m ≥ 0.
#[test]
fn the_map_layer_agrees_with_the_distribution_solved_alone() {
    use cableloop::solvers::distribution::{Balance, Bounds, minimum_norm};
    use cableloop::study::held::run_held_map;
    use cableloop::study::spatial::SpatialMapSpec;
    let scene = cogiro();
    let tensions = scene.tensions.unwrap();
    let (lo, hi) = (tensions.min.get(), tensions.max.get());
    let loads = scene.study.delta_t.loads().to_vec();
    let contact = ContactModel::Wrap;
    let level = Rotation3::identity();
    let feasible =
        |b: &Balance, s: f64| minimum_norm(b, &Bounds::uniform(9, lo + s, hi - s)).is_ok();
    let mut checked = 0;
    for p in &scene.via_b {
        let spec = SpatialMapSpec {
            region: [p.x, p.x, p.y, p.y, p.z, p.z],
            grid: [1, 1, 1],
            delta_t: loads.clone(),
            contact,
        };
        let cells = run_held_map(&scene.robot, &tensions, &spec, &|| ()).unwrap();
        assert_eq!(cells.len(), loads.len());
        for c in &cells {
            let d = &loads[c.load];
            let b = Balance::spatial(&scene.robot, contact, p, &level, d).unwrap();
            let m = c.margin.unwrap();
            assert!(feasible(&b, m - 1e-4), "{p:?} {d}: margin {m}");
            assert!(!feasible(&b, m + 1e-4), "{p:?} {d}: margin {m}");
            assert_eq!(m >= 0.0, feasible(&b, 0.0), "{p:?} {d}");
            let (d_lo, d_hi) = c.load_range[0].unwrap();
            assert!(d_lo < 0.0 && d_hi > 0.0, "{p:?} {d}: [{d_lo}, {d_hi}]");
            let at = |x: f64| {
                Balance::spatial(&scene.robot, contact, p, &level, &Loads::every(x)).unwrap()
            };
            for (end, inward) in [(d_hi, -1e-4), (d_lo, 1e-4)] {
                assert!(feasible(&at(end + inward), 0.0), "{p:?}: {end}");
                assert!(!feasible(&at(end - inward), 0.0), "{p:?}: {end}");
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 20);
}

/// E·A / L: CoGiRo with each cable given by a modulus and a section such that
/// E·A_i = 2e5 N/m × L_i, L_i the winch length its 2e5 N/m cable gets at the workspace centre.
/// There the winches are the same (L + t/k = ℓ either way: L = ℓ / (1 + t/(E·A)) with
/// E·A = k L), and so is the held rest under every load (tilt to 1e-9 relative, tensions to
/// 1e-7 N; a law k = E·A/ℓ instead of E·A/L moves the winches by 2e-8 of their length and
/// fails). At another via point the cables are 1.5–3.5 m shorter or longer, so E·A/L differs
/// from 2e5 N/m and so does the tilt (by > 1 %). rapier3d, with the tendon law of its own,
/// holding the E·A winches settles on the E·A statics within 1e-5° at both points.
#[test]
fn a_cable_of_modulus_and_section_is_stiff_as_ea_over_its_length() {
    let scene = cogiro();
    let contact = ContactModel::Wrap;
    let centre = &answers(&scene, contact)[0];
    let lengths = centre.winches.as_ref().unwrap().lengths.clone();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/cogiro_loop.toml"
    ))
    .unwrap();
    let mut parts = text.split("stiffness = 2e5");
    let mut ea_text = parts.next().unwrap().to_string();
    for (l, rest) in lengths.iter().zip(parts) {
        let modulus = 2e5 * l / 1e-5;
        ea_text.push_str(&format!("modulus = {modulus:e}\nsection = 1e-5"));
        ea_text.push_str(rest);
    }
    let ea = SpatialScene::from_toml(&ea_text, "ea.toml").unwrap();
    for (c, l) in ea.robot.cables.iter().zip(&lengths) {
        assert!((c.axial.unwrap() - 2e5 * l).abs() < 1e-6 * 2e5 * l);
    }
    let ea_answers = answers(&ea, contact);
    let at_centre = &ea_answers[0];
    let w = at_centre.winches.as_ref().unwrap();
    for (a, b) in w.lengths.iter().zip(&lengths) {
        assert!((a - b).abs() < 1e-12 * b, "{a} vs {b}");
    }
    for (la, lb) in at_centre.loads.iter().zip(&centre.loads).skip(1) {
        let (ta, tb) = (
            la.tilt(&at_centre.rot_bp).unwrap(),
            lb.tilt(&centre.rot_bp).unwrap(),
        );
        assert!((ta - tb).abs() < 1e-9 * tb, "{ta} vs {tb}");
        let (ra, rb) = (
            la.rest.as_ref().unwrap().as_ref().unwrap(),
            lb.rest.as_ref().unwrap().as_ref().unwrap(),
        );
        for (x, y) in ra.tensions.iter().zip(&rb.tensions) {
            assert!((x - y).abs() < 1e-7, "{x} vs {y}");
        }
    }
    let elsewhere = (&ea_answers[1], &answers(&scene, contact)[1]);
    for (la, lb) in elsewhere.0.loads.iter().zip(&elsewhere.1.loads).skip(1) {
        let (ta, tb) = (
            la.tilt(&elsewhere.0.rot_bp).unwrap(),
            lb.tilt(&elsewhere.1.rot_bp).unwrap(),
        );
        assert!(
            (ta - tb).abs() > 0.01 * tb,
            "{ta} vs {tb}: E·A/L should differ from 2e5 N/m here"
        );
    }
    let mut settler = HeldSettler::new(&ea, None, contact, &ea.via_b[0]).unwrap();
    for a in &ea_answers[..2] {
        for (load, sim) in a.loads.iter().zip(settle_held(&mut settler, a).unwrap()) {
            let rest = load.rest.as_ref().unwrap().as_ref().unwrap();
            let s = sim.unwrap();
            let angle = angle_between(&s.config.rot_bp, &rest.pose.rot_bp).to_degrees();
            assert!(angle < 1e-5, "{:?} δt {}: {angle}°", a.p_b, load.loads);
        }
    }
}

/// A robot with 4 or 5 cables holding 6 degrees of freedom is under-constrained, but the
/// search over SO(3) solves for at most 3 tensions with the orientation: it loads (its class
/// named) and every statics refuses it, saying why (CoGiRo's C2…C6 alone: 5 cables, no loop).
#[test]
fn five_cables_in_space_are_refused_by_every_statics() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/cogiro_loop.toml"
    ))
    .unwrap();
    let start = text.find("\n[[cables]]").unwrap();
    let c2 = text.find("name = \"C2\"").unwrap();
    let c7 = text.find("\n[[cables]]\nname = \"C7\"").unwrap();
    let loops = text.find("\n[[loops]]").unwrap();
    let tensions = text.find("\n[tensions]").unwrap();
    let mechanism = text.find("\n# The articulated MP").unwrap();
    let five = format!(
        "{}\n[[cables]]\n{}{}",
        &text[..start],
        &text[c2..c7],
        &text[tensions..mechanism]
    );
    assert!(loops > c7);
    let scene = SpatialScene::from_toml(&five, "five.toml").unwrap();
    assert_eq!(scene.robot.cables.len(), 5);
    assert_eq!(scene.robot.class(), RobotClass::UnderConstrained);
    let e = cableloop::solvers::spatial::check_architecture(&scene.robot).unwrap_err();
    assert!(
        e.reason.contains("leave 5 unknown tensions"),
        "{}",
        e.reason
    );
}

/// Every equilibrium of CoGiRo with its loop held at the workspace's centre
/// (`study::held::every_equilibrium`, 64 orientations over SO(3) as starts), fixed anchors, δt
/// 0 and 200 N: the first is the rest reached from the desired pose; the others (MP turned by
/// 85–180°, moved by 1–4 m) each leave two to five cables slack, so the desired pose is the
/// only taut and stable one — and a covering four times denser (256) finds no other taut and
/// stable one (it finds one more equilibrium, stable with C3 and C5 slack: completeness of the
/// slack ones is not met at 64).
#[test]
fn the_desired_pose_is_the_only_taut_stable_equilibrium_of_the_held_mp() {
    use cableloop::study::held::every_equilibrium;
    let scene = cogiro();
    let tensions = scene.tensions.as_ref().unwrap();
    let loads = [Loads::every(0.0), Loads::every(200.0)];
    let level = Rotation3::identity();
    let p = &scene.via_b[0];
    let mut a = solve_held(
        &scene.robot,
        tensions,
        ContactModel::Fixed,
        p,
        &level,
        &loads,
    );
    let mut dense = a.clone();
    every_equilibrium(&scene.robot, &mut a, 64);
    every_equilibrium(&scene.robot, &mut dense, 256);
    for (load, more) in a.loads.iter().zip(&dense.loads) {
        let rest = load.rest.as_ref().unwrap().as_ref().unwrap();
        assert!(load.equilibria.len() >= 5, "{}", load.equilibria.len());
        let first = &load.equilibria[0];
        assert!(angle_between(&first.pose.rot_bp, &rest.pose.rot_bp) < 1e-9);
        for (k, e) in load.equilibria.iter().enumerate().skip(1) {
            assert!(e.slack.len() >= 2, "{k}: {:?}", e.slack);
        }
        for list in [&load.equilibria, &more.equilibria] {
            let physical = list
                .iter()
                .filter(|e| e.stable && e.slack.is_empty())
                .count();
            assert_eq!(physical, 1, "δt {}", load.loads);
        }
        eprintln!(
            "δt {}: {} equilibria (64 starts), {} (256)",
            load.loads,
            load.equilibria.len(),
            more.equilibria.len()
        );
    }
}
