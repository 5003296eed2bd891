//! Initial particle layouts: the ring lattice of the column and the wall rings.
//!
//! Column (reproduces the paper's counts, 1884 particles at a = 0.55, 17 270 at 5.5): rings at r = (k − ½) Δx, k = 1..N_r with
//! N_r = round(r_i/Δx), ring k holding round(2π (k − ½)) particles (arc spacing ≈ Δx), stacked
//! in N_z = ceil(h_i/Δx) layers at z = (l + ½) Δx. At r_i = 4.98 cm, Δx = 5 mm: 314 particles
//! per layer, 314 × 6 = 1884 at a = 0.55 and 314 × 55 = 17 270 at a = 5.5 (§2.1.2).
//! Each particle stands for a volume ≈ Δx³ and has mass m = ρ₀ Δx³.

use std::f64::consts::PI;

/// Rings N_r = round(r_i / Δx) (at least 1).
pub fn ring_count(r_i: f64, dx: f64) -> usize {
    ((r_i / dx).round() as usize).max(1)
}

/// Layers N_z = ceil(h_i / Δx) (a relative tolerance keeps exact multiples exact).
pub fn layer_count(h_i: f64, dx: f64) -> usize {
    ((h_i / dx - 1e-9).ceil() as usize).max(1)
}

/// Particles on ring k (1-based): round(2π (k − ½)).
pub fn ring_size(k: usize) -> usize {
    ((2.0 * PI * (k as f64 - 0.5)).round() as usize).max(1)
}

/// Most rings [`column_count`] sums one by one (a few ms); a column of more (at least
/// 3 × 10¹² particles a layer) is reported as `usize::MAX`.
const MAX_RINGS: usize = 1_000_000;

/// Soil particle count of the column generator; `usize::MAX` when it does not fit (a
/// spacing far too fine for the column, which the scene's validation then refuses).
pub fn column_count(r_i: f64, h_i: f64, dx: f64) -> usize {
    let rings = ring_count(r_i, dx);
    if rings > MAX_RINGS {
        return usize::MAX;
    }
    let per_layer: usize = (1..=rings).map(ring_size).sum();
    per_layer.saturating_mul(layer_count(h_i, dx))
}

/// One generated soil particle: position, and its (layer, ring) indices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticePoint {
    pub x: [f64; 3],
    pub layer: usize,
    pub ring: usize,
}

/// The column's particles, layer by layer, ring by ring, in angle order.
pub fn column(r_i: f64, h_i: f64, dx: f64) -> Vec<LatticePoint> {
    let mut out = Vec::with_capacity(column_count(r_i, h_i, dx));
    for l in 0..layer_count(h_i, dx) {
        let z = (l as f64 + 0.5) * dx;
        for k in 1..=ring_count(r_i, dx) {
            let r = (k as f64 - 0.5) * dx;
            let n = ring_size(k);
            // Odd rings are offset by half a step so neighbouring rings do not line up radially.
            let off = if k % 2 == 0 { 0.0 } else { 0.5 };
            for j in 0..n {
                let th = 2.0 * PI * (j as f64 + off) / n as f64;
                out.push(LatticePoint {
                    x: [r * th.cos(), r * th.sin(), z],
                    layer: l,
                    ring: k - 1,
                });
            }
        }
    }
    out
}

/// One wall particle in cylindrical coordinates: its radius offset from the wall surface,
/// angle, height, and its place in the ring's nested refinement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallPoint {
    /// Distance from the wall surface r_w(t) to this particle's ring [m].
    pub offset: f64,
    pub theta: f64,
    pub z: f64,
    /// Particles of this ring at level 0 (arc spacing ≤ Δx at the initial radius).
    pub n0: u32,
    /// Refinement level at which this particle joins: a ring at level l has n0·2^l
    /// particles, every level containing the ones before it.
    pub level: u32,
}

