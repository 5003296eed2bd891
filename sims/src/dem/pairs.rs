//! Verlet pair list with a skin, plus the per-contact history: the tangential spring and,
//! with the rolling spring–dashpot, the rolling displacement.
//!
//! Pairs (i < j) within 2 R_max + skin are listed (half list from the shared
//! [`NeighbourList`]); the list is rebuilt when any grain moved more than skin/2 since the
//! last build, so no contact can be missed. Each pair slot carries its tangential spring;
//! on a rebuild the springs of surviving pairs are carried over by merging the two lists in
//! (i, j) order, new pairs start at zero.
//!
//! For the scattering force pass the grains are cut into contiguous parts
//! ([`super::parts`]) and the pairs are stored grouped by the part of j, in (i, j) order
//! within a group: a group starts with its "cross" pairs (i in a lower part), then its
//! internal ones. With one part the storage is the plain (i, j) order.

use super::parts::balanced_bounds;
use super::vec3::V3;
use crate::neighbours::{CellGrid, NeighbourList};

/// What the pair pass reads of the list (see the accessors of the same names).
#[derive(Clone, Copy)]
pub struct Layout<'a> {
    pub pair_i: &'a [u32],
    pub pair_j: &'a [u32],
    pub bounds: &'a [u32],
    pub groups: &'a [u32],
    pub cross_base: &'a [u32],
}

#[derive(Debug, Default)]
pub struct PairList {
    grid: CellGrid,
    list: NeighbourList,
    pub cutoff: f64,
    pub skin: f64,
    // Invariant after every `rebuild` for n grains (the force loops read unchecked on it):
    // `pair_i`, `pair_j` < n; `lex` a permutation of 0..len(); `bounds`, `groups`,
    // `cross_base`, `out_start` have parts + 1 non-decreasing entries, `bounds` from 0 to
    // n, `groups` from 0 to len(), `cross_base` and `out_start` from 0 to the cross-pair
    // count; every `out_buf` entry < that count and `out_i` entries in their part. Private,
    // so that only `rebuild` writes them.
    pair_i: Vec<u32>,
    pair_j: Vec<u32>,
    /// Grains the list was built for.
    n: usize,
    /// Parts the next rebuild cuts the grains into.
    parts_wanted: usize,
    /// `bounds[q]..bounds[q + 1]`: the grains of part q.
    bounds: Vec<u32>,
    /// `groups[q]..groups[q + 1]`: the pairs (i, j) with j in part q; the first
    /// `cross_base[q + 1] − cross_base[q]` of them have i in a lower part.
    groups: Vec<u32>,
    /// Offset of group q's cross pairs in the cross buffer.
    cross_base: Vec<u32>,
    /// `out_start[p]..out_start[p + 1]` indexes `out_buf` / `out_i`: the cross pairs whose
    /// i is in part p, in (i, j) order (their buffer slots and their i).
    out_start: Vec<u32>,
    out_buf: Vec<u32>,
    out_i: Vec<u32>,
    /// Storage index of each pair in (i, j) order.
    lex: Vec<u32>,
    /// Tangential spring force on i per pair; empty when friction is off.
    pub history: Vec<V3>,
    /// Rolling displacement ξ per pair; empty unless the rolling spring–dashpot is on.
    pub rolling: Vec<V3>,
    old_i: Vec<u32>,
    old_j: Vec<u32>,
    old_lex: Vec<u32>,
    old_history: Vec<V3>,
    old_rolling: Vec<V3>,
    /// Rebuild scratch: pairs per grain as j, then a cursor per group.
    scratch: Vec<u32>,
    /// Positions at the last build.
    x_ref: Vec<V3>,
    pub builds: u64,
    with_history: bool,
    with_rolling: bool,
}

impl PairList {
    pub fn new(r_max: f64, skin: f64, with_history: bool) -> Self {
        let cutoff = 2.0 * r_max + skin;
        Self {
            grid: CellGrid::new(cutoff),
            cutoff,
            skin,
            with_history,
            parts_wanted: 1,
            ..Default::default()
        }
    }

    pub fn len(&self) -> usize {
        self.pair_i.len()
    }

    /// Grains the list was last built for (0 before the first build).
    pub fn grains(&self) -> usize {
        self.n
    }

    /// First grain of each stored pair.
    pub fn pair_i(&self) -> &[u32] {
        &self.pair_i
    }

    /// Second grain of each stored pair (j > i).
    pub fn pair_j(&self) -> &[u32] {
        &self.pair_j
    }

    /// Storage index of each pair in (i, j) order (the identity with one part).
    pub fn lex(&self) -> &[u32] {
        &self.lex
    }

