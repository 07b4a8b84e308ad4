//! Approach 1 against hand derivations, the paper's seven equations, and Eq. (11) directly.

mod common;

use cableloop::model::angle_diff;
use cableloop::model::{ContactModel, Robot, rot_bp, stability, static_residual};
use cableloop::solvers::{approach1, paper_system};
use nalgebra::{DVector, Vector2};
use proptest::prelude::*;

/// V4 = (0, 1), δt = 0. At θ = 0: B1 = (−0.28, 1.25), B2 = (−0.22, 1.25), B3 = (0.25, 1.25);
/// A1 − B1 = A2 − B2 = (−1.75, 1.75) and A3 − B3 = (1.75, 1.75). Strands 1 and 2 are parallel at
/// 135° and cable 3 mirrors them at 45°. Force balance with t1 = t2 = t: x gives t3 = 2t, y gives
/// (2t + t3)/√2 = mg, so t = mg/(2√2) = 41.6193 N and t3 = 83.2386 N. Moments about P: the
/// strands give (t/√2)(−0.28 + 0.25) + (t/√2)(−0.22 + 0.25) = 0, b3 = (0.25, 0.25) is parallel to
/// u3 so C3 gives 0, and H = P + (0, −0.3) lies under P so the weight gives 0. θ = 0 is an exact
/// equilibrium (and the hanging one, so stable).
#[test]
fn v4_natural_inclination_is_zero() {
    let scene = common::cirp2018();
    let eqs = approach1::solve(&scene.robot, &Vector2::new(0.0, 1.0), 0.0).unwrap();
    let stable: Vec<_> = eqs.iter().filter(|e| e.physical()).collect();
    assert_eq!(stable.len(), 1, "{eqs:?}");
    let e = stable[0];
    assert!(e.theta.abs() < 1e-12, "theta = {}", e.theta);
    let t = 12.0 * 9.81 / (2.0 * 2f64.sqrt());
    assert!((e.tensions[0] - t).abs() < 1e-9);
    assert!((e.tensions[1] - t).abs() < 1e-9);
    assert!((e.tensions[2] - 2.0 * t).abs() < 1e-9);
    // Cable lengths: ‖(±1.75, 1.75)‖ = 1.75 √2.
    for l in &e.lengths {
        assert!((l - 1.75 * 2f64.sqrt()).abs() < 1e-12);
    }
}

/// Eq. (4) and (5) evaluated here from the geometry, independently of the library's W.
fn balance(robot: &Robot, p_b: &Vector2<f64>, theta: f64, t: &[f64], delta_t: f64) -> f64 {
    let rot = rot_bp(theta);
    let w = robot.g_b * robot.mass;
    let mut f = w;
    let h = rot * robot.h_p;
    let mut m = h.x * w.y - h.y * w.x;
    for (i, c) in robot.cables.iter().enumerate() {
        let b = rot * c.b_p;
        let d = c.a_b - p_b - b;
        let force = d / d.norm() * t[i];
        f += force;
        m += b.x * force.y - b.y * force.x;
    }
    let mut worst = f.norm().max(m.abs());
    for l in &robot.loops {
        // Eq. (9): r δt + m_fr = 0 with m_fr = −r δt means t2 − t1 = δt.
        worst = worst.max((t[l.strands[1]] - t[l.strands[0]] - delta_t).abs());
    }
    worst
}

#[test]
fn residual_below_1e_10_at_every_path_sample() {
    for scene in [common::cirp2018(), common::other()] {
        for d in scene.study.delta_t.values() {
            for s in scene.path.sample() {
                let eqs = approach1::solve(&scene.robot, &s.p_b, d).unwrap();
                assert!(!eqs.is_empty());
                for e in &eqs {
                    assert!(e.residual < 1e-10, "{} at s={} δt={d}", e.residual, s.s);
                    let r = static_residual(
                        &scene.robot,
                        ContactModel::Fixed,
                        &s.p_b,
                        e.theta,
                        &e.tensions,
                        d,
                    )
                    .unwrap();
                    assert!(r < 1e-10);
                    assert!(balance(&scene.robot, &s.p_b, e.theta, &e.tensions, d) < 1e-10);
                }
            }
        }
    }
}

/// The paper's formulation (Eq. 16a–17c, seven equations in θ, t, l) solved by
/// Levenberg–Marquardt from Approach 1's answer perturbed lands on the same θ.
#[test]
fn seven_equations_by_levenberg_marquardt_agree() {
    for scene in [common::cirp2018(), common::other()] {
        let mut worst: f64 = 0.0;
        for d in scene.study.delta_t.values() {
            for s in scene.path.sample().iter().step_by(10) {
                for e in approach1::solve(&scene.robot, &s.p_b, d).unwrap() {
                    let mut x0 = vec![e.theta + 0.03];
                    x0.extend(e.tensions.iter().map(|t| t * 1.05 + 0.5));
                    x0.extend(e.lengths.iter().map(|l| l + 0.02));
                    let sol = paper_system::solve_from(&scene.robot, &s.p_b, d, &x0);
                    let err = angle_diff(sol.theta, e.theta).abs();
                    worst = worst.max(err);
                    assert!(
                        err < 1e-9,
                        "LM θ {} vs {} (δt={d}, s={})",
                        sol.theta,
                        e.theta,
                        s.s
                    );
                    for (a, b) in sol.tensions.iter().zip(&e.tensions) {
                        assert!((a - b).abs() < 1e-6 * b.abs().max(1.0));
                    }
                }
            }
        }
        eprintln!("{}: worst |θ_LM − θ_A1| = {worst:e} rad", scene.robot.name);
    }
}

