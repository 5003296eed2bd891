//! `run_scene`: build a solver from a scene, run it to the §3.1 stop inside a rayon pool
//! of the requested size, and write the run directory (docs/run-directory.md);
//! `resume_scene`: continue such a run from its newest valid checkpoint, bitwise as if it
//! had never stopped.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use super::cadence::Cadence;
use super::existing::{clear, run_status, Existing};
use super::lock::{LockError, RunLock};
use super::progress::{Reporter, Shown};
use super::stop::{Hold, StopReason, StopRule};
use crate::observables::{
    density_range, deposit_profile, front, h_center, h_wall, nondeformed_radius, repose_surface,
    Deposit, DepositError, PAPER_STRAIN_THRESHOLDS,
};
use crate::output::checkpoint::{
    fnv1a64, list_checkpoints, CheckpointError, CheckpointReader, CheckpointWriter,
};
use crate::output::pieces::{cpu_model, pieces_before};
use crate::output::{
    FrameFormat, HistoryRow, OutputError, Piece, RunDir, RunFacts, RunState, Status, Summary,
};
use crate::scene::{limits, OutputSpec, SceneSpec, WallMotion};
use crate::sim::{Checkpoint, PhysicsError, Progress, SetupError, Simulation};

/// Frames and history rows continue at their cadence past the estimated t_f up to this many
/// times the requested count, and then at an interval that doubles after every further count.
const OVERRUN_FACTOR: u64 = 4;

/// Checkpoints kept in `checkpoints/`: the newest two, so a corrupt newest one still
/// leaves one to resume from.
pub const CHECKPOINTS_KEPT: usize = 2;

/// The time-step floor: a step shorter than this fraction of the initial time step
/// (`talus check`'s `dt_seconds`: SPH Eqs. 16–18 at rest, DEM the fixed step) means the
/// solution has collapsed (a particle crushed or accelerating without bound), and the run
/// stops with a physics failure instead of crawling on for ever.
pub const DT_FLOOR_FRACTION: f64 = 1e-3;

/// Run-time options (they never change the bits of the result).
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Worker threads of the rayon pool the solver runs in; 0: rayon's default (all cores).
    pub threads: usize,
    /// No progress output at all.
    pub quiet: bool,
    /// Scene name when `[scene] name` is absent (the CLI passes the file stem).
    pub scene_name: String,
    /// Set (by a SIGINT/SIGTERM handler) to stop at the next step with a checkpoint and
    /// status "interrupted".
    pub interrupt: Option<Arc<AtomicBool>>,
    /// What built the running binary, for each piece of `pieces.csv` (the CLI passes its
    /// version and git commit, so a run made in pieces says which code made each).
    pub build: String,
    /// Replace a run already in the output directory (every file of it is removed first),
    /// and run a scene over the limits of [`crate::scene::limits`]; without it both are
    /// refused before any work.
    pub force: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            threads: 0,
            quiet: false,
            scene_name: String::new(),
            interrupt: None,
            build: format!("talus-sims {}", env!("CARGO_PKG_VERSION")),
            force: false,
        }
    }
}

/// Why a run did not complete. Every variant has already been recorded in `status.json`
/// when the directory could be written.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error("setup failed: {0}")]
    Setup(#[from] SetupError),
    #[error(
        "physics failed at {0}; the last good frame and checkpoint are kept in the run directory"
    )]
    Physics(#[from] PhysicsError),
    #[error("the run ended at step {step}, t = {t_s} s, without reaching the stop rule: {}", .reason.describe())]
    Incomplete {
        reason: StopReason,
        step: u64,
        t_s: f64,
    },
    #[error("the final deposit cannot be measured: {0}")]
    Deposit(#[from] DepositError),
    #[error("cannot start {threads} worker threads: {message}")]
    Threads { threads: usize, message: String },
    #[error(transparent)]
    Locked(#[from] LockError),
    #[error("{} already holds {what}; {hint}", .dir.display())]
    Exists {
        dir: PathBuf,
        what: String,
        hint: String,
    },
    #[error(
        "refused before any work: {0} (talus check shows the estimates; --force runs it anyway)"
    )]
    OverLimits(String),
    #[error("the run panicked (a bug in talus; please report it): {0}")]
    Panicked(String),
    /// The first checkpoint could not be written: nothing is kept, and nothing is lost but
    /// the time, since a run without checkpoints starts again from its scene.toml.
    #[error("{source}; no checkpoint had been written yet: once the disk has room, talus run --resume {} starts the run again from its scene.toml", shell_quote(.dir))]
    FirstCheckpointWrite {
        dir: PathBuf,
        #[source]
        source: OutputError,
    },
    #[error("cannot resume {}: scene changed since the checkpoint: {}/scene.toml no longer matches the scene {} was written for (undo the edit to resume, or start a new run with --force)", .dir.display(), .dir.display(), .checkpoint.display())]
    SceneChanged { dir: PathBuf, checkpoint: PathBuf },
    /// A file (a checkpoint, a frame …) could not be written after checkpoints were: they
    /// are kept, and the run can be resumed once the disk has room.
    #[error("{source}; the checkpoints in {} are kept: once the disk has room and the directory is writable, resume with: talus run --resume {}", .dir.join("checkpoints").display(), shell_quote(.dir))]
    CheckpointWrite {
        dir: PathBuf,
        #[source]
        source: OutputError,
    },
    #[error("interrupted at step {step}, t = {t_s} s; checkpoint written; resume with: talus run --resume {}", shell_quote(.dir))]
    Interrupted { step: u64, t_s: f64, dir: PathBuf },
    /// Interrupted while the simulation was being set up (a DEM pour, which saves its own
    /// checkpoint in the run directory).
    #[error("{why}; resume with: talus run --resume {}", shell_quote(.dir))]
    InterruptedSetup { why: String, dir: PathBuf },
    #[error("cannot resume {}: {why}", .dir.display())]
    Resume { dir: PathBuf, why: String },
    #[error("cannot resume from {}: {source}", .path.display())]
    Checkpoint {
        path: PathBuf,
        #[source]
        source: CheckpointError,
    },
}

