//! From the runs' summaries to the study: per-knob errors against the most accurate point
//! and the Richardson extrapolate, the cost of every point, the Pareto front, the cheapest
//! point within tolerance, and what the numbers say about the wall-speed claim.

use serde::Serialize;

use super::knob::Knob;
use super::pareto::pareto_front;
use super::plan::{Plan, BASE};
use super::richardson::{finest_triple, is_constant_ratio, richardson, Extrapolation};
use crate::records::{Method, Summary};

/// Tolerances: relative in h_f and r_f, absolute in α_r [°]. Default 2 %, 2 %, 0.5°.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerance {
    pub h_f_rel: f64,
    pub r_f_rel: f64,
    pub alpha_r_deg: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            h_f_rel: 0.02,
            r_f_rel: 0.02,
            alpha_r_deg: 0.5,
        }
    }
}

/// The four deposit observables of one run (summary.json).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Deposit {
    pub h_f_over_r_i: f64,
    pub runout_ratio: f64,
    pub repose_angle_deg: f64,
    pub dissipated_energy_ratio: f64,
}

impl Deposit {
    pub fn of(s: &Summary) -> Self {
        Deposit {
            h_f_over_r_i: s.final_height_ratio,
            runout_ratio: s.runout_ratio,
            repose_angle_deg: s.repose_angle_deg,
            dissipated_energy_ratio: s.dissipated_energy_ratio,
        }
    }
}

/// Errors of a deposit against a reference deposit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Errors {
    /// |Δ(h_f/r_i)| / (h_f/r_i)_ref.
    pub h_f_rel: f64,
    /// |Δ((r_f − r_i)/r_i)|.
    pub runout_abs: f64,
    /// |Δr_f| / r_f,ref = |Δ((r_f − r_i)/r_i)| / (1 + (r_f − r_i)/r_i)_ref.
    pub r_f_rel: f64,
    /// |Δα_r| [°].
    pub alpha_r_deg: f64,
    /// |Δ(ΔE/E_Pi)|.
    pub energy_abs: f64,
    /// max(h_f_rel / tol, r_f_rel / tol, alpha / tol): ≤ 1 is within tolerance.
    pub score: f64,
}

impl Errors {
    pub fn between(d: &Deposit, r: &Deposit, tol: &Tolerance) -> Self {
        let h_f_rel = (d.h_f_over_r_i - r.h_f_over_r_i).abs() / r.h_f_over_r_i.abs();
        let runout_abs = (d.runout_ratio - r.runout_ratio).abs();
        let r_f_rel = runout_abs / (1.0 + r.runout_ratio).abs();
        let alpha_r_deg = (d.repose_angle_deg - r.repose_angle_deg).abs();
        let energy_abs = (d.dissipated_energy_ratio - r.dissipated_energy_ratio).abs();
        let score = (h_f_rel / tol.h_f_rel)
            .max(r_f_rel / tol.r_f_rel)
            .max(alpha_r_deg / tol.alpha_r_deg);
        Errors {
            h_f_rel,
            runout_abs,
            r_f_rel,
            alpha_r_deg,
            energy_abs,
            score,
        }
    }
}

/// Richardson extrapolation of each observable along one knob.
#[derive(Debug, Clone, Serialize)]
pub struct KnobExtrapolation {
    /// The three points used (most accurate first).
    pub points: [String; 3],
    pub h_f_over_r_i: Extrapolation,
    pub runout_ratio: Extrapolation,
    pub repose_angle_deg: Extrapolation,
    pub dissipated_energy_ratio: Extrapolation,
    /// The extrapolated deposit, if h_f, r_f, α_r and ΔE/E_Pi all converge.
    pub deposit: Option<Deposit>,
}

/// One point of a knob's sweep.
#[derive(Debug, Clone, Serialize)]
pub struct Entry {
    pub point: String,
    pub value: f64,
    pub errors_vs_reference: Option<Errors>,
    pub errors_vs_extrapolate: Option<Errors>,
}

