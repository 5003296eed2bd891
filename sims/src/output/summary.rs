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
    /// The engine that computed the run when it was not talus: `"lammps"` for a run
    /// directory made by `talus import lammps` from LAMMPS dumps (absent for talus's runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engine: Option<String>,
}

/// How a run went, in the summary's terms (the rest comes from the scene and the deposit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunFacts {
    pub particles: usize,
    pub steps: u64,
    pub dt_seconds: f64,
    pub simulated_seconds: f64,
    pub wall_seconds: f64,
    pub threads: usize,
    /// E_Pi and E_Pf [J].
    pub potential_j: (f64, f64),
}

impl Summary {
    /// The summary of a complete run of `scene` named `name` whose final deposit is
    /// `deposit`: the ratios of docs/run-directory.md (h_f/r_i, (r_f − r_i)/r_i, ΔE/E_Pi,
    /// d/V^(1/3)); no r_n and no engine (the caller adds them where it has them).
    pub fn complete<S: crate::scene::SceneSpec>(
        scene: &S,
        name: &str,
        facts: RunFacts,
        deposit: &crate::observables::Deposit,
    ) -> Self {
        use crate::observables::{d_over_cbrt_v, dissipated_energy_ratio};
        let g = scene.geometry();
        let (r_i, h_i) = (g.r_i_m, g.h_i_m());
        let est = scene.estimate();
        let header = scene.header();
        let (e_pi, e_pf) = facts.potential_j;
        Summary {
            method: header.method.as_str().to_string(),
            scene: name.to_string(),
            status: "complete".into(),
            aspect_ratio: g.aspect_ratio,
            r_i_m: r_i,
            h_i_m: h_i,
            particles: facts.particles,
            steps: facts.steps,
            dt_seconds: facts.dt_seconds,
            simulated_seconds: facts.simulated_seconds,
            wall_seconds: facts.wall_seconds,
            wall_speed_m_per_s: est.wall_speed_m_per_s,
            midi_number: est.midi_number,
            wall_motion: match scene.wall().motion {
                crate::scene::WallMotion::Radial => "radial",
                crate::scene::WallMotion::Release => "release",
            }
            .into(),
            final_height_ratio: deposit.h_f_m / r_i,
            runout_ratio: (deposit.r_f_m - r_i) / r_i,
            repose_angle_deg: deposit.repose_angle_deg,
            dissipated_energy_ratio: dissipated_energy_ratio(e_pi, e_pf),
            d_over_cbrt_v: d_over_cbrt_v(deposit.r_f_m, r_i, h_i),
            nondeformed_radius_ratio: None,
            seed: header.seed,
            threads: facts.threads,
            talus_version: env!("CARGO_PKG_VERSION").into(),
            h_f_m: deposit.h_f_m,
            r_f_m: deposit.r_f_m,
            repose_fit_residual_m: deposit.repose_fit_residual_m,
            repose_window_m: deposit.window,
            repose_surface: deposit.repose_surface.as_str().into(),
            initial_potential_j: e_pi,
            final_potential_j: e_pf,
            engine: None,
        }
    }
}
