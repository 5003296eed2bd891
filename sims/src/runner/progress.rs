//! What a running simulation tells the user: an indicatif bar on a terminal, a plain log
//! line every few seconds otherwise, nothing when quiet. Never read by anything.
//!
//! Up to the estimated t_f the bar fills with t / t_f,est; past it the run is waiting for the
//! rest test (§3.1), so the bar stays at 100 % and says whether the column is still
//! "settling" (E_k above the test's threshold) or "creeping" (below it: the hold and the creep
//! test are running), with E_k/E_Pi against the threshold.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

use crate::sim::Progress;

/// Wall-clock time between two updates.
const BAR_EVERY: Duration = Duration::from_millis(200);
const LOG_EVERY: Duration = Duration::from_secs(10);

/// What the messages show besides time and step.
#[derive(Debug, Clone, Copy)]
pub struct Shown {
    /// The rest test's threshold on E_k/E_Pi (`[stop] kinetic_energy_fraction`).
    pub kinetic_threshold: f64,
    /// The wall is released at t = 0: there is no wall radius to show.
    pub release: bool,
}

pub struct Reporter {
    kind: Kind,
    last: Instant,
    t_f_est_s: f64,
    shown: Shown,
}

enum Kind {
    Quiet,
    Log { start: Instant },
    Bar { bar: ProgressBar },
}

impl Reporter {
    /// A bar when stderr is a terminal, log lines otherwise, nothing when `quiet`.
    /// `t_f_est_s` (the estimated t_f) scales the bar and the percentages.
    pub fn new(quiet: bool, t_f_est_s: f64, shown: Shown) -> Self {
        let now = Instant::now();
        let kind = if quiet {
            Kind::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(1000);
            let style = ProgressStyle::with_template(
                "{spinner} [{bar:30}] {percent:>3}% of est. t_f  {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style.progress_chars("=> "));
            Kind::Bar { bar }
        } else {
            Kind::Log { start: now }
        };
        Reporter {
            kind,
            last: now,
            t_f_est_s,
            shown,
        }
    }

    /// Called once per step; does something only every so often. `kinetic_over_e_pi` (a
    /// pass over the particles) is called only when a line shows it.
    #[inline]
    pub fn update(&mut self, p: &Progress, kinetic_over_e_pi: impl FnOnce() -> f64) {
        let every = match self.kind {
            Kind::Quiet => return,
            Kind::Log { .. } => LOG_EVERY,
            Kind::Bar { .. } => BAR_EVERY,
        };
        if self.last.elapsed() < every {
            return;
        }
        self.last = Instant::now();
        let past = p.time_s > self.t_f_est_s;
        match &self.kind {
            Kind::Quiet => {}
            Kind::Bar { bar } => {
                let e_k = past.then(kinetic_over_e_pi);
                bar.set_position(permille(p.time_s, self.t_f_est_s));
                bar.set_message(message(p, e_k, past, self.shown));
            }
            Kind::Log { start } => {
                crate::note!(
                    "[{:>7.0} s] {:.1}% of est. t_f  {}",
                    start.elapsed().as_secs_f64(),
                    percent(p.time_s, self.t_f_est_s),
                    message(p, Some(kinetic_over_e_pi()), past, self.shown)
                );
            }
        }
    }

    /// The last word: the bar is cleared, the log and the bar print `line`.
    pub fn finish(self, line: &str) {
        match self.kind {
            Kind::Quiet => {}
            Kind::Bar { bar } => {
                bar.finish_and_clear();
                crate::note!("{line}");
            }
            Kind::Log { .. } => crate::note!("{line}"),
        }
    }
}

/// t / t_f,est in per cent, never above 100 (past the estimate the run waits for rest).
pub fn percent(t: f64, t_f: f64) -> f64 {
    if t_f > 0.0 {
        (100.0 * t / t_f).clamp(0.0, 100.0)
    } else {
        0.0
    }
}

fn permille(t: f64, t_f: f64) -> u64 {
    (10.0 * percent(t, t_f)) as u64
}

/// The line after the percentage: time, step, the wall radius (not for a released wall) and
/// `e_k` (E_k/E_Pi) when given; `past` the estimate, with the rest test's state: "settling"
/// while E_k is at or above the threshold, "creeping" below it.
pub fn message(p: &Progress, e_k: Option<f64>, past: bool, shown: Shown) -> String {
    let mut s = format!("t = {:.4} s, step {}", p.time_s, p.step);
    if !shown.release {
        s.push_str(&format!(", wall r = {:.4} m", p.wall_radius_m));
    }
    match e_k {
        Some(e) if past => {
            let (word, cmp) = if e >= shown.kinetic_threshold {
                ("settling", "≥")
            } else {
                ("creeping", "<")
            };
            s.push_str(&format!(
                ", {word}: E_k/E_Pi = {e:.2e} {cmp} {:.1e} (rest test)",
                shown.kinetic_threshold
            ));
        }
        Some(e) => s.push_str(&format!(", E_k/E_Pi = {e:.2e}")),
        None => {}
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(t: f64) -> Progress {
        Progress {
            step: 7,
            time_s: t,
            dt_s: 1e-5,
            wall_radius_m: 0.06,
        }
    }

    const RADIAL: Shown = Shown {
        kinetic_threshold: 2e-4,
        release: false,
    };

    #[test]
    fn the_percentage_stops_at_100() {
        assert_eq!(percent(0.5, 1.0), 50.0);
        assert_eq!(percent(1.48, 1.0), 100.0);
        assert_eq!(permille(1.48, 1.0), 1000);
        assert_eq!(percent(1.0, 0.0), 0.0);
    }

    #[test]
    fn past_the_estimate_the_rest_test_is_shown_against_its_threshold() {
        let settling = message(&at(1.2), Some(3e-4), true, RADIAL);
        assert!(
            settling.contains("settling: E_k/E_Pi = 3.00e-4 ≥ 2.0e-4"),
            "{settling}"
        );
        let creeping = message(&at(1.2), Some(1e-5), true, RADIAL);
        assert!(
            creeping.contains("creeping: E_k/E_Pi = 1.00e-5 < 2.0e-4"),
            "{creeping}"
        );
        assert!(!message(&at(0.5), None, false, RADIAL).contains("E_k"));
        // Before the estimate the column is collapsing: E_k alone, no rest-test word.
        let before = message(&at(0.5), Some(3e-4), false, RADIAL);
        assert!(before.ends_with("E_k/E_Pi = 3.00e-4"), "{before}");
    }

    #[test]
    fn a_released_wall_has_no_radius_to_show() {
        assert!(message(&at(0.5), None, false, RADIAL).contains("wall r = 0.0600 m"));
        let released = Shown {
            release: true,
            ..RADIAL
        };
        assert!(!message(&at(1.5), Some(1e-3), true, released).contains("wall r"));
    }
}
