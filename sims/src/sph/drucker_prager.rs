//! Drucker–Prager elastoplasticity of Bui et al. (2008), paper Eqs. (5)–(15), with the 3-D
//! constants of Eqs. (9)–(10) and Bui's two stress corrections.
//!
//! Sign convention: tension positive. I₁ = tr σ < 0 in compression, P = −I₁/3 (Eq. 6),
//! s = σ + P δ (Eq. 5), J₂ = ½ s : s.

use super::scene::MaterialSpec;
use super::tensor::{ddot, deviator, j2, to_mat, trace, Sym};

/// Eq. (9): α_φ = 2 sin φ / (√3 (3 − sin φ)) (φ in radians).
pub fn alpha_phi(phi: f64) -> f64 {
    2.0 * phi.sin() / (3f64.sqrt() * (3.0 - phi.sin()))
}

/// Eq. (10): k_c = 6 c cos φ / (√3 (3 − sin φ)) [Pa] (φ in radians, c in Pa).
pub fn k_c(c: f64, phi: f64) -> f64 {
    6.0 * c * phi.cos() / (3f64.sqrt() * (3.0 - phi.sin()))
}

/// Material constants of the elastoplastic law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DruckerPrager {
    /// Bulk modulus K [Pa].
    pub k: f64,
    /// Shear modulus G [Pa].
    pub g: f64,
    pub alpha_phi: f64,
    /// k_c [Pa].
    pub k_c: f64,
    /// sin ψ (the plastic potential of Eq. 8).
    pub sin_psi: f64,
}

/// Below this f [Pa] a state counts as elastic (the tolerance of tiSPHi,
/// Rabmelon/tiSPHi `solver_sph_dp.py`, an implementation of Bui et al. 2008).
const YIELD_TOL_PA: f64 = 1e-4;

impl DruckerPrager {
    /// Eq. (7): f = √J₂ + α_φ I₁ − k_c [Pa], from √J₂ and I₁ = tr σ.
    #[inline]
    pub fn yield_function(&self, sqrt_j2: f64, i1: f64) -> f64 {
        sqrt_j2 + self.alpha_phi * i1 - self.k_c
    }

    pub fn from_material(m: &MaterialSpec) -> Self {
        let phi = m.friction_deg.to_radians();
        Self {
            k: m.bulk_modulus_pa,
            g: m.shear_modulus(),
            alpha_phi: alpha_phi(phi),
            k_c: k_c(m.cohesion_pa, phi),
            sin_psi: m.dilatancy_deg.to_radians().sin(),
        }
    }

    /// Eq. (11) elastic part: 2G ε̇ + (K − 2G/3) tr(ε̇) δ.
    #[inline]
    pub fn elastic_rate(&self, eps_dot: &Sym) -> Sym {
        let lam = (self.k - 2.0 * self.g / 3.0) * trace(eps_dot);
        let g2 = 2.0 * self.g;
        [
            g2 * eps_dot[0] + lam,
            g2 * eps_dot[1] + lam,
            g2 * eps_dot[2] + lam,
            g2 * eps_dot[3],
            g2 * eps_dot[4],
            g2 * eps_dot[5],
        ]
    }

    /// Eq. (14) generalised to ψ ≥ 0 (Bui et al. 2008): the plastic multiplier rate
    /// λ̇ = (3 α_φ K tr ε̇ + (G/√J₂) s : ε̇) / (27 α_φ K sin ψ + G), applied only on or
    /// beyond the yield surface and clamped at 0 (elastic unloading). Returns
    /// (the plastic stress-rate correction −λ̇ (9 K sin ψ δ + (G/√J₂) s), λ̇).
    #[inline]
    pub fn plastic_rate(&self, sigma: &Sym, eps_dot: &Sym) -> (Sym, f64) {
        let s = deviator(sigma);
        let sqrt_j2 = (0.5 * ddot(&s, &s)).sqrt();
        let f = self.yield_function(sqrt_j2, trace(sigma));
        if f < -YIELD_TOL_PA || sqrt_j2 <= 0.0 {
            return ([0.0; 6], 0.0);
        }
        let g_over = self.g / sqrt_j2;
        let num = 3.0 * self.alpha_phi * self.k * trace(eps_dot) + g_over * ddot(&s, eps_dot);
        let lambda_dot = (num / (27.0 * self.alpha_phi * self.k * self.sin_psi + self.g)).max(0.0);
        let vol = lambda_dot * 9.0 * self.k * self.sin_psi;
        let dev = lambda_dot * g_over;
        (
            [
                -vol - dev * s[0],
                -vol - dev * s[1],
                -vol - dev * s[2],
                -dev * s[3],
                -dev * s[4],
                -dev * s[5],
            ],
            lambda_dot,
        )
    }

