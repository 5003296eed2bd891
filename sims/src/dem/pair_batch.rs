//! The pair pass of the grain laws with tangential springs, a Coulomb limit and one dashpot
//! coefficient for every pair (the paper's law; with `ROLL` also the constant rolling
//! torque of [`ResolvedLaw::evaluate`]) on batches of touching pairs in structure-of-arrays
//! form, so that the compiler vectorises the contact arithmetic across pairs; where the
//! CPU has AVX2 or AVX-512 the same code is compiled for those as well.
//!
//! Each lane does the operations of [`ResolvedLaw::evaluate`] in the same order; its two
//! conditionals become selects between values that are both computed, which picks the same
//! bits (no fused multiply–add is ever formed: Rust does not contract), so the results are
//! bitwise those of the scalar kernel on every CPU (tested below).

use super::contact::law::ResolvedLaw;
use super::vec3::{add, cross, dot, scale, sub, V3};

/// A cross pair's result for its i: the force on i and n × F_t, from which the second pass
/// forms the torque R_i (n × F_t) on i (the product the first pass forms for j, the same
/// bits as [`super::contact::tangential_torque`]). Zero for pairs not in contact.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairOut {
    pub force: V3,
    pub n_cross_ft: V3,
}

/// Pairs screened per block, whose touching ones form one batch.
pub const BATCH: usize = 128;

/// Inputs of a batch: lane l is one touching pair (i, j).
#[derive(Clone, Copy)]
pub struct BatchIn {
    /// x_j − x_i.
    pub d: [[f64; BATCH]; 3],
    /// |x_j − x_i|².
    pub dist2: [f64; BATCH],
    /// R_i + R_j.
    pub rs: [f64; BATCH],
    /// v_i − v_j.
    pub v: [[f64; BATCH]; 3],
    /// ω_i R_i + ω_j R_j.
    pub ws: [[f64; BATCH]; 3],
    /// Tangential spring before the step.
    pub h: [[f64; BATCH]; 3],
    /// ω_i − ω_j (read with `ROLL` only).
    pub w: [[f64; BATCH]; 3],
    /// R_i R_j / (R_i + R_j) (`ROLL`).
    pub r_eff: [f64; BATCH],
    /// 1/I_i + 1/I_j (`ROLL`).
    pub inv_i: [f64; BATCH],
}

/// Results of a batch.
#[derive(Clone, Copy)]
pub struct BatchOut {
    /// Force on i.
    pub f: [[f64; BATCH]; 3],
    /// n × F_t.
    pub nft: [[f64; BATCH]; 3],
    /// Tangential spring after the step.
    pub h: [[f64; BATCH]; 3],
    /// Rolling torque on i (`ROLL`).
    pub rt: [[f64; BATCH]; 3],
}

impl Default for BatchIn {
    fn default() -> Self {
        // Padding lanes of a partly filled batch compute on these (finite) values.
        Self {
            d: [[1.0; BATCH]; 3],
            dist2: [3.0; BATCH],
            rs: [2.0; BATCH],
            v: [[0.0; BATCH]; 3],
            ws: [[0.0; BATCH]; 3],
            h: [[0.0; BATCH]; 3],
            w: [[0.0; BATCH]; 3],
            r_eff: [1.0; BATCH],
            inv_i: [1.0; BATCH],
        }
    }
}

impl Default for BatchOut {
    fn default() -> Self {
        Self {
            f: [[0.0; BATCH]; 3],
            nft: [[0.0; BATCH]; 3],
            h: [[0.0; BATCH]; 3],
            rt: [[0.0; BATCH]; 3],
        }
    }
}

/// Lane l of the batch: the pair's normal and relative velocity from its columns, as the
/// scalar pair pass forms them, then [`ResolvedLaw::evaluate`]`::<true, ROLL>`.
#[inline(always)]
fn lane<const ROLL: bool>(
    law: &ResolvedLaw,
    eta: (f64, f64),
    dt: f64,
    a: &BatchIn,
    o: &mut BatchOut,
    l: usize,
) {
    let col = |c: &[[f64; BATCH]; 3]| [c[0][l], c[1][l], c[2][l]];
    let dist = a.dist2[l].sqrt();
    let n = scale(col(&a.d), 1.0 / dist);
    // v_rel = (v_i − v_j) + (ω_i R_i + ω_j R_j) × n.
    let v_rel = add(col(&a.v), cross(col(&a.ws), n));
    let mut h = col(&a.h);
    let (w_rel, r_eff, inv_i) = if ROLL {
        (col(&a.w), a.r_eff[l], a.inv_i[l])
    } else {
        ([0.0; 3], 0.0, 0.0)
    };
    let f = law.evaluate::<true, ROLL, false>(
        n,
        a.rs[l] - dist,
        v_rel,
        eta,
        dt,
        &mut h,
        &mut [0.0; 3],
        w_rel,
        r_eff,
        inv_i,
    );
    let nft = cross(n, f.tangential);
    for k in 0..3 {
        o.f[k][l] = f.force[k];
        o.h[k][l] = h[k];
        o.nft[k][l] = nft[k];
        if ROLL {
            o.rt[k][l] = f.rolling_torque[k];
        }
    }
}

