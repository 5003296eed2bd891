//! `report.json`: every fitted number, per run and per law, beside the paper's values.

use serde::Serialize;

use crate::error::ReportError;
use crate::fit::power_law::{fit_power_law, PowerLawFit};
use crate::fit::repose::{fit_run_repose, ReposeFit};
use crate::records::reference::{self, SceneReference};
use crate::records::{Method, Run, Summary};
use crate::theory::{self, Prediction};

/// The paper's reference values (§3.3, Eq. 23, Fig. 15 text).
#[derive(Debug, Clone, Serialize)]
pub struct PaperValues {
    pub repose_sph_deg: f64,
    pub repose_sph_tolerance_deg: f64,
    pub repose_dem_deg: f64,
    pub repose_dem_tolerance_deg: f64,
    pub a_t: f64,
    pub k: f64,
    pub n: f64,
    pub r_squared: f64,
    /// Lube et al. 2004: d/V^(1/3) = 1.05 a^0.55.
    pub lube_k: f64,
    pub lube_n: f64,
}

pub const PAPER: PaperValues = PaperValues {
    repose_sph_deg: 25.0,
    repose_sph_tolerance_deg: 0.5,
    repose_dem_deg: 24.5,
    repose_dem_tolerance_deg: 1.0,
    a_t: 0.81,
    k: 0.9,
    n: 0.55,
    r_squared: 0.99,
    lube_k: 1.05,
    lube_n: 0.55,
};

impl PaperValues {
    /// The paper's measured repose angle of `method` and its tolerance [°].
    pub fn repose_deg(&self, method: Method) -> (f64, f64) {
        match method {
            Method::Sph => (self.repose_sph_deg, self.repose_sph_tolerance_deg),
            Method::Dem => (self.repose_dem_deg, self.repose_dem_tolerance_deg),
        }
    }
}

/// The repose angle the paper uses for its theory curves (§3.3).
pub const PAPER_THEORY_REPOSE_DEG: f64 = 25.0;
/// The paper's a-range, used for the theory fit when no runs are given.
pub const PAPER_A_RANGE: [f64; 2] = [0.55, 5.5];
/// Points sampled on the theory curve for its power-law fit.
pub const THEORY_SAMPLES: usize = 100;

/// One run: its settings, measured values, fitted repose line and the theory at that angle.
#[derive(Debug, Clone, Serialize)]
pub struct RunReport {
    pub name: String,
    pub dir: String,
    pub method: Method,
    /// The engine when not talus (`"lammps"`), so that runs of both sit side by side.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engine: Option<String>,
    pub scene: String,
    pub aspect_ratio: f64,
    pub particles: u64,
    pub steps: u64,
    pub dt_seconds: f64,
    pub simulated_seconds: f64,
    pub wall_seconds: f64,
    pub wall_motion: String,
    pub wall_speed_m_per_s: f64,
    pub midi_number: f64,
    pub seed: u64,
    pub threads: u64,
    pub talus_version: String,
    /// The run's scene.toml (shown in index.html, not written to report.json).
    #[serde(skip)]
    pub scene_toml: Option<String>,
    /// α_r fitted here from profile.csv (robust line, window rule in `fit::repose`).
    pub repose: ReposeFit,
    /// α_r the simulator wrote in summary.json (its own least-squares line), for comparison.
    pub repose_summary_deg: f64,
    pub final_height_ratio: f64,
    pub runout_ratio: f64,
    pub d_over_cbrt_v: f64,
    pub dissipated_energy_ratio: f64,
    /// Eqs. 21–26 at this run's a and fitted α_r.
    pub theory_at_fitted_repose: Prediction,
    /// Measured / theory − 1 at the fitted α_r.
    pub height_vs_theory: f64,
    pub runout_vs_theory: f64,
    /// `wall_motion = "release"`: a dynamic collapse, compared with Lube et al. 2004 and left
    /// out of the quasi-static summaries and laws.
    pub dynamic: bool,
    /// Lube et al. 2004 at this run's a (dynamic runs only).
    pub lube: Option<LubeComparison>,
    /// The same column without the scene's shortcuts, as its `[scene.reference]` states the
    /// measured deposit, and this run's difference from it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceComparison>,
}

/// A run beside the measured deposit of its column without the scene's shortcuts.
#[derive(Debug, Clone, Serialize)]
pub struct ReferenceComparison {
    #[serde(flatten)]
    pub reference: SceneReference,
    /// This run's α_r (summary.json's, the surface fit the reference was measured with)
    /// minus the reference's [°].
    pub repose_diff_deg: f64,
    /// This run's h_f/r_i minus the reference's.
    pub final_height_diff: f64,
    /// This run's (r_f − r_i)/r_i minus the reference's.
    pub runout_diff: f64,
}

