//! Contact-level verification of the DEM solver against closed-form results.

use crate::dem_common;
use dem_common::*;
use talus_sims::dem::contact::linear::{
    contact_duration, damping_ratio_from_restitution, dashpot_coefficient,
};
use talus_sims::sim::Simulation;

/// A sphere dropped on the floor rebounds with e = 0.75 within 1%: the viscous dashpot
/// mapped from the restitution (β = −ln e/√(π² + ln² e)) reproduces e for a linear spring.
#[test]
fn floor_rebound_restitution() {
    let d = 0.32e-3;
    let s = scene(d, 0.01, 1.0, "[numerics]\ndt_factor = 0.01\n");
    let mut sim = sim(&s, vec![[0.0, 0.0, 0.5 * d + 1e-5]], d);
    let v_in = -0.2;
    sim.velocities_mut()[0] = [0.0, 0.0, v_in];
    let r = 0.5 * d;
    let mut v_impact = None;
    let mut v_out = None;
    for _ in 0..200_000 {
        let z0 = sim.view().position[0][2];
        sim.step().unwrap();
        let v = sim.view();
        let (z, vz) = (v.position[0][2], v.velocity[0][2]);
        if v_impact.is_none() && z < r {
            v_impact = Some(vz);
        }
        if v_impact.is_some() && z0 < r && z >= r {
            v_out = Some(vz);
            break;
        }
    }
    let e = -v_out.unwrap() / v_impact.unwrap();
    assert!((e - 0.75).abs() < 0.0075, "e = {e}");
    assert_eq!(sim.escapes(), 0);
}

/// A head-on binary collision lasts t_c = π/√(k_n/m_eff − (η/2m_eff)²) within 2%, for the
/// three grain stiffnesses of Table 1 (the contact crossing times are interpolated).
#[test]
fn binary_collision_duration() {
    let d = 0.32e-3;
    for (a, kn, ks, _, _) in TABLE1 {
        let s = scene(
            d,
            0.02,
            a,
            &format!(
                "[contact]\nk_n_n_per_m = {kn}\nk_s_n_per_m = {ks}\n[numerics]\ndt_factor = 0.01\n"
            ),
        );
        // Far from the floor and the wall; both grains fall together, gravity cancels.
        let z = 0.4;
        let mut sim = sim(
            &s,
            vec![[-0.5 * d - 2e-6, 0.0, z], [0.5 * d + 2e-6, 0.0, z]],
            d,
        );
        sim.velocities_mut()[0] = [0.05, 0.0, 0.0];
        sim.velocities_mut()[1] = [-0.05, 0.0, 0.0];
        let gap = |v: &talus_sims::sim::ParticleView| {
            let p = v.position;
            ((p[1][0] - p[0][0]).powi(2) + (p[1][2] - p[0][2]).powi(2)).sqrt() - d
        };
        let dt = sim.progress().dt_s;
        let (mut t_in, mut t_out) = (None, None);
        let mut g0 = gap(&sim.view());
        for k in 0..100_000 {
            sim.step().unwrap();
            let g1 = gap(&sim.view());
            let t = (k as f64 + g0 / (g0 - g1)) * dt;
            if t_in.is_none() && g0 > 0.0 && g1 <= 0.0 {
                t_in = Some(t);
            }
            if t_in.is_some() && g0 < 0.0 && g1 >= 0.0 {
                t_out = Some(t);
                break;
            }
            g0 = g1;
        }
        let m = 2650.0 * std::f64::consts::PI / 6.0 * d * d * d;
        let m_eff = 0.5 * m;
        let eta = dashpot_coefficient(damping_ratio_from_restitution(0.75), m_eff, kn);
        let tc = contact_duration(kn, m_eff, eta);
        let got = t_out.unwrap() - t_in.unwrap();
        assert!(
            (got / tc - 1.0).abs() < 0.02,
            "a = {a}: t_c = {got:e}, expected {tc:e}"
        );
    }
}

