//! `SphSimulation`: the soil column, its ghost floor and dynamic wall, advanced by Monaghan's
//! predictor–corrector (Monaghan 1989, as in SPHysics) with the time step of Eqs. (16)–(18).

use super::drucker_prager::DruckerPrager;
use super::floor_contact::floor_contact;
use super::gray2001_artificial_stress::{artificial_stress, may_be_tensile};
use super::kernel::CubicSpline;
use super::lattice;
use super::monaghan_artificial_viscosity::ArtificialViscosity;
use super::rates::{self, Fields, HalfPairs, Params, Rate};
use super::scene::{EffectsSpec, InitialStress, SphScene, WallStress};
use super::state::{Columns, Optional, WallStore};
use super::tensor::Sym;
use super::timestep;
use crate::neighbours::{CellGrid, NeighbourList};
use crate::scene::common::{SceneSpec, WallMotion, GRAVITY};
use crate::sim::{Energies, ParticleView, PhysicsError, Progress, SetupError, SetupOptions};
use crate::walls::{cylinder_gap, floor_gap, Cylinder, Motion};
use rayon::prelude::*;

#[path = "checkpoint.rs"]
mod checkpoint;

/// Lowest height of a soil particle's centre, as a fraction of Δx. A particle whose centre
/// nears the floor nears its own ghost, whose pair terms vanish with the distance (∇W(0) = 0):
/// it loses its no-slip friction (cohesionless soil at the apex gets no push from its ghost,
/// so gravity brings it there), and [`floor_contact`] holds it with Coulomb friction. Half a spacing is where the bottom layer starts; 0.4 leaves room for its elastic
/// settlement (at 0.5 the clamp stiffens the settling column: σ_xx/σ_zz 0.33 instead of 0.43).
const FLOOR_CONTACT_OVER_DX: f64 = 0.4;

/// A running SPH simulation of one scene.
///
/// Wall particles are dynamic boundary particles (Crespo et al. 2007) with imposed
/// kinematics (v = u_r e_r) that push the soil through the stress term of Eq. (4) and take
/// part in its strain rate (a no-slip, frictional wall, as the paper says). Their density
/// and stress follow `numerics.wall_stress`: "geostatic" keeps the geostatic state of the
/// column at their height (whatever `initial_stress` the soil starts from); "evolving"
/// integrates them from their soil neighbours like soil ([`rates`]), as the paper describes
/// its wall. Either way, soil that reaches the wall surface, or the floor, is put back on
/// it (hard no-penetration): integrated stress relaxes towards the cohesionless apex (σ = 0)
/// as the wall recedes, and without the clamp soil passed through the wall.
pub struct SphSimulation {
    n_soil: usize,
    dx: f64,
    rho0: f64,
    cutoff: f64,
    skin: f64,
    params: Params,
    effects: EffectsSpec,
    as_eps: f64,
    courant: f64,
    factor: f64,
    sound_speed: f64,
    cylinder: Cylinder,
    /// Wall speed in use (0 while settling).
    u_r: f64,
    /// Velocity damping rate (settling only) [1/s].
    damping: f64,
    /// Integrated fields: soil, then active wall particles; `p0` holds φⁿ during a step.
    p: Columns,
    p0: Columns,
    wall: WallStore,
    /// Wall-store index of each active wall particle (`p` index n_soil + k).
    active: Vec<u32>,
    opt: Optional,
    rates: Vec<Rate>,
    grid: CellGrid,
    /// Half neighbour list (j > i) and the sweep's work arrays for it.
    nl: NeighbourList,
    half: HalfPairs,
    x_at_build: Vec<[f64; 3]>,
    step: u64,
    time: f64,
    dt_last: f64,
    touching: bool,
    /// Soil beyond this distance from the axis has left the domain [m].
    domain_radius: f64,
    /// Whether the floor exists (always, except in free-space verification).
    floor: bool,
    /// Coulomb coefficient of the hard floor contact, tan φ.
    floor_mu: f64,
}

