//! Elasto-geometric statics of a spatial robot: where the MP rests when each winch holds an
//! unstretched length.
//!
//! The cables are unilateral springs, t_i = k_i max(ℓ_i − L_i, 0) with ℓ_i the effective
//! length of [`SpatialRobot::effective_length`] (over its pulley, on the drum under `wrap`,
//! plus σ r φ for a loop strand) and L_i what the winch holds; gravity pulls the MP and each
//! loop's load moment m_fr = −r δt its drum (Eq. 9). An equilibrium is a zero of the
//! generalised force over q = (p, ω, φ_1 … φ_L) — P's position, a rotation vector about the
//! current orientation and each drum's angle relative to the support:
//!
//! −∇V = [W(R, t); each drum's Σ (moment arm) t_i + m_fr] = 0,
//!
//! W the wrench of the tensions and gravity about P in frame b
//! ([`SpatialRobot::wrench`]), the moment arms [`SpatialRobot::drum_arm`]. Unlike the
//! geometrico-static problem ([`super::spatial`]), where P is given and the orientation and
//! tensions follow, here the lengths are given and the whole pose follows: it holds for any
//! number of cables, under-constrained or redundant. As every k_i → ∞ with L_i the geometric
//! lengths at a geometrico-static equilibrium, this equilibrium tends to that one (the MP sags
//! by t/k): `tests/elastic.rs` checks it at k = 1e9 N/m.
//!
//! Solved by Levenberg–Marquardt (the `levenberg-marquardt` crate) on the generalised force,
//! its Jacobian by central differences (step 1e-7 in each coordinate), the orientation
//! exp([ω]×) R_0 about the start's; the cables as bilateral springs over an active set (a cable
//! in compression dropped, a dropped one stretched taken back). Stability: the Jacobian's
//! symmetric part positive definite (as [`SpatialRobot::classify`] decides it for the
//! geometric statics).
//!
//! A planar robot takes it as its lift into z = 0 ([`SpatialRobot::lift`],
//! [`SpatialRobot::planar`]): q and the force then keep the plane's coordinates (p's x and y,
//! ω's z, the drums' angles), so that its stability is the plane's (`tests/held_planar.rs`
//! checks the stiff limit against Approach 1).

use crate::model::spatial::{SpatialRobot, exp_so3};
use crate::model::{ContactModel, Loads};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned, Rotation3, Vector3};

/// Levenberg–Marquardt's patience (evaluations at most, times the unknowns + 1).
const MAX_ITERATIONS: usize = 100;
/// The central differences' step in each coordinate [m, rad].
const STEP: f64 = 1e-7;

/// A configuration of the spatial MP: P (frame b), ^bR_p, the drums' angles [m, –, rad].
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    pub p_b: Vector3<f64>,
    pub rot_bp: Rotation3<f64>,
    pub phi: Vec<f64>,
}

/// An equilibrium of the elasto-geometric statics.
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticEquilibrium {
    pub pose: Pose,
    /// t_i = k_i max(ℓ_i − L_i, 0) [N].
    pub tensions: Vec<f64>,
    /// ‖generalised force‖ at the end [N and N·m mixed].
    pub residual: f64,
    /// The force's evaluations (Levenberg–Marquardt's count, over every active set tried).
    pub iterations: usize,
    /// The Jacobian's symmetric part positive definite.
    pub stable: bool,
    /// Cables without tension, by name.
    pub slack: Vec<String>,
}

/// Why the elasto-geometric statics has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ElasticError {
    #[error("{what}: {expected} values expected, {got} given")]
    Length {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("a cable's line of action is undefined near the pose (a strand with no tangent line)")]
    Undefined,
    #[error(
        "the elasto-geometric statics did not converge in {iterations} evaluations \
         (residual {residual:.3e})"
    )]
    NotConverged { iterations: usize, residual: f64 },
    #[error("which cables are slack did not settle in {tries} solves")]
    SlackSet { tries: usize },
}

/// The problem's data: the robot, its contact model, the winches' lengths, the load moments
/// and which cables act (the active set: the others carry nothing).
struct Springs<'a> {
    robot: &'a SpatialRobot,
    contact: ContactModel,
    rest: &'a [f64],
    m_fr: Vec<f64>,
    active: Vec<bool>,
    /// The coordinates of q the MP moves in ([`coordinates`]).
    keep: Vec<usize>,
}

