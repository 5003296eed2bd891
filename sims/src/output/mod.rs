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
pub use summary::{RunFacts, Summary};

use crate::observables::surface::VolumeSurface;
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

/// How frames are written (set once per run from its scene).
#[derive(Debug, Clone, Copy)]
pub struct FrameFormat {
    pub vtu: crate::scene::VtuFormat,
    /// The estimated t_f [s]: each frame holds t / t̂_f as FieldData `t_over_t_f_est`.
    pub t_f_est_s: f64,
    /// The wall is released at t = 0: the walls series shows the floor alone after it.
    pub released: bool,
}

impl Default for FrameFormat {
    fn default() -> Self {
        FrameFormat {
            vtu: crate::scene::VtuFormat::Binary,
            t_f_est_s: 1.0,
            released: false,
        }
    }
}

/// The run directory and the frames written so far.
#[derive(Debug)]
pub struct RunDir {
    root: PathBuf,
    /// (t [s], file relative to root) of each frame written.
    frames: Vec<(f64, String)>,
    format: FrameFormat,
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
            format: FrameFormat::default(),
        })
    }

    /// How the frames of this run are written.
    pub fn set_frame_format(&mut self, format: FrameFormat) {
        self.format = format;
    }

    pub fn root(&self) -> &Path {
        &self.root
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

    /// Write the next frame of `view` at `progress` (its time and wall radius):
    /// `frames/frame_NNNNN.vtu` and the walls, `frames/walls_NNNNN.vtu`.
    pub fn write_frame(
        &mut self,
        view: &ParticleView<'_>,
        progress: &crate::sim::Progress,
    ) -> Result<(), OutputError> {
        let k = self.frames.len();
        let t_s = progress.time_s;
        let f = self.format;
        let t_n = if f.t_f_est_s > 0.0 {
            t_s / f.t_f_est_s
        } else {
            0.0
        };
        let name = format!("frames/frame_{k:05}.vtu");
        self.write(&name, vtu::vtu_text(view, t_s, t_n, f.vtu).as_bytes())?;
        // The cylinder as tall as the column was (the highest particle of the first frame
        // is the top of the column), the floor out past the farthest particle.
        let (mut r_max, mut z_max) = (progress.wall_radius_m, 0.0f64);
        for p in view.position {
            r_max = r_max.max(p[0].hypot(p[1]));
            z_max = z_max.max(p[2]);
        }
        let wall = (!f.released || t_s == 0.0).then_some(progress.wall_radius_m);
        let walls = vtu::walls_vtu_text(wall, z_max + view.spacing_m, 1.2 * r_max, t_s, t_n, f.vtu);
        self.write(&format!("frames/walls_{k:05}.vtu"), walls.as_bytes())?;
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

    /// `frames.pvd` and `walls.pvd`, timesteps in seconds.
    pub fn write_pvd(&self) -> Result<(), OutputError> {
        self.write("frames.pvd", vtu::pvd_text(&self.frames).as_bytes())?;
        let walls: Vec<(f64, String)> = self
            .frames
            .iter()
            .map(|(t, f)| (*t, f.replacen("frames/frame_", "frames/walls_", 1)))
            .collect();
        self.write("walls.pvd", vtu::pvd_text(&walls).as_bytes())
    }
}

fn json<T: serde::Serialize>(value: &T) -> String {
    // Serialising these plain structs cannot fail; non-finite floats become null.
    let mut s =
        serde_json::to_string_pretty(value).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}
