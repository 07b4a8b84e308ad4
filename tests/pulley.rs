//! The swivel pulley's geometry (`model::pulley`) against cases worked out by hand, and its
//! length's gradient against finite differences.

use cableloop::model::pulley::{Pulley, PulleyError};
use nalgebra::{Vector2, Vector3};

/// By hand: D = 0, k = z, r = 0.1 m, A = (1, 0, 1) m. w = (1, 0, 0), u = x, C = (0.1, 0, 0);
/// in the plane's axes (e₁ = −x, e₂ = z) a = A − C = (−0.9, 1), ρ = √1.81 = 1.3453624,
/// α = atan2(1, −0.9) = 2.3036114, acos(r/ρ) = 1.4963983, so β = 0.8072131 rad (46.2499°);
/// B = C + r (cos β e₁ + sin β e₂) = (0.1 − 0.1 cos β, 0, 0.1 sin β) = (0.0308486, 0,
/// 0.0722363); |A − B| = √(ρ² − r²) = √1.8 = 1.3416408; L = r β + |A − B| = 1.4223621 m.
/// Turning A about the swivel axis by 90° (A = (0, 1, 1)) turns the pulley with it: the same
/// β and L, u = y, and the swivel angle from x is +90°.
#[test]
fn a_spatial_pulley_worked_by_hand() {
    let p = Pulley::<3> {
        entry_b: Vector3::zeros(),
        axis_b: Vector3::z(),
        radius: 0.1,
        reference_b: Vector3::x(),
    };
    let w = p.wrap_to(&Vector3::new(1.0, 0.0, 1.0)).unwrap();
    assert!((w.wrap - 0.8072131).abs() < 1e-7, "{}", w.wrap);
    assert!(
        (w.exit_b - Vector3::new(0.0308486, 0.0, 0.0722363)).norm() < 1e-7,
        "{}",
        w.exit_b
    );
    assert!((w.free_length - 1.8f64.sqrt()).abs() < 1e-12);
    assert!((w.length - 1.4223621).abs() < 1e-7, "{}", w.length);
    assert!((w.centre_b - Vector3::new(0.1, 0.0, 0.0)).norm() < 1e-15);
    // The free span is tangent to the groove at B.
    let a = Vector3::new(1.0, 0.0, 1.0);
    assert!((a - w.exit_b).dot(&(w.exit_b - w.centre_b)).abs() < 1e-12);
    let turned = p.wrap_to(&Vector3::new(0.0, 1.0, 1.0)).unwrap();
    assert!((turned.length - w.length).abs() < 1e-12 && (turned.wrap - w.wrap).abs() < 1e-12);
    let sigma = p.swivel_angle(&turned);
    assert!(
        (sigma - std::f64::consts::FRAC_PI_2).abs() < 1e-12,
        "{sigma}"
    );
}

/// By hand in the plane (the same numbers drawn in x–y): D = 0, k = y (the cable comes up to
/// D), r = 0.1, A = (1, 1): β = 0.8072131 rad, B = (0.0308486, 0.0722363), L = 1.4223621 m.
/// With A to the left, (−1, 1), the pulley's plane is the same and the drawing mirrored: the
/// same β and L, B = (−0.0308486, 0.0722363). With A below D's level, (1, −0.5), the cable
/// wraps past a quarter turn: a = (−0.9, −0.5), α = atan2(−0.5, −0.9) + 2π = 3.6487, ρ =
/// √1.06 = 1.0296, acos(0.1/ρ) = 1.4735, β = 2.1752 rad (124.6°).
#[test]
fn a_planar_pulley_worked_by_hand() {
    let p = Pulley::<2> {
        entry_b: Vector2::zeros(),
        axis_b: Vector2::y(),
        radius: 0.1,
        reference_b: Vector2::x(),
    };
    let w = p.wrap_to(&Vector2::new(1.0, 1.0)).unwrap();
    assert!((w.wrap - 0.8072131).abs() < 1e-7);
    assert!((w.exit_b - Vector2::new(0.0308486, 0.0722363)).norm() < 1e-7);
    assert!((w.length - 1.4223621).abs() < 1e-7);
    let m = p.wrap_to(&Vector2::new(-1.0, 1.0)).unwrap();
    assert!((m.length - w.length).abs() < 1e-12);
    assert!((m.exit_b - Vector2::new(-0.0308486, 0.0722363)).norm() < 1e-7);
    let low = p.wrap_to(&Vector2::new(1.0, -0.5)).unwrap();
    let (alpha, rho) = (
        (-0.5f64).atan2(-0.9) + std::f64::consts::TAU,
        1.06f64.sqrt(),
    );
    let beta = alpha - (0.1 / rho).acos();
    assert!(
        (low.wrap - beta).abs() < 1e-12 && (beta - 2.1752).abs() < 1e-4,
        "{}",
        low.wrap
    );
    assert!(low.wrap > std::f64::consts::PI / 2.0);
}

