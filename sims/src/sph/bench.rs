//! `talus bench sph`: the paper scene (§2.1.2, §2.3) built in memory and stepped; only the
//! steps are timed.

use super::{SphScene, SphSimulation};
use crate::sim::{BenchOptions, BenchResult, SetupError, SetupOptions};

/// Time `opts.steps` steps of the paper scene at `opts.aspect_ratio` on `opts.threads` threads.
pub fn bench(opts: &BenchOptions) -> Result<BenchResult, SetupError> {
    bench_scene(&SphScene::paper(opts.aspect_ratio), opts)
}

/// Time `opts.steps` steps of `scene` (e.g. with some effects off) on `opts.threads` threads.
pub fn bench_scene(scene: &SphScene, opts: &BenchOptions) -> Result<BenchResult, SetupError> {
    crate::sim::bench_steps(
        "sph",
        opts,
        0,
        || SphSimulation::new(scene, &SetupOptions::default()),
        |sim| sim.soil_particles(),
    )
}
