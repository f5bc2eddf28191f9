//! The one way a remedy is settled (method.md §5 "Confirmation"): every
//! remedy the advisor offers (a limit or margin, a combined plan, an array
//! size, the typical-value edge of "passes only if", a retuning) is
//! searched on the judge's best guesses (a table's interpolated scores
//! where it answers: milliseconds a step), [`checked`] on the verdicts a
//! report gives (searched again on them where its point fails them),
//! moved to the verdicts' own edge on a fixed ladder where the remedy is a
//! value along a line ([`edge_on_verdicts`]), then confirmed at seeds it
//! was not searched on and tightened until it holds ([`hold`], [`confirm`]);
//! the remedy carries its [`Confirmation`], which the reports print.

use super::judge::Judge;
use crate::mc::parameter::Parameter;
use crate::mc::point::{BiasPsdTuning, ErrorSds};

/// Resolution of the limits: bisection stops when hi/lo <= this (10 %,
/// the study's resolution of its limits), and the ratio of the ladder
/// [`edge_on_verdicts`] climbs.
/// method.md §4 (the limits' resolution).
pub const RESOLUTION: f64 = 1.1;

/// How many resolution steps a remedy is tightened by, at most, until it
/// holds at the confirmation seeds.
/// Engineering choice: with the steps growing after the fourth, twelve reach a factor of about 100
/// (method.md §5 "Confirmation").
pub const MAX_TIGHTEN: usize = 12;

/// The tightening of [`hold`]: each step a resolution step (10 %), growing
/// after the fourth (x1.1, x1.1, x1.1, x1.21, x1.33, ...), so that
/// [`MAX_TIGHTEN`] steps reach a factor of about 100. One per remedy: it
/// counts its steps.
#[derive(Default)]
pub struct Tighten(std::cell::Cell<i32>);

impl Tighten {
    /// `k` divided by the next step's factor.
    pub fn next(&self, k: f64) -> f64 {
        self.0.set(self.0.get() + 1);
        k / RESOLUTION.powi((self.0.get() - 3).max(1))
    }

    /// Whether the next step is the last [`hold`] takes.
    pub fn last_step_next(&self) -> bool {
        self.0.get() + 1 >= MAX_TIGHTEN as i32
    }
}

/// Passes on every profile by the judge's verdicts, the answers a report
/// gives (a fresh Monte Carlo wherever a table is unsure, in `--mode
/// auto`)?
pub fn verdicts_pass(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds) -> bool {
    on_every_profile(judge, profiles, &mut |p| judge.judge(p, sds).pass)
}

/// Whether `ok` holds on every profile. The answer is the same in any
/// order; the order only decides the points simulated. The profile that
/// failed such a test last is tried first (along a search it is mostly
/// the same one that binds), and the first failure ends it.
pub fn on_every_profile(judge: &dyn Judge, profiles: &[String], ok: &mut dyn FnMut(&str) -> bool) -> bool {
    let Some(mc) = judge.fresh() else {
        return profiles.iter().all(|p| ok(p));
    };
    for p in mc.binding_first(profiles) {
        if !ok(p) {
            mc.note_binding(p);
            return false;
        }
    }
    true
}

/// A judge whose search steps are its verdicts. A search steered by a
/// table's best guesses ends on an answer its verdict may not confirm
/// (near the edge, where the table is unsure); the search is then run
/// again on this, settled by the same answers a report gives.
pub struct Verdicts<'a>(pub &'a dyn Judge);

impl Judge for Verdicts<'_> {
    fn profiles(&self) -> Vec<String> {
        self.0.profiles()
    }
    fn judge(&self, profile: &str, sds: &ErrorSds) -> super::judge::Judgement {
        self.0.judge(profile, sds)
    }
    fn search(&self, profile: &str, sds: &ErrorSds) -> super::judge::Judgement {
        self.0.judge(profile, sds)
    }
    fn decide(&self, profile: &str, sds: &ErrorSds) -> super::judge::Judgement {
        self.0.decide(profile, sds)
    }
    fn search_ceiling(&self, profile: &str, sds: &ErrorSds, param: Parameter) -> Option<f64> {
        self.0.search_ceiling(profile, sds, param)
    }
    fn fresh(&self) -> Option<&super::judge::MonteCarloJudge> {
        self.0.fresh()
    }
    fn filter(&self) -> crate::sim::kf_terms::FilterVariant {
        self.0.filter()
    }
}

