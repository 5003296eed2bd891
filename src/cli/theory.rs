//! `talus theory`: the closed-form final deposit (paper Eqs. 20–26) as a table or JSON.

use std::fmt::Write as _;

use talus_theory::{predict, Prediction};

use super::CliResult;

const AFTER_HELP: &str = "\
For each aspect ratio a = h_i/r_i (initial height over initial radius) prints the regime
(truncated cone for a <= a_t = sqrt(3) tan(alpha_r), cone above), the final height h_f/r_i,
final radius r_f/r_i, runout (r_f - r_i)/r_i, Lube's runout length d/V_i^(1/3) with
d = sqrt((r_f - r_i)^2 + h_i^2) and V_i = pi r_i^2 h_i, and the dissipated fraction of the
initial potential energy dE/E_Pi. All lengths are normalised by r_i; all outputs are
dimensionless. The printed slips in the paper's Eqs. 22a, 22b, 25b and 26a are corrected
(see theory/README.md).

Examples:
  talus theory --repose-deg 25 --aspect 0.55 --aspect 2
  talus theory --range 0.3:5.5:50 --json";

/// The paper's aspect ratios (0.55, 1, 2, 5.5) with 0.3 below them and 0.81 just above
/// a_t = 0.8077 (Eq. 23 at 25°), used when neither
/// `--aspect` nor `--range` is given.
const DEFAULT_ASPECTS: [f64; 6] = [0.3, 0.55, 0.81, 1.0, 2.0, 5.5];

/// `talus theory` flags. The help text beyond the one-line summary (set in `main.rs`) is the
/// `after_help` below, so it shows with both `-h` and `--help`.
#[derive(clap::Args, Debug)]
#[command(after_help = AFTER_HELP)]
pub struct Args {
    /// Repose angle α_r of the deposit surface [degrees], 0 < α_r < 90.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 25.0,
        allow_negative_numbers = true
    )]
    repose_deg: f64,

    /// Initial aspect ratio a = h_i/r_i [-], > 0. Repeat for several.
    /// Without --aspect or --range: 0.3, 0.55, 0.81, 1, 2, 5.5.
    #[arg(long = "aspect", value_name = "A", allow_negative_numbers = true)]
    aspects: Vec<f64>,

    /// N evenly spaced aspect ratios from START to END inclusive [-], e.g. 0.3:5.5:50.
    /// Added after any --aspect values.
    #[arg(long, value_name = "START:END:N", value_parser = parse_range, allow_hyphen_values = true)]
    range: Option<AspectRange>,

    /// Print a JSON array of predictions (keys: aspect_ratio, repose_angle_deg, regime, a_t,
    /// h_f_over_r_i, r_f_over_r_i, runout_over_r_i, d_over_cbrt_v, dissipated_fraction)
    /// instead of the table.
    #[arg(long)]
    json: bool,
}

/// `--range START:END:N`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AspectRange {
    start: f64,
    end: f64,
    n: usize,
}

impl AspectRange {
    /// N points from start to end inclusive; the last one is exactly `end`.
    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.n).map(move |k| {
            if k + 1 == self.n && self.n > 1 {
                self.end
            } else if self.n == 1 {
                self.start
            } else {
                self.start + (self.end - self.start) * k as f64 / (self.n - 1) as f64
            }
        })
    }
}

fn parse_range(s: &str) -> Result<AspectRange, String> {
    let parts: Vec<&str> = s.split(':').collect();
    let [start, end, n] = parts[..] else {
        return Err(format!("expected START:END:N (e.g. 0.3:5.5:50), got {s:?}"));
    };
    let number = |what: &str, v: &str| -> Result<f64, String> {
        match v.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(format!(
                "{what} {v:?} is not a finite number (expected START:END:N, e.g. 0.3:5.5:50)"
            )),
        }
    };
    let (start, end) = (number("START", start)?, number("END", end)?);
    let n = match n.trim().parse::<usize>() {
        Ok(n) if (1..=1_000_000).contains(&n) => n,
        _ => return Err(format!("N {n:?} must be a whole number from 1 to 1000000")),
    };
    if n == 1 && start != end {
        return Err(format!("N = 1 needs START = END, got {start}:{end}:1"));
    }
    Ok(AspectRange { start, end, n })
}

