//! `SphScene`: the serde spec of an SPH scene file (data only; the runtime is built in
//! [`super::SphSimulation::new`]). Every default is the paper's value (§2.1.2) or, where the
//! paper is silent, a documented choice with its
//! evidence on the field.

use super::{lattice, timestep};
use crate::scene::common::{
    check, check_layer_tags, check_time_step, finite_nonneg, finite_pos, CostEstimate, FieldError,
    GeometrySpec, Method, OutputSpec, SceneHeader, SceneSpec, StopSpec, WallMotion, WallSpec,
    MAX_PARTICLES,
};
use crate::scene::limits;
use serde::{Deserialize, Serialize};

/// A whole SPH scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphScene {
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
    pub effects: EffectsSpec,
    #[serde(default)]
    pub numerics: NumericsSpec,
    #[serde(default)]
    pub layers: LayersSpec,
}

/// `[material]`: Drucker–Prager soil (paper §2.1.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialSpec {
    /// Bulk modulus K [Pa] (paper 5 MPa).
    pub bulk_modulus_pa: f64,
    /// Poisson's ratio ν, in (0, 0.5) (paper 0.3).
    pub poisson_ratio: f64,
    /// Friction angle φ [°], in (0, 90) (paper 30).
    pub friction_deg: f64,
    /// Dilatancy angle ψ [°], in [0, φ] (paper 0).
    pub dilatancy_deg: f64,
    /// Cohesion c [Pa], ≥ 0 (paper 0).
    pub cohesion_pa: f64,
    /// Bulk density ρ₀ [kg/m³] (paper 1540; its "kg/cm³" is a unit slip).
    pub density_kg_per_m3: f64,
}

impl Default for MaterialSpec {
    fn default() -> Self {
        Self {
            bulk_modulus_pa: 5.0e6,
            poisson_ratio: 0.3,
            friction_deg: 30.0,
            dilatancy_deg: 0.0,
            cohesion_pa: 0.0,
            density_kg_per_m3: 1540.0,
        }
    }
}

impl MaterialSpec {
    /// Shear modulus G = 3K(1 − 2ν) / (2(1 + ν)) [Pa].
    pub fn shear_modulus(&self) -> f64 {
        3.0 * self.bulk_modulus_pa * (1.0 - 2.0 * self.poisson_ratio)
            / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Eq. (17) text: c = √(4G/(3ρ) + K/ρ), the P-wave speed of the skeleton [m/s].
    pub fn sound_speed(&self) -> f64 {
        let rho = self.density_kg_per_m3;
        (4.0 * self.shear_modulus() / (3.0 * rho) + self.bulk_modulus_pa / rho).sqrt()
    }
}

/// `[effects]`: which physical terms are built. An effect that is off is not constructed,
/// not scheduled and its particle columns are not allocated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EffectsSpec {
    /// Drucker–Prager plasticity with Bui's corrections (off: linear elastic).
    pub plasticity: bool,
    /// Jaumann rotation of the stress (Eq. 15).
    pub jaumann: bool,
    /// Monaghan's artificial viscosity Π_ij in Eq. (4).
    pub artificial_viscosity: bool,
    /// Gray/Monaghan artificial stress against the tensile instability.
    pub artificial_stress: bool,
    /// Accumulated equivalent plastic strain per particle (needs `plasticity`).
    pub plastic_strain: bool,
    /// Horizontal and vertical layer tags per particle (Figs. 7, 8).
    pub layer_tags: bool,
    /// δ-SPH density diffusion (Molteni & Colagrossi 2009; DualSPHysics's default) with
    /// coefficient `numerics.density_diffusion_delta`. Off by default, as in the paper (plain
    /// Eq. 3): continuity alone lets the density drift far beyond the elastic strain
    /// (measured: ±20 % at t_n = 0.6 in paper-sph-a0.55, where K = 5 MPa allows 0.01 %).
    pub density_diffusion: bool,
}

