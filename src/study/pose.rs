//! One pose: every equilibrium (Approach 1, with fixed anchors or on the drum), every root
//! (Approach 2), and the physical branch.

use crate::model::angle_diff;
use crate::model::{ContactModel, Robot};
use crate::solvers::approach1::{self, Equilibrium};
use crate::solvers::{ArchitectureError, approach2, branch};
use nalgebra::Vector2;

/// Approach 1 (under one contact model) and Approach 2 at one position of P and one δt, with
/// the branch chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseAnswer {
    /// Position of P, frame b [m].
    pub p_b: Vector2<f64>,
    /// Loop tension difference [N].
    pub delta_t: f64,
    /// The statics model of `equilibria`: the paper's fixed anchors, or the drum (`wrap`).
    pub contact: ContactModel,
    /// Strands with no tangent line for some orientation at this P (drum model only; see
    /// [`Robot::no_tangent`]): the model has no equilibrium at those orientations.
    pub no_tangent: Vec<String>,
    /// Every equilibrium of Approach 1, sorted by θ.
    pub equilibria: Vec<Equilibrium>,
    /// Index in `equilibria` of the physical (taut, stable) one on the followed branch.
    pub physical: Option<usize>,
    /// Where no equilibrium is physical: index of the one the branch would need (see
    /// [`branch::would_be`]), whose negative tensions name the slack cables.
    pub would_be: Option<usize>,
    /// Where no equilibrium is physical: the cables the branch would need in compression.
    pub slack: Vec<String>,
    /// Approach 2's roots; `None` when the robot is not one Approach 2 handles.
    pub approach2: Option<approach2::Solution>,
    /// Index in `approach2.roots` of the root on the same branch.
    pub root2: Option<usize>,
}

impl PoseAnswer {
    /// Approach 1's physical equilibrium.
    pub fn equilibrium(&self) -> Option<&Equilibrium> {
        self.physical.map(|k| &self.equilibria[k])
    }

    /// The physical equilibrium, or where there is none the one the branch would need.
    pub fn branch_equilibrium(&self) -> Option<&Equilibrium> {
        self.physical.or(self.would_be).map(|k| &self.equilibria[k])
    }

    /// θ of Approach 1's physical equilibrium [rad].
    pub fn theta1(&self) -> Option<f64> {
        self.equilibrium().map(|e| e.theta)
    }

    /// Approach 2's root on the same branch.
    pub fn root2(&self) -> Option<approach2::Root> {
        match (&self.approach2, self.root2) {
            (Some(sol), Some(k)) => Some(sol.roots[k]),
            _ => None,
        }
    }

    /// θ of Approach 2's root on the same branch [rad].
    pub fn theta2(&self) -> Option<f64> {
        self.root2().map(|r| r.theta)
    }
}

/// Both approaches' raw answers at one position, for several δt (no branch chosen yet).
#[derive(Debug, Clone, PartialEq)]
pub struct RawPose {
    pub p_b: Vector2<f64>,
    pub deltas: Vec<f64>,
    /// The statics model of `equilibria`.
    pub contact: ContactModel,
    /// Approach 1's equilibria, one list per δt.
    pub equilibria: Vec<Vec<Equilibrium>>,
    /// Approach 2's roots, one per δt; `None` when the robot is not one Approach 2 handles or
    /// it was not asked for.
    pub approach2: Vec<Option<approach2::Solution>>,
}

/// Which answers to compute at a pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Models {
    /// The statics model of Approach 1.
    pub contact: ContactModel,
    /// Approach 2 as well (it does not depend on the contact model).
    pub approach2: bool,
}

impl Models {
    /// The paper's two approaches: Approach 1 with fixed anchors and Approach 2.
    pub const PAPER: Models = Models {
        contact: ContactModel::Fixed,
        approach2: true,
    };

    /// Approach 1 under `contact`, with Approach 2 beside it.
    pub fn with_approach2(contact: ContactModel) -> Self {
        Self {
            contact,
            approach2: true,
        }
    }

    /// Approach 1 under `contact` alone.
    pub fn approach1(contact: ContactModel) -> Self {
        Self {
            contact,
            approach2: false,
        }
    }
}

/// Solves one position for every δt in `deltas` with the models asked for.
pub fn solve_raw(
    robot: &Robot,
    models: Models,
    p_b: &Vector2<f64>,
    deltas: &[f64],
) -> Result<RawPose, ArchitectureError> {
    Ok(RawPose {
        p_b: *p_b,
        deltas: deltas.to_vec(),
        contact: models.contact,
        equilibria: approach1::solve_many_with(robot, models.contact, p_b, deltas)?,
        approach2: deltas
            .iter()
            .map(|&d| {
                models
                    .approach2
                    .then(|| approach2::solve(robot, p_b, d).ok())
                    .flatten()
            })
            .collect(),
    })
}

