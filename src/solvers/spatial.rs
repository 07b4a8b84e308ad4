//! The spatial statics: every equilibrium of the MP over SO(3) at a given P and δt.
//!
//! **Unknowns and equations** ([`crate::model::spatial`]): the orientation R (3 parameters) and
//! the free tensions τ (every cable but the loops' second strands, whose tension follows from
//! the drum's balance about its axis: t_first + δt in the drum's plane and with fixed anchors);
//! W(R, t) = 0 gives 6 equations, affine in τ at a fixed R.
//!
//! **Global search.** No elimination method is known to us for this problem with drums, so the
//! search is a covering: [`SEEDS`] orientations spread evenly over SO(3) (a super-Fibonacci
//! spiral of unit quaternions, Alexa 2022, `w ≥ 0` so that each rotation appears once). From
//! each, the tensions start at the least-squares solution of W(R_seed, τ) = 0 (linear in τ),
//! then a Gauss–Newton iteration on (ω, τ) — R = exp([ω]×) R, Jacobian analytic in τ and by
//! forward differences in ω, a least-squares step by SVD (the 6 × (3 + m − L) system is square
//! when m = 3 + L and consistent but over-determined for a planar robot), halved while it does
//! not reduce |W| — runs to machine precision. Converged orientations closer than
//! [`SAME_ROTATION`] are one equilibrium. A seed whose iterate comes within
//! [`CAPTURED`] of an equilibrium already found stops early: it would only find it again.
//!
//! **Completeness** is what a covering cannot prove; `tests/spatial.rs` compares the
//! equilibria found with [`SEEDS`] seeds with those of a covering 16 times denser on random
//! designs, and the planar robot seen in 3-D with Approach 1's bracketing (every root).
//!
//! Approach 2 (the ICR) has no spatial counterpart in the paper: it stays planar.

use crate::model::spatial::{SpatialLine, SpatialRobot, column, exp_so3};
use crate::model::{ContactModel, Loads};
use nalgebra::{Matrix6, Matrix6x3, Rotation3, SMatrix, SVector, UnitQuaternion, Vector3, Vector6};

/// Seed orientations of the covering of SO(3).
pub const SEEDS: usize = 64;

/// Two equilibria whose orientations differ by less than this angle are one [rad].
pub const SAME_ROTATION: f64 = 1e-7;

/// A seed whose iterate is this close to a found equilibrium (angle, after two steps) stops.
pub const CAPTURED: f64 = 1e-4;

/// One equilibrium of the spatial MP.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialEquilibrium {
    /// ^bR_p.
    pub rot_bp: Rotation3<f64>,
    /// Cable tensions in scene order [N].
    pub tensions: Vec<f64>,
    /// Lengths from the exit A_i to the pull point X_i in scene order [m]: |A_i − X_i|, or with
    /// a pulley its wrapped arc and the free span from its tangent point.
    pub lengths: Vec<f64>,
    /// |W| at the solution [N, N·m].
    pub residual: f64,
    /// Every tension positive.
    pub taut: bool,
    /// ∇²V positive definite ([`SpatialRobot::classify`]).
    pub stable: bool,
    /// Smallest eigenvalue of ∇²V.
    pub hessian_min_eig: f64,
}

impl SpatialEquilibrium {
    /// Taut and stable.
    pub fn physical(&self) -> bool {
        self.taut && self.stable
    }

    /// Names of the cables whose tension is not positive.
    pub fn slack(&self, robot: &SpatialRobot) -> Vec<String> {
        self.tensions
            .iter()
            .zip(&robot.cables)
            .filter(|(t, _)| **t <= 0.0)
            .map(|(_, c)| c.name.clone())
            .collect()
    }

    /// The orientation as a unit quaternion.
    pub fn quaternion(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_rotation_matrix(&self.rot_bp)
    }
}

