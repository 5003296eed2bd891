//! The time step of Eqs. (16)–(18), recomputed every step. Plain numbers in, so the scene
//! (`SphScene::rest_time_step`) and the solver both call it.

use crate::scene::common::GRAVITY;

/// Eq. (16): Δt₁ = √(h / |F|) for the largest force per unit mass |F| [m/s²].
#[inline]
pub fn force_step(h: f64, max_force_per_mass: f64) -> f64 {
    if max_force_per_mass > 0.0 {
        (h / max_force_per_mass).sqrt()
    } else {
        f64::INFINITY
    }
}

/// Eq. (17): Δt₂ = h / (c + max_ij |φ_ij|), φ_ij = h v_ij·x_ij / (|x_ij|² + 0.01 h²).
#[inline]
pub fn viscous_step(h: f64, c: f64, max_phi: f64) -> f64 {
    h / (c + max_phi)
}

/// Eq. (18): Δt = C min(Δt₁, Δt₂) (C = 0.2 in the paper), times the scene's safety factor.
#[inline]
pub fn time_step(courant: f64, factor: f64, dt1: f64, dt2: f64) -> f64 {
    factor * courant * dt1.min(dt2)
}

/// Eqs. (16)–(18) at rest: |F| = g and φ = 0, for smoothing length `h` [m], sound speed
/// `c` [m/s], Courant number `courant` and safety factor `factor`.
pub fn rest_time_step(h: f64, c: f64, courant: f64, factor: f64) -> f64 {
    time_step(
        courant,
        factor,
        force_step(h, GRAVITY),
        viscous_step(h, c, 0.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The force criterion wins for a large force: dt = 0.2 √(h/F).
    #[test]
    fn force_criterion_can_govern() {
        let dt1 = force_step(0.006, 1e6);
        let dt2 = viscous_step(0.006, 72.0, 0.0);
        assert!(dt1 < dt2);
        assert!((time_step(0.2, 1.0, dt1, dt2) - 0.2 * (0.006f64 / 1e6).sqrt()).abs() < 1e-15);
        assert!((viscous_step(0.006, 72.0, 8.0) - 0.006 / 80.0).abs() < 1e-15);
    }
}
