//! `talus run` killed with SIGKILL at a random moment, or stopped with SIGINT, and resumed
//! with `talus run --resume DIR`, ends with a run directory bitwise identical to the
//! uninterrupted run's (summary.json without `wall_seconds` and `threads`; every frame,
//! history.csv, profile.csv, frames.pvd, scene.toml). Also: what --resume refuses, and an
//! unwritable run directory.
#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant, SystemTime};

use talus_sims::output::pieces::parse_pieces_csv;

const SCENE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenes/quick-sph-release-a2.toml"
);

/// A small SPH release collapse that comes to rest after ~1300 steps, with a checkpoint
/// every 100 steps.
const SETS: [&str; 5] = [
    "geometry.aspect_ratio=1",
    "stop.kinetic_energy_fraction=0.01",
    "output.checkpoint_every_steps=100",
    "output.frames=5",
    "output.history_rows=40",
];

fn talus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_talus"))
}

fn run_args(out: &Path) -> Vec<String> {
    let mut a = vec!["run".to_string(), SCENE.into(), "--out".into()];
    a.push(out.display().to_string());
    for s in SETS {
        a.push("--set".into());
        a.push(s.into());
    }
    a.extend(["--threads".into(), "2".into(), "--quiet".into()]);
    a
}

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("talus-cli-resume-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn status(dir: &Path) -> String {
    let t = std::fs::read_to_string(dir.join("status.json")).unwrap_or_default();
    let v: serde_json::Value = serde_json::from_str(&t).unwrap_or_default();
    v["status"].as_str().unwrap_or("").to_string()
}

#[path = "../sims/tests/runner_support/run_dir.rs"]
mod run_dir;

/// Every output file alike (checkpoints, status.json and pieces.csv left out; summary.json
/// without the two keys that may differ), and a summary among them.
fn assert_same(a: &Path, b: &Path) {
    assert!(
        a.join("summary.json").exists(),
        "{} has no summary",
        a.display()
    );
    run_dir::assert_same_files(a, b);
}

/// The build column of pieces.csv, a row a piece.
fn ledger_builds(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("pieces.csv")).unwrap();
    let pieces = parse_pieces_csv(&text).unwrap_or_else(|| panic!("not a ledger: {text}"));
    pieces.into_iter().map(|p| p.build).collect()
}

/// A piece's build names this binary: this package's version and, in a git checkout, the
/// commit checked out.
fn assert_this_build(b: &str) {
    assert!(b.starts_with(env!("CARGO_PKG_VERSION")), "{b}");
    let commit = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    if let Some(c) = commit {
        assert!(b.contains(&format!("({c}")), "{b} is not built from {c}");
    }
}

fn checkpoints(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("checkpoints"))
        .map(|r| {
            r.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.file_name().to_string_lossy().ends_with(".ckpt"))
            })
            .count()
        })
        .unwrap_or(0)
}

