//! The accuracy–cost study against a fake runner whose summaries follow a known error model,
//! so every expected number below is computed by hand from the model, not from the code.
//!
//! Model (SPH scene with Δx = 4 mm, I = 1e-2, K = 5 MPa, time-step factor 1):
//!   h_f/r_i = 0.5 + 600 Δx² (+ wall-speed term), (r_f − r_i)/r_i = 1.2 + 900 Δx²,
//!   α_r = 25 + 1e4 Δx² [°], ΔE/E_Pi = 0.8 − 500 Δx²;
//!   wall seconds = 1e-9 / Δx⁴ (stiffness points: always 5 s, dt points: 3.9 s / factor).

use std::collections::HashMap;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use talus_reports::study::analysis::Deposit;
use talus_reports::study::richardson::Extrapolation;
use talus_reports::study::{self, Knob, Plan, PointRunner, Tolerance};

const SCENE: &str = "[scene]\nmethod = \"sph\"\nname = \"fake\"\n\n[geometry]\naspect_ratio = 0.55\nr_i_m = 0.0498\n\n[wall]\nmidi_number = 1e-2\n\n[numerics]\ndx_m = 0.004\n";

/// Wall-speed effect on h_f: none at or below `threshold`, linear above it.
struct Fake {
    threshold: f64,
    calls: AtomicUsize,
    fail: Option<&'static str>,
}

fn sets_map(sets: &[String]) -> HashMap<String, f64> {
    sets.iter()
        .map(|s| {
            let (k, v) = s.split_once('=').unwrap();
            (k.to_string(), v.parse::<f64>().unwrap())
        })
        .collect()
}

impl PointRunner for Fake {
    fn run(
        &self,
        _scene: &Path,
        sets: &[String],
        run_dir: &Path,
        _log: &Path,
    ) -> Result<(), String> {
        self.calls.fetch_add(1, Ordering::SeqCst);
        let m = sets_map(sets);
        if let Some(f) = self.fail {
            if sets.iter().any(|s| s.starts_with(f)) {
                return Err("fake failure".into());
            }
        }
        let dx = m.get("numerics.dx_m").copied().unwrap_or(0.004);
        let midi = m.get("wall.midi_number").copied().unwrap_or(1e-2);
        let seconds = if m.contains_key("material.bulk_modulus_pa") {
            5.0
        } else if let Some(f) = m.get("numerics.time_step_factor") {
            3.9 / f
        } else {
            1e-9 / dx.powi(4)
        };
        let h = 0.5 + 600.0 * dx * dx + 2.0 * (midi - self.threshold).max(0.0);
        let summary = serde_json::json!({
            "method": "sph", "scene": "fake", "status": "complete", "aspect_ratio": 0.55,
            "r_i_m": 0.0498, "h_i_m": 0.02739, "particles": 1000, "steps": 2000,
            "dt_seconds": 1e-5, "simulated_seconds": 1.0, "wall_seconds": seconds,
            "wall_speed_m_per_s": 1e-3, "midi_number": midi, "wall_motion": "radial",
            "final_height_ratio": h, "runout_ratio": 1.2 + 900.0 * dx * dx,
            "repose_angle_deg": 25.0 + 1e4 * dx * dx, "dissipated_energy_ratio": 0.8 - 500.0 * dx * dx,
            "d_over_cbrt_v": 1.0, "seed": 0, "threads": 1, "talus_version": "test"
        });
        std::fs::create_dir_all(run_dir).unwrap();
        std::fs::write(run_dir.join("summary.json"), summary.to_string()).unwrap();
        std::fs::write(
            run_dir.join("status.json"),
            r#"{"status":"complete","reason":"","step":2000}"#,
        )
        .unwrap();
        Ok(())
    }
}

