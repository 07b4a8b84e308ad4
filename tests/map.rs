//! Workspace maps: a grid cell is the pose solved on its own.

mod common;

use cableloop::solvers::capacity::loop_capacity;
use cableloop::study::{MapSpec, run_map, solve_query};
use nalgebra::Vector2;

/// A 3 × 3 grid over [−1, 1] × [0, 1] holds V1, V4 and V7 (and six other points); each cell
/// carries what `solve` and the capacity give at that point on its own, for δt = 0, 20, 40.
#[test]
fn map_cells_equal_the_pose_solved_alone() {
    let scene = common::cirp2018();
    let spec = MapSpec {
        region: [-1.0, 1.0, 0.0, 1.0],
        grid: [3, 3],
        delta_t: vec![0.0, 20.0, 40.0],
        approach1: true,
        contact: cableloop::model::ContactModel::Fixed,
        mechanism: None,
    };
    let cells = run_map(&scene.robot, &spec, None, &|| {}).unwrap();
    assert_eq!(cells.len(), 3 * 3 * 3);
    for (k, c) in cells.iter().enumerate() {
        let (ij, d) = (k / 3, k % 3);
        let p = spec.point(ij % 3, ij / 3);
        assert_eq!(c.p_b, p);
        assert_eq!(c.delta_t, spec.delta_t[d]);
        let q = solve_query(&scene.robot, cableloop::study::Models::PAPER, &p, c.delta_t).unwrap();
        assert_eq!(c.thetan1, q.natural.theta1());
        assert_eq!(c.thetam1, q.loaded.theta1());
        assert_eq!(c.thetam2, q.loaded.theta2());
        assert_eq!(c.taut, q.loaded.equilibrium().is_some());
        assert_eq!(c.equilibria, q.loaded.equilibria.len());
        let cap = loop_capacity(
            &scene.robot,
            cableloop::model::ContactModel::Fixed,
            &p,
            q.natural.theta1().unwrap(),
        );
        assert_eq!(c.capacity, Some(cap.delta_t));
        // Taut exactly below the capacity.
        assert_eq!(c.taut, c.delta_t < cap.delta_t, "{c:?}");
    }
    // V7 = (1, 0) at δt = 40 N: slack, as along the path.
    let v7 = cells
        .iter()
        .find(|c| c.p_b == Vector2::new(1.0, 0.0) && c.delta_t == 40.0)
        .unwrap();
    assert!(!v7.taut && v7.thetap1().is_none());
}

/// The map chooses its branches on a path of its own (Approach 2's angles alone, no pose
/// report): on a 13 × 9 grid over the workspace and beyond it (slack and unreachable cells
/// included), under both contact models and five δt, every cell's angles, flags and counts
/// equal those of the pose solved alone by `solve` (`PoseAnswer::select`).
#[test]
fn map_branches_equal_the_pose_reports_under_both_contact_models() {
    let scene = common::cirp2018();
    let deltas = vec![0.0, 5.0, 20.0, 40.0, 80.0];
    for contact in [
        cableloop::model::ContactModel::Fixed,
        cableloop::model::ContactModel::Wrap,
    ] {
        let spec = MapSpec {
            region: [-1.4, 1.4, -0.3, 1.5],
            grid: [13, 9],
            delta_t: deltas.clone(),
            approach1: true,
            contact,
            mechanism: None,
        };
        let cells = run_map(&scene.robot, &spec, None, &|| {}).unwrap();
        assert_eq!(cells.len(), 13 * 9 * deltas.len());
        let models = cableloop::study::Models::with_approach2(contact);
        let (mut taut, mut slack) = (0, 0);
        for c in &cells {
            let q = solve_query(&scene.robot, models, &c.p_b, c.delta_t).unwrap();
            let what = format!("{contact:?} at {:?}, δt = {}", c.p_b, c.delta_t);
            assert_eq!(c.thetan1, q.natural.theta1(), "{what}");
            assert_eq!(c.thetan2, q.natural.theta2(), "{what}");
            assert_eq!(c.thetam1, q.loaded.theta1(), "{what}");
            assert_eq!(c.thetam2, q.loaded.theta2(), "{what}");
            assert_eq!(c.taut, q.loaded.equilibrium().is_some(), "{what}");
            assert_eq!(c.equilibria, q.loaded.equilibria.len(), "{what}");
            if c.taut {
                taut += 1;
            } else {
                slack += 1;
            }
        }
        // Both kinds of cell are there, so the slack branch choice is exercised too (measured:
        // 509 taut and 76 not, under either model).
        assert!(
            taut > 100 && slack > 50,
            "{contact:?}: {taut} taut, {slack} not"
        );
    }
}

