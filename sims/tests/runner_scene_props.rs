//! Property tests (a fuzz target for the scene loader): arbitrary text and arbitrary `--set`
//! arguments give a scene or a `SceneError`, never a panic, for the toy, SPH and DEM scenes;
//! every error names the file. Damaged checkpoints (bytes changed behind a valid checksum,
//! truncated, extended) are refused or loaded, never a panic.
//!
//! CI runs `TALUS_FUZZ_CASES` (default 300) cases per property; a long run outside CI:
//! `TALUS_FUZZ_CASES=100000 cargo test --release -p talus-sims --test integration runner_scene_props`.

use crate::runner_support;

use std::path::Path;

use proptest::prelude::*;
use runner_support::{ToyScene, TOY_TOML};
use talus_sims::dem::{DemScene, DemSimulation};
use talus_sims::output::checkpoint::{
    fnv1a64, list_checkpoints, CheckpointReader, CheckpointWriter,
};
use talus_sims::runner::{resume_scene, run_scene, RunOptions};
use talus_sims::scene::{Method, SceneSource, SceneSpec};
use talus_sims::sim::{Checkpoint, SetupOptions};
use talus_sims::sph::{SphScene, SphSimulation};

fn cases() -> u32 {
    std::env::var("TALUS_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300)
}

const SPH_TOML: &str = include_str!("../../scenes/quick-sph-a2.toml");
const DEM_TOML: &str = include_str!("../../scenes/quick-dem-a0.55.toml");

/// Load a real scene (whichever method it names) with `sets`.
fn load_real(text: &str, sets: &[String]) -> Result<(), String> {
    let src = SceneSource::from_text(Path::new("real.toml"), text.to_string(), sets)
        .map_err(|e| e.to_string())?;
    match src.method().map_err(|e| e.to_string())? {
        Method::Sph => src.scene::<SphScene>().map(|_| ()),
        Method::Dem => src.scene::<DemScene>().map(|_| ()),
    }
    .map_err(|e| e.to_string())
}

/// Every key of the SPH and DEM scenes (and some that are not).
fn real_key() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "scene.method",
        "scene.seed",
        "scene.name",
        "geometry.aspect_ratio",
        "geometry.r_i_m",
        "wall.motion",
        "wall.u_r_m_per_s",
        "wall.midi_number",
        "wall.midi_grain_size_m",
        "stop.kinetic_energy_fraction",
        "stop.max_time_s",
        "stop.max_steps",
        "output.frames",
        "output.history_rows",
        "output.checkpoint_interval_s",
        "output.checkpoint_every_steps",
        "material.bulk_modulus_pa",
        "material.poisson_ratio",
        "material.friction_deg",
        "material.dilatancy_deg",
        "material.cohesion_pa",
        "material.density_kg_per_m3",
        "material.diameter_m",
        "material.diameter_spread",
        "material.restitution",
        "numerics.dx_m",
        "numerics.h_over_dx",
        "numerics.courant",
        "numerics.time_step_factor",
        "numerics.viscosity_alpha",
        "numerics.viscosity_beta",
        "numerics.artificial_stress_eps",
        "numerics.density_diffusion_delta",
        "numerics.artificial_stress_n",
        "numerics.k0",
        "numerics.settle_time_s",
        "numerics.settle_damping_per_s",
        "numerics.wall_layers",
        "numerics.skin_over_dx",
        "numerics.initial_stress",
        "numerics.dt_factor",
        "numerics.skin_fraction",
        "effects.plasticity",
        "effects.density_diffusion",
        "effects.plastic_strain",
        "effects.layer_tags",
        "effects.rotational_resistance",
        "effects.rotational_resistance.factor",
        "effects.tangential_friction",
        "effects.damping",
        "effects.energy",
        "layers.horizontal",
        "layers.vertical",
        "contact.k_n_n_per_m",
        "contact.k_s_n_per_m",
        "contact.tangential_damping_fraction",
        "contact.floor.k_n_n_per_m",
        "contact.floor.friction_deg",
        "contact.cylinder.k_s_n_per_m",
        "packing.porosity_target",
        "packing.overfill",
        "packing.settle_ke_fraction",
        "packing.max_settle_time_s",
        "packing.friction_deg",
        "packing.cache",
        "nope",
        "material.x.y",
    ])
    .prop_map(str::to_string)
}

fn load(text: String, sets: &[String]) -> Result<ToyScene, String> {
    let src =
        SceneSource::from_text(Path::new("fuzz.toml"), text, sets).map_err(|e| e.to_string())?;
    src.method().map_err(|e| e.to_string())?;
    src.scene::<ToyScene>().map_err(|e| e.to_string())
}

