//! Approach 2: moment balance about the instantaneous centre of rotation (Eq. 19–31).
//!
//! Assumes the two strands of the loop are parallel (the MP far from A_1, A_2), so that their
//! resultant acts along the line L12 through A12 = (A1 + A2)/2 and B12 = (B1 + B2)/2, and the
//! strands add the couple m12 = r_p δt (Eq. 20). The plain cable acts along L3 through A3, B3.
//! The MP can then only turn about I = L12 ∩ L3 (Eq. 22–27), and its equilibrium is the moment
//! balance about I (Eq. 19): r_p δt + (h − i) × m g = 0 — tensions never enter.
//!
//! Writing L12: λ1 x + μ1 y + ν1 = 0 and L3: λ2 x + μ2 y + ν2 = 0 (Eq. 22–23), each of λ, μ, ν
//! is linear in (cos θ, sin θ). Multiplying Eq. (19) by D = λ1 μ2 − λ2 μ1 (the denominator of
//! Eq. 27) gives a cubic trigonometric polynomial; the half-tangent substitution (Eq. 29–30)
//! turns it into the degree-6 polynomial of Eq. (31). Its coefficients are computed here from
//! the scene by polynomial arithmetic ([`HalfTan`]), not hand-expanded for Table 1, and its real
//! real roots are isolated where it is monotone ([`super::poly_roots`]).

use super::{ArchitectureError, HalfTan};
use crate::model::Robot;
use crate::model::wrap_angle;
use arrayvec::ArrayVec;
use nalgebra::Vector2;
use std::f64::consts::PI;

/// The pieces of Approach 2 for one robot: which cables are the strands and the plain cable.
#[derive(Debug, Clone, Copy)]
struct Layout {
    first: usize,
    second: usize,
    plain: usize,
    radius: f64,
}

/// Checks that Approach 2 handles `robot`: exactly one loop and one plain cable, as printed.
pub fn check_architecture(robot: &Robot) -> Result<(), ArchitectureError> {
    layout(robot).map(|_| ())
}

fn layout(robot: &Robot) -> Result<Layout, ArchitectureError> {
    // The plain cable found without collecting the plain cables: a map asks for the layout
    // twice per cell ([`angles`]).
    if let Some(c) = robot.cables.iter().find(|c| c.pulley.is_some()) {
        return Err(ArchitectureError {
            approach: "Approach 2",
            reason: format!(
                "the paper's ICR construction takes each cable from a fixed exit point; {} runs \
                 over a pulley (Approach 1 takes pulleys)",
                c.name
            ),
        });
    }
    let mut plain = (0..robot.cables.len()).filter(|&i| robot.loop_of(i).is_none());
    match (robot.loops.as_slice(), plain.next(), plain.next()) {
        ([l], Some(plain), None) => Ok(Layout {
            first: l.strands[0],
            second: l.strands[1],
            plain,
            radius: l.radius,
        }),
        _ => Err(ArchitectureError {
            approach: "Approach 2",
            reason: format!(
                "as printed it needs exactly one cable loop and one plain cable; this robot has \
                 {} loop(s) and {} plain cable(s)",
                robot.loops.len(),
                robot.plain_cables().len()
            ),
        }),
    }
}

/// A line λ x + μ y + ν = 0 whose coefficients are linear forms `[f0, fc, fs]` in (cos θ, sin θ).
#[derive(Debug, Clone, Copy)]
struct Line {
    lambda: [f64; 3],
    mu: [f64; 3],
    nu: [f64; 3],
}

impl Line {
    /// Eq. (22)/(23): the line through A (frame b, fixed) and B = p + R β (β in frame p),
    /// x (B_y − A_y) + y (A_x − B_x) − A_x B_y + A_y B_x = 0, with B_x = p_x + c β_x − s β_y and
    /// B_y = p_y + s β_x + c β_y.
    fn through(a_b: Vector2<f64>, beta_p: Vector2<f64>, p_b: Vector2<f64>) -> Self {
        let (ax, ay, bx, by, px, py) = (a_b.x, a_b.y, beta_p.x, beta_p.y, p_b.x, p_b.y);
        Self {
            // λ = B_y − A_y
            lambda: [py - ay, by, bx],
            // μ = A_x − B_x
            mu: [ax - px, -bx, by],
            // ν = A_y B_x − A_x B_y
            nu: [ay * px - ax * py, ay * bx - ax * by, -ay * by - ax * bx],
        }
    }

