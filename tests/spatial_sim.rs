//! The rapier3d simulation against the spatial statics: the articulated MP settles on the
//! analytic physical equilibrium (angle of the rotation between them) at every via point and
//! δt of each spatial scene, under both contact models where the robot has loops.

use cableloop::model::ContactModel;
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

fn check(name: &str, contacts: &[ContactModel]) {
    let s = load(name);
    let mech = s.mechanism.as_ref().expect("a [mechanism]");
    for &contact in contacts {
        let mut settler =
            Settler3::new(&s.robot, mech, contact, &s.simulation, &s.via_b[0]).unwrap();
        let mut worst: f64 = 0.0;
        let mut unsettled = 0;
        for v in &s.via_b {
            for &dt in s.study.delta_t.iter() {
                let eqs = spatial::solve(&s.robot, contact, v, dt);
                let natural = spatial::solve(&s.robot, contact, v, 0.0);
                let n = spatial::physical(&natural, &Rotation3::identity())
                    .unwrap()
                    .rot_bp;
                let t0 = std::time::Instant::now();
                let result = settler.settle(v, dt);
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
    }
}

#[test]
fn grab_settles_on_the_statics() {
    check("grab33.toml", &[ContactModel::Fixed]);
}

#[test]
fn grab_with_a_loop_settles_on_the_statics() {
    check(
        "grab33_loop.toml",
        &[ContactModel::Fixed, ContactModel::Wrap],
    );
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
