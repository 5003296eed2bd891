//! Reading run directories: only the files of docs/run-directory.md, never solver internals.

pub mod csv;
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
    pub frames: Vec<FrameRef>,
    /// `scene.toml` as run, for provenance (None when the file is absent).
    pub scene_toml: Option<String>,
}

/// Load one run directory; refuse it unless its status is "complete".
pub fn load_run(dir: &Path) -> Result<Run, ReportError> {
    if !dir.is_dir() {
        return Err(ReportError::io(
            dir,
            std::io::Error::new(std::io::ErrorKind::NotFound, "not a directory"),
        ));
    }
    summary::check_status(dir)?;
    let summary = summary::read_summary(dir)?;
    let profile = csv::read_profile(dir)?;
    let surface = csv::read_surface(dir)?;
    let history = csv::read_history(dir)?;
    let frames = vtu::read_pvd(dir)?;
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
        scene_toml: std::fs::read_to_string(dir.join("scene.toml")).ok(),
    })
}

/// Load every run, in the order given; the first failure stops the report.
pub fn load_runs(dirs: &[PathBuf]) -> Result<Vec<Run>, ReportError> {
    if dirs.is_empty() {
        return Err(ReportError::NoRuns);
    }
    dirs.iter().map(|d| load_run(d)).collect()
}
