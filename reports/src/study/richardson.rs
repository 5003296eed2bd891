//! Richardson extrapolation from three runs, and the observed order of convergence
//! (Richardson 1911; Roache 1998, *Verification and Validation in Computational Science*,
//! §5.4: the "observed order" and the GCI method; Celik et al. 2008, J. Fluids Eng. 130,
//! 078001, Eqs. 3-4, for refinement ratios that differ).

use serde::Serialize;

/// The limit η → 0 of an observable f(η) ≈ f₀ + C ηᵖ, from f at η₁ < η₂ = r η₁ < η₃ = r' η₂
/// (`ratio` r and `coarse_ratio` r'; equal for a constant refinement ratio).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Extrapolation {
    /// Monotone convergence: f₀ and the observed order p.
    Converged {
        value: f64,
        order_p: f64,
        ratio: f64,
        coarse_ratio: f64,
    },
    /// The three values agree (to 1e-12 relative): no error to extrapolate.
    Exact {
        value: f64,
        ratio: f64,
        coarse_ratio: f64,
    },
    /// No monotone convergence; `why` says how (oscillating, or not decreasing).
    NotConverged {
        #[serde(skip)]
        why: &'static str,
        ratio: f64,
        coarse_ratio: f64,
    },
}

impl Extrapolation {
    /// The extrapolated value where there is one.
    pub fn value(&self) -> Option<f64> {
        match *self {
            Extrapolation::Converged { value, .. } | Extrapolation::Exact { value, .. } => {
                Some(value)
            }
            Extrapolation::NotConverged { .. } => None,
        }
    }
}

/// The limit from f = [f₁, f₂, f₃] at η₁ < η₂ < η₃ (finest first), with r = η₂/η₁ and
/// r' = η₃/η₂, ε₂₁ = f₂ − f₁, ε₃₂ = f₃ − f₂ and q = ε₃₂ / ε₂₁. q ≤ 0 is oscillatory
/// convergence.
/// - A constant ratio r' = r: Roache (1998) Eq. 5.4.1 with Richardson's f₀, q = rᵖ, so
///   p = ln q / ln r and f₀ = f₁ − ε₂₁ / (q − 1); 0 < q ≤ 1 is no convergence.
/// - Otherwise f = f₀ + C ηᵖ gives q = rᵖ (r'ᵖ − 1)/(rᵖ − 1), which grows with p from
///   ln r' / ln r at p → 0 (Celik et al. 2008, Eq. 3, solved here by bisection instead of
///   their fixed point), and f₀ = f₁ − ε₂₁ / (rᵖ − 1) (their Eq. 4).
pub fn richardson(f: [f64; 3], eta: [f64; 3]) -> Extrapolation {
    let (ratio, coarse_ratio) = (eta[1] / eta[0], eta[2] / eta[1]);
    let (e21, e32) = (f[1] - f[0], f[2] - f[1]);
    let scale = f
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    if e21.abs() <= 1e-12 * scale && e32.abs() <= 1e-12 * scale {
        return Extrapolation::Exact {
            value: f[0],
            ratio,
            coarse_ratio,
        };
    }
    let not_converged = |why| Extrapolation::NotConverged {
        why,
        ratio,
        coarse_ratio,
    };
    let q = e32 / e21;
    if !q.is_finite() || q <= 0.0 {
        return not_converged("the differences change sign (oscillation) or the finest pair agrees while the coarse pair does not");
    }
    // (p, rᵖ): at a constant ratio rᵖ is q itself.
    let order = if is_constant_ratio(eta) {
        (q > 1.0).then(|| (q.ln() / ratio.ln(), q))
    } else {
        observed_order(q, ratio, coarse_ratio).map(|p| (p, ratio.powf(p)))
    };
    match order {
        Some((order_p, r_p)) => Extrapolation::Converged {
            value: f[0] - e21 / (r_p - 1.0),
            order_p,
            ratio,
            coarse_ratio,
        },
        None => not_converged("the differences do not shrink with refinement (observed order ≤ 0)"),
    }
}

/// Whether η₁ < η₂ < η₃ refine by one ratio (to 1e-6), the case of Roache's closed form.
pub fn is_constant_ratio(eta: [f64; 3]) -> bool {
    (eta[1] * eta[1] / (eta[0] * eta[2]) - 1.0).abs() < 1e-6
}