#[derive(Debug, Clone, Serialize)]
pub struct KnobStudy {
    pub knob: Knob,
    pub unit: &'static str,
    pub base_value: f64,
    /// The most accurate completed point.
    pub reference: Option<String>,
    pub entries: Vec<Entry>,
    pub extrapolation: Option<KnobExtrapolation>,
    /// Plain words: converged (order p per observable), or why not.
    pub convergence: String,
}

/// One run with its cost and outcome.
#[derive(Debug, Clone, Serialize)]
pub struct PointResult {
    pub name: String,
    pub sets: Vec<String>,
    /// `None` when the run did not complete.
    pub failed: Option<String>,
    pub wall_seconds: Option<f64>,
    pub steps: Option<u64>,
    pub particles: Option<u64>,
    pub particle_steps: Option<f64>,
    pub midi_number: Option<f64>,
    pub deposit: Option<Deposit>,
    /// The largest score over every knob sweep the point is in (vs. that knob's reference).
    pub score: Option<f64>,
    pub within_tolerance: Option<bool>,
    pub on_pareto_front: bool,
}

/// What the numbers say about "the deposit does not depend on wall speed for I < 1e-3".
#[derive(Debug, Clone, Serialize)]
pub struct WallSpeedClaim {
    /// Midi numbers at or below 1e-3 that completed (the paper runs at 1e-3 … 1e-5).
    pub midi_numbers: Vec<f64>,
    /// Largest errors among them against the slowest of them; `None` if fewer than two.
    pub max_errors: Option<Errors>,
    /// `Some(true)`: every one within tolerance of the slowest; `None`: not tested.
    pub independent: Option<bool>,
    pub sentence: String,
}

pub const CLAIM_MIDI: f64 = 1e-3;

#[derive(Debug, Clone, Serialize)]
pub struct Study {
    pub scene: String,
    pub method: Method,
    pub tolerance: Tolerance,
    pub points: Vec<PointResult>,
    pub knobs: Vec<KnobStudy>,
    /// The cheapest completed point (wall seconds) whose score is ≤ 1.
    pub cheapest_within_tolerance: Option<String>,
    pub wall_speed_claim: WallSpeedClaim,
    pub notes: Vec<String>,
}

fn extrapolate(knob: Knob, vals: &[(f64, &str, Deposit)]) -> (Option<KnobExtrapolation>, String) {
    let eta: Vec<f64> = vals.iter().map(|(v, ..)| knob.eta(*v)).collect();
    let Some(idx) = finest_triple(&eta) else {
        return (
            None,
            "no Richardson extrapolate: it needs three completed points".into(),
        );
    };
    let at = |f: fn(&Deposit) -> f64| richardson(idx.map(|i| f(&vals[i].2)), idx.map(|i| eta[i]));
    let x = KnobExtrapolation {
        points: idx.map(|i| vals[i].1.to_string()),
        h_f_over_r_i: at(|d| d.h_f_over_r_i),
        runout_ratio: at(|d| d.runout_ratio),
        repose_angle_deg: at(|d| d.repose_angle_deg),
        dissipated_energy_ratio: at(|d| d.dissipated_energy_ratio),
        deposit: None,
    };
    let obs = [
        ("h_f/r_i", &x.h_f_over_r_i),
        ("(r_f−r_i)/r_i", &x.runout_ratio),
        ("α_r", &x.repose_angle_deg),
        ("ΔE/E_Pi", &x.dissipated_energy_ratio),
    ];
    let words: Vec<String> = obs
        .iter()
        .map(|(n, e)| match e {
            Extrapolation::Converged { order_p, .. } => {
                format!("{n} converges, observed order p = {order_p:.2}")
            }
            Extrapolation::Exact { .. } => format!("{n} is the same at all three points"),
            Extrapolation::NotConverged { why, .. } => format!("{n} does not converge ({why})"),
        })
        .collect();
    let deposit = match obs.map(|(_, e)| e.value()) {
        [Some(h), Some(r), Some(a), Some(e)] => Some(Deposit {
            h_f_over_r_i: h,
            runout_ratio: r,
            repose_angle_deg: a,
            dissipated_energy_ratio: e,
        }),
        _ => None,
    };
    (
        Some(KnobExtrapolation { deposit, ..x }),
        format!("{}: {}", ratios(idx.map(|i| eta[i])), words.join("; ")),
    )
}

