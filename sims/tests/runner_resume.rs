//! Checkpoint and resume: a run interrupted at any step and resumed writes the
//! same bytes as the uninterrupted run; a corrupt newest checkpoint is skipped for the older
//! one; a failed checkpoint write loses no checkpoint; the time-step floor is a physics
//! failure. The toy solver makes these fast; SPH and DEM repeat the bitwise checks with 1,
//! 2 and 4 threads and across a resume.

use crate::runner_support;

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use runner_support::run_dir::assert_same_files;
use runner_support::{temp_dir, toy_scene, InterruptAt, ToyScene, ToySim};
use talus_sims::dem::{DemScene, DemSimulation};
use talus_sims::output::checkpoint::list_checkpoints;
use talus_sims::output::pieces::parse_pieces_csv;
use talus_sims::runner::{resume_scene, run_scene, RunError, RunOptions};
use talus_sims::scene::{SceneSource, SceneSpec};
use talus_sims::sim::{Checkpoint, SetupError, SetupOptions, Simulation};
use talus_sims::sph::{SphScene, SphSimulation};

fn opts(threads: usize, flag: Option<Arc<AtomicBool>>) -> RunOptions {
    RunOptions {
        threads,
        quiet: true,
        scene_name: "toy".into(),
        interrupt: flag,
        build: "test".into(),
        force: false,
    }
}

fn status(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("status.json")).unwrap()).unwrap()
}

fn steps_of(dir: &Path) -> Vec<u64> {
    list_checkpoints(dir).into_iter().map(|(s, _)| s).collect()
}

/// `build`, wrapped so that the run is interrupted (as by SIGINT) when the solver reaches
/// step `at`, and the options that carry the interrupt flag.
fn interrupting<S, M>(
    build: impl Fn(&S) -> Result<M, SetupError> + Send + Sync,
    threads: usize,
    at: u64,
) -> (
    impl Fn(&S) -> Result<InterruptAt<M>, SetupError> + Send + Sync,
    RunOptions,
) {
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    let wrapped = move |s: &S| {
        build(s).map(|inner| InterruptAt {
            inner,
            at,
            flag: f.clone(),
        })
    };
    (wrapped, opts(threads, Some(flag)))
}

/// Run `scene` with `build` in `dir`, interrupted at step `at`; returns the interrupt's error.
fn interrupted<S, M>(
    scene: &S,
    build: impl Fn(&S) -> Result<M, SetupError> + Send + Sync,
    dir: &Path,
    threads: usize,
    at: u64,
) -> RunError
where
    S: SceneSpec,
    M: Simulation + Checkpoint,
{
    let (wrapped, o) = interrupting(build, threads, at);
    run_scene(scene, wrapped, dir, &o).unwrap_err()
}

fn toy_with_checkpoints(every: u64) -> ToyScene {
    let mut s = toy_scene();
    s.output.checkpoint_every_steps = Some(every);
    s
}

#[test]
fn an_interrupted_toy_run_resumes_to_the_same_bytes() {
    let scene = toy_with_checkpoints(100);
    let a = temp_dir("resume-toy-a");
    run_scene(&scene, ToySim::new, &a, &opts(2, None)).unwrap();
    // Writing checkpoints does not change the result: a run without any gives the same.
    let mut plain = scene.clone();
    plain.output.checkpoint_every_steps = None;
    plain.output.checkpoint_interval_s = 0.0;
    let c = temp_dir("resume-toy-c");
    run_scene(&plain, ToySim::new, &c, &opts(1, None)).unwrap();
    let strip_scene = |d: &Path| {
        let _ = std::fs::remove_file(d.join("scene.toml"));
    };

    let b = temp_dir("resume-toy-b");
    let e = interrupted(&scene, ToySim::new, &b, 2, 250);
    assert!(matches!(e, RunError::Interrupted { step: 250, .. }), "{e}");
    assert!(
        e.to_string()
            .contains(&format!("resume with: talus run --resume {}", b.display())),
        "{e}"
    );
    let st = status(&b);
    assert_eq!(st["status"], "interrupted", "{st}");
    assert_eq!(st["step"], 250);
    assert_eq!(steps_of(&b), [250, 200], "the newest two are kept");
    assert!(!b.join("summary.json").exists());

    let summary = resume_scene(&scene, ToySim::new, &b, &opts(1, None)).unwrap();
    assert_eq!(status(&b)["status"], "complete");
    assert_eq!(summary.threads, 1);
    assert_same_files(&a, &b);
    strip_scene(&a);
    strip_scene(&c);
    assert_same_files(&a, &c);
}

