//! Model-based compensation in the simulation: what each model's motor commands buy.
//! Run with `cargo test --release` (the README's test command).

mod common;

use cableloop::scene::ContactModel;
use cableloop::study::{Compensation, Method, run_compensation, solve_query};

fn via_rows(comp: &Compensation, method: Method, delta_t: f64) -> Vec<(String, f64, f64)> {
    comp.rows
        .iter()
        .filter(|r| r.method == method && r.delta_t == delta_t && r.via.is_some())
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
    common::set_compensate(&mut scene, 2, &[0.0, 20.0], [0.0, 0.0]);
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
    common::set_compensate(&mut scene, 2, &[20.0], [0.0, 0.0]);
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
    common::set_compensate(&mut scene, 11, &[10.0], [0.0, 90.0]);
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
    common::set_compensate(&mut scene, 2, &deltas, [0.0, 0.0]);
    let wrap = ContactModel::Wrap;
    let comp = run_compensation(&scene, wrap, &|| {}).unwrap();
    let paper = run_compensation_with(&scene, wrap, ContactModel::Fixed, &|| {}).unwrap();
    let mut worst_paper_20 = 0.0f64;
    for &dt in &deltas {
        for (r, f) in comp.rows.iter().zip(&paper.rows) {
            if r.method != Method::Approach1 || r.delta_t != dt || r.via.is_none() {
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