impl Default for EffectsSpec {
    fn default() -> Self {
        Self {
            plasticity: true,
            jaumann: true,
            artificial_viscosity: true,
            artificial_stress: true,
            plastic_strain: true,
            layer_tags: true,
            density_diffusion: false,
        }
    }
}

/// What the wall particles' density and stress do (`numerics.wall_stress`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallStress {
    /// They keep the geostatic state of the column at their height for the whole run, and
    /// soil continuity leaves them out.
    #[default]
    Geostatic,
    /// They integrate continuity (Eq. 3) and the Drucker–Prager stress rate (Eq. 15, with
    /// Bui's corrections) from their soil neighbours, like soil, with prescribed positions
    /// and velocities: the dynamic boundary of Crespo et al. 2007, whose boundary particles
    /// sum over fluid neighbours only, as the paper describes its wall ("treated similar to
    /// other soil particles"). Soil continuity still leaves the wall out (with it, a tall
    /// column's soil beside the receding wall was torn to 0.1 ρ₀).
    Evolving,
}

fn is_geostatic_wall(w: &WallStress) -> bool {
    *w == WallStress::Geostatic
}

/// How the stress starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InitialStress {
    /// σ_zz = −ρ₀ g (h − z), σ_xx = σ_yy = K₀ σ_zz, no shear.
    #[default]
    Geostatic,
    /// σ = 0 (then settle under gravity with the wall fixed).
    Zero,
}

/// `[numerics]`: discretisation and stabilisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NumericsSpec {
    /// Initial particle spacing Δx [m] (paper 5 mm).
    pub dx_m: f64,
    /// Smoothing length h / Δx, in [1, 2] (not stated in the paper). Default 1.2:
    /// W(0)/W(Δx) = 2.549 there, the artificial-stress exponent n = 2.55 (Monaghan 2000).
    pub h_over_dx: f64,
    /// Courant coefficient of Eq. (18), in (0, 1] (paper 0.2).
    pub courant: f64,
    /// Extra factor on Eq. (18)'s dt, in (0, 1]; 1 = exactly the paper's bound.
    pub time_step_factor: f64,
    /// Monaghan artificial viscosity α_Π ≥ 0. Not stated in the paper; granular SPH
    /// codes use 0.1 to 0.5. Default 0.5 (Project Chrono's granular SPH default): at 0.1 the kinetic
    /// energy of a released column grew beyond the potential energy lost, with the no-slip
    /// ghost floor, in our runs; 0.5 dissipates.
    pub viscosity_alpha: f64,
    /// Monaghan artificial viscosity β_Π ≥ 0 (Project Chrono's granular SPH default: 0).
    pub viscosity_beta: f64,
    /// δ of the density diffusion, in (0, 1] (DualSPHysics's recommended 0.1); used when
    /// `effects.density_diffusion` is on.
    pub density_diffusion_delta: f64,
    /// Artificial stress ε ≥ 0 (Gray, Monaghan & Swift 2001). Default 0.5.
    pub artificial_stress_eps: f64,
    /// Artificial stress exponent n > 0 (Monaghan 2000: n = W(0)/W(Δx), 2.55
    /// at h = 1.2 Δx).
    pub artificial_stress_n: f64,
    /// Initial stress state.
    pub initial_stress: InitialStress,
    /// Earth-pressure coefficient K₀ of the geostatic state, in (0, 2]; default 1 − sin φ (Jaky).
    pub k0: Option<f64>,
    /// Settling time with the wall fixed before t = 0 [s], ≥ 0 (default 0: geostatic start).
    pub settle_time_s: f64,
    /// Velocity damping rate during settling only [1/s], ≥ 0 (v ← v e^(−γ dt)).
    pub settle_damping_per_s: f64,
    /// Number of wall particle layers, ≥ 1; default ceil(2h/Δx).
    pub wall_layers: Option<u32>,
    /// The wall particles' density and stress: "geostatic" (kept) or "evolving" (integrated
    /// like soil). Default "geostatic".
    #[serde(skip_serializing_if = "is_geostatic_wall")]
    pub wall_stress: WallStress,
    /// Friction angle of the hard floor under the ghost layer [°], in [0, 89]
    /// (`sph/floor_contact.rs`); default the soil's φ: a rough floor fails in the soil next
    /// to it. 0 is a frictionless floor, on which unconfined toe particles slide freely.
    pub floor_friction_deg: Option<f64>,
    /// Neighbour-list skin / Δx, in [0, 1]: the list is rebuilt when a particle has moved
    /// half the skin.
    pub skin_over_dx: f64,
}

