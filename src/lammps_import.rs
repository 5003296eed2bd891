//! A talus run directory (docs/run-directory.md) from LAMMPS dumps of a DEM scene: frames,
//! history.csv, profile.csv, surface.csv and summary.json (`"engine": "lammps"`), measured
//! by the same rules as talus's own runs (`sims::observables`), so that `talus report` shows
//! both side by side.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use talus_sims::dem::lammps_dump::{read_dump, Snapshot};
use talus_sims::dem::DemScene;
use talus_sims::observables::{deposit_profile, front, h_center, h_wall, repose_surface, Deposit};
use talus_sims::output::{FrameFormat, HistoryRow, RunDir, RunFacts, RunState, Status, Summary};
use talus_sims::runner::run::scene_text;
use talus_sims::scene::{SceneSpec, WallMotion, GRAVITY};
use talus_sims::sim::{Field, ParticleView, Progress};

/// What an import produced.
#[derive(Debug, Clone)]
pub struct Imported {
    pub snapshots: usize,
    pub summary: Summary,
}

/// The snapshots of `dumps`, by step, each step once: two dumps of one step (the last
/// periodic dump and `final.dump`) must agree, and every snapshot must hold the same atoms.
pub fn snapshots(dumps: &[PathBuf]) -> Result<Vec<Snapshot>, String> {
    let mut all: BTreeMap<u64, (Snapshot, PathBuf)> = BTreeMap::new();
    for d in dumps {
        for s in read_dump(d)? {
            if let Some((old, at)) = all.get(&s.step) {
                if old.pos != s.pos || old.id != s.id {
                    return Err(format!(
                        "{} and {} both hold step {} with different atoms or positions",
                        at.display(),
                        d.display(),
                        s.step
                    ));
                }
                continue;
            }
            all.insert(s.step, (s, d.clone()));
        }
    }
    let out: Vec<Snapshot> = all.into_values().map(|v| v.0).collect();
    let Some(first) = out.first() else {
        return Err("no dump given".into());
    };
    if first.step != 0 {
        return Err(format!(
            "the dumps start at step {}: the step-0 dump is needed (E_Pi, the frames from t = 0)",
            first.step
        ));
    }
    for s in &out[1..] {
        if s.id != first.id {
            return Err(format!(
                "step {} holds {} atoms, step 0 {} (or other ids): atoms were lost (a grain left \
                 the box) or the dumps come from different runs",
                s.step,
                s.id.len(),
                first.id.len()
            ));
        }
    }
    Ok(out)
}

/// The cost LAMMPS's log reports: (Σ seconds, most MPI ranks) over its `Loop time of T on P
/// procs for S steps with N atoms` lines (one per `run`; LAMMPS documentation, "Screen and
/// logfile output").
pub fn loop_time(log: &Path) -> Result<(f64, usize), String> {
    let text =
        std::fs::read_to_string(log).map_err(|e| format!("{}: cannot read: {e}", log.display()))?;
    let mut found = None::<(f64, usize)>;
    for l in text.lines() {
        let Some(rest) = l.strip_prefix("Loop time of ") else {
            continue;
        };
        let w: Vec<&str> = rest.split_whitespace().collect();
        let (Some(t), Some(p)) = (
            w.first().and_then(|x| x.parse::<f64>().ok()),
            w.get(2).and_then(|x| x.parse::<usize>().ok()),
        ) else {
            return Err(format!("{}: unreadable line `{l}`", log.display()));
        };
        let (t0, p0) = found.unwrap_or((0.0, 0));
        found = Some((t0 + t, p0.max(p)));
    }
    found.ok_or_else(|| {
        format!(
            "{}: no `Loop time of …` line: not a LAMMPS log, or the run did not finish",
            log.display()
        )
    })
}

/// Masses [kg]: the dump's `mass` column, else ρ 4/3 π R³ with the scene's density.
fn masses(s: &Snapshot, density: f64) -> Vec<f64> {
    s.mass.clone().unwrap_or_else(|| {
        s.radius
            .iter()
            .map(|r| density * 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
            .collect()
    })
}

/// The view talus's rules measure: snapshot `s` with its masses and colour layers.
fn view<'a>(
    s: &'a Snapshot,
    mass: &'a [f64],
    spacing_m: f64,
    layers: (Option<&'a [i32]>, Option<&'a [i32]>),
    extra: Vec<Field<'a>>,
) -> ParticleView<'a> {
    ParticleView {
        position: &s.pos,
        velocity: &s.vel,
        mass,
        radius: Some(&s.radius),
        spacing_m,
        layer_h: layers.0,
        layer_v: layers.1,
        plastic_strain: None,
        extra,
    }
}

/// Write run directory `out` for `scene` (named `name`) from `snaps` ([`snapshots`]).
/// `out` must be absent or empty unless `force`.
/// `cost`: LAMMPS's (seconds, MPI ranks) from its log ([`loop_time`]), for `wall_seconds`
/// and `threads`; 0 and 0 without.
pub fn import(
    scene: &DemScene,
    name: &str,
    snaps: &[Snapshot],
    out: &Path,
    force: bool,
    cost: Option<(f64, usize)>,
) -> Result<Imported, Box<dyn std::error::Error>> {
    let busy = std::fs::read_dir(out).is_ok_and(|mut d| d.next().is_some());
    if busy && !force {
        return Err(format!(
            "{}: not empty; give an absent or empty directory, or --force to replace its files",
            out.display()
        )
        .into());
    }
    if busy {
        // Only a run directory is replaced: never a directory of other files given by mistake.
        if !out.join("status.json").is_file() {
            return Err(format!(
                "{}: holds files and no status.json, so it is not a run directory; --force \
                 replaces only a run directory",
                out.display()
            )
            .into());
        }
        std::fs::remove_dir_all(out)
            .map_err(|e| format!("{}: cannot remove: {e}", out.display()))?;
    }
    let dir = RunDir::create(out)?;
    write_run(scene, name, snaps, dir, cost.unwrap_or((0.0, 0))).inspect_err(|e| {
        // What was written stays, marked failed with the reason (never "running", which
        // readers would take for a killed run).
        if let Ok(d) = RunDir::create(out) {
            let _ =
                d.write_status(&Status::new(RunState::Failed, e.to_string(), 0, 0.0).named(name));
        }
    })
}

