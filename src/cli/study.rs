//! `talus study accuracy --scene SCENE.toml --out DIR [--knob NAME=v1,v2,...]...
//! [--tolerance h_f=2%,r_f=2%,alpha_r=0.5] [--jobs N]`: what each digit of accuracy costs;
//! `talus study choices --scene SCENE.toml --out DIR --choice KEY=v1,v2,... [--set KEY=V]...
//! [--jobs N]`: what each value of an open modelling choice does to the deposit.
//! Each point is a separate `talus run SCENE --set ... --out DIR/runs/NAME` process, `--jobs`
//! at a time; points whose status.json says "complete" are skipped, so a study resumes.

use std::path::{Path, PathBuf};

use talus_reports::study::{self, PointRunner};

use talus_sims::scene::reference::reference;
use talus_sims::scene::{Method, SceneSource};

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
    /// Run the scene once for each value of the modelling choices it leaves open (any scene
    /// key, one choice at a time) and write choices.json and choices.md: each value's
    /// deposit, its difference from the scene's own run, and its cost.
    Choices(ChoicesArgs),
}

#[derive(clap::Args, Debug)]
pub struct ChoicesArgs {
    /// The scene (its own values are the `base` run).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: PathBuf,
    /// Output directory: runs/, scenes/, logs/, choices.json, choices.md.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// A scene key and the values to try, repeatable, e.g. numerics.viscosity_alpha=0.1,0.5
    /// or numerics.wall_stress=geostatic,evolving (values as `talus run --set` takes them).
    #[arg(long = "choice", value_name = "KEY=v1,v2,...", required = true)]
    pub choices: Vec<String>,
    /// A scene override for every run, the base included (as `talus run --set`), repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Runs at a time; each gets (available cores / N) threads, at least 1.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub jobs: u32,
}

#[derive(clap::Args, Debug)]
pub struct AccuracyArgs {
    /// The scene to study (its own settings are always one point, `base`).
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: PathBuf,
    /// Output directory: runs/, scenes/, logs/, study.json, pareto.svg, index.html.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// A knob and its values, repeatable: resolution=Δx or grain diameter [m] (the wall
    /// keeps the scene's speed), wall_speed=Midi numbers, stiffness=scale factors,
    /// dt_factor=time-step factors.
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
fn validate_points(points: &[study::plan::Point], text: &str, scene: &Path) -> CliResult {
    let errors: Vec<String> = points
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
        points.len(),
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

/// Validate every point, then run them `jobs` at a time into `out/runs/NAME`, after a
/// line that says what (`what`, then `notes`); one summary or failure per point.
fn run_points(
    points: &[study::plan::Point],
    text: &str,
    scene: &Path,
    out: &Path,
    jobs: u32,
    what: &str,
    notes: &[String],
) -> Result<Vec<Result<talus_reports::records::Summary, String>>, Box<dyn std::error::Error>> {
    validate_points(points, text, scene)?;
    let parallel = jobs as usize;
    let runner = ProcessRunner(TalusProcess::for_jobs(parallel)?);
    talus_sims::note!(
        "study: {what} of {}, {parallel} at a time, {} threads each, into {}",
        scene.display(),
        runner.0.threads,
        out.join("runs").display()
    );
    for n in notes {
        talus_sims::note!("{n}");
    }
    Ok(study::execute(
        points,
        text,
        out,
        parallel,
        &runner,
        &mut print_event,
    )?)
}

pub fn main(args: Args) -> CliResult {
    match args.study {
        Kind::Accuracy(a) => accuracy(a),
        Kind::Choices(a) => choices(a),
    }
}

fn accuracy(a: AccuracyArgs) -> CliResult {
    let text = std::fs::read_to_string(&a.scene)
        .map_err(|e| format!("{}: cannot read: {e}", a.scene.display()))?;
    let requested = a
        .knobs
        .iter()
        .map(|k| study::parse_knob_arg(k))
        .collect::<Result<Vec<_>, _>>()?;
    let tolerance = study::parse_tolerance(&a.tolerance)?;
    let plan = study::Plan::new(&text, &a.scene, &requested)?;
    let what = format!("{} points ({} knobs)", plan.points.len(), plan.sweeps.len());
    let notes: Vec<String> = plan.notes.iter().map(|n| format!("  note: {n}")).collect();
    let runs = run_points(&plan.points, &text, &a.scene, &a.out, a.jobs, &what, &notes)?;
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

/// The value a scene of `method` has when it leaves `key` out, from the scene reference
/// (`talus scene --reference`): `None` for a required key or an optional one left unset.
fn default_of(method: Method, key: &str) -> Option<toml::Value> {
    let doc = reference(method).into_iter().find(|d| d.key == key)?;
    format!("v = {}", doc.default)
        .parse::<toml::Table>()
        .ok()?
        .remove("v")
}

fn choices(a: ChoicesArgs) -> CliResult {
    let text = std::fs::read_to_string(&a.scene)
        .map_err(|e| format!("{}: cannot read: {e}", a.scene.display()))?;
    let source = SceneSource::from_text(&a.scene, text.clone(), &a.sets)?;
    let method = source.method()?;
    let choices = a
        .choices
        .iter()
        .map(|c| study::choices::parse_choice_arg(c))
        .collect::<Result<Vec<_>, _>>()?;
    let plan = study::choices::ChoicePlan::new(source.table(), &a.sets, &choices, &|k| {
        default_of(method, k)
    });
    let what = format!("{} runs ({} choices)", plan.points.len(), choices.len());
    let runs = run_points(&plan.points, &text, &a.scene, &a.out, a.jobs, &what, &[])?;
    let failed = runs.iter().filter(|r| r.is_err()).count();
    let name = a
        .scene
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    let mut command = format!("talus study choices --scene {}", a.scene.display());
    for s in &a.sets {
        command += &format!(" --set {s}");
    }
    for c in &a.choices {
        command += &format!(" --choice {c}");
    }
    command += &format!(" --out {}", a.out.display());
    let s = study::choices::analyse(&name, &command, &plan, &runs);
    let md = study::choices::write(&s, &a.out)?;
    print!("{}", study::choices::markdown(&s));
    if failed > 0 {
        return Err(format!(
            "{failed} of {} runs did not complete (marked in {})",
            runs.len(),
            md.display()
        )
        .into());
    }
    Ok(())
}