/// A remedy's search checked by the verdicts: `search` run on the judge
/// (its best guesses; second argument false); where its answer's `point`
/// fails the verdicts, or (with `again_if_none`) it found none, run again
/// on the verdicts themselves ([`Verdicts`]; second argument true).
pub fn checked<T>(
    judge: &dyn Judge,
    profiles: &[String],
    search: &dyn Fn(&dyn Judge, bool) -> Option<T>,
    point: &dyn Fn(&T) -> ErrorSds,
    again_if_none: bool,
) -> Option<T> {
    match search(judge, false) {
        Some(v) if verdicts_pass(judge, profiles, &point(&v)) => Some(v),
        None if !again_if_none => None,
        _ => search(&Verdicts(judge), true),
    }
}

/// The edge by the judge's verdicts from `k`, a value a search on best
/// guesses found (method.md §5: the table brackets, the verdicts decide,
/// so `--mode auto` and `--mode fresh` give the same remedy to the
/// search's resolution). `up` means a larger `k` is the better remedy (a
/// limit or margin: the largest value that passes; an array: the smallest,
/// with `up` false). The values tried are the rungs of a fixed ladder,
/// [`RESOLUTION`]^i, so that two searches from different starts that see
/// the same verdicts end on the same rung: from `k`'s rung the search
/// strides eight rungs (2.14x) until the verdicts turn or `ceiling` is
/// reached, then bisects the turn to adjacent rungs; None when no rung
/// passes within 12 strides the other way. With no Monte Carlo behind
/// the verdicts (`--mode table`), `k` as it is.
pub fn edge_on_verdicts(
    judge: &dyn Judge,
    profiles: &[String],
    k: f64,
    at: &dyn Fn(f64) -> ErrorSds,
    ceiling: f64,
    up: bool,
) -> Option<f64> {
    if judge.fresh().is_none() {
        return Some(k);
    }
    // The edge is searched on a fixed ladder, k = 1.1^i (RESOLUTION), the
    // same rungs whatever the start: where the verdicts agree, auto and
    // fresh (which start from different brackets) end on the same rung.
    let rung = |i: i64| RESOLUTION.powf(i as f64);
    let beyond = |i: i64| if up { rung(i) > ceiling } else { rung(i) < ceiling };
    // A rung past the ceiling counts as failing (the ceiling is tried
    // itself first).
    let pass = |i: i64| !beyond(i) && verdicts_pass(judge, profiles, &at(rung(i)));
    let toward: i64 = if up { 1 } else { -1 };
    // Eight rungs at a stride: a factor of 2.14. Engineering choice
    // (method.md §5): from a best guess the verdicts' edge is bracketed
    // in a stride or two.
    const STRIDE: i64 = 8;
    let i0 = (k.ln() / RESOLUTION.ln()).round() as i64;
    let (mut good, mut bad) = if pass(i0) {
        let mut good = i0;
        loop {
            let next = good + toward * STRIDE;
            if beyond(next) {
                if verdicts_pass(judge, profiles, &at(ceiling)) {
                    return Some(ceiling);
                }
                break (good, next);
            }
            if !pass(next) {
                break (good, next);
            }
            good = next;
        }
    } else {
        let mut bad = i0;
        let mut found = None;
        for _ in 0..12 {
            let next = bad - toward * STRIDE;
            if pass(next) {
                found = Some(next);
                break;
            }
            bad = next;
        }
        (found?, bad)
    };
    while (bad - good).abs() > 1 {
        let mid = (good + bad).div_euclid(2);
        if pass(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    let good = rung(good);
    Some(good)
}

/// The interval in which the pass/fail edge along a line of points lies
/// (95 %), from the verdicts at two adjacent points of it: `x_pass`,
/// which passes every profile, and `x_fail`, which fails one (method.md §5
/// "Edges"). On the profile that turns (the one scoring worst at
/// `x_fail`), ln(score) is taken as linear in ln(x) between the two; the
/// edge is where that line crosses ln 2, and its interval where the line
/// moved by the score's own interval (each end's ln half-width, averaged
/// over the two points) crosses it, cut to the two points themselves: the
/// edge lies between the passing and the failing point measured, and an
/// interval reaching past either would reach a value whose verdict is
/// known. None where a run diverged at either point, the scores do not
/// rise towards `x_fail`, or either has no interval ([`edge_interval_why`]
/// says which).
pub fn edge_interval(
    judge: &dyn Judge,
    profiles: &[String],
    x_pass: f64,
    x_fail: f64,
    at: &dyn Fn(f64) -> ErrorSds,
) -> Option<Edge> {
    edge_interval_why(judge, profiles, x_pass, x_fail, at).ok()
}

/// [`edge_interval`], or why there is none, in words for the reports.
pub fn edge_interval_why(
    judge: &dyn Judge,
    profiles: &[String],
    x_pass: f64,
    x_fail: f64,
    at: &dyn Fn(f64) -> ErrorSds,
) -> Result<Edge, &'static str> {
    if !(x_pass > 0.0 && x_fail > 0.0) || x_pass == x_fail {
        return Err("no rung beside it to bracket the edge");
    }
    let (pass_sds, fail_sds) = (at(x_pass), at(x_fail));
    if !verdicts_pass(judge, profiles, &pass_sds) {
        return Err(
            "the value found fails the verdict at --runs runs (it passes only grown to more): the edge lies at it",
        );
    }
    let (jp, jf) = profiles
        .iter()
        .map(|p| (judge.judge(p, &pass_sds), judge.judge(p, &fail_sds)))
        .filter(|(_, f)| !f.pass)
        .max_by(|a, b| a.1.score.total_cmp(&b.1.score))
        .ok_or("the next rung passes too")?;
    if jf.diverged_runs > 0 {
        return Err("the next rung ends in diverged runs: the edge lies between the two, its interval unknown");
    }
    if jp.diverged_runs > 0 {
        return Err("runs diverged at its own rung: the edge's interval unknown");
    }
    let (lp, lf) = (jp.score.ln(), jf.score.ln());
    let (Some(ip), Some(if_)) = (jp.interval, jf.interval) else {
        return Err("no score interval at its rungs");
    };
    if !lp.is_finite() || !lf.is_finite() || lf <= lp {
        return Err("the score does not rise towards the failing rung");
    }
    // ln half-widths of the score's interval, above and below.
    let w_hi = 0.5 * ((ip.1 / jp.score).ln() + (if_.1 / jf.score).ln());
    let w_lo = 0.5 * ((jp.score / ip.0.max(f64::MIN_POSITIVE)).ln() + (jf.score / if_.0.max(f64::MIN_POSITIVE)).ln());
    let (up, uf) = (x_pass.ln(), x_fail.ln());
    let crossing = |target: f64| (up + (target - lp) * (uf - up) / (lf - lp)).exp();
    let ln2 = crate::mc::score::THRESHOLD.ln();
    let (a, b) = (crossing(ln2 - w_hi), crossing(ln2 + w_lo));
    // Cut to the bracket measured: between the passing and failing point.
    let (lo_x, hi_x) = (x_pass.min(x_fail), x_pass.max(x_fail));
    let clamp = |x: f64| x.clamp(lo_x, hi_x);
    let edge = Edge {
        lo: clamp(a.min(b)),
        at: clamp(crossing(ln2)),
        hi: clamp(a.max(b)),
    };
    if edge.lo.is_finite() && edge.hi.is_finite() {
        Ok(edge)
    } else {
        Err("no score interval at its rungs")
    }
}

/// Where a pass/fail edge lies along a line of points: its estimate `at`
/// and 95 % interval `lo`..`hi` ([`edge_interval`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    pub lo: f64,
    pub at: f64,
    pub hi: f64,
}

