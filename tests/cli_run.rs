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
#[test]
fn a_dem_run_logs_the_grain_count_and_porosity_of_its_pour() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = std::env::temp_dir().join(format!("talus-cli-pour-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    // An empty cache of its own, so that it pours (and says so) whatever ran before.
    let cache = out.with_extension("cache");
    let _ = std::fs::remove_dir_all(&cache);
    let o = talus_cmd(&[
        "run",
        &format!("{root}/scenes/quick-dem-a2.toml"),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "stop.max_time_s=1e-5",
        "--threads",
        "1",
    ])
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