/// The super-Fibonacci spiral of `n` unit quaternions (Alexa, CVPR 2022), each turned into the
/// hemisphere w ≥ 0.
pub fn covering(n: usize) -> Vec<UnitQuaternion<f64>> {
    let phi = std::f64::consts::SQRT_2;
    let psi = 1.533_751_168_755_204_3;
    (0..n)
        .map(|i| {
            let s = i as f64 + 0.5;
            let r = (s / n as f64).sqrt();
            let big_r = (1.0 - s / n as f64).sqrt();
            let alpha = 2.0 * std::f64::consts::PI * s / phi;
            let beta = 2.0 * std::f64::consts::PI * s / psi;
            let q = nalgebra::Quaternion::new(
                big_r * beta.cos(),
                r * alpha.sin(),
                r * alpha.cos(),
                big_r * beta.sin(),
            );
            let q = if q.w < 0.0 { -q } else { q };
            UnitQuaternion::from_quaternion(q)
        })
        .collect()
}

/// The statics' unknown tensions: every cable but the loops' second strands, whose tension
/// follows from the drum's balance, t_second = α t_first + β at a pose (`coefficients`).
struct Unknowns {
    free: Vec<usize>,
    /// For each cable: the index into `free` of the unknown it follows (its own, or its loop's
    /// first strand's).
    column: Vec<usize>,
    loads: Loads,
}

impl Unknowns {
    fn new(robot: &SpatialRobot, loads: &Loads) -> Self {
        let free = robot.unknown_cables();
        let at = |c: usize| free.iter().position(|&f| f == c).unwrap_or(0);
        let column = (0..robot.cables.len())
            .map(|i| match robot.loop_of(i) {
                Some((j, 1)) => at(robot.loops[j].strands[0]),
                _ => at(i),
            })
            .collect();
        Self {
            free,
            column,
            loads: loads.clone(),
        }
    }

    /// t_i = α_i τ_column(i) + β_i for each cable at this pose: (1, 0) for an unknown; for a
    /// second strand the drum's balance about its axis, c_1 t_1 + c_2 t_2 = r δt (c the
    /// strands' moment arms, [`SpatialRobot::drum_arm`]): (−c_1/c_2, r δt/c_2), which is
    /// (1, δt) with fixed anchors, δt the loop's own. `None` where c_2 vanishes.
    fn coefficients(
        &self,
        robot: &SpatialRobot,
        contact: ContactModel,
        lines: &[SpatialLine],
        p_b: &Vector3<f64>,
        rot: &Rotation3<f64>,
    ) -> Option<Vec<(f64, f64)>> {
        (0..robot.cables.len())
            .map(|i| match robot.loop_of(i) {
                Some((j, 1)) => {
                    let lp = &robot.loops[j];
                    let first = lp.strands[0];
                    let c1 = robot.drum_arm(contact, j, 0, &lines[first], p_b, rot);
                    let c2 = robot.drum_arm(contact, j, 1, &lines[i], p_b, rot);
                    (c2 != 0.0).then(|| (-c1 / c2, lp.radius * self.loads.of(j) / c2))
                }
                _ => Some((1.0, 0.0)),
            })
            .collect()
    }
}

/// At most this many unknown tensions (the scene's rule: cables − loops ≤ 3).
const MAX_FREE: usize = 3;

/// The geometrico-static search takes under-constrained robots with at most 3 unknown tensions
/// (cables = loops + 3 at most): at a given P the orientation follows from the balance. A
/// determined or redundant robot's winches fix the whole pose: its statics is the tension
/// distribution and the elasto-geometric statics (`cableloop solve`).
pub fn check_architecture(robot: &SpatialRobot) -> Result<(), super::ArchitectureError> {
    let class = robot.class();
    if class.fixes_pose() {
        let (m, l) = (robot.cables.len(), robot.loops.len());
        return Err(super::ArchitectureError {
            approach: "the geometrico-static search over SO(3)",
            reason: format!(
                "it takes under-constrained robots (at most 3 + loops cables); this one is \
                 {class}: {m} cables and {l} loop(s), {} holding the MP's 6 degrees of freedom, \
                 so its winches fix the pose. `cableloop solve` gives its tension distribution \
                 and elasto-geometric statics, `cableloop run` the MP held at each via point \
                 (statics and simulation), `cableloop map` its wrench-feasible workspace; \
                 simulate, modes, compensate and optimize take under-constrained robots so far",
                m - l
            ),
        });
    }
    let unknowns = robot.unknown_cables().len();
    if unknowns > MAX_FREE {
        let (m, l) = (robot.cables.len(), robot.loops.len());
        return Err(super::ArchitectureError {
            approach: "the geometrico-static search over SO(3)",
            reason: format!(
                "{m} cables and {l} loop(s) leave {unknowns} unknown tensions at a given P; the \
                 search solves for at most 3 with the orientation (cables = 3 + loops), and \
                 with {} holding the MP's 6 degrees of freedom its winches do not fix the pose \
                 either: no statics takes this robot yet",
                m - l
            ),
        });
    }
    Ok(())
}

