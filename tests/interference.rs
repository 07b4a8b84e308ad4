//! Cable interference with parry2d and parry3d, against geometry worked out by hand and the
//! planar robot lifted into space against the plane.

mod common;

use cableloop::model::ContactModel;
use cableloop::model::interference::{Checker, segment_distance};
use cableloop::scene::{AnyScene, Scene, SpatialScene};
use cableloop::study::spatial::{answer_interference, solve_point};
use nalgebra::{Rotation3, Vector2, Vector3};

fn with_shapes(extra: &str) -> Scene {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml"))
            .unwrap()
            .replace(
                "[simulation]\ncontact",
                &format!("{extra}\n[simulation]\ncontact"),
            );
    Scene::from_toml(&text, "x").unwrap()
}

fn checker(scene: &Scene) -> Checker {
    scene.interference_checker().unwrap()
}

/// scenes/cirp2018_3d.toml with `extra` in place of its `[interference]` section (the section
/// as it is when `extra` is `None`).
fn spatial(extra: Option<&str>) -> SpatialScene {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/cirp2018_3d.toml"
    ))
    .unwrap();
    let text = match extra {
        None => text,
        Some(e) => {
            let at = text.find("[interference]").unwrap();
            format!("{}[interference]\nclearance = 0.005\n{e}", &text[..at])
        }
    };
    match AnyScene::from_toml(&text, "x").unwrap() {
        AnyScene::Spatial(s) => *s,
        AnyScene::Planar(_) => panic!("spatial"),
    }
}

/// Table 1 along its path: nothing interferes at the via points (the MP tilts at most 11°).
#[test]
fn the_path_is_free() {
    let scene = common::cirp2018();
    let k = checker(&scene);
    for p in &scene.path.via_b {
        let q =
            cableloop::study::solve_query(&scene.robot, cableloop::study::Models::PAPER, p, 20.0)
                .unwrap();
        let th = q.loaded.theta1().unwrap();
        assert_eq!(k.check(p, th, 0.0, 0.0), Vec::<String>::new(), "{p:?}");
    }
}

