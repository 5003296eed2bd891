//! Symmetric 3×3 tensors stored as 6 components `[xx, yy, zz, xy, yz, zx]` (the frame order
//! of docs/run-directory.md), and the few operations the constitutive code needs.

/// A symmetric tensor `[xx, yy, zz, xy, yz, zx]`.
pub type Sym = [f64; 6];

/// Trace.
#[inline]
pub fn trace(a: &Sym) -> f64 {
    a[0] + a[1] + a[2]
}

/// Deviator a − (tr a / 3) I.
#[inline]
pub fn deviator(a: &Sym) -> Sym {
    let m = trace(a) / 3.0;
    [a[0] - m, a[1] - m, a[2] - m, a[3], a[4], a[5]]
}

/// Double contraction a : b (off-diagonals count twice).
#[inline]
pub fn ddot(a: &Sym, b: &Sym) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5])
}

/// J₂ = ½ s : s of the deviator s of `a`.
#[inline]
pub fn j2(a: &Sym) -> f64 {
    let s = deviator(a);
    0.5 * ddot(&s, &s)
}

/// Full 3×3 from symmetric storage.
#[inline]
pub fn to_mat(a: &Sym) -> [[f64; 3]; 3] {
    [[a[0], a[3], a[5]], [a[3], a[1], a[4]], [a[5], a[4], a[2]]]
}
