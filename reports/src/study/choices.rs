//! `talus study choices`: the deposit under each value of the modelling choices that a
//! scene leaves open (any scene key: `numerics.viscosity_alpha=0.1,0.5`,
//! `numerics.wall_stress=geostatic,evolving`), one choice at a time around the scene, with
//! what each run cost. Unlike the accuracy study's knobs, a choice has no exact limit: the
//! table says what each value does, against the scene's own run and the paper.

use std::path::Path;

use serde::Serialize;

use super::analysis::Deposit;
use super::error::StudyError;
use super::plan::{lookup, stretched_time_limit, Point, BASE};
use crate::records::Summary;

/// One `--choice KEY=v1,v2,...`: a dotted scene key and the values to try, each as TOML
/// reads it (a bare word is a string, as `--set` takes it).
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    pub key: String,
    pub values: Vec<toml::Value>,
}

/// A `--set` value as `talus run --set` parses it: TOML, or else the text as a string.
fn set_value(raw: &str) -> toml::Value {
    format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()))
}

/// The value as a `--set` writes it and as the table shows it (strings bare).
fn shown(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// `KEY=v1,v2,...` → [`Choice`]; the key a dotted path of letters, digits, `_` and `-`.
pub fn parse_choice_arg(arg: &str) -> Result<Choice, StudyError> {
    let err = |why: &str| StudyError::Choice {
        arg: arg.to_string(),
        why: why.to_string(),
    };
    let (key, list) = arg
        .split_once('=')
        .ok_or_else(|| err("expected KEY=v1,v2,... (e.g. numerics.viscosity_alpha=0.1,0.5)"))?;
    let key = key.trim();
    let bare = |k: &str| {
        !k.is_empty()
            && k.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    };
    if !key.split('.').all(bare) {
        return Err(err(
            "the key must be a dotted scene key of letters, digits, `_` and `-` (e.g. numerics.wall_stress)",
        ));
    }
    let values: Vec<toml::Value> = list
        .split(',')
        .map(str::trim)
        .filter(|v| !v.is_empty())
        .map(set_value)
        .collect();
    if values.is_empty() {
        return Err(err("no values: give at least one after `=`"));
    }
    Ok(Choice {
        key: key.to_string(),
        values,
    })
}

/// One row of the table: a choice's value and the point that runs it.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub key: String,
    pub value: String,
    /// `base` where the value is the scene's own.
    pub point: String,
}

/// The points to run (base first) and the table's rows, one per choice and value, the
/// scene's own value first.
#[derive(Debug, Clone, Serialize)]
pub struct ChoicePlan {
    pub points: Vec<Point>,
    pub rows: Vec<Row>,
}

/// A run-directory name for `key = value`: the key and the value, with anything but
/// letters, digits, `.`, `_` and `-` made `_`.
fn point_name(key: &str, value: &toml::Value) -> String {
    let clean: String = shown(value)
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{key}_{clean}")
}

/// A number's value, integer or float.
fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or(v.as_integer().map(|i| i as f64))
}

