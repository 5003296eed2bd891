//! Monaghan (1992) artificial viscosity Π_ij of Eq. (4).

/// Parameters α_Π, β_Π and the constant sound speed c [m/s], with h [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArtificialViscosity {
    pub alpha: f64,
    pub beta: f64,
    pub c: f64,
    pub h: f64,
}

/// φ_ij = h v_ij·x_ij / (|x_ij|² + 0.01 h²) (also the term of Eq. 17) [m/s].
#[inline]
pub fn phi_ij(h: f64, vx: f64, r2: f64) -> f64 {
    h * vx / (r2 + 0.01 * h * h)
}

impl ArtificialViscosity {
    /// Π_ij = (−α_Π c φ_ij + β_Π φ_ij²) / ρ̄_ij if v_ij·x_ij < 0, else 0 [m²/s²·m³/kg = Pa·m⁶/kg²],
    /// with φ_ij already computed ([`phi_ij`]; the sweep needs it for Eq. 17 anyway).
    /// `vx` = v_ij·x_ij, `rho_bar` = (ρ_i + ρ_j)/2.
    #[inline]
    pub fn pi_from_phi(&self, vx: f64, phi: f64, rho_bar: f64) -> f64 {
        if vx >= 0.0 {
            return 0.0;
        }
        (-self.alpha * self.c * phi + self.beta * phi * phi) / rho_bar
    }

    /// Π_ij from `vx` and `r2` = |x_ij|² (the tests' form of [`Self::pi_from_phi`]).
    #[cfg(test)]
    pub fn pi_ij(&self, vx: f64, r2: f64, rho_bar: f64) -> f64 {
        self.pi_from_phi(vx, phi_ij(self.h, vx, r2), rho_bar)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand value: approaching pair, Π = −α c φ / ρ̄ > 0; receding pair, Π = 0.
    #[test]
    fn viscosity_acts_only_on_approaching_pairs() {
        let av = ArtificialViscosity {
            alpha: 0.1,
            beta: 1.0,
            c: 70.0,
            h: 0.006,
        };
        let (vx, r2) = (-1e-3, 2.5e-5);
        let phi = 0.006 * vx / (r2 + 0.01 * 0.006 * 0.006);
        let expect = (-0.1 * 70.0 * phi + phi * phi) / 1500.0;
        assert!((av.pi_ij(vx, r2, 1500.0) - expect).abs() < 1e-15);
        assert!(av.pi_ij(vx, r2, 1500.0) > 0.0);
        assert_eq!(av.pi_ij(1e-3, r2, 1500.0), 0.0);
    }
}