/// C3 leaves the support's top edge at B_3 = (0.25, 0.25)_p. With P = (0, 1) and the MP turned
/// by θ, the cable enters the plate when it points inside the top edge, i.e. when
/// n(θ)·(A_3 − B_3(θ)) > 0 with the inward normal n(θ) = (sin θ, −cos θ). Since
/// n·R(θ) b_3 = (0, −1)·b_3 = −0.25 and A_3 − P = (2, 2): 2 sin θ − 2 cos θ + 0.25 = 0, so
/// θc = π/4 − asin(0.125/√2) = 0.69694 rad (39.93°). Bisected on the checker's answer.
#[test]
fn c3_enters_the_support_past_the_hand_derived_tilt() {
    let scene = common::cirp2018();
    let k = checker(&scene);
    let p = Vector2::new(0.0, 1.0);
    let hit = |th: f64| {
        k.check(&p, th, 0.0, 0.0)
            .contains(&"C3×support".to_string())
    };
    assert!(!hit(0.0) && !hit(0.6) && hit(0.8) && hit(1.2));
    let (mut lo, mut hi) = (0.6, 0.8);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if hit(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let expected = std::f64::consts::FRAC_PI_4 - (0.125 / 2f64.sqrt()).asin();
    assert!((lo - expected).abs() < 1e-6, "{lo} vs {expected}");
}

/// A disc beside C3's segment at V4 (B_3 = (0.25, 1.25), A_3 = (2, 3), midpoint (1.125, 2.125)
/// in frame b, the line's unit normal (−1, 1)/√2): with radius 0.01 and its centre d off the
/// line, the clearance is d − 0.01; flagged below 0.005, i.e. for d < 0.015.
#[test]
fn clearance_to_a_part_the_cable_does_not_end_on() {
    for (d, flagged) in [
        (0.0, true),
        (0.012, true),
        (0.014, true),
        (0.016, false),
        (0.03, false),
    ] {
        let (cx, cy) = (1.125 - d / 2f64.sqrt(), 1.125 + d / 2f64.sqrt());
        let scene = with_shapes(&format!(
            "[[interference.shapes]]\nname = \"bar\"\ncentre = [{cx}, {cy}]\nradius = 0.01\n"
        ));
        let list = checker(&scene).check(&Vector2::new(0.0, 1.0), 0.0, 0.0, 0.0);
        assert_eq!(
            list.contains(&"C3×bar".to_string()),
            flagged,
            "d = {d}: {list:?}"
        );
    }
}

/// The strands run level with their exits when B_1, B_2 are at the exits' height: with
/// P = (0, 2.75) and θ = 0, A_1, A_2, B_1, B_2 all lie on y = 3, the two strands overlap and
/// their distance is 0. Segment–segment distance itself: (0,0)–(1,0) and (0.5,0.1)–(0.5,1) are
/// 0.1 apart, and two parallel segments 0.06 apart are 0.06 apart.
#[test]
fn cable_cable_distance() {
    let v = Vector2::new;
    assert!(
        (segment_distance(&v(0.0, 0.0), &v(1.0, 0.0), &v(0.5, 0.1), &v(0.5, 1.0)) - 0.1).abs()
            < 1e-12
    );
    assert!(
        (segment_distance(&v(0.0, 0.0), &v(1.0, 2.0), &v(0.06, 0.0), &v(1.06, 2.0))
            - 0.06 * 2.0 / 5f64.sqrt())
        .abs()
            < 1e-12
    );
    let scene = common::cirp2018();
    let k = checker(&scene);
    assert!(
        k.check(&v(0.0, 2.75), 0.0, 0.0, 0.0)
            .contains(&"C1×C2".to_string())
    );
    assert!(
        !k.check(&v(0.0, 1.0), 0.0, 0.0, 0.0)
            .contains(&"C1×C2".to_string())
    );
}

/// A polygon on the end-effector turns with it: a bar from the EE's axis (−0.25, 0.1)_p up to
/// (−0.25, 0.5)_p crosses C1 and C2 (which leave the top edge at y = 0.25 upward); turned by
/// ψ = ±90° it lies flat below the top edge and is clear of them. The strands never count
/// against the drum, which they wind on.
#[test]
fn an_end_effector_shape_turns_with_psi() {
    let scene = with_shapes(
        "[[interference.shapes]]\nname = \"pointer\"\nbody = \"end_effector\"\n\
         polygon = [[-0.26, 0.1], [-0.24, 0.1], [-0.24, 0.5], [-0.26, 0.5]]\n",
    );
    let k = checker(&scene);
    let p = Vector2::new(0.0, 1.0);
    let up = k.check(&p, 0.0, 0.0, 0.0);
    assert!(
        up.contains(&"C1×pointer".to_string()) || up.contains(&"C2×pointer".to_string()),
        "{up:?}"
    );
    for psi in [std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2] {
        let flat = k.check(&p, 0.0, 0.0, psi);
        assert!(
            !flat.iter().any(|s| s.contains("pointer")),
            "ψ = {psi}: {flat:?}"
        );
    }
    assert!(!up.iter().any(|s| s.ends_with("×drum")));
}

#[test]
fn interference_rules_name_their_field() {
    let err = |extra: &str| {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml"))
                .unwrap()
                .replace(
                    "[simulation]\ncontact",
                    &format!("{extra}\n[simulation]\ncontact"),
                );
        Scene::from_toml(&text, "x").unwrap_err().to_string()
    };
    assert_eq!(
        err(
            "[[interference.shapes]]\nname = \"l\"\npolygon = [[0.0, 0.0], [1.0, 0.0], [0.2, 0.2], [0.0, 1.0]]\n"
        ),
        "x: interference.shapes[3].polygon: must be convex with every point a corner and a \
         non-zero area (split a concave part into several shapes)"
    );
    assert_eq!(
        err("[[interference.shapes]]\nname = \"l\"\ncentre = [0.0, 0.0]\n"),
        "x: interference.shapes[3].polygon: give either `polygon` or both `centre` and `radius`"
    );
    assert_eq!(
        err(
            "[[interference.shapes]]\nname = \"l\"\ncentre = [0.0, 0.0]\nradius = 0.1\nattached = [\"C9\"]\n"
        ),
        "x: interference.shapes[3].attached[0]: no cable is named `C9` (`cables` names `C1`, `C2`, \
         `C3`)"
    );
    assert_eq!(
        err(
            "[[interference.shapes]]\nname = \"l\"\nbody = \"arm\"\ncentre = [0.0, 0.0]\nradius = 0.1\n"
        ),
        "x: interference.shapes[3].body: `arm` is not a body: support, drum or end_effector"
    );
    assert_eq!(
        err("[[interference.shapes]]\nname = \"drum\"\ncentre = [0.0, 0.0]\nradius = 0.1\n"),
        "x: interference.shapes[3].name: `drum` is already interference.shapes[1]"
    );
}

/// The paper's robot lifted into space (scenes/cirp2018_3d.toml: its support plate a prism
/// about the plane, the drum and gear discs balls) finds with parry3d what parry2d finds in the
/// plane (scenes/cirp2018.toml) over the README's interference map region, at every grid point
/// where both statics give the same physical equilibrium, at δt = 0 and 20 N. A disc's distance
/// to a segment in its plane is the ball's, a polygon's the prism's, so the lists are equal.
/// The region holds interfering points (the strands meeting as B_1, B_2 come level with their
/// exits), counted, so a checker that found nothing would fail.
#[test]
fn the_lifted_robot_finds_the_planes_interferences() {
    let plane = common::cirp2018();
    let k2 = checker(&plane);
    let space = spatial(None);
    let k3 = space.interference_checker().unwrap();
    let (mut compared, mut interfering) = (0, 0);
    for j in 0..18 {
        for i in 0..21 {
            let (x, y) = (-2.0 + 4.0 * i as f64 / 20.0, -0.5 + 3.4 * j as f64 / 17.0);
            for d in [0.0, 20.0] {
                let p = Vector2::new(x, y);
                let Ok(q) = cableloop::study::solve_query(
                    &plane.robot,
                    cableloop::study::Models::PAPER,
                    &p,
                    d,
                ) else {
                    continue;
                };
                let Some(th) = q.loaded.theta1() else {
                    continue;
                };
                let a = &solve_point(
                    &space.robot,
                    ContactModel::Fixed,
                    &Vector3::new(x, y, 0.0),
                    &[d],
                )[0];
                let Some(e) = a.physical() else { continue };
                if (e.rot_bp.angle() - th.abs()).abs() > 1e-6 {
                    continue;
                }
                let (l2, l3) = (
                    k2.check(&p, th, 0.0, 0.0),
                    answer_interference(&k3, a).unwrap(),
                );
                assert_eq!(l2, l3, "P = ({x}, {y}), δt = {d}");
                compared += 1;
                interfering += usize::from(!l2.is_empty());
            }
        }
    }
    println!("{compared} poses compared, {interfering} interfering");
    assert!(
        compared > 400 && interfering >= 5,
        "{compared}, {interfering}"
    );
}

/// Out of the plane, by hand: C3 at V4 runs from B_3 = (0.25, 1.25, 0) to A_3 = (2, 3, 0) in
/// frame b (P = (0, 1, 0), R = I), its midpoint (1.125, 2.125, 0), i.e. (1.125, 1.125, 0) in
/// frame p. A ball of radius 0.01 centred d above that midpoint along z is d − 0.01 from the
/// cable (z is normal to the cable), flagged below the clearance 0.005, i.e. for d < 0.015; a
/// check that projected onto the plane would flag every d.
#[test]
fn a_ball_above_the_cable_is_as_far_as_its_height() {
    for (d, flagged) in [(0.014, true), (0.016, false), (0.05, false)] {
        let s = spatial(Some(&format!(
            "[[interference.shapes]]\nname = \"ball\"\ncentre = [1.125, 1.125, {d}]\nradius = 0.01\n"
        )));
        let k = s.interference_checker().unwrap();
        let found = k.check(
            &Vector3::new(0.0, 1.0, 0.0),
            &Rotation3::identity(),
            &[],
            &[],
        );
        assert_eq!(
            found.contains(&"C3×ball".to_string()),
            flagged,
            "d = {d}: {found:?}"
        );
    }
}

/// A solid on the end-effector turns with ψ about the end-effector's axis (z through
/// (−0.25, 0.1, 0)_p): the 3-D pointer (the plane's bar, 0.1 m thick) from the axis up to
/// y = 0.5 crosses a strand at ψ = 0 and is clear at ±90°.
#[test]
fn a_spatial_end_effector_solid_turns_with_psi() {
    let s = spatial(Some(
        "[[interference.shapes]]\nname = \"pointer\"\nbody = \"end_effector\"\n\
         hull = [[-0.26, 0.1, -0.05], [-0.24, 0.1, -0.05], [-0.24, 0.5, -0.05], [-0.26, 0.5, -0.05],\
         [-0.26, 0.1, 0.05], [-0.24, 0.1, 0.05], [-0.24, 0.5, 0.05], [-0.26, 0.5, 0.05]]\n",
    ));
    let k = s.interference_checker().unwrap();
    let p = Vector3::new(0.0, 1.0, 0.0);
    let level = Rotation3::identity();
    let up = k.check(&p, &level, &[0.0], &[0.0]);
    assert!(
        up.iter().any(|x| x == "C1×pointer" || x == "C2×pointer"),
        "{up:?}"
    );
    for psi in [std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2] {
        let flat = k.check(&p, &level, &[0.0], &[psi]);
        assert!(
            !flat.iter().any(|x| x.contains("pointer")),
            "ψ = {psi}: {flat:?}"
        );
    }
}

#[test]
fn spatial_interference_rules_name_their_field() {
    let err = |extra: &str| {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenes/cirp2018_3d.toml"
        ))
        .unwrap();
        let at = text.find("[interference]").unwrap();
        let text = format!("{}[interference]\n{extra}", &text[..at]);
        AnyScene::from_toml(&text, "x").unwrap_err().to_string()
    };
    let shape = |body: &str| format!("[[interference.shapes]]\nname = \"s\"\n{body}\n");
    assert_eq!(
        err(&shape(
            "polygon = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]"
        )),
        "x: interference.shapes[0].polygon: a spatial scene's shape is a solid: the convex \
         `hull` of its points, or a ball (`centre` and `radius`)"
    );
    assert_eq!(
        err(&shape(
            "hull = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]"
        )),
        "x: interference.shapes[0].hull: needs at least 4 points, got 3"
    );
    assert_eq!(
        err(&shape(
            "hull = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]]"
        )),
        "x: interference.shapes[0].hull: its points lie in one plane (or on one line): a solid \
         needs a volume"
    );
    assert_eq!(
        err(&shape(
            "body = \"drum\"\nloop = \"other\"\ncentre = [0.0, 0.0, 0.0]\nradius = 0.1"
        )),
        "x: interference.shapes[0].loop: no loop is named `other` (the loops: loop)"
    );
    assert_eq!(
        err(&shape("centre = [0.0, 0.0]\nradius = 0.1")),
        "x: interference.shapes[0].centre: must have 3 components [x, y, z] (the scene is \
         spatial, dimension = 3), got 2"
    );
}

