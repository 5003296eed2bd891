//! The integration tests of this crate, one module a file, built as one test binary
//! (one link instead of one per file).

mod dem_acceptance;
mod dem_bench;
mod dem_column;
mod dem_common;
mod dem_contact;
mod dem_rotation_timestep;
mod frames_readback;
mod memory_estimate;
mod runner_input_rules;
mod runner_resume;
mod runner_run;
mod runner_scene;
mod runner_scene_props;
mod runner_support;
mod scene_reference;
mod sph_presets;
mod sph_robustness;
mod sph_verification;
