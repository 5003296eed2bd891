//! Property tests over α_r ∈ [5°, 60°], a ∈ [0.01, 50], plus the whole valid domain.

use crate::common;

use proptest::prelude::*;
use std::f64::consts::PI;
use talus_theory::{predict, volume, Regime};

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn deposit_volume_equals_column_volume(a in 0.01f64..50.0, deg in 5.0f64..60.0) {
        let p = predict(a, deg).unwrap();
        let t = deg.to_radians().tan();
        let v_f = match p.regime {
            Regime::TruncatedCone => volume::truncated_cone_volume(a, p.r_f_over_r_i, t),
            Regime::Cone => volume::cone_volume(p.r_f_over_r_i, p.h_f_over_r_i),
        };
        let v_i = volume::initial_volume(1.0, a);
        prop_assert!((v_f / v_i - 1.0).abs() < 1e-12, "V_f {} vs V_i {}", v_f, v_i);
        prop_assert!((v_i / (PI * a) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn physical_bounds(a in 0.01f64..50.0, deg in 5.0f64..60.0) {
        let p = predict(a, deg).unwrap();
        prop_assert!(p.dissipated_fraction > 0.0 && p.dissipated_fraction < 1.0);
        prop_assert!(p.h_f_over_r_i <= a, "h_f {} > h_i {}", p.h_f_over_r_i, a);
        prop_assert!(p.r_f_over_r_i > 1.0);
        prop_assert!((p.runout_over_r_i - (p.r_f_over_r_i - 1.0)).abs() < 1e-15);
        // The surface meets the repose slope: h_f ≤ (r_f) tan α_r, with equality for a cone.
        let t = deg.to_radians().tan();
        prop_assert!(p.h_f_over_r_i <= p.r_f_over_r_i * t * (1.0 + 1e-12));
    }

    #[test]
    fn agrees_with_quadrature_anywhere(a in 0.01f64..50.0, deg in 5.0f64..60.0) {
        let p = predict(a, deg).unwrap();
        let q = common::deposit_over_z(a, deg);
        prop_assert!(common::rel(p.r_f_over_r_i, q.r_f) < 1e-9);
        prop_assert!(common::rel(p.h_f_over_r_i, q.h_f) < 1e-9);
        prop_assert!(common::rel(p.dissipated_fraction, q.dissipated_fraction()) < 1e-9);
    }

    #[test]
    fn never_a_non_finite_number_or_a_panic(a in proptest::num::f64::ANY, deg in proptest::num::f64::ANY) {
        match predict(a, deg) {
            Ok(p) => {
                for x in [p.a_t, p.h_f_over_r_i, p.r_f_over_r_i, p.runout_over_r_i,
                          p.d_over_cbrt_v, p.dissipated_fraction] {
                    prop_assert!(x.is_finite());
                }
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }

    #[test]
    fn valid_domain_gives_ok_or_not_representable(a in 1e-200f64..1e200, deg in 1e-6f64..89.999_999) {
        match predict(a, deg) {
            Ok(p) => prop_assert!(p.d_over_cbrt_v.is_finite() && p.dissipated_fraction.is_finite()),
            Err(e) => prop_assert!(matches!(e, talus_theory::TheoryError::NotRepresentable { .. }), "{}", e),
        }
    }
}
