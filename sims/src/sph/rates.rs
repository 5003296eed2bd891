//! One sweep over the neighbour list: the rates of Eqs. (3), (4) and (15) for every soil and
//! active wall particle, with the floor's ghost images folded in (Bui et al. 2008).
//!
//! Ghosts are implicit: the mirror of soil particle j in the floor, at (x_j, y_j, −z_j) with
//! v_g = −v_j (no slip, no penetration) and the same ρ, σ, m (the paper copies the stress),
//! is within 2h of soil particle i only if j itself is (|x_i − x_g| ≥ |x_i − x_j| for z ≥ 0),
//! so i's neighbours already hold every ghost candidate, plus i's own mirror. No ghost
//! arrays are built and nothing is rebuilt per stage.
//!
//! The list is a half list (each pair once): a soil pair's kernel gradient, viscosity and
//! stress terms are computed once and shared by Newton's third law ([`pair_sym`]); see
//! [`sweep`] for the two passes that keep every sum in a fixed order, so the result does not
//! depend on the thread count. Effects are const generics: an effect that is off is compiled
//! out of the pair loop rather than tested per pair.

use super::drucker_prager::{jaumann_rate, DruckerPrager};
use super::kernel::CubicSpline;
use super::monaghan_artificial_viscosity::{phi_ij, ArtificialViscosity};
use super::scene::EffectsSpec;
use super::tensor::Sym;
use crate::neighbours::NeighbourList;
use rayon::prelude::*;

/// The rates of one particle.
#[derive(Debug, Clone, Copy, Default)]
pub struct Rate {
    /// dρ/dt, Eq. (3) [kg/m³/s].
    pub drho: f64,
    /// dv/dt, Eq. (4) with gravity (soil only; 0 for wall particles) [m/s²].
    pub acc: [f64; 3],
    /// dσ/dt, Eq. (15) [Pa/s].
    pub dsig: Sym,
    /// Plastic multiplier rate λ̇ (Eq. 14) [1/s].
    pub lambda_dot: f64,
    /// max |φ_ij| of Eq. (17) over the pairs whose terms this particle's sweep formed [m/s]:
    /// every pair is formed once (a soil pair by its lower index), so the maximum over all
    /// particles is max_ij |φ_ij|, which is all the time step needs.
    pub phi_max: f64,
    /// Soil particle with a wall particle inside its support (§3.1 stop rule).
    pub touches_wall: bool,
}

/// Fields the sweep reads: soil particles first (`0..n_soil`), then active wall particles.
pub struct Fields<'a> {
    pub x: &'a [[f64; 3]],
    pub v: &'a [[f64; 3]],
    pub rho: &'a [f64],
    pub sigma: &'a [Sym],
    pub mass: &'a [f64],
    /// Artificial stress R_i, when that effect is on.
    pub r_as: Option<&'a [Sym]>,
    /// Whether R_i ≠ 0 (the pair term is skipped when both are zero).
    pub tensile: Option<&'a [bool]>,
    pub n_soil: usize,
}

/// Constants of the sweep.
#[derive(Debug, Clone, Copy)]
pub struct Params {
    pub kernel: CubicSpline,
    pub av: ArtificialViscosity,
    pub dp: DruckerPrager,
    /// 1 / W(Δx) for the artificial-stress pair factor.
    pub inv_w_dx: f64,
    pub as_n: f64,
    /// g [m/s²] (downwards).
    pub gravity: f64,
    /// Whether the ghost floor at z = 0 is present.
    pub floor: bool,
    /// 2 δ h c₀ of the density diffusion ([`diffusion_flux`]); used only when that effect is on.
    pub dd: f64,
    /// η² = 0.01 h², the regularisation of ψ_ij.
    pub dd_eta2: f64,
    /// `numerics.wall_stress = "evolving"`: wall particles get rates from their soil
    /// neighbours.
    pub wall_evolves: bool,
}

/// What one particle has summed so far.
#[derive(Debug, Clone, Copy, Default)]
pub struct Acc {
    drho: f64,
    grad_v: [[f64; 3]; 3],
    acc: [f64; 3],
    phi_max: f64,
    touches_wall: bool,
}

/// One neighbour image j seen from i.
#[derive(Clone, Copy)]
struct Image<'a> {
    x: [f64; 3],
    v: [f64; 3],
    rho: f64,
    /// σ/ρ² of the image's particle.
    sig_over: &'a Sym,
    mass: f64,
    /// m/ρ of the image's particle.
    vol: f64,
    r_as: Option<&'a Sym>,
    /// A wall particle (not a soil particle or ghost).
    wall: bool,
    /// For a ghost: the velocity continuity sees, the mirror (v_x, v_y, −v_z) of the image's
    /// particle. The floor's no-slip velocity −v (used for the strain rate and viscosity)
    /// would make sliding soil at the toe lose density without limit, and σ/ρ² then grows.
    v_rho: Option<[f64; 3]>,
}

impl<'a> Image<'a> {
    /// Particle k of `f` as seen by a neighbour (`d` holds its σ/ρ² and m/ρ), with the
    /// artificial stress `r_as` the pair uses; `wall` for an active wall particle.
    #[inline(always)]
    fn of(f: &Fields<'a>, d: &Derived<'a>, k: usize, r_as: Option<&'a Sym>, wall: bool) -> Self {
        Self {
            x: f.x[k],
            v: f.v[k],
            rho: f.rho[k],
            sig_over: &d.sig_over[k],
            mass: f.mass[k],
            vol: d.vol[k],
            r_as,
            wall,
            v_rho: None,
        }
    }

    /// The floor's ghost of this (soil) image: mirrored in z = 0, with the no-slip velocity
    /// −v and the continuity velocity (v_x, v_y, −v_z); the rest of its state is copied.
    #[inline(always)]
    fn floor_ghost(self) -> Self {
        let (x, v) = (self.x, self.v);
        Self {
            x: [x[0], x[1], -x[2]],
            v: [-v[0], -v[1], -v[2]],
            v_rho: Some([v[0], v[1], -v[2]]),
            ..self
        }
    }
}

