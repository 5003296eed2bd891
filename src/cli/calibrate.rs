//! `talus calibrate rotation --scene BASE --aspect A… --out DIR [--jobs N]`: find the DEM
//! rotational resistance whose release (dynamic) collapses run out as far as Lube et al. 2004's
//! columns, (r_∞ − r_i)/r_i = 1.24 a (a ≤ 1.7) or 1.6 a^(1/2), as the paper calibrated its
//! factor (§2.2.2). One parameter, searched on a log scale: a coarse scan, then argmin's Brent
//! method inside the bracket it finds. Every run is a `talus run` process in DIR/runs, so an
//! interrupted calibration started again reuses what was done and resumes what was not.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use argmin::core::{CostFunction, Executor};
use argmin::solver::brent::BrentOpt;
use talus_reports::calibration::{self, Evaluation, Run};
use talus_sims::dem::{DemScene, RotationalResistance};
use talus_sims::scene::SceneSource;

use super::spawn::{same_scene, TalusProcess};
use super::CliResult;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub what: What,
}

#[derive(clap::Subcommand, Debug)]
pub enum What {
    /// Calibrate `effects.rotational_resistance` against Lube et al. 2004's runouts.
    ///
    /// Example: talus calibrate rotation --scene scenes/quick-dem-a0.55.toml --aspect 0.55
    /// --aspect 1 --aspect 2 --out out/calibrate --jobs 2. Writes DIR/calibration.json (the
    /// best parameter, its interval and every evaluation: parameter, a, (r_f − r_i)/r_i,
    /// h_f/r_i, α_r [°], seconds) and DIR/calibration.svg.
    Rotation(RotationArgs),
}

/// The model whose one parameter is calibrated.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq)]
pub enum Model {
    /// `angular_velocity_decay`: the rate γ [1/s].
    AngularVelocityDecay,
    /// `rolling_friction`: the coefficient μ_r [-].
    RollingFriction,
    /// `rolling_friction` with `decay_rate_per_s`: the rate γ [1/s] of the decay on top of
    /// the base scene's rolling friction, whose μ_r stays fixed.
    RollingFrictionDecay,
    /// `rolling_spring_dashpot` (its stiffness and damping at their defaults): the
    /// coefficient μ_r [-].
    RollingSpringDashpot,
}

impl Model {
    /// The model at parameter `p`; `mu_r` is the fixed coefficient of
    /// [`Model::RollingFrictionDecay`].
    fn resistance(self, p: f64, mu_r: f64) -> RotationalResistance {
        match self {
            Model::AngularVelocityDecay => RotationalResistance::AngularVelocityDecay {
                rate_per_s: Some(p),
                factor: None,
                reference_dt_s: None,
            },
            Model::RollingFriction => RotationalResistance::RollingFriction {
                coefficient: p,
                decay_rate_per_s: None,
            },
            Model::RollingFrictionDecay => RotationalResistance::RollingFriction {
                coefficient: mu_r,
                decay_rate_per_s: Some(p),
            },
            Model::RollingSpringDashpot => RotationalResistance::RollingSpringDashpot {
                coefficient: p,
                stiffness_ratio: 1.0,
                damping_ratio: 1.0,
            },
        }
    }

    fn name(self) -> &'static str {
        match self {
            Model::AngularVelocityDecay => "angular_velocity_decay",
            Model::RollingFriction => "rolling_friction",
            Model::RollingFrictionDecay => "rolling_friction_decay",
            Model::RollingSpringDashpot => "rolling_spring_dashpot",
        }
    }

    fn parameter_desc(self) -> &'static str {
        match self {
            Model::AngularVelocityDecay | Model::RollingFrictionDecay => "γ [1/s]",
            Model::RollingFriction | Model::RollingSpringDashpot => "μ_r",
        }
    }

    /// The default search range of the parameter.
    fn range(self) -> (f64, f64) {
        match self {
            Model::AngularVelocityDecay | Model::RollingFrictionDecay => (1e2, 1e6),
            Model::RollingFriction | Model::RollingSpringDashpot => (0.02, 0.5),
        }
    }
}

