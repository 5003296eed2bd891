//! Evenly spaced events in simulated time (frames, probes), when t_f is only estimated.

/// Fires at t = k·interval, k = 0, 1, …, at the first step whose time reaches each
/// (one firing per step, however many instants the step jumped over), at most `limit` times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cadence {
    interval_s: f64,
    next_s: f64,
    fired: u64,
    limit: u64,
}

impl Cadence {
    /// `count` events over an estimated duration `span_s`, the first at t = 0 and the last
    /// at t = span_s (`count` = 1: only t = 0); at most `limit` in all, even if the run
    /// outlasts the estimate. A `span_s` that is not positive fires only at t = 0.
    pub fn new(count: u64, span_s: f64, limit: u64) -> Self {
        let interval_s = if count > 1 && span_s > 0.0 && span_s.is_finite() {
            span_s / (count - 1) as f64
        } else {
            f64::INFINITY
        };
        Self {
            interval_s,
            next_s: 0.0,
            fired: 0,
            limit: if count == 0 { 0 } else { limit },
        }
    }

    /// True when an event is due at time `t_s` (and schedules the next one, the first
    /// instant k·interval after `t_s`; a relative tolerance of 1e-12 absorbs the round-off
    /// of k·interval).
    pub fn due(&mut self, t_s: f64) -> bool {
        if self.fired >= self.limit || t_s < self.next_s * (1.0 - 1e-12) {
            return false;
        }
        self.fired += 1;
        self.next_s = if self.interval_s.is_finite() {
            let k = (t_s / self.interval_s * (1.0 + 1e-12)).floor() + 1.0;
            k * self.interval_s
        } else {
            f64::INFINITY
        };
        true
    }
}

/// Checkpoints store a cadence exactly (interval, next instant, count, limit).
impl crate::output::checkpoint::Le for Cadence {
    const SIZE: usize = 32;
    fn put(&self, out: &mut Vec<u8>) {
        self.interval_s.put(out);
        self.next_s.put(out);
        self.fired.put(out);
        self.limit.put(out);
    }
    fn get(b: &[u8]) -> Self {
        Self {
            interval_s: f64::get(b),
            next_s: f64::get(&b[8..]),
            fired: u64::get(&b[16..]),
            limit: u64::get(&b[24..]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fires_at_each_instant_once_and_honours_the_limit() {
        let mut c = Cadence::new(3, 1.0, 10);
        let fired: Vec<f64> = (0..=20)
            .map(|k| k as f64 * 0.1)
            .filter(|&t| c.due(t + 1e-12))
            .collect();
        assert_eq!(fired.len(), 5, "{fired:?}"); // t = 0, 0.5, 1.0, 1.5, 2.0
        let mut c = Cadence::new(3, 1.0, 2);
        assert_eq!(
            (0..=20).filter(|&k| c.due(k as f64 * 0.1 + 1e-12)).count(),
            2
        );
    }

    #[test]
    fn a_big_step_fires_once_and_degenerate_cadences_fire_only_at_zero() {
        let mut c = Cadence::new(11, 1.0, 100);
        assert!(c.due(0.0));
        assert!(c.due(0.55));
        assert!(!c.due(0.58));
        assert!(c.due(0.6));
        let mut c = Cadence::new(1, 1.0, 100);
        assert!(c.due(0.0) && !c.due(5.0));
        let mut c = Cadence::new(5, 0.0, 100);
        assert!(c.due(0.0) && !c.due(5.0));
        let mut c = Cadence::new(0, 1.0, 100);
        assert!(!c.due(0.0));
    }
}