/// The share of a half-list pair (i, j), i < j, that goes to j: what `pair_sym` computed
/// once for both (Newton's third law for Eq. 4, the mirror terms of Eqs. 3 and 15). Kept
/// small (56 bytes): reading the slots was a third of a step, waiting on memory. What j can
/// form from i's fields with the same operations (vol_i v_ij) is not stored, nor |φ_ij|,
/// which i's row already holds (see [`Rate::phi_max`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct Slot {
    /// m_i v_ij · ∇_i W_ij (= m_i v_ji · ∇_j W_ji).
    drho: f64,
    /// ∇_i W_ij: j's velocity gradient gets −vol_i v_ij ⊗ ∇_i W_ij.
    g: [f64; 3],
    /// −m_i T_ij ∇_i W_ij (T symmetric in i and j).
    acc: [f64; 3],
}

/// Work arrays of the half-list sweep, sized at each neighbour-list rebuild (never inside
/// a step): one [`Slot`] per half-list entry, each particle's row sums, and the transposed
/// list (for every j, the entries (i, j) with i < j, in ascending i), so that every particle
/// sums its contributions in one fixed order whatever the thread count.
#[derive(Debug, Default)]
pub struct HalfPairs {
    slots: Vec<Slot>,
    rows: Vec<Acc>,
    in_offsets: Vec<u32>,
    /// (entry index, i) of each incoming pair.
    incoming: Vec<(u32, u32)>,
    /// Fill cursor of the transposition (kept to reuse its allocation).
    fill: Vec<u32>,
    /// Per particle, filled at the start of each sweep: σ/ρ² and the volume m/ρ, which
    /// every pair of the particle reads (once per particle instead of a division per pair).
    sig_over: Vec<Sym>,
    vol: Vec<f64>,
    /// The lowest soil centre: a particle higher than 2h above it has no ghost neighbours.
    z_lo: f64,
}

impl HalfPairs {
    /// Rebuild the transposed index of the half list `nl` over `n` particles.
    pub fn rebuild(&mut self, nl: &NeighbourList, n: usize) {
        self.slots.clear();
        self.slots.resize(nl.entries(), Slot::default());
        self.rows.clear();
        self.rows.resize(n, Acc::default());
        self.sig_over.clear();
        self.sig_over.resize(n, ZERO);
        self.vol.clear();
        self.vol.resize(n, 0.0);
        self.in_offsets.clear();
        self.in_offsets.resize(n + 1, 0);
        for i in 0..nl.len() {
            for &j in nl.of(i) {
                self.in_offsets[j as usize + 1] += 1;
            }
        }
        for k in 0..n {
            self.in_offsets[k + 1] += self.in_offsets[k];
        }
        self.incoming.clear();
        self.incoming.resize(nl.entries(), (0, 0));
        self.fill.clear();
        self.fill.extend_from_slice(&self.in_offsets[..n]);
        let off = nl.offsets();
        for i in 0..nl.len() {
            for (e, &j) in (off[i]..off[i + 1]).zip(nl.of(i)) {
                let f = &mut self.fill[j as usize];
                self.incoming[*f as usize] = (e, i as u32);
                *f += 1;
            }
        }
    }

    fn incoming_of(&self, j: usize) -> &[(u32, u32)] {
        &self.incoming[self.in_offsets[j] as usize..self.in_offsets[j + 1] as usize]
    }

    /// σ/ρ², m/ρ and the lowest soil centre of the state `f` (the same expressions the
    /// pairs used to form per pair, so the same bits).
    fn derive(&mut self, f: &Fields<'_>) {
        let n = f.x.len();
        self.sig_over[..n]
            .par_iter_mut()
            .zip(self.vol[..n].par_iter_mut())
            .enumerate()
            .for_each(|(k, (s, v))| {
                *s = over_rho2(&f.sigma[k], f.rho[k]);
                *v = f.mass[k] / f.rho[k];
            });
        self.z_lo = f.x[..f.n_soil]
            .par_iter()
            .map(|x| x[2])
            .reduce(|| f64::INFINITY, f64::min);
    }
}

/// Density diffusion (δ-SPH, Molteni & Colagrossi 2009, Eq. 10; DualSPHysics's "DDT"
/// type 1): dρ_i/dt += δ h c₀ Σ_j ψ_ij · ∇_i W_ij V_j with ψ_ij = 2 (ρ_j − ρ_i) x_ji /
/// (|x_ji|² + η²), η² = 0.01 h². With ∇_i W_ij = (W'/r) x_ij this is
/// 2 δ h c₀ (ρ_j − ρ_i) (−W'/r) r² / (r² + η²) V_j: the flux per unit V_j returned here
/// (`p.dd` = 2 δ h c₀, 0 when off). Symmetric in i and j up to the sign of ρ_j − ρ_i, so
/// Σ_i V_i dρ_i/dt gains nothing: it only smooths the density noise that continuity
/// accumulates (the soil's stress comes from the constitutive law, not from ρ).
#[inline(always)]
fn diffusion_flux(p: &Params, rho_diff: f64, grad_over_r: f64, r2: f64) -> f64 {
    p.dd * rho_diff * (-grad_over_r) * r2 / (r2 + p.dd_eta2)
}

/// What the pair (i, image j) added to i, without j's mass and volume: what the symmetric
/// pass turns into j's share ([`pair_sym`]).
#[derive(Clone, Copy)]
struct PairTerms {
    /// ∇_i W_ij.
    g: [f64; 3],
    /// v_ij · ∇_i W_ij of Eq. (3), with the continuity velocity of a ghost (0 when i's
    /// continuity leaves j out).
    vg: f64,
    /// The density-diffusion flux per unit V_j ([`diffusion_flux`]; 0 when that effect is
    /// off or continuity leaves j out).
    flux: f64,
    /// T_ij ∇_i W_ij of Eq. (4), T_ij = σ_i/ρ_i² + σ_j/ρ_j² − Π_ij δ + f^n (R_i + R_j)
    /// (0 when i is a wall particle).
    tg: [f64; 3],
}

