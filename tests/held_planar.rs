//! Planar robots whose winches fix the pose (`scenes/cirp2018_held.toml`: the paper's robot
//! with two cables added from below) and the planar lift the held statics take them through
//! (`SpatialRobot::lift`, `SpatialRobot::planar`): the lift's balance against Eq. (11)'s planar
//! one, the stiff limit against Approach 1 (today's planar solver), the round trip, and
//! rapier2d (the planar simulation, its own geometry) holding the same winches.

mod common;

use cableloop::model::spatial::SpatialRobot;
use cableloop::model::{ContactModel, Loads, RobotClass};
use cableloop::scene::{AnyScene, Scene, SpatialScene};
use cableloop::solvers::approach1;
use cableloop::solvers::distribution::Balance;
use cableloop::solvers::elastic::{Pose, equilibrium};
use cableloop::solvers::spatial::angle_between;
use cableloop::study::held::{HeldSettler, settle_held, solve_held};
use nalgebra::{Rotation3, Vector2, Vector3};

fn planar(name: &str) -> Scene {
    let dir = env!("CARGO_MANIFEST_DIR");
    match AnyScene::load(format!("{dir}/scenes/{name}")).unwrap() {
        AnyScene::Planar(s) => *s,
        AnyScene::Spatial(_) => panic!("{name} is spatial"),
    }
}

fn rot_z(theta: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), theta)
}

fn lift(p: &Vector2<f64>) -> Vector3<f64> {
    Vector3::new(p.x, p.y, 0.0)
}

/// The paper's robot with C4 and C5 from below: 5 cables, 1 loop, 4 holding 3 DoF in the
/// plane, so redundant; its lift keeps that class (3 DoF, not the 6 of space, where 4 holding
/// cables would be under-constrained), and without `[tensions]` the scene is refused naming
/// the field.
#[test]
fn the_paper_robot_held_from_below_is_redundant_in_its_plane() {
    let scene = planar("cirp2018_held.toml");
    assert_eq!(scene.robot.class(), RobotClass::Redundant);
    let lifted = SpatialRobot::lift(&scene.robot);
    assert!(lifted.planar);
    assert_eq!(lifted.class(), RobotClass::Redundant);
    assert_eq!(
        planar("cirp2018.toml").robot.class(),
        RobotClass::UnderConstrained
    );
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/cirp2018_held.toml"
    ))
    .unwrap();
    let without = text.split("[tensions]").next().unwrap();
    let err = Scene::from_toml(without, "held.toml").unwrap_err();
    assert_eq!(err.field, "tensions", "{err}");
    assert!(
        err.problem.contains("hold its 3 degrees of freedom"),
        "{err}"
    );
}

/// The lift's balance (`Balance::spatial` over the lifted robot, its in-plane rows) equals the
/// planar one of Eq. (11)–(13) (`Balance::planar`, the planar model's own W and w_e) entry by
/// entry, at every via point, θ ∈ {0, 0.3} rad, δt ∈ {0, 20} N, both contact models: the rows
/// kept, their order, the drum's moment arms and the loop's load are the plane's. (Keeping z's
/// force row in place of the moment about z, or the drum's arm of the wrong sign, fails by
/// the size of a tension.) Also over the pulleys of `cirp2018_pulleys.toml`.
#[test]
fn the_lifts_balance_is_the_planar_balance() {
    let mut worst = 0.0_f64;
    // The held robot, and the paper's over pulleys (the lift's grooves in the plane).
    for name in ["cirp2018_held.toml", "cirp2018_pulleys.toml"] {
        let scene = planar(name);
        let lifted = SpatialRobot::lift(&scene.robot);
        for contact in [ContactModel::Fixed, ContactModel::Wrap] {
            for p in &scene.path.via_b {
                for theta in [0.0, 0.3] {
                    for dt in [0.0, 20.0] {
                        let plane = Balance::planar(&scene.robot, contact, p, theta, dt).unwrap();
                        let space = Balance::spatial(
                            &lifted,
                            contact,
                            &lift(p),
                            &rot_z(theta),
                            &Loads::every(dt),
                        )
                        .unwrap();
                        assert_eq!(plane.a.shape(), space.a.shape());
                        assert_eq!(plane.b.len(), space.b.len());
                        let gap = (&plane.a - &space.a)
                            .amax()
                            .max((&plane.b - &space.b).amax());
                        worst = worst.max(gap);
                        assert!(
                            gap < 1e-12,
                            "{name} {contact:?} P = {p:?} θ = {theta}: {gap:e}"
                        );
                    }
                }
            }
        }
    }
    eprintln!("worst entry gap {worst:e}");
}