/// The force and the length agree: ∇_A L = (A − B)/|A − B|, by central differences (h = 1e-6
/// m) at anchors all round a tilted pulley, in space (including out of the pulley's plane,
/// which swivels it) and in the plane. The free span alone (L = |A − B|, the arc left out)
/// misses the unit vector by up to 0.047 at these anchors (the same formulas in a separate
/// script).
#[test]
fn the_length_grows_along_the_free_span() {
    let k = Vector3::new(0.2, -0.3, 1.0).normalize();
    let p = Pulley::<3> {
        entry_b: Vector3::new(0.5, -0.2, 2.0),
        axis_b: k,
        radius: 0.03,
        reference_b: Vector3::zeros(),
    };
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for (x, y, z) in [
        (1.0, 0.0, 1.0),
        (-0.4, 0.9, 0.5),
        (0.1, -1.2, 1.8),
        (2.0, 1.0, 2.6),
        (0.9, 0.3, 2.2),
    ] {
        let a = Vector3::new(x, y, z);
        let w = p.wrap_to(&a).unwrap();
        let unit = (a - w.exit_b) / w.free_length;
        let fd = Vector3::from_fn(|i, _| {
            let mut e = Vector3::zeros();
            e[i] = h;
            (p.wrap_to(&(a + e)).unwrap().length - p.wrap_to(&(a - e)).unwrap().length) / (2.0 * h)
        });
        worst = worst.max((fd - unit).norm());
    }
    assert!(worst < 1e-7, "{worst}");
    let q = Pulley::<2> {
        entry_b: Vector2::new(-2.0, 3.0),
        axis_b: Vector2::new(0.3, 1.0).normalize(),
        radius: 0.015,
        reference_b: Vector2::zeros(),
    };
    let a = Vector2::new(-0.3, 1.2);
    let w = q.wrap_to(&a).unwrap();
    let unit = (a - w.exit_b) / w.free_length;
    let fd = Vector2::from_fn(|i, _| {
        let mut e = Vector2::zeros();
        e[i] = h;
        (q.wrap_to(&(a + e)).unwrap().length - q.wrap_to(&(a - e)).unwrap().length) / (2.0 * h)
    });
    assert!((fd - unit).norm() < 1e-7, "{fd} vs {unit}");
}

/// No tangent line: an anchor on the swivel axis, or inside the groove's circle.
#[test]
fn an_anchor_without_a_tangent_line_is_named() {
    let p = Pulley::<3> {
        entry_b: Vector3::zeros(),
        axis_b: Vector3::z(),
        radius: 0.1,
        reference_b: Vector3::x(),
    };
    assert_eq!(
        p.wrap_to(&Vector3::new(0.0, 0.0, 2.0)),
        Err(PulleyError::OnAxis)
    );
    // 0.05 m from D towards +x: C = (0.1, 0, 0), the anchor 0.05 m from it.
    let e = p.wrap_to(&Vector3::new(0.05, 0.0, 0.0)).unwrap_err();
    assert!(matches!(e, PulleyError::Inside { .. }), "{e}");
    assert!(e.to_string().contains("inside its radius 0.1 m"), "{e}");
}

mod common;

