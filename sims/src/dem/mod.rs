//! DEM solver (paper §2.2, §2.3; Kermani, Qiu & Li 2015): spheres with the PFC linear contact model,
//! viscous damping from the restitution, tangential springs with history and a Coulomb
//! limit, rotational resistance (a decay of ω at a rate per second, or per step as the paper
//! words it), a frictional floor and a frictionless cylinder
//! expanding at u_r (Eq. 19), velocity-Verlet integration, columns made by pluviation.
//!
//! - [`scene`]: the `DemScene` spec, validation, cost estimate, time step;
//! - [`contact`]: the contact law (closed enums) and its pure formulas;
//! - [`pairs`], [`forces`], [`solver`]: Verlet list with skin, force passes, time step;
//!   [`chunks`]: how the parallel passes split their work; [`verlet`]: the opening half step;
//!   [`pair_batch`]: the paper's grain law on vectorised batches of touching pairs;
//!   [`parts`]: the split of the grains that the scattering force pass writes by;
//! - [`packing`]: pluviation and the packing cache; [`lammps`]: LAMMPS data reader;
//!   [`lammps_input`]: a scene as a LAMMPS data file and input script; [`lammps_dump`]: the
//!   reader of LAMMPS's `dump custom` text;
//! - [`simulation`]: [`DemSimulation`] (the `Simulation` the runner drives); [`bench()`].

pub mod bench;
pub mod chunks;
pub mod contact;
pub mod forces;
pub mod grains;
pub mod lammps;
pub mod lammps_dump;
pub mod lammps_input;
pub mod packing;
pub mod pair_batch;
pub mod pairs;
pub mod parts;
pub mod rng;
pub mod rotational_resistance;
pub mod scene;
pub mod setup;
pub mod simulation;
pub mod solver;
pub mod solver_state;
pub mod vec3;
pub mod verlet;

pub use bench::bench;
pub use scene::{DemScene, EffectsSpec, LayerTags, RotationalResistance};
pub use simulation::{DemSimulation, PackingReport};
