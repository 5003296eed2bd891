//! Final height h_f, runout r_f and repose angle α_r of a deposit (paper §3.3, Figs. 11–14).

use super::solid_fraction_surface::solid_fraction_surface;
use super::surface::{
    repose_line, volume_repose, VolumeSurface, REPOSE_MIN_HEIGHT_SPACINGS, REPOSE_WINDOW,
};
use super::volume_surface::volume_surface;
use super::Profile;
use crate::sim::ParticleView;

/// Bins whose centre lies within this fraction of r_i make up "the centre" (h_f).
pub const CENTRE_FRACTION_OF_R_I: f64 = 0.1;
/// A bin is part of the deposit when its highest top is at least this many spacings high…
pub const TOE_MIN_HEIGHT_SPACINGS: f64 = 0.5;
/// …and its particles would cover at least this fraction of the bin's annulus in one layer.
pub const TOE_MIN_COVERAGE: f64 = 0.25;
/// Runs of at most this many bins that fail the test do not end the deposit.
pub const TOE_MAX_GAP_BINS: usize = 1;

/// What the final surface says about the deposit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deposit {
    /// Final height h_f at the centre [m].
    pub h_f_m: f64,
    /// Runout radius r_f: the toe [m].
    pub r_f_m: f64,
    /// Repose angle α_r [°], from the least-squares line of the surface in `window`.
    pub repose_angle_deg: f64,
    /// Root-mean-square distance (vertical) of the fitted bins from the line [m].
    pub repose_fit_residual_m: f64,
    /// Radial extent (first and last bin centre) of the bins used by the fit [m].
    pub window: (f64, f64),
    /// Number of bins (or samples) in the fit.
    pub fit_bins: usize,
    /// The surface α_r was fitted to.
    pub repose_surface: ReposeSurface,
}

/// Which surface the repose line goes through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReposeSurface {
    /// The highest particle top per bin of the [`Profile`] (a fallback: deposits too thin
    /// for the others).
    Tops,
    /// The volume-equivalent height of [`volume_surface`] (SPH particles).
    Volume,
    /// The half-bulk solid-fraction surface of [`solid_fraction_surface`] (DEM grains).
    SolidFraction,
}

impl ReposeSurface {
    pub fn as_str(self) -> &'static str {
        match self {
            ReposeSurface::Tops => "tops",
            ReposeSurface::Volume => "volume",
            ReposeSurface::SolidFraction => "solid_fraction",
        }
    }
}

/// The surface does not hold what a measurement needs.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DepositError {
    #[error("the deposit profile is empty: no bin is at least half a spacing thick and a quarter covered")]
    Empty,
    #[error(
        "only {found} surface points (profile bins, or the samples of surface.csv) between {lo}·h_f and {hi}·h_f \
         inside the toe (need 3 to fit a repose angle); use finer bins or a finer resolution"
    )]
    TooFewSurfaceBins { found: usize, lo: f64, hi: f64 },
}

/// The surface α_r is fitted to for `view` (whose tops are `profile`): the volume-equivalent
/// height ([`volume_surface`]) of SPH particles, which tile the deposit; the half-bulk
/// solid-fraction surface ([`solid_fraction_surface`]) of DEM grains, at the profile's h_f;
/// `None` (the tops of `profile` then) where neither can be measured.
pub fn repose_surface(
    view: &ParticleView<'_>,
    profile: &Profile,
) -> Option<(VolumeSurface, ReposeSurface)> {
    if view.radius.is_some() {
        solid_fraction_surface(view, centre_height(profile))
            .map(|s| (s, ReposeSurface::SolidFraction))
    } else {
        volume_surface(view).map(|s| (s, ReposeSurface::Volume))
    }
}

impl Deposit {
    /// Measure h_f and r_f on `profile` (the rules of [`Deposit::from_profile`]) and α_r
    /// ([`volume_repose`]) on the surface of [`repose_surface`] (the tops of `profile` where
    /// there is none).
    pub fn from_view(view: &ParticleView<'_>, profile: &Profile) -> Result<Deposit, DepositError> {
        Deposit::from_surface(profile, repose_surface(view, profile).as_ref())
    }