/// Keys the toy scene has, and some it has not.
fn key() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "scene.method",
        "scene.seed",
        "scene.name",
        "geometry.aspect_ratio",
        "geometry.r_i_m",
        "wall.motion",
        "wall.u_r_m_per_s",
        "stop.max_steps",
        "output.frames",
        "material.spacing_m",
        "material.restitution",
        "material.drop_m",
        "material",
        "material.x.y",
        "nope",
        "scene.method.deep",
    ])
    .prop_map(str::to_string)
}

/// Values of every TOML kind, and junk.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|x| x.to_string()),
        any::<i64>().prop_map(|x| x.to_string()),
        Just("true".to_string()),
        Just("\"dem\"".to_string()),
        Just("[1, 2]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("nan".to_string()),
        "[ -~]{0,12}",
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn arbitrary_text_never_panics(text in "[ -~\n]{0,200}") {
        if let Err(e) = load(text, &[]) {
            prop_assert!(e.starts_with("fuzz.toml"), "{}", e);
        }
    }

    #[test]
    fn mutated_scenes_never_panic(cut in 0usize..TOY_TOML.len(), insert in "[ -~\n]{0,8}") {
        let mut text = TOY_TOML.to_string();
        let at = (0..=cut).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
        text.insert_str(at, &insert);
        if let Err(e) = load(text, &[]) {
            prop_assert!(e.starts_with("fuzz.toml"), "{}", e);
        }
    }

    #[test]
    fn arbitrary_sets_never_panic_and_bad_ones_are_named(sets in prop::collection::vec((key(), value()), 0..4)) {
        let args: Vec<String> = sets.iter().map(|(k, v)| format!("{k}={v}")).collect();
        if let Err(e) = load(TOY_TOML.to_string(), &args) {
            prop_assert!(e.starts_with("fuzz.toml"), "{}", e);
            // The file alone is valid: the fault must be one of the --set arguments.
            prop_assert!(args.iter().any(|a| e.contains(&format!("--set {a}"))), "{} from {:?}", e, args);
        }
    }

    #[test]
    fn real_scenes_with_arbitrary_sets_never_panic(
        dem in any::<bool>(),
        sets in prop::collection::vec((real_key(), value()), 1..5),
    ) {
        let args: Vec<String> = sets.iter().map(|(k, v)| format!("{k}={v}")).collect();
        let text = if dem { DEM_TOML } else { SPH_TOML };
        if let Err(e) = load_real(text, &args) {
            prop_assert!(e.starts_with("real.toml"), "{}", e);
            prop_assert!(args.iter().any(|a| e.contains(&format!("--set {a}"))), "{} from {:?}", e, args);
        }
    }

    #[test]
    fn real_scene_text_mutations_never_panic(dem in any::<bool>(), cut in 0usize..2000, insert in "[ -~\n]{0,8}") {
        let mut text = if dem { DEM_TOML } else { SPH_TOML }.to_string();
        let cut = cut.min(text.len());
        let at = (0..=cut).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
        text.insert_str(at, &insert);
        if let Err(e) = load_real(&text, &[]) {
            prop_assert!(e.starts_with("real.toml"), "{}", e);
        }
    }
}

