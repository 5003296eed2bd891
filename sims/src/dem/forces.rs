//! Contact forces: one parallel pass over the pair list (each pair's force written to its
//! own slot, its tangential spring updated in place), then one parallel gather per grain
//! (its pair slots in a fixed order, plus floor, cylinder and gravity). No float reduction
//! depends on scheduling, so results are bitwise identical for any thread count.
//!
//! `ROT` (some contact can exert a torque) and `HIST` (tangential springs on) are chosen
//! once per step, so an effect that is off costs no branch in the loops.

use super::contact::{tangential_torque, ContactForce, ContactKinematics, ContactLaw};
use super::grains::Grains;
use super::pairs::PairList;
use super::vec3::{add, cross, dot, scale, sub, V3};
use crate::walls::{cylinder_gap, floor_gap, Cylinder};
use rayon::prelude::*;

/// Per-pair result: force on i and torques on i and j.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairOut {
    pub force: V3,
    pub torque_i: V3,
    pub torque_j: V3,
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

/// Grain–grain pass.
pub fn pair_pass<const ROT: bool, const HIST: bool>(
    g: &Grains,
    pairs: &mut PairList,
    out: &mut Vec<PairOut>,
    law: &ContactLaw,
    dt: f64,
) {
    out.resize(pairs.len(), PairOut::default());
    let (pi, pj) = (&pairs.pair_i, &pairs.pair_j);
    let kernel = |k: usize, o: &mut PairOut, h: &mut V3| {
        let (i, j) = (pi[k] as usize, pj[k] as usize);
        let d = sub(g.pos[j], g.pos[i]);
        let dist2 = dot(d, d);
        let (ri, rj) = (g.radius[i], g.radius[j]);
        let rs = ri + rj;
        if dist2 >= rs * rs {
            *o = PairOut::default();
            *h = [0.0; 3]; // the contact opened: its history is dropped
            return;
        }
        let dist = dist2.sqrt();
        let n = scale(d, 1.0 / dist);
        let mut v_rel = sub(g.vel[i], g.vel[j]);
        let mut w_rel = [0.0; 3];
        let mut inv_i_sum = 0.0;
        if ROT {
            let (wi, wj) = (g.omega[i], g.omega[j]);
            v_rel = add(v_rel, cross(add(scale(wi, ri), scale(wj, rj)), n));
            w_rel = sub(wi, wj);
            inv_i_sum = g.inv_inertia[i] + g.inv_inertia[j];
        }
        let c = ContactKinematics {
            n,
            overlap: rs - dist,
            v_rel,
            w_rel,
            m_eff: 1.0 / (g.inv_mass[i] + g.inv_mass[j]),
            r_eff: ri * rj / rs,
            inv_i_sum,
        };
        let f: ContactForce = law.evaluate(&c, dt, h);
        o.force = f.force;
        if ROT {
            o.torque_i = add(tangential_torque(ri, n, f.tangential), f.rolling_torque);
            o.torque_j = sub(tangential_torque(rj, n, f.tangential), f.rolling_torque);
        }
    };
    if HIST {
        out.par_iter_mut()
            .zip(pairs.history.par_iter_mut())
            .enumerate()
            .for_each(|(k, (o, h))| kernel(k, o, h));
    } else {
        out.par_iter_mut().enumerate().for_each(|(k, o)| {
            let mut h = [0.0; 3];
            kernel(k, o, &mut h)
        });
    }
}