/// Approach 1 finds both the hanging and the upside-down equilibrium of Table 1 at every via
/// point, and calls only the hanging one stable: its centre of mass is below P (h_y = −0.3).
#[test]
fn finds_every_equilibrium_and_classifies_stability() {
    let scene = common::cirp2018();
    for v in &scene.path.via_b {
        let eqs = approach1::solve(&scene.robot, v, 0.0).unwrap();
        assert_eq!(eqs.len(), 2, "{eqs:?}");
        let hanging: Vec<_> = eqs.iter().filter(|e| e.theta.abs() < 0.5).collect();
        let flipped: Vec<_> = eqs.iter().filter(|e| e.theta.abs() > 2.5).collect();
        assert_eq!((hanging.len(), flipped.len()), (1, 1));
        assert!(hanging[0].stable && !flipped[0].stable);
    }
}

/// The analytic Hessian of the potential energy equals central finite differences of the
/// potential itself.
#[test]
fn hessian_matches_finite_differences_of_the_potential() {
    for scene in [common::cirp2018(), common::other()] {
        let robot = &scene.robot;
        let p_b = scene.path.via_b[1];
        for d in [0.0, 7.0] {
            for e in approach1::solve(robot, &p_b, d).unwrap() {
                let rest: Vec<f64> = robot
                    .cables
                    .iter()
                    .zip(e.lengths.iter().zip(&e.tensions))
                    .map(|(c, (l, t))| l - t / c.stiffness)
                    .collect();
                let m_fr: Vec<f64> = robot.loops.iter().map(|l| -l.radius * d).collect();
                let n = stability::dof(robot);
                let mut q = DVector::zeros(n);
                q[0] = p_b.x;
                q[1] = p_b.y;
                q[2] = e.theta;
                let v = |q: &DVector<f64>| {
                    stability::potential(robot, ContactModel::Fixed, q, &rest, &m_fr).unwrap()
                };
                let h = stability::hessian(robot, ContactModel::Fixed, &p_b, e.theta, &e.tensions)
                    .unwrap();
                common::assert_stationary_with_hessian(v, &q, &h, &format!("θ = {}", e.theta));
            }
        }
    }
}

const TWO_PLAIN: &str = r#"
[platform]
mass = 4.2
com = [0.02, -0.15]
[[cables]]
name = "L"
exit = [-1.3, 2.2]
anchor = [-0.2, 0.1]
[[cables]]
name = "R"
exit = [1.1, 2.6]
anchor = [0.15, 0.12]
[path]
via = [[0.0, 0.5], [0.2, 0.6]]
"#;

/// A robot with two plain cables and no loop (plain + loops = 2) is one Approach 1 handles,
/// and Approach 2 refuses; a robot with two plain cables and a loop is refused by both.
#[test]
fn architectures_handled_and_refused() {
    let scene = cableloop::scene::Scene::from_toml(TWO_PLAIN, "two.toml").unwrap();
    let p_b = Vector2::new(0.1, 0.5);
    let eqs = approach1::solve(&scene.robot, &p_b, 0.0).unwrap();
    assert!(eqs.iter().any(|e| e.physical()));
    for e in &eqs {
        assert!(balance(&scene.robot, &p_b, e.theta, &e.tensions, 0.0) < 1e-10);
    }
    let err = cableloop::solvers::approach2::solve(&scene.robot, &p_b, 0.0).unwrap_err();
    assert!(
        err.to_string().contains("0 loop(s) and 2 plain cable(s)"),
        "{err}"
    );

    // Two plain cables and a loop hold the MP's 3 DoF: a determined robot (its scene needs
    // [tensions]), whose winches fix the pose; Approach 1 refuses it naming its class.
    let four = common::OTHER_ROBOT.replacen(
        "[[loops]]",
        "[[cables]]\nname = \"extra\"\nexit = [0.3, 3.1]\nanchor = [0.0, 0.2]\n\n[[loops]]",
        1,
    ) + "\n[tensions]\nmin = 10.0\nmax = 1000.0\n";
    let scene = cableloop::scene::Scene::from_toml(&four, "four.toml").unwrap();
    assert_eq!(scene.robot.cables.len(), 4);
    let err = approach1::solve(&scene.robot, &p_b, 0.0).unwrap_err();
    assert!(
        err.to_string()
            .contains("this one is determined: 4 cables and 1 loop(s), 3 holding"),
        "{err}"
    );
    let err = cableloop::solvers::approach2::solve(&scene.robot, &p_b, 0.0).unwrap_err();
    assert!(
        err.to_string().contains("1 loop(s) and 2 plain cable(s)"),
        "{err}"
    );
}

