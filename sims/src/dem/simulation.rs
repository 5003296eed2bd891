//! `DemSimulation`: a settled column plus the collapse wall, driven by the runner through
//! [`Simulation`].

#[cfg(any(test, feature = "test-support"))]
use super::chunks::Chunks;
use super::grains::Grains;
use super::packing::{self, Packing, Porosity};
use super::scene::DemScene;
use super::setup;
use super::solver::{EnergyLedger, Solver};
use crate::scene::common::{SceneSpec, GRAVITY};
use crate::sim::{
    Energies, Field, ParticleView, PhysicsError, Progress, SetupError, SetupOptions, Simulation,
};

#[path = "checkpoint.rs"]
mod checkpoint;

/// What the setup produced (for `summary.json` and logs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PackingReport {
    pub grains: usize,
    pub porosity: Porosity,
    pub from_cache: bool,
    pub settle_time_s: f64,
}

/// One line for the run log: how the pour came out against the scene's target porosity.
impl std::fmt::Display for PackingReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "packing: {} grains, porosity {:.3} bulk (walls, floor and top layers included), \
             {:.3} interior (one grain in from them), {}",
            self.grains,
            self.porosity.bulk,
            self.porosity.interior,
            if self.from_cache {
                "from the cache".to_string()
            } else if self.settle_time_s == 0.0 {
                // Only a column read from `packing.source` has no pour of its own.
                "read from packing.source".to_string()
            } else {
                format!("poured in {:.3} s simulated", self.settle_time_s)
            }
        )
    }
}

#[derive(Debug)]
pub struct DemSimulation {
    solver: Solver,
    spacing_m: f64,
    layer_h: Vec<i32>,
    layer_v: Vec<i32>,
    report: PackingReport,
}

impl DemSimulation {
    /// Validate the scene, pluviate (or load the cached packing) and set up the collapse.
    pub fn new(scene: &DemScene, opts: &SetupOptions) -> Result<Self, SetupError> {
        scene
            .validate()
            .map_err(|e| SetupError(format!("invalid scene: {e}")))?;
        let start = std::time::Instant::now();
        let mut last: Option<std::time::Instant> = None;
        let mut log = |st: &packing::PourStatus| {
            let Some(every) = opts.pour_log_every else {
                return;
            };
            // The settled check is followed by the packing's own report.
            if !st.settled() && last.is_none_or(|l| l.elapsed() >= every) {
                last = Some(std::time::Instant::now());
                crate::note!("{}", st.line(start.elapsed().as_secs_f64()));
            }
        };
        let p = packing::settled_column(
            scene,
            opts.cache_dir.as_deref(),
            opts.run_dir.as_deref(),
            opts.interrupt.as_deref(),
            &mut log,
        )?;
        Self::from_packing(scene, p)
    }

    /// Set up the collapse of a given packing (grains at rest).
    pub fn from_packing(scene: &DemScene, p: Packing) -> Result<Self, SetupError> {
        if p.pos.is_empty() {
            return Err(SetupError("the packing has no grains".into()));
        }
        let p = spatially_sorted(p, scene.material.diameter_m);
        let (r_i, h_i) = (scene.geometry.r_i_m, scene.geometry.h_i_m());
        let porosity = packing::porosity(&p.pos, &p.radius, r_i, h_i);
        let (layer_h, layer_v) = layer_tags(scene, &p.pos);
        let report = PackingReport {
            grains: p.pos.len(),
            porosity,
            from_cache: p.from_cache,
            settle_time_s: p.settle_time_s,
        };
        let laws = setup::laws(scene, scene.material.friction_deg);
        let grains = Grains::new(
            p.pos,
            p.radius,
            scene.material.density_kg_per_m3,
            laws.torques(),
        );
        let mut solver = Solver::new(
            grains,
            laws,
            setup::collapse_wall(scene),
            [0.0, 0.0, -GRAVITY],
            scene.dt_s(),
            scene.numerics.skin_fraction * scene.material.diameter_m,
            setup::omega_factor(scene),
            scene.effects.energy,
        );
        if let Some(alpha) = scene.effects.local_damping_on() {
            solver.set_local_damping(Some(alpha));
        }
        Ok(Self {
            solver,
            spacing_m: scene.material.diameter_m,
            layer_h,
            layer_v,
            report,
        })
    }

    pub fn packing_report(&self) -> &PackingReport {
        &self.report
    }

    /// Grains found beyond a wall, summed over all steps (must stay 0).
    pub fn escapes(&self) -> u64 {
        self.solver.escapes_total
    }

    /// Elastic energy stored in the contact springs now [J].
    pub fn elastic_energy_j(&self) -> f64 {
        self.solver.elastic_j()
    }

