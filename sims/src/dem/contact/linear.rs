//! Pure formulas of the linear spring–dashpot contact (the PFC "linear" model,
//! Itasca PFC manual; Cundall & Strack 1979), with the dashpot mapped from the restitution.

/// Linear normal spring (PFC linear model; Cundall & Strack 1979): F_n = k_n δ_n [N] for overlap δ_n [m] (k_n [N/m]).
#[inline]
pub fn linear_normal_force(k_n: f64, overlap: f64) -> f64 {
    k_n * overlap
}

/// Critical damping ratio of a linear
/// spring–dashpot whose restitution coefficient is `e` ∈ (0, 1]:
/// β = −ln e / √(π² + ln² e) (Tsuji et al. 1992; Lethe DEM theory guide). e = 1 gives β = 0.
///
/// Derivation: the damped oscillator m ẍ + η ẋ + k x = 0 with ζ = η / (2√(m k)) returns
/// after half a damped period with velocity ratio e = exp(−ζπ/√(1 − ζ²)); solving for ζ.
pub fn damping_ratio_from_restitution(e: f64) -> f64 {
    let l = e.ln();
    -l / (std::f64::consts::PI * std::f64::consts::PI + l * l).sqrt()
}

/// Dashpot coefficient (PFC linear model, `dp_nratio` = β) η = 2 β √(m_eff k_n) [N s/m].
#[inline]
pub fn dashpot_coefficient(beta: f64, m_eff: f64, k_n: f64) -> f64 {
    2.0 * beta * (m_eff * k_n).sqrt()
}

/// Duration of a linear spring–dashpot contact, half a damped period:
/// t_c = π / √(k_n/m_eff − (η / 2m_eff)²) [s].
pub fn contact_duration(k_n: f64, m_eff: f64, eta: f64) -> f64 {
    let w2 = k_n / m_eff - (eta / (2.0 * m_eff)).powi(2);
    std::f64::consts::PI / w2.sqrt()
}

/// Reduced mass m_i m_j / (m_i + m_j) [kg]; a wall has infinite mass (m_eff = m_i).
#[inline]
pub fn effective_mass(m_i: f64, m_j: f64) -> f64 {
    m_i * m_j / (m_i + m_j)
}

/// Coulomb limit (PFC linear model). Returns the factor (≤ 1) that scales a tangential force of
/// magnitude `f_t` so that it does not exceed μ F_n (F_n clamped at 0: no tensile friction).
#[inline]
pub fn coulomb_cap(f_t: f64, mu: f64, f_n: f64) -> f64 {
    let limit = mu * f_n.max(0.0);
    if f_t > limit {
        limit / f_t
    } else {
        1.0
    }
}

/// PFC-style series combination of two ball stiffnesses k_A k_B / (k_A + k_B) (Table 1
/// "ball property" variant: equal balls give half the table value at contact).
#[inline]
pub fn series_stiffness(k_a: f64, k_b: f64) -> f64 {
    k_a * k_b / (k_a + k_b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand values: e = 0.75 → β = 0.28768/√(9.8696 + 0.08276) = 0.091193.
    #[test]
    fn damping_ratio_matches_hand_value_and_limits() {
        assert!((damping_ratio_from_restitution(0.75) - 0.091193).abs() < 1e-5);
        assert_eq!(damping_ratio_from_restitution(1.0), 0.0);
        // Inverse map e = exp(−βπ/√(1−β²)) recovers e.
        for e in [0.1, 0.5, 0.75, 0.99] {
            let b = damping_ratio_from_restitution(e);
            let back = (-b * std::f64::consts::PI / (1.0 - b * b).sqrt()).exp();
            assert!((back - e).abs() < 1e-12);
        }
    }

    #[test]
    fn duration_cap_and_series() {
        // Undamped: t_c = π √(m/k).
        let t = contact_duration(100.0, 1.0, 0.0);
        assert!((t - std::f64::consts::PI / 10.0).abs() < 1e-15);
        assert_eq!(coulomb_cap(2.0, 0.5, 2.0), 0.5);
        assert_eq!(coulomb_cap(0.5, 0.5, 2.0), 1.0);
        assert_eq!(coulomb_cap(0.5, 0.5, -1.0), 0.0);
        assert_eq!(series_stiffness(2.0, 2.0), 1.0);
        assert_eq!(effective_mass(2.0, 2.0), 1.0);
    }
}
