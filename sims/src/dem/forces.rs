//! Contact forces: one parallel pass over the pair list (each pair's force written to its
//! own slot, its tangential spring updated in place), then one parallel gather per grain
//! (its pair slots in a fixed order, plus floor, cylinder and gravity), which also applies
//! the closing half kick of the step. No float reduction depends on scheduling, so results
//! are bitwise identical for any thread count.
//!
//! Const generics choose, once per step, what the loops do: `ROT` (some contact can exert
//! a torque), `HIST` (tangential springs on), `TANG` / `ROLL` (the grain law has springs /
//! a rolling torque), `ETA` (one dashpot coefficient for every pair), `KICK` (the gather
//! also integrates); an effect that is off costs no branch and no memory in the loops.

use super::contact::pair_law::PairLaw;
use super::contact::{tangential_torque, ContactKinematics, ContactLaw};
use super::grains::Grains;
use super::pair_batch::{pair_chunk, Columns, Isa};
use super::pairs::PairList;
use super::vec3::{add, cross, dot, scale, sub, V3};
use super::verlet::{open_chunk, Ended};
use crate::walls::{cylinder_gap, floor_gap, Cylinder};
use rayon::iter::Either;
use rayon::prelude::*;

/// Per-pair result: the force on i and n × F_t, from which the gather forms the torques
/// R_i (n × F_t) on i and R_j (n × F_t) on j (the same product, so the same bits, as
/// [`tangential_torque`]). Zero for pairs not in contact.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairOut {
    pub force: V3,
    pub n_cross_ft: V3,
}

/// The three contact kinds' laws and the wall state for one force evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Laws {
    pub grain: ContactLaw,
    pub floor: ContactLaw,
    pub cylinder: ContactLaw,
}

/// What the gather observed at the walls.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WallStats {
    /// Grains touching the cylinder.
    pub cylinder_contacts: u64,
    /// Grains whose centre lies beyond a wall (escaped through it).
    pub escapes: u64,
}

impl WallStats {
    /// Integer sums: the same for any split of the grains.
    fn merge(self, o: Self) -> Self {
        Self {
            cylinder_contacts: self.cylinder_contacts + o.cylinder_contacts,
            escapes: self.escapes + o.escapes,
        }
    }
}

/// `v` in chunks of `ch`, or `n_chunks` empty slices when the column is absent (its effect
/// is off), so that optional columns zip with the others without allocating.
pub fn chunks_or_empty<T: Send>(
    v: &mut [T],
    ch: usize,
    n_chunks: usize,
) -> impl IndexedParallelIterator<Item = &mut [T]> {
    if v.is_empty() {
        Either::Right((0..n_chunks).into_par_iter().map(|_| <&mut [T]>::default()))
    } else {
        debug_assert_eq!(v.len().div_ceil(ch), n_chunks);
        Either::Left(v.par_chunks_mut(ch))
    }
}