    /// Rate of the equivalent plastic strain √(2/3 ε̇_p : ε̇_p) with ε̇_p = λ̇ ∂g/∂σ, Eq. (13):
    /// ∂g/∂σ = s/(2√J₂) + 3 sin ψ δ, so ε̇_p : ε̇_p = λ̇² (½ + 27 sin²ψ).
    #[inline]
    pub fn equivalent_plastic_rate(&self, lambda_dot: f64) -> f64 {
        lambda_dot * ((2.0 / 3.0) * (0.5 + 27.0 * self.sin_psi * self.sin_psi)).sqrt()
    }

    /// Bui et al. (2008)'s corrections, in order: (1) tension cracking: if −α_φ I₁ + k_c < 0,
    /// shift the normal stresses by −(I₁ − k_c/α_φ)/3; (2) scaling back: if
    /// −α_φ I₁ + k_c < √J₂, scale s by r = (−α_φ I₁ + k_c)/√J₂. Returns the corrected stress.
    ///
    /// A state that (1) cuts, or that (2) finds at the apex (−α_φ I₁ + k_c ≤ 0, so r = 0),
    /// is returned as the apex itself, σ = k_c/(3 α_φ) δ: in exact arithmetic (1) leaves
    /// I₁ = k_c/α_φ, so −α_φ I₁ + k_c = 0 and (2) scales s to zero. Carried out in floating
    /// point, the two steps left a rounding-level remainder (σ ≈ +1e-15 δ Pa for c = 0), a
    /// "tensile" state that switched the artificial stress on, with R ~ 1e-21, at a pow per
    /// pair.
    #[inline]
    pub fn return_map(&self, sigma: &Sym) -> Sym {
        let mut out = *sigma;
        let i1 = trace(&out);
        let apex = self.k_c / (3.0 * self.alpha_phi);
        let cap = -self.alpha_phi * i1 + self.k_c;
        if cap < 0.0 {
            // α_φ > 0 here (k_c ≥ 0).
            return [apex, apex, apex, 0.0, 0.0, 0.0];
        }
        let sqrt_j2 = j2(&out).sqrt();
        if cap < sqrt_j2 {
            if cap <= 0.0 && self.alpha_phi > 0.0 {
                return [apex, apex, apex, 0.0, 0.0, 0.0];
            }
            let r = (cap / sqrt_j2).max(0.0);
            let m = i1 / 3.0;
            let s = deviator(&out);
            out = [
                m + r * s[0],
                m + r * s[1],
                m + r * s[2],
                r * s[3],
                r * s[4],
                r * s[5],
            ];
        }
        out
    }
}

