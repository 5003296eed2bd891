//! A toy scene and solver for the runner's end-to-end tests: a lattice truncated cone of
//! known shape dropped from a small height onto its own resting places, bouncing with a
//! restitution until it is at rest, inside a wall that touches it for its first spacing of
//! travel. Its final deposit is the lattice cone, known independently of the observables.
#![allow(dead_code)]

pub mod run_dir;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use talus_sims::observables::synthetic::cone_lattice;
use talus_sims::scene::{
    CostEstimate, FieldError, GeometrySpec, OutputSpec, SceneHeader, SceneSpec, StopSpec, WallSpec,
};
use talus_sims::sim::{
    Checkpoint, CheckpointError, CheckpointReader, CheckpointWriter, Energies, Field, ParticleView,
    PhysicsError, Progress, SetupError, Simulation,
};

pub const G: f64 = 9.81;
pub const DT: f64 = 1e-4;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToyMaterial {
    /// Lattice spacing [m], in (0, r_i / 4].
    pub spacing_m: f64,
    /// Flank angle of the cone [°], in (0, 90).
    pub repose_deg: f64,
    /// Drop height [m], ≥ 0.
    pub drop_m: f64,
    /// Restitution of each landing, in [0, 1).
    pub restitution: f64,
    /// Inject a physics failure at this step.
    #[serde(default)]
    pub fail_at_step: Option<u64>,
    /// From this step on, report a time step that halves every step (the runner's
    /// time-step floor must stop the run).
    #[serde(default)]
    pub dt_collapse_at_step: Option<u64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToyScene {
    pub scene: SceneHeader,
    pub geometry: GeometrySpec,
    #[serde(default)]
    pub wall: WallSpec,
    #[serde(default)]
    pub stop: StopSpec,
    #[serde(default)]
    pub output: OutputSpec,
    pub material: ToyMaterial,
}

pub const TOY_TOML: &str = r#"# toy scene
[scene]
method = "sph"
seed = 7

[geometry]
aspect_ratio = 0.4
r_i_m = 0.05

[wall]
u_r_m_per_s = 0.05

[output]
frames = 5
history_rows = 20

[material]
spacing_m = 0.0025
repose_deg = 30.0
drop_m = 0.002
restitution = 0.5
"#;

fn range(field: &str, v: f64, ok: bool, expected: &str) -> Result<(), FieldError> {
    if ok {
        Ok(())
    } else {
        Err(FieldError::new(field, v, expected))
    }
}

impl SceneSpec for ToyScene {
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
        let g = &self.geometry;
        let m = &self.material;
        range(
            "geometry.aspect_ratio",
            g.aspect_ratio,
            g.aspect_ratio > 0.0 && g.aspect_ratio <= 20.0,
            "a number in (0, 20]",
        )?;
        range("geometry.r_i_m", g.r_i_m, g.r_i_m > 0.0, "a length > 0 m")?;
        // The estimate counts the lattice cell by cell: bounding r_i / spacing bounds its
        // cost (at most ~4e6 cells at a = 20), so that validation cannot hang.
        range(
            "material.spacing_m",
            m.spacing_m,
            m.spacing_m >= g.r_i_m / 40.0 && m.spacing_m <= g.r_i_m / 4.0,
            "a length in [r_i/40, r_i/4]",
        )?;
        range(
            "material.repose_deg",
            m.repose_deg,
            m.repose_deg > 0.0 && m.repose_deg < 90.0,
            "an angle in (0°, 90°)",
        )?;
        range(
            "material.drop_m",
            m.drop_m,
            m.drop_m >= 0.0,
            "a height ≥ 0 m",
        )?;
        range(
            "material.restitution",
            m.restitution,
            (0.0..1.0).contains(&m.restitution),
            "a number in [0, 1)",
        )?;
        let u = self.wall.u_r_m_per_s.unwrap_or(0.05);
        range("wall.u_r_m_per_s", u, u > 0.0, "a speed > 0 m/s")?;
        range(
            "stop.kinetic_energy_fraction",
            self.stop.kinetic_energy_fraction,
            self.stop.kinetic_energy_fraction > 0.0 && self.stop.kinetic_energy_fraction < 1.0,
            "a fraction in (0, 1)",
        )
    }
    fn estimate(&self) -> CostEstimate {
        let n = lattice(self).len();
        let u = self.wall.u_r_m_per_s.unwrap_or(0.05);
        let fall = (2.0 * self.material.drop_m / G).sqrt();
        let e = self.material.restitution;
        let t = (fall * (1.0 + 2.0 * e / (1.0 - e))).max(self.material.spacing_m / u);
        let steps = (t / DT).ceil() as u64;
        CostEstimate {
            particles: n,
            dt_seconds: DT,
            wall_speed_m_per_s: u,
            midi_number: talus_theory::midi_number(
                u,
                self.material.spacing_m,
                self.geometry.r_i_m,
                self.geometry.h_i_m(),
                G,
            ),
            estimated_steps: steps,
            estimated_particle_steps: (n as u64 * steps) as f64,
            peak_memory_bytes: talus_sims::scene::limits::BASE_BYTES,
        }
    }
}