/// The lines at a pose and W's affine form in τ there: its Jacobian (columns past the
/// unknowns' count are zero), W at τ = 0, and each cable's (α, β); `None` where a line is
/// undefined.
#[allow(clippy::type_complexity)]
fn affine(
    robot: &SpatialRobot,
    contact: ContactModel,
    unknowns: &Unknowns,
    p_b: &Vector3<f64>,
    rot: &Rotation3<f64>,
) -> Option<(
    Matrix6x3<f64>,
    Vector6<f64>,
    Vec<(f64, f64)>,
    Vec<SpatialLine>,
)> {
    let lines = robot.lines(contact, p_b, rot)?;
    let coef = unknowns.coefficients(robot, contact, &lines, p_b, rot)?;
    let mut a = Matrix6x3::zeros();
    let mut b = robot.gravity_wrench(rot);
    for (i, line) in lines.iter().enumerate() {
        let (alpha, beta) = coef[i];
        let col = column(line);
        let mut ak = a.column_mut(unknowns.column[i]);
        ak += col * alpha;
        b += col * beta;
    }
    Some((a, b, coef, lines))
}

/// W's Jacobian in τ and W at τ = 0 ([`affine`]).
fn linear_part(
    robot: &SpatialRobot,
    contact: ContactModel,
    unknowns: &Unknowns,
    p_b: &Vector3<f64>,
    rot: &Rotation3<f64>,
) -> Option<(Matrix6x3<f64>, Vector6<f64>)> {
    affine(robot, contact, unknowns, p_b, rot).map(|(a, b, _, _)| (a, b))
}

fn residual(
    robot: &SpatialRobot,
    contact: ContactModel,
    unknowns: &Unknowns,
    p_b: &Vector3<f64>,
    rot: &Rotation3<f64>,
    tau: &Vector3<f64>,
) -> Option<Vector6<f64>> {
    let (a, b) = linear_part(robot, contact, unknowns, p_b, rot)?;
    Some(a * tau + b)
}

/// The least-squares solution of J x = r by the normal equations (Cholesky), the unknowns past
/// `n` held at zero; `None` when JᵀJ is singular.
fn least_squares<const C: usize>(
    jac: &SMatrix<f64, 6, C>,
    r: &Vector6<f64>,
    n: usize,
) -> Option<SVector<f64, C>> {
    let mut normal = jac.transpose() * jac;
    for k in n..C {
        normal[(k, k)] = 1.0;
    }
    let rhs = jac.transpose() * r;
    normal.cholesky().map(|c| c.solve(&rhs))
}

/// Gauss–Newton from `(rot, tau)`: the converged pose and tensions, or `None` (no convergence,
/// an undefined line, or captured by one of `found`).
fn polish(
    robot: &SpatialRobot,
    contact: ContactModel,
    unknowns: &Unknowns,
    p_b: &Vector3<f64>,
    mut rot: Rotation3<f64>,
    mut tau: Vector3<f64>,
    found: &[SpatialEquilibrium],
) -> Option<(Rotation3<f64>, Vector3<f64>, f64)> {
    let nf = unknowns.free.len();
    let scale = robot.weight_b().norm().max(f64::MIN_POSITIVE);
    let mut f = residual(robot, contact, unknowns, p_b, &rot, &tau)?;
    let mut small_steps = 0;
    for iter in 0..60 {
        let (a, _) = linear_part(robot, contact, unknowns, p_b, &rot)?;
        let mut jac = Matrix6::zeros();
        let h = 1e-7;
        for k in 0..3 {
            let mut w = Vector3::zeros();
            w[k] = h;
            let fk = residual(robot, contact, unknowns, p_b, &(exp_so3(&w) * rot), &tau)?;
            jac.set_column(k, &((fk - f) / h));
        }
        jac.fixed_view_mut::<6, 3>(0, 3).copy_from(&a);
        let step = least_squares(&jac, &(-f), 3 + nf)?;
        // Halve the step while it does not reduce |W|.
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..12 {
            let omega = Vector3::new(step[0], step[1], step[2]) * lambda;
            let r2 = exp_so3(&omega) * rot;
            let t2 = tau + Vector3::new(step[3], step[4], step[5]) * lambda;
            if let Some(f2) = residual(robot, contact, unknowns, p_b, &r2, &t2)
                && f2.norm() < f.norm()
            {
                accepted = Some((r2, t2, f2, omega.norm()));
                break;
            }
            lambda *= 0.5;
        }
        let Some((r2, t2, f2, moved)) = accepted else {
            // No step reduces |W|: converged if it is at rounding level.
            return (f.norm() <= 1e-9 * scale).then_some((rot, tau, f.norm()));
        };
        rot = r2;
        tau = t2;
        f = f2;
        if moved < 1e-15 || f.norm() <= 1e-14 * scale {
            small_steps += 1;
            if small_steps >= 2 {
                break;
            }
        }
        if iter >= 2
            && found
                .iter()
                .any(|e| angle_between(&e.rot_bp, &rot) < CAPTURED)
        {
            return None;
        }
    }
    (f.norm() <= 1e-9 * scale).then_some((rot, tau, f.norm()))
}

