//! Approach 1: the geometrico-static model (Eq. 1–18), solved for *every* equilibrium — with
//! the paper's fixed anchor points, or on the physical drum (the drum model, `wrap`).
//!
//! For a given position p of P (frame b) and tension difference δt, the unknowns are θ and the
//! tensions. At a fixed θ the two force equations of Eq. (4) and one `t_second − t_first = δt`
//! row per loop (Eq. 9–10) are *linear* in the tensions: a square system A(θ) t = b when the
//! robot has as many cables as 2 + loops, i.e. plain cables + loops = 2 (the paper's robot: one
//! loop and one plain cable). What remains is the moment balance about P (Eq. 8), a scalar
//! function of θ alone. We bracket its sign changes on a grid over (−π, π], polish each root by
//! Brent's method (argmin) to machine precision, and keep the roots where Eq. (11) holds.
//!
//! The function bracketed is g(θ) = det A(θ) · M_P(θ, t(θ)): multiplying by the determinant
//! removes the poles where A(θ) is singular (t → ∞ there), so every sign change of g is a root.
//!
//! **The drum model** ([`ContactModel::Wrap`], "Approach 1 on the drum") is the same
//! geometrico-static problem with each loop strand the tangent line from its exit to the drum
//! ([`crate::model::anchor`]): its direction u_i depends on the drum centre's position only, and
//! its moment about P is (R c) × u_i − σ r, so the loop adds exactly r δt to the moment balance
//! instead of the paper's offset-anchor moment. The force rows and the loop row are still
//! linear in the tensions at a fixed θ, so the search, the polish and the stability test are
//! the ones of the paper's model with the other lines of action. The load moment m_fr acts
//! between drum and support, inside the MP, as in the paper's Eq. (13).

use super::ArchitectureError;
use crate::model::wrap_angle;
use crate::model::{Anchor, ContactModel, Robot, cross, stability, static_residual};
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
    /// Straight cable lengths in scene order [m]: l_i = ‖A_i − B_i‖ with fixed anchors, the
    /// free tangent segment ‖A_i − T_i‖ for a strand on the drum; over a pulley, its wrapped
    /// arc plus the free span from its tangent point.
    pub lengths: Vec<f64>,
    /// Where each cable pulls on the MP, frame b [m]: B_i, or the tangent point T_i of a strand
    /// on the drum.
    pub pull_points_b: Vec<Vector2<f64>>,
    /// With pulleys, per cable (`None` for one without): where it leaves its pulley's groove,
    /// frame b [m], and the angle it wraps there [rad]; empty for a robot without pulleys.
    pub pulleys: Vec<Option<(Vector2<f64>, f64)>>,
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
    let class = robot.class();
    if plain + loops == 2 {
        Ok(())
    } else if class.fixes_pose() {
        Err(ArchitectureError {
            approach: "Approach 1",
            reason: format!(
                "it takes under-constrained robots (plain cables + loops = 2); this one is \
                 {class}: {} cables and {loops} loop(s), {} holding the MP's 3 degrees of \
                 freedom in the plane, so its winches fix the pose. `cableloop solve` gives its \
                 tension distribution and elasto-geometric statics, `cableloop run` the MP held \
                 at each via point (statics and rapier2d), `cableloop map` its wrench-feasible \
                 workspace; simulate, modes, compensate and optimize take under-constrained \
                 robots so far",
                robot.cables.len(),
                plain + loops
            ),
        })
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
    anchors: Vec<Anchor>,
    p_b: Vector2<f64>,
    /// The paper's case set up once for this p (see [`Points3`]).
    points3: Option<Points3>,
}

/// Three cables on point anchors with one loop (the paper's robot), its constants gathered
/// once per position so that each of the 257 grid points is straight-line arithmetic.
///
/// Every column of A is scaled by its cable's length l_i: column i is d_i = A_i − B_i itself,
/// its arm (R b_i) × d_i, and the loop row −l_first, +l_second. A′ = A diag(l) and t′ = t / l
/// give the same moment (arm′ · t′ = arm · t) and det A′ = det A · Π l_i, so g changes by the
/// positive factor Π l_i: the same signs and roots, with two square roots and no division
/// (the unit vectors took three of each). Where a strand has no length the general
/// [`Kernel::system`] says so.
struct Points3 {
    /// A_i, frame b [m].
    a_b: [Vector2<f64>; 3],
    /// B_i, frame p [m].
    b_p: [Vector2<f64>; 3],
    p_b: Vector2<f64>,
    /// The loop's strands.
    first: usize,
    second: usize,
    /// H, frame p, and the weight, frame b.
    h_p: Vector2<f64>,
    weight: Vector2<f64>,
}

