//! Cross-validation against LAMMPS (Debian's `lammps`, 7 Jan 2022; `.ci/run` installs it): a
//! small column (tests/scenes/lammps-cross-a1.toml, ~400 grains) is exported
//! (`talus export lammps`), run in LAMMPS, imported (`talus import lammps`), and run in talus
//! from the same data file (`packing.source`). The grains' positions are compared over the
//! first contact durations and the deposits at the end. Needs `lmp` on PATH (or
//! `$TALUS_LMP`): without it the test fails, saying so, rather than passing unchecked.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use talus_sims::dem::lammps_dump::read_dump;
use talus_sims::dem::{DemScene, DemSimulation};
use talus_sims::scene::load_file;
use talus_sims::sim::{SetupOptions, Simulation};

const SCENE: &str = "tests/scenes/lammps-cross-a1.toml";

fn lmp() -> String {
    let exe = std::env::var("TALUS_LMP").unwrap_or_else(|_| "lmp".into());
    let found = Command::new(&exe)
        .arg("-h")
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        found,
        "LAMMPS (`{exe}`) is not installed: this cross-validation needs it (Debian: \
         `apt-get install -y lammps`, which .ci/run does; or set TALUS_LMP to its executable)"
    );
    exe
}

fn talus(args: &[&str], cache: &Path) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(args)
        .env("TALUS_CACHE", cache)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "talus {args:?}: {text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    text
}