    /// The springs in (i, j) order (empty when friction is off): independent of the parts,
    /// for checkpoints.
    pub fn springs_in_order(&self) -> Vec<V3> {
        if self.history.is_empty() {
            return Vec::new();
        }
        self.lex.iter().map(|&k| self.history[k as usize]).collect()
    }

    /// Set the springs from [`Self::springs_in_order`]'s order; `false` (nothing changed)
    /// when `h` has another length than the springs.
    pub fn set_springs_in_order(&mut self, h: &[V3]) -> bool {
        if h.len() != self.history.len() {
            return false;
        }
        for (&k, &hk) in self.lex.iter().zip(h) {
            self.history[k as usize] = hk;
        }
        true
    }

    /// Cut the grains into `parts` parts at the next rebuild (never changes the bits).
    pub fn set_parts(&mut self, parts: usize) {
        self.parts_wanted = parts.max(1);
    }

    /// Lay the same pairs out again in `parts` parts now (springs kept; not counted as a
    /// build): the list is a function of the positions of the last build alone.
    #[cfg(any(test, feature = "test-support"))]
    pub fn relayout(&mut self, parts: usize) {
        if self.n == 0 || self.parts() == parts.max(1) {
            self.set_parts(parts);
            return;
        }
        self.set_parts(parts);
        let (builds, x_ref) = (self.builds, std::mem::take(&mut self.x_ref));
        self.rebuild(&x_ref);
        self.builds = builds;
    }

    /// Parts of the last build.
    #[cfg(any(test, feature = "test-support"))]
    pub fn parts(&self) -> usize {
        self.bounds.len().saturating_sub(1)
    }

    /// `bounds()[q]..bounds()[q + 1]`: the grains of part q.
    pub fn bounds(&self) -> &[u32] {
        &self.bounds
    }

    /// `cross_base()[q]..cross_base()[q + 1]`: the cross-buffer slots of group q's first
    /// pairs, those whose i is in a lower part.
    pub fn cross_base(&self) -> &[u32] {
        &self.cross_base
    }

    /// Cross pairs (in the cross buffer) whose i is in part p: `out_start()[p]..
    /// out_start()[p + 1]` indexes `out_buf()` (buffer slots) and `out_i()` (their i),
    /// in (i, j) order.
    pub fn out_start(&self) -> &[u32] {
        &self.out_start
    }

    pub fn out_buf(&self) -> &[u32] {
        &self.out_buf
    }

    pub fn out_i(&self) -> &[u32] {
        &self.out_i
    }

    /// The rolling displacements in (i, j) order (empty unless the rolling spring is on).
    pub fn rolling_in_order(&self) -> Vec<V3> {
        self.lex
            .iter()
            .filter_map(|&k| self.rolling.get(k as usize).copied())
            .collect()
    }

    /// Set the rolling displacements from [`Self::rolling_in_order`]'s order; `false`
    /// (nothing changed) when `x` has another length.
    pub fn set_rolling_in_order(&mut self, x: &[V3]) -> bool {
        if x.len() != self.rolling.len() {
            return false;
        }
        for (&k, &xk) in self.lex.iter().zip(x) {
            self.rolling[k as usize] = xk;
        }
        true
    }

    /// Keep a rolling displacement per pair from the next rebuild on.
    pub fn with_rolling_springs(mut self) -> Self {
        self.with_rolling = true;
        self
    }

    /// The layout and the springs, for the pair pass (springs mutable).
    pub fn layout_mut(&mut self) -> (Layout<'_>, &mut [V3], &mut [V3]) {
        (
            Layout {
                pair_i: &self.pair_i,
                pair_j: &self.pair_j,
                bounds: &self.bounds,
                groups: &self.groups,
                cross_base: &self.cross_base,
            },
            &mut self.history,
            &mut self.rolling,
        )
    }

    /// The positions of the last build (checkpoints rebuild the list from them).
    pub fn x_ref(&self) -> &[V3] {
        &self.x_ref
    }

    /// A rebuild is due when the grain count changed or a grain moved more than skin/2.
    pub fn needs_rebuild(&self, n: usize, max_d2: f64) -> bool {
        self.x_ref.len() != n || max_d2 > 0.25 * self.skin * self.skin
    }