/// (x, v_x, t) of a grain released at rest on the floor with gravity tilted by θ, rotation
/// locked (ω ← 0 after every step). Grain–floor friction 24°.
fn incline(theta_deg: f64) -> (f64, f64, f64) {
    let (x, v, t, _) = incline_with(
        theta_deg,
        "{ model = \"angular_velocity_factor_per_step\", factor = 0.0 }",
        0.02,
        0.02,
    );
    (x, v, t)
}

/// (x, v_x, t, Δt) as [`incline`], with the scene's `effects.rotational_resistance` and
/// `numerics.dt_factor` given, after `duration_s`.
fn incline_with(
    theta_deg: f64,
    rotational_resistance: &str,
    dt_factor: f64,
    duration_s: f64,
) -> (f64, f64, f64, f64) {
    let d = 1e-3;
    let s = scene(
        d,
        0.05,
        1.0,
        &format!(
            "[effects]\nrotational_resistance = {rotational_resistance}\n[numerics]\ndt_factor = {dt_factor}\n"
        ),
    );
    let k = s.contact.floor.k_n_n_per_m;
    let m = 2650.0 * std::f64::consts::PI / 6.0 * d * d * d;
    let g = 9.81;
    let th = theta_deg.to_radians();
    let z0 = 0.5 * d - m * g * th.cos() / k;
    let mut sim = sim(&s, vec![[0.0, 0.0, z0]], d);
    sim.set_gravity([g * th.sin(), 0.0, -g * th.cos()]);
    let dt = sim.progress().dt_s;
    let steps = (duration_s / dt) as usize;
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let t = sim.progress().time_s;
    let v = sim.view();
    (v.position[0][0], v.velocity[0][0], t, dt)
}

/// A sphere on an inclined floor with rotation locked slides iff tan θ > μ, and when it
/// slides it accelerates at g (sin θ − μ cos θ).
#[test]
fn incline_slides_iff_tan_theta_exceeds_mu() {
    let mu = 24f64.to_radians().tan();
    let crit = mu.atan().to_degrees();
    let (x_stick, _, _) = incline(crit - 1.0);
    // Sticking: the spring deflection m g sin θ / k_s ≈ 5e-10 m plus a creep from locking
    // rotation by ω ← 0 after each step (ω acts within a step): below 1e-4 d in 0.02 s,
    // while 1° above the friction angle the grain slides ½ a t² ≈ 3e-5 m = 0.03 d.
    assert!(x_stick.abs() < 1e-7, "x = {x_stick}");
    for th in [crit + 1.0, crit + 5.0] {
        let (_, v, t) = incline(th);
        let r = th.to_radians();
        let expect = 9.81 * (r.sin() - mu * r.cos()) * t;
        assert!(
            (v / expect - 1.0).abs() < 0.02,
            "θ = {th}: v = {v}, expected {expect}"
        );
    }
}

/// 2° and 6° above tan θ = μ_r a sphere with the rolling resistance `rr` (whose torque is
/// μ_r R F_n while it rolls) rolls without slip at a = (5/7) g (sin θ − μ_r cos θ):
/// translation m a = m g sin θ − F, rotation (2/5) m R a = F − μ_r N.
fn rolls_without_slip_above_its_angle(rr: &str, mu_r: f64) {
    let crit = f64::atan(mu_r).to_degrees();
    for th in [crit + 2.0, crit + 6.0] {
        let (_, v, t, _) = incline_with(th, rr, 0.02, 0.02);
        let r = th.to_radians();
        let expect = 5.0 / 7.0 * 9.81 * (r.sin() - mu_r * r.cos()) * t;
        assert!(
            (v / expect - 1.0).abs() < 0.02,
            "θ = {th}: v = {v}, expected {expect}"
        );
    }
}

