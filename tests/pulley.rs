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
