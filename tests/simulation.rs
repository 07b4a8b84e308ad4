//! The rapier2d simulation against Approach 1, and the mechanism's own invariants.
//! Run with `cargo test --release` (the README's test command).

mod common;

use cableloop::model::angle_diff;
use cableloop::model::{cross, rot_bp};
use cableloop::scene::{ContactModel, Scene};
use cableloop::sim::{Config, Settled, Settler, SimWorld};
use cableloop::study::{PoseQuery, solve_query};
use nalgebra::Vector2;

fn mech(scene: &Scene) -> cableloop::model::Mechanism {
    scene.mechanism.expect("cirp2018 has a [mechanism]")
}

fn settler(scene: &Scene, contact: ContactModel) -> Settler {
    Settler::new(&scene.robot, &mech(scene), &scene.simulation, contact).unwrap()
}

fn a1(scene: &Scene, p: &Vector2<f64>, dt: f64) -> PoseQuery {
    solve_query(&scene.robot, cableloop::study::Models::PAPER, p, dt).unwrap()
}

/// The three rapier bodies carry Table 1's totals: m = 12 kg and ^p h = (0, −0.3) m, read back
/// from rapier's own mass properties at two poses.
#[test]
fn mechanism_adds_up_to_table1() {
    let scene = common::cirp2018();
    for (p, theta) in [
        (Vector2::new(0.0, 1.0), 0.0),
        (Vector2::new(-0.4, 0.7), 0.5),
    ] {
        let at = Config {
            p_b: p,
            theta,
            phi: 1.0,
            psi: -2.0,
        };
        let world = SimWorld::new(
            &scene.robot,
            &mech(&scene),
            &scene.simulation,
            ContactModel::Fixed,
            &at,
        )
        .unwrap();
        let (m, com_b) = world.mass_and_com();
        assert!((m - 12.0).abs() < 1e-12, "mass {m}");
        let expected = p + rot_bp(theta) * Vector2::new(0.0, -0.3);
        assert!(
            (com_b - expected).norm() < 1e-12,
            "com {com_b} vs {expected}"
        );
    }
}

/// With gravity off and every cable slack, only the gear and the joints act. The gear's
/// internal torques sum to zero, so it must not change the total angular momentum: the run
/// with the gear drifts exactly as much as the same run without it (the drift that is left,
/// ~1e-5 of L over 6 s, is rapier's joint solver on a spinning support), while the
/// end-effector turns on and on (more than 3 turns relative to the support here).
#[test]
fn gear_conserves_angular_momentum_and_turns_without_limit() {
    let scene = common::cirp2018();
    let n = mech(&scene).gear_ratio;
    let run = |gear: bool| {
        let at = Config {
            p_b: Vector2::new(0.0, 1.0),
            theta: 0.2,
            phi: 0.0,
            psi: 0.0,
        };
        let mut world = SimWorld::new(
            &scene.robot,
            &mech(&scene),
            &scene.simulation,
            ContactModel::Fixed,
            &at,
        )
        .unwrap();
        world.set_gravity(Vector2::zeros());
        for c in &mut world.cables {
            c.winch.rest_length += 100.0; // slack, however far the drum winds
        }
        if !gear {
            world.gear.stiffness = 0.0;
            world.gear.damping = 0.0;
        }
        // Support turning slowly and drifting; drum at 8 rad/s relative, the EE geared to it.
        let ws = 0.3;
        let v_p = Vector2::new(0.05, -0.02);
        let state = world.state();
        let at_point = |x: Vector2<f64>| {
            let r = x - state.support.origin_b;
            v_p + Vector2::new(-ws * r.y, ws * r.x)
        };
        world.set_velocities(
            [
                v_p,
                at_point(state.drum.origin_b),
                at_point(state.end_effector.origin_b),
            ],
            [ws, ws + 8.0, ws + 8.0 * n],
        );
        let l0 = world.angular_momentum();
        let mut drift = Vec::new();
        for _ in 0..6000 {
            world.step().unwrap();
            drift.push(world.angular_momentum() - l0);
        }
        (l0, drift, world)
    };
    let (l0, with_gear, world) = run(true);
    let (_, without, _) = run(false);
    let worst_gear = with_gear
        .iter()
        .zip(&without)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        worst_gear <= 1e-9 * l0.abs(),
        "the gear changed the angular momentum by {worst_gear:e} (L0 = {l0})"
    );
    let worst = with_gear.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    assert!(worst <= 1e-4 * l0.abs(), "drift {worst:e} of L0 = {l0}");
    let c = world.state().config;
    assert!(
        c.psi.abs() > 3.0 * std::f64::consts::TAU,
        "the EE turned only {} turns",
        c.psi / std::f64::consts::TAU
    );
    let gear_error = world.gear.error(c.psi, c.phi);
    assert!(gear_error.abs() < 1e-3, "gear error {gear_error} rad");
}

