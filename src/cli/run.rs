//! `talus run SCENE.toml --out DIR [--set k=v]... [--threads N] [--quiet]`: run a scene and
//! write its run directory (docs/run-directory.md); `talus run --resume DIR`: continue an
//! interrupted or killed run from its newest valid checkpoint.
//!
//! Ctrl-C (SIGINT), SIGTERM or SIGHUP (a closed terminal or ssh connection): the run stops at
//! the end of its current step, writes a checkpoint, sets status "interrupted" and exits
//! with 130 (SIGINT, SIGTERM; the code scripts and schedulers already expect) or 129
//! (SIGHUP, 128 + its number), saying how to resume; a second signal
//! exits at once (the last checkpoint stays). During a DEM pour, which comes before the
//! first step, the run gives up within 200 pour steps with the same exit code, and
//! `--resume` starts it again.
//!
//! The run directory is locked for the whole run (a second `run` or `--resume` into it is
//! refused, naming the holder's PID), and a directory that holds a run is never replaced
//! without `--force`.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

use talus_sims::dem::{DemScene, DemSimulation};
use talus_sims::output::Summary;
use talus_sims::runner::{resume_scene, run_scene, RunError, RunOptions};
use talus_sims::scene::{Method, ReferenceSpec, SceneSource, SceneSpec};
use talus_sims::sim::{Checkpoint, SetupError, SetupOptions, Simulation};
use talus_sims::sph::{SphScene, SphSimulation};

use super::CliResult;

#[derive(clap::Args, Debug)]
#[command(after_help = "Example:
  talus run scenes/quick-sph-a2.toml --out out/quick-sph-a2

Prints (stderr) a progress bar on a terminal, else a line every 10 s: the share of the
estimated t_f [%, at most 100], t [s], step, the wall radius [m] (not for a released wall) and
E_k/E_Pi [-]; past the estimate, \"settling\" or \"creeping\" with E_k/E_Pi against the rest
test's threshold. At the end one line: steps, t_f [s], h_f/r_i, (r_f - r_i)/r_i [-], the
repose angle [deg], dE/E_Pi [-] and the run directory (docs/run-directory.md: every file
and its units). DEM packings are cached in $TALUS_CACHE, else $XDG_CACHE_HOME/talus, else
~/.cache/talus (see `talus cache`).")]
pub struct Args {
    /// The scene file (TOML).
    #[arg(required_unless_present = "resume")]
    pub scene: Option<PathBuf>,
    /// The run directory to write (created if needed). One that holds a run is refused
    /// unless `--force`.
    #[arg(long, required_unless_present = "resume")]
    pub out: Option<PathBuf>,
    /// Override a scene value by its dotted path, e.g. `--set material.friction_deg=25`
    /// (repeatable; the value is TOML, else a string). Validated like the file.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Continue the run in DIR (its scene.toml, its newest valid checkpoint); the result
    /// is bitwise that of the uninterrupted run.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["scene", "out", "sets"])]
    pub resume: Option<PathBuf>,
    /// Worker threads (0: all cores). Results are bitwise identical for any count.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// No progress bar or log lines.
    #[arg(long)]
    pub quiet: bool,
    /// Replace the run already in `--out` (every file of it is removed first), and run a
    /// scene over the limits `talus check` warns about (memory, particle-steps).
    #[arg(long)]
    pub force: bool,
}

/// Exit code of a run stopped by `signal`: 128 + SIGINT = 130 for SIGINT and SIGTERM (as
/// before SIGHUP was handled), 128 + SIGHUP = 129 for SIGHUP.
fn exit_code(signal: usize) -> i32 {
    if signal == signal_hook::consts::SIGHUP as usize {
        129
    } else {
        130
    }
}

