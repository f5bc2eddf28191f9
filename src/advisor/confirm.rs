//! A remedy confirmed at seeds it was not searched on (method.md §5
//! "Confirmation"): the rule (five seeds' scores and the margin for
//! another), how the work is ordered so that a remedy that cannot hold is
//! given up early ([`margin_floor`]), and how it was confirmed, as the
//! reports print it ([`Confirmation`]).

use super::judge::Judge;
use crate::mc::point::{BiasPsdTuning, ErrorSds};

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
/// method.md §5 "Confirmation".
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
    Confirmed {
        seeds: Vec<u64>,
        worst: f64,
        /// The 95 % interval of `worst`, where known.
        worst_interval: Option<(f64, f64)>,
        runs: usize,
    },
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
        /// The seeds simulated on `profile` when it was certain (all of
        /// them, the report's included, or fewer: `predicted` is then the
        /// least any scores of the rest could give, [`margin_floor`]).
        simulated: usize,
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
            Confirmation::Confirmed {
                seeds,
                worst,
                worst_interval,
                runs,
            } => format!(
                "confirmed at seeds {} ({} more runs per profile, none diverged; worst score {:.2}{})",
                seeds.iter().map(u64::to_string).collect::<Vec<_>>().join(", "),
                runs,
                worst,
                worst_interval.map_or(String::new(), |(lo, hi)| format!(" ({lo:.2}-{hi:.2})"))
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
                simulated,
            } if *simulated > CONFIRM_SEEDS as usize => format!(
                "passes every seed on {profile} (geometric mean {geometric_mean:.2}) but another seed may fail it (three spreads up: {predicted:.2})"
            ),
            Confirmation::NoMargin {
                profile,
                geometric_mean,
                predicted,
                simulated,
            } => format!(
                "passes the {simulated} seed{} simulated on {profile} (geometric mean {geometric_mean:.2}), but whatever the other {} give, another seed may fail it (three spreads up: at least {predicted:.2})",
                if *simulated == 1 { "" } else { "s" },
                CONFIRM_SEEDS as usize + 1 - simulated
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
///
/// Whether it holds is the rule of method.md §5 "Confirmation" on all
/// five seeds of every profile; the order of the work only decides how
/// soon a remedy that does not hold is given up. Profile by profile, the
/// one that last failed a test on every profile first (the binding one,
/// [`MonteCarloJudge::binding_first`]), the report's seed and then each
/// further seed, the confirmation stops as soon as no scores the seeds
/// still to come could give would keep the margin ([`margin_floor`]): a
/// remedy that holds is simulated in full.
///
/// [`MonteCarloJudge::binding_first`]: super::judge::MonteCarloJudge::binding_first
pub fn confirm(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds, tuning: Option<&BiasPsdTuning>) -> Confirmation {
    let Some(mc) = judge.fresh() else {
        return Confirmation::Unconfirmed;
    };
    let tuning = tuning.copied().unwrap_or(mc.tuning);
    let seeds = confirm_seeds(mc.seed);
    let all_seeds: Vec<u64> = std::iter::once(mc.seed).chain(seeds.iter().copied()).collect();
    let mut worst: f64 = 0.0;
    let mut worst_interval = None;
    for p in mc.binding_first(profiles) {
        // ln(score) at each seed so far, and the largest relative
        // standard error of a score among them.
        let (mut logs, mut rel_se) = (Vec::with_capacity(all_seeds.len()), 0.0f64);
        for &seed in &all_seeds {
            // Every seed at its full count, the report's too: a score
            // stopped early scatters more (its standard error would widen
            // the margin asked for, and no run after it is counted).
            let j = mc.judge_full(p, sds, &tuning, seed);
            if !j.pass {
                mc.note_binding(p);
                return Confirmation::Failed {
                    seed,
                    profile: p.clone(),
                    score: j.score,
                    diverged_runs: j.diverged_runs,
                };
            }
            if j.score > worst {
                (worst, worst_interval) = (j.score, j.interval);
            }
            logs.push(j.score.ln());
            rel_se = rel_se.max(j.spread.unwrap_or(0.0) / j.score);
            let floor = margin_floor(&logs, rel_se, all_seeds.len());
            if floor > crate::mc::score::THRESHOLD.ln() {
                mc.note_binding(p);
                let mean = logs.iter().sum::<f64>() / logs.len() as f64;
                return Confirmation::NoMargin {
                    profile: p.clone(),
                    geometric_mean: mean.exp(),
                    predicted: floor.exp(),
                    simulated: logs.len(),
                };
            }
        }
    }
    Confirmation::Confirmed {
        seeds,
        worst,
        worst_interval,
        runs: mc.runs * CONFIRM_SEEDS as usize,
    }
}

/// ln of the margin rule's prediction for another seed (method.md §5
/// "Confirmation"): the mean of the `total` seeds' ln-scores plus
/// [`MARGIN_SPREADS`] times the larger of their sample SD and `rel_se`,
/// at its least over every ln-score the seeds not yet simulated could
/// give while passing (at most ln 2), `logs` those simulated. With every
/// seed simulated it is the rule's prediction itself; above ln 2, no
/// outcome of the seeds to come confirms the remedy.
///
/// The prediction is convex in the ln-scores to come (a mean plus the
/// larger of a norm and a constant) and symmetric in them, so its least
/// value has them all equal: a convex function of one value t, minimised
/// by ternary search over t from below the lowest score seen to ln 2.
pub fn margin_floor(logs: &[f64], rel_se: f64, total: usize) -> f64 {
    let m = logs.len();
    let n = total.max(m);
    if m == 0 || n < 2 {
        return f64::NEG_INFINITY;
    }
    let predicted = |t: f64| {
        let r = (n - m) as f64;
        let mean = (logs.iter().sum::<f64>() + r * t) / n as f64;
        let ss = logs.iter().map(|l| (l - mean).powi(2)).sum::<f64>() + r * (t - mean).powi(2);
        let sd = (ss / (n - 1) as f64).sqrt();
        mean + MARGIN_SPREADS * sd.max(rel_se)
    };
    if m == n {
        return predicted(0.0);
    }
    let ln2 = crate::mc::score::THRESHOLD.ln();
    let lowest = logs.iter().copied().fold(ln2, f64::min);
    // Below the lowest score seen by more than every spread it could
    // have, the prediction only rises: the mean falls by r/n per unit of
    // t, MARGIN_SPREADS times the SD rises faster for n <= 5.
    let (mut lo, mut hi) = (lowest - 10.0, ln2);
    for _ in 0..200 {
        let (a, b) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if predicted(a) <= predicted(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    // The search's end, less a hair for rounding: never above the least.
    predicted(0.5 * (lo + hi)) - 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;
    use rand_xoshiro::Xoshiro256PlusPlus;
    use rand_xoshiro::rand_core::SeedableRng;

    /// The rule itself, on all five ln-scores (method.md §5).
    fn rule(logs: &[f64], rel_se: f64) -> f64 {
        let n = logs.len() as f64;
        let mean = logs.iter().sum::<f64>() / n;
        let sd = (logs.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        mean + MARGIN_SPREADS * sd.max(rel_se)
    }

    #[test]
    fn with_every_seed_simulated_the_floor_is_the_rule() {
        let logs = [0.1, 0.3, -0.2, 0.25, 0.05];
        assert!((margin_floor(&logs, 0.02, 5) - rule(&logs, 0.02)).abs() < 1e-12);
        assert!((margin_floor(&logs, 0.4, 5) - rule(&logs, 0.4)).abs() < 1e-12);
    }

    /// The floor never exceeds the rule on any completion of the seeds
    /// still to come (else a remedy that holds could be given up), and it
    /// is attained: a completion on a fine grid comes within 1e-3 of it.
    #[test]
    fn the_floor_lies_below_every_passing_completion_and_is_reached() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
        let ln2 = crate::mc::score::THRESHOLD.ln();
        for _ in 0..400 {
            let m = rng.random_range(1..5usize);
            let logs: Vec<f64> = (0..m).map(|_| rng.random_range(-1.5..ln2)).collect();
            let rel_se = rng.random_range(0.0..0.3);
            let floor = margin_floor(&logs, rel_se, 5);
            // Random completions, each future ln-score at most ln 2.
            for _ in 0..50 {
                let mut all = logs.clone();
                all.extend((m..5).map(|_| rng.random_range(-3.0..ln2)));
                assert!(
                    floor <= rule(&all, rel_se),
                    "{logs:?} {rel_se}: {floor} above {}",
                    rule(&all, rel_se)
                );
            }
            // Equal completions on a grid: the least is the floor.
            let best = (0..=4000)
                .map(|k| -4.0 + (ln2 + 4.0) * k as f64 / 4000.0)
                .map(|t| {
                    let mut all = logs.clone();
                    all.resize(5, t);
                    rule(&all, rel_se)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                best - floor < 1e-3 && best >= floor,
                "{logs:?}: grid {best}, floor {floor}"
            );
        }
    }
}
