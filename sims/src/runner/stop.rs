//! The §3.1 stop rule and the minimal run loop the solvers' tests use.

use crate::scene::{GeometrySpec, StopSpec, GRAVITY};
use crate::sim::{Energies, PhysicsError, Progress, Simulation};

/// When a run ends (paper §3.1): (1) no contact between the moving wall and the soil and
/// (2) the deposit at rest. "At rest" is two conditions that must hold at every check for
/// `hold_time_s`:
/// - quiet: E_k < `kinetic_energy_fraction` · E_Pi (E_k includes the rotational energy when
///   the solver has one);
/// - no longer creeping: the fall of E_P over the hold, ΔE_h, extrapolated at that rate
///   over the run's whole duration t, is at most `creep_fraction` of the energy released so
///   far: ΔE_h · t / t_h ≤ c (E_Pi − E_P).
///
/// The second catches a deposit that is quiet but still collapsing: a DEM column whose only
/// rolling resistance is the §2.2.2 angular-velocity factor has no static rolling
/// resistance and creeps at E_k ~ 1e-6 E_Pi while E_P keeps falling (the creep test in
/// `sims/tests/dem_contact.rs`), whereas an SPH deposit's residual creep is a few % of its
/// collapse over as long again. Nothing counts before `min_time_s`, so the column at rest at
/// t = 0 (or a released column not yet moving) is not taken as the final deposit.
/// `max_time_s` and `max_steps` end a run that never comes to rest (the runner calls that
/// a failure).
#[derive(Debug, Clone, PartialEq)]
pub struct StopRule {
    pub kinetic_energy_fraction: f64,
    pub creep_fraction: f64,
    pub hold_time_s: f64,
    pub min_time_s: f64,
    pub max_time_s: Option<f64>,
    pub max_steps: Option<u64>,
    /// The hold in progress: when it began and E_P then.
    hold: Option<Hold>,
}

/// A hold of the rest conditions in progress (part of a run's checkpoint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    pub since_s: f64,
    pub potential_j: f64,
}

impl StopRule {
    /// The scene's `[stop]`, with min_time = √(2 h_i / g): the free-fall time of the
    /// column's top, the shortest time in which a released column can reach its deposit;
    /// the hold time defaults to the same time, over which a grain or particle that is
    /// still falling would have moved by the column's height.
    pub fn from_spec(stop: &StopSpec, geometry: &GeometrySpec) -> Self {
        let t_fall = (2.0 * geometry.h_i_m() / GRAVITY).sqrt();
        Self::new(
            stop.kinetic_energy_fraction,
            stop.creep_fraction,
            stop.hold_time_s.unwrap_or(t_fall),
            t_fall,
            stop.max_time_s,
            stop.max_steps,
        )
    }

    /// A rule with no hold in progress.
    pub fn new(
        kinetic_energy_fraction: f64,
        creep_fraction: f64,
        hold_time_s: f64,
        min_time_s: f64,
        max_time_s: Option<f64>,
        max_steps: Option<u64>,
    ) -> Self {
        Self {
            kinetic_energy_fraction,
            creep_fraction,
            hold_time_s,
            min_time_s,
            max_time_s,
            max_steps,
            hold: None,
        }
    }

    /// Why the run should stop now, if it should: at rest first (a run at rest on its
    /// last allowed step is complete), then the limits. Advances the hold, so call it at a
    /// fixed cadence of steps (the runner: every `check_every` steps).
    pub fn check(
        &mut self,
        progress: &Progress,
        energies: &Energies,
        wall_in_contact: bool,
        e_pi_j: f64,
    ) -> Option<StopReason> {
        if self.at_rest(progress, energies, wall_in_contact, e_pi_j) {
            return Some(StopReason::AtRest);
        }
        self.limit_reached(progress)
    }

    /// The §3.1 condition alone: true once the quiet condition has held for the hold time
    /// and the creep over it is small. A check that is not quiet ends the hold; a hold that
    /// has lasted its time with too much creep starts again from now.
    pub fn at_rest(
        &mut self,
        progress: &Progress,
        energies: &Energies,
        wall_in_contact: bool,
        e_pi_j: f64,
    ) -> bool {
        let e_k = energies.kinetic_j + energies.kinetic_rot_j.unwrap_or(0.0);
        let quiet = progress.time_s >= self.min_time_s
            && !wall_in_contact
            && e_k < self.kinetic_energy_fraction * e_pi_j;
        if !quiet {
            self.hold = None;
            return false;
        }
        let now = Hold {
            since_s: progress.time_s,
            potential_j: energies.potential_j,
        };
        let Some(h) = self.hold else {
            self.hold = Some(now);
            return self.hold_time_s <= 0.0;
        };
        let held_s = progress.time_s - h.since_s;
        if held_s < self.hold_time_s {
            return false;
        }
        let crept_j = (h.potential_j - energies.potential_j).abs();
        let released_j = (e_pi_j - energies.potential_j).abs();
        let settled = crept_j * progress.time_s <= self.creep_fraction * released_j * held_s;
        if !settled {
            self.hold = Some(now);
        }
        settled
    }