use cableloop::model::ContactModel;
use cableloop::scene::Scene;

fn planar(name: &str) -> Scene {
    Scene::load(format!("{}/scenes/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// The physical equilibrium of Approach 1 under `contact` at `p_b`, δt (the `solve` query: the
/// branch nearest θ = 0, then nearest θn).
/// `None` where it has none (C1 slack at 40 N near V7, as on Table 1's robot).
fn statics(
    scene: &Scene,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    d: f64,
) -> Option<cableloop::solvers::approach1::Equilibrium> {
    let models = cableloop::study::Models::approach1(contact);
    let q = cableloop::study::solve_query(&scene.robot, models, p_b, d).unwrap();
    q.loaded.equilibrium().cloned()
}

/// Pulleys in the plane against the same robot in space (`cirp2018_pulleys` against
/// `cirp2018_3d_pulleys`, 10 mm pulleys): Approach 1's bracketing in θ with its lines over
/// the pulleys against the search over SO(3), at every via point and study δt under both
/// contact models — the same equilibrium (rotation about z within 1e-10 rad), tensions within
/// 1e-7 N, lengths from D over the pulley within 1e-10 m, and each pulley's tangent point B and
/// wrap angle within 1e-10. Measured: 5e-16 rad, 1.4e-13 N, 9e-16 m. The pulleys' own effect
/// (against `cirp2018`, no pulleys): every cable ≥ 9 mm longer, θ moved by up to 0.088° (0 at
/// V4, δt = 0, where the three pulleys' shifts balance), so a line from A instead of B fails
/// the lengths by seven orders of magnitude.
#[test]
fn planar_pulleys_match_the_lifted_robot() {
    let plane = planar("cirp2018_pulleys.toml");
    let bare = planar("cirp2018.toml");
    let space = common::spatial_scene("cirp2018_3d_pulleys.toml");
    let (mut worst_rot, mut worst_t, mut worst_l) = (0.0_f64, 0.0_f64, 0.0_f64);
    let (mut effect, mut turn, mut skipped) = (f64::INFINITY, 0.0_f64, 0);
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        for p in &plane.path.via_b {
            for &d in &plane.study.delta_t.values() {
                let p3 = Vector3::new(p.x, p.y, 0.0);
                let a = cableloop::study::spatial::solve_point(&space.robot, contact, &p3, &[d]);
                let Some(e) = statics(&plane, contact, p, d) else {
                    assert!(
                        a[0].physical().is_none(),
                        "{p:?} {d}: a physical one in space only"
                    );
                    skipped += 1;
                    continue;
                };
                let s = a[0].physical().unwrap();
                let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), e.theta);
                worst_rot =
                    worst_rot.max(cableloop::solvers::spatial::angle_between(&rot, &s.rot_bp));
                for i in 0..3 {
                    worst_t = worst_t.max((e.tensions[i] - s.tensions[i]).abs());
                    worst_l = worst_l.max((e.lengths[i] - s.lengths[i]).abs());
                }
                let over =
                    cableloop::study::spatial::over_pulleys(&space.robot, contact, &p3, &s.rot_bp)
                        .unwrap();
                for (mine, theirs) in e.pulleys.iter().zip(&over) {
                    let ((b, wrap), o) = (mine.unwrap(), theirs.unwrap());
                    assert!((Vector3::new(b.x, b.y, 0.0) - o.exit_b).norm() < 1e-10);
                    assert!((wrap - o.wrap).abs() < 1e-10);
                }
                if let Some(b) = statics(&bare, contact, p, d) {
                    turn = turn.max((e.theta - b.theta).abs());
                    let longer = (0..3).map(|i| (e.lengths[i] - b.lengths[i]).abs());
                    effect = effect.min(longer.fold(f64::INFINITY, f64::min));
                }
            }
        }
    }
    println!(
        "rotation {worst_rot:e} rad, tensions {worst_t:e} N, lengths {worst_l:e} m; the pulleys \
         lengthen every cable by ≥ {effect:.4} m and turn the MP by up to {:.4}°; {skipped} \
         pairs without a physical equilibrium in both",
        turn.to_degrees()
    );
    assert!(worst_rot < 1e-10 && worst_t < 1e-7 && worst_l < 1e-10);
    assert!(
        effect > 5e-3,
        "the pulleys lengthen a cable by {effect} m only"
    );
}