impl SphSimulation {
    /// Build the column (ring lattice), its wall and initial stress, and settle if asked.
    pub fn new(scene: &SphScene, _opts: &SetupOptions) -> Result<Self, SetupError> {
        scene
            .validate()
            .map_err(|e| SetupError(format!("invalid scene: {e}")))?;
        let mut sim = Self::build(scene);
        let settle = scene.numerics.settle_time_s;
        if settle > 0.0 {
            sim.u_r = 0.0;
            sim.damping = scene.numerics.settle_damping_per_s;
            while sim.time < settle {
                sim.step_once()
                    .map_err(|e| SetupError(format!("settling with the wall fixed failed: {e}; lower numerics.time_step_factor or settle_time_s")))?;
            }
            sim.finish_settling(scene);
        }
        sim.rebuild();
        sim.evaluate_rates();
        Ok(sim)
    }

    fn build(scene: &SphScene) -> Self {
        let m = &scene.material;
        let n = &scene.numerics;
        let g = &scene.geometry;
        let dx = n.dx_m;
        let h = n.h();
        let rho0 = m.density_kg_per_m3;
        let kernel = CubicSpline::new(h);
        let sound_speed = m.sound_speed();
        let skin = n.skin_over_dx * dx;
        let cutoff = kernel.support() + skin;
        let h_top = lattice::layer_count(g.h_i_m(), dx) as f64 * dx;
        let k0 = scene.k0();
        // σ_zz = −ρ₀ g (h − z), σ_xx = σ_yy = K₀ σ_zz, zero above the column.
        let geostatic = |z: f64| -> Sym {
            if z >= h_top {
                return [0.0; 6];
            }
            let szz = -rho0 * GRAVITY * (h_top - z);
            [k0 * szz, k0 * szz, szz, 0.0, 0.0, 0.0]
        };
        let soil_stress = |z: f64| -> Sym {
            match scene.numerics.initial_stress {
                InitialStress::Geostatic => geostatic(z),
                InitialStress::Zero => [0.0; 6],
            }
        };
        let soil = lattice::column(g.r_i_m, g.h_i_m(), dx);
        let n_soil = soil.len();
        let mass = rho0 * dx * dx * dx;

        let motion = match scene.wall.motion {
            WallMotion::Radial => Motion::Radial {
                u_r_m_per_s: scene.wall_speed(),
            },
            WallMotion::Release => Motion::Release,
        };
        let cylinder = Cylinder {
            r0_m: g.r_i_m,
            motion,
        };
        // Wall rings sized for the largest radius they will reach: the theory runout at a
        // repose angle a little below φ, plus a margin.
        let repose = (m.friction_deg - 5.0).clamp(5.0, 25.0);
        let r_final = 1.2 * talus_theory::cone_runout_ratio(g.aspect_ratio, repose) * g.r_i_m;
        let layers = n
            .wall_layers
            .map(|l| l as usize)
            .unwrap_or((2.0 * h / dx).ceil() as usize);
        let points = if cylinder.is_present() {
            lattice::wall(g.r_i_m, r_final, h_top + cutoff, layers, dx)
        } else {
            (Vec::new(), 0)
        };
        let (points, max_level) = points;
        let wall = WallStore {
            rho: vec![rho0; points.len()],
            sigma: points.iter().map(|p| geostatic(p.z)).collect(),
            mass: vec![0.0; points.len()],
            points,
            max_level,
        };
        let cap = n_soil + wall.len();
        let mut p = Columns::with_capacity(cap);
        for s in &soil {
            p.push(s.x, [0.0; 3], rho0, soil_stress(s.x[2]), mass);
        }
        let fx = &scene.effects;
        let opt = Optional {
            plastic_strain: fx.plastic_strain.then(|| vec![0.0; n_soil]),
            layer_h: fx.layer_tags.then(|| {
                let band = h_top / scene.layers.horizontal as f64;
                let top = scene.layers.horizontal as i32 - 1;
                soil.iter()
                    .map(|s| ((s.x[2] / band) as i32).min(top))
                    .collect()
            }),
            layer_v: fx.layer_tags.then(|| {
                let band = g.r_i_m / scene.layers.vertical as f64;
                let top = scene.layers.vertical as i32 - 1;
                soil.iter()
                    .map(|s| ((s.x[0].hypot(s.x[1]) / band) as i32).min(top))
                    .collect()
            }),
            r_as: fx.artificial_stress.then(|| Vec::with_capacity(cap)),
            tensile: fx.artificial_stress.then(|| Vec::with_capacity(cap)),
        };
        let params = Params {
            kernel,
            av: ArtificialViscosity {
                alpha: n.viscosity_alpha,
                beta: n.viscosity_beta,
                c: sound_speed,
                h,
            },
            dp: DruckerPrager::from_material(m),
            inv_w_dx: 1.0 / kernel.w(dx),
            as_n: n.artificial_stress_n,
            gravity: GRAVITY,
            floor: true,
            dd: 2.0 * n.density_diffusion_delta * h * sound_speed,
            dd_eta2: 0.01 * h * h,
            wall_evolves: n.wall_stress == WallStress::Evolving,
        };
        let mut sim = Self {
            n_soil,
            dx,
            rho0,
            cutoff,
            skin,
            params,
            effects: *fx,
            as_eps: n.artificial_stress_eps,
            courant: n.courant,
            factor: n.time_step_factor,
            sound_speed,
            cylinder,
            u_r: cylinder.radial_speed(),
            damping: 0.0,
            p0: Columns::with_capacity(cap),
            p,
            wall,
            active: Vec::with_capacity(cap),
            opt,
            rates: Vec::with_capacity(cap),
            grid: CellGrid::new(cutoff),
            nl: NeighbourList::new(),
            half: HalfPairs::default(),
            x_at_build: Vec::with_capacity(cap),
            step: 0,
            time: 0.0,
            dt_last: scene.rest_time_step(),
            touching: false,
            domain_radius: 4.0 * r_final.max(g.r_i_m) + g.h_i_m() * 4.0,
            floor: true,
            floor_mu: scene.floor_friction(),
        };
        sim.rebuild();
        sim.evaluate_rates();
        sim
    }