impl Default for NumericsSpec {
    fn default() -> Self {
        Self {
            dx_m: 0.005,
            h_over_dx: 1.2,
            courant: 0.2,
            time_step_factor: 1.0,
            viscosity_alpha: 0.5,
            viscosity_beta: 0.0,
            density_diffusion_delta: 0.1,
            artificial_stress_eps: 0.5,
            artificial_stress_n: 2.55,
            initial_stress: InitialStress::Geostatic,
            k0: None,
            settle_time_s: 0.0,
            settle_damping_per_s: 0.0,
            wall_layers: None,
            wall_stress: WallStress::Geostatic,
            floor_friction_deg: None,
            skin_over_dx: 0.2,
        }
    }
}

impl NumericsSpec {
    /// Smoothing length h [m].
    pub fn h(&self) -> f64 {
        self.h_over_dx * self.dx_m
    }
}

/// `[layers]`: how many coloured layers the tags count (Figs. 7 and 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LayersSpec {
    /// Horizontal layers over h_i, ≥ 1.
    pub horizontal: u32,
    /// Vertical (ring) layers over r_i, ≥ 1.
    pub vertical: u32,
}

impl Default for LayersSpec {
    fn default() -> Self {
        Self {
            horizontal: 6,
            vertical: 5,
        }
    }
}

impl SphScene {
    /// The paper's scene (§2.1.2, §2.3) at aspect ratio `a`: r_i = 4.98 cm, Δx = 5 mm, I = 1e-3.
    pub fn paper(a: f64) -> Self {
        Self {
            scene: SceneHeader {
                method: Method::Sph,
                name: Some(format!("paper-sph-a{a}")),
                seed: 0,
                reference: None,
            },
            geometry: GeometrySpec {
                aspect_ratio: a,
                r_i_m: 0.0498,
            },
            wall: WallSpec {
                midi_number: Some(1e-3),
                ..WallSpec::default()
            },
            stop: StopSpec::default(),
            output: OutputSpec::default(),
            material: MaterialSpec::default(),
            effects: EffectsSpec::default(),
            numerics: NumericsSpec::default(),
            layers: LayersSpec::default(),
        }
    }

    /// K₀ of the geostatic state.
    pub fn k0(&self) -> f64 {
        self.numerics
            .k0
            .unwrap_or(1.0 - self.material.friction_deg.to_radians().sin())
    }

    /// The floor's Coulomb coefficient μ = tan(`numerics.floor_friction_deg`, default φ).
    pub fn floor_friction(&self) -> f64 {
        self.numerics
            .floor_friction_deg
            .unwrap_or(self.material.friction_deg)
            .to_radians()
            .tan()
    }

    /// Eq. (19) particle size d_p [m]: `wall.midi_grain_size_m`, else Δx.
    pub fn midi_grain_size(&self) -> f64 {
        self.wall.midi_grain_size_m.unwrap_or(self.numerics.dx_m)
    }

    /// u_r [m/s]: given, or from the Midi number (Eq. 19, default I = 1e-3); 0 for release.
    pub fn wall_speed(&self) -> f64 {
        self.wall
            .speed_m_per_s(&self.geometry, self.midi_grain_size())
    }

    /// The time step of Eqs. (16)–(18) at rest ([`timestep::rest_time_step`]) for this
    /// scene's h, sound speed (Eq. 17 text), Courant number and safety factor.
    pub fn rest_time_step(&self) -> f64 {
        let n = &self.numerics;
        timestep::rest_time_step(
            n.h(),
            self.material.sound_speed(),
            n.courant,
            n.time_step_factor,
        )
    }

