//! How the parallel passes split their work: a few work items per thread, sized from the
//! work itself, so that two threads share a small column (1,600 grains, 5,000 pairs)
//! evenly instead of 2:1, and work stealing can even out a thread that was descheduled.
//!
//! Every per-pair and per-grain result is computed from that item's inputs alone, and the
//! only cross-item reductions (a maximum, integer counts) are exact in any order, so the
//! split never changes the bits (tested: `sims/tests/dem_bench.rs`, the chunk-size test).

/// Work items per thread: enough for stealing to balance, few enough that each still
/// outweighs its fork/join (about a microsecond). Measured on 2 threads (quick column and
/// bench column, interleaved, noisy shared machine): 8 a few per cent faster than 4.
pub const CHUNKS_PER_THREAD: usize = 8;
/// Smallest pair chunk (~5 µs of work at ~20 ns per pair).
pub const PAIR_FLOOR: usize = 256;
/// Smallest grain chunk (~4 µs of gather at ~30 ns per grain).
pub const GRAIN_FLOOR: usize = 128;
/// Pair chunks are whole screening blocks of the batched pair pass.
const PAIR_ALIGN: usize = super::pair_batch::BATCH;
/// Grain chunks are whole multiples of 8: chunk boundaries of the f64 and [f64; 3] columns
/// then fall on 64-byte lines (for 64-byte aligned columns), so two threads rarely write
/// the same cache line.
const GRAIN_ALIGN: usize = 8;

/// Items per work item of the pair pass (`pairs`) and of the per-grain passes (`grains`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Chunks {
    pub pairs: usize,
    pub grains: usize,
}

impl Chunks {
    /// The split for `pairs` pairs and `grains` grains on `threads` threads.
    pub fn for_work(pairs: usize, grains: usize, threads: usize) -> Self {
        Self {
            pairs: chunk_len(pairs, threads, PAIR_FLOOR, PAIR_ALIGN),
            grains: chunk_len(grains, threads, GRAIN_FLOOR, GRAIN_ALIGN),
        }
    }

    /// The same chunk length for both passes (tests: any length gives the same bits).
    pub fn fixed(len: usize) -> Self {
        Self {
            pairs: len.max(1),
            grains: len.max(1),
        }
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
        assert_eq!(chunk_len(5100, 1, PAIR_FLOOR, 128), 5100);
        assert_eq!(chunk_len(0, 1, PAIR_FLOOR, 128), 1);
    }

    #[test]
    fn small_work_is_split_evenly_into_a_few_chunks_per_thread() {
        // The quick column: 5,100 pairs, 1,624 grains on 2 threads, 16 chunks aimed at:
        // 5100 / 16 = 319 → 384 pairs (whole blocks), 14 chunks; 1624 / 16 = 102, raised
        // to the floor of 128 grains, 13 chunks.
        let c = Chunks::for_work(5100, 1624, 2);
        assert_eq!(
            c,
            Chunks {
                pairs: 384,
                grains: 128
            }
        );
        assert_eq!(5100usize.div_ceil(c.pairs), 14);
        assert_eq!(1624usize.div_ceil(c.grains), 13);
    }

    #[test]
    fn floors_alignment_and_tiny_work() {
        // 300 grains on 4 threads: 300 / 32 = 10, raised to the floor 128.
        assert_eq!(chunk_len(300, 4, GRAIN_FLOOR, 8), 128);
        // Fewer items than the floor: one chunk of all of them.
        assert_eq!(chunk_len(50, 2, GRAIN_FLOOR, 8), 50);
        assert_eq!(chunk_len(0, 2, GRAIN_FLOOR, 8), 1);
        // Large work (the bench column's pairs): 31600 / 16 = 1975, rounded up to 2048.
        assert_eq!(chunk_len(31_600, 2, PAIR_FLOOR, 128), 2048);
        assert_eq!(
            Chunks::fixed(0),
            Chunks {
                pairs: 1,
                grains: 1
            }
        );
    }
}
