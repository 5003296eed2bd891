//! Column-level DEM tests: energy conservation, determinism, hard cases, cache.

use crate::dem_common;
use dem_common::*;
use talus_sims::dem::DemSimulation;
use talus_sims::scene::SceneSpec;
use talus_sims::sim::{SetupOptions, Simulation};

fn relative_energy_drift(dt_factor: f64, steps: usize) -> f64 {
    let d = 1e-3;
    let s = scene(
        d,
        4e-3,
        1.0,
        &format!(
            "[wall]\nmotion = \"release\"\n\
             [effects]\ntangential_friction = false\ndamping = false\nenergy = true\n\
             rotational_resistance = {{ model = \"off\" }}\n[numerics]\ndt_factor = {dt_factor}\n"
        ),
    );
    // A dense block (spacing 0.99 d: every neighbour pair overlaps 1%) on the floor, without
    // gravity (all its energy is elastic and kinetic, no datum-dependent part) and without
    // the cylinder (a moving wall does work).
    let mut sim = sim(&s, lattice(d, 4e-3, 6, 0.99), d);
    sim.set_gravity([0.0; 3]);
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let l = sim.energy_ledger().unwrap();
    assert!(l.initial_j > 0.0);
    assert_eq!(sim.escapes(), 0);
    l.max_drift_j / l.initial_j
}

/// With damping and friction off, the total energy (kinetic + elastic) of a dense packing
/// is conserved to 1e-6 relative over 10^4 steps at dt = 0.001 t_c (velocity Verlet's
/// energy error is ≈ (ω dt)²/8 of the vibrating energy), and the error is second order.
#[test]
fn energy_is_conserved_without_dissipation() {
    let e1 = relative_energy_drift(0.001, 10_000);
    assert!(e1 < 1e-6, "drift {e1:e}");
    let e2 = relative_energy_drift(0.002, 5_000);
    // Velocity Verlet: doubling dt multiplies the energy error by about 4.
    assert!(e2 / e1 > 2.5 && e2 / e1 < 6.0, "order: {e1:e} {e2:e}");
}

fn collapse_positions(threads: usize, extra: &str) -> Vec<[f64; 3]> {
    let d = 1e-3;
    let s = scene(
        d,
        5e-3,
        1.0,
        &format!("[wall]\nmidi_number = 0.05\n{extra}"),
    );
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| {
            let mut sim = sim(&s, lattice(d, 5e-3, 6, 1.01), d);
            for _ in 0..3000 {
                sim.step().unwrap();
            }
            assert!(sim.neighbour_builds() > 1);
            sim.view().position.to_vec()
        })
}

/// Same input, same bits on 1 and 2 threads, with and without the local damping (which
/// changes the collapse).
#[test]
fn bitwise_identical_for_one_and_two_threads() {
    let same = |a: &[[f64; 3]], b: &[[f64; 3]]| {
        a.iter()
            .zip(b)
            .all(|(p, q)| p.iter().zip(q).all(|(x, y)| x.to_bits() == y.to_bits()))
    };
    let a = collapse_positions(1, "");
    assert!(same(&a, &collapse_positions(2, "")));
    let damped = "[effects]\nlocal_damping = 0.5\n";
    let c = collapse_positions(1, damped);
    assert!(same(&c, &collapse_positions(2, damped)));
    assert!(!same(&a, &c), "the damping changed nothing");
}

/// The collapse column after `steps` steps, every bit of x, v and ω; `reopen(k)`: before
/// step k, take the grains mutably (unchanged), which makes that step open with a pass of
/// its own instead of the state the previous gather opened.
fn collapse_bits(steps: usize, reopen: impl Fn(usize) -> bool) -> Vec<u64> {
    let d = 1e-3;
    let s = scene(d, 5e-3, 1.0, "[wall]\nmidi_number = 0.05\n");
    let mut sim = sim(&s, lattice(d, 5e-3, 6, 1.01), d);
    for k in 0..steps {
        if reopen(k) {
            sim.velocities_mut();
        }
        sim.step().unwrap();
    }
    let v = sim.view();
    assert_eq!(v.extra.len(), 1, "angular velocity column");
    v.position
        .iter()
        .chain(v.velocity)
        .flatten()
        .chain(v.extra[0].values)
        .map(|x| x.to_bits())
        .collect()
}