/// The angle of the rotation R_a R_bᵀ [rad], in [0, π].
pub fn angle_between(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    rotation_angle(&(a * b.inverse()))
}

/// `rot` as a unit quaternion [w, x, y, z], the sign with w ≥ 0 (`solve`'s `quaternion`).
pub fn quaternion_wxyz(rot: &Rotation3<f64>) -> [f64; 4] {
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(rot);
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.w, s * q.i, s * q.j, s * q.k]
}

/// The rotation vector of `r` (its axis times its angle in [0, π], frame of `r`) [rad], through
/// the unit quaternion, whose angle is atan2(|v|, |w|): nalgebra's `Rotation3::scaled_axis`
/// takes the angle from acos of the trace, which returns NaN when rounding puts the trace above
/// 3 and zero for angles below about 1e-8 (a tilt of 1e-7 N of δt was reported as NaN).
pub fn rotation_vector(r: &Rotation3<f64>) -> Vector3<f64> {
    nalgebra::UnitQuaternion::from_rotation_matrix(r).scaled_axis()
}

/// The angle of `r` in [0, π] [rad], as atan2(sin, cos): sin from the skew part (|vee(R − Rᵀ)|/2)
/// and cos from the trace, accurate at every angle (acos of the trace alone loses half the
/// digits near 0 and returns NaN when rounding puts the trace above 3).
pub fn rotation_angle(r: &Rotation3<f64>) -> f64 {
    let m = r.matrix();
    let sin = 0.5
        * Vector3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        )
        .norm();
    let cos = 0.5 * (m.trace() - 1.0);
    sin.atan2(cos)
}

/// Every equilibrium at P = `p_b` with loop tension difference `delta_t` (every loop) under
/// `contact`, from [`SEEDS`] seeds; sorted by rotation angle from the identity.
pub fn solve(
    robot: &SpatialRobot,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    delta_t: f64,
) -> Vec<SpatialEquilibrium> {
    solve_loaded(robot, contact, p_b, &Loads::every(delta_t))
}

/// [`solve`] with each loop's own δt (`loads`, one value for every loop or one per loop).
pub fn solve_loaded(
    robot: &SpatialRobot,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    loads: &Loads,
) -> Vec<SpatialEquilibrium> {
    solve_seeded(robot, contact, p_b, loads, SEEDS)
}

/// [`solve`] with `seeds` seed orientations (the completeness test's denser covering).
pub fn solve_seeded(
    robot: &SpatialRobot,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    loads: &Loads,
    seeds: usize,
) -> Vec<SpatialEquilibrium> {
    let unknowns = Unknowns::new(robot, loads);
    if unknowns.free.is_empty() || unknowns.free.len() > MAX_FREE {
        // Not a determined problem (the scene's rules refuse such robots).
        return Vec::new();
    }
    let mut found: Vec<SpatialEquilibrium> = Vec::new();
    for q in covering(seeds) {
        let rot = q.to_rotation_matrix();
        let Some((a, b)) = linear_part(robot, contact, &unknowns, p_b, &rot) else {
            continue;
        };
        let Some(tau) = least_squares(&a, &(-b), unknowns.free.len()) else {
            continue;
        };
        let Some((rot, tau, res)) = polish(robot, contact, &unknowns, p_b, rot, tau, &found) else {
            continue;
        };
        if found
            .iter()
            .any(|e| angle_between(&e.rot_bp, &rot) < SAME_ROTATION)
        {
            continue;
        }
        if let Some(e) = equilibrium(robot, contact, &unknowns, p_b, rot, &tau, res) {
            found.push(e);
        }
    }
    found.sort_by(|a, b| rotation_angle(&a.rot_bp).total_cmp(&rotation_angle(&b.rot_bp)));
    found
}

