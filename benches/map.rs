//! Workspace-map targets (README): 1000 × 1000 grid, Approach 2 only, ≤ 2 s wall on 2 cores;
//! with Approach 1, stability and the loop capacity ≤ 15 s. Criterion times the mapping
//! itself (rayon over the grid rows), without writing files.

use cableloop::scene::Scene;
use cableloop::study::{MapSpec, run_map};
use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Duration;

fn map(c: &mut Criterion) {
    let scene = Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml")).unwrap();
    let mut g = c.benchmark_group("map");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    for (name, grid, approach1) in [
        ("1000x1000 approach2 only, one delta_t", [1000, 1000], false),
        (
            "250x250 approach1 + capacity, one delta_t (x16 for 1000x1000)",
            [250, 250],
            true,
        ),
    ] {
        let spec = MapSpec {
            region: scene.map_region().bounds(),
            grid,
            delta_t: vec![20.0],
            approach1,
            contact: scene.simulation.contact,
            mechanism: None,
        };
        g.bench_function(name, |b| {
            b.iter(|| run_map(&scene.robot, &spec, None, &|| {}).unwrap().len())
        });
    }
    g.finish();
}

criterion_group!(benches, map);
criterion_main!(benches);