    /// The wall touches the soil: no hold can be in progress.
    pub fn wall_in_contact(&mut self) {
        self.hold = None;
    }

    /// The hold in progress, for a checkpoint.
    pub fn hold(&self) -> Option<Hold> {
        self.hold
    }

    /// Restore the hold from a checkpoint.
    pub fn restore_hold(&mut self, hold: Option<Hold>) {
        self.hold = hold;
    }

    /// `max_time_s` or `max_steps` reached (cheap: no energies needed).
    pub fn limit_reached(&self, progress: &Progress) -> Option<StopReason> {
        if self.max_time_s.is_some_and(|t| progress.time_s >= t) {
            return Some(StopReason::MaxTime);
        }
        if self.max_steps.is_some_and(|n| progress.step >= n) {
            return Some(StopReason::MaxSteps);
        }
        None
    }
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The §3.1 rule: the wall has left the soil and the deposit is at rest.
    AtRest,
    /// `max_time_s` reached before rest.
    MaxTime,
    /// `max_steps` reached before rest.
    MaxSteps,
}

impl StopReason {
    pub fn is_complete(self) -> bool {
        self == StopReason::AtRest
    }

    pub fn describe(self) -> &'static str {
        match self {
            StopReason::AtRest => "the wall left the soil and the deposit came to rest (§3.1)",
            StopReason::MaxTime => "stop.max_time_s reached before the deposit came to rest",
            StopReason::MaxSteps => "stop.max_steps reached before the deposit came to rest",
        }
    }
}

/// Where a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOutcome {
    pub reason: StopReason,
    /// Progress at the stop: `time_s` is t_f.
    pub progress: Progress,
    pub energies: Energies,
}