    /// [`Deposit::from_view`] given its [`repose_surface`] (for a caller that also writes the
    /// surface, so that it is computed once): α_r on `surface`, else on the tops of `profile`.
    pub fn from_surface(
        profile: &Profile,
        surface: Option<&(VolumeSurface, ReposeSurface)>,
    ) -> Result<Deposit, DepositError> {
        let Some((surface, kind)) = surface else {
            return Deposit::from_profile(profile);
        };
        // h_f and r_f do not need the tops' repose fit.
        let r_f_m = toe(profile).ok_or(DepositError::Empty)?;
        let h_f_m = centre_height(profile);
        let fit = volume_repose(surface, h_f_m, r_f_m, profile.spacing_m).map_err(|found| {
            DepositError::TooFewSurfaceBins {
                found,
                lo: REPOSE_WINDOW.0,
                hi: REPOSE_WINDOW.1,
            }
        })?;
        Ok(Deposit {
            h_f_m,
            r_f_m,
            repose_angle_deg: fit.angle_deg,
            repose_fit_residual_m: fit.residual_m,
            window: fit.window,
            fit_bins: fit.samples,
            repose_surface: *kind,
        })
    }

    /// Measure h_f, r_f and α_r on `profile`.
    ///
    /// Rules (documented here because the paper only shows them in Figs. 11–12):
    /// - **h_f**: mean height of the non-empty bins whose centre lies within
    ///   [`CENTRE_FRACTION_OF_R_I`]·r_i of the axis (at least the first non-empty bin). On a
    ///   flat top this is the top; on a cone with bins of width b it is the tip less about
    ///   ½ b tan α_r at most (b = Δx at the paper's SPH resolution: one bin).
    /// - **r_f** (the toe): walking outward from the axis, a bin belongs to the deposit when
    ///   its highest top is ≥ [`TOE_MIN_HEIGHT_SPACINGS`] spacing and its particles, one
    ///   spacing² each, would cover ≥ [`TOE_MIN_COVERAGE`] of its annulus 2π r b; runs of
    ///   up to [`TOE_MAX_GAP_BINS`] failing bins are bridged, a longer run ends the deposit.
    ///   r_f is the outer edge (r + half-size) of the outermost particle of the last deposit
    ///   bin. A few stray grains beyond the toe, or a sparse fringe, do not move it.
    /// - **α_r**: robust (Huber) line h = c₀ − r tan α_r through the bin centres (r) and
    ///   heights of every non-empty bin inside r_f whose height lies in
    ///   [`REPOSE_WINDOW`]·h_f and above [`REPOSE_MIN_HEIGHT_SPACINGS`] spacings: this leaves
    ///   out the flat top or tip, the thin toe and a one-particle apron.
    pub fn from_profile(profile: &Profile) -> Result<Deposit, DepositError> {
        let r_f_m = toe(profile).ok_or(DepositError::Empty)?;
        let h_f_m = centre_height(profile);
        let (lo, hi) = REPOSE_WINDOW;
        let h_min = (lo * h_f_m).max(REPOSE_MIN_HEIGHT_SPACINGS * profile.spacing_m);
        let bins: Vec<(f64, f64)> = (0..profile.len())
            .filter(|&k| profile.count[k] > 0 && profile.r_centre(k) <= r_f_m)
            .map(|k| (profile.r_centre(k), profile.h_m[k]))
            .filter(|&(_, h)| h >= h_min && h <= hi * h_f_m)
            .collect();
        if bins.len() < 3 {
            return Err(DepositError::TooFewSurfaceBins {
                found: bins.len(),
                lo,
                hi,
            });
        }
        let (angle, rms) = repose_line(&bins);
        Ok(Deposit {
            h_f_m,
            r_f_m,
            repose_angle_deg: angle,
            repose_fit_residual_m: rms,
            window: (bins[0].0, bins[bins.len() - 1].0),
            fit_bins: bins.len(),
            repose_surface: ReposeSurface::Tops,
        })
    }
}

