//! [`predict`]: the whole closed-form deposit for one aspect ratio and repose angle.

use serde::{Deserialize, Serialize};

use crate::deposit::{
    cone_height_ratio, cone_radius_ratio, d_over_cbrt_v, truncated_cone_height_ratio,
    truncated_cone_radius_ratio,
};
use crate::energy::{cone_dissipated_fraction, truncated_cone_dissipated_fraction};
use crate::regime::{transitional_aspect_ratio, Regime};
use crate::TheoryError;

/// The closed-form final deposit of a quasi-static collapse (paper §3.3, §3.5).
/// All lengths are normalised by the initial radius r_i; all fields are finite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Prediction {
    /// a = h_i / r_i, as given \[-\].
    pub aspect_ratio: f64,
    /// Repose angle α_r, as given \[°\].
    pub repose_angle_deg: f64,
    /// Truncated cone (a ≤ a_t) or cone (a > a_t).
    pub regime: Regime,
    /// Eq. (23): transitional aspect ratio √3 tan α_r \[-\].
    pub a_t: f64,
    /// Final height h_f / r_i: Eq. (21a) or corrected Eq. (22a) \[-\].
    pub h_f_over_r_i: f64,
    /// Final (base) radius r_f / r_i: Eq. (21b) or corrected Eq. (22b) \[-\].
    pub r_f_over_r_i: f64,
    /// Normalised runout (r_f − r_i) / r_i \[-\].
    pub runout_over_r_i: f64,
    /// Eq. (24a/b), exact: d / V_i^(1/3), d = √((r_f − r_i)² + h_i²) \[-\].
    pub d_over_cbrt_v: f64,
    /// ΔE / E_Pi: corrected Eq. (25b) or Eq. (26b) \[-\].
    pub dissipated_fraction: f64,
}

/// The final deposit of a column with aspect ratio `aspect_ratio` = h_i/r_i (> 0) settling at
/// repose angle `repose_deg` (degrees, 0 < α_r < 90).
///
/// Picks the regime by Eq. (23) and evaluates the derived (corrected where the paper has slips)
/// closed forms of Eqs. 21–26. Bad input gives a [`TheoryError`] naming the argument and its
/// range; an `Ok` never holds a NaN or infinity.
///
/// ```
/// let p = talus_theory::predict(2.0, 25.0).unwrap();
/// assert_eq!(p.regime.as_str(), "cone");
/// assert!((p.h_f_over_r_i - 1.0927).abs() < 1e-4);
/// ```
pub fn predict(aspect_ratio: f64, repose_deg: f64) -> Result<Prediction, TheoryError> {
    let a = aspect_ratio;
    if !(repose_deg.is_finite() && repose_deg > 0.0 && repose_deg < 90.0) {
        return Err(TheoryError::ReposeAngle { value: repose_deg });
    }
    if !(a.is_finite() && a > 0.0) {
        return Err(TheoryError::AspectRatio { value: a });
    }
    let t = repose_deg.to_radians().tan();
    let regime = Regime::of(a, t);
    let (h_f, r_f, dissipated) = match regime {
        Regime::TruncatedCone => (
            truncated_cone_height_ratio(a),
            truncated_cone_radius_ratio(a, t),
            truncated_cone_dissipated_fraction(a, t),
        ),
        Regime::Cone => (
            cone_height_ratio(a, t),
            cone_radius_ratio(a, t),
            cone_dissipated_fraction(a, t),
        ),
    };
    let p = Prediction {
        aspect_ratio: a,
        repose_angle_deg: repose_deg,
        regime,
        a_t: transitional_aspect_ratio(t),
        h_f_over_r_i: h_f,
        r_f_over_r_i: r_f,
        runout_over_r_i: r_f - 1.0,
        d_over_cbrt_v: d_over_cbrt_v(a, r_f),
        dissipated_fraction: dissipated,
    };
    p.check_representable()?;
    Ok(p)
}

impl Prediction {
    /// Height of the predicted deposit surface at radius r, both over r_i:
    /// H(r) = min(h_f, (r_f − r) tan α_r) for 0 ≤ r ≤ r_f, 0 beyond (paper Fig. 13) \[-\].
    /// For plotting against a simulated profile.
    pub fn surface_height_over_r_i(&self, r_over_r_i: f64) -> f64 {
        let t = self.repose_angle_deg.to_radians().tan();
        ((self.r_f_over_r_i - r_over_r_i.abs()) * t).clamp(0.0, self.h_f_over_r_i)
    }

