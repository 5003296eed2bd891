//! The contact law, written once: [`ResolvedLaw::evaluate`], a [`ContactLaw`] with its
//! constants resolved (the enum matches, k_s Δt and, for equal grains or no dashpot, the
//! dashpot coefficients η_n, η_t), so that the grain–grain pair loop resolves them once per
//! solver and not per pair.

use super::{
    linear, ContactForce, ContactKinematics, ContactLaw, DampingModel, RollingModel,
    TangentialModel,
};
use crate::dem::vec3::{add, cross, dot, norm2, scale, sub, V3};

/// A [`ContactLaw`] resolved for evaluation: the grain–grain law once per solver, each wall's
/// once per force pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedLaw {
    /// Normal stiffness k_n [N/m].
    pub k_n: f64,
    /// Critical damping ratio β_n (0 without dashpots).
    pub beta_n: f64,
    /// η_t / η_n.
    pub tangential_fraction: f64,
    /// k_s dt [N s/m]: the spring force per unit tangential slip velocity and step.
    pub k_s_dt: f64,
    /// Coulomb coefficient μ (unused when frictionless).
    pub mu: f64,
    /// Rolling-resistance coefficient μ_r (unused when rolling resistance is off).
    pub mu_r: f64,
    /// Rolling spring stiffness k_r [N/m] and its damping ratio β_r (the spring–dashpot
    /// model only).
    pub k_r: f64,
    pub beta_r: f64,
    /// (η_n, η_t) [N s/m] when every pair has the same ones (all grains of one mass, or
    /// no dashpot); `None`: computed per pair from its reduced mass.
    pub eta: Option<(f64, f64)>,
    /// The law has tangential springs.
    pub tangential: bool,
    /// Its rolling torque, if any.
    pub rolling: Rolling,
}

/// Which rolling torque a resolved law exerts (its parameters are the law's fields).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rolling {
    None,
    /// The constant torque μ_r R_eff F_n ([`RollingModel::ConstantTorque`]).
    ConstantTorque,
    /// The spring–dashpot with its cap ([`RollingModel::SpringDashpot`]).
    SpringDashpot,
}

impl ResolvedLaw {
    /// Resolve `law` for time step `dt`; `m_eff` is the reduced mass shared by all pairs, if
    /// it is (it is then computed exactly as the pair loop would: 1 / (1/m_i + 1/m_j)).
    pub fn new(law: &ContactLaw, dt: f64, m_eff: Option<f64>) -> Self {
        let (beta_n, tangential_fraction) = match law.damping {
            DampingModel::None => (0.0, 0.0),
            DampingModel::Viscous {
                beta_n,
                tangential_fraction,
            } => (beta_n, tangential_fraction),
        };
        let (k_s, mu, tangential) = match law.tangential {
            TangentialModel::None => (0.0, 0.0, false),
            TangentialModel::LinearHistory { k_s, mu } => (k_s, mu, true),
        };
        let (mu_r, k_r, beta_r, rolling) = match law.rolling {
            RollingModel::None => (0.0, 0.0, 0.0, Rolling::None),
            RollingModel::ConstantTorque { mu_r } => (mu_r, 0.0, 0.0, Rolling::ConstantTorque),
            RollingModel::SpringDashpot { mu_r, k_r, beta_r } => {
                (mu_r, k_r, beta_r, Rolling::SpringDashpot)
            }
        };
        let mut s = Self {
            k_n: law.k_n(),
            beta_n,
            tangential_fraction,
            k_s_dt: k_s * dt,
            mu,
            mu_r,
            k_r,
            beta_r,
            eta: None,
            tangential,
            rolling,
        };
        s.eta = match law.damping {
            DampingModel::None => Some((0.0, 0.0)),
            DampingModel::Viscous { .. } => m_eff.map(|m| s.eta_for(m)),
        };
        s
    }

