//! The combined pre-calibration plan (method.md §5 "Combined plan"): for
//! a sensor no single parameter rescues, every calibratable error reduced
//! together and then each relaxed back as far as the margin allows;
//! searched on the failing profiles, checked on the verdicts and confirmed
//! at other seeds as every remedy is ([`super::remedy`]), each reduction
//! deepened until it holds.

use super::judge::Judge;
use super::remedy::Verdicts;
use super::search::{MIN_FACTOR, Parameter, RESOLUTION, worst_score};
use crate::mc::point::ErrorSds;

/// The parameters pre-calibration can reduce, cheapest remedy first.
pub const CALIBRATABLE: [Parameter; 5] = [
    Parameter::GyroBias,
    Parameter::AccelBias,
    Parameter::AccelHigherOrder,
    Parameter::GyroGSensitivity,
    Parameter::GyroHigherOrder,
];

/// Number of calibratable parameters.
const NC: usize = CALIBRATABLE.len();

/// One step of a combined plan: bring `parameter` from `current` to
/// `target` (display units).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanStep {
    pub parameter: Parameter,
    pub current: f64,
    pub target: f64,
    /// current / target (1 when this parameter needs no pre-calibration).
    pub factor: f64,
}

/// `sds` with each calibratable parameter i multiplied by `k[i]`.
fn scaled_all(sds: &ErrorSds, k: &[f64; NC]) -> ErrorSds {
    CALIBRATABLE.iter().zip(k).fold(*sds, |s, (p, &ki)| p.scaled(&s, ki))
}

/// A combined plan leaves this much room below the pass line (score 2):
/// every profile must score at most this at the plan's point, so that the
/// plan survives another seed (scores move by a few percent between seeds
/// at 100 runs; a plan at the edge failed on another seed about half the
/// time).
/// method.md §5 "Combined plan".
pub const PLAN_SCORE: f64 = 1.8;

/// The point a plan leads to: `sds` with each step's parameter divided by
/// its factor.
pub fn plan_point(sds: &ErrorSds, plan: &[PlanStep]) -> ErrorSds {
    plan.iter()
        .fold(*sds, |s, step| step.parameter.scaled(&s, 1.0 / step.factor))
}

/// A combined pre-calibration plan for a sensor that no single parameter
/// can rescue, with margin: every profile scores at most [`PLAN_SCORE`] at
/// its point. First the common factor by which all calibratable errors
/// (biases and higher-order) must shrink together; then each parameter
/// relaxed back towards its datasheet value as far as the margin allows,
/// those whose full relaxation from the common point costs least score
/// first (they buy least); last, any step whose undoing keeps the margin
/// is dropped (factor 1), so the plan is minimal.
/// None when even a 1e-4 common factor does not reach the margin (the
/// noise alone fails: a quieter sensor or an array is needed).
pub fn combined_plan(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds) -> Option<Vec<PlanStep>> {
    let score = |k: &[f64; NC]| worst_score(judge, profiles, &scaled_all(sds, k));
    let ok = |k: &[f64; NC]| super::search::all_at_most(judge, profiles, &scaled_all(sds, k), PLAN_SCORE);
    // Common factor c: the largest of 0.1, 0.01, ... [`MIN_FACTOR`] that
    // passes, then bisected to RESOLUTION. Not "smallest first": passing
    // is not monotone in c at the smallest biases (the filter's bias
    // random walks shrink with them), so 1e-4 may fail where 0.01 passes.
    let mut hi = 1.0;
    let mut lo = None;
    for e in 1..=(-MIN_FACTOR.log10()).round() as i32 {
        let probe = 10f64.powi(-e);
        if ok(&[probe; NC]) {
            lo = Some(probe);
            break;
        }
        hi = probe;
    }
    let mut lo = lo?;
    while hi / lo > RESOLUTION {
        let mid = (lo * hi).sqrt();
        if ok(&[mid; NC]) { lo = mid } else { hi = mid }
    }
    let mut k = [lo; NC];
    // What undoing each reduction alone costs at the common point; the
    // cheapest to undo is relaxed first (ties: the dearer remedy first).
    let harm: Vec<f64> = (0..NC)
        .map(|i| {
            let mut trial = k;
            trial[i] = 1.0;
            score(&trial)
        })
        .collect();
    let mut order: [usize; NC] = std::array::from_fn(|i| NC - 1 - i);
    order.sort_by(|&a, &b| harm[a].total_cmp(&harm[b]));
    for i in order {
        let (mut a, mut b) = (k[i], 1.0);
        let mut trial = k;
        trial[i] = 1.0;
        if ok(&trial) {
            k[i] = 1.0;
            continue;
        }
        while b / a > RESOLUTION {
            let mid = (a * b).sqrt();
            trial[i] = mid;
            if ok(&trial) { a = mid } else { b = mid }
        }
        k[i] = a;
    }
    // Minimal: a step whose undoing keeps every profile within the margin
    // is not asked for (the dearest remedies tried first). The margin
    // holds after this: every step kept, and the plan's point, is `ok`.
    for i in (0..NC).rev() {
        if k[i] < 1.0 {
            let mut trial = k;
            trial[i] = 1.0;
            if ok(&trial) {
                k = trial;
            }
        }
    }
    Some(
        CALIBRATABLE
            .iter()
            .zip(k)
            .map(|(&p, ki)| {
                let current = p.value(sds) * p.unit().1;
                PlanStep {
                    parameter: p,
                    current,
                    target: current * ki,
                    factor: 1.0 / ki,
                }
            })
            .collect(),
    )
}

