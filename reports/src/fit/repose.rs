//! Repose angle α_r of a final deposit (paper §3.3: "the slope of the surface of the final
//! deposit"), by a robust least-squares line through the free surface h(r).
//!
//! **Window rule.** With h_max the highest bin of the profile, the fit uses the non-empty bins
//! (h > 0) outward of the last bin with h ≥ 0.95 h_max (the end of the flat top or the tip)
//! whose height lies in [0.15, 0.85] h_max. This drops the flat top, the rounded crest and the
//! thin toe, where the surface is not the repose slope. At least 4 bins are required.
//!
//! When the run's `summary.json` names the bins its own measurement used (`repose_window_m`,
//! the rule of `talus_sims::observables::deposit`: inside the toe, 0.15–0.85 h_f and at least
//! 1.5 particle spacings high, so a one-particle apron is left out), those bins are used
//! instead ([`fit_repose_in`]), and at least 3 are required: the report and the run then fit
//! the same surface.
//!
//! A run that wrote `surface.csv` (SPH: the volume-equivalent surface,
//! `talus_sims::observables::volume_surface`; DEM: the half-bulk solid-fraction surface,
//! `talus_sims::observables::solid_fraction_surface`) fitted α_r to it instead of the particle
//! tops; the report then fits that file over the same window.
//!
//! **Robust line.** h = c + b r minimises the Huber loss Σ ρ_δ(h_i − c − b r_i) with
//! δ = 1.345 σ̂ (95 % efficiency for Gaussian noise; Huber 1981), σ̂ = 1.4826 MAD of the ordinary
//! least-squares residuals, by iteratively reweighted least squares from the OLS line
//! ([`talus_fit::huber_line`]: the run's own measurement fits the same line).
//! α_r = atan(−b). The 95 % interval uses the Huber weights w_i = min(1, δ/|e_i|) at the
//! solution (e_i the residuals): se(b)² = [Σ w_i e_i² / (m − 2)] / Σ w_i (r_i − r̄_w)²,
//! t_{0.975, m−2}, mapped through atan.

use serde::Serialize;
use talus_fit::{huber_line, huber_weight, HUBER_K};

use super::stats::t975;
use crate::error::ReportError;

/// Lower and upper fractions of h_max in the fit window, and the crest fraction.
pub const WINDOW_LOW: f64 = 0.15;
pub const WINDOW_HIGH: f64 = 0.85;
pub const CREST: f64 = 0.95;
/// Least robust scale σ̂ [r_i] of the interval's weights: where at least half the bins lie
/// exactly on a line (δ = 0, and the fit is the OLS line), a zero δ would give every bin off
/// that line weight 0.
const SIGMA_FLOOR: f64 = 1e-9;

/// The fitted repose line, in units of r_i.
#[derive(Debug, Clone, Serialize)]
pub struct ReposeFit {
    /// α_r [°].
    pub angle_deg: f64,
    /// 95 % confidence interval of α_r [°].
    pub angle_ci95_deg: [f64; 2],
    /// Intercept c of h/r_i = c + b r/r_i (so the line meets h = 0 at r/r_i = −c/b).
    pub intercept: f64,
    /// Slope b = −tan α_r.
    pub slope: f64,
    /// Root-mean-square residual of the window's bins about the line [r_i].
    pub rms_residual: f64,
    /// Bins in the window.
    pub points: usize,
    /// The window's r/r_i range.
    pub r_window: [f64; 2],
}

/// The (r, h) bins that the window rule keeps.
pub fn window(r: &[f64], h: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let h_max = h.iter().copied().fold(0.0, f64::max);
    let crest = h.iter().rposition(|&v| v >= CREST * h_max).unwrap_or(0);
    let keep = |v: f64| v > 0.0 && v >= WINDOW_LOW * h_max && v <= WINDOW_HIGH * h_max;
    (crest + 1..h.len())
        .filter(|&i| keep(h[i]))
        .map(|i| (r[i], h[i]))
        .unzip()
}

/// Fit the repose line of the profile (r/r_i, h/r_i); `what` names the run in errors.
pub fn fit_repose(r: &[f64], h: &[f64], what: &str) -> Result<ReposeFit, ReportError> {
    fit_repose_in(r, h, None, what)
}

