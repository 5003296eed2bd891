//! Potential energies of column and deposit, and the dissipated fraction (§3.5, Eqs. 25–26).
//!
//! E_P = ρ g ∫ z dV with the floor at z = 0. The kinetic energy is zero in the column and in
//! the deposit, so the energy dissipated by the collapse is ΔE = E_Pi − E_Pf.

use std::f64::consts::PI;

/// E_Pi = ρ g π r_i² h_i² / 2 (§3.5): potential energy of the initial column \[J\].
/// `rho` bulk density \[kg/m³\], `g` gravity \[m/s²\], `r_i`, `h_i` initial radius and height \[m\].
pub fn initial_potential_energy(rho: f64, g: f64, r_i: f64, h_i: f64) -> f64 {
    rho * g * PI * r_i * r_i * h_i * h_i / 2.0
}

/// Eq. (25a): potential energy of the truncated cone (a ≤ a_t),
/// E_Pf = ρ g (π h_i⁴/4) [ 2 (r_f/h_i)² − (8 / (3 tan α_r)) (r_f/h_i) + 1/tan² α_r ] \[J\].
///
/// ρ g ∫₀^{h_i} z π (r_f − z/tan α_r)² dz. `rho` \[kg/m³\], `g` \[m/s²\], `h_i` deposit height
/// (= initial height) \[m\], `r_f` base radius \[m\], `tan_alpha_r` = tan α_r. Printed correctly.
pub fn truncated_cone_potential_energy(
    rho: f64,
    g: f64,
    h_i: f64,
    r_f: f64,
    tan_alpha_r: f64,
) -> f64 {
    let (x, t) = (r_f / h_i, tan_alpha_r);
    rho * g * PI * h_i.powi(4) / 4.0 * (2.0 * x * x - 8.0 / (3.0 * t) * x + 1.0 / (t * t))
}

/// Eq. (26a), corrected: potential energy of the full cone (a ≥ a_t),
/// E_Pf = ρ g (π r_i⁴/4) (3 tan² α_r)^(1/3) a^(4/3) \[J\].
///
/// A cone's centroid is at h_f/4, so E_Pf = ρ g V_i h_f / 4 with h_f from the corrected Eq. 22a.
/// The paper prints (3 tan² α_r a^(4/3))^(1/3), i.e. a^(4/9) (see `theory/README.md`).
/// `rho` \[kg/m³\], `g` \[m/s²\], `r_i` initial radius \[m\], `a` = h_i/r_i, `tan_alpha_r` = tan α_r.
pub fn cone_potential_energy(rho: f64, g: f64, r_i: f64, a: f64, tan_alpha_r: f64) -> f64 {
    let t = tan_alpha_r;
    rho * g * PI * r_i.powi(4) / 4.0 * (3.0 * t * t).cbrt() * a.powf(4.0 / 3.0)
}

/// Eq. (25b), corrected: dissipated fraction of the truncated cone (a ≤ a_t),
/// ΔE/E_Pi = (a / (6 tan² α_r)) √(4 tan² α_r − a²/3) \[-\].
///
/// Eq. 25a over E_Pi with r_f from Eq. 21b. The paper prints √(4 tan² α_r − a²) (the /3 under
/// the root is lost), which is discontinuous at a_t (see `theory/README.md`).
pub fn truncated_cone_dissipated_fraction(a: f64, tan_alpha_r: f64) -> f64 {
    let t = tan_alpha_r;
    a / (6.0 * t * t) * (4.0 * t * t - a * a / 3.0).sqrt()
}

/// Eq. (26b): dissipated fraction of the full cone (a ≥ a_t),
/// ΔE/E_Pi = 1 − ((3 tan² α_r)^(1/3) / 2) a^(−2/3) \[-\]. Printed correctly (= 1 − h_f/(2 h_i)).
pub fn cone_dissipated_fraction(a: f64, tan_alpha_r: f64) -> f64 {
    let t = tan_alpha_r;
    1.0 - (3.0 * t * t).cbrt() / 2.0 * a.powf(-2.0 / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deposit::{cone_height_ratio, truncated_cone_radius_ratio};

    #[test]
    fn column_energy_is_mass_times_half_height() {
        // m g h/2 with m = ρ π r² h: ρ = 2, g = 10, r = 1, h = 3 → 2·10·3π·1.5.
        let e = initial_potential_energy(2.0, 10.0, 1.0, 3.0);
        assert!((e - 2.0 * 10.0 * 3.0 * PI * 1.5).abs() < 1e-12);
    }

    #[test]
    fn dissipated_fractions_match_an_independent_quadrature_at_25_degrees() {
        let t = 25f64.to_radians().tan();
        assert!((truncated_cone_dissipated_fraction(0.55, t) - 0.3697).abs() < 5e-5);
        assert!((cone_dissipated_fraction(2.0, t) - 0.7268).abs() < 5e-5);
    }

    #[test]
    fn eq_25b_is_eq_25a_over_e_pi() {
        let (a, t) = (0.5, 0.4);
        let r_f = truncated_cone_radius_ratio(a, t);
        let ratio = truncated_cone_potential_energy(1.0, 1.0, a, r_f, t)
            / initial_potential_energy(1.0, 1.0, 1.0, a);
        assert!((1.0 - ratio - truncated_cone_dissipated_fraction(a, t)).abs() < 1e-14);
    }

    #[test]
    fn eq_26a_is_cone_centroid_at_quarter_height() {
        let (a, t) = (3.0, 0.5);
        let h_f = cone_height_ratio(a, t);
        let e = cone_potential_energy(1.0, 1.0, 1.0, a, t);
        assert!((e / (PI * a * h_f / 4.0) - 1.0).abs() < 1e-14);
        let frac = 1.0 - e / initial_potential_energy(1.0, 1.0, 1.0, a);
        assert!((frac - cone_dissipated_fraction(a, t)).abs() < 1e-14);
    }

    #[test]
    fn half_the_energy_is_dissipated_at_a_t() {
        // At a_t both branches of Eq. 26 give exactly 1/2.
        let t = 25f64.to_radians().tan();
        let a_t = 3f64.sqrt() * t;
        assert!((truncated_cone_dissipated_fraction(a_t, t) - 0.5).abs() < 1e-14);
        assert!((cone_dissipated_fraction(a_t, t) - 0.5).abs() < 1e-14);
    }
}