/// Build the solver with `build`, run it to the stop and write `out_dir`.
///
/// Order of writes: `status.json` ("running") and `scene.toml` first; frames at the
/// scene's `[output] frames` evenly spaced in t over the estimated t_f
/// (`estimate().estimated_steps × dt`), continuing at that cadence if the run is longer,
/// and always a final frame at the stop; `history.csv` rewritten at every frame;
/// checkpoints every `[output] checkpoint_interval_s` of wall-clock time (and every
/// `checkpoint_every_steps` steps), on an interrupt and at the stop; at the stop
/// `profile.csv`, `frames.pvd` and `walls.pvd` (timesteps in seconds), `summary.json`, and last
/// `status.json` "complete". Any failure writes `status.json` "failed" with the reason.
pub fn run_scene<S, M>(
    scene: &S,
    build: impl FnOnce(&S) -> Result<M, SetupError> + Send,
    out_dir: &Path,
    opts: &RunOptions,
) -> Result<Summary, RunError>
where
    S: SceneSpec,
    M: Simulation + Checkpoint,
{
    check_threads(opts.threads)?;
    let over = limits::exceeded(&scene.estimate(), limits::available_memory_bytes());
    if !over.is_empty() && !opts.force {
        return Err(RunError::OverLimits(over.join("; ")));
    }
    std::fs::create_dir_all(out_dir).map_err(|source| OutputError {
        path: out_dir.to_path_buf(),
        source,
    })?;
    let lock = RunLock::acquire(out_dir)?;
    match Existing::of(out_dir) {
        Existing::Empty => {}
        Existing::Run { .. } if opts.force => clear(out_dir, &|_| false).map_err(|source| OutputError {
            path: out_dir.to_path_buf(),
            source,
        })?,
        e @ Existing::Run { .. } => {
            return Err(RunError::Exists {
                dir: out_dir.to_path_buf(),
                what: e.describe(),
                hint: format!(
                    "resume it with: talus run --resume {}, replace it with --force, or choose another --out",
                    shell_quote(out_dir)
                ),
            })
        }
        e @ Existing::Foreign { .. } => {
            return Err(RunError::Exists {
                dir: out_dir.to_path_buf(),
                what: e.describe(),
                hint: "choose an empty or new --out (--force replaces only a run directory)"
                    .into(),
            })
        }
    }
    start_fresh(scene, build, out_dir, opts, lock)
}

/// Start the run in `out_dir` from step 0 (the directory is locked and holds nothing of
/// another run).
fn start_fresh<S, M>(
    scene: &S,
    build: impl FnOnce(&S) -> Result<M, SetupError> + Send,
    out_dir: &Path,
    opts: &RunOptions,
    lock: RunLock,
) -> Result<Summary, RunError>
where
    S: SceneSpec,
    M: Simulation + Checkpoint,
{
    let dir = RunDir::create(out_dir)?;
    dir.clear_checkpoints()?;
    let name = scene
        .header()
        .name
        .clone()
        .unwrap_or_else(|| opts.scene_name.clone());
    dir.write_status(&Status::new(RunState::Running, "running", 0, 0.0).named(&name))?;
    dir.write_scene(&scene_text(scene))?;
    dir.write_pieces(&[])?;
    in_pool(scene, dir, opts, build, None, lock)
}

