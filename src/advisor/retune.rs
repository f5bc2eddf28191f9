//! The remedy that costs no hardware: the filter retuned as for a worse
//! sensor (method.md §5 "Retuning"), and the confirmation of any remedy at
//! seeds it was not searched on (method.md §5 "Confirmation").
//!
//! The designer's rule tunes the bias states from the sensor's own SDs.
//! Where higher-order errors dominate, a filter told of small biases can
//! trust itself too much and fail while a sensor with larger biases passes
//! (the study's "low-bias corner"). Telling the filter the larger biases
//! (a larger P0 and random walk) regains it. A retuning counts only if it
//! is the designer's tuning of a sensor that itself passes (otherwise any
//! sensor "passes" under a filter claiming a huge uncertainty); its cost is
//! how well the biases are known at the end of the run.

use nalgebra::Vector3;

use super::judge::{BiasKnowledge, Judge, Judgement};
use crate::mc::point::{BiasPsdTuning, ErrorSds};
use crate::sim::earth::{DEG_TO_RAD, G_0};

/// How many seeds besides the report's a remedy is confirmed at.
/// Four (method.md §5 "Confirmation"): the score is heavy-tailed across
/// seeds, since one run that all but diverges can lift a point from 1.8 to
/// 4. With two confirmation seeds, 40 of 193 remedies for the shipped
/// datasheets failed at seed 4 or 5 (the BMA180 + L3G4200D's gyro-bias
/// limit: 1.75-2.02 at seeds 1-4, 3.97 at seed 5).
pub const CONFIRM_SEEDS: u64 = 4;

/// The margin a confirmed remedy keeps for another seed, in seed-to-seed
/// spreads of ln(score): three (a Gaussian next seed fails it with
/// probability 0.13 %). With two, 1 of 187 remedies for the shipped
/// datasheets failed at the two seeds after the confirmation's (the
/// Xsens MTi-G x64 gyro-bias margin: 2.03), as the 2.3 % a two-spread
/// margin leaves per seed would have it.
pub const MARGIN_SPREADS: f64 = 3.0;

/// The seeds a remedy found at `seed` is confirmed at: the next
/// [`CONFIRM_SEEDS`] (their run streams are independent of `seed`'s,
/// method.md §2 "Reproducibility").
pub fn confirm_seeds(seed: u64) -> Vec<u64> {
    (1..=CONFIRM_SEEDS).map(|k| seed.wrapping_add(k)).collect()
}

/// How a remedy was confirmed.
#[derive(Clone, Debug, PartialEq)]
pub enum Confirmation {
    /// Passed on every profile at each of `seeds` (besides the report's),
    /// no run diverged; `worst` is the largest score seen.
    Confirmed { seeds: Vec<u64>, worst: f64, runs: usize },
    /// Failed at `seed` on `profile` with `score` (diverged runs included).
    Failed {
        seed: u64,
        profile: String,
        score: f64,
        diverged_runs: usize,
    },
    /// Passed at every seed, but without the margin another seed needs on
    /// `profile`: the scores' geometric mean, and it times
    /// [`MARGIN_SPREADS`] seed-to-seed spreads (`predicted`, above 2).
    NoMargin {
        profile: String,
        geometric_mean: f64,
        predicted: f64,
    },
    /// Not confirmed: no Monte Carlo to do it with (`--mode table`).
    Unconfirmed,
}

impl Confirmation {
    pub fn holds(&self) -> bool {
        matches!(self, Confirmation::Confirmed { .. })
    }

    /// In words, for reports.
    pub fn text(&self) -> String {
        match self {
            Confirmation::Confirmed { seeds, worst, runs } => format!(
                "confirmed at seeds {} ({} more runs per profile, none diverged; worst score {:.2})",
                seeds.iter().map(u64::to_string).collect::<Vec<_>>().join(", "),
                runs,
                worst
            ),
            Confirmation::Failed {
                seed,
                profile,
                score,
                diverged_runs,
            } => format!("fails at seed {seed} on {profile} (score {score:.2}, {diverged_runs} runs diverged)"),
            Confirmation::NoMargin {
                profile,
                geometric_mean,
                predicted,
            } => format!(
                "passes every seed on {profile} (geometric mean {geometric_mean:.2}) but another seed may fail it (three spreads up: {predicted:.2})"
            ),
            Confirmation::Unconfirmed => {
                "unconfirmed (the table cannot simulate other seeds; use --mode auto or fresh)".into()
            }
        }
    }
}