impl Points3 {
    fn new(robot: &Robot, anchors: &[Anchor], p_b: &Vector2<f64>) -> Option<Self> {
        if robot.cables.len() != 3
            || robot.loops.len() != 1
            || robot.cables.iter().any(|c| c.pulley.is_some())
        {
            return None;
        }
        let mut b_p = [Vector2::zeros(); 3];
        for (b, anchor) in b_p.iter_mut().zip(anchors) {
            let Anchor::Point { b_p } = anchor else {
                return None;
            };
            *b = *b_p;
        }
        let [first, second] = robot.loops[0].strands;
        Some(Self {
            a_b: std::array::from_fn(|i| robot.cables[i].a_b),
            b_p,
            p_b: *p_b,
            first,
            second,
            h_p: robot.h_p,
            weight: robot.weight_b(),
        })
    }

    /// [`Points3::g_parts`] at every point of the grid at once: the same operations on each
    /// (so the same doubles), written as one branch-free loop over struct-of-arrays inputs
    /// and outputs, with the loop's strands as constants ([`Self::grid_of`]), so that the
    /// compiler turns it into SIMD; the flag is `false` where a strand has no length or g is
    /// not finite (the caller then asks [`Kernel::g_parts`] for that point).
    fn g_grid(&self, s: &[f64], c: &[f64]) -> Vec<(f64, f64, bool)> {
        match (self.first, self.second) {
            (0, 1) => self.grid_of::<0, 1>(s, c),
            (1, 0) => self.grid_of::<1, 0>(s, c),
            (0, 2) => self.grid_of::<0, 2>(s, c),
            (2, 0) => self.grid_of::<2, 0>(s, c),
            (1, 2) => self.grid_of::<1, 2>(s, c),
            (2, 1) => self.grid_of::<2, 1>(s, c),
            _ => s.iter().zip(c).map(|(&s, &c)| self.at(s, c)).collect(),
        }
    }

    /// [`Self::g_grid`] with the strands `F`, `G` known to the compiler. A strand index that
    /// is a run-time value made `r0[first]` a load from a per-point array and kept the loop
    /// scalar (`perf annotate`: `mulsd`, `sqrtsd`); with constants the arrays are registers.
    fn grid_of<const F: usize, const G: usize>(
        &self,
        s: &[f64],
        c: &[f64],
    ) -> Vec<(f64, f64, bool)> {
        let n = s.len().min(c.len());
        let (mut g0, mut g1, mut l1, mut l2) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (((((g0, g1), l1), l2), &s), &c) in g0
            .iter_mut()
            .zip(g1.iter_mut())
            .zip(l1.iter_mut())
            .zip(l2.iter_mut())
            .zip(s)
            .zip(c)
        {
            (*g0, *g1, *l1, *l2) = self.at_of::<F, G>(s, c);
        }
        (0..n)
            .map(|k| (g0[k], g1[k], ok(g0[k], g1[k], l1[k], l2[k])))
            .collect()
    }

    /// (det A′ · M0, det A′ · M1), see [`cofactor_g`]; `None` where a strand has no length or
    /// g is not finite.
    fn g_parts(&self, s: f64, c: f64) -> Option<(f64, f64)> {
        let (g0, g1, ok) = self.at(s, c);
        ok.then_some((g0, g1))
    }

    /// g0, g1 at (sin θ, cos θ), and whether both strands have a length and g is finite:
    /// [`Self::at_of`] for this loop's strands (one body for the grid and single points).
    fn at(&self, s: f64, c: f64) -> (f64, f64, bool) {
        let (g0, g1, l1, l2) = match (self.first, self.second) {
            (0, 1) => self.at_of::<0, 1>(s, c),
            (1, 0) => self.at_of::<1, 0>(s, c),
            (0, 2) => self.at_of::<0, 2>(s, c),
            (2, 0) => self.at_of::<2, 0>(s, c),
            (1, 2) => self.at_of::<1, 2>(s, c),
            (2, 1) => self.at_of::<2, 1>(s, c),
            _ => return (f64::NAN, f64::NAN, false),
        };
        (g0, g1, ok(g0, g1, l1, l2))
    }