    fn at(f: &[f64; 3], c: f64, s: f64) -> f64 {
        f[0] + f[1] * c + f[2] * s
    }

    fn half(f: &[f64; 3]) -> HalfTan {
        HalfTan::linear(f[0], f[1], f[2])
    }
}

/// L12 and L3 at position `p_b` (Eq. 22–25).
fn lines(robot: &Robot, lay: &Layout, p_b: &Vector2<f64>) -> (Line, Line) {
    let (c1, c2, c3) = (
        &robot.cables[lay.first],
        &robot.cables[lay.second],
        &robot.cables[lay.plain],
    );
    // Eq. (24)–(25): midpoints A12 (frame b) and B12 = p + R (b1 + b2)/2.
    let a12_b = (c1.a_b + c2.a_b) * 0.5;
    let b12_p = (c1.b_p + c2.b_p) * 0.5;
    (
        Line::through(a12_b, b12_p, *p_b),
        Line::through(c3.a_b, c3.b_p, *p_b),
    )
}

/// Eq. (26)–(28): the ICR I = L12 ∩ L3 in frame b at pose (`p_b`, θ); `None` when the lines
/// are parallel.
///
/// Departures from the print, derived from Eq. (22)–(25):
/// - λ1 = ½ c (b1y + b2y) + ½ s (b1x + b2x) − ½ (a1y **+** a2y) + p_y (printed a1y − a2y);
/// - λ2 = b3x s + b3y **c** − a3y + p_y (printed "b3y − a3y c");
/// - ν1 ends with −½ p_y (a1x **+** a2x) + ½ p_x (a1y **+** a2y) (printed with minus signs);
/// - i_y = (λ2 ν1 − λ1 ν2) / (λ1 μ2 − λ2 μ1), Cramer's rule, instead of the printed
///   (−ν1 − λ1 i_x)/μ1, which divides by zero whenever L12 is horizontal.
///
/// μ1, μ2, ν2 and i_x are as printed.
pub fn icr(
    robot: &Robot,
    p_b: &Vector2<f64>,
    theta: f64,
) -> Result<Option<Vector2<f64>>, ArchitectureError> {
    let lay = layout(robot)?;
    Ok(icr_with(robot, &lay, p_b, theta))
}

fn icr_with(robot: &Robot, lay: &Layout, p_b: &Vector2<f64>, theta: f64) -> Option<Vector2<f64>> {
    let (l12, l3) = lines(robot, lay, p_b);
    let (s, c) = theta.sin_cos();
    let (l1, m1, n1) = (
        Line::at(&l12.lambda, c, s),
        Line::at(&l12.mu, c, s),
        Line::at(&l12.nu, c, s),
    );
    let (l2, m2, n2) = (
        Line::at(&l3.lambda, c, s),
        Line::at(&l3.mu, c, s),
        Line::at(&l3.nu, c, s),
    );
    let d = l1 * m2 - l2 * m1;
    if d == 0.0 {
        return None;
    }
    Some(Vector2::new(
        (m1 * n2 - m2 * n1) / d,
        (l2 * n1 - l1 * n2) / d,
    ))
}

/// Eq. (31): the coefficients C_0..C_6 (index = power of t = tan(θ/2)) of
/// D(θ)·[r_p δt + (h − i) × m g] (1 + t²)³.
pub fn polynomial(
    robot: &Robot,
    p_b: &Vector2<f64>,
    delta_t: f64,
) -> Result<[f64; 7], ArchitectureError> {
    let lay = layout(robot)?;
    Ok(polynomial_with(robot, &lay, p_b, delta_t))
}