/// Continue the run in `dir` (written by [`run_scene`] for this `scene`, which the caller
/// reads from `dir/scene.toml`) from its newest valid checkpoint. A checkpoint that fails
/// its checks is reported on stderr, renamed `*.ckpt.corrupt` and the next older one is
/// tried; one written for another scene (scene.toml edited since) is left as it is and the
/// resume refused, so that undoing the edit brings it back. Refused when the run is
/// complete, or locked by a live process. A run with no checkpoint at all (killed or out of
/// disk before its first) starts again from its scene.toml: it had computed nothing that a
/// restart loses. `build` may skip work the checkpoint overwrites (SPH:
/// `SphSimulation::for_resume` skips settling).
pub fn resume_scene<S, M>(
    scene: &S,
    build: impl FnOnce(&S) -> Result<M, SetupError> + Send,
    dir: &Path,
    opts: &RunOptions,
) -> Result<Summary, RunError>
where
    S: SceneSpec,
    M: Simulation + Checkpoint,
{
    check_threads(opts.threads)?;
    let refuse = |why: String| RunError::Resume {
        dir: dir.to_path_buf(),
        why,
    };
    let lock = RunLock::acquire(dir)?;
    let status = run_status(dir, true);
    if status == "complete" {
        return Err(refuse(
            "the run is complete (status.json); there is nothing to resume".into(),
        ));
    }
    if status == "killed" && !opts.quiet {
        crate::note!(
            "{}: status.json says \"running\" but no process holds its lock: the run was killed",
            dir.display()
        );
    }
    let hash = fnv1a64(scene_text(scene).as_bytes());
    let mut skipped = Vec::new();
    let mut other_scene = None;
    let mut chosen = None;
    for (step, path) in list_checkpoints(dir) {
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) => {
                skipped.push(format!("{}: {e}", path.display()));
                continue;
            }
        };
        match CheckpointReader::open(&bytes, hash) {
            Ok(_) => {
                chosen = Some((step, path, bytes));
                break;
            }
            // Sound, but for another scene.toml: kept, so that undoing the edit resumes.
            Err(CheckpointError::Scene { .. }) => {
                other_scene.get_or_insert(path);
            }
            Err(e) => {
                let aside = path.with_extension("ckpt.corrupt");
                let _ = std::fs::rename(&path, &aside);
                crate::note!(
                    "warning: skipping checkpoint {}: {e} (moved to {})",
                    path.display(),
                    aside.display()
                );
                skipped.push(format!("{}: {e}", path.display()));
            }
        }
    }
    let Some((step, path, bytes)) = chosen else {
        if let Some(checkpoint) = other_scene {
            return Err(RunError::SceneChanged {
                dir: dir.to_path_buf(),
                checkpoint,
            });
        }
        if !skipped.is_empty() {
            return Err(refuse(format!(
                "no valid checkpoint: {}",
                skipped.join("; ")
            )));
        }
        if !opts.quiet {
            let pouring = std::fs::read_dir(dir)
                .into_iter()
                .flatten()
                .flatten()
                .any(|e| is_pour_checkpoint(&e.file_name().to_string_lossy()));
            if pouring {
                crate::note!(
                    "{} stopped during its pour: starting it again from its scene.toml, with the pour's checkpoint",
                    dir.display()
                );
            } else {
                crate::note!(
                    "no checkpoint in {} (the run stopped before its first one): starting it again from its scene.toml",
                    dir.join("checkpoints").display()
                );
            }
        }
        let mut restart = opts.clone();
        restart.scene_name = status_scene_name(dir).unwrap_or_else(|| opts.scene_name.clone());
        clear(dir, &kept_for_restart).map_err(|source| OutputError {
            path: dir.to_path_buf(),
            source,
        })?;
        return start_fresh(scene, build, dir, &restart, lock);
    };
    if !opts.quiet {
        crate::note!("resuming from {}", path.display());
    }
    let rundir = RunDir::create(dir)?;
    remove_stray_temporaries(dir);
    let name = status_scene_name(dir).unwrap_or_default();
    let resumed = format!("running (resumed from the checkpoint at step {step})");
    rundir.write_status(&Status::new(RunState::Running, resumed, step, 0.0).named(&name))?;
    in_pool(scene, rundir, opts, build, Some((path, bytes)), lock)
}

/// Most worker threads per core `--threads` may ask for: more only costs (each thread has
/// its stack and its share of every parallel loop) and can load a shared machine for long.
pub const MAX_THREADS_PER_CORE: usize = 4;

/// Refuse a thread count above [`MAX_THREADS_PER_CORE`] × the available cores.
fn check_threads(threads: usize) -> Result<(), RunError> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if threads > MAX_THREADS_PER_CORE * cores {
        return Err(RunError::Threads {
            threads,
            message: format!(
                "at most {MAX_THREADS_PER_CORE} x the {cores} available cores = {} (0: one per core)",
                MAX_THREADS_PER_CORE * cores
            ),
        });
    }
    Ok(())
}

