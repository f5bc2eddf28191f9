//! The failure criterion of method.md §2: per state, RMSE over runs
//! against the mean filter sigma at every filter epoch; a point fails when
//! the worst state's RMSE exceeds 2 sigma at more than 5 % of the epochs.
//! Its continuous form, the rank-ceil(0.95 K) order statistic of
//! RMSE/sigma, is the score: score <= 2 exactly when the point passes.

use crate::sim::kf::N_STATES;

/// State names, Groves' order (interface.md).
pub const STATE_NAMES: [&str; N_STATES] = [
    "att_x", "att_y", "att_z", "vel_x", "vel_y", "vel_z", "pos_x", "pos_y", "pos_z", "ba_x", "ba_y", "ba_z", "bg_x",
    "bg_y", "bg_z",
];

/// A state in words: what the filter estimates there (Groves' ECEF
/// loosely-coupled filter: attitude, velocity and position errors in ECEF
/// axes, sensor biases in body axes).
pub fn state_words(name: &str) -> String {
    let (kind, axis) = name.split_once('_').unwrap_or((name, ""));
    match kind {
        "att" => format!("attitude about ECEF {axis}"),
        "vel" => format!("ECEF {axis} velocity"),
        "pos" => format!("ECEF {axis} position"),
        "ba" => format!("{axis} accelerometer bias"),
        "bg" => format!("{axis} gyro bias"),
        _ => name.to_string(),
    }
}

/// The pass threshold on RMSE / sigma.
/// method.md §3 (the study's criterion).
pub const THRESHOLD: f64 = 2.0;
/// The largest fraction of epochs allowed above the threshold.
pub const MAX_EXCEED: f64 = 0.05;

/// One state's verdict material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateScore {
    pub name: &'static str,
    /// The rank-ceil(0.95 K) order statistic of RMSE/sigma.
    pub score: f64,
    /// Fraction of epochs with RMSE > 2 sigma.
    pub exceed_fraction: f64,
}

/// RMSE/sigma, with a zero or non-finite sigma (or RMSE) counted as
/// infinitely inconsistent.
#[inline]
pub fn ratio(rmse: f64, sigma: f64) -> f64 {
    let r = rmse / sigma;
    if r.is_nan() || sigma <= 0.0 { f64::INFINITY } else { r }
}

/// The order statistic of rank ceil(0.95 K) (1-based, ascending, no
/// interpolation) of `values`; sorts them. NaN never occurs here (see
/// [`ratio`]).
pub fn order_statistic_95(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::INFINITY;
    }
    values.sort_by(|a, b| a.total_cmp(b));
    let k = values.len();
    // ceil(0.95 K) computed in integers: (95 K + 99) / 100.
    let rank = (95 * k).div_ceil(100);
    values[rank.max(1) - 1]
}

/// Score every state from per-epoch RMSE and mean sigma (K epochs x 15).
pub fn score_states(rmse: &[[f64; N_STATES]], sigma: &[[f64; N_STATES]]) -> [StateScore; N_STATES] {
    let k = rmse.len();
    std::array::from_fn(|i| {
        let mut ratios: Vec<f64> = rmse.iter().zip(sigma).map(|(r, s)| ratio(r[i], s[i])).collect();
        let exceed = ratios.iter().filter(|&&r| r > THRESHOLD).count();
        StateScore {
            name: STATE_NAMES[i],
            score: order_statistic_95(&mut ratios),
            exceed_fraction: if k == 0 { 1.0 } else { exceed as f64 / k as f64 },
        }
    })
}

/// The worst state: largest score (first in Groves' order on ties).
pub fn worst(states: &[StateScore; N_STATES]) -> StateScore {
    let mut w = states[0];
    for s in &states[1..] {
        if s.score > w.score {
            w = *s;
        }
    }
    w
}

/// A verdict another seed could turn: the pass line lies within two
/// standard errors `spread` of the score (about a 95 % interval), or the
/// point fails only by one or two diverged runs while the others pass
/// (another seed may have none).
pub fn is_marginal(score: f64, spread: Option<f64>, diverged_runs: usize) -> bool {
    match spread {
        Some(se) if diverged_runs == 0 => (score - THRESHOLD).abs() <= 2.0 * se,
        _ => (1..=2).contains(&diverged_runs) && score <= THRESHOLD,
    }
}

/// Groups of the delete-a-group jackknife behind [`score_spread`]
/// (contiguous in run index over the runs so far: [`crate::mc::tally`]).
/// method.md §3 "Spread" (checked against 12 seeds in tests/it/montecarlo.rs).
pub const JACKKNIFE_GROUPS: usize = 10;