    /// g0, g1 and the strand lengths l_F, l_G at (sin θ, cos θ): straight-line arithmetic,
    /// inlined into [`Self::grid_of`]'s loop.
    #[inline(always)]
    fn at_of<const F: usize, const G: usize>(&self, s: f64, c: f64) -> (f64, f64, f64, f64) {
        let mut r0 = [0.0; 3];
        let mut r1 = [0.0; 3];
        let mut arm = [0.0; 3];
        for i in 0..3 {
            let b = self.b_p[i];
            let (px, py) = (c * b.x + -s * b.y, s * b.x + c * b.y);
            let (dx, dy) = (
                self.a_b[i].x - (self.p_b.x + px),
                self.a_b[i].y - (self.p_b.y + py),
            );
            r0[i] = dx;
            r1[i] = dy;
            arm[i] = px * dy - py * dx;
        }
        let l1 = (r0[F] * r0[F] + r1[F] * r1[F]).sqrt();
        let l2 = (r0[G] * r0[G] + r1[G] * r1[G]).sqrt();
        let mut r2 = [0.0; 3];
        r2[F] = -l1;
        r2[G] = l2;
        let h = self.h_p;
        let (hx, hy) = (c * h.x + -s * h.y, s * h.x + c * h.y);
        let weight_moment = hx * self.weight.y - hy * self.weight.x;
        let (g0, g1) = cofactor_g(r0, r1, r2, arm, self.weight, weight_moment);
        (g0, g1, l1, l2)
    }
}

/// Whether g0, g1 can be used: both strands have a length and both are finite.
fn ok(g0: f64, g1: f64, l1: f64, l2: f64) -> bool {
    l1 > 0.0 && l2 > 0.0 && g0.is_finite() && g1.is_finite()
}

/// g = (det A · M0, det A · M1) of a 3 × 3 A given by its rows, without an inverse: det A · t =
/// adj(A) b, whose columns are A's cofactors (b0 = (−w_x, −w_y, 0), b1 = e_2); the caller
/// checks that both are finite.
fn cofactor_g(
    r0: [f64; 3],
    r1: [f64; 3],
    r2: [f64; 3],
    arm: [f64; 3],
    weight: Vector2<f64>,
    weight_moment: f64,
) -> (f64, f64) {
    // Cofactors C_ik of the 3 × 3 A, written out (adj(A) = Cᵀ); det A along row 2.
    let cross = |u: [f64; 3], v: [f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let (c0, c1, c2) = (cross(r1, r2), cross(r2, r0), cross(r0, r1));
    let det = r2[0] * c2[0] + r2[1] * c2[1] + r2[2] * c2[2];
    let (bx, by) = (-weight.x, -weight.y);
    let mut g0 = det * weight_moment;
    let mut g1 = 0.0;
    for k in 0..3 {
        g0 += arm[k] * (c0[k] * bx + c1[k] * by);
        g1 += arm[k] * c2[k];
    }
    (g0, g1)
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
}

impl Kernel<'_> {
    fn eval<const N: usize>(&self, theta: f64) -> Option<Eval<N>>
    where
        Const<N>: DimMin<Const<N>, Output = Const<N>>,
    {
        let (s, c) = theta.sin_cos();
        self.eval_sc(s, c)
    }

    /// A(θ) (rows: force x, force y, one row per loop), the moment arms of the columns about P
    /// and the weight's moment about P, from sin θ, cos θ. The right-hand sides are
    /// b0 = (−w_x, −w_y, 0, …) and b1 = e_{2+j} on loop j's row.
    fn system<const N: usize>(&self, s: f64, c: f64) -> Option<System<N>> {
        let robot = self.robot;
        let rot = nalgebra::Matrix2::new(c, -s, s, c);
        let mut a = SMatrix::<f64, N, N>::zeros();
        let mut arm = SVector::<f64, N>::zeros();
        for (i, (c, anchor)) in robot.cables.iter().zip(&self.anchors).enumerate() {
            let line = anchor.line(&c.a_b, c.pulley.as_ref(), &self.p_b, &rot)?;
            a[(0, i)] = line.u_b.x;
            a[(1, i)] = line.u_b.y;
            arm[i] = line.arm();
        }
        for (j, lp) in robot.loops.iter().enumerate() {
            a[(2 + j, lp.strands[0])] = -1.0;
            a[(2 + j, lp.strands[1])] = 1.0;
        }
        let weight = robot.weight_b();
        Some(System {
            a,
            arm,
            weight,
            weight_moment: cross(&(rot * robot.h_p), &weight),
        })
    }

    /// Builds A(θ) from sin θ, cos θ and solves it.
    fn eval_sc<const N: usize>(&self, s: f64, c: f64) -> Option<Eval<N>>
    where
        Const<N>: DimMin<Const<N>, Output = Const<N>>,
    {
        let sys = self.system::<N>(s, c)?;
        let mut b0 = SVector::<f64, N>::zeros();
        let mut b1 = SVector::<f64, N>::zeros();
        b0[0] = -sys.weight.x;
        b0[1] = -sys.weight.y;
        for j in 0..self.robot.loops.len() {
            b1[2 + j] = 1.0;
        }
        let det = sys.a.determinant();
        let inv = sys.a.try_inverse()?;
        let (t0, t1) = (inv * b0, inv * b1);
        let m0 = sys.arm.dot(&t0) + sys.weight_moment;
        let m1 = sys.arm.dot(&t1);
        let e = Eval {
            det,
            t0,
            t1,
            m0,
            m1,
        };
        (e.det * e.m0).is_finite().then_some(e)
    }

    /// (det A · M0, det A · M1) at one grid point — or a positive multiple of both (see
    /// [`Points3`]) — so that g = det A · M_P at δt has the sign and the roots of
    /// their combination g0 + δt g1: what the bracketing and the polish need. For three cables (one loop) without
    /// an inverse: det A · t = adj(A) b, whose columns are A's cofactors — no division, about
    /// half the work of [`Self::eval_sc`] on the 257 grid points of every pose.
    fn g_parts<const N: usize>(&self, s: f64, c: f64) -> Option<(f64, f64)>
    where
        Const<N>: DimMin<Const<N>, Output = Const<N>>,
    {
        if N == 3 && self.robot.loops.len() == 1 {
            self.g_parts3(s, c)
        } else {
            self.eval_sc::<N>(s, c)
                .map(|e| (e.det * e.m0, e.det * e.m1))
        }
    }

    /// [`Self::g_parts`] for three cables and one loop.
    fn g_parts3(&self, s: f64, c: f64) -> Option<(f64, f64)> {
        let (g0, g1) = match self.points3.as_ref().and_then(|p| p.g_parts(s, c)) {
            Some(g) => g,
            None => {
                let sys = self.system::<3>(s, c)?;
                let r = |i: usize| [sys.a[(i, 0)], sys.a[(i, 1)], sys.a[(i, 2)]];
                let arm = [sys.arm[0], sys.arm[1], sys.arm[2]];
                cofactor_g(r(0), r(1), r(2), arm, sys.weight, sys.weight_moment)
            }
        };
        (g0.is_finite() && g1.is_finite()).then_some((g0, g1))
    }
}

