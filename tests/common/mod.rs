//! Helpers shared by the integration tests.
#![allow(dead_code)]

use cableloop::scene::Scene;

/// The paper's Table 1 robot and path.
pub fn cirp2018() -> Scene {
    Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml")).unwrap()
}

/// A robot that differs from Table 1 in every number: the loop on the right, the plain cable
/// on the left, exit points at different heights, another mass, CoM and drum, gravity tilted.
pub const OTHER_ROBOT: &str = r#"
name = "other"
[platform]
mass = 7.5
com = [0.04, -0.21]
gravity = [0.3, -9.7]

[[cables]]
name = "left"
exit = [-1.6, 2.4]
anchor = [-0.18, 0.12]

[[cables]]
name = "s1"
exit = [1.72, 2.75]
anchor = [0.105, 0.16]
stiffness = 3e4

[[cables]]
name = "s2"
exit = [1.81, 2.75]
anchor = [0.185, 0.16]
stiffness = 4e4

[[loops]]
strands = ["s1", "s2"]
drum_centre = [0.145, 0.16]
drum_radius = 0.04

[path]
via = [[-0.5, 0.3], [0.2, 0.9], [0.7, 0.4]]
samples = 41

[study]
delta_t = [0.0, 3.0, 12.0]
"#;

pub fn other() -> Scene {
    Scene::from_toml(OTHER_ROBOT, "other.toml").unwrap()
}

/// Checks that `v` is stationary at `q` (central differences with step 1e-6: every
/// |∂V/∂q_a| < 1e-4) and that `h` is its Hessian there (central second differences with step
/// 1e-4, to 1e-4 of the entry's size, or 0.1 for entries below 1e3).
pub fn assert_stationary_with_hessian(
    v: impl Fn(&nalgebra::DVector<f64>) -> f64,
    q: &nalgebra::DVector<f64>,
    h: &nalgebra::DMatrix<f64>,
    what: &str,
) {
    let n = q.len();
    let hstep = 1e-6;
    for a in 0..n {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[a] += hstep;
        qm[a] -= hstep;
        let g = (v(&qp) - v(&qm)) / (2.0 * hstep);
        assert!(g.abs() < 1e-4, "{what}: ∂V/∂q{a} = {g}");
    }
    let step = 1e-4;
    for a in 0..n {
        for b in 0..n {
            let f = |da: f64, db: f64| {
                let mut x = q.clone();
                x[a] += da;
                x[b] += db;
                v(&x)
            };
            let fd = (f(step, step) - f(step, -step) - f(-step, step) + f(-step, -step))
                / (4.0 * step * step);
            let scale = h[(a, b)].abs().max(1.0);
            assert!(
                (fd - h[(a, b)]).abs() < 1e-4 * scale.max(1e3),
                "{what}: H[{a},{b}] = {} vs FD {fd}",
                h[(a, b)]
            );
        }
    }
}

/// Checks that Approach 1's equilibrium `e` at `p_b` under δt = `d` is a stationary point of
/// the potential of `contact` (springs whose unstretched lengths put `e`'s tensions in them
/// there, pulleys' arcs included) and that the library's Hessian is its second differences
/// ([`assert_stationary_with_hessian`]); returns that Hessian.
pub fn assert_equilibrium_of_the_potential(
    robot: &cableloop::model::Robot,
    contact: cableloop::model::ContactModel,
    p_b: &nalgebra::Vector2<f64>,
    d: f64,
    e: &cableloop::solvers::approach1::Equilibrium,
    what: &str,
) -> nalgebra::DMatrix<f64> {
    use cableloop::model::stability;
    let mut q = nalgebra::DVector::zeros(stability::dof(robot));
    q[0] = p_b.x;
    q[1] = p_b.y;
    q[2] = e.theta;
    // Unstretched lengths that put the tensions of e in the springs at q.
    let rest: Vec<f64> = robot
        .cables
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let l = robot
                .anchor(contact, i)
                .effective_length(&c.a_b, c.pulley.as_ref(), p_b, e.theta, 0.0)
                .unwrap();
            l - e.tensions[i] / c.stiffness
        })
        .collect();
    let m_fr: Vec<f64> = robot.loops.iter().map(|l| -l.radius * d).collect();
    let v =
        |q: &nalgebra::DVector<f64>| stability::potential(robot, contact, q, &rest, &m_fr).unwrap();
    let h = stability::hessian(robot, contact, p_b, e.theta, &e.tensions).unwrap();
    assert_stationary_with_hessian(v, &q, &h, &format!("{what}: θ = {}", e.theta));
    h
}

