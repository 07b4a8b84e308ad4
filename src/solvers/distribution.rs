//! Tension distribution: cable tensions within bounds that hold a given pose.
//!
//! At a pose the MP's balance is linear in the tensions: **A t = b**, one row per equation
//! (the MP's wrench about P, then each loop's drum balance), one column per cable
//! ([`Balance::planar`] in the plane, [`Balance::spatial`]
//! in space). With r = rank A the robot's **redundancy** at the pose is m − r for m cables: an
//! under-constrained robot away from its equilibrium has no solution at all (A t = b is
//! inconsistent: the pose does not hold), at its equilibrium one (r = m), and a redundant robot
//! a family of dimension m − r, from which a distribution picks one inside the bounds
//! t_min ≤ t ≤ t_max.
//!
//! - [`minimum_norm`]: the smallest ‖t‖₂ within the bounds, the quadratic programme
//!   min ½ tᵀt s.t. A t = b, t_min ≤ t ≤ t_max, solved by Clarabel (an interior-point solver).
//!   It finds a distribution whenever one exists.
//! - [`closed_form`]: Pott's closed-form method (Pott, Bruckmann, Mikelsons, *Closed-form force
//!   distribution for parallel wire robots*, Computational Kinematics 2009; the "improved"
//!   variant of Pott 2014): the tensions nearest the bounds' middle t_m = (t_min + t_max)/2,
//!   t = t_m + A⁺ (b − A t_m); while a tension leaves its bounds and redundancy is left, the
//!   one furthest out is fixed at the bound it crossed and the rest solved again. Cheap and
//!   continuous along a path, but it may miss a feasible distribution that [`minimum_norm`]
//!   finds (it never returns one outside the bounds).
//! - [`largest_margin`]: the distribution furthest from its bounds, max s with
//!   t_min + s ≤ t ≤ t_max − s (a linear programme, Clarabel): the wrench-feasible measure of
//!   a pose, ≥ 0 exactly when a distribution within the bounds exists.
//! - [`load_range`]: the least and largest δt of a loop with a distribution within the bounds
//!   (two linear programmes over (t, δt)): the loop's capacity at the pose.
//!
//! Where no tensions within the bounds balance the pose the answer is a per-pose
//! [`NoDistribution`], not an error.
//!
//! Rank and consistency are decided from A's singular values: a singular value below
//! `RANK_TOL` × the largest counts as zero, and A t = b is consistent when the least-squares
//! residual is below `CONSISTENT_TOL` × (‖b‖ + ‖A‖ ‖t_ls‖) — the rounding of a balance
//! evaluated at an equilibrium found to 1e-12, far below what any pose off it leaves.

use crate::model::spatial::{SpatialRobot, column};
use crate::model::{ContactModel, Loads, Robot, external_wrench, load_moments, wrench_matrix};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use nalgebra::{DMatrix, DVector, Dyn, Rotation3, SVD, Vector2, Vector3};

/// Singular values below this multiple of the largest count as zero.
const RANK_TOL: f64 = 1e-10;
/// A t = b is consistent when its least-squares residual is below this relative size.
const CONSISTENT_TOL: f64 = 1e-8;
/// A tension this close to its bound (relative to the bounds' span) counts as within it.
const BOUND_TOL: f64 = 1e-9;

/// A tension distribution method (a scene's `tensions.method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// [`minimum_norm`] (the default).
    #[default]
    MinimumNorm,
    /// [`closed_form`].
    ClosedForm,
}

impl Method {
    /// Both methods, in the outputs' order.
    pub const ALL: [Self; 2] = [Self::MinimumNorm, Self::ClosedForm];

    /// The method's name as scenes and outputs write it (`minimum-norm`, `closed-form`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::MinimumNorm => "minimum-norm",
            Self::ClosedForm => "closed-form",
        }
    }

    /// The distribution this method finds for `balance` within `bounds`.
    pub fn distribute(
        self,
        balance: &Balance,
        bounds: &Bounds,
    ) -> Result<Distribution, NoDistribution> {
        match self {
            Self::MinimumNorm => minimum_norm(balance, bounds),
            Self::ClosedForm => closed_form(balance, bounds),
        }
    }
}

