//! The contact law: a composition of closed enums (normal, damping, tangential, rolling) as
//! a scene sets it up, one [`ContactLaw`] per contact kind (grain–grain, grain–floor,
//! grain–cylinder), each with its own parameters. The arithmetic is written once, in
//! [`law::ResolvedLaw::evaluate`]; the formulas it uses are in [`linear`].
//!
//! Conventions: `n` is the unit vector from grain i to the other body j (a wall: from the
//! grain centre towards the wall), `overlap` δ = R_i + R_j − |x_j − x_i| > 0 in contact, and
//! `v_rel` is the velocity of i's contact point relative to j's. Forces are those on i.

pub mod law;
pub mod linear;

use super::vec3::{cross, scale, V3};
use law::ResolvedLaw;

/// Normal force model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalModel {
    /// F_n = k_n δ (PFC linear model).
    Linear { k_n: f64 },
}

/// Dissipation model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DampingModel {
    /// No dashpot: a perfectly elastic contact.
    None,
    /// Viscous dashpots −η v, η = 2 β √(m_eff k_n), β from the restitution (Tsuji et al. 1992);
    /// the tangential dashpot is `tangential_fraction` × η_n (LAMMPS examples: 0.5).
    Viscous {
        beta_n: f64,
        tangential_fraction: f64,
    },
}

/// Tangential force model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TangentialModel {
    /// Frictionless: no tangential force, no history.
    None,
    /// Incremental spring with per-contact history and a Coulomb limit (PFC linear
    /// model; the history scheme of the Lethe DEM theory guide).
    LinearHistory { k_s: f64, mu: f64 },
}

/// Rolling-resistance torque model (the "alternative" to ω ← f ω).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RollingModel {
    None,
    /// Constant directional torque M_r = −μ_r R_eff F_n ω̂_rel (Zhou et al. 1999, Ai et al.
    /// 2011 model A), limited so that it cannot reverse ω_rel within one step.
    ConstantTorque {
        mu_r: f64,
    },
    /// A rolling spring and dashpot on the rolling displacement ξ = ∫ R_eff (n × ω_rel) dt,
    /// capped at μ_r F_n, beyond which the spring slips (Ai et al. 2011, model C, the
    /// elastic–plastic spring–dashpot; LAMMPS `pair granular … rolling sds`, after Wang et
    /// al. 2015 and Luding 2008): F_r = −k_r ξ − γ_r v_roll with γ_r = 2 β_r √(m* k_r),
    /// m* = 1 / (R_eff² Σ 1/I) the rolling mode's mass, and the torque R_eff F_r × n on i.
    SpringDashpot {
        mu_r: f64,
        k_r: f64,
        beta_r: f64,
    },
}

/// One contact kind's law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    pub normal: NormalModel,
    pub damping: DampingModel,
    pub tangential: TangentialModel,
    pub rolling: RollingModel,
}

/// Geometry and kinematics of one contact, as the pair loop sees it.
#[derive(Debug, Clone, Copy)]
pub struct ContactKinematics {
    pub n: V3,
    pub overlap: f64,
    pub v_rel: V3,
    /// ω_i − ω_j (rolling only).
    pub w_rel: V3,
    pub m_eff: f64,
    /// R_i R_j / (R_i + R_j) (R_i for a wall).
    pub r_eff: f64,
    /// 1/I_i + 1/I_j (1/I_i for a wall): the inverse reduced moment of inertia for the
    /// rolling limiter (kept as the sum so that the pair loop divides only when rolling is on).
    pub inv_i_sum: f64,
}

/// Result of one contact evaluation, on grain i.
#[derive(Debug, Clone, Copy, Default)]
pub struct ContactForce {
    /// Total force on i.
    pub force: V3,
    /// Tangential part of `force` (for the torques R n × F_t).
    pub tangential: V3,
    /// Rolling torque on i (j gets the opposite).
    pub rolling_torque: V3,
}

impl ContactLaw {
    /// Largest normal stiffness (for the critical time step).
    pub fn k_n(&self) -> f64 {
        match self.normal {
            NormalModel::Linear { k_n } => k_n,
        }
    }