/// h_f: the rule in [`Deposit::from_profile`].
fn centre_height(profile: &Profile) -> f64 {
    let r_c = CENTRE_FRACTION_OF_R_I * profile.r_i_m;
    let (mut sum, mut n) = (0.0, 0usize);
    for k in 0..profile.len() {
        if profile.count[k] == 0 {
            continue;
        }
        if n > 0 && profile.r_centre(k) >= r_c {
            break;
        }
        sum += profile.h_m[k];
        n += 1;
    }
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

/// r_f: the rule in [`Deposit::from_profile`]; `None` when no bin qualifies.
fn toe(profile: &Profile) -> Option<f64> {
    let s = profile.spacing_m;
    let in_deposit = |k: usize| {
        let r = profile.r_centre(k);
        let annulus = 2.0 * std::f64::consts::PI * r * profile.bin_m;
        profile.h_m[k] >= TOE_MIN_HEIGHT_SPACINGS * s
            && profile.count[k] as f64 * s * s >= TOE_MIN_COVERAGE * annulus
    };
    let (mut last, mut gap) = (None, 0usize);
    for k in 0..profile.len() {
        if in_deposit(k) {
            last = Some(k);
            gap = 0;
        } else if last.is_some() {
            gap += 1;
            if gap > TOE_MAX_GAP_BINS {
                break;
            }
        }
    }
    last.map(|k| profile.r_out_m[k])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observables::deposit_profile;
    use crate::observables::synthetic::{cone_lattice, Particles};

    fn measure(p: &Particles, r_i: f64) -> Deposit {
        Deposit::from_profile(&deposit_profile(&p.view(), r_i, p.spacing_m)).unwrap()
    }

    #[test]
    fn a_lattice_cone_gives_its_height_runout_and_angle() {
        // Cone h = 0.1 m, α = 25°, toe at 0.1 / tan 25° = 0.2145 m.
        let dx = 0.005;
        let t = 25f64.to_radians().tan();
        let d = measure(&cone_lattice(dx, 0.1, t, 0.1, 0.0, 1), 0.05);
        // The lattice tops are multiples of dx under the surface: h_f is within one dx below.
        assert!(
            d.h_f_m <= 0.1 && d.h_f_m > 0.1 - 1.01 * dx,
            "h_f = {}",
            d.h_f_m
        );
        // The lattice's own toe: the last cell whose top dx fits under the surface, at
        // r = (0.1 − dx) / tan α, plus its half-width.
        let toe = (0.1 - dx) / t + 0.5 * dx;
        assert!(
            (d.r_f_m - toe).abs() <= 0.5 * dx,
            "r_f = {} vs {toe}",
            d.r_f_m
        );
        assert!(
            (d.repose_angle_deg - 25.0).abs() < 1.0,
            "α = {}",
            d.repose_angle_deg
        );
        assert!(d.repose_fit_residual_m < dx);
        assert!(d.fit_bins >= 10);
    }

    #[test]
    fn a_truncated_cone_keeps_its_flat_top_and_fits_only_the_flank() {
        // Flat top at 0.03 m, flank of 30° reaching the floor at 0.12 / tan 30° = 0.2078 m.
        let dx = 0.004;
        let t = 30f64.to_radians().tan();
        let d = measure(&cone_lattice(dx, 0.03, t, 0.12, 0.0, 1), 0.1);
        assert!((d.h_f_m - 0.03).abs() <= dx, "h_f = {}", d.h_f_m);
        let toe = (0.12 - dx) / t + 0.5 * dx;
        assert!(
            (d.r_f_m - toe).abs() <= 0.5 * dx,
            "r_f = {} vs {toe}",
            d.r_f_m
        );
        assert!(
            (d.repose_angle_deg - 30.0).abs() < 1.5,
            "α = {}",
            d.repose_angle_deg
        );
        // The window starts where the flank does: r_t = (0.12 − 0.85·0.03)/tan 30°.
        let flank_top = (0.12 - 0.85 * 0.03) / t;
        assert!(d.window.0 >= flank_top - 2.0 * dx, "window {:?}", d.window);
    }

    #[test]
    fn jitter_and_stray_grains_move_the_measurement_little() {
        let dx = 0.005;
        let t = 25f64.to_radians().tan();
        let mut p = cone_lattice(dx, 0.1, t, 0.1, 0.2, 7);
        // Five stray grains scattered on the floor well beyond the toe.
        for k in 0..5 {
            let a = k as f64 * 1.3;
            p.position.push([0.3 * a.cos(), 0.3 * a.sin(), 0.5 * dx]);
            p.velocity.push([0.0; 3]);
            p.mass.push(1.0);
        }
        let d = measure(&p, 0.05);
        assert!((d.h_f_m - 0.1).abs() <= 1.5 * dx, "h_f = {}", d.h_f_m);
        let toe = (0.1 - dx) / t + 0.5 * dx;
        assert!(
            (d.r_f_m - toe).abs() <= 1.0 * dx,
            "r_f = {} vs {toe}",
            d.r_f_m
        );
        assert!(
            (d.repose_angle_deg - 25.0).abs() < 1.5,
            "α = {}",
            d.repose_angle_deg
        );
    }

    #[test]
    fn a_one_particle_apron_beyond_a_low_cone_does_not_flatten_the_angle() {
        // A cone only 6 spacings high (h_f = 0.03 m, 25°, as coarse SPH deposits are), and a
        // monolayer apron on the floor from its toe out to 0.1 m beyond it: 0.15 h_f is below
        // one spacing, so the apron bins (h = dx) would sit inside the height window.
        let dx = 0.005;
        let t = 25f64.to_radians().tan();
        let mut p = cone_lattice(dx, 0.03, t, 0.03, 0.0, 1);
        let bare = measure(&p, 0.05);
        let toe = 0.03 / t;
        let n = (0.4 / dx) as i64;
        for j in -n..n {
            for i in -n..n {
                let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                let r = x.hypot(y);
                if r > toe && r < toe + 0.1 {
                    p.position.push([x, y, 0.5 * dx]);
                    p.velocity.push([0.0; 3]);
                    p.mass.push(1.0);
                }
            }
        }
        let d = measure(&p, 0.05);
        // The apron changes nothing: the same bins, the same line as the bare cone.
        assert!(d.window.1 < toe, "window {:?} reaches the apron", d.window);
        assert_eq!(d.window, bare.window);
        assert!(
            (d.repose_angle_deg - bare.repose_angle_deg).abs() < 1e-9,
            "α = {} with the apron, {} without",
            d.repose_angle_deg,
            bare.repose_angle_deg
        );
        // A 6-spacing staircase under a 25° line: within 5° of it (the tall cones above test
        // the accuracy; this one tests the apron).
        assert!(
            (d.repose_angle_deg - 25.0).abs() < 5.0,
            "α = {}",
            d.repose_angle_deg
        );
    }

    #[test]
    fn an_empty_or_too_coarse_profile_is_a_typed_error() {
        let none = Particles::sph(0.01, vec![]);
        let e = Deposit::from_profile(&deposit_profile(&none.view(), 0.05, 0.01));
        assert_eq!(e, Err(DepositError::Empty));
        // A single column of particles: a toe, but no flank to fit.
        let column = Particles::sph(
            0.01,
            (0..5)
                .map(|k| [0.0, 0.0, 0.005 + 0.01 * k as f64])
                .collect(),
        );
        let e = Deposit::from_profile(&deposit_profile(&column.view(), 0.05, 0.01));
        assert!(
            matches!(e, Err(DepositError::TooFewSurfaceBins { found: 0, .. })),
            "{e:?}"
        );
    }
}