/// Each cable's stretch ℓ_i − L_i at `pose` [m].
fn stretches(s: &Springs, pose: &Pose) -> Option<Vec<f64>> {
    let lines = s.robot.lines(s.contact, &pose.p_b, &pose.rot_bp)?;
    Some(
        lines
            .iter()
            .enumerate()
            .map(|(i, l)| s.robot.effective_length(i, l, &pose.phi) - s.rest[i])
            .collect(),
    )
}

/// The coordinates of q = (p, ω, φ) the MP moves in: all 6 + L, or for a planar robot
/// ([`SpatialRobot::planar`]) p's x and y, ω's z and the drums' angles (the rows of the
/// generalised force kept are the same: the others vanish in the plane).
fn coordinates(robot: &SpatialRobot) -> Vec<usize> {
    let mut keep = robot.wrench_rows().to_vec();
    keep.extend(6..6 + robot.loops.len());
    keep
}

/// The generalised force's negative (∇V) at `pose` in the MP's coordinates
/// ([`coordinates`]) and the tensions there ([`SpatialRobot::spring_force`]): t_i = k_i (ℓ_i −
/// L_i) for an active cable (a bilateral spring, so that the force is smooth), 0 otherwise.
fn gradient(s: &Springs, pose: &Pose) -> Option<(DVector<f64>, Vec<f64>)> {
    let (g, t) = full_gradient(s, pose)?;
    if !s.robot.planar {
        return Some((g, t));
    }
    Some((
        DVector::from_iterator(s.keep.len(), s.keep.iter().map(|&k| g[k])),
        t,
    ))
}

/// [`gradient`] over every coordinate of q.
fn full_gradient(s: &Springs, pose: &Pose) -> Option<(DVector<f64>, Vec<f64>)> {
    let spring = |i: usize, stretch: f64| {
        if s.active[i] {
            s.robot.cables[i].stiffness_at(s.rest[i]) * stretch
        } else {
            0.0
        }
    };
    let (p_b, rot, phi) = (&pose.p_b, &pose.rot_bp, &pose.phi);
    s.robot
        .spring_force(s.contact, p_b, rot, phi, s.rest, &s.m_fr, spring)
}

/// The equilibrium the MP reaches from `start` with the winches holding `rest` [m] (scene
/// order) under the loops' `loads`, the drums' angles relative to the support.
///
/// Levenberg–Marquardt on the active set's bilateral springs (every cable at first); where an
/// active cable ends in compression the most compressed is dropped, and where a dropped one
/// ends stretched it is taken back, and the pose solved again (at most twice the cables'
/// number of times). Each solve converges when the generalised force is below 1e-9 of the
/// weight and the tensions' sum (plus the rounding of k ℓ). Start near the answer (a previous
/// pose, the geometric statics): with very stiff cables (1e9 N/m) a start millimetres away
/// may not converge.
pub fn equilibrium(
    robot: &SpatialRobot,
    contact: ContactModel,
    rest: &[f64],
    loads: &Loads,
    start: &Pose,
) -> Result<ElasticEquilibrium, ElasticError> {
    let (n_cables, n_loops) = (robot.cables.len(), robot.loops.len());
    if rest.len() != n_cables {
        return Err(ElasticError::Length {
            what: "unstretched lengths",
            expected: n_cables,
            got: rest.len(),
        });
    }
    if start.phi.len() != n_loops {
        return Err(ElasticError::Length {
            what: "drum angles",
            expected: n_loops,
            got: start.phi.len(),
        });
    }
    let m_fr = robot
        .loops
        .iter()
        .enumerate()
        .map(|(j, lp)| -lp.radius * loads.of(j))
        .collect();
    let mut springs = Springs {
        robot,
        contact,
        rest,
        m_fr,
        active: vec![true; n_cables],
        keep: coordinates(robot),
    };
    let mut pose = start.clone();
    let mut iterations = 0;
    for _ in 0..=2 * n_cables {
        let (solved, used) = solve_active(&springs, &pose)?;
        iterations += used;
        pose = solved;
        let (_, tensions) = gradient(&springs, &pose).ok_or(ElasticError::Undefined)?;
        let stretch = stretches(&springs, &pose).ok_or(ElasticError::Undefined)?;
        let compressed = (0..n_cables)
            .filter(|&i| springs.active[i] && tensions[i] < 0.0)
            .min_by(|&i, &j| tensions[i].total_cmp(&tensions[j]));
        let stretched = (0..n_cables).find(|&i| !springs.active[i] && stretch[i] > 0.0);
        match (compressed, stretched) {
            (Some(i), _) => springs.active[i] = false,
            (None, Some(i)) => springs.active[i] = true,
            (None, None) => return finish(&springs, pose, iterations),
        }
    }
    Err(ElasticError::SlackSet {
        tries: 2 * n_cables + 1,
    })
}

