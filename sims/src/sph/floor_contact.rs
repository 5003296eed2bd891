//! The hard floor under the ghost layer: no penetration with Coulomb friction.
//!
//! The ghost floor (paper §2.1.2: mirror images with v_g = −v_i, no slip and no penetration) carries the soil through
//! its stress. Cohesionless soil at the stress apex (σ = 0, the toe of a spreading deposit)
//! gets no push and no shear from its ghost, so gravity brings it down onto the clamp height,
//! where without friction it slides on indefinitely: the toe of paper-sph-a0.55 was still
//! moving at 6 mm/s at 1.8 t_f. The clamp therefore acts as a rigid frictional contact: the
//! normal impulse that stops the fall, Δv_n = −v_z, buys a tangential impulse of at most
//! μ Δv_n against the sliding velocity (Coulomb's law in impulse form, as in Moreau–Jean
//! non-smooth contact dynamics). μ = tan φ: a rough, no-slip floor fails in the soil next to
//! it, at the soil's own friction.
//!
//! The normal impulse that buys friction is capped at the particle's own weight, g Δt per
//! step. The load of the soil above reaches the floor through the ghosts' stress, and their
//! no-slip shear already resists sliding at the soil's strength; the clamp only holds what
//! the ghost cannot, an unstressed bead resting under its own weight; a particle squeezed onto
//! the clamp by the soil above would otherwise count its friction twice. (On quick-sph-a0.55
//! the cap changes little: (r_f − r_i)/r_i = 0.267 capped, 0.268 uncapped, α_r 16.1° both.)

/// Put a particle that crossed below `z_min` back on it, with no downward velocity, and take
/// off at most `mu` times that normal velocity change, capped at `dv_weight` (g Δt), from its
/// horizontal velocity (never reversing it). A particle above `z_min` is left untouched.
#[inline]
pub fn floor_contact(x: &mut [f64; 3], v: &mut [f64; 3], z_min: f64, mu: f64, dv_weight: f64) {
    if x[2] >= z_min {
        return;
    }
    x[2] = z_min;
    let dv_n = (-v[2]).clamp(0.0, dv_weight);
    v[2] = v[2].max(0.0);
    let vt = (v[0] * v[0] + v[1] * v[1]).sqrt();
    if vt > 0.0 {
        let keep = (1.0 - mu * dv_n / vt).max(0.0);
        v[0] *= keep;
        v[1] *= keep;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bead released at v₀ along the floor under gravity, stepped with symplectic Euler and
    /// the contact: it must stop after v₀²/(2 μ g) (a block sliding on a rough plane), in the
    /// time v₀/(μ g), and not move back.
    #[test]
    fn sliding_bead_stops_at_the_coulomb_distance() {
        let (g, mu, v0, z_min, dt) = (9.81, 30f64.to_radians().tan(), 0.05, 1e-3, 1e-5);
        let mut x = [0.0, 0.0, z_min];
        let mut v = [v0 * 0.6, v0 * 0.8, 0.0];
        let mut t_stop = None;
        for step in 1..200_000 {
            v[2] -= g * dt;
            for k in 0..3 {
                x[k] += dt * v[k];
            }
            floor_contact(&mut x, &mut v, z_min, mu, g * dt);
            if t_stop.is_none() && v[0] == 0.0 && v[1] == 0.0 {
                t_stop = Some(step as f64 * dt);
            }
        }
        let s = (x[0] * x[0] + x[1] * x[1]).sqrt();
        let s_exact = v0 * v0 / (2.0 * mu * g);
        // Symplectic Euler is first order: the distance is off by at most one step's travel.
        assert!((s - s_exact).abs() < v0 * dt, "{s} vs {s_exact}");
        let t_exact = v0 / (mu * g);
        assert!((t_stop.unwrap() - t_exact).abs() <= 1.5 * dt);
        // Direction kept: the bead slid along its initial heading and stays on the floor.
        assert!((x[1] / x[0] - 0.8 / 0.6).abs() < 1e-9);
        assert_eq!(x[2], z_min);
        assert_eq!(v, [0.0, 0.0, 0.0]);
    }

    /// Without friction the floor keeps the horizontal velocity exactly; a particle above
    /// the clamp height is not touched at all, whatever its velocity.
    #[test]
    fn frictionless_floor_keeps_sliding_and_free_particles_are_untouched() {
        let mut x = [0.1, 0.2, 0.5e-3];
        let mut v = [0.3, -0.2, -0.4];
        floor_contact(&mut x, &mut v, 1e-3, 0.0, 1.0);
        assert_eq!((x, v), ([0.1, 0.2, 1e-3], [0.3, -0.2, 0.0]));
        let mut x = [0.1, 0.2, 2e-3];
        let mut v = [0.3, -0.2, -0.4];
        floor_contact(&mut x, &mut v, 1e-3, 0.6, 1.0);
        assert_eq!((x, v), ([0.1, 0.2, 2e-3], [0.3, -0.2, -0.4]));
    }

    /// A rising particle below the clamp (v_z > 0) gets no normal impulse, hence no friction.
    #[test]
    fn no_normal_impulse_no_friction() {
        let mut x = [0.0, 0.0, 0.0];
        let mut v = [0.3, 0.0, 0.1];
        floor_contact(&mut x, &mut v, 1e-3, 1.0, 1.0);
        assert_eq!(v, [0.3, 0.0, 0.1]);
    }

    /// A particle driven onto the floor harder than its weight (here 100 g Δt) gets no more
    /// friction than its weight buys: μ g Δt off its sliding speed.
    #[test]
    fn friction_is_capped_at_the_particles_weight() {
        let (g, dt, mu) = (9.81, 1e-4, 0.5);
        let mut x = [0.0, 0.0, 0.0];
        let mut v = [0.3, 0.0, -100.0 * g * dt];
        floor_contact(&mut x, &mut v, 1e-3, mu, g * dt);
        assert!((v[0] - (0.3 - mu * g * dt)).abs() < 1e-15, "{v:?}");
        assert_eq!(v[2], 0.0);
    }
}
