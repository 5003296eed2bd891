//! talus-sims: SPH and DEM simulation of the quasi-static collapse of a granular column.
//!
//! Layout (one module per concern):
//! - [`scene`]: serde specs of scene files, validation, `--set` overrides;
//! - [`neighbours`]: cell-linked neighbour search shared by both methods;
//! - [`sim`]: the [`sim::Simulation`] trait every solver implements, read by the runner;
//! - `sph`, `dem`: the two solvers;
//! - `observables`, `output`, `runner`: deposit measurements, files, the run loop.

/// `eprintln!` for what a run tells the user on the side (progress, warnings, notes): a
/// stderr that is closed or a pipe nobody reads is ignored, where `eprintln!` would panic and
/// end a run that had nothing wrong with it.
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => {{
        use ::std::io::Write as _;
        let _ = ::std::writeln!(::std::io::stderr(), $($arg)*);
    }};
}

pub mod dem;
pub mod neighbours;
pub mod observables;
pub mod output;
pub mod presets;
pub mod runner;
pub mod scene;
pub mod sim;
pub mod sph;
pub mod walls;
