//! The free surface of a DEM deposit as the height where the coarse-grained solid fraction
//! falls to half its bulk value, and the repose angle fitted to it.
//!
//! Why not the highest grain top per bin (the [`Profile`](super::Profile) that h_f and r_f
//! use): the quick a = 0.55 column is 5 grains high, and a bin one diameter wide sees
//! whichever grain happens to sit highest in it. On one deposit (quick-dem-a0.55, seed 1)
//! shifting the bins by a quarter, half and three quarters of a diameter moved the tops' α_r
//! from 27.9° to 30.0°, 49° and no fit at all. The solid fraction averages over the hundreds
//! of grains of an annulus a few diameters wide, so one grain moves it by little.
//!
//! Why not the volume height of [`volume_surface`](super::volume_surface) (SPH): grains do
//! not tile the deposit, so their volume gives a height only through a packing fraction,
//! and the fraction of a thin heap is not its interior's (the floor and the surface layer
//! are looser): a slope scaled by a wrong fraction is a wrong slope. The half-bulk
//! crossing needs the bulk value only to place a threshold, where an error of a tenth moves
//! the surface by a fraction of a diameter, nearly uniformly, so the slope stays.
//!
//! The half-bulk solid-fraction (or density) surface is the usual free surface of
//! coarse-grained DEM fields (e.g. Weinhart et al., Granular Matter 14, 2012).

use super::radial;
use super::surface::{VolumeSurface, HALF_WIDTH_SPACINGS, STEP_SPACINGS};
use crate::sim::ParticleView;
use std::f64::consts::PI;

/// The surface is where the solid fraction falls to this fraction of the bulk value.
pub const THRESHOLD_OF_BULK: f64 = 0.5;
/// Vertical resolution of the solid-fraction columns, in diameters.
pub const DZ_DIAMETERS: f64 = 0.125;
/// The bulk value is the mean solid fraction of the cells at least one diameter above the
/// floor (whose first layer is looser) and at least this many diameters under the 45° cone
/// from the top h_f on the axis (so under the surface of any deposit steeper than 45° near
/// the axis, and off the looser surface layer).
pub const BULK_DEPTH_DIAMETERS: f64 = 2.0;

/// Volume of a sphere of radius `r` centred at height `zc` between heights `z1` < `z2`.
fn sphere_slab(zc: f64, r: f64, z1: f64, z2: f64) -> f64 {
    let a = (z1 - zc).clamp(-r, r);
    let b = (z2 - zc).clamp(-r, r);
    PI * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0)
}

