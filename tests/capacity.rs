//! The loop capacity against Approach 1 solved on either side of it.

mod common;

use cableloop::solvers::capacity::{CapacityLimit, loop_capacity};
use cableloop::study::solve_query;

/// At every via point of Table 1 the capacity is a δt where Approach 1 is still taut just
/// below (0.5 % less) and finds no taut equilibrium on the branch just above (0.5 % more), and
/// the cable that goes slack is the one Approach 1 names. At V7 it is below 40 N (Approach 1 is
/// slack there at 40 N, the paper's Fig. 6 stops short of V7) and above 20 N (taut).
#[test]
fn capacity_is_where_approach1_goes_slack() {
    let scene = common::cirp2018();
    let robot = &scene.robot;
    for (k, v) in scene.path.via_b.iter().enumerate() {
        let theta_n = solve_query(robot, cableloop::study::Models::PAPER, v, 0.0)
            .unwrap()
            .natural
            .theta1()
            .unwrap();
        let cap = loop_capacity(robot, cableloop::model::ContactModel::Fixed, v, theta_n);
        let name = format!("V{}", k + 1);
        let CapacityLimit::Slack(cable) = &cap.limit else {
            panic!("{name}: {cap:?}");
        };
        let below = solve_query(
            robot,
            cableloop::study::Models::PAPER,
            v,
            cap.delta_t * 0.995,
        )
        .unwrap();
        let above = solve_query(
            robot,
            cableloop::study::Models::PAPER,
            v,
            cap.delta_t * 1.005,
        )
        .unwrap();
        let e = below
            .loaded
            .equilibrium()
            .unwrap_or_else(|| panic!("{name}: slack below {cap:?}"));
        assert!(
            (e.theta - cap.theta).abs() < 0.01,
            "{name}: θ {} vs {}",
            e.theta,
            cap.theta
        );
        assert!(
            above.loaded.equilibrium().is_none(),
            "{name}: taut above {cap:?}"
        );
        assert_eq!(above.loaded.slack, vec![cable.clone()], "{name}");
        if k == 6 {
            assert!(cap.delta_t > 20.0 && cap.delta_t < 40.0, "V7: {cap:?}");
        }
        if k == 3 {
            // Hand estimate at V4: t1 = t2 = mg/(2√2) = 41.62 N at δt = 0, and a δt takes about
            // δt/2 from t1 (the loop's mean tension barely moves), so C1 goes slack near
            // 2 × 41.62 = 83.2 N.
            assert!((cap.delta_t / 83.24 - 1.0).abs() < 0.01, "V4: {cap:?}");
        }
        println!("{name}: capacity {:.3} N ({cable})", cap.delta_t);
    }
}
