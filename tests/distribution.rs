//! Tension distribution (`solvers::distribution`) against independent computations: the
//! statics' equilibria of the under-constrained robots (where the distribution is unique), the
//! planar and the lifted robot's balances, and random redundancy-1 balances solved along their
//! one-dimensional null space by hand.

mod common;

use cableloop::model::{ContactModel, Loads};
use cableloop::solvers::distribution::{
    Balance, Bounds, NoDistribution, closed_form, minimum_norm,
};
use cableloop::study::spatial::solve_loaded;
use cableloop::study::{Models, solve_query};
use nalgebra::{DMatrix, DVector, Vector2, Vector3};
use proptest::prelude::*;

/// At the physical equilibrium of Approach 1 (θ from its one-dimensional search, tensions from
/// its own two force rows) the whole balance — force, moment about P and the loop's drum
/// row — is consistent with rank 3: the distribution is unique, and it is the statics'
/// tensions. A tenth of a degree off θ the pose no longer holds (no tensions balance it).
#[test]
fn at_a_planar_equilibrium_the_distribution_is_the_statics_tensions() {
    let scene = common::cirp2018();
    let robot = &scene.robot;
    let bounds = Bounds::uniform(robot.cables.len(), 0.0, 1e4);
    let mut checked = 0;
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        for p in &scene.path.via_b {
            for &dt in &scene.study.delta_t.values() {
                let q = solve_query(robot, Models::approach1(contact), p, dt).unwrap();
                let Some(e) = q.loaded.equilibrium() else {
                    continue;
                };
                let balance = Balance::planar(robot, contact, p, e.theta, dt).unwrap();
                for d in [
                    minimum_norm(&balance, &bounds).unwrap(),
                    closed_form(&balance, &bounds).unwrap(),
                ] {
                    assert_eq!(d.redundancy, 0);
                    for (got, want) in d.tensions.iter().zip(&e.tensions) {
                        assert!(
                            (got - want).abs() < 1e-9 * want.abs().max(1.0),
                            "{contact:?} P = {p:?} δt = {dt}: {got} vs {want}"
                        );
                    }
                }
                let off =
                    Balance::planar(robot, contact, p, e.theta + 0.1_f64.to_radians(), dt).unwrap();
                assert!(
                    matches!(
                        minimum_norm(&off, &bounds),
                        Err(NoDistribution::Unbalanced { .. })
                    ),
                    "{contact:?} P = {p:?} δt = {dt}: a tilted MP still balanced"
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 60, "{checked} poses");
}

/// The same on GRAB with its loop and pulleys (the search over SO(3), both contact models, the
/// fleet angles in the drum rows) and on the paper's robot lifted into space, whose spatial
/// balance (7 rows) gives the planar one's (4 rows) tensions at the same equilibrium.
#[test]
fn at_a_spatial_equilibrium_the_distribution_is_the_statics_tensions() {
    let grab = common::spatial_scene("grab33_loop.toml");
    let robot = &grab.robot;
    let bounds = Bounds::uniform(robot.cables.len(), 0.0, 1e4);
    let mut checked = 0;
    for contact in [ContactModel::Fixed, ContactModel::Wrap] {
        for p in &grab.via_b {
            let loads: Vec<Loads> = grab.study.delta_t.loads().to_vec();
            for (answer, load) in solve_loaded(robot, contact, p, &loads).iter().zip(&loads) {
                let Some(e) = answer.physical() else { continue };
                let balance = Balance::spatial(robot, contact, p, &e.rot_bp, load).unwrap();
                let d = minimum_norm(&balance, &bounds).unwrap();
                assert_eq!(d.redundancy, 0);
                for (got, want) in d.tensions.iter().zip(&e.tensions) {
                    assert!(
                        (got - want).abs() < 1e-7 * want.abs().max(1.0),
                        "{contact:?} P = {p:?} δt = {load}: {got} vs {want}"
                    );
                }
                checked += 1;
            }
        }
    }
    assert!(checked >= 30, "{checked} poses");

    let plane = common::cirp2018();
    let lifted = common::spatial_scene("cirp2018_3d.toml");
    let bounds = Bounds::uniform(3, 0.0, 1e4);
    for p in &plane.path.via_b {
        let q = solve_query(&plane.robot, Models::approach1(ContactModel::Wrap), p, 20.0).unwrap();
        let Some(e) = q.loaded.equilibrium() else {
            continue;
        };
        let p3 = Vector3::new(p.x, p.y, 0.0);
        let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), e.theta);
        let b3 = Balance::spatial(
            &lifted.robot,
            ContactModel::Wrap,
            &p3,
            &rot,
            &Loads::every(20.0),
        )
        .unwrap();
        let b2 = Balance::planar(&plane.robot, ContactModel::Wrap, p, e.theta, 20.0).unwrap();
        let (t3, t2) = (
            minimum_norm(&b3, &bounds).unwrap().tensions,
            minimum_norm(&b2, &bounds).unwrap().tensions,
        );
        assert!((&t3 - &t2).amax() < 1e-8, "P = {p:?}: {t3} vs {t2}");
    }
}

