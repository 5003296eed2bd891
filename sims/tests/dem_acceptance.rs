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

/// Ignored by default (minutes of CPU, over what a CI test may take). Run with
/// `cargo test --release -p talus-sims --test dem_acceptance -- --ignored --nocapture`.
/// Known state (2026-12-14, d = 0.6 mm, seed 1, centres levelled at h_i − R/2): with the wall
/// at I = 2e-3 the run completes (1,333,146 steps, t_f = 0.721 s, 1,500 grains, zero escapes)
/// with h_f/r_i = 0.557, (r_f − r_i)/r_i = 0.318 and α_r = 27.9°: it passes. With the faster
/// walls the preset had before, it did not: at I = 2e-2, α_r = 39.7° (h_f/r_i 0.561, a steep
/// shoulder under the flat top, the scarp of an active wedge the wall outran); at I = 5e-3,
/// 33.9°. Finer grains at I = 2e-2 (d = 0.4 mm, stiffnesses scaled by (0.4/0.32)², 5,243
/// grains) gave 33.3°, with a lower flank at 25.5°: finer grains narrow the shoulder, a
/// slower wall removes most of it.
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
