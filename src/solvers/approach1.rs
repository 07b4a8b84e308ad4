//! Approach 1: the geometrico-static model (Eq. 1–18), solved for *every* equilibrium.
//!
//! For a given position p of P (frame b) and tension difference δt, the unknowns are θ and the
//! tensions. At a fixed θ the two force equations of Eq. (4) and one `t_second − t_first = δt`
//! row per loop (Eq. 9–10) are *linear* in the tensions: a square system A(θ) t = b when the
//! robot has as many cables as 2 + loops, i.e. plain cables + loops = 2 (the paper's robot: one
//! loop and one plain cable). What remains is the moment balance about P (Eq. 8), a scalar
//! function of θ alone. We bracket its sign changes on a grid over (−π, π], polish each root by
//! Brent's method to machine precision, and keep the roots where Eq. (11) holds.
//!
//! The function bracketed is g(θ) = det A(θ) · M_P(θ, t(θ)): multiplying by the determinant
//! removes the poles where A(θ) is singular (t → ∞ there), so every sign change of g is a root.

use super::{ArchitectureError, wrap_angle};
use crate::model::{Robot, cross, rot_bp, stability, static_residual};
use nalgebra::{Const, DimMin, SMatrix, SVector, Vector2};
use std::f64::consts::PI;

/// Grid resolution of the bracketing search over (−π, π] (1.4° steps).
pub const SAMPLES: usize = 256;

/// One static equilibrium of the MP at a given position of P.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// Orientation θ of the MP, in (−π, π] [rad].
    pub theta: f64,
    /// Cable tensions t_i in scene order [N].
    pub tensions: Vec<f64>,
    /// Cable lengths l_i = ‖A_i − B_i‖ in scene order [m].
    pub lengths: Vec<f64>,
    /// ‖W t + w_e‖ of Eq. (11) [N, N·m].
    pub residual: f64,
    /// Every tension positive (Eq. 18).
    pub taut: bool,
    /// The Hessian of the potential energy is positive definite (see [`stability`]).
    pub stable: bool,
    /// Smallest eigenvalue of that Hessian.
    pub hessian_min_eig: f64,
}

impl Equilibrium {
    /// Names of the cables whose tension is not positive.
    pub fn slack(&self, robot: &Robot) -> Vec<String> {
        self.tensions
            .iter()
            .enumerate()
            .filter(|(_, t)| **t <= 0.0)
            .map(|(i, _)| robot.cables[i].name.clone())
            .collect()
    }

    /// Taut and stable: a physical equilibrium.
    pub fn physical(&self) -> bool {
        self.taut && self.stable
    }
}

/// Checks that Approach 1 handles `robot`: plain cables + loops = 2, so that the tensions at a
/// given θ follow from the force balance and the loop rows alone.
pub fn check_architecture(robot: &Robot) -> Result<(), ArchitectureError> {
    let plain = robot.plain_cables().len();
    let loops = robot.loops.len();
    if plain + loops == 2 {
        Ok(())
    } else {
        Err(ArchitectureError {
            approach: "Approach 1",
            reason: format!(
                "it needs plain cables + loops = 2 (statically determinate at a given θ, e.g. \
                 one loop and one plain cable); this robot has {plain} plain cable(s) and \
                 {loops} loop(s)"
            ),
        })
    }
}

/// The scalar function of θ whose roots are the equilibria, for one (p, δt).
struct Kernel<'a> {
    robot: &'a Robot,
    p_b: Vector2<f64>,
    delta_t: f64,
}

/// A(θ) t = b solved at one θ.
struct Eval<const N: usize> {
    det: f64,
    tensions: SVector<f64, N>,
    /// Moment about P of tensions and weight, Eq. (8) [N·m].
    moment: f64,
}

impl Kernel<'_> {
    /// Builds A(θ) (rows: force x, force y, one row per loop) and solves it.
    fn eval<const N: usize>(&self, theta: f64) -> Option<Eval<N>>
    where
        Const<N>: DimMin<Const<N>, Output = Const<N>>,
    {
        let robot = self.robot;
        let rot = rot_bp(theta);
        let mut a = SMatrix::<f64, N, N>::zeros();
        let mut moment_arm = SVector::<f64, N>::zeros();
        for (i, c) in robot.cables.iter().enumerate() {
            let rb = rot * c.b_p;
            let d = c.a_b - self.p_b - rb;
            let l = d.norm();
            if l == 0.0 {
                return None;
            }
            let u = d / l;
            a[(0, i)] = u.x;
            a[(1, i)] = u.y;
            moment_arm[i] = cross(&rb, &u);
        }
        let mut rhs = SVector::<f64, N>::zeros();
        let weight = robot.weight_b();
        rhs[0] = -weight.x;
        rhs[1] = -weight.y;
        for (j, lp) in robot.loops.iter().enumerate() {
            a[(2 + j, lp.strands[0])] = -1.0;
            a[(2 + j, lp.strands[1])] = 1.0;
            rhs[2 + j] = self.delta_t;
        }
        let det = a.determinant();
        let inv = a.try_inverse()?;
        let tensions = inv * rhs;
        let moment = moment_arm.dot(&tensions) + cross(&(rot * robot.h_p), &weight);
        Some(Eval {
            det,
            tensions,
            moment,
        })
    }

    fn g<const N: usize>(&self, theta: f64) -> Option<f64>
    where
        Const<N>: DimMin<Const<N>, Output = Const<N>>,
    {
        self.eval::<N>(theta)
            .map(|e| e.det * e.moment)
            .filter(|v| v.is_finite())
    }
}

