//! The rapier3d simulation against the spatial statics: the articulated MP settles on the
//! analytic physical equilibrium (angle of the rotation between them) at every via point and
//! δt of each spatial scene, under both contact models where the robot has loops.

mod common;

use cableloop::model::{ContactModel, Loads};
use cableloop::scene::{AnyScene, SpatialScene};
use cableloop::sim3d::Settler3;
use cableloop::solvers::spatial;
use nalgebra::Rotation3;

fn load(name: &str) -> SpatialScene {
    let dir = env!("CARGO_MANIFEST_DIR");
    match AnyScene::load(format!("{dir}/scenes/{name}")).unwrap() {
        AnyScene::Spatial(s) => *s,
        AnyScene::Planar(_) => panic!("{name} is planar"),
    }
}

/// [`check_loads`] under the scene's study loads; the worst angle [deg].
fn check(name: &str, contacts: &[ContactModel]) -> f64 {
    let s = load(name);
    let loads: Vec<Loads> = s.study.delta_t.loads().to_vec();
    check_loads(name, contacts, &loads)
}

/// [`check`] under each of `loads` (one δt per loop, or one for every loop); the worst angle.
fn check_loads(name: &str, contacts: &[ContactModel], loads: &[Loads]) -> f64 {
    let s = load(name);
    let mut worst_of_all: f64 = 0.0;
    let mech = s.mechanism.as_ref().expect("a [mechanism]");
    for &contact in contacts {
        let mut settler =
            Settler3::new(&s.robot, mech, contact, &s.simulation, &s.via_b[0]).unwrap();
        let mut worst: f64 = 0.0;
        let mut unsettled = 0;
        for v in &s.via_b {
            for dt in loads {
                let eqs = spatial::solve_loaded(&s.robot, contact, v, dt);
                let natural = spatial::solve(&s.robot, contact, v, 0.0);
                let n = spatial::physical(&natural, &Rotation3::identity())
                    .unwrap()
                    .rot_bp;
                let t0 = std::time::Instant::now();
                let result = settler.settle_loaded(v, dt);
                let el = t0.elapsed();
                let Some(e) = spatial::physical(&eqs, &n) else {
                    // No taut, stable equilibrium: the simulation must not settle either, and
                    // must name a cable that the statics finds slack nearest the natural pose.
                    let Err(cableloop::sim::SimError::Unsettled { slack, .. }) = result else {
                        panic!(
                            "{name} {contact:?} {v:?} δt {dt}: settled with no taut equilibrium"
                        );
                    };
                    let nearest = eqs
                        .iter()
                        .min_by(|a, b| {
                            spatial::angle_between(&a.rot_bp, &n)
                                .total_cmp(&spatial::angle_between(&b.rot_bp, &n))
                        })
                        .unwrap();
                    let expected = nearest.slack(&s.robot);
                    assert!(
                        slack.iter().any(|c| expected.contains(c)),
                        "{name} {v:?} δt {dt}: slack {slack:?}, statics {expected:?}"
                    );
                    unsettled += 1;
                    continue;
                };
                let settled = result.unwrap();
                let angle = spatial::angle_between(&settled.config.rot_bp, &e.rot_bp).to_degrees();
                // Each plain cable's length in the simulation (what its winch holds plus the
                // stretch) is the statics' from its exit (over its pulley) to its anchor.
                for (i, c) in s.robot.cables.iter().enumerate() {
                    if s.robot.loop_of(i).is_some() {
                        continue;
                    }
                    let sim = settled.rest_lengths[i] + settled.tensions[i] / c.stiffness;
                    assert!(
                        (sim - e.lengths[i]).abs() < 1e-6,
                        "{name} {v:?} δt {dt}: {} is {sim} m long in the simulation, {} m in \
                         the statics",
                        c.name,
                        e.lengths[i]
                    );
                }
                println!(
                    "{name} {contact:?} {v:?} δt {dt}: {angle:.2e}° steps {} corr {} {:?} t {:?} vs {:?}",
                    settled.steps, settled.corrections, el, settled.tensions, e.tensions
                );
                worst = worst.max(angle);
                assert!(angle < 0.01, "{name} {contact:?} {v:?} δt {dt}: {angle}°");
            }
        }
        println!(
            "{name} {contact:?}: worst {worst:.2e}°, {unsettled} pose(s) with no taut equilibrium"
        );
        worst_of_all = worst_of_all.max(worst);
    }
    worst_of_all
}

