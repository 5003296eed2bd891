//! `DemScene`: the serde spec of a whole DEM scene file, its validation and cost estimate.
//!
//! Units are in the field names (`_m`, `_kg_per_m3`, `_n_per_m`, `_deg`, `_s`). Defaults are
//! the paper's a = 0.55 values (§2.2.3, Table 1) unless a field says otherwise.

use super::contact::linear::{
    contact_duration, damping_ratio_from_restitution, dashpot_coefficient, series_stiffness,
};
use crate::scene::common::{
    check_layer_tags, check_time_step, in_range, positive, CostEstimate, FieldError, GeometrySpec,
    OutputSpec, SceneHeader, SceneSpec, StopSpec, WallMotion, WallSpec, MAX_PARTICLES,
};
use serde::{Deserialize, Serialize};

pub use super::rotational_resistance::RotationalResistance;

/// A whole DEM scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemScene {
    pub scene: SceneHeader,
    pub geometry: GeometrySpec,
    #[serde(default)]
    pub wall: WallSpec,
    #[serde(default)]
    pub stop: StopSpec,
    #[serde(default)]
    pub output: OutputSpec,
    #[serde(default)]
    pub material: MaterialSpec,
    #[serde(default)]
    pub contact: ContactSpec,
    #[serde(default)]
    pub effects: EffectsSpec,
    #[serde(default)]
    pub packing: PackingSpec,
    #[serde(default)]
    pub numerics: NumericsSpec,
}

/// `[material]`: the grains (paper §2.2.3: quartz spheres).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialSpec {
    /// Mean grain diameter d [m]. Default 0.32e-3.
    pub diameter_m: f64,
    /// Diameters uniform in d (1 ± spread), spread in [0, 0.5). Default 0 (monodisperse).
    pub diameter_spread: f64,
    /// Solid density ρ_s [kg/m³]. Default 2650.
    pub density_kg_per_m3: f64,
    /// Grain–grain friction angle [°], μ = tan φ. Default 24.
    pub friction_deg: f64,
    /// Normal restitution coefficient e in (0, 1]. Default 0.75.
    pub restitution: f64,
}

impl Default for MaterialSpec {
    fn default() -> Self {
        Self {
            diameter_m: 0.32e-3,
            diameter_spread: 0.0,
            density_kg_per_m3: 2650.0,
            friction_deg: 24.0,
            restitution: 0.75,
        }
    }
}

/// Stiffness and friction of one wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallContactSpec {
    /// Normal stiffness k_n [N/m] (Table 1, walls).
    pub k_n_n_per_m: f64,
    /// Tangential stiffness k_s [N/m] (Table 1, walls).
    pub k_s_n_per_m: f64,
    /// Wall friction angle [°]; 0 = frictionless.
    pub friction_deg: f64,
    /// Whether the normal dashpot acts on this wall's contacts. Default true.
    #[serde(default = "yes")]
    pub damped: bool,
}

fn yes() -> bool {
    true
}

/// `[contact]`: stiffnesses (Table 1), walls and damping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactSpec {
    /// Grain–grain normal stiffness k_n [N/m]. Default 14 500 (Table 1, a = 0.55).
    pub k_n_n_per_m: f64,
    /// Grain–grain tangential stiffness k_s [N/m]. Default 12 000.
    pub k_s_n_per_m: f64,
    /// The paper does not say which: if true, Table 1 values are PFC *ball* properties and the
    /// contact stiffness is their series value (half for equal balls, also for walls).
    /// Default false (Table 1 values are contact stiffnesses).
    pub stiffness_as_ball_property: bool,
    /// Tangential dashpot as a fraction of the normal one. Default 0.5 (LAMMPS's
    /// gran/hooke examples and the peer benchmark; the paper does not say): without it the tangential springs of a packing at rest ring for ever.
    pub tangential_damping_fraction: f64,
    /// Floor z = 0: frictional (default: Table 1 walls, φ = 24°).
    pub floor: WallContactSpec,
    /// Cylinder: frictionless by default (paper §3.1).
    pub cylinder: WallContactSpec,
}