/// The equilibrium at a converged `(rot, tau)`: every tension, length and the stability.
fn equilibrium(
    robot: &SpatialRobot,
    contact: ContactModel,
    unknowns: &Unknowns,
    p_b: &Vector3<f64>,
    rot: Rotation3<f64>,
    tau: &Vector3<f64>,
    residual: f64,
) -> Option<SpatialEquilibrium> {
    let (_, _, coef, lines) = affine(robot, contact, unknowns, p_b, &rot)?;
    let tensions: Vec<f64> = coef
        .iter()
        .zip(&unknowns.column)
        .map(|(&(alpha, beta), &k)| alpha * tau[k] + beta)
        .collect();
    let (hessian_min_eig, stable) = robot
        .classify(contact, p_b, &rot, &tensions)
        .unwrap_or((f64::NAN, false));
    Some(SpatialEquilibrium {
        rot_bp: rot,
        taut: tensions.iter().all(|t| *t > 0.0),
        lengths: lines.iter().map(|l| l.pulley_arc + l.free_length).collect(),
        tensions,
        residual,
        stable,
        hessian_min_eig,
    })
}

/// The physical equilibrium on the branch through `from` (a nearby pose's orientation, e.g. the
/// previous sample's along a path): Gauss–Newton from `from` alone, which is kept when it
/// converges to a physical equilibrium; otherwise (no convergence, or a slack or unstable
/// one) the whole covering ([`solve_loaded`]) and the physical equilibrium nearest `from`
/// ([`physical`]). Along a finely sampled path this is the continuation of the branch at a
/// fraction of the covering's cost; where the local iterate reaches a physical equilibrium
/// that is not the nearest one (the covering would pick another), the two differ — `tests/
/// optimize.rs` compares this branch with the covering's along the paths of the scenes.
pub fn follow(
    robot: &SpatialRobot,
    contact: ContactModel,
    p_b: &Vector3<f64>,
    loads: &Loads,
    from: &Rotation3<f64>,
) -> Option<SpatialEquilibrium> {
    let unknowns = Unknowns::new(robot, loads);
    if unknowns.free.is_empty() || unknowns.free.len() > MAX_FREE {
        return None;
    }
    let local = linear_part(robot, contact, &unknowns, p_b, from)
        .and_then(|(a, b)| least_squares(&a, &(-b), unknowns.free.len()))
        .and_then(|tau| polish(robot, contact, &unknowns, p_b, *from, tau, &[]))
        .and_then(|(rot, tau, res)| equilibrium(robot, contact, &unknowns, p_b, rot, &tau, res));
    match local {
        Some(e) if e.physical() => Some(e),
        _ => physical(&solve_loaded(robot, contact, p_b, loads), from).cloned(),
    }
}

/// The physical equilibrium: taut and stable, the one nearest `reference` (the identity for the
/// natural pose, the natural pose for a loaded one).
pub fn physical<'a>(
    eqs: &'a [SpatialEquilibrium],
    reference: &Rotation3<f64>,
) -> Option<&'a SpatialEquilibrium> {
    eqs.iter().filter(|e| e.physical()).min_by(|a, b| {
        angle_between(&a.rot_bp, reference).total_cmp(&angle_between(&b.rot_bp, reference))
    })
}

/// Roll, pitch and yaw [rad]: R = R_z(yaw) R_y(pitch) R_x(roll), i.e. rotations about the fixed
/// x, y and z axes applied in that order.
pub fn rpy(rot: &Rotation3<f64>) -> [f64; 3] {
    let (roll, pitch, yaw) = rot.euler_angles();
    [roll, pitch, yaw]
}
