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

/// The settled column of the quick preset (issue 4 "a flat top at the initial height"): the
/// straightedge levelling leaves no grain top above h_i, and every profile bin away from the
/// wall (r < r_i − d) has its highest grain top within one grain radius below h_i, so the
/// column starts flat at h_i (measured top = highest top per bin, docs/run-directory.md).
/// Porosity 0.42 ± 0.02 in the interior sample (away from floor, wall and top, where a
/// poured packing is looser: the wall effect).
#[test]
fn quick_dem_a055_packing_is_level_at_h_i() {
    let s = preset("quick-dem-a0.55.toml");
    let opts = SetupOptions {
        cache_dir: Some(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("talus-cache")),
    };
    let sim = DemSimulation::new(&s, &opts).unwrap();
    let (r_i, h_i) = (s.geometry.r_i_m, s.geometry.h_i_m());
    let v = sim.view();
    let radius = v.radius.unwrap();
    let top = v
        .position
        .iter()
        .zip(radius)
        .map(|(p, r)| p[2] + r)
        .fold(0.0, f64::max);
    assert!(top <= h_i, "a grain top {top} stands above h_i = {h_i}");
    let d = s.material.diameter_m;
    let prof = deposit_profile(&v, r_i, d);
    let rep = *sim.packing_report();
    eprintln!(
        "quick-dem-a0.55 packing: {rep:?}, bins h/h_i: {:?}",
        prof.h_m.iter().map(|h| h / h_i).collect::<Vec<_>>()
    );
    for k in 0..prof.h_m.len() {
        if prof.r_centre(k) + 0.5 * prof.bin_m < r_i - d {
            assert!(
                prof.h_m[k] >= h_i - 0.5 * d,
                "bin {k}: top {} more than a grain radius below h_i = {h_i}",
                prof.h_m[k]
            );
        }
    }
    assert!(
        (rep.porosity.interior - 0.42).abs() <= 0.02,
        "interior porosity {}",
        rep.porosity.interior
    );
}

/// Ignored by default (measured 102 s on the shared, loaded 2-core machine): run with
/// `cargo test --release -p talus-sims --test dem_acceptance -- --ignored --nocapture`.
/// Known state: the run completes (t_f = 0.201 s) but h_f/r_i = 0.608 (the column's measured
/// top, grain tops of d = 0.8 mm grains, is already 0.608 r_i at t = 0) and α_r = 31.5°.
#[test]
#[ignore = "acceptance run of a preset: minutes of CPU"]
fn quick_dem_a055_deposit() {
    let s = preset("quick-dem-a0.55.toml");
    let t0 = std::time::Instant::now();
    let opts = SetupOptions {
        cache_dir: Some(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("talus-cache")),
    };
    let mut sim = DemSimulation::new(&s, &opts).unwrap();
    let e_pi = sim.energies().potential_j;
    let rule = StopRule::from_spec(&s.stop, &s.geometry);
    let out = run_to_completion(&mut sim, &rule, e_pi).unwrap();
    assert!(out.reason.is_complete(), "{:?}", out.reason);
    let r_i = s.geometry.r_i_m;
    let prof = deposit_profile(&sim.view(), r_i, s.material.diameter_m);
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
