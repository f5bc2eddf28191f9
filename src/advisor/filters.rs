//! The third remedy (docs/method.md §5 "A richer filter"):
//! a filter that estimates the higher-order errors as states. For a
//! sensor the basic filter fails, each richer variant asked for judges the
//! sensor afresh, without any pre-calibration, and advises as for the
//! basic filter: its limits, its combined plan and its smallest array, so
//! that the report can say which variant passes as the sensor is and
//! what each still needs pre-calibrated.
//!
//! The variants' verdicts are a fresh Monte Carlo (the shipped boundary
//! tables hold the basic filter), each variant with its own judge (and
//! memory), confirmed at other seeds as every remedy is.

use super::evaluate::{FilterRemedy, Scope, evaluate_sizes};
use super::judge::Judge;
use crate::datasheet::Datasheet;

/// The sensor `sheet` at array size `n` judged with each judge of
/// `judges` (a richer filter's each, smallest first), with advice in
/// `scope`. `each` is told of every stage (for progress reporting).
pub fn filter_remedies(
    judges: &[&dyn Judge],
    sheet: &Datasheet,
    n: u32,
    scope: Scope,
    each: &dyn Fn(&str),
) -> Vec<FilterRemedy> {
    judges
        .iter()
        .filter_map(|judge| {
            let filter = judge.filter();
            let stage = |s: &str| each(&format!("{s}, {} filter", filter.name()));
            let report = evaluate_sizes(*judge, sheet, &[n], scope, &stage).pop()?;
            Some(FilterRemedy { filter, report })
        })
        .collect()
}
