//! The time step of Eqs. (16)–(18), recomputed every step.

use super::scene::{SphScene, GRAVITY};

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

/// Eqs. (16)–(18) at rest: |F| = g and φ = 0.
pub fn rest_time_step(scene: &SphScene) -> f64 {
    let h = scene.numerics.h();
    let c = scene.material.sound_speed();
    time_step(
        scene.numerics.courant,
        scene.numerics.time_step_factor,
        force_step(h, GRAVITY),
        viscous_step(h, c, 0.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eqs. (16)–(18): at h = 1.2 Δx = 6 mm and the paper's soil, dt = 0.2 h / c = 1.657e-5 s
    /// (c = 72.42 m/s from K = 5 MPa, ν = 0.3, ρ = 1540).
    #[test]
    fn paper_rest_step() {
        let s = SphScene::paper(2.0);
        assert!((s.material.sound_speed() - 72.42).abs() < 0.01);
        let dt = rest_time_step(&s);
        assert!((dt - 1.657e-5).abs() < 0.001e-5, "{dt}");
    }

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