/// The linear balance A t = b of one pose: rows the equations, columns the cables.
#[derive(Debug, Clone, PartialEq)]
pub struct Balance {
    pub a: DMatrix<f64>,
    pub b: DVector<f64>,
}

impl Balance {
    /// The planar MP's balance at (`p_b`, θ) under `contact` with δt on every loop: Eq. (11)'s
    /// W t = −w_e (rows force x, force y, moment about P, then each loop's drum; Eq. 12–13).
    /// `None` where a line of action is undefined.
    pub fn planar(
        robot: &Robot,
        contact: ContactModel,
        p_b: &Vector2<f64>,
        theta: f64,
        delta_t: f64,
    ) -> Option<Self> {
        let a = wrench_matrix(robot, contact, p_b, theta)?;
        let m_fr = load_moments(robot, delta_t);
        let b = -external_wrench(robot, theta, &m_fr);
        Some(Self { a, b })
    }

    /// The spatial MP's balance at (`p_b`, ^bR_p) under `contact` and the loops' `loads`: rows
    /// the wrench about P in frame b, Σ t_i [u_i; (X_i − P) × u_i] = −[m g; (R h) × m g], then
    /// each loop's drum about its axis, Σ (moment arm) t = r δt
    /// ([`SpatialRobot::drum_arm`]). `None` where a line of action is undefined. A planar
    /// robot ([`SpatialRobot::planar`]) keeps the rows of its plane
    /// ([`SpatialRobot::wrench_rows`]: force x, y, moment about z), then the drums'.
    pub fn spatial(
        robot: &SpatialRobot,
        contact: ContactModel,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
        loads: &Loads,
    ) -> Option<Self> {
        let lines = robot.lines(contact, p_b, rot_bp)?;
        let (n, l) = (robot.cables.len(), robot.loops.len());
        let rows = robot.wrench_rows();
        let w = rows.len();
        let mut a = DMatrix::zeros(w + l, n);
        for (i, line) in lines.iter().enumerate() {
            let c = column(line);
            for (r, &k) in rows.iter().enumerate() {
                a[(r, i)] = c[k];
            }
        }
        let mut b = DVector::zeros(w + l);
        let gravity = robot.gravity_wrench(rot_bp);
        for (r, &k) in rows.iter().enumerate() {
            b[r] = -gravity[k];
        }
        for (j, lp) in robot.loops.iter().enumerate() {
            for (side, &i) in lp.strands.iter().enumerate() {
                a[(w + j, i)] = robot.drum_arm(contact, j, side, &lines[i], p_b, rot_bp);
            }
            b[w + j] = lp.radius * loads.of(j);
        }
        Some(Self { a, b })
    }
}

impl Balance {
    /// ∂b/∂δt_j of [`Balance::spatial`]: loop `loop_j`'s radius in its drum's row (the
    /// balance's row after the wrench's), zero elsewhere.
    pub fn spatial_load_direction(robot: &SpatialRobot, loop_j: usize) -> DVector<f64> {
        let w = robot.wrench_rows().len();
        let mut e = DVector::zeros(w + robot.loops.len());
        e[w + loop_j] = robot.loops[loop_j].radius;
        e
    }
}

/// Each cable's tension bounds [N].
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    pub min: DVector<f64>,
    pub max: DVector<f64>,
}

impl Bounds {
    /// The same bounds [`min`, `max`] on each of `cables` cables.
    #[must_use]
    pub fn uniform(cables: usize, min: f64, max: f64) -> Self {
        Self {
            min: DVector::from_element(cables, min),
            max: DVector::from_element(cables, max),
        }
    }

