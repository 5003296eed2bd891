//! Straight lines through (x, y) points: ordinary least squares and the robust Huber line.
//!
//! The repose angle α_r of a deposit is the slope of such a line through its free surface
//! (paper §3.3). The run measures it (`talus-sims`, in metres) and the report fits it again
//! from the run's files (`talus-reports`, in units of r_i); both call [`huber_line`], so over
//! the same points they fit the same line, and neither crate needs the other.

/// Huber tuning constant, in multiples of the residuals' robust scale: 95 % efficiency for
/// Gaussian noise (Huber 1981).
pub const HUBER_K: f64 = 1.345;

/// σ̂ = this × MAD: 1/Φ⁻¹(3/4), the factor that makes the median absolute deviation a
/// consistent estimate of σ for Gaussian residuals (Huber 1981).
pub const MAD_TO_SIGMA: f64 = 1.4826;

/// The line y = intercept + slope·x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    pub intercept: f64,
    pub slope: f64,
}

impl Line {
    /// Vertical residual y − intercept − slope·x of `point` (x, y).
    #[inline]
    pub fn residual(&self, (x, y): (f64, f64)) -> f64 {
        y - self.intercept - self.slope * x
    }

    /// Root-mean-square vertical residual of `points` (not empty).
    pub fn rms_residual(&self, points: &[(f64, f64)]) -> f64 {
        let ss: f64 = points.iter().map(|&p| self.residual(p).powi(2)).sum();
        (ss / points.len() as f64).sqrt()
    }
}

/// A [`huber_line`] and the threshold δ it was fitted with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HuberLine {
    pub line: Line,
    /// δ = [`HUBER_K`]·[`MAD_TO_SIGMA`]·MAD of the ordinary least-squares residuals (in the
    /// units of y); 0 where at least half of those residuals vanish, and the line is then the
    /// ordinary one.
    pub delta: f64,
}

/// Huber's loss ρ_δ(e): e²/2 for |e| ≤ δ, δ(|e| − δ/2) beyond (Huber 1981); what
/// [`huber_line`] minimises.
pub fn huber_rho(e: f64, delta: f64) -> f64 {
    if e.abs() <= delta {
        0.5 * e * e
    } else {
        delta * (e.abs() - 0.5 * delta)
    }
}

/// Huber's weight ψ(e)/e = min(1, δ/|e|) of a residual e: 1 inside the threshold, falling as
/// 1/|e| beyond it (Huber 1981).
#[inline]
pub fn huber_weight(e: f64, delta: f64) -> f64 {
    (delta / e.abs()).min(1.0)
}

/// Median of `v` (copied and sorted; `v` must not be empty).
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let mid = s.len() / 2;
    if s.len() % 2 == 1 {
        s[mid]
    } else {
        0.5 * (s[mid - 1] + s[mid])
    }
}

/// Ordinary least squares y = c₀ + c₁ x over (x, y) pairs, centred on the means for
/// conditioning; slope 0 when every x is the same.
pub fn least_squares_line(points: &[(f64, f64)]) -> Line {
    let n = points.len() as f64;
    let x_mean = points.iter().map(|p| p.0).sum::<f64>() / n;
    let y_mean = points.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut sxx, mut sxy) = (0.0, 0.0);
    for &(x, y) in points {
        sxx += (x - x_mean) * (x - x_mean);
        sxy += (x - x_mean) * (y - y_mean);
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    Line {
        intercept: y_mean - slope * x_mean,
        slope,
    }
}

