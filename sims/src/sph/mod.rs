//! SPH solver for the quasi-static collapse (paper §2.1, §2.3; Bui et al. 2008).
//!
//! - [`scene`]: the scene file spec `SphScene` (`[material]`, `[effects]`, `[numerics]`,
//!   `[layers]` plus the common sections), validation and the cost estimate;
//! - [`lattice`]: the ring lattice that reproduces the paper's particle counts, and the wall rings;
//! - [`kernel`]: cubic spline; [`rates`]: the neighbour sweep of Eqs. (3), (4), (15) with the
//!   implicit ghost floor; [`drucker_prager`], [`monaghan_artificial_viscosity`],
//!   [`gray2001_artificial_stress`]: one physical term each; [`timestep`]: Eqs. (16)–(18);
//! - [`floor_contact`]: the hard, frictional floor under the ghosts;
//! - [`simulation`]: `SphSimulation`, the predictor–corrector and the dynamic wall;
//! - [`bench`]: the paper scene timed in memory.
//!
//! Choices where the paper is silent or where the literal reading failed (see each item's
//! docs): h = 1.2 Δx; α_Π = 0.5; the floor's ghosts are implicit mirror images (no-slip
//! velocity −v for strain rate and viscosity, mirror velocity for continuity, stress
//! copied); wall particles keep the geostatic density and stress of their height; soil that
//! crosses the floor or the wall surface is put back on it at the end of a step, on the floor
//! with Coulomb friction tan φ bought by the particle's own weight ([`floor_contact`]).

pub mod bench;
pub(crate) mod drucker_prager;
pub(crate) mod floor_contact;
pub(crate) mod gray2001_artificial_stress;
pub mod kernel;
pub(crate) mod lattice;
pub(crate) mod monaghan_artificial_viscosity;
pub(crate) mod rates;
pub mod scene;
pub mod simulation;
pub(crate) mod state;
pub(crate) mod tensor;
pub(crate) mod timestep;

pub use bench::bench;
pub use scene::{EffectsSpec, InitialStress, LayersSpec, MaterialSpec, NumericsSpec, SphScene};
pub use simulation::SphSimulation;