impl Default for ContactSpec {
    fn default() -> Self {
        Self {
            k_n_n_per_m: 14_500.0,
            k_s_n_per_m: 12_000.0,
            stiffness_as_ball_property: false,
            tangential_damping_fraction: 0.5,
            floor: WallContactSpec {
                k_n_n_per_m: 13_000.0,
                k_s_n_per_m: 11_000.0,
                friction_deg: 24.0,
                damped: true,
            },
            cylinder: WallContactSpec {
                k_n_n_per_m: 13_000.0,
                k_s_n_per_m: 11_000.0,
                friction_deg: 0.0,
                damped: true,
            },
        }
    }
}

/// Horizontal and vertical layer counts for colour tags (Figs. 3–8).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerTags {
    /// Horizontal layers over h_i (≥ 1).
    pub horizontal: u32,
    /// Vertical rings over r_i (≥ 1).
    pub vertical: u32,
}

/// `[effects]`: what is off is not built, scheduled or allocated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EffectsSpec {
    /// Default `{ model = "angular_velocity_factor_per_step", factor = 0.95 }` (the paper's
    /// wording; its rate depends on Δt).
    pub rotational_resistance: RotationalResistance,
    /// Tangential springs, friction, torques. Default true.
    pub tangential_friction: bool,
    /// Viscous dashpots from the restitution. Default true.
    pub damping: bool,
    /// Local (non-viscous) damping coefficient α of Cundall (1987), as PFC applies it to each
    /// ball: every component of a grain's unbalanced force and torque loses α |F_k| against
    /// its velocity, F_k − α |F_k| sign(v_k). An isolated impact on a linear spring then
    /// rebounds with e² = (1 − α)/(1 + α). The collapse only; the pour runs without it.
    /// Absent or 0 = off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub local_damping: Option<f64>,
    /// Track the elastic energy stored in contacts (per-pair column). Default false.
    pub energy: bool,
    /// Colour layers; absent = off.
    pub layer_tags: Option<LayerTags>,
}

impl EffectsSpec {
    /// The local damping coefficient when it is on: `local_damping = 0` is off, as if absent,
    /// so that it costs nothing and exports to a LAMMPS without `fix damping/cundall`.
    pub fn local_damping_on(&self) -> Option<f64> {
        self.local_damping.filter(|&a| a > 0.0)
    }
}

impl Default for EffectsSpec {
    fn default() -> Self {
        Self {
            rotational_resistance: RotationalResistance::AngularVelocityFactorPerStep {
                factor: 0.95,
            },
            tangential_friction: true,
            damping: true,
            local_damping: None,
            energy: false,
            layer_tags: None,
        }
    }
}

/// `[packing]`: column generation by pluviation (§2.2.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PackingSpec {
    /// Target porosity n (sets the grain count N = (1 − n) V_column / V_grain). Default 0.42.
    pub porosity_target: f64,
    /// Grains inserted = this × N (the excess above h_i is removed after settling). Default 1.15.
    pub overfill: f64,
    /// Settled when kinetic energy < this × potential energy. Default 1e-6.
    pub settle_ke_fraction: f64,
    /// Give up settling after this simulated time [s]. Default 0.5.
    pub max_settle_time_s: f64,
    /// Grain–grain friction angle during deposition [°]; default: `material.friction_deg`.
    pub friction_deg: Option<f64>,
    /// Cache the settled packing on disk. Default true.
    pub cache: bool,
    /// The rotational resistance while the column is poured; default: the collapse's
    /// (`effects.rotational_resistance`). Lets runs that differ only in the collapse's model
    /// (a calibration) start from one packing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotational_resistance: Option<RotationalResistance>,
    /// A column poured elsewhere: a LAMMPS data file (`atom_style sphere`, SI units, as
    /// `talus export lammps` writes or LAMMPS's `write_data` does), relative to the scene
    /// file's directory. The run starts from its grains, at rest, instead of pouring; the
    /// pour fields above are then unused.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
}

impl Default for PackingSpec {
    fn default() -> Self {
        Self {
            porosity_target: 0.42,
            overfill: 1.15,
            settle_ke_fraction: 1e-6,
            max_settle_time_s: 0.5,
            friction_deg: None,
            cache: true,
            rotational_resistance: None,
            source: None,
        }
    }
}

