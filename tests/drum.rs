//! The drum model ("Approach 1 on the drum", `wrap`): the tangent geometry against a hand
//! derivation, its equilibria against the `wrap` simulation, its Hessian against finite
//! differences of its potential, and its bracketing against a dense scan.
//! Run with `cargo test --release` (the README's test command).

mod common;

use cableloop::model::angle_diff;
use cableloop::model::{Anchor, ContactModel, Robot, cross, rot_bp};
use cableloop::scene::Scene;
use cableloop::sim::Settler;
use cableloop::solvers::approach1;
use cableloop::study::{Models, solve_query};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;

const WRAP: ContactModel = ContactModel::Wrap;

/// Hand derivation. Drum centre C at the origin, radius r, exit A = (0, d) straight above it.
/// The tangent from A touches the circle where the radius CT is perpendicular to AT; the right
/// triangle C–T–A has hypotenuse d and legs r and s = √(d² − r²), so the angle at C between CA
/// and CT is β with cos β = r/d. The first strand (σ = +1) must turn the drum clockwise, so it
/// leaves from the left: T = r (−sin β, cos β) = (−r s/d, r²/d). Then A − T = (r s/d, s²/d)
/// = (s/d)(r, s): free length s and direction u = (r, s)/d. Its moment about C is
/// T × u = (−r s/d)(s/d) − (r²/d)(r/d) = −r (s² + r²)/d² = −r: exactly the drum radius, for
/// any d, where the paper's fixed anchor at B = (−r, 0) would give B × (A − B)/|A − B|
/// = −r d/√(d² + r²).
#[test]
fn tangent_line_by_hand() {
    let (r, d): (f64, f64) = (0.03, 2.0);
    let s = (d * d - r * r).sqrt();
    let a = Vector2::new(0.0, d);
    for (sigma, side) in [(1.0, -1.0), (-1.0, 1.0)] {
        let anchor = Anchor::Drum {
            c_p: Vector2::zeros(),
            radius: r,
            sigma,
            gamma_p: 0.0,
        };
        let line = anchor
            .line(&a, None, &Vector2::zeros(), &Matrix2::identity())
            .unwrap();
        let t = Vector2::new(side * r * s / d, r * r / d);
        let u = Vector2::new(-side * r, s) / d;
        assert!((line.at_b - t).norm() < 1e-15, "T {} vs {t}", line.at_b);
        assert!((line.u_b - u).norm() < 1e-15, "u {} vs {u}", line.u_b);
        assert!((line.free_length - s).abs() < 1e-15);
        assert!(
            (line.arm() + sigma * r).abs() < 1e-15,
            "moment {}",
            line.arm()
        );
    }
    // The fixed anchor's lever arm at B = (−r, 0): r d / √(d² + r²), smaller than r.
    let b = Vector2::new(-r, 0.0);
    let fixed = cross(&b, &((a - b) / (a - b).norm()));
    assert!((fixed + r * d / (d * d + r * r).sqrt()).abs() < 1e-15);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    /// For any exit outside the drum and any pose, the line is tangent (|T − C| = r,
    /// (T − C) ⊥ u) and its moment about the drum centre is −σ r exactly.
    #[test]
    fn the_line_is_tangent_and_its_moment_is_r(
        ax in -3.0f64..3.0, ay in -3.0f64..3.0, cx in -0.4f64..0.4, cy in -0.4f64..0.4,
        r in 0.005f64..0.2, theta in -3.1f64..3.1, px in -1.0f64..1.0, py in -1.0f64..1.0,
        first in proptest::bool::ANY,
    ) {
        let sigma = if first { 1.0 } else { -1.0 };
        let (a, p, rot) = (Vector2::new(ax, ay), Vector2::new(px, py), rot_bp(theta));
        let c = p + rot * Vector2::new(cx, cy);
        prop_assume!((a - c).norm() > r * 1.01);
        let anchor = Anchor::Drum { c_p: Vector2::new(cx, cy), radius: r, sigma, gamma_p: 0.0 };
        let line = anchor.line(&a, None, &p, &rot).unwrap();
        let tc = line.at_b - c;
        prop_assert!((tc.norm() - r).abs() < 1e-12);
        prop_assert!(tc.dot(&line.u_b).abs() < 1e-12);
        prop_assert!((cross(&tc, &line.u_b) + sigma * r).abs() < 1e-12);
        prop_assert!(((a - line.at_b).norm() - line.free_length).abs() < 1e-12);
        // The moment about P the solver uses is that of the force at T.
        prop_assert!((cross(&(line.at_b - p), &line.u_b) - line.arm()).abs() < 1e-12);
    }
}

