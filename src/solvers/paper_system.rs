//! The paper's own formulation of Approach 1: the system (15) of Eq. (16a)–(17c) in the
//! unknowns x = (θ, t_1..t_n, l_1..l_n), solved by Levenberg–Marquardt as the paper does with
//! `lsqnonlin`. It shares no code with [`super::approach1`]'s search and serves to check it.
//!
//! For n cables (n = 2 + loops), with d_i = a_i − p − R b_i and Λ_i = Π_{j≠i} l_j:
//! - f1 = Σ t_i Λ_i d_ix + Π l · m g_x (Eq. 16a; g_x = 0 in the paper)
//! - f2 = Σ t_i Λ_i d_iy + Π l · m g_y (Eq. 16b, with g_y = −g)
//! - f3 = Σ t_i Λ_i (R b_i) × d_i + Π l · (R h) × m g (Eq. 16c)
//! - f4 = (t_second − t_first) r_p + m_fr, one per loop (Eq. 16d)
//! - f5.. = l_i² − ‖d_i‖² (Eq. 17a–c)

use crate::model::{Robot, cross, load_moments, rot_bp};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned, Vector2};

/// Residuals f_1..f_{5+2L} of Eq. (16a)–(17c) at x = (θ, t, l).
pub fn residuals(robot: &Robot, p_b: &Vector2<f64>, delta_t: f64, x: &[f64]) -> Vec<f64> {
    let n = robot.cables.len();
    let theta = x[0];
    let t = &x[1..1 + n];
    let l = &x[1 + n..1 + 2 * n];
    let rot = rot_bp(theta);
    let weight = robot.weight_b();
    let prod: f64 = l.iter().product();
    let others = |i: usize| -> f64 { (0..n).filter(|&j| j != i).map(|j| l[j]).product() };
    let mut f = vec![
        prod * weight.x,
        prod * weight.y,
        prod * cross(&(rot * robot.h_p), &weight),
    ];
    let mut lengths = Vec::with_capacity(n);
    for (i, c) in robot.cables.iter().enumerate() {
        let rb = rot * c.b_p;
        let d = c.a_b - p_b - rb;
        let w = t[i] * others(i);
        f[0] += w * d.x;
        f[1] += w * d.y;
        f[2] += w * cross(&rb, &d);
        lengths.push(l[i] * l[i] - d.norm_squared());
    }
    let m_fr = load_moments(robot, delta_t);
    for (j, lp) in robot.loops.iter().enumerate() {
        f.push((t[lp.strands[1]] - t[lp.strands[0]]) * lp.radius + m_fr[j]);
    }
    f.extend(lengths);
    f
}

struct Problem<'a> {
    robot: &'a Robot,
    p_b: Vector2<f64>,
    delta_t: f64,
    x: DVector<f64>,
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.x.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.x.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let f = residuals(self.robot, &self.p_b, self.delta_t, self.x.as_slice());
        Some(DVector::from_vec(f))
    }

    /// Central differences; the step is relative to each unknown's size.
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let m = self.x.len();
        let mut jac = DMatrix::zeros(m, m);
        for k in 0..m {
            let h = 1e-6 * self.x[k].abs().max(1e-3);
            let mut xp = self.x.clone();
            let mut xm = self.x.clone();
            xp[k] += h;
            xm[k] -= h;
            let fp = residuals(self.robot, &self.p_b, self.delta_t, xp.as_slice());
            let fm = residuals(self.robot, &self.p_b, self.delta_t, xm.as_slice());
            for r in 0..m {
                jac[(r, k)] = (fp[r] - fm[r]) / (2.0 * h);
            }
        }
        Some(jac)
    }
}

/// The solution of system (15) found by Levenberg–Marquardt from a starting point.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    pub theta: f64,
    pub tensions: Vec<f64>,
    pub lengths: Vec<f64>,
    /// ‖f‖ at the solution.
    pub residual: f64,
    /// Whether the minimiser reported success.
    pub converged: bool,
}

/// Solves Eq. (16a)–(17c) from `x0 = (θ, t, l)` with tolerances near machine precision.
pub fn solve_from(robot: &Robot, p_b: &Vector2<f64>, delta_t: f64, x0: &[f64]) -> Solution {
    let n = robot.cables.len();
    let problem = Problem {
        robot,
        p_b: *p_b,
        delta_t,
        x: DVector::from_column_slice(x0),
    };
    let (done, report) = LevenbergMarquardt::new()
        .with_ftol(1e-15)
        .with_xtol(1e-15)
        .with_gtol(1e-15)
        .with_patience(200)
        .minimize(problem);
    let x = done.x;
    let f = residuals(robot, p_b, delta_t, x.as_slice());
    Solution {
        theta: x[0],
        tensions: x.as_slice()[1..1 + n].to_vec(),
        lengths: x.as_slice()[1 + n..1 + 2 * n].to_vec(),
        residual: f.iter().map(|v| v * v).sum::<f64>().sqrt(),
        converged: report.termination.was_successful(),
    }
}