fn random_design() -> impl Strategy<Value = (Robot, Vector2<f64>, f64)> {
    (
        (-2.5f64..-1.2, 2.0f64..3.5, 0.03f64..0.12), // loop exits: x, y, half-gap
        (1.2f64..2.5, 2.0f64..3.5),                  // plain exit
        (-0.35f64..-0.1, 0.05f64..0.3, 0.01f64..0.06), // drum centre x, y, radius
        (0.1f64..0.35, 0.05f64..0.3),                // plain anchor
        (2.0f64..30.0, -0.1f64..0.1, -0.5f64..-0.05), // mass, com
        (-0.6f64..0.6, 0.0f64..1.2, -30.0f64..30.0), // pose, δt
    )
        .prop_map(|(ex, ep, dr, pa, mc, pose)| {
            use cableloop::model::{Cable, CableLoop};
            let cable = |name: &str, a: [f64; 2], b: [f64; 2]| Cable {
                name: name.into(),
                a_b: Vector2::new(a[0], a[1]),
                b_p: Vector2::new(b[0], b[1]),
                stiffness: 1e5,
                axial: None,
                damping: 1e3,
                pulley: None,
            };
            let robot = Robot {
                name: "random".into(),
                mass: mc.0,
                h_p: Vector2::new(mc.1, mc.2),
                g_b: Vector2::new(0.0, -9.81),
                cables: vec![
                    cable("C1", [ex.0 - ex.2, ex.1], [dr.0 - dr.2, dr.1]),
                    cable("C2", [ex.0 + ex.2, ex.1], [dr.0 + dr.2, dr.1]),
                    cable("C3", [ep.0, ep.1], [pa.0, pa.1]),
                ],
                loops: vec![CableLoop {
                    name: "loop".into(),
                    strands: [0, 1],
                    c_p: Vector2::new(dr.0, dr.1),
                    radius: dr.2,
                }],
            };
            (robot, Vector2::new(pose.0, pose.1), pose.2)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    /// Over random feasible designs, every equilibrium Approach 1 returns satisfies Eq. (11),
    /// checked by Eq. (4)–(5) written out here; the physical one, if any, has positive tensions.
    #[test]
    fn answers_satisfy_eq_11((robot, p_b, d) in random_design()) {
        let eqs = approach1::solve(&robot, &p_b, d).unwrap();
        for e in &eqs {
            let scale = robot.mass * 9.81;
            prop_assert!(balance(&robot, &p_b, e.theta, &e.tensions, d) < 1e-10 * scale.max(1.0));
            prop_assert!(e.theta > -std::f64::consts::PI && e.theta <= std::f64::consts::PI);
            if e.taut {
                prop_assert!(e.tensions.iter().all(|t| *t > 0.0));
            }
        }
    }
}

/// det A(θ) · M_P(θ) written out here for the one-loop, one-plain-cable robot of
/// `random_design` (strands 0, 1; plain cable 2).
fn det_moment(robot: &Robot, p_b: &Vector2<f64>, theta: f64, d: f64) -> f64 {
    use nalgebra::{Matrix3, Vector3};
    let rot = rot_bp(theta);
    let mut a = Matrix3::zeros();
    let mut arm = Vector3::zeros();
    for (i, c) in robot.cables.iter().enumerate() {
        let b = rot * c.b_p;
        let dv = c.a_b - p_b - b;
        let u = dv / dv.norm();
        a[(0, i)] = u.x;
        a[(1, i)] = u.y;
        arm[i] = b.x * u.y - b.y * u.x;
    }
    a[(2, 0)] = -1.0;
    a[(2, 1)] = 1.0;
    let w = robot.g_b * robot.mass;
    let t = a.lu().solve(&Vector3::new(-w.x, -w.y, d)).unwrap();
    let h = rot * robot.h_p;
    a.determinant() * (arm.dot(&t) + h.x * w.y - h.y * w.x)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]
    /// Approach 1's 256-point bracketing finds every root: a scan of det·M_P on 20,000 points
    /// finds no sign change that Approach 1 missed.
    #[test]
    fn bracketing_misses_no_root((robot, p_b, d) in random_design()) {
        let eqs = approach1::solve(&robot, &p_b, d).unwrap();
        let found: Vec<f64> = eqs.iter().map(|e| e.theta).collect();
        let missed = common::missed_root(&found, |t| Some(det_moment(&robot, &p_b, t, d)), 20_000);
        prop_assert!(missed.is_none(), "root near θ = {missed:?} missed; found {found:?}");
    }
}