/// Grain–grain pass: `out[k]` (and `rolling[k]`, the rolling torque on i, when `ROLL`) for
/// every listed pair k; `history[k]` is pair k's tangential spring (read when `TANG`);
/// `chunk` pairs per parallel work item (any length gives the same bits).
pub fn pair_pass<const ROT: bool, const TANG: bool, const ROLL: bool, const ETA: bool>(
    g: &Grains,
    pairs: &mut PairList,
    out: &mut Vec<PairOut>,
    rolling: &mut Vec<V3>,
    law: &PairLaw,
    dt: f64,
    chunk: usize,
) {
    let chunk = chunk.max(1);
    let np = pairs.len();
    out.resize(np, PairOut::default());
    rolling.resize(if ROLL { np } else { 0 }, [0.0; 3]);
    // The pair list's indices are all < its grain count (built so); with this check every
    // unchecked column read below is in bounds.
    assert_eq!(
        pairs.grains(),
        g.len(),
        "pair list built for another grain set"
    );
    if TANG {
        assert_eq!(pairs.history.len(), np, "tangential springs missing");
    }
    let n_chunks = np.div_ceil(chunk);
    let eta_const = law.eta.unwrap_or((0.0, 0.0));
    let (pos, vel, radius) = (&g.pos[..], &g.vel[..], &g.radius[..]);
    let (omega, inv_mass, inv_i) = (&g.omega[..], &g.inv_mass[..], &g.inv_inertia[..]);
    let (pi, pj, hist) = pairs.columns_mut();
    if ROT && TANG && !ROLL && ETA {
        // The paper's law: the vectorised batches (the same bits as the kernel below).
        let isa = Isa::detect();
        let cols = Columns {
            pos,
            vel,
            omega,
            radius,
        };
        out.par_chunks_mut(chunk)
            .zip(pi.par_chunks(chunk))
            .zip(pj.par_chunks(chunk))
            .zip(hist.par_chunks_mut(chunk))
            .for_each(|(((o, pi), pj), h)| {
                // SAFETY: the pair indices are < g.len() (checked above), the length of
                // every column (ROT: the rotation columns exist).
                unsafe { pair_chunk(isa, law, eta_const, cols, pi, pj, o, h) }
            });
        return;
    }
    let kernel = |i: usize, j: usize, o: &mut PairOut, h: &mut V3, rt: &mut V3| {
        // SAFETY: i, j < g.len() (the PairList invariant checked above); the rotation
        // columns have the grains' length whenever ROT (and ROLL implies ROT).
        let at = |c: &[V3], k: usize| unsafe { *c.get_unchecked(k) };
        let at1 = |c: &[f64], k: usize| unsafe { *c.get_unchecked(k) };
        let d = sub(at(pos, j), at(pos, i));
        let dist2 = dot(d, d);
        let (ri, rj) = (at1(radius, i), at1(radius, j));
        let rs = ri + rj;
        if dist2 >= rs * rs {
            *o = PairOut::default();
            if TANG {
                *h = [0.0; 3]; // the contact opened: its history is dropped
            }
            if ROLL {
                *rt = [0.0; 3];
            }
            return;
        }
        let dist = dist2.sqrt();
        let n = scale(d, 1.0 / dist);
        let mut v_rel = sub(at(vel, i), at(vel, j));
        let mut w_rel = [0.0; 3];
        if ROT {
            let (wi, wj) = (at(omega, i), at(omega, j));
            v_rel = add(v_rel, cross(add(scale(wi, ri), scale(wj, rj)), n));
            w_rel = sub(wi, wj);
        }
        let m_eff = || 1.0 / (at1(inv_mass, i) + at1(inv_mass, j));
        let eta = if ETA { eta_const } else { law.eta_for(m_eff()) };
        let (r_eff, inv_i_sum) = if ROLL {
            (ri * rj / rs, at1(inv_i, i) + at1(inv_i, j))
        } else {
            (0.0, 0.0)
        };
        let f =
            law.evaluate::<TANG, ROLL>(n, rs - dist, v_rel, eta, dt, h, w_rel, r_eff, inv_i_sum);
        o.force = f.force;
        if ROT {
            o.n_cross_ft = cross(n, f.tangential);
        }
        if ROLL {
            *rt = f.rolling_torque;
        }
    };
    out.par_chunks_mut(chunk)
        .zip(pi.par_chunks(chunk))
        .zip(pj.par_chunks(chunk))
        .zip(chunks_or_empty(
            if TANG { hist } else { &mut [] },
            chunk,
            n_chunks,
        ))
        .zip(chunks_or_empty(rolling, chunk, n_chunks))
        .for_each(|((((o, pi), pj), h), rt)| {
            // Stand-ins for the columns of effects that are off (never read).
            let (mut h_off, mut rt_off) = ([0.0; 3], [0.0; 3]);
            for (k, ((o, &i), &j)) in o.iter_mut().zip(pi).zip(pj).enumerate() {
                let h = if TANG { &mut h[k] } else { &mut h_off };
                let rt = if ROLL { &mut rt[k] } else { &mut rt_off };
                kernel(i as usize, j as usize, o, h, rt);
            }
        });
}