/// Two equilibria closer than this in P [m], in orientation and in every drum angle [rad] are
/// one.
pub const SAME_POSE: f64 = 1e-6;

/// The starts of [`equilibria`]'s default covering: orientations over SO(3) in space (as the
/// geometric statics' [`super::spatial::SEEDS`]), turns about z in the plane.
pub fn default_seeds(robot: &SpatialRobot) -> usize {
    if robot.planar {
        36
    } else {
        super::spatial::SEEDS
    }
}

/// Every equilibrium found from a covering of starts with P at `p_b` and the drums at their
/// reference: `seeds` orientations spread over SO(3) ([`super::spatial::covering`]), or for
/// a planar robot `seeds` turns about z spread over a whole turn; each start solved as
/// [`equilibrium`] does, those that converge kept once ([`SAME_POSE`]), sorted by the angle
/// from `rot_bp` (the desired orientation) and then by the distance from `p_b`. Starts that do
/// not converge (a pose far from any rest, or one from which no active set settles) are
/// dropped; like the geometric statics' covering, completeness is not proven
/// (`tests/held.rs` compares with a covering four times denser).
pub fn equilibria(
    robot: &SpatialRobot,
    contact: ContactModel,
    rest: &[f64],
    loads: &Loads,
    (p_b, rot_bp): (&Vector3<f64>, &Rotation3<f64>),
    seeds: usize,
) -> Vec<ElasticEquilibrium> {
    let starts: Vec<Rotation3<f64>> = if robot.planar {
        (0..seeds)
            .map(|k| {
                let turn = std::f64::consts::TAU * k as f64 / seeds as f64;
                Rotation3::from_axis_angle(&Vector3::z_axis(), turn) * rot_bp
            })
            .collect()
    } else {
        super::spatial::covering(seeds)
            .iter()
            .map(|q| q.to_rotation_matrix() * rot_bp)
            .collect()
    };
    let mut found: Vec<ElasticEquilibrium> = Vec::new();
    for rot in starts {
        let start = Pose {
            p_b: *p_b,
            rot_bp: rot,
            phi: vec![0.0; robot.loops.len()],
        };
        let Ok(e) = equilibrium(robot, contact, rest, loads, &start) else {
            continue;
        };
        let same = |f: &ElasticEquilibrium| {
            (f.pose.p_b - e.pose.p_b).norm() < SAME_POSE
                && super::spatial::angle_between(&f.pose.rot_bp, &e.pose.rot_bp) < SAME_POSE
                && (f.pose.phi.iter().zip(&e.pose.phi)).all(|(a, b)| (a - b).abs() < SAME_POSE)
        };
        if !found.iter().any(same) {
            found.push(e);
        }
    }
    let key = |e: &ElasticEquilibrium| {
        (
            super::spatial::angle_between(&e.pose.rot_bp, rot_bp),
            (e.pose.p_b - p_b).norm(),
        )
    };
    found.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.total_cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    found
}

/// The zero of the generalised force as a least-squares problem over x, the MP's coordinates
/// ([`coordinates`]) of q = (p, ω, φ), the orientation exp([ω]×) R_0 about the start's R_0
/// (the other coordinates, in the plane, stay the start's).
struct Problem<'a, 'b> {
    springs: &'a Springs<'b>,
    rot0: Rotation3<f64>,
    /// q at the start: (p, 0, φ).
    q0: DVector<f64>,
    /// The MP's coordinates (`springs.keep`).
    x: DVector<f64>,
}

