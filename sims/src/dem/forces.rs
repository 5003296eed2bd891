//! Contact forces, scattered: the grains are cut into contiguous parts
//! ([`super::parts`]); in a first parallel pass each part computes the pairs (i, j) whose
//! j it owns, in (i, j) order, and adds each pair's force straight into the force and
//! torque columns of j and (when it owns i too) of i; a pair whose i is in a lower part
//! leaves its force on i in a small cross buffer. A second parallel pass per part adds
//! its buffered cross results (the tails of its grains' rows), the walls and the closing
//! half kick. Every grain thus sums, in this order: m g, −F over its pairs (i, g) by
//! ascending i, +F over its pairs (g, j) by ascending j, floor, cylinder, whatever the
//! number of parts or threads: the bits do not depend on them.
//!
//! Const generics choose, once per step, what the loops do: `ROT` (some contact can exert
//! a torque), `HIST` (tangential springs on), `TANG` / `ROLL` / `SPRING` (the grain law has
//! springs / a rolling torque / the rolling spring–dashpot), `ETA` (one dashpot coefficient
//! for every pair), `KICK` (the gather also integrates); an effect that is off costs no
//! branch and no memory in the loops.

use super::contact::law::ResolvedLaw;
use super::contact::{
    tangential_torque, ContactKinematics, ContactLaw, RollingModel, TangentialModel,
};
use super::grains::Grains;
use super::pair_batch::{pair_chunk, BatchLaw, Columns, CrossOut, Isa, PairOut, Sink};
use super::pairs::PairList;
use super::parts::Disjoint;
use super::vec3::{add, cross, dot, scale, sub, V3};
use super::verlet::{open_chunk, Ended};
use crate::walls::{cylinder_gap, floor_gap, Cylinder};
use rayon::iter::Either;
use rayon::prelude::*;

/// The three contact kinds' laws and the wall state for one force evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Laws {
    pub grain: ContactLaw,
    pub floor: ContactLaw,
    pub cylinder: ContactLaw,
}

impl Laws {
    fn any(&self, f: impl Fn(&ContactLaw) -> bool) -> bool {
        [self.grain, self.floor, self.cylinder].iter().any(f)
    }

    /// Whether a contact kind has tangential springs (then they are kept per pair and per
    /// wall contact).
    pub fn tangential_springs(&self) -> bool {
        self.any(|c| matches!(c.tangential, TangentialModel::LinearHistory { .. }))
    }

    /// Whether a contact kind has the rolling spring–dashpot (then rolling displacements
    /// are kept per pair and per wall contact).
    pub fn rolling_springs(&self) -> bool {
        self.any(|c| matches!(c.rolling, RollingModel::SpringDashpot { .. }))
    }

