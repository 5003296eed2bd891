//! SPH verification tests: each against an analytic or independent expectation.
//! Scenes are small (a few hundred to a few thousand particles, a few hundred steps).

use talus_sims::scene::{FieldError, SceneSpec, WallMotion};
use talus_sims::sim::{SetupOptions, Simulation};
use talus_sims::sph::kernel::CubicSpline;
use talus_sims::sph::scene::WallStress;
use talus_sims::sph::{InitialStress, SphScene, SphSimulation};

/// A small scene: the paper's physics at `dx`, wall `release` unless stated.
fn small(a: f64, r_i: f64, dx: f64) -> SphScene {
    let mut s = SphScene::paper(a);
    s.geometry.r_i_m = r_i;
    s.numerics.dx_m = dx;
    s
}

/// Kernel on a cubic lattice (spacing Δx, h = 1.2 Δx): Σ_j V_j W_ij = 1 (normalisation),
/// Σ_j V_j ∇W_ij = 0 and Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij = I, i.e. the SPH gradient of a
/// linear field is reproduced, Σ V_j (f_j − f_i) ∂_β W_ij = ∂_β f (gradient consistency;
/// the lattice error at h = 1.2 Δx is 1.8 %, hence 2.5 % tolerances).
#[test]
#[allow(clippy::needless_range_loop)]
fn kernel_normalisation_and_gradient_consistency_on_a_lattice() {
    let dx = 0.005;
    let k = CubicSpline::new(1.2 * dx);
    let v = dx * dx * dx;
    let (mut sum_w, mut sum_g) = (0.0, [0.0; 3]);
    let mut m = [[0.0; 3]; 3];
    for ix in -4i32..=4 {
        for iy in -4i32..=4 {
            for iz in -4i32..=4 {
                let d = [ix as f64 * dx, iy as f64 * dx, iz as f64 * dx]; // x_j − x_i
                let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                sum_w += v * k.w(r);
                // ∇_i W_ij = (x_i − x_j) W'/r = −d · grad_over_r.
                let g: [f64; 3] = std::array::from_fn(|b| -d[b] * k.grad_over_r(r));
                for b in 0..3 {
                    sum_g[b] += v * g[b];
                    for a in 0..3 {
                        m[a][b] += v * d[a] * g[b];
                    }
                }
            }
        }
    }
    assert!((sum_w - 1.0).abs() < 0.01, "Σ V W = {sum_w}");
    assert!(sum_g.iter().all(|g| g.abs() < 1e-9), "{sum_g:?}");
    for a in 0..3 {
        for b in 0..3 {
            let expect = if a == b { 1.0 } else { 0.0 };
            assert!(
                (m[a][b] - expect).abs() < 0.025,
                "M[{a}][{b}] = {}",
                m[a][b]
            );
        }
    }
}

/// The paper's particle counts (§2.1.2), as `talus check` reports them.
#[test]
fn estimate_reports_the_paper_counts_and_time_step() {
    let e = SphScene::paper(0.55).estimate();
    assert_eq!(e.particles, 1884);
    assert_eq!(SphScene::paper(5.5).estimate().particles, 17_270);
    // Eqs. 16–18 at rest: 0.2 h / c with h = 6 mm, c = √(4G/3ρ + K/ρ) = 72.42 m/s.
    assert!((e.dt_seconds - 0.2 * 0.006 / 72.42).abs() < 1e-8);
    // Eq. 19: u_r = I r_i √(g h_i) / d_p with d_p = Δx (5.16e-3 m/s at a = 0.55, I = 1e-3).
    assert!((e.wall_speed_m_per_s - 5.16e-3).abs() < 0.01e-3);
    assert!((e.midi_number - 1e-3).abs() < 1e-12);
    // Steps to travel r_f − r_i of Eq. 21b at dt = 1.657e-5 s: 3.1e5 at a = 0.55, I = 1e-3.
    assert!((e.estimated_steps as f64 / 3.1e5 - 1.0).abs() < 0.05);
}

