//! Energy dissipation (§3.5) and Lube's runout length (§3.3, Eq. 24).

/// §3.5: ΔE / E_Pi = (E_Pi − E_Pf) / E_Pi, the fraction of the initial potential energy
/// dissipated (the kinetic energy is zero at both ends). Potential energies are those of
/// the particle centres, Σ m g z. NaN when E_Pi is not positive (no column).
pub fn dissipated_energy_ratio(e_pi_j: f64, e_pf_j: f64) -> f64 {
    if e_pi_j > 0.0 {
        (e_pi_j - e_pf_j) / e_pi_j
    } else {
        f64::NAN
    }
}

/// §3.3 (Lube et al. 2004, the measure of Eq. 24): d / V_i^(1/3) with
/// d = √((r_f − r_i)² + h_i²) (the initial top rim to the toe) and V_i = π r_i² h_i (Eq. 20a).
pub fn d_over_cbrt_v(r_f_m: f64, r_i_m: f64, h_i_m: f64) -> f64 {
    let d = (r_f_m - r_i_m).hypot(h_i_m);
    let v_i = std::f64::consts::PI * r_i_m * r_i_m * h_i_m;
    d / v_i.cbrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dissipated_ratio_by_hand() {
        assert!((dissipated_energy_ratio(10.0, 4.0) - 0.6).abs() < 1e-15);
        assert_eq!(dissipated_energy_ratio(3.0, 3.0), 0.0);
        assert!(dissipated_energy_ratio(0.0, 1.0).is_nan());
    }

    #[test]
    fn d_over_cbrt_v_by_hand_and_against_the_theory_table() {
        // A 3-4-5 triangle: r_f − r_i = 3, h_i = 4, V_i = 4π.
        let v = d_over_cbrt_v(4.0, 1.0, 4.0);
        assert!((v - 5.0 / (4.0 * std::f64::consts::PI).cbrt()).abs() < 1e-14);
        // Eqs. 22b and 24 at α_r = 25°, a = 5.5 (independent quadrature): runout 2.2830 → d/V^(1/3) = 2.3034.
        assert!((d_over_cbrt_v(3.2830, 1.0, 5.5) - 2.3034).abs() < 1e-4);
        // Scale-free: the same shape at another size gives the same number.
        assert!((d_over_cbrt_v(0.1 * 3.2830, 0.1, 0.55) - 2.3034).abs() < 1e-4);
    }
}
