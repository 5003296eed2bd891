//! The run directory (docs/run-directory.md): every file written atomically.
//!
//! [`RunDir`] owns the paths; the text of each file comes from a pure function
//! ([`csv::history_csv`], [`csv::profile_csv`], [`vtu::vtu_text`], [`vtu::pvd_text`]).

pub mod atomic;
pub mod checkpoint;
pub mod csv;
pub mod number;
pub mod pieces;
pub mod status;
pub mod summary;
pub mod vtu;

use std::path::{Path, PathBuf};

pub use atomic::write_atomic;
pub use csv::HistoryRow;
pub use pieces::Piece;
pub use status::{RunState, Status};
pub use summary::Summary;

use crate::observables::volume_surface::VolumeSurface;
use crate::observables::Profile;
use crate::sim::ParticleView;

/// A file of the run directory that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct OutputError {
    pub path: PathBuf,
    #[source]
    pub source: std::io::Error,
}

/// The run directory and the frames written so far.
#[derive(Debug)]
pub struct RunDir {
    root: PathBuf,
    /// (t [s], file relative to root) of each frame written.
    frames: Vec<(f64, String)>,
}

impl RunDir {
    /// Create `root` and `root/frames` (existing ones are reused; their files are replaced).
    pub fn create(root: &Path) -> Result<Self, OutputError> {
        let frames = root.join("frames");
        std::fs::create_dir_all(&frames).map_err(|source| OutputError {
            path: frames,
            source,
        })?;
        Ok(Self {
            root: root.to_path_buf(),
            frames: Vec::new(),
        })
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    fn write(&self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let path = self.root.join(name);
        write_atomic(&path, bytes).map_err(|source| OutputError { path, source })
    }

    pub fn write_status(&self, status: &Status) -> Result<(), OutputError> {
        self.write("status.json", json(status).as_bytes())
    }

    pub fn write_summary(&self, summary: &Summary) -> Result<(), OutputError> {
        self.write("summary.json", json(summary).as_bytes())
    }

    /// `scene.toml`: the scene as run, after every `--set`.
    pub fn write_scene(&self, toml_text: &str) -> Result<(), OutputError> {
        self.write("scene.toml", toml_text.as_bytes())
    }

    pub fn write_history(&self, rows: &[HistoryRow]) -> Result<(), OutputError> {
        self.write("history.csv", csv::history_csv(rows).as_bytes())
    }

    pub fn write_profile(&self, profile: &Profile) -> Result<(), OutputError> {
        self.write("profile.csv", csv::profile_csv(profile).as_bytes())
    }

    /// Write `surface.csv`, the surface the repose angle is fitted to.
    pub fn write_surface(&self, surface: &VolumeSurface, r_i_m: f64) -> Result<(), OutputError> {
        self.write("surface.csv", csv::surface_csv(surface, r_i_m).as_bytes())
    }

    /// Write the next frame, `frames/frame_NNNNN.vtu`, of `view` at time `t_s`.
    pub fn write_frame(&mut self, view: &ParticleView<'_>, t_s: f64) -> Result<(), OutputError> {
        let name = format!("frames/frame_{:05}.vtu", self.frames.len());
        self.write(&name, vtu::vtu_text(view, t_s).as_bytes())?;
        self.frames.push((t_s, name));
        Ok(())
    }

    /// Simulated times of the frames written so far (what a checkpoint records).
    pub fn frame_times(&self) -> Vec<f64> {
        self.frames.iter().map(|(t, _)| *t).collect()
    }

    /// After a resume: the frames written before the checkpoint, by time (their files,
    /// `frames/frame_NNNNN.vtu` in order, are on disk already).
    pub fn restore_frames(&mut self, times: &[f64]) {
        self.frames = times
            .iter()
            .enumerate()
            .map(|(k, &t)| (t, format!("frames/frame_{k:05}.vtu")))
            .collect();
    }

    /// Write `bytes` as the checkpoint at `step` (atomically), then delete all but the
    /// newest `keep` checkpoints. The older ones are removed only after the new one is
    /// safely on disk, so a failed write (full disk, unwritable directory) loses none.
    pub fn write_checkpoint(
        &self,
        step: u64,
        bytes: &[u8],
        keep: usize,
    ) -> Result<PathBuf, OutputError> {
        let dir = checkpoint::checkpoint_dir(&self.root);
        std::fs::create_dir_all(&dir).map_err(|source| OutputError {
            path: dir.clone(),
            source,
        })?;
        let path = checkpoint::checkpoint_path(&self.root, step);
        write_atomic(&path, bytes).map_err(|source| OutputError {
            path: path.clone(),
            source,
        })?;
        for (_, old) in checkpoint::list_checkpoints(&self.root)
            .into_iter()
            .skip(keep)
        {
            let _ = std::fs::remove_file(old);
        }
        Ok(path)
    }

    /// `pieces.csv`: the ledger of the processes the run was made in.
    pub fn write_pieces(&self, pieces: &[Piece]) -> Result<(), OutputError> {
        self.write("pieces.csv", pieces::pieces_csv(pieces).as_bytes())
    }

    /// The ledger as written so far; `None` when there is none or it is not one.
    pub fn read_pieces(&self) -> Option<Vec<Piece>> {
        let text = std::fs::read_to_string(self.root.join("pieces.csv")).ok()?;
        pieces::parse_pieces_csv(&text)
    }

    /// A fresh run: remove the checkpoints a previous run left in this directory.
    pub fn clear_checkpoints(&self) -> Result<(), OutputError> {
        for (_, old) in checkpoint::list_checkpoints(&self.root) {
            std::fs::remove_file(&old).map_err(|source| OutputError { path: old, source })?;
        }
        Ok(())
    }

    /// `frames.pvd` with timestep t_n = t / `t_f_s` (during the run: the estimated t_f).
    pub fn write_pvd(&self, t_f_s: f64) -> Result<(), OutputError> {
        // t / t_f (not t · (1/t_f)), so the frame at the stop is exactly t_n = 1.
        let list: Vec<(f64, String)> = self
            .frames
            .iter()
            .map(|(t, f)| (if t_f_s > 0.0 { t / t_f_s } else { 0.0 }, f.clone()))
            .collect();
        self.write("frames.pvd", vtu::pvd_text(&list).as_bytes())
    }
}

fn json<T: serde::Serialize>(value: &T) -> String {
    // Serialising these plain structs cannot fail; non-finite floats become null.
    let mut s =
        serde_json::to_string_pretty(value).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}