/// pieces.csv: one row a process, contiguous in steps, adding up to the summary's
/// `wall_seconds`; a run that was never resumed has one.
#[test]
fn the_pieces_ledger_adds_up_to_the_wall_seconds_of_a_resumed_run() {
    let scene = toy_with_checkpoints(100);
    let read = |d: &Path| {
        parse_pieces_csv(&std::fs::read_to_string(d.join("pieces.csv")).unwrap()).unwrap()
    };
    let a = temp_dir("pieces-a");
    let whole = run_scene(&scene, ToySim::new, &a, &opts(1, None)).unwrap();
    let p = read(&a);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!((p[0].from_step, p[0].to_step), (0, whole.steps));
    assert_eq!(p[0].threads, 1);
    assert!((p[0].wall_seconds - whole.wall_seconds).abs() < 1e-3);

    let b = temp_dir("pieces-b");
    interrupted(&scene, ToySim::new, &b, 2, 250);
    let p = read(&b);
    assert_eq!(
        (p.len(), p[0].from_step, p[0].to_step),
        (1, 0, 250),
        "{p:?}"
    );
    // A second piece interrupted too, then a third that finishes.
    interrupted_resume(&scene, &b, 420);
    let done = resume_scene(&scene, ToySim::new, &b, &opts(1, None)).unwrap();
    let p = read(&b);
    let spans: Vec<(u64, u64, usize)> = p
        .iter()
        .map(|q| (q.from_step, q.to_step, q.threads))
        .collect();
    assert_eq!(spans, [(0, 250, 2), (250, 420, 1), (420, done.steps, 1)]);
    let sum: f64 = p.iter().map(|q| q.wall_seconds).sum();
    assert!(
        (sum - done.wall_seconds).abs() < 5e-3,
        "{sum} vs {}",
        done.wall_seconds
    );
    assert!(p.iter().all(|q| !q.cpu.is_empty() && q.started_unix_s > 0));

    // A ledger lost from the directory: the resume records the earlier pieces as one gap.
    let c = temp_dir("pieces-c");
    interrupted(&scene, ToySim::new, &c, 1, 300);
    std::fs::remove_file(c.join("pieces.csv")).unwrap();
    resume_scene(&scene, ToySim::new, &c, &opts(1, None)).unwrap();
    let p = read(&c);
    assert_eq!(p.len(), 2, "{p:?}");
    assert_eq!(
        (p[0].from_step, p[0].to_step, p[0].cpu.as_str()),
        (0, 300, "unrecorded")
    );
    assert_eq!(p[1].from_step, 300);
}

/// Resume the run in `dir` and interrupt it again at step `at`.
fn interrupted_resume(scene: &ToyScene, dir: &Path, at: u64) {
    let (build, o) = interrupting(ToySim::new, 1, at);
    let e = resume_scene(scene, build, dir, &o).unwrap_err();
    assert!(
        matches!(e, RunError::Interrupted { step, .. } if step == at),
        "{e}"
    );
}

