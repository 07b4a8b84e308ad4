//! Redundant robots (`study::held` on `scenes/cogiro_loop.toml`, CoGiRo with a cable loop):
//! the scene's class and rules, the round trip (winch lengths from the distribution give the
//! desired pose back), the loop's law under load, the stretch law of the tilt, and rapier3d
//! holding the same winch lengths against the elasto-geometric statics.

mod common;

use cableloop::model::{ContactModel, Loads, RobotClass};
use cableloop::scene::{SpatialScene, Tensions};
use cableloop::sim3d::Settler3;
use cableloop::solvers::distribution::Method;
use cableloop::solvers::spatial::angle_between;
use cableloop::study::held::{HeldAnswer, settle_held, solve_held};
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
    let mech = scene.mechanism.as_ref().unwrap();
    let mut settler = Settler3::new(
        &scene.robot,
        mech,
        contact,
        &scene.simulation,
        &scene.via_b[0],
    )
    .unwrap();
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