/// The repose line of a loaded run: through the surface its own measurement used (the
/// `surface.csv` the run wrote, else `profile.csv`), over the bins of
/// that measurement when its summary names them (metres → r/r_i), else by the window rule.
pub fn fit_run_repose(run: &crate::records::Run) -> Result<ReposeFit, ReportError> {
    let s = &run.summary;
    let given = s.repose_window_m.map(|(a, b)| (a / s.r_i_m, b / s.r_i_m));
    let surface = run.surface.as_ref().unwrap_or(&run.profile);
    fit_repose_in(&surface.r_over_r_i, &surface.h_over_r_i, given, &run.name)
}

/// [`fit_repose`] over the bins whose centres lie in `given` (r/r_i, inclusive), when given.
pub fn fit_repose_in(
    r: &[f64],
    h: &[f64],
    given: Option<(f64, f64)>,
    what: &str,
) -> Result<ReposeFit, ReportError> {
    let err = |why: String| ReportError::Fit {
        what: format!("repose angle of {what}"),
        why,
    };
    let (x, y) = match given {
        Some((lo, hi)) => {
            let tol = 1e-9 * hi.abs().max(1.0);
            r.iter()
                .zip(h)
                .filter(|&(&ri, &hi_)| hi_ > 0.0 && ri >= lo - tol && ri <= hi + tol)
                .map(|(&ri, &hi_)| (ri, hi_))
                .unzip()
        }
        None => window(r, h),
    };
    let m = x.len();
    let need = if given.is_some() { 3 } else { 4 };
    if m < need {
        return Err(err(format!(
            "only {m} profile bins lie on the slope (window {}); at least {need} are needed — use finer profile bins",
            match given {
                Some((lo, hi)) => format!("r/r_i {lo:.3}–{hi:.3} from summary.json"),
                None => format!("{WINDOW_LOW}–{WINDOW_HIGH} h_max outward of the crest"),
            }
        )));
    }
    let points: Vec<(f64, f64)> = x.iter().copied().zip(y.iter().copied()).collect();
    let fit = huber_line(&points);
    let (c, b) = (fit.line.intercept, fit.line.slope);
    if b.is_nan() || b >= 0.0 {
        return Err(err(format!(
            "the free surface rises outward (slope {b:.4}); the profile is not a deposit"
        )));
    }
    let delta = fit.delta.max(HUBER_K * SIGMA_FLOOR);
    let e: Vec<f64> = points.iter().map(|&p| fit.line.residual(p)).collect();
    let w: Vec<f64> = e.iter().map(|&ei| huber_weight(ei, delta)).collect();
    let sw: f64 = w.iter().sum();
    let xw = w.iter().zip(&x).map(|(wi, xi)| wi * xi).sum::<f64>() / sw;
    let sxx: f64 = w
        .iter()
        .zip(&x)
        .map(|(wi, xi)| wi * (xi - xw).powi(2))
        .sum();
    let s2 = w.iter().zip(&e).map(|(wi, ei)| wi * ei * ei).sum::<f64>() / (m - 2) as f64;
    let half = t975(m - 2) * (s2 / sxx).sqrt();
    let angle = |slope: f64| (-slope).atan().to_degrees();
    Ok(ReposeFit {
        angle_deg: angle(b),
        angle_ci95_deg: [angle(b + half), angle(b - half)],
        intercept: c,
        slope: b,
        rms_residual: fit.line.rms_residual(&points),
        points: m,
        r_window: [x[0], x[m - 1]],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_drops_flat_top_and_toe() {
        // Flat top h = 1 to r = 1, then slope 1 to r = 2, then empty bins.
        let r: Vec<f64> = (0..=30).map(|i| i as f64 * 0.1).collect();
        let h: Vec<f64> = r.iter().map(|&x| (1.0f64).min(2.0 - x).max(0.0)).collect();
        let (x, y) = window(&r, &h);
        assert!(y.iter().all(|&v| (0.15..=0.85).contains(&v)));
        assert!(x.iter().all(|&v| v > 1.0 && v < 2.0));
        assert!(!x.is_empty());
    }

    #[test]
    fn too_few_bins_is_a_fit_error_not_a_panic() {
        let e = fit_repose(&[0.0, 1.0], &[1.0, 0.0], "run x").unwrap_err();
        assert!(e.to_string().contains("run x"), "{e}");
    }
}