    /// End of settling: t = 0 starts the collapse from rest with no plastic history.
    fn finish_settling(&mut self, scene: &SphScene) {
        self.time = 0.0;
        self.step = 0;
        self.u_r = self.cylinder.radial_speed();
        self.damping = 0.0;
        let _ = scene;
        for v in &mut self.p.v[..self.n_soil] {
            *v = [0.0; 3];
        }
        if let Some(e) = &mut self.opt.plastic_strain {
            e.iter_mut().for_each(|x| *x = 0.0);
        }
    }

    /// Radius of the wall surface now [m].
    fn wall_radius(&self) -> f64 {
        self.cylinder.r0_m + self.u_r * self.time
    }

    /// One predictor–corrector step (Monaghan 1989): φ* = φⁿ + ½Δt F(φⁿ),
    /// φⁿ⁺¹ = 2φ** − φⁿ = φⁿ + Δt F(φ*).
    fn step_once(&mut self) -> Result<(), PhysicsError> {
        self.p.copy_into(&mut self.p0);
        // F(φⁿ) is in `self.rates` from the end of the previous step.
        let dt = self.time_step();
        self.advance(0.5 * dt, self.time + 0.5 * dt, false);
        self.correct_stresses();
        self.evaluate_rates();
        self.advance(dt, self.time + dt, true);
        self.correct_stresses();
        self.accumulate_plastic_strain(dt);
        self.time += dt;
        self.step += 1;
        self.dt_last = dt;
        self.check_health()?;
        if self.needs_rebuild() {
            self.rebuild();
        }
        self.evaluate_rates();
        Ok(())
    }