/// The soil pair (i, j), i < j, inside the support at separation `(x_ij, |x_ij|²)`, formed
/// once by [`pair_at`]: i's share into `acc`, j's share returned. ∇_j W_ji = −∇_i W_ij and
/// v_ji = −v_ij, so j gets the same continuity term with m_i, the diffusion flux with its
/// sign reversed (ρ_i − ρ_j) and V_i, and −m_i T_ij ∇_i W_ij (T is symmetric in i and j:
/// Newton's third law); its velocity gradient is formed from the stored ∇_i W_ij in
/// [`gather`].
#[inline(always)]
fn pair_sym<const AV: bool, const AS: bool, const DD: bool>(
    acc: &mut Acc,
    p: &Params,
    sep: ([f64; 3], f64),
    i: Image<'_>,
    j: Image<'_>,
) -> Slot {
    let t = pair_at::<AV, AS, true, DD>(acc, p, sep, &i.v, i.rho, i.sig_over, i.r_as, j);
    let mut drho = i.mass * t.vg;
    if DD {
        drho -= t.flux * i.vol;
    }
    Slot {
        drho,
        g: t.g,
        acc: [-i.mass * t.tg[0], -i.mass * t.tg[1], -i.mass * t.tg[2]],
    }
}

/// The physics of one pair, written once for both passes: accumulate the pair (i, image j)
/// into `acc` (Eq. 3 with the density diffusion, the velocity gradient, |φ_ij| of Eq. 17 and,
/// for a soil i, Eq. 4) and return its terms for [`pair_sym`]; `None` outside the support.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair<const AV: bool, const AS: bool, const SOIL_I: bool, const DD: bool>(
    acc: &mut Acc,
    p: &Params,
    xi: &[f64; 3],
    vi: &[f64; 3],
    rho_i: f64,
    sig_i_over: &Sym,
    r_i: Option<&Sym>,
    j: Image<'_>,
) -> Option<PairTerms> {
    let sep = separation(xi, &j.x);
    if !in_support(p, sep.1) {
        return None;
    }
    Some(pair_at::<AV, AS, SOIL_I, DD>(
        acc, p, sep, vi, rho_i, sig_i_over, r_i, j,
    ))
}

/// x_ij = x_i − x_j and |x_ij|².
#[inline(always)]
fn separation(xi: &[f64; 3], xj: &[f64; 3]) -> ([f64; 3], f64) {
    let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
    (d, d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
}

/// Whether a pair at |x_ij|² = `r2` is inside the kernel's support (and not the particle
/// itself).
#[inline(always)]
fn in_support(p: &Params, r2: f64) -> bool {
    let h = p.kernel.h;
    !(r2 >= 4.0 * h * h || r2 == 0.0)
}

/// [`pair`] for a pair already known to be inside the support, at separation
/// `(x_ij, |x_ij|²)`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_at<const AV: bool, const AS: bool, const SOIL_I: bool, const DD: bool>(
    acc: &mut Acc,
    p: &Params,
    (d, r2): ([f64; 3], f64),
    vi: &[f64; 3],
    rho_i: f64,
    sig_i_over: &Sym,
    r_i: Option<&Sym>,
    j: Image<'_>,
) -> PairTerms {
    let h = p.kernel.h;
    let r = r2.sqrt();
    let gw = p.kernel.grad_over_r(r);
    let g = [d[0] * gw, d[1] * gw, d[2] * gw];
    let vij = [vi[0] - j.v[0], vi[1] - j.v[1], vi[2] - j.v[2]];
    let vx = vij[0] * d[0] + vij[1] * d[1] + vij[2] * d[2];
    let mut terms = PairTerms {
        g,
        vg: 0.0,
        flux: 0.0,
        tg: [0.0; 3],
    };
    // Eq. (3): dρ_i/dt = Σ m_j v_ij · ∇_i W_ij, over soil (and ghost) images only for a soil
    // particle: the wall is not soil mass, and a receding wall would otherwise "stretch" the
    // soil next to it (a known artefact of dynamic boundaries in continuity). Measured with
    // an evolving wall summed over (Crespo et al. 2007's form): quick-sph-a5.5 failed at step
    // 11,404 with a soil density of 0.1 ρ₀ beside the receding wall.
    if !(SOIL_I && j.wall) {
        let vr = match j.v_rho {
            Some(v) => [vi[0] - v[0], vi[1] - v[1], vi[2] - v[2]],
            None => vij,
        };
        terms.vg = vr[0] * g[0] + vr[1] * g[1] + vr[2] * g[2];
        acc.drho += j.mass * terms.vg;
        if DD {
            terms.flux = diffusion_flux(p, j.rho - rho_i, gw, r2);
            acc.drho += terms.flux * j.vol;
        }
    }
    // ∂v^α/∂x^β = Σ (m_j/ρ_j)(v_j − v_i)^α ∂_β W_ij.
    let vol = j.vol;
    for (row, va) in acc.grad_v.iter_mut().zip(vij) {
        for (l, gb) in row.iter_mut().zip(g) {
            *l -= vol * va * gb;
        }
    }
    let phi = phi_ij(h, vx, r2);
    let phi_abs = phi.abs();
    if phi_abs > acc.phi_max {
        acc.phi_max = phi_abs;
    }
    if SOIL_I {
        // Eq. (4), with ∂W/∂x^β summed over β (the printed α is a typo): Σ m_j (σ_i/ρ_i² + σ_j/ρ_j² − Π_ij δ + f^n (R_i + R_j)) ∇W.
        let mut t: Sym = std::array::from_fn(|k| sig_i_over[k] + j.sig_over[k]);
        if AV {
            // Π_ij of Monaghan (1992) from the φ_ij already formed (the kernel's h is the
            // viscosity's).
            let pi = p.av.pi_from_phi(vx, phi, 0.5 * (rho_i + j.rho));
            t[0] -= pi;
            t[1] -= pi;
            t[2] -= pi;
        }
        if AS {
            // Gray, Monaghan & Swift 2001: f_ijⁿ (R_i + R_j), f_ij = W(r_ij)/W(Δx).
            if let (Some(ri), Some(rj)) = (r_i, j.r_as) {
                let f = (p.kernel.w(r) * p.inv_w_dx).powf(p.as_n);
                for k in 0..6 {
                    t[k] += f * (ri[k] + rj[k]);
                }
            }
        }
        terms.tg = [
            t[0] * g[0] + t[3] * g[1] + t[5] * g[2],
            t[3] * g[0] + t[1] * g[1] + t[4] * g[2],
            t[5] * g[0] + t[4] * g[1] + t[2] * g[2],
        ];
        for (a, t) in acc.acc.iter_mut().zip(terms.tg) {
            *a += j.mass * t;
        }
    }
    terms
}