/// Spawn the run, wait for its first checkpoint, then `extra` more.
fn spawn_until_checkpoint(out: &Path, extra: Duration) -> Child {
    let mut child = talus()
        .args(run_args(out))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while checkpoints(out) == 0 && start.elapsed() < Duration::from_secs(120) {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(extra);
    child
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

fn resume(dir: &Path, threads: &str) -> Output {
    talus()
        .args(["run", "--resume"])
        .arg(dir)
        .args(["--threads", threads, "--quiet"])
        .output()
        .unwrap()
}

fn reference(tag: &str) -> PathBuf {
    let a = temp(&format!("reference-{tag}"));
    let o = talus().args(run_args(&a)).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    a
}

#[test]
fn sigkill_at_a_random_moment_then_resume_gives_the_same_bytes() {
    let a = reference("kill");
    // A random moment after the first checkpoint (seeded by the clock; printed so that a
    // failure can be replayed): somewhere in the first ~80 % of the run.
    let nanos = SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    let mut delay_ms = (nanos % 1500) as u64;
    for attempt in 0..4 {
        let b = temp(&format!("killed-{attempt}"));
        eprintln!("attempt {attempt}: SIGKILL {delay_ms} ms after the first checkpoint");
        let mut child = spawn_until_checkpoint(&b, Duration::from_millis(delay_ms));
        signal(&child, "-KILL");
        let exit = child.wait().unwrap();
        if exit.success() {
            // It finished before the kill: a complete run is refused, then try earlier.
            let o = resume(&b, "1");
            assert!(stderr(&o).contains("the run is complete"), "{}", stderr(&o));
            delay_ms /= 3;
            continue;
        }
        assert_eq!(status(&b), "running", "a killed run cannot say more");
        assert!(!b.join("summary.json").exists());
        let o = resume(&b, "1");
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(status(&b), "complete");
        assert_same(&a, &b);
        // The killed piece's row may be missing (killed between checkpoint and ledger),
        // then filled in as unrecorded; the resumed piece is always this binary's.
        assert_this_build(ledger_builds(&b).last().unwrap());
        return;
    }
    panic!("the run always finished before it could be killed");
}

#[test]
fn sigint_writes_a_checkpoint_says_how_to_resume_and_resumes_to_the_same_bytes() {
    let a = reference("int");
    let b = temp("sigint");
    let child = spawn_until_checkpoint(&b, Duration::from_millis(200));
    signal(&child, "-INT");
    let o = child.wait_with_output().unwrap();
    let e = stderr(&o);
    if o.status.success() {
        // Finished before the signal arrived (a very loaded machine): nothing to test.
        eprintln!("the run finished before SIGINT; skipped");
        return;
    }
    assert_eq!(o.status.code(), Some(130), "{e}");
    assert!(
        e.contains(&format!("resume with: talus run --resume {}", b.display())),
        "{e}"
    );
    assert!(!e.contains("panicked"), "{e}");
    assert_eq!(status(&b), "interrupted");
    assert!(checkpoints(&b) >= 1);
    let o = resume(&b, "2");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same(&a, &b);
    let builds = ledger_builds(&b);
    assert_eq!(builds.len(), 2, "{builds:?}");
    builds.iter().for_each(|b| assert_this_build(b));
}

#[test]
fn resume_refuses_what_it_cannot_resume_and_bad_directories_are_named() {
    // Not a run directory.
    let d = temp("not-a-run");
    std::fs::create_dir_all(&d).unwrap();
    let o = resume(&d, "1");
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no scene.toml there"), "{}", stderr(&o));
    // --resume takes no scene or --set.
    let o = talus()
        .args(["run", SCENE, "--resume"])
        .arg(&d)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // A run directory that cannot be created is named.
    let o = talus()
        .args(run_args(Path::new("/proc/talus-cannot-write-here")))
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("cannot write /proc/talus-cannot-write-here"),
        "{e}"
    );
}

/// SIGTERM during a DEM pour (before the first step; minutes for the paper's columns) is not
/// ignored: the run gives up within a few hundred pour steps with exit code 130 and says that
/// the next start pours again. The cache is off so that a cached packing cannot skip the pour.
#[test]
fn sigterm_during_a_dem_pour_exits_130_and_says_the_pour_restarts() {
    let out = temp("pour");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper-dem-a1.toml");
    let mut child = talus()
        .args(["run", scene, "--out"])
        .arg(&out)
        .args(["--set", "packing.cache=false", "--threads", "1", "--quiet"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // scene.toml is written after the signal handlers are installed and before the pour.
    let start = Instant::now();
    while !out.join("scene.toml").exists() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    assert!(child.try_wait().unwrap().is_none(), "the pour ended early");
    signal(&child, "-TERM");
    let sent = Instant::now();
    let o = child.wait_with_output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{e}");
    assert!(e.contains("interrupted during the pour"), "{e}");
    assert!(e.contains("pours again"), "{e}");
    // 200 pour steps of ~22,000 grains on one thread take well under a second.
    assert!(
        sent.elapsed() < Duration::from_secs(20),
        "{:?}",
        sent.elapsed()
    );
    // Not "interrupted": there is no checkpoint to resume from.
    assert_eq!(status(&out), "failed");
    let _ = std::fs::remove_dir_all(&out);
}