/// The stiff limit in the plane against today's planar solver: winches at each cable's
/// geometric length at an Approach 1 equilibrium of the paper's (under-constrained) robot
/// (every via point × study δt × both contact models, each taut and stable one), every cable
/// 1e9 N/m, started there unstretched: the lift's elasto-geometric statics finds P within
/// 1e-6 m and θ within 1e-6 rad of Approach 1's and its tensions within 1e-4; at 1e7 N/m the
/// gap grows about a hundredfold (the 1/k sag: the limit approached, not met by
/// construction). Approach 1 brackets θ in one dimension with P given; the elastic statics
/// solves (x, y, θ, φ) from the lengths: two independent computations. The same over the
/// 10 mm pulleys of `cirp2018_pulleys.toml` (each length's arc on its pulley: dropping it
/// misses by millimetres).
#[test]
fn stiff_cables_in_the_plane_tend_to_approach_1() {
    // The paper's robot, and the same over 10 mm pulleys (the lift's grooves in the plane).
    for name in ["cirp2018.toml", "cirp2018_pulleys.toml"] {
        stiff_limit(name);
    }
}

fn stiff_limit(name: &str) {
    let scene = planar(name);
    let mut robot = SpatialRobot::lift(&scene.robot);
    let deltas = scene.study.delta_t.values();
    let mut cases = Vec::new();
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        for p in &scene.path.via_b {
            for &dt in &deltas {
                let all = approach1::solve_with(&scene.robot, contact, p, dt).unwrap();
                for e in all.iter().filter(|e| e.taut && e.stable) {
                    cases.push((contact, *p, dt, e.theta, e.tensions.clone()));
                }
            }
        }
    }
    assert!(cases.len() >= 50, "{} cases", cases.len());
    let mut worst = [0.0_f64; 2];
    for (k_index, k) in [1e9, 1e7].into_iter().enumerate() {
        for c in robot.cables.iter_mut() {
            c.stiffness = k;
        }
        for (contact, p, dt, theta, t) in &cases {
            let (p3, rot) = (lift(p), rot_z(*theta));
            let lines = robot.lines(*contact, &p3, &rot).unwrap();
            let rest: Vec<f64> = lines
                .iter()
                .enumerate()
                .map(|(i, l)| robot.effective_length(i, l, &[0.0]))
                .collect();
            let start = Pose {
                p_b: p3,
                rot_bp: rot,
                phi: vec![0.0],
            };
            let e = equilibrium(&robot, *contact, &rest, &Loads::every(*dt), &start)
                .unwrap_or_else(|err| panic!("{contact:?} P = {p:?} δt = {dt}: {err}"));
            assert!(
                e.slack.is_empty() && e.stable,
                "{contact:?} P = {p:?} δt = {dt}"
            );
            assert!(e.pose.p_b.z == 0.0, "the MP stays in its plane");
            let gap = (e.pose.p_b - p3)
                .norm()
                .max(angle_between(&e.pose.rot_bp, &rot));
            worst[k_index] = worst[k_index].max(gap);
            if k_index == 0 {
                assert!(gap < 1e-6, "{contact:?} P = {p:?} δt = {dt}: {gap:e}");
                for (got, want) in e.tensions.iter().zip(t) {
                    assert!(
                        (got / want - 1.0).abs() < 1e-4,
                        "{contact:?} P = {p:?} δt = {dt}: {got} vs {want}"
                    );
                }
            }
        }
    }
    let ratio = worst[1] / worst[0];
    eprintln!("{name}: worst gaps {worst:?}, ratio {ratio}");
    assert!(
        (90.0..110.0).contains(&ratio),
        "{name}: worst gaps {worst:?}, ratio {ratio}"
    );
}