/// Compute the rates of every particle in `f` into `out` (same length as `f.x`) from the
/// half neighbour list `nl` (each pair once, j > i) and its work arrays `hp` (built by
/// [`HalfPairs::rebuild`] for this list).
pub fn compute(
    f: &Fields<'_>,
    nl: &NeighbourList,
    hp: &mut HalfPairs,
    p: &Params,
    fx: &EffectsSpec,
    out: &mut [Rate],
) {
    if fx.density_diffusion {
        compute_with::<true>(f, nl, hp, p, fx, out)
    } else {
        compute_with::<false>(f, nl, hp, p, fx, out)
    }
}

fn compute_with<const DD: bool>(
    f: &Fields<'_>,
    nl: &NeighbourList,
    hp: &mut HalfPairs,
    p: &Params,
    fx: &EffectsSpec,
    out: &mut [Rate],
) {
    macro_rules! go {
        ($av:literal, $as_:literal, $pl:literal, $ja:literal) => {
            sweep::<$av, $as_, $pl, $ja, DD>(f, nl, hp, p, out)
        };
    }
    // The artificial stress acts only in pairs with a tensile particle (R ≠ 0): with none in
    // this state its term adds nothing to any pair, so the sweep runs without it, to the same
    // bits and without its per-pair tests.
    let stress = fx.artificial_stress && f.tensile.is_some_and(|t| t.contains(&true));
    match (fx.artificial_viscosity, stress, fx.plasticity, fx.jaumann) {
        (false, false, false, false) => go!(false, false, false, false),
        (false, false, false, true) => go!(false, false, false, true),
        (false, false, true, false) => go!(false, false, true, false),
        (false, false, true, true) => go!(false, false, true, true),
        (false, true, false, false) => go!(false, true, false, false),
        (false, true, false, true) => go!(false, true, false, true),
        (false, true, true, false) => go!(false, true, true, false),
        (false, true, true, true) => go!(false, true, true, true),
        (true, false, false, false) => go!(true, false, false, false),
        (true, false, false, true) => go!(true, false, false, true),
        (true, false, true, false) => go!(true, false, true, false),
        (true, false, true, true) => go!(true, false, true, true),
        (true, true, false, false) => go!(true, true, false, false),
        (true, true, false, true) => go!(true, true, false, true),
        (true, true, true, false) => go!(true, true, true, false),
        (true, true, true, true) => go!(true, true, true, true),
    }
}

/// Rows per task below which pass 1 runs sequentially.
const ROWS_PER_TASK: usize = 64;

/// Two passes. Pass 1, parallel over the soil rows of the half list: each soil pair's terms
/// once ([`pair_sym`]), i's share summed into its row, j's share stored in the pair's slot;
/// soil–wall pairs one-sided. Pass 2, parallel over soil particles: row sum + incoming slots
/// (ascending i) + the floor's ghosts, then the constitutive rate. Every sum runs in a fixed
/// order, so the result does not depend on the thread count. Wall particles keep their
/// density and stress (see `SphSimulation`): no rates.
fn sweep<const AV: bool, const AS: bool, const PL: bool, const JA: bool, const DD: bool>(
    f: &Fields<'_>,
    nl: &NeighbourList,
    hp: &mut HalfPairs,
    p: &Params,
    out: &mut [Rate],
) {
    let ns = f.n_soil;
    hp.derive(f);
    let HalfPairs {
        slots,
        rows,
        sig_over,
        vol,
        ..
    } = hp;
    let d = Derived { sig_over, vol };
    let off = nl.offsets();
    rows_pass::<AV, AS, DD>(
        f,
        &d,
        nl,
        p,
        0..ns,
        &mut rows[..ns],
        &mut slots[..off[ns] as usize],
        0,
    );
    let hp = &*hp;
    let d = Derived {
        sig_over: &hp.sig_over,
        vol: &hp.vol,
    };
    out.par_iter_mut().enumerate().for_each(|(j, o)| {
        *o = if j < ns {
            gather::<AV, AS, PL, JA, DD>(f, &d, nl, hp, p, j)
        } else if p.wall_evolves {
            gather_wall::<PL, JA, DD>(f, &d, hp, p, j)
        } else {
            Rate::default()
        };
    });
}

/// The rates of wall particle j under `numerics.wall_stress = "evolving"`: continuity, the
/// velocity gradient and Eq. (15) from its soil neighbours (incoming, ascending i) and
/// their floor ghosts, as for soil; no acceleration (its motion is prescribed). Wall–wall
/// pairs are left out, as Crespo et al. 2007's boundary particles see fluid only: the
/// expanding wall's own hoop stretching (u_r/r) is a prescribed motion, not a strain of soil.
fn gather_wall<const PL: bool, const JA: bool, const DD: bool>(
    f: &Fields<'_>,
    d: &Derived<'_>,
    hp: &HalfPairs,
    p: &Params,
    j: usize,
) -> Rate {
    let mut acc = Acc::default();
    let (xj, vj, rho_j) = (&f.x[j], &f.v[j], f.rho[j]);
    let sig_over = &d.sig_over[j];
    let two_h = p.kernel.support();
    for &(_, i) in hp.incoming_of(j) {
        let i = i as usize;
        if i >= f.n_soil {
            continue;
        }
        let soil = Image::of(f, d, i, None, false);
        pair::<false, false, false, DD>(&mut acc, p, xj, vj, rho_j, sig_over, None, soil);
        if p.floor && xj[2] + soil.x[2] < two_h {
            let ghost = soil.floor_ghost();
            pair::<false, false, false, DD>(&mut acc, p, xj, vj, rho_j, sig_over, None, ghost);
        }
    }
    let mut r = finish::<PL, JA>(&acc, &f.sigma[j], p);
    r.acc = [0.0; 3];
    r
}

