//! The one place the reports call the theory crate (paper Eqs. 20–26, the corrected forms,
//! and the dynamic-collapse laws), converting its errors to [`ReportError`].

use crate::error::ReportError;

pub use talus_theory::{Prediction, Regime};

/// Eq. (23): a_t = √3 tan α_r, for α_r in degrees.
pub fn transition_aspect_ratio(repose_deg: f64) -> f64 {
    talus_theory::transitional_aspect_ratio(repose_deg.to_radians().tan())
}

/// Eqs. (21)–(26) through `talus_theory::predict`.
pub fn predict(a: f64, repose_deg: f64) -> Result<Prediction, ReportError> {
    talus_theory::predict(a, repose_deg).map_err(|e| ReportError::Theory(e.to_string()))
}

/// Dynamic-collapse reference laws, drawn dashed. Only Lube et al. 2004's: the coefficients
/// of Lajeunesse et al. 2004's runout law are not verified (its two branches do not meet at
/// a = 0.74), so the reports do not draw it.
pub mod dynamic {
    use talus_theory::dynamic as d;

    /// Lube et al. 2004: (r_∞ − r_i)/r_i = 1.24 a for a ≤ 1.7, 1.6 a^(1/2) above.
    pub fn lube_runout(a: f64) -> f64 {
        d::lube2004_runout(a)
    }
    /// Lube et al. 2004 as quoted by the paper: d / V_i^(1/3) = 1.05 a^0.55.
    pub fn lube_d_over_cbrt_v(a: f64) -> f64 {
        d::lube2004_d_over_cbrt_v(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An independent quadrature of the deposit profile at α_r = 25° (4 decimals): checks the
    /// adapter passes the right arguments through.
    #[test]
    fn matches_an_independent_quadrature() {
        for (a, h, ro, d, de) in [
            (0.55, 0.5500, 0.5300, 0.6365, 0.3697),
            (2.0, 1.0927, 1.3433, 1.3056, 0.7268),
            (5.5, 1.5309, 2.2830, 2.3034, 0.8608),
        ] {
            let p = predict(a, 25.0).unwrap();
            assert!((p.h_f_over_r_i - h).abs() < 1e-4, "h_f at {a}");
            assert!((p.runout_over_r_i - ro).abs() < 1e-4, "runout at {a}");
            assert!((p.d_over_cbrt_v - d).abs() < 1e-4, "d at {a}");
            assert!((p.dissipated_fraction - de).abs() < 1e-4, "dE at {a}");
        }
        assert!((transition_aspect_ratio(25.0) - 0.80767).abs() < 1e-5);
        assert!((dynamic::lube_d_over_cbrt_v(1.0) - 1.05).abs() < 1e-12);
        assert!((dynamic::lube_runout(1.0) - 1.24).abs() < 1e-12);
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(predict(-1.0, 25.0).is_err());
        assert!(predict(1.0, 95.0).is_err());
    }
}
