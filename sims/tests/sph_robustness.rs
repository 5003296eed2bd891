//! SPH hard cases, failure reporting, determinism and effect switches.
//! Small resolutions and a few hundred steps each.

use talus_sims::scene::WallMotion;
use talus_sims::sim::{SetupOptions, Simulation};
use talus_sims::sph::{SphScene, SphSimulation};

/// A coarse column (r_i = 4.98 cm, Δx = r_i/4): 50 particles per layer.
fn coarse(a: f64) -> SphScene {
    let mut s = SphScene::paper(a);
    s.numerics.dx_m = 0.0498 / 4.0;
    s
}

/// Run `steps` steps; assert no NaN/inf, KE bounded by the initial potential energy, every
/// particle above the floor (z > −h) and inside the wall (or the domain, for release).
fn assert_stable(s: &SphScene, steps: u64) {
    let mut sim = SphSimulation::new(s, &SetupOptions::default()).unwrap();
    let e0 = sim.energies().potential_j;
    for _ in 0..steps {
        sim.step()
            .unwrap_or_else(|e| panic!("{}: {e}", s.scene.name.as_deref().unwrap_or("")));
        let e = sim.energies();
        assert!(
            e.kinetic_j.is_finite() && e.kinetic_j < e0,
            "KE {} vs EP0 {e0}",
            e.kinetic_j
        );
    }
    let r_w = sim.progress().wall_radius_m;
    let h = s.numerics.h();
    for x in sim.view().position {
        assert!(x.iter().all(|c| c.is_finite()));
        assert!(x[2] > -h, "below the floor: {x:?}");
        if s.wall.motion == WallMotion::Radial {
            assert!(
                x[0].hypot(x[1]) < r_w + s.numerics.dx_m,
                "through the wall: {x:?}"
            );
        }
    }
    for sig in sim.stresses() {
        assert!(sig.iter().all(|c| c.is_finite()));
    }
}

#[test]
fn tall_column_a_5_5_is_stable() {
    assert_stable(&coarse(5.5), 200);
}

#[test]
fn low_and_high_friction_are_stable() {
    for phi in [20.0, 45.0] {
        let mut s = coarse(2.0);
        s.material.friction_deg = phi;
        assert_stable(&s, 200);
    }
}

#[test]
fn cohesion_1_kpa_is_stable() {
    let mut s = coarse(2.0);
    s.material.cohesion_pa = 1000.0;
    assert_stable(&s, 200);
}

#[test]
fn fast_wall_midi_0_1_is_stable() {
    let mut s = coarse(2.0);
    s.wall.midi_number = Some(0.1);
    assert_stable(&s, 300);
}

/// The time step exactly at the Eq. 18 bound (factor 1.0, Courant 0.2), and the wall
/// released at t = 0 (the dynamic collapse).
#[test]
fn time_step_at_the_bound_and_release_are_stable() {
    let mut s = coarse(2.0);
    s.numerics.time_step_factor = 1.0;
    s.numerics.courant = 0.2;
    assert_stable(&s, 200);
    s.wall.motion = WallMotion::Release;
    assert_stable(&s, 200);
}

/// An instability stops the run with an error that names the step, the particle and the
/// quantity: here one particle is given a supersonic velocity.
#[test]
fn an_instability_is_reported_with_step_particle_and_quantity() {
    let mut sim = SphSimulation::new(&coarse(1.0), &SetupOptions::default()).unwrap();
    sim.step().unwrap();
    sim.set_velocities(|i, _| if i == 17 { [500.0, 0.0, 0.0] } else { [0.0; 3] });
    let e = sim.step().unwrap_err();
    assert_eq!((e.step, e.particle, e.quantity), (2, 17, "speed"));
    assert!(e.to_string().contains("step 2: particle 17: speed"));
}

/// Positions, velocities, stresses and (when on) plastic strains after `steps` steps, as bits.
fn state_bits(s: &SphScene, steps: u64) -> Vec<u64> {
    let mut sim = SphSimulation::new(s, &SetupOptions::default()).unwrap();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let v = sim.view();
    let mut bits: Vec<u64> = Vec::new();
    bits.extend(v.position.iter().flatten().map(|x| x.to_bits()));
    bits.extend(v.velocity.iter().flatten().map(|x| x.to_bits()));
    bits.extend(sim.stresses().iter().flatten().map(|x| x.to_bits()));
    bits.extend(
        v.plastic_strain
            .iter()
            .flat_map(|e| e.iter())
            .map(|x| x.to_bits()),
    );
    bits
}

