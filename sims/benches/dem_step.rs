//! Cost of one DEM step with every effect on versus off (effects that are off are not
//! built, scheduled or allocated), and with the paper's effects at three sizes (columns of
//! radius 7.4, 14.8 and 29.6 grain diameters, 10 layers: about 1.7k, 6.9k and 27k grains)
//! so the growth of the cost with the grain count is visible:
//! `cargo bench -p talus-sims --bench dem_step`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use talus_sims::dem::packing::Packing;
use talus_sims::dem::{DemScene, DemSimulation};
use talus_sims::sim::Simulation;

fn column(effects: &str) -> DemSimulation {
    column_of_radius(effects, 7.4e-3)
}

/// A cubic lattice of 1 mm grains, 10 layers, within `radius` of the axis, settled 2000 steps.
fn column_of_radius(effects: &str, radius: f64) -> DemSimulation {
    let d = 1e-3;
    let r_i = radius + 0.6 * d;
    let aspect = 10.0 * d / r_i;
    let s: DemScene = toml::from_str(&format!(
        "[scene]\nmethod = \"dem\"\n[geometry]\naspect_ratio = {aspect}\nr_i_m = {r_i}\n\
         [material]\ndiameter_m = {d}\n[effects]\n{effects}"
    ))
    .unwrap();
    let a = 1.0 * d;
    let m = (radius / a).ceil() as i32;
    let mut pos = Vec::new();
    for k in 0..10 {
        for iy in -m..=m {
            for ix in -m..=m {
                let (x, y) = (ix as f64 * a, iy as f64 * a);
                if (x * x + y * y).sqrt() < radius {
                    pos.push([x, y, 0.5 * d + k as f64 * a]);
                }
            }
        }
    }
    let n = pos.len();
    let mut sim = DemSimulation::from_packing(
        &s,
        Packing {
            pos,
            radius: vec![0.5 * d; n],
            from_cache: false,
            settle_time_s: 0.0,
        },
    )
    .unwrap();
    for _ in 0..2000 {
        sim.step().unwrap();
    }
    sim
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("dem_step");
    for (name, fx) in [
        ("all_effects_on", "energy = true\nlayer_tags = { horizontal = 5, vertical = 5 }\n"),
        (
            "all_effects_off",
            "tangential_friction = false\ndamping = false\nrotational_resistance = { model = \"off\" }\n",
        ),
    ] {
        let mut sim = column(fx);
        g.bench_function(name, |b| b.iter(|| sim.step().unwrap()));
    }
    g.finish();
}

fn size_growth(c: &mut Criterion) {
    let mut g = c.benchmark_group("dem_step_size");
    g.sample_size(20);
    for radius in [7.4e-3, 14.8e-3, 29.6e-3] {
        let mut sim = column_of_radius("", radius);
        let n = sim.view().position.len() as u64;
        // Throughput in grains, so criterion prints particle-steps per second.
        g.throughput(Throughput::Elements(n));
        g.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter(|| sim.step().unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench, size_growth);
criterion_main!(benches);
