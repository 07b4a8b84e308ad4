//! Loop capacity: the largest δt the loop can carry at a position of P before a cable goes
//! slack (or the branch folds).
//!
//! At a fixed P the MP's own balance — force and moment, the first three rows of Eq. (11) —
//! does not contain δt: the load moment m_fr acts between end-effector and drum (Eq. 9). For a
//! robot of three cables these three rows give the tensions t(θ) at every θ directly (a 3 × 3
//! solve), and the drum's row then says which δt that θ belongs to: δt(θ) = t_second − t_first.
//! The physical branch is this curve from θ_n (where δt = 0) in the direction where δt grows;
//! the capacity is δt where the first tension reaches 0 along it, or the curve's maximum if it
//! turns back first (a fold: beyond it the branch has no equilibrium). The same holds for
//! either contact model of the strands: under `wrap` the moment row carries the drum model's
//! lines of action (see [`crate::model::anchor`]).

use super::ArchitectureError;
use crate::model::{ContactModel, Robot, external_wrench, wrench_matrix};
use nalgebra::{Matrix3, Vector2, Vector3};

/// What ends the branch.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CapacityLimit {
    /// The named cable goes slack.
    Slack(String),
    /// δt(θ) reaches a maximum: the branch folds.
    Fold,
    /// The balance became singular (three cable lines through one point) or the branch turned
    /// the MP by more than 90° without ending.
    Unbounded,
}

/// The loop capacity at one position of P.
#[derive(Debug, Clone, PartialEq)]
pub struct Capacity {
    /// Largest δt the loop carries on the branch [N].
    pub delta_t: f64,
    /// θ at that δt [rad].
    pub theta: f64,
    pub limit: CapacityLimit,
}

/// Tensions balancing force and moment at θ, and δt(θ).
fn balance(
    robot: &Robot,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta: f64,
) -> Option<(Vector3<f64>, f64)> {
    let w = wrench_matrix(robot, contact, p_b, theta)?;
    let we = external_wrench(robot, theta, &[0.0]);
    let m = Matrix3::from_fn(|r, c| w[(r, c)]);
    let t = m.lu().solve(&Vector3::new(-we[0], -we[1], -we[2]))?;
    let [s1, s2] = robot.loops[0].strands;
    Some((t, t[s2] - t[s1]))
}

/// Checks the robot is one this solver handles: three cables, one loop.
pub fn check_architecture(robot: &Robot) -> Result<(), ArchitectureError> {
    if robot.cables.len() != 3 || robot.loops.len() != 1 {
        return Err(ArchitectureError {
            approach: "the loop capacity",
            reason: format!(
                "it needs three cables and one loop; this robot has {} cable(s) and {} loop(s)",
                robot.cables.len(),
                robot.loops.len()
            ),
        });
    }
    Ok(())
}

/// The loop capacity at `p_b` under `contact`, following the branch from the natural
/// inclination `theta_n` [rad] (the same model's θ at δt = 0).
pub fn loop_capacity(
    robot: &Robot,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta_n: f64,
) -> Capacity {
    let balance = |p: &Vector2<f64>, theta: f64| balance(robot, contact, p, theta);
    let unbounded = |theta: f64, delta_t: f64| Capacity {
        delta_t,
        theta,
        limit: CapacityLimit::Unbounded,
    };
    let Some((t0, d0)) = balance(p_b, theta_n) else {
        return unbounded(theta_n, 0.0);
    };
    if t0.min() <= 0.0 {
        let k = t0.imin();
        return Capacity {
            delta_t: d0.max(0.0),
            theta: theta_n,
            limit: CapacityLimit::Slack(robot.cables[k].name.clone()),
        };
    }
    let eps = 1e-6;
    let slope = match (balance(p_b, theta_n + eps), balance(p_b, theta_n - eps)) {
        (Some((_, a)), Some((_, b))) => (a - b) / (2.0 * eps),
        _ => return unbounded(theta_n, d0),
    };
    let dir = if slope >= 0.0 { 1.0 } else { -1.0 };
    let (mut th_prev, mut d_prev, mut t_prev) = (theta_n, d0, t0.min());
    let mut h = 2e-3;
    while (th_prev - theta_n).abs() < std::f64::consts::FRAC_PI_2 {
        let th = th_prev + dir * h;
        let Some((t, d)) = balance(p_b, th) else {
            return unbounded(th_prev, d_prev);
        };
        if t.min() <= 0.0 {
            // min_i t_i(θ) = 0 on [th_prev, th], where it is positive at th_prev: Brent's
            // method (the one Approach 1 polishes with: ~10 balances instead of the 60 of a
            // bisection to the same precision), bisection if it fails.
            let f = |x: f64| balance(p_b, x).map_or(f64::NAN, |(t, _)| t.min());
            let root = super::approach1::polish(f, th_prev, t_prev, th, t.min()).or_else(|| {
                let (mut a, mut b) = (th_prev, th);
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    match balance(p_b, m) {
                        Some((tm, _)) if tm.min() > 0.0 => a = m,
                        _ => b = m,
                    }
                }
                Some(a)
            });
            let a = root.unwrap_or(th_prev);
            let (ta, da) = balance(p_b, a).unwrap_or((t, d));
            return Capacity {
                delta_t: da,
                theta: a,
                limit: CapacityLimit::Slack(robot.cables[ta.imin()].name.clone()),
            };
        }
        if d < d_prev {
            // Past the maximum of δt(θ): golden-section search on [th_prev − h, th], one new
            // balance per step, to a bracket of 1e-10 rad (δt is flat to second order at its
            // maximum: its value there is then exact to rounding).
            let (mut a, mut b) = (th_prev - dir * h, th);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            let f = |x: f64| balance(p_b, x).map_or(f64::NEG_INFINITY, |(_, d)| d);
            let (mut c, mut e) = (b - g * (b - a), a + g * (b - a));
            let (mut fc, mut fe) = (f(c), f(e));
            for _ in 0..100 {
                if (b - a).abs() <= 1e-10 {
                    break;
                }
                if fc > fe {
                    b = e;
                    e = c;
                    fe = fc;
                    c = b - g * (b - a);
                    fc = f(c);
                } else {
                    a = c;
                    c = e;
                    fc = fe;
                    e = a + g * (b - a);
                    fe = f(e);
                }
            }
            let m = 0.5 * (a + b);
            return Capacity {
                delta_t: f(m),
                theta: m,
                limit: CapacityLimit::Fold,
            };
        }
        th_prev = th;
        d_prev = d;
        t_prev = t.min();
        h = (h * 1.5).min(0.05);
    }
    unbounded(th_prev, d_prev)
}
