//! The study's knobs: what each one changes in a scene (`--set` paths per method), which way
//! is "more accurate", and its default grid around the scene's own value.

use serde::Serialize;

use super::error::StudyError;
use crate::records::Method;

/// One numerical knob of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Knob {
    /// SPH particle spacing Δx [m] (`numerics.dx_m`); DEM grain diameter [m] at fixed r_i
    /// (`material.diameter_m`). Smaller is more accurate. The wall keeps the scene's speed
    /// (Eq. 19's d_p stays the scene's, `plan::pinned_wall_speed`).
    Resolution,
    /// Midi number I of Eq. 19 (`wall.midi_number`). Slower (smaller) is more accurate.
    WallSpeed,
    /// Scale factor on the stiffness (SPH `material.bulk_modulus_pa`; DEM k_n and k_s of
    /// grain–grain, floor and cylinder contacts together). Stiffer (larger) is more accurate.
    Stiffness,
    /// Time-step factor (SPH `numerics.time_step_factor`, DEM `numerics.dt_factor`).
    /// Smaller is more accurate.
    DtFactor,
}

pub const ALL_KNOBS: [Knob; 4] = [
    Knob::Resolution,
    Knob::WallSpeed,
    Knob::Stiffness,
    Knob::DtFactor,
];

impl Knob {
    pub fn name(self) -> &'static str {
        match self {
            Knob::Resolution => "resolution",
            Knob::WallSpeed => "wall_speed",
            Knob::Stiffness => "stiffness",
            Knob::DtFactor => "dt_factor",
        }
    }

    pub fn parse(name: &str) -> Option<Knob> {
        ALL_KNOBS.into_iter().find(|k| k.name() == name)
    }

    /// What the knob's values mean, for the table and the figure.
    pub fn unit(self, method: Method) -> &'static str {
        match (self, method) {
            (Knob::Resolution, Method::Sph) => "Δx [m]",
            (Knob::Resolution, Method::Dem) => "grain diameter [m]",
            (Knob::WallSpeed, _) => "Midi number I",
            (Knob::Stiffness, _) => "stiffness scale (1 = scene)",
            (Knob::DtFactor, _) => "time-step factor",
        }
    }

    /// The discretisation parameter η that goes to 0 as the knob becomes exact: the value
    /// itself for resolution, wall speed and time step; 1/scale for stiffness (rigid limit).
    pub fn eta(self, value: f64) -> f64 {
        match self {
            Knob::Stiffness => 1.0 / value,
            _ => value,
        }
    }

    /// Default grid as multiples of the scene's own value (always including 1): chosen so a
    /// quick scene's study costs minutes. Resolution and stiffness go coarser/softer from the
    /// scene (cheaper), wall speed faster (cheaper), the time step finer (dt ≤ the stability
    /// bound), each with a constant ratio (Roache's closed form of the Richardson extrapolate).
    pub fn default_factors(self) -> [f64; 3] {
        match self {
            Knob::Resolution => [1.0, 1.25, 1.5625],
            Knob::WallSpeed => [1.0, 2.0, 4.0],
            Knob::Stiffness => [1.0, 0.5, 0.25],
            Knob::DtFactor => [1.0, std::f64::consts::FRAC_1_SQRT_2, 0.5],
        }
    }

    /// The scene fields the knob writes (dotted paths, as `--set` takes them) and, for each,
    /// how a knob value maps to the field: `Direct` writes the value, `Scale` multiplies the
    /// scene's value of that field.
    pub fn fields(self, method: Method) -> &'static [(&'static str, Mapping)] {
        use Mapping::*;
        match (self, method) {
            (Knob::Resolution, Method::Sph) => &[("numerics.dx_m", Direct)],
            (Knob::Resolution, Method::Dem) => &[("material.diameter_m", Direct)],
            (Knob::WallSpeed, _) => &[("wall.midi_number", Direct)],
            (Knob::Stiffness, Method::Sph) => &[("material.bulk_modulus_pa", Scale)],
            (Knob::Stiffness, Method::Dem) => &[
                ("contact.k_n_n_per_m", Scale),
                ("contact.k_s_n_per_m", Scale),
                ("contact.floor.k_n_n_per_m", Scale),
                ("contact.floor.k_s_n_per_m", Scale),
                ("contact.cylinder.k_n_n_per_m", Scale),
                ("contact.cylinder.k_s_n_per_m", Scale),
            ],
            (Knob::DtFactor, Method::Sph) => &[("numerics.time_step_factor", Direct)],
            (Knob::DtFactor, Method::Dem) => &[("numerics.dt_factor", Direct)],
        }
    }
}

/// How a knob value becomes a field value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mapping {
    Direct,
    Scale,
}

/// `NAME=v1,v2,...` → (knob, values), each value finite and > 0.
pub fn parse_knob_arg(arg: &str) -> Result<(Knob, Vec<f64>), StudyError> {
    let err = |why: String| StudyError::Knob {
        arg: arg.to_string(),
        why,
    };
    let (name, list) = arg
        .split_once('=')
        .ok_or_else(|| err("expected NAME=v1,v2,... (e.g. resolution=0.005,0.0063)".into()))?;
    let knob = Knob::parse(name.trim()).ok_or_else(|| {
        err(format!(
            "unknown knob `{}`: expected one of resolution, wall_speed, stiffness, dt_factor",
            name.trim()
        ))
    })?;
    let values = list
        .split(',')
        .map(|v| {
            let x: f64 = v
                .trim()
                .parse()
                .map_err(|_| err(format!("`{}` is not a number", v.trim())))?;
            if x.is_finite() && x > 0.0 {
                Ok(x)
            } else {
                Err(err(format!("{x}: every value must be a finite number > 0")))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((knob, values))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knob_args_parse_and_bad_ones_name_the_problem() {
        let (k, v) = parse_knob_arg("wall_speed=1e-3, 5e-4").unwrap();
        assert_eq!((k, v), (Knob::WallSpeed, vec![1e-3, 5e-4]));
        let e = parse_knob_arg("speed=1").unwrap_err().to_string();
        assert!(e.contains("unknown knob `speed`"), "{e}");
        let e = parse_knob_arg("stiffness=1,-2").unwrap_err().to_string();
        assert!(e.contains("> 0"), "{e}");
        assert!(parse_knob_arg("stiffness").is_err());
    }

    #[test]
    fn default_grids_have_a_constant_ratio_and_include_the_scene_value() {
        for k in ALL_KNOBS {
            let f = k.default_factors();
            assert_eq!(f[0], 1.0);
            let (e0, e1, e2) = (k.eta(f[0]), k.eta(f[1]), k.eta(f[2]));
            assert!(((e1 / e0) - (e2 / e1)).abs() < 1e-12, "{k:?}");
        }
    }
}