    /// (η_n, η_t) = (2 β √(m_eff k_n), fraction × η_n) for reduced mass `m_eff`, as [`ContactLaw::evaluate`] has them.
    #[inline(always)]
    pub fn eta_for(&self, m_eff: f64) -> (f64, f64) {
        let eta = linear::dashpot_coefficient(self.beta_n, m_eff, self.k_n);
        (eta, self.tangential_fraction * eta)
    }

    /// [`Self::evaluate`] for one contact given by its kinematics, the effects chosen by
    /// the law's own flags (the wall loops, where one law serves every grain).
    #[inline(always)]
    pub fn evaluate_contact(
        &self,
        c: &ContactKinematics,
        dt: f64,
        h: &mut V3,
        roll: &mut V3,
    ) -> ContactForce {
        let eta = self.eta.unwrap_or_else(|| self.eta_for(c.m_eff));
        let (n, d, v, w, r, i) = (c.n, c.overlap, c.v_rel, c.w_rel, c.r_eff, c.inv_i_sum);
        macro_rules! law {
            ($t:literal, $r:literal, $s:literal) => {
                self.evaluate::<$t, $r, $s>(n, d, v, eta, dt, h, roll, w, r, i)
            };
        }
        match (self.tangential, self.rolling) {
            (true, Rolling::SpringDashpot) => law!(true, true, true),
            (true, Rolling::ConstantTorque) => law!(true, true, false),
            (true, Rolling::None) => law!(true, false, false),
            (false, Rolling::SpringDashpot) => law!(false, true, true),
            (false, Rolling::ConstantTorque) => law!(false, true, false),
            (false, Rolling::None) => law!(false, false, false),
        }
    }

