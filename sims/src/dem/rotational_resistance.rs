//! `effects.rotational_resistance`: how the spheres' rotation is resisted (paper §2.2.2).
//!
//! The paper reduces every angular velocity by a constant factor, ω ← 0.95 ω, "at every time
//! step" of PFC3D, whose step it does not report. A factor per step is a decay rate that
//! depends on the step: f per Δt is dω/dt = −γ ω with γ = −ln f / Δt. Only the rate transfers
//! to another code or another Δt, so the scene states the rate (or the factor together with
//! the step it belongs to), and the per-step factor is kept under a name that says it.

use serde::{Deserialize, Serialize};

use crate::scene::common::FieldError;

/// The rotational resistance of §2.2.2, as written in a scene file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum RotationalResistance {
    /// dω/dt = −γ ω, integrated exactly each step: ω ← ω exp(−γ Δt). Either `rate_per_s` = γ
    /// [1/s], or the paper's spelling, a `factor` f applied once per step of length
    /// `reference_dt_s` (γ = −ln f / Δt_ref).
    AngularVelocityDecay {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rate_per_s: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        factor: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reference_dt_s: Option<f64>,
    },
    /// ω ← f ω after every step of *this* run, whatever its Δt (the paper's wording taken
    /// literally; 1 = free rotation). Its rate −ln f / Δt changes with `numerics.dt_factor`.
    #[serde(alias = "angular_velocity_factor")]
    AngularVelocityFactorPerStep { factor: f64 },
    /// A constant rolling-friction torque μ_r R_eff F_n at each contact against the relative
    /// rotation (Ai et al. 2011, model A), optionally with the viscous decay above at
    /// `decay_rate_per_s` = γ [1/s] on top: the torque is static and sets the slope a grain
    /// rests on; the decay resists in proportion to ω and has no static part.
    RollingFriction {
        coefficient: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        decay_rate_per_s: Option<f64>,
    },
    /// A rolling spring and dashpot with a Coulomb-like cap: Ai et al. (2011), model C, the
    /// elastic–plastic spring–dashpot, as LAMMPS implements it (`pair granular … rolling
    /// sds k_roll gamma_roll mu_roll`). The torque is μ_r R_eff F_n in steady rolling, as
    /// `rolling_friction`'s, and below that the contact holds elastically. Its stiffness is
    /// `stiffness_ratio` × the contact's k_n (default 1), its dashpot `damping_ratio` × the
    /// critical value of the rolling mode (default 1). It resists rolling only: a spin about
    /// the contact normal (twist) is not slowed, as in LAMMPS without a `twisting` model.
    RollingSpringDashpot {
        coefficient: f64,
        #[serde(default = "one", skip_serializing_if = "is_one")]
        stiffness_ratio: f64,
        #[serde(default = "one", skip_serializing_if = "is_one")]
        damping_ratio: f64,
    },
    /// Free rotation.
    Off,
}

fn one() -> f64 {
    1.0
}

fn is_one(x: &f64) -> bool {
    *x == 1.0
}

impl RotationalResistance {
    /// The decay rate γ [1/s] at the time step `dt_s`, for the models that decay ω; `None`
    /// for the others. A factor of 1 (or a rate of 0) is γ = 0.
    pub fn decay_rate_per_s(&self, dt_s: f64) -> Option<f64> {
        match *self {
            Self::AngularVelocityDecay {
                rate_per_s: Some(g),
                ..
            } => Some(g),
            Self::AngularVelocityDecay {
                factor: Some(f),
                reference_dt_s: Some(dt_ref),
                ..
            } => Some(-f.ln() / dt_ref),
            Self::AngularVelocityFactorPerStep { factor } => Some(-factor.ln() / dt_s),
            Self::RollingFriction {
                decay_rate_per_s, ..
            } => decay_rate_per_s,
            _ => None,
        }
    }

    /// The factor applied to ω after each step of length `dt_s`, only where it is not the
    /// identity (an effect that is off costs nothing): exp(−γ Δt), or the per-step factor as
    /// written (so that the paper's wording is reproduced to the bit).
    pub fn step_factor(&self, dt_s: f64) -> Option<f64> {
        let f = match *self {
            Self::AngularVelocityFactorPerStep { factor } => factor,
            _ => (-self.decay_rate_per_s(dt_s)? * dt_s).exp(),
        };
        (f < 1.0).then_some(f)
    }