/// Cell centres of the cubic lattice under min(h_i, (r_i − r) tan α) (cells whose top fits):
/// the same generator the observables' tests use.
pub fn lattice(s: &ToyScene) -> Vec<[f64; 3]> {
    let (r_i, h_i) = (s.geometry.r_i_m, s.geometry.h_i_m());
    let t = s.material.repose_deg.to_radians().tan();
    cone_lattice(s.material.spacing_m, h_i, t, r_i * t, 0.0, 0).position
}

pub struct ToySim {
    home_z: Vec<f64>,
    y: Vec<f64>,
    vz: Vec<f64>,
    position: Vec<[f64; 3]>,
    velocity: Vec<[f64; 3]>,
    mass: Vec<f64>,
    layer_h: Vec<i32>,
    layer_v: Vec<i32>,
    strain: Vec<f64>,
    density: Vec<f64>,
    dx: f64,
    e: f64,
    r_i: f64,
    u_r: f64,
    step: u64,
    fail_at: Option<u64>,
    dt_collapse_at: Option<u64>,
}

impl ToySim {
    pub fn new(s: &ToyScene) -> Result<Self, SetupError> {
        let home = lattice(s);
        if home.is_empty() {
            return Err(SetupError(
                "the toy cone holds no lattice cell: use a smaller material.spacing_m".into(),
            ));
        }
        let n = home.len();
        let dx = s.material.spacing_m;
        let r_i = s.geometry.r_i_m;
        let drop = s.material.drop_m;
        Ok(Self {
            home_z: home.iter().map(|p| p[2]).collect(),
            y: vec![drop; n],
            vz: vec![0.0; n],
            position: home.iter().map(|p| [p[0], p[1], p[2] + drop]).collect(),
            velocity: vec![[0.0; 3]; n],
            mass: vec![1e-3; n],
            layer_h: home.iter().map(|p| (p[2] / dx).floor() as i32).collect(),
            layer_v: home
                .iter()
                .map(|p| (p[0].hypot(p[1]) / (0.2 * r_i)).floor() as i32)
                .collect(),
            strain: home
                .iter()
                .map(|p| {
                    if p[0].hypot(p[1]) < 0.5 * r_i {
                        0.0
                    } else {
                        1.0
                    }
                })
                .collect(),
            density: vec![1540.0; n],
            dx,
            e: s.material.restitution,
            r_i,
            u_r: s.wall.u_r_m_per_s.unwrap_or(0.05),
            step: 0,
            fail_at: s.material.fail_at_step,
            dt_collapse_at: s.material.dt_collapse_at_step,
        })
    }
}

