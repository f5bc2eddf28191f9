//! A point's runs as they complete: per filter epoch and state the sums of
//! squared errors and of filter sigmas, and the runs themselves for the
//! jackknife, so that a point can be scored after any number of runs and
//! grown by more (method.md §2 "Runs that adapt").
//!
//! Runs are added in run order, so the score after N runs is bit-identical
//! however the N runs were added: in one batch, in several, on any number
//! of threads. The jackknife's groups are contiguous in run index over the
//! runs so far (as the boundary tables' `score_se`), which needs the runs
//! kept: a run is its errors and sigmas, 350 epochs x 15 states x 2 (84 kB;
//! 800 runs, the most a verdict grows to by default, 67 MB).

use crate::mc::score::{StateScore, score_spread, score_states, worst};
use crate::sim::kf::N_STATES;

/// What one run leaves for the statistics: the 15 errors (estimate minus
/// truth, in the frames of P) and filter sigmas at every filter epoch.
#[derive(Clone, Debug, Default)]
pub struct RunRecord {
    pub errors: Vec<[f64; N_STATES]>,
    pub sigmas: Vec<[f64; N_STATES]>,
    /// Why and when the run blew up, if it did.
    pub diverged: Option<(f64, String)>,
    /// A richer filter's further quantities per filter epoch (errors,
    /// sigmas), scored as the 15 are but beside the verdict
    /// (`mc::montecarlo::simulate_runs_variant`: the biases state by state,
    /// then the extra states), `aux_width` of them an epoch, epoch after
    /// epoch in one vector (recorded without an allocation per epoch);
    /// empty for the basic filter.
    pub aux_width: usize,
    pub aux_errors: Vec<f64>,
    pub aux_sigmas: Vec<f64>,
}

impl RunRecord {
    /// The further quantities of filter epoch `k` (from 0, after t = 0):
    /// errors and sigmas, empty where there are none.
    pub fn aux(&self, k: usize) -> (&[f64], &[f64]) {
        let w = self.aux_width;
        let range = (k * w).min(self.aux_errors.len())..((k + 1) * w).min(self.aux_errors.len());
        (&self.aux_errors[range.clone()], &self.aux_sigmas[range])
    }

    /// The number of epochs with further quantities.
    pub fn aux_epochs(&self) -> usize {
        self.aux_errors.len().checked_div(self.aux_width).unwrap_or(0)
    }
}

/// How many runs' individual errors a result keeps for plotting.
/// Engineering choice (interface.md, `simulate --format json` `sample_runs`).
pub const SAMPLE_RUNS: usize = 5;

/// A point's runs so far.
#[derive(Clone, Debug)]
pub struct Tally {
    /// Filter epochs per run (after t = 0).
    epochs: usize,
    completed: usize,
    diverged: usize,
    sum_sq: Vec<[f64; N_STATES]>,
    sum_sigma: Vec<[f64; N_STATES]>,
    /// The same sums of the runs' further quantities ([`RunRecord::aux_errors`]).
    sum_sq_aux: Vec<Vec<f64>>,
    sum_sigma_aux: Vec<Vec<f64>>,
    /// Every run added, in run order (a diverged one too: it keeps its
    /// place in the jackknife's groups).
    records: Vec<RunRecord>,
}

/// What a tally says about its point so far.
#[derive(Clone, Debug)]
pub struct TallyScore {
    pub runs: usize,
    pub diverged_runs: usize,
    pub states: [StateScore; N_STATES],
    pub worst: StateScore,
    /// The worst state's standard error ([`score_spread`]; None where a
    /// run diverged or there are fewer runs than its groups).
    pub score_se: Option<f64>,
    pub rmse: Vec<[f64; N_STATES]>,
    pub sigma: Vec<[f64; N_STATES]>,
    /// The further quantities' RMSE and mean sigma per epoch (empty for
    /// the basic filter).
    pub aux_rmse: Vec<Vec<f64>>,
    pub aux_sigma: Vec<Vec<f64>>,
}

