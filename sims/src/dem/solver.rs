//! The DEM state and its time step: velocity Verlet (the kick–drift–kick form of LAMMPS's
//! `fix nve/sphere` and PFC's centred scheme, second order), with the rotational
//! resistance of §2.2.2 applied after the step.
//!
//! ```text
//! v ← v + ½dt F/m,  ω ← ω + ½dt T/I          (half kick)
//! x ← x + dt v                                 (drift)
//! pairs rebuilt if a grain moved > skin/2      (neighbours)
//! F, T at t + dt (contacts, walls, gravity)    (forces; dashpots see the half-step velocity)
//! F ← F − α|F| sign(v), T likewise             (local damping, if on)
//! v ← v + ½dt F/m,  ω ← ω + ½dt T/I          (half kick)
//! ω ← f ω                                      (rotational resistance, if on)
//! ```
//!
//! The first two lines only depend on each grain's own state, so the gather that ends a
//! step also makes them for the next one, into a second set of columns (the state at the
//! end of the step stays readable): a step is then two parallel passes, not three.

use super::chunks::Chunks;
use super::contact::law::{ResolvedLaw, Rolling};
use super::contact::ContactLaw;
use super::forces::{
    chunks_or_empty, gather, pair_pass, GatherInput, Kick, Laws, Opened, WallStats,
};
use super::grains::Grains;
use super::pair_batch::PairOut;
use super::pairs::PairList;
use super::vec3::{dot, norm2, sub, V3};
use super::verlet::{open_chunk, Ended};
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

/// The terms the force passes are compiled with, fixed when the solver is built: one
/// variant per combination that occurs, so that the dispatch to the monomorphised passes is
/// exhaustive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Terms {
    /// No contact kind exerts a torque: central forces only, and the grains carry no ω.
    Central,
    /// The grains rotate.
    Spinning {
        /// Some contact kind has tangential springs (kept per pair and per wall contact).
        history: bool,
        /// The grain–grain law's tangential force and rolling torque.
        tangential: bool,
        rolling: Rolling,
    },
}

impl Terms {
    /// The terms of `laws` (`grain`: their grain–grain law resolved) on grains that rotate or
    /// not. Grains without rotation columns under a law that exerts a torque are refused:
    /// build them with [`Laws::torques`].
    fn new(rotation: bool, laws: &Laws, grain: &ResolvedLaw) -> Self {
        assert!(
            rotation || !laws.torques(),
            "the contact laws exert torques on grains built without rotation"
        );
        if rotation {
            Self::Spinning {
                history: laws.tangential_springs(),
                tangential: grain.tangential,
                rolling: grain.rolling,
            }
        } else {
            Self::Central
        }
    }

    fn history(self) -> bool {
        matches!(self, Self::Spinning { history: true, .. })
    }
}

#[derive(Debug)]
pub struct Solver {
    /// The state at the end of the last step (read with [`Self::grains`]; changed only
    /// through [`Self::grains_mut`], which drops the opened next step).
    grains: Grains,
    /// The next step's opening half kick and drift, made by the last step's gather.
    next: Opened,
    /// `Some(largest squared displacement)` while `next` holds the opened next step.
    next_d2: Option<f64>,
    pub pairs: PairList,
    /// The pair pass's cross buffer: results for i of the pairs whose i is in a lower part.
    cross: Vec<PairOut>,
    /// Rolling torque on i per cross pair (empty unless the grain law rolls).
    cross_roll: Vec<V3>,
    pub laws: Laws,
    /// `laws.grain` resolved for the pair loop.
    pair_law: ResolvedLaw,
    pub wall: Cylinder,
    /// Gravitational acceleration [m/s²] (default (0, 0, −g); tilted for incline tests).
    pub gravity: V3,
    pub dt: f64,
    pub time: f64,
    pub step: u64,
    pub(crate) wall_hist: Vec<[V3; 2]>,
    /// Grain i's floor and cylinder rolling displacements (empty unless the rolling
    /// spring–dashpot is on).
    pub(crate) wall_roll: Vec<[V3; 2]>,
    /// Wall statistics of the last force evaluation.
    pub stats: WallStats,
    /// Σ over steps of grains found beyond a wall.
    pub escapes_total: u64,
    /// ω ← f ω after each step; `None` when that effect is off.
    pub omega_factor: Option<f64>,
    /// Local damping coefficient α of the summed forces and torques
    /// ([`super::forces::local_damping`]); `None` when off. Set with
    /// [`Self::set_local_damping`].
    local_damping: Option<f64>,
    pub ledger: Option<EnergyLedger>,
    terms: Terms,
    /// The rolling torque is the spring–dashpot's (rolling displacements kept).
    pub(crate) spring: bool,
    /// A fixed work split for the parallel passes (tests; set with [`Self::set_chunks`]);
    /// `None`: from the work and the thread count ([`Chunks::for_work`]). Never changes
    /// the bits.
    chunks: Option<Chunks>,
}