    /// I of Eq. (19) for the wall speed actually used.
    pub fn midi_number(&self) -> f64 {
        self.geometry
            .midi_number(self.wall_speed(), self.midi_grain_size())
    }
}

impl SphScene {
    /// Soil particles of the column ([`lattice::column_count`], saturating).
    pub fn particle_count(&self) -> usize {
        lattice::column_count(
            self.geometry.r_i_m,
            self.geometry.h_i_m(),
            self.numerics.dx_m,
        )
    }

    /// The wall ring points (stored, active at the end) as `SphSimulation::new` sizes them:
    /// out to 1.2 × the theory's runout at a repose angle a little below φ, 2h/Δx layers,
    /// up to the column's top plus the kernel's reach (none for `release`).
    fn wall_count(&self) -> (u64, u64) {
        if self.wall.motion == WallMotion::Release {
            return (0, 0);
        }
        let (g, n) = (&self.geometry, &self.numerics);
        let dx = n.dx_m;
        let repose = (self.material.friction_deg - 5.0).clamp(5.0, 25.0);
        let r_final = 1.2 * talus_theory::cone_runout_ratio(g.aspect_ratio, repose) * g.r_i_m;
        let layers = n
            .wall_layers
            .map_or((2.0 * n.h_over_dx).ceil() as usize, |l| l as usize);
        let h_top = lattice::layer_count(g.h_i_m(), dx) as f64 * dx;
        let reach = (2.0 * n.h_over_dx + n.skin_over_dx) * dx;
        lattice::wall_count(g.r_i_m, r_final, h_top + reach, layers, dx)
    }

    /// The estimated simulated duration [s] ([`WallSpec::collapse_duration_s`]).
    fn duration_s(&self) -> f64 {
        self.wall
            .collapse_duration_s(&self.geometry, self.midi_grain_size())
    }
}

impl SceneSpec for SphScene {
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
        let m = &self.material;
        let n = &self.numerics;
        let g = &self.geometry;
        check(
            self.scene.method == Method::Sph,
            "scene.method",
            self.scene.method.as_str(),
            "\"sph\" for an SPH scene",
        )?;
        g.check()?;
        let k = m.bulk_modulus_pa;
        check(finite_pos(k), "material.bulk_modulus_pa", k, "K > 0 [Pa]")?;
        let nu = m.poisson_ratio;
        check(
            nu > 0.0 && nu < 0.5,
            "material.poisson_ratio",
            nu,
            "a number in (0, 0.5)",
        )?;
        let phi = m.friction_deg;
        check(
            phi > 0.0 && phi < 90.0,
            "material.friction_deg",
            phi,
            "an angle in (0, 90) [deg]",
        )?;
        let psi = m.dilatancy_deg;
        check(
            psi >= 0.0 && psi <= phi,
            "material.dilatancy_deg",
            psi,
            &format!("an angle in [0, friction_deg = {phi}] [deg]"),
        )?;
        let c = m.cohesion_pa;
        check(finite_nonneg(c), "material.cohesion_pa", c, "c >= 0 [Pa]")?;
        let rho = m.density_kg_per_m3;
        check(
            finite_pos(rho),
            "material.density_kg_per_m3",
            rho,
            "rho > 0 [kg/m^3]",
        )?;