/// Whether two values are the same choice (an integer and a float of one value are).
fn same(a: &toml::Value, b: &toml::Value) -> bool {
    match (number(a), number(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

impl ChoicePlan {
    /// Plan the choices on the scene `table` (the file with the `fixed` overrides applied,
    /// as `talus run --set` applies them); every run gets the `fixed` overrides first.
    /// `default_of(key)`: the value a scene has when it leaves `key` out (the solver's
    /// default), so that a value equal to it is the base run, not a second copy of it.
    pub fn new(
        table: &toml::Table,
        fixed: &[String],
        choices: &[Choice],
        default_of: &dyn Fn(&str) -> Option<toml::Value>,
    ) -> ChoicePlan {
        let mut points = vec![Point {
            name: BASE.into(),
            sets: fixed.to_vec(),
        }];
        let mut rows = Vec::new();
        for c in choices {
            let base = lookup(table, &c.key)
                .cloned()
                .or_else(|| default_of(&c.key));
            // The scene's own run first: its value, or "unset" where the key has no default
            // that a value could equal (the solver then derives it).
            rows.push(Row {
                key: c.key.clone(),
                value: base.as_ref().map_or("unset".into(), shown),
                point: BASE.into(),
            });
            let mut tried: Vec<&toml::Value> = base.iter().collect();
            for v in &c.values {
                if tried.iter().any(|w| same(v, w)) {
                    continue;
                }
                tried.push(v);
                let name = point_name(&c.key, v);
                if !points.iter().any(|p| p.name == name) {
                    let mut sets = fixed.to_vec();
                    sets.push(format!("{}={}", c.key, v));
                    if c.key == "wall.midi_number" {
                        let (b, m) = (base.as_ref().and_then(number), number(v));
                        sets.extend(
                            b.zip(m)
                                .and_then(|(b, m)| stretched_time_limit(table, b, m)),
                        );
                    }
                    points.push(Point {
                        name: name.clone(),
                        sets,
                    });
                }
                rows.push(Row {
                    key: c.key.clone(),
                    value: shown(v),
                    point: name,
                });
            }
        }
        ChoicePlan { points, rows }
    }
}

/// A row's run: its deposit, its cost, and both against the base run.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    pub key: String,
    pub value: String,
    pub point: String,
    /// `None` where the run did not complete (see `failure`).
    pub deposit: Option<Deposit>,
    pub wall_seconds: Option<f64>,
    pub steps: Option<u64>,
    /// Deposit minus the base run's, signed (α_r in degrees).
    pub minus_base: Option<Deposit>,
    /// Wall seconds over the base run's.
    pub cost_ratio: Option<f64>,
    pub failure: Option<String>,
}

/// The study: its command and one outcome per row (the scene's own value first).
#[derive(Debug, Clone, Serialize)]
pub struct ChoiceStudy {
    pub scene: String,
    pub command: String,
    pub rows: Vec<Outcome>,
}

/// Compare every row's run with the base run. `runs`: one result per point of `plan`, in
/// its order.
pub fn analyse(
    scene: &str,
    command: &str,
    plan: &ChoicePlan,
    runs: &[Result<Summary, String>],
) -> ChoiceStudy {
    let run_of = |point: &str| {
        plan.points
            .iter()
            .position(|p| p.name == point)
            .and_then(|i| runs.get(i))
    };
    let base = run_of(BASE).and_then(|r| r.as_ref().ok());
    let rows = plan
        .rows
        .iter()
        .map(|row| {
            let run = run_of(&row.point);
            let summary = run.and_then(|r| r.as_ref().ok());
            let deposit = summary.map(Deposit::of);
            let minus_base = deposit.zip(base.map(Deposit::of)).map(|(d, b)| Deposit {
                h_f_over_r_i: d.h_f_over_r_i - b.h_f_over_r_i,
                runout_ratio: d.runout_ratio - b.runout_ratio,
                repose_angle_deg: d.repose_angle_deg - b.repose_angle_deg,
                dissipated_energy_ratio: d.dissipated_energy_ratio - b.dissipated_energy_ratio,
            });
            let cost_ratio = summary
                .zip(base)
                .filter(|(_, b)| b.wall_seconds > 0.0)
                .map(|(s, b)| s.wall_seconds / b.wall_seconds);
            Outcome {
                key: row.key.clone(),
                value: row.value.clone(),
                point: row.point.clone(),
                deposit,
                wall_seconds: summary.map(|s| s.wall_seconds),
                steps: summary.map(|s| s.steps),
                minus_base,
                cost_ratio,
                failure: run.and_then(|r| r.as_ref().err().cloned()),
            }
        })
        .collect();
    ChoiceStudy {
        scene: scene.to_string(),
        command: command.to_string(),
        rows,
    }
}

/// The table as Markdown: one row per choice and value, the scene's own value marked.
pub fn markdown(s: &ChoiceStudy) -> String {
    let mut out = format!(
        "`{}`\n\n| choice | value | α_r | h_f/r_i | (r_f − r_i)/r_i | ΔE/E_Pi | Δα_r | Δ(h_f/r_i) | Δ runout | wall s | cost × |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
        s.command
    );
    for r in &s.rows {
        let value = if r.point == BASE {
            format!("{} (scene)", r.value)
        } else {
            r.value.clone()
        };
        let cells = match &r.deposit {
            Some(d) => {
                let delta = |f: fn(&Deposit) -> f64, digits: usize, unit: &str| match &r.minus_base
                {
                    Some(m) if r.point != BASE => format!("{:+.*}{unit}", digits, f(m)),
                    _ => "–".to_string(),
                };
                format!(
                    "{:.2}° | {:.3} | {:.3} | {:.3} | {} | {} | {} | {:.0} | {}",
                    d.repose_angle_deg,
                    d.h_f_over_r_i,
                    d.runout_ratio,
                    d.dissipated_energy_ratio,
                    delta(|d| d.repose_angle_deg, 2, "°"),
                    delta(|d| d.h_f_over_r_i, 3, ""),
                    delta(|d| d.runout_ratio, 3, ""),
                    r.wall_seconds.unwrap_or(f64::NAN),
                    r.cost_ratio.map_or("–".into(), |c| format!("{c:.2}")),
                )
            }
            None => format!(
                "**not complete**: {} | | | | | | | | |",
                r.failure.as_deref().unwrap_or("no run").replace('|', "/")
            ),
        };
        out.push_str(&format!("| `{}` | {value} | {cells} |\n", r.key));
    }
    out
}

/// Write `choices.json` and `choices.md` into `out`; returns the Markdown's path.
pub fn write(s: &ChoiceStudy, out: &Path) -> Result<std::path::PathBuf, StudyError> {
    let json = serde_json::to_string_pretty(s).expect("a choice study serialises") + "\n";
    super::put(out, "choices.json", json)?;
    super::put(out, "choices.md", markdown(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPH: &str = "[scene]\nmethod = \"sph\"\n[geometry]\naspect_ratio = 2\nr_i_m = 0.0498\n[numerics]\nviscosity_alpha = 0.5\n";

    fn table(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    fn defaults(key: &str) -> Option<toml::Value> {
        (key == "numerics.wall_stress").then(|| toml::Value::String("geostatic".into()))
    }

    /// Each row's value and the point that runs it.
    fn value_and_point(plan: &ChoicePlan) -> Vec<(&str, &str)> {
        plan.rows
            .iter()
            .map(|r| (r.value.as_str(), r.point.as_str()))
            .collect()
    }

    #[test]
    fn choice_args_parse_like_set_values_and_bad_ones_name_the_problem() {
        let c = parse_choice_arg("numerics.wall_stress=geostatic, evolving").unwrap();
        assert_eq!(c.key, "numerics.wall_stress");
        assert_eq!(
            c.values,
            vec![
                toml::Value::String("geostatic".into()),
                toml::Value::String("evolving".into())
            ]
        );
        let c = parse_choice_arg("numerics.viscosity_alpha=0.1,1").unwrap();
        assert_eq!(
            c.values,
            vec![toml::Value::Float(0.1), toml::Value::Integer(1)]
        );
        for (bad, says) in [
            ("numerics.viscosity_alpha", "expected KEY=v1"),
            ("numerics viscosity=1", "dotted scene key"),
            ("numerics.viscosity_alpha=", "no values"),
        ] {
            let e = parse_choice_arg(bad).unwrap_err().to_string();
            assert!(e.contains(says) && e.contains("--choice"), "{bad}: {e}");
        }
    }

    #[test]
    fn the_scenes_own_value_and_the_default_are_the_base_run_and_others_one_point_each() {
        let choices = [
            parse_choice_arg("numerics.viscosity_alpha=0.1,0.5").unwrap(),
            parse_choice_arg("numerics.wall_stress=evolving,geostatic").unwrap(),
            parse_choice_arg("effects.density_diffusion=true").unwrap(),
        ];
        let plan = ChoicePlan::new(&table(SPH), &[], &choices, &defaults);
        let names: Vec<&str> = plan.points.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "base",
                "numerics.viscosity_alpha_0.1",
                "numerics.wall_stress_evolving",
                "effects.density_diffusion_true"
            ]
        );
        assert_eq!(
            plan.points[2].sets,
            vec!["numerics.wall_stress=\"evolving\"".to_string()]
        );
        // The scene's value first (0.5 written in the file, geostatic by default); a key
        // with no known default has an "unset" base row.
        assert_eq!(
            value_and_point(&plan),
            [
                ("0.5", "base"),
                ("0.1", "numerics.viscosity_alpha_0.1"),
                ("geostatic", "base"),
                ("evolving", "numerics.wall_stress_evolving"),
                ("unset", "base"),
                ("true", "effects.density_diffusion_true"),
            ]
        );
    }

    #[test]
    fn an_integer_value_equal_to_the_scenes_float_is_the_base_run() {
        let c = [parse_choice_arg("geometry.aspect_ratio=2,2.0,3").unwrap()];
        let plan = ChoicePlan::new(&table(SPH), &[], &c, &defaults);
        assert_eq!(plan.points.len(), 2);
        assert_eq!(plan.rows.len(), 2);
    }

    /// A slower wall gets the scene's time limit stretched by the speed ratio, as the
    /// accuracy study's wall-speed knob does; a faster one keeps it.
    #[test]
    fn a_slower_wall_choice_stretches_the_time_limit() {
        let text = format!("{SPH}[wall]\nmidi_number = 1e-2\n[stop]\nmax_time_s = 3.0\n");
        let c = [parse_choice_arg("wall.midi_number=1e-3,2e-2").unwrap()];
        let plan = ChoicePlan::new(&table(&text), &[], &c, &defaults);
        assert_eq!(
            plan.points[1].sets,
            ["wall.midi_number=0.001", "stop.max_time_s=3e1"]
        );
        assert_eq!(plan.points[2].sets, ["wall.midi_number=0.02"]);
    }

    /// The fixed overrides go first into every run, the base included; the base value is
    /// the table's, which the caller made with them (as `talus run --set` does).
    #[test]
    fn fixed_sets_go_to_every_run_and_the_base_value_is_the_tables() {
        let c = [parse_choice_arg("numerics.wall_stress=geostatic,evolving").unwrap()];
        let fixed = ["numerics.wall_stress=evolving".to_string()];
        let with_fixed = format!("{SPH}wall_stress = \"evolving\"\n");
        let plan = ChoicePlan::new(&table(&with_fixed), &fixed, &c, &defaults);
        assert_eq!(plan.points[0].sets, fixed);
        assert_eq!(
            plan.points[1].sets,
            vec![
                fixed[0].clone(),
                "numerics.wall_stress=\"geostatic\"".into()
            ]
        );
        assert_eq!(
            value_and_point(&plan),
            [
                ("evolving", "base"),
                ("geostatic", "numerics.wall_stress_geostatic")
            ]
        );
    }
}