/// One wall contact of grain i: `n` from the centre towards the wall, wall velocity `v_w`.
#[inline]
#[allow(clippy::too_many_arguments)]
fn wall_contact<const ROT: bool>(
    law: &ContactLaw,
    g: &Grains,
    i: usize,
    n: V3,
    overlap: f64,
    v_w: V3,
    dt: f64,
    h: &mut V3,
) -> (V3, V3) {
    let r = g.radius[i];
    let mut v_rel = sub(g.vel[i], v_w);
    let mut w = [0.0; 3];
    let mut inv_i_sum = 0.0;
    if ROT {
        w = g.omega[i];
        v_rel = add(v_rel, cross(scale(w, r), n));
        inv_i_sum = g.inv_inertia[i];
    }
    let c = ContactKinematics {
        n,
        overlap,
        v_rel,
        w_rel: w,
        m_eff: g.mass[i],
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

/// Gather: total force (and torque) on every grain; returns wall statistics.
///
/// `wall_hist[i]` holds grain i's floor and cylinder tangential springs (empty unless
/// `HIST`); `flags` is per-grain scratch (bit 0: touches the cylinder, bit 1: escaped).
#[allow(clippy::too_many_arguments)]
pub fn gather<const ROT: bool, const HIST: bool>(
    g: &mut Grains,
    pairs: &PairList,
    out: &[PairOut],
    laws: &Laws,
    wall: &Cylinder,
    t: f64,
    dt: f64,
    gravity: V3,
    wall_hist: &mut [[V3; 2]],
    flags: &mut Vec<u8>,
) -> WallStats {
    flags.resize(g.len(), 0);
    let r_w = wall.radius_at(t);
    let u_r = wall.radial_speed();
    let present = wall.is_present();
    let mut force = std::mem::take(&mut g.force);
    let mut torque = std::mem::take(&mut g.torque);
    let grains = &*g;
    let body = |i: usize, fi: &mut V3, ti: &mut V3, fl: &mut u8, wh: &mut [V3; 2]| {
        let m = grains.mass[i];
        let mut f = [gravity[0] * m, gravity[1] * m, gravity[2] * m];
        let mut tq = [0.0; 3];
        // Pairs (i, j): + force on i; pairs (j', i): − force, in ascending pair order.
        for o in &out[pairs.row_start[i] as usize..pairs.row_start[i + 1] as usize] {
            f = add(f, o.force);
            if ROT {
                tq = add(tq, o.torque_i);
            }
        }
        for &k in &pairs.t_pairs[pairs.t_off[i] as usize..pairs.t_off[i + 1] as usize] {
            let o = &out[k as usize];
            f = sub(f, o.force);
            if ROT {
                tq = add(tq, o.torque_j);
            }
        }
        let p = grains.pos[i];
        let r = grains.radius[i];
        let mut flag = 0u8;
        // Cheap analytic pre-checks; the gaps themselves come from parry.
        if p[2] < r {
            let gap = floor_gap(p);
            flag |= ((gap.gap < 0.0) as u8) << 1;
            let nw = scale(gap.normal, -1.0);
            let (fw, tw) = wall_contact::<ROT>(
                &laws.floor,
                grains,
                i,
                nw,
                r - gap.gap,
                [0.0; 3],
                dt,
                &mut wh[0],
            );
            f = add(f, fw);
            tq = add(tq, tw);
        } else if HIST {
            wh[0] = [0.0; 3];
        }
        let lim = r_w - r;
        if present && (lim <= 0.0 || p[0] * p[0] + p[1] * p[1] > lim * lim) {
            let gap = cylinder_gap(r_w, p);
            flag |= 1 | (((gap.gap < 0.0) as u8) << 1);
            let nw = scale(gap.normal, -1.0);
            let (fw, tw) = wall_contact::<ROT>(
                &laws.cylinder,
                grains,
                i,
                nw,
                r - gap.gap,
                scale(nw, u_r),
                dt,
                &mut wh[1],
            );
            f = add(f, fw);
            tq = add(tq, tw);
        } else if HIST {
            wh[1] = [0.0; 3];
        }
        *fi = f;
        *ti = tq;
        *fl = flag;
    };
    match (ROT, HIST) {
        (true, true) => force
            .par_iter_mut()
            .zip(torque.par_iter_mut())
            .zip(flags.par_iter_mut())
            .zip(wall_hist.par_iter_mut())
            .enumerate()
            .for_each(|(i, (((fi, ti), fl), wh))| body(i, fi, ti, fl, wh)),
        (true, false) => force
            .par_iter_mut()
            .zip(torque.par_iter_mut())
            .zip(flags.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((fi, ti), fl))| body(i, fi, ti, fl, &mut [[0.0; 3]; 2])),
        (false, true) => force
            .par_iter_mut()
            .zip(flags.par_iter_mut())
            .zip(wall_hist.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((fi, fl), wh))| body(i, fi, &mut [0.0; 3], fl, wh)),
        (false, false) => force
            .par_iter_mut()
            .zip(flags.par_iter_mut())
            .enumerate()
            .for_each(|(i, (fi, fl))| body(i, fi, &mut [0.0; 3], fl, &mut [[0.0; 3]; 2])),
    }
    g.force = force;
    g.torque = torque;
    WallStats {
        cylinder_contacts: flags.iter().map(|&f| (f & 1) as u64).sum(),
        escapes: flags.iter().map(|&f| (f >> 1) as u64).sum(),
    }
}
