//! The contract between a solver and the runner.
//!
//! A solver owns its particles and walls and advances them; the runner (shared by SPH and
//! DEM) decides when to stop, when to probe and when to write a frame. Everything the
//! runner, the observables and the output writers need from a solver goes through
//! [`Simulation`], so neither side knows the other's internals.

/// Where a run stands after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Steps taken since t = 0.
    pub step: u64,
    /// Simulated time t [s].
    pub time_s: f64,
    /// The time step used by the last step [s].
    pub dt_s: f64,
    /// Current radius of the cylindrical wall [m] (for `release`: the initial radius).
    pub wall_radius_m: f64,
}

/// Energies of the soil (never of wall, ghost or boundary particles) [J].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energies {
    /// Translational kinetic energy Σ ½ m |v|².
    pub kinetic_j: f64,
    /// Rotational kinetic energy Σ ½ I |ω|² (DEM only).
    pub kinetic_rot_j: Option<f64>,
    /// Potential energy Σ m g z (z of the particle centre, floor at z = 0).
    pub potential_j: f64,
}

/// A named per-particle field for frames: `components` values per particle, interleaved.
#[derive(Debug, Clone, Copy)]
pub struct Field<'a> {
    pub name: &'static str,
    pub components: usize,
    pub values: &'a [f64],
}

/// A read-only view of the soil particles (never wall, ghost or boundary particles).
#[derive(Debug, Clone)]
pub struct ParticleView<'a> {
    pub position: &'a [[f64; 3]],
    pub velocity: &'a [[f64; 3]],
    pub mass: &'a [f64],
    /// Grain radius per particle (DEM); `None` for SPH.
    pub radius: Option<&'a [f64]>,
    /// SPH initial spacing Δx, or DEM mean diameter d [m]: the resolution of the deposit.
    pub spacing_m: f64,
    /// Horizontal layer index from the bottom (0-based), when layer tagging is on.
    pub layer_h: Option<&'a [i32]>,
    /// Vertical (ring) layer index from the axis (0-based), when layer tagging is on.
    pub layer_v: Option<&'a [i32]>,
    /// Accumulated equivalent plastic strain (SPH, when tracked).
    pub plastic_strain: Option<&'a [f64]>,
    /// Further method-specific fields for frames (stress, density, angular velocity …).
    pub extra: Vec<Field<'a>>,
}

/// A physical failure: the run stops, naming the step, the particle and the quantity.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("step {step}: particle {particle}: {quantity} = {value} ({why})")]
pub struct PhysicsError {
    pub step: u64,
    pub particle: usize,
    pub quantity: &'static str,
    pub value: f64,
    pub why: &'static str,
}

/// One solver's run, as the runner drives it.
pub trait Simulation: Send {
    /// Advance by one time step.
    fn step(&mut self) -> Result<(), PhysicsError>;
    /// Step count, time, last dt and wall radius.
    fn progress(&self) -> Progress;
    /// Soil energies now.
    fn energies(&self) -> Energies;
    /// True while any wall particle (SPH) lies within the kernel support of a soil particle,
    /// or any grain (DEM) touches the moving cylinder: the first half of the §3.1 stop rule.
    fn wall_in_contact(&self) -> bool;
    /// Soil particles for observables and frames.
    fn view(&self) -> ParticleView<'_>;
}

/// A scene that validated but cannot be set up (column does not fit the domain, packing
/// failed, unreadable cache …). The message says what to change.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct SetupError(pub String);

/// Run-time options that are not part of the scene (so they do not change the bits).
#[derive(Debug, Clone, Default)]
pub struct SetupOptions {
    /// Where DEM caches settled packings (keyed by a hash of what they depend on);
    /// `None`: the user's cache (`$TALUS_CACHE`, else `$XDG_CACHE_HOME/talus`, else
    /// `~/.cache/talus`: `dem::packing::cache_dir`).
    pub cache_dir: Option<std::path::PathBuf>,
    /// The run directory, where DEM keeps its own copy of the settled packing, so that
    /// `talus run --resume` never pours again, whatever the cache holds (`None`: no copy).
    pub run_dir: Option<std::path::PathBuf>,
    /// Set by Ctrl-C or SIGTERM: a long setup (a DEM pour of minutes) gives up with an error
    /// at the next check instead of ignoring the first signal (`None`: never).
    pub interrupt: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// A DEM pour (minutes to half an hour, silent otherwise) prints a line to stderr at its
    /// first settle check and then every this much wall time (`None`: nothing).
    pub pour_log_every: Option<std::time::Duration>,
}

/// `talus bench sph|dem` options.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    pub aspect_ratio: f64,
    pub steps: u64,
    pub threads: usize,
}

/// One JSON line of `talus bench --json`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchResult {
    pub method: &'static str,
    pub particles: usize,
    pub steps: u64,
    pub seconds: f64,
    pub particle_steps_per_second: f64,
    pub threads: usize,
}

/// The bench loop of `talus bench sph|dem`: on a pool of `opts.threads` threads, build the
/// solver with `setup` (inside the pool, so that the solver is set up as a run sets it up),
/// take `warm_up` untimed steps, then time `opts.steps` steps. `particles` counts what the
/// rate is per (soil particles, grains), on the solver after the timed steps.
pub fn bench_steps<M: Simulation>(
    method: &'static str,
    opts: &BenchOptions,
    warm_up: u64,
    setup: impl FnOnce() -> Result<M, SetupError> + Send,
    particles: impl FnOnce(&M) -> usize + Send,
) -> Result<BenchResult, SetupError> {
    // rayon reads 0 threads as "all cores": a bench reports the count it ran on.
    if opts.threads == 0 {
        return Err(SetupError("threads = 0: expected at least 1 thread".into()));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| SetupError(format!("cannot start {} threads: {e}", opts.threads)))?;
    pool.install(|| {
        let mut sim = setup()?;
        let fail = |e: PhysicsError| SetupError(format!("bench {method}: the run failed: {e}"));
        for _ in 0..warm_up {
            sim.step().map_err(fail)?;
        }
        let t0 = std::time::Instant::now();
        for _ in 0..opts.steps {
            sim.step().map_err(fail)?;
        }
        let seconds = t0.elapsed().as_secs_f64();
        let particles = particles(&sim);
        Ok(BenchResult {
            method,
            particles,
            steps: opts.steps,
            seconds,
            particle_steps_per_second: particles as f64 * opts.steps as f64 / seconds.max(1e-12),
            threads: opts.threads,
        })
    })
}

pub use crate::output::checkpoint::{CheckpointError, CheckpointReader, CheckpointWriter};

/// A solver whose complete state can be saved and restored, so that a resumed run is
/// bitwise the uninterrupted one (`talus run --resume`). `load_state` is called on a solver
/// freshly built from the same scene; it overwrites every evolving field (and rebuilds
/// neighbour lists from the positions they were last built at, so they match exactly).
pub trait Checkpoint {
    /// Append the state to `w`.
    fn save_state(&self, w: &mut CheckpointWriter);
    /// Restore the state `save_state` wrote; an error when it does not fit this scene.
    fn load_state(&mut self, r: &mut CheckpointReader<'_>) -> Result<(), CheckpointError>;
}