    /// Tangential stiffness (0 when frictionless).
    pub fn k_s(&self) -> f64 {
        match self.tangential {
            TangentialModel::None => 0.0,
            TangentialModel::LinearHistory { k_s, .. } => k_s,
        }
    }

    /// Rolling spring stiffness k_r (0 unless the rolling spring–dashpot is on) [N/m].
    pub fn k_r(&self) -> f64 {
        match self.rolling {
            RollingModel::SpringDashpot { k_r, .. } => k_r,
            _ => 0.0,
        }
    }

    /// Evaluate the law for one touching contact (`overlap` > 0), updating its tangential
    /// spring `history` (force on i, rotated into the current tangent plane) and, with the
    /// rolling spring, its rolling displacement `roll` in place: the law resolved for this
    /// contact and evaluated by [`ResolvedLaw::evaluate`], the one definition of the law.
    /// The force loops resolve their laws once instead.
    pub fn evaluate(
        &self,
        c: &ContactKinematics,
        dt: f64,
        history: &mut V3,
        roll: &mut V3,
    ) -> ContactForce {
        ResolvedLaw::new(self, dt, None).evaluate_contact(c, dt, history, roll)
    }
}

/// Torque on i from the tangential force: (R_i n) × F_t.
#[inline]
pub fn tangential_torque(r: f64, n: V3, f_t: V3) -> V3 {
    scale(cross(n, f_t), r)
}

/// The paper's a = 0.55 grain law (Table 1 stiffnesses, β_n = 0.0912 for e = 0.75, μ =
/// tan 24°) with `rolling`: the fixture of the solver's kernel tests.
#[cfg(test)]
pub(crate) fn test_paper_law(rolling: RollingModel) -> ContactLaw {
    ContactLaw {
        normal: NormalModel::Linear { k_n: 1.45e4 },
        damping: DampingModel::Viscous {
            beta_n: 0.0912,
            tangential_fraction: 0.5,
        },
        tangential: TangentialModel::LinearHistory {
            k_s: 1.2e4,
            mu: 0.445,
        },
        rolling,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(mu: f64) -> ContactLaw {
        ContactLaw {
            normal: NormalModel::Linear { k_n: 100.0 },
            damping: DampingModel::None,
            tangential: TangentialModel::LinearHistory { k_s: 80.0, mu },
            rolling: RollingModel::None,
        }
    }

    fn kin(v_rel: V3) -> ContactKinematics {
        ContactKinematics {
            n: [0.0, 0.0, -1.0],
            overlap: 0.01,
            v_rel,
            w_rel: [0.0; 3],
            m_eff: 1.0,
            r_eff: 0.1,
            inv_i_sum: 250.0,
        }
    }

    /// Hand values: F_n = 100 × 0.01 = 1 N upwards; a tangential slip of v dt = 1e-3 m
    /// gives −k_s × 1e-3 = −0.08 N (stick), and a large slip is capped at μ F_n.
    #[test]
    fn spring_history_and_coulomb_cap() {
        let mut h = [0.0; 3];
        let f = law(0.5).evaluate(&kin([1.0, 0.0, 0.0]), 1e-3, &mut h, &mut [0.0; 3]);
        assert!((f.force[2] - 1.0).abs() < 1e-15);
        assert!((f.force[0] + 0.08).abs() < 1e-15 && (h[0] + 0.08).abs() < 1e-15);
        let mut h = [0.0; 3];
        let f = law(0.5).evaluate(&kin([100.0, 0.0, 0.0]), 1e-3, &mut h, &mut [0.0; 3]);
        assert!((f.force[0] + 0.5).abs() < 1e-12, "{f:?}");
        assert!((h[0] + 0.5).abs() < 1e-12);
        // Rotation into the new tangent plane keeps the magnitude.
        let mut h = [0.3, 0.0, 0.4];
        law(10.0).evaluate(&kin([0.0; 3]), 1e-3, &mut h, &mut [0.0; 3]);
        assert!((h[0] - 0.5).abs() < 1e-15 && h[2].abs() < 1e-15);
    }
}
