//! Student's t quantile for confidence intervals.

/// Two-sided 95 % quantile t_{0.975, ν} of Student's t distribution with ν degrees of freedom.
///
/// ν ≤ 30 from the standard table (e.g. Abramowitz & Stegun Table 26.10); above that the
/// Cornish–Fisher expansion about z = 1.959964 (A&S 26.7.5), good to 1e-4 for ν > 30.
pub fn t975(dof: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match dof {
        0 => f64::INFINITY,
        1..=30 => TABLE[dof - 1],
        _ => {
            let z: f64 = 1.959_963_985;
            let v = dof as f64;
            let g1 = (z.powi(3) + z) / 4.0;
            let g2 = (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / 96.0;
            let g3 = (3.0 * z.powi(7) + 19.0 * z.powi(5) + 17.0 * z.powi(3) - 15.0 * z) / 384.0;
            z + g1 / v + g2 / (v * v) + g3 / (v * v * v)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_the_table_and_the_normal_limit() {
        assert_eq!(t975(1), 12.706);
        assert_eq!(t975(10), 2.228);
        // Table values for 40, 60, 120 degrees of freedom (A&S 26.10): 2.021, 2.000, 1.980.
        assert!((t975(40) - 2.021).abs() < 1e-3);
        assert!((t975(60) - 2.000).abs() < 1e-3);
        assert!((t975(120) - 1.980).abs() < 1e-3);
        assert!((t975(1_000_000) - 1.95996).abs() < 1e-4);
    }
}