fn fake(threshold: f64) -> Fake {
    Fake {
        threshold,
        calls: AtomicUsize::new(0),
        fail: None,
    }
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("talus-study-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(plan: &Plan, out: &Path, runner: &Fake) -> study::Study {
    let runs = study::execute(&plan.points, SCENE, out, 2, runner, &mut |_| {}).unwrap();
    study::analyse("fake", plan, &runs, Tolerance::default())
}

#[test]
fn richardson_recovers_the_exact_deposit_and_second_order() {
    let knobs = [study::parse_knob_arg("resolution=0.005,0.00625").unwrap()];
    let plan = Plan::new(SCENE, Path::new("fake.toml"), &knobs).unwrap();
    let out = tmp("richardson");
    let s = run(&plan, &out, &fake(1.0));
    let k = &s.knobs[0];
    assert_eq!(k.knob, Knob::Resolution);
    assert_eq!(k.reference.as_deref(), Some("base"));
    let x = k
        .extrapolation
        .as_ref()
        .expect("three points with ratio 1.25");
    let exact = Deposit {
        h_f_over_r_i: 0.5,
        runout_ratio: 1.2,
        repose_angle_deg: 25.0,
        dissipated_energy_ratio: 0.8,
    };
    let got = x.deposit.expect("all four converge");
    for (g, e) in [
        (got.h_f_over_r_i, exact.h_f_over_r_i),
        (got.runout_ratio, exact.runout_ratio),
        (got.repose_angle_deg, exact.repose_angle_deg),
        (got.dissipated_energy_ratio, exact.dissipated_energy_ratio),
    ] {
        assert!((g - e).abs() < 1e-9, "{g} vs {e}");
    }
    match x.h_f_over_r_i {
        Extrapolation::Converged { order_p, ratio, .. } => {
            assert!((order_p - 2.0).abs() < 1e-6, "{order_p}");
            assert!((ratio - 1.25).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    // Errors of the base point (Δx = 4 mm) against the extrapolate, by hand:
    // h_f: 600·1.6e-5 / 0.5 = 1.92 %; r_f: 900·1.6e-5 / 2.2; α_r: 0.16°.
    let base = &k.entries[0];
    let e = base.errors_vs_extrapolate.unwrap();
    assert!((e.h_f_rel - 0.0192).abs() < 1e-9);
    assert!((e.r_f_rel - 900.0 * 1.6e-5 / 2.2).abs() < 1e-9);
    assert!((e.alpha_r_deg - 0.16).abs() < 1e-9);
    assert_eq!(base.errors_vs_reference.unwrap().score, 0.0);
}

#[test]
fn pareto_front_and_cheapest_within_tolerance_by_hand() {
    let knobs = [
        study::parse_knob_arg("resolution=0.005,0.00625").unwrap(),
        study::parse_knob_arg("stiffness=0.5").unwrap(),
    ];
    let plan = Plan::new(SCENE, Path::new("fake.toml"), &knobs).unwrap();
    let out = tmp("pareto");
    let runner = fake(1.0);
    let s = run(&plan, &out, &runner);
    let by = |n: &str| s.points.iter().find(|p| p.name == n).unwrap();
    // Seconds: base 1e-9/4e-3⁴ = 3.906, Δx 5 mm 1.6, Δx 6.25 mm 0.655, stiffness 5.
    assert!((by("base").wall_seconds.unwrap() - 3.90625).abs() < 1e-9);
    // h_f errors vs base (h = 0.5096): 5 mm 600·9e-6/0.5096 = 1.06 % (in), 6.25 mm
    // 600·2.30625e-5/0.5096 = 2.72 % (out). r_f and α_r are smaller relative to tolerance:
    // r_f 5 mm: 900·9e-6/2.2144 = 0.37 %; α_r 5 mm: 0.09°.
    let r5 = by("resolution_5e-3");
    assert!((r5.score.unwrap() - 600.0 * 9e-6 / 0.5096 / 0.02).abs() < 1e-9);
    assert_eq!(r5.within_tolerance, Some(true));
    assert_eq!(by("resolution_6.25e-3").within_tolerance, Some(false));
    // The model has no stiffness effect: the softer point is exact but costs more than base.
    assert_eq!(by("stiffness_5e-1").score, Some(0.0));
    // Front: base (3.9 s, 0), 5 mm (1.6 s, 0.53), 6.25 mm (0.66 s, 1.36) on it; the
    // stiffness point (5 s, 0) is beaten by base (cheaper, as accurate).
    assert!(
        by("base").on_pareto_front
            && r5.on_pareto_front
            && by("resolution_6.25e-3").on_pareto_front
    );
    assert!(!by("stiffness_5e-1").on_pareto_front);
    assert_eq!(
        s.cheapest_within_tolerance.as_deref(),
        Some("resolution_5e-3")
    );
    // The outputs exist and say the same.
    let o = study::write(&s, &out).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&o.study_json).unwrap()).unwrap();
    assert_eq!(json["cheapest_within_tolerance"], "resolution_5e-3");
    let svg = std::fs::read_to_string(&o.pareto_svg).unwrap();
    assert!(
        svg.contains("<svg")
            && svg.contains("wall-clock time of the run [s]")
            && svg.contains("Pareto front")
    );
    let html = std::fs::read_to_string(&o.index_html).unwrap();
    assert!(html.contains("resolution_5e-3") && html.contains("numerics.dx_m=5e-3"));
    // Resume: a second study with the same plan runs nothing.
    let again = fake(1.0);
    let _ = run(&plan, &out, &again);
    assert_eq!(runner.calls.load(Ordering::SeqCst), 4);
    assert_eq!(again.calls.load(Ordering::SeqCst), 0);
}

#[test]
fn wall_speed_claim_is_tested_from_the_numbers() {
    let knobs = [study::parse_knob_arg("wall_speed=1e-3,5e-4,2.5e-4").unwrap()];
    let plan = Plan::new(SCENE, Path::new("fake.toml"), &knobs).unwrap();
    // No effect at or below I = 1e-3: supported.
    let s = run(&plan, &tmp("claim-yes"), &fake(1e-3));
    let c = &s.wall_speed_claim;
    assert_eq!(c.midi_numbers, vec![2.5e-4, 5e-4, 1e-3]);
    assert_eq!(c.independent, Some(true), "{}", c.sentence);
    assert!(c.sentence.contains("support the paper"));
    // An effect above I = 1e-4: h_f at 1e-3 is 2·(1e-3 − 2.5e-4) = 0.0015 above h_f at
    // 2.5e-4 (0.5099), i.e. 0.29 %: within the default 2 %, outside a 0.1 % tolerance.
    let out = tmp("claim-no");
    let runs = study::execute(&plan.points, SCENE, &out, 1, &fake(1e-4), &mut |_| {}).unwrap();
    let s = study::analyse("fake", &plan, &runs, Tolerance::default());
    assert_eq!(s.wall_speed_claim.independent, Some(true));
    let s = study::analyse(
        "fake",
        &plan,
        &runs,
        study::parse_tolerance("h_f=0.1%").unwrap(),
    );
    let c = &s.wall_speed_claim;
    assert_eq!(c.independent, Some(false), "{}", c.sentence);
    let dh = c.max_errors.unwrap().h_f_rel;
    assert!(
        (dh - 2.0 * (1e-3 - 2.5e-4) / (0.5 + 600.0 * 1.6e-5 + 2.0 * 1.5e-4)).abs() < 1e-12,
        "{dh}"
    );
    // The default quick point alone (I = 1e-2) cannot test it.
    let plan = Plan::new(
        SCENE,
        Path::new("fake.toml"),
        &[(Knob::WallSpeed, vec![2e-2])],
    )
    .unwrap();
    let s = run(&plan, &tmp("claim-untested"), &fake(1.0));
    assert_eq!(s.wall_speed_claim.independent, None);
    assert!(s.wall_speed_claim.sentence.starts_with("Not tested"));
}

#[test]
fn richardson_recovers_the_exact_deposit_at_unequal_ratios() {
    // Δx = 4, 5 and 6.667 mm: ratios 1.25 and 4/3, the shape of a 2.5 / 3.33 / 5 mm study.
    let knobs = [study::parse_knob_arg("resolution=0.005,0.006666666666666667").unwrap()];
    let plan = Plan::new(SCENE, Path::new("fake.toml"), &knobs).unwrap();
    let out = tmp("richardson-unequal");
    let s = run(&plan, &out, &fake(1.0));
    let k = &s.knobs[0];
    let x = k.extrapolation.as_ref().expect("three completed points");
    let got = x.deposit.expect("all four converge");
    for (g, e) in [
        (got.h_f_over_r_i, 0.5),
        (got.runout_ratio, 1.2),
        (got.repose_angle_deg, 25.0),
        (got.dissipated_energy_ratio, 0.8),
    ] {
        assert!((g - e).abs() < 1e-9, "{g} vs {e}");
    }
    match x.runout_ratio {
        Extrapolation::Converged {
            order_p,
            ratio,
            coarse_ratio,
            ..
        } => {
            assert!((order_p - 2.0).abs() < 1e-6, "{order_p}");
            assert!((ratio - 1.25).abs() < 1e-12);
            assert!((coarse_ratio - 4.0 / 3.0).abs() < 1e-9);
        }
        other => panic!("{other:?}"),
    }
    assert!(
        k.convergence.contains("ratios 1.2500, 1.3333"),
        "{}",
        k.convergence
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_failed_point_is_reported_and_the_rest_analysed() {
    let knobs = [study::parse_knob_arg("resolution=0.005,0.00625").unwrap()];
    let plan = Plan::new(SCENE, Path::new("fake.toml"), &knobs).unwrap();
    let runner = Fake {
        threshold: 1.0,
        calls: AtomicUsize::new(0),
        fail: Some("numerics.dx_m=6.25e-3"),
    };
    let s = run(&plan, &tmp("failed"), &runner);
    let p = s
        .points
        .iter()
        .find(|p| p.name == "resolution_6.25e-3")
        .unwrap();
    assert!(p.failed.as_deref().unwrap().contains("fake failure"));
    assert!(p.score.is_none() && !p.on_pareto_front);
    let k = &s.knobs[0];
    assert!(k.extrapolation.is_none());
    assert!(
        k.convergence.contains("three completed points"),
        "{}",
        k.convergence
    );
    assert!(k.entries[1].errors_vs_reference.is_some());
}