impl WallPoint {
    /// The level a ring needs when the wall surface is at `r_w`: the fewest particles with
    /// arc spacing ≤ Δx there (at most `max_level`).
    pub fn level_at(&self, r_w: f64, dx: f64, max_level: u32) -> u32 {
        let need = 2.0 * PI * (r_w + self.offset) / (self.n0 as f64 * dx);
        if need <= 1.0 {
            0
        } else {
            (need.log2().ceil() as u32).min(max_level)
        }
    }

    /// Volume [m³] each active particle of this ring stands for at level `l` and wall
    /// radius `r_w`: its arc spacing × Δx².
    pub fn volume_at(&self, r_w: f64, dx: f64, l: u32) -> f64 {
        2.0 * PI * (r_w + self.offset) / ((self.n0 as u64) << l) as f64 * dx * dx
    }
}

/// What [`wall`] would generate, without generating it: (points stored, points active
/// once the wall surface reaches `r_final`), the second at most 2 × the arcs at Δx.
pub fn wall_count(r_0: f64, r_final: f64, height: f64, layers: usize, dx: f64) -> (u64, u64) {
    let rows = (layer_count(height, dx) + layers) as u64;
    let (mut stored, mut active) = (0u64, 0u64);
    for k in 0..layers {
        let offset = (k as f64 + 0.5) * dx;
        let n0 = ((2.0 * PI * (r_0 + offset) / dx).ceil() as u64).max(3);
        let need = 2.0 * PI * (r_final.max(r_0) + offset) / (n0 as f64 * dx);
        let levels = if need <= 1.0 {
            0
        } else {
            (need.log2().ceil() as u32).min(16)
        };
        stored = stored.saturating_add((n0 << levels).saturating_mul(rows));
        let at_end = ((2.0 * PI * (r_final.max(r_0) + offset) / dx).ceil() as u64).max(n0);
        active = active.saturating_add(at_end.min(n0 << levels).saturating_mul(rows));
    }
    (stored, active)
}