/// At every equilibrium of the drum model the loop's moment about the drum centre, taken from
/// the tangent points and the tensions, is r δt (Eq. 9 with the physical lever arm), and the
/// paper's model gives something else at the same tensions.
#[test]
fn the_loop_moment_about_the_drum_is_r_delta_t() {
    let scene = common::cirp2018();
    let robot = &scene.robot;
    let l = &robot.loops[0];
    for v in &scene.path.via_b {
        for d in [0.0, 20.0] {
            for e in approach1::solve_with(robot, WRAP, v, d).unwrap() {
                let c = v + rot_bp(e.theta) * l.c_p;
                let moment: f64 = l
                    .strands
                    .iter()
                    .map(|&i| {
                        let t = e.pull_points_b[i];
                        let u = (robot.cables[i].a_b - t).normalize();
                        cross(&(t - c), &(u * e.tensions[i]))
                    })
                    .sum();
                assert!(
                    (moment - l.radius * d).abs() < 1e-9,
                    "{moment} vs {}",
                    l.radius * d
                );
            }
        }
    }
}

/// The cross-validation: at every via point and every study δt the drum model and the
/// `wrap` simulation (two independent codes: a root search on the analytic statics, and rapier
/// settling bodies under tendon forces) agree to 0.001° and every tension to 0.1 %; where the
/// drum model has no taut equilibrium the simulation ends with the same cable slack. Measured:
/// 9.9e-6° and 2.2e-6 relative (18 Dec; the README quotes the same). The paper's fixed-anchor model is 0.05–0.24° away from the
/// same simulation at δt ≥ 20 N, so this test sees the difference between the two models.
#[test]
fn drum_model_matches_the_wrap_simulation() {
    let scene = common::cirp2018();
    let mech = scene.mechanism.unwrap();
    let mut settler = Settler::new(&scene.robot, &mech, &scene.simulation, WRAP).unwrap();
    let (mut worst, mut worst_t, mut fixed_gap) = (0.0f64, 0.0f64, 0.0f64);
    for (k, v) in scene.path.via_b.iter().enumerate() {
        for d in scene.study.delta_t.values() {
            let q = solve_query(&scene.robot, Models::approach1(WRAP), v, d).unwrap();
            let r = settler.settle(v, d).unwrap();
            let what = format!("V{} δt = {d}", k + 1);
            match q.loaded.equilibrium() {
                Some(e) => {
                    assert!(r.ok(), "{what}: the simulation did not settle taut: {r:?}");
                    let gap = angle_diff(r.config.theta, e.theta).to_degrees().abs();
                    assert!(gap <= 1e-3, "{what}: θ_sim − θ_wrap = {gap}°");
                    worst = worst.max(gap);
                    for (i, (t, t1)) in r.tensions.iter().zip(&e.tensions).enumerate() {
                        let rel = ((t - t1) / t1).abs();
                        assert!(rel <= 1e-3, "{what}: t{} {t} vs {t1}", i + 1);
                        worst_t = worst_t.max(rel);
                    }
                    let f = solve_query(&scene.robot, Models::PAPER, v, d).unwrap();
                    if let Some(t) = f.loaded.theta1() {
                        fixed_gap = fixed_gap.max(angle_diff(r.config.theta, t).to_degrees().abs());
                    }
                }
                None => {
                    assert!(!r.ok(), "{what}: the simulation settled taut: {r:?}");
                    assert_eq!(r.slack, q.loaded.slack, "{what}");
                    // Start the next pose afresh.
                    settler.cold_start(0.0);
                }
            }
        }
    }
    eprintln!(
        "drum model vs wrap sim: {worst:.2e}° and {worst_t:.2e} relative; fixed {fixed_gap:.3}°"
    );
    assert!(
        fixed_gap > 0.05,
        "the paper's model is only {fixed_gap}° from the wrap simulation"
    );
}

