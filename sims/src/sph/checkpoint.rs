//! Save and restore the complete state of an [`SphSimulation`] (`talus run --resume`).
//!
//! A child module of `simulation` (declared there with `#[path]`), so it reads the solver's
//! private fields without widening their visibility. Saved: step, time, last dt, wall
//! speed and damping, every integrated column of the soil and active wall particles, the
//! active wall set, the stored wall density, stress and mass, the plastic strain, and the
//! positions the neighbour list was last built at. Restored lists are rebuilt from those
//! positions (the build is a pure function of them), and the rates of the current state
//! are re-evaluated (a pure function of state and list), so the next step is bitwise the
//! one the uninterrupted run takes.

use super::SphSimulation;
use crate::output::checkpoint::{
    check_positions, CheckpointError, CheckpointReader, CheckpointWriter,
};
use crate::scene::common::SceneSpec;
use crate::sim::{Checkpoint, SetupError};
use crate::sph::scene::SphScene;

impl SphSimulation {
    /// The solver of `scene` as built before settling: what [`Checkpoint::load_state`]
    /// overwrites on resume (settling again would be wasted work).
    pub fn for_resume(scene: &SphScene) -> Result<Self, SetupError> {
        scene
            .validate()
            .map_err(|e| SetupError(format!("invalid scene: {e}")))?;
        Ok(Self::build(scene))
    }
}

fn mismatch(what: &str, expected: usize, found: usize) -> CheckpointError {
    CheckpointError::Mismatch {
        what: what.into(),
        expected: expected.to_string(),
        found: found.to_string(),
    }
}

impl Checkpoint for SphSimulation {
    fn save_state(&self, w: &mut CheckpointWriter) {
        w.section("sph");
        w.value(self.n_soil as u64);
        w.value(self.step);
        w.value(self.time);
        w.value(self.dt_last);
        w.value(self.u_r);
        w.value(self.damping);
        w.array(&self.p.x);
        w.array(&self.p.v);
        w.array(&self.p.rho);
        w.array(&self.p.sigma);
        w.array(&self.p.mass);
        w.array(&self.active);
        w.array(&self.wall.rho);
        w.array(&self.wall.sigma);
        w.array(&self.wall.mass);
        w.array(self.opt.plastic_strain.as_deref().unwrap_or(&[]));
        w.array(&self.x_at_build);
    }

    fn load_state(&mut self, r: &mut CheckpointReader<'_>) -> Result<(), CheckpointError> {
        r.section("sph")?;
        let n_soil = r.value::<u64>()? as usize;
        if n_soil != self.n_soil {
            return Err(mismatch("SPH soil particles", self.n_soil, n_soil));
        }
        self.step = r.value()?;
        self.time = r.value()?;
        self.dt_last = r.value()?;
        self.u_r = r.value()?;
        self.damping = r.value()?;
        r.array_into(&mut self.p.x)?;
        r.array_into(&mut self.p.v)?;
        r.array_into(&mut self.p.rho)?;
        r.array_into(&mut self.p.sigma)?;
        r.array_into(&mut self.p.mass)?;
        r.array_into(&mut self.active)?;
        let n = self.p.x.len();
        let lens = [
            self.p.v.len(),
            self.p.rho.len(),
            self.p.sigma.len(),
            self.p.mass.len(),
            n_soil + self.active.len(),
        ];
        if let Some(&bad) = lens.iter().find(|&&l| l != n) {
            return Err(mismatch("SPH particle columns", n, bad));
        }
        if let Some(&w) = self.active.iter().find(|&&w| w as usize >= self.wall.len()) {
            return Err(mismatch(
                "SPH wall particle index",
                self.wall.len(),
                w as usize,
            ));
        }
        r.array_exact("SPH wall densities", &mut self.wall.rho)?;
        r.array_exact("SPH wall stresses", &mut self.wall.sigma)?;
        r.array_exact("SPH wall masses", &mut self.wall.mass)?;
        let strain: Vec<f64> = r.array()?;
        match &mut self.opt.plastic_strain {
            Some(e) if e.len() == strain.len() => e.copy_from_slice(&strain),
            Some(e) => return Err(mismatch("SPH plastic strains", e.len(), strain.len())),
            None if strain.is_empty() => {}
            None => return Err(mismatch("SPH plastic strains", 0, strain.len())),
        }
        r.array_into(&mut self.x_at_build)?;
        if self.x_at_build.len() != n {
            return Err(mismatch(
                "SPH neighbour-list positions",
                n,
                self.x_at_build.len(),
            ));
        }
        check_positions("SPH positions", &self.p.x)?;
        check_positions("SPH neighbour-list positions", &self.x_at_build)?;
        self.build_lists();
        self.evaluate_rates();
        Ok(())
    }
}
