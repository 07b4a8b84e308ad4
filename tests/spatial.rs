//! The spatial statics (`dimension = 3`): the planar robot seen in 3-D against the planar
//! Approach 1, the covering against a denser one, the Hessian against the potential.

mod common;

use cableloop::model::{ContactModel, Loads};
use cableloop::scene::{AnyScene, Scene, SpatialScene};
use cableloop::solvers::{approach1, spatial};
use nalgebra::{Rotation3, Vector3};

fn scenes() -> (Scene, SpatialScene) {
    let dir = env!("CARGO_MANIFEST_DIR");
    let planar = Scene::load(format!("{dir}/scenes/cirp2018.toml")).unwrap();
    let AnyScene::Spatial(s) = AnyScene::load(format!("{dir}/scenes/cirp2018_3d.toml")).unwrap()
    else {
        panic!("cirp2018_3d.toml is not spatial");
    };
    (planar, *s)
}

fn grab() -> SpatialScene {
    common::spatial_scene("grab33.toml")
}

/// Whether `r` maps the z axis to itself (a rotation about z) or to −z (the MP turned over).
fn about_z(r: &Rotation3<f64>) -> Option<bool> {
    let zz = r.matrix()[(2, 2)];
    if (zz - 1.0).abs() < 1e-12 {
        Some(true)
    } else if (zz + 1.0).abs() < 1e-12 {
        Some(false)
    } else {
        None
    }
}

/// The planar robot written as a `dimension = 3` scene (z = 0, gravity in the plane, the drum
/// axis along z) must give Approach 1's equilibria: the same count, θ within 1e-9°, every
/// tension within 1e-6 N, the same taut and stable flags — under both contact models, at every
/// via point and study δt. By the plane's symmetry every spatial equilibrium must also be a
/// rotation about z or the MP turned over (z → −z): the mirror image of the planar robot, which
/// the planar model cannot see; those are counted apart.
#[test]
fn the_planar_robot_in_3d_reproduces_approach1() {
    let (planar, s) = scenes();
    let mut compared = 0;
    let mut turned_over = 0;
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        for v in &planar.path.via_b {
            for dt in planar.study.delta_t.values() {
                let eq2 = approach1::solve_with(&planar.robot, contact, v, dt).unwrap();
                let eq3 = spatial::solve(&s.robot, contact, &Vector3::new(v.x, v.y, 0.0), dt);
                let mut in_plane = Vec::new();
                for e in &eq3 {
                    match about_z(&e.rot_bp) {
                        Some(true) => in_plane.push(e),
                        Some(false) => turned_over += 1,
                        None => panic!("{contact:?} {v:?} {dt}: out-of-plane {:?}", e.rot_bp),
                    }
                }
                assert_eq!(in_plane.len(), eq2.len(), "{contact:?} {v:?} δt {dt}");
                for e2 in &eq2 {
                    let e3 = in_plane
                        .iter()
                        .min_by(|a, b| {
                            let d = |e: &&&spatial::SpatialEquilibrium| {
                                let m = e.rot_bp.matrix();
                                let th = m[(1, 0)].atan2(m[(0, 0)]);
                                cableloop::model::angle_diff(th, e2.theta).abs()
                            };
                            d(a).total_cmp(&d(b))
                        })
                        .unwrap();
                    let m = e3.rot_bp.matrix();
                    let theta3 = m[(1, 0)].atan2(m[(0, 0)]);
                    let dth = cableloop::model::angle_diff(theta3, e2.theta).to_degrees();
                    assert!(dth.abs() < 1e-9, "{contact:?} {v:?} δt {dt}: Δθ {dth:e}°");
                    for (t2, t3) in e2.tensions.iter().zip(&e3.tensions) {
                        assert!(
                            (t2 - t3).abs() < 1e-6,
                            "{contact:?} {v:?} δt {dt}: {t2} vs {t3}"
                        );
                    }
                    assert_eq!(
                        (e2.taut, e2.stable),
                        (e3.taut, e3.stable),
                        "{contact:?} {v:?} {dt}"
                    );
                    compared += 1;
                }
            }
        }
    }
    // 7 via points × 5 δt × 2 models, two planar equilibria each.
    assert_eq!(compared, 140);
    assert!(turned_over > 0);
}