/// GRAB over its swivel pulleys, and without them: rapier3d settles on the statics within
/// 1e-4° at every via point (measured ≤ 6.6e-6° with the pulleys). The simulation's pulley is
/// its own code (`sim3d::cable`: cdpr_matlab's tangent angle 2 atan(q + √(1 − 2r/(u·v) + q²)));
/// the statics' is `model::pulley` (the wrap angle α − acos(r/ρ) in the pulley's plane). The
/// agreement has teeth: the pulleys move GRAB's equilibrium by 0.5° or more at every via point
/// (measured 0.69–1.38°), so a simulation that let its cables go from D misses, and each
/// cable's simulated length matches the statics' to 1e-6 m ([`check_loads`]), so one that
/// dropped the wrapped arc (9–25 mm) misses too (tried: it fails).
#[test]
fn grab_settles_on_the_statics() {
    let with = check("grab33.toml", &[ContactModel::Fixed]);
    let without = check("grab33_no_pulleys.toml", &[ContactModel::Fixed]);
    assert!(with < 1e-4 && without < 1e-4, "{with}°, {without}°");
    let (a, b) = (load("grab33.toml"), load("grab33_no_pulleys.toml"));
    for v in &a.via_b {
        let pose = |s: &SpatialScene| {
            let eqs = spatial::solve(&s.robot, ContactModel::Fixed, v, 0.0);
            spatial::physical(&eqs, &Rotation3::identity())
                .unwrap()
                .rot_bp
        };
        let moved = spatial::angle_between(&pose(&a), &pose(&b)).to_degrees();
        assert!(
            moved > 0.5,
            "{v:?}: the pulleys move the MP by {moved}° only"
        );
    }
}

/// GRAB with its loop, every cable over a pulley (the strands' common tangents to the pulley
/// and the drum under `wrap`): rapier3d settles on the statics within 1e-4° at every via point
/// and study δt under both contact models (measured ≤ 2.4e-5°).
#[test]
fn grab_with_a_loop_settles_on_the_statics() {
    let worst = check(
        "grab33_loop.toml",
        &[ContactModel::Fixed, ContactModel::Wrap],
    );
    assert!(worst < 1e-4, "{worst}°");
}

/// Each loop loaded on its own: GRAB with two loops settles in rapier3d on the statics under
/// (10, 0) N and (0, 10) N as under 10 N on both, at every via point and both contact models;
/// the simulation applies each loop's load to its own end-effector (its own code,
/// `sim::load`), the statics to its own drum balance. The test has teeth: the equilibrium under
/// (10, 0) is at least 0.1° (measured 0.447°) from that under 10 N on both at every via point (so a simulation
/// that loaded both loops alike would miss by that), and its fixed-anchor tensions carry
/// t2 − t1 = 10 N and t5 − t4 = 0 exactly (the loop balance (1, δt_j) of each loop).
#[test]
fn grab_with_two_loops_takes_a_load_per_loop() {
    let name = "grab33_two_loops.toml";
    let s = load(name);
    let (a, b, both) = (
        Loads::per_loop(vec![10.0, 0.0]),
        Loads::per_loop(vec![0.0, 10.0]),
        Loads::every(10.0),
    );
    let mut apart: f64 = f64::INFINITY;
    for v in &s.via_b {
        let pick = |l: &Loads| {
            let natural = spatial::solve(&s.robot, ContactModel::Fixed, v, 0.0);
            let n = spatial::physical(&natural, &Rotation3::identity())
                .unwrap()
                .rot_bp;
            let eqs = spatial::solve_loaded(&s.robot, ContactModel::Fixed, v, l);
            spatial::physical(&eqs, &n).unwrap().clone()
        };
        let (ea, eb) = (pick(&a), pick(&both));
        assert!(
            (ea.tensions[1] - ea.tensions[0] - 10.0).abs() < 1e-9,
            "{:?}",
            ea.tensions
        );
        assert!(
            (ea.tensions[4] - ea.tensions[3]).abs() < 1e-9,
            "{:?}",
            ea.tensions
        );
        apart = apart.min(spatial::angle_between(&ea.rot_bp, &eb.rot_bp).to_degrees());
    }
    assert!(apart > 0.1, "(10, 0) and (10, 10) N only {apart}° apart");
    let worst = check_loads(
        name,
        &[ContactModel::Fixed, ContactModel::Wrap],
        &[a, b, both, Loads::every(0.0)],
    );
    println!("{name}: per-loop loads settle within {worst:.2e}°; (10, 0) vs 10 N ≥ {apart:.3}°");
    assert!(worst < 1e-3, "{worst}°");
}