impl Solver {
    /// A solver over `grains` (with rotation columns when [`Laws::torques`]); `energy`:
    /// keep a ledger.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        grains: Grains,
        laws: Laws,
        wall: Cylinder,
        gravity: V3,
        dt: f64,
        skin: f64,
        omega_factor: Option<f64>,
        energy: bool,
    ) -> Self {
        let r_max = grains.radius.iter().cloned().fold(0.0, f64::max);
        let n = grains.len();
        let pair_law = ResolvedLaw::new(&laws.grain, dt, uniform_reduced_mass(&grains));
        let terms = Terms::new(grains.rotation(), &laws, &pair_law);
        let (hist, spring) = (terms.history(), laws.rolling_springs());
        let mut pairs = PairList::new(r_max, skin, hist);
        if spring {
            pairs = pairs.with_rolling_springs();
        }
        let per_grain = |on: bool| {
            if on {
                vec![[[0.0; 3]; 2]; n]
            } else {
                Vec::new()
            }
        };
        let mut s = Self {
            pairs,
            next: Opened::default(),
            next_d2: None,
            cross: Vec::new(),
            cross_roll: Vec::new(),
            pair_law,
            laws,
            wall,
            gravity,
            dt,
            time: 0.0,
            step: 0,
            wall_hist: per_grain(hist),
            wall_roll: per_grain(spring),
            stats: WallStats::default(),
            escapes_total: 0,
            omega_factor,
            local_damping: None,
            ledger: None,
            terms,
            spring,
            chunks: None,
            grains,
        };
        s.rebuild_pairs();
        s.compute_forces::<false>();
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

    /// Local damping α of the summed forces and torques from now on (`None`: off). The
    /// current forces are evaluated again with it, so that the next step opens with them.
    pub fn set_local_damping(&mut self, alpha: Option<f64>) {
        self.local_damping = alpha;
        self.next_d2 = None;
        self.compute_forces::<false>();
    }

    /// The grains at the end of the last step.
    pub fn grains(&self) -> &Grains {
        &self.grains
    }

    /// The grains, to change them between steps: the next step then starts with its own
    /// opening pass instead of the one the last step's gather made.
    pub fn grains_mut(&mut self) -> &mut Grains {
        self.next_d2 = None;
        &mut self.grains
    }

    /// Replace gravity and re-evaluate the forces of the current state (restarts the ledger).
    pub fn set_gravity(&mut self, g: V3) {
        self.gravity = g;
        self.compute_forces::<false>();
        if self.ledger.is_some() {
            let e = self.total_energy_j();
            self.ledger = Some(EnergyLedger {
                initial_j: e,
                total_j: e,
                max_drift_j: 0.0,
            });
        }
    }

    /// The work split of the parallel passes now.
    fn split(&self) -> Chunks {
        let auto = Chunks::for_work(self.grains.len(), rayon::current_num_threads());
        match self.chunks {
            Some(c) if c.parts == 0 => Chunks {
                parts: auto.parts,
                ..c
            },
            Some(c) => c,
            None => auto,
        }
    }

    /// Take the scalar pair kernel instead of the vectorised batches (tests: both give the
    /// same bits). The shared dashpot coefficients are dropped, so the pair pass computes
    /// them per pair from the reduced mass, as the batches' setup did once.
    #[cfg(any(test, feature = "test-support"))]
    pub fn use_scalar_pair_kernel(&mut self) {
        self.pair_law.eta = None;
    }

    /// Fix the work split (`None`: from the work and the thread count); the pair list is
    /// laid out again at once if its number of parts changes. Never changes the bits.
    #[cfg(any(test, feature = "test-support"))]
    pub fn set_chunks(&mut self, chunks: Option<Chunks>) {
        self.chunks = chunks;
        self.pairs.relayout(self.split().parts);
    }

    /// Rebuild the pair list for the current positions, in as many parts as the split has.
    fn rebuild_pairs(&mut self) {
        self.pairs.set_parts(self.split().parts);
        self.pairs.rebuild(&self.grains.pos);
    }

    /// Forces and torques of the current state; with `KICK` also the closing half kick
    /// (and ω ← f ω) of a step, in the same pass over the grains.
    fn compute_forces<const KICK: bool>(&mut self) {
        let (terms, law, eta) = (self.terms, self.pair_law, self.pair_law.eta.is_some());
        let (g, p, o, r, dt, grav) = (
            &mut self.grains,
            &mut self.pairs,
            &mut self.cross,
            &mut self.cross_roll,
            self.dt,
            self.gravity,
        );
        // One monomorphised pair pass per combination of terms, with and without the shared
        // dashpot coefficients: `ROT`, `TANG`, `ROLL`, `SPRING` of [`pair_pass`].
        macro_rules! pass {
            ($($terms:pat => $rot:literal $tang:literal $roll:literal $spr:literal),* $(,)?) => {
                match (terms, eta) {
                    $(
                        ($terms, false) => pair_pass::<$rot, $tang, $roll, false, $spr>(
                            g, p, o, r, &law, dt, grav,
                        ),
                        ($terms, true) => pair_pass::<$rot, $tang, $roll, true, $spr>(
                            g, p, o, r, &law, dt, grav,
                        ),
                    )*
                }
            };
        }
        use Rolling::{ConstantTorque as Torque, None as Free, SpringDashpot as Spring};
        use Terms::{Central, Spinning};
        pass!(
            Central => false false false false,
            Spinning { tangential: false, rolling: Free, .. } => true false false false,
            Spinning { tangential: true, rolling: Free, .. } => true true false false,
            Spinning { tangential: false, rolling: Torque, .. } => true false true false,
            Spinning { tangential: true, rolling: Torque, .. } => true true true false,
            Spinning { tangential: false, rolling: Spring, .. } => true false true true,
            Spinning { tangential: true, rolling: Spring, .. } => true true true true,
        );
        let inp = GatherInput {
            pairs: &self.pairs,
            cross: &self.cross,
            cross_roll: &self.cross_roll,
            laws: &self.laws,
            wall: &self.wall,
            t: self.time,
            dt: self.dt,
            kick: Kick {
                half_dt: 0.5 * self.dt,
                omega_factor: self.omega_factor,
                local_damping: self.local_damping,
            },
        };
        if KICK {
            self.next.fit(self.grains.len(), self.grains.rotation());
        }
        let wh = (&mut self.wall_hist[..], &mut self.wall_roll[..]);
        let (g, next) = (&mut self.grains, &mut self.next);
        // The gather per combination: `ROT`, `HIST`, `ROLL` (the pair pass left rolling
        // torques) of [`gather`].
        macro_rules! gather {
            ($($terms:pat => $rot:literal $hist:literal $roll:literal),* $(,)?) => {
                match terms {
                    $($terms => gather::<$rot, $hist, $roll, KICK>(g, &inp, wh, next),)*
                }
            };
        }
        let (stats, d2) = gather!(
            Central => false false false,
            Spinning { history: false, rolling: Free, .. } => true false false,
            Spinning { history: true, rolling: Free, .. } => true true false,
            Spinning { history: false, rolling: Torque | Spring, .. } => true false true,
            Spinning { history: true, rolling: Torque | Spring, .. } => true true true,
        );
        self.stats = stats;
        self.next_d2 = KICK.then_some(d2);
        self.escapes_total += self.stats.escapes;
    }

    /// The opening half kick and drift in a pass of its own, into `next` (for the first
    /// step, and after the grains were changed between steps). A pair list of another grain
    /// count (never built so: the grain set is fixed) reports an infinite displacement,
    /// which fails the step, as a non-finite position does.
    fn open_next(&mut self) {
        let hd = (0.5 * self.dt, self.dt);
        let ch = self.split().grains;
        let g = &self.grains;
        self.next.fit(g.len(), g.rotation());
        let x_ref = self.pairs.x_ref();
        if x_ref.len() != g.len() {
            self.next.pos.copy_from_slice(&g.pos);
            self.next.vel.copy_from_slice(&g.vel);
            self.next.omega.copy_from_slice(&g.omega);
            self.next_d2 = Some(f64::INFINITY);
            return;
        }
        let n_chunks = g.len().div_ceil(ch);
        let Opened { pos, vel, omega } = &mut self.next;
        let d2 = pos
            .par_chunks_mut(ch)
            .zip(vel.par_chunks_mut(ch))
            .zip(chunks_or_empty(omega, ch, n_chunks))
            .enumerate()
            .map(|(c, ((xn, vn), wn))| {
                let (lo, hi) = (c * ch, c * ch + xn.len());
                let e = Ended {
                    x: &g.pos[lo..hi],
                    v: &g.vel[lo..hi],
                    w: part(&g.omega, lo, hi),
                    f: &g.force[lo..hi],
                    t: part(&g.torque, lo, hi),
                    im: &g.inv_mass[lo..hi],
                    ii: part(&g.inv_inertia, lo, hi),
                    x0: &x_ref[lo..hi],
                };
                open_chunk(hd, e, xn, vn, wn)
            })
            .reduce(|| 0.0, f64::max);
        self.next_d2 = Some(d2);
    }

    /// One velocity-Verlet step: two passes (pairs; gather with both half kicks), the
    /// opening half kick and drift having been made by the last step's gather (else by a
    /// pass of its own).
    pub fn step(&mut self) -> Result<(), PhysicsError> {
        if self.next_d2.is_none() {
            self.open_next();
        }
        // Start from the opened state: swap the columns, no copy.
        let d2 = self.next_d2.take().unwrap_or(f64::INFINITY);
        let (g, o) = (&mut self.grains, &mut self.next);
        std::mem::swap(&mut g.pos, &mut o.pos);
        std::mem::swap(&mut g.vel, &mut o.vel);
        std::mem::swap(&mut g.omega, &mut o.omega);
        if !d2.is_finite() {
            return Err(self.non_finite());
        }
        if self.pairs.needs_rebuild(self.grains.len(), d2) {
            self.rebuild_pairs();
        }
        self.time = (self.step + 1) as f64 * self.dt;
        self.compute_forces::<true>();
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

    /// Elastic energy in the contact springs now: Σ ½ k_n δ² + |F_s|² / (2 k_s) [J], and
    /// ½ k_r |ξ|² for the rolling springs.
    pub fn elastic_j(&self) -> f64 {
        let g = &self.grains;
        let spring = |law: &ContactLaw, overlap: f64, fs: Option<&V3>, xi: Option<&V3>| {
            let (k_n, k_s) = (law.k_n(), law.k_s());
            let mut e = 0.5 * k_n * overlap * overlap;
            if let (Some(f), true) = (fs, k_s > 0.0) {
                e += 0.5 * norm2(*f) / k_s;
            }
            if let Some(x) = xi {
                e += 0.5 * law.k_r() * norm2(*x);
            }
            e
        };
        let mut e = 0.0;
        let l = &self.laws;
        let (pi, pj) = (self.pairs.pair_i(), self.pairs.pair_j());
        // In (i, j) order: the same sum for any split into parts.
        for &k in self.pairs.lex() {
            let k = k as usize;
            let (i, j) = (pi[k] as usize, pj[k] as usize);
            let d = sub(g.pos[j], g.pos[i]);
            let ov = g.radius[i] + g.radius[j] - dot(d, d).sqrt();
            if ov > 0.0 {
                let (h, x) = (self.pairs.history.get(k), self.pairs.rolling.get(k));
                e += spring(&l.grain, ov, h, x);
            }
        }
        let r_w = self.wall.radius_at(self.time);
        for (i, (&p, &r)) in g.pos.iter().zip(&g.radius).enumerate() {
            let (wh, wr) = (self.wall_hist.get(i), self.wall_roll.get(i));
            let ov = r - floor_gap(p).gap;
            if ov > 0.0 {
                e += spring(&l.floor, ov, wh.map(|w| &w[0]), wr.map(|w| &w[0]));
            }
            if self.wall.is_present() {
                let ov = r - cylinder_gap(r_w, p).gap;
                if ov > 0.0 {
                    let (h, x) = (wh.map(|w| &w[1]), wr.map(|w| &w[1]));
                    e += spring(&l.cylinder, ov, h, x);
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

/// `col[lo..hi]`, or empty for an absent (empty) column.
fn part<T>(col: &[T], lo: usize, hi: usize) -> &[T] {
    if col.is_empty() {
        &[]
    } else {
        &col[lo..hi]
    }
}

/// The reduced mass 1 / (1/m_i + 1/m_j) shared by every pair when all grains have the same
/// mass (bit for bit), else `None`.
fn uniform_reduced_mass(g: &Grains) -> Option<f64> {
    let im = *g.inv_mass.first()?;
    g.inv_mass
        .iter()
        .all(|x| x.to_bits() == im.to_bits())
        .then(|| 1.0 / (im + im))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::contact::{test_paper_law, RollingModel, TangentialModel};
    use crate::walls::Motion;

    fn laws(law: ContactLaw) -> Laws {
        Laws {
            grain: law,
            floor: law,
            cylinder: law,
        }
    }

    /// Each law's terms pick their own passes: a frictionless law without rolling is central
    /// (no ω columns needed); tangential springs and each rolling model spin, with the grain
    /// law's own terms and the history of any kind.
    #[test]
    fn the_terms_follow_the_laws() {
        let paper = test_paper_law(RollingModel::None);
        let frictionless = ContactLaw {
            tangential: TangentialModel::None,
            ..paper
        };
        let terms =
            |l: &Laws, rotation| Terms::new(rotation, l, &ResolvedLaw::new(&l.grain, 1e-7, None));
        assert_eq!(terms(&laws(frictionless), false), Terms::Central);
        let spinning = |history, tangential, rolling| Terms::Spinning {
            history,
            tangential,
            rolling,
        };
        let cases = [
            (RollingModel::None, Rolling::None),
            (
                RollingModel::ConstantTorque { mu_r: 0.1 },
                Rolling::ConstantTorque,
            ),
            (
                RollingModel::SpringDashpot {
                    mu_r: 0.1,
                    k_r: 1e4,
                    beta_r: 1.0,
                },
                Rolling::SpringDashpot,
            ),
        ];
        for (model, rolling) in cases {
            let l = laws(ContactLaw {
                rolling: model,
                ..paper
            });
            assert_eq!(terms(&l, true), spinning(true, true, rolling));
            // Frictionless grains with tangential walls: the walls' history, the grains' law.
            let walls_only = Laws {
                grain: ContactLaw {
                    rolling: model,
                    ..frictionless
                },
                ..l
            };
            assert_eq!(terms(&walls_only, true), spinning(true, false, rolling));
        }
    }

    /// Grains built without ω columns under a law that exerts torques are refused when the
    /// solver is built, not met by a missing case at the first step.
    #[test]
    #[should_panic(expected = "exert torques on grains built without rotation")]
    fn grains_without_rotation_under_a_torque_are_refused() {
        let grains = Grains::new(vec![[0.0, 0.0, 1e-3]], vec![5e-4], 2500.0, false);
        let wall = Cylinder {
            r0_m: 3e-3,
            motion: Motion::Radial { u_r_m_per_s: 0.0 },
        };
        let l = laws(test_paper_law(RollingModel::None));
        Solver::new(grains, l, wall, [0.0; 3], 1e-7, 1e-4, None, false);
    }
}
