//! The DEM state and its time step: velocity Verlet (the kick–drift–kick form of LAMMPS's
//! `fix nve/sphere` and PFC's centred scheme, second order), with the rotational
//! resistance of §2.2.2 applied after the step.
//!
//! ```text
//! v ← v + ½dt F/m,  ω ← ω + ½dt T/I          (half kick)
//! x ← x + dt v                                 (drift)
//! pairs rebuilt if a grain moved > skin/2      (neighbours)
//! F, T at t + dt (contacts, walls, gravity)    (forces; dashpots see the half-step velocity)
//! v ← v + ½dt F/m,  ω ← ω + ½dt T/I          (half kick)
//! ω ← f ω                                      (rotational resistance, if on)
//! ```

use super::forces::{gather, pair_pass, Laws, PairOut, WallStats};
use super::grains::Grains;
use super::pairs::PairList;
use super::vec3::{dot, norm2, sub, V3};
use crate::sim::PhysicsError;
use crate::walls::{cylinder_gap, floor_gap, Cylinder};
use rayon::prelude::*;

/// Running energy balance (the `energy` effect): computed every step when on.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergyLedger {
    /// Total mechanical energy at the first step (kinetic + rotational + gravity + elastic) [J].
    pub initial_j: f64,
    /// Total now [J].
    pub total_j: f64,
    /// Largest |E − E_0| seen [J].
    pub max_drift_j: f64,
}

#[derive(Debug)]
pub struct Solver {
    pub grains: Grains,
    pub pairs: PairList,
    out: Vec<PairOut>,
    pub laws: Laws,
    pub wall: Cylinder,
    /// Gravitational acceleration [m/s²] (default (0, 0, −g); tilted for incline tests).
    pub gravity: V3,
    pub dt: f64,
    pub time: f64,
    pub step: u64,
    pub(crate) wall_hist: Vec<[V3; 2]>,
    flags: Vec<u8>,
    /// Wall statistics of the last force evaluation.
    pub stats: WallStats,
    /// Σ over steps of grains found beyond a wall.
    pub escapes_total: u64,
    /// ω ← f ω after each step; `None` when that effect is off.
    pub omega_factor: Option<f64>,
    pub ledger: Option<EnergyLedger>,
    hist: bool,
}