/// The scene name a run started with, as `status.json` records it.
fn status_scene_name(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("status.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v["scene"].as_str().map(str::to_string)
}

/// Before a restart from scene.toml, what to keep of the stopped start: the scene itself
/// (the caller has read it), the settled DEM packing (keyed by the scene and checksummed: a
/// restart need not pour again) and the checkpoint of an unfinished pour (which it resumes).
fn kept_for_restart(name: &str) -> bool {
    name == "scene.toml"
        || (name.starts_with("dem-packing-") && name.ends_with(".bin"))
        || is_pour_checkpoint(name)
}

/// `dem-pour-KEY.ckpt`: the state of a DEM pour not yet settled (`dem::packing`).
fn is_pour_checkpoint(name: &str) -> bool {
    name.starts_with("dem-pour-") && name.ends_with(".ckpt")
}

/// `path` as a shell word: unchanged when it holds only characters no shell treats
/// specially, else in single quotes (a `'` written `'\''`), so a resume hint can be pasted.
pub fn shell_quote(path: &Path) -> String {
    let s = path.display().to_string();
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+=:,@%".contains(c));
    if plain {
        s
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// Remove the `.NAME.tmp-PID` files an atomic write leaves when the process is killed
/// in the middle of it (best effort: they are only clutter).
fn remove_stray_temporaries(dir: &Path) {
    for sub in ["", "frames", "checkpoints"] {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name();
            let name = name.to_string_lossy();
            if name.starts_with('.') && name.contains(".tmp-") {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

/// The scene as run, as TOML: stored as scene.toml, and hashed into every checkpoint.
pub fn scene_text<S: SceneSpec>(scene: &S) -> String {
    toml::to_string(scene).unwrap_or_else(|e| format!("# scene not serialisable: {e}\n"))
}

/// Run inside a rayon pool of the requested size; record any failure in status.json.
fn in_pool<S, M>(
    scene: &S,
    dir: RunDir,
    opts: &RunOptions,
    build: impl FnOnce(&S) -> Result<M, SetupError> + Send,
    resume: Option<(PathBuf, Vec<u8>)>,
    // Held until the run has written its last file.
    _lock: RunLock,
) -> Result<Summary, RunError>
where
    S: SceneSpec,
    M: Simulation + Checkpoint,
{
    let out_dir = dir.root().to_path_buf();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| RunError::Threads {
            threads: opts.threads,
            message: e.to_string(),
        });
    let result = pool.and_then(|pool| {
        let threads = pool.current_num_threads();
        pool.install(|| {
            // A panic (a bug, or `capacity overflow`) becomes a failed status with its
            // message instead of a directory that says "running" for ever.
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                Run::new(scene, dir, opts, threads).and_then(|run| run.go(build, resume))
            }))
            .unwrap_or_else(|p| Err(RunError::Panicked(panic_message(p.as_ref()))))
        })
    });
    let result = result.map_err(|e| match e {
        RunError::Output(source) if !list_checkpoints(&out_dir).is_empty() => {
            RunError::CheckpointWrite {
                dir: out_dir.clone(),
                source,
            }
        }
        e => e,
    });
    if let Err(e) = &result {
        // Best effort: when even this cannot be written, the error itself says why.
        let name = status_scene_name(&out_dir).unwrap_or_default();
        let _ = write_status_at(&out_dir, &failed_status(e).named(&name));
    }
    result
}

/// The message of a caught panic (`panic!` with a literal or a formatted string).
fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

fn failed_status(e: &RunError) -> Status {
    let mut s = Status::new(RunState::Failed, e.to_string(), 0, 0.0);
    match e {
        RunError::Physics(p) => {
            s.step = p.step;
            s.particle = Some(p.particle);
            s.quantity = Some(p.quantity.to_string());
        }
        RunError::Incomplete { step, t_s, .. } => {
            s.step = *step;
            s.t_s = *t_s;
        }
        RunError::Interrupted { step, t_s, .. } => {
            s.status = RunState::Interrupted;
            s.step = *step;
            s.t_s = *t_s;
        }
        RunError::InterruptedSetup { .. } => s.status = RunState::Interrupted,
        _ => {}
    }
    s
}

fn write_status_at(out_dir: &Path, status: &Status) -> Result<(), OutputError> {
    let text = serde_json::to_string_pretty(status).unwrap_or_default() + "\n";
    let path: PathBuf = out_dir.join("status.json");
    crate::output::write_atomic(&path, text.as_bytes())
        .map_err(|source| OutputError { path, source })
}

/// One run in progress: the scene's numbers, the directory, and what has been recorded.
struct Run<'a, S: SceneSpec> {
    scene: &'a S,
    dir: RunDir,
    opts: &'a RunOptions,
    threads: usize,
    rule: StopRule,
    t_f_est_s: f64,
    rows: Vec<HistoryRow>,
    dt_samples: Vec<f64>,
    scene_hash: u64,
    /// Wall-clock seconds spent before this process (a resumed run).
    wall_before_s: f64,
    /// `[scene] name`, else the name the run started with (kept across a resume).
    scene_name: String,
    /// The pieces before this process (pieces.csv) and this one's, open-ended: its
    /// `to_step` and `wall_seconds` are set at every checkpoint and at the stop.
    pieces: Vec<Piece>,
}

/// The runner's own evolving state at the top of a loop iteration (with the solver's, what
/// a checkpoint holds).
struct Cadences {
    frames: Cadence,
    probes: Cadence,
}

/// This process's part of the run, as the loop and the checkpoints need it: the cadences,
/// E_Pi (the potential energy at t = 0, which the stop rule measures against), when this
/// process started (its piece's wall time), and the step it resumed at, where the
/// checkpoint it resumed from is not written again.
struct Leg {
    cadences: Cadences,
    e_pi: f64,
    started: Instant,
    resumed_at: Option<u64>,
}

/// The runner's recorded state at the top of a loop iteration, before that iteration's
/// history row: what the stop's checkpoint holds.
struct Top {
    probes: Cadence,
    rows: usize,
    dt_samples: usize,
}

/// How the stepping ended.
enum Ended {
    /// The stop rule, with the state at the top of the last iteration.
    Stopped { reason: StopReason, top: Top },
    /// Before the stop rule.
    Cut(CutShort),
}

/// What ended the stepping before the stop rule.
enum CutShort {
    /// An interrupt, at this progress (its checkpoint written).
    Interrupted(Progress),
    /// The solver failed or the time step fell below its floor.
    Failed(PhysicsError),
}

/// When a checkpoint is due during the run: every `checkpoint_every_steps` steps and every
/// `checkpoint_interval_s` of wall-clock time, never at the step the run resumed at (its
/// checkpoint is the one it resumed from).
struct CheckpointsDue {
    every_steps: Option<u64>,
    interval: Option<Duration>,
    last: Instant,
    resumed_at: Option<u64>,
}

impl CheckpointsDue {
    fn new(out: &OutputSpec, resumed_at: Option<u64>) -> Self {
        Self {
            every_steps: out.checkpoint_every_steps,
            interval: (out.checkpoint_interval_s > 0.0)
                .then(|| Duration::from_secs_f64(out.checkpoint_interval_s)),
            last: Instant::now(),
            resumed_at,
        }
    }

    /// Whether one is due at the top of the iteration at `step`.
    fn at(&self, step: u64) -> bool {
        let by_steps = self
            .every_steps
            .is_some_and(|n| step > 0 && step.is_multiple_of(n));
        let by_clock = self.interval.is_some_and(|i| self.last.elapsed() >= i);
        (by_steps || by_clock) && self.resumed_at != Some(step)
    }

    /// One was written now: the clock starts again.
    fn taken(&mut self) {
        self.last = Instant::now();
    }
}

impl<'a, S: SceneSpec> Run<'a, S> {
    fn new(
        scene: &'a S,
        dir: RunDir,
        opts: &'a RunOptions,
        threads: usize,
    ) -> Result<Self, RunError> {
        let est = scene.estimate();
        let t_f_est_s = est.estimated_steps as f64 * est.dt_seconds;
        let t_f_est_s = if t_f_est_s > 0.0 && t_f_est_s.is_finite() {
            t_f_est_s
        } else {
            1.0
        };
        let mut dir = dir;
        dir.set_frame_format(FrameFormat {
            vtu: scene.output().vtu_format,
            t_f_est_s,
            released: matches!(scene.wall().motion, WallMotion::Release),
        });
        Ok(Self {
            rule: StopRule::from_spec(scene.stop(), scene.geometry()),
            t_f_est_s,
            scene,
            dir,
            opts,
            threads,
            rows: Vec::with_capacity(scene.output().history_rows as usize + 2),
            dt_samples: Vec::new(),
            scene_hash: fnv1a64(scene_text(scene).as_bytes()),
            wall_before_s: 0.0,
            pieces: vec![Piece {
                from_step: 0,
                to_step: 0,
                wall_seconds: 0.0,
                threads,
                cpu: cpu_model(),
                started_unix_s: std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map_or(0, |d| d.as_secs()),
                build: opts.build.clone(),
            }],
            scene_name: scene
                .header()
                .name
                .clone()
                .unwrap_or_else(|| opts.scene_name.clone()),
        })
    }

    /// Build (or restore) the solver, step it to the stop, and write what the stop calls for.
    fn go<M: Simulation + Checkpoint>(
        mut self,
        build: impl FnOnce(&S) -> Result<M, SetupError>,
        resume: Option<(PathBuf, Vec<u8>)>,
    ) -> Result<Summary, RunError> {
        let started = Instant::now();
        let mut sim = self.build_solver(build)?;
        let mut leg = self.start_leg(&mut sim, resume.as_ref(), started)?;
        let mut reporter = self.reporter();
        let (reason, top) = match self.step_to_stop(&mut sim, &mut leg, &mut reporter)? {
            Ended::Stopped { reason, top } => (reason, top),
            Ended::Cut(cut) => return Err(self.cut_short(cut, reporter)),
        };
        self.checkpoint_stop(&sim, &leg, top)?;
        self.write_last_frame(&sim)?;
        let p = sim.progress();
        reporter.finish(&format!(
            "{} at t = {:.5} s after {} steps",
            reason.describe(),
            p.time_s,
            p.step
        ));
        if !reason.is_complete() {
            self.write_profile(&sim);
            return Err(RunError::Incomplete {
                reason,
                step: p.step,
                t_s: p.time_s,
            });
        }
        self.complete(&sim, &reason, &leg)
    }

    /// This process's leg of the run: from t = 0, or from the checkpoint `resume` (its path
    /// and bytes).
    fn start_leg<M: Simulation + Checkpoint>(
        &mut self,
        sim: &mut M,
        resume: Option<&(PathBuf, Vec<u8>)>,
        started: Instant,
    ) -> Result<Leg, RunError> {
        let mut cadences = self.cadences();
        let mut e_pi = sim.energies().potential_j;
        let mut resumed_at = None;
        if let Some((path, bytes)) = resume {
            e_pi = self.restore(sim, &mut cadences, path, bytes)?;
            resumed_at = Some(sim.progress().step);
        }
        Ok(Leg {
            cadences,
            e_pi,
            started,
            resumed_at,
        })
    }

    /// The error of a run that an interrupt or a failure ended before its stop, after the
    /// last progress line (and, for a failure, the history and frame index so far).
    fn cut_short(&self, cut: CutShort, reporter: Reporter) -> RunError {
        match cut {
            CutShort::Interrupted(p) => {
                reporter.finish(&format!("interrupted at step {}", p.step));
                RunError::Interrupted {
                    step: p.step,
                    t_s: p.time_s,
                    dir: self.dir.root().to_path_buf(),
                }
            }
            CutShort::Failed(err) => {
                reporter.finish(&format!("failed: {err}"));
                let written = self
                    .dir
                    .write_history(&self.rows)
                    .and_then(|()| self.dir.write_pvd());
                match written {
                    Ok(()) => err.into(),
                    Err(e) => e.into(),
                }
            }
        }
    }

    /// Whether an interrupt (SIGINT, SIGTERM, SIGHUP) has been asked for.
    fn interrupted(&self) -> bool {
        self.opts
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    }

    /// The solver from `build`; a setup cut short by an interrupt is reported as such.
    fn build_solver<M>(
        &self,
        build: impl FnOnce(&S) -> Result<M, SetupError>,
    ) -> Result<M, RunError> {
        build(self.scene).map_err(|e| {
            if self.interrupted() {
                RunError::InterruptedSetup {
                    why: e.0,
                    dir: self.dir.root().to_path_buf(),
                }
            } else {
                RunError::Setup(e)
            }
        })
    }

    /// The frame and history cadences of a run from t = 0.
    fn cadences(&self) -> Cadences {
        let out = self.scene.output();
        // Frames at k·t_f,est/(N − 1), k = 0, 1, …; the one at t_n = 1 is the stop's own frame.
        Cadences {
            frames: Cadence::new(
                out.frames as u64,
                self.t_f_est_s,
                OVERRUN_FACTOR * out.frames as u64,
            ),
            probes: Cadence::new(
                out.history_rows as u64,
                self.t_f_est_s,
                OVERRUN_FACTOR * out.history_rows as u64,
            ),
        }
    }

    /// Restore the runner (`c`, rows, stop hold, probes) and the solver from the checkpoint
    /// `bytes` read from `path`, and start this process's piece at its step; returns E_Pi.
    fn restore<M: Simulation + Checkpoint>(
        &mut self,
        sim: &mut M,
        c: &mut Cadences,
        path: &Path,
        bytes: &[u8],
    ) -> Result<f64, RunError> {
        let err = |source| RunError::Checkpoint {
            path: path.to_path_buf(),
            source,
        };
        let mut r = CheckpointReader::open(bytes, self.scene_hash).map_err(err)?;
        let e_pi = self.load_runner(&mut r, c).map_err(err)?;
        sim.load_state(&mut r).map_err(err)?;
        // The stop rule's hold and the history's probes follow the solver's state; a
        // checkpoint of an older layout, without them, resumes with no hold in progress
        // and NaN probes in the rows it recorded.
        if r.remaining() != 0 {
            self.load_hold(&mut r).map_err(err)?;
        }
        if r.remaining() != 0 {
            self.load_probes(&mut r).map_err(err)?;
        }
        if r.remaining() != 0 {
            return Err(err(CheckpointError::Truncated(format!(
                "{} bytes left unread",
                r.remaining()
            ))));
        }
        let step = sim.progress().step;
        let mut before = pieces_before(self.dir.read_pieces(), step, self.wall_before_s);
        let mut this = self.pieces.pop().expect("the runner's own piece");
        (this.from_step, this.to_step) = (step, step);
        before.push(this);
        self.pieces = before;
        Ok(e_pi)
    }

    /// The progress line on stderr (none with `--quiet`).
    fn reporter(&self) -> Reporter {
        let shown = Shown {
            kinetic_threshold: self.rule.kinetic_energy_fraction,
            release: matches!(self.scene.wall().motion, WallMotion::Release),
        };
        Reporter::new(self.opts.quiet, self.t_f_est_s, shown)
    }

    /// Step until the stop rule, an interrupt or a failure ends the run. Each iteration, in
    /// this order: interrupt, checkpoint when due, history row when due, stop test, frame
    /// when due, progress line, one step.
    fn step_to_stop<M: Simulation + Checkpoint>(
        &mut self,
        sim: &mut M,
        leg: &mut Leg,
        reporter: &mut Reporter,
    ) -> Result<Ended, RunError> {
        let out = self.scene.output();
        let est = self.scene.estimate();
        // The rest test costs a pass over the particles (energies, wall contact): made every
        // `check_every` steps, at most ~20 000 times over the estimated run, so t_f is
        // resolved to 1/20 000 of it; the limits are tested every step.
        let check_every = (est.estimated_steps / 20_000).max(1);
        let dt_floor = DT_FLOOR_FRACTION * est.dt_seconds;
        let mut due = CheckpointsDue::new(out, leg.resumed_at);
        loop {
            let p = sim.progress();
            // Checkpoints are taken here, before anything of this iteration, so a resumed
            // run re-enters the loop exactly where the checkpoint left it.
            if self.interrupted() {
                // The checkpoint before any output: after SIGHUP the terminal may be gone.
                self.checkpoint(sim, &leg.cadences, leg.e_pi, leg.started)?;
                return Ok(Ended::Cut(CutShort::Interrupted(p)));
            }
            if due.at(p.step) {
                self.checkpoint(sim, &leg.cadences, leg.e_pi, leg.started)?;
                due.taken();
            }
            let top = Top {
                probes: leg.cadences.probes,
                rows: self.rows.len(),
                dt_samples: self.dt_samples.len(),
            };
            if leg.cadences.probes.due(p.time_s) {
                self.probe(sim);
            }
            if let Some(reason) = self.stop_test(sim, &p, check_every, leg.e_pi) {
                return Ok(Ended::Stopped { reason, top });
            }
            if out.frames > 1 && leg.cadences.frames.due(p.time_s) {
                self.frame(sim)?;
            }
            reporter.update(&p, || {
                let e = sim.energies();
                (e.kinetic_j + e.kinetic_rot_j.unwrap_or(0.0)) / leg.e_pi
            });
            let stepped = sim.step().and_then(|()| time_step_floor(sim, dt_floor));
            if let Err(err) = stepped {
                return Ok(Ended::Cut(CutShort::Failed(err)));
            }
        }
    }

    /// The stop rule at `p`: the limits every step, the rest test every `check_every` steps.
    fn stop_test<M: Simulation>(
        &mut self,
        sim: &M,
        p: &Progress,
        check_every: u64,
        e_pi: f64,
    ) -> Option<StopReason> {
        // Contact first: while the wall touches the soil the energies are not needed.
        if !p.step.is_multiple_of(check_every) {
            self.rule.limit_reached(p)
        } else if sim.wall_in_contact() {
            self.rule.wall_in_contact();
            self.rule.limit_reached(p)
        } else {
            self.rule.check(p, &sim.energies(), false, e_pi)
        }
    }

    /// The stop's checkpoint, as of the top of the last iteration (so that a run killed
    /// while writing its summary resumes to the same end): without the history row that
    /// iteration recorded, which is put back after.
    fn checkpoint_stop<M: Simulation + Checkpoint>(
        &mut self,
        sim: &M,
        leg: &Leg,
        top: Top,
    ) -> Result<(), RunError> {
        let c_top = Cadences {
            frames: leg.cadences.frames,
            probes: top.probes,
        };
        let (rows_now, dt_now) = (
            self.rows.split_off(top.rows),
            self.dt_samples.split_off(top.dt_samples),
        );
        if leg.resumed_at != Some(sim.progress().step) {
            self.checkpoint(sim, &c_top, leg.e_pi, leg.started)?;
        }
        self.rows.extend(rows_now);
        self.dt_samples.extend(dt_now);
        Ok(())
    }

    /// The history row and frame of the stop itself, and the frame index.
    fn write_last_frame<M: Simulation>(&mut self, sim: &M) -> Result<(), RunError> {
        if self.rows.last().map(|r| r.step) != Some(sim.progress().step) {
            self.probe(sim);
        }
        if self.scene.output().frames > 0 {
            self.frame(sim)?;
        }
        Ok(self.dir.write_pvd()?)
    }

    /// A complete run: its piece, summary.json and status.json "complete", in that order.
    fn complete<M: Simulation>(
        &mut self,
        sim: &M,
        reason: &StopReason,
        leg: &Leg,
    ) -> Result<Summary, RunError> {
        let elapsed_s = leg.started.elapsed().as_secs_f64();
        let wall_s = self.wall_before_s + elapsed_s;
        self.record_piece(sim.progress().step, elapsed_s)?;
        let summary = self.summarise(sim, leg.e_pi, wall_s)?;
        self.dir.write_summary(&summary)?;
        let p = sim.progress();
        self.dir.write_status(&Status::new(
            RunState::Complete,
            reason.describe(),
            p.step,
            p.time_s,
        ))?;
        Ok(summary)
    }

    /// Write a checkpoint of the solver and of the runner state `c` (with the rows and time
    /// step samples recorded so far) and keep the newest [`CHECKPOINTS_KEPT`].
    fn checkpoint<M: Simulation + Checkpoint>(
        &mut self,
        sim: &M,
        c: &Cadences,
        e_pi: f64,
        started: Instant,
    ) -> Result<(), RunError> {
        let elapsed_s = started.elapsed().as_secs_f64();
        let mut w = CheckpointWriter::new();
        w.section("runner");
        w.value(e_pi);
        w.value(self.wall_before_s + elapsed_s);
        w.value(c.frames);
        w.value(c.probes);
        w.array(&self.rows);
        w.array(&self.dt_samples);
        w.array(&self.dir.frame_times());
        w.array(self.scene_name.as_bytes());
        sim.save_state(&mut w);
        w.section("stop hold");
        let hold = self.rule.hold();
        w.value(hold.is_some());
        let h = hold.unwrap_or(Hold {
            since_s: 0.0,
            potential_j: 0.0,
        });
        w.value(h.since_s);
        w.value(h.potential_j);
        w.section("history probes");
        let probes: Vec<[f64; 4]> = self
            .rows
            .iter()
            .map(|r| {
                let [lo, mean, hi] = r.density_kg_per_m3.unwrap_or([f64::NAN; 3]);
                [r.front_m, lo, mean, hi]
            })
            .collect();
        w.array(&probes);
        let p = sim.progress();
        let bytes = w.finish(self.scene_hash, p.step);
        let dir = self.dir.root().to_path_buf();
        self.dir
            .write_checkpoint(p.step, &bytes, CHECKPOINTS_KEPT)
            .map_err(|source| {
                if list_checkpoints(&dir).is_empty() {
                    RunError::FirstCheckpointWrite { dir, source }
                } else {
                    RunError::CheckpointWrite { dir, source }
                }
            })?;
        self.record_piece(p.step, elapsed_s)?;
        // What a reader of a running run sees: how far it can be resumed from.
        let reason = format!("running; last checkpoint at step {}", p.step);
        let status = Status::new(RunState::Running, reason, p.step, p.time_s);
        Ok(self.dir.write_status(&status.named(&self.scene_name))?)
    }

    /// This process's piece ends, for now, at `step` after `elapsed_s`: rewrite pieces.csv.
    fn record_piece(&mut self, step: u64, elapsed_s: f64) -> Result<(), RunError> {
        if let Some(this) = self.pieces.last_mut() {
            (this.to_step, this.wall_seconds) = (step, elapsed_s);
        }
        Ok(self.dir.write_pieces(&self.pieces)?)
    }

    /// Read back what [`checkpoint`](Self::checkpoint) wrote before the solver's state;
    /// returns E_Pi.
    fn load_runner(
        &mut self,
        r: &mut CheckpointReader<'_>,
        c: &mut Cadences,
    ) -> Result<f64, CheckpointError> {
        r.section("runner")?;
        let e_pi = r.value()?;
        self.wall_before_s = r.value()?;
        c.frames = c.frames.resumed(r.value()?);
        c.probes = c.probes.resumed(r.value()?);
        r.array_into(&mut self.rows)?;
        r.array_into(&mut self.dt_samples)?;
        let frames: Vec<f64> = r.array()?;
        self.dir.restore_frames(&frames);
        let name: Vec<u8> = r.array()?;
        self.scene_name = String::from_utf8_lossy(&name).into_owned();
        Ok(e_pi)
    }

    /// Read back the stop rule's hold, written after the solver's state.
    fn load_hold(&mut self, r: &mut CheckpointReader<'_>) -> Result<(), CheckpointError> {
        r.section("stop hold")?;
        let held: bool = r.value()?;
        let hold = Hold {
            since_s: r.value()?,
            potential_j: r.value()?,
        };
        self.rule.restore_hold(held.then_some(hold));
        Ok(())
    }

    /// Read back the history's front and density range, one per row.
    fn load_probes(&mut self, r: &mut CheckpointReader<'_>) -> Result<(), CheckpointError> {
        r.section("history probes")?;
        let probes: Vec<[f64; 4]> = r.array()?;
        if probes.len() != self.rows.len() {
            return Err(CheckpointError::Truncated(format!(
                "{} history probes for {} rows",
                probes.len(),
                self.rows.len()
            )));
        }
        for (row, [front, lo, mean, hi]) in self.rows.iter_mut().zip(probes) {
            row.front_m = front;
            row.density_kg_per_m3 = (!lo.is_nan()).then_some([lo, mean, hi]);
        }
        Ok(())
    }

    /// Record one history row (and a time-step sample).
    fn probe<M: Simulation>(&mut self, sim: &M) {
        let p = sim.progress();
        let e = sim.energies();
        let view = sim.view();
        let r_probe = (0.1 * self.scene.geometry().r_i_m).max(view.spacing_m);
        self.rows.push(HistoryRow {
            step: p.step,
            t_s: p.time_s,
            wall_radius_m: p.wall_radius_m,
            kinetic_j: e.kinetic_j,
            potential_j: e.potential_j,
            h_center_m: h_center(&view, r_probe),
            h_wall_m: h_wall(&view, p.wall_radius_m),
            kinetic_rot_j: e.kinetic_rot_j,
            front_m: front(&view),
            density_kg_per_m3: density_range(&view),
        });
        if p.step > 0 {
            self.dt_samples.push(p.dt_s);
        }
    }

    fn frame<M: Simulation>(&mut self, sim: &M) -> Result<(), RunError> {
        self.dir.write_frame(&sim.view(), &sim.progress())?;
        self.dir.write_history(&self.rows)?;
        self.dir.write_pvd()?;
        Ok(())
    }

    fn write_profile<M: Simulation>(&self, sim: &M) -> crate::observables::Profile {
        let view = sim.view();
        let profile = deposit_profile(&view, self.scene.geometry().r_i_m, view.spacing_m);
        // The summary reports a failure to write; here the profile is still returned.
        let _ = self.dir.write_profile(&profile);
        profile
    }

    fn summarise<M: Simulation>(
        &mut self,
        sim: &M,
        e_pi: f64,
        wall_seconds: f64,
    ) -> Result<Summary, RunError> {
        let view = sim.view();
        let g = self.scene.geometry();
        let r_i = g.r_i_m;
        let profile = deposit_profile(&view, r_i, view.spacing_m);
        self.dir.write_profile(&profile)?;
        self.dir.write_history(&self.rows)?;
        let surface = repose_surface(&view, &profile);
        if let Some((s, _)) = &surface {
            self.dir.write_surface(s, r_i)?;
        }
        let deposit = Deposit::from_surface(&profile, surface.as_ref())?;
        let e_pf = sim.energies().potential_j;
        let nondeformed = nondeformed_radius(&view, &PAPER_STRAIN_THRESHOLDS).map(|radii| {
            radii
                .iter()
                .map(|r| (r.threshold.to_string(), r.r_n_m / r_i))
                .collect::<BTreeMap<_, _>>()
        });
        let p = sim.progress();
        self.dt_samples.push(p.dt_s);
        let dt_seconds = median(&mut self.dt_samples);
        let facts = RunFacts {
            particles: view.position.len(),
            steps: p.step,
            dt_seconds,
            simulated_seconds: p.time_s,
            wall_seconds,
            threads: self.threads,
            potential_j: (e_pi, e_pf),
        };
        Ok(Summary {
            nondeformed_radius_ratio: nondeformed,
            ..Summary::complete(self.scene, &self.scene_name, facts, &deposit)
        })
    }
}

/// Median (upper of the two middle values for an even count; total order); NaN when empty.
fn median(xs: &mut [f64]) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// The time-step floor ([`DT_FLOOR_FRACTION`]): a [`PhysicsError`] naming the fastest soil
/// particle (the solver does not say which particle limited the step).
fn time_step_floor<M: Simulation>(sim: &M, dt_floor: f64) -> Result<(), PhysicsError> {
    let p = sim.progress();
    if p.dt_s >= dt_floor || dt_floor.is_nan() || dt_floor <= 0.0 {
        return Ok(());
    }
    let v = sim.view().velocity;
    let speed2 = |k: usize| v[k][0] * v[k][0] + v[k][1] * v[k][1] + v[k][2] * v[k][2];
    let fastest = (0..v.len()).fold(0, |b, k| if speed2(k) > speed2(b) { k } else { b });
    Err(PhysicsError {
        step: p.step,
        particle: fastest,
        quantity: "dt",
        value: p.dt_s,
        why: "the time step fell below its floor, 1e-3 x the initial step (particle: the fastest one)",
    })
}