/// Scans `g` on `n` points over (−π, π] (cell midpoints) and returns the middle of the first
/// sign change that no θ of `found` lies within 1e-3 rad of; `None` when every root was found.
/// Where `g` is undefined (`None`) the scan restarts.
pub fn missed_root(found: &[f64], g: impl Fn(f64) -> Option<f64>, n: usize) -> Option<f64> {
    use std::f64::consts::PI;
    let mut prev: Option<(f64, f64)> = None;
    for k in 0..=n {
        let theta = -PI + 2.0 * PI * (k as f64 + 0.5) / n as f64;
        let Some(value) = g(theta) else {
            prev = None;
            continue;
        };
        if let Some((t0, g0)) = prev
            && g0 * value < 0.0
        {
            let mid = 0.5 * (t0 + theta);
            if !found
                .iter()
                .any(|t| cableloop::model::angle_diff(*t, mid).abs() < 1e-3)
            {
                return Some(mid);
            }
        }
        prev = Some((theta, value));
    }
    None
}

/// Sets a scene's `[compensate]` section: `samples` path samples, the loads `delta_t` [N],
/// the desired end-effector orientation from `ee_deg[0]` to `ee_deg[1]` [deg].
pub fn set_compensate(
    c: &mut cableloop::scene::Compensate,
    samples: usize,
    delta_t: &[f64],
    ee_deg: [f64; 2],
) {
    use cableloop::scene::values::{Count, DeltaTs, Finite};
    c.samples = Count::new(samples).unwrap();
    c.delta_t = Some(DeltaTs::new(delta_t.to_vec()).unwrap());
    c.ee_orientation = ee_deg.map(|v| Finite::new(v).unwrap());
}

/// The `[dynamic]` run of a planar scene on rapier2d and of a spatial one on rapier3d under
/// `contact` (the spatial one under its own `dynamic.delta_t` on every loop).
pub fn both_dynamic_runs(
    plane: &Scene,
    space: &cableloop::scene::SpatialScene,
    contact: cableloop::model::ContactModel,
) -> (
    Vec<cableloop::sim::DynamicRow>,
    Vec<cableloop::sim::DynamicRow<cableloop::sim3d::Config3, nalgebra::Vector3<f64>>>,
) {
    use cableloop::model::Loads;
    use cableloop::study::Simulated;
    let (rows2, _) = cableloop::sim::run_dynamic(
        plane.dynamic_settler(contact).unwrap(),
        &plane.dynamic,
        &plane.path.via_b,
        &Loads::every(plane.dynamic.delta_t.get()),
        &|| {},
    )
    .unwrap();
    let (rows3, _) = cableloop::sim::run_dynamic(
        space.dynamic_settler(contact).unwrap(),
        &space.dynamic,
        &space.via_b,
        &Loads::every(space.dynamic.delta_t.get()),
        &|| {},
    )
    .unwrap();
    (rows2, rows3)
}

/// The spatial scene `scenes/<name>`.
pub fn spatial_scene(name: &str) -> cableloop::scene::SpatialScene {
    use cableloop::scene::AnyScene;
    let dir = env!("CARGO_MANIFEST_DIR");
    match AnyScene::load(format!("{dir}/scenes/{name}")).unwrap() {
        AnyScene::Spatial(s) => *s,
        AnyScene::Planar(_) => panic!("{name} is planar"),
    }
}
