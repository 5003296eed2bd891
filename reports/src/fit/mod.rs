//! The fits: the repose angle of one deposit (the Huber line of `talus-fit`, the one the run's
//! own measurement fits) and the d/V^(1/3) power law over runs (argmin's Nelder–Mead).

pub mod power_law;
pub mod repose;
pub mod stats;

use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;

use crate::error::ReportError;

/// Minimise a two-parameter cost with argmin's Nelder–Mead from `start`, with initial
/// simplex steps `step`; returns the best parameters.
pub(crate) fn minimise_2d<C>(
    cost: C,
    start: [f64; 2],
    step: [f64; 2],
    what: &str,
) -> Result<[f64; 2], ReportError>
where
    C: CostFunction<Param = Vec<f64>, Output = f64>,
{
    let fail = |e: argmin::core::Error| ReportError::Fit {
        what: what.to_string(),
        why: e.to_string(),
    };
    let simplex = vec![
        vec![start[0], start[1]],
        vec![start[0] + step[0], start[1]],
        vec![start[0], start[1] + step[1]],
    ];
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-15)
        .map_err(fail)?;
    let res = Executor::new(cost, solver)
        .configure(|s| s.max_iters(5000))
        .run()
        .map_err(fail)?;
    let best = res
        .state()
        .get_best_param()
        .ok_or_else(|| ReportError::Fit {
            what: what.to_string(),
            why: "the minimiser returned no parameters".into(),
        })?;
    Ok([best[0], best[1]])
}