    /// The contact law, the one definition every contact uses: the force on i of one
    /// touching contact (`overlap` > 0), updating the tangential spring `history` when
    /// `TANG`; `ROLL` adds the rolling torque (then `w_rel`, `r_eff`, `inv_i_sum` are read),
    /// with `SPRING` the spring–dashpot's, updating the rolling displacement `roll`.
    /// Conventions are those of [`ContactLaw`]. The pair loop calls it on scalars, the
    /// vectorised batch ([`crate::dem::pair_batch`]) once per lane, the walls through
    /// [`ContactLaw::evaluate`].
    ///
    /// Its conditionals are selects between values that are both computed (no early
    /// return, no branch around arithmetic), so that the batch's loop over lanes vectorises;
    /// a select picks the same bits as the branch it stands for.
    ///
    /// 1. Normal: linear spring and dashpot, F_n = k_n δ + η_n v_n, pushing i away (−n).
    /// 2. Tangential (PFC linear model; the history scheme of the Lethe DEM theory guide):
    ///    the stored spring is rotated into the new tangent plane keeping |F_s|, loaded by
    ///    −k_s v_t Δt, the dashpot −η_t v_t added, and the total held to the Coulomb cone
    ///    μ F_n; sliding, the spring keeps exactly the force on the cone (LAMMPS
    ///    gran/hooke/history convention).
    /// 3. Rolling: the constant torque −μ_r R_eff F_n ω̂_rel (Zhou et al. 1999; Ai et al.
    ///    2011, model A), at most what stops ω_rel within this step (no reversal); or, with
    ///    `SPRING`, the spring–dashpot of [`RollingModel::SpringDashpot`] (Ai et al. 2011,
    ///    model C): ξ rotated into the tangent plane keeping |ξ| and advanced by v_roll Δt,
    ///    v_roll = R_eff (n × ω_rel); F_r = −k_r ξ − γ_r v_roll held to μ_r F_n, the spring
    ///    then keeping ξ = −(F_r + γ_r v_roll) / k_r (LAMMPS `rolling sds`); torque
    ///    R_eff F_r × n.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate<const TANG: bool, const ROLL: bool, const SPRING: bool>(
        &self,
        n: V3,
        overlap: f64,
        v_rel: V3,
        (eta_n, eta_t): (f64, f64),
        dt: f64,
        history: &mut V3,
        roll: &mut V3,
        w_rel: V3,
        r_eff: f64,
        inv_i_sum: f64,
    ) -> ContactForce {
        let v_n = dot(v_rel, n);
        let v_t = sub(v_rel, scale(n, v_n));
        let f_n = linear::linear_normal_force(self.k_n, overlap) + eta_n * v_n;
        let mut out = ContactForce {
            force: scale(n, -f_n),
            ..Default::default()
        };
        if TANG {
            let fs = sub(into_tangent_plane(*history, n), scale(v_t, self.k_s_dt));
            let ft = sub(fs, scale(v_t, eta_t));
            let cap = linear::coulomb_cap(norm2(ft).sqrt(), self.mu, f_n);
            let slide = cap < 1.0;
            let capped = scale(ft, cap);
            let ft = if slide { capped } else { ft };
            *history = if slide { capped } else { fs };
            out.force = add(out.force, ft);
            out.tangential = ft;
        }
        if ROLL && SPRING {
            let v_roll = scale(cross(n, w_rel), r_eff);
            let xi = add(into_tangent_plane(*roll, n), scale(v_roll, dt));
            // γ_r = 2 β_r √(m* k_r), m* = 1 / (R_eff² Σ 1/I).
            let gamma = 2.0 * self.beta_r * (self.k_r / (r_eff * r_eff * inv_i_sum)).sqrt();
            let f0 = sub(scale(xi, -self.k_r), scale(v_roll, gamma));
            let f0_mag = norm2(f0).sqrt();
            let limit = self.mu_r * f_n.max(0.0);
            let slip = f0_mag > limit;
            let fr = if slip { scale(f0, limit / f0_mag) } else { f0 };
            *roll = if slip {
                scale(add(fr, scale(v_roll, gamma)), -1.0 / self.k_r)
            } else {
                xi
            };
            out.rolling_torque = scale(cross(fr, n), r_eff);
        } else if ROLL {
            // With ω_rel = 0 the quotient is NaN (0/0) and is not picked.
            let w2 = norm2(w_rel);
            let w = w2.sqrt();
            let m = (self.mu_r * r_eff * f_n.max(0.0)).min(w / (dt * inv_i_sum));
            let t = scale(w_rel, -m / w);
            out.rolling_torque = if w2 > 0.0 { t } else { [0.0; 3] };
        }
        out
    }
}

/// A contact's stored spring (or displacement) `x` turned into the tangent plane of the new
/// normal `n`, keeping |x|: its normal part removed and the rest rescaled (× 1, exact, where
/// nothing is left to rotate). A select, not a branch, for the vectorised batches.
#[inline(always)]
fn into_tangent_plane(x: V3, n: V3) -> V3 {
    let old2 = norm2(x);
    let xs = sub(x, scale(n, dot(x, n)));
    let new2 = norm2(xs);
    let keep = if new2 > 0.0 {
        (old2 / new2).sqrt()
    } else {
        1.0
    };
    scale(xs, keep)
}

#[cfg(test)]
mod tests {
    use super::super::NormalModel;
    use super::*;

    fn law(rolling: RollingModel) -> ContactLaw {
        ContactLaw {
            normal: NormalModel::Linear { k_n: 100.0 },
            damping: DampingModel::Viscous {
                beta_n: 0.1,
                tangential_fraction: 0.5,
            },
            tangential: TangentialModel::LinearHistory { k_s: 80.0, mu: 0.5 },
            rolling,
        }
    }