impl PoseAnswer {
    /// Chooses the branch. `reference1` picks Approach 1's physical equilibrium (the nearest);
    /// Approach 2's root is the one nearest to Approach 1's θ, or to `reference2` (else
    /// `reference1`) where Approach 1 has no physical equilibrium.
    #[allow(clippy::too_many_arguments)]
    pub fn select(
        robot: &Robot,
        contact: ContactModel,
        p_b: Vector2<f64>,
        delta_t: f64,
        equilibria: Vec<Equilibrium>,
        approach2: Option<approach2::Solution>,
        reference1: f64,
        reference2: Option<f64>,
    ) -> Self {
        let index = |c: &Equilibrium| equilibria.iter().position(|e| std::ptr::eq(e, c));
        let chosen = branch::physical(&equilibria, reference1);
        let physical = chosen.and_then(index);
        let would_be = match chosen {
            Some(_) => None,
            None => branch::would_be(&equilibria, reference1).and_then(index),
        };
        let slack = would_be
            .map(|k| equilibria[k].slack(robot))
            .unwrap_or_default();
        let target2 = branch::approach2_target(chosen, reference1, reference2);
        let root2 = approach2.as_ref().and_then(|sol| sol.nearest(target2));
        let no_tangent = robot
            .no_tangent(contact, &p_b)
            .into_iter()
            .map(|i| robot.cables[i].name.clone())
            .collect();
        Self {
            p_b,
            delta_t,
            contact,
            no_tangent,
            equilibria,
            physical,
            would_be,
            slack,
            approach2,
            root2,
        }
    }
}

/// Solves one pose and chooses the branch (see [`PoseAnswer::select`]).
pub fn solve_pose(
    robot: &Robot,
    models: Models,
    p_b: &Vector2<f64>,
    delta_t: f64,
    reference1: f64,
    reference2: Option<f64>,
) -> Result<PoseAnswer, ArchitectureError> {
    let mut raw = solve_raw(robot, models, p_b, &[delta_t])?;
    Ok(PoseAnswer::select(
        robot,
        models.contact,
        *p_b,
        delta_t,
        raw.equilibria.pop().unwrap_or_default(),
        raw.approach2.pop().flatten(),
        reference1,
        reference2,
    ))
}

/// θ_p = θ_m − θ_n (Eq. 32) for Approach 1 and Approach 2 [rad], where both ends exist.
pub fn parasitic(natural: &PoseAnswer, loaded: &PoseAnswer) -> (Option<f64>, Option<f64>) {
    let diff = |m: Option<f64>, n: Option<f64>| Some(angle_diff(m?, n?));
    (
        diff(loaded.theta1(), natural.theta1()),
        diff(loaded.theta2(), natural.theta2()),
    )
}

/// An isolated query (`cableloop solve`): θ_n at δt = 0 from θ = 0, then θ_m at δt from θ_n.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseQuery {
    pub natural: PoseAnswer,
    pub loaded: PoseAnswer,
}

/// Solves P at `p_b` for δt = 0 (the branch nearest θ = 0) and for each of `deltas` (the
/// branch nearest that θ_n): one query per δt, in order.
pub fn solve_point(
    robot: &Robot,
    models: Models,
    p_b: &Vector2<f64>,
    deltas: &[f64],
) -> Result<Vec<PoseQuery>, ArchitectureError> {
    let mut all = vec![0.0];
    all.extend_from_slice(deltas);
    let raw = solve_raw(robot, models, p_b, &all)?;
    let mut eqs = raw.equilibria.into_iter();
    let mut a2s = raw.approach2.into_iter();
    let natural = PoseAnswer::select(
        robot,
        models.contact,
        *p_b,
        0.0,
        eqs.next().unwrap_or_default(),
        a2s.next().flatten(),
        0.0,
        None,
    );
    let (r1, r2) = (natural.theta1().unwrap_or(0.0), natural.theta2());
    Ok(deltas
        .iter()
        .zip(eqs.zip(a2s))
        .map(|(&d, (e, a2))| {
            let loaded = if d == 0.0 {
                natural.clone()
            } else {
                PoseAnswer::select(robot, models.contact, *p_b, d, e, a2, r1, r2)
            };
            PoseQuery {
                natural: natural.clone(),
                loaded,
            }
        })
        .collect())
}

/// [`solve_point`] for one δt.
pub fn solve_query(
    robot: &Robot,
    models: Models,
    p_b: &Vector2<f64>,
    delta_t: f64,
) -> Result<PoseQuery, ArchitectureError> {
    let mut q = solve_point(robot, models, p_b, &[delta_t])?;
    Ok(q.remove(0))
}
