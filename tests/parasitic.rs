//! Sec. 5–7: natural and parasitic inclinations along the path.

mod common;

use cableloop::study::run_path_study;

/// Fig. 6's claim: θ_p grows with δt at every via point, for both approaches. On Table 1 the
/// loop is on the left (B1, B2 left of P), so a positive δt turns the drum counter-clockwise
/// and its reaction tilts the MP counter-clockwise: θ_p > 0 and increasing.
#[test]
fn parasitic_inclination_grows_with_delta_t_at_every_via_point() {
    let scene = common::cirp2018();
    let study = run_path_study(&scene, cableloop::study::Models::PAPER).unwrap();
    for v in &study.via {
        let mut prev = (0.0, 0.0);
        for a in &v.loaded {
            if a.delta_t == 0.0 {
                continue;
            }
            let (p1, p2) = cableloop::study::parasitic(&v.natural, a);
            let p2 = p2.unwrap();
            assert!(
                p2 > prev.1,
                "{} δt={}: θp2 {p2} after {}",
                v.name,
                a.delta_t,
                prev.1
            );
            prev.1 = p2;
            // Approach 1 has no answer where a cable goes slack (V7 at 40 N).
            if let Some(p1) = p1 {
                assert!(
                    p1 > prev.0,
                    "{} δt={}: θp1 {p1} after {}",
                    v.name,
                    a.delta_t,
                    prev.0
                );
                prev.0 = p1;
            }
        }
    }
}

/// θ_n1 and θ_n2 agree along the path (the paper's Fig. 4 calls them similar). The bound
/// 0.01° is ours; the measured maximum is in the README.
#[test]
fn natural_inclinations_of_both_approaches_agree_along_the_path() {
    let scene = common::cirp2018();
    let study = run_path_study(&scene, cableloop::study::Models::PAPER).unwrap();
    let mut worst: f64 = 0.0;
    for a in &study.natural.answers {
        let d = cableloop::model::angle_diff(a.theta1().unwrap(), a.theta2().unwrap());
        worst = worst.max(d.abs());
    }
    eprintln!("max |θn1 − θn2| = {:.6}°", worst.to_degrees());
    assert!(worst.to_degrees() < 0.01);
}

/// V7 = (1, 0) at δt = 40 N: the physical branch would need t1 < 0 (t1 = t2 − δt and t2 is
/// below 40 N there), so Approach 1 reports C1 slack instead of an angle.
#[test]
fn slack_pose_is_reported_not_answered() {
    let scene = common::cirp2018();
    let q = cableloop::study::solve_query(
        &scene.robot,
        cableloop::study::Models::PAPER,
        &nalgebra::Vector2::new(1.0, 0.0),
        40.0,
    )
    .unwrap();
    assert!(q.loaded.theta1().is_none());
    assert_eq!(q.loaded.slack, vec!["C1".to_string()]);
    // The branch continues on the other side of the limit: 20 N is taut.
    let q = cableloop::study::solve_query(
        &scene.robot,
        cableloop::study::Models::PAPER,
        &nalgebra::Vector2::new(1.0, 0.0),
        20.0,
    )
    .unwrap();
    assert!(q.loaded.theta1().is_some() && q.loaded.slack.is_empty());
}

/// The branch followed along the path is continuous: no jump between samples larger than the
/// path's own angular change warrants (0.5° per 1/300 of the path on Table 1).
#[test]
fn branches_are_followed_continuously() {
    let scene = common::cirp2018();
    let study = run_path_study(&scene, cableloop::study::Models::PAPER).unwrap();
    for track in std::iter::once(&study.natural).chain(&study.loaded) {
        let thetas: Vec<f64> = track.answers.iter().filter_map(|a| a.theta1()).collect();
        for w in thetas.windows(2) {
            assert!(
                (w[1] - w[0]).abs().to_degrees() < 0.5,
                "δt={}: jump {w:?}",
                track.delta_t
            );
        }
    }
}
