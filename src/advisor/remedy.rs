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

pub use super::confirm::{CONFIRM_SEEDS, Confirmation, MARGIN_SPREADS, confirm, confirm_seeds, margin_floor};
use super::judge::Judge;
use crate::mc::parameter::Parameter;
use crate::mc::point::ErrorSds;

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
