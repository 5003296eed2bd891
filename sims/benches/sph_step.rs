//! Step cost of the paper scene at a = 0.55 (1884 soil particles) with every effect on and
//! with only the required ones (plasticity; no Jaumann, artificial viscosity or stress,
//! plastic strain, layer tags), and with every effect on at three sizes (the paper's lattice
//! at a = 0.55, 2 and 5.5: 1884, 6280 and 17,270 particles) so the growth of the cost with
//! the particle count is visible. `cargo bench -p talus-sims --bench sph_step`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use talus_sims::sim::{SetupOptions, Simulation};
use talus_sims::sph::{SphScene, SphSimulation};

fn step_cost(c: &mut Criterion) {
    let all = SphScene::paper(0.55);
    let mut minimal = all.clone();
    minimal.effects.jaumann = false;
    minimal.effects.artificial_viscosity = false;
    minimal.effects.artificial_stress = false;
    minimal.effects.plastic_strain = false;
    minimal.effects.layer_tags = false;
    let mut g = c.benchmark_group("sph_step_a0.55");
    g.sample_size(10);
    for (name, scene) in [("all_effects", &all), ("required_only", &minimal)] {
        let mut sim = SphSimulation::new(scene, &SetupOptions::default()).unwrap();
        g.bench_function(name, |b| b.iter(|| sim.step().unwrap()));
    }
    g.finish();
}

fn size_growth(c: &mut Criterion) {
    let mut g = c.benchmark_group("sph_step_size");
    g.sample_size(10);
    for a in [0.55, 2.0, 5.5] {
        let mut sim = SphSimulation::new(&SphScene::paper(a), &SetupOptions::default()).unwrap();
        let n = sim.soil_particles() as u64;
        // Throughput in particles, so criterion prints particle-steps per second.
        g.throughput(Throughput::Elements(n));
        g.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter(|| sim.step().unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, step_cost, size_growth);
criterion_main!(benches);