/// One wall contact of a grain of radius `r`, mass `m`, 1/I `inv_i`, velocity `v`, spin
/// `w`: `n` from the centre towards the wall, wall velocity `v_w`. Returns force, torque.
#[inline]
#[allow(clippy::too_many_arguments)]
fn wall_contact<const ROT: bool>(
    law: &ContactLaw,
    (r, m, inv_i): (f64, f64, f64),
    v: V3,
    w: V3,
    n: V3,
    overlap: f64,
    v_w: V3,
    dt: f64,
    h: &mut V3,
) -> (V3, V3) {
    let mut v_rel = sub(v, v_w);
    let mut w_rel = [0.0; 3];
    let mut inv_i_sum = 0.0;
    if ROT {
        w_rel = w;
        v_rel = add(v_rel, cross(scale(w, r), n));
        inv_i_sum = inv_i;
    }
    let c = ContactKinematics {
        n,
        overlap,
        v_rel,
        w_rel,
        m_eff: m,
        r_eff: r,
        inv_i_sum,
    };
    let f = law.evaluate(&c, dt, h);
    let t = if ROT {
        add(tangential_torque(r, n, f.tangential), f.rolling_torque)
    } else {
        [0.0; 3]
    };
    (f.force, t)
}

/// The closing half kick applied by the gather: v ← v + ½dt F/m, ω ← f (ω + ½dt T/I).
#[derive(Debug, Clone, Copy)]
pub struct Kick {
    pub half_dt: f64,
    /// Rotational resistance ω ← f ω (§2.2.2), `None` when off.
    pub omega_factor: Option<f64>,
}

/// Everything the gather reads besides the grains.
#[derive(Debug, Clone, Copy)]
pub struct GatherInput<'a> {
    pub pairs: &'a PairList,
    pub out: &'a [PairOut],
    /// Rolling torque on i per pair (empty unless the grain law rolls).
    pub rolling: &'a [V3],
    pub laws: &'a Laws,
    pub wall: &'a Cylinder,
    pub t: f64,
    pub dt: f64,
    pub gravity: V3,
    pub kick: Kick,
}

/// The next step's opened state: x, v (and ω) after its opening half kick and drift,
/// which the gather computes when it kicks (`KICK`), fused into the same pass over the
/// grains instead of a pass of its own at the start of the next step. `omega` is empty
/// when rotation is off.
#[derive(Debug, Default, Clone)]
pub struct Opened {
    pub pos: Vec<V3>,
    pub vel: Vec<V3>,
    pub omega: Vec<V3>,
}

impl Opened {
    /// Buffers for `n` grains (`rotation`: with an ω column); allocates only when the size
    /// changes.
    pub fn fit(&mut self, n: usize, rotation: bool) {
        self.pos.resize(n, [0.0; 3]);
        self.vel.resize(n, [0.0; 3]);
        self.omega.resize(if rotation { n } else { 0 }, [0.0; 3]);
    }
}

