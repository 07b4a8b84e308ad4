//! The rapier2d simulation of the articulated MP, knowing nothing of the analytic answer.
//!
//! This module depends on [`crate::model`] (geometry, the robot, its mechanism) and
//! [`crate::scene`] settings only — never on [`crate::solvers`]: no analytic θ can enter the
//! simulation. [`crate::study`] compares the two afterwards.
//!
//! - [`BodyState`]: a rapier body read into nalgebra (through [`crate::convert`]);
//! - [`cable`]: a cable as a tendon-like force element with its winch;
//! - [`gear`]: the drum–end-effector gear coupling;
//! - [`load`]: the load moment through which δt enters;
//! - [`world`]: the bodies, joints and force elements stepped together ([`engine`]: rapier's
//!   sets and step, one source for both dimensions);
//! - [`relax`]: the settling's fictitious inertias and time step (dynamic relaxation);
//! - [`settle`]: the quasi-static study of one pose (settling and winch corrections);
//! - [`dynamic`]: the timed run along the path.

mod body_state;
pub mod cable;
pub mod dynamic;
pub(crate) mod engine;
pub mod gear;
pub mod load;
pub mod relax;
pub mod settle;
pub mod world;

/// The dimension of [`engine`]'s rapier.
use rapier2d_f64 as rapier;

pub use body_state::BodyState;
pub use cable::{Attachment, CableElement, CableGeometry, Pull, Winch};
pub use dynamic::{DynamicRow, run_dynamic};

pub use gear::{GearCoupling, GearTorques};
pub use load::LoadMoment;
pub use relax::Relaxation;
pub use settle::{Settled, Settler};
pub use world::{Config, Energy, MpState, SimWorld, StepReport, StepStatus, check_timestep};

/// Why the simulation cannot run or did not finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error(
        "the scene has no [mechanism] section: the simulation needs the masses and inertias of \
         support, drum and end-effector (see the README's scene schema), or use --no-sim"
    )]
    NoMechanism,
    #[error("{0}")]
    Architecture(String),
    #[error(
        "simulation.timestep: {dt} s is too long for the stiffest mode ({mode}: ω = {omega:.0} \
         rad/s, ζ = {zeta:.2}, (ω·dt)² + 4ζ·ω·dt = {stability:.2} > 3.6, past the semi-implicit \
         Euler step's stability with a margin); use at most {max:.2e} s"
    )]
    TimestepTooLong {
        dt: f64,
        mode: &'static str,
        omega: f64,
        zeta: f64,
        stability: f64,
        max: f64,
    },
    #[error("{what} did not settle{}", if slack.is_empty() { String::new() } else { format!(" (slack: {})", slack.join(", ")) })]
    Unsettled { what: String, slack: Vec<String> },
    /// A loop strand's exit came within its drum's radius of the drum's axis while the MP
    /// moved (no tangent line from the exit to the drum), or a cable over a pulley has no
    /// tangent line over it (`over_pulley`: its anchor on the pulley's swivel axis or inside its
    /// groove's circle): the pose (`what`) cannot be settled, a per-pose condition like
    /// [`Self::Unsettled`].
    #[error(
        "{what} did not settle: {}",
        if *over_pulley {
            format!(
                "cable {strand} has no tangent line over its pulley (its anchor on the pulley's \
                 swivel axis or inside its groove, or no common tangent with its drum)"
            )
        } else {
            format!(
                "strand {strand}'s exit came within its drum's radius (no tangent line from the \
                 exit to the drum)"
            )
        }
    )]
    NoTangent {
        what: String,
        strand: String,
        over_pulley: bool,
    },
    #[error("the simulation diverged at t = {time} s (step {step}): a state became non-finite")]
    Diverged { time: f64, step: usize },
    /// The caller asked the work to stop ([`crate::Watch::cancelled`]).
    #[error(transparent)]
    Cancelled(#[from] crate::Cancelled),
}

impl SimError {
    /// The simulation cannot run on this input (no mechanism, a robot it does not model, a
    /// time step too long): bad input, not a failure of the run.
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            Self::NoMechanism | Self::Architecture(_) | Self::TimestepTooLong { .. }
        )
    }

    /// A pose that could not be settled (a cable slack, a strand off its drum): reported with
    /// the pose, the study going on with the next one.
    pub fn is_unsettled(&self) -> bool {
        matches!(self, Self::Unsettled { .. } | Self::NoTangent { .. })
    }

    /// The slack cables of an unsettled pose (none for a strand off its drum).
    pub fn slack(&self) -> &[String] {
        match self {
            Self::Unsettled { slack, .. } => slack,
            _ => &[],
        }
    }
}