/// The constants of a batch: the resolved law, its (η_n, η_t) and the time step.
#[derive(Clone, Copy)]
pub struct BatchLaw<'a> {
    pub law: &'a ResolvedLaw,
    pub eta: (f64, f64),
    pub dt: f64,
}

#[inline(always)]
fn batch_generic<const ROLL: bool>(c: BatchLaw<'_>, a: &BatchIn, o: &mut BatchOut, lanes: usize) {
    for l in 0..lanes.min(BATCH) {
        lane::<ROLL>(c.law, c.eta, c.dt, a, o, l);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn batch_avx2<const ROLL: bool>(c: BatchLaw<'_>, a: &BatchIn, o: &mut BatchOut, lanes: usize) {
    batch_generic::<ROLL>(c, a, o, lanes)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn batch_avx512<const ROLL: bool>(c: BatchLaw<'_>, a: &BatchIn, o: &mut BatchOut, lanes: usize) {
    batch_generic::<ROLL>(c, a, o, lanes)
}

/// Vector width to compile the batch for, chosen once per pass from what the CPU has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    Baseline,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Isa {
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }

    /// All the widths this CPU can run (for the equality test).
    #[cfg(test)]
    pub fn available() -> Vec<Self> {
        let mut v = vec![Isa::Baseline];
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                v.push(Isa::Avx2);
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                v.push(Isa::Avx512);
            }
        }
        v
    }
}

/// Evaluate lanes `0..lanes` of `a` into `o` (more lanes may be computed, up to `BATCH`).
#[inline]
pub fn evaluate_batch<const ROLL: bool>(
    isa: Isa,
    c: BatchLaw<'_>,
    a: &BatchIn,
    o: &mut BatchOut,
    lanes: usize,
) {
    // A whole number of 8-wide vectors: no scalar remainder loop.
    let lanes = lanes.next_multiple_of(8);
    match isa {
        Isa::Baseline => batch_generic::<ROLL>(c, a, o, lanes),
        // SAFETY: `Isa::detect` / `available` return these only where the CPU has them.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { batch_avx2::<ROLL>(c, a, o, lanes) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { batch_avx512::<ROLL>(c, a, o, lanes) },
    }
}

/// Columns the pair pass reads.
#[derive(Clone, Copy)]
pub struct Columns<'a> {
    pub pos: &'a [V3],
    pub vel: &'a [V3],
    pub omega: &'a [V3],
    pub radius: &'a [f64],
    /// 1/m (the scalar pass, for dashpots from each pair's reduced mass).
    pub inv_mass: &'a [f64],
    /// 1/I (read with `ROLL` only).
    pub inv_inertia: &'a [f64],
}

/// Where a part's pair results go: the force and torque columns of its own grains
/// `lo..lo + force.len()`, onto which every pair adds −F (and R_j n × F_t) at j and, unless
/// it is a cross pair (i in a lower part), +F (and R_i n × F_t) at i.
pub struct Sink<'a> {
    pub lo: usize,
    pub force: &'a mut [V3],
    pub torque: &'a mut [V3],
}

