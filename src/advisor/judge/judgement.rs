//! A verdict on one point ([`Judgement`]), how it was made ([`Method`]),
//! and what the filter knew of the biases at the end of its runs
//! ([`BiasKnowledge`]).

use crate::mc::sequential::Decision;

/// One verdict.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Judgement {
    /// Passes (false where [`Judgement::undecided`]: not a pass to build on).
    pub pass: bool,
    pub score: f64,
    /// The score's 95 % interval: from a Monte Carlo, score ± t(0.975, 9)
    /// standard errors ([`crate::mc::score::score_interval`]); from a
    /// table, the score times the measured spread of the reading and the
    /// band of a 100-run score ([`crate::boundary::lookup::TableAnswer::interval`]).
    /// None where unknown (a run diverged, no score).
    pub interval: Option<(f64, f64)>,
    /// The runs behind it: those a Monte Carlo used (fewer than asked
    /// where it stopped early, more where it grew), the table's per grid
    /// point for a table answer.
    pub runs: usize,
    /// Grown by more runs until its interval cleared 2 or the budget
    /// (`--max-runs`) was spent: a settled verdict is decided, or
    /// [`Judgement::undecided`].
    pub settled: bool,
    /// Its interval still holds 2 at the most runs allowed.
    pub undecided: bool,
    pub worst_state: &'static str,
    pub diverged_runs: usize,
    /// The score's standard error over runs, where known (None when a run
    /// diverged).
    pub spread: Option<f64>,
    /// Where it came from.
    pub method: Method,
    /// A table answer the table itself calls marginal (the corners
    /// disagree, near 2, outside the grid, ...).
    pub table_marginal: bool,
    /// Why the answer came from where it did, where worth saying (e.g. a
    /// fresh Monte Carlo because the table was unsure).
    pub note: Option<String>,
}

/// Where a verdict came from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// A fresh Monte Carlo.
    #[default]
    MonteCarlo,
    /// A boundary table's answer.
    Table,
}

impl Method {
    /// As the JSON report names it (interface.md).
    pub fn name(self) -> &'static str {
        match self {
            Method::MonteCarlo => "monte-carlo",
            Method::Table => "table",
        }
    }
}

impl Judgement {
    /// Whether another seed could turn it: a table answer the table is
    /// unsure of, an undecided verdict, or one not grown whose score lies
    /// within two standard errors of 2 ([`crate::mc::score::is_marginal`]).
    pub fn marginal(&self) -> bool {
        self.table_marginal
            || self.undecided
            || (!self.settled && crate::mc::score::is_marginal(self.score, self.spread, self.diverged_runs))
    }

    /// The verdict in one word: "pass", "fail" or "undecided".
    pub fn decision(&self) -> Decision {
        if self.undecided {
            Decision::Undecided
        } else if self.pass {
            Decision::Pass
        } else {
            Decision::Fail
        }
    }
}

/// How well the biases are known when a run ends (the last filter epoch):
/// their RMSE over the runs that completed and the filter's mean sigma,
/// per body axis, accelerometer (m/s^2) and gyro (rad/s). What a retuning
/// costs (method.md §5 "Retuning"): a filter told of larger biases ends less sure of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiasKnowledge {
    pub accel_rmse: [f64; 3],
    pub accel_sigma: [f64; 3],
    pub gyro_rmse: [f64; 3],
    pub gyro_sigma: [f64; 3],
}