/// Eq. (15) Jaumann terms σ^{αγ} ω̇^{βγ} + σ^{γβ} ω̇^{αγ} = (ω̇σ) + (ω̇σ)ᵀ, with the spin
/// ω̇ = ½ (∇v − ∇vᵀ) given by its components `[ω_xy, ω_yz, ω_zx]`.
#[inline]
pub fn jaumann_rate(sigma: &Sym, spin: &[f64; 3]) -> Sym {
    let (a, b, c) = (spin[0], spin[1], spin[2]);
    let w = [[0.0, a, -c], [-a, 0.0, b], [c, -b, 0.0]];
    let s = to_mat(sigma);
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| w[i][k] * s[k][j]).sum();
        }
    }
    [
        2.0 * m[0][0],
        2.0 * m[1][1],
        2.0 * m[2][2],
        m[0][1] + m[1][0],
        m[1][2] + m[2][1],
        m[2][0] + m[0][2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn dp(c: f64, phi_deg: f64) -> DruckerPrager {
        DruckerPrager::from_material(&MaterialSpec {
            cohesion_pa: c,
            friction_deg: phi_deg,
            ..MaterialSpec::default()
        })
    }

    /// Hand values of Eqs. (9)–(10): α_φ(30°) = 0.23094, k_c(c = 1 kPa, 30°) = 2·6·cos30/(√3·2.5)·500.
    #[test]
    fn constants_match_hand_values() {
        let p = 30f64.to_radians();
        assert!((alpha_phi(p) - 0.230940).abs() < 1e-6);
        assert!((k_c(1000.0, p) - 6000.0 * p.cos() / (3f64.sqrt() * 2.5)).abs() < 1e-9);
        assert!((k_c(1000.0, p) - 1200.0).abs() < 1e-9);
    }

    /// Consistency: on the yield surface, σ̇ = elastic + plastic keeps ḟ = 0 (to first order).
    #[test]
    fn plastic_rate_keeps_the_state_on_the_surface() {
        let m = dp(0.0, 30.0);
        // A state on the cone: P = 1000 Pa, s along a shear direction with √J₂ = 3 α P.
        let p = 1000.0;
        let sj = 3.0 * m.alpha_phi * p;
        let s: Sym = [0.0, 0.0, 0.0, sj, 0.0, 0.0];
        let sigma = [-p, -p, -p, s[3], 0.0, 0.0];
        assert!(m.yield_function(j2(&sigma).sqrt(), trace(&sigma)).abs() < 1e-9);
        let eps: Sym = [1e-3, -2e-3, 5e-4, 3e-3, -1e-3, 2e-3];
        let (pl, ld) = m.plastic_rate(&sigma, &eps);
        assert!(ld > 0.0);
        let el = m.elastic_rate(&eps);
        let dt = 1e-7;
        let next: Sym = std::array::from_fn(|k| sigma[k] + dt * (el[k] + pl[k]));
        let f1 = m.yield_function(j2(&next).sqrt(), trace(&next));
        assert!(f1.abs() < 1e-6 * p, "f after = {f1}");
    }

    /// Jaumann: a rigid rotation of the stress, so the invariants do not change.
    #[test]
    fn jaumann_preserves_invariants() {
        let s: Sym = [-3.0, -1.0, -2.0, 0.5, 0.2, -0.4];
        let j = jaumann_rate(&s, &[0.3, -0.7, 0.2]);
        assert!(trace(&j).abs() < 1e-12);
        // d(J₂)/dt = s : ṡ = s : J = 0.
        assert!(ddot(&deviator(&s), &j).abs() < 1e-12);
    }

    fn sym_strategy(scale: f64) -> impl Strategy<Value = Sym> {
        prop::array::uniform6(-scale..scale)
    }

    proptest! {
        /// Property: after an update followed by Bui's corrections the stress is
        /// admissible, f ≤ tol, and the mean stress is never tensile beyond the apex
        /// (I₁ ≤ k_c/α_φ).
        #[test]
        fn corrected_update_is_admissible(
            sigma in sym_strategy(5e4), eps in sym_strategy(10.0), c in 0.0f64..2000.0,
            phi in 5.0f64..60.0, dt in 1e-6f64..1e-3,
        ) {
            let m = dp(c, phi);
            let (pl, _) = m.plastic_rate(&sigma, &eps);
            let el = m.elastic_rate(&eps);
            let j = jaumann_rate(&sigma, &[eps[3], eps[4], eps[5]]);
            let trial: Sym = std::array::from_fn(|k| sigma[k] + dt * (el[k] + pl[k] + j[k]));
            let out = m.return_map(&trial);
            let scale = 1.0 + trial.iter().map(|v| v.abs()).fold(0.0, f64::max);
            let f = m.yield_function(j2(&out).sqrt(), trace(&out));
            prop_assert!(f <= 1e-9 * scale, "f = {}", f);
            prop_assert!(trace(&out) <= m.k_c / m.alpha_phi + 1e-9 * scale);
        }
    }

    proptest! {
        /// Derived: on the cohesionless cone the largest principal stress is at most
        /// −p (1 − 2√3 α_φ) (the largest principal deviator is (2/√3)√J₂ ≤ (2/√3)·3 α_φ p),
        /// which is compressive for α_φ < 1/(2√3), i.e. φ < 36.87°. So after Bui's
        /// corrections no principal stress is tensile and the artificial stress of
        /// Gray et al. (2001) does not act on them: for the paper's φ = 30°, c = 0 it is inert
        /// (the same bits on and off: `sims/tests/sph_robustness.rs`). Beyond 36.87° it acts.
        #[test]
        fn no_tensile_principal_stress_on_the_cohesionless_cone_below_36_87_deg(
            trial in sym_strategy(5e4), phi in 5.0f64..36.8,
        ) {
            let out = dp(0.0, phi).return_map(&trial);
            let scale = 1.0 + trial.iter().map(|v| v.abs()).fold(0.0, f64::max);
            let r = crate::sph::gray2001_artificial_stress::artificial_stress(&out, 1.0, 1.0);
            prop_assert!(r.iter().all(|v| v.abs() <= 1e-9 * scale), "{:?} -> {:?}", out, r);
        }
    }

    /// Beyond the apex (tension, with or without shear) the corrections return the apex
    /// exactly: σ = 0 for c = 0, so the artificial stress is exactly off (no rounding-level
    /// tension), and σ = k_c/(3 α_φ) δ with cohesion.
    #[test]
    fn states_beyond_the_apex_return_exactly_to_it() {
        let cases: [Sym; 4] = [
            [1e-15, 1e-15, 1e-15, 0.0, 0.0, 0.0],
            [300.0, 120.0, 45.0, 0.0, 0.0, 0.0],
            [4.1e3, -2.3e2, 7.7e2, 1.3e2, -8.9e2, 3.3e1],
            // Nearly on the apex: the tension cut alone leaves I₁ = 0 up to rounding.
            [
                1.0 / 3.0,
                1.0 / 7.0,
                -(1.0 / 3.0 + 1.0 / 7.0) + 1e-16,
                0.1,
                0.2,
                0.3,
            ],
        ];
        for phi in [20.0, 30.0, 45.0] {
            let m0 = dp(0.0, phi);
            for s in &cases {
                let out = m0.return_map(s);
                assert_eq!(out, [0.0; 6], "c = 0, phi = {phi}: {s:?} -> {out:?}");
                let r = crate::sph::gray2001_artificial_stress::artificial_stress(&out, 1.0, 1.0);
                assert_eq!(r, [0.0; 6]);
            }
            let m1 = dp(500.0, phi);
            let apex = m1.k_c / (3.0 * m1.alpha_phi);
            let out = m1.return_map(&[5.0 * apex, 4.0 * apex, 3.0 * apex, 0.0, 0.0, 0.0]);
            assert_eq!(out, [apex, apex, apex, 0.0, 0.0, 0.0]);
            assert!((m1.yield_function(j2(&out).sqrt(), trace(&out))).abs() <= 1e-12 * apex);
        }
    }

    /// The bound is sharp: at φ = 45° a state on the cone under triaxial extension has a
    /// tensile principal stress (σ₁ = −p (1 − 2√3 α_φ) > 0).
    #[test]
    fn a_tensile_principal_stress_exists_on_the_cone_above_36_87_deg() {
        let m = dp(0.0, 45.0);
        let p = 1000.0;
        // s = k (2, −1, −1): √J₂ = √3 k on the cone = 3 α_φ p.
        let k = 3.0 * m.alpha_phi * p / 3f64.sqrt();
        let sigma: Sym = [-p + 2.0 * k, -p - k, -p - k, 0.0, 0.0, 0.0];
        assert!(m.yield_function(j2(&sigma).sqrt(), trace(&sigma)).abs() < 1e-9 * p);
        let expected = -p * (1.0 - 2.0 * 3f64.sqrt() * m.alpha_phi);
        assert!(expected > 0.0 && (sigma[0] - expected).abs() < 1e-9 * p);
        let back = m.return_map(&sigma);
        assert!(
            (0..6).all(|k| (back[k] - sigma[k]).abs() < 1e-9 * p),
            "{back:?}"
        );
        let r = crate::sph::gray2001_artificial_stress::artificial_stress(&back, 1.0, 1.0);
        assert!(r[0] < 0.0, "{r:?}");
    }
}
