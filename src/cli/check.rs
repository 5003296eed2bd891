//! `talus check SCENE.toml... [--set k=v]... [--json]`: validate scenes and say what each
//! run will cost, without running it: particles, time step, steps, peak memory and the
//! wall time at this build's measured rate on this machine ([`super::calibration`]), and
//! the limits `talus run` refuses without `--force`. Several scenes give one table.

use std::path::PathBuf;

use serde::Serialize;
use talus_sims::dem::DemScene;
use talus_sims::scene::limits::{available_memory_bytes, exceeded, human_bytes};
use talus_sims::scene::{CostEstimate, Method, SceneSource, SceneSpec};
use talus_sims::sph::SphScene;

use super::run::file_stem;
use super::throughput::measured;
use super::CliResult;

#[derive(clap::Args, Debug)]
#[command(after_help = "Example:
  talus check scenes/paper-dem-a0.55.toml scenes/quick-sph-a2.toml

Prints, per scene: the particle count, the time step dt [s], the wall speed u_r [m/s], the Midi
number I (Eq. 19) [-], the estimated steps and particle-steps to the end of the collapse, the
peak memory estimate [MiB] and the wall-time estimate from this build's measured rate on this
machine; for a DEM rotational resistance that decays ω, its rate gamma [1/s] and the contact
durations it takes to e-fold. Warnings (stderr) name the field of a valid but questionable or
over-limit choice. --json prints the same keys, in SI units, one object per scene.")]
pub struct Args {
    /// The scene files (TOML); several give one table.
    #[arg(required = true, num_args = 1..)]
    pub scenes: Vec<PathBuf>,
    /// Override a scene value by its dotted path (repeatable), as for `talus run`; applied
    /// to every scene.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Print one JSON object per scene (one line each) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `talus check --json`: the scene's identity, its [`CostEstimate`], the wall time it will
/// take and the limits it exceeds.
#[derive(Debug, Serialize)]
pub struct CheckReport {
    pub method: &'static str,
    pub scene: String,
    #[serde(flatten)]
    pub estimate: CostEstimate,
    /// Estimated particle-steps over the measured rate [s]; `None` when not calibrated.
    pub estimated_wall_seconds: Option<f64>,
    /// The measured rate behind it [particle-steps/s].
    pub calibrated_particle_steps_per_second: Option<f64>,
    /// Limits `talus run` refuses without `--force`, one sentence each.
    pub over_limits: Vec<String>,
    /// Method-specific derived quantities ([`SceneSpec::derived`]), e.g. the DEM rotational
    /// decay rate.
    #[serde(flatten)]
    pub derived: std::collections::BTreeMap<&'static str, f64>,
    /// Valid but questionable choices ([`SceneSpec::warnings`]).
    pub warnings: Vec<String>,
}

pub fn main(args: Args) -> CliResult {
    let mut reports = Vec::new();
    let mut failed = 0;
    let available = available_memory_bytes();
    let mut rates = None;
    for path in &args.scenes {
        match report(path, &args.sets, available, &mut rates) {
            Ok(r) => reports.push(r),
            Err(e) if args.scenes.len() == 1 => return Err(e),
            Err(e) => {
                talus_sims::note!("error: {e}");
                failed += 1;
            }
        }
    }
    if args.json {
        for r in &reports {
            println!("{}", serde_json::to_string(r)?);
        }
    } else if let [r] = &reports[..] {
        print_one(r);
    } else if !reports.is_empty() {
        print_table(&reports);
    }
    for r in &reports {
        for w in &r.warnings {
            match args.scenes.len() {
                1 => talus_sims::note!("warning: {w}"),
                _ => talus_sims::note!("warning: {}: {w}", r.scene),
            }
        }
    }
    match failed {
        0 => Ok(()),
        // Each error is printed above; say how many.
        n => Err(format!("{n} of {} scenes are invalid", args.scenes.len()).into()),
    }
}

fn report(
    path: &std::path::Path,
    sets: &[String],
    available: Option<u64>,
    rates: &mut Option<super::throughput::Throughput>,
) -> Result<CheckReport, Box<dyn std::error::Error>> {
    let source = SceneSource::read(path, sets)?;
    let method = source.method()?;
    let checked = dispatch(method, &source)?;
    let estimate = checked.estimate;
    let rate = rates.get_or_insert_with(measured).rate(method);
    Ok(CheckReport {
        method: method.as_str(),
        scene: checked.name.unwrap_or_else(|| file_stem(path)),
        estimated_wall_seconds: rate.map(|r| estimate.estimated_particle_steps / r),
        calibrated_particle_steps_per_second: rate,
        over_limits: exceeded(&estimate, available),
        derived: checked.derived.into_iter().collect(),
        warnings: checked.warnings,
        estimate,
    })
}

fn print_one(r: &CheckReport) {
    let e = &r.estimate;
    println!("{} ({}): valid", r.scene, r.method);
    println!("  particles                 {}", e.particles);
    println!("  dt                        {:.4e} s", e.dt_seconds);
    println!(
        "  wall speed u_r            {:.4e} m/s",
        e.wall_speed_m_per_s
    );
    println!("  Midi number I (Eq. 19)    {:.4e}", e.midi_number);
    println!("  estimated steps           {}", e.estimated_steps);
    println!(
        "  estimated particle-steps  {:.3e}",
        e.estimated_particle_steps
    );
    println!(
        "  peak memory (estimate)    {}",
        human_bytes(e.peak_memory_bytes)
    );
    println!("  wall time (estimate)      {}", wall_time(r));
    for (key, v) in &r.derived {
        println!("  {key:<40}  {v:.4e}");
    }
    for w in &r.over_limits {
        println!("  warning: {w}; talus run refuses it without --force");
    }
}

fn print_table(reports: &[CheckReport]) {
    let width = reports
        .iter()
        .map(|r| r.scene.len())
        .max()
        .unwrap_or(5)
        .max(5);
    println!(
        "{:<width$}  method  {:>9}  {:>10}  {:>12}  {:>15}  {:>11}  {:>14}",
        "scene", "particles", "dt [s]", "steps", "particle-steps", "memory", "wall time"
    );
    for r in reports {
        let e = &r.estimate;
        println!(
            "{:<width$}  {:<6}  {:>9}  {:>10.3e}  {:>12}  {:>15.3e}  {:>11}  {:>14}{}",
            r.scene,
            r.method,
            e.particles,
            e.dt_seconds,
            e.estimated_steps,
            e.estimated_particle_steps,
            human_bytes(e.peak_memory_bytes),
            wall_time(r),
            if r.over_limits.is_empty() {
                ""
            } else {
                "  (!)"
            }
        );
    }
    for r in reports {
        for w in &r.over_limits {
            println!("(!) {}: {w}; talus run refuses it without --force", r.scene);
        }
    }
}

/// The wall-time estimate as hours, minutes or seconds.
fn wall_time(r: &CheckReport) -> String {
    match r.estimated_wall_seconds {
        None => "not calibrated".into(),
        Some(s) if s >= 7200.0 => format!("{:.1} h", s / 3600.0),
        Some(s) if s >= 120.0 => format!("{:.1} min", s / 60.0),
        Some(s) => format!("{s:.1} s"),
    }
}

/// What `check` learns of a typed, validated scene.
pub(crate) struct Checked {
    name: Option<String>,
    estimate: CostEstimate,
    derived: Vec<(&'static str, f64)>,
    warnings: Vec<String>,
}

/// The one place that knows the scene types: one line per method. Validates `source`.
pub(crate) fn dispatch(
    method: Method,
    source: &SceneSource,
) -> Result<Checked, Box<dyn std::error::Error>> {
    match method {
        Method::Sph => check_as::<SphScene>(source),
        Method::Dem => check_as::<DemScene>(source),
    }
}

/// Type and validate `source` as `S`; its name, cost, derived quantities and warnings.
fn check_as<S: SceneSpec>(source: &SceneSource) -> Result<Checked, Box<dyn std::error::Error>> {
    let scene: S = source.scene()?;
    Ok(Checked {
        name: scene.header().name.clone(),
        estimate: scene.estimate(),
        derived: scene.derived(),
        warnings: scene.warnings(),
    })
}
