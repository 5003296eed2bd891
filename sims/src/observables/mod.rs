//! Deposit measurements over a [`ParticleView`](crate::sim::ParticleView): pure functions,
//! called only at probe time (never inside a step).
//!
//! - [`profile`]: the axisymmetric free surface h(r) ([`deposit_profile`]);
//! - [`deposit`]: h_f, r_f and the repose angle α_r read from that surface ([`Deposit`]);
//! - [`volume_surface`]: the volume-equivalent height of an SPH deposit, which α_r is fitted
//!   to for SPH;
//! - [`solid_fraction_surface`]: the half-bulk solid-fraction surface of a DEM deposit, which
//!   α_r is fitted to for DEM;
//! - [`surface`]: what the three above share, below all of them: the sampled surface type,
//!   its sampling grid, the height window of the repose fit and the fit itself (the Huber
//!   line of `talus-fit`, which the reports fit too);
//! - [`energy`]: ΔE/E_Pi and Lube's runout length d/V_i^(1/3) (§3.3, §3.5);
//! - [`nondeformed`]: the radius r_n of the undisturbed centre (§3.2, Fig. 10);
//! - [`probes`]: heights at the centre and at the moving wall (Fig. 17), the front and the SPH
//!   density range, for history.csv.
//!
//! Every rule here is stated in the function's doc, because the paper does not define
//! them precisely and the reports compare numbers measured by these rules.

pub mod deposit;
pub mod energy;
pub mod nondeformed;
pub mod probes;
pub mod profile;
pub mod solid_fraction_surface;
pub mod surface;
pub mod volume_surface;

#[cfg(any(test, feature = "test-support"))]
pub mod synthetic;

pub use deposit::{repose_surface, Deposit, DepositError, ReposeSurface};
pub use energy::{d_over_cbrt_v, dissipated_energy_ratio};
pub use nondeformed::{nondeformed_radius, NondeformedRadius, PAPER_STRAIN_THRESHOLDS};
pub use probes::{density_range, front, h_center, h_wall};
pub use profile::{deposit_profile, Profile};

use crate::sim::ParticleView;

/// Half the vertical extent of particle `i`: the grain radius (DEM), else Δx/2 (SPH).
#[inline]
pub(crate) fn half_size(view: &ParticleView<'_>, i: usize) -> f64 {
    match view.radius {
        Some(r) => r[i],
        None => 0.5 * view.spacing_m,
    }
}

/// Distance of a point from the z axis [m].
#[inline]
pub(crate) fn radial(p: [f64; 3]) -> f64 {
    p[0].hypot(p[1])
}
