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

/// The scalar functions of θ whose roots are the equilibria, for one position p.
///
/// A(θ) does not depend on δt and the right-hand side is b0 + δt·b1 (b1 has ones on the loop
/// rows), so t(θ) = t0 + δt·t1 and M_P(θ) = M0 + δt·M1: one evaluation serves every δt.
struct Kernel<'a> {
    robot: &'a Robot,
    p_b: Vector2<f64>,
}

/// A(θ) t = b solved at one θ, split as above.
struct Eval<const N: usize> {
    det: f64,
    /// Tensions for δt = 0 and their rate per unit δt [N, N/N].
    t0: SVector<f64, N>,
    t1: SVector<f64, N>,
    /// Moment about P of tensions and weight at δt = 0 (Eq. 8), and its rate per unit δt.
    m0: f64,
    m1: f64,
}

impl<const N: usize> Eval<N> {
    fn tensions(&self, delta_t: f64) -> SVector<f64, N> {
        self.t0 + self.t1 * delta_t
    }

    /// g(θ) = det A · M_P for this δt.
    fn g(&self, delta_t: f64) -> f64 {
        self.det * (self.m0 + delta_t * self.m1)
    }
}

impl Kernel<'_> {
    fn eval<const N: usize>(&self, theta: f64) -> Option<Eval<N>>
    where
        Const<N>: DimMin<Const<N>, Output = Const<N>>,
    {
        let (s, c) = theta.sin_cos();
        self.eval_sc(s, c)
    }

    /// Builds A(θ) (rows: force x, force y, one row per loop) from sin θ, cos θ and solves it.
    fn eval_sc<const N: usize>(&self, s: f64, c: f64) -> Option<Eval<N>>
    where
        Const<N>: DimMin<Const<N>, Output = Const<N>>,
    {
        let robot = self.robot;
        let rot = nalgebra::Matrix2::new(c, -s, s, c);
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
        let mut b0 = SVector::<f64, N>::zeros();
        let mut b1 = SVector::<f64, N>::zeros();
        let weight = robot.weight_b();
        b0[0] = -weight.x;
        b0[1] = -weight.y;
        for (j, lp) in robot.loops.iter().enumerate() {
            a[(2 + j, lp.strands[0])] = -1.0;
            a[(2 + j, lp.strands[1])] = 1.0;
            b1[2 + j] = 1.0;
        }
        let det = a.determinant();
        let inv = a.try_inverse()?;
        let (t0, t1) = (inv * b0, inv * b1);
        let m0 = moment_arm.dot(&t0) + cross(&(rot * robot.h_p), &weight);
        let m1 = moment_arm.dot(&t1);
        let e = Eval {
            det,
            t0,
            t1,
            m0,
            m1,
        };
        (e.det * e.m0).is_finite().then_some(e)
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
    Ok(solve_many(robot, p_b, &[delta_t])?
        .pop()
        .unwrap_or_default())
}

/// [`solve`] for several δt at one position, sharing the grid evaluation: one list per δt, in
/// the order given.
pub fn solve_many(
    robot: &Robot,
    p_b: &Vector2<f64>,
    deltas: &[f64],
) -> Result<Vec<Vec<Equilibrium>>, ArchitectureError> {
    check_architecture(robot)?;
    let kernel = Kernel { robot, p_b: *p_b };
    let thetas = match robot.cables.len() {
        2 => roots_of::<2>(&kernel, deltas),
        3 => roots_of::<3>(&kernel, deltas),
        _ => roots_of::<4>(&kernel, deltas),
    };
    Ok(thetas
        .into_iter()
        .zip(deltas)
        .map(|(ts, &d)| {
            ts.into_iter()
                .filter_map(|(theta, t)| equilibrium_at(robot, p_b, theta, d, t))
                .collect()
        })
        .collect())
}

/// The grid's (sin θ, cos θ), computed once.
fn grid() -> &'static [(f64, f64, f64)] {
    static GRID: std::sync::OnceLock<Vec<(f64, f64, f64)>> = std::sync::OnceLock::new();
    GRID.get_or_init(|| {
        let step = 2.0 * PI / SAMPLES as f64;
        (0..=SAMPLES)
            .map(|k| {
                let theta = -PI + step * k as f64;
                (theta, theta.sin(), theta.cos())
            })
            .collect()
    })
}

/// The roots θ of g for each δt, with the tensions there.
fn roots_of<const N: usize>(kernel: &Kernel, deltas: &[f64]) -> Vec<Vec<(f64, Vec<f64>)>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let evals: Vec<(f64, Option<Eval<N>>)> = grid()
        .iter()
        .map(|&(theta, s, c)| (theta, kernel.eval_sc::<N>(s, c)))
        .collect();
    deltas
        .iter()
        .map(|&d| {
            let mut found: Vec<(f64, Vec<f64>)> = Vec::new();
            for w in evals.windows(2) {
                let ((t0, Some(e0)), (t1, Some(e1))) = (&w[0], &w[1]) else {
                    continue;
                };
                let (g0, g1) = (e0.g(d), e1.g(d));
                let root = if g0 == 0.0 {
                    Some(*t0)
                } else if g0 * g1 < 0.0 {
                    let f = |t: f64| kernel.eval::<N>(t).map_or(f64::NAN, |e| e.g(d));
                    roots::find_root_brent(*t0, *t1, f, &mut Tight).ok()
                } else {
                    None
                };
                let Some(r) = root.map(wrap_angle) else {
                    continue;
                };
                if found
                    .iter()
                    .any(|(f, _)| super::angle_diff(*f, r).abs() < 1e-9)
                {
                    continue;
                }
                if let Some(e) = kernel.eval::<N>(r) {
                    found.push((r, e.tensions(d).as_slice().to_vec()));
                }
            }
            found.sort_by(|a, b| a.0.total_cmp(&b.0));
            found
        })
        .collect()
}

/// Builds the equilibrium at a root θ, or `None` when Eq. (11) does not hold there to 1e-8
/// (a root of g at a singular A, where the tensions are unbounded).
fn equilibrium_at(
    robot: &Robot,
    p_b: &Vector2<f64>,
    theta: f64,
    delta_t: f64,
    tensions: Vec<f64>,
) -> Option<Equilibrium> {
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
