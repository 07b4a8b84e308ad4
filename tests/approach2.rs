//! Approach 2 against the trigonometric Eq. (19) root-found directly, and the ICR against a
//! plain line intersection.

mod common;

use cableloop::model::angle_diff;
use cableloop::model::{Robot, cross, rot_bp};
use cableloop::scene::Scene;
use cableloop::solvers::approach2;
use nalgebra::{Matrix2, Vector2};
use std::f64::consts::PI;

/// The ICR as the intersection of line A12–B12 and line A3–B3, solved here as
/// A12 + α (B12 − A12) = A3 + β (B3 − A3) with nalgebra.
fn line_intersection(robot: &Robot, p_b: &Vector2<f64>, theta: f64) -> Option<Vector2<f64>> {
    let rot = rot_bp(theta);
    let c = &robot.cables;
    let [s1, s2] = robot.loops[0].strands;
    let k = robot.plain_cables()[0];
    let (a12, b12) = (
        (c[s1].a_b + c[s2].a_b) / 2.0,
        p_b + rot * (c[s1].b_p + c[s2].b_p) / 2.0,
    );
    let (a3, b3) = (c[k].a_b, p_b + rot * c[k].b_p);
    let m = Matrix2::from_columns(&[b12 - a12, -(b3 - a3)]);
    let ab = m.lu().solve(&(a3 - a12))?;
    Some(a12 + (b12 - a12) * ab.x)
}

/// Eq. (19) evaluated from the geometry: r δt + (h − i) × m g.
fn eq19(robot: &Robot, p_b: &Vector2<f64>, theta: f64, d: f64) -> Option<f64> {
    let i = line_intersection(robot, p_b, theta)?;
    let h = p_b + rot_bp(theta) * robot.h_p;
    Some(robot.loops[0].radius * d + cross(&(h - i), &(robot.g_b * robot.mass)))
}

/// Roots of Eq. (19) by a dense scan (0.05°) and bisection, rejecting the sign changes at the
/// poles where L12 ∥ L3 (|f| does not go to zero there). The scan starts half a step past −π
/// so that a root at θ = π falls inside an interval.
fn direct_roots(robot: &Robot, p_b: &Vector2<f64>, d: f64) -> Vec<f64> {
    let n = 7200;
    let f = |t: f64| eq19(robot, p_b, t, d);
    let mut out = Vec::new();
    for k in 0..n {
        let step = 2.0 * PI / n as f64;
        let (mut a, mut b) = (-PI + step * (k as f64 + 0.5), -PI + step * (k as f64 + 1.5));
        let (Some(mut fa), Some(fb)) = (f(a), f(b)) else {
            continue;
        };
        if fa == 0.0 {
            out.push(a);
            continue;
        }
        if fa * fb > 0.0 {
            continue;
        }
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            let Some(fm) = f(m) else { break };
            if fm == 0.0 || (b - a) < 1e-15 {
                a = m;
                b = m;
                break;
            }
            if fa * fm < 0.0 {
                b = m;
            } else {
                a = m;
                fa = fm;
            }
        }
        let r = 0.5 * (a + b);
        if f(r).is_some_and(|v| v.abs() < 1e-6) {
            out.push(cableloop::model::wrap_angle(r));
        }
    }
    out
}

fn check_against_direct(scene: &Scene) -> f64 {
    let mut worst: f64 = 0.0;
    for d in scene.study.delta_t.values() {
        for s in scene.path.sample() {
            let sol = approach2::solve(&scene.robot, &s.p_b, d).unwrap();
            let direct = direct_roots(&scene.robot, &s.p_b, d);
            assert_eq!(
                sol.roots.len(),
                direct.len(),
                "s={} δt={d}: polynomial {:?} vs direct {direct:?}",
                s.s,
                sol.roots
            );
            for r in &direct {
                let err = sol
                    .roots
                    .iter()
                    .map(|p| angle_diff(p.theta, *r).abs())
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(err);
                assert!(err < 1e-9, "s={} δt={d}: root {r} off by {err}", s.s);
            }
        }
    }
    worst
}

#[test]
fn polynomial_roots_equal_direct_root_find_of_eq_19() {
    let w1 = check_against_direct(&common::cirp2018());
    let w2 = check_against_direct(&common::other());
    eprintln!("worst |θ_poly − θ_direct|: Table 1 {w1:e} rad, other robot {w2:e} rad");
}