#[derive(clap::Args, Debug)]
pub struct RotationArgs {
    /// The DEM scene the release collapses are made of (its grains, contacts and packing);
    /// each run sets geometry.aspect_ratio, wall.motion = "release" and the model.
    #[arg(long, value_name = "BASE")]
    pub scene: PathBuf,
    /// An aspect ratio a = h_i/r_i to collapse (repeatable; at least one).
    #[arg(long = "aspect", value_name = "A", required = true)]
    pub aspects: Vec<f64>,
    /// Output directory: runs/, logs/, calibration.json, calibration.svg.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Runs at a time; each gets (available cores / N) threads, at least 1.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub jobs: u32,
    /// The rotational-resistance model to calibrate.
    #[arg(long, value_enum, default_value = "rolling-friction")]
    pub model: Model,
    /// Lower end of the search range (default: 1e2 1/s for γ, 0.02 for μ_r).
    #[arg(long)]
    pub min: Option<f64>,
    /// Upper end of the search range (default: 1e6 1/s for γ, 0.5 for μ_r).
    #[arg(long)]
    pub max: Option<f64>,
    /// Points of the coarse log-spaced scan before Brent's method (at least 3).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(3..=50))]
    pub scan: u32,
    /// Brent iterations after the scan.
    #[arg(long, default_value_t = 6, value_parser = clap::value_parser!(u64).range(0..=100))]
    pub iterations: u64,
    /// Extra overrides of the base scene, as for `talus run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

pub fn main(args: Args) -> CliResult {
    match args.what {
        What::Rotation(a) => rotation(a),
    }
}

/// `calibration.json`.
#[derive(Debug, serde::Serialize)]
struct Report<'a> {
    model: &'static str,
    parameter: &'static str,
    /// The fixed rolling-friction coefficient under a calibrated decay.
    #[serde(skip_serializing_if = "Option::is_none")]
    rolling_friction_coefficient: Option<f64>,
    base_scene: String,
    /// The best evaluated parameter and its misfit.
    best: f64,
    best_misfit: f64,
    /// Where the misfit is within n_a × 0.02² of the best (RMS runout 2 % of Lube's).
    interval: (f64, f64),
    interval_rule: &'static str,
    /// "complete" or "running" (written after every evaluation).
    status: &'static str,
    evaluations: &'a [Evaluation],
}

fn rotation(args: RotationArgs) -> CliResult {
    let base: DemScene = SceneSource::read(&args.scene, &args.sets)?.scene()?;
    for &a in &args.aspects {
        if !(a > 0.0 && a <= 20.0) {
            return Err(format!("--aspect {a}: expected an aspect ratio in (0, 20]").into());
        }
    }
    let (lo, hi) = args.model.range();
    let (lo, hi) = (args.min.unwrap_or(lo), args.max.unwrap_or(hi));
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(format!("--min {lo} --max {hi}: expected 0 < min < max").into());
    }
    // Every run pours with the base's own pour model, so that the parameter changes the
    // collapse only and each aspect ratio is poured once.
    let pour = base
        .packing
        .rotational_resistance
        .unwrap_or(base.effects.rotational_resistance);
    let mu_r = match (args.model, base.effects.rotational_resistance) {
        (_, RotationalResistance::RollingFriction { coefficient, .. }) => coefficient,
        (Model::RollingFrictionDecay, _) => {
            return Err(format!(
                "--model rolling-friction-decay: {} has no rolling friction to add the decay to \
                 (set effects.rotational_resistance = {{ model = \"rolling_friction\", coefficient = MU }}, \
                 or --set it)",
                args.scene.display()
            )
            .into())
        }
        _ => 0.0,
    };
    let ctx = Ctx {
        scene: args.scene.clone(),
        sets: args.sets.clone(),
        pour_set: format!("packing.rotational_resistance={}", inline_toml(&pour)?),
        aspects: args.aspects.clone(),
        model: args.model,
        mu_r,
        out: args.out.clone(),
        process: TalusProcess::for_jobs(args.jobs as usize)?,
        jobs: args.jobs as usize,
        evals: Mutex::new(Vec::new()),
    };
    std::fs::create_dir_all(args.out.join("logs"))?;
    talus_sims::note!(
        "calibrating {} ({}) on {} with a = {:?}, range [{lo:.4e}, {hi:.4e}]",
        args.model.name(),
        args.model.parameter_desc(),
        args.scene.display(),
        args.aspects
    );
    // Coarse scan in log p; then Brent inside the scan's best bracket.
    let (llo, lhi) = (lo.ln(), hi.ln());
    let n = args.scan as usize;
    let xs: Vec<f64> = (0..n)
        .map(|k| llo + (lhi - llo) * k as f64 / (n - 1) as f64)
        .collect();
    let mut best = (f64::INFINITY, 0usize);
    for (k, &x) in xs.iter().enumerate() {
        let m = ctx.evaluate(x).map_err(|e| e.to_string())?;
        if m < best.0 {
            best = (m, k);
        }
    }
    let (b_lo, b_hi) = (xs[best.1.saturating_sub(1)], xs[(best.1 + 1).min(n - 1)]);
    if args.iterations > 0 {
        let solver = BrentOpt::new(b_lo, b_hi).set_tolerance(1e-3, 1e-2);
        Executor::new(&ctx, solver)
            .configure(|s| s.max_iters(args.iterations))
            .run()
            .map_err(|e| format!("Brent's method failed: {e}"))?;
    }
    let evals = ctx.evals.lock().map_err(|_| "evaluation log poisoned")?;
    let report = report(&ctx, &evals, "complete").map_err(|e| e.to_string())?;
    talus_sims::note!(
        "best {} = {:.4e} (misfit {:.3e}); interval [{:.4e}, {:.4e}]; {}",
        args.model.parameter_desc(),
        report.best,
        report.best_misfit,
        report.interval.0,
        report.interval.1,
        args.out.join("calibration.json").display()
    );
    Ok(())
}