/// The opening half kick and drift fused into the previous step's gather give the bits of
/// their own pass at the start of the step (every step, or now and then as after a
/// checkpoint is loaded), with friction, rotation and ω ← 0.95 ω on.
#[test]
fn fused_opening_half_step_gives_the_bits_of_its_own_pass() {
    let fused = collapse_bits(1500, |_| false);
    assert!(fused
        .iter()
        .any(|&b| f64::from_bits(b) != 0.0 && b != fused[0]));
    assert!(
        fused == collapse_bits(1500, |_| true),
        "own pass every step"
    );
    assert!(
        fused == collapse_bits(1500, |k| k % 7 == 3),
        "own pass every 7th step"
    );
}

/// Run `steps` steps; assert no NaN, KE bounded by `ke_max`, zero escapes.
fn stays_stable(mut sim: DemSimulation, steps: usize, ke_max: f64, what: &str) {
    for k in 0..steps {
        sim.step()
            .unwrap_or_else(|e| panic!("{what}: step {k}: {e}"));
    }
    let e = sim.energies();
    assert!(
        e.kinetic_j.is_finite() && e.kinetic_j <= ke_max,
        "{what}: KE {e:?}"
    );
    assert_eq!(sim.escapes(), 0, "{what}: escapes");
    assert!(sim
        .view()
        .position
        .iter()
        .all(|p| p.iter().all(|x| x.is_finite())));
}

/// Hard cases stay stable: large initial overlaps, a high-speed impact, a = 2,
/// zero friction, the time step at its bound, a wall far faster than quasi-static.
#[test]
fn hard_cases_are_stable() {
    let d = 1e-3;
    let m = 2650.0 * std::f64::consts::PI / 6.0 * d * d * d;
    // Large overlaps: a block at spacing 0.8 d (20% overlap). Bound: its elastic energy.
    let s = scene(d, 4e-3, 1.0, "");
    let sim0 = sim(&s, lattice(d, 4e-3, 4, 0.8), d);
    let e0 = sim0.elastic_energy_j() + sim0.energies().potential_j;
    stays_stable(sim0, 4000, e0, "overlaps");
    // High-speed impact: 20 m/s onto the floor (overlap ≈ v √(m/k) ≈ 0.2 d).
    let s = scene(d, 4e-3, 1.0, "");
    let mut hit = sim(&s, vec![[0.0, 0.0, 0.6 * d]], d);
    hit.velocities_mut()[0] = [0.0, 0.0, -20.0];
    stays_stable(hit, 4000, 0.5 * m * 400.0, "impact");
    // a = 2, zero friction, fast wall (I = 0.1), dt at its bound.
    for (extra, what) in [
        ("[material]\nfriction_deg = 0.0\n", "zero friction"),
        ("[wall]\nmidi_number = 0.1\n", "fast wall"),
        ("", "a = 2"),
    ] {
        let mut s = scene(d, 4e-3, 2.0, "");
        let over: DemScene = toml::from_str(&format!(
            "[scene]\nmethod = \"dem\"\n[geometry]\naspect_ratio = 2\nr_i_m = 4e-3\n{extra}"
        ))
        .unwrap();
        s.material.friction_deg = over.material.friction_deg;
        s.wall = over.wall;
        let sim = sim(&s, lattice(d, 4e-3, 8, 1.02), d);
        let pe = sim.energies().potential_j;
        stays_stable(sim, 3000, pe, what);
    }
    let mut s = scene(d, 4e-3, 2.0, "");
    s.numerics.dt_factor = s.dt_bound_s() / s.contact_time_s();
    s.validate().unwrap();
    let sim = sim(&s, lattice(d, 4e-3, 8, 0.99), d);
    let pe = sim.energies().potential_j + sim.elastic_energy_j();
    stays_stable(sim, 3000, pe, "dt at bound");
}

use talus_sims::dem::DemScene;

