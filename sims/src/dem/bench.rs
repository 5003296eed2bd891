//! `talus bench dem`: throughput on the settled paper column, with LAMMPS's `in.bench`
//! contact model (gran/hooke/history: k_n, k_t of Table 1, γ_t = γ_n/2, μ = tan 24°,
//! e = 0.75; frictional damped floor; frictionless undamped cylinder expanding at
//! I = 1e-3; dt = t_c/25; no rotational resistance), [`WARM_UP_STEPS`] untimed steps, then
//! `steps` timed steps on `threads` threads. Skin 0.05 d (LAMMPS `in.bench` default: 0.2 d):
//! on this settled column a thinner skin lists fewer pairs for the same rare rebuilds, with
//! the same bits (the rebuild rule misses no contact); compare LAMMPS with
//! `-var skinfac 0.05` (docs/performance.md).
//!
//! The column is the LAMMPS peer's settled packing, `bench/lammps/settled_a0.55.data.gz` in
//! the repository; a missing file is an error, never a silent switch to another column.
//! [`BenchColumn::Generated`] pours one by pluviation instead, when asked for.

use super::lammps;
use super::packing::Packing;
use super::scene::{DemScene, RotationalResistance};
use super::simulation::DemSimulation;
use crate::sim::{BenchOptions, BenchResult, SetupError, SetupOptions};
use std::path::{Path, PathBuf};

/// The settled column's place in the repository, relative to its root.
pub const REPO_COLUMN: &str = "bench/lammps/settled_a0.55.data.gz";

/// The environment variable that names another column file.
pub const COLUMN_ENV: &str = "TALUS_DEM_BENCH_DATA";

/// The aspect ratio of the settled column.
const COLUMN_ASPECT: f64 = 0.55;

/// Which column the DEM bench steps.
#[derive(Debug, Clone, PartialEq)]
pub enum BenchColumn {
    /// A LAMMPS data file (`write_data`, `Atoms # sphere`), plain or gzipped.
    File(PathBuf),
    /// A column poured by pluviation with the bench scene: another packing than the peer's,
    /// so its rate does not compare with LAMMPS's.
    Generated,
}

/// The repository's settled column, found from the source tree this build came from.
pub fn repo_column_path() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap_or(Path::new("."));
    root.join(REPO_COLUMN)
}

/// The column file to read: `explicit` (`--column`), else `$TALUS_DEM_BENCH_DATA`, else the
/// repository's. An error naming the path, where it was named and how to get the file when
/// it does not exist.
pub fn find_column(explicit: Option<&Path>) -> Result<PathBuf, SetupError> {
    let (path, from) = match (explicit, std::env::var_os(COLUMN_ENV)) {
        (Some(p), _) => (p.to_path_buf(), "--column".to_string()),
        (None, Some(p)) => (PathBuf::from(p), format!("${COLUMN_ENV}")),
        (None, None) => (repo_column_path(), "the repository's".to_string()),
    };
    if path.is_file() {
        return Ok(path);
    }
    Err(SetupError(format!(
        "bench dem: the settled column {} ({from}) does not exist. talus ships it as \
         {REPO_COLUMN} in its repository: build talus from a full checkout, or point \
         --column PATH (or ${COLUMN_ENV}) at a copy, or pass --generated-column to pour a \
         column instead (another packing: its rate does not compare with LAMMPS's)",
        path.display()
    )))
}

/// The column the bench steps unless told otherwise: the settled file at a = 0.55 (an error
/// when it is missing), and an error at other aspect ratios, which have no settled file.
pub fn default_column(aspect_ratio: f64) -> Result<BenchColumn, SetupError> {
    if (aspect_ratio - COLUMN_ASPECT).abs() > 1e-9 {
        return Err(SetupError(format!(
            "bench dem --aspect {aspect_ratio}: the settled column is the a = {COLUMN_ASPECT} \
             one; pass --generated-column to pour a column at a = {aspect_ratio}, or \
             --column PATH for a LAMMPS data file of it"
        )));
    }
    Ok(BenchColumn::File(find_column(None)?))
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

/// Run the benchmark on [`default_column`].
pub fn bench(o: &BenchOptions) -> Result<BenchResult, SetupError> {
    bench_on(o, &default_column(o.aspect_ratio)?)
}

/// Untimed steps before the timed ones, as LAMMPS `in.bench`'s `nwarm`.
pub const WARM_UP_STEPS: u64 = 1000;

/// Run the benchmark on `column`.
pub fn bench_on(o: &BenchOptions, column: &BenchColumn) -> Result<BenchResult, SetupError> {
    let s = bench_scene(o.aspect_ratio)?;
    let setup = || match column {
        BenchColumn::File(p) => {
            let g = lammps::read_data(p)?;
            let packing = Packing {
                pos: g.pos,
                radius: g.radius,
                from_cache: true,
                settle_time_s: 0.0,
            };
            DemSimulation::from_packing(&s, packing)
        }
        BenchColumn::Generated => DemSimulation::new(&s, &SetupOptions::default()),
    };
    let grains = |sim: &DemSimulation| {
        if std::env::var_os("TALUS_DEM_BENCH_VERBOSE").is_some() {
            eprintln!("pair-list builds: {}", sim.neighbour_builds());
        }
        sim.packing_report().grains
    };
    crate::sim::bench_steps("dem", o, WARM_UP_STEPS, setup, grains)
}