/// Bad input: a typed error naming the field and the range, never a panic.
#[test]
fn validation_names_field_and_range() {
    let mut s = SphScene::paper(2.0);
    s.material.poisson_ratio = 0.5;
    let e: FieldError = s.validate().unwrap_err();
    assert_eq!(e.field, "material.poisson_ratio");
    assert!(e.expected.contains("(0, 0.5)"));
    let mut s = SphScene::paper(2.0);
    s.material.dilatancy_deg = 40.0;
    assert_eq!(s.validate().unwrap_err().field, "material.dilatancy_deg");
    let mut s = SphScene::paper(2.0);
    s.numerics.time_step_factor = 1.5;
    assert_eq!(s.validate().unwrap_err().field, "numerics.time_step_factor");
    let mut s = SphScene::paper(2.0);
    s.numerics.dx_m = 0.03;
    assert_eq!(s.validate().unwrap_err().field, "numerics.dx_m");
    let mut s = SphScene::paper(2.0);
    s.material.bulk_modulus_pa = -1.0;
    assert_eq!(s.validate().unwrap_err().field, "material.bulk_modulus_pa");
    assert!(SphSimulation::new(&s, &SetupOptions::default()).is_err());
    // Unknown keys are rejected by the spec.
    let bad = "[scene]\nmethod = \"sph\"\n[geometry]\naspect_ratio = 1.0\nr_i_m = 0.05\n[material]\nfriction = 30.0\n";
    assert!(toml::from_str::<SphScene>(bad).is_err());
}

/// With gravity, floor and walls off, Σ m v is conserved to round-off (the pair forces of
/// Eq. 4 are antisymmetric), starting from a non-uniform velocity field.
#[test]
fn momentum_is_conserved_without_gravity_and_walls() {
    let mut s = small(1.0, 0.03, 0.006);
    s.wall.motion = WallMotion::Release;
    s.numerics.initial_stress = InitialStress::Zero;
    let mut sim = SphSimulation::new(&s, &SetupOptions::default())
        .unwrap()
        .without_gravity_and_floor();
    sim.set_velocities(|i, x| {
        let w = (i % 7) as f64 - 3.0;
        [0.02 * w, -0.01 * x[2] / 0.03, 0.015 * (x[0] * 40.0).sin()]
    });
    let p0 = sim.momentum();
    let scale: f64 = sim
        .view()
        .velocity
        .iter()
        .zip(sim.view().mass)
        .map(|(v, m)| m * (v[0].abs() + v[1].abs() + v[2].abs()))
        .sum();
    for _ in 0..100 {
        sim.step().unwrap();
    }
    let p1 = sim.momentum();
    for k in 0..3 {
        assert!((p1[k] - p0[k]).abs() < 1e-12 * scale, "{p0:?} -> {p1:?}");
    }
}

/// Eqs. 16–18: at rest dt = 0.2 h / c; with a velocity field dt follows Eq. 17 with φ_ij
/// recomputed here by brute force over all pairs.
#[test]
fn time_step_follows_eqs_16_to_18() {
    let mut s = small(1.0, 0.03, 0.006);
    s.wall.motion = WallMotion::Release;
    s.numerics.initial_stress = InitialStress::Zero;
    let mut sim = SphSimulation::new(&s, &SetupOptions::default())
        .unwrap()
        .without_gravity_and_floor();
    let h = 1.2 * 0.006;
    let c = s.material.sound_speed();
    sim.step().unwrap();
    assert!((sim.progress().dt_s - 0.2 * h / c).abs() < 1e-12 * h / c);
    // A strong converging flow: v = −β x.
    let beta = 2000.0;
    sim.set_velocities(|_, x| [-beta * x[0], -beta * x[1], -beta * (x[2] - 0.015)]);
    let (x, v) = (sim.view().position.to_vec(), sim.view().velocity.to_vec());
    let mut phi_max: f64 = 0.0;
    for i in 0..x.len() {
        for j in 0..x.len() {
            let d: [f64; 3] = std::array::from_fn(|k| x[i][k] - x[j][k]);
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if i != j && r2 < 4.0 * h * h {
                let vx: f64 = (0..3).map(|k| (v[i][k] - v[j][k]) * d[k]).sum();
                phi_max = phi_max.max((h * vx / (r2 + 0.01 * h * h)).abs());
            }
        }
    }
    let f_max = sim
        .last_rates()
        .iter()
        .map(|r| (r.acc[0].powi(2) + r.acc[1].powi(2) + r.acc[2].powi(2)).sqrt())
        .fold(0.0, f64::max);
    let expect = 0.2 * (h / f_max).sqrt().min(h / (c + phi_max));
    sim.step().unwrap();
    let dt = sim.progress().dt_s;
    assert!(
        phi_max > 0.1 * c,
        "the test flow must matter: φ = {phi_max}"
    );
    assert!(
        (dt - expect).abs() < 1e-9 * expect,
        "dt = {dt}, Eq. 18 = {expect}"
    );
}