    /// Eqs. (16)–(18) from the rates of φⁿ.
    fn time_step(&self) -> f64 {
        let h = self.params.kernel.h;
        let f_max = self.rates[..self.n_soil]
            .iter()
            .map(|r| (r.acc[0] * r.acc[0] + r.acc[1] * r.acc[1] + r.acc[2] * r.acc[2]).sqrt())
            .fold(0.0, f64::max);
        let phi_max = self.rates.iter().map(|r| r.phi_max).fold(0.0, f64::max);
        timestep::time_step(
            self.courant,
            self.factor,
            timestep::force_step(h, f_max),
            timestep::viscous_step(h, self.sound_speed, phi_max),
        )
    }

    /// Artificial stress R_i (when on) from the current stresses.
    fn update_artificial_stress(&mut self) {
        let (Some(r), Some(t)) = (&mut self.opt.r_as, &mut self.opt.tensile) else {
            return;
        };
        let n = self.p.len();
        r.resize(n, [0.0; 6]);
        t.resize(n, false);
        let eps = self.as_eps;
        let (sig, rho) = (&self.p.sigma, &self.p.rho);
        r.par_iter_mut()
            .zip(t.par_iter_mut())
            .enumerate()
            .for_each(|(i, (r, t))| {
                if may_be_tensile(&sig[i]) {
                    *r = artificial_stress(&sig[i], rho[i], eps);
                    *t = r.iter().any(|v| *v != 0.0);
                } else {
                    *r = [0.0; 6];
                    *t = false;
                }
            });
    }

    /// The sweep of `rates` over the current state.
    fn evaluate_rates(&mut self) {
        self.update_artificial_stress();
        let n = self.p.len();
        self.rates.resize(n, Rate::default());
        let f = Fields {
            x: &self.p.x,
            v: &self.p.v,
            rho: &self.p.rho,
            sigma: &self.p.sigma,
            mass: &self.p.mass,
            r_as: self.opt.r_as.as_deref(),
            tensile: self.opt.tensile.as_deref(),
            n_soil: self.n_soil,
        };
        rates::compute(
            &f,
            &self.nl,
            &mut self.half,
            &self.params,
            &self.effects,
            &mut self.rates,
        );
        self.touching = self.rates[..self.n_soil].iter().any(|r| r.touches_wall);
    }