impl ReferenceComparison {
    fn of(reference: SceneReference, s: &Summary) -> Self {
        Self {
            repose_diff_deg: s.repose_angle_deg - reference.repose_deg,
            final_height_diff: s.final_height_ratio - reference.final_height_ratio,
            runout_diff: s.runout_ratio - reference.runout_ratio,
            reference,
        }
    }
}

/// A dynamic run beside Lube et al. 2004's laws at its a.
#[derive(Debug, Clone, Serialize)]
pub struct LubeComparison {
    /// (r_∞ − r_i)/r_i = 1.24 a (a ≤ 1.7), 1.6 a^(1/2) above.
    pub runout_ratio: f64,
    /// d/V^(1/3) = 1.05 a^0.55.
    pub d_over_cbrt_v: f64,
    /// Measured / Lube − 1.
    pub runout_vs_lube: f64,
    pub d_over_cbrt_v_vs_lube: f64,
}

/// One method across its runs.
#[derive(Debug, Clone, Serialize)]
pub struct MethodReport {
    pub method: Method,
    /// Quasi-static runs: the wall-released (dynamic) ones are counted in `dynamic_runs`.
    pub runs: usize,
    pub dynamic_runs: usize,
    /// Mean and half-range of the fitted α_r over the quasi-static runs (the paper quotes mean
    /// ± spread); with one run the half-range is 0 and `repose_ci95_deg` is its fit's interval.
    pub repose_mean_deg: Option<f64>,
    pub repose_half_range_deg: Option<f64>,
    pub repose_ci95_deg: Option<[f64; 2]>,
    pub paper_repose_deg: f64,
    pub paper_repose_tolerance_deg: f64,
    /// d/V^(1/3) = k a^n over this method's runs; `None` with fewer than 2 distinct a.
    pub d_over_cbrt_v_law: Option<PowerLawFit>,
    /// Why the law or the method is missing, when it is.
    pub missing: Option<String>,
}

/// The theory curve's own power law over the runs' a-range.
#[derive(Debug, Clone, Serialize)]
pub struct TheoryReport {
    pub repose_angle_deg: f64,
    pub a_t: f64,
    pub a_range: [f64; 2],
    pub samples: usize,
    pub d_over_cbrt_v_law: PowerLawFit,
}

/// The whole `report.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub talus_version: String,
    pub paper: PaperValues,
    pub theory: TheoryReport,
    pub sph: MethodReport,
    pub dem: MethodReport,
    pub runs: Vec<RunReport>,
    /// Parts of the report that could not be made, and why.
    pub missing: Vec<String>,
}

fn run_report(run: &Run) -> Result<RunReport, ReportError> {
    let s = &run.summary;
    let repose = fit_run_repose(run)?;
    let th = theory::predict(s.aspect_ratio, repose.angle_deg)?;
    let dynamic = s.wall_motion == "release";
    let scene_reference = match &run.scene_toml {
        Some(text) => reference::read(&run.dir, text)?,
        None => None,
    };
    let lube = dynamic.then(|| {
        let runout = theory::dynamic::lube_runout(s.aspect_ratio);
        let d = theory::dynamic::lube_d_over_cbrt_v(s.aspect_ratio);
        LubeComparison {
            runout_ratio: runout,
            d_over_cbrt_v: d,
            runout_vs_lube: s.runout_ratio / runout - 1.0,
            d_over_cbrt_v_vs_lube: s.d_over_cbrt_v / d - 1.0,
        }
    });
    Ok(RunReport {
        name: run.name.clone(),
        dir: run.dir.display().to_string(),
        method: s.method,
        engine: s.engine.clone(),
        scene: s.scene.clone(),
        aspect_ratio: s.aspect_ratio,
        particles: s.particles,
        steps: s.steps,
        dt_seconds: s.dt_seconds,
        simulated_seconds: s.simulated_seconds,
        wall_seconds: s.wall_seconds,
        wall_motion: s.wall_motion.clone(),
        wall_speed_m_per_s: s.wall_speed_m_per_s,
        midi_number: s.midi_number,
        seed: s.seed,
        threads: s.threads,
        talus_version: s.talus_version.clone(),
        scene_toml: run.scene_toml.clone(),
        repose_summary_deg: s.repose_angle_deg,
        final_height_ratio: s.final_height_ratio,
        runout_ratio: s.runout_ratio,
        d_over_cbrt_v: s.d_over_cbrt_v,
        dissipated_energy_ratio: s.dissipated_energy_ratio,
        height_vs_theory: s.final_height_ratio / th.h_f_over_r_i - 1.0,
        runout_vs_theory: s.runout_ratio / th.runout_over_r_i - 1.0,
        theory_at_fitted_repose: th,
        repose,
        dynamic,
        lube,
        reference: scene_reference.map(|r| ReferenceComparison::of(r, s)),
    })
}