impl Solver {
    /// A solver over `grains`; `hist`: tangential springs on; `energy`: keep a ledger.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        grains: Grains,
        laws: Laws,
        wall: Cylinder,
        gravity: V3,
        dt: f64,
        skin: f64,
        hist: bool,
        omega_factor: Option<f64>,
        energy: bool,
    ) -> Self {
        let r_max = grains.radius.iter().cloned().fold(0.0, f64::max);
        let n = grains.len();
        let mut s = Self {
            pairs: PairList::new(r_max, skin, hist),
            out: Vec::new(),
            laws,
            wall,
            gravity,
            dt,
            time: 0.0,
            step: 0,
            wall_hist: if hist {
                vec![[[0.0; 3]; 2]; n]
            } else {
                Vec::new()
            },
            flags: vec![0; n],
            stats: WallStats::default(),
            escapes_total: 0,
            omega_factor,
            ledger: None,
            hist,
            grains,
        };
        s.pairs.rebuild(&s.grains.pos);
        s.compute_forces();
        if energy {
            let e = s.total_energy_j();
            s.ledger = Some(EnergyLedger {
                initial_j: e,
                total_j: e,
                max_drift_j: 0.0,
            });
        }
        s
    }

    /// Replace gravity and re-evaluate the forces of the current state (restarts the ledger).
    pub fn set_gravity(&mut self, g: V3) {
        self.gravity = g;
        self.compute_forces();
        if self.ledger.is_some() {
            let e = self.total_energy_j();
            self.ledger = Some(EnergyLedger {
                initial_j: e,
                total_j: e,
                max_drift_j: 0.0,
            });
        }
    }

    fn compute_forces(&mut self) {
        let t = self.time;
        let rot = self.grains.rotation();
        let (g, p, o, l) = (
            &self.grains,
            &mut self.pairs,
            &mut self.out,
            &self.laws.grain,
        );
        match (rot, self.hist) {
            (true, true) => pair_pass::<true, true>(g, p, o, l, self.dt),
            (true, false) => pair_pass::<true, false>(g, p, o, l, self.dt),
            (false, true) => pair_pass::<false, true>(g, p, o, l, self.dt),
            (false, false) => pair_pass::<false, false>(g, p, o, l, self.dt),
        }
        let args = (&self.pairs, &self.out[..], &self.laws, &self.wall);
        let (wh, fl) = (&mut self.wall_hist[..], &mut self.flags);
        let g = &mut self.grains;
        let (dt, gz) = (self.dt, self.gravity);
        self.stats = match (rot, self.hist) {
            (true, true) => {
                gather::<true, true>(g, args.0, args.1, args.2, args.3, t, dt, gz, wh, fl)
            }
            (true, false) => {
                gather::<true, false>(g, args.0, args.1, args.2, args.3, t, dt, gz, wh, fl)
            }
            (false, true) => {
                gather::<false, true>(g, args.0, args.1, args.2, args.3, t, dt, gz, wh, fl)
            }
            (false, false) => {
                gather::<false, false>(g, args.0, args.1, args.2, args.3, t, dt, gz, wh, fl)
            }
        };
        self.escapes_total += self.stats.escapes;
    }

    fn half_kick(&mut self) {
        let h = 0.5 * self.dt;
        let g = &mut self.grains;
        g.vel
            .par_iter_mut()
            .zip(&g.force)
            .zip(&g.inv_mass)
            .for_each(|((v, f), im)| {
                for (vk, fk) in v.iter_mut().zip(f) {
                    *vk += h * fk * im;
                }
            });
        if g.rotation() {
            g.omega
                .par_iter_mut()
                .zip(&g.torque)
                .zip(&g.inv_inertia)
                .for_each(|((w, t), ii)| {
                    for (wk, tk) in w.iter_mut().zip(t) {
                        *wk += h * tk * ii;
                    }
                });
        }
    }

    /// One velocity-Verlet step.
    pub fn step(&mut self) -> Result<(), PhysicsError> {
        self.half_kick();
        let dt = self.dt;
        let g = &mut self.grains;
        g.pos.par_iter_mut().zip(&g.vel).for_each(|(x, v)| {
            for (xk, vk) in x.iter_mut().zip(v) {
                *xk += dt * vk;
            }
        });
        let d2 = self.pairs.max_displacement2(&self.grains.pos);
        if !d2.is_finite() {
            return Err(self.non_finite());
        }
        if self.pairs.needs_rebuild(self.grains.len(), d2) {
            self.pairs.rebuild(&self.grains.pos);
        }
        self.time = (self.step + 1) as f64 * self.dt;
        self.compute_forces();
        self.half_kick();
        if let Some(f) = self.omega_factor {
            self.grains.omega.par_iter_mut().for_each(|w| {
                for c in w.iter_mut() {
                    *c *= f;
                }
            });
        }
        self.step += 1;
        if let Some(mut l) = self.ledger {
            l.total_j = self.total_energy_j();
            l.max_drift_j = l.max_drift_j.max((l.total_j - l.initial_j).abs());
            self.ledger = Some(l);
        }
        Ok(())
    }

    fn non_finite(&self) -> PhysicsError {
        let g = &self.grains;
        let i = (0..g.len())
            .find(|&i| !(g.pos[i].iter().chain(&g.vel[i]).all(|x| x.is_finite())))
            .unwrap_or(0);
        PhysicsError {
            step: self.step,
            particle: i,
            quantity: "position",
            value: g.pos[i][0],
            why: "non-finite: the time step is too large for the stiffness or overlaps",
        }
    }

    /// Σ ½ m |v|² [J] (sequential: the same bits for any thread count).
    pub fn kinetic_j(&self) -> f64 {
        let g = &self.grains;
        g.vel
            .iter()
            .zip(&g.mass)
            .map(|(v, m)| 0.5 * m * norm2(*v))
            .sum()
    }

    /// Σ ½ I |ω|² [J], `None` when rotation is off.
    pub fn kinetic_rot_j(&self) -> Option<f64> {
        let g = &self.grains;
        g.rotation().then(|| {
            g.omega
                .iter()
                .zip(&g.inv_inertia)
                .map(|(w, ii)| 0.5 * norm2(*w) / ii)
                .sum()
        })
    }

    /// −Σ m g·x [J] (= Σ m g z for vertical gravity, floor at z = 0).
    pub fn potential_j(&self) -> f64 {
        let g = &self.grains;
        g.pos
            .iter()
            .zip(&g.mass)
            .map(|(p, m)| -m * dot(self.gravity, *p))
            .sum()
    }

    /// Elastic energy in the contact springs now: Σ ½ k_n δ² + |F_s|² / (2 k_s) [J].
    pub fn elastic_j(&self) -> f64 {
        let g = &self.grains;
        let spring = |k_n: f64, k_s: f64, overlap: f64, fs: Option<&V3>| {
            let mut e = 0.5 * k_n * overlap * overlap;
            if let (Some(f), true) = (fs, k_s > 0.0) {
                e += 0.5 * norm2(*f) / k_s;
            }
            e
        };
        let mut e = 0.0;
        let l = &self.laws;
        let ij = self.pairs.pair_i.iter().zip(&self.pairs.pair_j);
        for (k, (&i, &j)) in ij.enumerate() {
            let (i, j) = (i as usize, j as usize);
            let d = sub(g.pos[j], g.pos[i]);
            let ov = g.radius[i] + g.radius[j] - dot(d, d).sqrt();
            if ov > 0.0 {
                e += spring(l.grain.k_n(), l.grain.k_s(), ov, self.pairs.history.get(k));
            }
        }
        let r_w = self.wall.radius_at(self.time);
        for (i, (&p, &r)) in g.pos.iter().zip(&g.radius).enumerate() {
            let wh = self.wall_hist.get(i);
            let ov = r - floor_gap(p).gap;
            if ov > 0.0 {
                e += spring(l.floor.k_n(), l.floor.k_s(), ov, wh.map(|w| &w[0]));
            }
            if self.wall.is_present() {
                let ov = r - cylinder_gap(r_w, p).gap;
                if ov > 0.0 {
                    e += spring(l.cylinder.k_n(), l.cylinder.k_s(), ov, wh.map(|w| &w[1]));
                }
            }
        }
        e
    }

    /// Kinetic + rotational + gravity + elastic [J].
    pub fn total_energy_j(&self) -> f64 {
        self.kinetic_j()
            + self.kinetic_rot_j().unwrap_or(0.0)
            + self.potential_j()
            + self.elastic_j()
    }
}