    /// Whether any contact kind exerts a torque (then the grains rotate).
    pub fn torques(&self) -> bool {
        self.tangential_springs() || self.any(|c| !matches!(c.rolling, RollingModel::None))
    }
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

/// Grain–grain pass (the first pass): every grain's force column set to m g (and its
/// torque to 0), then every listed pair's force and torque added in, part by part; a
/// cross pair's results for its i go to its slot s of the list's cross buffer instead
/// (`cross_out[s]`, and `cross_roll[s]`, the rolling torque on i, when `ROLL`), for
/// [`gather`] to add. `history[k]` is pair k's tangential spring (read and updated when
/// `TANG`).
#[allow(clippy::too_many_arguments)]
pub fn pair_pass<
    const ROT: bool,
    const TANG: bool,
    const ROLL: bool,
    const ETA: bool,
    const SPRING: bool,
>(
    g: &mut Grains,
    pairs: &mut PairList,
    cross_out: &mut Vec<PairOut>,
    cross_roll: &mut Vec<V3>,
    law: &ResolvedLaw,
    dt: f64,
    gravity: V3,
) {
    // The pair list's indices are all < its grain count (built so); with this check every
    // unchecked column read below is in bounds.
    assert_eq!(
        pairs.grains(),
        g.len(),
        "pair list built for another grain set"
    );
    if TANG {
        assert_eq!(
            pairs.history.len(),
            pairs.len(),
            "tangential springs missing"
        );
    }
    if SPRING {
        assert_eq!(pairs.rolling.len(), pairs.len(), "rolling springs missing");
    }
    let (lay, hist, roll_hist) = pairs.layout_mut();
    let n_cross = lay.cross_base.last().copied().unwrap_or(0) as usize;
    cross_out.resize(n_cross, PairOut::default());
    cross_roll.resize(if ROLL { n_cross } else { 0 }, [0.0; 3]);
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
    let cols = Columns {
        pos,
        vel,
        omega,
        radius,
        inv_mass,
        inv_inertia,
    };
    let mass = &mass[..];
    let (law, eta) = (*law, law.eta.unwrap_or((0.0, 0.0)));
    let batched = ROT && TANG && ETA && !SPRING;
    let isa = Isa::detect();
    let (force, torque) = (Disjoint::new(force), Disjoint::new(torque));
    let hist = Disjoint::new(if TANG { hist } else { &mut [] });
    let roll_hist = Disjoint::new(if SPRING { roll_hist } else { &mut [] });
    let (cross_d, roll_d) = (Disjoint::new(cross_out), Disjoint::new(cross_roll));
    (0..lay.bounds.len() - 1).into_par_iter().for_each(|q| {
        let (lo, hi) = (lay.bounds[q] as usize, lay.bounds[q + 1] as usize);
        let (glo, ghi) = (lay.groups[q] as usize, lay.groups[q + 1] as usize);
        let (clo, chi) = (lay.cross_base[q] as usize, lay.cross_base[q + 1] as usize);
        // SAFETY: part q takes its own grains, its group of pairs and its group's cross
        // slots: disjoint from every other part's (the PairList invariant).
        let (f, t) = unsafe { (force.range(lo, hi), torque.range(lo, hi)) };
        let (h, hr, cr, rr) = unsafe {
            (
                hist.range(glo, ghi),
                roll_hist.range(glo, ghi),
                cross_d.range(clo, chi),
                roll_d.range(clo, chi),
            )
        };
        let mut sink = Sink {
            lo,
            force: f,
            torque: t,
        };
        start_from_gravity(&mut sink, &mass[lo..hi], gravity);
        let part = PartPairs {
            pi: &lay.pair_i[glo..ghi],
            pj: &lay.pair_j[glo..ghi],
            n_cross: chi - clo,
        };
        let cross = CrossOut {
            force: cr,
            roll: rr,
        };
        let law = BatchLaw { law: &law, eta, dt };
        // SAFETY: the pair indices are < g.len() (checked above), the length of every
        // column (ROT: the rotation columns exist, ROLL implies ROT); every j is in part q,
        // so is every i past the group's cross pairs; `cross` has a slot per cross pair.
        unsafe {
            if batched {
                batched_pairs::<ROLL>(isa, law, cols, part, h, &mut sink, cross);
            } else {
                let springs = (h, hr);
                scalar_pairs::<ROT, TANG, ROLL, ETA, SPRING>(
                    law, cols, part, springs, &mut sink, cross,
                );
            }
        }
    });
}

/// One part's group of pairs (`pi[k]`, `pj[k]`): its first `n_cross` pairs have i in a
/// lower part.
#[derive(Clone, Copy)]
struct PartPairs<'a> {
    pi: &'a [u32],
    pj: &'a [u32],
    n_cross: usize,
}

/// A part's grains start the step from their weight m g and no torque.
fn start_from_gravity(sink: &mut Sink<'_>, mass: &[f64], gravity: V3) {
    for (fk, m) in sink.force.iter_mut().zip(mass) {
        *fk = [gravity[0] * m, gravity[1] * m, gravity[2] * m];
    }
    sink.torque.fill([0.0; 3]);
}

/// The paper's law, or it with rolling friction, on the vectorised batches (the same bits
/// as [`scalar_pairs`]): the cross pairs first, their results for i into `cross`.
///
/// # Safety
/// As [`pair_chunk`], for the part's pairs and sink.
unsafe fn batched_pairs<const ROLL: bool>(
    isa: Isa,
    law: BatchLaw<'_>,
    c: Columns<'_>,
    p: PartPairs<'_>,
    h: &mut [V3],
    sink: &mut Sink<'_>,
    cross: CrossOut<'_>,
) {
    let nc = p.n_cross;
    let (hc, hn) = h.split_at_mut(nc);
    let none = CrossOut {
        force: &mut [],
        roll: &mut [],
    };
    // SAFETY: the caller's bounds.
    unsafe {
        pair_chunk::<true, ROLL>(isa, law, c, &p.pi[..nc], &p.pj[..nc], hc, sink, cross);
        pair_chunk::<false, ROLL>(isa, law, c, &p.pi[nc..], &p.pj[nc..], hn, sink, none);
    }
}

/// The part's pairs one by one with the scalar kernel ([`touching_pair`]), in list order:
/// −F (and R_j n × F_t − T_r) onto j, +F (and R_i n × F_t + T_r) onto i, or for a cross
/// pair the results for i into its slot of `cross` (zero for pairs apart).
///
/// # Safety
/// Every pair index below the length of every column of `c` (those of rotation when
/// `ROT`); every j (and every i past the first `p.n_cross` pairs) in the sink's grains;
/// `cross` with a slot per cross pair; the tangential springs (when `TANG`) and rolling
/// displacements (when `SPRING`) with one per pair.
unsafe fn scalar_pairs<
    const ROT: bool,
    const TANG: bool,
    const ROLL: bool,
    const ETA: bool,
    const SPRING: bool,