/// The Approach 2-only map gives Approach 2's θ and nothing of Approach 1.
#[test]
fn approach2_only_map() {
    let scene = common::cirp2018();
    let spec = MapSpec {
        region: [-1.0, 1.0, 0.0, 1.0],
        grid: [3, 3],
        delta_t: vec![20.0],
        approach1: false,
        contact: cableloop::model::ContactModel::Fixed,
        mechanism: None,
    };
    let cells = run_map(&scene.robot, &spec, None, &|| {}).unwrap();
    for c in &cells {
        let q = solve_query(&scene.robot, cableloop::study::Models::PAPER, &c.p_b, 20.0).unwrap();
        let (a, b) = (
            c.thetap2().unwrap(),
            cableloop::study::parasitic(&q.natural, &q.loaded)
                .1
                .unwrap(),
        );
        assert!((a - b).abs() < 1e-9, "{c:?}");
        assert!(c.thetam1.is_none() && c.capacity.is_none());
    }
}

/// With the scene's shapes, a cell's interference is the checker's answer at that cell's θm1;
/// across y = 2.5 … 2.75 (the strands turning level with their exits at y = 2.75, where they
/// overlap) the column goes from free to `C1×C2`.
#[test]
fn map_cells_carry_the_interference() {
    let scene = common::cirp2018();
    let checker = scene.interference_checker().unwrap();
    let spec = MapSpec {
        region: [-0.5, 0.5, 2.0, 2.74],
        grid: [3, 5],
        delta_t: vec![20.0],
        approach1: true,
        contact: cableloop::model::ContactModel::Fixed,
        mechanism: None,
    };
    let cells = run_map(&scene.robot, &spec, Some(&checker), &|| {}).unwrap();
    let mut seen = (false, false);
    for c in &cells {
        let Some(th) = c.thetam1 else { continue };
        let list = checker.check(&c.p_b, th, 0.0, 0.0);
        assert_eq!(c.interference.as_ref(), Some(&list));
        if list.is_empty() {
            seen.0 = true;
        } else {
            assert_eq!(list, ["C1×C2"]);
            seen.1 = true;
        }
    }
    assert_eq!(
        seen,
        (true, true),
        "both free and interfering cells in the band"
    );
}

/// With the scene's mechanism, a cell's lowest natural frequency is that of the modes at that
/// cell's pose solved on their own.
#[test]
fn map_cells_carry_the_lowest_frequency() {
    let scene = common::cirp2018();
    let mech = scene.mechanism.unwrap();
    let spec = MapSpec {
        region: [-1.0, 1.0, 0.0, 1.0],
        grid: [3, 2],
        delta_t: vec![20.0],
        approach1: true,
        contact: cableloop::model::ContactModel::Wrap,
        mechanism: Some(mech),
    };
    let cells = run_map(&scene.robot, &spec, None, &|| {}).unwrap();
    for c in &cells {
        let a = cableloop::study::modes::modes_at(&scene.robot, &mech, spec.contact, &c.p_b, 20.0)
            .unwrap();
        let expected = a.modes.map(|m| m.frequencies_hz()[0]);
        assert_eq!(c.lowest_frequency, expected, "{c:?}");
        assert!(
            expected.is_some_and(|f| (0.5..2.0).contains(&f)),
            "{expected:?}"
        );
    }
}