/// A(θ), the moment arms and the weight at one θ (see [`Kernel::system`]).
struct System<const N: usize> {
    a: SMatrix<f64, N, N>,
    arm: SVector<f64, N>,
    weight: Vector2<f64>,
    weight_moment: f64,
}

/// The root of g in the bracket [θ0, θ1] (g0 = g(θ0), g1 = g(θ1) of opposite signs, known
/// from the grid) by Brent's method — inverse quadratic interpolation safeguarded by bisection,
/// Brent (1973) ch. 4, as in argmin's `BrentRoot` — to 2ε|θ|. Written here rather than taken
/// from argmin because it starts from the grid's two values instead of evaluating them again,
/// and runs with no executor around it: measured 2.3× faster per root than argmin's (and
/// 4× faster than the `roots` crate's, which evaluates g twice per step).
pub(crate) fn polish(f: impl Fn(f64) -> f64, t0: f64, g0: f64, t1: f64, g1: f64) -> Option<f64> {
    let (mut a, mut fa, mut b, mut fb) = (t0, g0, t1, g1);
    let (mut c, mut fc) = (b, fb);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs().max(1e-300);
        let mid = 0.5 * (c - b);
        if mid.abs() <= tol || fb == 0.0 {
            return Some(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * mid * s, 1.0 - s)
            } else {
                let (q, r) = (fa / fc, fb / fc);
                (
                    s * (2.0 * mid * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * mid * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = mid;
                e = d;
            }
        } else {
            d = mid;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(mid) };
        fb = f(b);
        if !fb.is_finite() {
            return None;
        }
    }
    None
}

