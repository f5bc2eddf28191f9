//! Runs that adapt (method.md §2 "Runs that adapt"): a point far from the
//! pass line is decided before its full count of runs, and a verdict whose
//! 95 % interval straddles 2 is grown by more runs until the interval
//! clears 2 or a budget is spent.
//!
//! - **Early stop.** At each of [`EARLY_LOOKS`] below the point's runs
//!   the tally is scored; a run diverged already decides a fail (the full
//!   count keeps it), and a score whose ln lies more than [`EARLY_Z`]
//!   relative standard errors from ln 2 decides its side.
//! - **Growth.** With `max_runs` above the point's runs, a verdict whose
//!   interval ([`crate::mc::score::score_interval`]) holds 2 is grown to
//!   twice its runs (then again, up to `max_runs`); still straddling
//!   there, it is [`Decision::Undecided`].
//!
//! The added runs are the next run indices at the same seed: every run's
//! streams depend on (seed, run index) alone (method.md §2
//! "Reproducibility"), so they are as independent as another seed's, and
//! the score at N runs is the same however they were reached
//! ([`crate::mc::tally`]).

use crate::mc::montecarlo::{PointResult, PointSpec, PreparedProfile, extend, result};
use crate::mc::score::{THRESHOLD, interval_side, score_interval};
use crate::mc::tally::Tally;

/// Where a point may stop early: after 16, 32 and 64 runs (one, two and
/// four lockstep groups of 16; fixed counts, so the answer does not depend
/// on threads). Measured (`examples/early_stop`, docs/early-stop.txt):
/// of 1088 points, 260 of them scoring 1.2-3.5 at 100 runs, 931 stop
/// early with [`EARLY_Z`], none on the other side of 2 from its 100-run
/// verdict, and the mean runs fall from 100 to 33 (looks at 32 and 64
/// only: 44).
/// method.md §2 "Runs that adapt".
pub const EARLY_LOOKS: [usize; 3] = [16, 32, 64];

/// How far from 2, in relative standard errors of the score, a point must
/// lie to stop early. method.md §2 "Runs that adapt" (docs/early-stop.txt:
/// at 2.5 no early decision was wrong either; 4 keeps the margin, and
/// exceeds the 3 spreads of a confirmation's margin, so a point stopped
/// early as a pass always has the margin a confirmation asks for).
pub const EARLY_Z: f64 = 4.0;

/// How many runs a point gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Schedule {
    /// The point's runs: what a verdict at full count uses (`--runs`).
    pub runs: usize,
    /// Stop before `runs` where the verdict is clear ([`EARLY_LOOKS`]).
    pub early: bool,
    /// Grow a verdict that straddles 2 up to this many runs (`--max-runs`;
    /// `runs` or less: never grow).
    pub max_runs: usize,
}

impl Schedule {
    /// Exactly `runs` runs.
    pub fn fixed(runs: usize) -> Schedule {
        Schedule {
            runs,
            early: false,
            max_runs: runs,
        }
    }
}

/// A verdict after its runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decision {
    Pass,
    Fail,
    /// The score's 95 % interval still holds 2 at the most runs allowed.
    Undecided,
}

impl Decision {
    pub fn name(self) -> &'static str {
        match self {
            Decision::Pass => "pass",
            Decision::Fail => "fail",
            Decision::Undecided => "undecided",
        }
    }
}

/// A point's verdict after the runs its [`Schedule`] gave it.
#[derive(Clone, Debug)]
pub struct Scheduled {
    pub result: PointResult,
    pub decision: Decision,
    /// Stopped at an early look (fewer runs than the schedule's).
    pub early: bool,
    /// Where it grew: the result at the schedule's runs before growing
    /// (the answer of the same schedule without growth).
    pub at_runs: Option<PointResult>,
}

