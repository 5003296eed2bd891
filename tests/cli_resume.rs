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
/// every 100 steps (in a soil 50x softer than the paper's, with half the step, as the
/// quasi-static quick presets have it: a quarter of the steps at 5 MPa).
const SETS: [&str; 7] = [
    "geometry.aspect_ratio=1",
    "stop.kinetic_energy_fraction=0.01",
    "output.checkpoint_every_steps=100",
    "output.frames=5",
    "output.history_rows=40",
    "material.bulk_modulus_pa=1e5",
    "numerics.time_step_factor=0.5",
];

fn talus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_talus"))
}

fn run_args(out: &Path) -> Vec<String> {
    run_args_with(out, &SETS)
}

fn run_args_with(out: &Path, sets: &[&str]) -> Vec<String> {
    let mut a = vec!["run".to_string(), SCENE.into(), "--out".into()];
    a.push(out.display().to_string());
    for s in sets {
        a.push("--set".into());
        a.push(s.to_string());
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
    spawn_until(run_args(out), extra, || checkpoints(out) > 0)
}

/// Spawn `talus args`, wait until `ready` (or it ends), then `extra` more.
fn spawn_until(args: Vec<String>, extra: Duration, ready: impl Fn() -> bool) -> Child {
    let mut child = talus()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !ready() && start.elapsed() < Duration::from_secs(120) {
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
/// ignored: the run saves the pour within a few hundred pour steps, exits 130 with status
/// "interrupted" and the resume command, and `--resume` continues the pour from its
/// checkpoint (its bits: `sims/tests/dem_column.rs`). The cache is off so that a cached
/// packing cannot skip the pour.
#[test]
fn sigterm_during_a_dem_pour_saves_it_and_resume_continues_it() {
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
    assert!(e.contains("its state is saved in"), "{e}");
    assert!(e.contains("resume with: talus run --resume"), "{e}");
    // 200 pour steps of ~22,000 grains on one thread take well under a second.
    assert!(
        sent.elapsed() < Duration::from_secs(20),
        "{:?}",
        sent.elapsed()
    );
    assert_eq!(status(&out), "interrupted");
    let pour_ckpt = || {
        std::fs::read_dir(&out)
            .unwrap()
            .filter_map(|e| e.ok())
            .any(|e| {
                let n = e.file_name().to_string_lossy().to_string();
                n.starts_with("dem-pour-") && n.ends_with(".ckpt")
            })
    };
    assert!(pour_ckpt(), "no pour checkpoint in {}", out.display());
    // The resume reads the pour back before it steps; stop it again once it is pouring.
    let child = talus()
        .args(["run", "--resume"])
        .arg(&out)
        .args(["--threads", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(3000));
    signal(&child, "-TERM");
    let o = child.wait_with_output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{e}");
    assert!(e.contains("resuming the pour from"), "{e}");
    assert!(e.contains("its state is saved in"), "{e}");
    assert!(pour_ckpt());
    let _ = std::fs::remove_dir_all(&out);
}

/// The run directory is locked while a run writes it: a second run or resume into it is
/// refused (exit 1) and names the holder's PID, and the first run is unharmed.
#[test]
fn a_second_run_or_resume_into_a_running_directory_is_refused_with_the_holders_pid() {
    let a = reference("lock");
    let b = temp("locked");
    let child = spawn_until(run_args(&b), Duration::ZERO, || {
        b.join("status.json").exists()
    });
    let holder = format!("talus process {} holds its lock", child.id());
    let second = talus().args(run_args(&b)).output().unwrap();
    let resumed = resume(&b, "1");
    let first = child.wait_with_output().unwrap();
    assert!(first.status.success(), "{}", stderr(&first));
    for o in [second, resumed] {
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{e}");
        assert!(e.contains("is in use") && e.contains(&holder), "{e}");
    }
    assert_same(&a, &b);
}

/// A directory that holds a run is not replaced without --force, whatever its status; with
/// --force every old file goes first, so a shorter run leaves nothing of the longer one.
#[test]
fn a_run_is_never_silently_replaced_and_force_clears_every_old_file() {
    let dir = reference("replace");
    let before = run_dir::dir_files(&dir);
    let o = talus().args(run_args(&dir)).output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("already holds a run with status \"complete\"") && e.contains("--force"),
        "{e}"
    );
    assert_eq!(
        run_dir::dir_files(&dir),
        before,
        "a refused run changed the directory"
    );
    // An interrupted run is refused too, and its checkpoints are kept.
    let b = temp("replace-interrupted");
    let child = spawn_until_checkpoint(&b, Duration::ZERO);
    signal(&child, "-INT");
    let _ = child.wait_with_output().unwrap();
    if status(&b) == "interrupted" {
        let kept = checkpoints(&b);
        let o = talus().args(run_args(&b)).output().unwrap();
        assert!(
            stderr(&o).contains("status \"interrupted\" with"),
            "{}",
            stderr(&o)
        );
        assert_eq!(checkpoints(&b), kept);
    }
    // --force with fewer frames and no surface-producing stop: only the new run's files.
    let short = ["output.frames=2", "stop.max_steps=50"];
    let mut args = run_args_with(&dir, &short);
    args.push("--force".into());
    let o = talus().args(&args).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let fresh = temp("replace-fresh");
    let _ = talus()
        .args(run_args_with(&fresh, &short))
        .output()
        .unwrap();
    assert_eq!(
        run_dir::dir_files(&dir).keys().collect::<Vec<_>>(),
        run_dir::dir_files(&fresh).keys().collect::<Vec<_>>()
    );
    assert!(!dir.join("summary.json").exists());
    assert_eq!(checkpoints(&dir), checkpoints(&fresh));
}

/// No checkpoint during the run: a run killed before its first one is started again by
/// --resume from its scene.toml (it had computed nothing a restart loses), which says that
/// the run was killed, and ends as the uninterrupted run.
#[test]
fn a_run_killed_before_its_first_checkpoint_is_started_again_by_resume() {
    let sets = [&SETS[..2], &SETS[3..], &["output.checkpoint_interval_s=0"]].concat();
    let a = temp("reference-no-checkpoint");
    let o = talus().args(run_args_with(&a, &sets)).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let b = temp("killed-no-checkpoint");
    let mut child = spawn_until(run_args_with(&b, &sets), Duration::from_millis(300), || {
        b.join("scene.toml").exists()
    });
    signal(&child, "-KILL");
    if child.wait().unwrap().success() {
        eprintln!("the run finished before SIGKILL; skipped");
        return;
    }
    assert_eq!(checkpoints(&b), 0);
    let o = talus()
        .args(["run", "--resume"])
        .arg(&b)
        .args(["--threads", "1"])
        .output()
        .unwrap();
    let e = stderr(&o);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("the run was killed"), "{e}");
    assert!(e.contains("starting it again from its scene.toml"), "{e}");
    assert_same(&a, &b);
}

/// SIGHUP (a closed terminal or ssh connection) stops the run like SIGINT: a checkpoint,
/// status "interrupted", exit 129 and a resume hint that quotes a path with spaces; while
/// it ran, status.json showed the step of its last checkpoint.
#[test]
fn sighup_checkpoints_and_exits_129_with_a_quoted_resume_hint() {
    let a = reference("hup");
    let b = temp("hup").join("with space");
    let child = spawn_until_checkpoint(&b, Duration::from_millis(100));
    let text = std::fs::read_to_string(b.join("status.json")).unwrap();
    let running: serde_json::Value = serde_json::from_str(&text).unwrap();
    signal(&child, "-HUP");
    let o = child.wait_with_output().unwrap();
    let e = stderr(&o);
    if o.status.success() {
        eprintln!("the run finished before SIGHUP; skipped");
        return;
    }
    if running["status"] == "running" {
        assert!(running["step"].as_u64().unwrap() >= 100, "{text}");
    }
    assert_eq!(o.status.code(), Some(129), "{e}");
    assert_eq!(status(&b), "interrupted");
    assert!(checkpoints(&b) >= 1);
    let hint = format!("resume with: talus run --resume '{}'", b.display());
    assert!(e.contains(&hint), "{e}");
    let o = resume(&b, "2");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same(&a, &b);
}

/// An edited scene.toml in an interrupted run is named as such, its checkpoints are left as
/// they are, and undoing the edit resumes.
#[test]
fn an_edited_scene_is_reported_and_its_checkpoints_survive_the_edit() {
    let a = reference("edit");
    let b = temp("edit");
    let child = spawn_until_checkpoint(&b, Duration::from_millis(100));
    signal(&child, "-INT");
    let _ = child.wait_with_output().unwrap();
    if status(&b) != "interrupted" {
        eprintln!("the run finished before SIGINT; skipped");
        return;
    }
    let path = b.join("scene.toml");
    let original = std::fs::read_to_string(&path).unwrap();
    let edited = original.replace(
        "kinetic_energy_fraction = 0.01",
        "kinetic_energy_fraction = 0.02",
    );
    assert_ne!(edited, original);
    std::fs::write(&path, &edited).unwrap();
    let kept = checkpoints(&b);
    let o = resume(&b, "1");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("scene changed since the checkpoint"), "{e}");
    assert!(!e.contains("corrupt"), "{e}");
    assert_eq!(checkpoints(&b), kept);
    std::fs::write(&path, &original).unwrap();
    let o = resume(&b, "1");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same(&a, &b);
}

const TINY_DEM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/quick-dem-a0.55.toml");

/// A tiny DEM column (~200 grains, a pour of a second or two) stopped right after its pour.
fn tiny_dem(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a = vec!["run".to_string(), TINY_DEM.into(), "--out".into()];
    a.push(out.display().to_string());
    for s in ["geometry.r_i_m=3e-3", "stop.max_time_s=1e-5"]
        .iter()
        .chain(extra)
    {
        a.push("--set".into());
        a.push(s.to_string());
    }
    a.extend(["--threads".into(), "1".into()]);
    a
}

/// The packing line `talus run` logs, and the first frame, which only the pour decides.
fn pour_result(out: &Path, o: &Output) -> (String, String) {
    let line = stderr(o)
        .lines()
        .find(|l| l.starts_with("packing: "))
        .map(|l| {
            l.replace("poured in", "")
                .replace("read from the cache", "")
        })
        .unwrap_or_default();
    let frame = std::fs::read_to_string(out.join("frames/frame_00000.vtu")).unwrap_or_default();
    (line, frame)
}

/// One flipped bit in the packing cache is found by its checksum: reported, moved aside and
/// poured again, to the same packing as the first pour. While it poured, a --quiet run's
/// status.json said how far the pour was.
#[test]
fn a_corrupt_packing_is_reported_moved_aside_and_poured_again() {
    let cache = temp("packing-cache");
    let first = temp("packing-first");
    let o = talus()
        .args(tiny_dem(&first, &[]))
        .env("TALUS_CACHE", &cache)
        .output()
        .unwrap();
    let poured = pour_result(&first, &o);
    assert!(
        !poured.0.is_empty() && !poured.1.is_empty(),
        "{}",
        stderr(&o)
    );
    let file = std::fs::read_dir(&cache)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let mut bytes = std::fs::read(&file).unwrap();
    let k = bytes.len() / 2;
    bytes[k] ^= 0x10;
    std::fs::write(&file, &bytes).unwrap();
    // Poll status.json during the second pour (quiet: nothing else shows it).
    let second = temp("packing-second");
    let mut args = tiny_dem(&second, &[]);
    args.push("--quiet".into());
    let mut child = talus()
        .args(args)
        .env("TALUS_CACHE", &cache)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut pour_status = None;
    while child.try_wait().unwrap().is_none() {
        let v: serde_json::Value = std::fs::read_to_string(second.join("status.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
        if let Some(p) = v["pour"].as_str() {
            pour_status = Some(p.to_string());
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let o = child.wait_with_output().unwrap();
    let e = stderr(&o);
    assert!(
        e.contains("checksum mismatch") && e.contains("pouring again"),
        "{e}"
    );
    assert!(file.with_extension("bin.corrupt").exists());
    let p = pour_status.unwrap_or_else(|| panic!("no pour progress in status.json"));
    assert!(p.contains(" grains, t = "), "{p}");
    // The re-poured packing is the first one, bit for bit (the frame holds every position).
    let frame = std::fs::read_to_string(second.join("frames/frame_00000.vtu")).unwrap();
    assert_eq!(frame, poured.1);
}
