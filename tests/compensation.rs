//! Model-based compensation in the simulation: what each model's motor commands buy.
//! Run with `cargo test --release` (the README's test command).

mod common;

use cableloop::scene::ContactModel;
use cableloop::study::{Compensation, Method, run_compensation, solve_query};

fn via_rows(comp: &Compensation, method: Method, delta_t: f64) -> Vec<(String, f64, f64)> {
    comp.rows
        .iter()
        .filter(|r| r.method == method && r.loads.of(0) == delta_t && r.via.is_some())
        .map(|r| {
            let m = r.outcome.as_ref().expect("a command at every via point");
            assert!(m.settled && m.slack.is_empty(), "{r:?}");
            (r.via.clone().unwrap(), m.ee_error.to_degrees(), m.p_error)
        })
        .collect()
}

/// The test: at the via points, Approach 1's commands (its θ, its tensions taken off as
/// stretch, the gear's static deflection) leave the end-effector within 0.01° of the desired
/// orientation, while the naive commands (θ = 0, rigid) leave an error of the size of
/// θn + θp = θm1, the tilt they ignore. Measured here: naive / |θm1| = 1.4–1.8 (the naive strand
/// lengths also turn the drum when the MP tilts, through the gear); Approach 1 ≈ 1e-6°.
#[test]
fn approach1_compensation_holds_the_end_effector_to_0_01_deg() {
    let mut scene = common::cirp2018();
    common::set_compensate(&mut scene.compensate, 2, &[0.0, 20.0], [0.0, 0.0]);
    let comp = run_compensation(&scene, ContactModel::Fixed, &|| {}).unwrap();
    for dt in [0.0, 20.0] {
        let a1 = via_rows(&comp, Method::Approach1, dt);
        let naive = via_rows(&comp, Method::Naive, dt);
        assert_eq!(a1.len(), 7);
        for ((name, e1, p1), (_, e0, _)) in a1.iter().zip(&naive) {
            assert!(e1.abs() < 0.01, "{name} δt {dt}: approach1 EE error {e1}°");
            assert!(*p1 < 1e-6, "{name} δt {dt}: approach1 P error {p1} m");
            let k = scene.path.via_names.iter().position(|n| n == name).unwrap();
            let theta_m = solve_query(
                &scene.robot,
                cableloop::study::Models::PAPER,
                &scene.path.via_b[k],
                dt,
            )
            .unwrap()
            .loaded
            .theta1()
            .unwrap()
            .to_degrees();
            if theta_m.abs() < 1e-3 {
                // V4 at δt = 0: level, nothing to compensate but the stretch.
                continue;
            }
            let ratio = e0 / theta_m;
            assert!(
                (1.0..2.5).contains(&ratio),
                "{name} δt {dt}: naive EE error {e0}° vs θm1 {theta_m}°"
            );
            assert!(e1.abs() * 100.0 < e0.abs(), "{name} δt {dt}");
        }
    }
}

/// Approach 2 knows θ (to its own error) but not the stretch: it lands between the two, and
/// P misses by about the cables' stretch, t/k ≈ 100 N / 1e5 N/m = 1 mm.
#[test]
fn approach2_sits_between_naive_and_approach1() {
    let mut scene = common::cirp2018();
    common::set_compensate(&mut scene.compensate, 2, &[20.0], [0.0, 0.0]);
    let comp = run_compensation(&scene, ContactModel::Fixed, &|| {}).unwrap();
    let a2 = via_rows(&comp, Method::Approach2, 20.0);
    let a1 = via_rows(&comp, Method::Approach1, 20.0);
    let naive = via_rows(&comp, Method::Naive, 20.0);
    for ((r2, r1), r0) in a2.iter().zip(&a1).zip(&naive) {
        assert!(r2.1.abs() > r1.1.abs() && r2.1.abs() < r0.1.abs(), "{r2:?}");
        assert!((2e-4..3e-3).contains(&r2.2), "{}: P error {} m", r2.0, r2.2);
    }
}

