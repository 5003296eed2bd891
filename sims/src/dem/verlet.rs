//! The opening half of a velocity-Verlet step for one chunk of grains, shared by the
//! solver's own pass and the gather that does it for the next step (fused, saving a pass).

use super::vec3::V3;

/// Opening half kick and drift of grains `0..x.len()` of a chunk, in place:
/// ω ← ω + ½dt T/I, v ← v + ½dt F/m, x ← x + dt v. `h` = ½dt. Returns the largest
/// |x − x0|² (displacement since the pair list was built), infinite if one is NaN; a
/// maximum is exact in any order, so chunks may be combined in any order.
///
/// `w`, `t`, `ii` are empty when rotation is off. Panics if the columns' lengths differ.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn kick_drift_chunk(
    (h, dt): (f64, f64),
    x: &mut [V3],
    v: &mut [V3],
    w: &mut [V3],
    f: &[V3],
    t: &[V3],
    im: &[f64],
    ii: &[f64],
    x0: &[V3],
) -> f64 {
    // Index loops over columns of equal length (checked once): the bounds checks drop out,
    // and zipped iterators cost more than the arithmetic.
    let (len, nw) = (x.len(), w.len());
    assert!(v.len() == len && f.len() == len && im.len() == len && x0.len() == len);
    // Empty unless rotation is on.
    assert!(t.len() == nw && ii.len() == nw);
    for k in 0..nw {
        for c in 0..3 {
            w[k][c] += h * t[k][c] * ii[k];
        }
    }
    let mut d2_max = 0.0f64;
    for k in 0..len {
        for c in 0..3 {
            v[k][c] += h * f[k][c] * im[k];
            x[k][c] += dt * v[k][c];
        }
        let (p, q) = (x[k], x0[k]);
        let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
        // NaN must not hide behind max(): report it as infinite.
        d2_max = d2_max.max(if d2.is_nan() { f64::INFINITY } else { d2 });
    }
    d2_max
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_kick_then_drift_by_hand() {
        // m = 2 kg (1/m = 0.5), F = (4, 0, −2) N, ½dt = 0.05 s, dt = 0.1 s:
        // v = (1, 0, 0) + 0.05·(2, 0, −1) = (1.1, 0, −0.05); x = (0, 0, 1) + 0.1 v.
        let (mut x, mut v) = (vec![[0.0, 0.0, 1.0]], vec![[1.0, 0.0, 0.0]]);
        // I⁻¹ = 10, T = (0, 0, 1): ω = (0, 0, 3) + 0.05·10·(0, 0, 1) = (0, 0, 3.5).
        let mut w = vec![[0.0, 0.0, 3.0]];
        let d2 = kick_drift_chunk(
            (0.05, 0.1),
            &mut x,
            &mut v,
            &mut w,
            &[[4.0, 0.0, -2.0]],
            &[[0.0, 0.0, 1.0]],
            &[0.5],
            &[10.0],
            &[[0.0, 0.0, 1.0]],
        );
        assert_eq!(v[0], [1.1, 0.0, -0.05]);
        assert_eq!(w[0], [0.0, 0.0, 3.5]);
        assert!((x[0][0] - 0.11).abs() < 1e-15 && (x[0][2] - 0.995).abs() < 1e-15);
        assert!((d2 - (0.11f64.powi(2) + 0.005f64.powi(2))).abs() < 1e-15);
        // A NaN position reports an infinite displacement.
        let mut x = vec![[f64::NAN, 0.0, 0.0]];
        let d2 = kick_drift_chunk(
            (0.05, 0.1),
            &mut x,
            &mut [[0.0; 3]],
            &mut [],
            &[[0.0; 3]],
            &[],
            &[1.0],
            &[],
            &[[0.0; 3]],
        );
        assert!(d2.is_infinite());
    }
}
