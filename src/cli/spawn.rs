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
    /// directory left with checkpoints by an interrupted or killed run of this same scene
    /// (its scene.toml is the scene as this sweep would run it) is resumed (`talus run
    /// --resume`); otherwise, or if the resume fails, the scene is run afresh.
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
        if has_checkpoints && same_scene(scene, sets, run_dir) {
            let mut cmd = Command::new(&self.exe);
            cmd.arg("run").arg("--resume").arg(run_dir);
            if self.spawn(cmd, log).is_ok() {
                return Ok(());
            }
        }
        let mut cmd = Command::new(&self.exe);
        // Not complete and not resumable: this point starts again (`--force` replaces what
        // an earlier attempt left).
        cmd.arg("run")
            .arg(scene)
            .arg("--out")
            .arg(run_dir)
            .arg("--force");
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
        Event::Started { name } => talus_sims::note!("  started  {name}"),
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
            talus_sims::note!("  [{done}/{total}] {name}: {what}");
        }
    }
}

/// Whether `run_dir/scene.toml` is `scene` with `sets` as `talus run` would store it: a
/// checkpoint of an older version of the scene must not be finished in its place.
pub fn same_scene(scene: &Path, sets: &[String], run_dir: &Path) -> bool {
    use talus_sims::scene::{Method, SceneSource};
    let Ok(stored) = std::fs::read_to_string(run_dir.join("scene.toml")) else {
        return false;
    };
    let Ok(source) = SceneSource::read(scene, sets) else {
        return false;
    };
    let text = match source.method() {
        Ok(Method::Sph) => source
            .scene::<talus_sims::sph::SphScene>()
            .map(|s| talus_sims::runner::scene_text(&s)),
        Ok(Method::Dem) => source
            .scene::<talus_sims::dem::DemScene>()
            .map(|s| talus_sims::runner::scene_text(&s)),
        Err(_) => return false,
    };
    text.is_ok_and(|t| t == stored)
}

#[cfg(test)]
mod tests {
    use super::same_scene;
    use std::path::PathBuf;

    /// The run directory's scene.toml is recognised as the scene (with its --set values)
    /// exactly when it is that scene as `talus run` stores it.
    #[test]
    fn only_the_same_scene_is_resumed() {
        let scene =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/quick-sph-release-a2.toml");
        let dir = std::env::temp_dir().join(format!("talus-same-scene-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let sets = vec!["stop.max_steps=5".to_string()];
        let s: talus_sims::sph::SphScene = talus_sims::scene::SceneSource::read(&scene, &sets)
            .unwrap()
            .scene()
            .unwrap();
        std::fs::write(dir.join("scene.toml"), talus_sims::runner::scene_text(&s)).unwrap();
        assert!(same_scene(&scene, &sets, &dir));
        assert!(!same_scene(&scene, &["stop.max_steps=6".to_string()], &dir));
        assert!(!same_scene(&scene, &[], &dir));
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(
            !same_scene(&scene, &sets, &dir),
            "no scene.toml: not the same run"
        );
    }
}