/// The run directory's files, from the snapshots.
fn write_run(
    scene: &DemScene,
    name: &str,
    snaps: &[Snapshot],
    mut dir: RunDir,
    (wall_seconds, threads): (f64, usize),
) -> Result<Imported, Box<dyn std::error::Error>> {
    let dt = scene.dt_s();
    let g = &scene.geometry;
    let r_i = g.r_i_m;
    let wall = talus_sims::dem::collapse_wall(scene);
    let spacing = scene.material.diameter_m;
    let est = scene.estimate();
    dir.set_frame_format(FrameFormat {
        vtu: scene.output.vtu_format,
        t_f_est_s: est.estimated_steps as f64 * est.dt_seconds,
        released: scene.wall.motion == WallMotion::Release,
    });
    dir.write_scene(&scene_text(scene))?;
    dir.write_status(
        &Status::new(RunState::Running, "importing LAMMPS dumps", 0, 0.0).named(name),
    )?;
    if snaps.is_empty() {
        return Err("no snapshot to import".into());
    }
    let mut rows = Vec::with_capacity(snaps.len());
    let r_probe = (0.1 * r_i).max(spacing);
    let mut e_pi = f64::NAN;
    // Colour layers from the step-0 positions, as talus tags its grains at t = 0.
    let (layer_h, layer_v) = talus_sims::dem::simulation::layer_tags(scene, &snaps[0].pos);
    let (layer_h, layer_v) = (
        (!layer_h.is_empty()).then_some(&layer_h[..]),
        (!layer_v.is_empty()).then_some(&layer_v[..]),
    );
    for s in snaps {
        let mass = masses(s, scene.material.density_kg_per_m3);
        let omega: Vec<f64> = s.omega.iter().flatten().flatten().copied().collect();
        let mut extra = Vec::new();
        if s.omega.is_some() {
            extra.push(Field {
                name: "angular_velocity",
                components: 3,
                values: &omega,
            });
        }
        let view = view(s, &mass, spacing, (layer_h, layer_v), extra);
        let t = s.step as f64 * dt;
        let progress = Progress {
            step: s.step,
            time_s: t,
            dt_s: dt,
            wall_radius_m: wall.radius_at(t),
        };
        dir.write_frame(&view, &progress)?;
        // Energies as talus's solver has them: Σ ½ m v², Σ ½ (2/5 m R²) ω², Σ m g z.
        let mut ke = 0.0;
        let mut ke_rot = 0.0;
        let mut pe = 0.0;
        for k in 0..s.pos.len() {
            let v = s.vel[k];
            ke += 0.5 * mass[k] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            pe += mass[k] * GRAVITY * s.pos[k][2];
            if let Some(w) = &s.omega {
                let w = w[k];
                let i = 0.4 * mass[k] * s.radius[k] * s.radius[k];
                ke_rot += 0.5 * i * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            }
        }
        if s.step == 0 {
            e_pi = pe;
        }
        rows.push(HistoryRow {
            step: s.step,
            t_s: t,
            wall_radius_m: progress.wall_radius_m,
            kinetic_j: ke,
            potential_j: pe,
            h_center_m: h_center(&view, r_probe),
            h_wall_m: h_wall(&view, progress.wall_radius_m),
            kinetic_rot_j: Some(ke_rot),
            front_m: front(&view),
            density_kg_per_m3: None,
        });
    }
    dir.write_history(&rows)?;
    dir.write_pvd()?;
    let last = snaps.last().ok_or("no snapshot")?;
    let mass = masses(last, scene.material.density_kg_per_m3);
    let view = view(last, &mass, spacing, (None, None), Vec::new());
    let profile = deposit_profile(&view, r_i, spacing);
    dir.write_profile(&profile)?;
    let surface = repose_surface(&view, &profile);
    if let Some((sf, _)) = &surface {
        dir.write_surface(sf, r_i)?;
    }
    let deposit = Deposit::from_surface(&profile, surface.as_ref())
        .map_err(|e| format!("the final deposit cannot be measured: {e}"))?;
    let e_pf = rows.last().map(|r| r.potential_j).unwrap_or(f64::NAN);
    let t_f = last.step as f64 * dt;
    let facts = RunFacts {
        particles: last.pos.len(),
        steps: last.step,
        dt_seconds: dt,
        simulated_seconds: t_f,
        wall_seconds,
        threads,
        potential_j: (e_pi, e_pf),
    };
    let summary = Summary {
        engine: Some("lammps".into()),
        ..Summary::complete(scene, name, facts, &deposit)
    };
    dir.write_summary(&summary)?;
    dir.write_status(
        &Status::new(
            RunState::Complete,
            "imported from LAMMPS dumps",
            last.step,
            t_f,
        )
        .named(name),
    )?;
    Ok(Imported {
        snapshots: snaps.len(),
        summary,
    })
}