fn check_against_a1(r: &Settled, q: &PoseQuery, what: &str) {
    let e = q
        .loaded
        .equilibrium()
        .expect("Table 1 via points are taut at 0 and 20 N");
    assert!(r.ok(), "{what}: did not settle taut: {r:?}");
    let d = angle_diff(r.config.theta, e.theta).to_degrees();
    assert!(d.abs() < 0.01, "{what}: θ_sim − θ1 = {d}°");
    for (i, (t, t1)) in r.tensions.iter().zip(&e.tensions).enumerate() {
        assert!(
            ((t - t1) / t1).abs() < 1e-3,
            "{what}: t{} {t} vs {t1}",
            i + 1
        );
    }
    let mean_loop = 0.5 * (e.tensions[0] + e.tensions[1]);
    let dt_err = (r.delta_t_measured - q.loaded.delta_t).abs();
    assert!(
        dt_err <= 1e-3 * q.loaded.delta_t.abs().max(mean_loop),
        "{what}: δt measured {} vs {}",
        r.delta_t_measured,
        q.loaded.delta_t
    );
    assert!(
        r.position_error < 1e-6,
        "{what}: |P − p| = {}",
        r.position_error
    );
}

/// `fixed` contact is the paper's model: the settled pose is Approach 1's at every via point.
#[test]
fn fixed_contact_matches_approach1_at_via_points() {
    let scene = common::cirp2018();
    let mut s = settler(&scene, ContactModel::Fixed);
    for (k, v) in scene.path.via_b.iter().enumerate() {
        for dt in [0.0, 20.0] {
            let r = s.settle(v, dt).unwrap();
            check_against_a1(&r, &a1(&scene, v, dt), &format!("V{} δt={dt}", k + 1));
        }
    }
}

/// With winch lengths from a *rigid* inverse model (the effective lengths at p and the last
/// measured θ, no stretch known, no correction of P), the elastic MP sags below p. The sag is
/// the cable stretch: at V4, δt = 0 the tensions are mg/(2√2), mg/(2√2), mg/√2 = 41.6, 41.6,
/// 83.2 N and the cables leave at about ±45°, so with u12 = (−1, 1)/√2 and u3 = (1, 1)/√2
/// (orthonormal) the sag is δp = −(41.6/k) u12 − (83.2/k) u3, |δp| = 93.0/k m: 0.93 mm at
/// k = 1e5. It shrinks as 1/k, and so does the gap in θ.
#[test]
fn gap_to_rigid_model_shrinks_as_stiffness_grows() {
    let v4 = Vector2::new(0.0, 1.0);
    let mut gaps = Vec::new();
    for k in [1e4, 1e5, 1e6] {
        let mut scene = common::cirp2018();
        for c in &mut scene.robot.cables {
            c.stiffness = k;
        }
        // The 204 Hz mode of the stiffest cables needs a shorter step than Table 1's 1 ms
        // (the simulation refuses 1 ms there).
        if k > 1e5 {
            scene.simulation.timestep = cableloop::scene::values::Positive::new(4e-4).unwrap();
        }
        // No correction of P: the winches held at the inverse model's lengths at (p, θ), θ
        // the last settled one (a fixed point: the rigid model's lengths at the elastic θ).
        let theta1 = a1(&scene, &v4, 0.0).loaded.theta1().unwrap();
        let mut s = settler(&scene, ContactModel::Fixed);
        let mut theta = 0.0;
        let mut r = None;
        for _ in 0..7 {
            let start = Config {
                p_b: v4,
                theta,
                phi: 0.0,
                psi: 0.0,
            };
            let rest = s.world().lengths(&start);
            let settled = s.settle_commanded(&rest, &start, 0.0).unwrap();
            theta = settled.config.theta;
            r = Some(settled);
        }
        let r = r.unwrap();
        assert!(
            r.slack.is_empty() && r.kinetic_energy < 1e-9,
            "k = {k}: {r:?}"
        );
        let sag = (r.config.p_b - v4).norm();
        let dtheta = angle_diff(r.config.theta, theta1).abs();
        let hand = 93.0 / k;
        assert!(
            (sag / hand - 1.0).abs() < 0.1,
            "k = {k}: sag {sag} m, hand estimate {hand} m"
        );
        gaps.push((sag, dtheta));
    }
    for w in gaps.windows(2) {
        let (ratio_p, ratio_t) = (w[0].0 / w[1].0, w[0].1 / w[1].1);
        assert!(
            (7.0..13.0).contains(&ratio_p),
            "sag ratio {ratio_p} ({gaps:?})"
        );
        assert!(ratio_t > 5.0, "θ gap ratio {ratio_t} ({gaps:?})");
    }
}