pub fn main(args: Args) -> CliResult {
    let (scene_path, out, sets) = match &args.resume {
        Some(dir) => (dir.join("scene.toml"), dir.clone(), Vec::new()),
        None => match (&args.scene, &args.out) {
            (Some(s), Some(o)) => (s.clone(), o.clone(), args.sets.clone()),
            _ => return Err("give SCENE and --out DIR, or --resume DIR".into()),
        },
    };
    if args.resume.is_some() && !scene_path.is_file() {
        return Err(format!(
            "cannot resume {}: no scene.toml there (not a talus run directory)",
            out.display()
        )
        .into());
    }
    let source = SceneSource::read(&scene_path, &sets)?;
    let interrupt = Arc::new(AtomicBool::new(false));
    let signal = Arc::new(AtomicUsize::new(0));
    install_interrupt_handler(&interrupt, &signal)?;
    let opts = RunOptions {
        threads: args.threads,
        quiet: args.quiet,
        // A resumed run takes its name from the checkpoint.
        scene_name: args.scene.as_deref().map(file_stem).unwrap_or_default(),
        interrupt: Some(interrupt.clone()),
        // Version and commit (build.rs), for the ledger of pieces.
        build: env!("TALUS_BUILD").into(),
        force: args.force,
    };
    let result = dispatch(
        source.method()?,
        &source,
        &out,
        &opts,
        args.resume.is_some(),
    );
    let summary = match result {
        Ok(s) => s,
        Err(e) => {
            let code = exit_code(signal.load(Ordering::Relaxed));
            if let Some(RunError::Interrupted { .. } | RunError::InterruptedSetup { .. }) =
                e.downcast_ref::<RunError>()
            {
                talus_sims::note!("{e}");
                std::process::exit(code);
            }
            // Interrupted before the first step (during a pour): same exit code.
            if interrupt.load(Ordering::Relaxed) {
                talus_sims::note!("error: {e}");
                std::process::exit(code);
            }
            return Err(e);
        }
    };
    // A closed stdout (`| head`) loses this line, not the run's exit status.
    let _ = writeln!(
        std::io::stdout(),
        "{}: complete after {} steps, t_f = {:.4} s: h_f/r_i = {:.4}, (r_f - r_i)/r_i = {:.4}, \
         repose angle = {:.2} deg, dE/E_Pi = {:.4} -> {}",
        summary.scene,
        summary.steps,
        summary.simulated_seconds,
        summary.final_height_ratio,
        summary.runout_ratio,
        summary.repose_angle_deg,
        summary.dissipated_energy_ratio,
        out.display()
    );
    if let Some(r) = reference_of(&source) {
        let _ = writeln!(
            std::io::stdout(),
            "{}: without its shortcuts ({}) the same column gave h_f/r_i = {:.4}, \
             (r_f - r_i)/r_i = {:.4}, repose angle = {:.2} deg (measured, {}); this run differs \
             by {:+.4}, {:+.4}, {:+.2} deg",
            summary.scene,
            r.overrides.join(" "),
            r.final_height_ratio,
            r.runout_ratio,
            r.repose_deg,
            r.measured_in,
            summary.final_height_ratio - r.final_height_ratio,
            summary.runout_ratio - r.runout_ratio,
            summary.repose_angle_deg - r.repose_deg,
        );
    }
    Ok(())
}

/// The scene's `[scene.reference]` as run (the loader has dropped it if a `--set` changed
/// the column).
fn reference_of(source: &SceneSource) -> Option<ReferenceSpec> {
    let value = source.table().get("scene")?.get("reference")?;
    value.clone().try_into().ok()
}

/// SIGINT, SIGTERM and SIGHUP set `flag` (the runner checkpoints and stops) and record
/// which signal in `signal` (for the exit code); a second one while the flag is set exits
/// at once. signal-hook rather than ctrlc: it sets atomics from the handler itself
/// (async-signal-safe, no extra thread) and covers SIGTERM, which batch schedulers send
/// before killing a job, and SIGHUP, which a closed terminal or ssh connection sends.
fn install_interrupt_handler(
    flag: &Arc<AtomicBool>,
    signal: &Arc<AtomicUsize>,
) -> Result<(), std::io::Error> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    for sig in [SIGINT, SIGTERM, SIGHUP] {
        signal_hook::flag::register_conditional_shutdown(
            sig,
            exit_code(sig as usize),
            flag.clone(),
        )?;
        signal_hook::flag::register_usize(sig, signal.clone(), sig as usize)?;
        signal_hook::flag::register(sig, flag.clone())?;
    }
    Ok(())
}

/// The one place that knows the solvers: one line per method.
fn dispatch(
    method: Method,
    source: &SceneSource,
    out: &Path,
    opts: &RunOptions,
    resume: bool,
) -> Result<Summary, Box<dyn std::error::Error>> {
    let setup = SetupOptions {
        run_dir: Some(out.to_path_buf()),
        interrupt: opts.interrupt.clone(),
        pour_log_every: (!opts.quiet).then_some(std::time::Duration::from_secs(10)),
        ..Default::default()
    };
    match (method, resume) {
        (Method::Sph, false) => run_as(source, out, opts, false, |s: &SphScene| {
            SphSimulation::new(s, &setup)
        }),
        // Settling is overwritten by the checkpoint: skip it.
        (Method::Sph, true) => run_as(source, out, opts, true, SphSimulation::for_resume),
        (Method::Dem, _) => run_as(source, out, opts, resume, |s: &DemScene| {
            let sim = DemSimulation::new(s, &setup)?;
            // The pour decides the grain count and porosity (the paper's n = 0.42): say what
            // it gave, against the target, before hours of collapse.
            if !opts.quiet {
                let target = s.packing.porosity_target;
                talus_sims::note!("{} (target {target})", sim.packing_report());
            }
            Ok(sim)
        }),
    }
}

/// Type, validate and run (or resume) `source` as scene type `S` with solver `M`.
fn run_as<S: SceneSpec, M: Simulation + Checkpoint>(
    source: &SceneSource,
    out: &Path,
    opts: &RunOptions,
    resume: bool,
    build: impl FnOnce(&S) -> Result<M, SetupError> + Send,
) -> Result<Summary, Box<dyn std::error::Error>> {
    let scene: S = source.scene()?;
    Ok(if resume {
        resume_scene(&scene, build, out, opts)?
    } else {
        run_scene(&scene, build, out, opts)?
    })
}

pub(crate) fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into())
}
