//! A sensor (or array) judged on every profile, with its advice: the
//! advisor's answer as a value, rendered by the command line's reports.

use super::cost::Phase;
use super::judge::{Judge, Judgement, enter};
use super::plan::{CALIBRATABLE, PLAN_SCORE, PlanOutcome, PlanStep, monte_carlo_or, plan_point, plan_remedy};
use super::search::{
    ArraySearch, Parameter, Verdicts, advise_array, checked_array_needed_with_edge, passes_all, worst_score,
};
pub use super::sensor_report::{FilterRemedy, Scope, SensorReport, TypicalOutcome, TypicalRetuning};
use crate::datasheet::Datasheet;
use crate::mc::point::ErrorSds;

/// Bisection steps on the favourable-to-typical span (a consumer gyro's
/// scale factor spans 0.03 % to 0.5 %, a factor 17: five steps resolve it
/// to 9 %, the limits' resolution).
/// method.md §4 "Figures left out" (the limits' resolution).
const TYPICAL_STEPS: usize = 5;

/// Judge `sheet` at each array size in `sizes` (with its advice), then the
/// smallest array that passes, searched once for the sensor from size 1
/// up, reusing the verdicts at the sizes asked. `each` is told of every
/// stage (for progress reporting).
pub fn evaluate_sizes(
    judge: &dyn Judge,
    sheet: &Datasheet,
    sizes: &[u32],
    scope: Scope,
    each: &dyn Fn(&str),
) -> Vec<SensorReport> {
    let mut reports: Vec<SensorReport> = sizes
        .iter()
        .map(|&n| {
            each(&format!("{} (array of {n})", sheet.name));
            evaluate(judge, sheet, n, scope)
        })
        .collect();
    if scope == Scope::VerdictsOnly {
        return reports;
    }
    each(&format!("{} (smallest passing array)", sheet.name));
    // Searched the same way whatever sizes were asked: the asked sizes'
    // verdicts are not used as its steps.
    enter(judge, Phase::Array);
    let needed = checked_array_needed_with_edge(judge, &judge.profiles(), &sheet.sds, &[]);
    // And with the missing figures at their typical values, when known.
    enter(judge, Phase::TypicalArray);
    let typical_needed = sheet
        .typical_sds()
        .map(|typical| checked_array_needed_with_edge(judge, &judge.profiles(), &typical, &[]));
    type Found = (
        Option<u32>,
        Option<super::remedy::Confirmation>,
        Option<(f64, f64)>,
        Option<(u32, Option<super::remedy::Confirmation>)>,
    );
    let split = |found: &ArraySearch| -> Found {
        match found {
            ArraySearch::Held(n, c, e) => (Some(*n), Some(c.clone()), e.map(|e| e.scaled(1.0)), None),
            ArraySearch::Unconfirmed(n, last) => (None, None, None, Some((*n, last.clone()))),
            ArraySearch::NonePasses => (None, None, None, None),
        }
    };
    for r in &mut reports {
        (r.array_needed, r.array_confirmation, r.array_edge, r.array_unconfirmed) = split(&needed);
        if let (Some(t), Some(found)) = (&mut r.typical, &typical_needed) {
            (t.array_needed, t.array_confirmation, t.array_edge, t.array_unconfirmed) = split(found);
        }
    }
    reports
}