struct Tight;

impl roots::Convergency<f64> for Tight {
    fn is_root_found(&mut self, y: f64) -> bool {
        y == 0.0
    }
    fn is_converged(&mut self, x1: f64, x2: f64) -> bool {
        (x1 - x2).abs() <= 4.0 * f64::EPSILON * x1.abs().max(1.0)
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter > 200
    }
}

/// Every equilibrium of the MP with P at `p_b` (frame b) and loop tension difference δt,
/// sorted by θ. Each carries its tensions, lengths, Eq. (11) residual, tautness (Eq. 18) and
/// stability. An empty list means no θ balances the moments (e.g. P outside the frame's span).
pub fn solve(
    robot: &Robot,
    p_b: &Vector2<f64>,
    delta_t: f64,
) -> Result<Vec<Equilibrium>, ArchitectureError> {
    check_architecture(robot)?;
    let kernel = Kernel {
        robot,
        p_b: *p_b,
        delta_t,
    };
    let thetas = match robot.cables.len() {
        2 => roots_of::<2>(&kernel),
        3 => roots_of::<3>(&kernel),
        _ => roots_of::<4>(&kernel),
    };
    let eq = thetas
        .into_iter()
        .filter_map(|theta| equilibrium_at(robot, p_b, theta, delta_t))
        .collect();
    Ok(eq)
}

/// The tensions of Eq. (11) at a given θ from the force and loop rows alone (the moment row
/// is not imposed), or `None` where A(θ) is singular.
pub fn tensions_at(robot: &Robot, p_b: &Vector2<f64>, theta: f64, delta_t: f64) -> Option<Vec<f64>> {
    check_architecture(robot).ok()?;
    let kernel = Kernel {
        robot,
        p_b: *p_b,
        delta_t,
    };
    match robot.cables.len() {
        2 => kernel.eval::<2>(theta).map(|e| e.tensions.as_slice().to_vec()),
        3 => kernel.eval::<3>(theta).map(|e| e.tensions.as_slice().to_vec()),
        _ => kernel.eval::<4>(theta).map(|e| e.tensions.as_slice().to_vec()),
    }
}

fn roots_of<const N: usize>(kernel: &Kernel) -> Vec<f64>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let step = 2.0 * PI / SAMPLES as f64;
    let grid: Vec<(f64, Option<f64>)> = (0..=SAMPLES)
        .map(|k| {
            let theta = -PI + step * k as f64;
            (theta, kernel.g::<N>(theta))
        })
        .collect();
    let mut found: Vec<f64> = Vec::new();
    for w in grid.windows(2) {
        let ((t0, Some(g0)), (t1, Some(g1))) = (w[0], w[1]) else {
            continue;
        };
        let root = if g0 == 0.0 {
            Some(t0)
        } else if g0 * g1 < 0.0 {
            let f = |t: f64| kernel.g::<N>(t).unwrap_or(f64::NAN);
            roots::find_root_brent(t0, t1, f, &mut Tight).ok()
        } else {
            None
        };
        if let Some(r) = root {
            let r = wrap_angle(r);
            if !found
                .iter()
                .any(|f| super::angle_diff(*f, r).abs() < 1e-9)
            {
                found.push(r);
            }
        }
    }
    found.sort_by(f64::total_cmp);
    found
}

/// Builds the equilibrium at a root θ, or `None` when Eq. (11) does not hold there to 1e-8
/// (a root of g at a singular A, where the tensions are unbounded).
fn equilibrium_at(robot: &Robot, p_b: &Vector2<f64>, theta: f64, delta_t: f64) -> Option<Equilibrium> {
    let tensions = tensions_at(robot, p_b, theta, delta_t)?;
    if tensions.iter().any(|t| !t.is_finite()) {
        return None;
    }
    let residual = static_residual(robot, p_b, theta, &tensions, delta_t);
    let scale = robot.weight_b().norm().max(1.0);
    if residual.is_nan() || residual > 1e-8 * scale {
        return None;
    }
    let rot = rot_bp(theta);
    let lengths = robot
        .cables
        .iter()
        .map(|c| (c.a_b - p_b - rot * c.b_p).norm())
        .collect();
    let taut = tensions.iter().all(|t| *t > 0.0);
    let (hessian_min_eig, stable) = stability::classify(robot, p_b, theta, &tensions);
    Some(Equilibrium {
        theta,
        tensions,
        lengths,
        residual,
        taut,
        stable,
        hessian_min_eig,
    })
}