/// The rolling spring–dashpot (Ai et al. 2011, model C; LAMMPS `rolling sds`) holds a sphere
/// on a slope below tan θ = μ_r for good: once its spring has taken the torque F R the sphere
/// stands still (where rolling friction creeps at (5/2) g sin θ Δt, the test below). Above
/// the angle the spring slips at μ_r R F_n, the torque of rolling friction, so the sphere
/// rolls without slip at the same a = (5/7) g (sin θ − μ_r cos θ).
#[test]
fn rolling_spring_dashpot_holds_a_sphere_below_its_angle_and_rolls_it_above() {
    let mu_r = 0.1;
    let rr = format!("{{ model = \"rolling_spring_dashpot\", coefficient = {mu_r} }}");
    let crit = f64::atan(mu_r).to_degrees();
    let th = crit - 1.5;
    let (x1, _, _, dt) = incline_with(th, &rr, 0.02, 0.01);
    let (x2, v2, _, _) = incline_with(th, &rr, 0.02, 0.02);
    let creep = 2.5 * 9.81 * th.to_radians().sin() * dt;
    assert!(
        v2.abs() < 1e-3 * creep,
        "θ = {th}: v = {v2:e} (creep of rolling friction {creep:e})"
    );
    assert!(
        (x2 - x1).abs() < 1e-3 * creep * 0.01,
        "moved {:e} m in 0.01 s",
        x2 - x1
    );
    rolls_without_slip_above_its_angle(&rr, mu_r);
}

/// The rolling-friction alternative (a torque μ_r R F_n against ω at each contact, limited
/// so that it cannot reverse ω within a step). Above tan θ = μ_r a sphere rolls without slip
/// at a = (5/7) g (sin θ − μ_r cos θ) (translation m a = m g sin θ − F, rotation
/// (2/5) m R a = F − μ_r N). Below it the limited torque is what stops ω in one step,
/// −I ω_mid/Δt, evaluated on the mid-step ω_mid; with the closing and the next opening half
/// kicks that leaves a steady ω_mid = Δt F R / I, i.e. a residual creep
///   v = (5/2) g sin θ Δt,
/// proportional to Δt and 2(1 − f)/(1 + f) ≈ 1/19.5 of the angular-velocity factor's at
/// f = 0.95 (the test below): without an angular spring no torque law is static.
#[test]
fn rolling_friction_rolls_a_sphere_above_its_angle_and_nearly_holds_it_below() {
    let mu_r = 0.1;
    let rr = format!("{{ model = \"rolling_friction\", coefficient = {mu_r} }}");
    let crit = f64::atan(mu_r).to_degrees();
    let th = (crit - 1.5).to_radians();
    let mut creep = Vec::new();
    for duration_s in [0.01, 0.02] {
        let (x, v, t, dt) = incline_with(th.to_degrees(), &rr, 0.02, duration_s);
        let expect = 2.5 * 9.81 * th.sin() * dt;
        assert!(
            (v / expect - 1.0).abs() < 0.01,
            "θ = {th}: creep v = {v:e}, expected {expect:e}"
        );
        creep.push((x, t));
    }
    // Steady: twice the time, twice the distance.
    assert!((creep[1].0 / creep[0].0 - creep[1].1 / creep[0].1).abs() < 0.02);
    rolls_without_slip_above_its_angle(&rr, mu_r);
}