fn run_lammps(exe: &str, dir: &Path, vars: &[(&str, String)]) {
    let mut c = Command::new(exe);
    c.current_dir(dir)
        .args(["-in", "in.talus", "-log", "log.lammps", "-screen", "none"]);
    for (k, v) in vars {
        c.args(["-var", k, v]);
    }
    let out = c.output().unwrap();
    assert!(
        out.status.success(),
        "LAMMPS failed in {}: {}{}",
        dir.display(),
        String::from_utf8_lossy(&out.stdout),
        std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default()
    );
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn dumps(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

/// LAMMPS and talus over the first 5 contact durations from the export in `export` (scene
/// `SCENE` with `sets`): at each t_c, the largest distance between a grain's positions in the
/// two codes and the largest displacement since t = 0 [m].
fn first_contacts(exe: &str, sets: &[String], export: &Path, work: &Path) -> Vec<(u64, f64, f64)> {
    let scene: DemScene = load_file(Path::new(SCENE), sets).unwrap();
    let dt = scene.dt_s();
    let per_tc = (scene.contact_time_s() / dt).round() as u64; // 10 (numerics.dt_factor = 0.1)
    let n_tc = 5;
    let _ = std::fs::remove_dir_all(work);
    std::fs::create_dir_all(work).unwrap();
    for f in ["in.talus", "column.data", "omega_decay.py"] {
        if export.join(f).exists() {
            std::fs::copy(export.join(f), work.join(f)).unwrap();
        }
    }
    run_lammps(
        exe,
        work,
        &[
            (
                "t_end",
                format!("{}", (n_tc * per_tc) as f64 * dt * (1.0 - 1e-9)),
            ),
            ("dump_every", per_tc.to_string()),
        ],
    );
    let mut snaps: Vec<_> = dumps(work)
        .iter()
        .flat_map(|p| read_dump(p).unwrap())
        .collect();
    snaps.sort_by_key(|s| s.step);
    assert_eq!(snaps.len() as u64, n_tc + 1, "dumps at 0, t_c, …, 5 t_c");
    let mut sim = DemSimulation::new(&scene, &SetupOptions::default()).unwrap();
    // talus sorts its grains in space; match them to the data file's atoms by position, which
    // the data file holds exactly.
    let key = |p: &[f64; 3]| p.map(f64::to_bits);
    let by_pos: HashMap<_, usize> = snaps[0]
        .pos
        .iter()
        .enumerate()
        .map(|(k, p)| (key(p), k))
        .collect();
    let map: Vec<usize> = sim
        .view()
        .position
        .iter()
        .map(|p| {
            *by_pos
                .get(&key(p))
                .expect("a talus grain not in the data file")
        })
        .collect();
    let dist = |p: [f64; 3], q: [f64; 3]| {
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    let mut out = Vec::new();
    for snap in &snaps[1..] {
        while sim.progress().step < snap.step {
            sim.step().unwrap();
        }
        let v = sim.view();
        let (mut diff, mut moved) = (0.0f64, 0.0f64);
        for (i, &k) in map.iter().enumerate() {
            diff = diff.max(dist(v.position[i], snap.pos[k]));
            moved = moved.max(dist(snap.pos[k], snaps[0].pos[k]));
        }
        out.push((snap.step, diff, moved));
    }
    eprintln!("{sets:?}: step, max |x_talus - x_lammps| [m], max displacement [m]: {out:?}");
    out
}

#[test]
fn talus_and_lammps_agree_on_a_small_column() {
    let exe = lmp();
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("lammps_cross");
    let _ = std::fs::remove_dir_all(&root);
    let (cache, export) = (root.join("cache"), root.join("export"));
    talus(
        &["export", "lammps", SCENE, "--out", export.to_str().unwrap()],
        &cache,
    );
    let data = export.join("column.data");
    let source = format!("packing.source=\"{}\"", data.display());

    // 1. The first contact durations: both codes from the data file, step by step, with the
    // scene's rolling friction and without rotational resistance (exported from the same
    // data file, so that nothing is poured again).
    let free = "effects.rotational_resistance={model=\"off\"}".to_string();
    let decay = "effects.rotational_resistance={model=\"angular_velocity_decay\",rate_per_s=3e4}"
        .to_string();
    let sds = "effects.rotational_resistance={model=\"rolling_spring_dashpot\",coefficient=0.1}"
        .to_string();
    let (free_export, decay_export) = (root.join("export-free"), root.join("export-decay"));
    let sds_export = root.join("export-sds");
    for (set, dir) in [
        (&free, &free_export),
        (&decay, &decay_export),
        (&sds, &sds_export),
    ] {
        talus(
            &[
                "export",
                "lammps",
                SCENE,
                "--set",
                &source,
                "--set",
                set,
                "--out",
                dir.to_str().unwrap(),
            ],
            &cache,
        );
    }
    // The tolerances, from the arithmetic. Both codes start from the same bits at rest (the
    // data file holds shortest round-trip decimals), with the same dt, stiffnesses, dashpots
    // and velocity-Verlet integrator, so round-off in the force sums alone (~1e-16 of a
    // force) would keep them within ~1e-12 of the motion over 50 steps. What is left is the
    // contact law's bookkeeping that in.talus names: LAMMPS projects a tangential spring into
    // the new tangent plane only when its normal component is positive, and keeps
    // F_cap − η_t v_t in a sliding spring where talus keeps F_cap. Those change each step's
    // tangential force by a fraction of its own increment k_t v_t dt, so the trajectories
    // part by a small fraction of the motion: 2 % of the largest displacement (measured:
    // 0.1–0.4 %), and so with the angular-velocity decay, which both apply as ω ← e^(−γ dt) ω
    // at the end of each step (LAMMPS through omega_decay.py), and so with the rolling
    // spring–dashpot, the model LAMMPS's `rolling sds` is. With rolling friction the models
    // themselves differ at rest (LAMMPS's SDS spring against talus's torque that stops a
    // rotation in one step, in.talus): the difference is then of the order of the
    // rotation-driven part of the motion, bounded at 15 % (measured: 4–7 %). Plus a millionth
    // of d absolutely, for grains that barely move.
    let scene: DemScene = load_file(Path::new(SCENE), std::slice::from_ref(&source)).unwrap();
    let d = scene.material.diameter_m;
    for (sets, dir, share) in [
        (vec![source.clone()], &export, 0.15),
        (vec![source.clone(), free.clone()], &free_export, 0.02),
        (vec![source.clone(), decay.clone()], &decay_export, 0.02),
        (vec![source.clone(), sds.clone()], &sds_export, 0.02),
    ] {
        for &(step, diff, moved) in &first_contacts(&exe, &sets, dir, &root.join("early")) {
            assert!(
                diff <= share * moved + 1e-6 * d,
                "{sets:?}: step {step}: positions differ by {diff:e} m after moving {moved:e} m \
                 (tolerance {share} of it)"
            );
        }
    }
    // 2. The whole collapse: talus by its stop rule, LAMMPS to the same t_f.
    let talus_run = root.join("talus-run");
    talus(
        &[
            "run",
            SCENE,
            "--set",
            &source,
            "--out",
            talus_run.to_str().unwrap(),
            "--quiet",
            "--threads",
            "1",
        ],
        &cache,
    );
    let t = summary(&talus_run);
    let t_f = t["simulated_seconds"].as_f64().unwrap();
    run_lammps(&exe, &export, &[("t_end", format!("{t_f}"))]);
    let lammps_run = root.join("lammps-run");
    let mut args = vec![
        "import".to_string(),
        "lammps".into(),
        "--scene".into(),
        SCENE.into(),
        "--out".into(),
        lammps_run.to_str().unwrap().into(),
        "--log".into(),
        export.join("log.lammps").to_string_lossy().into_owned(),
    ];
    args.extend(
        dumps(&export)
            .iter()
            .map(|p| p.to_string_lossy().into_owned()),
    );
    args.push(export.join("final.dump").to_string_lossy().into_owned());
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    talus(&args, &cache);
    let l = summary(&lammps_run);
    let get = |s: &serde_json::Value, k: &str| s[k].as_f64().unwrap();
    assert_eq!(l["engine"], "lammps");
    // The cost from LAMMPS's log: one rank, its loop time.
    assert_eq!(l["threads"], 1);
    assert!(get(&l, "wall_seconds") > 0.0);
    assert_eq!(l["particles"], t["particles"]);
    let r_i = scene.geometry.r_i_m;
    eprintln!(
        "talus / LAMMPS: h_f/r_i {} / {}, runout {} / {}, alpha_r {} / {}, dE/E_Pi {} / {}",
        get(&t, "final_height_ratio"),
        get(&l, "final_height_ratio"),
        get(&t, "runout_ratio"),
        get(&l, "runout_ratio"),
        get(&t, "repose_angle_deg"),
        get(&l, "repose_angle_deg"),
        get(&t, "dissipated_energy_ratio"),
        get(&l, "dissipated_energy_ratio")
    );
    // Tolerances, from the measurement rules (docs/run-directory.md) on a deposit ~3 grains
    // high: h_f is the highest top in the one bin at the axis, which moves by a grain radius
    // when one grain rolls off it (½ d / r_i = 0.1); r_f is quantised by bins of one d: half a
    // bin (0.1); α_r is the line through the tops of the few bins of the repose window (the
    // fallback rule for a deposit this thin), which half a grain more or less at one end of the
    // window tilts by atan(½ d / window) (7° on a 2.4 mm window); ΔE/E_Pi is a sum over all
    // grains, where one grain displaced by d changes it by m g d / E_Pi ≈ 1e-3: 0.02 is twenty
    // grains' worth.
    let window = |s: &serde_json::Value| {
        s["repose_window_m"][1].as_f64().unwrap() - s["repose_window_m"][0].as_f64().unwrap()
    };
    let tilt = (0.5 * d / window(&t).min(window(&l))).atan().to_degrees();
    let checks = [
        ("final_height_ratio", 0.5 * d / r_i),
        ("runout_ratio", 0.5 * d / r_i),
        ("repose_angle_deg", tilt),
        ("dissipated_energy_ratio", 0.02),
    ];
    for (k, tol) in checks {
        let (a, b) = (get(&t, k), get(&l, k));
        assert!(
            (a - b).abs() <= tol,
            "{k}: talus {a}, LAMMPS {b}, tolerance {tol}"
        );
    }
    // And `talus report` reads both side by side.
    let report = root.join("report");
    talus(
        &[
            "report",
            talus_run.to_str().unwrap(),
            lammps_run.to_str().unwrap(),
            "--out",
            report.to_str().unwrap(),
        ],
        &cache,
    );
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(
        html.contains("<td>DEM (LAMMPS)</td>"),
        "the LAMMPS run is labelled"
    );
    assert!(html.contains("<td>talus-run</td><td>DEM</td>"));
}