/// Gather: total force (and torque) on every grain, then (`KICK`) the closing half kick
/// and, into `next` (sized by [`Opened::fit`]), the next step's opening half kick and
/// drift ([`open_chunk`]). Returns the wall statistics and (`KICK`) the next step's
/// largest squared displacement since the pair list was built (else 0).
/// `wall_hist[i]` holds grain i's floor and cylinder tangential springs (empty unless
/// `HIST`); `chunk` grains per parallel work item (any length gives the same bits).
pub fn gather<const ROT: bool, const HIST: bool, const ROLL: bool, const KICK: bool>(
    g: &mut Grains,
    inp: &GatherInput<'_>,
    wall_hist: &mut [[V3; 2]],
    next: &mut Opened,
    chunk: usize,
) -> (WallStats, f64) {
    let chunk = chunk.max(1);
    let n = g.len();
    let p = inp.pairs;
    assert_eq!(p.grains(), n, "pair list built for another grain set");
    assert_eq!(inp.out.len(), p.len(), "pair pass not run");
    assert!(
        !ROLL || inp.rolling.len() == p.len(),
        "rolling torques missing"
    );
    let x_ref = p.x_ref();
    if KICK {
        assert!(next.pos.len() == n && next.vel.len() == n && x_ref.len() == n);
        assert_eq!(next.omega.len(), if ROT { n } else { 0 });
    }
    let Grains {
        pos,
        vel,
        force,
        radius,
        mass,
        inv_mass,
        omega,
        torque,
        inv_inertia,
    } = g;
    let n_chunks = n.div_ceil(chunk);
    let omega_factor = inp.kick.omega_factor.filter(|_| KICK && ROT);
    let (h, dt) = (inp.kick.half_dt, inp.dt);
    // The next state's columns, absent (never touched) unless KICK.
    let nx = chunks_or_empty(
        if KICK { &mut next.pos[..] } else { &mut [] },
        chunk,
        n_chunks,
    );
    let nv = chunks_or_empty(
        if KICK { &mut next.vel[..] } else { &mut [] },
        chunk,
        n_chunks,
    );
    let nw = chunks_or_empty(
        if KICK { &mut next.omega[..] } else { &mut [] },
        chunk,
        n_chunks,
    );
    force
        .par_chunks_mut(chunk)
        .zip(vel.par_chunks_mut(chunk))
        .zip(chunks_or_empty(torque, chunk, n_chunks))
        .zip(chunks_or_empty(omega, chunk, n_chunks))
        .zip(chunks_or_empty(wall_hist, chunk, n_chunks))
        .zip(nx.zip(nv).zip(nw))
        .enumerate()
        .map(|(c, (((((f, v), t), w), wh), ((xn, vn), wn)))| {
            let (lo, hi) = (c * chunk, c * chunk + f.len());
            let cols = ChunkCols {
                lo,
                pos: &pos[lo..hi],
                radius: &radius[lo..hi],
                mass: &mass[lo..hi],
                inv_mass: &inv_mass[lo..hi],
                inv_i: if ROT { &inv_inertia[lo..hi] } else { &[] },
            };
            let s = gather_chunk::<ROT, HIST, ROLL, KICK>(inp, cols, f, v, t, w, wh);
            if let Some(fac) = omega_factor {
                for wk in w.iter_mut().flatten() {
                    *wk *= fac;
                }
            }
            let mut d2 = 0.0;
            if KICK {
                // The state at the end of this step stays in `g` for the observers.
                let e = Ended {
                    x: cols.pos,
                    v,
                    w,
                    f,
                    t,
                    im: cols.inv_mass,
                    ii: cols.inv_i,
                    x0: &x_ref[lo..hi],
                };
                d2 = open_chunk((h, dt), e, xn, vn, wn);
            }
            (s, d2)
        })
        .reduce(
            || (WallStats::default(), 0.0),
            |(a, da), (b, db)| (a.merge(b), da.max(db)),
        )
}

/// The read-only columns of grains `lo..lo + pos.len()`.
#[derive(Clone, Copy)]
struct ChunkCols<'a> {
    lo: usize,
    pos: &'a [V3],
    radius: &'a [f64],
    mass: &'a [f64],
    inv_mass: &'a [f64],
    /// Empty unless `ROT`.
    inv_i: &'a [f64],
}

