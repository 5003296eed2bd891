//! The grain–grain [`ContactLaw`] with its constants resolved once per solver, for the pair
//! loop: the enum matches, k_s dt and (for equal grains, or no dashpot) the dashpot
//! coefficients η_n, η_t are hoisted out of the loop. The arithmetic is that of
//! [`ContactLaw::evaluate`] in the same order, so both give the same bits (tested below);
//! only the stick test skips a square root where it provably cannot change the outcome.

use super::{linear, ContactForce, ContactLaw, DampingModel, RollingModel, TangentialModel};
use crate::dem::vec3::{add, dot, norm2, scale, sub, V3};

/// Resolved grain–grain law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairLaw {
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
    /// (η_n, η_t) [N s/m] when every pair has the same ones (all grains of one mass, or
    /// no dashpot); `None`: computed per pair from its reduced mass.
    pub eta: Option<(f64, f64)>,
    /// The law has tangential springs.
    pub tangential: bool,
    /// The law has a rolling torque.
    pub rolling: bool,
}

impl PairLaw {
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
        let (mu_r, rolling) = match law.rolling {
            RollingModel::None => (0.0, false),
            RollingModel::ConstantTorque { mu_r } => (mu_r, true),
        };
        let mut s = Self {
            k_n: law.k_n(),
            beta_n,
            tangential_fraction,
            k_s_dt: k_s * dt,
            mu,
            mu_r,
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

    /// The force on i of one touching pair (`overlap` > 0), updating the tangential spring
    /// `history` when `TANG`; `ROLL` adds the rolling torque (then `w_rel`, `r_eff`,
    /// `inv_i_sum` are read). Conventions and steps are those of [`ContactLaw::evaluate`].
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate<const TANG: bool, const ROLL: bool>(
        &self,
        n: V3,
        overlap: f64,
        v_rel: V3,
        (eta_n, eta_t): (f64, f64),
        dt: f64,
        history: &mut V3,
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
            // Rotate the stored spring into the new tangent plane, keep |F_s|.
            let h = *history;
            let old2 = norm2(h);
            let mut fs = sub(h, scale(n, dot(h, n)));
            let new2 = norm2(fs);
            if new2 > 0.0 {
                fs = scale(fs, (old2 / new2).sqrt());
            }
            fs = sub(fs, scale(v_t, self.k_s_dt));
            let mut ft = sub(fs, scale(v_t, eta_t));
            // Coulomb test without the square root while |F_t|² is clearly below (μ F_n)²:
            // then fl(√|F_t|²) ≤ μ F_n for certain (the margin covers the two roundings of
            // the bound), so `coulomb_cap` would return 1; near the cone it decides itself.
            let ft2 = norm2(ft);
            let limit = self.mu * f_n.max(0.0);
            if ft2 > limit * limit * (1.0 - 1e-12) {
                let cap = linear::coulomb_cap(ft2.sqrt(), self.mu, f_n);
                if cap < 1.0 {
                    // Sliding: the spring keeps exactly the force on the Coulomb cone.
                    ft = scale(ft, cap);
                    fs = ft;
                }
            }
            *history = fs;
            out.force = add(out.force, ft);
            out.tangential = ft;
        }
        if ROLL {
            let w2 = norm2(w_rel);
            if w2 > 0.0 {
                let w = w2.sqrt();
                // Limit: the torque may at most stop ω_rel in this step (no reversal).
                let m = (self.mu_r * r_eff * f_n.max(0.0)).min(w / (dt * inv_i_sum));
                out.rolling_torque = scale(w_rel, -m / w);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::{ContactKinematics, NormalModel};
    use super::*;

    use crate::dem::rng::lcg_symmetric as rng;

    fn unit(s: &mut u64) -> V3 {
        let v = [rng(s), rng(s), rng(s)];
        scale(v, 1.0 / norm2(v).sqrt())
    }

    /// The resolved law reproduces `ContactLaw::evaluate` bit for bit (the independent,
    /// straightforward form) over random contacts in stick and slip, with and without
    /// dashpots, history and rolling, including contacts on the Coulomb cone itself.
    #[test]
    fn same_bits_as_the_generic_law() {
        let mut s = 7u64;
        let (dt, m_i, m_j) = (1e-6, 3e-6, 5e-6);
        let m_eff = 1.0 / (1.0 / m_i + 1.0 / m_j);
        for damped in [false, true] {
            for rolling in [false, true] {
                for mu in [0.0, 0.05, 0.45, 10.0] {
                    let law = ContactLaw {
                        normal: NormalModel::Linear { k_n: 1.45e4 },
                        damping: if damped {
                            DampingModel::Viscous {
                                beta_n: 0.0912,
                                tangential_fraction: 0.5,
                            }
                        } else {
                            DampingModel::None
                        },
                        tangential: if mu > 0.0 {
                            TangentialModel::LinearHistory { k_s: 1.2e4, mu }
                        } else {
                            TangentialModel::None
                        },
                        rolling: if rolling {
                            RollingModel::ConstantTorque { mu_r: 0.1 }
                        } else {
                            RollingModel::None
                        },
                    };
                    for uniform in [false, true] {
                        let p = PairLaw::new(&law, dt, uniform.then_some(m_eff));
                        for _ in 0..2000 {
                            let n = unit(&mut s);
                            let c = ContactKinematics {
                                n,
                                overlap: 1e-6 * (1.0 + rng(&mut s)),
                                v_rel: scale([rng(&mut s), rng(&mut s), rng(&mut s)], 0.1),
                                w_rel: scale([rng(&mut s), rng(&mut s), rng(&mut s)], 10.0),
                                m_eff,
                                r_eff: 8e-5,
                                inv_i_sum: 1e12,
                            };
                            let h0 = scale([rng(&mut s), rng(&mut s), rng(&mut s)], 1e-2);
                            let (mut ha, mut hb) = (h0, h0);
                            let a = law.evaluate(&c, dt, &mut ha);
                            let eta = p.eta.unwrap_or_else(|| p.eta_for(m_eff));
                            let args = (c.n, c.overlap, c.v_rel, eta, dt);
                            let b = match (p.tangential, p.rolling) {
                                (true, true) => PairLaw::evaluate::<true, true>,
                                (true, false) => PairLaw::evaluate::<true, false>,
                                (false, true) => PairLaw::evaluate::<false, true>,
                                (false, false) => PairLaw::evaluate::<false, false>,
                            }(
                                &p,
                                args.0,
                                args.1,
                                args.2,
                                args.3,
                                args.4,
                                &mut hb,
                                c.w_rel,
                                c.r_eff,
                                c.inv_i_sum,
                            );
                            let bits = |v: V3| v.map(f64::to_bits);
                            assert_eq!(bits(a.force), bits(b.force));
                            assert_eq!(bits(a.tangential), bits(b.tangential));
                            assert_eq!(bits(a.rolling_torque), bits(b.rolling_torque));
                            assert_eq!(bits(ha), bits(hb));
                        }
                    }
                }
            }
        }
    }

    /// On the cone itself (|F_t| = μ F_n to the last bit or one ulp either side) the
    /// shortcut still defers to `coulomb_cap`: stick and slip come out as the generic law's.
    #[test]
    fn cone_boundary_defers_to_coulomb_cap() {
        let law = ContactLaw {
            normal: NormalModel::Linear { k_n: 100.0 },
            damping: DampingModel::None,
            tangential: TangentialModel::LinearHistory { k_s: 80.0, mu: 0.5 },
            rolling: RollingModel::None,
        };
        let p = PairLaw::new(&law, 1e-3, Some(1.0));
        let n = [0.0, 0.0, -1.0];
        // F_n = 1 N, μ F_n = 0.5 N: a stored spring of ≈ 0.5 N along x and no slip.
        for h0 in [
            0.5,
            f64::from_bits(0.5f64.to_bits() - 1),
            f64::from_bits(0.5f64.to_bits() + 1),
        ] {
            let c = ContactKinematics {
                n,
                overlap: 0.01,
                v_rel: [0.0; 3],
                w_rel: [0.0; 3],
                m_eff: 1.0,
                r_eff: 0.1,
                inv_i_sum: 1.0,
            };
            let (mut ha, mut hb) = ([h0, 0.0, 0.0], [h0, 0.0, 0.0]);
            let a = law.evaluate(&c, 1e-3, &mut ha);
            let b = p.evaluate::<true, false>(
                n,
                0.01,
                [0.0; 3],
                (0.0, 0.0),
                1e-3,
                &mut hb,
                [0.0; 3],
                0.1,
                1.0,
            );
            assert_eq!(a.force.map(f64::to_bits), b.force.map(f64::to_bits));
            assert_eq!(ha.map(f64::to_bits), hb.map(f64::to_bits));
            assert!(hb[0] <= 0.5, "never above the cone: {}", hb[0]);
        }
    }
}
