//! From a validated [`DemScene`] to the runtime pieces: contact laws, wall, effects.

use super::contact::linear::damping_ratio_from_restitution;
use super::contact::{ContactLaw, DampingModel, NormalModel, RollingModel, TangentialModel};
use super::forces::Laws;
use super::scene::{DemScene, RotationalResistance, WallContactSpec};
use crate::scene::common::WallMotion;
use crate::walls::{Cylinder, Motion};

/// The three contact laws of a scene; `grain_friction_deg` overrides the grain–grain
/// friction (deposition may use its own).
pub fn laws(s: &DemScene, grain_friction_deg: f64) -> Laws {
    let fx = &s.effects;
    let damping = |on: bool| {
        if fx.damping && on {
            DampingModel::Viscous {
                beta_n: damping_ratio_from_restitution(s.material.restitution),
                tangential_fraction: s.contact.tangential_damping_fraction,
            }
        } else {
            DampingModel::None
        }
    };
    // Per contact kind: the spring's stiffness scales with that kind's k_n.
    let rolling = |k_n: f64| match fx.rotational_resistance {
        RotationalResistance::RollingFriction { coefficient, .. } if coefficient > 0.0 => {
            RollingModel::ConstantTorque { mu_r: coefficient }
        }
        RotationalResistance::RollingSpringDashpot {
            coefficient,
            stiffness_ratio,
            damping_ratio,
        } if coefficient > 0.0 => RollingModel::SpringDashpot {
            mu_r: coefficient,
            k_r: stiffness_ratio * k_n,
            beta_r: damping_ratio,
        },
        _ => RollingModel::None,
    };
    let tangential = |k_s: f64, phi_deg: f64| {
        if fx.tangential_friction && phi_deg > 0.0 {
            TangentialModel::LinearHistory {
                k_s: s.contact_stiffness(k_s),
                mu: phi_deg.to_radians().tan(),
            }
        } else {
            TangentialModel::None
        }
    };
    let wall = |w: &WallContactSpec| {
        let k_n = s.contact_stiffness(w.k_n_n_per_m);
        ContactLaw {
            normal: NormalModel::Linear { k_n },
            damping: damping(w.damped),
            tangential: tangential(w.k_s_n_per_m, w.friction_deg),
            rolling: rolling(k_n),
        }
    };
    let k_n = s.contact_stiffness(s.contact.k_n_n_per_m);
    Laws {
        grain: ContactLaw {
            normal: NormalModel::Linear { k_n },
            damping: damping(true),
            tangential: tangential(s.contact.k_s_n_per_m, grain_friction_deg),
            rolling: rolling(k_n),
        },
        floor: wall(&s.contact.floor),
        cylinder: wall(&s.contact.cylinder),
    }
}

/// The ω ← f ω factor of each step, only when that effect is on (and not the identity).
pub fn omega_factor(s: &DemScene) -> Option<f64> {
    s.effects.rotational_resistance.step_factor(s.dt_s())
}

/// The collapse wall: r(t) = r_i + u_r t, or released.
pub fn collapse_wall(s: &DemScene) -> Cylinder {
    let motion = match s.wall.motion {
        WallMotion::Radial => Motion::Radial {
            u_r_m_per_s: s.wall_speed().0,
        },
        WallMotion::Release => Motion::Release,
    };
    Cylinder {
        r0_m: s.geometry.r_i_m,
        motion,
    }
}
