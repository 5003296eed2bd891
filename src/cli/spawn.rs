//! Running scenes as separate `talus run` processes, shared by `reproduce` and `study`:
//! each run is isolated (a crash or a physics failure ends only its own process), and its
//! output goes to a log file.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use talus_reports::sweep::{Event, Outcome};

/// Spawns this same binary: `talus run SCENE [--set …]… --out RUN_DIR --quiet --threads T`.
pub struct TalusProcess {
    pub exe: PathBuf,
    pub threads: usize,
}

impl TalusProcess {
    /// This executable, with (available cores / `jobs`) threads per run, at least 1.
    pub fn for_jobs(jobs: usize) -> std::io::Result<Self> {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        Ok(Self {
            exe: std::env::current_exe()?,
            threads: (cores / jobs.max(1)).max(1),
        })
    }

    /// Run one scene to completion; `Err` says why, from the run's `error: …` line. A run
    /// directory left with checkpoints by an interrupted or killed run is resumed
    /// (`talus run --resume`); if the resume is refused (e.g. the scene changed since), the
    /// scene is run afresh.
    pub fn run(
        &self,
        scene: &Path,
        sets: &[String],
        run_dir: &Path,
        log: &Path,
    ) -> Result<(), String> {
        let has_checkpoints = std::fs::read_dir(run_dir.join("checkpoints"))
            .map(|mut d| d.next().is_some())
            .unwrap_or(false);
        if has_checkpoints {
            let mut cmd = Command::new(&self.exe);
            cmd.arg("run").arg("--resume").arg(run_dir);
            if self.spawn(cmd, log).is_ok() {
                return Ok(());
            }
        }
        let mut cmd = Command::new(&self.exe);
        cmd.arg("run").arg(scene).arg("--out").arg(run_dir);
        for s in sets {
            cmd.arg("--set").arg(s);
        }
        self.spawn(cmd, log)
    }

    /// Start `cmd` (+ `--quiet --threads T`) with its output in `log` and wait for it.
    fn spawn(&self, mut cmd: Command, log: &Path) -> Result<(), String> {
        let file = std::fs::File::create(log)
            .map_err(|e| format!("cannot create {}: {e}", log.display()))?;
        let err = file.try_clone().map_err(|e| e.to_string())?;
        let status = cmd
            .arg("--quiet")
            .arg("--threads")
            .arg(self.threads.to_string())
            .stdin(Stdio::null())
            .stdout(file)
            .stderr(err)
            .status()
            .map_err(|e| format!("cannot start {}: {e}", self.exe.display()))?;
        if status.success() {
            return Ok(());
        }
        let text = std::fs::read_to_string(log).unwrap_or_default();
        // The `error: …` line says why (e.g. a physics failure); else the last line.
        let lines = || text.lines().rev().map(str::trim).filter(|l| !l.is_empty());
        let last = lines()
            .find(|l| l.starts_with("error"))
            .or_else(|| lines().next())
            .unwrap_or("no output");
        Err(format!(
            "`talus run` exited with {status}: {last} (log: {})",
            log.display()
        ))
    }
}

/// One progress line per sweep event, on stderr.
pub fn print_event(e: &Event) {
    match e {
        Event::Started { name } => eprintln!("  started  {name}"),
        Event::Finished {
            name,
            outcome,
            done,
            total,
        } => {
            let what = match outcome {
                Outcome::AlreadyComplete => "already complete, skipped".to_string(),
                Outcome::Completed => "complete".to_string(),
                Outcome::Failed(why) => format!("FAILED: {why}"),
            };
            eprintln!("  [{done}/{total}] {name}: {what}");
        }
    }
}
