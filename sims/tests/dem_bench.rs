//! The DEM bench's column (bench/lammps/) and the bits of its steps. The bench itself, as
//! `talus bench dem` runs it:
//!   cargo test --release -p talus-sims --test integration dem_bench -- --ignored --nocapture
//! Env: DEM_BENCH_STEPS (default 20000), DEM_BENCH_THREADS (default 2), DEM_BENCH_ASPECT (0.55).

use talus_sims::dem::Chunks;
use talus_sims::sim::BenchOptions;

fn env<T: std::str::FromStr>(k: &str, d: T) -> T {
    std::env::var(k)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(d)
}

#[test]
#[ignore = "benchmark: run explicitly with --ignored"]
fn bench_dem_paper_column() {
    let o = BenchOptions {
        aspect_ratio: env("DEM_BENCH_ASPECT", 0.55),
        steps: env("DEM_BENCH_STEPS", 20_000),
        threads: env("DEM_BENCH_THREADS", 2),
    };
    // The settled column at its own aspect ratio, a poured one (asked for) at the others.
    let column = if o.aspect_ratio == 0.55 {
        talus_sims::dem::bench::default_column(0.55).unwrap()
    } else {
        talus_sims::dem::bench::BenchColumn::Generated
    };
    let r = talus_sims::dem::bench::bench_on(&o, &column).unwrap();
    println!("{}", serde_json::to_string(&r).unwrap());
}

/// The repository's settled column: it must be there (bench/lammps/).
fn repo_column() -> std::path::PathBuf {
    let p = talus_sims::dem::bench::repo_column_path();
    assert!(
        p.is_file(),
        "{} is missing from the repository",
        p.display()
    );
    p
}

/// The benchmark setup itself (a few steps) must work in CI, and by default it finds the
/// repository's column (10,044 grains), not a poured one.
#[test]
fn bench_finds_the_repository_column_and_runs_a_few_steps() {
    if std::env::var_os(talus_sims::dem::bench::COLUMN_ENV).is_none() {
        let found = talus_sims::dem::bench::find_column(None).unwrap();
        assert_eq!(found, repo_column());
    }
    let r = talus_sims::dem::bench(&BenchOptions {
        aspect_ratio: 0.55,
        steps: 20,
        threads: 1,
    })
    .unwrap();
    assert_eq!(r.particles, 10_044);
    assert!(r.particle_steps_per_second > 0.0);
}

/// A missing column file is an error that names the path and where the file comes from,
/// never a silent switch to a poured column; other aspect ratios must ask for one.
#[test]
fn a_missing_column_is_an_error_naming_the_path() {
    use talus_sims::dem::bench::{default_column, find_column, BenchColumn, REPO_COLUMN};
    let missing = std::path::Path::new("/nonexistent/settled.data.gz");
    let e = find_column(Some(missing)).unwrap_err().to_string();
    assert!(e.contains("/nonexistent/settled.data.gz"), "{e}");
    assert!(e.contains("--column"), "{e}");
    assert!(e.contains(REPO_COLUMN), "{e}");
    assert!(e.contains("--generated-column"), "{e}");
    let e = default_column(2.0).unwrap_err().to_string();
    assert!(e.contains("--generated-column"), "{e}");
    if std::env::var_os(talus_sims::dem::bench::COLUMN_ENV).is_none() {
        assert_eq!(
            default_column(0.55).unwrap(),
            BenchColumn::File(repo_column())
        );
    }
}

/// The bench column (the LAMMPS peer's settled packing) under `scene`, stepped `steps` times:
/// every bit of positions, velocities and extra fields, and the neighbour-list builds;
/// `chunks`: a fixed work split of the parallel passes (`None`: the automatic one).
fn bench_column_bits(
    scene: &talus_sims::dem::DemScene,
    path: &std::path::Path,
    steps: usize,
    chunks: Option<Chunks>,
) -> (Vec<u64>, u64) {
    bench_column_bits_with(scene, path, steps, chunks, false)
}

/// [`bench_column_bits`], with the scalar pair kernel when `scalar`.
fn bench_column_bits_with(
    scene: &talus_sims::dem::DemScene,
    path: &std::path::Path,
    steps: usize,
    chunks: Option<Chunks>,
    scalar: bool,
) -> (Vec<u64>, u64) {
    use talus_sims::dem::packing::Packing;
    use talus_sims::dem::DemSimulation;
    use talus_sims::sim::Simulation;
    let g = talus_sims::dem::lammps::read_data(path).unwrap();
    let packing = Packing {
        pos: g.pos,
        radius: g.radius,
        from_cache: true,
        settle_time_s: 0.0,
    };
    let mut sim = DemSimulation::from_packing(scene, packing).unwrap();
    sim.set_chunks(chunks);
    if scalar {
        sim.use_scalar_pair_kernel();
    }
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let v = sim.view();
    let mut bits: Vec<u64> = v
        .position
        .iter()
        .chain(v.velocity)
        .flatten()
        .map(|x| x.to_bits())
        .collect();
    for f in &v.extra {
        bits.extend(f.values.iter().map(|x| x.to_bits()));
    }
    (bits, sim.neighbour_builds())
}