#[test]
fn the_planar_robot_in_3d_settles_on_the_statics() {
    check(
        "cirp2018_3d.toml",
        &[ContactModel::Fixed, ContactModel::Wrap],
    );
}

/// A time step too long for the stiffest mode is bad input. By hand for GRAB with its loop:
/// the end-effector's gear mode has ω² ≈ k_g (1/I_e + n²/I_d) = 5000 (1/0.02 + 0.25/0.002)
/// = 8.75e5, ω ≈ 935 rad/s, ζ ≈ c_g (1/I_e + n²/I_d) / (2ω) = 3 · 175 / 1870 ≈ 0.28; at
/// dt = 1 ms (ω dt)² + 4ζ ω dt ≈ 0.87 + 1.05 = 1.9 < 3.6, at 2 ms 3.5 + 2.1 = 5.6 > 3.6.
#[test]
fn a_time_step_too_long_is_refused() {
    let s = load("grab33_loop.toml");
    let m = s.mechanism.as_ref().unwrap();
    let mut settings = s.simulation;
    settings.timestep = cableloop::scene::values::Positive::new(0.002).unwrap();
    let err = Settler3::new(&s.robot, m, ContactModel::Wrap, &settings, &s.via_b[0])
        .err()
        .unwrap();
    let cableloop::sim::SimError::TimestepTooLong { omega, max, .. } = err else {
        panic!("{err}");
    };
    assert!((omega - 935.0).abs() < 60.0, "{omega}");
    assert!(max > 0.001 && max < 0.002, "{max}");
    assert!(err.is_bad_input());
    settings.timestep = cableloop::scene::values::Positive::new(0.001).unwrap();
    assert!(Settler3::new(&s.robot, m, ContactModel::Wrap, &settings, &s.via_b[0]).is_ok());
}

