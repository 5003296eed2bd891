//! `talus study accuracy` through the binary: bad input is a clear error, and the study runs
//! each point as a `talus run` process and reports those that fail. (A full end-to-end study
//! on a real quick scene takes minutes, so it is not a test; see the report for its numbers.)

use std::process::Command;

fn talus(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(args)
        .output()
        .unwrap()
}

/// `talus study accuracy --scene SCENE --out OUT EXTRA...`.
fn study(scene: &std::path::Path, out: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let mut a = vec!["study", "accuracy", "--scene", scene.to_str().unwrap()];
    a.extend(["--out", out.to_str().unwrap()]);
    a.extend(extra);
    talus(&a)
}

fn scene(dir: &std::path::Path) -> std::path::PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join("s.toml");
    std::fs::write(&p, "[scene]\nmethod = \"sph\"\n[geometry]\naspect_ratio = 0.55\nr_i_m = 0.0498\n[numerics]\ndx_m = 0.0055\n[stop]\nmax_steps = 5\n").unwrap();
    p
}

#[test]
fn bad_knobs_and_tolerances_name_the_problem() {
    let dir = std::env::temp_dir().join(format!("talus-study-cli-bad-{}", std::process::id()));
    let s = scene(&dir);
    let s = s.to_str().unwrap();
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    for (args, says) in [
        (vec!["--knob", "viscosity=1,2"], "unknown knob `viscosity`"),
        (
            vec!["--knob", "resolution=0.004,-1"],
            "must be a finite number > 0",
        ),
        (vec!["--tolerance", "h_f=two"], "--tolerance h_f=two"),
    ] {
        let mut a = vec!["study", "accuracy", "--scene", s, "--out", o];
        a.extend(args);
        let r = talus(&a);
        assert!(!r.status.success());
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains(says), "{err}");
    }
    let r = talus(&[
        "study",
        "accuracy",
        "--scene",
        "/nonexistent.toml",
        "--out",
        o,
    ]);
    assert!(String::from_utf8_lossy(&r.stderr).contains("/nonexistent.toml: cannot read"));
}

#[test]
fn every_point_is_a_talus_run_process_and_failures_are_reported() {
    // Whatever `talus run` does with this scene (run it, or refuse it), the study must
    // spawn one process per point with the point's --set overrides and end with a report
    // or a clear error. A tiny step cap makes a real solver stop at once.
    let dir = std::env::temp_dir().join(format!("talus-study-cli-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let s = scene(&dir);
    let out = dir.join("out");
    let r = study(&s, &out, &["--knob", "resolution=0.011", "--jobs", "2"]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("study: 2 points (1 knobs)"), "{err}");
    assert!(
        out.join("logs/base.log").is_file() && out.join("logs/resolution_1.1e-2.log").is_file(),
        "{err}"
    );
    if !r.status.success() {
        assert!(
            err.contains("`talus run` exited with") || err.contains("did not complete"),
            "{err}"
        );
    }
}

/// Every point's scene is validated before the base run: a point no run could start
/// (Δx = 1e-9 m, ~1e21 particles) is named, with its field, and nothing is run.
#[test]
fn an_invalid_point_is_named_before_any_run() {
    let dir = std::env::temp_dir().join(format!("talus-study-cli-points-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let s = scene(&dir);
    let out = dir.join("out");
    let r = study(&s, &out, &["--knob", "resolution=1e-9"]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{err}");
    assert!(
        err.contains("nothing was run") && err.contains("numerics.dx_m"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.join("runs").exists());
}

/// `talus study choices` on the quick released column, friction 20° and 40° around the
/// scene's 30°: each value is one `talus run` with its `--set`, the scene's own value is the
/// base run, and the table carries the physics: a steeper deposit, higher and shorter, with
/// more friction (Lube et al. 2004: the deposit scales with the friction angle).
#[test]
fn a_choice_study_runs_each_value_once_and_tables_it_against_the_scene() {
    let dir = std::env::temp_dir().join(format!("talus-study-choices-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/quick-sph-release-a2.toml"
    );
    let out = dir.join("out");
    let r = talus(&[
        "study",
        "choices",
        "--scene",
        scene,
        "--out",
        out.to_str().unwrap(),
        "--choice",
        "material.friction_deg=20,30,40",
        // The quasi-static quick presets' soft soil and half step: a quarter of the steps.
        "--set",
        "material.bulk_modulus_pa=1e5",
        "--set",
        "numerics.time_step_factor=0.5",
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    assert!(err.contains("study: 3 runs (1 choices)"), "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("choices.json")).unwrap()).unwrap();
    let rows = json["rows"].as_array().unwrap();
    let row = |v: &str| rows.iter().find(|r| r["value"] == v).unwrap();
    let alpha = |v: &str| row(v)["deposit"]["repose_angle_deg"].as_f64().unwrap();
    let h = |v: &str| row(v)["deposit"]["h_f_over_r_i"].as_f64().unwrap();
    let runout = |v: &str| row(v)["deposit"]["runout_ratio"].as_f64().unwrap();
    assert_eq!(rows.len(), 3);
    assert_eq!(row("30.0")["point"], "base");
    assert!(alpha("20") < alpha("30.0") && alpha("30.0") < alpha("40"));
    assert!(h("20") < h("30.0") && h("30.0") < h("40"));
    assert!(runout("20") > runout("30.0") && runout("30.0") > runout("40"));
    let d = row("40")["minus_base"]["repose_angle_deg"]
        .as_f64()
        .unwrap();
    assert!((d - (alpha("40") - alpha("30.0"))).abs() < 1e-12);
    let md = std::fs::read_to_string(out.join("choices.md")).unwrap();
    assert!(
        md.contains("--choice material.friction_deg=20,30,40"),
        "{md}"
    );
    assert!(
        md.contains("| `material.friction_deg` | 30.0 (scene) |"),
        "{md}"
    );
    assert_eq!(String::from_utf8_lossy(&r.stdout), md);
}

#[test]
fn bad_choices_name_the_problem_and_run_nothing() {
    let dir = std::env::temp_dir().join(format!("talus-study-choices-bad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let s = scene(&dir);
    let out = dir.join("out");
    for (choice, says) in [
        (
            "numerics.viscosity_alpha",
            "--choice numerics.viscosity_alpha: expected KEY=v1",
        ),
        ("numerics.viscosity_alpha=-1", "numerics.viscosity_alpha"),
        ("numerics.no_such_key=1", "no_such_key"),
    ] {
        let r = talus(&[
            "study",
            "choices",
            "--scene",
            s.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--choice",
            choice,
        ]);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{choice}: {err}");
        assert!(
            err.contains(says) && !err.contains("panicked"),
            "{choice}: {err}"
        );
        assert!(!out.join("runs").exists(), "{choice}");
    }
}