/// The verdict with the missing figures at their typical values, and
/// where a pass at the favourable ones turns into a fail.
/// `pass`: the verdict as given with its own tuning; `headline`: with a
/// retuning too. A retuning at typical values is searched only where the
/// headline as given is a pass (elsewhere the sensor fails either way).
fn typical_outcome(
    judge: &dyn Judge,
    sheet: &Datasheet,
    n: u32,
    pass: bool,
    headline: bool,
    scope: Scope,
) -> Option<TypicalOutcome> {
    let typical = sheet.typical_sds()?.array(n);
    let profiles = judge.profiles();
    enter(judge, Phase::Typical);
    let results: Vec<(String, Judgement)> = profiles
        .iter()
        .map(|p| (p.clone(), judge.decide(p, &typical)))
        .collect();
    let own_passes = results.iter().all(|(_, j)| j.pass);
    // Its own tuning failing there: the first remedy, a retuning, found
    // as for the figures as given and judged at those too.
    let retuning = (!own_passes && headline)
        .then(|| super::retune::find_retuning(judge, &profiles, &typical, &[]))
        .flatten()
        .and_then(|retuning| {
            let mc = judge.fresh()?;
            let given = sheet.sds.array(n);
            let at_given: Vec<(String, Judgement)> = profiles
                .iter()
                .map(|p| (p.clone(), mc.judge_with(p, &given, &retuning.tuning, mc.seed).0))
                .collect();
            // Relied on at the figures as given too: confirmed there as
            // every remedy is.
            let given_confirmation = at_given
                .iter()
                .all(|(_, j)| j.pass)
                .then(|| super::retune::confirm(judge, &profiles, &given, Some(&retuning.tuning)));
            Some(TypicalRetuning {
                retuning,
                at_given,
                given_confirmation,
            })
        });
    // Where its own tuning fails there, the figures left out it passes
    // with: the alternative to a retuning as to a plan ("without that
    // retuning, it passes only if ...").
    let pass_only_if = (pass && !own_passes && scope == Scope::Full).then(|| {
        // Bisected on the verdicts where a Monte Carlo stands behind them
        // (method.md §5: on the table's best guesses, auto's edges lay up
        // to 3x from fresh's: ICM-42688-P, LSM6DSOX), else on the table's.
        let verdicts = super::search::Verdicts(judge);
        let steps: &dyn Judge = if judge.fresh().is_some() { &verdicts } else { judge };
        let passes = |s: &ErrorSds| passes_all(steps, &profiles, s);
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..TYPICAL_STEPS {
            let mid = 0.5 * (lo + hi);
            if passes(&sheet.sds_with_missing(mid).array(n)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        // Where the edge lies between the last pass and the last fail: the
        // step t is a log-space fraction, so x = e^t is the line's value.
        let at_x = |x: f64| sheet.sds_with_missing(x.ln()).array(n);
        let edge = super::remedy::edge_interval(steps, &profiles, lo.exp(), hi.exp(), &at_x)
            .map(|e| (e.lo.ln().clamp(0.0, 1.0), e.hi.ln().clamp(0.0, 1.0)));
        // Confirmed at other seeds, stepped back towards the favourable
        // figures until it holds.
        let step = |t: f64| (t > 0.0).then_some((t - 1.0 / 32.0).max(0.0));
        let held = super::search::hold(judge, &profiles, lo, &|t| sheet.sds_with_missing(t).array(n), &step);
        let (lo, confirmation) = match held {
            Ok((t, c)) => (t, Some(c)),
            Err(last) => (0.0, last),
        };
        let edges = sheet
            .missing
            .iter()
            .filter(|m| m.typical != m.favourable)
            .map(|m| (*m, sheet.missing_at(m, lo)))
            .collect();
        (edges, (confirmation, edge))
    });
    let (pass_only_if, found) = pass_only_if.unzip();
    let (pass_only_if_confirmation, pass_only_if_edge) = found.unzip();
    let (pass_only_if_confirmation, pass_only_if_edge) =
        (pass_only_if_confirmation.flatten(), pass_only_if_edge.flatten());
    Some(TypicalOutcome {
        results,
        pass_only_if,
        pass_only_if_confirmation,
        pass_only_if_edge,
        array_needed: None,
        array_confirmation: None,
        array_edge: None,
        array_unconfirmed: None,
        plan: None,
        plan_score: None,
        plan_interval: None,
        plan_edge: None,
        plan_confirmation: None,
        retuning,
    })
}

/// Judge `sheet` at array size `n` and work out the advice (without
/// `array_needed`, which [`evaluate_sizes`] adds).
pub fn evaluate(judge: &dyn Judge, sheet: &Datasheet, n: u32, scope: Scope) -> SensorReport {
    let profiles = judge.profiles();
    let sds = sheet.sds.array(n);
    // The report's own verdicts: grown by more runs where they straddle 2.
    enter(judge, Phase::Verdicts);
    let results: Vec<(String, Judgement)> = profiles.iter().map(|p| (p.clone(), judge.decide(p, &sds))).collect();
    let pass = results.iter().all(|(_, j)| j.pass);
    // A failing sensor: first the remedy that costs no hardware. An array
    // tries its single sensor's biases first.
    enter(judge, Phase::Retuning);
    let retuning = (!pass)
        .then(|| {
            let single = (n > 1).then_some((sheet.sds.accel_bias, sheet.sds.gyro_bias));
            super::retune::find_retuning(judge, &profiles, &sds, single.as_slice())
        })
        .flatten();
    let headline = pass || retuning.as_ref().is_some_and(super::retune::Retuning::pass);
    let typical = typical_outcome(judge, sheet, n, pass, headline, scope);
    if scope == Scope::VerdictsOnly {
        return SensorReport {
            sheet: sheet.clone(),
            array: n,
            results,
            advice: Vec::new(),
            array_needed: None,
            array_confirmation: None,
            array_edge: None,
            array_unconfirmed: None,
            plan: None,
            plan_score: None,
            plan_interval: None,
            plan_edge: None,
            plan_confirmation: None,
            typical,
            retuning,
            filter: judge.filter(),
            filters: Vec::new(),
        };
    }
    // Limits must hold on every profile. A failing sensor's are searched on
    // its failing profiles first (fewer points), then checked on all.
    let binding: Vec<String> = if pass {
        profiles.clone()
    } else {
        results
            .iter()
            .filter(|(_, j)| !j.pass)
            .map(|(p, _)| p.clone())
            .collect()
    };
    let mut advice = advise_array(judge, &binding, &sds, pass, n);
    // The limits of a failing sensor were searched on its failing profiles
    // only. The score need not fall as an error shrinks, so each limit is
    // checked on every profile, and where one fails there, all are searched
    // again on every profile.
    let holds_everywhere = |k: f64, p: Parameter| passes_all(judge, &profiles, &p.scaled(&sds, k));
    enter(judge, Phase::Everywhere);
    if binding.len() < profiles.len()
        && advice
            .iter()
            .any(|a| a.factor.is_some_and(|f| !holds_everywhere(1.0 / f, a.parameter)))
    {
        advice = advise_array(judge, &profiles, &sds, pass, n);
    }
    // When no single calibratable parameter rescues a failing sensor: a
    // combined plan (a noise limit is no remedy by calibration, so it does
    // not stand in for one).
    let calibration_suffices = advice
        .iter()
        .any(|a| a.limit.is_some() && CALIBRATABLE.contains(&a.parameter));
    enter(judge, Phase::Plan);
    let (plan, plan_score, plan_confirmation) = if pass || calibration_suffices {
        (None, None, None)
    } else {
        plan_remedy(judge, &profiles, &binding, &sds)
    };
    // Where it fails at typical values: the plan there (set last, to try
    // the plan as given first).
    let mut typical = typical;
    if let Some(t) = typical.as_mut().filter(|t| !t.headline_pass()) {
        let at = sheet.typical_sds().unwrap_or(sheet.sds).array(n);
        enter(judge, Phase::TypicalPlan);
        (t.plan, t.plan_score, t.plan_confirmation) = typical_plan(judge, &profiles, t, &at, plan.as_deref());
        t.plan_interval = plan_interval(judge, &profiles, &at, t.plan.as_deref(), t.plan_score);
        t.plan_edge = t.plan.as_deref().and_then(|p| plan_edge(judge, &profiles, &at, p));
    }
    enter(judge, Phase::Plan);
    let plan_interval = plan_interval(judge, &profiles, &sds, plan.as_deref(), plan_score);
    let plan_edge = plan.as_deref().and_then(|p| plan_edge(judge, &profiles, &sds, p));
    SensorReport {
        sheet: sheet.clone(),
        array: n,
        results,
        advice,
        array_needed: None,
        array_confirmation: None,
        array_edge: None,
        array_unconfirmed: None,
        plan,
        plan_score,
        plan_interval,
        plan_edge,
        plan_confirmation,
        typical,
        retuning,
        filter: judge.filter(),
        filters: Vec::new(),
    }
}

/// Where a plan's pass/fail edge lies along its own line: every target it
/// sets (the parameters it reduces) times a common m, m = 1 the plan
/// itself, up to the m at which the first reduced figure is back at its
/// datasheet value. The verdicts' edge on the 1.1^i ladder of m
/// ([`super::remedy::edge_on_verdicts`]) and its 95 % interval
/// ([`super::remedy::edge_interval`]), as multipliers of the targets. None
/// where the plan passes up to that m, or no interval is known there.
fn plan_edge(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds, plan: &[PlanStep]) -> Option<(f64, f64)> {
    let mc = monte_carlo_or(judge);
    let reduced: Vec<&PlanStep> = plan.iter().filter(|s| s.factor > 1.0 + 1e-9).collect();
    let ceiling = reduced.iter().map(|s| s.factor).fold(f64::INFINITY, f64::min);
    if !ceiling.is_finite() {
        return None;
    }
    let at = |m: f64| {
        reduced
            .iter()
            .fold(*sds, |s, step| step.parameter.scaled(&s, m / step.factor))
    };
    let m = super::remedy::edge_on_verdicts(mc, profiles, 1.0, &at, ceiling, true)?;
    if m >= ceiling {
        return None;
    }
    super::remedy::edge_interval(mc, profiles, m, m * super::remedy::RESOLUTION, &at).map(|e| (e.lo, e.hi))
}

/// The 95 % interval of a plan's score: that of the profile scoring
/// worst at the plan's point (the verdicts its score came from), where
/// that profile's score is the plan's.
fn plan_interval(
    judge: &dyn Judge,
    profiles: &[String],
    sds: &ErrorSds,
    plan: Option<&[PlanStep]>,
    score: Option<f64>,
) -> Option<(f64, f64)> {
    let point = plan_point(sds, plan?);
    let mc = monte_carlo_or(judge);
    let worst = profiles
        .iter()
        .map(|p| mc.judge(p, &point))
        .max_by(|a, b| a.score.total_cmp(&b.score))?;
    (Some(worst.score) == score).then_some(worst.interval).flatten()
}

/// The combined pre-calibration at typical values (`typical`, the SDs
/// there): the plan as given, its reductions applied there, where it
/// passes with margin and holds (one plan for both, and ten points
/// instead of a search); else one searched there.
fn typical_plan(
    judge: &dyn Judge,
    profiles: &[String],
    t: &TypicalOutcome,
    typical: &ErrorSds,
    given: Option<&[PlanStep]>,
) -> PlanOutcome {
    if let Some(given) = given {
        let steps: Vec<PlanStep> = given
            .iter()
            .map(|s| {
                let current = s.parameter.value(typical) * s.parameter.unit().1;
                PlanStep {
                    current,
                    target: current / s.factor,
                    ..s.clone()
                }
            })
            .collect();
        let mc = monte_carlo_or(judge);
        let point = plan_point(typical, &steps);
        let score = worst_score(&Verdicts(mc), profiles, &point);
        if score <= PLAN_SCORE
            && let Ok((_, c)) = super::search::hold(mc, profiles, 1.0, &|_| point, &|_| None)
        {
            return (Some(steps), Some(score), Some(c));
        }
    }
    let failing: Vec<String> = t
        .results
        .iter()
        .filter(|(_, j)| !j.pass)
        .map(|(p, _)| p.clone())
        .collect();
    plan_remedy(judge, profiles, &failing, typical)
}