/// The dynamic run of the paper's robot in both engines (rapier2d on `cirp2018`, rapier3d on
/// `cirp2018_3d`, the same laws: the end-effector turns 720° out and back) with a pointer on
/// the end-effector (a bar from its axis up to y = 0.5 in the plane, the same bar 0.1 m thick
/// in space) sweeping through the strands at each turn: at every recorded instant parry2d on
/// the planar configuration and parry3d on the spatial one name the same pairs, but for the
/// instants where the two runs straddle a crossing (the runs agree to 1.4e-6 m and 4e-4° in ψ,
/// so at most a few rows per crossing; measured: 789 of 3001 instants interfering, none
/// differing). ψ is taken from the start in both (the drums' absolute angles differ between
/// the engines' cold starts).
#[test]
fn the_dynamic_runs_sweep_the_same_interferences() {
    let plane = with_shapes(
        "[[interference.shapes]]\nname = \"pointer\"\nbody = \"end_effector\"\n\
         polygon = [[-0.26, 0.1], [-0.24, 0.1], [-0.24, 0.5], [-0.26, 0.5]]\n",
    );
    let space = spatial(Some(
        "[[interference.shapes]]\nname = \"pointer\"\nbody = \"end_effector\"\n\
         hull = [[-0.26, 0.1, -0.05], [-0.24, 0.1, -0.05], [-0.24, 0.5, -0.05], [-0.26, 0.5, -0.05],\
         [-0.26, 0.1, 0.05], [-0.24, 0.1, 0.05], [-0.24, 0.5, 0.05], [-0.26, 0.5, 0.05]]\n",
    ));
    let (rows2, rows3) = common::both_dynamic_runs(&plane, &space, ContactModel::Fixed);
    let (k2, k3) = (checker(&plane), space.interference_checker().unwrap());
    let (a0, b0) = (rows2[0].config.psi, rows3[0].config.psi[0]);
    let (mut hits, mut differ) = (0, 0);
    for (a, b) in rows2.iter().zip(&rows3) {
        let (ca, cb) = (&a.config, &b.config);
        let l2 = k2.check(&ca.p_b, ca.theta, 0.0, ca.psi - a0);
        let l3 = k3.check(&cb.p_b, &cb.rot_bp, &[0.0], &[cb.psi[0] - b0]);
        hits += usize::from(!l2.is_empty());
        differ += usize::from(l2 != l3);
    }
    println!(
        "{} instants, {hits} interfering, {differ} differ",
        rows2.len()
    );
    assert!(hits > 100, "{hits}");
    assert!(differ <= 8, "{differ} of {} instants differ", rows2.len());
}
