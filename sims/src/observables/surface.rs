//! The sampled free surface that α_r is fitted to, and the fit: what the deposit's
//! measurement ([`deposit`](super::deposit)), the SPH volume-equivalent height
//! ([`volume_surface`](super::volume_surface)) and the DEM solid-fraction surface
//! ([`solid_fraction_surface`](super::solid_fraction_surface)) share. The imports run one
//! way: the deposit uses both surfaces, all three use this module, and it uses none of them.

/// The repose fit uses the surface between these fractions of h_f.
pub const REPOSE_WINDOW: (f64, f64) = (0.15, 0.85);
/// …and only bins at least this many spacings high: a bin one particle thick is a monolayer
/// on the floor (the apron a coarse SPH deposit spreads at zero confining stress), whose top
/// is the particle size, not a point of the sloping surface.
pub const REPOSE_MIN_HEIGHT_SPACINGS: f64 = 1.5;

/// Half-width of the radial window of each sample, in spacings: three spacings in all, so
/// that a window always holds whole particle rows of a staircase surface (measured on 5-row
/// lattice cones with jitter: a half-width of 1 spacing was up to 7° off, 1.5 within 1.2°).
pub const HALF_WIDTH_SPACINGS: f64 = 1.5;
/// Distance between samples, in spacings.
pub const STEP_SPACINGS: f64 = 0.5;
/// The fit starts outward of the last sample at least this fraction of h_f high: the end
/// of the flat top (or the tip).
pub const CREST_FRACTION: f64 = 0.95;

/// Samples of a surface height h(r) [m] at radii `r_m` [m], on the grid of
/// [`STEP_SPACINGS`] and [`HALF_WIDTH_SPACINGS`]: the volume-equivalent height of
/// [`volume_surface`](super::volume_surface::volume_surface) (SPH) or the half-bulk
/// solid-fraction surface of
/// [`solid_fraction_surface`](super::solid_fraction_surface::solid_fraction_surface) (DEM).
#[derive(Debug, Clone, PartialEq)]
pub struct VolumeSurface {
    pub r_m: Vec<f64>,
    pub h_m: Vec<f64>,
}

/// The repose line fitted to a [`VolumeSurface`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VolumeRepose {
    /// α_r [°].
    pub angle_deg: f64,
    /// RMS vertical misfit of the samples used [m].
    pub residual_m: f64,
    /// First and last sample radius used [m].
    pub window: (f64, f64),
    /// Samples used.
    pub samples: usize,
}

/// α_r: the robust (Huber) line through the samples outward of the crest (the last sample at
/// least [`CREST_FRACTION`]·min(h_f, max h) high) and inside the toe r_f, whose height lies
/// in [`REPOSE_WINDOW`]·h_f and above [`REPOSE_MIN_HEIGHT_SPACINGS`] spacings (the same
/// height window as the tops' fit). With fewer than 3 such samples, the number found.
pub fn volume_repose(
    surface: &VolumeSurface,
    h_f_m: f64,
    r_f_m: f64,
    spacing_m: f64,
) -> Result<VolumeRepose, usize> {
    let h_max = surface.h_m.iter().cloned().fold(0.0, f64::max);
    let crest_h = CREST_FRACTION * h_f_m.min(h_max);
    let crest = surface
        .h_m
        .iter()
        .rposition(|&h| h >= crest_h)
        .ok_or(0usize)?;
    let (lo, hi) = REPOSE_WINDOW;
    let h_min = (lo * h_f_m).max(REPOSE_MIN_HEIGHT_SPACINGS * spacing_m);
    let pts: Vec<(f64, f64)> = surface
        .r_m
        .iter()
        .zip(&surface.h_m)
        .skip(crest + 1)
        .map(|(&r, &h)| (r, h))
        .filter(|&(r, h)| r <= r_f_m && h >= h_min && h <= hi * h_f_m)
        .collect();
    if pts.len() < 3 {
        return Err(pts.len());
    }
    let (angle_deg, residual_m) = repose_line(&pts);
    Ok(VolumeRepose {
        angle_deg,
        residual_m,
        window: (pts[0].0, pts[pts.len() - 1].0),
        samples: pts.len(),
    })
}

/// α_r = atan(−c₁) [°] of the robust line h = c₀ + c₁ r through the (r, h) `points`
/// ([`talus_fit::huber_line`], the line the reports fit too), and the RMS vertical misfit of
/// the points about it [m].
pub(crate) fn repose_line(points: &[(f64, f64)]) -> (f64, f64) {
    let line = talus_fit::huber_line(points).line;
    ((-line.slope).atan().to_degrees(), line.rms_residual(points))
}
