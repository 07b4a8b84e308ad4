//! What the Rerun recording and the figures add to `cableloop run`: each timed alone on the
//! default scene's study (analytic and simulated, computed once beforehand).

use cableloop::scene::{ContactModel, Scene};
use cableloop::study::{Models, run_path_study, run_sim_study};
use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Duration;

fn outputs(c: &mut Criterion) {
    let scene = Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml")).unwrap();
    let study = run_path_study(&scene, Models::PAPER).unwrap();
    let drum = run_path_study(&scene, Models::approach1(ContactModel::Wrap)).unwrap();
    let sim = run_sim_study(&scene, &study.samples, ContactModel::Fixed, &|| {}).unwrap();
    eprintln!("(the simulated study itself took {:.2} s wall)", sim.wall_s);
    let dir = tempfile::tempdir().unwrap();
    let mut g = c.benchmark_group("outputs");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("recording.rrd", |b| {
        b.iter(|| {
            cableloop::record::write_run_recording(
                &cableloop::record::Target::file(dir.path().join("recording.rrd")),
                &scene,
                &study,
                &drum,
                Some(&sim),
            )
            .unwrap()
        })
    });
    g.bench_function("four figures", |b| {
        b.iter(|| {
            cableloop::report::write_figures(dir.path(), &scene, &study, &drum, Some(&sim)).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, outputs);
criterion_main!(benches);
