//! `summary.json`: the one object a finished run is read by (keys in docs/run-directory.md).

use std::collections::BTreeMap;

use serde::Serialize;

/// The keys of docs/run-directory.md, plus the raw measurements behind the ratios.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub method: String,
    pub scene: String,
    pub status: String,
    pub aspect_ratio: f64,
    pub r_i_m: f64,
    pub h_i_m: f64,
    pub particles: usize,
    pub steps: u64,
    /// Median of the time steps sampled at the probes and the stop [s].
    pub dt_seconds: f64,
    /// t_f [s].
    pub simulated_seconds: f64,
    pub wall_seconds: f64,
    pub wall_speed_m_per_s: f64,
    pub midi_number: f64,
    pub wall_motion: String,
    pub final_height_ratio: f64,
    pub runout_ratio: f64,
    pub repose_angle_deg: f64,
    pub dissipated_energy_ratio: f64,
    pub d_over_cbrt_v: f64,
    /// SPH only: threshold (as written, e.g. "0.1") → r_n / r_i.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nondeformed_radius_ratio: Option<BTreeMap<String, f64>>,
    pub seed: u64,
    pub threads: usize,
    pub talus_version: String,
    /// h_f and r_f [m] behind the ratios.
    pub h_f_m: f64,
    pub r_f_m: f64,
    /// RMS misfit of the repose line [m] and its radial window [m].
    pub repose_fit_residual_m: f64,
    pub repose_window_m: (f64, f64),
    /// The surface the repose line went through: "volume" (SPH, `surface.csv`),
    /// "solid_fraction" (DEM, `surface.csv`) or "tops" (`profile.csv`: a deposit too thin
    /// for the others).
    pub repose_surface: String,
    /// E_Pi and E_Pf [J] behind the dissipated-energy ratio.
    pub initial_potential_j: f64,
    pub final_potential_j: f64,
}
