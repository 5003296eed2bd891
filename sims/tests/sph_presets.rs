//! Acceptance of the quick SPH presets (issue 3), run to the §3.1 stop with the shared
//! runner and measured with the shared observables. Measured on the 2-core machine (load ~2):
//! quick-sph-a0.55 47 s and quick-sph-a2 31 s with 2 threads, so they run in CI.

use talus_sims::observables::{deposit_profile, Deposit};
use talus_sims::runner::{run_to_completion, StopRule};
use talus_sims::scene::SceneSpec;
use talus_sims::sim::{SetupOptions, Simulation};
use talus_sims::sph::{SphScene, SphSimulation};

fn run(toml_text: &str) -> (SphScene, Deposit) {
    let scene: SphScene = toml::from_str(toml_text).unwrap();
    scene.validate().unwrap();
    let mut sim = SphSimulation::new(&scene, &SetupOptions::default()).unwrap();
    let e_pi = sim.energies().potential_j;
    let rule = StopRule::from_spec(scene.stop(), scene.geometry());
    let out = run_to_completion(&mut sim, &rule, e_pi).unwrap();
    assert!(out.reason.is_complete(), "{:?}", out.reason);
    let view = sim.view();
    let profile = deposit_profile(&view, scene.geometry.r_i_m, view.spacing_m);
    (scene.clone(), Deposit::from_profile(&profile).unwrap())
}

/// a = 0.55: a truncated cone that keeps its height, h_f/r_i = 0.55 ± 0.03 (theory Eq. 21a:
/// h_f = h_i), with a repose angle of 22°–28° (paper: 25.0 ± 0.5°).
#[test]
fn quick_a0_55_is_a_truncated_cone() {
    let (s, d) = run(include_str!("../../scenes/quick-sph-a0.55.toml"));
    let h = d.h_f_m / s.geometry.r_i_m;
    assert!((h - 0.55).abs() <= 0.03, "h_f/r_i = {h}");
    assert!(
        (22.0..=28.0).contains(&d.repose_angle_deg),
        "α_r = {}",
        d.repose_angle_deg
    );
}

/// a = 2: a cone lower than the column (theory Eq. 22a corrected: h_f/r_i = 1.09 < 2).
#[test]
fn quick_a2_is_a_cone_below_the_initial_height() {
    let (s, d) = run(include_str!("../../scenes/quick-sph-a2.toml"));
    assert!(d.h_f_m < s.geometry.h_i_m(), "h_f = {} m", d.h_f_m);
}