    /// The smallest distance of a tension to its nearer bound [N]: negative when one is out.
    pub fn margin(&self, t: &DVector<f64>) -> f64 {
        (0..t.len())
            .map(|i| (t[i] - self.min[i]).min(self.max[i] - t[i]))
            .fold(f64::INFINITY, f64::min)
    }

    fn tolerance(&self) -> f64 {
        let span = (&self.max - &self.min).amax();
        BOUND_TOL * span.max(1.0)
    }
}

/// A distribution found.
#[derive(Debug, Clone, PartialEq)]
pub struct Distribution {
    /// The tensions, in the balance's column order [N].
    pub tensions: DVector<f64>,
    /// The smallest distance of a tension to its nearer bound [N] (≥ 0 up to the solver's
    /// tolerance).
    pub margin: f64,
    /// Cables less the rank of A: 0 when the pose fixes the tensions.
    pub redundancy: usize,
    /// ‖A t − b‖ [N and N·m mixed].
    pub residual: f64,
}

/// Why a pose has no distribution: per-pose conditions, not errors.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NoDistribution {
    /// No tensions at all balance the pose (least-squares residual `residual`): an
    /// under-constrained robot away from its equilibrium.
    #[error("no tensions balance this pose (least-squares residual {residual:.3e})")]
    Unbalanced { residual: f64 },
    /// Tensions balance the pose but none within the bounds (`method` says which found so;
    /// the closed form may miss a distribution that exists).
    #[error("no tensions within the bounds balance this pose ({method})")]
    OutOfBounds { method: &'static str },
    /// The quadratic programme did not converge (the solver's status).
    #[error("the tension distribution did not converge ({status})")]
    NotConverged { status: String },
    /// A cable's line of action is undefined at the pose (an anchor on its exit or its
    /// pulley's axis, a strand with no tangent line).
    #[error("a cable's line of action is undefined at this pose")]
    Undefined,
    /// The balance or the bounds have the wrong sizes, or a bound is not finite or min > max.
    #[error("bad tension distribution input: {0}")]
    BadInput(String),
}

/// A consistent balance's least-squares solution.
struct LeastSquares {
    /// A's rank.
    rank: usize,
    /// The least-norm t of A t = b.
    t: DVector<f64>,
    /// A's SVD (U and Vᵀ computed).
    svd: SVD<f64, Dyn, Dyn>,
}

/// A's rank, the least-squares solution of A t = b and A's SVD, or why it has none.
fn least_squares(balance: &Balance) -> Result<LeastSquares, NoDistribution> {
    let (a, b) = (&balance.a, &balance.b);
    let svd = a.clone().svd(true, true);
    let largest = svd.singular_values.max();
    let eps = RANK_TOL * largest;
    let rank = svd.singular_values.iter().filter(|s| **s > eps).count();
    let t = svd
        .solve(b, eps)
        .map_err(|e| NoDistribution::BadInput(e.to_string()))?;
    let residual = (a * &t - b).norm();
    if residual > CONSISTENT_TOL * (b.norm() + largest * t.norm()).max(1.0) {
        return Err(NoDistribution::Unbalanced { residual });
    }
    Ok(LeastSquares { rank, t, svd })
}

fn check(balance: &Balance, bounds: &Bounds) -> Result<(), NoDistribution> {
    let (m, n) = balance.a.shape();
    let bad = |what: String| Err(NoDistribution::BadInput(what));
    if balance.b.len() != m {
        return bad(format!(
            "{m} equations but {} right-hand sides",
            balance.b.len()
        ));
    }
    if bounds.min.len() != n || bounds.max.len() != n {
        return bad(format!(
            "{n} cables but {} / {} bounds",
            bounds.min.len(),
            bounds.max.len()
        ));
    }
    if !(balance.a.iter().chain(balance.b.iter())).all(|x| x.is_finite()) {
        return bad("a balance entry is not finite".into());
    }
    if let Some(i) = (0..n).find(|&i| {
        !(bounds.min[i].is_finite() && bounds.max[i].is_finite()) || bounds.min[i] > bounds.max[i]
    }) {
        return bad(format!(
            "cable {}'s bounds [{}, {}] are not an interval",
            i + 1,
            bounds.min[i],
            bounds.max[i]
        ));
    }
    Ok(())
}