/// Random designs around GRAB: the covering of [`spatial::SEEDS`] seeds finds every equilibrium
/// that one 16 times denser finds (orientations within 1e-9 rad, the same tensions), while a
/// covering of a quarter as many seeds misses some (the comparison is not blind).
#[test]
fn a_denser_covering_finds_no_more_equilibria() {
    use rand_xoshiro::rand_core::{RngCore, SeedableRng};
    let base = grab();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(2018);
    let mut uni = move |lo: f64, hi: f64| {
        lo + (hi - lo) * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut total = 0;
    let mut sparse_misses = 0;
    for design in 0..24 {
        let mut r = base.robot.clone();
        for c in &mut r.cables {
            for k in 0..3 {
                c.a_b[k] += uni(-0.2, 0.2);
                c.b_p[k] += uni(-0.1, 0.1);
            }
        }
        let p = Vector3::new(uni(-0.6, 0.2), uni(0.6, 1.7), uni(-0.8, 0.0));
        let found = spatial::solve(&r, ContactModel::Fixed, &p, 0.0);
        let dense = spatial::solve_seeded(
            &r,
            ContactModel::Fixed,
            &p,
            &Loads::every(0.0),
            16 * spatial::SEEDS,
        );
        // The comparison can fail: a quarter of the covering misses equilibria here.
        let few = spatial::solve_seeded(
            &r,
            ContactModel::Fixed,
            &p,
            &Loads::every(0.0),
            spatial::SEEDS / 4,
        );
        if few.len() < dense.len() {
            sparse_misses += 1;
        }
        assert_eq!(found.len(), dense.len(), "design {design} at {p:?}");
        for d in &dense {
            let same = found
                .iter()
                .any(|f| spatial::angle_between(&f.rot_bp, &d.rot_bp) < 1e-9);
            assert!(same, "design {design}: {:?} missed", d.rot_bp);
        }
        total += dense.len();
    }
    assert!(total >= 48, "{total}");
    // Measured: 16 seeds miss on 7 of the 24 designs, 32 seeds on 2.
    assert!(sparse_misses > 0, "16 seeds found every equilibrium too");
}

/// The stability Hessian (central differences of the analytic generalised forces) against
/// second differences of the potential V itself, at GRAB's physical equilibrium (point anchors,
/// with and without its pulleys: the pulleys' arcs are in V's lengths, their tangent points
/// only in the forces' directions), at GRAB with its loop over pulleys (δt = 20 N, the drum
/// coordinate; fixed anchors, whose drum force is conservative — out of the drum's plane the
/// drum model's is not, see `model::spatial`), and at the planar robot's under the drum model
/// (wrapped arcs and the drum coordinate).
#[test]
fn the_hessian_is_the_potentials() {
    let g = grab();
    let straight = common::spatial_scene("grab33_no_pulleys.toml");
    let looped = common::spatial_scene("grab33_loop.toml");
    let (_, flat) = scenes();
    let cases = [
        (
            &g.robot,
            ContactModel::Fixed,
            Vector3::new(-0.25, 1.18, -0.6),
            0.0,
        ),
        (
            &straight.robot,
            ContactModel::Fixed,
            Vector3::new(-0.25, 1.18, -0.6),
            0.0,
        ),
        (
            &looped.robot,
            ContactModel::Fixed,
            Vector3::new(0.0, 1.5, -0.2),
            20.0,
        ),
        (
            &flat.robot,
            ContactModel::Wrap,
            Vector3::new(0.0, 1.0, 0.0),
            20.0,
        ),
        (
            &flat.robot,
            ContactModel::Fixed,
            Vector3::new(0.65, 1.0, 0.0),
            20.0,
        ),
    ];
    for (robot, contact, p, dt) in cases {
        let eqs = spatial::solve(robot, contact, &p, dt);
        let e = spatial::physical(&eqs, &Rotation3::identity()).expect("a physical equilibrium");
        let h = robot.hessian(contact, &p, &e.rot_bp, &e.tensions).unwrap();
        let n = h.nrows();
        let mut q0 = nalgebra::DVector::zeros(n);
        q0.fixed_rows_mut::<3>(0).copy_from(&p);
        // The unstretched lengths and load moments of the equilibrium.
        let lines = robot.lines(contact, &p, &e.rot_bp).unwrap();
        let no_turn = vec![0.0; robot.loops.len()];
        let lengths: Vec<f64> = lines
            .iter()
            .enumerate()
            .map(|(i, l)| {
                robot.effective_length(i, l, &no_turn) - e.tensions[i] / robot.cables[i].stiffness
            })
            .collect();
        let m_fr: Vec<f64> = robot
            .loops
            .iter()
            .map(|l| l.radius * (e.tensions[l.strands[0]] - e.tensions[l.strands[1]]))
            .collect();
        let v = |q: &nalgebra::DVector<f64>| {
            robot
                .potential(contact, q, &e.rot_bp, &lengths, &m_fr)
                .unwrap()
        };
        // Each entry against central second differences of V, within their own error: the
        // truncation estimated from the same difference at twice the step (Richardson: the
        // error of the step-h one is about a third of their gap) and the rounding of V's
        // values over h² — not a fraction of the largest entry, which (the cables' 1e5 N/m)
        // hid GRAB's gravity term of ~13.6 N·m in the rotation block.
        let step = 1e-4;
        let v0 = v(&q0).abs().max(1.0);
        let mut worst_tol: f64 = 0.0;
        for a in 0..n {
            for b in 0..n {
                let at = |da: f64, db: f64| {
                    let mut q = q0.clone();
                    q[a] += da;
                    q[b] += db;
                    v(&q)
                };
                let fd = |s: f64| (at(s, s) - at(s, -s) - at(-s, s) + at(-s, -s)) / (4.0 * s * s);
                let (f1, f2) = (fd(step), fd(2.0 * step));
                let truncation = (f2 - f1).abs() / 3.0;
                let rounding = 8.0 * f64::EPSILON * v0 / (step * step);
                let tol = 4.0 * (truncation + rounding) + 1e-6 * h[(a, b)].abs();
                worst_tol = worst_tol.max(tol);
                assert!(
                    (f1 - h[(a, b)]).abs() < tol,
                    "{contact:?} H[{a},{b}] = {} vs ∂²V {f1} (tolerance {tol:e})",
                    h[(a, b)]
                );
            }
        }
        // The tolerance is far below the terms it must see (GRAB's gravity term in the
        // rotation block, ~13.6 N·m: freezing gravity's rotation in the gradient fails here).
        assert!(worst_tol < 1.0, "{contact:?}: tolerance {worst_tol}");
        eprintln!("{contact:?} at {p:?}: Hessian entries within {worst_tol:.1e} of ∂²V");
    }
}

/// roll, pitch, yaw are rotations about the fixed x, y and z axes applied in that order:
/// R = R_z(yaw) R_y(pitch) R_x(roll), built here from the elementary matrices by hand.
#[test]
fn rpy_is_fixed_axes_x_then_y_then_z() {
    let (r, p, y) = (10f64.to_radians(), 20f64.to_radians(), 30f64.to_radians());
    let rx = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, r.cos(), -r.sin(), 0.0, r.sin(), r.cos());
    let ry = nalgebra::Matrix3::new(p.cos(), 0.0, p.sin(), 0.0, 1.0, 0.0, -p.sin(), 0.0, p.cos());
    let rz = nalgebra::Matrix3::new(y.cos(), -y.sin(), 0.0, y.sin(), y.cos(), 0.0, 0.0, 0.0, 1.0);
    let rot = Rotation3::from_matrix_unchecked(rz * ry * rx);
    let got = spatial::rpy(&rot);
    for (g, want) in got.iter().zip([r, p, y]) {
        assert!((g - want).abs() < 1e-12, "{got:?}");
    }
    // A rotation by 90° about z: angle 90°, quaternion (cos 45°, 0, 0, sin 45°).
    let quarter = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::new(
        0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ));
    assert!((spatial::rotation_angle(&quarter) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(&quarter);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!((q.w - h).abs() < 1e-15 && (q.k - h).abs() < 1e-15 && q.i.abs() < 1e-15);
}

/// GRAB's physical equilibrium balances, recomputed here from the scene's numbers alone:
/// Σ t_i (A_i − B_i)/|A_i − B_i| + m g = 0 and the moments about P, with B_i = P + R ^p b_i
/// (the cables straight from their exits: GRAB without its pulleys).
#[test]
fn grabs_equilibrium_balances_by_hand() {
    let g = common::spatial_scene("grab33_no_pulleys.toml");
    let p = Vector3::new(-0.25, 1.18, -0.6);
    let eqs = spatial::solve(&g.robot, ContactModel::Fixed, &p, 0.0);
    let e = spatial::physical(&eqs, &Rotation3::identity()).unwrap();
    assert!(e.taut && e.stable);
    let weight = Vector3::new(
        0.06927058096306773,
        -0.15351661674892814,
        -9.805203641816675,
    ) * 8.0064;
    let com = Vector3::new(-0.0142539991391002, -0.00172349210806806, 0.173254460800956);
    let mut f = weight;
    let mut m = (e.rot_bp * com).cross(&weight);
    for (c, t) in g.robot.cables.iter().zip(&e.tensions) {
        let b = e.rot_bp * c.b_p;
        let u = (c.a_b - p - b).normalize();
        f += u * *t;
        m += b.cross(&(u * *t));
    }
    assert!(f.norm() < 1e-9 && m.norm() < 1e-9, "{f:?} {m:?}");
    // Hanging below three exits, every tension is a fraction of the weight (78.5 N).
    assert!(
        e.tensions.iter().all(|t| *t > 5.0 && *t < 78.5),
        "{:?}",
        e.tensions
    );
}

/// Spatial scenes' rules name their fields.
#[test]
fn spatial_scene_errors_name_the_field() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{dir}/scenes/cirp2018_3d.toml")).unwrap();
    let bad = |from: &str, to: &str| {
        assert!(text.contains(from), "{from}");
        AnyScene::from_toml(&text.replacen(from, to, 1), "x.toml").unwrap_err()
    };
    let e = bad("dimension = 3", "dimension = 4");
    assert_eq!(e.field, "dimension");
    let e = bad("drum_axis = [0.0, 0.0, 1.0]", "drum_axis = [0.0, 0.0, 0.0]");
    assert_eq!(
        (e.field.as_str(), e.problem.as_str()),
        ("loops[0].drum_axis", "must not be zero")
    );
    // Along x the strands' anchors (on the drum's x axis) are off the drum's plane.
    let e = bad("drum_axis = [0.0, 0.0, 1.0]", "drum_axis = [1.0, 0.0, 0.0]");
    assert_eq!(e.field, "cables[0].anchor", "{e}");
    let e = bad("exit = [2.0, 3.0, 0.0]", "exit = [2.0, 3.0]");
    assert!(e.field.starts_with("cables[2].exit"), "{e}");
    let e = bad("mass = 12.0", "mass = -1.0");
    assert_eq!(e.field, "platform.mass", "{e}");
    // A planar command refuses a spatial scene, naming `dimension`.
    let e = Scene::from_toml(&text, "x.toml").unwrap_err();
    assert_eq!(e.field, "dimension");
    // A study load of one δt per loop has one value per loop (cirp2018_3d has one loop).
    let e = bad("delta_t = [0.0, 5.0", "delta_t = [0.0, [5.0, 1.0]");
    assert_eq!(
        (e.field.as_str(), e.problem.as_str()),
        (
            "study.delta_t[1]",
            "2 values of δt given, but the robot has 1 loop(s): give one value for every \
             loop, or one per loop"
        ),
        "{e}"
    );
    let e = bad("delta_t = [0.0, 5.0", "delta_t = [0.0, [5.0, nan]");
    assert_eq!(
        (e.field.as_str(), e.problem.as_str()),
        ("study.delta_t[1][1]", "must be a finite number, got NaN"),
        "{e}"
    );
    let e = bad("delta_t = [0.0, 5.0", "delta_t = [0.0, []");
    assert_eq!(e.field, "study.delta_t[1]", "{e}");
    let e = bad("delta_t = [0.0, 5.0", "delta_t = [0.0, \"5\"");
    assert!(
        e.problem
            .contains("expected a number, or a list of one number per loop"),
        "{e}"
    );
    // A pulley's axis, radius and reference are named; an anchor the pulley has no tangent
    // line to is a per-pose condition (no equilibrium there), not a scene error.
    let pulleys =
        std::fs::read_to_string(format!("{dir}/scenes/cirp2018_3d_pulleys.toml")).unwrap();
    let bad = |from: &str, to: &str| {
        assert!(pulleys.contains(from), "{from}");
        AnyScene::from_toml(&pulleys.replacen(from, to, 1), "x.toml").unwrap_err()
    };
    let e = bad("axis = [-1.0, 0.0, 0.0]", "axis = [0.0, 0.0, 0.0]");
    assert_eq!(
        (e.field.as_str(), e.problem.as_str()),
        ("cables[0].pulley.axis", "must not be zero")
    );
    let e = bad("radius = 0.01", "radius = 0.0");
    assert_eq!(e.field, "cables[0].pulley.radius", "{e}");
    let e = bad(
        "reference = [0.0, -1.0, 0.0]",
        "reference = [2.0, 0.0, 0.0]",
    );
    assert_eq!(e.field, "cables[0].pulley.reference", "{e}");
}

