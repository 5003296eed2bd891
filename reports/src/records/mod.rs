//! Reading run directories: only the files of docs/run-directory.md, never solver internals.

pub mod csv;
pub mod reference;
pub mod summary;
pub mod vtu;

use std::path::{Path, PathBuf};

pub use csv::{History, Profile};
pub use summary::{Method, Summary};
pub use vtu::{Frame, FrameRef};

use crate::error::ReportError;

/// One complete run: its summary, final profile, probe history and frame index.
#[derive(Debug, Clone)]
pub struct Run {
    pub dir: PathBuf,
    /// Name used in the report: the directory's file name.
    pub name: String,
    pub summary: Summary,
    pub profile: Profile,
    /// `surface.csv`, the surface the run fitted α_r to (None when the run did not write
    /// one: a "tops" fit, or runs of older talus versions).
    pub surface: Option<Profile>,
    pub history: History,
    /// `frames.pvd`'s entries; empty when the run directory keeps no frames (then
    /// `frames_missing` says so and the figures drawn from frames are marked missing).
    pub frames: Vec<FrameRef>,
    pub frames_missing: Option<String>,
    /// `scene.toml` as run, for provenance (None when the file is absent).
    pub scene_toml: Option<String>,
}

/// Load one run directory; refuse it unless it is complete: its status.json says
/// "complete", or it has none (kept results: summary.json, the CSVs, no frames) and its
/// summary.json says "complete".
pub fn load_run(dir: &Path) -> Result<Run, ReportError> {
    if !dir.is_dir() {
        return Err(ReportError::io(
            dir,
            std::io::Error::new(std::io::ErrorKind::NotFound, "not a directory"),
        ));
    }
    if dir.join("status.json").exists() {
        summary::check_status(dir)?;
    }
    let summary = summary::read_summary(dir)?;
    let profile = csv::read_profile(dir)?;
    let surface = csv::read_surface(dir)?;
    let history = csv::read_history(dir)?;
    let (frames, frames_missing) = if dir.join("frames.pvd").exists() {
        (vtu::read_pvd(dir, summary.simulated_seconds)?, None)
    } else {
        (
            Vec::new(),
            Some(format!("{} has no frames.pvd", dir.display())),
        )
    };
    let name = dir
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| summary.scene.clone());
    Ok(Run {
        dir: dir.to_path_buf(),
        name,
        summary,
        profile,
        surface,
        history,
        frames,
        frames_missing,
        scene_toml: std::fs::read_to_string(dir.join("scene.toml")).ok(),
    })
}

/// Load every run, in the order given, each directory once however often (and however
/// spelt) it is given; the first failure stops the report.
pub fn load_runs(dirs: &[PathBuf]) -> Result<Vec<Run>, ReportError> {
    unique_dirs(dirs)?
        .into_iter()
        .map(|d| load_run(d))
        .collect()
}

/// The directories given, in order, each once however often (and however spelt) it is
/// given; an error when none is.
pub fn unique_dirs(dirs: &[PathBuf]) -> Result<Vec<&PathBuf>, ReportError> {
    if dirs.is_empty() {
        return Err(ReportError::NoRuns);
    }
    let mut seen = Vec::new();
    let mut out = Vec::new();
    for d in dirs {
        let key = std::fs::canonicalize(d).unwrap_or_else(|_| d.clone());
        if !seen.contains(&key) {
            seen.push(key);
            out.push(d);
        }
    }
    Ok(out)
}
