//! Save and restore the complete state of a [`DemSimulation`] (`talus run --resume`).
//!
//! A child module of `simulation` (declared there with `#[path]`), so it reads the private
//! `solver` field. The state is the solver's ([`crate::dem::solver_state`]); the rest of a
//! `DemSimulation` (layer tags, the packing report) is rebuilt from the scene and packing.

use super::DemSimulation;
use crate::dem::solver_state;
use crate::output::checkpoint::{CheckpointError, CheckpointReader, CheckpointWriter};
use crate::sim::Checkpoint;

impl Checkpoint for DemSimulation {
    fn save_state(&self, w: &mut CheckpointWriter) {
        solver_state::save(&self.solver, w);
    }

    fn load_state(&mut self, r: &mut CheckpointReader<'_>) -> Result<(), CheckpointError> {
        solver_state::load(&mut self.solver, r)
    }
}
