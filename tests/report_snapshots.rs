//! Snapshot regression of the report: report.json for a fixed synthetic set of runs,
//! the theory fit, and each SVG's structure. Everything is normalised first: numbers rounded to
//! 6 significant digits, no absolute paths. Correctness of the fits is tested separately
//! (reports/tests/fits.rs); these snapshots catch unintended changes.

use std::path::PathBuf;

use serde_json::Value;
use talus_reports::records::{load_runs, Method};
use talus_reports::synthetic::{write_run, SyntheticRun};

/// The fixed set: SPH at a = 0.55, 2, 5.5 and DEM at 0.55, 2, written under `root`.
fn fixed_runs(root: &str) -> Vec<PathBuf> {
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(root);
    let _ = std::fs::remove_dir_all(&base);
    [
        (Method::Sph, 0.55, 25.2, 1),
        (Method::Sph, 2.0, 24.8, 2),
        (Method::Sph, 5.5, 25.1, 3),
        (Method::Dem, 0.55, 24.0, 4),
        (Method::Dem, 2.0, 25.3, 6),
    ]
    .iter()
    .map(|&(m, a, alpha, seed)| {
        let dir = base.join(format!("{}-a{a}", m.label().to_lowercase()));
        write_run(&dir, &SyntheticRun::new(m, a, alpha, seed)).unwrap();
        dir
    })
    .collect()
}

/// Round every float to 6 significant digits and drop the `dir` keys (absolute paths).
fn normalise(v: &Value) -> Value {
    match v {
        Value::Number(n) if n.is_f64() => {
            let x = n.as_f64().unwrap();
            let s = format!("{x:.5e}");
            Value::from(s.parse::<f64>().unwrap())
        }
        Value::Array(a) => Value::Array(a.iter().map(normalise).collect()),
        Value::Object(o) => Value::Object(
            o.iter()
                .filter(|(k, _)| k.as_str() != "dir")
                .map(|(k, v)| (k.clone(), normalise(v)))
                .collect(),
        ),
        other => other.clone(),
    }
}

#[test]
fn report_json_of_the_fixed_synthetic_set() {
    let dirs = fixed_runs("report_snapshot_json");
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report_snapshot_json_out");
    let o = talus_reports::report_dirs(&dirs, &out).unwrap();
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(&o.report_json).unwrap()).unwrap();
    insta::assert_snapshot!(
        "report_json",
        serde_json::to_string_pretty(&normalise(&json)).unwrap()
    );
}

#[test]
fn theory_fit_over_the_paper_range() {
    let t = talus_reports::report::theory_report([0.55, 5.5], 25.0, 100).unwrap();
    insta::assert_snapshot!(
        "theory_fit",
        serde_json::to_string_pretty(&normalise(&serde_json::to_value(&t).unwrap())).unwrap()
    );
}

/// The structure of one SVG: counts of each element and every text label, numbers rounded.
fn svg_structure(svg: &str) -> String {
    let mut counts = std::collections::BTreeMap::<String, usize>::new();
    let mut texts = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        let name: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric())
            .collect();
        if name.is_empty() {
            continue;
        }
        *counts.entry(name.clone()).or_default() += 1;
        if name == "text" {
            if let (Some(s), Some(e)) = (rest.find('>'), rest.find("</text>")) {
                texts.push(round_numbers(rest[s + 1..e].trim()));
            }
        }
    }
    let mut out = String::from("elements:\n");
    for (k, v) in counts {
        out.push_str(&format!("  {k}: {v}\n"));
    }
    out.push_str("texts:\n");
    for t in texts {
        out.push_str(&format!("  {t}\n"));
    }
    out
}

/// Rewrite every decimal number in `s` with at most 4 significant digits.
fn round_numbers(s: &str) -> String {
    let mut out = String::new();
    let mut num = String::new();
    let flush = |num: &mut String, out: &mut String| {
        if !num.is_empty() {
            match num.parse::<f64>() {
                Ok(x) if num.contains('.') => {
                    out.push_str(&format!("{}", format!("{x:.3e}").parse::<f64>().unwrap()))
                }
                _ => out.push_str(num),
            }
            num.clear();
        }
    };
    for c in s.chars() {
        if c.is_ascii_digit() || (c == '.' && !num.is_empty()) {
            num.push(c);
        } else {
            flush(&mut num, &mut out);
            out.push(c);
        }
    }
    flush(&mut num, &mut out);
    out
}

#[test]
fn svg_structure_of_every_figure() {
    let dirs = fixed_runs("report_snapshot_svg");
    let runs = load_runs(&dirs).unwrap();
    let (_, figs) = talus_reports::output::assemble(&runs, &[]).unwrap();
    assert_eq!(
        figs.len(),
        14 + 2 * dirs.len(),
        "Figs. 3–12 and 14–17, then two time-series figures per run"
    );
    for f in figs {
        match &f.svg {
            Some(svg) => insta::assert_snapshot!(format!("svg_{}", f.id), svg_structure(svg)),
            None => insta::assert_snapshot!(
                format!("svg_{}", f.id),
                format!("missing: {}", f.missing.unwrap())
            ),
        }
    }
}