    /// φ = φⁿ + `h` F(current stage) for the soil; wall particles get their imposed
    /// kinematics at wall time `t_new` and integrate ρ and σ the same way.
    fn advance(&mut self, h: f64, t_new: f64, last: bool) {
        let ns = self.n_soil;
        let damp = if last && self.damping > 0.0 {
            (-self.damping * h).exp()
        } else {
            1.0
        };
        let p0 = &self.p0;
        let rates = &self.rates;
        let floor = self.floor;
        let z_min = FLOOR_CONTACT_OVER_DX * self.dx;
        let floor_mu = self.floor_mu;
        let g_dt = self.params.gravity * h;
        let u_r = self.u_r;
        let wall_radius = self
            .cylinder
            .is_present()
            .then_some(self.cylinder.r0_m + self.u_r * t_new);
        let p = &mut self.p;
        p.x[..ns]
            .par_iter_mut()
            .zip(p.v[..ns].par_iter_mut())
            .enumerate()
            .for_each(|(i, (x, v))| {
                let (x0, v0, a) = (p0.x[i], p0.v[i], rates[i].acc);
                // dx/dt = v of the stage the rates were taken at.
                *x = std::array::from_fn(|k| x0[k] + h * v[k]);
                *v = std::array::from_fn(|k| (v0[k] + h * a[k]) * damp);
                // No penetration: a particle whose stress is zero (c = 0 at the apex) gets
                // no push from its ghost, so one that crosses z = 0 is put back on its
                // mirror point with no downward velocity (the ghost images assume z ≥ 0).
                // Applied to the final state of a step only: clamping the predictor's
                // velocity as well would leave a downward final velocity that never moves
                // the particle (phantom kinetic energy).
                // The contact is frictional (tan φ), or toe particles at the apex slide on.
                if last && floor {
                    floor_contact(x, v, z_min, floor_mu, g_dt);
                }
                // Likewise the cylinder: the wall particles push only through their stress,
                // which is zero at the apex, so soil that reaches the wall surface is put back
                // on it with no outward velocity relative to the wall.
                if let (true, Some(r_w)) = (last, wall_radius) {
                    if x[0] * x[0] + x[1] * x[1] > r_w * r_w {
                        let gap = cylinder_gap(r_w, *x);
                        if gap.gap < 0.0 {
                            let n = gap.normal; // inward
                            for k in 0..2 {
                                x[k] -= gap.gap * n[k];
                            }
                            let v_out = -(v[0] * n[0] + v[1] * n[1]);
                            if v_out > u_r {
                                for k in 0..2 {
                                    v[k] += (v_out - u_r) * n[k];
                                }
                            }
                        }
                    }
                }
            });
        p.rho
            .par_iter_mut()
            .zip(p.sigma.par_iter_mut())
            .enumerate()
            .for_each(|(i, (rho, sig))| {
                let r = &rates[i];
                *rho = p0.rho[i] + h * r.drho;
                *sig = std::array::from_fn(|k| p0.sigma[i][k] + h * r.dsig[k]);
            });
        let r_w = self.cylinder.r0_m + self.u_r * t_new;
        for (k, &w) in self.active.iter().enumerate() {
            let (x, v) = self.wall.kinematics(w as usize, r_w, self.u_r);
            p.x[ns + k] = x;
            p.v[ns + k] = v;
        }
    }

    /// Bui et al. (2008)'s tension-cracking and stress-scaling corrections on every soil and wall particle, when plasticity is on.
    fn correct_stresses(&mut self) {
        if !self.effects.plasticity {
            return;
        }
        let dp = self.params.dp;
        self.p
            .sigma
            .par_iter_mut()
            .for_each(|s| *s = dp.return_map(s));
    }

    /// ε_peq += Δt √(2/3 ε̇_p:ε̇_p) with the corrector's λ̇ (the von Mises
    /// equivalent; the paper does not define its ε_peq).
    fn accumulate_plastic_strain(&mut self, dt: f64) {
        if let Some(e) = &mut self.opt.plastic_strain {
            let dp = self.params.dp;
            for (e, r) in e.iter_mut().zip(&self.rates) {
                *e += dt * dp.equivalent_plastic_rate(r.lambda_dot);
            }
        }
    }

    /// The first non-finite, escaped or supersonic soil particle stops the run.
    fn check_health(&self) -> Result<(), PhysicsError> {
        let err = |i: usize, quantity: &'static str, value: f64, why: &'static str| PhysicsError {
            step: self.step,
            particle: i,
            quantity,
            value,
            why,
        };
        let r_w = self.wall_radius();
        let wall = self.cylinder.is_present();
        let bad = (0..self.n_soil).into_par_iter().find_first(|&i| {
            let (x, v, s, rho) = (self.p.x[i], self.p.v[i], &self.p.sigma[i], self.p.rho[i]);
            let speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            !(x.iter().all(|c| c.is_finite())
                && speed2 < self.sound_speed * self.sound_speed
                && s.iter().all(|c| c.is_finite())
                && rho > 0.1 * self.rho0
                && rho < 10.0 * self.rho0
                && (!self.floor || floor_gap(x).gap > -self.params.kernel.h)
                && (!wall || cylinder_gap(r_w, x).gap > -2.0 * self.dx)
                && x[0].hypot(x[1]) < self.domain_radius)
        });
        let Some(i) = bad else { return Ok(()) };
        let (x, v, s, rho) = (self.p.x[i], self.p.v[i], &self.p.sigma[i], self.p.rho[i]);
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        Err(if let Some(c) = x.iter().find(|c| !c.is_finite()) {
            err(i, "position", *c, "not finite")
        } else if !speed.is_finite() || speed >= self.sound_speed {
            err(
                i,
                "speed",
                speed,
                "not below the sound speed: the step is unstable, lower numerics.time_step_factor",
            )
        } else if let Some(c) = s.iter().find(|c| !c.is_finite()) {
            err(i, "stress", *c, "not finite")
        } else if !(rho > 0.5 * self.rho0 && rho < 2.0 * self.rho0) {
            err(
                i,
                "density",
                rho,
                "outside (0.5, 2) rho_0: the particle was crushed or torn off",
            )
        } else if self.floor && floor_gap(x).gap <= -self.params.kernel.h {
            err(i, "z", x[2], "below the floor")
        } else if wall && cylinder_gap(r_w, x).gap <= -2.0 * self.dx {
            err(i, "radius", x[0].hypot(x[1]), "through the moving wall")
        } else {
            err(i, "radius", x[0].hypot(x[1]), "outside the domain")
        })
    }

