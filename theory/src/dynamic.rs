//! Empirical laws of *dynamic* (sudden-release) axisymmetric collapse, as reference curves for
//! reports. The quasi-static theory of this crate should lie below them.
//!
//! These are fits to experiments, not derived here; every coefficient is quoted from secondary
//! sources and the Lajeunesse coefficients are **unverified** (sources disagree, see each item).
//! `a` = h_i/r_i throughout; results are normalised by r_i or V_i^(1/3).

/// Lube et al. 2004 regime boundary of the runout law, a ≈ 1.7 \[-\].
pub const LUBE2004_A_BREAK: f64 = 1.7;

/// Lube, Huppert, Sparks & Hallworth 2004, J. Fluid Mech. 508:175, runout
/// (r_∞ − r_i)/r_i = 1.24 a for a ≤ 1.7 and 1.6 a^(1/2) for a > 1.7 \[-\].
///
/// Coefficients as quoted identically by Staron & Hinch (arXiv physics/0501022) and Szewc
/// (arXiv 1602.07881); the two branches nearly meet at a = 1.7 (2.108 vs 2.086).
pub fn lube2004_runout(a: f64) -> f64 {
    if a <= LUBE2004_A_BREAK {
        1.24 * a
    } else {
        1.6 * a.sqrt()
    }
}

/// Lube et al. 2004 as quoted by the paper (§3.3, Fig. 15): d/V_i^(1/3) = 1.05 a^0.55 \[-\],
/// d = √((r_f − r_i)² + h_i²). Source: the paper only.
pub fn lube2004_d_over_cbrt_v(a: f64) -> f64 {
    1.05 * a.powf(0.55)
}

/// Lajeunesse et al. 2004 regime boundary, a ≈ 0.74 \[-\] (also the paper's quoted a_t).
pub const LAJEUNESSE2004_A_BREAK: f64 = 0.74;
/// Lajeunesse small-a runout coefficient λ (chosen: 1.35, Kumar PhD thesis ch. 2; other
/// secondary sources quote 1.0). **Unverified.**
pub const LAJEUNESSE2004_LAMBDA: f64 = 1.35;
/// Lajeunesse large-a runout coefficient λ' = 2.0 (two secondary sources agree). **Unverified.**
pub const LAJEUNESSE2004_LAMBDA_PRIME: f64 = 2.0;

/// Lajeunesse, Mangeney-Castelnau & Vilotte 2004, Phys. Fluids 16:2371, runout
/// ΔR/R_i = λ a for a ≤ 0.74 and λ' a^(1/2) above, with λ = [`LAJEUNESSE2004_LAMBDA`] = 1.35 and
/// λ' = [`LAJEUNESSE2004_LAMBDA_PRIME`] = 2.0 \[-\].
///
/// **Unverified**: the coefficients come from secondary sources that disagree on λ (1.0 or 1.35),
/// and with either value the branches do not meet at a = 0.74 (1.00 vs 1.72), so the curve
/// jumps there. Plot it as a labelled reference only.
pub fn lajeunesse2004_runout(a: f64) -> f64 {
    if a <= LAJEUNESSE2004_A_BREAK {
        LAJEUNESSE2004_LAMBDA * a
    } else {
        LAJEUNESSE2004_LAMBDA_PRIME * a.sqrt()
    }
}

/// Lajeunesse et al. 2004 final height: H_f/R_i = a for a ≤ 0.74 (undisturbed top), and the
/// saturated value 0.74 above \[-\].
///
/// Source: Kumar PhD thesis ch. 2 (attributed to Lajeunesse et al.); the saturation itself is
/// stated in the Mangeney-Castelnau et al. 2005 JGR abstract. The saturated value is **unverified**.
pub fn lajeunesse2004_final_height(a: f64) -> f64 {
    a.min(LAJEUNESSE2004_A_BREAK)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lube_branches_nearly_meet_at_the_break() {
        let below = 1.24 * LUBE2004_A_BREAK;
        let above = 1.6 * LUBE2004_A_BREAK.sqrt();
        assert!((below - above).abs() < 0.03);
        assert_eq!(lube2004_runout(1.0), 1.24);
        assert!((lube2004_runout(4.0) - 3.2).abs() < 1e-15);
    }

    #[test]
    fn lube_d_law_at_a_one_is_its_coefficient() {
        assert_eq!(lube2004_d_over_cbrt_v(1.0), 1.05);
    }

    #[test]
    fn lajeunesse_laws() {
        assert!((lajeunesse2004_runout(0.5) - 0.675).abs() < 1e-15);
        assert!((lajeunesse2004_runout(4.0) - 4.0).abs() < 1e-15);
        assert_eq!(lajeunesse2004_final_height(0.5), 0.5);
        assert_eq!(lajeunesse2004_final_height(3.0), 0.74);
    }

    #[test]
    fn quasi_static_theory_runs_out_less_than_lube() {
        // Theory 1.34 at a = 2 (α_r = 25°) against Lube et al. 2004's 1.6·2^(1/2) = 2.26.
        for a in [0.3, 0.55, 1.0, 2.0, 5.5] {
            let p = crate::predict(a, 25.0).unwrap();
            assert!(p.runout_over_r_i < lube2004_runout(a), "a={a}");
            assert!(p.d_over_cbrt_v < lube2004_d_over_cbrt_v(a), "a={a}");
        }
    }
}
