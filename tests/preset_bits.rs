//! The presets' numerics locked bit for bit: every preset scene, stepped a little from a
//! fixed start, must give the bits it gave when the snapshot was taken. A refactoring that
//! keeps the physics keeps this snapshot; a change that is meant to move a result updates it
//! (`cargo insta review`) and says so in its commit.
//!
//! What the snapshot holds is not checked for correctness here: that is the work of the
//! verification and acceptance tests of each effect. This test only tells whether any bit of
//! the presets' state moved.
//!
//! - SPH: the preset's own lattice (as `talus run` builds it), stepped 20 times.
//! - DEM: a jittered block of the preset's grains (the pour is locked by its own resume
//!   test), with random velocities and spins so that every force term of the preset acts,
//!   stepped 300 times.

use talus_sims::dem::packing::Packing;
use talus_sims::dem::{DemScene, DemSimulation};
use talus_sims::presets;
use talus_sims::scene::{Method, SceneSource, SceneSpec};
use talus_sims::sim::{ParticleView, SetupOptions, Simulation};
use talus_sims::sph::{SphScene, SphSimulation};

/// FNV-1a over the bits of every position, velocity and extra field (stress, density,
/// angular velocity, ...) of the view.
fn fingerprint(v: &ParticleView<'_>) -> u64 {
    let words = v
        .position
        .iter()
        .chain(v.velocity)
        .flatten()
        .chain(v.extra.iter().flat_map(|f| f.values.iter()))
        .map(|x| x.to_bits());
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for w in words {
        for b in w.to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// A deterministic number in [−1, 1).
fn lcg(s: &mut u64) -> f64 {
    *s = s
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Four layers of grains of diameter `d` on a square grid of spacing 0.99 d within 6 d of
/// the axis, each moved by up to 1 % of d, so that they overlap their neighbours a little.
fn block(d: f64, s: &mut u64) -> Vec<[f64; 3]> {
    let a = 0.99 * d;
    let mut p = Vec::new();
    for k in 0..4 {
        for iy in -6i32..=6 {
            for ix in -6i32..=6 {
                let (x, y) = (ix as f64 * a, iy as f64 * a);
                if x * x + y * y <= (6.0 * d) * (6.0 * d) {
                    let z = 0.5 * d + k as f64 * a;
                    p.push([
                        x + 0.01 * d * lcg(s),
                        y + 0.01 * d * lcg(s),
                        z + 0.01 * d * lcg(s),
                    ]);
                }
            }
        }
    }
    p
}

fn dem_bits(scene: &DemScene) -> u64 {
    let d = scene.material.diameter_m;
    let mut s = 7u64;
    let pos = block(d, &mut s);
    let n = pos.len();
    let packing = Packing {
        pos,
        radius: vec![0.5 * d; n],
        from_cache: false,
        settle_time_s: 0.0,
    };
    let mut sim = DemSimulation::from_packing(scene, packing).expect("setup");
    for v in sim.velocities_mut() {
        *v = [0.05 * lcg(&mut s), 0.05 * lcg(&mut s), 0.05 * lcg(&mut s)];
    }
    for _ in 0..300 {
        sim.step().expect("step");
    }
    fingerprint(&sim.view())
}

fn sph_bits(scene: &SphScene) -> u64 {
    let mut sim = SphSimulation::new(scene, &SetupOptions::default()).expect("setup");
    for _ in 0..20 {
        sim.step().expect("step");
    }
    fingerprint(&sim.view())
}

#[test]
fn every_preset_keeps_its_bits() {
    let mut table = String::new();
    for (name, text) in presets::all() {
        let path = std::path::Path::new(name);
        let src = SceneSource::from_text(path, text.to_string(), &[]).expect("preset parses");
        let bits = match src.method().expect("method") {
            Method::Sph => sph_bits(&src.scene::<SphScene>().expect("SPH preset")),
            Method::Dem => {
                let scene: DemScene = src.scene().expect("DEM preset");
                scene.validate().expect("valid preset");
                dem_bits(&scene)
            }
        };
        table.push_str(&format!("{name:<22} {bits:016x}\n"));
    }
    insta::assert_snapshot!(table);
}
