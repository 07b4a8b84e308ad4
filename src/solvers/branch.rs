//! Choosing the physical branch (Sec. 5) and following it continuously.
//!
//! The robot has several equilibria at most poses. The physical one is taut and stable; where
//! more than one is, we take the one nearest to a reference θ: the previous path sample's (so a
//! branch is followed continuously along a path), or θ_n at the same pose when stepping from
//! δt = 0 to δt ≠ 0. Approach 2 does not know tensions or stability: its root on "the same
//! branch" is the one nearest to Approach 1's physical θ.

use super::approach1::Equilibrium;
use crate::model::angle_diff;

fn by_distance(reference: f64) -> impl Fn(&&Equilibrium, &&Equilibrium) -> std::cmp::Ordering {
    move |a, b| {
        angle_diff(a.theta, reference)
            .abs()
            .total_cmp(&angle_diff(b.theta, reference).abs())
    }
}

/// Index of the angle of `thetas` nearest to `reference` [rad] (the first of equals): how
/// Approach 2's root on a branch is picked.
pub fn nearest_angle(thetas: impl IntoIterator<Item = f64>, reference: f64) -> Option<usize> {
    let dist = |t: f64| angle_diff(t, reference).abs();
    thetas
        .into_iter()
        .enumerate()
        .min_by(|(_, a), (_, b)| dist(*a).total_cmp(&dist(*b)))
        .map(|(k, _)| k)
}

/// The θ [rad] that Approach 2's root on the branch is chosen nearest to: Approach 1's
/// physical θ (`chosen`), else `reference2` (Approach 2's own θ at the reference pose), else
/// `reference1`.
pub fn approach2_target(
    chosen: Option<&Equilibrium>,
    reference1: f64,
    reference2: Option<f64>,
) -> f64 {
    chosen.map(|e| e.theta).or(reference2).unwrap_or(reference1)
}

/// The taut, stable equilibrium nearest to `reference` [rad].
pub fn physical(equilibria: &[Equilibrium], reference: f64) -> Option<&Equilibrium> {
    equilibria
        .iter()
        .filter(|e| e.physical())
        .min_by(by_distance(reference))
}

/// Where no equilibrium is physical: the stable one nearest to `reference` (or, if none is
/// stable, the nearest of all). Its negative tensions name the cables that went slack.
pub fn would_be(equilibria: &[Equilibrium], reference: f64) -> Option<&Equilibrium> {
    equilibria
        .iter()
        .filter(|e| e.stable)
        .min_by(by_distance(reference))
        .or_else(|| equilibria.iter().min_by(by_distance(reference)))
}
