//! The elasto-geometric statics (`solvers::elastic`) against the geometrico-static solvers
//! over SO(3): the stiff limit and the pretensioned round trip.

mod common;

use cableloop::model::spatial::{SpatialRobot, exp_so3};
use cableloop::model::{ContactModel, Loads};
use cableloop::solvers::elastic::{Pose, equilibrium};
use cableloop::solvers::spatial::angle_between;
use cableloop::study::spatial::solve_loaded;
use nalgebra::{Rotation3, Vector3};

/// Each cable's effective length at (`p_b`, `rot_bp`), the drums at their reference.
fn lengths(
    robot: &SpatialRobot,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    rot: &Rotation3<f64>,
) -> Vec<f64> {
    let lines = robot.lines(contact, p_b, rot).unwrap();
    let phi = vec![0.0; robot.loops.len()];
    lines
        .iter()
        .enumerate()
        .map(|(i, l)| robot.effective_length(i, l, &phi))
        .collect()
}

/// A geometrico-static equilibrium: its contact model, load, P, ^bR_p and tensions.
type Case = (ContactModel, Loads, Vector3<f64>, Rotation3<f64>, Vec<f64>);

/// Every physical equilibrium of the scene's study (via points × loads × both models), with
/// the load it carries.
fn equilibria(name: &str) -> (SpatialRobot, Vec<Case>) {
    let scene = common::spatial_scene(name);
    let loads: Vec<Loads> = scene.study.delta_t.loads().to_vec();
    let mut out = Vec::new();
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        for p in &scene.via_b {
            for (a, load) in solve_loaded(&scene.robot, contact, p, &loads)
                .iter()
                .zip(&loads)
            {
                if let Some(e) = a.physical() {
                    out.push((contact, load.clone(), *p, e.rot_bp, e.tensions.clone()));
                }
            }
        }
    }
    (scene.robot, out)
}

/// A start 2° and 5 mm away from the equilibrium.
fn nudged(p: &Vector3<f64>, rot: &Rotation3<f64>, loops: usize) -> Pose {
    Pose {
        p_b: p + Vector3::new(0.003, -0.004, 0.0),
        rot_bp: exp_so3(&Vector3::new(0.02, -0.02, 0.01)) * rot,
        phi: vec![0.0; loops],
    }
}

/// Winches holding each cable's geometric length at a geometrico-static equilibrium (no
/// pretension) and every cable 1e9 N/m stiff, started there with no tension in any cable: the
/// MP sags by about t/k, so the elastic
/// equilibrium lies within 1e-6 m and 1e-6 rad of the geometric one and carries its tensions
/// to 1e-4; a hundred times softer (1e7 N/m) the gap grows about a hundredfold — the limit
/// is approached as 1/k, not met by construction.
#[test]
fn stiff_cables_tend_to_the_geometrico_static_equilibrium() {
    for name in ["grab33_loop.toml", "grab33.toml"] {
        let (mut robot, cases) = equilibria(name);
        assert!(cases.len() >= 10, "{name}: {} cases", cases.len());
        let mut worst = [0.0_f64; 2];
        for (k_index, k) in [1e9, 1e7].into_iter().enumerate() {
            for c in robot.cables.iter_mut() {
                c.stiffness = k;
            }
            for (contact, load, p, rot, t) in &cases {
                let rest = lengths(&robot, *contact, p, rot);
                // Started at the geometric pose with every cable unstretched (no tension
                // yet): the solver finds the stretch that carries the weight.
                let start = Pose {
                    p_b: *p,
                    rot_bp: *rot,
                    phi: vec![0.0; robot.loops.len()],
                };
                let e = equilibrium(&robot, *contact, &rest, load, &start).unwrap_or_else(|err| {
                    panic!("{name} {contact:?} P = {p:?} δt = {load}: {err}")
                });
                assert!(
                    e.slack.is_empty() && e.stable,
                    "{name} {contact:?} P = {p:?}"
                );
                let gap = (e.pose.p_b - p)
                    .norm()
                    .max(angle_between(&e.pose.rot_bp, rot));
                worst[k_index] = worst[k_index].max(gap);
                if k_index == 0 {
                    assert!(
                        gap < 1e-6,
                        "{name} {contact:?} P = {p:?} δt = {load}: {gap:e}"
                    );
                    for (got, want) in e.tensions.iter().zip(t) {
                        assert!(
                            (got / want - 1.0).abs() < 1e-4,
                            "{name} {contact:?} P = {p:?}: {got} vs {want}"
                        );
                    }
                }
            }
        }
        let ratio = worst[1] / worst[0];
        assert!(
            (90.0..110.0).contains(&ratio),
            "{name}: worst gaps {worst:?}, ratio {ratio}"
        );
    }
}