/// Pass 1 over soil rows `range` (split in halves with `rayon::join`, so each task owns its
/// rows' slots: no allocation, no shared writes). `base` is the entry index of `slots[0]`.
#[allow(clippy::too_many_arguments)]
fn rows_pass<const AV: bool, const AS: bool, const DD: bool>(
    f: &Fields<'_>,
    d: &Derived<'_>,
    nl: &NeighbourList,
    p: &Params,
    range: std::ops::Range<usize>,
    rows: &mut [Acc],
    slots: &mut [Slot],
    base: usize,
) {
    let off = nl.offsets();
    if range.len() > ROWS_PER_TASK {
        let mid = range.start + range.len() / 2;
        let split = off[mid] as usize - base;
        let (ra, rb) = rows.split_at_mut(mid - range.start);
        let (sa, sb) = slots.split_at_mut(split);
        rayon::join(
            || rows_pass::<AV, AS, DD>(f, d, nl, p, range.start..mid, ra, sa, base),
            || rows_pass::<AV, AS, DD>(f, d, nl, p, mid..range.end, rb, sb, off[mid] as usize),
        );
        return;
    }
    let two_h = p.kernel.support();
    for (i, acc_out) in range.zip(rows.iter_mut()) {
        let r_i = tensile_stress::<AS>(f, i);
        let me = Image::of(f, d, i, None, false);
        let xi = &me.x;
        let mut acc = Acc::default();
        let row = nl.of(i);
        let first = off[i] as usize - base;
        for (&j, slot) in row.iter().zip(&mut slots[first..first + row.len()]) {
            let j = j as usize;
            // A candidate of the list's skin, outside the support, adds nothing (an empty
            // slot), so its state is not gathered.
            let sep = separation(xi, &f.x[j]);
            if j >= f.n_soil {
                acc.touches_wall |= sep.1 < two_h * two_h;
            }
            if !in_support(p, sep.1) {
                *slot = Slot::default();
                continue;
            }
            let r_j = tensile_stress::<AS>(f, j);
            let r_pair = (r_i.is_some() || r_j.is_some())
                .then(|| (r_i.unwrap_or(&ZERO), r_j.unwrap_or(&ZERO)));
            let (ri, rj) = (r_pair.map(|r| r.0), r_pair.map(|r| r.1));
            if j >= f.n_soil {
                let wall = Image::of(f, d, j, rj, true);
                pair_at::<AV, AS, true, DD>(&mut acc, p, sep, &me.v, me.rho, me.sig_over, ri, wall);
                *slot = Slot::default();
            } else {
                let soil = Image::of(f, d, j, rj, false);
                *slot = pair_sym::<AV, AS, DD>(&mut acc, p, sep, Image { r_as: ri, ..me }, soil);
            }
        }
        *acc_out = acc;
    }
}

const ZERO: Sym = [0.0; 6];

/// The per-particle values of [`HalfPairs::derive`], borrowed beside the mutable slots.
struct Derived<'a> {
    sig_over: &'a [Sym],
    vol: &'a [f64],
}

#[inline(always)]
fn over_rho2(sig: &Sym, rho: f64) -> Sym {
    let inv2 = 1.0 / (rho * rho);
    std::array::from_fn(|k| sig[k] * inv2)
}

/// R_k when the artificial stress is on and particle k is tensile.
#[inline(always)]
fn tensile_stress<'a, const AS: bool>(f: &Fields<'a>, k: usize) -> Option<&'a Sym> {
    if !AS {
        return None;
    }
    match (f.r_as, f.tensile) {
        (Some(r), Some(t)) if t[k] => Some(&r[k]),
        _ => None,
    }
}

/// Pass 2 for soil particle j.
#[inline(always)]
fn gather<const AV: bool, const AS: bool, const PL: bool, const JA: bool, const DD: bool>(
    f: &Fields<'_>,
    d: &Derived<'_>,
    nl: &NeighbourList,
    hp: &HalfPairs,
    p: &Params,
    j: usize,
) -> Rate {
    let mut acc = hp.rows[j];
    let vj = &f.v[j];
    for &(e, i) in hp.incoming_of(j) {
        let s = &hp.slots[e as usize];
        let (vi, vol_i) = (&f.v[i as usize], d.vol[i as usize]);
        // vol_i v_ij, with v_ij as [`pair`] formed it.
        let a = [
            vol_i * (vi[0] - vj[0]),
            vol_i * (vi[1] - vj[1]),
            vol_i * (vi[2] - vj[2]),
        ];
        acc.drho += s.drho;
        for (row, a) in acc.grad_v.iter_mut().zip(a) {
            for (l, g) in row.iter_mut().zip(s.g) {
                *l -= a * g;
            }
        }
        for (a, t) in acc.acc.iter_mut().zip(s.acc) {
            *a += t;
        }
    }
    if p.floor {
        let (xj, vj, rho_j) = (&f.x[j], &f.v[j], f.rho[j]);
        let sig_over = &d.sig_over[j];
        let r_j = tensile_stress::<AS>(f, j);
        let two_h = p.kernel.support();
        // The floor's ghost of every soil neighbour n, in ascending n (incoming i < j, then
        // the row's n > j), then j's own ghost.
        let ghost = |acc: &mut Acc, n: usize| {
            let xn = f.x[n];
            if n >= f.n_soil || xj[2] + xn[2] >= two_h {
                return;
            }
            let r_n = tensile_stress::<AS>(f, n);
            let r_pair = (r_j.is_some() || r_n.is_some())
                .then(|| (r_j.unwrap_or(&ZERO), r_n.unwrap_or(&ZERO)));
            let image = Image::of(f, d, n, r_pair.map(|r| r.1), false).floor_ghost();
            pair::<AV, AS, true, DD>(acc, p, xj, vj, rho_j, sig_over, r_pair.map(|r| r.0), image);
        };
        // A neighbour's ghost is within 2h only if z_j + z_n < 2h; none is when even the
        // lowest soil centre is too high (the same test, skipped for the whole column).
        if xj[2] + hp.z_lo < two_h {
            for &(_, i) in hp.incoming_of(j) {
                ghost(&mut acc, i as usize);
            }
            for &n in nl.of(j) {
                ghost(&mut acc, n as usize);
            }
        }
        if 2.0 * xj[2] < two_h {
            let r_self = r_j.map(|_| r_j.unwrap_or(&ZERO));
            let image = Image::of(f, d, j, r_self, false).floor_ghost();
            pair::<AV, AS, true, DD>(&mut acc, p, xj, vj, rho_j, sig_over, r_self, image);
        }
    }
    finish::<PL, JA>(&acc, &f.sigma[j], p)
}