/// Every equilibrium of the MP with P at `p_b` (frame b) and loop tension difference δt,
/// sorted by θ, with the paper's fixed anchor points. Each carries its tensions, lengths,
/// Eq. (11) residual, tautness (Eq. 18) and stability. An empty list means no θ balances the
/// moments (e.g. P outside the frame's span).
pub fn solve(
    robot: &Robot,
    p_b: &Vector2<f64>,
    delta_t: f64,
) -> Result<Vec<Equilibrium>, ArchitectureError> {
    solve_with(robot, ContactModel::Fixed, p_b, delta_t)
}

/// [`solve`] under the contact model `contact` (`wrap`: the drum model).
pub fn solve_with(
    robot: &Robot,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    delta_t: f64,
) -> Result<Vec<Equilibrium>, ArchitectureError> {
    Ok(solve_many_with(robot, contact, p_b, &[delta_t])?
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
    solve_many_with(robot, ContactModel::Fixed, p_b, deltas)
}

/// [`solve_many`] under the contact model `contact`. Under `wrap`, orientations at which a
/// strand has no tangent line (see [`Robot::no_tangent`]) have no equilibrium.
pub fn solve_many_with(
    robot: &Robot,
    contact: ContactModel,
    p_b: &Vector2<f64>,
    deltas: &[f64],
) -> Result<Vec<Vec<Equilibrium>>, ArchitectureError> {
    check_architecture(robot)?;
    let anchors = robot.anchors(contact);
    let kernel = Kernel {
        robot,
        points3: Points3::new(robot, &anchors, p_b),
        anchors,
        p_b: *p_b,
    };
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
                .filter_map(|(theta, t)| equilibrium_at(robot, contact, p_b, theta, d, t))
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

/// The grid's sin θ and cos θ as two arrays (for [`Points3::g_grid`]).
fn grid_sc() -> (&'static [f64], &'static [f64]) {
    static SC: std::sync::OnceLock<(Vec<f64>, Vec<f64>)> = std::sync::OnceLock::new();
    let (s, c) = SC.get_or_init(|| grid().iter().map(|&(_, s, c)| (s, c)).unzip());
    (s, c)
}

/// The roots θ of g for each δt, with the tensions there.
fn roots_of<const N: usize>(kernel: &Kernel, deltas: &[f64]) -> Vec<Vec<(f64, Vec<f64>)>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let evals: Vec<(f64, Option<(f64, f64)>)> = match &kernel.points3 {
        Some(p) if N == 3 => {
            let (s, c) = grid_sc();
            grid()
                .iter()
                .zip(p.g_grid(s, c))
                .map(|(&(theta, s, c), (g0, g1, ok))| {
                    let g = if ok {
                        Some((g0, g1))
                    } else {
                        kernel.g_parts::<N>(s, c)
                    };
                    (theta, g)
                })
                .collect()
        }
        _ => grid()
            .iter()
            .map(|&(theta, s, c)| (theta, kernel.g_parts::<N>(s, c)))
            .collect(),
    };
    deltas
        .iter()
        .map(|&d| {
            let mut found: Vec<(f64, Vec<f64>)> = Vec::new();
            for w in evals.windows(2) {
                let ((t0, Some(e0)), (t1, Some(e1))) = (&w[0], &w[1]) else {
                    continue;
                };
                let (g0, g1) = (e0.0 + d * e0.1, e1.0 + d * e1.1);
                let root = if g0 == 0.0 {
                    Some(*t0)
                } else if g0 * g1 < 0.0 {
                    let f = |t: f64| {
                        let (s, c) = t.sin_cos();
                        kernel
                            .g_parts::<N>(s, c)
                            .map_or(f64::NAN, |(a, b)| a + d * b)
                    };
                    polish(f, *t0, g0, *t1, g1)
                } else {
                    None
                };
                let Some(r) = root.map(wrap_angle) else {
                    continue;
                };
                if found
                    .iter()
                    .any(|(f, _)| crate::model::angle_diff(*f, r).abs() < 1e-9)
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
    contact: ContactModel,
    p_b: &Vector2<f64>,
    theta: f64,
    delta_t: f64,
    tensions: Vec<f64>,
) -> Option<Equilibrium> {
    if tensions.iter().any(|t| !t.is_finite()) {
        return None;
    }
    let residual = static_residual(robot, contact, p_b, theta, &tensions, delta_t)?;
    let scale = robot.weight_b().norm().max(1.0);
    if residual.is_nan() || residual > 1e-8 * scale {
        return None;
    }
    let rot = crate::model::rot_bp(theta);
    let lines = robot
        .cables
        .iter()
        .enumerate()
        .map(|(i, c)| {
            robot
                .anchor(contact, i)
                .line(&c.a_b, c.pulley.as_ref(), p_b, &rot)
        })
        .collect::<Option<Vec<_>>>()?;
    let taut = tensions.iter().all(|t| *t > 0.0);
    let (hessian_min_eig, stable) = stability::classify(robot, contact, p_b, theta, &tensions)?;
    Some(Equilibrium {
        theta,
        tensions,
        lengths: lines.iter().map(|l| l.pulley_arc + l.free_length).collect(),
        pull_points_b: lines.iter().map(|l| l.at_b).collect(),
        pulleys: if robot.cables.iter().any(|c| c.pulley.is_some()) {
            robot
                .cables
                .iter()
                .zip(&lines)
                .map(|(c, l)| c.pulley.map(|_| (l.exit_b, l.pulley_wrap)))
                .collect()
        } else {
            Vec::new()
        },
        residual,
        taut,
        stable,
        hessian_min_eig,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's robot with its cables in the order `order` (new index k holds old cable
    /// `order[k]`), the loop's strands renumbered with them: the same robot.
    fn permuted(order: [usize; 3]) -> Robot {
        let scene =
            crate::scene::Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml"))
                .unwrap();
        let mut robot = scene.robot;
        let old = robot.cables.clone();
        robot.cables = order.iter().map(|&i| old[i].clone()).collect();
        let at = |i: usize| order.iter().position(|&k| k == i).unwrap();
        let [f, s] = robot.loops[0].strands;
        robot.loops[0].strands = [at(f), at(s)];
        robot
    }

    /// For all six orders of the loop's strands (each (first, second) pair of the
    /// monomorphised grid loop): the grid loop gives the very doubles of the single-point body
    /// at every grid point, and these are the general path's g (A built from unit vectors by
    /// `Kernel::system`, no length scaling) times Π l_i, the positive factor of `Points3`'s
    /// scaling, to 1e-9. A grid loop with its strands swapped fails both (its g0 is that of
    /// another robot).
    #[test]
    fn the_grid_loop_is_the_single_point_body_and_the_general_g_for_every_strand_order() {
        let orders = [
            [0, 1, 2],
            [1, 0, 2],
            [0, 2, 1],
            [2, 0, 1],
            [1, 2, 0],
            [2, 1, 0],
        ];
        let mut pairs = Vec::new();
        for order in orders {
            let robot = permuted(order);
            pairs.push(robot.loops[0].strands);
            for p_b in [
                Vector2::new(0.0, 1.0),
                Vector2::new(-0.9, 0.4),
                Vector2::new(1.1, 2.2),
            ] {
                let anchors = robot.anchors(ContactModel::Fixed);
                let p3 = Points3::new(&robot, &anchors, &p_b).unwrap();
                let general = Kernel {
                    robot: &robot,
                    anchors: anchors.clone(),
                    p_b,
                    points3: None,
                };
                let (s, c) = grid_sc();
                for ((&s, &c), (g0, g1, ok)) in s.iter().zip(c).zip(p3.g_grid(s, c)) {
                    let one = p3.at(s, c);
                    assert_eq!(
                        (g0.to_bits(), g1.to_bits(), ok),
                        (one.0.to_bits(), one.1.to_bits(), one.2)
                    );
                    assert!(ok, "{order:?} at {p_b:?}");
                    let (e0, e1) = general.g_parts3(s, c).unwrap();
                    let lengths: f64 = robot
                        .cables
                        .iter()
                        .zip(&p3.b_p)
                        .map(|(cable, b)| {
                            let rot = crate::model::rot_bp(s.atan2(c));
                            (cable.a_b - p_b - rot * b).norm()
                        })
                        .product();
                    let scale = g0.abs().max(g1.abs()).max(1e-300);
                    assert!(
                        (g0 - e0 * lengths).abs() <= 1e-9 * scale,
                        "{order:?}: {g0} vs {}",
                        e0 * lengths
                    );
                    assert!(
                        (g1 - e1 * lengths).abs() <= 1e-9 * scale,
                        "{order:?}: {g1} vs {}",
                        e1 * lengths
                    );
                }
            }
        }
        pairs.sort();
        assert_eq!(pairs, [[0, 1], [0, 2], [1, 0], [1, 2], [2, 0], [2, 1]]);
    }
}