/// A combined plan as searched: its steps, its worst score, how it was
/// confirmed (all None where none was searched; steps None and a
/// confirmation where none holds).
pub(super) type PlanOutcome = (Option<Vec<PlanStep>>, Option<f64>, Option<super::retune::Confirmation>);

/// The judge's fresh Monte Carlo where it has one (`--mode auto`), else
/// the judge itself (`--mode table`).
pub(super) fn monte_carlo_or(judge: &dyn Judge) -> &dyn Judge {
    match judge.fresh() {
        Some(f) => f,
        None => judge,
    }
}

/// The combined pre-calibration plan for a sensor that fails: searched on
/// its failing profiles (`binding`), its margin checked on every one, then
/// confirmed at other seeds (every reduction deepened until it holds).
/// (plan, worst score at its point, how it was confirmed); no plan where
/// none passes or none holds.
pub(super) fn plan_remedy(judge: &dyn Judge, profiles: &[String], binding: &[String], sds: &ErrorSds) -> PlanOutcome {
    // A plan (method.md §5) moves every calibratable error at once, far
    // from any point the table is sure of, and a plan steered by its
    // best guesses differed from the Monte Carlo's (the MPU-9150's
    // failed to confirm where the Monte Carlo's held). Where a Monte
    // Carlo is at hand (`--mode auto`), the plan is searched on it, so
    // both modes offer the same plan; `--mode table` keeps the table's.
    let judge = monte_carlo_or(judge);
    // Searched on the failing profiles; its margin checked on every one
    // (and the plan searched again on all if one misses it), as the
    // limits. The plan's point as the report judges it: a plan steered by
    // a table's best guesses that the verdicts do not pass is searched
    // again on them, on every profile.
    let search = |j: &dyn Judge, again: bool| {
        let on = if again { profiles } else { binding };
        let mut plan = combined_plan(j, on, sds);
        let mut score = plan.as_ref().map(|p| worst_score(j, profiles, &plan_point(sds, p)));
        if !again && binding.len() < profiles.len() && score.is_some_and(|s| s > PLAN_SCORE) {
            plan = combined_plan(j, profiles, sds);
            score = plan.as_ref().map(|p| worst_score(j, profiles, &plan_point(sds, p)));
        }
        plan.map(|p| (p, score))
    };
    let (mut plan, score) =
        super::remedy::checked(judge, profiles, &search, &|(p, _)| plan_point(sds, p), false).unzip();
    let mut score = score.flatten();
    // Confirmed at other seeds: every reduction asked for deepened a
    // resolution step at a time until the plan holds there.
    let mut confirmation = None;
    if let Some(p) = plan.clone() {
        // Steps as the limits' (down to 1/1000 of the plan's factors).
        let tighten = super::remedy::Tighten::default();
        let deepen = |f: f64| (f > 1e-3).then(|| tighten.next(f));
        match super::search::hold(judge, profiles, 1.0, &|f| plan_point(sds, &deepened(&p, f)), &deepen) {
            Ok((f, c)) => {
                let q = deepened(&p, f);
                if f < 1.0 {
                    score = Some(worst_score(&Verdicts(judge), profiles, &plan_point(sds, &q)));
                }
                plan = Some(q);
                confirmation = Some(c);
            }
            Err(last) => {
                // No plan offered: none holds. Why, for the report.
                plan = None;
                score = None;
                confirmation = last;
            }
        }
    }
    (plan, score, confirmation)
}

/// `plan` with every reduction it asks for deepened by `f` (<= 1): the
/// targets of the steps with a factor above 1 multiplied by `f`.
fn deepened(plan: &[PlanStep], f: f64) -> Vec<PlanStep> {
    plan.iter()
        .map(|s| {
            if s.factor > 1.0 {
                PlanStep {
                    target: s.target * f,
                    factor: s.factor / f,
                    ..s.clone()
                }
            } else {
                s.clone()
            }
        })
        .collect()
}