>(
    law: BatchLaw<'_>,
    c: Columns<'_>,
    p: PartPairs<'_>,
    (h, hr): (&mut [V3], &mut [V3]),
    sink: &mut Sink<'_>,
    cross: CrossOut<'_>,
) {
    let CrossOut {
        force: cr,
        roll: rr,
    } = cross;
    // Stand-ins for the springs of a law without them (never read).
    let (mut h_off, mut hr_off) = ([0.0; 3], [0.0; 3]);
    for (k, (&i, &j)) in p.pi.iter().zip(p.pj).enumerate() {
        let hk = if TANG { &mut h[k] } else { &mut h_off };
        let hrk = if SPRING { &mut hr[k] } else { &mut hr_off };
        let (i, j) = (i as usize, j as usize);
        let is_cross = k < p.n_cross;
        // SAFETY: the caller's bounds on i, j.
        let touching =
            unsafe { touching_pair::<ROT, TANG, ROLL, ETA, SPRING>(law, c, i, j, (hk, hrk)) };
        let Some((fo, nft, rt)) = touching else {
            if is_cross {
                cr[k] = PairOut::default();
                if ROLL {
                    rr[k] = [0.0; 3];
                }
            }
            continue;
        };
        // SAFETY: the caller's bounds: j in the sink's grains, and i unless a cross pair.
        unsafe {
            sink.add_to_j::<ROT, ROLL>(j, (fo, nft, rt), c.radius[j]);
            if is_cross {
                cr[k] = PairOut {
                    force: fo,
                    n_cross_ft: nft,
                };
                if ROLL {
                    rr[k] = rt;
                }
            } else {
                sink.add_to_i::<ROT, ROLL>(i, (fo, nft, rt), c.radius[i]);
            }
        }
    }
}

/// Pair (i, j) by the scalar kernel: `None` when apart (a spring is then dropped), else the
/// force on i, n × F_t and the rolling torque on i. `ETA`: every pair has `law.eta`;
/// otherwise the dashpots come from the pair's reduced mass.
///
/// # Safety
/// i, j below the length of every column of `c` (those of rotation when `ROT`).
#[inline(always)]
unsafe fn touching_pair<
    const ROT: bool,
    const TANG: bool,
    const ROLL: bool,
    const ETA: bool,
    const SPRING: bool,
>(
    law: BatchLaw<'_>,
    c: Columns<'_>,
    i: usize,
    j: usize,
    (h, hr): (&mut V3, &mut V3),
) -> Option<(V3, V3, V3)> {
    // SAFETY: the caller's bounds.
    let at = |col: &[V3], k: usize| unsafe { *col.get_unchecked(k) };
    let at1 = |col: &[f64], k: usize| unsafe { *col.get_unchecked(k) };
    let d = sub(at(c.pos, j), at(c.pos, i));
    let dist2 = dot(d, d);
    let (ri, rj) = (at1(c.radius, i), at1(c.radius, j));
    let rs = ri + rj;
    if dist2 >= rs * rs {
        // The contact opened: its history is dropped.
        if TANG {
            *h = [0.0; 3];
        }
        if SPRING {
            *hr = [0.0; 3];
        }
        return None;
    }
    let dist = dist2.sqrt();
    let n = scale(d, 1.0 / dist);
    let mut v_rel = sub(at(c.vel, i), at(c.vel, j));
    let mut w_rel = [0.0; 3];
    if ROT {
        let (wi, wj) = (at(c.omega, i), at(c.omega, j));
        v_rel = add(v_rel, cross(add(scale(wi, ri), scale(wj, rj)), n));
        w_rel = sub(wi, wj);
    }
    let eta = if ETA {
        law.eta
    } else {
        law.law
            .eta_for(1.0 / (at1(c.inv_mass, i) + at1(c.inv_mass, j)))
    };
    let (r_eff, inv_i_sum) = if ROLL {
        (ri * rj / rs, at1(c.inv_inertia, i) + at1(c.inv_inertia, j))
    } else {
        (0.0, 0.0)
    };
    let (ov, dt) = (rs - dist, law.dt);
    let f = law
        .law
        .evaluate::<TANG, ROLL, SPRING>(n, ov, v_rel, eta, dt, h, hr, w_rel, r_eff, inv_i_sum);
    let nft = if ROT {
        cross(n, f.tangential)
    } else {
        [0.0; 3]
    };
    Some((f.force, nft, f.rolling_torque))
}

