//! The advisor: a verdict for a sensor (or an array of them) on each
//! profile, and, for a failing sensor, what to pre-calibrate and by how
//! much, or how large an array would do (method.md §4, §5).
//!
//! Verdicts come from a [`Judge`]: a fresh Monte Carlo
//! ([`MonteCarloJudge`]) or the precomputed boundary tables ([`TableJudge`],
//! a Monte Carlo where they are unsure). Limits are found by log-space bisection to 10 % on one
//! parameter with the others unchanged; common random numbers make the
//! score smooth along such a line (tests/it/montecarlo.rs).

pub mod cache;
pub mod confirm;
pub mod cost;
pub mod evaluate;
pub mod filters;
pub mod judge;
pub mod plan;
pub mod policy;
pub mod remedy;
pub mod retune;
pub mod search;
pub mod sensor_report;

pub use evaluate::{FilterRemedy, Scope, SensorReport, TypicalOutcome, TypicalRetuning, evaluate, evaluate_sizes};
pub use filters::filter_remedies;
pub use judge::{BiasKnowledge, Judge, Judgement, Ledger, Method, MonteCarloJudge, TableJudge};
pub use plan::{CALIBRATABLE, PLAN_SCORE, PlanStep, combined_plan, plan_point};
pub use remedy::{Confirmation, confirm};
pub use retune::{Retuning, find_retuning};
pub use search::{
    Advice, Cap, Parameter, RESOLUTION, Verdicts, advise, array_needed, checked_array_needed, checked_limit_factor,
    limit_factor, margin_ceiling, passes_all, verdicts_pass, worst_score,
};
