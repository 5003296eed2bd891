//! `run_scene` end to end on the toy scene: files, numbers against the known lattice cone,
//! determinism across thread counts, failures recorded in status.json.

use crate::runner_support;

use std::path::Path;

use runner_support::{lattice, temp_dir, toy_scene, ToyScene, ToySim};
use talus_sims::runner::{run_scene, RunError, RunOptions, StopReason};
use talus_sims::sim::SetupError;

fn opts(threads: usize) -> RunOptions {
    RunOptions {
        threads,
        quiet: true,
        scene_name: "toy".into(),
        ..Default::default()
    }
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn json(dir: &Path, name: &str) -> serde_json::Value {
    serde_json::from_str(&read(dir, name)).unwrap()
}

/// Every `timestep="…"` of a .pvd.
fn timesteps(pvd: &str) -> Vec<f64> {
    pvd.split("timestep=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap().parse().unwrap())
        .collect()
}

#[test]
fn a_complete_run_writes_every_file_with_the_cone_it_settles_into() {
    let dir = temp_dir("run-complete");
    let scene = toy_scene();
    let summary = run_scene(&scene, ToySim::new, &dir, &opts(2)).unwrap();

    let status = json(&dir, "status.json");
    assert_eq!(status["status"], "complete");
    let s = json(&dir, "summary.json");
    for key in [
        "method",
        "scene",
        "status",
        "aspect_ratio",
        "r_i_m",
        "h_i_m",
        "particles",
        "steps",
        "dt_seconds",
        "simulated_seconds",
        "wall_seconds",
        "wall_speed_m_per_s",
        "midi_number",
        "wall_motion",
        "final_height_ratio",
        "runout_ratio",
        "repose_angle_deg",
        "dissipated_energy_ratio",
        "d_over_cbrt_v",
        "nondeformed_radius_ratio",
        "seed",
        "threads",
        "talus_version",
        "repose_surface",
    ] {
        assert!(!s[key].is_null(), "summary.json lacks {key}: {s}");
    }
    assert_eq!(
        (
            s["method"].as_str(),
            s["scene"].as_str(),
            s["status"].as_str()
        ),
        (Some("sph"), Some("toy"), Some("complete"))
    );
    assert_eq!(
        (s["seed"].as_u64(), s["threads"].as_u64()),
        (Some(7), Some(2))
    );
    assert_eq!(s["particles"].as_u64(), Some(lattice(&scene).len() as u64));
    assert_eq!(s["dt_seconds"].as_f64(), Some(runner_support::DT));

    // The deposit is the lattice truncated cone: flat top at h_i = 0.02 m = 0.4 r_i (8 cells),
    // flank of 30°, toe at the outermost cell's edge, inside r_i.
    let dx = 0.0025;
    let r_i = 0.05;
    assert!(
        (summary.final_height_ratio - 0.4).abs() < 1e-9,
        "{}",
        summary.final_height_ratio
    );
    // The lattice's outermost edge; the toe rule may leave out its last, sparsely covered bin.
    let edge = lattice(&scene)
        .iter()
        .map(|p| p[0].hypot(p[1]) + 0.5 * dx)
        .fold(0.0, f64::max);
    assert!(
        summary.r_f_m <= edge + 1e-12 && summary.r_f_m >= edge - dx,
        "{} vs {edge}",
        summary.r_f_m
    );
    assert!((summary.runout_ratio - (summary.r_f_m - r_i) / r_i).abs() < 1e-15);
    assert!(
        (summary.repose_angle_deg - 30.0).abs() < 2.0,
        "{}",
        summary.repose_angle_deg
    );
    // r_n: strain is 0 inside r_i/2 and 1 outside, so r_n/r_i = 0.5 to one cell.
    for (_, v) in s["nondeformed_radius_ratio"].as_object().unwrap() {
        assert!((v.as_f64().unwrap() - 0.5).abs() <= dx / r_i, "{v}");
    }
    // ΔE/E_Pi: every cell fell by drop_m onto its place, so ΔE = N m g drop and
    // E_Pi = m g Σ (z_home + drop), from the lattice alone.
    let home = lattice(&scene);
    let drop = scene.material.drop_m;
    let expected = home.len() as f64 * drop / home.iter().map(|p| p[2] + drop).sum::<f64>();
    assert!(
        (summary.dissipated_energy_ratio - expected).abs() < 1e-12,
        "{} vs {expected}",
        summary.dissipated_energy_ratio
    );
    // The stop: at rest after the minimum time, and after the wall left (one spacing at u_r).
    assert!(
        summary.simulated_seconds >= (2.0 * 0.02 / 9.81f64).sqrt()
            && summary.simulated_seconds >= dx / 0.05
    );

    // Frames: timesteps in seconds, first at t = 0, last at the stop, increasing; one .vtu
    // (and one walls .vtu) per entry.
    let t_n = timesteps(&read(&dir, "frames.pvd"));
    assert!(t_n.len() >= 3, "{t_n:?}");
    assert_eq!(
        (t_n[0], *t_n.last().unwrap()),
        (0.0, summary.simulated_seconds)
    );
    assert_eq!(timesteps(&read(&dir, "walls.pvd")), t_n);
    assert!(t_n.windows(2).all(|w| w[0] < w[1]), "{t_n:?}");
    for k in 0..t_n.len() {
        let f = read(&dir, &format!("frames/frame_{k:05}.vtu"));
        for name in [
            "velocity",
            "layer_h",
            "layer_v",
            "plastic_strain",
            "density",
        ] {
            assert!(
                f.contains(&format!("Name=\"{name}\"")),
                "frame {k} lacks {name}"
            );
        }
    }

    // history.csv: the documented header, rows in time order, the last one at the stop.
    let h = read(&dir, "history.csv");
    let mut lines = h.lines();
    assert_eq!(
        lines.next(),
        Some("step,t_s,wall_radius_m,kinetic_j,potential_j,h_center_m,h_wall_m,front_m,density_min_kg_per_m3,density_mean_kg_per_m3,density_max_kg_per_m3")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() >= 10, "{}", rows.len());
    assert!(rows.windows(2).all(|w| w[0][1] < w[1][1]));
    assert_eq!(rows.last().unwrap()[0], summary.steps as f64);
    // At t = 0 the column is lifted by drop_m: h_center = h_i + drop.
    assert!((rows[0][5] - (0.02 + drop)).abs() < 1e-12, "{}", rows[0][5]);
    // The toy falls straight down, so the front stays the lattice's outermost edge, and its
    // density is 1540 kg/m³ everywhere.
    for r in &rows {
        assert!((r[7] - edge).abs() < 1e-15, "front {} vs {edge}", r[7]);
        assert_eq!(&r[8..], &[1540.0; 3]);
    }

    // profile.csv reaches past the toe and starts at the flat top.
    let p = read(&dir, "profile.csv");
    assert!(p.starts_with("r_m,h_m,r_over_r_i,h_over_r_i\n"));
    let last: Vec<f64> = p
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(last[1], 0.0);
    // The toy's particles have no radius (SPH-like): α_r went through the volume surface,
    // which surface.csv holds with the same columns.
    assert_eq!(s["repose_surface"], "volume");
    assert!(read(&dir, "surface.csv").starts_with("r_m,h_m,r_over_r_i,h_over_r_i\n"));

    // scene.toml is the scene as run: it loads back to the same scene.
    let back: ToyScene = toml::from_str(&read(&dir, "scene.toml")).unwrap();
    assert_eq!(back, scene);
}

#[test]
fn one_and_two_threads_give_the_same_bits() {
    let (d1, d2) = (temp_dir("run-t1"), temp_dir("run-t2"));
    let scene = toy_scene();
    let s1 = run_scene(&scene, ToySim::new, &d1, &opts(1)).unwrap();
    let s2 = run_scene(&scene, ToySim::new, &d2, &opts(2)).unwrap();
    assert_eq!(s1.threads, 1);
    assert_eq!(s2.threads, 2);
    let strip = |mut s: talus_sims::output::Summary| {
        s.wall_seconds = 0.0;
        s.threads = 0;
        s
    };
    assert_eq!(strip(s1), strip(s2));
    for f in [
        "history.csv",
        "profile.csv",
        "surface.csv",
        "frames.pvd",
        "frames/frame_00000.vtu",
        "frames/frame_00002.vtu",
    ] {
        assert_eq!(read(&d1, f), read(&d2, f), "{f}");
    }
}

#[test]
fn a_physics_failure_is_recorded_and_keeps_the_last_frame() {
    let dir = temp_dir("run-physics");
    let mut scene = toy_scene();
    scene.material.fail_at_step = Some(300);
    let e = run_scene(&scene, ToySim::new, &dir, &opts(1)).unwrap_err();
    assert!(
        matches!(e, RunError::Physics(ref p) if p.step == 300),
        "{e}"
    );
    let st = json(&dir, "status.json");
    assert_eq!(st["status"], "failed");
    assert_eq!(
        (
            st["step"].as_u64(),
            st["particle"].as_u64(),
            st["quantity"].as_str()
        ),
        (Some(300), Some(0), Some("velocity"))
    );
    assert!(
        st["reason"]
            .as_str()
            .unwrap()
            .contains("step 300: particle 0: velocity"),
        "{st}"
    );
    assert!(dir.join("frames/frame_00000.vtu").exists());
    assert!(!dir.join("summary.json").exists());
    assert!(read(&dir, "history.csv").lines().count() > 1);
}

#[test]
fn limits_setup_errors_and_unwritable_directories_fail_clearly() {
    let dir = temp_dir("run-limit");
    let mut scene = toy_scene();
    scene.stop.max_steps = Some(40);
    let e = run_scene(&scene, ToySim::new, &dir, &opts(1)).unwrap_err();
    assert!(
        matches!(
            e,
            RunError::Incomplete {
                reason: StopReason::MaxSteps,
                step: 40,
                ..
            }
        ),
        "{e}"
    );
    let st = json(&dir, "status.json");
    assert_eq!(st["status"], "failed");
    assert!(
        st["reason"].as_str().unwrap().contains("stop.max_steps"),
        "{st}"
    );
    assert!(dir.join("profile.csv").exists());

    let dir = temp_dir("run-setup");
    let e = run_scene(
        &scene,
        |_: &ToyScene| Err::<ToySim, _>(SetupError("column does not fit".into())),
        &dir,
        &opts(1),
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "setup failed: column does not fit");
    assert!(json(&dir, "status.json")["reason"]
        .as_str()
        .unwrap()
        .contains("column does not fit"));

    let dir = temp_dir("run-unwritable");
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let e = run_scene(&scene, ToySim::new, &file, &opts(1)).unwrap_err();
    assert!(matches!(e, RunError::Output(_)), "{e}");
    assert!(
        e.to_string().contains("cannot write") && e.to_string().contains("a-file"),
        "{e}"
    );
}

/// A panic in the solver (a bug, a `capacity overflow`) ends with status "failed" and the
/// panic's message, not "running"; the lock goes with the run.
#[test]
fn a_panic_is_recorded_as_failed_with_its_message() {
    let dir = temp_dir("run-panic");
    let e = run_scene(
        &toy_scene(),
        |_: &ToyScene| -> Result<ToySim, SetupError> { panic!("boom at setup") },
        &dir,
        &opts(1),
    )
    .unwrap_err();
    assert!(matches!(e, RunError::Panicked(_)), "{e}");
    let st = json(&dir, "status.json");
    assert_eq!(st["status"], "failed");
    assert!(
        st["reason"].as_str().unwrap().contains("boom at setup"),
        "{st}"
    );
    assert!(!talus_sims::runner::lock::is_held(&dir));
}

/// More worker threads than the stated multiple of the cores are refused before the run
/// directory is touched.
#[test]
fn a_thread_count_far_above_the_cores_is_refused_before_any_work() {
    let dir = temp_dir("run-threads");
    let e = run_scene(&toy_scene(), ToySim::new, &dir, &opts(100_000)).unwrap_err();
    assert!(matches!(e, RunError::Threads { .. }), "{e}");
    assert!(e.to_string().contains("available cores"), "{e}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

/// A run that lasts many times its estimated t_f (here by a long hold of the rest test) keeps
/// recording to its end: history rows and frames evenly for 4× their counts, then at an
/// interval that doubles after every further count, so the record of a long settling grows
/// with the logarithm of its length.
#[test]
fn a_run_far_past_its_estimate_keeps_a_sparser_record_to_its_end() {
    use talus_sims::scene::SceneSpec;
    let dir = temp_dir("run-long");
    let mut scene = toy_scene();
    let est = scene.estimate();
    let t_est = est.estimated_steps as f64 * est.dt_seconds;
    scene.stop.hold_time_s = Some(40.0 * t_est);
    let summary = run_scene(&scene, ToySim::new, &dir, &opts(1)).unwrap();
    assert!(summary.simulated_seconds > 40.0 * t_est);

    let rows: Vec<f64> = read(&dir, "history.csv")
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    // 20 rows over t_est: evenly for 80 rows, to 79/19 t_est; then 20 rows a doubling.
    let n = scene.output.history_rows as f64;
    let even = 4.0 * n;
    let gaps: Vec<f64> = rows.windows(2).map(|w| (w[1] - w[0]) / t_est).collect();
    let base = 1.0 / (n - 1.0);
    for (k, g) in gaps.iter().enumerate().take(even as usize - 1) {
        assert!((g / base - 1.0).abs() < 0.05, "row gap {k}: {g} vs {base}");
    }
    let largest = gaps.iter().cloned().fold(0.0, f64::max);
    assert!(largest > 3.0 * base, "no sparser rows: {gaps:?}");
    // The doubling schedule: 80 rows at `base` reach 79 base; the k-th batch of 20 more is
    // 20 × 2^k base long, so t_f is reached within K = ⌈log2((t_f/base − 79)/40 + 1)⌉
    // batches, the last gap at most 2^K base and the rows at most 80 + 20 K plus the stop's
    // (an even cadence to t_f would need t_f/base ≈ 760).
    let t_f = summary.simulated_seconds / (base * t_est);
    let batches = ((t_f - (even - 1.0)) / (2.0 * n) + 1.0).log2().ceil();
    let second_last = rows[rows.len() - 2];
    assert!(
        summary.simulated_seconds - second_last <= 2f64.powf(batches) * base * t_est * 1.001,
        "the record ends {} before the stop",
        summary.simulated_seconds - second_last
    );
    assert!(
        rows.len() <= (even + n * batches + 1.0) as usize,
        "{} rows, {batches} batches",
        rows.len()
    );
    // Frames follow the same rule with their own count, and the stop's frame is the last.
    let frames = timesteps(&read(&dir, "frames.pvd"));
    assert!(
        frames.iter().rev().nth(1).unwrap() > &(20.0 * t_est),
        "{frames:?}"
    );
    assert_eq!(*frames.last().unwrap(), summary.simulated_seconds);
}