/// A run interrupted while its rest conditions are being held (the last step before its stop)
/// resumes with that hold, which the checkpoint carries: it stops at the same step as an
/// uninterrupted run, not a whole hold time later.
#[test]
fn a_run_interrupted_during_its_rest_hold_stops_at_the_same_step() {
    let scene = toy_scene();
    let a = temp_dir("resume-hold-a");
    let done = run_scene(&scene, ToySim::new, &a, &opts(1, None)).unwrap();
    let b = temp_dir("resume-hold-b");
    let e = interrupted(&scene, ToySim::new, &b, 1, done.steps - 1);
    assert!(matches!(e, RunError::Interrupted { .. }), "{e}");
    let resumed = resume_scene(&scene, ToySim::new, &b, &opts(1, None)).unwrap();
    assert_eq!(resumed.steps, done.steps);
    assert_same_files(&a, &b);
}

#[test]
fn the_wall_clock_interval_writes_checkpoints_that_change_nothing() {
    let mut scene = toy_scene();
    scene.output.checkpoint_interval_s = 1e-4;
    let a = temp_dir("interval-a");
    let summary = run_scene(&scene, ToySim::new, &a, &opts(1, None)).unwrap();
    let steps = steps_of(&a);
    assert_eq!(steps.len(), 2, "{steps:?}");
    assert_eq!(steps[0], summary.steps, "the stop's own checkpoint");
    assert!(steps[1] > 0 && steps[1] < summary.steps, "{steps:?}");
    let mut plain = scene.clone();
    plain.output.checkpoint_interval_s = 0.0;
    let b = temp_dir("interval-b");
    run_scene(&plain, ToySim::new, &b, &opts(1, None)).unwrap();
    for d in [&a, &b] {
        std::fs::remove_file(d.join("scene.toml")).unwrap();
    }
    assert_same_files(&a, &b);
}

#[test]
fn a_corrupt_newest_checkpoint_is_skipped_for_the_older_one() {
    let scene = toy_with_checkpoints(50);
    let a = temp_dir("corrupt-a");
    run_scene(&scene, ToySim::new, &a, &opts(1, None)).unwrap();
    let b = temp_dir("corrupt-b");
    interrupted(&scene, ToySim::new, &b, 1, 230);
    assert_eq!(steps_of(&b), [230, 200]);
    let newest = &list_checkpoints(&b)[0].1;
    let mut bytes = std::fs::read(newest).unwrap();
    let k = bytes.len() / 2;
    bytes[k] ^= 0x01;
    std::fs::write(newest, &bytes).unwrap();

    resume_scene(&scene, ToySim::new, &b, &opts(2, None)).unwrap();
    assert_same_files(&a, &b);
    assert!(newest.with_extension("ckpt.corrupt").exists());

    // With every checkpoint corrupt there is nothing to resume from: said, naming them.
    let d = temp_dir("corrupt-d");
    interrupted(&scene, ToySim::new, &d, 1, 120);
    for (_, p) in list_checkpoints(&d) {
        std::fs::write(&p, b"TALUSCKP garbage").unwrap();
    }
    let e = resume_scene(&scene, ToySim::new, &d, &opts(1, None)).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, RunError::Resume { .. }), "{msg}");
    assert!(
        msg.contains("no valid checkpoint")
            && msg.contains("step_000000000100.ckpt")
            && msg.contains("step_000000000120.ckpt"),
        "{msg}"
    );
}

