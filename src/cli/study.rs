//! `talus study accuracy --scene SCENE.toml --out DIR [--knob NAME=v1,v2,...]...
//! [--tolerance h_f=2%,r_f=2%,alpha_r=0.5] [--jobs N]`: what each digit of accuracy costs.
//! Each point is a separate `talus run SCENE --set ... --out DIR/runs/NAME` process, `--jobs`
//! at a time; points whose status.json says "complete" are skipped, so a study resumes.

use std::path::{Path, PathBuf};

use talus_reports::study::{self, PointRunner};

use talus_sims::scene::SceneSource;

use super::check::dispatch;
use super::spawn::{print_event, TalusProcess};
use super::CliResult;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub study: Kind,
}

#[derive(clap::Subcommand, Debug)]
pub enum Kind {
    /// Sweep resolution, wall speed, stiffness and time step one at a time around a scene and
    /// write study.json, pareto.svg and index.html: error against wall-clock seconds.
    Accuracy(AccuracyArgs),
}

#[derive(clap::Args, Debug)]
pub struct AccuracyArgs {
    /// The scene to study (its own settings are always one point, `base`).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: PathBuf,
    /// Output directory: runs/, scenes/, logs/, study.json, pareto.svg, index.html.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// A knob and its values, repeatable: resolution=Δx or grain diameter [m],
    /// wall_speed=Midi numbers, stiffness=scale factors, dt_factor=time-step factors.
    /// Without any, every knob on its default grid around the scene.
    #[arg(long = "knob", value_name = "NAME=v1,v2,...")]
    pub knobs: Vec<String>,
    /// Tolerance for "within tolerance": h_f and r_f relative (% or fraction), α_r in degrees.
    #[arg(
        long,
        value_name = "h_f=2%,r_f=2%,alpha_r=0.5",
        default_value = "h_f=2%,r_f=2%,alpha_r=0.5"
    )]
    pub tolerance: String,
    /// Runs at a time; each gets (available cores / N) threads, at least 1.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub jobs: u32,
}

/// Every point's scene validated before any run (the base may take hours): all the
/// invalid ones are named at once.
fn validate_points(plan: &study::Plan, text: &str, scene: &Path) -> CliResult {
    let errors: Vec<String> = plan
        .points
        .iter()
        .filter_map(|p| {
            let source = SceneSource::from_text(scene, text.to_string(), &p.sets);
            let checked = source
                .map_err(|e| e.into())
                .and_then(|s| dispatch(s.method()?, &s));
            checked.err().map(|e| format!("point {}: {e}", p.name))
        })
        .collect();
    if errors.is_empty() {
        return Ok(());
    }
    Err(format!(
        "{} of {} study points are invalid, nothing was run:\n  {}",
        errors.len(),
        plan.points.len(),
        errors.join("\n  ")
    )
    .into())
}

/// Each study point is a [`TalusProcess`] run with the point's `--set`s.
struct ProcessRunner(TalusProcess);

impl PointRunner for ProcessRunner {
    fn run(&self, scene: &Path, sets: &[String], run_dir: &Path, log: &Path) -> Result<(), String> {
        self.0.run(scene, sets, run_dir, log)
    }
}

pub fn main(args: Args) -> CliResult {
    let Kind::Accuracy(a) = args.study;
    let text = std::fs::read_to_string(&a.scene)
        .map_err(|e| format!("{}: cannot read: {e}", a.scene.display()))?;
    let requested = a
        .knobs
        .iter()
        .map(|k| study::parse_knob_arg(k))
        .collect::<Result<Vec<_>, _>>()?;
    let tolerance = study::parse_tolerance(&a.tolerance)?;
    let plan = study::Plan::new(&text, &a.scene, &requested)?;
    validate_points(&plan, &text, &a.scene)?;
    let parallel = a.jobs as usize;
    let runner = ProcessRunner(TalusProcess::for_jobs(parallel)?);
    talus_sims::note!(
        "study: {} points ({} knobs) of {}, {parallel} at a time, {} threads each, into {}",
        plan.points.len(),
        plan.sweeps.len(),
        a.scene.display(),
        runner.0.threads,
        a.out.join("runs").display()
    );
    for n in &plan.notes {
        talus_sims::note!("  note: {n}");
    }
    let runs = study::execute(&plan, &text, &a.out, parallel, &runner, &mut print_event)?;
    let failed = runs.iter().filter(|r| r.is_err()).count();
    if failed == runs.len() {
        let why = runs
            .iter()
            .find_map(|r| r.as_ref().err())
            .cloned()
            .unwrap_or_default();
        return Err(Box::new(study::StudyError::NothingCompleted(why)));
    }
    let name = a
        .scene
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    let s = study::analyse(&name, &plan, &runs, tolerance);
    let o = study::write(&s, &a.out)?;
    match &s.cheapest_within_tolerance {
        Some(p) => talus_sims::note!("cheapest within tolerance: {p}"),
        None => talus_sims::note!("no point is within tolerance"),
    }
    talus_sims::note!("wall speed: {}", s.wall_speed_claim.sentence);
    println!("{}", o.index_html.display());
    if failed > 0 {
        return Err(format!(
            "{failed} of {} points did not complete (marked in {})",
            runs.len(),
            o.index_html.display()
        )
        .into());
    }
    Ok(())
}
