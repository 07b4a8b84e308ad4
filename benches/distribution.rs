//! Tension distribution per pose (README, "Performance"): the minimum 2-norm programme and
//! Pott's closed form on an 8-cable, 6-DoF robot (redundancy 2), and the unique distribution
//! at an equilibrium of the paper's robot; a redundant robot's held pose (CoGiRo with its
//! loop: both distributions, the winch lengths and the held rest under one δt), and the
//! paper's robot held from below (planar, its lift).

use cableloop::model::ContactModel;
use cableloop::scene::Scene;
use cableloop::solvers::distribution::{Balance, Bounds, closed_form, minimum_norm};
use cableloop::study::{Models, solve_query};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, DVector, Vector2, Vector3};
use std::hint::black_box;

/// A 4 × 4 × 3 m frame's eight corners pull a 0.4 m cube's eight corners (each exit to the
/// cube's corner on the same side), a 10 kg MP at P = `p` [m], its centre of mass at P.
fn suspended_cube(p: Vector3<f64>) -> Balance {
    let mut a = DMatrix::zeros(6, 8);
    let mut k = 0;
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                let exit = Vector3::new(2.0 * sx, 2.0 * sy, 1.5 + 1.5 * sz);
                let arm = Vector3::new(0.2 * sx, 0.2 * sy, 0.2 * sz);
                let u = (exit - (p + arm)).normalize();
                let m = arm.cross(&u);
                for r in 0..3 {
                    a[(r, k)] = u[r];
                    a[(r + 3, k)] = m[r];
                }
                k += 1;
            }
        }
    }
    let b = DVector::from_column_slice(&[0.0, 0.0, 10.0 * 9.80665, 0.0, 0.0, 0.0]);
    Balance { a, b }
}

fn per_pose(c: &mut Criterion) {
    let poses: Vec<Balance> = (0..16)
        .map(|k| {
            let s = k as f64 / 16.0;
            suspended_cube(Vector3::new(0.8 * s - 0.4, 0.5 - 0.6 * s, 1.0 + 0.8 * s))
        })
        .collect();
    let bounds = Bounds::uniform(8, 10.0, 500.0);
    let mut k = 0;
    c.bench_function("distribution_minimum_norm_8_cables_per_pose", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            black_box(minimum_norm(&poses[k], &bounds).unwrap())
        })
    });
    c.bench_function("distribution_closed_form_8_cables_per_pose", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            black_box(closed_form(&poses[k], &bounds).ok())
        })
    });
    let scene = Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml")).unwrap();
    let p = Vector2::new(0.0, 1.0);
    let q = solve_query(
        &scene.robot,
        Models::approach1(ContactModel::Fixed),
        &p,
        20.0,
    )
    .unwrap();
    let theta = q.loaded.equilibrium().unwrap().theta;
    let at_rest = Balance::planar(&scene.robot, ContactModel::Fixed, &p, theta, 20.0).unwrap();
    let bounds = Bounds::uniform(3, 0.0, 1e4);
    c.bench_function("distribution_at_a_planar_equilibrium", |b| {
        b.iter(|| black_box(minimum_norm(&at_rest, &bounds).unwrap()))
    });
}

fn held_pose(c: &mut Criterion) {
    use cableloop::model::Loads;
    use cableloop::scene::AnyScene;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cogiro_loop.toml");
    let AnyScene::Spatial(scene) = AnyScene::load(path).unwrap() else {
        panic!("cogiro_loop is spatial");
    };
    let tensions = scene.tensions.unwrap();
    let p = Vector3::new(0.0, 0.0, 2.0);
    let loads = [Loads::every(200.0)];
    c.bench_function("held_pose_cogiro_loop_one_delta_t_wrap", |b| {
        b.iter(|| {
            black_box(cableloop::study::held::solve_held(
                &scene.robot,
                &tensions,
                ContactModel::Wrap,
                &p,
                &nalgebra::Rotation3::identity(),
                &loads,
            ))
        })
    });
}

/// The map layer of a held robot, one cell under one δt (the MP level): the least-norm and
/// closed-form distributions, the winches and the held rest (as `held_pose`), the largest
/// margin and the loop's capacity range (three linear programmes).
fn held_map_cell(c: &mut Criterion) {
    use cableloop::model::Loads;
    use cableloop::scene::AnyScene;
    use cableloop::study::spatial::SpatialMapSpec;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cogiro_loop.toml");
    let AnyScene::Spatial(scene) = AnyScene::load(path).unwrap() else {
        panic!("cogiro_loop is spatial");
    };
    let tensions = scene.tensions.unwrap();
    let spec = SpatialMapSpec {
        region: [1.0, 1.0, -1.0, -1.0, 2.0, 2.0],
        grid: [1, 1, 1],
        delta_t: vec![Loads::every(200.0)],
        contact: ContactModel::Wrap,
    };
    c.bench_function("held_map_cell_cogiro_loop_wrap", |b| {
        b.iter(|| {
            black_box(cableloop::study::held::run_held_map(
                &scene.robot,
                &tensions,
                &spec,
                &|| (),
            ))
        })
    });
}

/// A planar held pose (the paper's robot held from below, its lift: both distributions, the
/// winch lengths and the held rest under one δt over x, y, θ, φ).
fn held_pose_planar(c: &mut Criterion) {
    use cableloop::model::Loads;
    use cableloop::scene::SpatialScene;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018_held.toml");
    let scene = SpatialScene::lift(&Scene::load(path).unwrap());
    let tensions = scene.tensions.unwrap();
    let p = Vector3::new(-1.0, 0.0, 0.0);
    let loads = [Loads::every(20.0)];
    c.bench_function("held_pose_cirp2018_held_one_delta_t_wrap", |b| {
        b.iter(|| {
            black_box(cableloop::study::held::solve_held(
                &scene.robot,
                &tensions,
                ContactModel::Wrap,
                &p,
                &nalgebra::Rotation3::identity(),
                &loads,
            ))
        })
    });
}

criterion_group!(
    benches,
    per_pose,
    held_pose,
    held_map_cell,
    held_pose_planar
);
criterion_main!(benches);
