//! The study's plan: the scene's base point and, for each knob, a one-at-a-time sweep of
//! points around it, each point a list of `--set key.path=value` overrides of the scene.

use std::path::Path;

use serde::Serialize;

use super::error::StudyError;
use super::knob::{Knob, Mapping, ALL_KNOBS};
use crate::records::Method;

/// Name of the scene's own point (no overrides).
pub const BASE: &str = "base";

/// One run of the study.
#[derive(Debug, Clone, Serialize)]
pub struct Point {
    /// Run-directory name: `base` or `KNOB_VALUE` (e.g. `resolution_6.85e-3`).
    pub name: String,
    /// The `--set` overrides of the scene (empty for the base point).
    pub sets: Vec<String>,
}

/// One knob's sweep: its values from the most to the least accurate (η ascending, see
/// [`Knob::eta`]) and the point that runs each.
#[derive(Debug, Clone, Serialize)]
pub struct Sweep {
    pub knob: Knob,
    /// The scene's own value of the knob (1 for the stiffness scale).
    pub base_value: f64,
    pub values: Vec<f64>,
    pub points: Vec<String>,
}

/// Every point to run (base first, no duplicates) and every knob's sweep over them.
#[derive(Debug, Clone, Serialize)]
pub struct Plan {
    pub method: Method,
    pub points: Vec<Point>,
    pub sweeps: Vec<Sweep>,
    /// Knobs left out of a default study, and why.
    pub notes: Vec<String>,
}

/// The value a scene field has when the file leaves it out: the `Default`s of `SphScene`
/// and `DemScene` (sims/src/sph/scene.rs, sims/src/dem/scene.rs) and of `WallSpec`
/// (Midi number 1e-3, sims/src/scene/common.rs). `None`: no default known.
fn field_default(method: Method, path: &str) -> Option<f64> {
    Some(match (method, path) {
        (_, "wall.midi_number") => 1e-3,
        (Method::Sph, "numerics.dx_m") => 0.005,
        (Method::Sph, "numerics.time_step_factor") => 1.0,
        (Method::Sph, "material.bulk_modulus_pa") => 5.0e6,
        (Method::Dem, "material.diameter_m") => 0.32e-3,
        (Method::Dem, "numerics.dt_factor") => 0.04,
        (Method::Dem, "contact.k_n_n_per_m") => 14_500.0,
        (Method::Dem, "contact.k_s_n_per_m") => 12_000.0,
        (Method::Dem, p) if p.ends_with(".k_n_n_per_m") => 13_000.0,
        (Method::Dem, p) if p.ends_with(".k_s_n_per_m") => 11_000.0,
        _ => return None,
    })
}

/// A slower wall needs proportionally longer to leave the deposit: a scene's own safety
/// limit `stop.max_time_s` (sized for its own Midi number `base`) is stretched by base / I
/// for a slower `midi`, or the slow runs would all end at the limit, not at rest.
pub(super) fn stretched_time_limit(table: &toml::Table, base: f64, midi: f64) -> Option<String> {
    let t = lookup(table, "stop.max_time_s")?.as_float()?;
    (midi < base).then(|| format!("stop.max_time_s={}", fmt(t * base / midi)))
}

/// Eq. 19's particle size d_p defaults to the resolution (SPH Δx, DEM grain diameter), so a
/// finer point would also get a proportionally faster wall. A resolution point keeps the
/// scene's own wall speed: d_p is pinned at the scene's `base` resolution, unless the scene
/// gives d_p or u_r itself (or releases the wall).
fn pinned_wall_speed(table: &toml::Table, base: f64) -> Option<String> {
    let set = |k: &str| lookup(table, k).is_some();
    let release = lookup(table, "wall.motion").and_then(|v| v.as_str()) == Some("release");
    (!release && !set("wall.midi_grain_size_m") && !set("wall.u_r_m_per_s"))
        .then(|| format!("wall.midi_grain_size_m={}", fmt(base)))
}

pub(super) fn lookup<'a>(table: &'a toml::Table, path: &str) -> Option<&'a toml::Value> {
    let mut parts = path.split('.');
    let mut v = table.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

/// The scene's value of `path` (or its default), as a number.
fn field_value(
    table: &toml::Table,
    method: Method,
    path: &str,
    file: &Path,
) -> Result<f64, StudyError> {
    let scene_err = |why: String| StudyError::Scene {
        path: file.to_path_buf(),
        why,
    };
    match lookup(table, path) {
        Some(toml::Value::Float(x)) => Ok(*x),
        Some(toml::Value::Integer(i)) => Ok(*i as f64),
        Some(other) => Err(scene_err(format!("{path} = {other}: expected a number"))),
        None => field_default(method, path).ok_or_else(|| {
            scene_err(format!(
                "{path} is missing and has no default: write it in the scene"
            ))
        }),
    }
}

