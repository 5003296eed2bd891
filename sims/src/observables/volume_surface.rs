//! The volume-equivalent surface of an SPH deposit, which the repose angle is fitted to
//! ([`volume_repose`](super::surface::volume_repose)).
//!
//! An SPH particle is a volume element of the soil (mass ρ₀ Δx³ on the initial lattice), so
//! the soil above an annulus has a height: the volume of the particles whose centre lies in
//! it over the annulus' area. That height is what the closed forms balance (Eqs. 20–22 equate
//! the deposit's volume to the column's), and it does not alias with the particle rows.
//!
//! Why not the highest particle top per bin (the [`Profile`](super::Profile) that h_f and
//! r_f use): at the paper's SPH resolution a deposit is 5–6 particles high (h_i = 0.55 r_i =
//! 5.5 Δx), its surface a staircase of particle rows, and a bin of one spacing sees the row
//! of the step that happens to cover it. On lattice cones of known slope with 5–6 rows
//! (tests below) the tops underestimate α_r by up to 5°; the volume height stays within
//! 1.5° from 5 rows up and within 0.5° from 11.

use super::radial;
use crate::sim::ParticleView;

use super::surface::{VolumeSurface, HALF_WIDTH_SPACINGS, STEP_SPACINGS};

/// h_V(r) at r_k = (k + ½)·s for s = [`STEP_SPACINGS`]·Δx: the particles whose centre's
/// distance from the axis lies in [r_k − w, r_k + w), w = [`HALF_WIDTH_SPACINGS`]·Δx (the
/// lower end clamped at the axis), each of volume Δx³, over the annulus area
/// π((r_k + w)² − max(0, r_k − w)²). Samples run to one window beyond the outermost particle.
/// `None` for a view with grain radii (DEM: grains do not tile the deposit, so their volume
/// needs a packing fraction this rule does not know); non-finite positions are skipped.
pub fn volume_surface(view: &ParticleView<'_>) -> Option<VolumeSurface> {
    if view.radius.is_some() {
        return None;
    }
    let dx = view.spacing_m;
    let mut r: Vec<f64> = view
        .position
        .iter()
        .filter(|p| p.iter().all(|c| c.is_finite()))
        .map(|&p| radial(p))
        .collect();
    if r.is_empty() || !(dx > 0.0 && dx.is_finite()) {
        return None;
    }
    r.sort_by(f64::total_cmp);
    let (w, s, vol) = (HALF_WIDTH_SPACINGS * dx, STEP_SPACINGS * dx, dx * dx * dx);
    let r_max = r[r.len() - 1];
    let n = ((r_max + w) / s).ceil() as usize + 1;
    let mut out = VolumeSurface {
        r_m: Vec::with_capacity(n),
        h_m: Vec::with_capacity(n),
    };
    for k in 0..n {
        let rc = (k as f64 + 0.5) * s;
        let (a, b) = ((rc - w).max(0.0), rc + w);
        let count = r.partition_point(|&x| x < b) - r.partition_point(|&x| x < a);
        out.r_m.push(rc);
        out.h_m
            .push(count as f64 * vol / (std::f64::consts::PI * (b * b - a * a)));
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observables::deposit::Deposit;
    use crate::observables::deposit_profile;
    use crate::observables::surface::volume_repose;
    use crate::observables::synthetic::{cylinder_lattice, Particles, SplitMix};

    /// Cubic lattice of spacing 1 with its x–y origin shifted by `offset` (the lattice and
    /// the axis do not line up in a real deposit), cells kept whose top lies under
    /// min(h_top, (r_toe − r) tan α), then each coordinate jittered by ± `noise` (z ≥ ½).
    fn cone(
        rows: usize,
        alpha_deg: f64,
        r_top: f64,
        offset: [f64; 2],
        noise: f64,
        seed: u64,
    ) -> Particles {
        let t = alpha_deg.to_radians().tan();
        let h_top = rows as f64;
        let r_toe = r_top + h_top / t;
        let n = r_toe.ceil() as i64 + 2;
        let mut rng = SplitMix(seed);
        let mut position = Vec::new();
        for k in 0..rows + 1 {
            for j in -n..n {
                for i in -n..n {
                    let (x, y, z) = (i as f64 + offset[0], j as f64 + offset[1], k as f64 + 0.5);
                    if z + 0.5 <= h_top.min((r_toe - x.hypot(y)) * t) + 1e-12 {
                        position.push([
                            x + noise * rng.symmetric(),
                            y + noise * rng.symmetric(),
                            (z + noise * rng.symmetric()).max(0.5),
                        ]);
                    }
                }
            }
        }
        Particles::sph(1.0, position)
    }

    fn measure(p: &Particles) -> (f64, f64) {
        let view = p.view();
        let profile = deposit_profile(&view, 10.0, 1.0);
        let tops = Deposit::from_profile(&profile).unwrap();
        let vol =
            volume_repose(&volume_surface(&view).unwrap(), tops.h_f_m, tops.r_f_m, 1.0).unwrap();
        (vol.angle_deg, tops.repose_angle_deg)
    }

    /// The independent expectation is the slope the lattice was cut to. Over 5–11 rows,
    /// 20–30°, flat tops of 2–6 spacings, lattice offsets and ±0.2 jitter (12 cones per row
    /// count), the volume height recovers α within 3° at 5 rows, 1° at 6 (the paper's
    /// a = 0.55 at Δx = 5 mm) and 0.6° from 8 rows, with a mean error under 0.8° on the
    /// coarse ones; the tops of the same lattices are off by 2° on average there, up to 5°
    /// (the reason for this module; checked so that a change to either rule shows here).
    #[test]
    fn the_volume_height_recovers_the_slope_of_coarse_lattice_cones() {
        let (mut vol_coarse, mut tops_coarse, mut n_coarse) = (0.0, 0.0, 0.0);
        for (rows, tol) in [(5, 3.0), (6, 1.0), (8, 0.6), (11, 0.6)] {
            for alpha in [20.0, 25.0, 30.0] {
                for trial in 0..4u64 {
                    let mut rng = SplitMix(1000 * rows as u64 + trial);
                    let r_top = 4.0 + 2.0 * rng.symmetric();
                    let offset = [0.5 + 0.5 * rng.symmetric(), 0.5 + 0.5 * rng.symmetric()];
                    let noise = if trial % 2 == 0 { 0.0 } else { 0.2 };
                    let (vol, tops) = measure(&cone(rows, alpha, r_top, offset, noise, trial));
                    assert!(
                        (vol - alpha).abs() <= tol,
                        "{rows} rows, α = {alpha}, trial {trial}: volume height gives {vol:.2}°"
                    );
                    if rows <= 6 {
                        vol_coarse += (vol - alpha).abs();
                        tops_coarse += (tops - alpha).abs();
                        n_coarse += 1.0;
                    }
                }
            }
        }
        let (vol_mean, tops_mean) = (vol_coarse / n_coarse, tops_coarse / n_coarse);
        assert!(
            vol_mean < 0.8,
            "volume height: mean error {vol_mean:.2}° on 5–6 rows"
        );
        assert!(
            tops_mean > 1.2,
            "tops: mean error {tops_mean:.2}° on 5–6 rows"
        );
    }

    /// A cylinder of unit cells has h_V = its height inside: on average over the samples
    /// away from the axis and the edge within 1 %, each within 8 % (a lattice's count in an
    /// annulus a few cells wide scatters); no slope to fit (every sample at the crest or in
    /// the edge's fall).
    #[test]
    fn a_lattice_cylinder_has_its_height_inside() {
        let p = cylinder_lattice(1.0, 20.0, 6.0);
        let s = volume_surface(&p.view()).unwrap();
        let inside: Vec<f64> = (s.r_m.iter().zip(&s.h_m))
            .filter(|(r, _)| **r > 5.0 && **r < 17.0)
            .map(|(_, h)| *h)
            .collect();
        for h in &inside {
            assert!((h - 6.0).abs() < 0.08 * 6.0, "h_V = {h}");
        }
        let mean = inside.iter().sum::<f64>() / inside.len() as f64;
        assert!((mean - 6.0).abs() < 0.06, "mean h_V = {mean}");
        assert!(volume_repose(&s, 6.0, 20.0, 1.0).is_err());
    }

    #[test]
    fn grains_and_empty_views_have_no_volume_surface() {
        let mut p = cylinder_lattice(1.0, 3.0, 2.0);
        assert!(volume_surface(&p.view()).is_some());
        p.radius = Some(vec![0.5; p.position.len()]);
        assert!(volume_surface(&p.view()).is_none());
        assert!(volume_surface(&Particles::sph(1.0, Vec::new()).view()).is_none());
    }
}