fn found(
    balance: &Balance,
    bounds: &Bounds,
    tensions: DVector<f64>,
    redundancy: usize,
    method: &'static str,
) -> Result<Distribution, NoDistribution> {
    let margin = bounds.margin(&tensions);
    if margin < -bounds.tolerance() {
        return Err(NoDistribution::OutOfBounds { method });
    }
    let residual = (&balance.a * &tensions - &balance.b).norm();
    Ok(Distribution {
        tensions,
        margin,
        redundancy,
        residual,
    })
}

/// The distribution of least 2-norm within `bounds`: min ½ tᵀt s.t. A t = b,
/// t_min ≤ t ≤ t_max, by Clarabel. A fixed distribution (redundancy 0) is the least-squares
/// solution, checked against the bounds.
pub fn minimum_norm(balance: &Balance, bounds: &Bounds) -> Result<Distribution, NoDistribution> {
    const METHOD: &str = "minimum 2-norm";
    check(balance, bounds)?;
    let LeastSquares { rank, t: t_ls, svd } = least_squares(balance)?;
    let n = balance.a.ncols();
    if rank == n {
        return found(balance, bounds, t_ls, 0, METHOD);
    }
    let p = CscMatrix::identity(n);
    match programme(
        &svd,
        rank,
        &balance.b,
        n,
        n,
        false,
        bounds,
        &p,
        &vec![0.0; n],
    )? {
        Some(x) => found(balance, bounds, x, n - rank, METHOD),
        None => Err(NoDistribution::OutOfBounds { method: METHOD }),
    }
}

/// Clarabel on min ½ xᵀP x + qᵀx over `vars` variables x = (t, y) — the n tensions, then
/// (when `vars` = n + 1) one more, y — subject to the equalities M x = b given by M's SVD
/// `svd` of rank `rank` (M = A, or [A | −e] when y enters the balance), and the bounds
/// t_i + g y ≤ t_max_i, −t_i + g y ≤ −t_min_i with g = 1 when y is a margin (`margin_y`),
/// else 0. `None` when infeasible.
#[allow(clippy::too_many_arguments)]
fn programme(
    svd: &SVD<f64, Dyn, Dyn>,
    rank: usize,
    b: &DVector<f64>,
    n: usize,
    vars: usize,
    margin_y: bool,
    bounds: &Bounds,
    p: &CscMatrix<f64>,
    q: &[f64],
) -> Result<Option<DVector<f64>>, NoDistribution> {
    // The equalities as the rank rows Σ_r V_rᵀ x = U_rᵀ b of M's row space, so that the
    // programme holds no dependent rows (a balance at an equilibrium carries one).
    let (u, v_t) = (svd.u.as_ref().unwrap(), svd.v_t.as_ref().unwrap());
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let rows: Vec<usize> = order.into_iter().take(rank).collect();
    // Constraint rows: rank equalities, then t ≤ t_max (I t + s = t_max) and −t ≤ −t_min.
    let (mut ri, mut ci, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    let mut rhs = Vec::with_capacity(rank + 2 * n);
    for (k, &r) in rows.iter().enumerate() {
        let s = svd.singular_values[r];
        for c in 0..v_t.ncols() {
            ri.push(k);
            ci.push(c);
            vals.push(s * v_t[(r, c)]);
        }
        rhs.push(u.column(r).dot(b));
    }
    for (side, sign) in [(0, 1.0), (1, -1.0)] {
        for c in 0..n {
            let row = rank + side * n + c;
            ri.push(row);
            ci.push(c);
            vals.push(sign);
            if margin_y {
                ri.push(row);
                ci.push(n);
                vals.push(1.0);
            }
            rhs.push(if side == 0 {
                bounds.max[c]
            } else {
                -bounds.min[c]
            });
        }
    }
    let a = CscMatrix::new_from_triplets(rank + 2 * n, vars, ri, ci, vals);
    let cones = [ZeroConeT(rank), NonnegativeConeT(2 * n)];
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-12,
        tol_gap_rel: 1e-12,
        tol_feas: 1e-12,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(p, q, &a, &rhs, &cones, settings)
        .map_err(|e| NoDistribution::BadInput(e.to_string()))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            Ok(Some(DVector::from_column_slice(&solver.solution.x)))
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Ok(None),
        status => Err(NoDistribution::NotConverged {
            status: format!("{status:?}"),
        }),
    }
}