/// The half-bulk solid-fraction surface h(r) of a view with grain radii, sampled at the
/// radii of [`volume_surface`](super::volume_surface::volume_surface) (r_k = (k + ½)·d/2,
/// annuli of half-width 1.5 d by grain centre), `h_f_m` the deposit's height on the axis.
///
/// Each annulus gets a column of solid fractions φ(z) in cells of [`DZ_DIAMETERS`]·d: every
/// grain whose centre lies in the annulus adds its exact volume in each cell (sphere
/// slabs), over the cell volume. φ_bulk is the mean over the cells of the central region
/// ([`BULK_DEPTH_DIAMETERS`]). h(r_k) is the top of the highest run of cells at or above
/// [`THRESHOLD_OF_BULK`]·φ_bulk, interpolated linearly between the centres of that cell and
/// the one above; 0 where no cell reaches it.
///
/// `None` for SPH views, empty views, or a deposit too thin for a bulk region (h_f below
/// 1 + [`BULK_DEPTH_DIAMETERS`] + ⅛ diameters, or no grain volume in it).
pub fn solid_fraction_surface(view: &ParticleView<'_>, h_f_m: f64) -> Option<VolumeSurface> {
    let radius = view.radius?;
    let d = view.spacing_m;
    if !(d > 0.0 && d.is_finite() && h_f_m.is_finite()) {
        return None;
    }
    let grains: Vec<(f64, f64, f64)> = view
        .position
        .iter()
        .zip(radius)
        .filter(|(p, r)| p.iter().all(|c| c.is_finite()) && r.is_finite() && **r > 0.0)
        .map(|(&p, &r)| (radial(p), p[2], r))
        .collect();
    if grains.is_empty() {
        return None;
    }
    let (w, s, dz) = (HALF_WIDTH_SPACINGS * d, STEP_SPACINGS * d, DZ_DIAMETERS * d);
    let r_max = grains.iter().map(|g| g.0).fold(0.0, f64::max);
    let z_max = grains.iter().map(|g| g.1 + g.2).fold(0.0, f64::max);
    let n = ((r_max + w) / s).ceil() as usize + 1;
    let nz = (z_max / dz).ceil() as usize + 2;
    let mut phi = vec![0.0; n * nz];
    for &(rg, zg, rad) in &grains {
        // Annuli k whose window [r_k − w, r_k + w) (lower end clamped at 0) holds r_g.
        let k_lo = ((rg - w) / s - 0.5).floor().max(0.0) as usize;
        let k_hi = (((rg + w) / s - 0.5).ceil() as usize).min(n - 1);
        let i_lo = ((zg - rad) / dz).floor().max(0.0) as usize;
        let i_hi = (((zg + rad) / dz).ceil() as usize).min(nz);
        for k in k_lo..=k_hi {
            let rc = (k as f64 + 0.5) * s;
            let (a, b) = ((rc - w).max(0.0), rc + w);
            if rg < a || rg >= b {
                continue;
            }
            let cell = PI * (b * b - a * a) * dz;
            for i in i_lo..i_hi {
                let z1 = i as f64 * dz;
                phi[k * nz + i] += sphere_slab(zg, rad, z1, z1 + dz) / cell;
            }
        }
    }
    // Bulk: cells (r_k, z) with z ≥ d and z + dz + r_k ≤ h_f − depth·d.
    let top = h_f_m - BULK_DEPTH_DIAMETERS * d;
    let (mut sum, mut cells) = (0.0, 0usize);
    for k in 0..n {
        let rc = (k as f64 + 0.5) * s;
        for i in 0..nz {
            let z1 = i as f64 * dz;
            if z1 >= d && z1 + dz + rc <= top {
                sum += phi[k * nz + i];
                cells += 1;
            }
        }
    }
    if cells == 0 || sum <= 0.0 {
        return None;
    }
    let threshold = THRESHOLD_OF_BULK * sum / cells as f64;
    let mut out = VolumeSurface {
        r_m: Vec::with_capacity(n),
        h_m: Vec::with_capacity(n),
    };
    for k in 0..n {
        let col = &phi[k * nz..(k + 1) * nz];
        let h = match col.iter().rposition(|&f| f >= threshold) {
            None => 0.0,
            Some(i) => {
                // Between the centre of cell i (≥ threshold) and of cell i + 1 (below it).
                let (p0, p1) = (col[i], col.get(i + 1).copied().unwrap_or(0.0));
                let t = if p0 > p1 {
                    (p0 - threshold) / (p0 - p1)
                } else {
                    0.0
                };
                (i as f64 + 0.5 + t.clamp(0.0, 1.0)) * dz
            }
        };
        out.r_m.push((k as f64 + 0.5) * s);
        out.h_m.push(h);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observables::deposit::Deposit;
    use crate::observables::deposit_profile;
    use crate::observables::surface::volume_repose;
    use crate::observables::synthetic::{Particles, SplitMix};

    /// The exact sphere slabs add up to the sphere, and a half slab is half of it.
    #[test]
    fn sphere_slabs_add_up_to_the_sphere() {
        let (zc, r) = (0.3, 0.5);
        let whole = 4.0 / 3.0 * PI * r * r * r;
        let mut sum = 0.0;
        for i in -10..20 {
            sum += sphere_slab(zc, r, i as f64 * 0.07, (i + 1) as f64 * 0.07);
        }
        assert!((sum - whole).abs() < 1e-14 * whole.max(1.0));
        assert!((sphere_slab(zc, r, zc, 9.0) - 0.5 * whole).abs() < 1e-15);
        assert_eq!(sphere_slab(zc, r, 2.0, 3.0), 0.0);
    }

    /// Spheres of diameter 1 on a simple cubic (`fcc` = false: solid fraction 0.52, flat
    /// layers) or face-centred cubic lattice (0.74) whose origin is shifted by `offset`,
    /// kept where the sphere's top lies under min(rows, (r_toe − r) tan α), then jittered
    /// by ± `noise` (z ≥ ½).
    fn cone(
        rows: usize,
        alpha_deg: f64,
        r_top: f64,
        fcc: bool,
        off: [f64; 2],
        noise: f64,
        seed: u64,
    ) -> Particles {
        let t = alpha_deg.to_radians().tan();
        let h = rows as f64;
        let r_toe = r_top + h / t;
        let (a, basis): (f64, &[[f64; 3]]) = if fcc {
            (
                2f64.sqrt(),
                &[
                    [0.0, 0.0, 0.0],
                    [0.5, 0.5, 0.0],
                    [0.5, 0.0, 0.5],
                    [0.0, 0.5, 0.5],
                ],
            )
        } else {
            (1.0, &[[0.0, 0.0, 0.0]])
        };
        let n = (r_toe / a).ceil() as i64 + 3;
        let mut rng = SplitMix(seed);
        let mut position = Vec::new();
        for k in 0..(h / a).ceil() as i64 + 2 {
            for j in -n..n {
                for i in -n..n {
                    for b in basis {
                        let x = (i as f64 + b[0]) * a + off[0];
                        let y = (j as f64 + b[1]) * a + off[1];
                        let z = (k as f64 + b[2]) * a + 0.5;
                        if z + 0.5 <= h.min((r_toe - x.hypot(y)) * t) + 1e-9 {
                            position.push([
                                x + noise * rng.symmetric(),
                                y + noise * rng.symmetric(),
                                (z + noise * rng.symmetric()).max(0.5),
                            ]);
                        }
                    }
                }
            }
        }
        let mut p = Particles::sph(1.0, position);
        p.radius = Some(vec![0.5; p.position.len()]);
        p
    }

    /// The independent expectation is the slope the lattice was cut to. Over 20–35°, flat
    /// tops of 2–6 diameters, lattice offsets and ± 0.1 d jitter (12 cones per case),
    /// measured: face-centred cubic (solid fraction 0.74) mean |error| 0.84° at 5 rows (worst
    /// 2.0°), 0.45° at 6 (1.4°), under 0.3° from 8; simple cubic (0.52, flat layers: the
    /// coarsest staircase a packing can have, and biased low) 2.7° at 5 rows (3.7°), 1.6° at 6
    /// (2.4°), 0.5° at 8, 0.3° at 11. The bounds below sit just above those worst cases.
    /// (The tops of these same lattices, which were cut by their tops, do about as well at 5
    /// rows and up to 2.5× worse from 6; on real deposits the tops also alias with the bins,
    /// see the module doc.)
    #[test]
    fn the_half_bulk_surface_recovers_the_slope_of_sphere_lattice_cones() {
        for (fcc, rows, tol) in [
            (true, 5, 2.5),
            (true, 6, 1.5),
            (true, 8, 1.0),
            (true, 11, 1.0),
            (false, 5, 4.0),
            (false, 6, 2.5),
            (false, 8, 1.5),
            (false, 11, 1.0),
        ] {
            let (mut mean, mut worst, mut tops_mean) = (0.0, 0.0f64, 0.0);
            for alpha in [20.0, 25.0, 30.0, 35.0] {
                for trial in 0..3u64 {
                    let mut rng = SplitMix(100 * rows as u64 + trial + if fcc { 7 } else { 0 });
                    let r_top = 4.0 + 2.0 * rng.symmetric();
                    let off = [0.5 + 0.5 * rng.symmetric(), 0.5 + 0.5 * rng.symmetric()];
                    let noise = if trial % 2 == 0 { 0.0 } else { 0.1 };
                    let p = cone(rows, alpha, r_top, fcc, off, noise, trial);
                    let view = p.view();
                    let profile = deposit_profile(&view, 10.0, 1.0);
                    let tops = Deposit::from_profile(&profile).unwrap();
                    let s = solid_fraction_surface(&view, tops.h_f_m).unwrap();
                    let fit = volume_repose(&s, tops.h_f_m, tops.r_f_m, 1.0).unwrap();
                    let e = fit.angle_deg - alpha;
                    worst = worst.max(e.abs());
                    tops_mean += (tops.repose_angle_deg - alpha).abs() / 12.0;
                    assert!(
                        e.abs() <= tol,
                        "fcc {fcc}, {rows} rows, α = {alpha}, trial {trial}: {:.2}°",
                        fit.angle_deg
                    );
                    mean += e.abs() / 12.0;
                }
            }
            eprintln!(
                "fcc {fcc}, {rows} rows: mean |error| {mean:.2}°, worst {worst:.2}° (tops: mean {tops_mean:.2}°)"
            );
        }
    }

    /// Inside a wide flat-topped lattice the surface lies within half a diameter of the
    /// top (the half-bulk crossing of a layer of spheres is near its top), and φ_bulk of a
    /// simple cubic lattice is π/6 (checked through the threshold's effect: h ≤ top).
    #[test]
    fn a_flat_lattice_has_its_surface_at_its_top() {
        let p = cone(6, 30.0, 12.0, false, [0.5, 0.5], 0.0, 1);
        let view = p.view();
        let s = solid_fraction_surface(&view, 6.0).unwrap();
        for (r, h) in s.r_m.iter().zip(&s.h_m) {
            if *r > 2.0 && *r < 9.0 {
                assert!(*h <= 6.0 + 1e-9 && *h > 5.5, "r = {r}: h = {h}");
            }
        }
    }

    #[test]
    fn sph_empty_and_too_thin_views_have_no_surface() {
        let p = cone(6, 30.0, 4.0, true, [0.5, 0.5], 0.0, 1);
        assert!(solid_fraction_surface(&p.view(), 6.0).is_some());
        assert!(solid_fraction_surface(&p.view(), 2.9).is_none());
        let mut sph = p.clone();
        sph.radius = None;
        assert!(solid_fraction_surface(&sph.view(), 6.0).is_none());
        let mut empty = Particles::sph(1.0, Vec::new());
        empty.radius = Some(Vec::new());
        assert!(solid_fraction_surface(&empty.view(), 6.0).is_none());
    }
}
