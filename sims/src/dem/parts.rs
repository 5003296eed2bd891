//! The split of the grains into contiguous parts for the scattering force pass.
//!
//! Part q owns grains `bounds[q]..bounds[q + 1]` and the pairs (i, j) whose j it owns; it
//! adds each pair's force straight into its own grains' force and torque columns, so that
//! no thread writes another part's grains. The order of the additions onto a grain is the
//! same for any split (gravity, the pairs (i, g) by ascending i, its row (g, j) by
//! ascending j, walls), so the bits do not depend on the number of parts.

/// Part boundaries fall on multiples of this many grains: the f64 and [f64; 3] columns of
/// two parts then rarely share a 64-byte line.
pub const ALIGN: usize = 8;

/// Boundaries (`parts + 1` entries, from 0 to `weights.len()`, non-decreasing, inner ones
/// multiples of [`ALIGN`]) that cut the grains into `parts` contiguous ranges of about equal
/// total weight: each inner boundary is the first aligned index where the running weight
/// reaches its share. `parts` 0 is taken as 1.
pub fn balanced_bounds(n: usize, parts: usize, weight: impl Fn(usize) -> u64, out: &mut Vec<u32>) {
    let parts = parts.max(1);
    out.clear();
    out.push(0);
    let total: u64 = (0..n).map(&weight).sum();
    let mut acc = 0u64;
    let mut q = 1;
    for g in 0..n {
        // Cut before grain g (aligned) once the weight so far reaches part q's share.
        while q < parts && g % ALIGN == 0 && acc * parts as u64 >= total * q as u64 {
            out.push(g as u32);
            q += 1;
        }
        acc += weight(g);
    }
    while out.len() < parts + 1 {
        out.push(n as u32);
    }
}

/// A column that parallel parts write at disjoint index ranges (the parts' own grains or
/// pairs), without splitting it into slices first (which would allocate a list per step).
pub struct Disjoint<T> {
    ptr: *mut T,
    len: usize,
}

// SAFETY: access is only through `range`, whose callers take disjoint ranges.
unsafe impl<T: Send> Send for Disjoint<T> {}
unsafe impl<T: Send> Sync for Disjoint<T> {}

impl<T> Disjoint<T> {
    pub fn new(v: &mut [T]) -> Self {
        Self {
            ptr: v.as_mut_ptr(),
            len: v.len(),
        }
    }

    /// Elements `lo..hi`; empty when the column is absent (length 0, its effect off).
    ///
    /// # Safety
    /// No two live results may overlap, and the column must outlive them.
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn range(&self, lo: usize, hi: usize) -> &mut [T] {
        if self.len == 0 {
            return &mut [];
        }
        assert!(lo <= hi && hi <= self.len, "part range out of bounds");
        // SAFETY: in bounds (checked); disjointness is the caller's.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(lo), hi - lo) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_balance_the_weight_on_aligned_cuts() {
        let mut b = Vec::new();
        // 64 grains of weight 1: 2 parts cut at 32, 3 parts at the first multiples of 8
        // where 64/3 = 21.3 and 42.7 are reached: 24 and 48.
        balanced_bounds(64, 2, |_| 1, &mut b);
        assert_eq!(b, [0, 32, 64]);
        balanced_bounds(64, 3, |_| 1, &mut b);
        assert_eq!(b, [0, 24, 48, 64]);
        // All the weight in the first 8 grains: the first part takes them, the second is
        // cut right after.
        balanced_bounds(32, 2, |g| if g < 8 { 100 } else { 0 }, &mut b);
        assert_eq!(b, [0, 8, 32]);
        // More parts than aligned cuts (10 grains, 4 parts): the shares 2.5, 5 and 7.5
        // are all first reached at the cut 8, so two parts are empty.
        balanced_bounds(10, 4, |_| 1, &mut b);
        assert_eq!(b, [0, 8, 8, 8, 10]);
        // No grains.
        balanced_bounds(0, 1, |_| 1, &mut b);
        assert_eq!(b, [0, 0]);
        balanced_bounds(0, 3, |_| 1, &mut b);
        assert_eq!(b, [0, 0, 0, 0]);
    }
}