/// "ratio 1.2500" at a constant refinement ratio, "ratios 1.3333, 1.5000" otherwise.
fn ratios(eta: [f64; 3]) -> String {
    let (r, r_coarse) = (eta[1] / eta[0], eta[2] / eta[1]);
    if is_constant_ratio(eta) {
        format!("ratio {r:.4}")
    } else {
        format!("ratios {r:.4}, {r_coarse:.4}")
    }
}

/// The study from the plan and each point's summary (`Err(reason)` for a point that did
/// not complete), in the plan's point order.
pub fn analyse(
    scene: &str,
    plan: &Plan,
    runs: &[Result<Summary, String>],
    tol: Tolerance,
) -> Study {
    let find = |name: &str| {
        plan.points
            .iter()
            .position(|p| p.name == name)
            .expect("plan point")
    };
    let deposits: Vec<Option<Deposit>> = runs
        .iter()
        .map(|r| r.as_ref().ok().map(Deposit::of))
        .collect();
    let mut score: Vec<Option<f64>> = vec![None; plan.points.len()];
    let mut knobs = Vec::new();
    for sw in &plan.sweeps {
        let done: Vec<(f64, &str, Deposit)> = sw
            .values
            .iter()
            .zip(&sw.points)
            .filter_map(|(v, n)| deposits[find(n)].map(|d| (*v, n.as_str(), d)))
            .collect();
        let reference = done.first().map(|(_, n, d)| (n.to_string(), *d));
        let (extrapolation, convergence) = extrapolate(sw.knob, &done);
        let x_dep = extrapolation.as_ref().and_then(|x| x.deposit);
        let entries = sw
            .values
            .iter()
            .zip(&sw.points)
            .map(|(v, n)| {
                let i = find(n);
                let d = deposits[i];
                let vs_ref = d
                    .zip(reference.as_ref())
                    .map(|(d, (_, r))| Errors::between(&d, r, &tol));
                if let Some(e) = vs_ref {
                    score[i] = Some(score[i].map_or(e.score, |s: f64| s.max(e.score)));
                }
                Entry {
                    point: n.clone(),
                    value: *v,
                    errors_vs_reference: vs_ref,
                    errors_vs_extrapolate: d.zip(x_dep).map(|(d, x)| Errors::between(&d, &x, &tol)),
                }
            })
            .collect();
        knobs.push(KnobStudy {
            knob: sw.knob,
            unit: sw.knob.unit(plan.method),
            base_value: sw.base_value,
            reference: reference.map(|r| r.0),
            entries,
            extrapolation,
            convergence,
        });
    }
    let cost: Vec<(f64, f64)> = runs
        .iter()
        .zip(&score)
        .map(|(r, s)| match (r, s) {
            (Ok(r), Some(s)) => (r.wall_seconds, *s),
            _ => (f64::NAN, f64::NAN),
        })
        .collect();
    let front = pareto_front(&cost);
    let points: Vec<PointResult> = plan
        .points
        .iter()
        .zip(runs)
        .enumerate()
        .map(|(i, (p, r))| {
            let s = r.as_ref().ok();
            PointResult {
                name: p.name.clone(),
                sets: p.sets.clone(),
                failed: r.as_ref().err().cloned(),
                wall_seconds: s.map(|s| s.wall_seconds),
                steps: s.map(|s| s.steps),
                particles: s.map(|s| s.particles),
                particle_steps: s.map(|s| s.particles as f64 * s.steps as f64),
                midi_number: s.map(|s| s.midi_number),
                deposit: deposits[i],
                score: score[i],
                within_tolerance: score[i].map(|s| s <= 1.0),
                on_pareto_front: front[i],
            }
        })
        .collect();
    let cheapest = points
        .iter()
        .filter(|p| p.within_tolerance == Some(true))
        .min_by(|a, b| {
            a.wall_seconds
                .unwrap_or(f64::INFINITY)
                .total_cmp(&b.wall_seconds.unwrap_or(f64::INFINITY))
        })
        .map(|p| p.name.clone());
    let wall_speed_claim = wall_speed_claim(plan, &deposits, &runs_midi(runs), &tol);
    let mut notes = plan.notes.clone();
    if points.iter().all(|p| p.name != BASE || p.failed.is_some()) {
        notes.push("the scene's own point (base) did not complete".into());
    }
    Study {
        scene: scene.to_string(),
        method: plan.method,
        tolerance: tol,
        points,
        knobs,
        cheapest_within_tolerance: cheapest,
        wall_speed_claim,
        notes,
    }
}

