//! `talus run`, `talus check`, `talus bench` from the outside: bad input is a clear error
//! naming what to change, with exit code 1 and never a panic. (The end-to-end run itself is
//! tested in sims/tests/runner_run.rs with a toy solver; the real solvers are wired at merge.)

use std::path::PathBuf;
use std::process::{Command, Output};

fn talus_cmd(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_talus"));
    c.args(args);
    c
}

fn talus(args: &[&str]) -> Output {
    talus_cmd(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scene(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("talus-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn fails_with(o: &Output, needle: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.starts_with("error: "), "{e}");
    assert!(e.contains(needle), "expected `{needle}` in: {e}");
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn run_and_check_report_syntax_errors_with_file_line_and_column() {
    let p = scene(
        "syntax.toml",
        "[scene]\nmethod = \"sph\"\n[geometry]\naspect_ratio = = 2\n",
    );
    let path = p.to_str().unwrap();
    fails_with(
        &talus(&["run", path, "--out", "/tmp/never", "--quiet"]),
        &format!("{path}:4:"),
    );
    fails_with(&talus(&["check", path, "--json"]), "invalid TOML");
}

#[test]
fn an_unknown_method_names_the_field_and_the_choices() {
    let p = scene("method.toml", "[scene]\nmethod = \"fem\"\n");
    let path = p.to_str().unwrap();
    fails_with(
        &talus(&["check", path]),
        &format!("{path}:2:1: scene.method = \"fem\": expected \"sph\" or \"dem\""),
    );
    // A --set can fix it, or break it, and is named.
    fails_with(
        &talus(&["check", path, "--set", "scene.method=5"]),
        "--set scene.method=5: scene.method = 5: expected \"sph\" or \"dem\"",
    );
}

#[test]
fn malformed_sets_and_missing_files_are_named() {
    let p = scene("ok.toml", "[scene]\nmethod = \"sph\"\n");
    let path = p.to_str().unwrap();
    fails_with(
        &talus(&["run", path, "--out", "/tmp/never", "--set", "nonsense"]),
        "--set nonsense: expected key.path=value",
    );
    fails_with(
        &talus(&["check", "/nonexistent/scene.toml"]),
        "/nonexistent/scene.toml: cannot read the scene file",
    );
}

/// A missing bench column is an error naming the path and how to get the file, whether
/// named by `--column` or by `$TALUS_DEM_BENCH_DATA`; never a silent switch to a poured column.
#[test]
fn bench_dem_with_a_missing_column_fails_naming_the_path() {
    for o in [
        talus(&["bench", "dem", "--column", "/nonexistent/col.data.gz"]),
        talus_cmd(&["bench", "dem"])
            .env("TALUS_DEM_BENCH_DATA", "/nonexistent/col.data.gz")
            .output()
            .unwrap(),
    ] {
        fails_with(&o, "/nonexistent/col.data.gz");
        fails_with(&o, "bench/lammps/settled_a0.55.data.gz");
        fails_with(&o, "--generated-column");
    }
    // The settled column is a = 0.55's: other aspect ratios must ask for a poured one.
    fails_with(
        &talus_cmd(&["bench", "dem", "--aspect", "2"])
            .env_remove("TALUS_DEM_BENCH_DATA")
            .output()
            .unwrap(),
        "pass --generated-column to pour a column at a = 2",
    );
}

/// By default `talus bench dem` steps the repository's settled column (10,044 grains).
#[test]
fn bench_dem_finds_the_repository_column() {
    let o = talus_cmd(&["bench", "dem", "--steps", "1", "--threads", "1", "--json"])
        .env_remove("TALUS_DEM_BENCH_DATA")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["particles"], 10_044, "{v}");
}

#[test]
fn bench_rejects_bad_options() {
    fails_with(
        &talus(&["bench", "sph", "--aspect", "0"]),
        "--aspect 0: expected a number in (0, 20]",
    );
    fails_with(
        &talus(&["bench", "dem", "--steps", "0"]),
        "--steps 0: expected at least 1 step",
    );
    fails_with(
        &talus(&["bench", "sph", "--column", "x.data"]),
        "apply to `talus bench dem` only",
    );
    let o = talus(&["bench", "fem"]);
    assert_eq!(o.status.code(), Some(2), "clap's usage error");
    assert!(
        stderr(&o).contains("expected `sph` or `dem`"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn help_lists_the_options() {
    let o = talus(&["run", "--help"]);
    let s = String::from_utf8_lossy(&o.stdout);
    for opt in ["--out", "--set", "--threads", "--quiet", "--resume"] {
        assert!(s.contains(opt), "{s}");
    }
    let o = talus(&["check", "--help"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("--json"));
}

/// `talus check --json` on the presets: one object with the documented keys, and the
/// paper's SPH particle counts (1884 at a = 0.55, 17 270 at a = 5.5; §2.1.2).
#[test]
fn check_json_reports_the_cost_and_the_paper_particle_counts() {
    let root = env!("CARGO_MANIFEST_DIR");
    for (file, method, particles) in [
        ("paper-sph-a0.55.toml", "sph", Some(1884)),
        ("paper-sph-a5.5.toml", "sph", Some(17270)),
        ("paper-dem-a0.55.toml", "dem", None),
    ] {
        let path = format!("{root}/scenes/{file}");
        let o = talus(&["check", &path, "--json"]);
        assert!(o.status.success(), "{file}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["method"], method);
        assert_eq!(v["scene"], file.trim_end_matches(".toml"));
        for key in [
            "particles",
            "dt_seconds",
            "wall_speed_m_per_s",
            "midi_number",
            "estimated_steps",
            "estimated_particle_steps",
            "peak_memory_bytes",
        ] {
            assert!(v[key].is_number(), "{file}: {key} in {v}");
        }
        if let Some(n) = particles {
            assert_eq!(v["particles"], n, "{file}");
        }
        let n = v["particles"].as_f64().unwrap();
        let steps = v["estimated_steps"].as_f64().unwrap();
        assert_eq!(v["estimated_particle_steps"].as_f64().unwrap(), n * steps);
    }
}

/// A DEM run shows its pour advancing, then says what the pour gave before the collapse: the
/// grain count, which must be that of the first frame, and the bulk porosity, which for these
/// monodisperse grains must be 1 − N (π d³/6) / (π r_i² h_i) of that count.
/// `talus run` of quick-dem-a2 into `out`, stopped by its time limit after its pour and
/// eleven steps.
fn eleven_steps_of_quick_dem_a2(out: &std::path::Path) -> Command {
    let root = env!("CARGO_MANIFEST_DIR");
    talus_cmd(&[
        "run",
        &format!("{root}/scenes/quick-dem-a2.toml"),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "stop.max_time_s=1e-5",
        "--threads",
        "1",
    ])
}

#[test]
fn a_dem_run_logs_the_grain_count_and_porosity_of_its_pour() {
    let out = std::env::temp_dir().join(format!("talus-cli-pour-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    // An empty cache of its own, so that it pours (and says so) whatever ran before.
    let cache = out.with_extension("cache");
    let _ = std::fs::remove_dir_all(&cache);
    let o = eleven_steps_of_quick_dem_a2(&out)
        .env("TALUS_CACHE", &cache)
        .output()
        .unwrap();
    let e = stderr(&o);
    let line = e
        .lines()
        .find(|l| l.starts_with("packing: "))
        .unwrap_or_else(|| panic!("no packing line in: {e}"));
    // The pour's first settle check is logged before the packing's report.
    let pour = e
        .lines()
        .position(|l| l.starts_with("[pour ") && l.contains(" grains, t = "))
        .unwrap_or_else(|| panic!("no pour progress in: {e}"));
    assert!(pour < e.lines().position(|l| l == line).unwrap(), "{e}");
    assert!(line.contains("poured in"), "{line}");
    let words: Vec<&str> = line.split([' ', ',']).filter(|w| !w.is_empty()).collect();
    let before = |w: &str| words[words.iter().position(|x| *x == w).unwrap() - 1];
    let grains: usize = before("grains").parse().unwrap();
    let bulk: f64 = before("bulk").parse().unwrap();
    let interior: f64 = before("interior").parse().unwrap();
    assert!(line.ends_with("(target 0.42)"), "{line}");
    let vtu = std::fs::read_to_string(out.join("frames/frame_00000.vtu")).unwrap();
    assert!(
        vtu.contains(&format!("NumberOfPoints=\"{grains}\"")),
        "{line}"
    );
    let (d, r_i) = (1.2e-3_f64, 5.68e-3_f64);
    let h_i = 2.0 * r_i;
    let expected = 1.0 - grains as f64 * d.powi(3) / 6.0 / (r_i * r_i * h_i);
    // The log prints three decimals: half a unit of the last (5e-4) plus slack.
    assert!((bulk - expected).abs() < 6e-4, "{line}: bulk {expected:.4}");
    // A pour is neither a crystal nor a gas.
    assert!((0.3..0.6).contains(&interior), "{line}");
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&cache);
}

/// A run whose stderr and stdout nobody reads (closed pipes, as after `| head` or a closed
/// log) ends as the same run with its output read does: what it has to say on the side is
/// lost, not the run.
#[test]
fn closed_output_pipes_do_not_change_how_a_run_ends() {
    let run = |read: bool| {
        let out =
            std::env::temp_dir().join(format!("talus-cli-pipes-{read}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let mut child = eleven_steps_of_quick_dem_a2(&out)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let (code, said) = if read {
            let o = child.wait_with_output().unwrap();
            (o.status.code(), stderr(&o))
        } else {
            // Closed read ends: every write to stdout or stderr fails with a broken pipe.
            drop(child.stdout.take());
            drop(child.stderr.take());
            (child.wait().unwrap().code(), String::new())
        };
        let json = std::fs::read_to_string(out.join("status.json")).unwrap();
        let _ = std::fs::remove_dir_all(&out);
        (code, json, said)
    };
    let (code, json, said) = run(true);
    // The ordinary end of this scene: its time limit, before the deposit rests.
    assert!(json.contains("stop.max_time_s reached"), "{json}");
    assert!(said.contains("packing: "), "{said}");
    let (code_closed, json_closed, _) = run(false);
    assert!(!json_closed.contains("panicked"), "{json_closed}");
    assert_eq!((code_closed, json_closed), (code, json));
}

const QUICK_SPH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/quick-sph-a2.toml");

/// Inputs without end or with a hidden second line, and absurd thread counts, are refused
/// with a clear error before any work.
#[test]
fn unbounded_reads_multi_line_sets_and_absurd_thread_counts_are_refused() {
    let o = talus(&["check", "/dev/zero"]);
    fails_with(&o, "larger than 1 MiB");
    let o = talus(&[
        "check",
        QUICK_SPH,
        "--set",
        "stop.max_steps=5\nnumerics.dx_m=1e-9",
    ]);
    fails_with(&o, "must be one line");
    let out = std::env::temp_dir().join(format!("talus-cli-threads-{}", std::process::id()));
    let o = talus(&[
        "run",
        QUICK_SPH,
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "100000",
    ]);
    fails_with(&o, "at most 4 x the");
    assert!(!out.exists());
}

/// Scenes that cannot run are refused by `check`, in milliseconds, naming the fields; a
/// run over the particle-step or memory limits is refused before any work unless --force.
#[test]
fn impossible_scenes_are_refused_fast_and_over_limit_runs_need_force() {
    for (set, needle) in [
        ("numerics.dx_m=1e-9", "at most 5e7 particles"),
        ("geometry.r_i_m=1e10", "at most 5e7 particles"),
        (
            "numerics.time_step_factor=1e-300",
            "numerics.time_step_factor = 1e-300",
        ),
        ("material.bulk_modulus_pa=1e308", "dt = 0.000e0 s"),
        ("wall.u_r_m_per_s=0.01", "together with wall.midi_number"),
        ("layers.horizontal=4294967295", "an integer in [1, 1000]"),
        ("stop.hold_time_s=5", "stop.max_time_s"),
    ] {
        let start = std::time::Instant::now();
        let mut args = vec!["check", QUICK_SPH, "--set", set];
        if set.starts_with("stop.hold") {
            args.extend(["--set", "stop.max_time_s=1"]);
        }
        let o = talus(&args);
        fails_with(&o, needle);
        assert!(
            start.elapsed().as_secs_f64() < 1.0,
            "{set}: {:?}",
            start.elapsed()
        );
    }
    let dem = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/quick-dem-release-a2.toml"
    );
    fails_with(
        &talus(&["check", dem, "--set", "wall.u_r_m_per_s=1"]),
        "\"release\"",
    );
    let dem = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/quick-dem-a0.55.toml");
    fails_with(
        &talus(&[
            "check",
            dem,
            "--set",
            "effects.layer_tags={horizontal=4294967295,vertical=4}",
        ]),
        "effects.layer_tags.horizontal",
    );
    // 2.9e7 particles over 1.2e5 steps: above 1e12 particle-steps (and ~90 GiB).
    let big = [
        "--set",
        "numerics.dx_m=3e-4",
        "--set",
        "wall.midi_number=1e-4",
    ];
    let o = talus(&[&["check", QUICK_SPH][..], &big].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("warning: ") && text.contains("particle-steps exceed"),
        "{text}"
    );
    let out = std::env::temp_dir().join(format!("talus-cli-limits-{}", std::process::id()));
    let o = talus(
        &[
            &["run", QUICK_SPH, "--out", out.to_str().unwrap()][..],
            &big,
        ]
        .concat(),
    );
    fails_with(&o, "refused before any work");
    assert!(!out.exists());
}

/// Several scenes give one table, a row each with memory and wall time; one invalid
/// scene among them is named and makes the exit code 1.
#[test]
fn check_of_several_scenes_prints_one_table() {
    let root = env!("CARGO_MANIFEST_DIR");
    let a = format!("{root}/scenes/quick-sph-a2.toml");
    let b = format!("{root}/scenes/quick-dem-a0.55.toml");
    let o = talus(&["check", &a, &b]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].contains("memory") && lines[0].contains("wall time"),
        "{text}"
    );
    assert!(
        lines[1].starts_with("quick-sph-a2") && lines[2].starts_with("quick-dem-a0.55"),
        "{text}"
    );
    assert!(
        lines[1].contains("MiB") && lines[2].contains("MiB"),
        "{text}"
    );
    let bad = scene(
        "bad-aspect.toml",
        "[scene]\nmethod = \"sph\"\n[geometry]\naspect_ratio = 50\nr_i_m = 0.05\n",
    );
    let o = talus(&["check", &a, bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("geometry.aspect_ratio"),
        "{}",
        stderr(&o)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("quick-sph-a2"));
}

/// A scene's `[scene.reference]` is printed beside the run's result, with the difference;
/// a `--set` that changes the column drops it (and so the line).
#[test]
fn a_run_prints_its_result_beside_the_scenes_reference() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/quick-sph-release-a2.toml"
    ))
    .unwrap()
    .replace("aspect_ratio = 2.0", "aspect_ratio = 1.0")
    .replace("kinetic_energy_fraction = 2e-4", "kinetic_energy_fraction = 0.01")
    // The quasi-static quick presets' soft soil and half step: a quarter of the steps.
    .replace("bulk_modulus_pa = 5.0e6", "bulk_modulus_pa = 1.0e5")
    .replace("[numerics]\n", "[numerics]\ntime_step_factor = 0.5\n")
    .replace(
        "name = \"quick-sph-release-a2\"\n",
        "name = \"small\"\n\n[scene.reference]\noverrides = [\"material.bulk_modulus_pa=5e6\"]\n\
         measured_in = \"nowhere\"\nrepose_deg = 20.0\nfinal_height_ratio = 0.5\nrunout_ratio = 1.0\n",
    );
    let path = scene("small-with-reference.toml", &text);
    let dir = std::env::temp_dir().join(format!("talus-cli-ref-{}", std::process::id()));
    let run = |out: &str, sets: &[&str]| {
        let out = dir.join(out);
        let mut args = vec!["run", path.to_str().unwrap(), "--quiet", "--force", "--out"];
        args.push(out.to_str().unwrap());
        for s in sets {
            args.extend(["--set", s]);
        }
        let o = talus(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        (String::from_utf8_lossy(&o.stdout).into_owned(), summary)
    };
    let (stdout, s) = run("kept", &["output.frames=2"]);
    let f = |k: &str| s[k].as_f64().unwrap();
    let line = format!(
        "small: without its shortcuts (material.bulk_modulus_pa=5e6) the same column gave \
         h_f/r_i = 0.5000, (r_f - r_i)/r_i = 1.0000, repose angle = 20.00 deg (measured, \
         nowhere); this run differs by {:+.4}, {:+.4}, {:+.2} deg",
        f("final_height_ratio") - 0.5,
        f("runout_ratio") - 1.0,
        f("repose_angle_deg") - 20.0
    );
    assert!(stdout.contains(&line), "{line}\nnot in:\n{stdout}");
    let (stdout, _) = run("dropped", &["output.frames=2", "material.friction_deg=29"]);
    assert!(stdout.contains("small: complete after"), "{stdout}");
    assert!(!stdout.contains("without its shortcuts"), "{stdout}");
    // The run directory's scene.toml says the same: `talus report` reads it there.
    let kept = |d: &str| {
        std::fs::read_to_string(dir.join(d).join("scene.toml"))
            .unwrap()
            .contains("[scene.reference]")
    };
    assert!(kept("kept") && !kept("dropped"));
}