/// A payload damaged at `at` (xor `mask`), truncated or extended, re-wrapped with a valid
/// header and checksum: only the parser stands between it and the solver.
fn damaged(file: &[u8], at: usize, mask: u8, resize: i64) -> Vec<u8> {
    const HEADER: usize = 36;
    let mut payload = file[HEADER..file.len() - 8].to_vec();
    if !payload.is_empty() {
        let k = at % payload.len();
        payload[k] ^= mask;
    }
    let new_len = (payload.len() as i64 + resize).max(0) as usize;
    payload.resize(new_len, 0xA5);
    let mut out = file[..HEADER].to_vec();
    out[28..36].copy_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let sum = fnv1a64(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

fn small_dem() -> DemSimulation {
    let text = DEM_TOML.to_string();
    let scene: DemScene = SceneSource::from_text(Path::new("d.toml"), text, &[])
        .unwrap()
        .scene()
        .unwrap();
    let d = scene.material.diameter_m;
    let pos: Vec<[f64; 3]> = (0..18)
        .map(|k| {
            [
                (k % 3) as f64 * d,
                ((k / 3) % 3) as f64 * d,
                (k / 9) as f64 * d + 0.5 * d,
            ]
        })
        .collect();
    DemSimulation::from_packing(&scene, packing(d, pos)).unwrap()
}

/// Grains of diameter `d` at `pos`, as a settled packing.
fn packing(d: f64, pos: Vec<[f64; 3]>) -> talus_sims::dem::packing::Packing {
    talus_sims::dem::packing::Packing {
        radius: vec![0.5 * d; pos.len()],
        pos,
        from_cache: false,
        settle_time_s: 0.0,
    }
}

fn small_sph() -> SphSimulation {
    let sets = vec!["geometry.aspect_ratio=0.5".to_string()];
    let scene: SphScene = SceneSource::from_text(Path::new("s.toml"), SPH_TOML.to_string(), &sets)
        .unwrap()
        .scene()
        .unwrap();
    SphSimulation::for_resume(&scene).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases().min(2000)))]

    #[test]
    fn damaged_checkpoints_are_refused_or_loaded_never_a_panic(
        dem in any::<bool>(), at in any::<usize>(), mask in 1u8..=255, resize in -64i64..64,
    ) {
        thread_local! {
            static SIMS: std::cell::RefCell<(DemSimulation, SphSimulation)> =
                std::cell::RefCell::new((small_dem(), small_sph()));
        }
        SIMS.with(|s| {
            let (d, p) = &mut *s.borrow_mut();
            let mut w = CheckpointWriter::new();
            if dem { d.save_state(&mut w) } else { p.save_state(&mut w) }
            let file = damaged(&w.finish(7, 0), at, mask, resize);
            let mut r = CheckpointReader::open(&file, 7).unwrap();
            // Ok or Err are both fine; what matters is that it returns.
            let _ = if dem { d.load_state(&mut r) } else { p.load_state(&mut r) };
        });
    }
}

/// A toy run interrupted at step 120 (checkpoints at 100 and 120), kept as a template.
fn toy_checkpoint() -> &'static (ToyScene, Vec<u8>) {
    static CELL: std::sync::OnceLock<(ToyScene, Vec<u8>)> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let mut scene = runner_support::toy_scene();
        scene.output.checkpoint_every_steps = Some(120);
        scene.stop.max_steps = Some(3000);
        let dir = runner_support::temp_dir("fuzz-toy-template");
        let mut s = scene.clone();
        s.material.fail_at_step = Some(130);
        let _ = run_scene(&s, runner_support::ToySim::new, &dir, &quiet());
        let (_, path) = list_checkpoints(&dir).remove(0);
        // The template's scene differs only by fail_at_step: rewrite its scene hash.
        let mut bytes = std::fs::read(path).unwrap();
        let hash = fnv1a64(toml::to_string(&scene).unwrap().as_bytes());
        bytes[12..20].copy_from_slice(&hash.to_le_bytes());
        let n = bytes.len() - 8;
        let sum = fnv1a64(&bytes[..n]);
        bytes[n..].copy_from_slice(&sum.to_le_bytes());
        (scene, bytes)
    })
}

fn quiet() -> RunOptions {
    RunOptions {
        threads: 1,
        quiet: true,
        scene_name: "toy".into(),
        ..Default::default()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases((cases() / 5).clamp(20, 2000)))]

    /// The runner's own section too: a damaged toy checkpoint resumes or is refused.
    #[test]
    fn a_damaged_runner_checkpoint_resumes_or_is_refused(
        at in any::<usize>(), mask in 1u8..=255, resize in -16i64..16,
    ) {
        let (scene, template) = toy_checkpoint();
        let dir = runner_support::temp_dir("fuzz-toy-resume");
        let file = damaged(template, at, mask, resize);
        std::fs::create_dir_all(dir.join("checkpoints")).unwrap();
        std::fs::write(dir.join("checkpoints/step_000000000120.ckpt"), file).unwrap();
        let _ = resume_scene(scene, runner_support::ToySim::new, &dir, &quiet());
    }
}

#[test]
fn the_toy_template_resumes_undamaged() {
    let (scene, template) = toy_checkpoint();
    let dir = runner_support::temp_dir("fuzz-toy-undamaged");
    std::fs::create_dir_all(dir.join("checkpoints")).unwrap();
    std::fs::write(dir.join("checkpoints/step_000000000120.ckpt"), template).unwrap();
    resume_scene(scene, runner_support::ToySim::new, &dir, &quiet()).unwrap();
}