fn runs_midi(runs: &[Result<Summary, String>]) -> Vec<Option<f64>> {
    runs.iter()
        .map(|r| r.as_ref().ok().map(|s| s.midi_number))
        .collect()
}

fn wall_speed_claim(
    plan: &Plan,
    deposits: &[Option<Deposit>],
    midi: &[Option<f64>],
    tol: &Tolerance,
) -> WallSpeedClaim {
    let Some(sw) = plan.sweeps.iter().find(|s| s.knob == Knob::WallSpeed) else {
        return WallSpeedClaim {
            midi_numbers: vec![],
            max_errors: None,
            independent: None,
            sentence: "Not tested: the study has no wall_speed sweep.".into(),
        };
    };
    // (I, deposit) of completed points at I ≤ 1e-3, slowest first (the sweep's order).
    let slow: Vec<(f64, Deposit)> = sw
        .points
        .iter()
        .filter_map(|n| {
            let i = plan.points.iter().position(|p| &p.name == n)?;
            Some((midi[i]?, deposits[i]?))
        })
        .filter(|(m, _)| *m <= CLAIM_MIDI * (1.0 + 1e-9))
        .collect();
    let midi_numbers: Vec<f64> = slow.iter().map(|(m, _)| *m).collect();
    if slow.len() < 2 {
        return WallSpeedClaim {
            midi_numbers,
            max_errors: None,
            independent: None,
            sentence: format!(
                "Not tested: the study has {} completed point(s) with I ≤ 1e-3 and needs two; add e.g. --knob wall_speed=1e-3,5e-4,2.5e-4.",
                slow.len()
            ),
        };
    }
    let r = slow[0].1;
    let errs: Vec<Errors> = slow[1..]
        .iter()
        .map(|(_, d)| Errors::between(d, &r, tol))
        .collect();
    let max = |f: fn(&Errors) -> f64| errs.iter().map(f).fold(0.0, f64::max);
    let m = Errors {
        h_f_rel: max(|e| e.h_f_rel),
        runout_abs: max(|e| e.runout_abs),
        r_f_rel: max(|e| e.r_f_rel),
        alpha_r_deg: max(|e| e.alpha_r_deg),
        energy_abs: max(|e| e.energy_abs),
        score: max(|e| e.score),
    };
    let independent = m.score <= 1.0;
    let range = format!(
        "I from {:.1e} to {:.1e}",
        midi_numbers[0],
        midi_numbers[midi_numbers.len() - 1]
    );
    let sentence = format!(
        "{} over {range} ({} runs): h_f changes by at most {:.2} %, r_f by {:.2} %, α_r by {:.2}° against the slowest wall (tolerance {:.1} %, {:.1} %, {:.2}°).",
        if independent {
            "The numbers support the paper's claim: the deposit does not depend on wall speed within tolerance"
        } else {
            "The numbers do not support the paper's claim: the deposit depends on wall speed beyond tolerance"
        },
        slow.len(),
        100.0 * m.h_f_rel,
        100.0 * m.r_f_rel,
        m.alpha_r_deg,
        100.0 * tol.h_f_rel,
        100.0 * tol.r_f_rel,
        tol.alpha_r_deg
    );
    WallSpeedClaim {
        midi_numbers,
        max_errors: Some(m),
        independent: Some(independent),
        sentence,
    }
}