impl Edge {
    /// The interval, scaled by `k` (into a display unit).
    pub fn scaled(self, k: f64) -> (f64, f64) {
        (k * self.lo, k * self.hi)
    }
}

/// A remedy that holds: the first value of `k` (from `k0`, then each
/// `step`) at which the point `at(k)` passes every profile by the judge's
/// verdicts and at the confirmation seeds ([`confirm`]).
/// With no Monte Carlo to confirm with (`--mode table`) `k0` comes back
/// unconfirmed. When no step within [`MAX_TIGHTEN`] holds: the last
/// confirmation that failed (None if no step passed the verdicts).
pub fn hold(
    judge: &dyn Judge,
    profiles: &[String],
    k0: f64,
    at: &dyn Fn(f64) -> ErrorSds,
    step: &dyn Fn(f64) -> Option<f64>,
) -> Result<(f64, Confirmation), Option<Confirmation>> {
    if judge.fresh().is_none() {
        return Ok((k0, Confirmation::Unconfirmed));
    }
    let mut k = k0;
    let mut last = None;
    for _ in 0..=MAX_TIGHTEN {
        let point = at(k);
        if verdicts_pass(judge, profiles, &point) {
            let c = confirm(judge, profiles, &point, None);
            if c.holds() {
                return Ok((k, c));
            }
            last = Some(c);
        }
        k = step(k).ok_or(last.clone())?;
    }
    Err(last)
}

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
