//! The one error type of the crate's callers, and the exit status each kind of failure gives.
//!
//! Every fallible step of a command returns its own error (a scene that cannot be read, a
//! robot a solver does not handle, a simulation that cannot run, a file that cannot be
//! written, …); each converts into [`Error`], whose [`Error::exit_code`] decides the exit
//! status in this one place: **2** for bad input (scene, arguments, a robot or scene the tool
//! cannot take), **1** for a failure (I/O, a simulation that failed, no feasible design). A
//! command that ran but found poses without a taut, stable equilibrium is not an error: it
//! exits with [`EXIT_SLACK`] (3) after writing what it found.

use crate::report::ReportError;
use crate::scene::SceneError;
use crate::sim::SimError;
use crate::solvers::ArchitectureError;
use crate::study::modes::ModesError;
use crate::study::optimize::OptimizeError;

/// Exit status for a bad scene, bad arguments, or a robot or scene a tool cannot take.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit status for an I/O error or a computation that failed.
pub const EXIT_FAILED: u8 = 1;
/// Exit status when some queried pose has no taut, stable equilibrium (or, with the
/// simulation, did not settle taut).
pub const EXIT_SLACK: u8 = 3;

/// Why a command could not do its work.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scene file that cannot be read or breaks a rule (the file, the field, the problem).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A command-line argument that cannot be used (the flag and the problem).
    #[error("{0}")]
    Arguments(String),
    /// A robot a solver does not handle; `file` names the scene where it is known.
    #[error("{}{source}", .file.as_ref().map_or(String::new(), |f| format!("{f}: ")))]
    Unsupported {
        file: Option<String>,
        source: ArchitectureError,
    },
    /// The simulation cannot run (bad input) or did not finish (failure).
    #[error(transparent)]
    Sim(#[from] SimError),
    /// No modes to compute or release (no mechanism, no equilibrium, no such mode): bad input.
    #[error(transparent)]
    Modes(#[from] ModesError),
    /// The design optimisation failed.
    #[error(transparent)]
    Optimize(#[from] OptimizeError),
    /// An output file that could not be made or written.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// A recording that could not be written.
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
    /// The caller asked the work to stop (the Python package's Ctrl-C).
    #[error(transparent)]
    Cancelled(#[from] crate::Cancelled),
}

impl Error {
    /// Whether the work ended because its caller asked it to stop.
    pub fn is_cancelled(&self) -> bool {
        matches!(
            self,
            Self::Cancelled(_)
                | Self::Sim(SimError::Cancelled(_))
                | Self::Optimize(OptimizeError::Cancelled(_))
                | Self::Modes(ModesError::Sim(SimError::Cancelled(_)))
        )
    }
}

impl From<ArchitectureError> for Error {
    fn from(source: ArchitectureError) -> Self {
        Self::Unsupported { file: None, source }
    }
}

impl Error {
    /// The process exit status for this error: 2 for bad input, 1 for a failure.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Scene(_) | Self::Arguments(_) | Self::Unsupported { .. } => EXIT_BAD_INPUT,
            Self::Modes(e) if e.is_bad_input() => EXIT_BAD_INPUT,
            Self::Sim(e) if e.is_bad_input() => EXIT_BAD_INPUT,
            Self::Record(e) if e.is_bad_input() => EXIT_BAD_INPUT,
            Self::Optimize(OptimizeError::NoSection) => EXIT_BAD_INPUT,
            _ => EXIT_FAILED,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exit_status_follows_the_kind_of_failure() {
        let scene = Error::from(SceneError::at("platform.mass", "must be > 0, got -12"));
        assert_eq!(scene.exit_code(), 2);
        assert_eq!(Error::Arguments("--grid: …".into()).exit_code(), 2);
        assert_eq!(Error::from(SimError::NoMechanism).exit_code(), 2);
        let diverged = Error::from(SimError::Diverged { time: 1.0, step: 3 });
        assert_eq!(diverged.exit_code(), 1);
        let write = Error::from(ReportError::new("out/results.csv", "disk full"));
        assert_eq!(write.exit_code(), 1);
        assert_eq!(write.to_string(), "out/results.csv: disk full");
        let unsupported = Error::Unsupported {
            file: Some("x.toml".into()),
            source: ArchitectureError {
                approach: "Approach 1",
                reason: "why".into(),
            },
        };
        assert_eq!(unsupported.exit_code(), 2);
        assert_eq!(
            unsupported.to_string(),
            "x.toml: Approach 1 does not handle this robot: why"
        );
    }
}