/// Wall rings outside the column: layer k at r_w + (k + ½) Δx, rows at z = (l + ½) Δx from
/// `layers` rows below the floor up to `height`. Radially moving particles keep their angle,
/// so the arc spacing grows like r (to 3.3 Δx at r_f for a = 5.5). Each ring is therefore refined in nested
/// levels: n0 = ⌈2π(r_0 + offset)/Δx⌉ particles at level 0 and n0·2^L in all, with L the
/// fewest levels that keep the spacing ≤ Δx out to `r_final`; as the wall expands the next
/// level joins (see [`WallPoint::level_at`]), so the active spacing stays within (Δx/2, Δx]
/// instead of starting r_final/r_0 times finer than needed. Returns the points and L.
pub fn wall(r_0: f64, r_final: f64, height: f64, layers: usize, dx: f64) -> (Vec<WallPoint>, u32) {
    let rows = layer_count(height, dx);
    let mut out = Vec::new();
    let mut max_level = 0;
    for k in 0..layers {
        let offset = (k as f64 + 0.5) * dx;
        let n0 = ((2.0 * PI * (r_0 + offset) / dx).ceil() as u32).max(3);
        let probe = WallPoint {
            offset,
            theta: 0.0,
            z: 0.0,
            n0,
            level: 0,
        };
        let levels = probe.level_at(r_final.max(r_0), dx, 16);
        max_level = max_level.max(levels);
        let n = n0 << levels;
        // Rows continue `layers` rows below the floor, closing the corner: the ghost floor
        // mirrors soil only, and without these a soil particle could slip under the wall.
        for l in -(layers as i64)..rows as i64 {
            let z = (l as f64 + 0.5) * dx;
            // Alternate rows are shifted by half a level-0 spacing.
            let stagger = if (k as i64 + l).rem_euclid(2) == 0 {
                0.0
            } else {
                0.5 * (1u64 << levels) as f64
            };
            for j in 0..n {
                let level = if j == 0 {
                    0
                } else {
                    levels - j.trailing_zeros().min(levels)
                };
                out.push(WallPoint {
                    offset,
                    theta: 2.0 * PI * (j as f64 + stagger) / n as f64,
                    z,
                    n0,
                    level,
                });
            }
        }
    }
    (out, max_level)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_count_counts_what_wall_generates() {
        let (r_0, dx) = (0.0498, 0.005);
        let (points, _) = wall(r_0, 2.5 * r_0, 0.12, 3, dx);
        let (stored, active) = wall_count(r_0, 2.5 * r_0, 0.12, 3, dx);
        assert_eq!(stored, points.len() as u64);
        assert!(
            active <= stored && 2 * active >= stored,
            "{active} of {stored}"
        );
    }

    #[test]
    fn a_spacing_far_too_fine_saturates_in_microseconds() {
        let t = std::time::Instant::now();
        assert_eq!(column_count(1e10, 1e10, 5e-3), usize::MAX);
        assert_eq!(column_count(0.05, 0.1, 1e-9), usize::MAX);
        assert!(t.elapsed().as_millis() < 100, "{:?}", t.elapsed());
    }

    /// The paper's counts (§2.1.2): 1884 at a = 0.55 and 17 270 at a = 5.5 (Δx = 5 mm).
    #[test]
    fn reproduces_the_paper_particle_counts() {
        let r_i = 0.0498;
        assert_eq!(column_count(r_i, 0.55 * r_i, 0.005), 1884);
        assert_eq!(column_count(r_i, 5.5 * r_i, 0.005), 17_270);
        assert_eq!(column(r_i, 0.55 * r_i, 0.005).len(), 1884);
        // 314 per layer, independently: Σ_{k=1}^{10} round(2π(k − ½)).
        let by_hand = [3, 9, 16, 22, 28, 35, 41, 47, 53, 60];
        assert_eq!(by_hand.iter().sum::<usize>(), 314);
        for (k, &n) in by_hand.iter().enumerate() {
            assert_eq!(ring_size(k + 1), n);
        }
    }

    /// Every particle lies inside the column, and the lattice volume matches π r² h.
    #[test]
    fn column_fills_the_cylinder() {
        let (r_i, h_i, dx) = (0.05, 0.1, 0.005);
        let pts = column(r_i, h_i, dx);
        for p in &pts {
            assert!(p.x[0].hypot(p.x[1]) < r_i && p.x[2] > 0.0 && p.x[2] < h_i);
        }
        let v = pts.len() as f64 * dx.powi(3);
        let v_exact = PI * r_i * r_i * h_i;
        assert!((v / v_exact - 1.0).abs() < 0.01, "{}", v / v_exact);
    }

    /// The active arc spacing stays within (Δx/2, Δx] from r_0 out to r_final, and the
    /// levels are nested: a ring at level l holds exactly the particles of level ≤ l, evenly
    /// spaced (n0·2^l of them).
    #[test]
    fn wall_spacing_stays_between_half_and_one_dx() {
        let (dx, r_0, r_final) = (0.005, 0.05, 0.12);
        let (w, max_level) = wall(r_0, r_final, 0.03, 3, dx);
        assert!(max_level >= 1);
        for k in 0..3 {
            let offset = (k as f64 + 0.5) * dx;
            let ring: Vec<&WallPoint> = w
                .iter()
                .filter(|p| p.z == 0.5 * dx && p.offset == offset)
                .collect();
            let mut r_w = r_0;
            while r_w <= r_final {
                let l = ring[0].level_at(r_w, dx, max_level);
                let active: Vec<f64> = ring
                    .iter()
                    .filter(|p| p.level <= l)
                    .map(|p| p.theta)
                    .collect();
                assert_eq!(active.len() as u32, ring[0].n0 << l);
                let spacing = 2.0 * PI * (r_w + offset) / active.len() as f64;
                assert!(
                    spacing <= dx * (1.0 + 1e-12),
                    "{spacing} at r_w = {r_w}, ring {k}"
                );
                assert!(
                    spacing > 0.5 * dx || l == 0,
                    "{spacing} at r_w = {r_w}, ring {k}"
                );
                // Evenly spaced: consecutive active angles differ by 2π / count.
                for pair in active.windows(2) {
                    let d = pair[1] - pair[0];
                    assert!((d - 2.0 * PI / active.len() as f64).abs() < 1e-12);
                }
                r_w += 0.002;
            }
        }
    }
}