/// An elastic column at rest (wall fixed, settled from σ = 0 under gravity) carries
/// σ_zz = −ρ g (h − z) and σ_xx/σ_zz = ν/(1 − ν) (1-D compression) away from the boundaries.
/// Checked on particles with r < 0.4 r_i and 0.25 h < z < 0.75 h: the mean σ_zz within 10 %
/// of the mean of −ρ g (h − z) and the mean σ_xx/σ_zz within 20 % of ν/(1 − ν). Known: single
/// layers deviate by up to ±20 % (an even/odd layer oscillation of σ_zz that the damped
/// settle does not remove), so the test does not bound the local error.
#[test]
fn elastic_column_at_rest_is_geostatic() {
    let dx = 0.01;
    let mut s = small(0.5, 0.1, dx);
    s.effects.plasticity = false;
    s.effects.plastic_strain = false;
    s.material.bulk_modulus_pa = 2.0e5;
    s.numerics.initial_stress = InitialStress::Zero;
    // The wall particles carry the at-rest (oedometric) lateral stress K0 = ν/(1 − ν).
    s.numerics.k0 = Some(s.material.poisson_ratio / (1.0 - s.material.poisson_ratio));
    s.numerics.settle_time_s = 0.12;
    s.numerics.settle_damping_per_s = 60.0;
    s.numerics.viscosity_alpha = 0.5;
    let sim = SphSimulation::new(&s, &SetupOptions::default()).unwrap();
    let nu = s.material.poisson_ratio;
    let (rho, g, h) = (s.material.density_kg_per_m3, 9.81, 5.0 * dx);
    let view = sim.view();
    let (mut checked, mut szz, mut szz_expect, mut ratio_sum) = (0, 0.0, 0.0, 0.0);
    for (i, x) in view.position.iter().enumerate() {
        let r = x[0].hypot(x[1]);
        if r < 0.04 && x[2] > 0.25 * h && x[2] < 0.75 * h {
            let sig = sim.stresses()[i];
            szz += sig[2];
            szz_expect += -rho * g * (h - x[2]);
            ratio_sum += 0.5 * (sig[0] + sig[1]) / sig[2];
            checked += 1;
        }
    }
    let ratio = ratio_sum / checked as f64;
    assert!(checked > 10);
    assert!(
        (szz / szz_expect - 1.0).abs() < 0.1,
        "mean σ_zz {szz} vs {szz_expect}"
    );
    assert!(
        (ratio / (nu / (1.0 - nu)) - 1.0).abs() < 0.2,
        "σ_xx/σ_zz = {ratio}"
    );
}

/// Σσ_rr/Σσ_zz and Σσ_zz/Σ(−ρ g (h − z)) over the particles at mid-height
/// (0.25 h < z < 0.75 h) whose radius passes `near`, and how many there are.
fn mid_height_state(
    x: &[[f64; 3]],
    sigma: &[[f64; 6]],
    h: f64,
    rho: f64,
    near: impl Fn(f64) -> bool,
) -> (f64, f64, usize) {
    let (mut s_rr, mut s_zz, mut geo, mut n) = (0.0, 0.0, 0.0, 0);
    for (x, s) in x.iter().zip(sigma) {
        let r = x[0].hypot(x[1]);
        if near(r) && x[2] > 0.25 * h && x[2] < 0.75 * h {
            let (c, sn) = (x[0] / r, x[1] / r);
            s_rr += c * c * s[0] + sn * sn * s[1] + 2.0 * c * sn * s[3];
            s_zz += s[2];
            geo += -rho * 9.81 * (h - x[2]);
            n += 1;
        }
    }
    (s_rr / s_zz, s_zz / geo, n)
}