    /// Whether any particle has moved half the skin since the last build.
    fn needs_rebuild(&self) -> bool {
        let lim = 0.25 * self.skin * self.skin;
        self.p
            .x
            .par_iter()
            .zip(self.x_at_build.par_iter())
            .any(|(a, b)| {
                (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2) >= lim
            })
    }

    /// Store the wall state back, choose the wall particles that can reach soil before the
    /// next rebuild, and rebuild the cell grid and neighbour list.
    fn rebuild(&mut self) {
        let ns = self.n_soil;
        for (k, &w) in self.active.iter().enumerate() {
            self.wall.rho[w as usize] = self.p.rho[ns + k];
            self.wall.sigma[w as usize] = self.p.sigma[ns + k];
        }
        self.p.truncate(ns);
        self.active.clear();
        if self.cylinder.is_present() && !self.wall.is_empty() {
            let r_w = self.wall_radius();
            // The soil that can reach the wall before the next rebuild bounds the wall
            // particles that matter: within `cutoff` of the outermost soil radially, and
            // below the highest such soil plus `cutoff` (gaps through parry).
            let reach = 2.0 * self.cutoff;
            let (mut z_top, mut gap_min) = (f64::NEG_INFINITY, f64::INFINITY);
            for x in &self.p.x[..ns] {
                let gap = cylinder_gap(r_w, *x).gap;
                gap_min = gap_min.min(gap);
                if gap < reach {
                    z_top = z_top.max(x[2]);
                }
            }
            let (dx, max_level) = (self.dx, self.wall.max_level);
            for (k, pt) in self.wall.points.iter().enumerate() {
                if pt.z < z_top + self.cutoff && pt.offset + gap_min < self.cutoff {
                    // The ring's refinement level now; its particles carry the volume of
                    // their current arc spacing.
                    let l = pt.level_at(r_w, dx, max_level);
                    if pt.level <= l {
                        self.wall.mass[k] = self.rho0 * pt.volume_at(r_w, dx, l);
                        self.active.push(k as u32);
                    }
                }
            }
            for &w in &self.active {
                let (x, v) = self.wall.kinematics(w as usize, r_w, self.u_r);
                let w = w as usize;
                self.p.push(
                    x,
                    v,
                    self.wall.rho[w],
                    self.wall.sigma[w],
                    self.wall.mass[w],
                );
            }
        }
        self.x_at_build.clear();
        self.x_at_build.extend_from_slice(&self.p.x);
        self.build_lists();
    }

    /// Cell grid, neighbour list and half-pair list from `x_at_build` (the positions of the
    /// last rebuild; a resumed checkpoint restores them, so its lists are the same).
    pub(super) fn build_lists(&mut self) {
        self.grid.rebuild(&self.x_at_build);
        self.nl
            .build(&self.grid, &self.x_at_build, self.cutoff, true);
        self.half.rebuild(&self.nl, self.p.len());
    }

