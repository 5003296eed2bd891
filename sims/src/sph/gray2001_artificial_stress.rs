//! Artificial stress against the tensile instability (Monaghan 2000; Gray, Monaghan & Swift
//! 2001), as used by Bui et al. (2008).
//!
//! Per particle, R_i = Q diag(R'_k) Qᵀ with R'_k = −ε σ_k / ρ_i² for tensile principal stresses
//! σ_k > 0, else 0; per pair the momentum bracket gains f_ijⁿ (R_i + R_j) with
//! f_ij = W(r_ij)/W(Δx).
//!
//! For cohesionless soil with φ < 36.87° it never acts: Bui's corrections keep every state
//! on or inside the cone, where the largest principal stress is ≤ −p (1 − 2√3 α_φ) < 0
//! (derived and tested in `drucker_prager`), and return a state beyond the apex exactly to
//! σ = 0. Both evaluations of a step follow the corrections, so no state it sees is tensile:
//! the paper's φ = 30°, c = 0 runs give the same bits with it on and off
//! (`sims/tests/sph_robustness.rs`; quick-sph-a0.55 too). It cannot be the cause of the
//! repose angle below φ that the paper suspects; it matters with cohesion or φ > 36.87°.

use super::tensor::{to_mat, Sym};
use nalgebra::{Matrix3, SymmetricEigen};

/// R_i for stress σ_i and density ρ_i, with coefficient ε [Pa·m⁶/kg² per Pa].
pub fn artificial_stress(sigma: &Sym, rho: f64, eps: f64) -> Sym {
    // Compressive states (the usual one in a granular column) need no work.
    let m = to_mat(sigma);
    let mat = Matrix3::from_fn(|i, j| m[i][j]);
    let eig = SymmetricEigen::new(mat);
    let mut r = [0.0; 6];
    let scale = -eps / (rho * rho);
    for k in 0..3 {
        let s = eig.eigenvalues[k];
        if s > 0.0 {
            let q = eig.eigenvectors.column(k);
            let c = scale * s;
            r[0] += c * q[0] * q[0];
            r[1] += c * q[1] * q[1];
            r[2] += c * q[2] * q[2];
            r[3] += c * q[0] * q[1];
            r[4] += c * q[1] * q[2];
            r[5] += c * q[2] * q[0];
        }
    }
    r
}

/// Quick test whether σ can have a tensile principal stress: Gershgorin bound on the
/// largest eigenvalue (false ⇒ all principal stresses ≤ 0 and R = 0).
#[inline]
pub fn may_be_tensile(s: &Sym) -> bool {
    s[0] + s[3].abs() + s[5].abs() > 0.0
        || s[1] + s[3].abs() + s[4].abs() > 0.0
        || s[2] + s[4].abs() + s[5].abs() > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniaxial tension along x: R = diag(−ε σ/ρ², 0, 0); compression: R = 0.
    #[test]
    fn acts_on_tensile_principal_stresses_only() {
        let r = artificial_stress(&[100.0, -50.0, -20.0, 0.0, 0.0, 0.0], 2.0, 0.5);
        assert!((r[0] + 0.5 * 100.0 / 4.0).abs() < 1e-12);
        assert!(r[1].abs() < 1e-12 && r[2].abs() < 1e-12 && r[3].abs() < 1e-12);
        let z = artificial_stress(&[-1.0, -2.0, -3.0, 0.1, 0.0, 0.0], 2.0, 0.5);
        assert!(z.iter().all(|v| v.abs() < 1e-15));
        assert!(!may_be_tensile(&[-1.0, -2.0, -3.0, 0.1, 0.0, 0.0]));
    }

    /// A rotated uniaxial tension gives the rotated R (the eigenvectors are used).
    #[test]
    fn rotates_with_the_stress() {
        // σ = T n nᵀ with n = (1, 1, 0)/√2: σ_xx = σ_yy = σ_xy = T/2.
        let t = 10.0;
        let r = artificial_stress(&[t / 2.0, t / 2.0, 0.0, t / 2.0, 0.0, 0.0], 1.0, 1.0);
        for v in [r[0], r[1], r[3]] {
            assert!((v + t / 2.0).abs() < 1e-10, "{r:?}");
        }
    }
}