impl Sink<'_> {
    /// Grain j's share of pair (i, j): −F, and with `ROT` the torque R_j (n × F_t), less the
    /// rolling torque with `ROLL`.
    ///
    /// # Safety
    /// `j − self.lo` below the sink's length.
    #[inline(always)]
    pub unsafe fn add_to_j<const ROT: bool, const ROLL: bool>(
        &mut self,
        j: usize,
        (f, nft, rt): (V3, V3, V3),
        r_j: f64,
    ) {
        let jl = j - self.lo;
        debug_assert!(jl < self.force.len());
        // SAFETY: the caller's bound (force and torque have one length).
        unsafe {
            let fj = self.force.get_unchecked_mut(jl);
            *fj = sub(*fj, f);
            if ROT {
                let tj = self.torque.get_unchecked_mut(jl);
                let mut tp = scale(nft, r_j);
                if ROLL {
                    tp = sub(tp, rt);
                }
                *tj = add(*tj, tp);
            }
        }
    }

    /// Grain i's share of pair (i, j): +F, and with `ROT` the torque R_i (n × F_t), plus the
    /// rolling torque with `ROLL`.
    ///
    /// # Safety
    /// `i − self.lo` below the sink's length.
    #[inline(always)]
    pub unsafe fn add_to_i<const ROT: bool, const ROLL: bool>(
        &mut self,
        i: usize,
        (f, nft, rt): (V3, V3, V3),
        r_i: f64,
    ) {
        let il = i - self.lo;
        debug_assert!(il < self.force.len());
        // SAFETY: the caller's bound (force and torque have one length).
        unsafe {
            let fi = self.force.get_unchecked_mut(il);
            *fi = add(*fi, f);
            if ROT {
                let ti = self.torque.get_unchecked_mut(il);
                let mut tp = scale(nft, r_i);
                if ROLL {
                    tp = add(tp, rt);
                }
                *ti = add(*ti, tp);
            }
        }
    }
}

/// Where a cross pair's results for its i go: `force[k]` (the force on i and n × F_t) and,
/// with `ROLL`, `roll[k]` (the rolling torque on i); zero for pairs apart.
pub struct CrossOut<'a> {
    pub force: &'a mut [PairOut],
    pub roll: &'a mut [V3],
}

/// Pairs (`pi[k]`, `pj[k]`) with springs `h[k]`, in order, scattered into `sink` (with
/// `ROLL` the rolling torque too: −T_r at j, +T_r at i); with `CROSS` the results for i go
/// to `cross` instead.
///
/// # Safety
/// Every `pi[k]`, `pj[k]` must be below the length of every column of `c` (with `ROLL`,
/// `inv_inertia` included); every `pj[k]` (and, unless `CROSS`, `pi[k]`) in
/// `sink.lo..sink.lo + len` for the length `len` of both sink columns; with `CROSS`,
/// `cross.force` (and with `ROLL` `cross.roll`) at least as long as `pi`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn pair_chunk<const CROSS: bool, const ROLL: bool>(
    isa: Isa,
    law: BatchLaw<'_>,
    c: Columns<'_>,
    pi: &[u32],
    pj: &[u32],
    h: &mut [V3],
    sink: &mut Sink<'_>,
    cross: CrossOut<'_>,
) {
    SCRATCH.with_borrow_mut(|sc| {
        // SAFETY: the caller's bounds.
        unsafe { pair_chunk_in::<CROSS, ROLL>(sc, isa, law, c, pi, pj, h, sink, cross) }
    })
}

/// One thread's batch buffers (32 KiB), filled once and then reused: zeroing them for
/// every chunk cost a tenth of the step. Padding lanes of a partly filled batch compute on
/// whatever an earlier batch left there (finite values, the results are not read), so the
/// results do not depend on what ran before on the thread.
struct Scratch {
    a: BatchIn,
    b: BatchOut,
    slot: [u32; BATCH],
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Box<Scratch>> = std::cell::RefCell::new(Box::new(Scratch {
        a: BatchIn::default(),
        b: BatchOut::default(),
        slot: [0; BATCH],
    }));
}

