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
pub(crate) mod chunks;
pub mod contact;
pub(crate) mod forces;
pub(crate) mod grains;
pub mod lammps;
pub mod lammps_dump;
pub mod lammps_input;
pub mod packing;
pub(crate) mod pair_batch;
pub(crate) mod pairs;
pub(crate) mod parts;
pub(crate) mod rng;
pub(crate) mod rotational_resistance;
pub mod scene;
pub(crate) mod setup;
pub mod simulation;
pub(crate) mod solver;
pub(crate) mod solver_state;
pub(crate) mod vec3;
pub(crate) mod verlet;

pub use bench::bench;
pub use chunks::Chunks;
pub use scene::{DemScene, EffectsSpec, LayerTags, RotationalResistance};
pub use setup::collapse_wall;
pub use simulation::{DemSimulation, PackingReport};