#[test]
fn icr_equals_the_geometric_line_intersection() {
    for scene in [common::cirp2018(), common::other()] {
        for s in scene.path.sample().iter().step_by(7) {
            for theta in [-2.0, -0.3, 0.0, 0.2, 1.1, 3.0] {
                let i = approach2::icr(&scene.robot, &s.p_b, theta)
                    .unwrap()
                    .unwrap();
                let j = line_intersection(&scene.robot, &s.p_b, theta).unwrap();
                assert!((i - j).norm() < 1e-9 * j.norm().max(1.0), "{i} vs {j}");
            }
        }
    }
}

/// The polynomial's value equals Eq. (19)·D·(1 + t²)³/(1 + t²)³: evaluating Eq. (31) at
/// t = tan(θ/2) and dividing by (1 + t²)³ gives back D(θ)·Eq. (19), with D from Eq. (27).
#[test]
fn coefficients_reproduce_eq_19_times_denominator() {
    let scene = common::other();
    let p_b = Vector2::new(0.1, 0.7);
    let c = approach2::polynomial(&scene.robot, &p_b, 12.0).unwrap();
    for theta in [-2.5f64, -1.0, -0.1, 0.0, 0.4, 1.7, 2.9] {
        let t = (theta / 2.0).tan();
        let poly = c.iter().rev().fold(0.0, |acc, ci| acc * t + ci) / (1.0 + t * t).powi(3);
        // D = (B12 − A12) × (B3 − A3) up to sign: λ1 μ2 − λ2 μ1 with λ = B_y − A_y, μ = A_x − B_x.
        let rot = rot_bp(theta);
        let cb = &scene.robot.cables;
        let (first, second, plain) = (1, 2, 0);
        let a12 = (cb[first].a_b + cb[second].a_b) / 2.0;
        let b12 = p_b + rot * (cb[first].b_p + cb[second].b_p) / 2.0;
        let (a3, b3) = (cb[plain].a_b, p_b + rot * cb[plain].b_p);
        let (l1, m1) = (b12.y - a12.y, a12.x - b12.x);
        let (l2, m2) = (b3.y - a3.y, a3.x - b3.x);
        let d = l1 * m2 - l2 * m1;
        let i = approach2::icr(&scene.robot, &p_b, theta).unwrap().unwrap();
        let h = p_b + rot * scene.robot.h_p;
        let eq19 = 0.04 * 12.0 + cross(&(h - i), &(scene.robot.g_b * scene.robot.mass));
        assert!(
            (poly - d * eq19).abs() < 1e-10 * (d * eq19).abs().max(1.0),
            "{poly} vs {}",
            d * eq19
        );
    }
}

/// At V4 with δt = 0 Table 1 is mirror-symmetric about the vertical through P: A12 = (−2, 3)
/// mirrors A3 = (2, 3), B12 − P = (−0.25, 0.25) mirrors B3 − P = (0.25, 0.25), and H lies on the
/// axis. At θ = 0 and at θ = π (the MP upside down, still symmetric) I lies on the axis with H,
/// so the weight has no moment about I: both are roots. θ = π is t = ∞, lost by the half-tangent
/// substitution, and shows as a vanishing leading coefficient C_6.
#[test]
fn theta_pi_root_from_the_vanishing_leading_coefficient() {
    let scene = common::cirp2018();
    let p_b = Vector2::new(0.0, 1.0);
    let sol = approach2::solve(&scene.robot, &p_b, 0.0).unwrap();
    let cmax = sol.coefficients.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    assert!(
        sol.coefficients[6].abs() < 1e-13 * cmax,
        "{:?}",
        sol.coefficients
    );
    let thetas: Vec<f64> = sol.roots.iter().map(|r| r.theta).collect();
    assert_eq!(thetas.len(), 2, "{thetas:?}");
    assert!(thetas[0].abs() < 1e-12);
    assert!((thetas[1] - PI).abs() < 1e-12);
    // The ICR at θ = 0 is on the symmetry axis x = 0.
    assert!(sol.roots[0].icr_b.unwrap().x.abs() < 1e-12);
}

/// The numerator of Eq. (31) always has the factor (1 + t²): ±i are roots (see
/// `approach2::real_roots`). Checked on Table 1 and the other robot at every path sample.
#[test]
fn eq_31_has_the_factor_one_plus_t_squared() {
    for scene in [common::cirp2018(), common::other()] {
        for s in scene.path.sample() {
            let c = approach2::polynomial(&scene.robot, &s.p_b, 9.0).unwrap();
            // p(i) = (c0 − c2 + c4 − c6) + i (c1 − c3 + c5)
            let cmax = c.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            let re = c[0] - c[2] + c[4] - c[6];
            let im = c[1] - c[3] + c[5];
            assert!(re.abs().max(im.abs()) < 1e-12 * cmax, "p(i) = {re} + {im}i");
        }
    }
}
