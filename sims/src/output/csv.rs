//! `history.csv` (one row per probe) and `profile.csv` (the final surface h(r)).

use std::fmt::Write;

use super::number::push_f64;
use crate::observables::surface::VolumeSurface;
use crate::observables::Profile;

/// One probe of a running simulation (Fig. 17, §3.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistoryRow {
    pub step: u64,
    pub t_s: f64,
    pub wall_radius_m: f64,
    pub kinetic_j: f64,
    pub potential_j: f64,
    pub h_center_m: f64,
    pub h_wall_m: f64,
    /// DEM only: rotational kinetic energy.
    pub kinetic_rot_j: Option<f64>,
    /// The outermost particle edge [m] (NaN in rows resumed from a checkpoint that predates
    /// it).
    pub front_m: f64,
    /// SPH only: the density's (min, mean, max) over the particles [kg/m³].
    pub density_kg_per_m3: Option<[f64; 3]>,
}

/// history.csv text: `step,t_s,wall_radius_m,kinetic_j,potential_j,h_center_m,h_wall_m`,
/// `kinetic_rot_j` when the first row has one, `front_m`, and
/// `density_min_kg_per_m3,density_mean_kg_per_m3,density_max_kg_per_m3` when a row has a
/// density (NaN in rows without). Numbers are written in Rust's shortest round-trip form, so the file holds
/// the exact values.
pub fn history_csv(rows: &[HistoryRow]) -> String {
    let rot = rows.first().is_some_and(|r| r.kinetic_rot_j.is_some());
    let rho = rows.iter().any(|r| r.density_kg_per_m3.is_some());
    let mut s = String::from("step,t_s,wall_radius_m,kinetic_j,potential_j,h_center_m,h_wall_m");
    if rot {
        s.push_str(",kinetic_rot_j");
    }
    s.push_str(",front_m");
    if rho {
        s.push_str(",density_min_kg_per_m3,density_mean_kg_per_m3,density_max_kg_per_m3");
    }
    s.push('\n');
    for r in rows {
        let _ = write!(s, "{}", r.step);
        let mut cols = vec![
            r.t_s,
            r.wall_radius_m,
            r.kinetic_j,
            r.potential_j,
            r.h_center_m,
            r.h_wall_m,
        ];
        if rot {
            cols.push(r.kinetic_rot_j.unwrap_or(f64::NAN));
        }
        cols.push(r.front_m);
        if rho {
            cols.extend(r.density_kg_per_m3.unwrap_or([f64::NAN; 3]));
        }
        for x in cols {
            s.push(',');
            push_f64(&mut s, x);
        }
        s.push('\n');
    }
    s
}

/// profile.csv text: `r_m,h_m,r_over_r_i,h_over_r_i`, one row per bin at its centre.
pub fn profile_csv(p: &Profile) -> String {
    let mut s = String::from("r_m,h_m,r_over_r_i,h_over_r_i\n");
    for k in 0..p.len() {
        let r = p.r_centre(k);
        for (j, x) in [r, p.h_m[k], r / p.r_i_m, p.h_m[k] / p.r_i_m]
            .into_iter()
            .enumerate()
        {
            if j > 0 {
                s.push(',');
            }
            push_f64(&mut s, x);
        }
        s.push('\n');
    }
    s
}

/// `surface.csv`: the surface a deposit's repose angle is fitted to (the volume-equivalent
/// height of SPH particles, the half-bulk solid-fraction surface of DEM grains) (`r_m,h_m,r_over_r_i,h_over_r_i`, like `profile.csv`).
pub fn surface_csv(s: &VolumeSurface, r_i_m: f64) -> String {
    let mut out = String::from("r_m,h_m,r_over_r_i,h_over_r_i\n");
    for (&r, &h) in s.r_m.iter().zip(&s.h_m) {
        for (j, x) in [r, h, r / r_i_m, h / r_i_m].into_iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            push_f64(&mut out, x);
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_has_the_documented_columns_and_exact_numbers() {
        let row = HistoryRow {
            step: 3,
            t_s: 0.1,
            wall_radius_m: 0.05,
            kinetic_j: 1e-9,
            potential_j: 2.5,
            h_center_m: 0.03,
            h_wall_m: 0.0,
            kinetic_rot_j: None,
            front_m: 0.07,
            density_kg_per_m3: None,
        };
        let s = history_csv(&[row]);
        assert_eq!(s, "step,t_s,wall_radius_m,kinetic_j,potential_j,h_center_m,h_wall_m,front_m\n3,0.1,0.05,1e-9,2.5,0.03,0,0.07\n");
        let s = history_csv(&[HistoryRow {
            kinetic_rot_j: Some(0.25),
            ..row
        }]);
        assert!(s.starts_with(
            "step,t_s,wall_radius_m,kinetic_j,potential_j,h_center_m,h_wall_m,kinetic_rot_j,front_m\n"
        ));
        assert!(s.ends_with(",0.25,0.07\n"));
        let s = history_csv(&[HistoryRow {
            density_kg_per_m3: Some([1500.0, 1550.0, 1600.5]),
            ..row
        }]);
        assert!(s.starts_with(
            "step,t_s,wall_radius_m,kinetic_j,potential_j,h_center_m,h_wall_m,front_m,density_min_kg_per_m3,density_mean_kg_per_m3,density_max_kg_per_m3\n"
        ));
        assert!(s.ends_with(",0.07,1500,1550,1600.5\n"));
    }

    #[test]
    fn profile_rows_are_bin_centres_normalised_by_r_i() {
        let p = Profile {
            bin_m: 0.01,
            r_i_m: 0.5,
            spacing_m: 0.01,
            h_m: vec![0.05, 0.0],
            r_out_m: vec![0.01, 0.0],
            count: vec![1, 0],
        };
        assert_eq!(
            profile_csv(&p),
            "r_m,h_m,r_over_r_i,h_over_r_i\n0.005,0.05,0.01,0.1\n0.015,0,0.03,0\n"
        );
    }
}