/// A complete run is refused; a run without checkpoints starts again from its scene (the
/// toy that fails at step 30 fails there again, instead of being refused); a checkpoint of
/// another scene is not used, and not renamed as corrupt.
#[test]
fn resume_refuses_a_complete_run_restarts_one_without_checkpoints_and_refuses_another_scene() {
    let scene = toy_with_checkpoints(50);
    let a = temp_dir("refuse-complete");
    run_scene(&scene, ToySim::new, &a, &opts(1, None)).unwrap();
    let e = resume_scene(&scene, ToySim::new, &a, &opts(1, None)).unwrap_err();
    assert!(e.to_string().contains("the run is complete"), "{e}");

    let mut never = toy_scene();
    never.output.checkpoint_interval_s = 0.0;
    never.material.fail_at_step = Some(30);
    let b = temp_dir("refuse-none");
    run_scene(&never, ToySim::new, &b, &opts(1, None)).unwrap_err();
    let e = resume_scene(&never, ToySim::new, &b, &opts(1, None)).unwrap_err();
    assert!(matches!(&e, RunError::Physics(p) if p.step == 30), "{e}");
    assert_eq!(status(&b)["status"], "failed");

    // A checkpoint of another scene (here: another drop height) is not used.
    let c = temp_dir("refuse-scene");
    interrupted(&scene, ToySim::new, &c, 1, 60);
    let mut other = scene.clone();
    other.material.drop_m = 0.003;
    let kept = steps_of(&c);
    let e = resume_scene(&other, ToySim::new, &c, &opts(1, None)).unwrap_err();
    assert!(
        e.to_string().contains("scene changed since the checkpoint"),
        "{e}"
    );
    assert_eq!(steps_of(&c), kept);
    resume_scene(&scene, ToySim::new, &c, &opts(1, None)).unwrap();
}

/// The first checkpoint cannot be written (here `checkpoints` is a file): the error says
/// that none was written and that a resume starts again, not that checkpoints are kept.
#[test]
fn a_failed_first_checkpoint_write_does_not_claim_to_keep_any() {
    let scene = toy_with_checkpoints(50);
    let b = temp_dir("first-ckpt-write");
    let block = b.join("checkpoints");
    let e = run_scene(
        &scene,
        |s: &ToyScene| {
            std::fs::write(&block, "not a directory").unwrap();
            ToySim::new(s)
        },
        &b,
        &opts(1, None),
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, RunError::FirstCheckpointWrite { .. }), "{msg}");
    assert!(
        msg.contains("no checkpoint had been written yet") && !msg.contains("are kept"),
        "{msg}"
    );
    std::fs::remove_file(&block).unwrap();
    resume_scene(&scene, ToySim::new, &b, &opts(1, None)).unwrap();
    assert_eq!(status(&b)["status"], "complete");
}

#[test]
fn a_failed_checkpoint_write_is_named_and_loses_no_checkpoint() {
    let scene = toy_with_checkpoints(50);
    let b = temp_dir("ckpt-write");
    interrupted(&scene, ToySim::new, &b, 1, 120);
    assert_eq!(steps_of(&b), [120, 100]);
    let before: Vec<Vec<u8>> = list_checkpoints(&b)
        .iter()
        .map(|(_, p)| std::fs::read(p).unwrap())
        .collect();
    // The next checkpoint's path is taken by a non-empty directory: the rename fails (as a
    // full disk or a read-only directory would fail the write; root ignores permissions,
    // so this is the portable way to make the write fail).
    let blocker = b.join("checkpoints/step_000000000150.ckpt");
    std::fs::create_dir_all(blocker.join("x")).unwrap();
    let e = resume_scene(&scene, ToySim::new, &b, &opts(1, None)).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, RunError::CheckpointWrite { .. }), "{msg}");
    assert!(
        msg.contains("step_000000000150.ckpt") && msg.contains("checkpoints are kept"),
        "{msg}"
    );
    assert_eq!(status(&b)["status"], "failed");
    let after: Vec<Vec<u8>> = list_checkpoints(&b)
        .iter()
        .filter(|(_, p)| p.is_file())
        .map(|(_, p)| std::fs::read(p).unwrap())
        .collect();
    assert_eq!(before, after, "the earlier checkpoints are untouched");
    // Once the path is free again the run resumes and completes.
    std::fs::remove_dir_all(&blocker).unwrap();
    resume_scene(&scene, ToySim::new, &b, &opts(1, None)).unwrap();
    assert_eq!(status(&b)["status"], "complete");
}