/// `[numerics]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NumericsSpec {
    /// dt = factor × t_c of the stiffest contact (LAMMPS bench: 1/25 = 0.04). Must not put dt
    /// above the stability bound (see [`DemScene::dt_bound_s`]). Default 0.04.
    pub dt_factor: f64,
    /// Verlet-list skin as a fraction of d (rebuilt when a grain moved > skin/2). Default
    /// 0.05 (LAMMPS's bench value is 0.2). The skin never changes the bits
    /// (`sims/tests/dem_bench.rs`), only the cost: a thinner skin lists fewer pairs per grain
    /// on a settled column for the same rare rebuilds (measurements: docs/performance.md).
    pub skin_fraction: f64,
}

impl Default for NumericsSpec {
    fn default() -> Self {
        Self {
            dt_factor: 0.04,
            skin_fraction: 0.05,
        }
    }
}

/// Maximum coordination assumed by the stability bound (dense packing, walls included).
pub const MAX_COORDINATION: f64 = 12.0;

impl DemScene {
    /// Smallest grain mass [kg].
    pub fn min_mass_kg(&self) -> f64 {
        let d = self.material.diameter_m * (1.0 - self.material.diameter_spread);
        self.material.density_kg_per_m3 * std::f64::consts::PI / 6.0 * d.powi(3)
    }

    /// Mean grain mass [kg] (of the mean diameter).
    pub fn grain_mass_kg(&self) -> f64 {
        self.material.density_kg_per_m3 * std::f64::consts::PI / 6.0
            * self.material.diameter_m.powi(3)
    }

    /// Contact stiffness from a Table 1 value (halved in the "ball property" variant).
    pub fn contact_stiffness(&self, table: f64) -> f64 {
        if self.contact.stiffness_as_ball_property {
            series_stiffness(table, table)
        } else {
            table
        }
    }

    fn beta_n(&self) -> f64 {
        if self.effects.damping {
            damping_ratio_from_restitution(self.material.restitution)
        } else {
            0.0
        }
    }

    /// Contact duration t_c of the stiffest contact (grain–grain with m_eff = m/2 or
    /// grain–wall with m_eff = m, smallest grain) [s].
    pub fn contact_time_s(&self) -> f64 {
        let m = self.min_mass_kg();
        let b = self.beta_n();
        let pp = self.contact_stiffness(self.contact.k_n_n_per_m);
        let mut t = contact_duration(pp, m / 2.0, dashpot_coefficient(b, m / 2.0, pp));
        for w in [&self.contact.floor, &self.contact.cylinder] {
            let k = self.contact_stiffness(w.k_n_n_per_m);
            let bw = if w.damped { b } else { 0.0 };
            t = t.min(contact_duration(k, m, dashpot_coefficient(bw, m, k)));
        }
        t
    }

    /// The time step dt = `numerics.dt_factor` × t_c [s].
    pub fn dt_s(&self) -> f64 {
        self.numerics.dt_factor * self.contact_time_s()
    }

    /// Stability bound of velocity Verlet [s]: ω_max dt < 2 for the stiffest mode, where a
    /// grain with Z ≤ 12 contacts has ω_max² ≤ Z ω_c² (Gershgorin bound of the stiffness
    /// matrix) and ω_c is the stiffest single-contact mode: normal k_n/m_eff, or the
    /// tangential spring coupled with rotation k_s (1/m_eff)(1 + m R²/I) = 3.5 k_s/m_eff for
    /// solid spheres (I = 0.4 m R²). Grain–grain m_eff = m/2, grain–wall m_eff = m.
    pub fn dt_bound_s(&self) -> f64 {
        let m = self.min_mass_kg();
        let rot = if self.effects.tangential_friction {
            3.5
        } else {
            0.0
        };
        let pp = (self
            .contact_stiffness(self.contact.k_n_n_per_m)
            .max(rot * self.contact_stiffness(self.contact.k_s_n_per_m)))
            / (m / 2.0);
        let mut w2 = pp;
        for w in [&self.contact.floor, &self.contact.cylinder] {
            let ks = if w.friction_deg > 0.0 { rot } else { 0.0 }
                * self.contact_stiffness(w.k_s_n_per_m);
            w2 = w2.max(self.contact_stiffness(w.k_n_n_per_m).max(ks) / m);
        }
        2.0 / (MAX_COORDINATION * w2).sqrt()
    }