/// One wall contact of a grain of radius `r`, mass `m`, 1/I `inv_i`, velocity `v`, spin
/// `w`: `n` from the centre towards the wall, wall velocity `v_w`. Returns force, torque.
#[inline]
#[allow(clippy::too_many_arguments)]
fn wall_contact<const ROT: bool>(
    law: &ResolvedLaw,
    (r, m, inv_i): (f64, f64, f64),
    v: V3,
    w: V3,
    n: V3,
    overlap: f64,
    v_w: V3,
    dt: f64,
    (h, roll): (&mut V3, &mut V3),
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
    let f = law.evaluate_contact(&c, dt, h, roll);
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
    /// Local damping α ([`local_damping`]) of the summed force and torque, `None` when off.
    pub local_damping: Option<f64>,
}

/// Local (non-viscous) damping of one grain's unbalanced force or torque (Cundall 1987, as
/// PFC applies it per degree of freedom; LAMMPS `fix damping/cundall`):
/// F_k − α |F_k| sign(v_k), with sign(0) = 0. It removes energy in proportion to the force,
/// not the speed, so it brakes an accelerating grain and leaves one in equilibrium alone.
#[inline(always)]
pub fn local_damping(f: V3, v: V3, alpha: f64) -> V3 {
    let sign = |x: f64| (x > 0.0) as u8 as f64 - (x < 0.0) as u8 as f64;
    [
        f[0] - alpha * f[0].abs() * sign(v[0]),
        f[1] - alpha * f[1].abs() * sign(v[1]),
        f[2] - alpha * f[2].abs() * sign(v[2]),
    ]
}

/// Everything the gather reads besides the grains.
#[derive(Debug, Clone, Copy)]
pub struct GatherInput<'a> {
    pub pairs: &'a PairList,
    /// The cross pairs' results for their i (the pair pass's cross buffer).
    pub cross: &'a [PairOut],
    /// Rolling torque on i per cross pair (empty unless the grain law rolls).
    pub cross_roll: &'a [V3],
    pub laws: &'a Laws,
    pub wall: &'a Cylinder,
    pub t: f64,
    pub dt: f64,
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