/// The standard error of the point's score over runs, by a delete-a-group
/// jackknife: the runs are cut into [`JACKKNIFE_GROUPS`] contiguous
/// groups (by run index, so the answer does not depend on threads), the
/// worst-state score recomputed with each group left out, and
/// SE = sqrt((G-1)/G sum (s_g - mean)^2) (Efron & Tibshirani, *An
/// Introduction to the Bootstrap*, 1993, §11.5). Only states whose full
/// score is within [`SPREAD_STATES`] of the worst can become the worst
/// when a tenth of the runs is left out, so only they are recomputed.
///
/// `errors[r][epoch][state]` and `sigmas[r][epoch][state]` are the
/// completed runs in run order; `scores` their full per-state scores.
/// None with fewer runs than groups.
pub fn score_spread(
    errors: &[&[[f64; N_STATES]]],
    sigmas: &[&[[f64; N_STATES]]],
    scores: &[StateScore; N_STATES],
) -> Option<f64> {
    let n = errors.len();
    let g = JACKKNIFE_GROUPS;
    if n < g {
        return None;
    }
    let k = errors[0].len();
    let top = worst(scores).score;
    if !top.is_finite() {
        return None;
    }
    let states: Vec<usize> = (0..N_STATES)
        .filter(|&i| scores[i].score >= top / SPREAD_STATES)
        .collect();
    // Per group and candidate state: sums of squared errors and sigmas per epoch.
    let ns = states.len();
    let mut sq = vec![0.0; g * ns * k];
    let mut sg = vec![0.0; g * ns * k];
    let mut count = [0usize; JACKKNIFE_GROUPS];
    for (r, (e, s)) in errors.iter().zip(sigmas).enumerate() {
        let grp = r * g / n;
        count[grp] += 1;
        for (j, &i) in states.iter().enumerate() {
            let base = (grp * ns + j) * k;
            for t in 0..k {
                sq[base + t] += e[t][i] * e[t][i];
                sg[base + t] += s[t][i];
            }
        }
    }
    let mut ratios = vec![0.0; k];
    let thetas: Vec<f64> = (0..g)
        .map(|leave| {
            let m = (n - count[leave]) as f64;
            let mut w: f64 = 0.0;
            for j in 0..ns {
                for (t, r) in ratios.iter_mut().enumerate() {
                    let (mut a, mut b) = (0.0, 0.0);
                    for grp in (0..g).filter(|&x| x != leave) {
                        a += sq[(grp * ns + j) * k + t];
                        b += sg[(grp * ns + j) * k + t];
                    }
                    *r = ratio((a / m).sqrt(), b / m);
                }
                w = w.max(order_statistic_95(&mut ratios));
            }
            w
        })
        .collect();
    let mean = thetas.iter().sum::<f64>() / g as f64;
    let var = thetas.iter().map(|t| (t - mean).powi(2)).sum::<f64>() * (g - 1) as f64 / g as f64;
    var.is_finite().then(|| var.sqrt())
}

/// Student's t, 97.5 % quantile, at [`JACKKNIFE_GROUPS`] - 1 = 9 degrees
/// of freedom: the half-width of a score's 95 % interval in standard
/// errors. The jackknife's SE comes from 10 groups, so the normal 1.96 is
/// too narrow: measured (`examples/score_coverage`, docs/score-coverage.txt),
/// one seed's interval holds the 20-seed mean in 93.8 % of 320 cases with
/// this quantile and 90.6 % with 1.96.
pub const T_975_9: f64 = 2.262_157_162_740_992;

/// The side of 2 an interval lies on: Some(true) at or below, Some(false)
/// above, None where it holds 2.
pub fn interval_side((lo, hi): (f64, f64)) -> Option<bool> {
    if hi <= THRESHOLD {
        Some(true)
    } else if lo > THRESHOLD {
        Some(false)
    } else {
        None
    }
}

/// A score's 95 % interval from its standard error (`se`, None where a
/// run diverged or runs are too few: no interval).
pub fn score_interval(score: f64, se: Option<f64>) -> Option<(f64, f64)> {
    let se = se.filter(|s| s.is_finite() && score.is_finite())?;
    Some(((score - T_975_9 * se).max(0.0), score + T_975_9 * se))
}

/// States scoring at least the worst divided by this are recomputed by
/// [`score_spread`].
/// Engineering choice (method.md §3 "Spread"): a state scoring less than 2/3 of the worst cannot
/// become the worst within the spread.
pub const SPREAD_STATES: f64 = 1.5;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_statistic_rank() {
        // K = 20: rank 19. K = 350: rank 333 (332.5 rounded up). K = 1: rank 1.
        let mut v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(order_statistic_95(&mut v), 19.0);
        let mut v: Vec<f64> = (1..=350).rev().map(f64::from).collect();
        assert_eq!(order_statistic_95(&mut v), 333.0);
        assert_eq!(order_statistic_95(&mut [7.0]), 7.0);
        let mut v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(order_statistic_95(&mut v), 95.0);
    }

    #[test]
    fn score_and_exceed_fraction_agree_on_the_verdict() {
        // Synthetic RMSE/sigma series with known answers: state i has
        // exactly n_i epochs of K = 350 at ratio 3, the rest at ratio 1.
        let k = 350;
        let sigma = vec![[1.0; N_STATES]; k];
        let counts = [0, 1, 10, 17, 18, 19, 20, 100, 350, 5, 0, 0, 0, 0, 0];
        let mut rmse = vec![[1.0; N_STATES]; k];
        for (i, &n) in counts.iter().enumerate() {
            for row in rmse.iter_mut().take(n) {
                row[i] = 3.0;
            }
        }
        let s = score_states(&rmse, &sigma);
        for (i, &n) in counts.iter().enumerate() {
            assert_eq!(s[i].exceed_fraction, n as f64 / k as f64);
            // 17 of 350 = 4.86 % passes; 18 = 5.14 % fails.
            let pass = s[i].score <= THRESHOLD;
            assert_eq!(pass, n <= 17, "state {i}: {n} exceedances, score {}", s[i].score);
            assert_eq!(pass, s[i].exceed_fraction <= MAX_EXCEED);
        }
        // States 4..=8 all score 3 (>= 18 exceedances); ties go to the first.
        assert_eq!(worst(&s).name, "vel_y");
    }

    #[test]
    fn zero_sigma_is_inconsistent() {
        assert_eq!(ratio(0.0, 0.0), f64::INFINITY);
        assert_eq!(ratio(1.0, 0.0), f64::INFINITY);
        assert_eq!(ratio(f64::NAN, 1.0), f64::INFINITY);
    }
}