/// The §2.2.2 rotational resistance (ω ← f ω after every step) is viscous, not static: a
/// sphere on a slope below its friction angle does not stop but rolls on, without slip, at
/// a terminal speed proportional to the time step. Steady rolling needs the floor's
/// tangential force F = m g sin θ; its torque F r raises ω by Δt F r / I per step, which
/// the factor takes back: ω_end = f (ω_end + Δt F r/I), and the drift uses the mid-step
/// ω_mid = ω_end + ½Δt F r/I, so with I = m r²·2/5
///   v = ω_mid r = (5/2) g sin θ Δt (1 + f) / (2 (1 − f)).
/// This is why a deposit of the paper's grains creeps (the stop rule's creep test).
#[test]
fn angular_velocity_factor_lets_a_sphere_creep_down_a_slope_at_a_speed_set_by_dt() {
    let th = 10f64.to_radians(); // below the 24° friction angle: no slip
    let g = 9.81;
    let f = 0.95;
    let rr = format!("{{ model = \"angular_velocity_factor_per_step\", factor = {f} }}");
    // The speed settles within a few hundred steps (ω relaxes in 1/(1 − f) = 20 steps);
    // 0.02 s is ~10⁴ steps.
    let run = |dt_factor: f64| {
        let (_, v, _, dt) = incline_with(th.to_degrees(), &rr, dt_factor, 0.02);
        (v, dt)
    };
    let mut speeds = Vec::new();
    for dt_factor in [0.1, 0.05] {
        let (v, dt) = run(dt_factor);
        let expect = 2.5 * g * th.sin() * dt * (1.0 + f) / (2.0 * (1.0 - f));
        assert!(
            (v / expect - 1.0).abs() < 0.01,
            "dt = {dt:e}: v = {v:e}, expected {expect:e}"
        );
        speeds.push((v, dt));
    }
    // Half the time step, half the creep.
    let (ratio_v, ratio_dt) = (speeds[0].0 / speeds[1].0, speeds[0].1 / speeds[1].1);
    assert!((ratio_v / ratio_dt - 1.0).abs() < 0.01);
}

/// The decay dω/dt = −γ ω stated as a rate: the same sphere rolls down the same slope at a
/// terminal speed that does not depend on the step. Steady rolling needs F = m g sin θ from
/// the floor, whose torque F r balances the decay, F r = I γ ω, so with I = (2/5) m r²
///   v = ω r = (5/2) g sin θ / γ,
/// to O((γΔt)²): the discrete balance above with f = exp(−γΔt) gives (5/2) g sin θ Δt
/// (1 + f)/(2(1 − f)) = (5/2) (g sin θ/γ)(1 + (γΔt)²/12 + …).
#[test]
fn angular_velocity_decay_rolls_a_sphere_at_a_speed_set_by_its_rate_not_by_dt() {
    let th = 10f64.to_radians();
    let (g, gamma) = (9.81, 3e4);
    let rr = format!("{{ model = \"angular_velocity_decay\", rate_per_s = {gamma} }}");
    let expect = 2.5 * g * th.sin() / gamma;
    let mut speeds = Vec::new();
    for dt_factor in [0.1, 0.05] {
        let (_, v, _, dt) = incline_with(th.to_degrees(), &rr, dt_factor, 0.02);
        assert!(gamma * dt < 0.1, "γΔt = {}", gamma * dt);
        assert!(
            (v / expect - 1.0).abs() < 0.01,
            "dt = {dt:e}: v = {v:e}, expected {expect:e}"
        );
        speeds.push(v);
    }
    // Half the step, the same speed (the per-step factor halves it: the test above).
    assert!((speeds[0] / speeds[1] - 1.0).abs() < 2e-3, "{speeds:?}");
}