pub fn main(args: Args) -> CliResult {
    let mut aspects: Vec<(f64, &str)> = args.aspects.iter().map(|&a| (a, "--aspect")).collect();
    if let Some(range) = &args.range {
        aspects.extend(range.values().map(|a| (a, "--range")));
    }
    if aspects.is_empty() {
        aspects = DEFAULT_ASPECTS.iter().map(|&a| (a, "default")).collect();
    }
    // Validate everything before printing anything.
    let predictions = aspects
        .iter()
        .map(|&(a, flag)| {
            predict(a, args.repose_deg).map_err(|e| match e {
                talus_theory::TheoryError::ReposeAngle { .. } => format!("--repose-deg: {e}"),
                _ => format!("{flag} {a}: {e}"),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let out = if args.json {
        serde_json::to_string_pretty(&predictions)? + "\n"
    } else {
        table(args.repose_deg, &predictions)
    };
    print!("{out}");
    Ok(())
}

/// A fixed-width table with a header that states the angle, a_t and the normalisation.
fn table(repose_deg: f64, predictions: &[Prediction]) -> String {
    let a_t = predictions.first().map_or(f64::NAN, |p| p.a_t);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Closed-form final deposit (paper Eqs. 20-26, slips in 22a/22b/25b/26a corrected)"
    );
    let _ = writeln!(
        s,
        "repose angle α_r = {repose_deg}°, transitional aspect ratio a_t = √3 tan α_r = {a_t:.5}"
    );
    let _ = writeln!(
        s,
        "lengths over the initial radius r_i; d = √((r_f − r_i)² + h_i²), V_i = π r_i² h_i"
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{:>8}  {:<14}  {:>8}  {:>8}  {:>13}  {:>11}  {:>8}",
        "a", "regime", "h_f/r_i", "r_f/r_i", "(r_f-r_i)/r_i", "d/V_i^(1/3)", "ΔE/E_Pi"
    );
    for p in predictions {
        let _ = writeln!(
            s,
            "{:>8}  {:<14}  {:>8.4}  {:>8.4}  {:>13.4}  {:>11.4}  {:>8.4}",
            format_aspect(p.aspect_ratio),
            p.regime.as_str(),
            p.h_f_over_r_i,
            p.r_f_over_r_i,
            p.runout_over_r_i,
            p.d_over_cbrt_v,
            p.dissipated_fraction
        );
    }
    s
}

/// Aspect ratios as given when short (0.55), else to 4 decimals (range values).
fn format_aspect(a: f64) -> String {
    let plain = format!("{a}");
    if plain.len() <= 8 {
        plain
    } else {
        format!("{a:.4}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_is_inclusive_and_evenly_spaced() {
        let r = parse_range("0.3:5.5:50").unwrap();
        let v: Vec<f64> = r.values().collect();
        assert_eq!(v.len(), 50);
        assert_eq!(v[0], 0.3);
        assert_eq!(v[49], 5.5);
        assert!((v[1] - v[0] - 5.2 / 49.0).abs() < 1e-12);
        assert_eq!(
            parse_range("2:2:1").unwrap().values().collect::<Vec<_>>(),
            [2.0]
        );
    }

    #[test]
    fn bad_ranges_are_explained() {
        for bad in ["0.3:5.5", "a:1:3", "0:1:0", "0:1:x", "0:inf:3", "0:1:1"] {
            let e = parse_range(bad).unwrap_err();
            assert!(e.contains("START") || e.contains('N'), "{bad}: {e}");
        }
    }
}