/// A random balance with one cable more than its rank, its tensions a random point inside
/// the bounds pushed through it (so some distribution exists).
fn redundant() -> impl Strategy<Value = (Balance, Bounds)> {
    (2usize..=4).prop_flat_map(|rows| {
        let n = rows + 1;
        (
            proptest::collection::vec(-1.0f64..1.0, rows * n),
            proptest::collection::vec(0.0f64..1.0, n),
            proptest::collection::vec(0.5f64..20.0, n),
            proptest::collection::vec(0.0f64..1.0, n),
        )
            .prop_map(move |(a, lo, span, at)| {
                let a = DMatrix::from_row_slice(rows, n, &a);
                let min = DVector::from_vec(lo);
                let max = &min + DVector::from_vec(span);
                let inside =
                    DVector::from_iterator(n, (0..n).map(|i| min[i] + at[i] * (max[i] - min[i])));
                let b = &a * inside;
                (Balance { a, b }, Bounds { min, max })
            })
    })
}

/// t = t_p + λ n along the balance's one-dimensional null space n, t_p the least-norm solution
/// (normal to n): the feasible λ form an interval cut by each cable's bounds, ‖t‖² = ‖t_p‖² +
/// λ² ‖n‖², so the least-norm distribution is λ = 0 clamped into that interval. Pott's closed
/// form starts at λ_m = n·t_m (the nearest to the bounds' middle t_m) and, when a cable is out
/// there, fixes the one furthest out at its bound, which fixes λ.
fn by_hand(balance: &Balance, bounds: &Bounds) -> Option<(DVector<f64>, Option<DVector<f64>>)> {
    let svd = balance.a.clone().svd(true, true);
    let n_cables = balance.a.ncols();
    // The null vector: AᵀA's eigenvector of the zero eigenvalue.
    let full = balance.a.transpose() * &balance.a;
    let eig = full.symmetric_eigen();
    let k = eig.eigenvalues.imin();
    let null = eig.eigenvectors.column(k).into_owned();
    let t_p = svd.solve(&balance.b, 1e-12).unwrap();
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..n_cables {
        let (a, b) = (
            (bounds.min[i] - t_p[i]) / null[i],
            (bounds.max[i] - t_p[i]) / null[i],
        );
        lo = lo.max(a.min(b));
        hi = hi.min(a.max(b));
    }
    if lo > hi {
        return None;
    }
    let least = &t_p + &null * 0.0f64.clamp(lo, hi);
    let mid = (&bounds.min + &bounds.max) * 0.5;
    let lambda_m = null.dot(&(&mid - &t_p));
    let at = |l: f64| &t_p + &null * l;
    let out = |t: &DVector<f64>, i: usize| (bounds.min[i] - t[i]).max(t[i] - bounds.max[i]);
    let start = at(lambda_m);
    let worst = (0..n_cables)
        .filter(|&i| out(&start, i) > 1e-9)
        .max_by(|&i, &j| out(&start, i).total_cmp(&out(&start, j)));
    let pott = match worst {
        None => Some(start),
        Some(i) => {
            let bound = if start[i] < bounds.min[i] {
                bounds.min[i]
            } else {
                bounds.max[i]
            };
            let fixed = at((bound - t_p[i]) / null[i]);
            (0..n_cables)
                .all(|j| out(&fixed, j) <= 1e-9)
                .then_some(fixed)
        }
    };
    Some((least, pott))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn redundancy_one_against_its_null_space((balance, bounds) in redundant()) {
        let svd = balance.a.clone().svd(false, false);
        // Keep well-conditioned balances: the hand solution divides by the null vector's entries.
        prop_assume!(svd.singular_values.min() > 1e-2);
        let Some((least, pott)) = by_hand(&balance, &bounds) else {
            return Err(TestCaseError::fail("a feasible point was pushed through"));
        };
        let d = minimum_norm(&balance, &bounds).unwrap();
        prop_assert_eq!(d.redundancy, 1);
        let scale = least.amax().max(1.0);
        prop_assert!((&d.tensions - &least).amax() < 1e-7 * scale,
            "QP {} vs by hand {}", d.tensions, least);
        prop_assert!(d.margin > -1e-7 * scale);
        match (closed_form(&balance, &bounds), pott) {
            (Ok(c), Some(p)) => prop_assert!((&c.tensions - &p).amax() < 1e-9 * scale,
                "closed form {} vs by hand {}", c.tensions, p),
            (Err(NoDistribution::OutOfBounds { .. }), None) => {}
            (c, p) => return Err(TestCaseError::fail(format!("closed form {c:?} vs by hand {p:?}"))),
        }
    }
}

/// At an equilibrium of the paper's robot the tensions are fixed: a lower bound 1 N above the
/// smallest of them leaves no distribution, a per-pose condition from both methods.
#[test]
fn no_distribution_is_a_condition_not_an_error() {
    let scene = common::cirp2018();
    let robot = &scene.robot;
    let p = Vector2::new(0.0, 1.0);
    let q = solve_query(robot, Models::approach1(ContactModel::Fixed), &p, 0.0).unwrap();
    let e = q.loaded.equilibrium().unwrap();
    let balance = Balance::planar(robot, ContactModel::Fixed, &p, e.theta, 0.0).unwrap();
    // The statics' tensions are fixed there: a lower bound above the smallest refuses them.
    let smallest = e.tensions.iter().copied().fold(f64::INFINITY, f64::min);
    let tight = Bounds::uniform(3, smallest + 1.0, 1e4);
    assert_eq!(
        minimum_norm(&balance, &tight),
        Err(NoDistribution::OutOfBounds {
            method: "minimum 2-norm"
        })
    );
    assert_eq!(
        closed_form(&balance, &tight),
        Err(NoDistribution::OutOfBounds {
            method: "closed form"
        })
    );
}
