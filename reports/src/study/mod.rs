//! The accuracy–cost study behind `talus study accuracy`: what each digit of accuracy costs
//! in wall-clock seconds.
//!
//! [`plan`] turns a scene and the `--knob` grids into one-at-a-time points (each a list of
//! `--set` overrides); [`execute`] runs them through [`crate::sweep`] (isolated runs,
//! `jobs` at a time, complete runs skipped); [`analysis`] compares every point with the
//! most accurate one of its knob and with the Richardson extrapolate ([`richardson`]),
//! finds the Pareto front ([`pareto`]) and the cheapest point within tolerance, and tests
//! the paper's wall-speed claim; [`write`] writes `study.json`, `pareto.svg` ([`figure`])
//! and `index.html` ([`html`]).

pub mod analysis;
pub mod choices;
pub mod error;
pub mod figure;
pub mod html;
pub mod knob;
pub mod pareto;
pub mod plan;
pub mod richardson;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

pub use analysis::{analyse, Study, Tolerance};
pub use error::StudyError;
pub use knob::{parse_knob_arg, Knob};
pub use plan::Plan;

use crate::records::summary::read_summary;
use crate::sweep::{self, Event, Job, Outcome, Runner};

/// Runs one point: the scene file with `--set` overrides into `run_dir`, console to `log`.
pub trait PointRunner: Sync {
    fn run(&self, scene: &Path, sets: &[String], run_dir: &Path, log: &Path) -> Result<(), String>;
}

/// `sweep` writes each job's scene to `scenes/NAME.toml`; the name finds the point's sets.
struct WithSets<'a> {
    sets: HashMap<String, Vec<String>>,
    inner: &'a dyn PointRunner,
}

impl Runner for WithSets<'_> {
    fn run(&self, scene: &Path, run_dir: &Path, log: &Path) -> Result<(), String> {
        let name = scene
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let sets = self.sets.get(&name).map_or(&[][..], Vec::as_slice);
        self.inner.run(scene, sets, run_dir, log)
    }
}

/// Run every point into `out/runs/NAME` (`parallel` at a time, complete runs
/// skipped) and read back each summary, `Err(reason)` where a point did not complete.
pub fn execute(
    points: &[plan::Point],
    scene_text: &str,
    out: &Path,
    parallel: usize,
    runner: &dyn PointRunner,
    on_event: &mut dyn FnMut(&Event),
) -> Result<Vec<Result<crate::records::Summary, String>>, StudyError> {
    let jobs: Vec<Job> = points
        .iter()
        .map(|p| Job {
            name: p.name.clone(),
            toml: scene_text.to_string(),
        })
        .collect();
    let adapter = WithSets {
        sets: points
            .iter()
            .map(|p| (p.name.clone(), p.sets.clone()))
            .collect(),
        inner: runner,
    };
    let results = sweep::sweep(&jobs, out, parallel, &adapter, on_event)?;
    Ok(results
        .iter()
        .map(|r| match &r.outcome {
            Outcome::Failed(why) => Err(why.clone()),
            _ => read_summary(&r.run_dir).map_err(|e| e.to_string()),
        })
        .collect())
}

/// The files [`write`] made.
#[derive(Debug, Clone)]
pub struct StudyOutputs {
    pub study_json: PathBuf,
    pub pareto_svg: PathBuf,
    pub index_html: PathBuf,
}

/// Write `text` to `out/name` (making `out`), returning the path.
pub(crate) fn put(out: &Path, name: &str, text: String) -> Result<PathBuf, StudyError> {
    std::fs::create_dir_all(out).map_err(|source| StudyError::Write {
        path: out.to_path_buf(),
        source,
    })?;
    let path = out.join(name);
    std::fs::write(&path, text).map_err(|source| StudyError::Write {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

/// Write `study.json`, `pareto.svg` and `index.html` into `out`.
pub fn write(study: &Study, out: &Path) -> Result<StudyOutputs, StudyError> {
    let json = serde_json::to_string_pretty(study).expect("a study serialises") + "\n";
    let svg = figure::render(study)?;
    Ok(StudyOutputs {
        study_json: put(out, "study.json", json)?,
        index_html: put(out, "index.html", html::render(study, &svg))?,
        pareto_svg: put(out, "pareto.svg", svg)?,
    })
}

/// `h_f=2%,r_f=0.02,alpha_r=0.5` (any subset; `%` or a fraction for h_f and r_f, degrees for
/// α_r); the rest keep their defaults (2 %, 2 %, 0.5°).
pub fn parse_tolerance(arg: &str) -> Result<Tolerance, StudyError> {
    let err = |why: String| StudyError::Tolerance {
        arg: arg.to_string(),
        why,
    };
    let mut t = Tolerance::default();
    for part in arg.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (key, val) = part.split_once('=').ok_or_else(|| {
            err(format!(
                "`{part}`: expected KEY=VALUE with KEY one of h_f, r_f, alpha_r"
            ))
        })?;
        let (num, pct) = match val.trim().strip_suffix('%') {
            Some(n) => (n, true),
            None => (val.trim(), false),
        };
        let x: f64 = num
            .trim()
            .parse()
            .map_err(|_| err(format!("`{val}` is not a number")))?;
        if !(x.is_finite() && x > 0.0) {
            return Err(err(format!("{key} = {val}: must be a finite number > 0")));
        }
        let frac = if pct { x / 100.0 } else { x };
        match key.trim() {
            "h_f" => t.h_f_rel = frac,
            "r_f" => t.r_f_rel = frac,
            "alpha_r" if !pct => t.alpha_r_deg = x,
            "alpha_r" => return Err(err("alpha_r is in degrees, not %".into())),
            k => {
                return Err(err(format!(
                    "unknown key `{k}`: expected h_f, r_f or alpha_r"
                )))
            }
        }
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerance_parses_percent_fraction_and_degrees() {
        let t = parse_tolerance("h_f=1%, r_f=0.05,alpha_r=1").unwrap();
        assert_eq!((t.h_f_rel, t.r_f_rel, t.alpha_r_deg), (0.01, 0.05, 1.0));
        assert_eq!(parse_tolerance("").unwrap(), Tolerance::default());
        for bad in ["h=1", "h_f=-1", "alpha_r=2%", "r_f"] {
            assert!(parse_tolerance(bad).is_err(), "{bad}");
        }
    }
}