impl<'a, 'b> Problem<'a, 'b> {
    /// x = (p, 0, φ) about `pose`'s orientation, in the MP's coordinates.
    fn at(springs: &'a Springs<'b>, pose: &Pose) -> Self {
        let mut q0 = DVector::zeros(6 + pose.phi.len());
        q0.fixed_rows_mut::<3>(0).copy_from(&pose.p_b);
        for (j, f) in pose.phi.iter().enumerate() {
            q0[6 + j] = *f;
        }
        let keep = &springs.keep;
        let x = DVector::from_iterator(keep.len(), keep.iter().map(|&k| q0[k]));
        Self {
            springs,
            rot0: pose.rot_bp,
            q0,
            x,
        }
    }

    fn pose(&self, x: &DVector<f64>) -> Pose {
        let mut q = self.q0.clone();
        for (&k, v) in self.springs.keep.iter().zip(x.iter()) {
            q[k] = *v;
        }
        Pose {
            p_b: Vector3::new(q[0], q[1], q[2]),
            rot_bp: exp_so3(&Vector3::new(q[3], q[4], q[5])) * self.rot0,
            phi: q.as_slice()[6..].to_vec(),
        }
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, '_> {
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
        gradient(self.springs, &self.pose(&self.x)).map(|(g, _)| g)
    }

    /// Central differences, step [`STEP`] in each coordinate.
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let n = self.x.len();
        let mut jac = DMatrix::zeros(n, n);
        for k in 0..n {
            let mut x = self.x.clone();
            x[k] += STEP;
            let (gp, _) = gradient(self.springs, &self.pose(&x))?;
            x[k] -= 2.0 * STEP;
            let (gm, _) = gradient(self.springs, &self.pose(&x))?;
            jac.set_column(k, &((gp - gm) / (2.0 * STEP)));
        }
        Some(jac)
    }
}

/// How small the generalised force must end: 1e-9 of the weight and the tensions' sum, plus
/// what rounding the lengths leaves in the tensions, Σ k_i 4 ε ℓ_i (1.3e-6 N a cable of
/// 1e9 N/m and 1.5 m).
fn tolerance(s: &Springs, pose: &Pose, tensions: &[f64]) -> Result<f64, ElasticError> {
    let weight = s.robot.weight_b().norm();
    let stretch = stretches(s, pose).ok_or(ElasticError::Undefined)?;
    let rounding: f64 = (0..tensions.len())
        .map(|i| {
            s.robot.cables[i].stiffness_at(s.rest[i])
                * 4.0
                * f64::EPSILON
                * (stretch[i] + s.rest[i]).abs()
        })
        .sum();
    Ok(1e-9 * (weight + tensions.iter().map(|x| x.abs()).sum::<f64>()).max(1.0) + rounding)
}

/// Levenberg–Marquardt from `start` on the active set of `s` (tolerances near machine
/// precision): the pose and the evaluations used; an error unless the generalised force ends
/// within [`tolerance`].
fn solve_active(s: &Springs, start: &Pose) -> Result<(Pose, usize), ElasticError> {
    let problem = Problem::at(s, start);
    let (done, report) = LevenbergMarquardt::new()
        .with_ftol(1e-15)
        .with_xtol(1e-15)
        .with_gtol(1e-15)
        .with_patience(MAX_ITERATIONS)
        .minimize(problem);
    let pose = done.pose(&done.x);
    let (g, tensions) = gradient(s, &pose).ok_or(ElasticError::Undefined)?;
    if g.norm() > tolerance(s, &pose, &tensions)? {
        return Err(ElasticError::NotConverged {
            iterations: report.number_of_evaluations,
            residual: g.norm(),
        });
    }
    Ok((pose, report.number_of_evaluations))
}

/// The equilibrium's record at `pose`: tensions, residual, stability and the slack cables.
fn finish(s: &Springs, pose: Pose, iterations: usize) -> Result<ElasticEquilibrium, ElasticError> {
    let (g, tensions) = gradient(s, &pose).ok_or(ElasticError::Undefined)?;
    let jac = Problem::at(s, &pose)
        .jacobian()
        .ok_or(ElasticError::Undefined)?;
    let sym = (&jac + jac.transpose()) * 0.5;
    let eig = sym.symmetric_eigenvalues();
    let scale = eig.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
    let slack = s
        .robot
        .cables
        .iter()
        .zip(&tensions)
        .filter(|(_, t)| **t <= 0.0)
        .map(|(c, _)| c.name.clone())
        .collect();
    Ok(ElasticEquilibrium {
        pose,
        residual: g.norm(),
        iterations,
        stable: eig.min() > 1e-9 * scale,
        slack,
        tensions,
    })
}