/// Why `knob` cannot be studied on this scene, if it cannot.
fn inapplicable(table: &toml::Table, knob: Knob) -> Option<String> {
    if knob != Knob::WallSpeed {
        return None;
    }
    if lookup(table, "wall.motion").and_then(|v| v.as_str()) == Some("release") {
        return Some("wall_speed: the scene releases the wall (wall.motion = \"release\"), so there is no wall speed to vary".into());
    }
    lookup(table, "wall.u_r_m_per_s").map(|_| {
        "wall_speed: the scene fixes wall.u_r_m_per_s, which overrides wall.midi_number; remove it to study the Midi number".into()
    })
}

/// `{:e}` keeps every digit and always parses as a TOML float.
fn fmt(v: f64) -> String {
    format!("{v:e}")
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

impl Plan {
    /// Plan the study of the scene `text` (read from `file`). `requested`: the knobs given
    /// with `--knob` and their values; empty = every knob on its default grid. The scene's
    /// own value is always added to a knob's values.
    pub fn new(
        text: &str,
        file: &Path,
        requested: &[(Knob, Vec<f64>)],
    ) -> Result<Plan, StudyError> {
        let scene_err = |why: String| StudyError::Scene {
            path: file.to_path_buf(),
            why,
        };
        let table: toml::Table = text
            .parse()
            .map_err(|e| scene_err(format!("invalid TOML: {e}")))?;
        let method = match lookup(&table, "scene.method").and_then(|v| v.as_str()) {
            Some("sph") => Method::Sph,
            Some("dem") => Method::Dem,
            other => {
                return Err(scene_err(format!(
                    "scene.method = {other:?}: expected \"sph\" or \"dem\""
                )))
            }
        };
        let mut notes = Vec::new();
        let mut knobs: Vec<(Knob, Option<Vec<f64>>)> = Vec::new();
        if requested.is_empty() {
            for k in ALL_KNOBS {
                match inapplicable(&table, k) {
                    Some(why) => notes.push(format!("left out {why}")),
                    None => knobs.push((k, None)),
                }
            }
        } else {
            for (k, v) in requested {
                if let Some(why) = inapplicable(&table, *k) {
                    return Err(scene_err(why));
                }
                match knobs.iter_mut().find(|(kk, _)| kk == k) {
                    Some((_, Some(vals))) => vals.extend(v),
                    _ => knobs.push((*k, Some(v.clone()))),
                }
            }
        }
        let mut points = vec![Point {
            name: BASE.into(),
            sets: Vec::new(),
        }];
        let mut sweeps = Vec::new();
        for (knob, given) in knobs {
            let fields = knob.fields(method);
            let base_value = match fields[0].1 {
                Mapping::Direct => field_value(&table, method, fields[0].0, file)?,
                Mapping::Scale => 1.0,
            };
            // Default values to 6 significant digits, so names and `--set`s read 6.85e-3,
            // not 6.849999999999999e-3.
            let round = |v: f64| format!("{v:.5e}").parse::<f64>().unwrap_or(v);
            let mut values = given.unwrap_or_else(|| {
                knob.default_factors()
                    .map(|f| round(f * base_value))
                    .to_vec()
            });
            values.push(base_value);
            values.sort_by(|a, b| knob.eta(*a).total_cmp(&knob.eta(*b)));
            values.dedup_by(|a, b| same(*a, *b));
            let mut names = Vec::new();
            for &v in &values {
                if same(v, base_value) {
                    names.push(BASE.to_string());
                    continue;
                }
                let sets = fields
                    .iter()
                    .map(|&(path, map)| {
                        Ok(match map {
                            Mapping::Direct => format!("{path}={}", fmt(v)),
                            Mapping::Scale => format!(
                                "{path}={}",
                                fmt(v * field_value(&table, method, path, file)?)
                            ),
                        })
                    })
                    .collect::<Result<Vec<_>, StudyError>>()?;
                let mut sets = sets;
                match knob {
                    Knob::WallSpeed => sets.extend(stretched_time_limit(&table, base_value, v)),
                    Knob::Resolution => sets.extend(pinned_wall_speed(&table, base_value)),
                    _ => {}
                }
                let name = format!("{}_{}", knob.name(), fmt(v));
                names.push(name.clone());
                points.push(Point { name, sets });
            }
            sweeps.push(Sweep {
                knob,
                base_value,
                values,
                points: names,
            });
        }
        Ok(Plan {
            method,
            points,
            sweeps,
            notes,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPH: &str = "[scene]\nmethod = \"sph\"\n[geometry]\naspect_ratio = 0.55\nr_i_m = 0.0498\n[wall]\nmidi_number = 1e-2\n[numerics]\ndx_m = 0.004\n";

    #[test]
    fn slower_walls_stretch_the_scenes_time_limit_by_the_speed_ratio() {
        let text = format!("{SPH}[stop]\nmax_time_s = 3.0\n");
        let plan = Plan::new(
            &text,
            Path::new("s.toml"),
            &[(Knob::WallSpeed, vec![5e-3, 2e-2])],
        )
        .unwrap();
        let sets = |name: &str| {
            plan.points
                .iter()
                .find(|p| p.name == name)
                .unwrap()
                .sets
                .clone()
        };
        // I = 5e-3 is half the base 1e-2: twice the time; a faster wall keeps the limit.
        assert_eq!(
            sets("wall_speed_5e-3"),
            vec![
                "wall.midi_number=5e-3".to_string(),
                "stop.max_time_s=6e0".to_string()
            ]
        );
        assert_eq!(
            sets("wall_speed_2e-2"),
            vec!["wall.midi_number=2e-2".to_string()]
        );
    }

    /// A scene that gives d_p, or u_r, or releases the wall keeps its wall speed without
    /// the pin.
    #[test]
    fn resolution_points_pin_the_wall_speed_only_where_it_would_change() {
        for extra in [
            "midi_grain_size_m = 0.005\n",
            "u_r_m_per_s = 0.01\n",
            "motion = \"release\"\n",
        ] {
            let text = SPH.replace("[wall]\n", &format!("[wall]\n{extra}"));
            let p = Plan::new(
                &text,
                Path::new("s.toml"),
                &[(Knob::Resolution, vec![0.005])],
            );
            let p = p.unwrap();
            assert_eq!(p.points[1].sets, ["numerics.dx_m=5e-3"], "{extra}");
        }
    }

    #[test]
    fn default_plan_sweeps_every_knob_around_the_scene() {
        let p = Plan::new(SPH, Path::new("s.toml"), &[]).unwrap();
        assert_eq!(p.method, Method::Sph);
        assert_eq!(p.sweeps.len(), 4);
        let res = &p.sweeps[0];
        assert_eq!(res.knob, Knob::Resolution);
        assert_eq!(res.points[0], BASE);
        assert_eq!(res.values, vec![0.004, 0.005, 0.00625]);
        // The wall keeps the scene's speed: Eq. 19's d_p stays at the scene's Δx.
        let pt = p.points.iter().find(|q| q.name == res.points[1]).unwrap();
        assert_eq!(
            pt.sets,
            ["numerics.dx_m=5e-3", "wall.midi_grain_size_m=4e-3"]
        );
        // Stiffness: the stiffest (scale 1 = K = 5 MPa default) first; 0.5 → K = 2.5 MPa.
        let st = &p.sweeps[2];
        assert_eq!(st.values, vec![1.0, 0.5, 0.25]);
        let pt = p.points.iter().find(|q| q.name == st.points[1]).unwrap();
        assert_eq!(pt.sets, vec!["material.bulk_modulus_pa=2.5e6".to_string()]);
        // dt: the scene's factor (default 1) is the least accurate point.
        assert_eq!(p.sweeps[3].points.last().unwrap(), BASE);
        // 1 base + 2 per knob, no duplicates.
        assert_eq!(p.points.len(), 9);
        // Δx = 5.48 mm × 1.25 is 6.85 mm in the name, not 6.849999999999999 mm.
        let q = Plan::new(&SPH.replace("0.004", "0.00548"), Path::new("s.toml"), &[]).unwrap();
        assert_eq!(q.sweeps[0].points[1], "resolution_6.85e-3");
    }

    #[test]
    fn dem_stiffness_scales_all_six_stiffnesses_and_the_base_value_is_always_a_point() {
        let dem = "[scene]\nmethod = \"dem\"\n[contact]\nk_n_n_per_m = 1000.0\n";
        let p = Plan::new(dem, Path::new("d.toml"), &[(Knob::Stiffness, vec![2.0])]).unwrap();
        assert_eq!(p.sweeps[0].values, vec![2.0, 1.0]);
        let sets = &p.points[1].sets;
        assert_eq!(sets.len(), 6);
        assert_eq!(sets[0], "contact.k_n_n_per_m=2e3");
        assert_eq!(sets[1], "contact.k_s_n_per_m=2.4e4");
        assert_eq!(sets[2], "contact.floor.k_n_n_per_m=2.6e4");
    }

    #[test]
    fn scenes_that_cannot_be_studied_say_why() {
        let rel = SPH.replace("midi_number = 1e-2", "motion = \"release\"");
        let e = Plan::new(&rel, Path::new("s.toml"), &[(Knob::WallSpeed, vec![1e-3])]).unwrap_err();
        assert!(e.to_string().contains("release"), "{e}");
        let p = Plan::new(&rel, Path::new("s.toml"), &[]).unwrap();
        assert_eq!(p.sweeps.len(), 3);
        assert_eq!(p.notes.len(), 1);
        let e = Plan::new("[scene]\nmethod = \"fem\"\n", Path::new("s.toml"), &[]).unwrap_err();
        assert!(e.to_string().contains("scene.method"), "{e}");
    }
}