/// `wrap` contact moves each strand's line of action from B_i to the tangent point T_i. Hand
/// estimate: with e_i = (B_i − C)/r and u_i the strand direction, the lever arm of strand i
/// about any point changes by r(1 − c_i)·(∓1), c_i = |e_i × u_i| = cos of the angle between the
/// strand and the tangent at B_i. For c_1 ≈ c_2 = c the two changes add up to a moment
/// r (1 − c) δt, while the paper model's δt moment is the strands' offset 2r times δt/2 times
/// c, i.e. r c δt. The wrap deviation is then about θp · (1 − c)/c, in the direction of θp: at
/// V4 (c = 0.71) 0.41 θp, at V1 (c = 0.89) 0.13 θp.
#[test]
fn wrap_deviation_has_the_size_of_the_hand_estimate() {
    let scene = common::cirp2018();
    let lp = &scene.robot.loops[0];
    let mut fixed = settler(&scene, ContactModel::Fixed);
    let mut wrap = settler(&scene, ContactModel::Wrap);
    for (k, v) in scene.path.via_b.iter().enumerate() {
        let q = a1(&scene, v, 20.0);
        let e = q.loaded.equilibrium().unwrap();
        let thetap = angle_diff(e.theta, q.natural.theta1().unwrap());
        let rot = rot_bp(e.theta);
        let c: f64 = lp
            .strands
            .iter()
            .map(|&i| {
                let cable = &scene.robot.cables[i];
                let u = (cable.a_b - v - rot * cable.b_p).normalize();
                cross(&(rot * (cable.b_p - lp.c_p) / lp.radius), &u).abs()
            })
            .sum::<f64>()
            / 2.0;
        let predicted = thetap * (1.0 - c) / c;
        let (f, w) = (
            fixed.settle(v, 20.0).unwrap(),
            wrap.settle(v, 20.0).unwrap(),
        );
        assert!(f.ok() && w.ok(), "V{}: {f:?} {w:?}", k + 1);
        let measured = angle_diff(w.config.theta, f.config.theta);
        let ratio = measured / predicted;
        assert!(
            (0.8..1.4).contains(&ratio),
            "V{}: wrap deviation {}° vs hand estimate {}°",
            k + 1,
            measured.to_degrees(),
            predicted.to_degrees()
        );
        // The loop still carries exactly δt: the drum's lever arm is r in both models.
        assert!((w.delta_t_measured - 20.0).abs() < 0.02);
    }
}

/// The simulation settles on the equilibrium Approach 1 calls stable, even when started
/// upside down next to the unstable one.
#[test]
fn settles_on_the_stable_equilibrium_never_the_unstable() {
    let scene = common::cirp2018();
    for v in [
        scene.path.via_b[0],
        scene.path.via_b[3],
        scene.path.via_b[6],
    ] {
        let q = a1(&scene, &v, 20.0);
        let stable = q.loaded.equilibrium().unwrap();
        assert!(stable.stable);
        let unstable: Vec<f64> = q
            .loaded
            .equilibria
            .iter()
            .filter(|e| !e.stable)
            .map(|e| e.theta)
            .collect();
        assert!(
            !unstable.is_empty(),
            "Table 1 has an upside-down equilibrium at {v}"
        );
        for u in unstable {
            let mut s = settler(&scene, ContactModel::Fixed);
            s.cold_start(u + 0.03);
            let r = s.settle(&v, 20.0).unwrap();
            assert!(r.ok());
            let to_stable = angle_diff(r.config.theta, stable.theta).to_degrees().abs();
            let to_unstable = angle_diff(r.config.theta, u).to_degrees().abs();
            assert!(to_stable < 0.01, "ended {to_stable}° from the stable one");
            assert!(to_unstable > 90.0);
        }
    }
}