/// The held planar robot at every via point, the MP level, every study δt, both contact
/// models: at δt = 0 the rest is the desired pose (the round trip: winches from the
/// distribution, 1e-12) with the distribution's tensions (1e-7 N); under load the MP tilts
/// (by 0.0048° at least, at 5 N: so a load dropped fails) and stays taut and stable; and rapier2d —
/// the planar simulation, its cables, drum and winches computed from its bodies' transforms —
/// holding the same winch lengths rests within 1e-5° and 1e-6 m of the elasto-geometric
/// statics, its tensions within 1e-3 N.
#[test]
fn rapier2d_holding_the_winches_rests_on_the_planar_elastic_statics() {
    let scene = planar("cirp2018_held.toml");
    let lifted = SpatialScene::lift(&scene);
    let tensions = lifted.tensions.as_ref().unwrap();
    let loads = lifted.study.delta_t.loads().to_vec();
    let mut worst = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut least_tilt = f64::INFINITY;
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        let mut settler =
            HeldSettler::new(&lifted, Some(&scene), contact, &lifted.via_b[0]).unwrap();
        for p in &lifted.via_b {
            let level = Rotation3::identity();
            let a = solve_held(&lifted.robot, tensions, contact, p, &level, &loads);
            let w = a.winches.as_ref().unwrap();
            for (k, load) in a.loads.iter().enumerate() {
                let rest = load.rest.as_ref().unwrap().as_ref().unwrap();
                assert!(a.held(k), "{contact:?} {p:?} δt {}", load.loads);
                let tilt = load.tilt(&level).unwrap().to_degrees();
                if load.loads.is_zero() {
                    assert!(tilt < 1e-12 && (rest.pose.p_b - p).norm() < 1e-12, "{p:?}");
                    for (x, y) in rest.tensions.iter().zip(w.distribution.tensions.iter()) {
                        assert!((x - y).abs() < 1e-7, "{p:?}: {x} vs {y}");
                    }
                } else {
                    least_tilt = least_tilt.min(tilt);
                }
            }
            let sims = settle_held(&mut settler, &a).unwrap();
            for (load, sim) in a.loads.iter().zip(&sims) {
                let rest = load.rest.as_ref().unwrap().as_ref().unwrap();
                let s = sim.as_ref().unwrap_or_else(|e| panic!("{p:?}: {e}"));
                let angle = angle_between(&s.config.rot_bp, &rest.pose.rot_bp).to_degrees();
                let shift = (s.config.p_b - rest.pose.p_b).norm();
                let dt = (s.tensions.iter().zip(&rest.tensions))
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
                worst = (worst.0.max(angle), worst.1.max(shift), worst.2.max(dt));
                assert!(
                    angle < 1e-5,
                    "{contact:?} {p:?} δt {}: {angle}°",
                    load.loads
                );
                assert!(
                    shift < 1e-6,
                    "{contact:?} {p:?} δt {}: {shift} m",
                    load.loads
                );
                assert!(dt < 1e-3, "{contact:?} {p:?} δt {}: {dt} N", load.loads);
            }
        }
    }
    eprintln!(
        "worst: {:.2e}°, {:.2e} m, {:.2e} N; least tilt under load {least_tilt:.2e}°",
        worst.0, worst.1, worst.2
    );
    assert!(least_tilt > 4e-3, "{least_tilt}");
}