impl Simulation for ToySim {
    fn step(&mut self) -> Result<(), PhysicsError> {
        if self.fail_at == Some(self.step) {
            return Err(PhysicsError {
                step: self.step,
                particle: 0,
                quantity: "velocity",
                value: f64::NAN,
                why: "injected by the toy",
            });
        }
        let e = self.e;
        (
            &mut self.y,
            &mut self.vz,
            &mut self.position,
            &mut self.velocity,
            &self.home_z,
        )
            .into_par_iter()
            .for_each(|(y, v, p, vel, z0)| {
                if *y <= 0.0 && *v <= G * DT {
                    *v = 0.0; // resting on its place
                } else {
                    *v -= G * DT;
                    *y += *v * DT;
                    if *y < 0.0 {
                        *y = 0.0;
                        *v *= -e;
                    }
                }
                p[2] = z0 + *y;
                vel[2] = *v;
            });
        self.step += 1;
        Ok(())
    }
    fn progress(&self) -> Progress {
        let t = self.step as f64 * DT;
        let shrink = match self.dt_collapse_at {
            Some(k) if self.step > k => 0.5f64.powi((self.step - k).min(1000) as i32),
            _ => 1.0,
        };
        Progress {
            step: self.step,
            time_s: t,
            dt_s: DT * shrink,
            wall_radius_m: self.r_i + self.u_r * t,
        }
    }
    fn energies(&self) -> Energies {
        let mut e = Energies::default();
        for i in 0..self.mass.len() {
            e.kinetic_j += 0.5 * self.mass[i] * self.vz[i] * self.vz[i];
            e.potential_j += self.mass[i] * G * self.position[i][2];
        }
        e
    }
    fn wall_in_contact(&self) -> bool {
        self.progress().wall_radius_m < self.r_i + self.dx
    }
    fn view(&self) -> ParticleView<'_> {
        ParticleView {
            position: &self.position,
            velocity: &self.velocity,
            mass: &self.mass,
            radius: None,
            spacing_m: self.dx,
            layer_h: Some(&self.layer_h),
            layer_v: Some(&self.layer_v),
            plastic_strain: Some(&self.strain),
            extra: vec![Field {
                name: "density",
                components: 1,
                values: &self.density,
            }],
        }
    }
}

impl Checkpoint for ToySim {
    fn save_state(&self, w: &mut CheckpointWriter) {
        w.section("toy");
        w.value(self.step);
        w.array(&self.y);
        w.array(&self.vz);
        w.array(&self.position);
        w.array(&self.velocity);
    }
    fn load_state(&mut self, r: &mut CheckpointReader<'_>) -> Result<(), CheckpointError> {
        r.section("toy")?;
        self.step = r.value()?;
        r.array_exact("toy heights", &mut self.y)?;
        r.array_exact("toy speeds", &mut self.vz)?;
        r.array_exact("toy positions", &mut self.position)?;
        r.array_exact("toy velocities", &mut self.velocity)
    }
}

/// A solver wrapper that raises the interrupt flag (as SIGINT would) once the inner
/// solver reaches step `at`: a deterministic interruption.
pub struct InterruptAt<M> {
    pub inner: M,
    pub at: u64,
    pub flag: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl<M: Simulation> Simulation for InterruptAt<M> {
    fn step(&mut self) -> Result<(), PhysicsError> {
        self.inner.step()?;
        if self.inner.progress().step == self.at {
            self.flag.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        Ok(())
    }
    fn progress(&self) -> Progress {
        self.inner.progress()
    }
    fn energies(&self) -> Energies {
        self.inner.energies()
    }
    fn wall_in_contact(&self) -> bool {
        self.inner.wall_in_contact()
    }
    fn view(&self) -> ParticleView<'_> {
        self.inner.view()
    }
}

impl<M: Checkpoint> Checkpoint for InterruptAt<M> {
    fn save_state(&self, w: &mut CheckpointWriter) {
        self.inner.save_state(w)
    }
    fn load_state(&mut self, r: &mut CheckpointReader<'_>) -> Result<(), CheckpointError> {
        self.inner.load_state(r)
    }
}

/// A fresh temporary directory for one test.
pub fn temp_dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("talus-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn toy_scene() -> ToyScene {
    toml::from_str(TOY_TOML).unwrap()
}
