//! Acceptance of the quick preset `quick-dem-a0.55` (issue 4): a truncated cone whose flat
//! top stays at the initial height, h_f/r_i = 0.55 ± 0.05, α_r in 20°–30°, zero escapes.

use std::path::PathBuf;
use talus_sims::dem::{DemScene, DemSimulation};
use talus_sims::observables::{deposit_profile, Deposit};
use talus_sims::runner::{run_to_completion, StopRule};
use talus_sims::scene::SceneSpec;
use talus_sims::sim::{SetupOptions, Simulation};

fn preset(name: &str) -> DemScene {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes")
        .join(name);
    let text = std::fs::read_to_string(&p).unwrap();
    let s: DemScene = toml::from_str(&text).unwrap();
    s.validate().unwrap();
    s
}

/// Ignored by default: measured 243 s (first run, pluviation ~100 s of it) on the shared
/// 2-core machine at load ~11; far over the ~60 s a CI test may take. Run with
/// `cargo test --release -p talus-sims --test dem_acceptance -- --ignored --nocapture`.
/// Known state (d = 0.6 mm, centres levelled at h_i − R/2): the run completes (t_f = 0.151 s,
/// 1,500 grains, zero escapes) with h_f/r_i = 0.561 (passes) and r_f/r_i = 1.42, but
/// α_r = 39.7° over 4 bins (fails 20°–30°). The repose window [1.5 d, 0.85 h_f] sees only
/// the steep shoulder; the thin tail is below 1.5 d. With a straightedge at h_i instead, the
/// same preset gave α_r = 23.8° (3 bins) but h_f/r_i = 0.493: at r_i/d = 9.5 the fit is at
/// grain-scale noise (the paper has r_i/d = 17.75).
/// Finer grains (2026-12-14, `talus run scenes/quick-dem-a0.55.toml --set
/// material.diameter_m=0.4e-3` with all six stiffnesses scaled by (0.4/0.32)², 5,243 grains,
/// 397,860 steps): h_f/r_i = 0.546, (r_f − r_i)/r_i = 0.578, α_r = 33.3° over 8 bins. The
/// flank is concave: a shoulder at ~45° below the flat top (the scarp of the active wedge)
/// and a lower flank at 25.5° (bins under 0.6 h_f), the paper's 24.5° ± 1°. α_r falls with
/// d (39.7° → 33.3° for d = 0.6 → 0.4 mm) because the shoulder's width is a few grains; the
/// paper's d = 0.32 mm run (paper-dem-a0.55, ~6.6e10 particle-steps) is the real check.
#[test]
#[ignore = "acceptance run of a preset: minutes of CPU"]
fn quick_dem_a055_deposit() {
    let s = preset("quick-dem-a0.55.toml");
    let t0 = std::time::Instant::now();
    let opts = SetupOptions {
        cache_dir: Some(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("talus-cache")),
    };
    let mut sim = DemSimulation::new(&s, &opts).unwrap();
    let r_i = s.geometry.r_i_m;
    let (h_i, d) = (s.geometry.h_i_m(), s.material.diameter_m);
    // The levelled column (packing.rs): no top above h_i + R/2, every bin clear of the wall
    // with its highest top within one grain radius of h_i.
    let v = sim.view();
    let top = v
        .position
        .iter()
        .zip(v.radius.unwrap())
        .map(|(p, r)| p[2] + r);
    assert!(top.fold(0.0, f64::max) <= h_i + 0.25 * d + 1e-12);
    let prof0 = deposit_profile(&v, r_i, d);
    eprintln!(
        "quick-dem-a0.55 packing: {:?}; top per bin / h_i: {:?}",
        sim.packing_report(),
        prof0.h_m.iter().map(|h| h / h_i).collect::<Vec<_>>()
    );
    for (k, &hk) in prof0.h_m.iter().enumerate() {
        if prof0.r_centre(k) + 0.5 * d < r_i - d {
            assert!(
                (hk - h_i).abs() <= 0.5 * d,
                "bin {k}: top {hk} m, h_i = {h_i} m"
            );
        }
    }
    let e_pi = sim.energies().potential_j;
    let rule = StopRule::from_spec(&s.stop, &s.geometry);
    let out = run_to_completion(&mut sim, &rule, e_pi).unwrap();
    assert!(out.reason.is_complete(), "{:?}", out.reason);
    let prof = deposit_profile(&sim.view(), r_i, d);
    let dep = Deposit::from_profile(&prof).unwrap();
    eprintln!(
        "quick-dem-a0.55: {:?} {:?} t_f = {} s, {:.1} s wall-clock, h_f/r_i = {:.3}",
        sim.packing_report(),
        dep,
        out.progress.time_s,
        t0.elapsed().as_secs_f64(),
        dep.h_f_m / r_i
    );
    assert_eq!(sim.escapes(), 0);
    assert!(
        (dep.h_f_m / r_i - 0.55).abs() <= 0.05,
        "h_f/r_i = {}",
        dep.h_f_m / r_i
    );
    assert!(
        (20.0..=30.0).contains(&dep.repose_angle_deg),
        "α_r = {}",
        dep.repose_angle_deg
    );
}