#[test]
fn the_damage_helper_keeps_a_valid_envelope() {
    let mut w = CheckpointWriter::new();
    w.value(1.0f64);
    let f = damaged(&w.finish(7, 0), 0, 0xFF, 3);
    let mut r = CheckpointReader::open(&f, 7).unwrap();
    assert_ne!(r.value::<f64>().unwrap(), 1.0);
    let _ = SetupOptions::default();
}

/// Numeric fields that size or pace a run, with values spread over their whole range and
/// far beyond (log-uniform from 1e-300 to 1e300, and a few integers near the u32 limit).
fn sizing_set() -> impl Strategy<Value = String> {
    let key = prop::sample::select(vec![
        "geometry.aspect_ratio",
        "geometry.r_i_m",
        "numerics.dx_m",
        "numerics.h_over_dx",
        "numerics.time_step_factor",
        "numerics.dt_factor",
        "material.bulk_modulus_pa",
        "material.density_kg_per_m3",
        "material.diameter_m",
        "wall.midi_number",
        "stop.max_time_s",
        "stop.hold_time_s",
        "layers.horizontal",
        "output.frames",
    ]);
    let value = prop_oneof![
        (-300i32..300).prop_map(|e| format!("1e{e}")),
        (-12i32..3, 1u32..10).prop_map(|(e, m)| format!("{m}e{e}")),
        prop::sample::select(vec!["0", "1", "4294967295", "-1"]).prop_map(str::to_string),
    ];
    (key, value).prop_map(|(k, v)| format!("{k}={v}"))
}

/// The budget of a scene this property runs: what `talus check` estimates for it.
const RUN_BUDGET_BYTES: u64 = 256 << 20;
const RUN_BUDGET_PARTICLES: usize = 20_000;

/// `check` on `text` with `sets`: the validated scene and its estimate, or the error, and
/// how long it took.
fn checked<S: SceneSpec>(text: &str, sets: &[String]) -> (Result<S, String>, std::time::Duration) {
    let start = std::time::Instant::now();
    let r = SceneSource::from_text(Path::new("real.toml"), text.to_string(), sets)
        .and_then(|s| s.scene::<S>())
        .map_err(|e| e.to_string());
    let r = r.inspect(|s| {
        s.estimate();
    });
    (r, start.elapsed())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases((cases() / 5).max(30)))]

    /// Every generated scene is refused by `check` within a second, or starts and runs a few
    /// steps (a physics failure is an answer too; a panic is not) when `check`'s estimate
    /// is within the budget: what `check` accepts, `run` can start.
    #[test]
    fn every_scene_is_refused_fast_or_runs_a_few_steps(
        dem in any::<bool>(),
        sets in prop::collection::vec(sizing_set(), 1..4),
    ) {
        if dem {
            let (r, took) = checked::<DemScene>(DEM_TOML, &sets);
            prop_assert!(took.as_secs_f64() < 1.0, "check took {:?} for {:?}", took, sets);
            let Ok(scene) = r else { return Ok(()) };
            let e = scene.estimate();
            prop_assert!(e.estimated_steps <= talus_sims::scene::common::MAX_STEPS);
            // The pour takes seconds: start from a small packing of the scene's grains.
            let d = scene.material.diameter_m;
            let pos: Vec<[f64; 3]> = (0..8)
                .map(|k| [(k % 2) as f64 * 1.1 * d, ((k / 2) % 2) as f64 * 1.1 * d, (k / 4) as f64 * 1.1 * d + 0.6 * d])
                .collect();
            if let Ok(mut sim) = DemSimulation::from_packing(&scene, packing(d, pos)) {
                for _ in 0..3 {
                    if talus_sims::sim::Simulation::step(&mut sim).is_err() { break; }
                }
            }
        } else {
            let (r, took) = checked::<SphScene>(SPH_TOML, &sets);
            prop_assert!(took.as_secs_f64() < 1.0, "check took {:?} for {:?}", took, sets);
            let Ok(scene) = r else { return Ok(()) };
            let e = scene.estimate();
            prop_assert!(e.estimated_steps <= talus_sims::scene::common::MAX_STEPS);
            prop_assert!(e.particles <= talus_sims::scene::common::MAX_PARTICLES);
            if e.peak_memory_bytes > RUN_BUDGET_BYTES || e.particles > RUN_BUDGET_PARTICLES {
                return Ok(());
            }
            let mut sim = SphSimulation::for_resume(&scene)
                .map_err(|e| TestCaseError::fail(format!("{e} for {sets:?}")))?;
            for _ in 0..3 {
                if talus_sims::sim::Simulation::step(&mut sim).is_err() { break; }
            }
        }
    }
}