fn method_report(method: Method, runs: &[RunReport]) -> Result<MethodReport, ReportError> {
    let dynamic_runs = runs
        .iter()
        .filter(|r| r.method == method && r.dynamic)
        .count();
    let mine: Vec<&RunReport> = runs
        .iter()
        .filter(|r| r.method == method && !r.dynamic)
        .collect();
    let (paper_deg, paper_tol) = PAPER.repose_deg(method);
    let angles: Vec<f64> = mine.iter().map(|r| r.repose.angle_deg).collect();
    let (mean, half) = if angles.is_empty() {
        (None, None)
    } else {
        let lo = angles.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = angles.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (
            Some(angles.iter().sum::<f64>() / angles.len() as f64),
            Some(0.5 * (hi - lo)),
        )
    };
    let ci = match mine.as_slice() {
        [one] => Some(one.repose.angle_ci95_deg),
        _ => None,
    };
    let a: Vec<f64> = mine.iter().map(|r| r.aspect_ratio).collect();
    let y: Vec<f64> = mine.iter().map(|r| r.d_over_cbrt_v).collect();
    let distinct = {
        let mut s = a.clone();
        s.sort_by(f64::total_cmp);
        s.dedup_by(|x, y| (*x - *y).abs() < 1e-9);
        s.len()
    };
    let (law, missing) = if mine.is_empty() {
        (
            None,
            Some(format!(
                "no complete quasi-static {} runs were given",
                method.label()
            )),
        )
    } else if distinct < 2 {
        (
            None,
            Some(format!(
                "{} runs cover only one aspect ratio; the d/V^(1/3) law needs two or more",
                method.label()
            )),
        )
    } else {
        let what = format!("d/V^(1/3) law of the {} runs", method.label());
        (Some(fit_power_law(&a, &y, &what)?), None)
    };
    Ok(MethodReport {
        method,
        runs: mine.len(),
        dynamic_runs,
        repose_mean_deg: mean,
        repose_half_range_deg: half,
        repose_ci95_deg: ci,
        paper_repose_deg: paper_deg,
        paper_repose_tolerance_deg: paper_tol,
        d_over_cbrt_v_law: law,
        missing,
    })
}

/// Fit the theory curve d/V^(1/3)(a) at `repose_deg` over `a_range` with `samples` points.
pub fn theory_report(
    a_range: [f64; 2],
    repose_deg: f64,
    samples: usize,
) -> Result<TheoryReport, ReportError> {
    let samples = samples.max(2);
    let a: Vec<f64> = (0..samples)
        .map(|i| a_range[0] + (a_range[1] - a_range[0]) * i as f64 / (samples - 1) as f64)
        .collect();
    let y: Vec<f64> = a
        .iter()
        .map(|&ai| theory::predict(ai, repose_deg).map(|p| p.d_over_cbrt_v))
        .collect::<Result<_, _>>()?;
    Ok(TheoryReport {
        repose_angle_deg: repose_deg,
        a_t: theory::transition_aspect_ratio(repose_deg),
        a_range,
        samples,
        d_over_cbrt_v_law: fit_power_law(&a, &y, "d/V^(1/3) law of the theory curve")?,
    })
}

/// Build the report from loaded runs (any mix, possibly none: then only the theory part)
/// and the notes of parts known to be missing (e.g. a method with no simulator).
pub fn build(runs: &[Run], notes: &[String]) -> Result<Report, ReportError> {
    let run_reports: Vec<RunReport> = runs.iter().map(run_report).collect::<Result<_, _>>()?;
    let a_range = if run_reports.is_empty() {
        PAPER_A_RANGE
    } else {
        let lo = run_reports
            .iter()
            .map(|r| r.aspect_ratio)
            .fold(f64::INFINITY, f64::min);
        let hi = run_reports
            .iter()
            .map(|r| r.aspect_ratio)
            .fold(f64::NEG_INFINITY, f64::max);
        if hi - lo < 1e-9 {
            PAPER_A_RANGE
        } else {
            [lo, hi]
        }
    };
    let theory = theory_report(a_range, PAPER_THEORY_REPOSE_DEG, THEORY_SAMPLES)?;
    let sph = method_report(Method::Sph, &run_reports)?;
    let dem = method_report(Method::Dem, &run_reports)?;
    let mut missing: Vec<String> = notes.to_vec();
    missing.extend(sph.missing.iter().cloned());
    missing.extend(dem.missing.iter().cloned());
    missing.extend(runs.iter().filter_map(|r| {
        r.frames_missing
            .as_ref()
            .map(|why| format!("{why}: the figures drawn from frames skip it"))
    }));
    Ok(Report {
        talus_version: env!("CARGO_PKG_VERSION").to_string(),
        paper: PAPER,
        theory,
        sph,
        dem,
        runs: run_reports,
        missing,
    })
}