/// Confirm that `sds`, with the filter tuned by `tuning` (None: the
/// judge's own), passes every profile at the report's seed and the seeds
/// of [`confirm_seeds`], with a margin for another seed.
pub fn confirm(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds, tuning: Option<&BiasPsdTuning>) -> Confirmation {
    let Some(mc) = judge.fresh() else {
        return Confirmation::Unconfirmed;
    };
    let tuning = tuning.copied().unwrap_or(mc.tuning);
    let seeds = confirm_seeds(mc.seed);
    let mut worst: f64 = 0.0;
    for p in profiles {
        // The report's seed and the confirmation seeds: ln(score) each.
        let mut logs = Vec::with_capacity(seeds.len() + 1);
        let mut rel_se: f64 = 0.0;
        for &seed in std::iter::once(&mc.seed).chain(&seeds) {
            let (j, _) = mc.judge_with(p, sds, &tuning, seed);
            if !j.pass {
                return Confirmation::Failed {
                    seed,
                    profile: p.clone(),
                    score: j.score,
                    diverged_runs: j.diverged_runs,
                };
            }
            worst = worst.max(j.score);
            logs.push(j.score.ln());
            rel_se = rel_se.max(j.spread.unwrap_or(0.0) / j.score);
        }
        // A margin for the next seed: its ln(score) is predicted as the
        // mean of these, give or take the seed-to-seed spread (the larger
        // of their sample SD and the runs' own relative standard error);
        // MARGIN_SPREADS of it must stay below ln 2 (method.md §5
        // "Confirmation").
        let n = logs.len() as f64;
        let mean = logs.iter().sum::<f64>() / n;
        let sd = (logs.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let spread = sd.max(rel_se);
        let predicted = (mean + MARGIN_SPREADS * spread).exp();
        if predicted > crate::mc::score::THRESHOLD {
            return Confirmation::NoMargin {
                profile: p.clone(),
                geometric_mean: mean.exp(),
                predicted,
            };
        }
    }
    Confirmation::Confirmed {
        seeds,
        worst,
        runs: mc.runs * CONFIRM_SEEDS as usize,
    }
}

/// A filter retuned as for a worse sensor, and what it does.
#[derive(Clone, Debug)]
pub struct Retuning {
    /// The tuning: the judge's rule, set up for the biases below.
    pub tuning: BiasPsdTuning,
    /// The accelerometer and gyro bias SDs per axis (SI) the filter is
    /// tuned for.
    pub accel_bias: Vector3<f64>,
    pub gyro_bias: Vector3<f64>,
    /// The sensor judged with the retuned filter, per profile.
    pub results: Vec<(String, Judgement)>,
    /// The worse sensor (the biases above, the rest the sensor's) with its
    /// own tuning, per profile: it passes, which makes the retuning count.
    pub own: Vec<(String, Judgement)>,
    pub confirmation: Confirmation,
    /// Per profile: the biases' final knowledge without the retuning and
    /// with it.
    pub cost: Vec<(String, BiasKnowledge, BiasKnowledge)>,
}

impl Retuning {
    /// Whether it rescues the sensor: passes every profile at the report's
    /// seed and the confirmation seeds.
    pub fn pass(&self) -> bool {
        self.results.iter().all(|(_, j)| j.pass) && self.confirmation.holds()
    }
}

/// The biases the retuning search tries the filter at: every pair of rungs
/// of these ladders (deg/h, mg: the table's, to its edges), a bias below a
/// rung raised to it, the fewest rungs first.
const GYRO_LADDER_DEG_H: [f64; 9] = [10.0, 30.35, 92.12, 279.6, 848.5, 2575.0, 7816.0, 23720.0, 72000.0];
const ACCEL_LADDER_MG: [f64; 9] = [1.0, 2.154, 4.642, 10.0, 21.54, 46.42, 100.0, 215.4, 464.2];
/// Candidates whose worse sensor passes that are simulated at most (each
/// costs a Monte Carlo per profile).
const MAX_TRIED: usize = 6;
/// Then at most this many from the most relaxed end.
const MAX_TRIED_RELAXED: usize = 2;

/// The least retuning (first in the search order) under which the sensor
/// at `sds` passes every profile, confirmed at other seeds; `extra` are
/// bias SDs to try first (an array's single sensor). None when the judge
/// has no fresh Monte Carlo, or no retuning passes.
pub fn find_retuning(
    judge: &dyn Judge,
    profiles: &[String],
    sds: &ErrorSds,
    extra: &[(Vector3<f64>, Vector3<f64>)],
) -> Option<Retuning> {
    let mc = judge.fresh()?;
    let raise = |v: &Vector3<f64>, to: f64| v.map(|x| x.max(to));
    let g = |d: f64| d * DEG_TO_RAD / 3600.0;
    let a = |m: f64| m * 1e-3 * G_0;
    // Every pair of rungs (the sensor's own value counting as rung 0 of
    // each), cheapest first: fewest rungs raised in all, then the gyro
    // (the cheaper remedy to be told of) before the accelerometer.
    let mut grid: Vec<(usize, usize, Vector3<f64>, Vector3<f64>)> = Vec::new();
    for i in 0..=ACCEL_LADDER_MG.len() {
        for j in 0..=GYRO_LADDER_DEG_H.len() {
            let ab = if i == 0 {
                sds.accel_bias
            } else {
                raise(&sds.accel_bias, a(ACCEL_LADDER_MG[i - 1]))
            };
            let gb = if j == 0 {
                sds.gyro_bias
            } else {
                raise(&sds.gyro_bias, g(GYRO_LADDER_DEG_H[j - 1]))
            };
            grid.push((i + j, i, ab, gb));
        }
    }
    grid.sort_by_key(|&(rungs, i, _, _)| (rungs, i));
    let candidates: Vec<(Vector3<f64>, Vector3<f64>)> = extra
        .iter()
        .copied()
        .chain(grid.into_iter().map(|(_, _, ab, gb)| (ab, gb)))
        .collect();
    // Cheapest first; then, where none of those rescues, from the most
    // relaxed end: a retuning that rescues a worse sensor (more error, a
    // smaller array) is one of the relaxed ones, and a better sensor must
    // not be left without it (issue 18 §1: the headline never punishes a
    // better sensor; examples/monotone_pairs found arrays of 16 failing
    // where their single sensor passed retuned).
    let relaxed: Vec<(Vector3<f64>, Vector3<f64>)> = candidates.iter().rev().copied().collect();
    let order = candidates
        .into_iter()
        .map(|c| (c, false))
        .chain(relaxed.into_iter().map(|c| (c, true)));
    let (mut tried, mut tried_relaxed) = (0, 0);
    let mut seen: Vec<(Vector3<f64>, Vector3<f64>)> = Vec::new();
    for ((ab, gb), from_relaxed_end) in order {
        if from_relaxed_end && tried_relaxed >= MAX_TRIED_RELAXED {
            break;
        }
        if !from_relaxed_end && tried >= MAX_TRIED {
            continue;
        }
        // Only a worse sensor: every axis at least the sensor's, one more.
        if ab.iter().zip(sds.accel_bias.iter()).any(|(t, s)| t < s)
            || gb.iter().zip(sds.gyro_bias.iter()).any(|(t, s)| t < s)
            || (ab == sds.accel_bias && gb == sds.gyro_bias)
            || seen.contains(&(ab, gb))
        {
            continue;
        }
        seen.push((ab, gb));
        let worse = ErrorSds {
            accel_bias: ab,
            gyro_bias: gb,
            ..*sds
        };
        if !profiles.iter().all(|p| judge.search(p, &worse).pass) {
            continue;
        }
        let own: Vec<(String, Judgement)> = profiles.iter().map(|p| (p.clone(), judge.judge(p, &worse))).collect();
        if !own.iter().all(|(_, j)| j.pass) {
            continue;
        }
        if from_relaxed_end {
            tried_relaxed += 1;
        } else {
            tried += 1;
        }
        let tuning = mc.tuning.tuned_for(ab, gb);
        let runs: Vec<(String, Judgement, BiasKnowledge)> = profiles
            .iter()
            .map(|p| {
                let (j, k) = mc.judge_with(p, sds, &tuning, mc.seed);
                (p.clone(), j, k)
            })
            .collect();
        if runs.iter().all(|(_, j, _)| j.pass) {
            let confirmation = confirm(judge, profiles, sds, Some(&tuning));
            if confirmation.holds() {
                let cost = runs
                    .iter()
                    .map(|(p, _, with)| (p.clone(), mc.judge_with(p, sds, &mc.tuning, mc.seed).1, *with))
                    .collect();
                return Some(Retuning {
                    tuning,
                    accel_bias: ab,
                    gyro_bias: gb,
                    results: runs.into_iter().map(|(p, j, _)| (p, j)).collect(),
                    own,
                    confirmation,
                    cost,
                });
            }
        }
    }
    None
}