        check(
            finite_pos(n.dx_m),
            "numerics.dx_m",
            n.dx_m,
            "a spacing > 0 [m]",
        )?;
        let rings = g.r_i_m / n.dx_m;
        check(
            rings >= 2.5,
            "numerics.dx_m",
            n.dx_m,
            &format!(
                "at most r_i / 2.5 = {} m (the column needs >= 3 rings)",
                g.r_i_m / 2.5
            ),
        )?;
        check(
            g.h_i_m() / n.dx_m >= 2.0,
            "numerics.dx_m",
            n.dx_m,
            &format!(
                "at most h_i / 2 = {} m (the column needs >= 2 layers)",
                g.h_i_m() / 2.0
            ),
        )?;
        check(
            (1.0..=2.0).contains(&n.h_over_dx),
            "numerics.h_over_dx",
            n.h_over_dx,
            "a number in [1, 2]",
        )?;
        check(
            n.courant > 0.0 && n.courant <= 1.0,
            "numerics.courant",
            n.courant,
            "a number in (0, 1]",
        )?;
        let f = n.time_step_factor;
        check(
            f > 0.0 && f <= 1.0,
            "numerics.time_step_factor",
            f,
            "a number in (0, 1] (1 = the Eq. 18 bound)",
        )?;
        let (va, vb) = (n.viscosity_alpha, n.viscosity_beta);
        check(
            finite_nonneg(va),
            "numerics.viscosity_alpha",
            va,
            "alpha >= 0",
        )?;
        check(
            finite_nonneg(vb),
            "numerics.viscosity_beta",
            vb,
            "beta >= 0",
        )?;
        let dd = n.density_diffusion_delta;
        check(
            dd > 0.0 && dd <= 1.0,
            "numerics.density_diffusion_delta",
            dd,
            "a number in (0, 1] (DualSPHysics: 0.1)",
        )?;
        let eps = n.artificial_stress_eps;
        check(
            finite_nonneg(eps),
            "numerics.artificial_stress_eps",
            eps,
            "eps >= 0",
        )?;
        let an = n.artificial_stress_n;
        check(
            an > 0.0 && an <= 10.0,
            "numerics.artificial_stress_n",
            an,
            "n in (0, 10]",
        )?;
        if let Some(k0) = n.k0 {
            check(
                k0 > 0.0 && k0 <= 2.0,
                "numerics.k0",
                k0,
                "a number in (0, 2]",
            )?;
        }
        let st = n.settle_time_s;
        check(
            finite_nonneg(st),
            "numerics.settle_time_s",
            st,
            "a time >= 0 [s]",
        )?;
        let sd = n.settle_damping_per_s;
        check(
            finite_nonneg(sd),
            "numerics.settle_damping_per_s",
            sd,
            "a rate >= 0 [1/s]",
        )?;
        if let Some(l) = n.wall_layers {
            check(
                (1..=8).contains(&l),
                "numerics.wall_layers",
                l,
                "an integer in [1, 8]",
            )?;
        }
        if let Some(ff) = n.floor_friction_deg {
            check(
                (0.0..=89.0).contains(&ff),
                "numerics.floor_friction_deg",
                ff,
                "an angle in [0, 89] degrees",
            )?;
        }
        let sk = n.skin_over_dx;
        check(
            (0.0..=1.0).contains(&sk),
            "numerics.skin_over_dx",
            sk,
            "a number in [0, 1]",
        )?;
        check_layer_tags("layers", self.layers.horizontal, self.layers.vertical)?;
        check(
            !self.effects.plastic_strain || self.effects.plasticity,
            "effects.plastic_strain",
            true,
            "false unless effects.plasticity = true (no plastic strain without plasticity)",
        )?;

