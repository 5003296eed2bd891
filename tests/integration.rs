//! The integration tests of this crate, one module a file, built as one test binary
//! (one link instead of one per file).

mod cli_cache;
mod cli_resume;
mod cli_rotation;
mod cli_run;
mod lammps_cross;
mod lammps_import;
mod packing_source;
mod preset_bits;
mod quick_shortcuts;
mod report_cli;
mod report_outputs;
mod report_snapshots;
mod repose_agreement;
mod reproduce_shards;
mod reproduce_sweep;
mod scene_reference;
mod study_cli;
mod study_fake;
mod theory_cli;