/// Beyond the slack limit (V7, δt = 40 N: strand 1 would need a negative tension, as
/// Approach 1 says) the simulation ends with C1 slack and reports no angle.
#[test]
fn beyond_the_slack_limit_a_strand_goes_slack() {
    let scene = common::cirp2018();
    let v7 = scene.path.via_b[6];
    let q = a1(&scene, &v7, 40.0);
    assert!(q.loaded.equilibrium().is_none());
    assert_eq!(q.loaded.slack, vec!["C1".to_string()]);
    let mut s = settler(&scene, ContactModel::Fixed);
    s.settle(&v7, 20.0).unwrap();
    let r = s.settle(&v7, 40.0).unwrap();
    assert!(!r.ok());
    assert_eq!(r.slack, vec!["C1".to_string()]);
    assert_eq!(r.tensions[0], 0.0);
    // The drum still balances the load on the other strand alone: t2 ≈ δt.
    assert!((r.tensions[1] - 40.0).abs() < 0.1, "t2 = {}", r.tensions[1]);
}

/// Settling by dynamic relaxation (softened cables and gear, fictitious inertias, a longer
/// step; `sim::relax`) and by the physical dynamics at 1 ms reach the same equilibria: at the
/// seven via points, δt 0 and 20 N, both contact models. Both stop when the residual wrench is
/// below 1e-6 N and |P − p| below 1e-6 m; a residual of 1e-6 N on the MP's slowest stiffness
/// (~50 N/m about θ·lever, the pendulum's) leaves θ uncertain by ~1e-7 rad, so the two may
/// differ by a few 1e-6°, while a relaxation that moved the equilibrium by its softening
/// (stretches 16× the physical ones) would be off by tenths of a degree.
#[test]
fn relaxation_settles_where_the_physical_dynamics_do() {
    let scene = common::cirp2018();
    let mut physical_scene = scene.clone();
    physical_scene.simulation.relaxation = false;
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        let mut relaxed = settler(&scene, contact);
        let mut physical = settler(&physical_scene, contact);
        let (mut steps_relaxed, mut steps_physical) = (0, 0);
        let (mut worst_theta, mut worst_tension) = (0.0f64, 0.0f64);
        for (k, v) in scene.path.via_b.iter().enumerate() {
            for dt in [0.0, 20.0] {
                let a = relaxed.settle(v, dt).unwrap();
                let b = physical.settle(v, dt).unwrap();
                assert!(a.ok() && b.ok(), "V{} δt={dt}: {a:?} {b:?}", k + 1);
                steps_relaxed += a.steps;
                steps_physical += b.steps;
                let d = angle_diff(a.config.theta, b.config.theta).to_degrees();
                assert!(
                    d.abs() < 2e-5,
                    "{contact:?} V{} δt={dt}: θ differs by {d}°",
                    k + 1
                );
                worst_theta = worst_theta.max(d.abs());
                for (ta, tb) in a.tensions.iter().zip(&b.tensions) {
                    worst_tension = worst_tension.max((ta - tb).abs() / tb);
                    assert!(
                        (ta - tb).abs() < 1e-5 * tb,
                        "{contact:?} V{}: {ta} vs {tb}",
                        k + 1
                    );
                }
                // Both winch sets are the physical cables' lengths for the same state, up to the
                // drum's φ, which no force fixes (it winds one strand in by r φ and the other
                // out): C3's length and the strands' sum agree, to the 1e-6 m of P's tolerance.
                let (la, lb) = (&a.rest_lengths, &b.rest_lengths);
                for (x, y) in [(la[2], lb[2]), (la[0] + la[1], lb[0] + lb[1])] {
                    assert!((x - y).abs() < 3e-6, "{contact:?} V{}: L {x} vs {y}", k + 1);
                }
            }
        }
        eprintln!(
            "{contact:?}: {steps_relaxed} relaxed steps, {steps_physical} physical; θ within \
             {worst_theta:.1e}°, tensions {worst_tension:.1e}"
        );
        // The relaxation took effect: with it off both settlers are the same physical one and
        // take the same steps (measured: 3,444 against 68,376 under `fixed`, 20 ×).
        assert!(
            5 * steps_relaxed < steps_physical,
            "{contact:?}: {steps_relaxed} relaxed steps against {steps_physical}"
        );
    }
}