impl Tally {
    /// An empty tally for runs of `epochs` filter epochs.
    pub fn new(epochs: usize) -> Tally {
        Tally {
            epochs,
            completed: 0,
            diverged: 0,
            sum_sq: vec![[0.0; N_STATES]; epochs],
            sum_sigma: vec![[0.0; N_STATES]; epochs],
            sum_sq_aux: Vec::new(),
            sum_sigma_aux: Vec::new(),
            records: Vec::new(),
        }
    }

    /// Runs added so far.
    pub fn runs(&self) -> usize {
        self.records.len()
    }

    /// Runs that diverged (or ended early) so far.
    pub fn diverged_runs(&self) -> usize {
        self.diverged
    }

    /// The first completed runs' errors (at most [`SAMPLE_RUNS`]).
    pub fn sample_runs(&self) -> Vec<Vec<[f64; N_STATES]>> {
        self.records
            .iter()
            .filter(|r| self.completes(r))
            .take(SAMPLE_RUNS)
            .map(|r| r.errors.clone())
            .collect()
    }

    fn completes(&self, r: &RunRecord) -> bool {
        r.diverged.is_none() && r.errors.len() == self.epochs
    }

    /// Add the next run (run index [`Tally::runs`]); a run that diverged or
    /// ended early is counted, not summed.
    pub fn add(&mut self, r: RunRecord) {
        if !self.completes(&r) {
            self.diverged += 1;
        } else {
            self.completed += 1;
            for (e, s2) in r.errors.iter().zip(self.sum_sq.iter_mut()) {
                for i in 0..N_STATES {
                    s2[i] += e[i] * e[i];
                }
            }
            for (s, ss) in r.sigmas.iter().zip(self.sum_sigma.iter_mut()) {
                for i in 0..N_STATES {
                    ss[i] += s[i];
                }
            }
            if self.sum_sq_aux.is_empty() && r.aux_width > 0 && r.aux_epochs() == self.epochs {
                self.sum_sq_aux = vec![vec![0.0; r.aux_width]; self.epochs];
                self.sum_sigma_aux = vec![vec![0.0; r.aux_width]; self.epochs];
            }
            let sums = self.sum_sq_aux.iter_mut().zip(self.sum_sigma_aux.iter_mut());
            for (k, (s2, ss)) in sums.enumerate() {
                let (e, s) = r.aux(k);
                for (i, (e, s)) in e.iter().zip(s).enumerate() {
                    s2[i] += e * e;
                    ss[i] += s;
                }
            }
        }
        self.records.push(r);
    }

    /// The scores so far: per state over the completed runs (method.md
    /// §2), infinite where none completed.
    pub fn score(&self) -> TallyScore {
        let n = self.completed.max(1) as f64;
        let rmse: Vec<[f64; N_STATES]> = self.sum_sq.iter().map(|s| s.map(|v| (v / n).sqrt())).collect();
        let sigma: Vec<[f64; N_STATES]> = self.sum_sigma.iter().map(|s| s.map(|v| v / n)).collect();
        let aux_rmse = self
            .sum_sq_aux
            .iter()
            .map(|s| s.iter().map(|v| (v / n).sqrt()).collect())
            .collect();
        let aux_sigma = self
            .sum_sigma_aux
            .iter()
            .map(|s| s.iter().map(|v| v / n).collect())
            .collect();
        let mut states = score_states(&rmse, &sigma);
        if self.completed == 0 {
            for s in &mut states {
                s.score = f64::INFINITY;
                s.exceed_fraction = 1.0;
            }
        }
        let score_se = if self.diverged == 0 {
            let errors: Vec<&[[f64; N_STATES]]> = self.records.iter().map(|r| r.errors.as_slice()).collect();
            let sigmas: Vec<&[[f64; N_STATES]]> = self.records.iter().map(|r| r.sigmas.as_slice()).collect();
            score_spread(&errors, &sigmas, &states)
        } else {
            None
        };
        TallyScore {
            runs: self.runs(),
            diverged_runs: self.diverged,
            worst: worst(&states),
            states,
            score_se,
            rmse,
            sigma,
            aux_rmse,
            aux_sigma,
        }
    }
}