/// What a pour reports at its settle checks: one every 200 steps, and at the first, while
/// the grains still fall free from the lattice, E_k = ½ M g² t² with M = N ρ π d³/6; the pour
/// ends at the first check that is settled (t > t_fall and E_k < f E_P), the last one seen.
/// Free fall: the lattice's gaps between grains are 0.02 d or more, and its lowest layer starts
/// 0–0.08 d above the floor (jitter ±0.04 d), while by the first check the grains have fallen
/// only ½ g (200 Δt)² ≈ 1.5e-4 d. So a grain touches the floor only if its gap is below that
/// (about a 0.2 % chance per grain, and no grain of this seed does; one that did would be
/// slowed by the floor and, unless it touched only in the last steps, would take more than
/// the 1e-6 allowed off the total).
#[test]
fn a_pour_reports_each_settle_check() {
    let d = 1e-3;
    let s = scene(
        d,
        4e-3,
        0.5,
        "[packing]\nfriction_deg = 6.0\nsettle_ke_fraction = 1e-3\nmax_settle_time_s = 0.3\n",
    );
    let mut seen = Vec::new();
    let p = talus_sims::dem::packing::pluviate(&s, None, &mut |st| seen.push(*st)).unwrap();
    let last = *seen.last().unwrap();
    assert!(last.settled(), "{last:?}");
    assert!(seen[..seen.len() - 1].iter().all(|st| !st.settled()));
    assert_eq!(p.settle_time_s, last.time_s);
    let dt = s.dt_s();
    for (k, st) in seen.iter().enumerate() {
        let t = (k + 1) as f64 * 200.0 * dt;
        assert!(
            (st.time_s - t).abs() < 1e-9 * t,
            "check {k}: {} vs {t}",
            st.time_s
        );
        assert_eq!(st.t_fall_s, last.t_fall_s);
    }
    let first = seen[0];
    let g = talus_sims::scene::GRAVITY;
    let fall = 0.5 * g * first.time_s.powi(2);
    assert!(
        fall < 1e-3 * d,
        "the first check comes late in the fall: {fall:e} m"
    );
    let m = first.grains as f64 * 2650.0 * std::f64::consts::PI / 6.0 * d.powi(3);
    let free = 0.5 * m * (g * first.time_s).powi(2);
    assert!(
        (first.kinetic_j - free).abs() < 1e-6 * free,
        "{} vs {free}",
        first.kinetic_j
    );
    assert!(first
        .line(0.0)
        .contains(&format!("{} grains", first.grains)));
}

