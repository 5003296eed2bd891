//! Typed errors of the reports crate. Each names the run or file and says what is wrong.

use std::path::PathBuf;

/// Everything that can stop a report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file of a run directory is missing or unreadable.
    #[error("{path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A file exists but its content is not what docs/run-directory.md specifies.
    #[error("{path}: {what}")]
    Corrupt { path: PathBuf, what: String },
    /// The run did not finish; reports only use complete runs.
    #[error("run {dir} has status \"{status}\" (reason: {reason}); `talus report` only reads runs whose status.json says \"complete\" — rerun or resume it, or leave it out")]
    NotComplete {
        dir: PathBuf,
        status: String,
        reason: String,
    },
    /// No run directory was given.
    #[error("no run directories given: pass at least one RUN_DIR written by `talus run`")]
    NoRuns,
    /// A fit could not be made (too few points, degenerate data).
    #[error("fit of {what}: {why}")]
    Fit { what: String, why: String },
    /// The output directory could not be written.
    #[error("{path}: cannot write: {source}")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A figure could not be drawn.
    #[error("figure {name}: {why}")]
    Figure { name: String, why: String },
    /// The output directory is a run directory: writing the report there would mix it
    /// with the run's own files.
    #[error("{out}: is a run directory (it holds {file}); give `--out` a directory of its own, for example {suggest}")]
    OutIsRun {
        out: PathBuf,
        file: String,
        suggest: PathBuf,
    },
    /// The theory rejected an input (aspect ratio or repose angle out of range).
    #[error("theory: {0}")]
    Theory(String),
}

impl ReportError {
    pub(crate) fn corrupt(path: impl Into<PathBuf>, what: impl Into<String>) -> Self {
        ReportError::Corrupt {
            path: path.into(),
            what: what.into(),
        }
    }
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        ReportError::Io {
            path: path.into(),
            source,
        }
    }
}

/// Read a whole file, naming it on failure.
pub(crate) fn read_text(path: &std::path::Path) -> Result<String, ReportError> {
    std::fs::read_to_string(path).map_err(|e| ReportError::io(path, e))
}
