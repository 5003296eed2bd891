//! `talus theory` end to end: snapshots of the JSON and the table, and its error handling.
//! The numbers' correctness is established by `theory/tests/quadrature.rs`; the snapshots guard
//! against regressions, and the spot checks below tie them to an independent quadrature of the
//! deposit profile (adaptive Simpson, 4 decimals).

use std::process::{Command, Output};

// The theory crate's independent quadrature of the deposit shape (no closed forms).
#[path = "../theory/tests/common/mod.rs"]
mod common;

fn talus(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(args)
        .output()
        .expect("run the talus binary")
}

const PAPER_ASPECTS: [&str; 12] = [
    "--aspect", "0.3", "--aspect", "0.55", "--aspect", "0.81", "--aspect", "1", "--aspect", "2",
    "--aspect", "5.5",
];

fn stdout_of(args: &[&str]) -> String {
    let out = talus(args);
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty());
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn json_snapshot_at_25_degrees() {
    let mut args = vec!["theory", "--repose-deg", "25", "--json"];
    args.extend(PAPER_ASPECTS);
    let json = stdout_of(&args);
    insta::assert_snapshot!("theory_json_25deg", json);

    // Spot checks against an independent quadrature of the profile (α_r = 25°, 4 decimals).
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 6);
    let near = |x: &serde_json::Value, y: f64| (x.as_f64().unwrap() - y).abs() < 5e-5;
    assert_eq!(rows[1]["regime"], "truncated-cone");
    assert!(near(&rows[1]["runout_over_r_i"], 0.5300) && near(&rows[1]["d_over_cbrt_v"], 0.6365));
    assert!(near(&rows[1]["dissipated_fraction"], 0.3697));
    assert_eq!(rows[4]["regime"], "cone");
    assert!(near(&rows[4]["h_f_over_r_i"], 1.0927) && near(&rows[4]["runout_over_r_i"], 1.3433));
    assert!(
        near(&rows[4]["d_over_cbrt_v"], 1.3056) && near(&rows[4]["dissipated_fraction"], 0.7268)
    );
    assert!(near(&rows[0]["a_t"], 0.80767));
}

#[test]
fn json_agrees_with_independent_quadrature_to_1e9() {
    for deg in ["20", "25", "30"] {
        let mut args = vec!["theory", "--repose-deg", deg, "--json"];
        args.extend(PAPER_ASPECTS);
        let v: Vec<serde_json::Value> = serde_json::from_str(&stdout_of(&args)).unwrap();
        for p in v {
            let f = |k: &str| p[k].as_f64().unwrap();
            let a = f("aspect_ratio");
            let q = common::deposit_over_z(a, deg.parse().unwrap());
            for (k, want) in [
                ("h_f_over_r_i", q.h_f),
                ("r_f_over_r_i", q.r_f),
                ("runout_over_r_i", q.runout()),
                ("d_over_cbrt_v", q.d_over_cbrt_v(a)),
                ("dissipated_fraction", q.dissipated_fraction()),
            ] {
                assert!(
                    common::rel(f(k), want) < 1e-9,
                    "a={a} {deg}°: {k} {} vs {want}",
                    f(k)
                );
            }
        }
    }
}

#[test]
fn table_snapshot_at_25_degrees() {
    let mut args = vec!["theory"];
    args.extend(PAPER_ASPECTS);
    insta::assert_snapshot!("theory_table_25deg", stdout_of(&args));
}

#[test]
fn default_aspects_are_the_paper_set() {
    let mut args = vec!["theory", "--json"];
    assert_eq!(stdout_of(&args), {
        args.extend(PAPER_ASPECTS);
        stdout_of(&args)
    });
}

#[test]
fn range_gives_n_evenly_spaced_aspect_ratios() {
    let json = stdout_of(&["theory", "--range", "0.3:5.5:50", "--json"]);
    let v: Vec<serde_json::Value> = serde_json::from_str(&json).unwrap();
    assert_eq!(v.len(), 50);
    let a: Vec<f64> = v
        .iter()
        .map(|p| p["aspect_ratio"].as_f64().unwrap())
        .collect();
    assert_eq!((a[0], a[49]), (0.3, 5.5));
    for w in a.windows(2) {
        assert!((w[1] - w[0] - 5.2 / 49.0).abs() < 1e-12);
    }
}

#[test]
fn repose_angle_changes_a_t() {
    let json = stdout_of(&["theory", "--repose-deg", "30", "--aspect", "1", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    // √3 tan 30° = 1 exactly.
    assert!((v[0]["a_t"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert_eq!(v[0]["repose_angle_deg"], 30.0);
}

fn assert_fails(args: &[&str], needles: &[&str]) {
    let out = talus(args);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
    let err = String::from_utf8_lossy(&out.stderr);
    for n in needles {
        assert!(err.contains(n), "{args:?}: stderr {err:?} lacks {n:?}");
    }
}

#[test]
fn bad_input_fails_on_stderr_naming_the_flag_and_range() {
    assert_fails(
        &["theory", "--repose-deg", "90"],
        &["--repose-deg", "0 < repose_deg < 90"],
    );
    assert_fails(
        &["theory", "--repose-deg", "-3"],
        &["--repose-deg", "0 < repose_deg < 90"],
    );
    assert_fails(&["theory", "--repose-deg", "NaN"], &["--repose-deg"]);
    assert_fails(&["theory", "--aspect", "0"], &["--aspect 0", "> 0"]);
    assert_fails(
        &["theory", "--aspect", "1", "--aspect", "-2", "--json"],
        &["--aspect -2", "> 0"],
    );
    assert_fails(&["theory", "--aspect", "inf"], &["--aspect inf", "finite"]);
    assert_fails(&["theory", "--range", "0:2:5"], &["--range 0", "> 0"]);
    assert_fails(&["theory", "--range", "0.3:5.5"], &["START:END:N"]);
    assert_fails(&["theory", "--range", "1:2:0"], &["N"]);
    assert_fails(&["theory", "--aspect", "abc"], &["--aspect"]);
}

#[test]
fn help_explains_every_flag_with_units() {
    let help = stdout_of(&["theory", "--help"]);
    for flag in [
        "--repose-deg",
        "--aspect",
        "--range",
        "--json",
        "[degrees]",
        "h_i/r_i",
        "START:END:N",
    ] {
        assert!(help.contains(flag), "help lacks {flag}");
    }
}
