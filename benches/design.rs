//! Costs of the issue-5 tools beyond the maps: one evaluation of the design objective, one
//! interference check, one compensation row (command + settle), and the default `optimize`.

use cableloop::scene::{ContactModel, Scene, parse};
use cableloop::study::optimize::{evaluate, objective_scene, run_optimize};
use cableloop::study::run_compensation;
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use std::time::Duration;

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml");

fn design(c: &mut Criterion) {
    let text = std::fs::read_to_string(SCENE).unwrap();
    let raw = parse(&text, SCENE).unwrap();
    let scene = Scene::from_file(&raw, SCENE).unwrap();
    let opt = scene.optimize.clone().unwrap();
    let mut g = c.benchmark_group("design");
    g.sample_size(20).measurement_time(Duration::from_secs(10));
    let eval = objective_scene(&scene, &opt);
    g.bench_function("objective, one design (61 samples x 5 delta_t + 0)", |b| {
        b.iter(|| {
            evaluate(&eval, &opt, cableloop::model::ContactModel::Fixed, false)
                .unwrap()
                .violation
        })
    });
    let checker = scene.interference_checker().unwrap();
    let p = Vector2::new(0.3, 0.8);
    g.bench_function("interference check, one pose (3 cables, 3 shapes)", |b| {
        b.iter(|| checker.check(&p, 0.05, 0.3, -0.15).len())
    });
    let mut small = scene.clone();
    small.compensate.samples = cableloop::scene::values::Count::new(2).unwrap();
    small.compensate.delta_t = Some(cableloop::scene::DeltaTs::new(vec![20.0]).unwrap());
    g.bench_function("compensation, 7 via points x 3 methods at 20 N", |b| {
        b.iter(|| {
            run_compensation(&small, ContactModel::Fixed, &|| {})
                .unwrap()
                .rows
                .len()
        })
    });
    g.sample_size(10).measurement_time(Duration::from_secs(60));
    g.bench_function(
        "optimize, the default [optimize] (about 1,200 evaluations)",
        |b| {
            b.iter(|| {
                run_optimize(&raw, &scene, cableloop::model::ContactModel::Fixed, &|| {})
                    .unwrap()
                    .trace
                    .len()
            })
        },
    );
    g.finish();
}

criterion_group!(benches, design);
criterion_main!(benches);