/// The largest margin of any distribution: max s over the tensions balancing the pose with
/// t_min + s ≤ t ≤ t_max − s (a linear programme, Clarabel) [N]. Negative where no
/// distribution within the bounds exists (how far the nearest one is from them), so the pose
/// is wrench-feasible exactly when it is ≥ 0; its distribution is the most central one.
pub fn largest_margin(
    balance: &Balance,
    bounds: &Bounds,
) -> Result<(f64, Distribution), NoDistribution> {
    const METHOD: &str = "largest margin";
    check(balance, bounds)?;
    let LeastSquares { rank, svd, .. } = least_squares(balance)?;
    let n = balance.a.ncols();
    // The margin does not enter the balance: A's SVD gives the equalities over t alone.
    let mut q = vec![0.0; n + 1];
    q[n] = -1.0;
    let p = CscMatrix::zeros((n + 1, n + 1));
    let x = programme(&svd, rank, &balance.b, n, n + 1, true, bounds, &p, &q)?.ok_or(
        NoDistribution::NotConverged {
            status: format!("{METHOD}: infeasible"),
        },
    )?;
    let t = x.rows(0, n).into_owned();
    let residual = (&balance.a * &t - &balance.b).norm();
    let margin = bounds.margin(&t);
    Ok((
        x[n],
        Distribution {
            tensions: t,
            margin,
            redundancy: n - rank,
            residual,
        },
    ))
}

/// The range of a loop's δt over which the pose has a distribution within the bounds: the
/// least and largest δ with A t = b + δ e feasible, `e` the balance's derivative by that
/// loop's δt (its drum row's r) — two linear programmes (Clarabel) [N]. `None` where no δt
/// is feasible.
pub fn load_range(
    balance: &Balance,
    bounds: &Bounds,
    e: &DVector<f64>,
) -> Result<Option<(f64, f64)>, NoDistribution> {
    check(balance, bounds)?;
    let n = balance.a.ncols();
    // M = [A | −e] x = b with x = (t, δ).
    let mut m = balance.a.clone().insert_column(n, 0.0);
    m.set_column(n, &(-e));
    let svd = m.clone().svd(true, true);
    let largest = svd.singular_values.max();
    let rank = svd
        .singular_values
        .iter()
        .filter(|s| **s > RANK_TOL * largest)
        .count();
    let x_ls = svd
        .solve(&balance.b, RANK_TOL * largest)
        .map_err(|e| NoDistribution::BadInput(e.to_string()))?;
    let residual = (&m * &x_ls - &balance.b).norm();
    if residual > CONSISTENT_TOL * (balance.b.norm() + largest * x_ls.norm()).max(1.0) {
        return Err(NoDistribution::Unbalanced { residual });
    }
    let p = CscMatrix::zeros((n + 1, n + 1));
    let mut q = vec![0.0; n + 1];
    let mut ends = [0.0; 2];
    for (k, sign) in [(0, 1.0), (1, -1.0)] {
        q[n] = sign;
        match programme(&svd, rank, &balance.b, n, n + 1, false, bounds, &p, &q)? {
            Some(x) => ends[k] = x[n],
            None => return Ok(None),
        }
    }
    Ok(Some((ends[0], ends[1])))
}