/// Planar cables of modulus and section: E·A made 1e5 N/m × L_i for the unstretched lengths
/// L_i that the 1e5 N/m winches hold at V1 (so E·A / L_i = 1e5 N/m exactly there) gives the
/// same winches at V1 (1e-12) and the same tilt under every load (1e-9 relative), while at V7
/// (other lengths, other E·A / L) the tilt differs by more than 1 %; rapier2d's own tendon law
/// (E·A over its winch's rest length) holds those winches within 1e-5° of the statics at V1
/// and V7. A law over the stretched length instead of L shifts each stiffness by t/E·A
/// (1e-3 here) and misses the 1e-12.
#[test]
fn planar_cables_of_modulus_and_section_are_stiff_as_ea_over_their_length() {
    let scene = planar("cirp2018_held.toml");
    let lifted = SpatialScene::lift(&scene);
    let contact = scene.simulation.contact;
    let tensions = lifted.tensions.unwrap();
    let loads = lifted.study.delta_t.loads().to_vec();
    let level = Rotation3::identity();
    let held = |s: &SpatialScene, k: usize| {
        solve_held(&s.robot, &tensions, contact, &s.via_b[k], &level, &loads)
    };
    let (v1, v7) = (held(&lifted, 0), held(&lifted, 6));
    let lengths = v1.winches.as_ref().unwrap().lengths.clone();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/cirp2018_held.toml"
    ))
    .unwrap();
    let mut ea_text = String::new();
    let mut i = 0;
    for line in text.lines() {
        ea_text.push_str(line);
        ea_text.push('\n');
        if line.starts_with("anchor = ") {
            let modulus = 1e5 * lengths[i] / 1e-5;
            ea_text.push_str(&format!("modulus = {modulus:e}\nsection = 1e-5\n"));
            i += 1;
        }
    }
    assert_eq!(i, 5);
    let ea_planar = Scene::from_toml(&ea_text, "ea.toml").unwrap();
    for (c, l) in ea_planar.robot.cables.iter().zip(&lengths) {
        assert!((c.axial.unwrap() - 1e5 * l).abs() < 1e-6 * 1e5 * l);
    }
    let ea = SpatialScene::lift(&ea_planar);
    let (e1, e7) = (held(&ea, 0), held(&ea, 6));
    for (a, b) in e1.winches.as_ref().unwrap().lengths.iter().zip(&lengths) {
        assert!((a - b).abs() < 1e-12 * b, "{a} vs {b}");
    }
    for k in 1..loads.len() {
        let (ta, tb) = (
            e1.loads[k].tilt(&level).unwrap(),
            v1.loads[k].tilt(&level).unwrap(),
        );
        assert!((ta - tb).abs() < 1e-9 * tb, "V1: {ta} vs {tb}");
        let (ta, tb) = (
            e7.loads[k].tilt(&level).unwrap(),
            v7.loads[k].tilt(&level).unwrap(),
        );
        assert!((ta - tb).abs() > 0.01 * tb, "V7: {ta} vs {tb}");
    }
    let mut settler = HeldSettler::new(&ea, Some(&ea_planar), contact, &ea.via_b[0]).unwrap();
    for a in [&e1, &e7] {
        for (load, sim) in a.loads.iter().zip(settle_held(&mut settler, a).unwrap()) {
            let rest = load.rest.as_ref().unwrap().as_ref().unwrap();
            let s = sim.unwrap();
            let angle = angle_between(&s.config.rot_bp, &rest.pose.rot_bp).to_degrees();
            assert!(angle < 1e-5, "{:?} δt {}: {angle}°", a.p_b, load.loads);
        }
    }
}

/// Every equilibrium with the winches held (`study::held::every_equilibrium`, 36 turns about z
/// as starts): at every via point × study δt × both contact models the first is the rest
/// reached from the desired pose (1e-9), it is the only taut and stable one, and a covering
/// four times denser (144 starts) finds the same equilibria (their number, each pose within
/// 1e-6): here the held MP's other equilibrium is the MP turned over (≈ 179°), taut and
/// unstable.
#[test]
fn every_equilibrium_of_the_held_planar_robot_is_found() {
    use cableloop::study::held::every_equilibrium;
    let scene = planar("cirp2018_held.toml");
    let lifted = SpatialScene::lift(&scene);
    let tensions = lifted.tensions.as_ref().unwrap();
    let loads = lifted.study.delta_t.loads().to_vec();
    let level = Rotation3::identity();
    let robot = &lifted.robot;
    let mut counts = Vec::new();
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        for p in &lifted.via_b {
            let mut a = solve_held(robot, tensions, contact, p, &level, &loads);
            let mut dense = a.clone();
            every_equilibrium(robot, &mut a, 36);
            every_equilibrium(robot, &mut dense, 144);
            for (load, more) in a.loads.iter().zip(&dense.loads) {
                let rest = load.rest.as_ref().unwrap().as_ref().unwrap();
                let first = &load.equilibria[0];
                assert!((first.pose.p_b - rest.pose.p_b).norm() < 1e-9, "{p:?}");
                assert!(angle_between(&first.pose.rot_bp, &rest.pose.rot_bp) < 1e-9);
                let physical: Vec<_> = (load.equilibria.iter())
                    .filter(|e| e.stable && e.slack.is_empty())
                    .collect();
                assert_eq!(physical.len(), 1, "{contact:?} {p:?} δt {}", load.loads);
                assert_eq!(load.equilibria.len(), more.equilibria.len(), "{p:?}");
                for (x, y) in load.equilibria.iter().zip(&more.equilibria) {
                    assert!((x.pose.p_b - y.pose.p_b).norm() < 1e-6, "{p:?}");
                    assert!(
                        angle_between(&x.pose.rot_bp, &y.pose.rot_bp) < 1e-6,
                        "{p:?}"
                    );
                }
                counts.push(load.equilibria.len());
            }
        }
    }
    eprintln!("equilibria per pose: {counts:?}");
}