    /// Soil particle count.
    pub fn soil_particles(&self) -> usize {
        self.n_soil
    }

    /// Wall particles currently in the neighbour search (and all that exist).
    pub fn wall_particles(&self) -> (usize, usize) {
        (self.active.len(), self.wall.len())
    }

    /// Positions [m] and stresses [Pa] of the wall particles in the neighbour search now.
    pub fn active_wall(&self) -> (&[[f64; 3]], &[Sym]) {
        let ns = self.n_soil;
        (&self.p.x[ns..], &self.p.sigma[ns..])
    }

    /// Stresses of the soil particles [Pa], `[xx, yy, zz, xy, yz, zx]`.
    pub fn stresses(&self) -> &[Sym] {
        &self.p.sigma[..self.n_soil]
    }

    /// Densities of the soil particles [kg/m³].
    pub fn densities(&self) -> &[f64] {
        &self.p.rho[..self.n_soil]
    }

    /// Total linear momentum of the soil Σ m v [kg m/s].
    pub fn momentum(&self) -> [f64; 3] {
        let mut p = [0.0; 3];
        for i in 0..self.n_soil {
            for (k, pk) in p.iter_mut().enumerate() {
                *pk += self.p.mass[i] * self.p.v[i][k];
            }
        }
        p
    }

    /// Set every soil velocity (tests: momentum conservation from a random field).
    #[cfg(any(test, feature = "test-support"))]
    pub fn set_velocities(&mut self, f: impl Fn(usize, [f64; 3]) -> [f64; 3]) {
        for i in 0..self.n_soil {
            self.p.v[i] = f(i, self.p.x[i]);
        }
        self.evaluate_rates();
    }

    /// Switch gravity and the ghost floor off (verification in free space, e.g. momentum
    /// conservation; combine with `wall.motion = "release"` for no walls at all).
    #[cfg(any(test, feature = "test-support"))]
    pub fn without_gravity_and_floor(mut self) -> Self {
        self.params.gravity = 0.0;
        self.params.floor = false;
        self.floor = false;
        self.evaluate_rates();
        self
    }

    /// The rates of the soil particles at the current state.
    pub fn last_rates(&self) -> &[Rate] {
        &self.rates[..self.n_soil]
    }
}

impl crate::sim::Simulation for SphSimulation {
    fn step(&mut self) -> Result<(), PhysicsError> {
        self.step_once()
    }

    fn progress(&self) -> Progress {
        Progress {
            step: self.step,
            time_s: self.time,
            dt_s: self.dt_last,
            wall_radius_m: self.wall_radius(),
        }
    }

    fn energies(&self) -> Energies {
        let mut e = Energies::default();
        for i in 0..self.n_soil {
            let (m, v, x) = (self.p.mass[i], self.p.v[i], self.p.x[i]);
            e.kinetic_j += 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            e.potential_j += m * GRAVITY * x[2];
        }
        e
    }

    fn wall_in_contact(&self) -> bool {
        self.cylinder.is_present() && self.touching
    }

    fn view(&self) -> ParticleView<'_> {
        let ns = self.n_soil;
        let mut extra = vec![
            crate::sim::Field {
                name: "stress",
                components: 6,
                values: self.p.sigma[..ns].as_flattened(),
            },
            crate::sim::Field {
                name: "density",
                components: 1,
                values: &self.p.rho[..ns],
            },
        ];
        extra.shrink_to_fit();
        ParticleView {
            position: &self.p.x[..ns],
            velocity: &self.p.v[..ns],
            mass: &self.p.mass[..ns],
            radius: None,
            spacing_m: self.dx,
            layer_h: self.opt.layer_h.as_deref(),
            layer_v: self.opt.layer_v.as_deref(),
            plastic_strain: self.opt.plastic_strain.as_deref(),
            extra,
        }
    }
}