struct Ctx {
    scene: PathBuf,
    sets: Vec<String>,
    pour_set: String,
    aspects: Vec<f64>,
    model: Model,
    /// The fixed μ_r of [`Model::RollingFrictionDecay`] (the base scene's).
    mu_r: f64,
    out: PathBuf,
    process: TalusProcess,
    jobs: usize,
    evals: Mutex<Vec<Evaluation>>,
}

impl CostFunction for &Ctx {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, argmin::core::Error> {
        self.evaluate(*x)
            .map_err(|e| argmin::core::Error::msg(e.to_string()))
    }
}

impl Ctx {
    /// The misfit at p = e^x (p rounded to 4 significant digits, so that the run directories
    /// a restarted calibration looks for are the same); one progress line.
    fn evaluate(&self, x: f64) -> Result<f64, Box<dyn std::error::Error + Send + Sync>> {
        let p: f64 = format!("{:.3e}", x.exp()).parse()?;
        if let Some(e) = self
            .evals
            .lock()
            .map_err(|_| "poisoned")?
            .iter()
            .find(|e| e.parameter == p)
        {
            return Ok(e.misfit);
        }
        let started = std::time::Instant::now();
        let results: Vec<Result<Run, String>> = std::thread::scope(|s| {
            let mut out = Vec::new();
            for chunk in self.aspects.chunks(self.jobs.max(1)) {
                let handles: Vec<_> = chunk
                    .iter()
                    .map(|&a| s.spawn(move || self.run(p, a)))
                    .collect();
                out.extend(
                    handles
                        .into_iter()
                        .map(|h| h.join().unwrap_or_else(|_| Err("panicked".into()))),
                );
            }
            out
        });
        let runs: Vec<Run> = results
            .into_iter()
            .collect::<Result<_, String>>()
            .map_err(|e| format!("{} = {p:.4e}: {e}", self.model.parameter_desc()))?;
        let e = Evaluation {
            parameter: p,
            misfit: calibration::misfit(&runs),
            runs,
        };
        let line: Vec<String> = e
            .runs
            .iter()
            .map(|r| {
                format!(
                    "a = {}: {:.3} (Lube {:.3}), α_r {:.1}°",
                    r.aspect_ratio, r.runout_ratio, r.target_runout_ratio, r.repose_angle_deg
                )
            })
            .collect();
        talus_sims::note!(
            "  {} = {p:.4e}: {}; misfit {:.3e} ({:.0} s)",
            self.model.parameter_desc(),
            line.join("; "),
            e.misfit,
            started.elapsed().as_secs_f64()
        );
        let misfit = e.misfit;
        let mut evals = self.evals.lock().map_err(|_| "poisoned")?;
        evals.push(e);
        report(self, &evals, "running").map_err(|e| e.to_string())?;
        Ok(misfit)
    }