    /// Rebuild for `pos`, carrying tangential springs of pairs present in both lists.
    pub fn rebuild(&mut self, pos: &[V3]) {
        std::mem::swap(&mut self.pair_i, &mut self.old_i);
        std::mem::swap(&mut self.pair_j, &mut self.old_j);
        std::mem::swap(&mut self.lex, &mut self.old_lex);
        std::mem::swap(&mut self.history, &mut self.old_history);
        std::mem::swap(&mut self.rolling, &mut self.old_rolling);
        self.grid.rebuild(pos);
        self.list.build(&self.grid, pos, self.cutoff, true);
        let n = pos.len();
        self.n = n;
        let np = self.list.offsets()[n] as usize;
        // Pairs per grain as j: a part's work is its pairs plus its grains (gravity,
        // walls, kicks, about as much as two pairs each).
        let per_j = &mut self.scratch;
        per_j.clear();
        per_j.resize(n, 0);
        for i in 0..n {
            for &j in self.list.of(i) {
                per_j[j as usize] += 1;
            }
        }
        balanced_bounds(
            n,
            self.parts_wanted,
            |g| per_j[g] as u64 + 2,
            &mut self.bounds,
        );
        let parts = self.bounds.len() - 1;
        let bounds = &self.bounds;
        let part = |g: u32| bounds.partition_point(|&b| b <= g) - 1;
        // Group sizes and cross counts.
        self.groups.clear();
        self.groups.resize(parts + 1, 0);
        self.cross_base.clear();
        self.cross_base.resize(parts + 1, 0);
        for i in 0..n {
            let pi = part(i as u32);
            for &j in self.list.of(i) {
                let q = part(j);
                self.groups[q + 1] += 1;
                self.cross_base[q + 1] += (pi != q) as u32;
            }
        }
        for q in 0..parts {
            self.groups[q + 1] += self.groups[q];
            self.cross_base[q + 1] += self.cross_base[q];
        }
        // Place the pairs in (i, j) order at their group's cursor: (i, j) order within
        // each group, cross pairs (smaller i) first.
        let cursor = &mut self.scratch;
        cursor.clear();
        cursor.extend_from_slice(&self.groups[..parts]);
        self.pair_i.clear();
        self.pair_i.resize(np, 0);
        self.pair_j.clear();
        self.pair_j.resize(np, 0);
        self.lex.clear();
        self.out_start.clear();
        self.out_start.resize(parts + 1, 0);
        self.out_buf.clear();
        self.out_i.clear();
        for i in 0..n {
            let pi = part(i as u32);
            for &j in self.list.of(i) {
                let q = part(j);
                let k = cursor[q] as usize;
                cursor[q] += 1;
                self.pair_i[k] = i as u32;
                self.pair_j[k] = j;
                self.lex.push(k as u32);
                if pi != q {
                    self.out_buf
                        .push(k as u32 - self.groups[q] + self.cross_base[q]);
                    self.out_i.push(i as u32);
                    self.out_start[pi + 1] += 1;
                }
            }
        }
        for p in 0..parts {
            self.out_start[p + 1] += self.out_start[p];
        }
        if self.with_history || self.with_rolling {
            let fresh = |on: bool, v: &mut Vec<V3>| {
                v.clear();
                v.resize(if on { np } else { 0 }, [0.0; 3]);
            };
            fresh(self.with_history, &mut self.history);
            fresh(self.with_rolling, &mut self.rolling);
            // Merge the two lists in (i, j) order.
            let key = |pi: &[u32], pj: &[u32], k: u32| (pi[k as usize], pj[k as usize]);
            let mut p = 0;
            for &q in &self.lex {
                let want = key(&self.pair_i, &self.pair_j, q);
                while p < self.old_lex.len()
                    && key(&self.old_i, &self.old_j, self.old_lex[p]) < want
                {
                    p += 1;
                }
                if p < self.old_lex.len() && key(&self.old_i, &self.old_j, self.old_lex[p]) == want
                {
                    let (q, o) = (q as usize, self.old_lex[p] as usize);
                    if self.with_history {
                        self.history[q] = self.old_history[o];
                    }
                    if self.with_rolling {
                        self.rolling[q] = self.old_rolling[o];
                    }
                }
            }
        }
        self.old_i.clear();
        self.old_j.clear();
        self.old_lex.clear();
        self.old_history.clear();
        self.old_rolling.clear();
        self.x_ref.clear();
        self.x_ref.extend_from_slice(pos);
        self.builds += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(n: usize, seed: u64, jitter: f64) -> Vec<V3> {
        let mut s = seed;
        let mut r = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|k| {
                let c = [(k % 7) as f64, ((k / 7) % 7) as f64, (k / 49) as f64];
                [
                    c[0] + jitter * r(),
                    c[1] + jitter * r(),
                    c[2] + jitter * r(),
                ]
            })
            .collect()
    }