fn polynomial_with(robot: &Robot, lay: &Layout, p_b: &Vector2<f64>, delta_t: f64) -> [f64; 7] {
    let (l12, l3) = lines(robot, lay, p_b);
    let (lam1, mu1, nu1) = (
        Line::half(&l12.lambda),
        Line::half(&l12.mu),
        Line::half(&l12.nu),
    );
    let (lam2, mu2, nu2) = (
        Line::half(&l3.lambda),
        Line::half(&l3.mu),
        Line::half(&l3.nu),
    );
    // D = λ1 μ2 − λ2 μ1;  D·i_x = μ1 ν2 − μ2 ν1;  D·i_y = λ2 ν1 − λ1 ν2  (Eq. 27).
    let d = lam1.mul(&mu2).combine(1.0, &lam2.mul(&mu1), -1.0);
    let dix = mu1.mul(&nu2).combine(1.0, &mu2.mul(&nu1), -1.0);
    let diy = lam2.mul(&nu1).combine(1.0, &lam1.mul(&nu2), -1.0);
    // H = p + R h (Eq. 7): H_x = p_x + c h_x − s h_y, H_y = p_y + s h_x + c h_y.
    let h = robot.h_p;
    let hx = HalfTan::linear(p_b.x, h.x, -h.y);
    let hy = HalfTan::linear(p_b.y, h.y, h.x);
    let w = robot.weight_b();
    // D·(h − i) × W = (D H_x − D i_x) W_y − (D H_y − D i_y) W_x.
    let rx = hx.mul(&d).combine(1.0, &dix, -1.0);
    let ry = hy.mul(&d).combine(1.0, &diy, -1.0);
    let moment = rx.combine(w.y, &ry, -w.x);
    // + D · r_p δt (Eq. 20)
    moment.combine(1.0, &d, lay.radius * delta_t).coefficients()
}

/// One root of Eq. (31).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// θ = 2 atan(t_θ) in (−π, π] [rad] (Eq. 30).
    pub theta: f64,
    /// The ICR I at that θ, frame b [m]; `None` where L12 ∥ L3.
    pub icr_b: Option<Vector2<f64>>,
}

/// Approach 2's answer at one (p, δt).
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Every real root, sorted by θ.
    pub roots: Vec<Root>,
    /// C_0..C_6 of Eq. (31).
    pub coefficients: [f64; 7],
}

impl Solution {
    /// Index in `roots` of the root nearest to `reference` [rad], if any.
    pub fn nearest(&self, reference: f64) -> Option<usize> {
        super::branch::nearest_angle(self.roots.iter().map(|r| r.theta), reference)
    }
}

/// Relative size below which a leading coefficient counts as zero: the polynomial then has a
/// root at t = ∞, i.e. θ = π, which the half-tangent substitution loses.
const LEADING_ZERO: f64 = 1e-13;

/// Every real θ satisfying Eq. (31) at position `p_b` and tension difference δt.
pub fn solve(
    robot: &Robot,
    p_b: &Vector2<f64>,
    delta_t: f64,
) -> Result<Solution, ArchitectureError> {
    let lay = layout(robot)?;
    let coefficients = polynomial_with(robot, &lay, p_b, delta_t);
    let roots = angles_of(&coefficients)
        .into_iter()
        .map(|theta| Root {
            theta,
            icr_b: icr_with(robot, &lay, p_b, theta),
        })
        .collect();
    Ok(Solution {
        roots,
        coefficients,
    })
}

/// The θ of [`solve`]'s roots alone (sorted, in (−π, π]), without their ICRs: what a
/// workspace map needs, without a heap allocation.
pub fn angles(
    robot: &Robot,
    p_b: &Vector2<f64>,
    delta_t: f64,
) -> Result<Angles, ArchitectureError> {
    let lay = layout(robot)?;
    Ok(angles_of(&polynomial_with(robot, &lay, p_b, delta_t)))
}

/// At most 6 real roots, and θ = π: the angles of one (p, δt), on the stack.
pub type Angles = ArrayVec<f64, 8>;

fn angles_of(coefficients: &[f64; 7]) -> Angles {
    let mut thetas: Angles = roots_of(coefficients)
        .iter()
        .map(|t| 2.0 * t.atan())
        .collect();
    let cmax = coefficients.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    if cmax > 0.0 && coefficients[6].abs() <= LEADING_ZERO * cmax {
        thetas.push(PI);
    }
    thetas.sort_by(f64::total_cmp);
    // `Vec::dedup_by`: each angle against the last one kept.
    let mut kept = Angles::new();
    for t in thetas {
        let duplicate = kept.last().is_some_and(|k| (t - k).abs() < 1e-12);
        if !duplicate {
            kept.push(t);
        }
    }
    kept.into_iter().map(wrap_angle).collect()
}