    /// The scene as the pour runs it: `packing.rotational_resistance`, where given, in place
    /// of the collapse's.
    pub fn pour_scene(&self) -> std::borrow::Cow<'_, DemScene> {
        match self.packing.rotational_resistance {
            Some(rr) => {
                let mut s = self.clone();
                s.effects.rotational_resistance = rr;
                s.packing.rotational_resistance = None;
                std::borrow::Cow::Owned(s)
            }
            None => std::borrow::Cow::Borrowed(self),
        }
    }

    /// Grains in the settled column: N = (1 − n) π r_i² h_i / (π d³/6).
    pub fn particle_count(&self) -> usize {
        let g = &self.geometry;
        let v_col = std::f64::consts::PI * g.r_i_m * g.r_i_m * g.h_i_m();
        let v_p = std::f64::consts::PI / 6.0 * self.material.diameter_m.powi(3);
        ((1.0 - self.packing.porosity_target) * v_col / v_p).round() as usize
    }

    /// Particle size d_p of Eq. 19 [m].
    pub fn midi_grain_size_m(&self) -> f64 {
        self.wall
            .midi_grain_size_m
            .unwrap_or(self.material.diameter_m)
    }

    /// (u_r [m/s], I): Eq. 19 with d_p = d unless given; 0 for `release`.
    pub fn wall_speed(&self) -> (f64, f64) {
        let (g, w) = (&self.geometry, &self.wall);
        let dp = self.midi_grain_size_m();
        let u = w.speed_m_per_s(g, dp);
        // I as given where u_r comes from it: reported as written, not through u_r and back.
        let i = match (w.motion, w.u_r_m_per_s) {
            (WallMotion::Release, _) => 0.0,
            (WallMotion::Radial, Some(u)) => g.midi_number(u, dp),
            (WallMotion::Radial, None) => w.midi_number_or_default(),
        };
        (u, i)
    }
}

impl SceneSpec for DemScene {
    fn header(&self) -> &SceneHeader {
        &self.scene
    }
    fn geometry(&self) -> &GeometrySpec {
        &self.geometry
    }
    fn wall(&self) -> &WallSpec {
        &self.wall
    }
    fn stop(&self) -> &StopSpec {
        &self.stop
    }
    fn output(&self) -> &OutputSpec {
        &self.output
    }