/// The gather for one chunk of grains: `f`, `v` (and `t`, `w` when `ROT`, `wh` when
/// `HIST`) are that chunk's columns.
#[allow(clippy::too_many_arguments)]
fn gather_chunk<const ROT: bool, const HIST: bool, const ROLL: bool, const KICK: bool>(
    inp: &GatherInput<'_>,
    c: ChunkCols<'_>,
    f: &mut [V3],
    v: &mut [V3],
    t: &mut [V3],
    w: &mut [V3],
    wh: &mut [[V3; 2]],
) -> WallStats {
    let len = f.len();
    // Equal lengths up front let the compiler drop the bounds checks in the loop.
    assert!(v.len() == len && c.pos.len() == len && c.radius.len() == len);
    assert!(c.mass.len() == len && c.inv_mass.len() == len);
    assert!(!ROT || (t.len() == len && w.len() == len && c.inv_i.len() == len));
    assert!(!HIST || wh.len() == len);
    let p = inp.pairs;
    let (row_start, t_off, t_pairs) = (p.row_start(), p.t_off(), p.t_pairs());
    assert!(row_start.len() > c.lo + len && t_off.len() > c.lo + len);
    let (out, roll) = (inp.out, inp.rolling);
    let (laws, dt, gravity) = (inp.laws, inp.dt, inp.gravity);
    let r_w = inp.wall.radius_at(inp.t);
    let u_r = inp.wall.radial_speed();
    let present = inp.wall.is_present();
    let mut stats = WallStats::default();
    // Stand-in for the wall springs when they are off (never read).
    let mut wh_off = [[0.0; 3]; 2];
    // Each grain's pair ranges start where the previous grain's end.
    let (mut row_a, mut t_a) = (row_start[c.lo] as usize, t_off[c.lo] as usize);
    for k in 0..len {
        let i = c.lo + k;
        let (m, r) = (c.mass[k], c.radius[k]);
        let mut fi = [gravity[0] * m, gravity[1] * m, gravity[2] * m];
        let mut tq = [0.0; 3];
        // Pairs (i, j): + force on i; pairs (j', i): − force, in ascending pair order.
        // SAFETY: row_start / t_off (checked long enough above) index `out` / `t_pairs`,
        // whose entries index `out` (the PairList invariant; `out` has the list's length).
        let (a, b) = (row_a, row_start[i + 1] as usize);
        row_a = b;
        for (q, o) in (a..b).zip(unsafe { out.get_unchecked(a..b) }) {
            fi = add(fi, o.force);
            if ROT {
                let mut tp = scale(o.n_cross_ft, r);
                if ROLL {
                    tp = add(tp, roll[q]);
                }
                tq = add(tq, tp);
            }
        }
        let (a, b) = (t_a, t_off[i + 1] as usize);
        t_a = b;
        for &q in unsafe { t_pairs.get_unchecked(a..b) } {
            let o = unsafe { out.get_unchecked(q as usize) };
            fi = sub(fi, o.force);
            if ROT {
                let mut tp = scale(o.n_cross_ft, r);
                if ROLL {
                    tp = sub(tp, roll[q as usize]);
                }
                tq = add(tq, tp);
            }
        }
        let x = c.pos[k];
        let ii = if ROT { c.inv_i[k] } else { 0.0 };
        let props = (r, m, ii);
        let (vi, wi) = (v[k], if ROT { w[k] } else { [0.0; 3] });
        let whk = if HIST { &mut wh[k] } else { &mut wh_off };
        // Beyond the floor or the cylinder (counted once).
        let mut escaped = false;
        // Cheap analytic pre-checks; the gaps themselves come from parry.
        if x[2] < r {
            let gap = floor_gap(x);
            escaped |= gap.gap < 0.0;
            let nw = scale(gap.normal, -1.0);
            let (fw, tw) = wall_contact::<ROT>(
                &laws.floor,
                props,
                vi,
                wi,
                nw,
                r - gap.gap,
                [0.0; 3],
                dt,
                &mut whk[0],
            );
            fi = add(fi, fw);
            tq = add(tq, tw);
        } else if HIST {
            whk[0] = [0.0; 3];
        }
        let lim = r_w - r;
        if present && (lim <= 0.0 || x[0] * x[0] + x[1] * x[1] > lim * lim) {
            let gap = cylinder_gap(r_w, x);
            stats.cylinder_contacts += 1;
            escaped |= gap.gap < 0.0;
            let nw = scale(gap.normal, -1.0);
            let (fw, tw) = wall_contact::<ROT>(
                &laws.cylinder,
                props,
                vi,
                wi,
                nw,
                r - gap.gap,
                scale(nw, u_r),
                dt,
                &mut whk[1],
            );
            fi = add(fi, fw);
            tq = add(tq, tw);
        } else if HIST {
            whk[1] = [0.0; 3];
        }
        stats.escapes += escaped as u64;
        f[k] = fi;
        if ROT {
            t[k] = tq;
        }
        if KICK {
            let (h, im) = (inp.kick.half_dt, c.inv_mass[k]);
            for (vk, fk) in v[k].iter_mut().zip(&fi) {
                *vk += h * fk * im;
            }
            if ROT {
                for (wk, tk) in w[k].iter_mut().zip(&tq) {
                    *wk += h * tk * ii;
                }
            }
        }
    }
    stats
}