    /// Hand values of the dashpots: m_eff = 1 kg, k_n = 100 N/m, β = 0.1 give η_n =
    /// 2 × 0.1 × 10 = 2 N s/m and η_t = 1 N s/m; an approach of v_n = 0.1 m/s at δ = 0.01 m
    /// gives F_n = 1 + 0.2 = 1.2 N, and a slip of 0.1 m/s for dt = 1e-3 s a spring of
    /// −0.008 N and a total of −0.108 N (stick: below μ F_n = 0.6 N).
    #[test]
    fn dashpots_add_to_the_springs() {
        let p = ResolvedLaw::new(&law(RollingModel::None), 1e-3, None);
        let eta = p.eta_for(1.0);
        assert!((eta.0 - 2.0).abs() < 1e-15 && (eta.1 - 1.0).abs() < 1e-15);
        let mut h = [0.0; 3];
        let n = [0.0, 0.0, -1.0];
        let v = [0.1, 0.0, -0.1];
        let f = p.evaluate::<true, false, false>(
            n,
            0.01,
            v,
            eta,
            1e-3,
            &mut h,
            &mut [0.0; 3],
            [0.0; 3],
            0.0,
            0.0,
        );
        assert!((f.force[2] - 1.2).abs() < 1e-14, "{f:?}");
        assert!((h[0] + 0.008).abs() < 1e-15, "{h:?}");
        assert!((f.tangential[0] + 0.108).abs() < 1e-14, "{f:?}");
    }

    /// The rolling torque: μ_r R_eff F_n against ω_rel where that does not reverse ω_rel in
    /// the step, else exactly ω_rel / (dt Σ 1/I); zero at ω_rel = 0.
    #[test]
    fn rolling_torque_is_capped_and_cannot_reverse_the_spin() {
        let l = law(RollingModel::ConstantTorque { mu_r: 0.2 });
        let p = ResolvedLaw::new(&l, 1e-3, Some(1.0));
        let (n, d) = ([0.0, 0.0, -1.0], 0.01);
        let torque = |w: V3| {
            let mut h = [0.0; 3];
            let eta = (0.0, 0.0);
            p.evaluate::<true, true, false>(
                n,
                d,
                [0.0; 3],
                eta,
                1e-3,
                &mut h,
                &mut [0.0; 3],
                w,
                0.5,
                10.0,
            )
            .rolling_torque
        };
        // F_n = 1 N: the cap is 0.2 × 0.5 × 1 = 0.1 N m; ω = 20 1/s may take 20 / (1e-3 × 10)
        // = 2000 N m, so the cap binds.
        let t = torque([0.0, 20.0, 0.0]);
        assert!(
            (t[1] + 0.1).abs() < 1e-15 && t[0] == 0.0 && t[2] == 0.0,
            "{t:?}"
        );
        // ω = 5e-4 1/s: the no-reversal limit 5e-4 / 1e-2 = 0.05 N m binds.
        let t = torque([5e-4, 0.0, 0.0]);
        assert!((t[0] + 0.05).abs() < 1e-15, "{t:?}");
        assert_eq!(torque([0.0; 3]), [0.0; 3]);
        // The walls' entry point gives the same law.
        let c = ContactKinematics {
            n,
            overlap: d,
            v_rel: [0.0; 3],
            w_rel: [0.0, 20.0, 0.0],
            m_eff: 1e30,
            r_eff: 0.5,
            inv_i_sum: 10.0,
        };
        let undamped = ContactLaw {
            damping: DampingModel::None,
            ..l
        };
        let t = undamped
            .evaluate(&c, 1e-3, &mut [0.0; 3], &mut [0.0; 3])
            .rolling_torque;
        assert!((t[1] + 0.1).abs() < 1e-15, "{t:?}");
    }

    /// A spring already on the cone (|F_s| = μ F_n, no slip) stays on it, and a slip beyond
    /// it leaves the spring exactly on the cone: the force does not grow past μ F_n.
    #[test]
    fn a_spring_on_the_cone_stays_on_it() {
        let l = ContactLaw {
            damping: DampingModel::None,
            ..law(RollingModel::None)
        };
        let p = ResolvedLaw::new(&l, 1e-3, Some(1.0));
        let n = [0.0, 0.0, -1.0];
        // F_n = 1 N, μ F_n = 0.5 N.
        for v in [[0.0; 3], [-1.0, 0.0, 0.0]] {
            let mut h = [0.5, 0.0, 0.0];
            let f = p.evaluate::<true, false, false>(
                n,
                0.01,
                v,
                (0.0, 0.0),
                1e-3,
                &mut h,
                &mut [0.0; 3],
                [0.0; 3],
                0.0,
                0.0,
            );
            assert!(h[0] <= 0.5 && (h[0] - 0.5).abs() < 1e-15, "{h:?}");
            assert_eq!(f.tangential, h);
        }
    }