/// `[study] delta_t` of GRAB with two loops mixes loads on every loop (`0.0`, `10.0`) with one
/// δt per loop (`[10.0, 0.0]`), in the scene's loop order.
#[test]
fn a_study_load_per_loop_is_read_in_loop_order() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let AnyScene::Spatial(s) =
        AnyScene::load(format!("{dir}/scenes/grab33_two_loops.toml")).unwrap()
    else {
        panic!("spatial")
    };
    let loads = s.study.delta_t.loads();
    let per: Vec<(f64, f64)> = loads.iter().map(|l| (l.of(0), l.of(1))).collect();
    assert_eq!(per, [(0.0, 0.0), (10.0, 0.0), (0.0, 10.0), (10.0, 10.0)]);
    assert_eq!(loads[1].to_string(), "(10, 0)");
    assert_eq!(loads[3].uniform(), Some(10.0));
}

/// The README's minimal spatial scene loads and does what the README says of it: at
/// P = (−0.5, 0, 1) and δt = 20 N a taut, stable equilibrium under both contact models,
/// θp = 0.255° with fixed anchors and 0.351° on the drum (to the README's three digits).
#[test]
fn the_readmes_minimal_spatial_scene_hangs_as_it_says() {
    let readme = include_str!("../README.md");
    let start = readme
        .find("A minimal spatial scene with one loop")
        .expect("the README's minimal spatial scene");
    let block = &readme[start..];
    let text = &block[block.find("```toml\n").unwrap() + 8..];
    let text = &text[..text.find("```").unwrap()];
    let scene = SpatialScene::from_toml(text, "README.md").unwrap();
    assert_eq!((scene.robot.cables.len(), scene.robot.loops.len()), (4, 1));
    let p = Vector3::new(-0.5, 0.0, 1.0);
    for (contact, want) in [(ContactModel::Fixed, 0.255), (ContactModel::Wrap, 0.351)] {
        let a = &cableloop::study::spatial::solve_point(&scene.robot, contact, &p, &[20.0])[0];
        let e = a.physical().expect("a taut, stable equilibrium");
        assert!(e.taut && e.stable, "{contact:?}: {e:?}");
        let theta_p = spatial::rotation_angle(&a.parasitic().unwrap()).to_degrees();
        assert!(
            (theta_p - want).abs() < 5e-4,
            "{contact:?}: θp = {theta_p}°"
        );
    }
}