    /// The pairs i < j within the cutoff, by brute force, in (i, j) order.
    fn brute(pos: &[V3], cutoff: f64) -> Vec<(u32, u32)> {
        let mut v = Vec::new();
        for i in 0..pos.len() {
            for j in i + 1..pos.len() {
                let d: f64 = (0..3).map(|c| (pos[j][c] - pos[i][c]).powi(2)).sum();
                if d < cutoff * cutoff {
                    v.push((i as u32, j as u32));
                }
            }
        }
        v
    }

    /// The grouped layout in 1, 3 and 4 parts lists the brute-force pairs; `lex` gives
    /// them in (i, j) order; group q holds the pairs whose j is in part q, in (i, j)
    /// order, its cross pairs (i in a lower part) first; the cross-out lists name every
    /// cross pair once, under the part of its i, in (i, j) order; and the springs of the
    /// pairs a rebuild in another number of parts keeps follow their (i, j).
    #[test]
    fn grouped_layout_and_springs_follow_the_pairs() {
        let (n, r_max, skin) = (245, 0.55, 0.3);
        let mut list = PairList::new(r_max, skin, true);
        let mut pos = points(n, 3, 0.3);
        list.rebuild(&pos);
        for parts in [3, 1, 4] {
            // Springs named by their pair, then a rebuild at moved positions.
            let (pi, pj) = (list.pair_i.clone(), list.pair_j.clone());
            for (k, h) in list.history.iter_mut().enumerate() {
                *h = [pi[k] as f64, pj[k] as f64, 1.0];
            }
            let old: Vec<(u32, u32)> = list
                .lex
                .iter()
                .map(|&k| (pi[k as usize], pj[k as usize]))
                .collect();
            pos = points(n, 7 + parts as u64, 0.3);
            list.set_parts(parts);
            list.rebuild(&pos);
            assert_eq!(list.parts(), parts);
            let want = brute(&pos, list.cutoff);
            let lex: Vec<(u32, u32)> = list
                .lex
                .iter()
                .map(|&k| (list.pair_i[k as usize], list.pair_j[k as usize]))
                .collect();
            assert_eq!(lex, want, "{parts} parts");
            let (b, g, cb) = (&list.bounds, &list.groups, &list.cross_base);
            assert!(b[0] == 0 && b[parts] as usize == n && g[parts] as usize == want.len());
            let part = |x: u32| (0..parts).find(|&q| b[q] <= x && x < b[q + 1]).unwrap();
            let mut outs = Vec::new();
            for q in 0..parts {
                let grp: Vec<(u32, u32)> = (g[q]..g[q + 1])
                    .map(|k| (list.pair_i[k as usize], list.pair_j[k as usize]))
                    .collect();
                assert!(grp.windows(2).all(|w| w[0] < w[1]));
                assert!(grp.iter().all(|&(_, j)| part(j) == q));
                let nc = (cb[q + 1] - cb[q]) as usize;
                assert!(grp[..nc].iter().all(|&(i, _)| part(i) < q));
                assert!(grp[nc..].iter().all(|&(i, _)| part(i) == q));
                for (m, &(i, j)) in grp[..nc].iter().enumerate() {
                    outs.push((i, j, cb[q] + m as u32));
                }
            }
            outs.sort();
            let listed: Vec<(u32, u32, u32)> = (0..list.out_buf.len())
                .map(|e| {
                    let s = list.out_buf[e];
                    let (i, j) = outs.iter().find(|o| o.2 == s).map(|o| (o.0, o.1)).unwrap();
                    assert_eq!(list.out_i[e], i);
                    (i, j, s)
                })
                .collect();
            assert_eq!(listed, outs, "cross-out lists in (i, j) order");
            for p in 0..parts {
                let (a, e) = (list.out_start[p] as usize, list.out_start[p + 1] as usize);
                assert!(list.out_i[a..e].iter().all(|&i| part(i) == p));
            }
            assert!(parts == 1 || !outs.is_empty());
            for (k, h) in list.history.iter().enumerate() {
                let key = (list.pair_i[k], list.pair_j[k]);
                let kept = old.binary_search(&key).is_ok();
                let expect = if kept {
                    [key.0 as f64, key.1 as f64, 1.0]
                } else {
                    [0.0; 3]
                };
                assert_eq!(*h, expect, "{key:?}");
            }
            assert!(list.history.iter().any(|h| h[2] == 1.0));
            assert!(list.history.iter().any(|h| h[2] == 0.0));
            // In (i, j) order, springs do not depend on the parts.
            let h = list.springs_in_order();
            assert!(list.set_springs_in_order(&h) && !list.set_springs_in_order(&h[1..]));
        }
    }
}
