//! The preset sweep behind `talus reproduce`: run each scene into `OUT/runs/NAME` with at most
//! `jobs` runs at a time, skip runs already complete (resume), then report what completed and
//! mark everything else missing. The runner is a trait so the CLI can spawn `talus run` as
//! isolated processes and tests can use a fake one.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

use crate::error::ReportError;
use crate::fit::repose::fit_run_repose;
use crate::records::{self, Method};

/// One preset: its name (the run directory's name) and its scene TOML.
#[derive(Debug, Clone)]
pub struct Job {
    pub name: String,
    pub toml: String,
}

/// Runs one scene file into one run directory, writing its console output to `log`.
pub trait Runner: Sync {
    fn run(&self, scene: &Path, run_dir: &Path, log: &Path) -> Result<(), String>;
}

/// What happened to one job.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// `status.json` already said "complete": not rerun.
    AlreadyComplete,
    /// Ran now and completed.
    Completed,
    /// Ran and did not complete; the message says why.
    Failed(String),
}

/// One job's result.
#[derive(Debug, Clone)]
pub struct JobResult {
    pub name: String,
    pub method: Option<Method>,
    pub run_dir: PathBuf,
    pub outcome: Outcome,
}

/// Progress events, delivered in the caller's thread.
#[derive(Debug, Clone)]
pub enum Event {
    Started {
        name: String,
    },
    Finished {
        name: String,
        outcome: Outcome,
        done: usize,
        total: usize,
    },
}

/// The `method = "sph" | "dem"` of a scene's `[scene]` table (a line scan: the scene is
/// validated by `talus run`, this only labels the job).
pub fn scene_method(toml: &str) -> Option<Method> {
    toml.lines()
        .map(str::trim)
        .filter(|l| l.starts_with("method"))
        .find_map(|l| match l.split('=').nth(1)?.trim().trim_matches('"') {
            "sph" => Some(Method::Sph),
            "dem" => Some(Method::Dem),
            _ => None,
        })
}

/// `K/N` of `--shard`: the K-th (1-based) of N shares, 1 ≤ K ≤ N.
pub fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let bad = || {
        format!("--shard {text}: expected K/N, two integers with 1 ≤ K ≤ N (the K-th of N shares)")
    };
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n) = (
        k.trim().parse::<usize>().map_err(|_| bad())?,
        n.trim().parse::<usize>().map_err(|_| bad())?,
    );
    if n == 0 || k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// The K-th of N shares of `jobs` (1-based): the jobs whose place in the sweep, from 0, is
/// K − 1 modulo N. Dealt round-robin, so that each share gets runs of every method and
/// size; the N shares together are the sweep, each job in exactly one.
pub fn shard(jobs: &[Job], k: usize, n: usize) -> Vec<Job> {
    jobs.iter()
        .enumerate()
        .filter(|(i, _)| n > 0 && i % n == k.wrapping_sub(1))
        .map(|(_, j)| j.clone())
        .collect()
}

/// Whether `dir/status.json` says "complete".
pub fn is_complete(dir: &Path) -> bool {
    records::summary::check_status(dir).is_ok() && dir.join("summary.json").is_file()
}

/// Where the sweep into `out` keeps `job`'s scene file and run directory.
pub fn job_paths(job: &Job, out: &Path) -> (PathBuf, PathBuf) {
    (
        out.join("scenes").join(format!("{}.toml", job.name)),
        out.join("runs").join(&job.name),
    )
}

fn run_one(job: &Job, out: &Path, runner: &dyn Runner) -> JobResult {
    let method = scene_method(&job.toml);
    let (scene, run_dir) = job_paths(job, out);
    let result = |outcome| JobResult {
        name: job.name.clone(),
        method,
        run_dir: run_dir.clone(),
        outcome,
    };
    if is_complete(&run_dir) {
        return result(Outcome::AlreadyComplete);
    }
    let log = out.join("logs").join(format!("{}.log", job.name));
    if let Err(e) = std::fs::write(&scene, &job.toml) {
        return result(Outcome::Failed(format!(
            "cannot write {}: {e}",
            scene.display()
        )));
    }
    match runner.run(&scene, &run_dir, &log) {
        Err(e) => result(Outcome::Failed(e)),
        Ok(()) if is_complete(&run_dir) => result(Outcome::Completed),
        Ok(()) => result(Outcome::Failed(format!(
            "the run exited without error but {} does not say \"complete\"",
            run_dir.join("status.json").display()
        ))),
    }
}

/// Run `jobs` with at most `parallel` at a time; results in the jobs' order whatever the
/// scheduling. `on_event` sees every start and finish.
pub fn sweep(
    jobs: &[Job],
    out: &Path,
    parallel: usize,
    runner: &dyn Runner,
    on_event: &mut dyn FnMut(&Event),
) -> Result<Vec<JobResult>, ReportError> {
    for sub in ["runs", "scenes", "logs"] {
        let d = out.join(sub);
        std::fs::create_dir_all(&d).map_err(|e| ReportError::Write { path: d, source: e })?;
    }
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<(usize, Option<JobResult>)>();
    let mut results: Vec<Option<JobResult>> = vec![None; jobs.len()];
    std::thread::scope(|s| {
        for _ in 0..parallel.clamp(1, jobs.len().max(1)) {
            let tx = tx.clone();
            let next = &next;
            s.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= jobs.len() {
                    break;
                }
                let _ = tx.send((i, None));
                let _ = tx.send((i, Some(run_one(&jobs[i], out, runner))));
            });
        }
        drop(tx);
        let mut done = 0;
        for (i, r) in rx {
            match r {
                None => on_event(&Event::Started {
                    name: jobs[i].name.clone(),
                }),
                Some(r) => {
                    done += 1;
                    on_event(&Event::Finished {
                        name: r.name.clone(),
                        outcome: r.outcome.clone(),
                        done,
                        total: jobs.len(),
                    });
                    results[i] = Some(r);
                }
            }
        }
    });
    Ok(results.into_iter().flatten().collect())
}

/// Report on the sweep: every complete run, and a note for each run that is not (and for a
/// method with no preset at all). Runs whose files cannot be read are noted, not fatal.
pub fn report_sweep(results: &[JobResult], out: &Path) -> Result<crate::Outputs, ReportError> {
    let mut runs = Vec::new();
    let mut notes = Vec::new();
    for r in results {
        let label = r.method.map_or("unknown method", |m| m.label());
        match &r.outcome {
            Outcome::Failed(why) => {
                notes.push(format!("{} ({label}) did not complete: {why}", r.name))
            }
            _ => match records::load_run(&r.run_dir) {
                // A deposit whose repose line cannot be fitted is noted, not fatal to the sweep.
                Ok(run) => match fit_run_repose(&run) {
                    Ok(_) => runs.push(run),
                    Err(e) => notes.push(format!("{} ({label}) left out: {e}", r.name)),
                },
                Err(e) => notes.push(format!("{} ({label}) could not be read: {e}", r.name)),
            },
        }
    }
    for m in [Method::Sph, Method::Dem] {
        if !results.iter().any(|r| r.method == Some(m)) {
            notes.push(format!("the sweep has no {} presets", m.label()));
        }
    }
    crate::write_report(&runs, &notes, &out.join("report"))
}