/// The spatial dynamic run of the planar robot written in 3-D (`cirp2018_3d.toml`: z = 0,
/// drum axis along z) reproduces the planar dynamic run of `cirp2018.toml` on rapier2d — two
/// engines, two worlds, the same laws (P V1 → V7 in 30 s, the end-effector two turns out and
/// back, δt = 20 N). At every recorded instant (3001): P within 1e-5 m, θ (the yaw) within
/// 1e-3° while it swings over ±11°, roll and pitch zero to 1e-9°, each tension within 0.01 N,
/// and the end-effector's turn ψ − ψ(0) within 5e-3° while it runs to 720°. (Measured: P
/// 1.4e-6 m, θ 7.2e-5°, tensions 6.5e-4 N, ψ 4.0e-4°; with the winch rate left out of the
/// spatial cables' damping the tensions differ by 394 N and ψ by 0.84°.) The drums' absolute angles differ (a drum settles
/// wherever its cold start leaves it), so ψ is compared from the start.
#[test]
fn the_spatial_dynamic_run_reproduces_the_planar_one() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let planar = cableloop::scene::Scene::load(format!("{dir}/scenes/cirp2018.toml")).unwrap();
    let s = load("cirp2018_3d.toml");
    assert_eq!(planar.dynamic, s.dynamic, "the same [dynamic] laws");
    let (rows2, rows3) = common::both_dynamic_runs(&planar, &s, ContactModel::Fixed);
    assert_eq!(rows2.len(), 3001);
    assert_eq!(rows2.len(), rows3.len());
    let (a0, b0) = (&rows2[0].config, &rows3[0].config);
    let mut worst = [0.0f64; 5];
    let mut swing = 0.0f64;
    for (a, b) in rows2.iter().zip(&rows3) {
        assert_eq!(a.time, b.time);
        let (ca, cb) = (&a.config, &b.config);
        let [roll, pitch, yaw] = spatial::rpy(&cb.rot_bp);
        let dp = ((ca.p_b.x - cb.p_b.x).powi(2) + (ca.p_b.y - cb.p_b.y).powi(2)).sqrt();
        let dt = a
            .tensions
            .iter()
            .zip(&b.tensions)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        let dpsi = ((ca.psi - a0.psi) - (cb.psi[0] - b0.psi[0])).abs();
        for (w, x) in worst.iter_mut().zip([
            dp + cb.p_b.z.abs(),
            (ca.theta - yaw).abs().to_degrees(),
            roll.abs().max(pitch.abs()).to_degrees(),
            dt,
            dpsi.to_degrees(),
        ]) {
            *w = w.max(x);
        }
        swing = swing.max(ca.theta.abs().to_degrees());
    }
    let peak = rows3
        .iter()
        .map(|r| (r.config.psi[0] - b0.psi[0]).to_degrees())
        .fold(0.0, f64::max);
    assert!(swing > 10.0 && (peak - 720.0).abs() < 1.0, "{swing} {peak}");
    eprintln!("worst |ΔP|, Δθ°, roll/pitch°, Δt N, Δψ°: {worst:?}");
    for (w, bound) in worst.iter().zip([1e-5, 1e-3, 1e-9, 1e-2, 5e-3]) {
        assert!(w < &bound, "{worst:?}");
    }
}

/// The end-effector of GRAB with its loop follows its command in the dynamic run (the scene's
/// `[dynamic]`, 12 s of travel, 2 s rests): two turns out (ψ − ψ(0) peaks at 720° within 1°) and
/// back to its start within 0.5°, the drum turning 1/n as far. Measured: peak 719.65°, back to
/// 0.006°. The winch table is relabelled to the start's drum angle; without that it peaks at
/// 735.0° and comes back 7.0° off, and this test fails. The MP ends at the last via point
/// within 1 mm.
#[test]
fn the_spatial_end_effector_follows_its_command() {
    let s = load("grab33_loop.toml");
    let mech = s.mechanism.as_ref().unwrap();
    let mut dynamic = s.dynamic;
    dynamic.duration = cableloop::scene::values::Positive::new(12.0).unwrap();
    let settler = cableloop::study::Simulated::dynamic_settler(&s, ContactModel::Wrap).unwrap();
    let (rows, start) = cableloop::sim::run_dynamic(
        settler,
        &dynamic,
        &s.via_b,
        &Loads::every(dynamic.delta_t.get()),
        &|| {},
    )
    .unwrap();
    let psi0 = start.config.psi[0];
    let turn: Vec<f64> = rows
        .iter()
        .map(|r| (r.config.psi[0] - psi0).to_degrees())
        .collect();
    let peak = turn.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let end = *turn.last().unwrap();
    let last = rows.last().unwrap();
    let n = mech.loops[0].gear_ratio;
    let drum = (last.config.phi[0] - start.config.phi[0]).to_degrees();
    eprintln!("peak {peak}°, end {end}°, drum {drum}°");
    assert!((peak - 720.0).abs() < 1.0, "peak {peak}°");
    assert!(end.abs() < 0.5, "came back to {end}°");
    let max_drum = rows
        .iter()
        .map(|r| (r.config.phi[0] - start.config.phi[0]).to_degrees().abs())
        .fold(0.0, f64::max);
    assert!((max_drum - 720.0 / n.abs()).abs() < 2.0, "drum {max_drum}°");
    assert!((last.config.p_b - s.via_b.last().unwrap()).norm() < 1e-3);
}
