//! Fit correctness against independent results : a noisy synthetic cone, synthetic
//! power-law data, and the power law of the corrected Eqs. 21–22 (0.893 a^0.551 over [0.5, 5.5]).

use talus_reports::fit::power_law::fit_power_law;
use talus_reports::fit::repose::fit_repose;
use talus_reports::report::theory_report;
use talus_reports::synthetic::Lcg;

/// A cone of slope tan α from its tip at r = 0 (height `top`) out to the toe, plus a flat
/// beyond, sampled in bins of `dr`, with uniform noise of amplitude `noise` and a few
/// outliers; the fit must ignore the outliers and recover α within 0.2°.
fn noisy_profile(
    alpha_deg: f64,
    top: f64,
    flat_top_to: f64,
    dr: f64,
    noise: f64,
    seed: u64,
) -> (Vec<f64>, Vec<f64>) {
    let t = alpha_deg.to_radians().tan();
    let toe = flat_top_to + top / t;
    let mut rng = Lcg(seed);
    let (mut r, mut h) = (Vec::new(), Vec::new());
    let mut i = 0;
    loop {
        let x = (i as f64 + 0.5) * dr;
        if x > 1.3 * toe {
            break;
        }
        let clean = if x <= flat_top_to {
            top
        } else {
            (top - (x - flat_top_to) * t).max(0.0)
        };
        let mut y = if clean > 0.0 {
            (clean + noise * rng.next_signed()).max(0.0)
        } else {
            0.0
        };
        // Every 11th slope bin is an outlier (a stray particle, 10 noise amplitudes high).
        if clean > 0.2 * top && clean < 0.8 * top && i % 11 == 5 {
            y += 10.0 * noise;
        }
        r.push(x);
        h.push(y);
        i += 1;
    }
    (r, h)
}

#[test]
fn repose_fit_recovers_the_slope_of_a_noisy_cone_within_0_2_degrees() {
    for (alpha, seed) in [(25.0, 1u64), (24.5, 2), (30.0, 3), (20.0, 4)] {
        let (r, h) = noisy_profile(alpha, 1.1, 0.0, 0.025, 0.01, seed);
        let fit = fit_repose(&r, &h, "cone").unwrap();
        assert!(
            (fit.angle_deg - alpha).abs() < 0.2,
            "α = {alpha}: fitted {}",
            fit.angle_deg
        );
        assert!(fit.angle_ci95_deg[0] < fit.angle_deg && fit.angle_deg < fit.angle_ci95_deg[1]);
        assert!(fit.rms_residual > 0.0);
    }
}

#[test]
fn repose_fit_ignores_a_flat_top() {
    let (r, h) = noisy_profile(25.0, 0.55, 0.4, 0.02, 0.005, 9);
    let fit = fit_repose(&r, &h, "truncated cone").unwrap();
    assert!(
        (fit.angle_deg - 25.0).abs() < 0.2,
        "fitted {}",
        fit.angle_deg
    );
    assert!(
        fit.r_window[0] > 0.4,
        "window starts on the flat top: {:?}",
        fit.r_window
    );
}

#[test]
fn repose_interval_narrows_with_less_noise() {
    let (r, h) = noisy_profile(25.0, 1.0, 0.0, 0.02, 0.02, 5);
    let wide = fit_repose(&r, &h, "noisy").unwrap();
    let (r, h) = noisy_profile(25.0, 1.0, 0.0, 0.02, 0.002, 5);
    let narrow = fit_repose(&r, &h, "quiet").unwrap();
    let width =
        |f: &talus_reports::fit::repose::ReposeFit| f.angle_ci95_deg[1] - f.angle_ci95_deg[0];
    assert!(
        width(&narrow) < 0.5 * width(&wide),
        "{} vs {}",
        width(&narrow),
        width(&wide)
    );
}

