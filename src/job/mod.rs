//! A command's work as one library call: the study, then the files it writes. The `cableloop`
//! CLI and the Python package (`python/`) both call these, so that a study run from either
//! computes the same numbers and writes the same files.
//!
//! Each job is two steps: `run_*` computes the study and the text files' bytes in memory (the
//! CSV a caller can also read back as columns), then `write` puts every file into a directory,
//! figures and the Rerun recording included. Neither prints: what a user should be told comes
//! back as `notes`.

pub mod compensate;
pub mod dynamic;
pub mod held;
pub mod map;
pub mod optimize;
pub mod run;
pub mod spatial;

pub use compensate::{CompensateOutcome, run_compensate};
pub use dynamic::{DynamicOutcome, run_dynamic};
pub use map::{MapOutcome, run_map, run_map_into};
pub use optimize::{OptimizeOutcome, run_optimize};
pub use run::{RunOutcome, run_path};

use crate::Error;
use crate::record::{RecordError, Target};

/// The note of a dynamic run some of whose rows (their `tensions`) have a slack cable.
fn slack_rows_note<'a>(rows: impl Iterator<Item = &'a [f64]>) -> Option<String> {
    let slack_rows = rows.filter(|t| t.iter().any(|t| *t <= 0.0)).count();
    (slack_rows > 0)
        .then(|| format!("{slack_rows} row(s) of dynamic.csv have a slack cable (column `slack`)"))
}

/// What `write` put into the directory, and what to tell the user about it.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Written {
    /// File names, in the order written.
    pub files: Vec<String>,
    /// Notes for the user (a recording the build cannot write, slack rows, …).
    pub notes: Vec<String>,
}

impl Written {
    /// Records a recording's result: its file's name on success (when it went to a file),
    /// a note when the build has no recordings (`--no-default-features`), the error when
    /// writing or streaming it failed.
    pub fn recording(&mut self, result: Result<(), RecordError>, to: &Target) -> Result<(), Error> {
        let name = to
            .file
            .as_ref()
            .and_then(|p| p.file_name())
            .map_or_else(|| "recording".into(), |n| n.to_string_lossy().into_owned());
        match result {
            Ok(()) => {
                if to.file.is_some() {
                    self.files.push(name);
                }
            }
            Err(RecordError::NotBuilt) => self.notes.push(format!(
                "note: built without the `rerun` feature; no {name}"
            )),
            Err(e) => return Err(e.into()),
        }
        Ok(())
    }

    /// Writes `bytes` to `dir/name` atomically and records the name.
    pub(crate) fn file(
        &mut self,
        dir: &std::path::Path,
        name: &str,
        bytes: &[u8],
    ) -> Result<(), Error> {
        crate::report::write_file(dir, name, bytes)?;
        self.files.push(name.into());
        Ok(())
    }

    /// Records the figures written (their file names).
    pub(crate) fn figures(&mut self, paths: &[std::path::PathBuf]) {
        self.files.extend(
            paths
                .iter()
                .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned())),
        );
    }
}
