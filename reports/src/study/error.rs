//! Typed errors of the accuracy–cost study; each names the knob, field or file and says what
//! to change.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A `--knob` argument that does not parse.
    #[error("--knob {arg}: {why}")]
    Knob { arg: String, why: String },
    /// A `--choice` argument that does not parse.
    #[error("--choice {arg}: {why}")]
    Choice { arg: String, why: String },
    /// A `--tolerance` argument that does not parse.
    #[error("--tolerance {arg}: {why}")]
    Tolerance { arg: String, why: String },
    /// The scene cannot be studied as it is.
    #[error("{path}: {why}")]
    Scene { path: PathBuf, why: String },
    /// A file could not be written.
    #[error("{path}: cannot write: {source}")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The sweep or reading its runs failed.
    #[error(transparent)]
    Report(#[from] crate::ReportError),
    /// Nothing completed, so there is nothing to compare.
    #[error("no point of the study completed: {0}")]
    NothingCompleted(String),
}
