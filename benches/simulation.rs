//! Simulation benchmarks: one settled pose from a warm start, and steps per second.

use cableloop::scene::{ContactModel, Scene};
use cableloop::sim::Settler;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn scene() -> Scene {
    Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml")).unwrap()
}

/// Settles alternately at two neighbouring path samples (1.5 cm apart, the default scene's
/// spacing) near V4 at δt = 20 N, each warm-started from the other: one settled pose per
/// iteration, single thread.
fn settle_warm(c: &mut Criterion) {
    let scene = scene();
    let samples = scene.path.sample();
    let (a, b) = (samples[150].p_b, samples[151].p_b);
    let mech = scene.mechanism.unwrap();
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        let mut settler = Settler::new(&scene.robot, &mech, &scene.simulation, contact).unwrap();
        settler.settle(&a, 20.0).unwrap();
        let mut flip = false;
        let mut steps = 0usize;
        let mut count = 0usize;
        c.bench_function(
            &format!("settle one pose, warm start, {contact:?}"),
            |bench| {
                bench.iter(|| {
                    flip = !flip;
                    let r = settler
                        .settle(black_box(if flip { &b } else { &a }), 20.0)
                        .unwrap();
                    steps += r.steps;
                    count += 1;
                    r.config.theta
                })
            },
        );
        if count > 0 {
            eprintln!(
                "{contact:?}: {:.0} steps per settled pose on average",
                steps as f64 / count as f64
            );
        }
    }
}

/// The comparison case: the seven via points at δt = 0 and 20 N, in path order, each
/// warm-started from the one before (a fresh settler per iteration, the first pose cold):
/// 14 settled poses, the same cases as the cross-validation test against Approach 1.
fn settle_via_points(c: &mut Criterion) {
    let scene = scene();
    let mech = scene.mechanism.unwrap();
    let mut g = c.benchmark_group("settle");
    g.sample_size(20);
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        let mut steps = (0usize, 0usize);
        g.bench_function(format!("14 via-point cases, {contact:?}"), |bench| {
            bench.iter(|| {
                let mut settler =
                    Settler::new(&scene.robot, &mech, &scene.simulation, contact).unwrap();
                for v in &scene.path.via_b {
                    for d in [0.0, 20.0] {
                        let r = settler.settle(v, d).unwrap();
                        assert!(r.ok());
                        steps.0 += r.steps;
                    }
                }
                steps.1 += 1;
            })
        });
        eprintln!(
            "{contact:?}: {:.0} steps per 14 cases",
            steps.0 as f64 / steps.1.max(1) as f64
        );
    }
    g.finish();
}

/// Raw stepping speed of the world (three bodies, two joints, three cables, the gear).
fn steps_per_second(c: &mut Criterion) {
    let scene = scene();
    let mech = scene.mechanism.unwrap();
    let mut settler =
        Settler::new(&scene.robot, &mech, &scene.simulation, ContactModel::Fixed).unwrap();
    settler.settle(&scene.path.via_b[3], 20.0).unwrap();
    let mut world = settler.into_world();
    c.bench_function("1000 simulation steps", |bench| {
        bench.iter(|| {
            for _ in 0..1000 {
                world.step().unwrap();
            }
            world.time()
        })
    });
}

/// The rapier3d simulation: one cold settle (a fresh settler: identity start, winch
/// corrections) at the workspace centre of GRAB and of GRAB with its loop (drum model), and
/// GRAB-with-loop's 20 path poses settled one after the other (warm starts), per pose.
fn spatial_settle(c: &mut Criterion) {
    use cableloop::scene::{AnyScene, SpatialScene};
    use cableloop::sim3d::Settler3;
    use nalgebra::Vector3;
    let load = |name: &str| -> SpatialScene {
        match AnyScene::load(format!("{}/scenes/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap() {
            AnyScene::Spatial(s) => *s,
            AnyScene::Planar(_) => panic!("{name} is planar"),
        }
    };
    let p = Vector3::new(-0.25, 1.18, -0.6);
    let mut g = c.benchmark_group("spatial settle");
    g.sample_size(20);
    for (name, contact) in [
        ("grab33.toml", ContactModel::Fixed),
        ("grab33_loop.toml", ContactModel::Wrap),
    ] {
        let s = load(name);
        let m = s.mechanism.clone().unwrap();
        g.bench_function(format!("one cold settle, {name}"), |b| {
            b.iter(|| {
                let mut settler = Settler3::new(&s.robot, &m, contact, &s.simulation, &p).unwrap();
                black_box(settler.settle(&p, 0.0).unwrap())
            })
        });
    }
    let s = load("grab33_loop.toml");
    let m = s.mechanism.clone().unwrap();
    g.bench_function("20 path poses warm, grab33_loop.toml", |b| {
        b.iter(|| {
            let mut settler =
                Settler3::new(&s.robot, &m, ContactModel::Wrap, &s.simulation, &s.via_b[0])
                    .unwrap();
            for v in &s.via_b {
                for d in s.study.delta_t.loads() {
                    black_box(settler.settle_loaded(v, d).unwrap());
                }
            }
        })
    });
    g.finish();
    // The dynamic run alone (no statics beside it): the 61-pose winch table, then 10 s of
    // travel without rests (10,000 steps of 1 ms).
    let mut g = c.benchmark_group("spatial dynamic");
    g.sample_size(10);
    let mut dynamic = s.dynamic;
    dynamic.duration = cableloop::scene::values::Positive::new(10.0).unwrap();
    dynamic.dwell = cableloop::scene::values::NonNegative::new(0.0).unwrap();
    g.bench_function("table and 10 s, grab33_loop.toml", |b| {
        b.iter(|| {
            black_box(
                cableloop::sim::run_dynamic(
                    cableloop::study::Simulated::dynamic_settler(&s, ContactModel::Wrap).unwrap(),
                    &dynamic,
                    &s.via_b,
                    &cableloop::model::Loads::every(dynamic.delta_t.get()),
                    &|| {},
                )
                .unwrap(),
            )
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    settle_via_points,
    settle_warm,
    steps_per_second,
    spatial_settle
);
criterion_main!(benches);
