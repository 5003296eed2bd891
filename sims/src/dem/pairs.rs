//! Verlet pair list with a skin, plus the per-contact tangential history.
//!
//! Pairs (i < j) within 2 R_max + skin are listed (half list from the shared
//! [`NeighbourList`]); the list is rebuilt when any grain moved more than skin/2 since the
//! last build, so no contact can be missed. Each pair slot carries its tangential spring;
//! on a rebuild the springs of surviving pairs are carried over by merging the two sorted
//! lists, new pairs start at zero. A transposed index (the pairs where a grain is j) lets
//! the force gather run per grain in a fixed order: deterministic for any thread count.

use super::vec3::V3;
use crate::neighbours::{CellGrid, NeighbourList};

#[derive(Debug, Default)]
pub struct PairList {
    grid: CellGrid,
    list: NeighbourList,
    pub cutoff: f64,
    pub skin: f64,
    // Invariant after every `rebuild` for n grains (the force loops read unchecked on it):
    // `pair_i`, `pair_j` < n; `row_start`, `t_off` have n + 1 entries ending at `len()`;
    // `t_pairs` entries < `len()`. Private, so that only `rebuild` writes them.
    pair_i: Vec<u32>,
    pair_j: Vec<u32>,
    /// `row_start[i]..row_start[i + 1]` indexes the pairs (i, j > i).
    row_start: Vec<u32>,
    /// `t_off[j]..t_off[j + 1]` indexes `t_pairs`: the pairs in which grain j is the j.
    t_off: Vec<u32>,
    t_pairs: Vec<u32>,
    /// Tangential spring force on i per pair; empty when friction is off.
    pub history: Vec<V3>,
    old_i: Vec<u32>,
    old_j: Vec<u32>,
    old_history: Vec<V3>,
    /// Positions at the last build.
    x_ref: Vec<V3>,
    pub builds: u64,
    with_history: bool,
}

impl PairList {
    pub fn new(r_max: f64, skin: f64, with_history: bool) -> Self {
        let cutoff = 2.0 * r_max + skin;
        Self {
            grid: CellGrid::new(cutoff),
            cutoff,
            skin,
            with_history,
            ..Default::default()
        }
    }

    pub fn len(&self) -> usize {
        self.pair_i.len()
    }

    /// Grains the list was last built for (0 before the first build).
    pub fn grains(&self) -> usize {
        self.row_start.len().saturating_sub(1)
    }

    /// First grain of each pair (ascending).
    pub fn pair_i(&self) -> &[u32] {
        &self.pair_i
    }

    /// Second grain of each pair (j > i; ascending within a row).
    pub fn pair_j(&self) -> &[u32] {
        &self.pair_j
    }

    /// `row_start()[i]..row_start()[i + 1]`: the pairs (i, j).
    pub fn row_start(&self) -> &[u32] {
        &self.row_start
    }

    /// `t_off()[j]..t_off()[j + 1]` indexes [`Self::t_pairs`]: the pairs (i, j) of grain j.
    pub fn t_off(&self) -> &[u32] {
        &self.t_off
    }

    /// Pair indices grouped by their second grain, ascending within each group.
    pub fn t_pairs(&self) -> &[u32] {
        &self.t_pairs
    }

    /// The pair columns and the springs, for the pair pass (springs mutable).
    pub fn columns_mut(&mut self) -> (&[u32], &[u32], &mut [V3]) {
        (&self.pair_i, &self.pair_j, &mut self.history)
    }

    /// The positions of the last build (checkpoints rebuild the list from them).
    pub fn x_ref(&self) -> &[V3] {
        &self.x_ref
    }

    pub fn is_empty(&self) -> bool {
        self.pair_i.is_empty()
    }

    /// Largest squared displacement since the last build (infinite if a position is NaN).
    pub fn max_displacement2(&self, pos: &[V3]) -> f64 {
        use rayon::prelude::*;
        if pos.len() != self.x_ref.len() {
            return f64::INFINITY;
        }
        pos.par_iter()
            .zip(&self.x_ref)
            .map(|(p, q)| {
                let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
                // NaN must not hide behind max(): report it as infinite.
                if d2.is_nan() {
                    f64::INFINITY
                } else {
                    d2
                }
            })
            .reduce(|| 0.0, f64::max)
    }

    /// A rebuild is due when the grain count changed or a grain moved more than skin/2.
    pub fn needs_rebuild(&self, n: usize, max_d2: f64) -> bool {
        self.x_ref.len() != n || max_d2 > 0.25 * self.skin * self.skin
    }

    /// Rebuild for `pos`, carrying tangential springs of pairs present in both lists.
    pub fn rebuild(&mut self, pos: &[V3]) {
        let with_history = self.with_history;
        std::mem::swap(&mut self.pair_i, &mut self.old_i);
        std::mem::swap(&mut self.pair_j, &mut self.old_j);
        std::mem::swap(&mut self.history, &mut self.old_history);
        self.grid.rebuild(pos);
        self.list.build(&self.grid, pos, self.cutoff, true);
        let n = pos.len();
        self.row_start.clear();
        self.row_start.extend_from_slice(self.list.offsets());
        self.pair_i.clear();
        self.pair_j.clear();
        for i in 0..n {
            for &j in self.list.of(i) {
                self.pair_i.push(i as u32);
                self.pair_j.push(j);
            }
        }
        if with_history {
            self.history.clear();
            self.history.resize(self.pair_i.len(), [0.0; 3]);
            // Merge: both lists are sorted by (i, j).
            let mut p = 0;
            for q in 0..self.pair_i.len() {
                let key = (self.pair_i[q], self.pair_j[q]);
                while p < self.old_i.len() && (self.old_i[p], self.old_j[p]) < key {
                    p += 1;
                }
                if p < self.old_i.len() && (self.old_i[p], self.old_j[p]) == key {
                    self.history[q] = self.old_history[p];
                }
            }
        }
        // Transposed index, pairs in ascending order for each j.
        self.t_off.clear();
        self.t_off.resize(n + 1, 0);
        for &j in &self.pair_j {
            self.t_off[j as usize + 1] += 1;
        }
        for k in 0..n {
            self.t_off[k + 1] += self.t_off[k];
        }
        self.t_pairs.clear();
        self.t_pairs.resize(self.pair_j.len(), 0);
        // Cursor per j: reuse old_j's storage as scratch.
        self.old_j.clear();
        self.old_j.extend_from_slice(&self.t_off[..n]);
        for (k, &j) in self.pair_j.iter().enumerate() {
            let c = &mut self.old_j[j as usize];
            self.t_pairs[*c as usize] = k as u32;
            *c += 1;
        }
        self.old_j.clear();
        self.old_i.clear();
        self.old_history.clear();
        self.x_ref.clear();
        self.x_ref.extend_from_slice(pos);
        self.builds += 1;
    }
}