/// Same scene, 1 and 2 threads: bitwise-identical positions, velocities, stresses and
/// plastic strains.
#[test]
fn one_and_two_threads_give_identical_bits() {
    let s = coarse(1.0);
    let run = |n: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap();
        pool.install(|| state_bits(&s, 120))
    };
    assert_eq!(run(1), run(2));
}

/// For cohesionless soil below φ = 36.87° Bui's corrections leave no tensile principal
/// stress (derived in `drucker_prager`), and the apex is returned exactly, so the artificial
/// stress never acts: a released column (free surface at the apex) gives the same bits with
/// it on and off. At φ = 45° it acts, and the bits differ (the comparison can fail).
#[test]
fn artificial_stress_is_inert_for_cohesionless_soil_below_36_87_deg() {
    let mut s = coarse(1.0);
    s.wall.motion = WallMotion::Release;
    for (phi, inert) in [(30.0, true), (45.0, false)] {
        s.material.friction_deg = phi;
        s.effects.artificial_stress = true;
        let on = state_bits(&s, 150);
        s.effects.artificial_stress = false;
        let off = state_bits(&s, 150);
        assert_eq!(on == off, inert, "phi = {phi}");
    }
}

/// An effect that is off has no particle columns: plastic strain and layer tags are absent
/// from the view; with them on they are present and the tags count the layers.
#[test]
fn effects_that_are_off_have_no_columns() {
    let mut s = coarse(1.0);
    let sim = SphSimulation::new(&s, &SetupOptions::default()).unwrap();
    let v = sim.view();
    let lh = v.layer_h.unwrap();
    assert_eq!(*lh.iter().max().unwrap(), s.layers.horizontal as i32 - 1);
    assert_eq!(
        *v.layer_v.unwrap().iter().max().unwrap(),
        s.layers.vertical as i32 - 1
    );
    assert!(v.plastic_strain.is_some());
    assert!(v
        .extra
        .iter()
        .any(|f| f.name == "stress" && f.components == 6));
    s.effects.plastic_strain = false;
    s.effects.layer_tags = false;
    s.effects.plasticity = false;
    s.effects.artificial_stress = false;
    let sim = SphSimulation::new(&s, &SetupOptions::default()).unwrap();
    let v = sim.view();
    assert!(v.plastic_strain.is_none() && v.layer_h.is_none() && v.layer_v.is_none());
}

/// The expanding wall's particles that cannot reach soil are not in the neighbour search.
#[test]
fn only_wall_particles_near_soil_are_active() {
    let sim = SphSimulation::new(&coarse(2.0), &SetupOptions::default()).unwrap();
    let (active, all) = sim.wall_particles();
    assert!(active > 0 && active < all, "{active} of {all}");
}

/// The floor holds cohesionless soil at zero stress: a released coarse column (c = 0, so the
/// spreading toe reaches the apex σ = 0, where its ghost no longer pushes it up) keeps every
/// particle centre at least 0.4 Δx above the floor, and the spreading toe slows down instead of
/// being squeezed out along the floor (frictionless beads there ran at several times the
/// collapse speed and the deposit never came to rest).
#[test]
fn the_floor_holds_soil_at_the_apex_and_the_toe_slows_down() {
    let mut s = coarse(0.55);
    s.wall.motion = WallMotion::Release;
    s.material.bulk_modulus_pa = 1.0e5;
    let mut sim = SphSimulation::new(&s, &SetupOptions::default()).unwrap();
    let dx = s.numerics.dx_m;
    let e0 = sim.energies().potential_j;
    let mut ke_peak: f64 = 0.0;
    while sim.progress().time_s < 0.6 {
        sim.step().unwrap();
        ke_peak = ke_peak.max(sim.energies().kinetic_j);
    }
    for x in sim.view().position {
        assert!(x[2] >= 0.4 * dx - 1e-12, "centre below 0.4 dx: {x:?}");
    }
    let ke = sim.energies().kinetic_j;
    assert!(
        ke < 0.1 * ke_peak && ke < 1e-3 * e0,
        "kinetic energy at 0.6 s {ke:.3e} J, peak {ke_peak:.3e} J, E_Pi {e0:.3e} J"
    );
}