/// `numerics.wall_stress` against the earth pressures of a column beside a wall. A column
/// settled under gravity against the fixed wall, then the wall moved away by 5e-4 r_i, well
/// past the lateral strain the soil needs to reach the active state (about
/// (K0 − K_a) σ_v / E' ≈ 1e-4 r_i here):
/// - the soil within one spacing of the wall goes from near the at-rest K0 = ν/(1 − ν) to
///   Rankine's active K_a = (1 − sin φ)/(1 + sin φ) (σ_rr/σ_zz within 15 %), with either wall;
/// - the geostatic wall's particles keep K0 exactly;
/// - the evolving wall's particles carry the radial stress of the soil beside them at rest
///   (within 20 %) and unload with it when the wall moves (by more than 20 %).
///
/// Measured (Δx = 1 cm, 5 layers; stresses over Σ ρ g (h − z)): with the evolving wall, the
/// soil beside it has K = 0.49 at rest and 0.32 after the move, σ_rr 0.43 → 0.21; the wall
/// particles σ_rr 0.40 → 0.18, K 0.51 → 0.48. With the geostatic wall the soil beside it has
/// K = 0.54 at rest and 0.29 after the move, while the wall particles keep K0 = 0.43.
#[test]
fn wall_stress_models_against_at_rest_and_active_earth_pressure() {
    let dx = 0.01;
    let mut s = small(0.5, 0.1, dx);
    s.material.bulk_modulus_pa = 2.0e5;
    s.numerics.initial_stress = InitialStress::Zero;
    let nu = s.material.poisson_ratio;
    let k0 = nu / (1.0 - nu);
    s.numerics.k0 = Some(k0);
    s.numerics.settle_time_s = 0.12;
    s.numerics.settle_damping_per_s = 60.0;
    s.wall.motion = WallMotion::Radial;
    let u_r = 1e-3;
    s.wall.u_r_m_per_s = Some(u_r);
    let phi = s.material.friction_deg.to_radians();
    let k_a = (1.0 - phi.sin()) / (1.0 + phi.sin());
    let (rho, h, r_i) = (s.material.density_kg_per_m3, 5.0 * dx, 0.1);
    for wall in [WallStress::Evolving, WallStress::Geostatic] {
        s.numerics.wall_stress = wall;
        let mut sim = SphSimulation::new(&s, &SetupOptions::default()).unwrap();
        let state = |sim: &SphSimulation, r_w: f64| {
            let (xw, sw) = sim.active_wall();
            let on_wall = mid_height_state(xw, sw, h, rho, |r| r < r_w + 0.5 * dx);
            let xs = &sim.view().position[..sim.soil_particles()];
            let beside = mid_height_state(xs, sim.stresses(), h, rho, |r| r > r_w - dx);
            (on_wall, beside)
        };
        let (wall_rest, soil_rest) = state(&sim, r_i);
        while sim.progress().time_s < 5e-4 * r_i / u_r {
            sim.step().unwrap();
        }
        let (wall_moved, soil_moved) = state(&sim, r_i + u_r * sim.progress().time_s);
        let what = format!(
            "{wall:?}: wall {wall_rest:?} -> {wall_moved:?}, soil beside {soil_rest:?} -> {soil_moved:?} (K0 {k0:.3}, K_a {k_a:.3})"
        );
        eprintln!("{what}");
        assert!(wall_rest.2 > 10 && soil_rest.2 > 50, "{what}");
        assert!((soil_rest.0 / k0 - 1.0).abs() < 0.4, "{what}");
        assert!((soil_moved.0 / k_a - 1.0).abs() < 0.15, "{what}");
        match wall {
            WallStress::Geostatic => {
                assert!(
                    (wall_rest.0 - k0).abs() < 1e-9 && (wall_moved.0 - k0).abs() < 1e-9,
                    "{what}"
                );
                assert!((wall_moved.1 - 1.0).abs() < 1e-9, "{what}");
            }
            WallStress::Evolving => {
                // σ_rr / Σ(−ρ g (h − z)): what pushes the soil radially.
                let push = |st: (f64, f64, usize)| st.0 * st.1;
                let (at_rest, moved) = (push(wall_rest), push(wall_moved));
                assert!((at_rest / push(soil_rest) - 1.0).abs() < 0.2, "{what}");
                assert!(moved > 0.0 && moved < 0.8 * at_rest, "{what}");
            }
        }
    }
}
