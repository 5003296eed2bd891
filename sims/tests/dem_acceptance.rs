//! Acceptance of the quick preset `quick-dem-a0.55`: a truncated cone whose flat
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

/// Ignored by default (a minute or two of CPU, over what a CI test may take). Run with
/// `cargo test --release -p talus-sims --test integration dem_acceptance -- --ignored --nocapture`.
///
/// The preset uses rolling friction (μ_r = 0.1) instead of the paper's angular-velocity
/// factor and its wall is at I = 4e-3; `talus run` of the preset (seed 1, 1 thread): complete
/// after 585,840 steps, t_f = 0.434 s, h_f/r_i = 0.563, runout 0.418 r_i, α_r = 25.4° on the
/// half-bulk solid-fraction surface (the paper: 24.5 ± 1°). With the paper's factor instead,
/// the deposit is not at rest but creeps (E_k ~ 1e-5 E_Pi, E_P still falling) and a stop on
/// E_k alone reads α_r = 35.1°, which keeps falling if run on (22.8° at t = 3 s); see
/// docs/rotational-resistance.md.
#[test]
#[ignore = "acceptance run of a preset: minutes of CPU"]
fn quick_dem_a055_deposit() {
    let s = preset("quick-dem-a0.55.toml");
    let t0 = std::time::Instant::now();
    let opts = SetupOptions {
        run_dir: None,
        interrupt: None,
        cache_dir: Some(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("talus-cache")),
        pour_log_every: None,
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
    let view = sim.view();
    let prof = deposit_profile(&view, r_i, d);
    // As the runner measures it: α_r on the half-bulk solid-fraction surface.
    let dep = Deposit::from_view(&view, &prof).unwrap();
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
