//! The rotational resistance stated as a rate does not move with the time step; stated as a
//! factor per step, it does. A small release collapse (about 440 grains, d = 1 mm, r_i = 5 mm,
//! a = 1), poured once per seed, collapses for 0.12 s at Δt and at Δt/2.

use crate::dem_common;
use dem_common::*;
use talus_sims::dem::packing::{pluviate, Packing};
use talus_sims::dem::{DemScene, DemSimulation};
use talus_sims::observables::{deposit_profile, Deposit};
use talus_sims::scene::SceneSpec;
use talus_sims::sim::Simulation;

/// γ [1/s]: ω e-folds in 1/γ = 0.33 ms, about 30 contact durations of these grains (t_c ≈
/// 12 µs), so the rate is resolved by either step and its effect on the runout is strong.
const GAMMA: f64 = 3e3;
const T_END_S: f64 = 0.12;
const DT_FACTOR: f64 = 0.1;

fn column(seed: u64, dt_factor: f64, rotation: &str) -> DemScene {
    // Table 1's a = 0.55 stiffnesses scaled by d / 0.32 mm (the quick presets' rule).
    let s = scene(
        1e-3,
        5e-3,
        1.0,
        &format!(
            "[wall]\nmotion = \"release\"\n\
             [contact]\nk_n_n_per_m = 45312.5\nk_s_n_per_m = 37500.0\n\
             [contact.floor]\nk_n_n_per_m = 40625.0\nk_s_n_per_m = 34375.0\nfriction_deg = 24.0\n\
             [contact.cylinder]\nk_n_n_per_m = 40625.0\nk_s_n_per_m = 34375.0\nfriction_deg = 0.0\n\
             [effects]\nrotational_resistance = {rotation}\n\
             [packing]\nfriction_deg = 6.0\nsettle_ke_fraction = 1e-5\n\
             rotational_resistance = {{ model = \"angular_velocity_decay\", rate_per_s = {GAMMA} }}\n\
             [numerics]\ndt_factor = {dt_factor}\n"
        ),
    );
    let mut s = s;
    s.scene.seed = seed;
    s.validate().expect("valid test scene");
    s
}

/// `seed`'s packing, poured at the base step with the decay at γ.
fn packing(seed: u64) -> Packing {
    pluviate(
        &column(seed, DT_FACTOR, "{ model = \"off\" }"),
        None,
        &mut |_| {},
    )
    .expect("pour")
}

/// (h_f/r_i, (r_f − r_i)/r_i, α_r [°]) after T_END_S of collapse of `packing` with
/// `rotation` at `dt_factor`.
fn deposit(seed: u64, packing: &Packing, dt_factor: f64, rotation: &str) -> [f64; 3] {
    let s = column(seed, dt_factor, rotation);
    let mut sim = DemSimulation::from_packing(&s, packing.clone()).expect("setup");
    while sim.progress().time_s < T_END_S {
        sim.step().expect("step");
    }
    assert_eq!(sim.escapes(), 0);
    let (r_i, d) = (s.geometry.r_i_m, s.material.diameter_m);
    let view = sim.view();
    let dep = Deposit::from_view(&view, &deposit_profile(&view, r_i, d)).expect("deposit");
    [
        dep.h_f_m / r_i,
        (dep.r_f_m - r_i) / r_i,
        dep.repose_angle_deg,
    ]
}

fn mean(xs: &[[f64; 3]], k: usize) -> f64 {
    xs.iter().map(|x| x[k]).sum::<f64>() / xs.len() as f64
}

/// Sample standard deviation over the seeds.
fn scatter(xs: &[[f64; 3]], k: usize) -> f64 {
    let m = mean(xs, k);
    (xs.iter().map(|x| (x[k] - m).powi(2)).sum::<f64>() / (xs.len() - 1) as f64).sqrt()
}

/// At a fixed rate γ, halving `numerics.dt_factor` moves the seed-mean deposit (h_f/r_i,
/// runout, α_r) by less than the seed-to-seed scatter (sample standard deviation of three
/// seeds, each poured once and collapsed at both steps); at a fixed per-step factor (the
/// same γ at the base step, so the base runs are the same) the halving doubles γ and moves
/// the height by more than the scatter.
#[test]
fn a_rate_is_invariant_to_the_time_step_and_a_per_step_factor_is_not() {
    let seeds = [1u64, 2, 3];
    let decay = format!("{{ model = \"angular_velocity_decay\", rate_per_s = {GAMMA} }}");
    let dt_base = column(1, DT_FACTOR, &decay).dt_s();
    let factor = (-GAMMA * dt_base).exp();
    let per_step = format!("{{ model = \"angular_velocity_factor_per_step\", factor = {factor} }}");
    let packings: Vec<Packing> = seeds.iter().map(|&s| packing(s)).collect();
    let run = |dt_factor: f64, rotation: &str| -> Vec<[f64; 3]> {
        seeds
            .iter()
            .zip(&packings)
            .map(|(&s, p)| deposit(s, p, dt_factor, rotation))
            .collect()
    };
    let base = run(DT_FACTOR, &decay);
    let half = run(DT_FACTOR / 2.0, &decay);
    let half_per_step = run(DT_FACTOR / 2.0, &per_step);
    let names = ["h_f/r_i", "(r_f - r_i)/r_i", "alpha_r"];
    for (k, name) in names.iter().enumerate() {
        eprintln!(
            "{}: base {:.4} ± {:.4} (seeds {:?}); rate at Δt/2 {:.4}; per-step factor at Δt/2 {:.4}",
            name,
            mean(&base, k),
            scatter(&base, k),
            base.iter().map(|x| x[k]).collect::<Vec<_>>(),
            mean(&half, k),
            mean(&half_per_step, k)
        );
    }
    // The rate: every measure within the scatter, the height within 1 %. (On a column this
    // small the runout and α_r scatter by ~10 % and ~6° from seed to seed, more than the 2 %
    // and 1.5° that quick-dem-a0.55 is held to.)
    for (k, name) in names.iter().enumerate() {
        let moved = (mean(&half, k) - mean(&base, k)).abs();
        assert!(
            moved < scatter(&base, k),
            "{}: moved {moved} with the rate, scatter {}",
            name,
            scatter(&base, k)
        );
    }
    let moved = (mean(&half, 0) - mean(&base, 0)).abs();
    assert!(moved <= 0.01 * mean(&base, 0), "h_f moved {moved}");
    // The per-step factor: its rate doubled, and the deposit stands taller by more than the
    // scatter (less rolling, less spreading).
    let moved = mean(&half_per_step, 0) - mean(&base, 0);
    assert!(
        moved > scatter(&base, 0),
        "h_f moved {moved} with the per-step factor, scatter {}",
        scatter(&base, 0)
    );
}