    /// The rolling spring–dashpot by hand (LAMMPS `rolling sds`): two equal grains
    /// (R_eff = 0.5, Σ 1/I = 10, so m* = 1 / (0.25 × 10) = 0.4) touching along n = −z with
    /// F_n = 1 N; ω_rel = (0, 2, 0) gives v_roll = R_eff n × ω = 0.5 × (2, 0, 0) = (1, 0, 0).
    /// With k_r = 100, β_r = 0.5 (γ_r = 2 × 0.5 × √(0.4 × 100) = √40) and dt = 1e-3 a fresh
    /// contact has ξ = (1e-3, 0, 0) and F_r = −0.1 − √40 along x, beyond the cap μ_r F_n =
    /// 0.3: the force is capped and the spring keeps ξ = −(F_r + γ_r v_roll) / k_r; the
    /// torque is R_eff F_r × n. Without the dashpot and below the cap it is the spring alone.
    #[test]
    fn rolling_spring_dashpot_by_hand() {
        let l = ContactLaw {
            damping: DampingModel::None,
            rolling: RollingModel::SpringDashpot {
                mu_r: 0.3,
                k_r: 100.0,
                beta_r: 0.5,
            },
            ..law(RollingModel::None)
        };
        let p = ResolvedLaw::new(&l, 1e-3, Some(1.0));
        let (n, w) = ([0.0, 0.0, -1.0], [0.0, 2.0, 0.0]);
        let eval = |p: &ResolvedLaw, x: &mut V3, w: V3| {
            let mut h = [0.0; 3];
            p.evaluate::<true, true, true>(
                n,
                0.01,
                [0.0; 3],
                (0.0, 0.0),
                1e-3,
                &mut h,
                x,
                w,
                0.5,
                10.0,
            )
        };
        let mut x = [0.0; 3];
        let t = eval(&p, &mut x, w).rolling_torque;
        // F_r = (−0.3, 0, 0); R_eff F_r × n = 0.5 (−0.3 x̂ × −ẑ) = 0.5 × (0, −0.3, 0).
        assert!(
            (t[1] + 0.15).abs() < 1e-15 && t[0] == 0.0 && t[2] == 0.0,
            "{t:?}"
        );
        let gamma = 40f64.sqrt();
        assert!((x[0] - (0.3 - gamma) / 100.0).abs() < 1e-15, "{x:?}");
        // Undamped, from a stored ξ = (2e-3, 0, 0): ξ → 3e-3 and F_r = −k_r ξ = −0.3, below the
        // cap of 0.5: torque (0, −0.15, 0).
        let undamped = ContactLaw {
            rolling: RollingModel::SpringDashpot {
                mu_r: 0.5,
                k_r: 100.0,
                beta_r: 0.0,
            },
            ..l
        };
        let p = ResolvedLaw::new(&undamped, 1e-3, Some(1.0));
        let mut x = [2e-3, 0.0, 0.0];
        let t = eval(&p, &mut x, w).rolling_torque;
        assert!((x[0] - 3e-3).abs() < 1e-18, "{x:?}");
        assert!((t[1] + 0.15).abs() < 1e-15, "{t:?}");
        // A stored ξ with a normal part is turned into the tangent plane, keeping |ξ|.
        let mut x = [3e-3, 0.0, 4e-3];
        eval(&p, &mut x, [0.0; 3]);
        assert!((x[0] - 5e-3).abs() < 1e-18 && x[2] == 0.0, "{x:?}");
    }
}