/// The planar simulation over its pulleys (its own tangent construction, `sim3d`'s groove in
/// the plane, from the bodies' transforms) settles on Approach 1 with pulleys at every via
/// point and study δt under both contact models: θ within 1e-4° (measured ≤ 1.2e-5°, as the
/// pulley-free simulation), and the plain cable's length (rest length + stretch) within 1e-6
/// m of the statics' arc + span — a simulation without the wrapped arc misses by r β ≈ 25 mm.
#[test]
fn the_planar_simulation_settles_over_its_pulleys() {
    let scene = planar("cirp2018_pulleys.toml");
    let mech = scene.mechanism.as_ref().unwrap();
    let (mut worst, mut worst_l) = (0.0_f64, 0.0_f64);
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        let mut settler =
            cableloop::sim::Settler::new(&scene.robot, mech, &scene.simulation, contact).unwrap();
        for p in &scene.path.via_b {
            for &d in &scene.study.delta_t.values() {
                let s = settler.settle(p, d).unwrap();
                let Some(e) = statics(&scene, contact, p, d) else {
                    assert!(
                        !s.ok(),
                        "{p:?} {d}: settled where the statics has no equilibrium"
                    );
                    continue;
                };
                assert!(s.ok(), "{p:?} {d}: the simulation did not settle");
                worst = worst.max(cableloop::model::angle_diff(s.config.theta, e.theta).abs());
                // The plain cable (a strand's simulated length also holds the drum's ±r φ).
                for i in scene.robot.plain_cables() {
                    let c = &scene.robot.cables[i];
                    let l = s.rest_lengths[i] + s.tensions[i] / c.stiffness;
                    worst_l = worst_l.max((l - e.lengths[i]).abs());
                }
            }
        }
    }
    println!(
        "θ within {:.2e}°, lengths within {worst_l:.2e} m",
        worst.to_degrees()
    );
    assert!(worst < 1e-4_f64.to_radians(), "{}°", worst.to_degrees());
    assert!(worst_l < 1e-6, "{worst_l} m");
}

/// The potential's Hessian with pulleys in the lengths ([`cableloop::model::stability`]) is
/// its finite differences', and every equilibrium over the pulleys is a stationary point of
/// the potential whose lengths include the wrapped arcs — on 0.3 m pulleys, where the pulley
/// changes the Hessian by more than the check's tolerance (asserted: some entry moves by more
/// than 1 against the same pose without pulleys), both contact models, two via points, δt 0
/// and 7 N.
#[test]
fn the_planar_hessian_over_pulleys_is_its_potentials() {
    use cableloop::model::stability;
    let text = std::fs::read_to_string(format!(
        "{}/scenes/cirp2018_pulleys.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .replace("radius = 0.01", "radius = 0.3");
    let scene = Scene::from_toml(&text, "big").unwrap();
    let robot = &scene.robot;
    let mut bare = robot.clone();
    bare.cables.iter_mut().for_each(|c| c.pulley = None);
    let mut moved = 0.0_f64;
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        for p_b in [scene.path.via_b[0], scene.path.via_b[3]] {
            for d in [0.0, 7.0] {
                let eqs =
                    cableloop::solvers::approach1::solve_with(robot, contact, &p_b, d).unwrap();
                for e in eqs {
                    let what = format!("{contact:?}");
                    let h = common::assert_equilibrium_of_the_potential(
                        robot, contact, &p_b, d, &e, &what,
                    );
                    if let Some(h0) = stability::hessian(&bare, contact, &p_b, e.theta, &e.tensions)
                    {
                        moved = moved.max((h - h0).amax());
                    }
                }
            }
        }
    }
    println!("the pulleys move the Hessian by up to {moved:.3}");
    assert!(moved > 1.0, "{moved}");
}