        let w = &self.wall;
        if let Some(u) = w.u_r_m_per_s {
            check(
                finite_pos(u) && u <= 10.0,
                "wall.u_r_m_per_s",
                u,
                "u_r in (0, 10] [m/s]",
            )?;
        }
        w.check()?;
        let s = &self.stop;
        check(
            finite_pos(s.kinetic_energy_fraction) && s.kinetic_energy_fraction < 1.0,
            "stop.kinetic_energy_fraction",
            s.kinetic_energy_fraction,
            "a fraction in (0, 1)",
        )?;
        if let Some(t) = s.max_time_s {
            check(finite_pos(t), "stop.max_time_s", t, "a time > 0 [s]")?;
        }
        check(
            self.output.frames >= 2,
            "output.frames",
            self.output.frames,
            "an integer >= 2 (first and last frame)",
        )?;
        let particles = self.particle_count();
        check(
            particles <= MAX_PARTICLES,
            "numerics.dx_m",
            n.dx_m,
            &format!(
                "a spacing giving at most {MAX_PARTICLES:.0e} particles (this one gives {})",
                if particles == usize::MAX {
                    "more than 1e12".to_string()
                } else {
                    format!("{particles:.3e}", particles = particles as f64)
                }
            ),
        )?;
        let dt = self.rest_time_step();
        check_time_step(
            (
                "numerics.time_step_factor",
                f,
                "numerics.time_step_factor, courant and h_over_dx, and the sound speed from material.bulk_modulus_pa and density_kg_per_m3",
            ),
            &self.wall,
            dt,
            self.duration_s() / dt,
        )
    }

    fn estimate(&self) -> CostEstimate {
        let particles = self.particle_count();
        let dt = self.rest_time_step();
        let u_r = self.wall_speed();
        let steps = (self.duration_s() / dt).ceil().min(1e18) as u64;
        let (stored, active) = self.wall_count();
        let n = &self.numerics;
        let memory = limits::sph_peak_bytes(
            particles as u64,
            stored,
            active,
            n.h_over_dx,
            n.skin_over_dx,
        );
        CostEstimate {
            particles,
            dt_seconds: dt,
            wall_speed_m_per_s: u_r,
            midi_number: self.midi_number(),
            estimated_steps: steps,
            estimated_particle_steps: particles as f64 * steps as f64,
            peak_memory_bytes: memory,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::loader::{SceneErrorKind, SceneSource};
    use crate::scene::reference::minimal_scene;
    use std::path::Path;

    /// Eqs. (16)–(18): at h = 1.2 Δx = 6 mm and the paper's soil, dt = 0.2 h / c = 1.657e-5 s
    /// (c = 72.42 m/s from K = 5 MPa, ν = 0.3, ρ = 1540).
    #[test]
    fn paper_rest_step() {
        let s = SphScene::paper(2.0);
        assert!((s.material.sound_speed() - 72.42).abs() < 0.01);
        let dt = s.rest_time_step();
        assert!((dt - 1.657e-5).abs() < 0.001e-5, "{dt}");
    }

    /// The floor's μ is tan φ of the soil unless `numerics.floor_friction_deg` gives its own
    /// angle (0: frictionless); outside [0, 89]° the key is refused by name.
    #[test]
    fn floor_friction_defaults_to_the_soils_and_is_range_checked() {
        let read = |extra: &str| {
            let text = format!("{}[numerics]\n{extra}", minimal_scene(Method::Sph));
            SceneSource::from_text(Path::new("f.toml"), text, &[])
                .and_then(|s| s.scene::<SphScene>())
        };
        let phi = read("").unwrap();
        assert_eq!(phi.floor_friction(), 30f64.to_radians().tan());
        assert_eq!(
            read("floor_friction_deg = 0").unwrap().floor_friction(),
            0.0
        );
        let f = read("floor_friction_deg = 20.0").unwrap().floor_friction();
        assert!((f - 0.36397023426620234).abs() < 1e-15, "{f}");
        let e = read("floor_friction_deg = 90.0").unwrap_err().to_string();
        assert!(
            e.contains("numerics.floor_friction_deg") && e.contains("[0, 89]"),
            "{e}"
        );
    }

    /// SPH has no `effects.energy`: the runner always keeps the soil's energy, which the stop
    /// rule needs, so there is nothing to switch. A scene that sets it (older scene files do)
    /// is refused with the key, its line and the keys `[effects]` has.
    #[test]
    fn effects_energy_is_refused_by_name() {
        let text = format!("{}[effects]\nenergy = true\n", minimal_scene(Method::Sph));
        let e = SceneSource::from_text(Path::new("old.toml"), text, &[])
            .and_then(|s| s.scene::<SphScene>())
            .unwrap_err();
        assert_eq!(e.kind, SceneErrorKind::Schema);
        let msg = e.to_string();
        assert!(
            msg.starts_with("old.toml:7:1: effects.energy = true: unknown field `energy`")
                && msg.contains("`density_diffusion`"),
            "{msg}"
        );
    }
}