/// The drum model's analytic Hessian equals central finite differences of its own potential
/// (strand length = free tangent segment − σ r Δγ + σ r φ), and its gradient vanishes at each
/// equilibrium: the stability it reports is that of the potential whose stationary points are
/// its equilibria.
#[test]
fn drum_hessian_matches_finite_differences_of_its_potential() {
    for scene in [common::cirp2018(), common::other()] {
        let robot = &scene.robot;
        for p_b in [scene.path.via_b[0], scene.path.via_b[1]] {
            for d in [0.0, 7.0] {
                let eqs = approach1::solve_with(robot, WRAP, &p_b, d).unwrap();
                assert!(eqs.len() >= 2, "{eqs:?}");
                for e in eqs {
                    common::assert_equilibrium_of_the_potential(robot, WRAP, &p_b, d, &e, "drum");
                }
            }
        }
    }
}

/// Like the paper's model, the drum model has the hanging equilibrium (stable) and the
/// upside-down one (unstable) at every via point of Table 1.
#[test]
fn drum_model_finds_both_equilibria_and_their_stability() {
    let scene = common::cirp2018();
    for v in &scene.path.via_b {
        for d in [0.0, 20.0] {
            let eqs = approach1::solve_with(&scene.robot, WRAP, v, d).unwrap();
            assert_eq!(eqs.len(), 2, "{eqs:?}");
            let hanging: Vec<_> = eqs.iter().filter(|e| e.theta.abs() < 0.5).collect();
            let flipped: Vec<_> = eqs.iter().filter(|e| e.theta.abs() > 2.5).collect();
            assert_eq!((hanging.len(), flipped.len()), (1, 1));
            assert!(hanging[0].stable && !flipped[0].stable);
            assert!(hanging[0].taut);
        }
    }
}

/// det A(θ) · M_P(θ) of the drum model written out here from angles rather than the library's
/// vectors: the strand's direction is at angle atan2(A − C) − σ asin(r/|A − C|) and its moment
/// about P is (C − P) × u − σ r.
fn det_moment_drum(robot: &Robot, p_b: &Vector2<f64>, theta: f64, d: f64) -> Option<f64> {
    use nalgebra::{Matrix3, Vector3};
    let rot = rot_bp(theta);
    let l = &robot.loops[0];
    let c = p_b + rot * l.c_p;
    let mut a = Matrix3::zeros();
    let mut arm = Vector3::zeros();
    for (i, cable) in robot.cables.iter().enumerate() {
        let (u, m) = match robot.loop_of(i) {
            Some((_, side)) => {
                let sigma = if side == 0 { 1.0 } else { -1.0 };
                let v = cable.a_b - c;
                if v.norm() <= l.radius {
                    return None;
                }
                let ang = v.y.atan2(v.x) - sigma * (l.radius / v.norm()).asin();
                let u = Vector2::new(ang.cos(), ang.sin());
                let rc = c - p_b;
                (u, rc.x * u.y - rc.y * u.x - sigma * l.radius)
            }
            None => {
                let b = rot * cable.b_p;
                let dv = cable.a_b - p_b - b;
                let u = dv / dv.norm();
                (u, b.x * u.y - b.y * u.x)
            }
        };
        a[(0, i)] = u.x;
        a[(1, i)] = u.y;
        arm[i] = m;
    }
    a[(2, l.strands[0])] = -1.0;
    a[(2, l.strands[1])] = 1.0;
    let w = robot.g_b * robot.mass;
    let t = a.lu().solve(&Vector3::new(-w.x, -w.y, d))?;
    let h = rot * robot.h_p;
    Some(a.determinant() * (arm.dot(&t) + h.x * w.y - h.y * w.x))
}