/// Rolling friction with a decay on top: above tan θ = μ_r the sphere no longer accelerates
/// (as with rolling friction alone) but reaches a terminal speed. Rolling without slip,
/// m v̇ = m g sin θ − F and I ω̇ = F r − μ_r r N − I γ ω (N = m g cos θ, v = ω r), so at
/// v̇ = 0, with I = (2/5) m r²,
///   v = (5/2) g (sin θ − μ_r cos θ) / γ,
/// the decay's speed (above) with the slope's pull less the rolling friction; the same at
/// Δt and Δt/2. Below the angle the torque holds it as without the decay (creep ∝ Δt).
#[test]
fn rolling_friction_with_a_decay_rolls_at_the_terminal_speed_of_both() {
    let (g, gamma, mu_r) = (9.81, 3e4, 0.1);
    let rr = format!(
        "{{ model = \"rolling_friction\", coefficient = {mu_r}, decay_rate_per_s = {gamma} }}"
    );
    let crit = f64::atan(mu_r).to_degrees();
    let th = (crit + 6.0).to_radians();
    let expect = 2.5 * g * (th.sin() - mu_r * th.cos()) / gamma;
    let mut speeds = Vec::new();
    for dt_factor in [0.1, 0.05] {
        let (_, v, _, dt) = incline_with(th.to_degrees(), &rr, dt_factor, 0.02);
        assert!(
            (v / expect - 1.0).abs() < 0.01,
            "dt = {dt:e}: v = {v:e}, expected {expect:e}"
        );
        speeds.push(v);
    }
    assert!((speeds[0] / speeds[1] - 1.0).abs() < 2e-3, "{speeds:?}");
    // Below the angle: the creep of rolling friction alone, (5/2) g sin θ Δt, not a
    // decay's (5/2) g sin θ / γ, 1/(γΔt) times faster.
    let th = (crit - 1.5).to_radians();
    let (_, v, _, dt) = incline_with(th.to_degrees(), &rr, 0.02, 0.02);
    assert!(gamma * dt < 0.2, "γΔt = {}", gamma * dt);
    let creep = 2.5 * g * th.sin() * dt;
    assert!(v < 1.1 * creep, "v = {v:e}, creep {creep:e}");
}

/// Effects that are off are not built: no rotation column, no layer tags, no energy ledger;
/// when on, layer tags follow floor(z / (h_i / n_h)) and floor(ρ / (r_i / n_v)).
#[test]
fn effects_off_are_not_built_and_layer_tags_follow_the_layers() {
    let d = 1e-3;
    let off = scene(
        d,
        4e-3,
        1.0,
        "[effects]\ntangential_friction = false\nrotational_resistance = { model = \"off\" }\n",
    );
    let s0 = sim(&off, lattice(d, 4e-3, 4, 1.01), d);
    let v = s0.view();
    assert!(v.extra.is_empty() && v.layer_h.is_none() && v.layer_v.is_none());
    assert!(s0.energy_ledger().is_none());
    let on = scene(
        d,
        4e-3,
        1.0,
        "[effects]\nenergy = true\nlayer_tags = { horizontal = 2, vertical = 4 }\n",
    );
    let s1 = sim(&on, lattice(d, 4e-3, 4, 1.01), d);
    assert!(s1.energy_ledger().is_some());
    let v = s1.view();
    assert_eq!(v.extra[0].name, "angular_velocity");
    assert_eq!(v.extra[0].values.len(), 3 * v.position.len());
    let (lh, lv) = (v.layer_h.unwrap(), v.layer_v.unwrap());
    for (k, p) in v.position.iter().enumerate() {
        assert_eq!(lh[k], if p[2] < 2e-3 { 0 } else { 1 });
        let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
        assert_eq!(lv[k], (rho / 1e-3).floor() as i32);
    }
}