#[test]
fn a_collapsing_time_step_is_a_physics_failure_that_keeps_checkpoints_and_frames() {
    let mut scene = toy_with_checkpoints(50);
    scene.material.dt_collapse_at_step = Some(100);
    let d = temp_dir("dt-floor");
    let e = run_scene(&scene, ToySim::new, &d, &opts(1, None)).unwrap_err();
    // dt = DT / 2^k from step 101: below 1e-3 DT first at k = 10 (2^-10 = 9.8e-4).
    let RunError::Physics(p) = &e else {
        panic!("{e}")
    };
    assert_eq!((p.step, p.quantity), (110, "dt"), "{e}");
    let st = status(&d);
    assert_eq!(st["status"], "failed");
    assert_eq!(st["quantity"], "dt");
    assert_eq!(st["step"], 110);
    assert!(st["reason"].as_str().unwrap().contains("floor"), "{st}");
    assert_eq!(steps_of(&d), [100, 50]);
    assert!(d.join("frames/frame_00000.vtu").exists());
}

// --- the real solvers -------------------------------------------------------------------

/// A small SPH release collapse that comes to rest in ~1300 steps (390 particles, in a soil
/// 50x softer than the paper's with half the step, as the quasi-static quick presets have it).
fn sph_scene() -> SphScene {
    let sets: Vec<String> = [
        "geometry.aspect_ratio=1",
        "stop.kinetic_energy_fraction=0.01",
        "output.checkpoint_every_steps=200",
        "output.frames=4",
        "output.history_rows=30",
        "material.bulk_modulus_pa=1e5",
        "numerics.time_step_factor=0.5",
    ]
    .map(String::from)
    .to_vec();
    let text = include_str!("../../scenes/quick-sph-release-a2.toml").to_string();
    SceneSource::from_text(Path::new("quick-sph-release-a2.toml"), text, &sets)
        .unwrap()
        .scene()
        .unwrap()
}

#[test]
fn sph_is_bitwise_identical_for_1_2_4_threads_and_across_a_resume() {
    let scene = sph_scene();
    let build = |s: &SphScene| SphSimulation::new(s, &SetupOptions::default());
    let dirs: Vec<_> = [1, 2, 4]
        .map(|t| {
            let d = temp_dir(&format!("sph-threads-{t}"));
            run_scene(&scene, build, &d, &opts(t, None)).unwrap();
            d
        })
        .to_vec();
    assert_same_files(&dirs[0], &dirs[1]);
    assert_same_files(&dirs[0], &dirs[2]);

    let r = temp_dir("sph-resume");
    let e = interrupted(&scene, build, &r, 2, 530);
    assert!(matches!(e, RunError::Interrupted { step: 530, .. }), "{e}");
    // Resumed with another thread count, from a solver that skipped settling.
    resume_scene(&scene, SphSimulation::for_resume, &r, &opts(1, None)).unwrap();
    assert_same_files(&dirs[0], &r);
}

/// The SPH column with its moving wall (dynamic wall particles whose density and stress
/// are stored and restored) after a settling phase (which a resumed solver skips), cut at
/// a fixed step count.
#[test]
fn sph_with_a_moving_wall_after_settling_is_bitwise_identical_across_threads_and_a_resume() {
    let sets: Vec<String> = [
        "geometry.aspect_ratio=1",
        "numerics.settle_time_s=0.02",
        "numerics.settle_damping_per_s=50",
        "stop.max_steps=450",
        "output.checkpoint_every_steps=150",
        "output.frames=3",
        "output.history_rows=20",
    ]
    .map(String::from)
    .to_vec();
    let text = include_str!("../../scenes/quick-sph-a2.toml").to_string();
    let scene: SphScene = SceneSource::from_text(Path::new("quick-sph-a2.toml"), text, &sets)
        .unwrap()
        .scene()
        .unwrap();
    let build = |s: &SphScene| SphSimulation::new(s, &SetupOptions::default());
    let limit = |e: RunError| assert!(matches!(e, RunError::Incomplete { step: 450, .. }), "{e}");
    let a = temp_dir("sph-wall-1");
    limit(run_scene(&scene, build, &a, &opts(1, None)).unwrap_err());
    let b = temp_dir("sph-wall-2");
    limit(run_scene(&scene, build, &b, &opts(2, None)).unwrap_err());
    assert_same_files(&a, &b);
    let sim = build(&scene).unwrap();
    assert!(sim.wall_particles().0 > 0, "the wall takes part");

    let r = temp_dir("sph-wall-resume");
    let e = interrupted(&scene, build, &r, 2, 333);
    assert!(matches!(e, RunError::Interrupted { step: 333, .. }), "{e}");
    limit(resume_scene(&scene, SphSimulation::for_resume, &r, &opts(1, None)).unwrap_err());
    assert_same_files(&a, &r);
}

