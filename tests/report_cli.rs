//! `talus report` and `talus-report` end to end: outputs, and typed errors that name the run
//! or file for incomplete runs, corrupt and missing files.

use std::path::{Path, PathBuf};
use std::process::Command;

use talus_reports::records::Method;
use talus_reports::synthetic::{write_run, SyntheticRun};

fn fresh(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn talus(args: &[&Path]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_talus"))
        .arg("report")
        .args(args)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into(),
        String::from_utf8_lossy(&o.stderr).into(),
    )
}

fn two_runs(base: &Path) -> (PathBuf, PathBuf) {
    let a = base.join("sph-a2");
    let b = base.join("dem-a1");
    write_run(&a, &SyntheticRun::new(Method::Sph, 2.0, 25.0, 1)).unwrap();
    write_run(&b, &SyntheticRun::new(Method::Dem, 1.0, 24.5, 2)).unwrap();
    (a, b)
}

#[test]
fn report_writes_json_figures_and_a_self_contained_page() {
    let base = fresh("report_cli_ok");
    let (a, b) = two_runs(&base);
    let out = base.join("out");
    let (ok, stdout, stderr) = talus(&[&a, &b, Path::new("--out"), &out]);
    assert!(ok, "{stderr}");
    assert!(stdout.trim().ends_with("index.html"));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        !html.contains("src=\"http") && !html.contains("<link"),
        "self-contained"
    );
    // Figs. 3–12 and 14–17, then two time-series figures per run.
    assert_eq!(html.matches("<figure").count(), 14 + 2 * 2);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(json["report"]["runs"].as_array().unwrap().len(), 2);
    assert_eq!(json["report"]["paper"]["k"], 0.9);
    assert!(out.join("figures/fig15_runout_length.svg").is_file());
}

#[test]
fn incomplete_runs_are_refused_by_name() {
    let base = fresh("report_cli_incomplete");
    let (a, _) = two_runs(&base);
    std::fs::write(
        a.join("status.json"),
        r#"{"status": "failed", "reason": "NaN at step 12", "step": 12}"#,
    )
    .unwrap();
    let (ok, _, stderr) = talus(&[&a, Path::new("--out"), &base.join("out")]);
    assert!(!ok);
    assert!(
        stderr.contains("sph-a2")
            && stderr.contains("\"failed\"")
            && stderr.contains("NaN at step 12"),
        "{stderr}"
    );
}

/// A "running" whose lock no process holds (its writer was killed) is reported as
/// "killed"; one whose lock is held stays "running".
#[test]
fn a_running_status_without_its_lock_holder_is_reported_as_killed() {
    let base = fresh("report_cli_killed");
    let (a, _) = two_runs(&base);
    std::fs::write(
        a.join("status.json"),
        r#"{"status": "running", "reason": "running", "step": 0}"#,
    )
    .unwrap();
    let (ok, _, stderr) = talus(&[&a, Path::new("--out"), &base.join("out")]);
    assert!(!ok);
    assert!(stderr.contains("status \"killed\""), "{stderr}");
    let lock = std::fs::File::create(a.join(".lock")).unwrap();
    lock.lock().unwrap();
    let (ok, _, stderr) = talus(&[&a, Path::new("--out"), &base.join("out")]);
    assert!(!ok);
    assert!(stderr.contains("status \"running\""), "{stderr}");
}

#[test]
fn corrupt_and_missing_files_are_named() {
    let base = fresh("report_cli_corrupt");
    let (a, b) = two_runs(&base);
    std::fs::write(a.join("summary.json"), r#"{"method": "sph"}"#).unwrap();
    let (ok, _, stderr) = talus(&[&a, Path::new("--out"), &base.join("out")]);
    assert!(
        !ok && stderr.contains("summary.json") && stderr.contains("missing field"),
        "{stderr}"
    );

    std::fs::remove_file(b.join("profile.csv")).unwrap();
    let (ok, _, stderr) = talus(&[&b, Path::new("--out"), &base.join("out")]);
    assert!(
        !ok && stderr.contains("profile.csv") && stderr.contains("cannot read"),
        "{stderr}"
    );

    write_run(&b, &SyntheticRun::new(Method::Dem, 1.0, 24.5, 2)).unwrap();
    std::fs::write(b.join("history.csv"), "step,t_s\n0,0\n").unwrap();
    let (ok, _, stderr) = talus(&[&b, Path::new("--out"), &base.join("out")]);
    assert!(
        !ok && stderr.contains("history.csv") && stderr.contains("missing column `wall_radius_m`"),
        "{stderr}"
    );

    // The last frame of the SPH a = 2 run is drawn in Figs. 5 and 9.
    write_run(&a, &SyntheticRun::new(Method::Sph, 2.0, 25.0, 1)).unwrap();
    let frame = a.join("frames/frame_00006.vtu");
    let text = std::fs::read_to_string(&frame).unwrap();
    std::fs::write(
        &frame,
        text.replacen("Name=\"layer_h\"", "Name=\"other\"", 1),
    )
    .unwrap();
    let (ok, _, stderr) = talus(&[&a, Path::new("--out"), &base.join("out")]);
    assert!(
        !ok && stderr.contains("frame_00006.vtu") && stderr.contains("layer_h"),
        "{stderr}"
    );
}

#[test]
fn the_standalone_binary_is_the_same_entry_point() {
    let base = fresh("report_cli_standalone");
    let (a, _) = two_runs(&base);
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_talus")).with_file_name("talus-report");
    if !exe.is_file() {
        // Built by `cargo build -p talus-reports`; the talus package's tests do not build it.
        let st = Command::new(env!("CARGO"))
            .args([
                "build",
                "--release",
                "-p",
                "talus-reports",
                "--bin",
                "talus-report",
            ])
            .status()
            .unwrap();
        assert!(st.success());
    }
    let o = Command::new(&exe)
        .arg(&a)
        .arg("--out")
        .arg(base.join("out"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(base.join("out/report.json").is_file());
}

/// `--out` naming a run directory (its own or another) is refused before anything is
/// written: the run's files stay as they were.
#[test]
fn a_run_directory_is_refused_as_the_output() {
    let base = fresh("report_cli_out_is_run");
    let (a, b) = two_runs(&base);
    let before: Vec<_> = std::fs::read_dir(&a)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let (ok, _, stderr) = talus(&[&a, &b, Path::new("--out"), &a]);
    assert!(!ok);
    assert!(stderr.contains("is a run directory"), "{stderr}");
    assert!(
        stderr.contains(&a.join("report").display().to_string()),
        "{stderr}"
    );
    let after: Vec<_> = std::fs::read_dir(&a)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(before.len(), after.len(), "{after:?}");
    assert!(!a.join("index.html").exists() && !a.join("figures").exists());
}