/// A desired orientation that turns: the end-effector ramps from 0° to 90° along the path and
/// Approach 1 still holds it within 0.01° at every sample.
#[test]
fn a_ramp_is_followed() {
    let mut scene = common::cirp2018();
    common::set_compensate(&mut scene.compensate, 11, &[10.0], [0.0, 90.0]);
    let comp = run_compensation(&scene, ContactModel::Fixed, &|| {}).unwrap();
    let rows: Vec<_> = comp
        .rows
        .iter()
        .filter(|r| r.method == Method::Approach1)
        .collect();
    // V1, V4 and V7 fall on the samples at s = 0, 0.5 and 1.
    assert_eq!(rows.len(), 11 + 7 - 3, "samples and via points merged");
    for r in rows {
        let m = r.outcome.as_ref().unwrap();
        assert!(m.ee_error.to_degrees().abs() < 0.01, "{r:?}");
        assert!((r.ee_desired.to_degrees() - 90.0 * r.s).abs() < 1e-9);
    }
}

/// The target for the drum model: in the simulation of the real drum (`wrap`), the
/// commands computed with the drum model (θ, tensions and strand lengths of the tangent-point
/// statics) hold the end-effector within 0.001° at every via point and every study δt where
/// the model has a taut equilibrium (measured ≤ 8.3e-7°, the settling tolerance). The same
/// commands computed with the paper's fixed anchors leave 0.05° and more at δt ≥ 20 N in the
/// same simulation (measured 0.19° at 20 N): the test would fail with the wrong model.
#[test]
fn drum_model_commands_hold_the_end_effector_in_the_wrap_simulation() {
    use cableloop::study::run_compensation_with;
    let mut scene = common::cirp2018();
    let deltas = scene.study.delta_t.values();
    common::set_compensate(&mut scene.compensate, 2, &deltas, [0.0, 0.0]);
    let wrap = ContactModel::Wrap;
    let comp = run_compensation(&scene, wrap, &|| {}).unwrap();
    let paper = run_compensation_with(&scene, wrap, ContactModel::Fixed, &|| {}).unwrap();
    let mut worst_paper_20 = 0.0f64;
    for &dt in &deltas {
        for (r, f) in comp.rows.iter().zip(&paper.rows) {
            if r.method != Method::Approach1 || r.loads.of(0) != dt || r.via.is_none() {
                continue;
            }
            let Ok(m) = &r.outcome else {
                // No taut equilibrium of the drum model here (V7 at 40 N): no command.
                assert!(dt == 40.0, "{r:?}");
                continue;
            };
            assert!(m.settled && m.slack.is_empty(), "{r:?}");
            let e = m.ee_error.to_degrees().abs();
            assert!(e <= 1e-3, "{:?} δt {dt}: drum-model EE error {e}°", r.via);
            assert!(
                m.p_error < 1e-6,
                "{:?} δt {dt}: P error {}",
                r.via,
                m.p_error
            );
            if dt >= 20.0
                && let Ok(fm) = &f.outcome
            {
                worst_paper_20 = worst_paper_20.max(fm.ee_error.to_degrees().abs());
            }
        }
    }
    assert!(
        worst_paper_20 > 0.05,
        "the paper's model left only {worst_paper_20}° in the wrap simulation"
    );
    assert_eq!(Method::Approach1.name(wrap), "approach1_wrap");
}