/// Cundall's local damping (`effects.local_damping = α`) takes α|F| from a free grain's
/// gravity against its velocity: falling, it accelerates at (1 − α) g; thrown up, it
/// decelerates at (1 + α) g. The force is constant, so velocity Verlet is exact, but for
/// the first half kick: the initial force was evaluated with the grain at rest (sign 0,
/// undamped), which shifts v by δ = ½Δt (−g − a) from then on.
#[test]
fn local_damping_scales_a_free_grains_acceleration_by_one_minus_or_plus_alpha() {
    let (d, alpha, g) = (1e-3, 0.4, 9.81);
    let s = scene(
        d,
        0.05,
        1.0,
        &format!("[effects]\nlocal_damping = {alpha}\n"),
    );
    for (v0, accel) in [(-0.1, -(1.0 - alpha) * g), (1.0, -(1.0 + alpha) * g)] {
        let z0 = 0.04;
        let mut sim = sim(&s, vec![[0.0, 0.0, z0]], d);
        sim.velocities_mut()[0] = [0.0, 0.0, v0];
        for _ in 0..20_000 {
            sim.step().unwrap();
        }
        let (t, dt) = (sim.progress().time_s, sim.progress().dt_s);
        let v = sim.view();
        let (z, vz) = (v.position[0][2], v.velocity[0][2]);
        assert!(vz * v0 > 0.0, "still moving the same way");
        let delta = 0.5 * dt * (-g - accel);
        let v_exp = v0 + accel * t + delta;
        let z_exp = z0 + (v0 + delta) * t + 0.5 * accel * t * t;
        assert!(
            (vz - v_exp).abs() < 1e-10,
            "v0 = {v0}: v = {vz}, expected {v_exp}"
        );
        assert!(
            (z - z_exp).abs() < 1e-10,
            "v0 = {v0}: z = {z}, expected {z_exp}"
        );
        // Without the damping it would be 0.4 g t off.
        assert!((vz - (v0 - g * t)).abs() > 1e-3);
    }
}

/// A grain thrown at the floor without gravity and without dashpots: on the linear spring
/// the damping adds α k δ while the contact closes and takes it away while it opens, so it
/// rebounds with e = √((1 − α)/(1 + α)): 0.75 at α = 0.28.
#[test]
fn local_damping_rebounds_an_impact_with_its_restitution() {
    let d = 0.32e-3;
    for alpha in [0.28f64, 0.7] {
        let s = scene(
            d,
            0.01,
            1.0,
            &format!(
                "[effects]\ndamping = false\nlocal_damping = {alpha}\n[numerics]\ndt_factor = 0.01\n"
            ),
        );
        let mut sim = sim(&s, vec![[0.0, 0.0, 0.5 * d + 1e-6]], d);
        sim.set_gravity([0.0; 3]);
        let v_in = -0.2;
        sim.velocities_mut()[0] = [0.0, 0.0, v_in];
        let mut left = false;
        for _ in 0..200_000 {
            sim.step().unwrap();
            let v = sim.view();
            if v.position[0][2] > 0.5 * d + 2e-6 {
                left = true;
                break;
            }
        }
        assert!(left, "α = {alpha}: the grain never left the floor");
        let e = sim.view().velocity[0][2] / -v_in;
        let expect = ((1.0 - alpha) / (1.0 + alpha)).sqrt();
        assert!(
            (e / expect - 1.0).abs() < 0.01,
            "α = {alpha}: e = {e}, expected {expect}"
        );
    }
}

/// The torque is damped too: a sphere rolling without slip down a slope θ (free rotation)
/// has both its net force and its net torque scaled by 1 − α, so it accelerates at
/// (5/7)(1 − α) g sin θ. Damping the force alone would give (1 − α) g sin θ/(1 + (2/5)(1 − α)),
/// 17 % more at α = 0.5.
#[test]
fn local_damping_of_force_and_torque_slows_a_rolling_sphere_by_one_minus_alpha() {
    let (th, alpha) = (10f64, 0.5);
    // `incline_with` writes its argument after `rotational_resistance = ` in `[effects]`:
    // free rotation, then the damping on a line of its own in the same table.
    let rr = format!("{{ model = \"off\" }}\nlocal_damping = {alpha}");
    let (_, v1, t1, _) = incline_with(th, &rr, 0.02, 0.01);
    let (_, v2, t2, _) = incline_with(th, &rr, 0.02, 0.02);
    let a = (v2 - v1) / (t2 - t1);
    let expect = 5.0 / 7.0 * (1.0 - alpha) * 9.81 * th.to_radians().sin();
    assert!(
        (a / expect - 1.0).abs() < 0.01,
        "a = {a}, expected {expect}"
    );
}