/// Pott's improved closed-form distribution (see the module doc): the tensions nearest the
/// bounds' middle, cables that leave their bounds fixed at them one at a time (the furthest
/// out first) while redundancy is left.
pub fn closed_form(balance: &Balance, bounds: &Bounds) -> Result<Distribution, NoDistribution> {
    const METHOD: &str = "closed form";
    check(balance, bounds)?;
    let rank = least_squares(balance)?.rank;
    let n = balance.a.ncols();
    let redundancy = n - rank;
    let tol = bounds.tolerance();
    // The cables fixed at a bound, and that bound.
    let mut fixed: Vec<Option<f64>> = vec![None; n];
    loop {
        let free: Vec<usize> = (0..n).filter(|&i| fixed[i].is_none()).collect();
        let mut b = balance.b.clone();
        for (i, f) in fixed.iter().enumerate() {
            if let Some(t) = f {
                b -= balance.a.column(i) * *t;
            }
        }
        let a_free = balance.a.select_columns(&free);
        let mid = DVector::from_iterator(
            free.len(),
            free.iter().map(|&i| 0.5 * (bounds.min[i] + bounds.max[i])),
        );
        let sub = Balance {
            b: &b - &a_free * &mid,
            a: a_free,
        };
        let LeastSquares {
            rank: sub_rank,
            t: correction,
            ..
        } = least_squares(&sub).map_err(|e| match e {
            // Fixing cables removed the balance: no distribution along this way.
            NoDistribution::Unbalanced { .. } => NoDistribution::OutOfBounds { method: METHOD },
            e => e,
        })?;
        let t_free = mid + correction;
        let mut t = DVector::zeros(n);
        for (k, &i) in free.iter().enumerate() {
            t[i] = t_free[k];
        }
        for (i, f) in fixed.iter().enumerate() {
            if let Some(v) = f {
                t[i] = *v;
            }
        }
        // The free cable furthest outside its bounds, and the bound it crossed.
        let worst = free
            .iter()
            .map(|&i| {
                let below = bounds.min[i] - t[i];
                let above = t[i] - bounds.max[i];
                if below >= above {
                    (i, below, bounds.min[i])
                } else {
                    (i, above, bounds.max[i])
                }
            })
            .filter(|(_, out, _)| *out > tol)
            .max_by(|x, y| x.1.total_cmp(&y.1));
        match worst {
            None => return found(balance, bounds, t, redundancy, METHOD),
            // No redundancy left to move it back: fixing it would leave the rest determined
            // (or over-determined) with this cable out.
            Some(_) if free.len() <= sub_rank => {
                return Err(NoDistribution::OutOfBounds { method: METHOD });
            }
            Some((i, _, bound)) => fixed[i] = Some(bound),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point mass of weight 10 N at the origin hung from three cables towards (−1, 1),
    /// (1, 1) and (0, 1): the plane's two force rows, redundancy 1.
    fn hung() -> Balance {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        Balance {
            a: DMatrix::from_row_slice(2, 3, &[-s, s, 0.0, s, s, 1.0]),
            b: DVector::from_column_slice(&[0.0, 10.0]),
        }
    }

    /// By hand: the x row gives t1 = t2 = s, the y row √2 s + t3 = 10. Least ‖t‖: minimise
    /// 2 s² + t3² on that line, 4 s = √2 λ and 2 t3 = λ, so λ = 10, s = 10 √2 / 4 = 3.5355…,
    /// t3 = 5. With t ≥ 4 the bound holds s = 4 and t3 = 10 − 4 √2 = 4.3431…; with t ≥ 5,
    /// s = 5 would leave t3 = 10 − 5 √2 < 5: no distribution.
    #[test]
    fn the_minimum_norm_of_a_hung_mass_by_hand() {
        let d = minimum_norm(&hung(), &Bounds::uniform(3, 0.0, 100.0)).unwrap();
        let s = 10.0 * 2f64.sqrt() / 4.0;
        assert_eq!(d.redundancy, 1);
        for (got, want) in d.tensions.iter().zip([s, s, 5.0]) {
            assert!((got - want).abs() < 1e-6, "{} vs {want}", d.tensions);
        }
        assert!((d.margin - s).abs() < 1e-6);
        let d = minimum_norm(&hung(), &Bounds::uniform(3, 4.0, 100.0)).unwrap();
        for (got, want) in d.tensions.iter().zip([4.0, 4.0, 10.0 - 4.0 * 2f64.sqrt()]) {
            assert!((got - want).abs() < 1e-6, "{} vs {want}", d.tensions);
        }
        assert_eq!(
            minimum_norm(&hung(), &Bounds::uniform(3, 5.0, 100.0)),
            Err(NoDistribution::OutOfBounds {
                method: "minimum 2-norm"
            })
        );
    }

    /// By hand, bounds [1, 9] (middle 5): minimise 2 (s − 5)² + (t3 − 5)² on √2 s + t3 = 10:
    /// 4 (s − 5) = √2 λ, 2 (t3 − 5) = λ, so 5 √2 + λ/2 + 5 + λ/2 = 10, λ = 5 − 5 √2,
    /// s = 5 + √2 λ / 4 = 4.2678…, t3 = 5 + λ / 2 = 3.9645…. For any middle m the same steps
    /// give t3 = 5 − (√2 − 1) m / 2 and s = (10 − t3) / √2. Bounds [4.2, 9] (m = 6.6): t3 =
    /// 3.6331… < 4.2 (s = 4.5021… within), so t3 is fixed at 4.2 and then s = 5.8 / √2 =
    /// 4.1012… < 4.2 with no redundancy left: none.
    #[test]
    fn the_closed_form_of_a_hung_mass_by_hand() {
        let d = closed_form(&hung(), &Bounds::uniform(3, 1.0, 9.0)).unwrap();
        let lambda = 5.0 - 5.0 * 2f64.sqrt();
        let s = 5.0 + 2f64.sqrt() * lambda / 4.0;
        for (got, want) in d.tensions.iter().zip([s, s, 5.0 + lambda / 2.0]) {
            assert!((got - want).abs() < 1e-12, "{} vs {want}", d.tensions);
        }
        assert_eq!(
            closed_form(&hung(), &Bounds::uniform(3, 4.2, 9.0)),
            Err(NoDistribution::OutOfBounds {
                method: "closed form"
            })
        );
        // Bounds [1, 40] (m = 20.5): t3 = 0.7543… < 1 (s = 6.5377… within) is fixed at 1, then
        // s = 9 / √2 = 6.3640… within the bounds.
        let d = closed_form(&hung(), &Bounds::uniform(3, 1.0, 40.0)).unwrap();
        let s = 9.0 / 2f64.sqrt();
        for (got, want) in d.tensions.iter().zip([s, s, 1.0]) {
            assert!((got - want).abs() < 1e-12, "{} vs {want}", d.tensions);
        }
    }

    #[test]
    fn an_unbalanced_pose_and_bad_bounds_are_named() {
        // Two cables, both up: no horizontal force can be balanced.
        let b = Balance {
            a: DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 1.0]),
            b: DVector::from_column_slice(&[1.0, 10.0]),
        };
        let bounds = Bounds::uniform(2, 0.0, 100.0);
        assert!(matches!(
            minimum_norm(&b, &bounds),
            Err(NoDistribution::Unbalanced { .. })
        ));
        assert!(matches!(
            closed_form(&b, &bounds),
            Err(NoDistribution::Unbalanced { .. })
        ));
        let inverted = Bounds::uniform(3, 5.0, 1.0);
        let e = minimum_norm(&hung(), &inverted).unwrap_err().to_string();
        assert!(e.contains("cable 1's bounds [5, 1]"), "{e}");
        let e = closed_form(&hung(), &Bounds::uniform(2, 0.0, 1.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("3 cables but 2 / 2 bounds"), "{e}");
    }
}