    /// Extreme but valid input can overflow (huge a) or lose the deposit (α_r → 0);
    /// report that instead of returning non-finite numbers.
    fn check_representable(&self) -> Result<(), TheoryError> {
        let fields = [
            ("a_t", self.a_t, false),
            ("h_f_over_r_i", self.h_f_over_r_i, false),
            ("r_f_over_r_i", self.r_f_over_r_i, false),
            ("runout_over_r_i", self.runout_over_r_i, true),
            ("d_over_cbrt_v", self.d_over_cbrt_v, false),
            ("dissipated_fraction", self.dissipated_fraction, true),
        ];
        for (quantity, value, zero_ok) in fields {
            let ok = value.is_finite() && (value > 0.0 || (zero_ok && value >= 0.0));
            if !ok {
                return Err(TheoryError::NotRepresentable {
                    aspect_ratio: self.aspect_ratio,
                    repose_deg: self.repose_angle_deg,
                    quantity,
                    value,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_an_independent_quadrature_at_25_degrees() {
        // An independent quadrature of the deposit profile, 4 decimals.
        let p = predict(0.55, 25.0).unwrap();
        assert_eq!(p.regime, Regime::TruncatedCone);
        for (got, want) in [
            (p.h_f_over_r_i, 0.5500),
            (p.runout_over_r_i, 0.5300),
            (p.d_over_cbrt_v, 0.6365),
            (p.dissipated_fraction, 0.3697),
            (p.a_t, 0.80767),
        ] {
            assert!((got - want).abs() < 5e-5, "{got} vs {want}");
        }
        let p = predict(2.0, 25.0).unwrap();
        assert_eq!(p.regime, Regime::Cone);
        for (got, want) in [
            (p.h_f_over_r_i, 1.0927),
            (p.runout_over_r_i, 1.3433),
            (p.d_over_cbrt_v, 1.3056),
            (p.dissipated_fraction, 0.7268),
        ] {
            assert!((got - want).abs() < 5e-5, "{got} vs {want}");
        }
    }

    #[test]
    fn bad_input_is_a_typed_error_naming_the_argument() {
        for deg in [0.0, 90.0, -5.0, 120.0, f64::NAN, f64::INFINITY] {
            let e = predict(1.0, deg).unwrap_err();
            assert!(matches!(e, TheoryError::ReposeAngle { .. }), "{deg}");
            let msg = e.to_string();
            assert!(
                msg.contains("repose_deg") && msg.contains("0 < repose_deg < 90"),
                "{msg}"
            );
        }
        for a in [0.0, -1.0, f64::NAN, f64::NEG_INFINITY, f64::INFINITY] {
            let e = predict(a, 25.0).unwrap_err();
            assert!(matches!(e, TheoryError::AspectRatio { .. }), "{a}");
            assert!(e.to_string().contains("aspect_ratio") && e.to_string().contains("> 0"));
        }
    }

    #[test]
    fn overflowing_input_is_an_error_not_infinity() {
        let e = predict(1e300, 1e-300).unwrap_err();
        assert!(matches!(e, TheoryError::NotRepresentable { .. }), "{e}");
    }

    #[test]
    fn json_has_exactly_the_documented_keys() {
        let v = serde_json::to_value(predict(0.3, 25.0).unwrap()).unwrap();
        let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        keys.sort_unstable();
        assert_eq!(
            keys,
            [
                "a_t",
                "aspect_ratio",
                "d_over_cbrt_v",
                "dissipated_fraction",
                "h_f_over_r_i",
                "r_f_over_r_i",
                "regime",
                "repose_angle_deg",
                "runout_over_r_i"
            ]
        );
        assert_eq!(v["regime"], "truncated-cone");
        let back: Prediction = serde_json::from_value(v).unwrap();
        assert_eq!(back, predict(0.3, 25.0).unwrap());
    }

    #[test]
    fn surface_height_is_flat_top_then_repose_slope() {
        let p = predict(0.55, 25.0).unwrap();
        let t = 25f64.to_radians().tan();
        assert_eq!(p.surface_height_over_r_i(0.0), 0.55);
        assert_eq!(p.surface_height_over_r_i(p.r_f_over_r_i + 0.1), 0.0);
        let r = p.r_f_over_r_i - 0.1;
        assert!((p.surface_height_over_r_i(r) - 0.1 * t).abs() < 1e-12);
    }
}