/// The p > 0 with rᵖ (r'ᵖ − 1)/(rᵖ − 1) = q, or `None` when q is at or below the p → 0
/// limit ln r' / ln r (no convergence). Orders above 64 are taken as 64.
fn observed_order(q: f64, r: f64, r_coarse: f64) -> Option<f64> {
    let q_of = |p: f64| r.powf(p) * (r_coarse.powf(p) - 1.0) / (r.powf(p) - 1.0);
    if q <= r_coarse.ln() / r.ln() {
        return None;
    }
    let (mut lo, mut hi) = (0.0f64, 64.0f64);
    if q >= q_of(hi) {
        return Some(hi);
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if q_of(mid) < q {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The first (finest) three consecutive entries of `eta` (ascending) that refine strictly.
pub fn finest_triple(eta: &[f64]) -> Option<[usize; 3]> {
    (0..eta.len().saturating_sub(2))
        .find(|&i| eta[i] > 0.0 && eta[i] < eta[i + 1] && eta[i + 1] < eta[i + 2])
        .map(|i| [i, i + 1, i + 2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_the_exact_limit_and_order_of_a_power_law() {
        // f = 0.7 + 3 η² at η = 0.01, 0.0125, 0.015625: f₀ = 0.7 exactly and p = 2.
        for (p, c) in [(2.0, 3.0), (1.0, -0.4), (0.5, 0.02)] {
            let f = [0.01, 0.0125, 0.015625].map(|e: f64| 0.7 + c * e.powf(p));
            match richardson(f, [0.01, 0.0125, 0.015625]) {
                Extrapolation::Converged { value, order_p, .. } => {
                    assert!((value - 0.7).abs() < 1e-12, "{value}");
                    assert!((order_p - p).abs() < 1e-9, "{order_p}");
                }
                other => panic!("{other:?}"),
            }
        }
    }

    #[test]
    fn recovers_the_limit_and_order_at_unequal_ratios() {
        // Δx = 2.5, 3.33, 5 mm: r = 4/3, r' = 3/2.
        let eta = [2.5e-3, 2.5e-3 * 4.0 / 3.0, 5e-3];
        for (p, c) in [(2.0, 3e3), (1.0, -40.0), (0.5, 0.2), (3.0, 1e6)] {
            let f = eta.map(|e: f64| 0.7 + c * e.powf(p));
            match richardson(f, eta) {
                Extrapolation::Converged {
                    value,
                    order_p,
                    ratio,
                    coarse_ratio,
                } => {
                    assert!((value - 0.7).abs() < 1e-10, "{value}");
                    assert!((order_p - p).abs() < 1e-9, "{order_p}");
                    assert!((ratio - 4.0 / 3.0).abs() < 1e-12);
                    assert!((coarse_ratio - 1.5).abs() < 1e-12);
                }
                other => panic!("{other:?}"),
            }
        }
        // Differences shrinking more slowly than any p > 0 allows: ε₃₂/ε₂₁ ≤ ln r' / ln r.
        assert!(matches!(
            richardson([1.0, 1.1, 1.24], eta),
            Extrapolation::NotConverged { .. }
        ));
    }

    #[test]
    fn oscillation_divergence_and_agreement_are_told_apart() {
        assert!(matches!(
            richardson([1.0, 1.1, 1.05], [1.0, 2.0, 4.0]),
            Extrapolation::NotConverged { .. }
        ));
        assert!(matches!(
            richardson([1.0, 1.1, 1.15], [1.0, 2.0, 4.0]),
            Extrapolation::NotConverged { .. }
        ));
        assert!(matches!(
            richardson([1.0, 1.0, 1.2], [1.0, 2.0, 4.0]),
            Extrapolation::NotConverged { .. }
        ));
        assert_eq!(
            richardson([2.0, 2.0, 2.0], [1.0, 2.0, 4.0]).value(),
            Some(2.0)
        );
    }

    #[test]
    fn finds_the_finest_refining_triple() {
        assert_eq!(finest_triple(&[1.0, 2.0, 4.0, 8.0]), Some([0, 1, 2]));
        assert_eq!(finest_triple(&[1.0, 1.0, 4.0, 16.0 / 3.0]), Some([1, 2, 3]));
        assert_eq!(finest_triple(&[1.0, 2.0, 5.0]), Some([0, 1, 2]));
        assert_eq!(finest_triple(&[1.0, 2.0]), None);
    }
}
