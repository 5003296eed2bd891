//! How the parallel passes split their work. The two force passes run one work item per
//! part of the grains ([`super::parts`], one part per thread, cut at each pair-list
//! rebuild to balance pairs and grains); the stand-alone opening pass (first step, after a
//! change of the grains) runs a few items per thread, sized from the work.
//!
//! Every grain's sums are made in an order that does not depend on the split, and the only
//! cross-item reductions (a maximum, integer counts) are exact in any order, so the split
//! never changes the bits (tested: `sims/tests/dem_bench.rs`, the thread-count and
//! part-count tests).

/// Work items per thread: enough for stealing to balance, few enough that each still
/// outweighs its fork/join (about a microsecond). Measured on 2 threads (quick column and
/// bench column, interleaved, noisy shared machine): 8 a few per cent faster than 4.
pub const CHUNKS_PER_THREAD: usize = 8;
/// Smallest grain chunk (~4 µs of gather at ~30 ns per grain).
pub const GRAIN_FLOOR: usize = 128;
/// Grain chunks are whole multiples of 8: chunk boundaries of the f64 and [f64; 3] columns
/// then fall on 64-byte lines (for 64-byte aligned columns), so two threads rarely write
/// the same cache line.
const GRAIN_ALIGN: usize = 8;

/// Grains per work item of the opening pass (`grains`) and parts of the force passes
/// (`parts`; 0: one per thread).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Chunks {
    pub grains: usize,
    pub parts: usize,
}

impl Chunks {
    /// The split for `grains` grains on `threads` threads: one part per thread.
    pub fn for_work(grains: usize, threads: usize) -> Self {
        Self {
            grains: chunk_len(grains, threads, GRAIN_FLOOR, GRAIN_ALIGN),
            parts: threads.max(1),
        }
    }

    /// `len` grains per item of the opening pass, one part per thread (tests: any length
    /// gives the same bits).
    pub fn fixed(len: usize) -> Self {
        Self {
            grains: len.max(1),
            parts: 0,
        }
    }

    /// The same with `parts` parts in the force passes (0: one per thread).
    pub fn with_parts(self, parts: usize) -> Self {
        Self { parts, ..self }
    }
}

/// Items per work item for `n` items on `threads` threads: one item on one thread, else
/// about [`CHUNKS_PER_THREAD`] per thread, at least `floor`, rounded up to a multiple of
/// `align`; never 0 (`par_chunks` needs at least 1).
pub fn chunk_len(n: usize, threads: usize, floor: usize, align: usize) -> usize {
    if threads <= 1 {
        return n.max(1);
    }
    let len = n
        .div_ceil(threads * CHUNKS_PER_THREAD)
        .max(floor)
        .next_multiple_of(align.max(1));
    len.min(n).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_thread_takes_everything_in_one_chunk() {
        assert_eq!(chunk_len(5100, 1, GRAIN_FLOOR, 8), 5100);
        assert_eq!(chunk_len(0, 1, GRAIN_FLOOR, 8), 1);
        assert_eq!(
            Chunks::for_work(1624, 1),
            Chunks {
                grains: 1624,
                parts: 1
            }
        );
    }

    #[test]
    fn small_work_is_split_evenly_into_a_few_chunks_per_thread() {
        // The quick column's 1,624 grains on 2 threads, 16 chunks aimed at: 1624 / 16 =
        // 102, raised to the floor of 128 grains, 13 chunks; one part per thread.
        let c = Chunks::for_work(1624, 2);
        assert_eq!(
            c,
            Chunks {
                grains: 128,
                parts: 2
            }
        );
        assert_eq!(1624usize.div_ceil(c.grains), 13);
    }

    #[test]
    fn floors_alignment_and_tiny_work() {
        // 300 grains on 4 threads: 300 / 32 = 10, raised to the floor 128.
        assert_eq!(chunk_len(300, 4, GRAIN_FLOOR, 8), 128);
        // Fewer items than the floor: one chunk of all of them.
        assert_eq!(chunk_len(50, 2, GRAIN_FLOOR, 8), 50);
        assert_eq!(chunk_len(0, 2, GRAIN_FLOOR, 8), 1);
        // Large work (the bench column's grains): 10044 / 16 = 628, rounded up to 632.
        assert_eq!(chunk_len(10_044, 2, GRAIN_FLOOR, 8), 632);
        assert_eq!(
            Chunks::fixed(0),
            Chunks {
                grains: 1,
                parts: 0
            }
        );
        assert_eq!(
            Chunks::fixed(77).with_parts(3),
            Chunks {
                grains: 77,
                parts: 3
            }
        );
    }
}