/// Robust line y = c₀ + c₁ x: the minimiser of Σ [`huber_rho`]_δ(y − c₀ − c₁ x),
/// δ = [`HUBER_K`]·[`MAD_TO_SIGMA`]·MAD of the ordinary least-squares residuals, by
/// iteratively reweighted least squares (weights [`huber_weight`]) from the ordinary line
/// (Huber 1981), until neither coefficient moves by more than 1e-14 relative (at most 200
/// rounds). A point far off the line (a surface bin missing its top particle) then pulls
/// the line little. `points` must not be empty.
pub fn huber_line(points: &[(f64, f64)]) -> HuberLine {
    let mut line = least_squares_line(points);
    let abs: Vec<f64> = points.iter().map(|&p| line.residual(p).abs()).collect();
    let delta = HUBER_K * MAD_TO_SIGMA * median(&abs);
    if delta <= 0.0 {
        return HuberLine { line, delta };
    }
    for _ in 0..200 {
        let w = |p: (f64, f64)| huber_weight(line.residual(p), delta);
        let (mut sw, mut sx, mut sy) = (0.0, 0.0, 0.0);
        for &p in points {
            let wi = w(p);
            sw += wi;
            sx += wi * p.0;
            sy += wi * p.1;
        }
        let (x_mean, y_mean) = (sx / sw, sy / sw);
        let (mut sxx, mut sxy) = (0.0, 0.0);
        for &p in points {
            let wi = w(p);
            sxx += wi * (p.0 - x_mean) * (p.0 - x_mean);
            sxy += wi * (p.0 - x_mean) * (p.1 - y_mean);
        }
        let slope = if sxx > 0.0 { sxy / sxx } else { line.slope };
        let next = Line {
            intercept: y_mean - slope * x_mean,
            slope,
        };
        let done = (next.slope - line.slope).abs() <= 1e-14 * (1.0 + line.slope.abs())
            && (next.intercept - line.intercept).abs() <= 1e-14 * (1.0 + line.intercept.abs());
        line = next;
        if done {
            break;
        }
    }
    HuberLine { line, delta }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angle_deg(line: Line) -> f64 {
        (-line.slope).atan().to_degrees()
    }

    #[test]
    fn both_fits_recover_an_exact_line() {
        let pts: Vec<(f64, f64)> = (0..5).map(|k| (k as f64, 2.0 - 0.5 * k as f64)).collect();
        for line in [least_squares_line(&pts), huber_line(&pts).line] {
            assert!(
                (line.intercept - 2.0).abs() < 1e-14 && (line.slope + 0.5).abs() < 1e-14,
                "{line:?}"
            );
            assert!(line.rms_residual(&pts) < 1e-14);
        }
    }

    /// One bin missing its top particle: the Huber line stays within 1° of the other nine
    /// bins' slope and tilts less than a third as much as ordinary least squares.
    #[test]
    fn a_one_particle_dip_barely_moves_the_robust_line() {
        let t = 25f64.to_radians().tan();
        let mut pts: Vec<(f64, f64)> = (0..10)
            .map(|k| {
                let r = 0.01 * k as f64;
                (r, 0.1 - t * r)
            })
            .collect();
        pts[1].1 -= 0.012;
        let ols = angle_deg(least_squares_line(&pts));
        let rob = angle_deg(huber_line(&pts).line);
        assert!((ols - 25.0).abs() > 2.0, "OLS {ols}");
        assert!((rob - 25.0).abs() < 1.0, "Huber {rob}");
        assert!(
            (rob - 25.0).abs() < (ols - 25.0).abs() / 3.0,
            "Huber {rob}, OLS {ols}"
        );
    }

    /// The reweighting converges to the minimum of the Huber objective it names: on a noisy
    /// line with outliers, moving either coefficient off the solution by 1e-4 of its size
    /// raises Σ ρ_δ.
    #[test]
    fn the_robust_line_minimises_the_huber_loss() {
        // A fixed pseudo-random scatter (an LCG) of ±0.02 about y = 1.2 − 0.47 x, and every
        // seventh point 0.3 high.
        let mut s = 12345u64;
        let pts: Vec<(f64, f64)> = (0..40)
            .map(|k| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let u = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                let x = 0.05 * k as f64;
                let out = if k % 7 == 3 { 0.3 } else { 0.0 };
                (x, 1.2 - 0.47 * x + 0.04 * u + out)
            })
            .collect();
        let fit = huber_line(&pts);
        assert!(fit.delta > 0.0);
        let loss = |l: Line| -> f64 {
            pts.iter()
                .map(|&p| huber_rho(l.residual(p), fit.delta))
                .sum()
        };
        let best = loss(fit.line);
        let Line { intercept, slope } = fit.line;
        for (dc, db) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
            let moved = Line {
                intercept: intercept + dc * 1e-4 * intercept.abs(),
                slope: slope + db * 1e-4 * slope.abs(),
            };
            assert!(loss(moved) > best, "{moved:?} vs {:?}", fit.line);
        }
        assert!((slope + 0.47).abs() < 0.02, "{slope}");
    }

    #[test]
    fn huber_loss_and_weight_on_hand_examples() {
        assert_eq!(huber_rho(0.5, 1.0), 0.125);
        assert_eq!(huber_rho(-3.0, 1.0), 2.5);
        assert_eq!(huber_weight(0.5, 1.0), 1.0);
        assert_eq!(huber_weight(-4.0, 1.0), 0.25);
    }

    #[test]
    fn median_and_least_squares_on_hand_examples() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        let l = least_squares_line(&[(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)]);
        assert!((l.intercept - 1.0).abs() < 1e-12 && (l.slope - 2.0).abs() < 1e-12);
        // Every x the same: no slope to fit, the mean height.
        let l = least_squares_line(&[(1.0, 1.0), (1.0, 3.0)]);
        assert_eq!((l.intercept, l.slope), (2.0, 0.0));
    }
}
