//! The remedy that costs no hardware: the filter retuned as for a worse
//! sensor (method.md §5 "Retuning"), confirmed as every remedy is
//! ([`super::remedy`]).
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
pub use super::remedy::{CONFIRM_SEEDS, Confirmation, MARGIN_SPREADS, confirm, confirm_seeds};
use crate::mc::point::{BiasPsdTuning, ErrorSds};
use crate::sim::earth::{DEG_TO_RAD, G_0};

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
/// Engineering choice (method.md §5 "Retuning"): with [`MAX_TRIED_RELAXED`] it bounds a retuning
/// search to eight candidates simulated.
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
    // not be left without it (method.md §5 "Retuning": the headline never punishes a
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
        if !super::search::passes_all(judge, profiles, &worse) {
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
