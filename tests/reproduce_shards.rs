//! A sweep split over machines: `--shard K/N` deals the runs round-robin, the N shares are
//! the sweep with no run twice, and the report of the merged run directories equals the
//! report of the sweep run on one machine. `--list` prints one `talus run` per run.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use talus_reports::output::report_dirs;
use talus_reports::records::Method;
use talus_reports::sweep::{
    job_paths, parse_shard, report_sweep, scene_method, shard, sweep, Job, Runner,
};
use talus_reports::synthetic::{write_run, SyntheticRun};

/// Every job "runs" by writing a synthetic run of its method and aspect ratio.
struct Fake;

impl Runner for Fake {
    fn run(&self, scene: &Path, run_dir: &Path, _log: &Path) -> Result<(), String> {
        let toml = std::fs::read_to_string(scene).map_err(|e| e.to_string())?;
        let a: f64 = toml
            .lines()
            .find_map(|l| l.strip_prefix("aspect_ratio = "))
            .unwrap()
            .parse()
            .unwrap();
        let method = scene_method(&toml).unwrap();
        write_run(run_dir, &SyntheticRun::new(method, a, 25.0, 7)).map_err(|e| e.to_string())
    }
}

fn jobs() -> Vec<Job> {
    [
        ("sph", 0.55),
        ("sph", 2.0),
        ("dem", 0.55),
        ("sph", 5.5),
        ("dem", 2.0),
    ]
    .iter()
    .map(|(m, a)| Job {
        name: format!("{m}-a{a}"),
        toml: format!(
            "[scene]\nmethod = \"{m}\"\n\n[geometry]\naspect_ratio = {a}\nr_i_m = 0.05\n"
        ),
    })
    .collect()
}

#[test]
fn shares_are_the_sweep_with_no_run_twice() {
    let all: Vec<String> = jobs().into_iter().map(|j| j.name).collect();
    for n in 1..=7 {
        let mut seen = Vec::new();
        for k in 1..=n {
            seen.extend(shard(&jobs(), k, n).into_iter().map(|j| j.name));
        }
        let unique: BTreeSet<_> = seen.iter().collect();
        assert_eq!(seen.len(), all.len(), "N = {n}: {seen:?}");
        assert_eq!(unique.len(), all.len(), "N = {n}: a run twice: {seen:?}");
        assert_eq!(unique, all.iter().collect(), "N = {n}");
    }
    // Round-robin: share 2 of 2 is the 2nd and 4th.
    let two: Vec<String> = shard(&jobs(), 2, 2).into_iter().map(|j| j.name).collect();
    assert_eq!(two, ["sph-a2", "sph-a5.5"]);
    assert_eq!(parse_shard("3/8"), Ok((3, 8)));
    for bad in ["0/3", "4/3", "1/0", "3", "a/b", "-1/2", "1/2/3"] {
        let e = parse_shard(bad).unwrap_err();
        assert!(e.contains("1 ≤ K ≤ N") && e.contains(bad), "{bad}: {e}");
    }
}

#[test]
fn the_report_of_merged_shares_is_the_single_machine_report() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("reproduce_shards");
    let _ = std::fs::remove_dir_all(&out);
    let results = sweep(&jobs(), &out, 2, &Fake, &mut |_| {}).unwrap();
    let single = report_sweep(&results, &out).unwrap();
    assert!(
        single.report.missing.is_empty(),
        "{:?}",
        single.report.missing
    );
    let single_json = std::fs::read_to_string(out.join("report/report.json")).unwrap();

    // The same sweep on 3 machines sharing the file system: each share into the same OUT.
    std::fs::remove_dir_all(&out).unwrap();
    for k in 1..=3 {
        let part = sweep(&shard(&jobs(), k, 3), &out, 1, &Fake, &mut |_| {}).unwrap();
        assert_eq!(part.len(), shard(&jobs(), k, 3).len());
    }
    // `talus report` of the run directories, in the sweep's order (as --list prints them).
    let dirs: Vec<PathBuf> = jobs().iter().map(|j| job_paths(j, &out).1).collect();
    let merged = report_dirs(&dirs, &out.join("report")).unwrap();
    assert_eq!(merged.report.runs.len(), jobs().len());
    let merged_json = std::fs::read_to_string(out.join("report/report.json")).unwrap();
    assert_eq!(merged_json, single_json, "talus report of the shares");
    // And the closing `talus reproduce` without --shard finds every run complete and writes
    // the same report.
    let again = sweep(&jobs(), &out, 1, &Fake, &mut |_| {}).unwrap();
    report_sweep(&again, &out).unwrap();
    let closing = std::fs::read_to_string(out.join("report/report.json")).unwrap();
    assert_eq!(closing, single_json, "the closing reproduce");
    assert!(jobs()
        .iter()
        .any(|j| scene_method(&j.toml) == Some(Method::Dem)));
}

/// `talus reproduce --list`: one `talus run` per preset; the shares' lists together are it,
/// no command twice; each scene file it names holds the preset.
#[test]
fn list_prints_one_run_command_per_run_and_shards_split_it() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("reproduce_list");
    let _ = std::fs::remove_dir_all(&out);
    let list = |extra: &[&str]| -> Vec<String> {
        let o = Command::new(env!("CARGO_BIN_EXE_talus"))
            .args([
                "reproduce",
                "--paper",
                "--list",
                "--out",
                out.to_str().unwrap(),
            ])
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout)
            .unwrap()
            .lines()
            .map(String::from)
            .collect()
    };
    let all = list(&[]);
    assert_eq!(all.len(), talus_sims::presets::paper().len());
    for line in &all {
        let w: Vec<&str> = line.split(' ').collect();
        assert_eq!((w[1], w[3]), ("run", "--out"), "{line}");
        let text = std::fs::read_to_string(w[2]).unwrap();
        assert!(talus_sims::presets::paper().iter().any(|(_, t)| *t == text));
        assert!(w[4].ends_with(&format!(
            "runs/{}",
            Path::new(w[2]).file_stem().unwrap().to_str().unwrap()
        )));
    }
    let mut merged = Vec::new();
    for k in 1..=3 {
        merged.extend(list(&["--shard", &format!("{k}/3")]));
    }
    let unique: BTreeSet<_> = merged.iter().collect();
    assert_eq!(merged.len(), all.len());
    assert_eq!(unique, all.iter().collect());
    let bad = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args([
            "reproduce",
            "--list",
            "--shard",
            "4/3",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("1 ≤ K ≤ N"));
}