/// The winches at L_i = ℓ_i − t_i / k_i (the scene's own stiffness), so that the springs carry
/// exactly the geometric statics' tensions at its pose: started 2° and 5 mm away, the elastic
/// statics returns to that pose (P included, which it is not told) within 1e-9.
#[test]
fn pretensioned_winches_give_back_the_statics_pose() {
    let (robot, cases) = equilibria("grab33_loop.toml");
    for (contact, load, p, rot, t) in &cases {
        let rest: Vec<f64> = lengths(&robot, *contact, p, rot)
            .iter()
            .zip(t)
            .zip(&robot.cables)
            .map(|((l, t), c)| l - t / c.stiffness)
            .collect();
        let e = equilibrium(
            &robot,
            *contact,
            &rest,
            load,
            &nudged(p, rot, robot.loops.len()),
        )
        .unwrap_or_else(|err| panic!("{contact:?} P = {p:?} δt = {load}: {err}"));
        let gap = (e.pose.p_b - p)
            .norm()
            .max(angle_between(&e.pose.rot_bp, rot));
        assert!(
            gap < 1e-9,
            "{contact:?} P = {p:?} δt = {load}: {gap:e} after {} iterations",
            e.iterations
        );
        assert!(
            e.pose.phi.iter().all(|f| f.abs() < 1e-9),
            "{:?}",
            e.pose.phi
        );
    }
}

/// GRAB with its third winch paid out 1 m beyond the length at its equilibrium (50 mm only
/// moves the MP, all three cables taut: the robot is under-constrained): the cable goes slack (its stretch negative at the answer, named in `slack`), the MP hangs from the
/// other two in balance, and it swings away from the three-cable pose.
#[test]
fn a_paid_out_cable_goes_slack() {
    let (robot, cases) = equilibria("grab33.toml");
    let (contact, load, p, rot, t) = &cases[0];
    let mut rest: Vec<f64> = lengths(&robot, *contact, p, rot)
        .iter()
        .zip(t)
        .zip(&robot.cables)
        .map(|((l, t), c)| l - t / c.stiffness)
        .collect();
    rest[2] += 1.0;
    let start = Pose {
        p_b: *p,
        rot_bp: *rot,
        phi: Vec::new(),
    };
    let e = equilibrium(&robot, *contact, &rest, load, &start).unwrap();
    assert_eq!(e.slack, vec![robot.cables[2].name.clone()]);
    assert_eq!(e.tensions[2], 0.0);
    assert!(
        e.tensions[0] > 0.0 && e.tensions[1] > 0.0,
        "{:?}",
        e.tensions
    );
    let lines = robot.lines(*contact, &e.pose.p_b, &e.pose.rot_bp).unwrap();
    let phi: Vec<f64> = Vec::new();
    assert!(robot.effective_length(2, &lines[2], &phi) < rest[2]);
    let w = SpatialRobot::wrench(&lines, &e.tensions, &robot.gravity_wrench(&e.pose.rot_bp));
    assert!(w.norm() < 1e-6, "{w}");
    assert!((e.pose.p_b - p).norm() > 1e-3, "the MP did not move");
}
