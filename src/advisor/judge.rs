//! Verdicts on one point: the [`Judge`] trait and its fresh Monte Carlo
//! implementation. The precomputed boundary table will implement the same
//! trait, so the searches in [`super::search`] work on either.

use crate::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use crate::mc::point::{BiasPsdTuning, ErrorSds};

/// One verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct Judgement {
    pub pass: bool,
    pub score: f64,
    pub worst_state: &'static str,
    pub diverged_runs: usize,
    /// The score's standard error over runs, where known (None when a run
    /// diverged).
    pub spread: Option<f64>,
    /// "monte-carlo" or "table".
    pub method: &'static str,
}

impl Judgement {
    /// Whether another seed could turn it ([`crate::mc::score::is_marginal`]).
    pub fn marginal(&self) -> bool {
        crate::mc::score::is_marginal(self.score, self.spread, self.diverged_runs)
    }
}

/// Something that can judge a point on a named profile.
pub trait Judge: Sync {
    /// The profiles it knows, in report order.
    fn profiles(&self) -> Vec<String>;
    /// The verdict at `sds` on `profile`.
    fn judge(&self, profile: &str, sds: &ErrorSds) -> Judgement;
}

/// Verdicts from a fresh Monte Carlo of `runs` runs.
pub struct MonteCarloJudge {
    pub prepared: Vec<PreparedProfile>,
    pub runs: usize,
    pub seed: u64,
    /// How the bias random-walk PSDs follow from each point's SDs.
    pub tuning: BiasPsdTuning,
    /// Called after every point (for progress reporting).
    pub on_point: Option<Box<dyn Fn() + Sync>>,
}

impl Judge for MonteCarloJudge {
    fn profiles(&self) -> Vec<String> {
        self.prepared.iter().map(|p| p.name.clone()).collect()
    }

    fn judge(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        let prep = self.prepared.iter().find(|p| p.name == profile).expect("known profile");
        let r = run_point(
            prep,
            &PointSpec {
                sds: *sds,
                tuning: self.tuning,
                runs: self.runs,
                seed: self.seed,
            },
        );
        if let Some(f) = &self.on_point {
            f();
        }
        Judgement {
            pass: r.pass,
            score: r.score,
            worst_state: r.worst.name,
            diverged_runs: r.diverged_runs,
            spread: r.score_se,
            method: "monte-carlo",
        }
    }
}