    /// Whether the model's effect depends on the time step (the per-step factor).
    pub fn depends_on_dt(&self) -> bool {
        matches!(self, Self::AngularVelocityFactorPerStep { factor } if *factor < 1.0)
    }

    /// Range checks, naming the field.
    pub fn validate(&self) -> Result<(), FieldError> {
        const F: &str = "effects.rotational_resistance";
        let in_01 = |name: &str, v: f64, what: &str| {
            if (0.0..=1.0).contains(&v) {
                Ok(())
            } else {
                Err(FieldError::new(&format!("{F}.{name}"), v, what))
            }
        };
        let rate = |name: &str, g: f64, what: &str| {
            if g.is_finite() && g >= 0.0 {
                Ok(())
            } else {
                Err(FieldError::new(&format!("{F}.{name}"), g, what))
            }
        };
        match *self {
            Self::AngularVelocityDecay {
                rate_per_s,
                factor,
                reference_dt_s,
            } => match (rate_per_s, factor, reference_dt_s) {
                (Some(g), None, None) => {
                    rate("rate_per_s", g, "a rate γ ≥ 0 [1/s] (0 = free rotation)")
                }
                (None, Some(f), Some(dt)) => {
                    if !(f > 0.0 && f <= 1.0) {
                        return Err(FieldError::new(
                            &format!("{F}.factor"),
                            f,
                            "a factor in (0, 1] per reference step (1 = free rotation)",
                        ));
                    }
                    if dt.is_finite() && dt > 0.0 {
                        Ok(())
                    } else {
                        Err(FieldError::new(
                            &format!("{F}.reference_dt_s"),
                            dt,
                            "a time step > 0 [s]",
                        ))
                    }
                }
                _ => Err(FieldError::new(
                    F,
                    "angular_velocity_decay",
                    "either rate_per_s = γ [1/s], or factor = f with reference_dt_s = Δt_ref [s] \
                     (γ = −ln f / Δt_ref), not both",
                )),
            },
            Self::AngularVelocityFactorPerStep { factor } => {
                in_01("factor", factor, "a number in [0, 1] (1 = free rotation)")
            }
            Self::RollingFriction {
                coefficient,
                decay_rate_per_s,
            } => {
                in_01("coefficient", coefficient, "a number in [0, 1]")?;
                match decay_rate_per_s {
                    Some(g) => rate("decay_rate_per_s", g, "a rate γ ≥ 0 [1/s] (0 = no decay)"),
                    None => Ok(()),
                }
            }
            Self::RollingSpringDashpot {
                coefficient,
                stiffness_ratio,
                damping_ratio,
            } => {
                in_01("coefficient", coefficient, "a number in [0, 1]")?;
                if !(stiffness_ratio.is_finite() && stiffness_ratio > 0.0) {
                    return Err(FieldError::new(
                        &format!("{F}.stiffness_ratio"),
                        stiffness_ratio,
                        "a ratio k_r / k_n > 0",
                    ));
                }
                rate(
                    "damping_ratio",
                    damping_ratio,
                    "a ratio β_r ≥ 0 of the critical damping (0 = no dashpot)",
                )
            }
            Self::Off => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> RotationalResistance {
        #[derive(Deserialize)]
        struct W {
            r: RotationalResistance,
        }
        toml::from_str::<W>(&format!("r = {s}")).unwrap().r
    }

    #[test]
    fn the_decay_integrates_d_omega_dt_exactly_whatever_the_step() {
        let m = parse("{ model = \"angular_velocity_decay\", rate_per_s = 2e4 }");
        m.validate().unwrap();
        // Two steps of Δt equal one step of 2Δt: exp(−γΔt)² = exp(−2γΔt).
        let (a, b) = (m.step_factor(1e-7).unwrap(), m.step_factor(2e-7).unwrap());
        assert!((a * a - b).abs() < 1e-15, "{a} {b}");
        assert!((b - (-4e-3f64).exp()).abs() < 1e-15);
        assert_eq!(m.decay_rate_per_s(1e-7), Some(2e4));
        assert!(!m.depends_on_dt());
    }

    #[test]
    fn the_papers_spelling_is_the_same_rate() {
        // f = 0.95 per 1.8e-6 s: γ = −ln 0.95 / 1.8e-6 = 28 496 1/s (hand: 0.051293 / 1.8e-6).
        let m =
            parse("{ model = \"angular_velocity_decay\", factor = 0.95, reference_dt_s = 1.8e-6 }");
        m.validate().unwrap();
        let g = m.decay_rate_per_s(1e-7).unwrap();
        assert!((g - 28_496.2).abs() < 0.1, "{g}");
        // At Δt = Δt_ref it is the paper's factor again.
        assert!((m.step_factor(1.8e-6).unwrap() - 0.95).abs() < 1e-15);
    }

    #[test]
    fn the_per_step_factor_keeps_its_bits_and_its_old_name() {
        for name in [
            "angular_velocity_factor_per_step",
            "angular_velocity_factor",
        ] {
            let m = parse(&format!("{{ model = \"{name}\", factor = 0.95 }}"));
            assert_eq!(
                m,
                RotationalResistance::AngularVelocityFactorPerStep { factor: 0.95 }
            );
            assert_eq!(m.step_factor(1.6e-7), Some(0.95));
            assert!(m.depends_on_dt());
            // Its rate doubles when the step halves.
            let (g1, g2) = (
                m.decay_rate_per_s(1.6e-7).unwrap(),
                m.decay_rate_per_s(0.8e-7).unwrap(),
            );
            assert!((g2 / g1 - 2.0).abs() < 1e-12);
        }
    }

    #[test]
    fn rolling_friction_takes_an_optional_decay_on_top() {
        let m =
            parse("{ model = \"rolling_friction\", coefficient = 0.06, decay_rate_per_s = 1e4 }");
        m.validate().unwrap();
        assert_eq!(m.decay_rate_per_s(1e-7), Some(1e4));
        assert!((m.step_factor(1e-7).unwrap() - (-1e-3f64).exp()).abs() < 1e-15);
        assert!(!m.depends_on_dt());
        // Without the key it is model A alone, and writes back without it.
        let a = parse("{ model = \"rolling_friction\", coefficient = 0.06 }");
        assert_eq!(a.decay_rate_per_s(1e-7), None);
        let text = toml::to_string(&a).unwrap();
        assert!(!text.contains("decay"), "{text}");
    }

    #[test]
    fn identity_and_off_build_no_factor() {
        for s in [
            "{ model = \"angular_velocity_decay\", rate_per_s = 0.0 }",
            "{ model = \"angular_velocity_factor_per_step\", factor = 1.0 }",
            "{ model = \"off\" }",
            "{ model = \"rolling_friction\", coefficient = 0.1 }",
            "{ model = \"rolling_friction\", coefficient = 0.1, decay_rate_per_s = 0.0 }",
        ] {
            assert_eq!(parse(s).step_factor(1e-7), None, "{s}");
        }
    }

    #[test]
    fn bad_forms_name_the_field() {
        let cases = [
            ("{ model = \"angular_velocity_decay\" }", "effects.rotational_resistance"),
            (
                "{ model = \"angular_velocity_decay\", rate_per_s = 1.0, factor = 0.9, reference_dt_s = 1e-6 }",
                "effects.rotational_resistance",
            ),
            (
                "{ model = \"angular_velocity_decay\", rate_per_s = -1.0 }",
                "effects.rotational_resistance.rate_per_s",
            ),
            (
                "{ model = \"angular_velocity_decay\", factor = 1.5, reference_dt_s = 1e-6 }",
                "effects.rotational_resistance.factor",
            ),
            (
                "{ model = \"angular_velocity_decay\", factor = 0.9, reference_dt_s = 0.0 }",
                "effects.rotational_resistance.reference_dt_s",
            ),
            (
                "{ model = \"angular_velocity_factor_per_step\", factor = 1.2 }",
                "effects.rotational_resistance.factor",
            ),
            (
                "{ model = \"rolling_friction\", coefficient = 0.1, decay_rate_per_s = -1.0 }",
                "effects.rotational_resistance.decay_rate_per_s",
            ),
        ];
        for (s, field) in cases {
            assert_eq!(parse(s).validate().unwrap_err().field, field, "{s}");
        }
    }
}
