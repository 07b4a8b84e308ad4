//! Speed targets of the analytic core (README, "Performance"):
//! Approach 2 ≤ 2 µs per pose, Approach 1 (all equilibria, with stability) ≤ 50 µs per pose,
//! the drum model within 2× Approach 1, the modes of one pose ≤ 100 µs, `cableloop solve` over 10,000 poses (both statics
//! models) ≤ 1 s wall, the default `cableloop run` ≤ 1 s.

use cableloop::model::ContactModel;
use cableloop::scene::Scene;
use cableloop::solvers::{approach1, approach2};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use std::hint::black_box;
use std::process::Command;
use std::time::Duration;

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml");

/// Poses spread over the path's region, cycled through so no single pose is measured.
fn poses() -> Vec<Vector2<f64>> {
    let scene = Scene::load(SCENE).unwrap();
    scene.path.sample().iter().map(|s| s.p_b).collect()
}

fn per_pose(c: &mut Criterion) {
    let scene = Scene::load(SCENE).unwrap();
    let poses = poses();
    let mut k = 0;
    c.bench_function("approach2_all_roots_per_pose", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            black_box(approach2::solve(&scene.robot, &poses[k], black_box(20.0)).unwrap())
        })
    });
    c.bench_function("approach1_all_equilibria_with_stability_per_pose", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            black_box(approach1::solve(&scene.robot, &poses[k], black_box(20.0)).unwrap())
        })
    });
    let mech = scene.mechanism.unwrap();
    c.bench_function("modes_per_pose", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            black_box(
                cableloop::study::modes::modes_at(
                    &scene.robot,
                    &mech,
                    ContactModel::Fixed,
                    &poses[k],
                    black_box(20.0),
                )
                .unwrap(),
            )
        })
    });
    c.bench_function("drum_model_all_equilibria_with_stability_per_pose", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            black_box(
                approach1::solve_with(&scene.robot, ContactModel::Wrap, &poses[k], black_box(20.0))
                    .unwrap(),
            )
        })
    });
}

fn cli(c: &mut Criterion) {
    let exe = env!("CARGO_BIN_EXE_cableloop");
    let dir = tempfile::tempdir().unwrap();
    // 10,000 poses on a 100 × 100 grid over x ∈ [−1, 1], y ∈ [0, 1.2].
    let mut text = String::from("x,y\n");
    for i in 0..100 {
        for j in 0..100 {
            text.push_str(&format!(
                "{},{}\n",
                -1.0 + 0.02 * i as f64,
                1.2 * j as f64 / 99.0
            ));
        }
    }
    let pts = dir.path().join("poses.csv");
    std::fs::write(&pts, text).unwrap();
    let mut g = c.benchmark_group("cli");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    // stdout to a file, as a user would (`> poses.jsonl`): read through a pipe by this process
    // instead, the 111 MB of JSON cost the bench a core of its own.
    let jsonl = dir.path().join("poses.jsonl");
    g.bench_function("solve_10000_poses_study_delta_t", |b| {
        b.iter(|| {
            let file = std::fs::File::create(&jsonl).unwrap();
            let status = Command::new(exe)
                .args(["solve", SCENE, "--points", pts.to_str().unwrap()])
                .stdout(file)
                .status()
                .unwrap();
            assert!(status.code().is_some_and(|c| c == 0 || c == 3));
            black_box(std::fs::metadata(&jsonl).unwrap().len())
        })
    });
    g.bench_function("run_default_scene_analytic", |b| {
        b.iter(|| {
            let out = Command::new(exe)
                .args([
                    "run",
                    SCENE,
                    "--no-sim",
                    "--out",
                    dir.path().join("run").to_str().unwrap(),
                ])
                .output()
                .unwrap();
            assert_eq!(out.status.code(), Some(0));
        })
    });
    g.finish();
}

/// The spatial statics: every equilibrium over SO(3) with stability at one pose of GRAB
/// (`scenes/grab33.toml`) and of the planar robot seen in 3-D under the drum model.
fn spatial_per_pose(c: &mut Criterion) {
    use cableloop::scene::AnyScene;
    use cableloop::solvers::spatial;
    use nalgebra::Vector3;
    let load =
        |name: &str| match AnyScene::load(format!("{}/scenes/{name}", env!("CARGO_MANIFEST_DIR")))
            .unwrap()
        {
            AnyScene::Spatial(s) => *s,
            AnyScene::Planar(_) => panic!("{name} is planar"),
        };
    let grab = load("grab33.toml");
    let flat = load("cirp2018_3d.toml");
    let p = Vector3::new(-0.25, 1.18, -0.6);
    c.bench_function(
        "spatial_all_equilibria_with_stability_per_pose_grab33",
        |b| b.iter(|| spatial::solve(&grab.robot, ContactModel::Fixed, &p, 0.0)),
    );
    let v4 = Vector3::new(0.0, 1.0, 0.0);
    c.bench_function(
        "spatial_all_equilibria_with_stability_per_pose_cirp2018_3d_wrap",
        |b| b.iter(|| spatial::solve(&flat.robot, ContactModel::Wrap, &v4, 20.0)),
    );
}

criterion_group!(benches, per_pose, cli, spatial_per_pose);
criterion_main!(benches);