    /// One release collapse at parameter `p` and aspect ratio `a`: reused when its run
    /// directory already holds this very run, complete; resumed from its checkpoints when
    /// interrupted; else run afresh.
    fn run(&self, p: f64, a: f64) -> Result<Run, String> {
        let name = format!("{}-{p:.3e}-a{a}", self.model.name());
        let dir = self.out.join("runs").join(&name);
        let log = self.out.join("logs").join(format!("{name}.log"));
        let mut sets = self.sets.clone();
        sets.push(format!("geometry.aspect_ratio={a}"));
        sets.push("wall.motion=\"release\"".into());
        sets.push(format!(
            "effects.rotational_resistance={}",
            inline_toml(&self.model.resistance(p, self.mu_r)).map_err(|e| e.to_string())?
        ));
        sets.push(self.pour_set.clone());
        let ours = same_scene(&self.scene, &sets, &dir);
        let (status, reason) = read_status(&dir).unwrap_or_default();
        match status.as_str() {
            "complete" if ours => {}
            "failed" if ours => {
                return Err(format!(
                    "{reason} (kept from an earlier start; log: {})",
                    log.display()
                ))
            }
            _ => {
                if dir.exists() && !ours {
                    std::fs::remove_dir_all(&dir).map_err(|e| e.to_string())?;
                }
                self.process.run(&self.scene, &sets, &dir, &log)?;
            }
        }
        let s = talus_reports::records::summary::read_summary(&dir).map_err(|e| e.to_string())?;
        Ok(Run {
            aspect_ratio: a,
            runout_ratio: s.runout_ratio,
            target_runout_ratio: talus_theory::dynamic::lube2004_runout(a),
            final_height_ratio: s.final_height_ratio,
            repose_angle_deg: s.repose_angle_deg,
            seconds: s.wall_seconds,
        })
    }
}

/// `status.json`'s status and reason, read once.
fn read_status(dir: &Path) -> Option<(String, String)> {
    let text = std::fs::read_to_string(dir.join("status.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let field = |k: &str| {
        v.get(k)
            .and_then(|x| x.as_str())
            .unwrap_or_default()
            .to_string()
    };
    Some((field("status"), field("reason")))
}

/// `calibration.json` and `calibration.svg` for the evaluations so far.
fn report<'a>(
    ctx: &Ctx,
    evals: &'a [Evaluation],
    status: &'static str,
) -> Result<Report<'a>, Box<dyn std::error::Error + Send + Sync>> {
    let best = evals
        .iter()
        .min_by(|a, b| a.misfit.total_cmp(&b.misfit))
        .ok_or("no evaluation")?;
    let report = Report {
        model: ctx.model.name(),
        parameter: ctx.model.parameter_desc(),
        rolling_friction_coefficient: (ctx.model == Model::RollingFrictionDecay)
            .then_some(ctx.mu_r),
        base_scene: ctx.scene.display().to_string(),
        best: best.parameter,
        best_misfit: best.misfit,
        interval: calibration::interval(evals).unwrap_or((best.parameter, best.parameter)),
        interval_rule: "misfit within n_a × 0.02² of the best (an RMS runout error 2 % of Lube's \
                        above the best), interpolated in log p between evaluations",
        status,
        evaluations: evals,
    };
    talus_sims::output::atomic::write_atomic(
        &ctx.out.join("calibration.json"),
        serde_json::to_string_pretty(&report)?.as_bytes(),
    )?;
    let svg = calibration::figure(ctx.model.parameter_desc(), evals)?;
    talus_sims::output::atomic::write_atomic(&ctx.out.join("calibration.svg"), svg.as_bytes())?;
    Ok(report)
}

/// A rotational-resistance model as a TOML inline table, for `--set`.
fn inline_toml(rr: &RotationalResistance) -> Result<String, Box<dyn std::error::Error>> {
    let v = serde_json::to_value(rr)?;
    let fields: Vec<String> = v
        .as_object()
        .ok_or("a rotational resistance is a table")?
        .iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect();
    Ok(format!("{{ {} }}", fields.join(", ")))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The inline table parses back to the same model (floats round-trip through JSON's
    /// shortest representation, which TOML reads the same).
    #[test]
    fn inline_tables_round_trip() {
        for rr in [
            Model::AngularVelocityDecay.resistance(3.162e4, 0.0),
            Model::RollingFriction.resistance(0.07, 0.0),
            Model::RollingFrictionDecay.resistance(1.0e4, 0.06),
            RotationalResistance::AngularVelocityFactorPerStep { factor: 0.95 },
            RotationalResistance::Off,
        ] {
            #[derive(serde::Deserialize)]
            struct W {
                r: RotationalResistance,
            }
            let text = format!("r = {}", inline_toml(&rr).unwrap());
            let back: W = toml::from_str(&text).unwrap();
            assert_eq!(back.r, rr, "{text}");
        }
    }
}