/// Step `sim` until `rule` says stop (checked before every step, so a run that is already
/// finished takes no step; a hold starts afresh). No I/O: the solvers' tests use it; the full run with probes and
/// files is `run_scene`.
pub fn run_to_completion<S: Simulation>(
    sim: &mut S,
    rule: &StopRule,
    e_pi_j: f64,
) -> Result<RunOutcome, PhysicsError> {
    let mut rule = rule.clone();
    rule.restore_hold(None);
    loop {
        let progress = sim.progress();
        let energies = sim.energies();
        if let Some(reason) = rule.check(&progress, &energies, sim.wall_in_contact(), e_pi_j) {
            return Ok(RunOutcome {
                reason,
                progress,
                energies,
            });
        }
        sim.step()?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::ParticleView;

    /// One particle whose speed decays by half each step, held by a wall for `contact_steps`;
    /// E_P falls by `creep` per step up to `creep_until`, by `tail_creep` after (a deposit
    /// that collapses, then creeps on or stops).
    struct Decay {
        step: u64,
        v: f64,
        contact_steps: u64,
        fail_at: Option<u64>,
        creep: f64,
        creep_until: u64,
        tail_creep: f64,
    }

    impl Decay {
        fn new(v: f64, contact_steps: u64) -> Self {
            Self {
                step: 0,
                v,
                contact_steps,
                fail_at: None,
                creep: 0.0,
                creep_until: 0,
                tail_creep: 0.0,
            }
        }
    }

    impl Simulation for Decay {
        fn step(&mut self) -> Result<(), PhysicsError> {
            if self.fail_at == Some(self.step) {
                return Err(PhysicsError {
                    step: self.step,
                    particle: 0,
                    quantity: "velocity",
                    value: f64::NAN,
                    why: "test",
                });
            }
            self.step += 1;
            self.v *= 0.5;
            Ok(())
        }
        fn progress(&self) -> Progress {
            Progress {
                step: self.step,
                time_s: self.step as f64 * 0.01,
                dt_s: 0.01,
                wall_radius_m: 1.0,
            }
        }
        fn energies(&self) -> Energies {
            Energies {
                kinetic_j: 0.5 * self.v * self.v,
                kinetic_rot_j: None,
                potential_j: 1.0
                    - self.creep * self.step.min(self.creep_until) as f64
                    - self.tail_creep * self.step.saturating_sub(self.creep_until) as f64,
            }
        }
        fn wall_in_contact(&self) -> bool {
            self.step < self.contact_steps
        }
        fn view(&self) -> ParticleView<'_> {
            unreachable!("not used by the stop rule")
        }
    }

    /// No hold: at rest on the first quiet check.
    fn rule(min_time_s: f64) -> StopRule {
        StopRule::new(1e-6, 0.05, 0.0, min_time_s, None, Some(1000))
    }

    #[test]
    fn stops_at_the_first_step_with_no_contact_and_rest() {
        // E_k = 0.5 · 0.25^n < 1e-6 · 1  ⇔  n ≥ 10 (0.5 · 0.25^10 = 4.8e-7; n = 9: 1.9e-6).
        let mut s = Decay::new(1.0, 0);
        let out = run_to_completion(&mut s, &rule(0.0), 1.0).unwrap();
        assert_eq!((out.reason, out.progress.step), (StopReason::AtRest, 10));
        // Wall contact until step 25 holds it longer.
        let mut s = Decay::new(1.0, 25);
        assert_eq!(
            run_to_completion(&mut s, &rule(0.0), 1.0)
                .unwrap()
                .progress
                .step,
            25
        );
    }

    #[test]
    fn the_rest_conditions_must_hold_for_the_hold_time() {
        // Quiet from step 10 (t = 0.10 s); held 0.045 s: first at step 15 (0.05 s).
        let mut r = rule(0.0);
        r.hold_time_s = 0.045;
        let out = run_to_completion(&mut Decay::new(1.0, 0), &r, 1.0).unwrap();
        assert_eq!((out.reason, out.progress.step), (StopReason::AtRest, 15));
        // Wall contact until step 25 ends any hold: 25 + 5.
        let out = run_to_completion(&mut Decay::new(1.0, 25), &r, 1.0).unwrap();
        assert_eq!(out.progress.step, 30);
    }

    #[test]
    fn a_creeping_deposit_is_not_at_rest() {
        // E_k = 0 throughout; E_P falls 0.01 E_Pi per step (0.01 s) up to step 40, then
        // not at all. Hold 0.045 s = 5 steps. A hold ending at step 5k crept 0.05 while the
        // collapse released 0.05 k over t = 0.05 k s: 0.05 · t / 0.05 = 0.05 k against
        // c · 0.05 k = 0.0025 k, so it restarts (at 5, 10, …, 40); the hold from step 40
        // sees no creep: at rest at 45.
        let mut r = rule(0.0);
        r.hold_time_s = 0.045;
        let creeping = |rate, until| Decay {
            creep: rate,
            creep_until: until,
            ..Decay::new(0.0, 0)
        };
        let out = run_to_completion(&mut creeping(0.01, 40), &r, 1.0).unwrap();
        assert_eq!((out.reason, out.progress.step), (StopReason::AtRest, 45));
        // Creep that never stops never comes to rest.
        let out = run_to_completion(&mut creeping(0.001, u64::MAX), &r, 1.0).unwrap();
        assert_eq!(out.reason, StopReason::MaxSteps);
        // Creep that slows to 1e-5 per step after step 40: the hold from 40 crept 5e-5 by
        // step 45, 5e-5 · 0.45 / 0.05 = 4.5e-4 ≤ 0.05 · 0.40005: at rest at 45.
        let mut slow = creeping(0.01, 40);
        slow.tail_creep = 1e-5;
        let out = run_to_completion(&mut slow, &r, 1.0).unwrap();
        assert_eq!(out.progress.step, 45);
        // A tail of 1e-3 per step: 5e-3 · t / 0.05 = 0.1 t against 0.05 · (0.4 + 0.001 (n −
        // 40)), never within it: the run never comes to rest.
        let mut slow = creeping(0.01, 40);
        slow.tail_creep = 1e-3;
        let out = run_to_completion(&mut slow, &r, 1.0).unwrap();
        assert_eq!(out.reason, StopReason::MaxSteps);
    }

    #[test]
    fn a_column_at_rest_at_t0_is_not_the_deposit() {
        let mut s = Decay::new(0.0, 0);
        let out = run_to_completion(&mut s, &rule(0.305), 1.0).unwrap();
        assert_eq!(out.progress.step, 31);
        assert!(out.progress.time_s >= 0.305);
    }

    #[test]
    fn limits_and_failures_end_the_run() {
        let mut s = Decay::new(1.0, u64::MAX);
        let out = run_to_completion(&mut s, &rule(0.0), 1.0).unwrap();
        assert_eq!(
            (out.reason, out.progress.step),
            (StopReason::MaxSteps, 1000)
        );
        let mut r = rule(0.0);
        r.max_time_s = Some(0.5);
        let mut s = Decay::new(1.0, u64::MAX);
        assert_eq!(
            run_to_completion(&mut s, &r, 1.0).unwrap().reason,
            StopReason::MaxTime
        );
        let mut s = Decay {
            fail_at: Some(7),
            ..Decay::new(1.0, u64::MAX)
        };
        assert_eq!(run_to_completion(&mut s, &r, 1.0).unwrap_err().step, 7);
    }

    #[test]
    fn min_time_is_the_free_fall_time_of_the_column() {
        let g = GeometrySpec {
            aspect_ratio: 2.0,
            r_i_m: 0.05,
        };
        let r = StopRule::from_spec(&StopSpec::default(), &g);
        assert!((r.min_time_s - (2.0 * 0.1 / 9.81f64).sqrt()).abs() < 1e-15);
        assert_eq!(r.hold_time_s, r.min_time_s);
        assert_eq!(r.kinetic_energy_fraction, 1e-6);
        assert_eq!(r.creep_fraction, 0.05);
    }
}
