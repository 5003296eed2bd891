//! Cubic spline kernel of Monaghan & Lattanzio (1985), 3-D, support 2h (DualSPHysics wiki §3.1).

use std::f64::consts::PI;

/// The cubic spline W(r, h) with its 3-D normalisation α_D = 1/(π h³).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicSpline {
    /// Smoothing length h [m].
    pub h: f64,
    inv_h: f64,
    alpha_d: f64,
}

impl CubicSpline {
    pub fn new(h: f64) -> Self {
        Self {
            h,
            inv_h: 1.0 / h,
            alpha_d: 1.0 / (PI * h * h * h),
        }
    }

    /// Support radius 2h [m].
    #[inline]
    pub fn support(&self) -> f64 {
        2.0 * self.h
    }

    /// W(r, h) = α_D {1 − 1.5 q² + 0.75 q³ (q < 1); 0.25 (2 − q)³ (1 ≤ q < 2); 0}, q = r/h [1/m³].
    #[inline]
    pub fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q < 1.0 {
            self.alpha_d * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        } else if q < 2.0 {
            let t = 2.0 - q;
            self.alpha_d * 0.25 * t * t * t
        } else {
            0.0
        }
    }

    /// (dW/dr) / r, so that ∇_i W_ij = x_ij · `grad_over_r(r_ij)` [1/m⁵].
    /// dW/dr = α_D/h {−3q + 2.25 q² (q < 1); −0.75 (2 − q)² (1 ≤ q < 2)}.
    #[inline]
    pub fn grad_over_r(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        let c = self.alpha_d * self.inv_h * self.inv_h;
        if q < 1.0 {
            // (−3q + 2.25 q²)/(q h) = (−3 + 2.25 q)/h: finite at r = 0.
            c * (-3.0 + 2.25 * q)
        } else if q < 2.0 {
            let t = 2.0 - q;
            -c * 0.75 * t * t / q
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ W dV = 1 by radial quadrature (independent of any lattice).
    #[test]
    fn integrates_to_one() {
        let k = CubicSpline::new(0.006);
        let n = 20_000;
        let dr = k.support() / n as f64;
        let s: f64 = (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                4.0 * PI * r * r * k.w(r) * dr
            })
            .sum();
        assert!((s - 1.0).abs() < 1e-6, "{s}");
    }

    /// The gradient is the derivative of W (central differences).
    #[test]
    fn gradient_is_derivative() {
        let k = CubicSpline::new(0.01);
        for &r in &[0.001, 0.005, 0.0099, 0.0101, 0.015, 0.0199] {
            let e = 1e-8;
            let d = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
            assert!(
                (d - k.grad_over_r(r) * r).abs() < 1e-6 * d.abs().max(1.0),
                "{r}"
            );
        }
        assert_eq!(k.w(0.02), 0.0);
        assert_eq!(k.grad_over_r(0.02), 0.0);
    }

    /// W(0)/W(Δx) = 2.549 at h = 1.2 Δx (the artificial-stress exponent 2.55:
    /// Monaghan 2000 ties n to W(0)/W(Δx)).
    #[test]
    fn ratio_at_one_spacing() {
        let k = CubicSpline::new(1.2);
        assert!((k.w(0.0) / k.w(1.0) - 2.549).abs() < 1e-3);
    }
}
