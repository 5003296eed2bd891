//! The measured speed of this build on this machine, for `talus check`'s wall-time
//! estimate: particle-steps per second of a short bench of each solver (`talus bench`'s
//! columns: SPH a = 0.55, 1884 particles, 40 steps; DEM a = 0.55, the LAMMPS-settled
//! 10 044 grains, 200 steps, where that packing is at hand), on all cores, as `talus run`
//! uses them by default. Measured once and cached in
//! `$XDG_CACHE_HOME/talus/throughput.json` (else `~/.cache/talus/…`), keyed by the
//! build (version and commit, build.rs), the thread count and the CPU model: another
//! build or machine measures again.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use talus_sims::output::pieces::cpu_model;
use talus_sims::scene::Method;
use talus_sims::sim::BenchOptions;

/// What one throughput bench measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Throughput {
    pub build: String,
    pub cpu: String,
    pub threads: usize,
    /// SPH particle-steps per second.
    pub sph: Option<f64>,
    /// DEM particle-steps per second (`None` without the bench's settled packing).
    pub dem: Option<f64>,
}

impl Throughput {
    pub fn rate(&self, method: Method) -> Option<f64> {
        match method {
            Method::Sph => self.sph,
            Method::Dem => self.dem,
        }
    }
}

fn cache_path() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))?;
    Some(base.join("talus").join("throughput.json"))
}

/// The cached throughput of this build, machine and thread count, else a new one (a
/// second or two), stored for next time (best effort).
pub fn measured() -> Throughput {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (build, cpu) = (env!("TALUS_BUILD").to_string(), cpu_model());
    let path = cache_path();
    let cached = path
        .as_ref()
        .and_then(|p| std::fs::read_to_string(p).ok())
        .and_then(|t| serde_json::from_str::<Throughput>(&t).ok())
        .filter(|c| c.build == build && c.cpu == cpu && c.threads == threads);
    if let Some(c) = cached {
        return c;
    }
    let rate = |method: Method, steps: u64| {
        let opts = BenchOptions {
            aspect_ratio: 0.55,
            steps,
            threads,
        };
        let r = match method {
            Method::Sph => talus_sims::sph::bench(&opts),
            Method::Dem => talus_sims::dem::bench(&opts),
        };
        r.ok().map(|r| r.particle_steps_per_second)
    };
    let c = Throughput {
        sph: rate(Method::Sph, 40),
        dem: rate(Method::Dem, 200),
        build,
        cpu,
        threads,
    };
    if let (Some(p), Ok(text)) = (path, serde_json::to_string_pretty(&c)) {
        if let Some(d) = p.parent() {
            let _ = std::fs::create_dir_all(d);
        }
        let _ = talus_sims::output::write_atomic(&p, text.as_bytes());
    }
    c
}
