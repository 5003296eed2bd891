//! `status.json`: whether a run directory is being written, finished, or failed and why.

use serde::Serialize;

/// The state of a run directory (docs/run-directory.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RunState {
    Running,
    Complete,
    Failed,
    /// Stopped by SIGINT/SIGTERM after writing a checkpoint: `talus run --resume DIR`.
    Interrupted,
}

/// One `status.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Status {
    pub status: RunState,
    pub reason: String,
    pub step: u64,
    /// Simulated time reached [s].
    pub t_s: f64,
    /// For a physics failure: the particle and quantity at fault.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub particle: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
}

impl Status {
    pub fn new(status: RunState, reason: impl Into<String>, step: u64, t_s: f64) -> Self {
        Self {
            status,
            reason: reason.into(),
            step,
            t_s,
            particle: None,
            quantity: None,
        }
    }
}
