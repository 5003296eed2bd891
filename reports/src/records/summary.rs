//! `status.json` and `summary.json` (docs/run-directory.md).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

use crate::error::{read_text, ReportError};

/// Which simulator wrote the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    Sph,
    Dem,
}

impl Method {
    /// Upper-case label for legends and tables.
    pub fn label(self) -> &'static str {
        match self {
            Method::Sph => "SPH",
            Method::Dem => "DEM",
        }
    }
}

/// `status.json`.
#[derive(Debug, Clone, Deserialize)]
pub struct Status {
    pub status: String,
    #[serde(default)]
    pub reason: String,
    /// The step and simulated time [s] of the last checkpoint (of the stop, when complete).
    #[serde(default)]
    pub step: Option<u64>,
    #[serde(default)]
    pub t_s: Option<f64>,
}

/// Read `DIR/status.json`; `None` when the directory has none.
pub fn read_status(dir: &Path) -> Result<Option<Status>, ReportError> {
    let path = dir.join("status.json");
    if !path.is_file() {
        return Ok(None);
    }
    parse_status(&path).map(Some)
}

fn parse_status(path: &Path) -> Result<Status, ReportError> {
    let text = read_text(path)?;
    serde_json::from_str(&text)
        .map_err(|e| ReportError::corrupt(path, format!("not a status object: {e}")))
}

/// `summary.json`: every key of the contract (SI units, ratios over r_i).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Summary {
    pub method: Method,
    pub scene: String,
    pub status: String,
    pub aspect_ratio: f64,
    pub r_i_m: f64,
    pub h_i_m: f64,
    pub particles: u64,
    pub steps: u64,
    pub dt_seconds: f64,
    pub simulated_seconds: f64,
    pub wall_seconds: f64,
    pub wall_speed_m_per_s: f64,
    pub midi_number: f64,
    pub wall_motion: String,
    pub final_height_ratio: f64,
    pub runout_ratio: f64,
    pub repose_angle_deg: f64,
    pub dissipated_energy_ratio: f64,
    pub d_over_cbrt_v: f64,
    /// SPH only: ε_peq threshold (as written, e.g. "0.1") → r_n / r_i.
    #[serde(default)]
    pub nondeformed_radius_ratio: Option<BTreeMap<String, f64>>,
    /// First and last bin centre [m] of the simulation's own repose fit, when written (the
    /// report fits over the same bins).
    #[serde(default)]
    pub repose_window_m: Option<(f64, f64)>,
    pub seed: u64,
    pub threads: u64,
    pub talus_version: String,
    /// The engine that computed the run when not talus (`"lammps"`: `talus import lammps`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<String>,
}

/// Read `status.json` and refuse anything but "complete".
pub fn check_status(dir: &Path) -> Result<(), ReportError> {
    let status = parse_status(&dir.join("status.json"))?;
    if status.status != "complete" {
        return Err(ReportError::NotComplete {
            dir: dir.to_path_buf(),
            status: killed_if_unlocked(dir, status.status),
            reason: if status.reason.is_empty() {
                "none given".into()
            } else {
                status.reason
            },
        });
    }
    Ok(())
}

/// "killed" for a "running" whose run-directory lock (`DIR/.lock`, an OS lock its writer
/// holds while it lives) no process holds: the writer died without a word.
pub(crate) fn killed_if_unlocked(dir: &Path, status: String) -> String {
    let held = std::fs::File::open(dir.join(".lock"))
        .is_ok_and(|f| matches!(f.try_lock(), Err(std::fs::TryLockError::WouldBlock)));
    if status == "running" && !held {
        "killed".into()
    } else {
        status
    }
}

/// Read `summary.json`, checking the ranges a report relies on.
pub fn read_summary(dir: &Path) -> Result<Summary, ReportError> {
    let path = dir.join("summary.json");
    let text = read_text(&path)?;
    let s: Summary = serde_json::from_str(&text)
        .map_err(|e| ReportError::corrupt(&path, format!("invalid summary: {e}")))?;
    if s.status != "complete" {
        return Err(ReportError::NotComplete {
            dir: dir.to_path_buf(),
            status: s.status,
            reason: "summary.json status".into(),
        });
    }
    let positive = [
        ("aspect_ratio", s.aspect_ratio),
        ("r_i_m", s.r_i_m),
        ("h_i_m", s.h_i_m),
        ("simulated_seconds", s.simulated_seconds),
    ];
    for (key, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return Err(ReportError::corrupt(
                &path,
                format!("`{key}` = {v}: must be a finite number > 0"),
            ));
        }
    }
    let finite = [
        ("final_height_ratio", s.final_height_ratio),
        ("runout_ratio", s.runout_ratio),
        ("repose_angle_deg", s.repose_angle_deg),
        ("dissipated_energy_ratio", s.dissipated_energy_ratio),
        ("d_over_cbrt_v", s.d_over_cbrt_v),
    ];
    for (key, v) in finite {
        if !v.is_finite() {
            return Err(ReportError::corrupt(
                &path,
                format!("`{key}` = {v}: must be a finite number"),
            ));
        }
    }
    Ok(s)
}