/// Gather (the second pass), part by part: the buffered cross results of the part's
/// grains added to the forces and torques the pair pass left, then floor and cylinder,
/// then the local damping (when on), then (`KICK`) the closing half kick and, into `next`
/// (sized by [`Opened::fit`]), the next step's opening half kick and drift ([`open_chunk`]).
/// Returns the wall statistics and (`KICK`) the next step's largest squared displacement
/// since the pair list was built (else 0). `wall_hist[i]` holds grain i's floor and
/// cylinder tangential springs (empty unless `HIST`), `wall_roll[i]` its rolling
/// displacements (empty unless the rolling spring–dashpot is on).
pub fn gather<const ROT: bool, const HIST: bool, const ROLL: bool, const KICK: bool>(
    g: &mut Grains,
    inp: &GatherInput<'_>,
    (wall_hist, wall_roll): (&mut [[V3; 2]], &mut [[V3; 2]]),
    next: &mut Opened,
) -> (WallStats, f64) {
    let n = g.len();
    let p = inp.pairs;
    assert_eq!(p.grains(), n, "pair list built for another grain set");
    let n_cross = p.cross_base().last().copied().unwrap_or(0) as usize;
    assert_eq!(inp.cross.len(), n_cross, "pair pass not run");
    assert!(
        !ROLL || inp.cross_roll.len() == n_cross,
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
    let omega_factor = inp.kick.omega_factor.filter(|_| KICK && ROT);
    let (h, dt) = (inp.kick.half_dt, inp.dt);
    let (bounds, out_start, out_buf, out_i) = (p.bounds(), p.out_start(), p.out_buf(), p.out_i());
    let (force, vel) = (Disjoint::new(force), Disjoint::new(vel));
    let (torque, omega) = (Disjoint::new(torque), Disjoint::new(omega));
    let spring = !wall_roll.is_empty();
    assert!(
        !spring || (ROT && wall_roll.len() == n),
        "rolling springs missing"
    );
    let wall_hist = Disjoint::new(wall_hist);
    let wall_roll = Disjoint::new(wall_roll);
    // The next state's columns, absent (never touched) unless KICK.
    let nx = Disjoint::new(if KICK { &mut next.pos[..] } else { &mut [] });
    let nv = Disjoint::new(if KICK { &mut next.vel[..] } else { &mut [] });
    let nw = Disjoint::new(if KICK { &mut next.omega[..] } else { &mut [] });
    (0..bounds.len() - 1)
        .into_par_iter()
        .map(|q| {
            let (lo, hi) = (bounds[q] as usize, bounds[q + 1] as usize);
            // SAFETY: part q takes its own grains only, disjoint from every other part's.
            let (f, v, t, w, wh, xn, vn, wn) = unsafe {
                (
                    force.range(lo, hi),
                    vel.range(lo, hi),
                    torque.range(lo, hi),
                    omega.range(lo, hi),
                    (wall_hist.range(lo, hi), wall_roll.range(lo, hi)),
                    nx.range(lo, hi),
                    nv.range(lo, hi),
                    nw.range(lo, hi),
                )
            };
            let cols = ChunkCols {
                pos: &pos[lo..hi],
                radius: &radius[lo..hi],
                mass: &mass[lo..hi],
                inv_mass: &inv_mass[lo..hi],
                inv_i: if ROT { &inv_inertia[lo..hi] } else { &[] },
            };
            // The cross pairs (i in this part, j beyond it), in (i, j) order: the last
            // pairs of their i's rows.
            let (a, b) = (out_start[q] as usize, out_start[q + 1] as usize);
            for (&s, &i) in out_buf[a..b].iter().zip(&out_i[a..b]) {
                let (s, il) = (s as usize, i as usize - lo);
                let o = inp.cross[s];
                f[il] = add(f[il], o.force);
                if ROT {
                    let mut tp = scale(o.n_cross_ft, cols.radius[il]);
                    if ROLL {
                        tp = add(tp, inp.cross_roll[s]);
                    }
                    t[il] = add(t[il], tp);
                }
            }
            // Dispatched per part: no per-grain test of an effect that is off.
            let s = match (inp.kick.local_damping.is_some(), spring) {
                (false, false) => {
                    gather_chunk::<ROT, HIST, KICK, false, false>(inp, cols, f, v, t, w, wh)
                }
                (true, false) => {
                    gather_chunk::<ROT, HIST, KICK, true, false>(inp, cols, f, v, t, w, wh)
                }
                (false, true) => {
                    gather_chunk::<ROT, HIST, KICK, false, true>(inp, cols, f, v, t, w, wh)
                }
                (true, true) => {
                    gather_chunk::<ROT, HIST, KICK, true, true>(inp, cols, f, v, t, w, wh)
                }
            };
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
    pos: &'a [V3],
    radius: &'a [f64],
    mass: &'a [f64],
    inv_mass: &'a [f64],
    /// Empty unless `ROT`.
    inv_i: &'a [f64],
}

/// Walls, local damping (`DAMP`) and kick for one part's grains: `f`, `v` (and `t`, `w` when
/// `ROT`; `wh`, the wall springs, when `HIST`, and the wall rolling displacements when
/// `SPRING`) are that part's columns, `f` and `t` holding the grains' pair
/// sums. The damping reads the velocities the forces were evaluated at (the half step, as
/// LAMMPS's `post_force` does), and the damped force is the one kept for the next step's
/// opening half kick.
#[allow(clippy::too_many_arguments)]
fn gather_chunk<
    const ROT: bool,
    const HIST: bool,
    const KICK: bool,
    const DAMP: bool,
    const SPRING: bool,
>(
    inp: &GatherInput<'_>,
    c: ChunkCols<'_>,
    f: &mut [V3],
    v: &mut [V3],
    t: &mut [V3],
    w: &mut [V3],
    (wh, wr): (&mut [[V3; 2]], &mut [[V3; 2]]),
) -> WallStats {
    let len = f.len();
    // Equal lengths up front let the compiler drop the bounds checks in the loop.
    assert!(v.len() == len && c.pos.len() == len && c.radius.len() == len);
    assert!(c.mass.len() == len && c.inv_mass.len() == len);
    assert!(!ROT || (t.len() == len && w.len() == len && c.inv_i.len() == len));
    assert!(!HIST || wh.len() == len);
    assert!(!SPRING || wr.len() == len);
    let dt = inp.dt;
    let floor = ResolvedLaw::new(&inp.laws.floor, dt, None);
    let cylinder = ResolvedLaw::new(&inp.laws.cylinder, dt, None);
    let r_w = inp.wall.radius_at(inp.t);
    let u_r = inp.wall.radial_speed();
    let present = inp.wall.is_present();
    let alpha = inp.kick.local_damping.unwrap_or(0.0);
    let mut stats = WallStats::default();
    // Stand-ins for the wall springs when they are off (never read).
    let (mut wh_off, mut wr_off) = ([[0.0; 3]; 2], [[0.0; 3]; 2]);
    for k in 0..len {
        let (m, r) = (c.mass[k], c.radius[k]);
        let mut fi = f[k];
        let mut tq = if ROT { t[k] } else { [0.0; 3] };
        let x = c.pos[k];
        let ii = if ROT { c.inv_i[k] } else { 0.0 };
        let props = (r, m, ii);
        let (vi, wi) = (v[k], if ROT { w[k] } else { [0.0; 3] });
        let whk = if HIST { &mut wh[k] } else { &mut wh_off };
        let wrk = if SPRING { &mut wr[k] } else { &mut wr_off };
        // Beyond the floor or the cylinder (counted once).
        let mut escaped = false;
        // Cheap analytic pre-checks; the gaps themselves come from parry.
        if x[2] < r {
            let gap = floor_gap(x);
            escaped |= gap.gap < 0.0;
            let nw = scale(gap.normal, -1.0);
            let (fw, tw) = wall_contact::<ROT>(
                &floor,
                props,
                vi,
                wi,
                nw,
                r - gap.gap,
                [0.0; 3],
                dt,
                (&mut whk[0], &mut wrk[0]),
            );
            fi = add(fi, fw);
            tq = add(tq, tw);
        } else {
            if HIST {
                whk[0] = [0.0; 3];
            }
            if SPRING {
                wrk[0] = [0.0; 3];
            }
        }
        let lim = r_w - r;
        if present && (lim <= 0.0 || x[0] * x[0] + x[1] * x[1] > lim * lim) {
            let gap = cylinder_gap(r_w, x);
            stats.cylinder_contacts += 1;
            escaped |= gap.gap < 0.0;
            let nw = scale(gap.normal, -1.0);
            let (fw, tw) = wall_contact::<ROT>(
                &cylinder,
                props,
                vi,
                wi,
                nw,
                r - gap.gap,
                scale(nw, u_r),
                dt,
                (&mut whk[1], &mut wrk[1]),
            );
            fi = add(fi, fw);
            tq = add(tq, tw);
        } else {
            if HIST {
                whk[1] = [0.0; 3];
            }
            if SPRING {
                wrk[1] = [0.0; 3];
            }
        }
        stats.escapes += escaped as u64;
        if DAMP {
            fi = local_damping(fi, vi, alpha);
            if ROT {
                tq = local_damping(tq, wi, alpha);
            }
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::solver::Solver;
    use crate::dem::vec3::norm2;
    use crate::walls::Motion;

    use crate::dem::rng::lcg_symmetric as rng;

    /// 6 × 6 × 8 grains of diameter ~1 mm on a jittered lattice 0.97 mm apart (every
    /// neighbour overlaps), the bottom layer on the floor, the outer ones pressed into a
    /// cylinder of radius 3 mm, with random velocities and spins.
    fn packing(polydisperse: bool) -> Grains {
        let (mut pos, mut radius) = (Vec::new(), Vec::new());
        let mut s = 5u64;
        for z in 0..8 {
            for y in 0..6 {
                for x in 0..6 {
                    let j = [rng(&mut s), rng(&mut s), rng(&mut s)];
                    let c = |k: usize, j: f64| (k as f64 - 2.5) * 0.97e-3 + 2e-5 * j;
                    pos.push([
                        c(x, j[0]),
                        c(y, j[1]),
                        0.49e-3 + z as f64 * 0.97e-3 + 2e-5 * j[2],
                    ]);
                    radius.push(if polydisperse {
                        0.5e-3 * (1.0 + 0.03 * rng(&mut s))
                    } else {
                        0.5e-3
                    });
                }
            }
        }
        let mut g = Grains::new(pos, radius, 2500.0, true);
        for (v, w) in g.vel.iter_mut().zip(&mut g.omega) {
            *v = [0.05 * rng(&mut s), 0.05 * rng(&mut s), 0.05 * rng(&mut s)];
            *w = [50.0 * rng(&mut s), 50.0 * rng(&mut s), 50.0 * rng(&mut s)];
        }
        g
    }

    impl Laws {
        fn everywhere(law: ContactLaw) -> Self {
            Self {
                grain: law,
                floor: law,
                cylinder: law,
            }
        }
    }

    /// The packing's cylinder, r = 3 mm, moving out at `u_r` [m/s].
    fn packing_cylinder(u_r: f64) -> Cylinder {
        Cylinder {
            r0_m: 3.0e-3,
            motion: Motion::Radial { u_r_m_per_s: u_r },
        }
    }

    fn law(rolling: RollingModel) -> ContactLaw {
        crate::dem::contact::test_paper_law(rolling)
    }

    /// The forces and torques of a first evaluation (all springs zero), by an independent
    /// sequential loop: every pair i < j in (i, j) order, found by brute force and evaluated
    /// with the general `ContactLaw::evaluate`, added onto m g (+F at i, −F at j), then
    /// floor and cylinder.
    fn reference(g: &Grains, laws: &Laws, wall: &Cylinder, gravity: V3, dt: f64) -> Vec<u64> {
        let n = g.len();
        let mut f: Vec<V3> = g.mass.iter().map(|m| scale(gravity, *m)).collect();
        let mut t = vec![[0.0; 3]; n];
        for i in 0..n {
            for j in i + 1..n {
                let d = sub(g.pos[j], g.pos[i]);
                let (ri, rj) = (g.radius[i], g.radius[j]);
                let dist = dot(d, d).sqrt();
                if dist >= ri + rj {
                    continue;
                }
                let n = scale(d, 1.0 / dist);
                let ws = add(scale(g.omega[i], ri), scale(g.omega[j], rj));
                let c = ContactKinematics {
                    n,
                    overlap: ri + rj - dist,
                    v_rel: add(sub(g.vel[i], g.vel[j]), cross(ws, n)),
                    w_rel: sub(g.omega[i], g.omega[j]),
                    m_eff: 1.0 / (g.inv_mass[i] + g.inv_mass[j]),
                    r_eff: ri * rj / (ri + rj),
                    inv_i_sum: g.inv_inertia[i] + g.inv_inertia[j],
                };
                let r = laws.grain.evaluate(&c, dt, &mut [0.0; 3], &mut [0.0; 3]);
                let nft = cross(n, r.tangential);
                f[i] = add(f[i], r.force);
                f[j] = sub(f[j], r.force);
                t[i] = add(t[i], add(scale(nft, ri), r.rolling_torque));
                t[j] = add(t[j], sub(scale(nft, rj), r.rolling_torque));
            }
        }
        let r_w = wall.radius_at(0.0);
        for k in 0..n {
            let (x, r) = (g.pos[k], g.radius[k]);
            let props = (r, g.mass[k], g.inv_inertia[k]);
            // The gather's contact tests (centre below r; beyond r_w − r from the axis).
            if x[2] < r {
                let gap = floor_gap(x);
                let nw = scale(gap.normal, -1.0);
                let (fw, tw) = wall_contact::<true>(
                    &ResolvedLaw::new(&laws.floor, dt, None),
                    props,
                    g.vel[k],
                    g.omega[k],
                    nw,
                    r - gap.gap,
                    [0.0; 3],
                    dt,
                    (&mut [0.0; 3], &mut [0.0; 3]),
                );
                f[k] = add(f[k], fw);
                t[k] = add(t[k], tw);
            }
            if x[0] * x[0] + x[1] * x[1] > (r_w - r) * (r_w - r) {
                let gap = cylinder_gap(r_w, x);
                let nw = scale(gap.normal, -1.0);
                let (fw, tw) = wall_contact::<true>(
                    &ResolvedLaw::new(&laws.cylinder, dt, None),
                    props,
                    g.vel[k],
                    g.omega[k],
                    nw,
                    r - gap.gap,
                    scale(nw, 0.0),
                    dt,
                    (&mut [0.0; 3], &mut [0.0; 3]),
                );
                f[k] = add(f[k], fw);
                t[k] = add(t[k], tw);
            }
        }
        f.iter().chain(&t).flatten().map(|x| x.to_bits()).collect()
    }

    /// The scattered sums of the solver, cut into 1, 3 and 4 parts (on as many threads),
    /// equal the sequential reference bit for bit: the paper's law on equal grains (the
    /// vectorised batches), unequal grains (the scalar kernel), the rolling torque and the
    /// rolling spring–dashpot (the scalar kernel).
    #[test]
    fn scattered_forces_equal_a_sequential_pair_loop_bit_for_bit() {
        let wall = Cylinder {
            r0_m: 3.0e-3,
            motion: Motion::Radial { u_r_m_per_s: 0.0 },
        };
        let (gravity, dt) = ([0.0, 0.0, -9.81], 1e-7);
        let torque = RollingModel::ConstantTorque { mu_r: 0.1 };
        let spring = RollingModel::SpringDashpot {
            mu_r: 0.1,
            k_r: 1.45e4,
            beta_r: 1.0,
        };
        let none = RollingModel::None;
        for (poly, rolling) in [
            (false, none),
            (true, none),
            (false, torque),
            (false, spring),
        ] {
            let g = packing(poly);
            let laws = Laws {
                grain: law(rolling),
                floor: law(rolling),
                cylinder: law(none),
            };
            let want = reference(&g, &laws, &wall, gravity, dt);
            // The packing has many contacts, floor and cylinder ones among them.
            let walls = (0..g.len())
                .filter(|&k| {
                    g.pos[k][2] < g.radius[k] || cylinder_gap(wall.r0_m, g.pos[k]).gap < g.radius[k]
                })
                .count();
            assert!(walls > 100, "{walls} wall contacts");
            for threads in [1, 3, 4] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let s = pool
                    .install(|| Solver::new(g.clone(), laws, wall, gravity, dt, 1e-4, None, false));
                assert_eq!(s.pairs.parts(), threads);
                let cross = s.pairs.cross_base().last().copied().unwrap_or(0);
                assert!(threads == 1 || cross > 20, "{cross} cross pairs");
                let h = s.grains();
                let got: Vec<u64> = h
                    .force
                    .iter()
                    .chain(&h.torque)
                    .flatten()
                    .map(|x| x.to_bits())
                    .collect();
                assert!(
                    got == want,
                    "poly {poly} rolling {rolling:?}, {threads} parts differ from the reference"
                );
            }
        }
    }

    /// The rolling spring stores what its torque takes: frictionless grains (no tangential
    /// force, so only the rolling torque changes ω) with random spins and undamped springs
    /// below their cap conserve kinetic + rotational + elastic energy, ½ k_r |ξ|² included,
    /// to second order in dt (velocity Verlet), while the spins change markedly. A torque of
    /// the wrong sign or a displacement not carried between steps would not conserve it.
    #[test]
    fn the_rolling_spring_conserves_energy_without_dashpots() {
        let law = ContactLaw {
            normal: crate::dem::contact::NormalModel::Linear { k_n: 1.45e4 },
            damping: crate::dem::contact::DampingModel::None,
            tangential: crate::dem::contact::TangentialModel::None,
            rolling: RollingModel::SpringDashpot {
                mu_r: 1.0,
                k_r: 1.45e4,
                beta_r: 0.0,
            },
        };
        let (laws, wall) = (Laws::everywhere(law), packing_cylinder(0.0));
        let drift = |dt: f64, steps: usize| {
            let g = packing(false);
            let spin0: f64 = g.omega.iter().map(|w| norm2(*w).sqrt()).sum();
            let mut s = Solver::new(g, laws, wall, [0.0; 3], dt, 1e-4, None, true);
            for _ in 0..steps {
                s.step().unwrap();
            }
            let spin: f64 = s.grains().omega.iter().map(|w| norm2(*w).sqrt()).sum();
            assert!((spin / spin0 - 1.0).abs() > 0.1, "spins barely changed");
            assert!(s.pairs.rolling.iter().any(|x| norm2(*x) > 0.0));
            let l = s.ledger.unwrap();
            l.max_drift_j / l.initial_j
        };
        let (e1, e2) = (drift(2e-8, 4000), drift(4e-8, 2000));
        assert!(e1 < 1e-5, "drift {e1:e}");
        assert!(e2 / e1 > 2.5 && e2 / e1 < 6.0, "order: {e1:e} {e2:e}");
    }

    /// The rolling displacements travel with the checkpoint: grains with tangential
    /// friction and the rolling spring–dashpot, saved after 200 steps and loaded into a fresh
    /// solver, continue to the bits of a solver that never stopped. The displacements are
    /// loaded at save time and matter: zeroed after the load, the run takes other bits.
    #[test]
    fn a_checkpoint_carries_the_rolling_displacements() {
        use crate::dem::solver_state;
        use crate::output::checkpoint::{CheckpointReader, CheckpointWriter};
        let sds = RollingModel::SpringDashpot {
            mu_r: 0.1,
            k_r: 1.45e4,
            beta_r: 1.0,
        };
        let law = crate::dem::contact::test_paper_law(sds);
        let (laws, wall) = (Laws::everywhere(law), packing_cylinder(0.01));
        let fresh = || {
            Solver::new(
                packing(true),
                laws,
                wall,
                [0.0, 0.0, -9.81],
                1e-7,
                1e-4,
                None,
                false,
            )
        };
        let bits = |s: &Solver| -> Vec<u64> {
            let g = s.grains();
            g.pos
                .iter()
                .chain(&g.vel)
                .chain(&g.omega)
                .flatten()
                .map(|x| x.to_bits())
                .collect()
        };
        let mut a = fresh();
        for _ in 0..200 {
            a.step().unwrap();
        }
        assert!(a.pairs.rolling.iter().filter(|x| norm2(**x) > 0.0).count() > 100);
        assert!(a.wall_roll.iter().flatten().any(|x| norm2(*x) > 0.0));
        let mut w = CheckpointWriter::new();
        solver_state::save(&a, &mut w);
        let file = w.finish(1, 200);
        for _ in 0..200 {
            a.step().unwrap();
        }
        let resumed = |zero: bool| {
            let mut b = fresh();
            solver_state::load(&mut b, &mut CheckpointReader::open(&file, 1).unwrap()).unwrap();
            if zero {
                b.pairs.rolling.fill([0.0; 3]);
                b.wall_roll.fill([[0.0; 3]; 2]);
            }
            for _ in 0..200 {
                b.step().unwrap();
            }
            bits(&b)
        };
        assert!(bits(&a) == resumed(false), "the resumed run differs");
        assert!(
            bits(&a) != resumed(true),
            "the displacements changed nothing"
        );
    }
}