/// A DEM column of 4 × 4 × 3 layers of touching grains under gravity tilted by 22° (the
/// stack shears and loads its contacts sideways) with small seeded random velocities, run
/// for a fixed number of steps: contacts persist and carry tangential springs (grain and
/// floor), others open and close, the pair list is rebuilt, grains rotate.
fn dem_setup() -> (
    DemScene,
    impl Fn(&DemScene) -> Result<DemSimulation, SetupError> + Sync,
) {
    let sets: Vec<String> = [
        "stop.max_steps=2500",
        "output.checkpoint_every_steps=400",
        "output.frames=3",
        "output.history_rows=20",
        "numerics.skin_fraction=0.01",
    ]
    .map(String::from)
    .to_vec();
    let text = include_str!("../../scenes/quick-dem-a0.55.toml").to_string();
    let scene: DemScene = SceneSource::from_text(Path::new("quick-dem-a0.55.toml"), text, &sets)
        .unwrap()
        .scene()
        .unwrap();
    let d = scene.material.diameter_m;
    let build = move |s: &DemScene| {
        let mut pos = Vec::new();
        for k in 0..3 {
            for j in 0..4 {
                for i in 0..4 {
                    let c = |n: i32| (n as f64 - 1.5) * d;
                    pos.push([c(i), c(j), (k as f64 + 0.5) * d]);
                }
            }
        }
        let n = pos.len();
        let packing = talus_sims::dem::packing::Packing {
            pos,
            radius: vec![0.5 * d; n],
            from_cache: false,
            settle_time_s: 0.0,
        };
        let mut sim = DemSimulation::from_packing(s, packing)?;
        sim.set_gravity([4.0, 0.0, -9.81]);
        // A fixed pseudo-random field (LCG), up to 1 cm/s.
        let mut x: u64 = 12345;
        for v in sim.velocities_mut() {
            for c in v.iter_mut() {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                *c = ((x >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.02;
            }
        }
        Ok(sim)
    };
    (scene, build)
}

#[test]
fn dem_is_bitwise_identical_for_1_2_4_threads_and_across_a_resume() {
    let (scene, build) = dem_setup();
    let dirs: Vec<_> = [1, 2, 4]
        .map(|t| {
            let d = temp_dir(&format!("dem-threads-{t}"));
            let e = run_scene(&scene, &build, &d, &opts(t, None)).unwrap_err();
            assert!(matches!(e, RunError::Incomplete { step: 2500, .. }), "{e}");
            d
        })
        .to_vec();
    let sim = build(&scene).unwrap();
    assert!(sim.view().velocity.iter().any(|v| v[0] != 0.0));
    assert_same_files(&dirs[0], &dirs[1]);
    assert_same_files(&dirs[0], &dirs[2]);

    let r = temp_dir("dem-resume");
    let e = interrupted(&scene, &build, &r, 2, 1111);
    assert!(matches!(e, RunError::Interrupted { step: 1111, .. }), "{e}");
    let e = resume_scene(&scene, &build, &r, &opts(1, None)).unwrap_err();
    assert!(matches!(e, RunError::Incomplete { step: 2500, .. }), "{e}");
    assert_same_files(&dirs[0], &r);
}
