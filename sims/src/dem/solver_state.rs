//! The complete state of a DEM [`Solver`] in a checkpoint: what both the collapse's
//! checkpoints (`dem/checkpoint.rs`) and the pour's (`packing.rs`) save, so that a resumed
//! solver takes the same steps, bit for bit, as one never stopped.
//!
//! Saved: step, time, escapes, grain positions, velocities, forces, angular velocities and
//! torques (the forces of the current state start the next step's half kick, and
//! recomputing them would advance the tangential springs twice), the positions the pair list
//! was last built at, the per-pair (in (i, j) order) and per-wall tangential springs, the
//! wall statistics, gravity and the energy ledger. The pair list is rebuilt from its
//! reference positions (a pure function of them: the same pairs in the same order), then
//! its springs are overwritten with the saved ones.

use super::solver::{EnergyLedger, Solver};
use crate::output::checkpoint::{
    check_positions, CheckpointError, CheckpointReader, CheckpointWriter,
};

fn mismatch(what: &str, expected: impl ToString, found: impl ToString) -> CheckpointError {
    CheckpointError::Mismatch {
        what: what.into(),
        expected: expected.to_string(),
        found: found.to_string(),
    }
}

/// Write the solver's state as the section "dem".
pub fn save(s: &Solver, w: &mut CheckpointWriter) {
    let g = s.grains();
    w.section("dem");
    w.value(g.len() as u64);
    w.value(s.step);
    w.value(s.time);
    w.value(s.dt);
    w.value(s.escapes_total);
    w.value(s.gravity);
    w.array(&g.radius);
    w.array(&g.pos);
    w.array(&g.vel);
    w.array(&g.force);
    w.array(&g.omega);
    w.array(&g.torque);
    w.array(s.pairs.x_ref());
    w.value(s.pairs.builds);
    w.value(s.pairs.len() as u64);
    // In (i, j) order: a resume may cut the grains into another number of parts.
    w.array(&s.pairs.springs_in_order());
    w.array(&s.wall_hist);
    if s.spring {
        w.array(&s.pairs.rolling_in_order());
        w.array(&s.wall_roll);
    }
    w.value(s.stats.cylinder_contacts);
    w.value(s.stats.escapes);
    w.option(s.ledger.map(|l| [l.initial_j, l.total_j, l.max_drift_j]));
}

/// Overwrite the state of `s` (a solver set up for the same grains) from section "dem".
pub fn load(s: &mut Solver, r: &mut CheckpointReader<'_>) -> Result<(), CheckpointError> {
    r.section("dem")?;
    let n = r.value::<u64>()? as usize;
    if n != s.grains().len() {
        return Err(mismatch("DEM grains", s.grains().len(), n));
    }
    s.step = r.value()?;
    s.time = r.value()?;
    let dt: f64 = r.value()?;
    if dt.to_bits() != s.dt.to_bits() {
        return Err(mismatch("DEM time step [s]", s.dt, dt));
    }
    s.escapes_total = r.value()?;
    s.gravity = r.value()?;
    let radius: Vec<f64> = r.array()?;
    let same = radius.len() == n
        && radius
            .iter()
            .zip(&s.grains().radius)
            .all(|(a, b)| a.to_bits() == b.to_bits());
    if !same {
        return Err(mismatch(
            "DEM grain radii",
            "the packing of this scene",
            "another packing (was the packing cache changed?)",
        ));
    }
    let g = s.grains_mut();
    r.array_exact("DEM positions", &mut g.pos)?;
    r.array_exact("DEM velocities", &mut g.vel)?;
    r.array_exact("DEM forces", &mut g.force)?;
    r.array_exact("DEM angular velocities", &mut g.omega)?;
    r.array_exact("DEM torques", &mut g.torque)?;
    let x_ref: Vec<[f64; 3]> = r.array()?;
    if x_ref.len() != n {
        return Err(mismatch("DEM pair-list positions", n, x_ref.len()));
    }
    check_positions("DEM positions", &g.pos)?;
    check_positions("DEM pair-list positions", &x_ref)?;
    let builds: u64 = r.value()?;
    let pairs = r.value::<u64>()? as usize;
    s.pairs.rebuild(&x_ref);
    s.pairs.builds = builds;
    if s.pairs.len() != pairs {
        return Err(mismatch("DEM pairs rebuilt", pairs, s.pairs.len()));
    }
    let springs: Vec<[f64; 3]> = r.array()?;
    if !s.pairs.set_springs_in_order(&springs) {
        return Err(mismatch(
            "DEM pair springs count",
            s.pairs.history.len(),
            springs.len(),
        ));
    }
    r.array_exact("DEM wall springs", &mut s.wall_hist)?;
    if s.spring {
        let rolling: Vec<[f64; 3]> = r.array()?;
        if !s.pairs.set_rolling_in_order(&rolling) {
            return Err(mismatch(
                "DEM pair rolling displacements count",
                s.pairs.rolling.len(),
                rolling.len(),
            ));
        }
        r.array_exact("DEM wall rolling displacements", &mut s.wall_roll)?;
    }
    s.stats.cylinder_contacts = r.value()?;
    s.stats.escapes = r.value()?;
    let ledger: Option<[f64; 3]> = r.option()?;
    if ledger.is_some() != s.ledger.is_some() {
        return Err(mismatch(
            "DEM energy ledger",
            s.ledger.is_some(),
            ledger.is_some(),
        ));
    }
    s.ledger = ledger.map(|[initial_j, total_j, max_drift_j]| EnergyLedger {
        initial_j,
        total_j,
        max_drift_j,
    });
    Ok(())
}
