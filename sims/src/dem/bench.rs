//! `talus bench dem`: throughput on the settled paper column, with LAMMPS's `in.bench`
//! contact model (gran/hooke/history: k_n, k_t of Table 1, γ_t = γ_n/2, μ = tan 24°,
//! e = 0.75; frictional damped floor; frictionless undamped cylinder expanding at
//! I = 1e-3; dt = t_c/25; no rotational resistance), 1000 untimed steps, then
//! `steps` timed steps on `threads` threads. Skin 0.05 d (LAMMPS `in.bench` default: 0.2 d):
//! on this settled column the list is built once in 6000 steps at 0.05, 0.1 or 0.2 d (twice at
//! 0.02 d), and 0.05 d lists 3.15 pairs per grain instead of 3.56 at 0.1 d and 4.25 at 0.2 d
//! (2.17 touch), with the same bits (the rebuild rule misses no contact); compare LAMMPS
//! with `-var skinfac 0.05`.

use super::lammps;
use super::packing::Packing;
use super::scene::{DemScene, RotationalResistance};
use super::simulation::DemSimulation;
use crate::sim::{BenchOptions, BenchResult, SetupError, SetupOptions, Simulation};
use std::path::PathBuf;

/// Where the LAMMPS settled column is: `$TALUS_DEM_BENCH_DATA`, else
/// `../shared/bench/lammps/settled_a0.55.data.gz` relative to the repository (or the cwd).
pub fn bench_data_path() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("TALUS_DEM_BENCH_DATA") {
        return Some(PathBuf::from(p));
    }
    let rel = "../shared/bench/lammps/settled_a0.55.data.gz";
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(rel);
    [repo, PathBuf::from(rel)].into_iter().find(|p| p.exists())
}

/// The benchmark scene at aspect ratio `a` (Table 1 stiffness for 0.55, 1, 2).
pub fn bench_scene(a: f64) -> Result<DemScene, SetupError> {
    let (kn, ks) = if (a - 0.55).abs() < 1e-9 {
        (14_500.0, 12_000.0)
    } else if (a - 1.0).abs() < 1e-9 {
        (17_000.0, 14_000.0)
    } else if (a - 2.0).abs() < 1e-9 {
        (22_000.0, 18_000.0)
    } else {
        return Err(SetupError(format!(
            "bench dem: aspect {a} must be 0.55, 1 or 2 (Table 1)"
        )));
    };
    let mut s: DemScene = toml::from_str(&format!(
        "[scene]\nmethod = \"dem\"\n[geometry]\naspect_ratio = {a}\nr_i_m = 5.68e-3\n"
    ))
    .map_err(|e| SetupError(e.to_string()))?;
    s.contact.k_n_n_per_m = kn;
    s.contact.k_s_n_per_m = ks;
    // LAMMPS in.bench uses the grain stiffness for the floor too, and γ_t = γ_n / 2.
    s.contact.floor.k_n_n_per_m = kn;
    s.contact.floor.k_s_n_per_m = ks;
    s.contact.cylinder.k_n_n_per_m = kn;
    s.contact.cylinder.k_s_n_per_m = ks;
    s.contact.cylinder.damped = false;
    s.contact.tangential_damping_fraction = 0.5;
    s.effects.rotational_resistance = RotationalResistance::Off;
    s.numerics.dt_factor = 1.0 / 25.0;
    s.numerics.skin_fraction = 0.05;
    Ok(s)
}

/// Run the benchmark.
pub fn bench(o: &BenchOptions) -> Result<BenchResult, SetupError> {
    let s = bench_scene(o.aspect_ratio)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(o.threads.max(1))
        .build()
        .map_err(|e| SetupError(format!("thread pool: {e}")))?;
    pool.install(|| {
        let mut sim = match bench_data_path().filter(|_| (o.aspect_ratio - 0.55).abs() < 1e-9) {
            Some(p) => {
                let g = lammps::read_data(&p)?;
                let packing = Packing {
                    pos: g.pos,
                    radius: g.radius,
                    from_cache: true,
                    settle_time_s: 0.0,
                };
                DemSimulation::from_packing(&s, packing)?
            }
            None => DemSimulation::new(&s, &SetupOptions::default())?,
        };
        let fail = |e: crate::sim::PhysicsError| SetupError(format!("bench: {e}"));
        for _ in 0..1000 {
            sim.step().map_err(fail)?;
        }
        let t0 = std::time::Instant::now();
        for _ in 0..o.steps {
            sim.step().map_err(fail)?;
        }
        let seconds = t0.elapsed().as_secs_f64();
        if std::env::var_os("TALUS_DEM_BENCH_VERBOSE").is_some() {
            eprintln!("pair-list builds: {}", sim.neighbour_builds());
        }
        let particles = sim.packing_report().grains;
        Ok(BenchResult {
            method: "dem",
            particles,
            steps: o.steps,
            seconds,
            particle_steps_per_second: particles as f64 * o.steps as f64 / seconds,
            threads: o.threads.max(1),
        })
    })
}
