//! Evenly spaced events in simulated time (frames, probes), when t_f is only estimated.

/// Fires at t = k·interval, k = 0, 1, …, at the first step whose time reaches each
/// (one firing per step, however many instants the step jumped over), `limit` times; then
/// the interval doubles after every further `count` firings, so a run that outlasts its
/// estimate many times over keeps a record of its end at a cost that grows only with the
/// logarithm of its length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cadence {
    interval_s: f64,
    next_s: f64,
    fired: u64,
    /// The firing after which the interval next doubles.
    limit: u64,
    /// Firings per doubling of the interval: a property of the scene, not of the state, so
    /// checkpoints leave it out.
    batch: u64,
}

impl Cadence {
    /// `count` events over an estimated duration `span_s`, the first at t = 0 and the last
    /// at t = span_s (`count` = 1: only t = 0); evenly spaced up to `limit` events, sparser
    /// after them if the run outlasts the estimate. A `span_s` that is not positive fires
    /// only at t = 0.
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
            batch: count,
        }
    }

    /// This cadence continuing from `saved`'s state (read from a checkpoint).
    pub fn resumed(self, saved: Cadence) -> Self {
        Self {
            batch: self.batch,
            ..saved
        }
    }

    /// True when an event is due at time `t_s` (and schedules the next one, the first
    /// instant k·interval after `t_s`; a relative tolerance of 1e-12 absorbs the round-off
    /// of k·interval).
    pub fn due(&mut self, t_s: f64) -> bool {
        if self.batch == 0 {
            return false;
        }
        if t_s < self.next_s * (1.0 - 1e-12) {
            return false;
        }
        self.fired += 1;
        if self.fired >= self.limit {
            self.interval_s *= 2.0;
            self.limit += self.batch;
        }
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
            batch: 0,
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
    }

    #[test]
    fn past_the_limit_the_interval_doubles_every_count_firings() {
        // Interval 0.5 for two firings, then 1 (for three), 2, 4 and 8, each next firing on
        // the first multiple of the new interval after the last one.
        let mut c = Cadence::new(3, 1.0, 2);
        let tenths: Vec<u32> = (0..=400)
            .filter(|&k| c.due(k as f64 * 0.1 + 1e-12))
            .collect();
        assert_eq!(
            tenths,
            [0, 5, 10, 20, 30, 40, 60, 80, 120, 160, 200, 240, 320, 400]
        );
    }

    #[test]
    fn a_resumed_cadence_keeps_its_batch() {
        use crate::output::checkpoint::Le;
        let mut a = Cadence::new(3, 1.0, 2);
        let mut b = Cadence::new(3, 1.0, 2);
        for k in 0..15 {
            a.due(k as f64 * 0.1);
        }
        let mut bytes = Vec::new();
        a.put(&mut bytes);
        b = b.resumed(Cadence::get(&bytes));
        assert_eq!(a, b);
        for k in 15..400 {
            let t = k as f64 * 0.1;
            assert_eq!(a.due(t), b.due(t), "t = {t}");
        }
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