#[test]
fn power_law_fit_recovers_k_and_n() {
    // Exact data: k and n to 1e-6, R² = 1.
    let a: Vec<f64> = (0..12).map(|i| 0.5 + 0.45 * i as f64).collect();
    let y: Vec<f64> = a.iter().map(|x| 0.9 * x.powf(0.55)).collect();
    let f = fit_power_law(&a, &y, "exact").unwrap();
    assert!(
        (f.k - 0.9).abs() < 1e-6 && (f.n - 0.55).abs() < 1e-6,
        "{f:?}"
    );
    assert!((f.r_squared - 1.0).abs() < 1e-9);
    // 2 % multiplicative noise: within the 95 % intervals, which contain the truth.
    let mut rng = Lcg(42);
    let y: Vec<f64> = a
        .iter()
        .map(|x| 1.05 * x.powf(0.55) * (1.0 + 0.02 * rng.next_signed()))
        .collect();
    let f = fit_power_law(&a, &y, "noisy").unwrap();
    let (k_ci, n_ci) = (f.k_ci95.unwrap(), f.n_ci95.unwrap());
    assert!(k_ci[0] < 1.05 && 1.05 < k_ci[1], "{f:?}");
    assert!(n_ci[0] < 0.55 && 0.55 < n_ci[1], "{f:?}");
    assert!((f.n - 0.55).abs() < 0.03 && (f.k - 1.05).abs() < 0.03);
}

#[test]
fn power_law_matches_closed_form_log_regression() {
    // Independent: the normal equations of ln y = ln k + n ln a solved by hand.
    let a = [0.55, 1.0, 2.0, 5.5];
    let y = [0.64, 0.90, 1.31, 2.30];
    let x: Vec<f64> = a.iter().map(|v: &f64| v.ln()).collect();
    let l: Vec<f64> = y.iter().map(|v: &f64| v.ln()).collect();
    let mx = x.iter().sum::<f64>() / 4.0;
    let ml = l.iter().sum::<f64>() / 4.0;
    let n = x
        .iter()
        .zip(&l)
        .map(|(p, q)| (p - mx) * (q - ml))
        .sum::<f64>()
        / x.iter().map(|p| (p - mx).powi(2)).sum::<f64>();
    let k = (ml - n * mx).exp();
    let f = fit_power_law(&a, &y, "four").unwrap();
    assert!(
        (f.n - n).abs() < 1e-6 && (f.k - k).abs() < 1e-6,
        "{f:?} vs k {k} n {n}"
    );
}

#[test]
fn power_law_rejects_bad_data_with_a_named_error() {
    let e = fit_power_law(&[1.0], &[1.0], "lonely")
        .unwrap_err()
        .to_string();
    assert!(e.contains("lonely") && e.contains("at least 2"), "{e}");
    let e = fit_power_law(&[1.0, -2.0], &[1.0, 1.0], "neg")
        .unwrap_err()
        .to_string();
    assert!(e.contains("a > 0"), "{e}");
    let e = fit_power_law(&[2.0, 2.0, 2.0], &[1.0, 1.1, 1.2], "same a")
        .unwrap_err()
        .to_string();
    assert!(e.contains("same aspect ratio"), "{e}");
}

#[test]
fn theory_fit_over_the_paper_range_gives_k_0_9_n_0_55() {
    // Over a in [0.5, 5.5] the corrected Eqs. 21–22 at α_r = 25° fit 0.893 a^0.551, R² = 0.9998;
    // over the paper's [0.55, 5.5], an independent Python fit gives 0.8940 a^0.5503, R² 0.99976.
    let t = theory_report([0.5, 5.5], 25.0, 200)
        .unwrap()
        .d_over_cbrt_v_law;
    assert!(
        (t.k - 0.893).abs() < 1e-3 && (t.n - 0.551).abs() < 1e-3,
        "{t:?}"
    );
    let t = theory_report([0.55, 5.5], 25.0, 200)
        .unwrap()
        .d_over_cbrt_v_law;
    assert!(
        (t.k - 0.8940).abs() < 2e-4 && (t.n - 0.5503).abs() < 2e-4,
        "{t:?}"
    );
    assert!((t.r_squared - 0.99976).abs() < 5e-5, "{t:?}");
    // And the paper's rounded statement.
    assert!((t.k - 0.9).abs() < 0.01 && (t.n - 0.55).abs() < 0.005 && t.r_squared > 0.99);
}
