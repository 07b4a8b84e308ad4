//! What went wrong writing an output: the file (or stream) and why.

/// An output that could not be made: `what` is the file, directory or stream, `message` the
/// reason, shown as `what: message`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{what}: {message}")]
pub struct ReportError {
    pub what: String,
    pub message: String,
}

impl ReportError {
    /// `what` could not be written because of `err`.
    pub fn new(what: impl std::fmt::Display, err: impl std::fmt::Display) -> Self {
        Self {
            what: what.to_string(),
            message: err.to_string(),
        }
    }
}
