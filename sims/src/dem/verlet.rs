//! The opening half of a velocity-Verlet step for one chunk of grains, shared by the
//! solver's own pass and the gather that makes it for the next step (fused, saving a pass).

use super::vec3::V3;

/// What the opening half step of a chunk of grains reads: the state at the end of the
/// last step. `w`, `t`, `ii` are empty when rotation is off.
#[derive(Clone, Copy)]
pub struct Ended<'a> {
    /// Positions x, velocities v, angular velocities ω.
    pub x: &'a [V3],
    pub v: &'a [V3],
    pub w: &'a [V3],
    /// Forces F and torques T of the last step.
    pub f: &'a [V3],
    pub t: &'a [V3],
    /// 1/m and 1/I.
    pub im: &'a [f64],
    pub ii: &'a [f64],
    /// Positions at the last pair-list build.
    pub x0: &'a [V3],
}

/// Opening half kick and drift of a chunk of grains, from `e` into `xn`, `vn`, `wn`
/// (`h` = ½dt): ω' = ω + ½dt T/I, v' = v + ½dt F/m, x' = x + dt v'. Returns the largest
/// |x' − x0|² (displacement since the pair list was built), infinite if one is NaN; a
/// maximum is exact in any order, so chunks may be combined in any order.
///
/// Panics if the columns' lengths differ.
#[inline]
#[allow(clippy::needless_range_loop)] // one index into eight columns (see below)
pub fn open_chunk(
    (h, dt): (f64, f64),
    e: Ended<'_>,
    xn: &mut [V3],
    vn: &mut [V3],
    wn: &mut [V3],
) -> f64 {
    // Index loops over columns of equal length (checked once): the bounds checks drop out,
    // and zipped iterators cost more than the arithmetic.
    let (len, nw) = (e.x.len(), e.w.len());
    assert!(e.v.len() == len && e.f.len() == len && e.im.len() == len && e.x0.len() == len);
    assert!(xn.len() == len && vn.len() == len);
    // Empty unless rotation is on.
    assert!(e.t.len() == nw && e.ii.len() == nw && wn.len() == nw);
    for k in 0..nw {
        for c in 0..3 {
            wn[k][c] = e.w[k][c] + h * e.t[k][c] * e.ii[k];
        }
    }
    let mut d2_max = 0.0f64;
    for k in 0..len {
        for c in 0..3 {
            let v = e.v[k][c] + h * e.f[k][c] * e.im[k];
            vn[k][c] = v;
            xn[k][c] = e.x[k][c] + dt * v;
        }
        let (p, q) = (xn[k], e.x0[k]);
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
        // v' = (1, 0, 0) + 0.05·0.5·(4, 0, −2) = (1.1, 0, −0.05); x' = (0, 0, 1) + 0.1 v'.
        // 1/I = 10, T = (0, 0, 1): ω' = (0, 0, 3) + 0.05·10·(0, 0, 1) = (0, 0, 3.5).
        let (mut xn, mut vn, mut wn) = ([[0.0; 3]], [[0.0; 3]], [[0.0; 3]]);
        let e = Ended {
            x: &[[0.0, 0.0, 1.0]],
            v: &[[1.0, 0.0, 0.0]],
            w: &[[0.0, 0.0, 3.0]],
            f: &[[4.0, 0.0, -2.0]],
            t: &[[0.0, 0.0, 1.0]],
            im: &[0.5],
            ii: &[10.0],
            x0: &[[0.0, 0.0, 1.0]],
        };
        let d2 = open_chunk((0.05, 0.1), e, &mut xn, &mut vn, &mut wn);
        assert_eq!(vn[0], [1.1, 0.0, -0.05]);
        assert_eq!(wn[0], [0.0, 0.0, 3.5]);
        assert!((xn[0][0] - 0.11).abs() < 1e-15 && (xn[0][2] - 0.995).abs() < 1e-15);
        assert!((d2 - (0.11f64.powi(2) + 0.005f64.powi(2))).abs() < 1e-15);
        // A NaN position reports an infinite displacement; no rotation columns.
        let e = Ended {
            x: &[[f64::NAN, 0.0, 0.0]],
            w: &[],
            t: &[],
            ii: &[],
            ..e
        };
        let d2 = open_chunk((0.05, 0.1), e, &mut xn, &mut vn, &mut []);
        assert!(d2.is_infinite());
    }
}