/// The one design in both dimensions: `cirp2018_3d` (the paper's robot lifted into space) is
/// compensated as `cirp2018`, row by row (same s, δt, method; 3 samples and the 7 via points,
/// δt 0 and 20 N, the end-effector ramped 0 → 90° so that ψ and the drum differ from row to
/// row), under both contact models:
/// - naive: the same winch lengths (both from the level MP's geometry; 1e-12 m) and the same
///   EE error in both simulations within 1e-5° (measured ≤ 2e-7° on the default scene; the
///   errors are 16° here). The spatial error is the twist of the settled support about the
///   end-effector's axis plus ψ: had the twist been read as 0, the two would differ by the
///   support's θ (≈ 11°); had it the wrong sign, by 2θ.
/// - approach1 (the statics over SO(3) in space, Approach 1 in the plane): lengths within
///   1e-8 m (two independent solvers of one statics) and both EE errors below 1e-5°.
///
/// Every row has a command, settles taut and has the same status in both.
#[test]
fn the_lifted_robot_is_compensated_as_the_planar_one() {
    use cableloop::model::Loads;
    let mut plane = common::cirp2018();
    let mut space = common::spatial_scene("cirp2018_3d.toml");
    common::set_compensate(&mut plane.compensate, 3, &[0.0, 20.0], [0.0, 90.0]);
    common::set_compensate(&mut space.compensate, 3, &[0.0, 20.0], [0.0, 90.0]);
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        let p = run_compensation(&plane, contact, &|| {}).unwrap();
        let s = run_compensation(&space, contact, &|| {}).unwrap();
        assert_eq!(s.methods, [Method::Naive, Method::Approach1]);
        let mut compared = 0;
        for r in &s.rows {
            let q = p
                .rows
                .iter()
                .find(|q| q.s == r.s && q.loads == r.loads && q.method == r.method)
                .expect("the same row in the plane");
            let what = format!("{contact} {:?} s {} δt {}", r.method, r.s, r.loads);
            assert_eq!(
                (r.p_b.x, r.p_b.y, r.p_b.z),
                (q.p_b.x, q.p_b.y, 0.0),
                "{what}"
            );
            assert_eq!(r.status(), q.status(), "{what}");
            let (Some(ls), Some(lp)) = (&r.rest_lengths, &q.rest_lengths) else {
                panic!("{what}: no command");
            };
            let tol = if r.method == Method::Naive {
                1e-12
            } else {
                1e-8
            };
            for (a, b) in ls.iter().zip(lp) {
                assert!((a - b).abs() < tol, "{what}: lengths {ls:?} vs {lp:?}");
            }
            let (ms, mp) = (r.outcome.as_ref().unwrap(), q.outcome.as_ref().unwrap());
            assert!(ms.settled && mp.settled, "{what}");
            let (es, ep) = (ms.ee_error.to_degrees(), mp.ee_error.to_degrees());
            match r.method {
                Method::Naive => assert!((es - ep).abs() < 1e-5, "{what}: EE {es}° vs {ep}°"),
                _ => assert!(es.abs() < 1e-5 && ep.abs() < 1e-5, "{what}: {es}°, {ep}°"),
            }
            assert!(
                (ms.theta - mp.theta.abs()).abs() < 1e-6,
                "{what}: tilt vs θ"
            );
            compared += 1;
        }
        // 3 samples and 7 via points, V1, V4 and V7 on the samples: 7 stops × 2 loads × 2
        // methods, every one settled and compared.
        assert_eq!(compared, 28, "{contact}");
        assert!(s.rows.iter().all(|r| r.loads != Loads::every(10.0)));
    }
}

/// A robot that tilts about every axis: on `grab33_loop` (wrap contact, GRAB's scene loads)
/// the statics' commands hold the end-effector to 1e-5° of the desired angle about its axis at
/// every via point and 3 path samples while the naive ones, which take the support as level,
/// miss by more than 0.1° (measured over GRAB's pulleys: 0.67° at V5, up to 32.6° elsewhere);
/// P within 1e-6 m.
#[test]
fn grab_with_a_loop_is_compensated_in_space() {
    let mut scene = common::spatial_scene("grab33_loop.toml");
    common::set_compensate(&mut scene.compensate, 3, &[0.0, 20.0], [0.0, 45.0]);
    let comp = run_compensation(&scene, ContactModel::Wrap, &|| {}).unwrap();
    // 3 samples and 5 via points, the first and last on samples: 6 stops.
    assert_eq!(comp.rows.len(), 6 * 2 * 2);
    for r in &comp.rows {
        let m = r.outcome.as_ref().expect("a command at every stop");
        assert!(m.settled && m.slack.is_empty(), "{r:?}");
        let e = m.ee_error.to_degrees();
        match r.method {
            Method::Approach1 => {
                assert!(e.abs() < 1e-5 && m.p_error < 1e-6, "{r:?}");
            }
            _ => assert!(e.abs() > 0.1, "naive {e}° at s {}", r.s),
        }
    }
}
