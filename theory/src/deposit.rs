//! Final height, radius and runout of the deposit (Eqs. 21a/b, 22a/b, 24a/b).
//!
//! Everything is normalised by the initial radius r_i: `a` = h_i/r_i is the aspect ratio,
//! results are h_f/r_i, r_f/r_i, (r_f − r_i)/r_i or d/V_i^(1/3) (all dimensionless).
//! `tan_alpha_r` = tan α_r of the repose angle α_r. These pure functions do not check their
//! range; [`crate::predict`] validates and picks the regime.

use std::f64::consts::PI;

/// Eq. (21a): in the truncated-cone regime (a ≤ a_t) the flat top keeps the initial height,
/// h_f = h_i, so h_f/r_i = a.
pub fn truncated_cone_height_ratio(a: f64) -> f64 {
    a
}

/// Eq. (21b): base radius of the truncated cone, r_f/r_i = (a + √(4 tan² α_r − a²/3)) / (2 tan α_r).
///
/// The larger root of the volume balance Eq. 20b = Eq. 20a, r_f² − (a/t) r_f + a²/(3t²) − 1 = 0
/// (lengths in r_i, t = tan α_r); it keeps the top radius r_t = r_f − a/t ≥ 0 iff a ≤ a_t.
/// Printed correctly in the paper.
pub fn truncated_cone_radius_ratio(a: f64, tan_alpha_r: f64) -> f64 {
    let t = tan_alpha_r;
    (a + (4.0 * t * t - a * a / 3.0).sqrt()) / (2.0 * t)
}

/// Eq. (22a), corrected: height of the full cone, h_f/r_i = (3 a tan² α_r)^(1/3).
///
/// From π r_f² h_f/3 = π r_i² h_i with h_f = r_f tan α_r. The paper's right-hand side,
/// (3 tan² α_r a^(1/3))^(1/3), misplaces the exponent (see `theory/README.md`); its left-hand
/// side h_f = r_i (3a tan² α_r)^(1/3) is the form used here.
pub fn cone_height_ratio(a: f64, tan_alpha_r: f64) -> f64 {
    (3.0 * a * tan_alpha_r * tan_alpha_r).cbrt()
}

/// Eq. (22b), corrected: base radius of the full cone, r_f/r_i = (3a / tan α_r)^(1/3).
///
/// Same derivation as [`cone_height_ratio`] with r_f = h_f / tan α_r. The paper's right-hand
/// side, (3 a^(1/3) / tan α_r)^(1/3) − 1, misplaces the exponent (see `theory/README.md`).
pub fn cone_radius_ratio(a: f64, tan_alpha_r: f64) -> f64 {
    (3.0 * a / tan_alpha_r).cbrt()
}

/// Eq. (24), general form: Lube's runout length d = √((r_f − r_i)² + h_i²), the straight line
/// from the top outer edge of the column to the deposit's toe, over V_i^(1/3) = (π r_i² h_i)^(1/3):
/// d/V_i^(1/3) = √((r_f/r_i − 1)² + a²) / (π a)^(1/3).
/// `r_f_over_r_i` = r_f/r_i of either regime.
pub fn d_over_cbrt_v(a: f64, r_f_over_r_i: f64) -> f64 {
    (r_f_over_r_i - 1.0).hypot(a) / (PI * a).cbrt()
}

/// Eq. (24a), exact for any repose angle: [`d_over_cbrt_v`] with r_f from Eq. 21b.
///
/// The paper's 24a, √([1.07(a + √(0.87 − a²/3)) − 1]² + a²) / (1.46 a^(1/3)), is this formula with
/// 1/(2 tan 25°) ≈ 1.07, 4 tan² 25° ≈ 0.87 and π^(1/3) ≈ 1.46 rounded, valid at α_r = 25° only.
pub fn truncated_cone_d_over_cbrt_v(a: f64, tan_alpha_r: f64) -> f64 {
    d_over_cbrt_v(a, truncated_cone_radius_ratio(a, tan_alpha_r))
}

/// Eq. (24b), exact for any repose angle: [`d_over_cbrt_v`] with r_f from the corrected Eq. 22b.
///
/// The paper's 24b, √((1.86 a^(1/3) − 1)² + a²) / (1.46 a^(1/3)), rounds (3/tan 25°)^(1/3) ≈ 1.86
/// and π^(1/3) ≈ 1.46, valid at α_r = 25° only.
pub fn cone_d_over_cbrt_v(a: f64, tan_alpha_r: f64) -> f64 {
    d_over_cbrt_v(a, cone_radius_ratio(a, tan_alpha_r))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t25() -> f64 {
        25f64.to_radians().tan()
    }

    #[test]
    fn truncated_cone_radius_solves_its_volume_balance() {
        // Independent check: the frustum with top radius r_f − a/t has volume π a (r_i = 1).
        let (a, t) = (0.55, t25());
        let r_f = truncated_cone_radius_ratio(a, t);
        let r_t = r_f - a / t;
        let v = PI * a * (r_f * r_f + r_f * r_t + r_t * r_t) / 3.0;
        assert!((v / (PI * a) - 1.0).abs() < 1e-14);
        assert!(r_t > 0.0);
    }

    #[test]
    fn cone_has_column_volume_and_repose_slope() {
        let (a, t) = (2.0, t25());
        let (h, r) = (cone_height_ratio(a, t), cone_radius_ratio(a, t));
        assert!((PI * r * r * h / 3.0 / (PI * a) - 1.0).abs() < 1e-14);
        assert!((h / r - t).abs() < 1e-14);
    }

    #[test]
    fn matches_an_independent_quadrature_at_25_degrees() {
        // An independent quadrature of the deposit profile, 4 decimals.
        let t = t25();
        assert!((truncated_cone_radius_ratio(0.55, t) - 1.0 - 0.5300).abs() < 5e-5);
        assert!((truncated_cone_d_over_cbrt_v(0.55, t) - 0.6365).abs() < 5e-5);
        assert!((cone_height_ratio(2.0, t) - 1.0927).abs() < 5e-5);
        assert!((cone_radius_ratio(2.0, t) - 1.0 - 1.3433).abs() < 5e-5);
        assert!((cone_d_over_cbrt_v(2.0, t) - 1.3056).abs() < 5e-5);
    }

    #[test]
    fn printed_rounded_constants_are_within_half_a_percent_at_25_degrees() {
        let t = t25();
        for a in [0.3_f64, 0.55] {
            let printed = ((1.07 * (a + (0.87 - a * a / 3.0_f64).sqrt()) - 1.0).powi(2) + a * a)
                .sqrt()
                / (1.46 * a.cbrt());
            let exact = truncated_cone_d_over_cbrt_v(a, t);
            assert!(
                (printed / exact - 1.0).abs() < 5e-3,
                "a={a}: {printed} vs {exact}"
            );
        }
        for a in [1.0_f64, 2.0, 5.5] {
            let printed = ((1.86 * a.cbrt() - 1.0_f64).powi(2) + a * a).sqrt() / (1.46 * a.cbrt());
            let exact = cone_d_over_cbrt_v(a, t);
            assert!(
                (printed / exact - 1.0).abs() < 5e-3,
                "a={a}: {printed} vs {exact}"
            );
        }
    }
}