fn random_scene() -> impl Strategy<Value = (Scene, Vector2<f64>, f64)> {
    (
        (-2.5f64..-1.2, 2.0f64..3.5, 0.03f64..0.12),
        (1.2f64..2.5, 2.0f64..3.5),
        (-0.35f64..-0.1, 0.05f64..0.3, 0.01f64..0.06),
        (0.1f64..0.35, 0.05f64..0.3),
        (2.0f64..30.0, -0.1f64..0.1, -0.5f64..-0.05),
        (-0.6f64..0.6, 0.0f64..1.2, -30.0f64..30.0),
    )
        .prop_map(|(ex, ep, dr, pa, mc, pose)| {
            let text = format!(
                "[platform]\nmass = {}\ncom = [{}, {}]\n\
                 [[cables]]\nname = \"C1\"\nexit = [{}, {}]\nanchor = [{}, {}]\n\
                 [[cables]]\nname = \"C2\"\nexit = [{}, {}]\nanchor = [{}, {}]\n\
                 [[cables]]\nname = \"C3\"\nexit = [{}, {}]\nanchor = [{}, {}]\n\
                 [[loops]]\nstrands = [\"C1\", \"C2\"]\ndrum_centre = [{}, {}]\ndrum_radius = {}\n\
                 [path]\nvia = [[{}, {}], [{}, {}]]\n",
                mc.0,
                mc.1,
                mc.2,
                ex.0 - ex.2,
                ex.1,
                dr.0 - dr.2,
                dr.1,
                ex.0 + ex.2,
                ex.1,
                dr.0 + dr.2,
                dr.1,
                ep.0,
                ep.1,
                pa.0,
                pa.1,
                dr.0,
                dr.1,
                dr.2,
                pose.0,
                pose.1,
                pose.0 + 0.1,
                pose.1,
            );
            let scene = Scene::from_toml(&text, "random.toml").expect("a valid random design");
            (scene, Vector2::new(pose.0, pose.1), pose.2)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]
    /// The drum model's 256-point bracketing finds every root: a scan of det·M_P (written out
    /// independently above) on 20,000 points finds no sign change it missed.
    #[test]
    fn drum_bracketing_misses_no_root((scene, p_b, d) in random_scene()) {
        let robot = &scene.robot;
        let eqs = approach1::solve_with(robot, WRAP, &p_b, d).unwrap();
        let found: Vec<f64> = eqs.iter().map(|e| e.theta).collect();
        let missed = common::missed_root(&found, |t| det_moment_drum(robot, &p_b, t, d), 20_000);
        prop_assert!(missed.is_none(), "root near θ = {missed:?} missed; found {found:?}");
        for e in &eqs {
            let r = cableloop::model::static_residual(robot, WRAP, &p_b, e.theta, &e.tensions, d)
                .unwrap();
            prop_assert!(r < 1e-9 * robot.mass * 9.81);
        }
    }
}

/// A pose where C1's exit comes within the drum radius of the drum centre for some θ: the
/// drum model says so (`no_tangent`), and still returns only finite answers.
#[test]
fn an_exit_inside_the_drum_circle_is_a_per_pose_condition() {
    let scene = common::cirp2018();
    let robot = &scene.robot;
    let c_norm = robot.loops[0].c_p.norm();
    // |A1 − P| = |c|: at the right θ the drum centre sits on A1.
    let p = robot.cables[0].a_b + Vector2::new(c_norm, 0.0);
    assert_eq!(robot.no_tangent(WRAP, &p), vec![0]);
    assert!(robot.no_tangent(ContactModel::Fixed, &p).is_empty());
    let q = solve_query(robot, Models::approach1(WRAP), &p, 20.0).unwrap();
    assert_eq!(q.loaded.no_tangent, vec!["C1".to_string()]);
    for e in &q.loaded.equilibria {
        assert!(e.theta.is_finite() && e.tensions.iter().all(|t| t.is_finite()));
    }
    // Far from the exits, nothing to report.
    assert!(robot.no_tangent(WRAP, &scene.path.via_b[3]).is_empty());
}