/// The fleet angle, by hand and at an equilibrium. A strand from the exit A = (d, 0, h) to a
/// drum of radius r at the origin, axis z, wound as the first strand (σ = +1): seen in the
/// drum's plane the exit is at distance d along n = x, so the tangent point is
/// T = (r/d)(r n + s k × n) = (r²/d, r s/d, 0), s = √(d² − r²), and A − T has s in the plane
/// and h along the axis: sin β = h/√(s² + h²). The strand's moment about the axis is
/// −σ r cos β, cos β = s/√(s² + h²); with d = h = 0.5 m and r = 0.03 m, s = 0.499099, cos β =
/// 0.706470 (β = 45.05°) and the arm −0.0211941 m. Then at GRAB with its loop, where the strands
/// leave their drum out of its plane, the equilibrium's tensions satisfy the loop's equation
/// t2 cos β2 − t1 cos β1 = δt, with β_i from each strand's direction (sin β = u·k), while
/// t2 − t1 misses δt by far more than the solver's residual: the fleet angle matters.
#[test]
fn the_fleet_angle_takes_the_cosine_off_the_strands_moment() {
    use cableloop::model::spatial::{SpatialCable, SpatialLoop, SpatialRobot};
    let (d, h, r) = (0.5, 0.5, 0.03);
    let robot = SpatialRobot {
        name: "fleet".into(),
        mass: 1.0,
        h_p: Vector3::zeros(),
        g_b: Vector3::new(0.0, 0.0, -9.81),
        cables: vec![
            SpatialCable {
                name: "C1".into(),
                a_b: Vector3::new(d, 0.0, h),
                b_p: Vector3::new(0.0, r, 0.0),
                stiffness: 1e5,
                axial: None,
                damping: 0.0,
                pulley: None,
            },
            SpatialCable {
                name: "C2".into(),
                a_b: Vector3::new(-d, 0.0, h),
                b_p: Vector3::new(0.0, -r, 0.0),
                stiffness: 1e5,
                axial: None,
                damping: 0.0,
                pulley: None,
            },
        ],
        loops: vec![SpatialLoop {
            name: "loop".into(),
            strands: [0, 1],
            c_p: Vector3::zeros(),
            radius: r,
            axis_p: nalgebra::Unit::new_normalize(Vector3::z()),
        }],
        planar: false,
    };
    let p = Vector3::zeros();
    let rot = Rotation3::identity();
    let line = robot.line(ContactModel::Wrap, 0, &p, &rot).unwrap();
    let arm = robot.drum_arm(ContactModel::Wrap, 0, 0, &line, &p, &rot);
    assert!((arm - (-0.0211941)).abs() < 1e-7, "arm {arm}");
    // Where the fixed-anchor model (or a planar strand) would say −r.
    assert!((arm + r).abs() > 0.008);

    let g = SpatialScene::from_toml(
        include_str!("../scenes/grab33_loop.toml"),
        "grab33_loop.toml",
    )
    .unwrap();
    let robot = &g.robot;
    let (at, dt) = (Vector3::new(0.0, 1.5, -0.2), 20.0);
    let eqs = spatial::solve(robot, ContactModel::Wrap, &at, dt);
    let e = spatial::physical(&eqs, &Rotation3::identity()).expect("a physical equilibrium");
    let lp = &robot.loops[0];
    let k = e.rot_bp * lp.axis_p.into_inner();
    let lines = robot.lines(ContactModel::Wrap, &at, &e.rot_bp).unwrap();
    let cos_beta = |i: usize| {
        // The free span, from the tangent point to where it leaves its pulley.
        let u = (lines[i].exit_b - lines[i].at_b).normalize();
        (1.0 - u.dot(&k).powi(2)).sqrt()
    };
    let [first, second] = lp.strands;
    let (t1, t2) = (e.tensions[first], e.tensions[second]);
    let with_fleet = t2 * cos_beta(second) - t1 * cos_beta(first);
    assert!(
        (with_fleet - dt).abs() < 1e-6,
        "t2 cos β2 − t1 cos β1 = {with_fleet}"
    );
    let without = t2 - t1;
    assert!(
        (without - dt).abs() > 1e-3,
        "t2 − t1 = {without}: the fleet angles ({}, {}) do not matter here",
        cos_beta(first).acos().to_degrees(),
        cos_beta(second).acos().to_degrees()
    );
    eprintln!(
        "fleet angles {:.2}° and {:.2}°: t2 − t1 = {without:.6} N, t2 cos β2 − t1 cos β1 = \
         {with_fleet:.9} N",
        cos_beta(first).acos().to_degrees(),
        cos_beta(second).acos().to_degrees()
    );
}
