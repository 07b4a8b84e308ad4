//! The spatial MP's modes: the lifted planar robot's frequencies against the planar model's
//! (a second, independent linearisation: the planar M, K, C are written by hand in
//! `model::dynamics`, the spatial ones from the parts' twists and the spatial Hessian), and
//! the rapier3d simulation's free vibration against the linearised frequencies.
//! Run with `cargo test --release` (the README's test command).

mod common;

use cableloop::model::{ContactModel, Loads};
use cableloop::scene::{AnyScene, SpatialScene};
use cableloop::study::modes::{Release, modes_at, modes_at_spatial, ring_down};
use nalgebra::Vector3;
use rayon::prelude::*;

const CONTACTS: [ContactModel; 2] = [ContactModel::Fixed, ContactModel::Wrap];

fn load(name: &str) -> SpatialScene {
    let dir = env!("CARGO_MANIFEST_DIR");
    match AnyScene::load(format!("{dir}/scenes/{name}")).unwrap() {
        AnyScene::Spatial(s) => *s,
        AnyScene::Planar(_) => panic!("{name} is planar"),
    }
}

/// On `cirp2018_3d` (the paper's robot lifted into the plane z = 0) every one of the planar
/// model's five frequencies appears among the spatial model's eight, within 1e-6 relative, at
/// every via point, δt and contact model; the three left over are the out-of-plane modes,
/// whose shapes have no in-plane component (p_x, p_y, ω_z, φ, ψ below 1e-6 of the largest).
/// The planar mass matrix equals the spatial one's in-plane block (ω_z for θ).
#[test]
fn the_lifted_robot_has_every_planar_frequency() {
    let planar = common::cirp2018();
    let lifted = load("cirp2018_3d.toml");
    let (pm, sm) = (
        planar.mechanism.as_ref().unwrap(),
        lifted.mechanism.as_ref().unwrap(),
    );
    let mut worst: f64 = 0.0;
    let mut cases = 0;
    for contact in CONTACTS {
        for (v2, v3) in planar.path.via_b.iter().zip(&lifted.via_b) {
            assert_eq!((v2.x, v2.y, 0.0), (v3.x, v3.y, v3.z));
            for d in [0.0, 20.0] {
                let a2 = modes_at(&planar.robot, pm, contact, v2, d).unwrap();
                let a3 = modes_at_spatial(&lifted.robot, sm, contact, v3, &Loads::every(d));
                let (Some(m2), Some(m3)) = (&a2.modes, &a3.modes) else {
                    assert!(
                        a2.modes.is_none() && a3.modes.is_none(),
                        "{contact} {v2:?} {d}"
                    );
                    continue;
                };
                cases += 1;
                let (f2, f3) = (m2.frequencies_hz(), m3.frequencies_hz());
                assert_eq!((f2.len(), f3.len()), (5, 8));
                let mut extra: Vec<usize> = (0..8).collect();
                for f in &f2 {
                    let (k, err) = extra
                        .iter()
                        .enumerate()
                        .map(|(k, &i)| (k, (f3[i] / f - 1.0).abs()))
                        .min_by(|a, b| a.1.total_cmp(&b.1))
                        .unwrap();
                    worst = worst.max(err);
                    assert!(
                        err < 1e-6,
                        "{contact} {v2:?} δt = {d}: {f} Hz not in {f3:?}"
                    );
                    extra.remove(k);
                }
                // The out-of-plane modes: p_z, ω_x, ω_y only.
                for &i in &extra {
                    let s = m3.shape_unit(i);
                    for c in [0, 1, 5, 6, 7] {
                        assert!(s[c].abs() < 1e-6, "mode {} at {v2:?}: {s:?}", i + 1);
                    }
                }
                // M: (px, py, θ, φ, ψ) ↔ (px, py, ω_z, φ, ψ) of the spatial coordinates.
                let (mm2, mm3) = (a2.mass.unwrap(), a3.mass.unwrap());
                let map = [0, 1, 5, 6, 7];
                for r in 0..5 {
                    for c in 0..5 {
                        let (x, y) = (mm2[(r, c)], mm3[(map[r], map[c])]);
                        assert!((x - y).abs() < 1e-12, "M[{r},{c}]: {x} vs {y}");
                    }
                }
            }
        }
    }
    assert_eq!(cases, 2 * 7 * 2, "every via point has modes");
    eprintln!("lifted modes: worst planar frequency mismatch {worst:.2e} over {cases} poses");
}

/// The check in space: at every via point of `scene`, δt = 0 and the dynamic δt, and
/// both contact models, rapier3d settles the pose on its own, is released displaced along each
/// linearised mode (1e-5 of its largest component) with every damping off, at a step with
/// ω·dt ≤ 0.15, and its frequency from the zero crossings of the modal coordinate over 10
/// periods equals the eigenvalue's within 0.5 %.
fn free_vibration(name: &str) {
    let scene = load(name);
    let dt_dyn = scene.dynamic.delta_t.get();
    let n = modes_at_spatial(
        &scene.robot,
        scene.mechanism.as_ref().unwrap(),
        ContactModel::Wrap,
        &scene.via_b[0],
        &Loads::every(0.0),
    )
    .coordinates
    .len();
    let cases: Vec<(ContactModel, Vector3<f64>, f64, usize)> = CONTACTS
        .iter()
        .flat_map(|&c| {
            scene.via_b.iter().flat_map(move |&v| {
                [0.0, dt_dyn]
                    .into_iter()
                    .flat_map(move |d| (0..n).map(move |m| (c, v, d, m)))
            })
        })
        .collect();
    let results: Vec<(ContactModel, Vector3<f64>, f64, usize, f64, f64)> = cases
        .par_iter()
        .map(|&(contact, v, d, mode)| {
            let release = Release {
                mode,
                amplitude: 1e-5,
                duration: None,
                damping: false,
                timestep: None,
                every: usize::MAX,
            };
            let load = Loads::every(d);
            let modes = modes_at_spatial(
                &scene.robot,
                scene.mechanism.as_ref().unwrap(),
                contact,
                &v,
                &load,
            );
            let mut r = ring_down(&scene, modes, &v, &load, &release, &|| {}).unwrap();
            let periods = 10.0 / (r.linearised_hz() * r.timestep);
            r.eta.truncate(periods as usize + 1);
            let lin = r.linearised_hz();
            (
                contact,
                v,
                d,
                mode,
                lin,
                r.measured_hz().unwrap_or(f64::NAN),
            )
        })
        .collect();
    let mut worst: f64 = 0.0;
    for (contact, v, d, mode, lin, sim) in &results {
        let err = (sim / lin - 1.0).abs();
        worst = worst.max(err);
        assert!(
            err < 5e-3,
            "{name} {contact} P = {v:?} δt = {d}: mode {} linearised {lin} Hz, simulated {sim} Hz",
            mode + 1
        );
    }
    eprintln!(
        "{name} free vibration: worst |f_sim / f_lin − 1| = {worst:.2e} over {} modes",
        results.len()
    );
}

#[test]
fn grab_with_a_loop_vibrates_at_its_linearised_frequencies() {
    free_vibration("grab33_loop.toml");
}

#[test]
fn the_lifted_robot_vibrates_at_its_linearised_frequencies() {
    free_vibration("cirp2018_3d.toml");
}