/// Strain rate, spin and Eq. (15) from the summed velocity gradient; gravity.
#[inline(always)]
fn finish<const PL: bool, const JA: bool>(acc: &Acc, sig_i: &Sym, p: &Params) -> Rate {
    let l = acc.grad_v;
    let eps: Sym = [
        l[0][0],
        l[1][1],
        l[2][2],
        0.5 * (l[0][1] + l[1][0]),
        0.5 * (l[1][2] + l[2][1]),
        0.5 * (l[2][0] + l[0][2]),
    ];
    let mut dsig = p.dp.elastic_rate(&eps);
    let mut lambda_dot = 0.0;
    if PL {
        let (pl, ld) = p.dp.plastic_rate(sig_i, &eps);
        lambda_dot = ld;
        for k in 0..6 {
            dsig[k] += pl[k];
        }
    }
    if JA {
        let spin = [
            0.5 * (l[0][1] - l[1][0]),
            0.5 * (l[1][2] - l[2][1]),
            0.5 * (l[2][0] - l[0][2]),
        ];
        let j = jaumann_rate(sig_i, &spin);
        for k in 0..6 {
            dsig[k] += j[k];
        }
    }
    let mut a = acc.acc;
    a[2] -= p.gravity;
    Rate {
        drho: acc.drho,
        acc: a,
        dsig,
        lambda_dot,
        phi_max: acc.phi_max,
        touches_wall: acc.touches_wall,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::CellGrid;
    use crate::sph::gray2001_artificial_stress::artificial_stress;
    use crate::sph::scene::MaterialSpec;

    /// Brute force over every ordered pair (i, j ≠ i), every soil particle's ghost and i's own
    /// ghost, with the one-sided [`pair`]: the definition the half-list sweep must reproduce.
    fn reference(f: &Fields<'_>, p: &Params) -> Vec<Rate> {
        let two_h = p.kernel.support();
        (0..f.x.len())
            .map(|i| {
                if i >= f.n_soil && !p.wall_evolves {
                    return Rate::default();
                }
                let (xi, vi, rho_i) = (&f.x[i], &f.v[i], f.rho[i]);
                let sig_over = over_rho2(&f.sigma[i], rho_i);
                if i >= f.n_soil {
                    // An evolving wall particle: its soil neighbours and their ghosts.
                    let mut acc = Acc::default();
                    for j in 0..f.n_soil {
                        let (xj, vj) = (f.x[j], f.v[j]);
                        let sig_over_j = over_rho2(&f.sigma[j], f.rho[j]);
                        let image = |x, v, v_rho| Image {
                            x,
                            v,
                            rho: f.rho[j],
                            sig_over: &sig_over_j,
                            mass: f.mass[j],
                            vol: f.mass[j] / f.rho[j],
                            r_as: None,
                            wall: false,
                            v_rho,
                        };
                        for im in [
                            image(xj, vj, None),
                            image(
                                [xj[0], xj[1], -xj[2]],
                                [-vj[0], -vj[1], -vj[2]],
                                Some([vj[0], vj[1], -vj[2]]),
                            ),
                        ] {
                            pair::<true, true, false, true>(
                                &mut acc, p, xi, vi, rho_i, &sig_over, None, im,
                            );
                        }
                    }
                    let mut r = finish::<true, true>(&acc, &f.sigma[i], p);
                    r.acc = [0.0; 3];
                    return r;
                }
                let r_i = tensile_stress::<true>(f, i);
                let mut acc = Acc::default();
                for j in 0..f.x.len() {
                    if j == i {
                        continue;
                    }
                    let r_j = tensile_stress::<true>(f, j);
                    let r_pair = (r_i.is_some() || r_j.is_some())
                        .then(|| (r_i.unwrap_or(&ZERO), r_j.unwrap_or(&ZERO)));
                    let wall = j >= f.n_soil;
                    let xj = f.x[j];
                    let sig_over_j = over_rho2(&f.sigma[j], f.rho[j]);
                    let vol_j = f.mass[j] / f.rho[j];
                    if wall {
                        let d2: f64 = (0..3).map(|k| (xi[k] - xj[k]).powi(2)).sum();
                        acc.touches_wall |= d2 < two_h * two_h;
                    }
                    let image = Image {
                        x: xj,
                        v: f.v[j],
                        rho: f.rho[j],
                        sig_over: &sig_over_j,
                        mass: f.mass[j],
                        vol: vol_j,
                        r_as: r_pair.map(|r| r.1),
                        wall,
                        v_rho: None,
                    };
                    pair::<true, true, true, true>(
                        &mut acc,
                        p,
                        xi,
                        vi,
                        rho_i,
                        &sig_over,
                        r_pair.map(|r| r.0),
                        image,
                    );
                    if !wall {
                        let vj = f.v[j];
                        let ghost = Image {
                            x: [xj[0], xj[1], -xj[2]],
                            v: [-vj[0], -vj[1], -vj[2]],
                            rho: f.rho[j],
                            sig_over: &sig_over_j,
                            mass: f.mass[j],
                            vol: vol_j,
                            r_as: r_pair.map(|r| r.1),
                            wall: false,
                            v_rho: Some([vj[0], vj[1], -vj[2]]),
                        };
                        pair::<true, true, true, true>(
                            &mut acc,
                            p,
                            xi,
                            vi,
                            rho_i,
                            &sig_over,
                            r_pair.map(|r| r.0),
                            ghost,
                        );
                    }
                }
                let own = Image {
                    x: [xi[0], xi[1], -xi[2]],
                    v: [-vi[0], -vi[1], -vi[2]],
                    rho: rho_i,
                    sig_over: &sig_over,
                    mass: f.mass[i],
                    vol: f.mass[i] / rho_i,
                    r_as: r_i,
                    wall: false,
                    v_rho: Some([vi[0], vi[1], -vi[2]]),
                };
                pair::<true, true, true, true>(&mut acc, p, xi, vi, rho_i, &sig_over, r_i, own);
                finish::<true, true>(&acc, &f.sigma[i], p)
            })
            .collect()
    }

    /// Uniform numbers in [−½, ½) from a xorshift generator (deterministic test data).
    fn uniform(mut rng: u64) -> impl FnMut() -> f64 {
        move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// The sweep's constants at spacing `dx`, h = 1.2 dx, sound speed `c0`, δ = 0.1.
    fn params(dx: f64, c0: f64, beta: f64, gravity: f64, floor: bool) -> Params {
        let h = 1.2 * dx;
        let kernel = CubicSpline::new(h);
        Params {
            kernel,
            av: ArtificialViscosity {
                alpha: 0.5,
                beta,
                c: c0,
                h,
            },
            dp: DruckerPrager::from_material(&MaterialSpec::default()),
            inv_w_dx: 1.0 / kernel.w(dx),
            as_n: 2.55,
            gravity,
            floor,
            dd: 2.0 * 0.1 * h * c0,
            dd_eta2: 0.01 * h * h,
            wall_evolves: false,
        }
    }

    /// Neighbour list (skin 0.2 dx), half-pair work arrays and the half-list sweep of `f`.
    fn sweep_rates(f: &Fields<'_>, p: &Params, fx: &EffectsSpec, dx: f64) -> Vec<Rate> {
        let cutoff = p.kernel.support() + 0.2 * dx;
        let mut grid = CellGrid::new(cutoff);
        grid.rebuild(f.x);
        let mut nl = NeighbourList::new();
        nl.build(&grid, f.x, cutoff, true);
        let mut hp = HalfPairs::default();
        hp.rebuild(&nl, f.x.len());
        let mut out = vec![Rate::default(); f.x.len()];
        compute(f, &nl, &mut hp, p, fx, &mut out);
        out
    }

    /// A jittered block of soil on the floor with random velocities and stresses (some
    /// tensile, so the artificial stress acts), next to a row of wall particles.
    #[test]
    fn half_list_sweep_matches_brute_force_over_all_pairs() {
        sweep_matches_brute_force(false);
    }

    /// The same with an evolving wall: wall particles get rates from their soil neighbours.
    #[test]
    fn half_list_sweep_with_an_evolving_wall_matches_brute_force() {
        sweep_matches_brute_force(true);
    }

    fn sweep_matches_brute_force(wall_evolves: bool) {
        let dx = 0.01;
        let mut u = uniform(0x9e37_79b9_7f4a_7c15);
        let (mut x, mut v, mut rho, mut sigma, mut mass) = (vec![], vec![], vec![], vec![], vec![]);
        for k in 0..5 {
            for j in 0..6 {
                for i in 0..6 {
                    let c = [i as f64, j as f64, k as f64 + 0.5];
                    x.push(std::array::from_fn(|a| (c[a] + 0.3 * u()) * dx));
                    v.push(std::array::from_fn(|_| 0.1 * u()));
                    rho.push(1540.0 * (1.0 + 0.05 * u()));
                    sigma.push(std::array::from_fn(|a| {
                        if a < 3 {
                            -200.0 + 700.0 * u()
                        } else {
                            100.0 * u()
                        }
                    }));
                    mass.push(1540.0 * dx.powi(3));
                }
            }
        }
        let n_soil = x.len();
        for k in 0..4 {
            for j in 0..6 {
                x.push([6.2 * dx, (j as f64) * dx, (k as f64 + 0.5) * dx]);
                v.push([0.05, 0.0, 0.0]);
                rho.push(1540.0);
                sigma.push([-300.0, -300.0, -600.0, 0.0, 0.0, 0.0]);
                mass.push(1540.0 * dx.powi(3));
            }
        }
        let r_as: Vec<Sym> = sigma
            .iter()
            .zip(&rho)
            .map(|(s, &r)| artificial_stress(s, r, 0.5))
            .collect();
        let tensile: Vec<bool> = r_as.iter().map(|r| r.iter().any(|c| *c != 0.0)).collect();
        assert!(
            tensile.iter().filter(|t| **t).count() > 10,
            "the artificial stress must act"
        );
        let mut p = params(dx, 10.0, 0.1, 9.81, true);
        p.wall_evolves = wall_evolves;
        let f = Fields {
            x: &x,
            v: &v,
            rho: &rho,
            sigma: &sigma,
            mass: &mass,
            r_as: Some(&r_as),
            tensile: Some(&tensile),
            n_soil,
        };
        let fx = EffectsSpec {
            density_diffusion: true,
            ..EffectsSpec::default()
        };
        let out = sweep_rates(&f, &p, &fx, dx);
        let want = reference(&f, &p);
        let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-10 * scale;
        let scale = |xs: &mut dyn Iterator<Item = f64>| xs.fold(0.0f64, |m, v| m.max(v.abs()));
        let s_rho = scale(&mut want.iter().map(|r| r.drho));
        let s_acc = scale(&mut want.iter().flat_map(|r| r.acc));
        let s_sig = scale(&mut want.iter().flat_map(|r| r.dsig));
        for (i, (a, b)) in out.iter().zip(&want).enumerate() {
            assert!(
                close(a.drho, b.drho, s_rho),
                "drho {i}: {} vs {}",
                a.drho,
                b.drho
            );
            for k in 0..3 {
                assert!(
                    close(a.acc[k], b.acc[k], s_acc),
                    "acc {i}.{k}: {:?} vs {:?}",
                    a.acc,
                    b.acc
                );
            }
            for k in 0..6 {
                assert!(
                    close(a.dsig[k], b.dsig[k], s_sig),
                    "dsig {i}.{k}: {:?} vs {:?}",
                    a.dsig,
                    b.dsig
                );
            }
            // A particle's φ_max covers the pairs it formed, so it can only fall short.
            assert!(a.phi_max <= b.phi_max, "phi {i}");
            assert_eq!(a.touches_wall, b.touches_wall, "touches_wall {i}");
        }
        // Every pair is formed by one particle: the maxima over all agree.
        let max_phi = |rs: &[Rate]| rs.iter().map(|r| r.phi_max).fold(0.0, f64::max);
        assert_eq!(max_phi(&out), max_phi(&want), "max phi");
        assert!(max_phi(&out) > 0.0);
        assert!(out.iter().any(|r| r.touches_wall) && s_acc > 0.0);
        let wall_rates = out[n_soil..].iter().filter(|r| r.dsig != ZERO).count();
        assert_eq!(
            wall_rates > 0,
            wall_evolves,
            "{wall_rates} wall particles with rates"
        );
    }

    /// dρ/dt of soil at rest (v = 0, σ = 0, so continuity adds nothing) on the lattice `x`
    /// with densities `rho` and volumes dx³, floor off: the density diffusion alone.
    fn diffusion_only(x: &[[f64; 3]], rho: &[f64], dx: f64, on: bool) -> (Vec<f64>, f64) {
        let n = x.len();
        let mass: Vec<f64> = rho.iter().map(|r| r * dx.powi(3)).collect();
        let (v, sigma) = (vec![[0.0; 3]; n], vec![ZERO; n]);
        let c0 = 10.0;
        let p = params(dx, c0, 0.0, 0.0, false);
        let f = Fields {
            x,
            v: &v,
            rho,
            sigma: &sigma,
            mass: &mass,
            r_as: None,
            tensile: None,
            n_soil: n,
        };
        let fx = EffectsSpec {
            artificial_stress: false,
            density_diffusion: on,
            ..EffectsSpec::default()
        };
        let out = sweep_rates(&f, &p, &fx, dx);
        // δ h c₀, the coefficient of the Laplacian the term tends to (`p.dd` = 2 δ h c₀).
        (out.iter().map(|r| r.drho).collect(), 0.5 * p.dd)
    }

    fn cube(m: usize, dx: f64) -> Vec<[f64; 3]> {
        let mut x = Vec::new();
        for k in 0..m {
            for j in 0..m {
                for i in 0..m {
                    x.push([i as f64 * dx, j as f64 * dx, k as f64 * dx]);
                }
            }
        }
        x
    }

    /// Brookshaw's operator in the δ term tends to δ h c₀ ∇²ρ: zero for a uniform or linear
    /// density (exactly, by symmetry of the lattice), 6 c δ h c₀ for ρ = ρ₀ + c |x − x₀|²
    /// (∇² = 6c) at particles a full support away from the block's faces.
    #[test]
    fn density_diffusion_is_delta_h_c0_times_the_laplacian() {
        let (m, dx) = (12, 0.01);
        let x = cube(m, dx);
        let centre = 0.5 * (m - 1) as f64 * dx;
        let interior = |p: &[f64; 3]| p.iter().all(|&c| (c - centre).abs() < 2.6 * dx);
        let uniform = vec![1540.0; x.len()];
        let (d, _) = diffusion_only(&x, &uniform, dx, true);
        assert!(
            d.iter().all(|&v| v == 0.0),
            "uniform density must not diffuse"
        );
        let linear: Vec<f64> = x
            .iter()
            .map(|p| 1540.0 + 300.0 * p[0] - 200.0 * p[2])
            .collect();
        let (d, _) = diffusion_only(&x, &linear, dx, true);
        for (p, v) in x.iter().zip(&d).filter(|(p, _)| interior(p)) {
            assert!(v.abs() < 1e-9, "linear density at {p:?}: {v}");
        }
        let c = 2.0e4; // kg/m^5: +5 % of ρ₀ at the block's corners
        let quad: Vec<f64> = x
            .iter()
            .map(|p| 1540.0 + c * p.iter().map(|&q| (q - centre).powi(2)).sum::<f64>())
            .collect();
        let (d, dhc) = diffusion_only(&x, &quad, dx, true);
        let want = dhc * 6.0 * c;
        let mut seen = 0;
        for (p, v) in x.iter().zip(&d).filter(|(p, _)| interior(p)) {
            assert!((v - want).abs() < 0.05 * want, "at {p:?}: {v} vs {want}");
            seen += 1;
        }
        assert!(seen >= 64, "{seen} interior particles");
    }

    /// The term moves density between neighbours and never creates any: Σ V_i dρ_i/dt = 0
    /// for an arbitrary (jittered, random) state; a denser particle loses, its neighbours
    /// gain; and with the effect off nothing changes.
    #[test]
    fn density_diffusion_conserves_sum_of_volume_times_density_rate() {
        let dx = 0.01;
        let mut u = uniform(0x2545_f491_4f6c_dd1d);
        let x: Vec<[f64; 3]> = cube(8, dx)
            .iter()
            .map(|p| std::array::from_fn(|k| p[k] + 0.3 * dx * u()))
            .collect();
        let mut rho: Vec<f64> = x.iter().map(|_| 1540.0 * (1.0 + 0.2 * u())).collect();
        let (d, _) = diffusion_only(&x, &rho, dx, true);
        let (vd, vd_abs) = d.iter().fold((0.0, 0.0), |(a, b), v| {
            (a + v * dx.powi(3), b + (v * dx.powi(3)).abs())
        });
        assert!(
            vd_abs > 0.0 && vd.abs() <= 1e-12 * vd_abs,
            "{vd} vs {vd_abs}"
        );
        let (off, _) = diffusion_only(&x, &rho, dx, false);
        assert!(off.iter().all(|&v| v == 0.0));
        // A bump in the middle of a uniform block.
        rho.iter_mut().for_each(|r| *r = 1540.0);
        let mid = 4 * 64 + 4 * 8 + 4;
        rho[mid] = 1700.0;
        let (d, _) = diffusion_only(&x, &rho, dx, true);
        assert!(d[mid] < 0.0);
        for nb in [mid - 1, mid + 1, mid - 8, mid + 8, mid - 64, mid + 64] {
            assert!(d[nb] > 0.0, "neighbour {nb}: {}", d[nb]);
        }
    }
}
