//! Writing a report directory: `report.json`, `figures/*.svg`, `index.html`.

use std::path::{Path, PathBuf};

use crate::error::ReportError;
use crate::figures::{self, Figure};
use crate::records::{self, Run};
use crate::report::{self, Report};

/// What was written.
#[derive(Debug, Clone)]
pub struct Outputs {
    pub report_json: PathBuf,
    pub index_html: PathBuf,
    pub figures: Vec<PathBuf>,
    pub report: Report,
}

fn write(path: &Path, text: &str) -> Result<(), ReportError> {
    std::fs::write(path, text).map_err(|e| ReportError::Write {
        path: path.to_path_buf(),
        source: e,
    })
}

/// A run directory (docs/run-directory.md: status.json, summary.json or scene.toml) is never
/// a report's output: its summary and figures would mix with the run's files.
fn refuse_run_directory(out: &Path) -> Result<(), ReportError> {
    for file in ["status.json", "summary.json", "scene.toml"] {
        if out.join(file).is_file() {
            return Err(ReportError::OutIsRun {
                out: out.to_path_buf(),
                file: file.into(),
                suggest: out.join("report"),
            });
        }
    }
    Ok(())
}

/// Build the report and figures in memory (no files written).
pub fn assemble(runs: &[Run], notes: &[String]) -> Result<(Report, Vec<Figure>), ReportError> {
    let report = report::build(runs, notes)?;
    let figs = figures::all(&report, runs)?;
    Ok((report, figs))
}

/// Report on already loaded runs (possibly none) into `out`.
pub fn write_report(runs: &[Run], notes: &[String], out: &Path) -> Result<Outputs, ReportError> {
    refuse_run_directory(out)?;
    let (report, figs) = assemble(runs, notes)?;
    let fig_dir = out.join("figures");
    std::fs::create_dir_all(&fig_dir).map_err(|e| ReportError::Write {
        path: fig_dir.clone(),
        source: e,
    })?;
    let mut written = Vec::new();
    for f in &figs {
        if let Some(svg) = &f.svg {
            let p = fig_dir.join(format!("{}.svg", f.id));
            write(&p, svg)?;
            written.push(p);
        }
    }
    let json = serde_json::json!({ "report": &report, "figures": &figs });
    let report_json = out.join("report.json");
    write(
        &report_json,
        &(serde_json::to_string_pretty(&json).expect("report serialises") + "\n"),
    )?;
    let index_html = out.join("index.html");
    write(&index_html, &crate::html::render(&report, &figs))?;
    Ok(Outputs {
        report_json,
        index_html,
        figures: written,
        report,
    })
}

/// `talus report RUN_DIR... --out DIR`: load every run (refusing incomplete ones) and report.
pub fn report_dirs(dirs: &[PathBuf], out: &Path) -> Result<Outputs, ReportError> {
    let runs = records::load_runs(dirs)?;
    write_report(&runs, &[], out)
}