/// Divides Σ p_i tⁱ (degree `deg`, 3 ≤ `deg` ≤ 6) by (t² + 1): the quotient's coefficients
/// (degree `deg` − 2, the first `deg` − 1 of the array) and the remainder `[r0, r1]`.
fn deflate_unit_circle(p: &[f64], deg: usize) -> ([f64; 5], [f64; 2]) {
    // p_i = q_{i-2} + q_i, from the top down.
    let mut q = [0.0; 5];
    for i in (2..=deg).rev() {
        let above = if i < deg - 1 { q[i] } else { 0.0 };
        q[i - 2] = p[i] - above;
    }
    let r1 = p[1] - if deg > 2 { q[1] } else { 0.0 };
    let r0 = p[0] - q[0];
    (q, [r0, r1])
}

/// Real roots of Σ c_i tⁱ, i = 0..6 (Eq. 31), isolated on the intervals where the polynomial is
/// monotone ([`super::poly_roots`]; the eigenvalues of its companion matrix before), each
/// polished by Newton steps on the undeflated polynomial.
/// Leading coefficients below [`LEADING_ZERO`] (relative) are dropped first.
///
/// **The factor 1 + t².** In D = λ1 μ2 − λ2 μ1 the terms quadratic in (c, s) are
/// (R β) × (R b3) = β × b3, a constant, because λ and μ turn with the MP: D is of degree 1 in
/// (c, s), not 2. Eq. (19)·D is therefore a trigonometric polynomial of degree 2, and written
/// over (1 + t²)³ as in Eq. (31) its numerator always carries the factor (1 + t²), whose roots
/// ±i are never real. We divide it out (checking that the remainder vanishes to 1e-10 relative;
/// if it does not, the full degree-6 polynomial is used) and find the quartic's roots: at most
/// four real roots, in half the work.
pub fn real_roots(c: &[f64; 7]) -> Vec<f64> {
    roots_of(c).to_vec()
}

/// [`real_roots`] on the stack.
fn roots_of(c: &[f64; 7]) -> ArrayVec<f64, 8> {
    let mut out = ArrayVec::new();
    let cmax = c.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if cmax == 0.0 || !cmax.is_finite() {
        return out;
    }
    let mut deg = 6;
    while deg > 0 && c[deg].abs() <= LEADING_ZERO * cmax {
        deg -= 1;
    }
    if deg == 0 {
        return out;
    }
    let mut work = [0.0; 7];
    work[..=deg].copy_from_slice(&c[..=deg]);
    let mut work_deg = deg;
    if deg >= 3 {
        let (q, rem) = deflate_unit_circle(&c[..=deg], deg);
        let q = &q[..deg - 1];
        let qmax = q.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let qdeg_ok = q.last().is_some_and(|l| l.abs() > LEADING_ZERO * qmax);
        if rem[0].abs().max(rem[1].abs()) <= 1e-10 * cmax && qdeg_ok {
            work[..q.len()].copy_from_slice(q);
            work_deg = deg - 2;
        }
    }
    let poly = |t: f64| super::poly_roots::eval(&c[..=deg], t);
    let mut found = [0.0; super::poly_roots::MAX_DEGREE + 2];
    let n = super::poly_roots::push_roots(&work[..=work_deg], &mut found);
    for &root in &found[..n] {
        // Up to three Newton steps on the undeflated polynomial, each kept only if it lowers
        // |p|; the value at the step is the next step's start (it was evaluated twice).
        let mut t = root;
        let (mut p, mut dp) = poly(t);
        for _ in 0..3 {
            if dp == 0.0 {
                break;
            }
            let next = t - p / dp;
            if !next.is_finite() {
                break;
            }
            let (p_next, dp_next) = poly(next);
            if p_next.abs() >= p.abs() {
                break;
            }
            (t, p, dp) = (next, p_next, dp_next);
        }
        out.push(t);
    }
    out.sort_by(f64::total_cmp);
    out
}
