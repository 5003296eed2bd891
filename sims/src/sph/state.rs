//! Particle storage: structure of arrays. The integrated arrays hold the soil particles
//! (`0..n_soil`, never reordered, so indices are stable for the runner) followed by the wall
//! particles that can currently reach soil; the remaining wall particles wait in
//! [`WallStore`] and cost nothing. Optional columns exist only when an effect needs them.

use super::lattice::WallPoint;
use super::tensor::Sym;

/// The integrated fields of the particles that take part in the sweep.
#[derive(Debug, Clone, Default)]
pub struct Columns {
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    pub rho: Vec<f64>,
    pub sigma: Vec<Sym>,
    pub mass: Vec<f64>,
}

impl Columns {
    pub fn with_capacity(n: usize) -> Self {
        Self {
            x: Vec::with_capacity(n),
            v: Vec::with_capacity(n),
            rho: Vec::with_capacity(n),
            sigma: Vec::with_capacity(n),
            mass: Vec::with_capacity(n),
        }
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn truncate(&mut self, n: usize) {
        self.x.truncate(n);
        self.v.truncate(n);
        self.rho.truncate(n);
        self.sigma.truncate(n);
        self.mass.truncate(n);
    }

    pub fn push(&mut self, x: [f64; 3], v: [f64; 3], rho: f64, sigma: Sym, mass: f64) {
        self.x.push(x);
        self.v.push(v);
        self.rho.push(rho);
        self.sigma.push(sigma);
        self.mass.push(mass);
    }

    /// Copy `self` into `dst` (same length, no allocation once grown).
    pub fn copy_into(&self, dst: &mut Columns) {
        dst.truncate(0);
        dst.x.extend_from_slice(&self.x);
        dst.v.extend_from_slice(&self.v);
        dst.rho.extend_from_slice(&self.rho);
        dst.sigma.extend_from_slice(&self.sigma);
        dst.mass.extend_from_slice(&self.mass);
    }
}

/// Every wall particle: its place on the cylinder and its evolved density and stress.
#[derive(Debug, Clone, Default)]
pub struct WallStore {
    pub points: Vec<WallPoint>,
    pub rho: Vec<f64>,
    pub sigma: Vec<Sym>,
    /// Mass of each active particle (its ring's current arc spacing × Δx² × ρ₀), set when
    /// it is activated.
    pub mass: Vec<f64>,
    /// Refinement levels of the rings (see `lattice::wall`).
    pub max_level: u32,
}

impl WallStore {
    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Position and velocity of wall particle k when the wall surface is at radius `r_w`
    /// and expands at `u_r` (dynamic boundary particles with imposed kinematics).
    #[inline]
    pub fn kinematics(&self, k: usize, r_w: f64, u_r: f64) -> ([f64; 3], [f64; 3]) {
        let p = &self.points[k];
        let (s, c) = p.theta.sin_cos();
        let r = r_w + p.offset;
        ([r * c, r * s, p.z], [u_r * c, u_r * s, 0.0])
    }
}

/// Optional per-soil-particle columns (allocated only when the effect is on).
#[derive(Debug, Clone, Default)]
pub struct Optional {
    /// Accumulated equivalent plastic strain (effects.plastic_strain).
    pub plastic_strain: Option<Vec<f64>>,
    /// Horizontal and vertical layer tags (effects.layer_tags).
    pub layer_h: Option<Vec<i32>>,
    pub layer_v: Option<Vec<i32>>,
    /// Artificial stress R_i and whether it is non-zero, for soil and active wall
    /// particles (effects.artificial_stress).
    pub r_as: Option<Vec<Sym>>,
    pub tensile: Option<Vec<bool>>,
}