/// A pour interrupted at a settle check and resumed from its checkpoint ends with the same
/// bits as one never stopped; a corrupt pour checkpoint is set aside and the pour starts
/// again, with the same bits; the checkpoint is gone once the column has settled.
#[test]
fn an_interrupted_pour_resumes_bit_for_bit() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use talus_sims::dem::packing::{pluviate, pluviate_resumable, PourCheckpoint};
    let d = 1e-3;
    let s = scene(
        d,
        3e-3,
        0.5,
        "[packing]\nfriction_deg = 6.0\nsettle_ke_fraction = 1e-3\nmax_settle_time_s = 0.3\n",
    );
    let whole = pluviate(&s, None, &mut |_| {}).unwrap();
    let dir = std::env::temp_dir().join(format!("talus-pour-ckpt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let c = PourCheckpoint::in_run_dir(&s, &dir);
    let bits = |p: &talus_sims::dem::packing::Packing| {
        p.pos
            .iter()
            .flatten()
            .chain(&p.radius)
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    let stop = AtomicBool::new(false);
    let mut checks = 0;
    let err = pluviate_resumable(
        &s,
        Some(&stop),
        &mut |_| {
            checks += 1;
            if checks == 3 {
                stop.store(true, Ordering::Relaxed);
            }
        },
        Some(&c),
    )
    .unwrap_err();
    assert!(err.0.contains("saved in"), "{}", err.0);
    assert!(c.path.exists());
    let mut resumed_checks = Vec::new();
    let resumed =
        pluviate_resumable(&s, None, &mut |st| resumed_checks.push(st.time_s), Some(&c)).unwrap();
    assert_eq!(bits(&resumed), bits(&whole));
    assert_eq!(resumed.settle_time_s, whole.settle_time_s);
    // It went on from the third check: its first check is the fourth of the whole pour.
    let first = resumed_checks[0];
    let t4 = 4.0 * 200.0 * s.dt_s();
    assert!((first - t4).abs() < 1e-9 * t4, "{first} vs {t4}");
    assert!(!c.path.exists(), "the settled pour left its checkpoint");

    // A flipped bit: set aside, poured again from the start, the same column.
    let stop = AtomicBool::new(false);
    let _ = pluviate_resumable(
        &s,
        Some(&stop),
        &mut |_| stop.store(true, Ordering::Relaxed),
        Some(&c),
    );
    let mut bytes = std::fs::read(&c.path).unwrap();
    let k = bytes.len() / 2;
    bytes[k] ^= 1;
    std::fs::write(&c.path, bytes).unwrap();
    let again = pluviate_resumable(&s, None, &mut |_| {}, Some(&c)).unwrap();
    assert_eq!(bits(&again), bits(&whole));
    assert!(c.path.with_extension("ckpt.corrupt").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Pluviation: the same seed gives the same packing, the second setup reads the cache (and
/// a third, with an empty cache, the run directory's copy), and the settled interior
/// porosity is 0.42 ± 0.02 (small column: d = 1 mm, r_i = 6 mm).
#[test]
fn pluviated_column_porosity_and_cache() {
    let d = 1e-3;
    // Settled at KE < 1e-4 E_P here (1e-6 by default) to keep the test short; poured with a
    // deposition friction of 6° (friction during pluviation is not given by the paper).
    let s = scene(
        d,
        6e-3,
        1.0,
        "[packing]\nfriction_deg = 6.0\nsettle_ke_fraction = 1e-4\nmax_settle_time_s = 0.3\n[numerics]\ndt_factor = 0.1\n",
    );
    let dir = std::env::temp_dir().join(format!("talus-dem-test-{}", std::process::id()));
    let run = dir.join("run");
    let opts = SetupOptions {
        cache_dir: Some(dir.clone()),
        run_dir: None,
        interrupt: None,
        pour_log_every: None,
    };
    let a = DemSimulation::new(
        &s,
        &SetupOptions {
            run_dir: Some(run.clone()),
            ..opts.clone()
        },
    )
    .unwrap();
    let r = *a.packing_report();
    assert!(!r.from_cache);
    // The packing's porosity (the void fraction sampled in the interior, what the paper's
    // n = 0.42 is taken to be) is 0.42 ± 0.02; the bulk porosity over π r_i² h_i includes the
    // looser wall, floor and levelled-top layers, so it is larger.
    assert!((r.porosity.interior - 0.42).abs() < 0.02, "{r:?}");
    assert!(r.porosity.bulk > r.porosity.interior, "{r:?}");
    let b = DemSimulation::new(&s, &opts).unwrap();
    assert!(b.packing_report().from_cache);
    assert_eq!(a.view().position, b.view().position);
    // A resumed run in another working directory (another, empty cache) takes the run
    // directory's copy instead of pouring again.
    let empty = dir.join("empty-cache");
    let c = DemSimulation::new(
        &s,
        &SetupOptions {
            cache_dir: Some(empty.clone()),
            run_dir: Some(run),
            interrupt: None,
            pour_log_every: None,
        },
    )
    .unwrap();
    assert!(c.packing_report().from_cache);
    assert_eq!(a.view().position, c.view().position);
    assert!(!empty.exists(), "poured again");
    std::fs::remove_dir_all(dir).ok();
    eprintln!("pluviated column: {r:?}");
    // Levelled at h_i (centres ≤ h_i − R/2, packing.rs): no grain top above h_i + R/2, and the
    // measured top (highest grain top per radial bin of one d) of every bin clear of the wall
    // lies within one grain radius of h_i, so the column starts flat at its initial height.
    let (r_i, h_i) = (s.geometry.r_i_m, s.geometry.h_i_m());
    let v = a.view();
    let tops = v
        .position
        .iter()
        .zip(v.radius.unwrap())
        .map(|(p, r)| p[2] + r);
    assert!(tops.fold(0.0, f64::max) <= h_i + 0.25 * d + 1e-12);
    let prof = talus_sims::observables::deposit_profile(&v, r_i, d);
    let h: Vec<f64> = prof.h_m.iter().map(|h| h / h_i).collect();
    eprintln!("top per bin / h_i: {h:?}");
    for (k, &hk) in prof.h_m.iter().enumerate() {
        if prof.r_centre(k) + 0.5 * d < r_i - d {
            assert!(
                (hk - h_i).abs() <= 0.5 * d,
                "bin {k}: top {hk} m, h_i = {h_i} m"
            );
        }
    }
}