/// [`bench_column_bits`] of the bench scene over 150 steps on a pool of `threads` threads.
fn bench_column_bits_on(
    path: &std::path::Path,
    threads: usize,
    chunks: Option<Chunks>,
) -> Vec<u64> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| {
            let s = talus_sims::dem::bench::bench_scene(0.55).unwrap();
            bench_column_bits(&s, path, 150, chunks).0
        })
}

/// The settled column (10,044 grains, ~31,600 pairs: one part per thread, so the force
/// passes really scatter across parts) gives the same bits on 1, 2 and 4 threads.
#[test]
fn bench_column_bitwise_identical_for_1_2_4_threads() {
    let path = repo_column();
    let run = |threads: usize| bench_column_bits_on(&path, threads, None);
    let one = run(1);
    assert!(one.iter().any(|&b| f64::from_bits(b) != 0.0 && b != one[0]));
    assert!(one == run(2), "2 threads differ from 1");
    assert!(one == run(4), "4 threads differ from 1");
}

/// The vectorised pair pass (`pair_batch`) gives the scalar kernel's bits in a whole run,
/// scatter and cross pairs included: the paper's law and the same with rolling friction
/// (μ_r = 0.1, whose torques the batch also forms), on 2 threads in 3 parts, 200 steps.
#[test]
fn vectorised_pair_pass_gives_the_scalar_bits_with_and_without_rolling() {
    use talus_sims::dem::RotationalResistance;
    let path = repo_column();
    let mut rolling = talus_sims::dem::bench::bench_scene(0.55).unwrap();
    rolling.effects.rotational_resistance = RotationalResistance::RollingFriction {
        coefficient: 0.1,
        decay_rate_per_s: None,
    };
    for s in [talus_sims::dem::bench::bench_scene(0.55).unwrap(), rolling] {
        let run = |scalar: bool| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(2)
                .build()
                .unwrap()
                .install(|| {
                    let c = Some(Chunks::fixed(77).with_parts(3));
                    bench_column_bits_with(&s, &path, 200, c, scalar).0
                })
        };
        let batched = run(false);
        assert!(
            batched == run(true),
            "{:?}",
            s.effects.rotational_resistance
        );
    }
}

/// The sums do not depend on where the parallel passes cut their work: on 2 threads, 3
/// and 5 parts in the force passes (not one per thread; more cross pairs) and 77-grain
/// items in the opening pass give the bits of one part.
#[test]
fn bench_column_bits_do_not_depend_on_the_part_count() {
    let path = repo_column();
    let run = |chunks: Chunks| bench_column_bits_on(&path, 2, Some(chunks));
    let whole = run(Chunks::fixed(usize::MAX).with_parts(1));
    assert!(whole
        .iter()
        .any(|&b| f64::from_bits(b) != 0.0 && b != whole[0]));
    assert!(
        whole == run(Chunks::fixed(77).with_parts(3)),
        "3 parts differ from one"
    );
    assert!(
        whole == run(Chunks::fixed(77).with_parts(5)),
        "5 parts differ from one"
    );
}

/// The bench's tight skin (0.05 d) misses no contact: a Verlet list that holds every pair
/// closer than R_i + R_j at every step gives the same touching pairs in the same order
/// whatever its skin, so 300 steps give the same bits as with LAMMPS's 0.2 d (the extra
/// listed pairs only add +0.0 to the sums) and as with 2e-5 d, rebuilt every few dozen steps
/// (the rebuild rule at work; below the scene validator's 0.01, which `from_packing` skips).
#[test]
fn bench_skin_gives_the_bits_of_wider_and_tighter_skins() {
    let path = repo_column();
    let run = |skin: Option<f64>| {
        let mut s = talus_sims::dem::bench::bench_scene(0.55).unwrap();
        if let Some(k) = skin {
            s.numerics.skin_fraction = k;
        }
        bench_column_bits(&s, &path, 300, None)
    };
    let (bench, _) = run(None);
    assert!(bench == run(Some(0.2)).0, "skin 0.05 d and 0.2 d differ");
    let (tiny, builds) = run(Some(2e-5));
    assert!(builds > 3, "2e-5 d rebuilt only {builds} times");
    assert!(bench == tiny, "skin 0.05 d and 2e-5 d differ");
}