/// The side of 2 a look decides early, if it does: a diverged run decides
/// a fail; else a score more than [`EARLY_Z`] relative standard errors from 2
/// (in ln) whose reported 95 % interval lies on the same side decides its
/// side (a verdict never reads decided beside an interval that holds 2:
/// a few wild runs can put a score far from 2 in ln with an interval
/// reaching below it).
pub fn early_side(r: &PointResult) -> Option<bool> {
    if r.diverged_runs > 0 {
        return Some(false);
    }
    let se = r.score_se.filter(|s| s.is_finite() && *s > 0.0)?;
    let side = ((r.score / THRESHOLD).ln().abs() > EARLY_Z * se / r.score).then_some(r.score <= THRESHOLD)?;
    (interval_side(score_interval(r.score, r.score_se)?) == Some(side)).then_some(side)
}

/// The side of 2 a full-count verdict is sure of: a diverged run decides a
/// fail; else the side of 2 its 95 % interval lies on (None: it holds 2,
/// or has no interval).
pub fn sure_side(r: &PointResult) -> Option<bool> {
    if r.diverged_runs > 0 {
        return Some(false);
    }
    interval_side(score_interval(r.score, r.score_se)?)
}

/// Run a point by `schedule` (its runs from the schedule; `spec.runs` is
/// not read).
pub fn run_scheduled(prep: &PreparedProfile, spec: &PointSpec, schedule: &Schedule) -> Scheduled {
    run_scheduled_from(prep, spec, schedule, Tally::new(prep.filter_epochs())).0
}

/// Whether a point by `schedule` may run on from `start`, its own first
/// runs: only without early looks (a look before `start`'s runs could
/// have stopped it) and within the schedule's count.
pub fn can_run_on(schedule: &Schedule, start: &Tally) -> bool {
    !schedule.early && start.runs() <= schedule.runs
}

/// [`run_scheduled`] from `start`, the same point's first runs at the
/// same seed, and the tally it ends with. Without early looks the answer
/// is the one from no runs: every run's streams depend on (seed, run
/// index) alone and the tally sums its runs in run order, whatever
/// reached them. With early looks `start` is not used (a look before its
/// runs could have stopped the point).
pub fn run_scheduled_from(
    prep: &PreparedProfile,
    spec: &PointSpec,
    schedule: &Schedule,
    start: Tally,
) -> (Scheduled, Tally) {
    let mut tally = if can_run_on(schedule, &start) {
        start
    } else {
        Tally::new(prep.filter_epochs())
    };
    let spec = PointSpec {
        runs: schedule.runs,
        ..*spec
    };
    if schedule.early {
        for look in EARLY_LOOKS.into_iter().filter(|&l| l < schedule.runs) {
            extend(prep, &spec, &mut tally, look);
            let r = result(prep, &spec, &tally);
            if let Some(pass) = early_side(&r) {
                let decision = if pass { Decision::Pass } else { Decision::Fail };
                let done = Scheduled {
                    result: r,
                    decision,
                    early: true,
                    at_runs: None,
                };
                return (done, tally);
            }
        }
    }
    extend(prep, &spec, &mut tally, schedule.runs);
    let mut at_runs = None;
    loop {
        let r = result(prep, &spec, &tally);
        let by_criterion = if r.pass { Decision::Pass } else { Decision::Fail };
        if schedule.max_runs <= schedule.runs {
            let done = Scheduled {
                result: r,
                decision: by_criterion,
                early: false,
                at_runs: None,
            };
            return (done, tally);
        }
        let decision = match sure_side(&r) {
            Some(true) => Decision::Pass,
            Some(false) => Decision::Fail,
            None if tally.runs() >= schedule.max_runs => Decision::Undecided,
            None => {
                let next = (2 * tally.runs()).min(schedule.max_runs);
                at_runs.get_or_insert_with(|| r.clone());
                extend(prep, &spec, &mut tally, next);
                continue;
            }
        };
        let done = Scheduled {
            result: r,
            decision,
            early: false,
            at_runs,
        };
        return (done, tally);
    }
}
