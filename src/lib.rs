//! talus: a thin facade over the workspace crates, for users who script in Rust.

pub use talus_reports as reports;
pub use talus_sims as sims;
pub use talus_theory as theory;

pub mod lammps_import;
pub mod remeasure;