    fn validate(&self) -> Result<(), FieldError> {
        use crate::scene::common::Method;
        if self.scene.method != Method::Dem {
            return Err(FieldError::new(
                "scene.method",
                self.scene.method.as_str(),
                "\"dem\"",
            ));
        }
        let g = &self.geometry;
        g.check()?;
        self.wall.check()?;
        let m = &self.material;
        positive("material.diameter_m", m.diameter_m)?;
        if m.diameter_m * 2.0 > g.r_i_m {
            return Err(FieldError::new(
                "material.diameter_m",
                m.diameter_m,
                "at most r_i / 2 (a column at least 4 grains across)",
            ));
        }
        in_range(
            "material.diameter_spread",
            m.diameter_spread,
            0.0,
            0.49,
            "a number in [0, 0.5)",
        )?;
        positive("material.density_kg_per_m3", m.density_kg_per_m3)?;
        in_range(
            "material.friction_deg",
            m.friction_deg,
            0.0,
            89.0,
            "an angle in [0, 89] degrees",
        )?;
        if !(m.restitution > 0.0 && m.restitution <= 1.0) {
            return Err(FieldError::new(
                "material.restitution",
                m.restitution,
                "a number in (0, 1]",
            ));
        }
        let c = &self.contact;
        positive("contact.k_n_n_per_m", c.k_n_n_per_m)?;
        positive("contact.k_s_n_per_m", c.k_s_n_per_m)?;
        in_range(
            "contact.tangential_damping_fraction",
            c.tangential_damping_fraction,
            0.0,
            1.0,
            "a number in [0, 1]",
        )?;
        for (name, w) in [("floor", &c.floor), ("cylinder", &c.cylinder)] {
            positive(&format!("contact.{name}.k_n_n_per_m"), w.k_n_n_per_m)?;
            positive(&format!("contact.{name}.k_s_n_per_m"), w.k_s_n_per_m)?;
            in_range(
                &format!("contact.{name}.friction_deg"),
                w.friction_deg,
                0.0,
                89.0,
                "an angle in [0, 89] degrees",
            )?;
        }
        self.effects.rotational_resistance.validate()?;
        if let Some(a) = self.effects.local_damping {
            in_range(
                "effects.local_damping",
                a,
                0.0,
                0.99,
                "a coefficient in [0, 0.99]",
            )?;
        }
        if let Some(rr) = self.packing.rotational_resistance {
            rr.validate().map_err(|e| FieldError {
                field: e.field.replacen("effects.", "packing.", 1),
                ..e
            })?;
        }
        if let Some(l) = self.effects.layer_tags {
            check_layer_tags("effects.layer_tags", l.horizontal, l.vertical)?;
        }
        let p = &self.packing;
        in_range(
            "packing.porosity_target",
            p.porosity_target,
            0.26,
            0.9,
            "a porosity in [0.26, 0.9]",
        )?;
        in_range(
            "packing.overfill",
            p.overfill,
            1.0,
            3.0,
            "a factor in [1, 3]",
        )?;
        positive("packing.settle_ke_fraction", p.settle_ke_fraction)?;
        positive("packing.max_settle_time_s", p.max_settle_time_s)?;
        if let Some(f) = p.friction_deg {
            in_range(
                "packing.friction_deg",
                f,
                0.0,
                89.0,
                "an angle in [0, 89] degrees",
            )?;
        }
        if let Some(src) = &p.source {
            let grains = super::lammps::read_data(std::path::Path::new(src)).map_err(|e| {
                FieldError::new(
                    "packing.source",
                    src,
                    &format!("a readable LAMMPS data file with `Atoms # sphere` rows ({e})"),
                )
            })?;
            super::lammps::check_column(self, &grains).map_err(|why| {
                FieldError::new(
                    "packing.source",
                    src,
                    &format!("a column that fits this scene ({why})"),
                )
            })?;
        }
        let n = &self.numerics;
        positive("numerics.dt_factor", n.dt_factor)?;
        let bound = self.dt_bound_s() / self.contact_time_s();
        if n.dt_factor > bound * (1.0 + 1e-12) {
            return Err(FieldError::new(
                "numerics.dt_factor",
                n.dt_factor,
                &format!("a number in (0, {bound:.4}] (above it velocity Verlet is unstable for 12 contacts per grain)"),
            ));
        }
        in_range(
            "numerics.skin_fraction",
            n.skin_fraction,
            0.01,
            2.0,
            "a fraction of d in [0.01, 2]",
        )?;
        if self.particle_count() > MAX_PARTICLES {
            return Err(FieldError::new(
                "material.diameter_m",
                m.diameter_m,
                &format!("a size giving at most {MAX_PARTICLES:.0e} grains"),
            ));
        }
        let e = self.estimate();
        check_time_step(
            (
                "numerics.dt_factor",
                n.dt_factor,
                "numerics.dt_factor x the contact time from the stiffnesses and the grain mass",
            ),
            &self.wall,
            e.dt_seconds,
            e.estimated_steps as f64,
        )
    }

    /// The rotational decay rate γ at this scene's Δt, and γ t_c's inverse (how many contact
    /// durations ω takes to e-fold), for the models that decay ω.
    fn resolve_paths(&mut self, scene_dir: &std::path::Path) {
        if let Some(src) = &mut self.packing.source {
            let p = std::path::Path::new(src.as_str());
            if p.is_relative() && !scene_dir.as_os_str().is_empty() {
                *src = scene_dir.join(p).to_string_lossy().into_owned();
            }
        }
    }