    /// The running energy balance, when the `energy` effect is on.
    pub fn energy_ledger(&self) -> Option<EnergyLedger> {
        self.solver.ledger
    }

    /// Pair-list rebuilds so far.
    pub fn neighbour_builds(&self) -> u64 {
        self.solver.pairs.builds
    }

    /// Replace gravity (an inclined floor is the same as tilted gravity) [m/s²].
    pub fn set_gravity(&mut self, g: [f64; 3]) {
        self.solver.set_gravity(g);
    }

    /// Fix the work split of the parallel passes (`None`: from the work and the thread
    /// count). For tests and profiling: the bits are the same for any split.
    #[cfg(any(test, feature = "test-support"))]
    pub fn set_chunks(&mut self, chunks: Option<Chunks>) {
        self.solver.set_chunks(chunks);
    }

    /// Use the scalar pair kernel, not the vectorised one (tests: the same bits).
    #[cfg(any(test, feature = "test-support"))]
    pub fn use_scalar_pair_kernel(&mut self) {
        self.solver.use_scalar_pair_kernel();
    }

    /// Mutable access for tests and setups that prescribe initial velocities.
    #[cfg(any(test, feature = "test-support"))]
    pub fn velocities_mut(&mut self) -> &mut [[f64; 3]] {
        &mut self.solver.grains_mut().vel
    }
}

/// The colour layers of grains at `pos` (the column at t = 0) when the scene has
/// `effects.layer_tags` (else empty): horizontal = ⌊z / h_i × H⌋, vertical = ⌊r / r_i × V⌋,
/// each clamped to its range.
pub fn layer_tags(scene: &DemScene, pos: &[[f64; 3]]) -> (Vec<i32>, Vec<i32>) {
    let (r_i, h_i) = (scene.geometry.r_i_m, scene.geometry.h_i_m());
    match scene.effects.layer_tags {
        Some(l) => (
            pos.iter()
                .map(|x| {
                    ((x[2] / h_i * l.horizontal as f64) as i32).clamp(0, l.horizontal as i32 - 1)
                })
                .collect(),
            pos.iter()
                .map(|x| {
                    let rho = (x[0] * x[0] + x[1] * x[1]).sqrt();
                    ((rho / r_i * l.vertical as f64) as i32).clamp(0, l.vertical as i32 - 1)
                })
                .collect(),
        ),
        None => (Vec::new(), Vec::new()),
    }
}

/// Grains reordered by cell of edge d (z, then y, then x): neighbours sit close in memory,
/// so the pair loop reads few cache lines. Stable sort: a deterministic order.
fn spatially_sorted(mut p: Packing, d: f64) -> Packing {
    let lo = p.pos.iter().fold([f64::INFINITY; 3], |a, x| {
        [a[0].min(x[0]), a[1].min(x[1]), a[2].min(x[2])]
    });
    let key = |x: &[f64; 3]| {
        let c = |k: usize| ((x[k] - lo[k]) / d).floor() as i64;
        (c(2), c(1), c(0))
    };
    let mut idx: Vec<usize> = (0..p.pos.len()).collect();
    idx.sort_by_key(|&i| key(&p.pos[i]));
    p.pos = idx.iter().map(|&i| p.pos[i]).collect();
    p.radius = idx.iter().map(|&i| p.radius[i]).collect();
    p
}

impl Simulation for DemSimulation {
    fn step(&mut self) -> Result<(), PhysicsError> {
        self.solver.step()
    }

    fn progress(&self) -> Progress {
        Progress {
            step: self.solver.step,
            time_s: self.solver.time,
            dt_s: self.solver.dt,
            wall_radius_m: self.solver.wall.radius_at(self.solver.time),
        }
    }

    fn energies(&self) -> Energies {
        Energies {
            kinetic_j: self.solver.kinetic_j(),
            kinetic_rot_j: Some(self.solver.kinetic_rot_j().unwrap_or(0.0)),
            potential_j: self.solver.potential_j(),
        }
    }

    fn wall_in_contact(&self) -> bool {
        self.solver.wall.is_present() && self.solver.stats.cylinder_contacts > 0
    }

    fn view(&self) -> ParticleView<'_> {
        let g = self.solver.grains();
        let mut extra = Vec::new();
        if g.rotation() {
            extra.push(Field {
                name: "angular_velocity",
                components: 3,
                values: g.omega.as_flattened(),
            });
        }
        ParticleView {
            position: &g.pos,
            velocity: &g.vel,
            mass: &g.mass,
            radius: Some(&g.radius),
            spacing_m: self.spacing_m,
            layer_h: (!self.layer_h.is_empty()).then_some(&self.layer_h[..]),
            layer_v: (!self.layer_v.is_empty()).then_some(&self.layer_v[..]),
            plastic_strain: None,
            extra,
        }
    }
}