/// [`pair_chunk`] on given buffers.
///
/// # Safety
/// As [`pair_chunk`].
#[allow(clippy::too_many_arguments)]
unsafe fn pair_chunk_in<const CROSS: bool, const ROLL: bool>(
    sc: &mut Scratch,
    isa: Isa,
    law: BatchLaw<'_>,
    c: Columns<'_>,
    pi: &[u32],
    pj: &[u32],
    h: &mut [V3],
    sink: &mut Sink<'_>,
    cross: CrossOut<'_>,
) {
    let Scratch { a, b, slot } = sc;
    let CrossOut {
        force: cross,
        roll: cross_roll,
    } = cross;
    assert!(pj.len() == pi.len() && h.len() == pi.len());
    assert!(!CROSS || cross.len() >= pi.len());
    assert!(!(CROSS && ROLL) || cross_roll.len() >= pi.len());
    assert_eq!(sink.force.len(), sink.torque.len());
    // SAFETY: the caller's bound on the pair indices.
    let at = |col: &[V3], k: u32| unsafe { *col.get_unchecked(k as usize) };
    let at1 = |col: &[f64], k: u32| unsafe { *col.get_unchecked(k as usize) };
    for (s, (pi, pj)) in pi.chunks(BATCH).zip(pj.chunks(BATCH)).enumerate() {
        let base = s * BATCH;
        let hb = &mut h[base..base + pi.len()];
        // Pass 1, branch-free (touching or not is unpredictable): every pair's geometry
        // and spring go to lane nt, which only a touching pair keeps; every spring slot
        // gets zeros (a pair apart drops its spring), which the batch overwrites for
        // touching ones (and so do cross slots).
        let mut nt = 0;
        for (k, ((&i, &j), hk)) in pi.iter().zip(pj).zip(hb.iter_mut()).enumerate() {
            let d = sub(at(c.pos, j), at(c.pos, i));
            let dist2 = dot(d, d);
            let rs = at1(c.radius, i) + at1(c.radius, j);
            let q = nt % BATCH; // always nt (< BATCH)
            for x in 0..3 {
                a.d[x][q] = d[x];
                a.h[x][q] = hk[x];
            }
            a.dist2[q] = dist2;
            a.rs[q] = rs;
            slot[q] = k as u32;
            *hk = [0.0; 3];
            if CROSS {
                // SAFETY: base + k < pi.len() <= cross.len() (and, with ROLL,
                // cross_roll.len()) (asserted).
                unsafe {
                    *cross.get_unchecked_mut(base + k) = PairOut::default();
                    if ROLL {
                        *cross_roll.get_unchecked_mut(base + k) = [0.0; 3];
                    }
                }
            }
            nt += (dist2 < rs * rs) as usize;
        }
        // Pass 2: the velocities of the touching pairs, then the batch.
        // SAFETY (here and in the scatter): slot[..nt] was written by this block's pass
        // 1, with indices k < pi.len() = pj.len() = hb.len().
        for (q, &k) in slot[..nt].iter().enumerate() {
            debug_assert!((k as usize) < pi.len());
            let (i, j) = unsafe { (*pi.get_unchecked(k as usize), *pj.get_unchecked(k as usize)) };
            let (ri, rj) = (at1(c.radius, i), at1(c.radius, j));
            let v = sub(at(c.vel, i), at(c.vel, j));
            let (wi, wj) = (at(c.omega, i), at(c.omega, j));
            let ws = add(scale(wi, ri), scale(wj, rj));
            for x in 0..3 {
                a.v[x][q] = v[x];
                a.ws[x][q] = ws[x];
            }
            if ROLL {
                // As the scalar kernel of forces::pair_pass forms them.
                for (aw, wk) in a.w.iter_mut().zip(sub(wi, wj)) {
                    aw[q] = wk;
                }
                a.r_eff[q] = ri * rj / (ri + rj);
                a.inv_i[q] = at1(c.inv_inertia, i) + at1(c.inv_inertia, j);
            }
        }
        evaluate_batch::<ROLL>(isa, law, a, b, nt);
        // Scatter in pair order: the order of the additions onto each grain is the order
        // of the list.
        for (l, &k) in slot[..nt].iter().enumerate() {
            let k = k as usize;
            let f = [b.f[0][l], b.f[1][l], b.f[2][l]];
            let nft = [b.nft[0][l], b.nft[1][l], b.nft[2][l]];
            let rt = [b.rt[0][l], b.rt[1][l], b.rt[2][l]];
            // SAFETY: k < pi.len() (above); j − lo (and i − lo unless CROSS) below the
            // sink's length, and base + k below cross's (the caller's bounds).
            unsafe {
                let (i, j) = (*pi.get_unchecked(k), *pj.get_unchecked(k));
                let (i, j) = (i as usize, j as usize);
                sink.add_to_j::<true, ROLL>(j, (f, nft, rt), at1(c.radius, j as u32));
                if CROSS {
                    *cross.get_unchecked_mut(base + k) = PairOut {
                        force: f,
                        n_cross_ft: nft,
                    };
                    if ROLL {
                        *cross_roll.get_unchecked_mut(base + k) = rt;
                    }
                } else {
                    sink.add_to_i::<true, ROLL>(i, (f, nft, rt), at1(c.radius, i as u32));
                }
                *hb.get_unchecked_mut(k) = [b.h[0][l], b.h[1][l], b.h[2][l]];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::contact::RollingModel;
    use crate::dem::vec3::{cross, norm2};

    use crate::dem::rng::lcg_symmetric as rng;

    /// Every vector width gives, lane by lane, the bits of the scalar `ResolvedLaw::evaluate`
    /// (itself tested against `ContactLaw::evaluate`), in stick, slip, fresh contacts
    /// (zero spring) and tension (F_n < 0); with rolling friction also for ω_rel = 0, a
    /// torque at μ_r R F_n and one at the no-reversal limit ω_rel/(dt Σ1/I).
    #[test]
    fn batch_lanes_match_the_scalar_law_on_every_isa() {
        check_lanes::<false>(RollingModel::None);
        check_lanes::<true>(RollingModel::ConstantTorque { mu_r: 0.1 });
    }

    fn check_lanes<const ROLL: bool>(model: RollingModel) {
        let law = crate::dem::contact::test_paper_law(model);
        let (dt, m_eff) = (1.6e-7, 2.27e-8);
        let p = ResolvedLaw::new(&law, dt, Some(m_eff));
        assert_eq!(p.rolling != crate::dem::contact::law::Rolling::None, ROLL);
        let eta = p.eta.unwrap();
        let bl = BatchLaw { law: &p, eta, dt };
        // Equal grains of R = 1.6e-4 m, m = 2 m_eff, I = 0.4 m R²: R_eff = R/2, Σ1/I = 2/I.
        let (r_eff, inv_i) = (8e-5, 2.0 / (0.4 * 2.0 * m_eff * 1.6e-4 * 1.6e-4));
        let mut s = 11u64;
        let (mut limited, mut capped) = (0, 0);
        for isa in Isa::available() {
            for round in 0..20 {
                let mut a = BatchIn::default();
                let mut b = BatchOut::default();
                let mut want = Vec::new();
                for l in 0..BATCH {
                    let rs = 3.2e-4;
                    let d = [rng(&mut s), rng(&mut s), rng(&mut s)];
                    let len = rs * (1.0 - 1e-3 * (1.0 + rng(&mut s)));
                    let d = scale(d, len / norm2(d).sqrt());
                    let v = scale([rng(&mut s), rng(&mut s), rng(&mut s)], 0.05);
                    let ws = scale([rng(&mut s), rng(&mut s), rng(&mut s)], 1e-2);
                    let hk = match (round + l) % 4 {
                        0 => [0.0; 3],
                        _ => scale([rng(&mut s), rng(&mut s), rng(&mut s)], 2e-3),
                    };
                    // ω_rel: zero, tiny (the no-reversal limit binds) or large.
                    let w = match l % 3 {
                        0 => [0.0; 3],
                        1 => scale([rng(&mut s), rng(&mut s), rng(&mut s)], 1e-6),
                        _ => scale([rng(&mut s), rng(&mut s), rng(&mut s)], 50.0),
                    };
                    for q in 0..3 {
                        a.d[q][l] = d[q];
                        a.v[q][l] = v[q];
                        a.ws[q][l] = ws[q];
                        a.h[q][l] = hk[q];
                        a.w[q][l] = w[q];
                    }
                    a.dist2[l] = dot(d, d);
                    a.rs[l] = rs;
                    a.r_eff[l] = r_eff;
                    a.inv_i[l] = inv_i;
                    // The scalar kernel as forces::pair_pass calls it.
                    let dist = a.dist2[l].sqrt();
                    let n = scale(d, 1.0 / dist);
                    let v_rel = add(v, cross(ws, n));
                    let mut h = hk;
                    let f = p.evaluate::<true, ROLL, false>(
                        n,
                        rs - dist,
                        v_rel,
                        eta,
                        dt,
                        &mut h,
                        &mut [0.0; 3],
                        w,
                        r_eff,
                        inv_i,
                    );
                    if ROLL && norm2(w) > 0.0 {
                        let t = norm2(f.rolling_torque).sqrt();
                        let f_n = p.k_n * (rs - dist);
                        if t < 0.999 * p.mu_r * r_eff * f_n {
                            limited += 1;
                        } else {
                            capped += 1;
                        }
                    }
                    want.push((f.force, cross(n, f.tangential), h, f.rolling_torque));
                }
                evaluate_batch::<ROLL>(isa, bl, &a, &mut b, BATCH);
                let bits = |v: V3| v.map(f64::to_bits);
                for (l, (f, nft, h, rt)) in want.into_iter().enumerate() {
                    let lane = |c: &[[f64; BATCH]; 3]| [c[0][l], c[1][l], c[2][l]];
                    assert_eq!(bits(lane(&b.f)), bits(f), "{isa:?} lane {l}");
                    assert_eq!(bits(lane(&b.nft)), bits(nft), "{isa:?} lane {l}");
                    assert_eq!(bits(lane(&b.h)), bits(h), "{isa:?} lane {l}");
                    if ROLL {
                        assert_eq!(bits(lane(&b.rt)), bits(rt), "{isa:?} lane {l}");
                    }
                }
            }
        }
        // Both branches of the rolling torque were exercised.
        assert!(
            !ROLL || (limited > 100 && capped > 100),
            "{limited} {capped}"
        );
    }
}