    fn derived(&self) -> Vec<(&'static str, f64)> {
        let dt = self.dt_s();
        match self.effects.rotational_resistance.decay_rate_per_s(dt) {
            Some(g) => vec![
                ("rotation_decay_rate_per_s", g),
                (
                    "rotation_efolding_over_contact_time",
                    1.0 / (g * self.contact_time_s()),
                ),
            ],
            None => Vec::new(),
        }
    }

    fn warnings(&self) -> Vec<String> {
        let rr = &self.effects.rotational_resistance;
        let mut w = Vec::new();
        if let (true, RotationalResistance::AngularVelocityFactorPerStep { factor }) =
            (rr.depends_on_dt(), rr)
        {
            let dt = self.dt_s();
            w.push(format!(
                "effects.rotational_resistance: the factor {factor} is applied once per step, so its \
                 decay rate γ = −ln f / Δt = {:.4e} 1/s depends on the step (Δt = {dt:.4e} s; \
                 halving numerics.dt_factor doubles γ). For a result that does not move with Δt, \
                 state the rate: {{ model = \"angular_velocity_decay\", rate_per_s = γ }}, or \
                 the factor with the step it was calibrated at: {{ model = \"angular_velocity_decay\", \
                 factor = {factor}, reference_dt_s = Δt_ref }}",
                -factor.ln() / dt
            ));
        }
        w
    }

    /// Particles from the porosity, dt, u_r from Eq. 19 (d_p = d), and the steps of
    /// [`crate::scene::common::WallSpec::collapse_duration_s`].
    fn estimate(&self) -> CostEstimate {
        let particles = self.particle_count();
        let dt = self.dt_s();
        let (u_r, midi) = self.wall_speed();
        let t_f = self
            .wall
            .collapse_duration_s(&self.geometry, self.midi_grain_size_m());
        let steps = (t_f / dt).ceil() as u64;
        CostEstimate {
            particles,
            dt_seconds: dt,
            wall_speed_m_per_s: u_r,
            midi_number: midi,
            estimated_steps: steps,
            estimated_particle_steps: particles as f64 * steps as f64,
            peak_memory_bytes: crate::scene::limits::dem_peak_bytes(
                (self.packing.overfill * particles as f64) as u64,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn paper(a: f64) -> DemScene {
        toml::from_str(&format!(
            "[scene]\nmethod = \"dem\"\n[geometry]\naspect_ratio = {a}\nr_i_m = 5.68e-3\n"
        ))
        .unwrap()
    }

    /// N = 10 704 grains at a = 0.55 (the column's volume at porosity 0.42); u_r = 3.11e-3 m/s
    /// at I = 1e-3 (Eq. 19).
    #[test]
    fn estimate_gives_the_paper_grain_count_and_wall_speed() {
        let s = paper(0.55);
        s.validate().unwrap();
        let e = s.estimate();
        assert_eq!(e.particles, 10_704);
        assert!((e.wall_speed_m_per_s - 3.11e-3).abs() < 0.01e-3, "{e:?}");
        // LAMMPS bench: dt = t_c / 25 = 1.58e-7 s.
        assert!((e.dt_seconds - 1.58e-7).abs() < 0.01e-7, "{e:?}");
    }

    #[test]
    fn bad_fields_are_named() {
        let mut s = paper(0.55);
        s.material.restitution = 0.0;
        assert_eq!(s.validate().unwrap_err().field, "material.restitution");
        let mut s = paper(0.55);
        s.numerics.dt_factor = 0.5;
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "numerics.dt_factor");
        let mut s = paper(0.55);
        s.contact.floor.k_n_n_per_m = -1.0;
        assert_eq!(s.validate().unwrap_err().field, "contact.floor.k_n_n_per_m");
        let mut s = paper(0.55);
        s.material.friction_deg = -3.0;
        assert_eq!(s.validate().unwrap_err().field, "material.friction_deg");
        let bad: Result<DemScene, _> = toml::from_str(
            "[scene]\nmethod = \"dem\"\n[geometry]\naspect_ratio = 1\nr_i_m = 5e-3\n[material]\nbogus = 1\n",
        );
        assert!(bad.is_err());
    }
}
