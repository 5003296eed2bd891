//! Acceptance of the quick SPH presets , run to the §3.1 stop with the shared runner
//! and measured with the shared observables. They run in CI: about a minute each on one
//! thread (docs/performance.md).

use talus_sims::observables::{deposit_profile, Deposit, Profile};
use talus_sims::runner::{run_to_completion, StopRule};
use talus_sims::scene::SceneSpec;
use talus_sims::sim::{SetupOptions, Simulation};
use talus_sims::sph::{SphScene, SphSimulation};

fn run(toml_text: &str) -> (SphScene, Deposit) {
    let (s, d, _) = run_with_profile(toml_text);
    (s, d)
}

fn run_with_profile(toml_text: &str) -> (SphScene, Deposit, Profile) {
    let scene: SphScene = toml::from_str(toml_text).unwrap();
    scene.validate().unwrap();
    let mut sim = SphSimulation::new(&scene, &SetupOptions::default()).unwrap();
    let e_pi = sim.energies().potential_j;
    let rule = StopRule::from_spec(scene.stop(), scene.geometry());
    let out = run_to_completion(&mut sim, &rule, e_pi).unwrap();
    assert!(out.reason.is_complete(), "{:?}", out.reason);
    let view = sim.view();
    let profile = deposit_profile(&view, scene.geometry.r_i_m, view.spacing_m);
    let deposit = Deposit::from_view(&view, &profile).unwrap();
    (scene.clone(), deposit, profile)
}

/// a = 0.55: a truncated cone that keeps its height, h_f/r_i = 0.55 ± 0.03 (theory Eq. 21a:
/// h_f = h_i), whose surface falls from the flat top to the toe at the repose angle,
/// 22°–28° (the paper: 25.0 ± 0.5°).
///
/// α_r is fitted to the volume-equivalent surface (`observables::volume_surface`). With the
/// highest particle tops per bin this deposit, five particles high, read 16.1°: that rule is
/// 2° low on average and up to 5° on lattice cones of five or six rows (tested there).
/// This run reads α_r 26.7°, h_f/r_i 0.541, (r_f − r_i)/r_i 0.267. The deposit is not a
/// straight cone: its flank is convex (about 13° on the shoulder, 30° near a toe two to three
/// spacings high), and the same preset at slower walls (I = 3e-3 … 5e-4) gave surfaces within
/// 0.4 Δx of this one but α_r of 26.6°, 22.6° and 17.9°: at this resolution α_r carries about
/// ±4° from the shape and the window alone, so this bound is checked on one deterministic run,
/// not a margin. (paper-sph-a0.55, 6 rows at Δx = 5 mm: 24.9°.)
#[test]
fn quick_a0_55_is_a_truncated_cone_at_the_papers_repose_angle() {
    let (s, d, p) = run_with_profile(include_str!("../../scenes/quick-sph-a0.55.toml"));
    let r_i = s.geometry.r_i_m;
    let h = d.h_f_m / r_i;
    assert!((h - 0.55).abs() <= 0.03, "h_f/r_i = {h}");
    // Flat top: every bin within 0.3 r_i of the axis is within one spacing of h_f.
    for k in (0..p.len()).filter(|&k| p.r_centre(k) < 0.3 * r_i && p.count[k] > 0) {
        assert!(
            (p.h_m[k] - d.h_f_m).abs() <= p.spacing_m,
            "bin {k}: {} m",
            p.h_m[k]
        );
    }
    // A flank: the toe lies beyond r_i (the column spread) and the fitted surface falls.
    assert!(d.r_f_m > r_i, "{d:?}");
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
