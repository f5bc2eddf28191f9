//! Verdicts on one point: the [`Judge`] trait, its fresh Monte Carlo
//! implementation ([`MonteCarloJudge`]) and the boundary tables'
//! ([`TableJudge`], with a Monte Carlo where a table is unsure), so the
//! searches in [`super::search`] work on either.

use crate::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use crate::mc::parameter::Parameter;
use crate::mc::point::{BiasPsdTuning, ErrorSds};
use crate::mc::sequential::{Decision, Schedule, can_run_on, run_scheduled_from};
use crate::mc::tally::Tally;
use crate::sim::kf_terms::FilterVariant;

/// One verdict.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Judgement {
    /// Passes (false where [`Judgement::undecided`]: not a pass to build on).
    pub pass: bool,
    pub score: f64,
    /// The score's 95 % interval: from a Monte Carlo, score ± t(0.975, 9)
    /// standard errors ([`crate::mc::score::score_interval`]); from a
    /// table, the score times the measured spread of the reading and the
    /// band of a 100-run score ([`crate::boundary::lookup::TableAnswer::interval`]).
    /// None where unknown (a run diverged, no score).
    pub interval: Option<(f64, f64)>,
    /// The runs behind it: those a Monte Carlo used (fewer than asked
    /// where it stopped early, more where it grew), the table's per grid
    /// point for a table answer.
    pub runs: usize,
    /// Grown by more runs until its interval cleared 2 or the budget
    /// (`--max-runs`) was spent: a settled verdict is decided, or
    /// [`Judgement::undecided`].
    pub settled: bool,
    /// Its interval still holds 2 at the most runs allowed.
    pub undecided: bool,
    pub worst_state: &'static str,
    pub diverged_runs: usize,
    /// The score's standard error over runs, where known (None when a run
    /// diverged).
    pub spread: Option<f64>,
    /// Where it came from.
    pub method: Method,
    /// A table answer the table itself calls marginal (the corners
    /// disagree, near 2, outside the grid, ...).
    pub table_marginal: bool,
    /// Why the answer came from where it did, where worth saying (e.g. a
    /// fresh Monte Carlo because the table was unsure).
    pub note: Option<String>,
}

/// Where a verdict came from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// A fresh Monte Carlo.
    #[default]
    MonteCarlo,
    /// A boundary table's answer.
    Table,
}

impl Method {
    /// As the JSON report names it (interface.md).
    pub fn name(self) -> &'static str {
        match self {
            Method::MonteCarlo => "monte-carlo",
            Method::Table => "table",
        }
    }
}

impl Judgement {
    /// Whether another seed could turn it: a table answer the table is
    /// unsure of, an undecided verdict, or one not grown whose score lies
    /// within two standard errors of 2 ([`crate::mc::score::is_marginal`]).
    pub fn marginal(&self) -> bool {
        self.table_marginal
            || self.undecided
            || (!self.settled && crate::mc::score::is_marginal(self.score, self.spread, self.diverged_runs))
    }

    /// The verdict in one word: "pass", "fail" or "undecided".
    pub fn decision(&self) -> Decision {
        if self.undecided {
            Decision::Undecided
        } else if self.pass {
            Decision::Pass
        } else {
            Decision::Fail
        }
    }
}

/// Verdicts from the boundary tables, one per profile; where a table is
/// unsure (or has no answer) the `fallback` judges instead, if there is
/// one (`--mode auto`), else the table's own answer is given as marginal
/// (`--mode table`).
pub struct TableJudge<'a> {
    pub tables: Vec<crate::boundary::lookup::Table>,
    pub fallback: Option<&'a dyn Judge>,
    /// The table's answers given so far (interface.md JSON `run.cost`).
    pub answers: TableAnswers,
}

/// How often a table answered: sure answers given as verdicts, best
/// guesses given to a search step, and answers it was unsure of (a Monte
/// Carlo judged instead, or, in `--mode table`, given marked marginal).
#[derive(Debug, Default)]
pub struct TableAnswers {
    pub sure: std::sync::atomic::AtomicU64,
    pub guesses: std::sync::atomic::AtomicU64,
    pub unsure: std::sync::atomic::AtomicU64,
}

impl TableAnswers {
    fn count(n: &std::sync::atomic::AtomicU64) {
        n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }

    /// (sure, guesses, unsure) so far.
    pub fn counts(&self) -> (u64, u64, u64) {
        let get = |n: &std::sync::atomic::AtomicU64| n.load(std::sync::atomic::Ordering::Relaxed);
        (get(&self.sure), get(&self.guesses), get(&self.unsure))
    }
}

impl<'a> TableJudge<'a> {
    /// A judge on `tables`, a Monte Carlo `fallback` where they are unsure
    /// (`--mode auto`) or none (`--mode table`).
    pub fn new(tables: Vec<crate::boundary::lookup::Table>, fallback: Option<&'a dyn Judge>) -> Self {
        TableJudge {
            tables,
            fallback,
            answers: TableAnswers::default(),
        }
    }
}

impl Judge for TableJudge<'_> {
    fn profiles(&self) -> Vec<String> {
        match self.fallback {
            Some(f) => f.profiles(),
            None => self.tables.iter().map(|t| t.spec.profile.clone()).collect(),
        }
    }

    fn judge(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        self.answer(profile, sds, false)
    }

    /// As [`Judge::judge`], the fallback growing its runs where needed.
    fn decide(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        self.answer(profile, sds, true)
    }

    /// A search step: the table's best guess (its interpolated score,
    /// sure or not), so that a search costs milliseconds; the fallback
    /// only where the table has no score.
    fn search(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        self.best_guess(profile, sds)
    }

    /// The table's edge: a margin is sought only as far as the table
    /// answers. A sensor past the edge already is searched by the fallback
    /// (a fresh Monte Carlo) where there is one; without one its margin is
    /// "at least as it is".
    fn fresh(&self) -> Option<&MonteCarloJudge> {
        self.fallback.and_then(|f| f.fresh())
    }

    fn filter(&self) -> FilterVariant {
        self.tables.first().map_or(FilterVariant::Basic, |t| t.spec.filter)
    }

    fn search_ceiling(&self, profile: &str, sds: &ErrorSds, param: Parameter) -> Option<f64> {
        let table = self.tables.iter().find(|t| t.spec.profile == profile)?;
        let k = crate::boundary::lookup::headroom(table, sds, param)?;
        match (k >= 1.0, self.fallback) {
            (true, _) => Some(k),
            (false, Some(_)) => None,
            (false, None) => Some(1.0),
        }
    }
}

impl TableJudge<'_> {
    /// The table's answer where it is sure, else the fallback's (deciding,
    /// with `decide`: [`Judge::decide`]) or the table's marked marginal.
    fn answer(&self, profile: &str, sds: &ErrorSds, decide: bool) -> Judgement {
        use crate::boundary::lookup::{Confidence, lookup};
        let fallback = |f: &dyn Judge| {
            if decide {
                f.decide(profile, sds)
            } else {
                f.judge(profile, sds)
            }
        };
        let Some(table) = self.tables.iter().find(|t| t.spec.profile == profile) else {
            return match self.fallback {
                Some(f) => Judgement {
                    note: Some(format!("fresh Monte Carlo: no table for {profile}")),
                    ..fallback(f)
                },
                None => unreachable_table(profile),
            };
        };
        let a = lookup(table, sds);
        let from_table = |note: Option<String>| Judgement {
            table_marginal: note.is_some(),
            note,
            ..table_judgement(table, &a)
        };
        match &a.confidence {
            Confidence::Confident => TableAnswers::count(&self.answers.sure),
            Confidence::Marginal(_) => TableAnswers::count(&self.answers.unsure),
        }
        match (&a.confidence, self.fallback) {
            (Confidence::Confident, _) => from_table(None),
            (Confidence::Marginal(why), Some(f)) => Judgement {
                note: Some(format!("fresh Monte Carlo: the table is unsure here ({why})")),
                ..fallback(f)
            },
            (Confidence::Marginal(why), None) => from_table(Some(format!("the table is unsure here: {why}"))),
        }
    }

    /// The table's best guess at `sds` (its interpolated answer, sure or
    /// not); the fallback (or the marginal answer) only where the table has
    /// no score (outside the grid, not computed).
    fn best_guess(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        let Some(table) = self.tables.iter().find(|t| t.spec.profile == profile) else {
            return self.judge(profile, sds);
        };
        let a = crate::boundary::lookup::lookup(table, sds);
        if a.score.is_finite() {
            TableAnswers::count(&self.answers.guesses);
            Judgement {
                table_marginal: a.confidence != crate::boundary::lookup::Confidence::Confident,
                ..table_judgement(table, &a)
            }
        } else {
            self.judge(profile, sds)
        }
    }
}

/// A table's answer as a verdict (sure: not marginal; the caller says
/// otherwise).
fn table_judgement(table: &crate::boundary::lookup::Table, a: &crate::boundary::lookup::TableAnswer) -> Judgement {
    Judgement {
        pass: a.pass,
        score: a.score,
        interval: a.interval(),
        runs: table.spec.runs,
        worst_state: a.worst_state,
        method: Method::Table,
        ..Judgement::default()
    }
}

/// A table judge without a fallback is only built with a table for every
/// profile (the command line checks); a missing one is a bug.
fn unreachable_table(profile: &str) -> Judgement {
    Judgement {
        pass: false,
        score: f64::NAN,
        worst_state: "-",
        method: Method::Table,
        table_marginal: true,
        note: Some(format!("no table for {profile}")),
        ..Judgement::default()
    }
}

/// Something that can judge a point on a named profile.
pub trait Judge: Sync {
    /// The profiles it knows, in report order.
    fn profiles(&self) -> Vec<String>;
    /// The verdict at `sds` on `profile`.
    fn judge(&self, profile: &str, sds: &ErrorSds) -> Judgement;
    /// The verdict a report heads with: a Monte Carlo's grown by more
    /// runs where its interval holds 2 (`--max-runs`, method.md §2 "Runs
    /// that adapt"); by default [`Judge::judge`]'s.
    fn decide(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        self.judge(profile, sds)
    }
    /// The verdict a search step uses (limits, plans, array sizes): by
    /// default the same. The boundary tables give their interpolated
    /// answer here even where they are unsure, so that a search costs
    /// milliseconds; the reported verdicts still come from
    /// [`Judge::judge`].
    fn search(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        self.judge(profile, sds)
    }
    /// How far up a margin search of `param` at `sds` may go on
    /// `profile` (a multiplier), where the judge answers searches only up
    /// to a bound (a table's edge); None: no bound of its own.
    fn search_ceiling(&self, _profile: &str, _sds: &ErrorSds, _param: Parameter) -> Option<f64> {
        None
    }
    /// The fresh Monte Carlo behind this judge, if it has one: what
    /// decides a retuning and confirms a remedy at other seeds (a table
    /// holds one tuning and one seed). None in `--mode table`.
    fn fresh(&self) -> Option<&MonteCarloJudge> {
        None
    }
    /// The filter its verdicts are made with (docs/method.md §1 "Richer
    /// filters").
    fn filter(&self) -> FilterVariant {
        self.fresh().map_or(FilterVariant::Basic, |mc| mc.filter)
    }
}

/// Book what `judge` simulates next to `phase` ([`super::cost`]; nothing
/// where it has no Monte Carlo behind it).
pub fn enter(judge: &dyn Judge, phase: super::cost::Phase) {
    if let Some(mc) = judge.fresh() {
        mc.cost.enter(phase);
    }
}

/// The memo key of [`MonteCarloJudge`]: the point's bits and everything
/// else a verdict depends on (runs, seed, tuning), so a judge copied with
/// another seed cannot answer from the first one's memory.
pub type PointKey = (String, [u64; 33]);

fn point_key(
    profile: &str,
    s: &ErrorSds,
    tuning: &BiasPsdTuning,
    schedule: &Schedule,
    seed: u64,
    filter: FilterVariant,
) -> PointKey {
    let f = s.figures();
    let tail = [
        tuning.time,
        tuning.accel.unwrap_or(-1.0),
        tuning.gyro.unwrap_or(-1.0),
        f64::from(tuning.rule as u8),
        tuning.tune_accel_bias.map_or(-1.0, |v| v.x),
        tuning.tune_accel_bias.map_or(-1.0, |v| v.y),
        tuning.tune_accel_bias.map_or(-1.0, |v| v.z),
        tuning.tune_gyro_bias.map_or(-1.0, |v| v.x),
        tuning.tune_gyro_bias.map_or(-1.0, |v| v.y),
        tuning.tune_gyro_bias.map_or(-1.0, |v| v.z),
        tuning.sigma_floor[0],
        tuning.sigma_floor[1],
        f64::from(u8::from(tuning.extra_walk)),
        schedule.runs as f64,
        f64::from(u8::from(schedule.early)),
        schedule.max_runs as f64,
        f64::from_bits(seed),
        filter.n_states() as f64,
    ];
    let mut v = [0u64; 33];
    for (k, x) in f.iter().chain(&tail).enumerate() {
        v[k] = x.to_bits();
    }
    (profile.to_string(), v)
}

/// Verdicts from a fresh Monte Carlo of `runs` runs (fewer where the
/// verdict is clear early, with `early`; a report's own verdicts grown up
/// to `max_runs` where their interval holds 2: [`Judge::decide`]). A point
/// asked for again (the searches re-check limits and plans on every
/// profile) is answered from memory: the same seed gives the same verdict.
pub struct MonteCarloJudge {
    /// The profiles, each prepared (truth and noise-free IMU rendered)
    /// when first simulated: a check the boundary table answers never
    /// pays for it.
    pub prepared: Vec<ProfileSlot>,
    pub runs: usize,
    /// Stop a point early where its verdict is clear
    /// ([`crate::mc::sequential::EARLY_LOOKS`]).
    pub early: bool,
    /// The most runs a report's own verdict grows to (`runs` or less:
    /// never grown).
    pub max_runs: usize,
    pub seed: u64,
    /// How the bias random-walk PSDs follow from each point's SDs.
    pub tuning: BiasPsdTuning,
    /// The filter every run uses (`--filter`; docs/method.md §1 "Richer
    /// filters"): the basic 15 states unless a richer variant is judged.
    pub filter: FilterVariant,
    /// Called after every point the report rests on (for progress
    /// reporting), with the runs simulated for it now: its runs (grown or
    /// stopped early), fewer where it ran on from runs kept, none where
    /// the cache held it.
    pub on_point: Option<Box<dyn Fn(usize) + Sync>>,
    /// Verdicts already simulated, with the biases' final knowledge.
    pub memo: std::sync::Mutex<std::collections::HashMap<PointKey, (Judgement, BiasKnowledge)>>,
    /// Points so far, simulated or read from the cache (the memo's
    /// answers not counted): the same with the cache or without.
    pub simulated: std::sync::atomic::AtomicU64,
    /// Their runs (stopped early, grown or full).
    pub simulated_runs: std::sync::atomic::AtomicU64,
    /// Where the points went, by phase and purpose ([`super::cost`]).
    pub cost: super::cost::CostBook,
    /// Points computed before, by this or another process
    /// ([`super::cache`]); None: every point simulated.
    pub cache: Option<std::sync::Arc<super::cache::DiskCache>>,
    /// The profile that last failed a test on every profile
    /// ([`super::remedy::on_every_profile`]): tried first in the next.
    pub binding: std::sync::Mutex<Option<String>>,
    /// The runs of the last few points stopped early, kept so that the
    /// same point asked at its full count (a confirmation at the report's
    /// seed after the search stopped there early) runs only the rest.
    pub partial: std::sync::Mutex<std::collections::VecDeque<(PointKey, Tally)>>,
}

/// How many points stopped early keep their runs ([`MonteCarloJudge`]):
/// a remedy's point is confirmed right after its verdict on every
/// profile, so a few cover it (a run of the car keeps 350 filter epochs
/// of 15 errors and sigmas, about 84 kB: a tally of 64 runs about
/// 5.4 MB). Engineering choice.
const PARTIAL_KEPT: usize = 4;

/// A profile of a [`MonteCarloJudge`]: prepared already, or a built-in
/// one prepared on first use.
pub struct ProfileSlot {
    pub name: String,
    prep: std::sync::OnceLock<PreparedProfile>,
    /// What identifies the motion in the result cache: 0 for a built-in
    /// one (its name and the engine's revision identify it), a user
    /// motion's fingerprint; None where unknown (never cached).
    motion: Option<u64>,
}

impl ProfileSlot {
    fn get(&self) -> &PreparedProfile {
        self.prep.get_or_init(|| {
            // Slots left unprepared are built-in motions' only
            // ([`MonteCarloJudge::on_motions`]), and those render and
            // prepare (tests/it/profiles.rs).
            let motion = crate::motion::builtin::builtin(&self.name).expect("unprepared slots are built-in motions");
            PreparedProfile::new(&self.name, &motion.render()).expect("a built-in profile prepares")
        })
    }
}

impl MonteCarloJudge {
    pub fn new(prepared: Vec<PreparedProfile>, runs: usize, seed: u64, tuning: BiasPsdTuning) -> Self {
        let prepared = prepared
            .into_iter()
            .map(|p| ProfileSlot {
                name: p.name.clone(),
                prep: std::sync::OnceLock::from(p),
                motion: None,
            })
            .collect();
        Self::with_slots(prepared, runs, seed, tuning)
    }

    /// A judge on built-in profiles `names`, each prepared when first
    /// needed. None if a name is not built in.
    pub fn builtin(names: &[&str], runs: usize, seed: u64, tuning: BiasPsdTuning) -> Option<Self> {
        let slots = names
            .iter()
            .map(|n| {
                crate::motion::builtin::builtin(n).map(|_| ProfileSlot {
                    name: n.to_string(),
                    prep: std::sync::OnceLock::new(),
                    motion: Some(0),
                })
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Self::with_slots(slots, runs, seed, tuning))
    }

    /// A judge on `motions`: the built-in ones prepared when first needed
    /// (a check the boundary table answers never pays for it), a user's
    /// prepared now, so that a motion the simulation cannot take is
    /// refused before any work.
    pub fn on_motions(
        motions: &[crate::motion::source::Motion],
        runs: usize,
        seed: u64,
        tuning: BiasPsdTuning,
    ) -> crate::error::Result<Self> {
        let slots = motions
            .iter()
            .map(|m| {
                let prep = std::sync::OnceLock::new();
                let built_in = m.kind == crate::motion::source::MotionKind::BuiltIn;
                if !built_in {
                    let p = PreparedProfile::new(&m.name, &m.profile)?;
                    let _ = prep.set(p);
                }
                Ok(ProfileSlot {
                    name: m.name.clone(),
                    prep,
                    motion: Some(if built_in {
                        0
                    } else {
                        crate::boundary::fingerprint(&m.profile)
                    }),
                })
            })
            .collect::<crate::error::Result<Vec<_>>>()?;
        Ok(Self::with_slots(slots, runs, seed, tuning))
    }

    fn with_slots(prepared: Vec<ProfileSlot>, runs: usize, seed: u64, tuning: BiasPsdTuning) -> Self {
        MonteCarloJudge {
            prepared,
            runs,
            early: false,
            max_runs: runs,
            seed,
            tuning,
            filter: FilterVariant::Basic,
            on_point: None,
            memo: Default::default(),
            simulated: Default::default(),
            simulated_runs: Default::default(),
            cost: Default::default(),
            cache: None,
            binding: Default::default(),
            partial: Default::default(),
        }
    }
}

impl Judge for MonteCarloJudge {
    fn profiles(&self) -> Vec<String> {
        self.prepared.iter().map(|p| p.name.clone()).collect()
    }

    fn judge(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        self.judge_with(profile, sds, &self.tuning, self.seed).0
    }

    /// The search step's verdict where it is sure (stopped early, or its
    /// interval clear of 2 at `runs`): the same answer as growing, which
    /// starts from the same runs; else grown ([`run_scheduled`]).
    fn decide(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        if self.max_runs <= self.runs {
            // `--fixed-runs` (no early stop, no growth): the study's
            // criterion alone, score <= 2.
            if !self.early {
                return self.judge(profile, sds);
            }
            // No growth allowed: the runs asked are the most allowed, so a
            // verdict whose interval holds 2 there is UNDECIDED, as at any
            // other --max-runs (interface.md "Exit status" 5).
            let j = self.judge(profile, sds);
            let holds_two =
                j.diverged_runs == 0 && j.interval.is_some_and(|i| crate::mc::score::interval_side(i).is_none());
            return Judgement {
                pass: j.pass && !holds_two,
                undecided: holds_two,
                settled: true,
                ..j
            };
        }
        // A search step's answer already known and sure (stopped early,
        // or its interval clear of 2) is what growing would give: growing
        // starts from the same runs.
        let key = point_key(profile, sds, &self.tuning, &self.schedule(), self.seed, self.filter);
        let known = self.memo.lock().ok().and_then(|m| m.get(&key).map(|(j, _)| j.clone()));
        if let Some(j) = known.filter(|j| {
            j.runs < self.runs || j.diverged_runs > 0 || j.interval.and_then(crate::mc::score::interval_side).is_some()
        }) {
            self.cost.book(super::cost::Purpose::Reused, 0, 0.0);
            return Judgement { settled: true, ..j };
        }
        let schedule = Schedule {
            max_runs: self.max_runs,
            ..self.schedule()
        };
        self.scheduled(profile, sds, &self.tuning, self.seed, &schedule).0
    }

    fn fresh(&self) -> Option<&MonteCarloJudge> {
        Some(self)
    }
}

/// How well the biases are known when a run ends (the last filter epoch):
/// their RMSE over the runs that completed and the filter's mean sigma,
/// per body axis, accelerometer (m/s^2) and gyro (rad/s). What a retuning
/// costs (method.md §5 "Retuning"): a filter told of larger biases ends less sure of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiasKnowledge {
    pub accel_rmse: [f64; 3],
    pub accel_sigma: [f64; 3],
    pub gyro_rmse: [f64; 3],
    pub gyro_sigma: [f64; 3],
}

impl MonteCarloJudge {
    /// Seconds a run at `sds` on `profile` takes on this machine, timed on
    /// `runs` runs (the profile prepared first, untimed, once for the
    /// judge's later work): the rate an estimate of long work scales. Not
    /// memoized, not counted as a point. None for an unknown profile.
    pub fn seconds_per_run(&self, profile: &str, sds: &ErrorSds, runs: usize) -> Option<f64> {
        let prep = self.prepared.iter().find(|p| p.name == profile)?.get();
        let spec = PointSpec {
            sds: *sds,
            tuning: self.tuning,
            runs,
            seed: self.seed,
            filter: self.filter,
        };
        let t = std::time::Instant::now();
        run_point(prep, &spec);
        Some(t.elapsed().as_secs_f64() / runs.max(1) as f64)
    }

    /// The verdict at `sds` with the filter tuned by `tuning` and the runs
    /// seeded by `seed` (the judge's own or others: a retuning, a
    /// confirmation at another seed), and the biases' final knowledge.
    /// Memoized like [`Judge::judge`].
    pub fn judge_with(
        &self,
        profile: &str,
        sds: &ErrorSds,
        tuning: &BiasPsdTuning,
        seed: u64,
    ) -> (Judgement, BiasKnowledge) {
        self.scheduled(profile, sds, tuning, seed, &self.schedule())
    }

    /// As [`MonteCarloJudge::judge_with`] at exactly `runs` runs, never
    /// stopped early: what a confirmation uses, so that "none of N runs
    /// diverged" counts every run a remedy's promise rests on.
    pub fn judge_full(&self, profile: &str, sds: &ErrorSds, tuning: &BiasPsdTuning, seed: u64) -> Judgement {
        self.scheduled(profile, sds, tuning, seed, &Schedule::fixed(self.runs))
            .0
    }

    /// The judge's runs for a search step: `runs`, fewer where clear
    /// early (with `early`), never grown.
    pub fn schedule(&self) -> Schedule {
        Schedule {
            runs: self.runs,
            early: self.early,
            max_runs: self.runs,
        }
    }

    /// [`MonteCarloJudge::judge_with`] by `schedule`, memoized.
    fn scheduled(
        &self,
        profile: &str,
        sds: &ErrorSds,
        tuning: &BiasPsdTuning,
        seed: u64,
        schedule: &Schedule,
    ) -> (Judgement, BiasKnowledge) {
        let key = point_key(profile, sds, tuning, schedule, seed, self.filter);
        // A fixed count's answer is the early schedule's where that ran
        // every run (never the other way: a search step's answer must not
        // depend on what was asked before it).
        let early_key = (!schedule.early && self.early && schedule.max_runs == schedule.runs).then(|| {
            point_key(
                profile,
                sds,
                tuning,
                &Schedule {
                    early: true,
                    ..*schedule
                },
                seed,
                self.filter,
            )
        });
        if let Some(j) = self.memo.lock().ok().and_then(|m| {
            m.get(&key)
                .or_else(|| {
                    early_key
                        .and_then(|k| m.get(&k))
                        .filter(|(j, _)| j.runs == schedule.runs)
                })
                .cloned()
        }) {
            self.cost.book(super::cost::Purpose::Reused, 0, 0.0);
            return j;
        }
        let slot = self.prepared.iter().find(|p| p.name == profile).expect("known profile");
        let started = std::time::Instant::now();
        // The result cache: keyed by the engine, the motion and the point.
        let cache = self.cache.as_deref().zip(slot.motion);
        let cache_key = |key: &PointKey| {
            cache.map(|(_, motion)| {
                let bits: String = key.1.iter().map(|b| format!(" {b:016x}")).collect();
                format!("{} {motion:016x} {}{bits}", super::cache::ENGINE, key.0)
            })
        };
        // A verdict grown is stored with the same point's answer before
        // growth (written first, so it is there when this is): both are
        // read back and remembered, as when simulated, so that a check
        // asks and counts the same points whatever the cache held.
        let without_growth = Schedule {
            max_runs: schedule.runs,
            ..*schedule
        };
        let also_key = point_key(profile, sds, tuning, &without_growth, seed, self.filter);
        let grows = schedule.max_runs > schedule.runs;
        let read = |k: &PointKey| {
            cache
                .zip(cache_key(k))
                .and_then(|((c, _), k)| c.get(&k, from_cache_text))
        };
        // Both or neither: one without the other (damaged, or removed when
        // the cache was trimmed) is simulated again.
        let found = read(&key).and_then(|j| match grows {
            true => read(&also_key).map(|a| (j, Some(a))),
            false => Some((j, None)),
        });
        if let Some((found, also)) = found {
            self.count_point(found.0.runs, 0);
            self.cost.book(
                super::cost::Purpose::Cached,
                found.0.runs,
                started.elapsed().as_secs_f64(),
            );
            if let Ok(mut m) = self.memo.lock() {
                if let Some(a) = also {
                    m.insert(also_key, a);
                }
                m.insert(key, found.clone());
            }
            return found;
        }
        let prep = slot.get();
        let spec = PointSpec {
            sds: *sds,
            tuning: *tuning,
            runs: schedule.runs,
            seed,
            filter: self.filter,
        };
        // The point's runs so far where it stopped early before: the
        // rest of its count is run on from them.
        let identity = point_key(profile, sds, tuning, &Schedule::fixed(0), seed, self.filter);
        let start = self
            .partial
            .lock()
            .ok()
            .and_then(|mut kept| {
                let at = kept.iter().position(|(k, _)| *k == identity)?;
                kept.remove(at)
            })
            .map(|(_, t)| t)
            .filter(|t| can_run_on(schedule, t))
            .unwrap_or_else(|| Tally::new(prep.filter_epochs()));
        let run_before = start.runs();
        let (done, tally) = run_scheduled_from(prep, &spec, schedule, start);
        if done.early
            && let Ok(mut kept) = self.partial.lock()
        {
            if kept.len() >= PARTIAL_KEPT {
                kept.pop_front();
            }
            kept.push_back((identity, tally));
        }
        let r = &done.result;
        let purpose = if seed != self.seed {
            super::cost::Purpose::Confirmation
        } else if *tuning != self.tuning {
            super::cost::Purpose::Retuning
        } else if schedule.max_runs > schedule.runs {
            super::cost::Purpose::Verdict
        } else {
            super::cost::Purpose::Step
        };
        self.cost
            .book(purpose, r.runs - run_before, started.elapsed().as_secs_f64());
        self.count_point(r.runs, r.runs - run_before);
        let j = judgement_of(r, done.decision, grows);
        // Growing passed through the same schedule's answer without growth
        // (stopped early, or at its runs before growing): kept for the
        // searches, so no run is simulated twice.
        let also = grows.then(|| {
            if done.early {
                judgement_of(r, done.decision, false)
            } else {
                let first = done.at_runs.as_ref().unwrap_or(r);
                let by_criterion = if first.pass { Decision::Pass } else { Decision::Fail };
                judgement_of(first, by_criterion, false)
            }
        });
        if let Some((c, _)) = cache {
            let store = |k: &PointKey, v: &(Judgement, BiasKnowledge)| {
                if let (Some(k), Some(text)) = (cache_key(k), cache_text(&v.0, &v.1)) {
                    c.put(&k, &text);
                }
            };
            if let Some(a) = &also {
                store(&also_key, a);
            }
            store(&key, &j);
        }
        if let Ok(mut m) = self.memo.lock() {
            if let Some(a) = also {
                m.insert(also_key, a);
            }
            m.insert(key, j.clone());
        }
        j
    }

    /// `profiles` in the order a test on every profile tries them: the
    /// one that failed the last such test first, the rest as given.
    pub fn binding_first<'p>(&self, profiles: &'p [String]) -> Vec<&'p String> {
        let first = self.binding.lock().ok().and_then(|b| b.clone());
        let (lead, rest): (Vec<&String>, Vec<&String>) = profiles.iter().partition(|p| Some(*p) == first.as_ref());
        lead.into_iter().chain(rest).collect()
    }

    /// `profile` failed a test on every profile: try it first next time.
    pub fn note_binding(&self, profile: &str) {
        if let Ok(mut b) = self.binding.lock() {
            *b = Some(profile.to_string());
        }
    }

    /// One point the report rests on (simulated now or read from the
    /// cache), of `runs` runs, `now` of them simulated now: counted, and
    /// the progress told.
    fn count_point(&self, runs: usize, now: usize) {
        self.simulated.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.simulated_runs
            .fetch_add(runs as u64, std::sync::atomic::Ordering::Relaxed);
        if let Some(f) = &self.on_point {
            f(now);
        }
    }
}

/// A float as its bits, exactly.
fn bits(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

fn unbits(s: &str) -> Option<f64> {
    u64::from_str_radix(s, 16).ok().map(f64::from_bits)
}

fn opt_bits(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), bits)
}

fn unopt_bits(s: &str) -> Option<Option<f64>> {
    if s == "-" { Some(None) } else { unbits(s).map(Some) }
}

/// A verdict as the result cache stores it ([`super::cache`]): one line
/// of words, every float as its bits (read back exactly).
fn cache_text(j: &Judgement, k: &BiasKnowledge) -> Option<String> {
    // Only a Monte Carlo's own verdict is cached: a table answer or a
    // note comes from elsewhere.
    if j.method != Method::MonteCarlo || j.table_marginal || j.note.is_some() {
        return None;
    }
    let mut w = vec![
        u8::from(j.pass).to_string(),
        bits(j.score),
        opt_bits(j.interval.map(|i| i.0)),
        opt_bits(j.interval.map(|i| i.1)),
        j.runs.to_string(),
        u8::from(j.settled).to_string(),
        u8::from(j.undecided).to_string(),
        j.worst_state.to_string(),
        j.diverged_runs.to_string(),
        opt_bits(j.spread),
    ];
    for v in [k.accel_rmse, k.accel_sigma, k.gyro_rmse, k.gyro_sigma] {
        w.extend(v.iter().map(|&x| bits(x)));
    }
    Some(w.join(" "))
}

/// A worst state's name as the static name the scores use.
fn state_name(s: &str) -> Option<&'static str> {
    crate::mc::score::STATE_NAMES.iter().copied().find(|n| *n == s)
}

fn from_cache_text(line: &str) -> Option<(Judgement, BiasKnowledge)> {
    let w: Vec<&str> = line.split(' ').collect();
    if w.len() != 10 + 12 {
        return None;
    }
    let flag = |s: &str| match s {
        "0" => Some(false),
        "1" => Some(true),
        _ => None,
    };
    let interval = match (unopt_bits(w[2])?, unopt_bits(w[3])?) {
        (Some(a), Some(b)) => Some((a, b)),
        (None, None) => None,
        _ => return None,
    };
    let f3 = |at: usize| -> Option<[f64; 3]> { Some([unbits(w[at])?, unbits(w[at + 1])?, unbits(w[at + 2])?]) };
    let j = Judgement {
        pass: flag(w[0])?,
        score: unbits(w[1])?,
        interval,
        runs: w[4].parse().ok()?,
        settled: flag(w[5])?,
        undecided: flag(w[6])?,
        worst_state: state_name(w[7])?,
        diverged_runs: w[8].parse().ok()?,
        spread: unopt_bits(w[9])?,
        method: Method::MonteCarlo,
        table_marginal: false,
        note: None,
    };
    let k = BiasKnowledge {
        accel_rmse: f3(10)?,
        accel_sigma: f3(13)?,
        gyro_rmse: f3(16)?,
        gyro_sigma: f3(19)?,
    };
    Some((j, k))
}

/// A Monte Carlo result as a verdict (`settled`: grown as needed), with
/// the biases' final knowledge.
fn judgement_of(
    r: &crate::mc::montecarlo::PointResult,
    decision: Decision,
    settled: bool,
) -> (Judgement, BiasKnowledge) {
    let last = |v: &[[f64; crate::sim::kf::N_STATES]], from: usize| -> [f64; 3] {
        v.last().map_or([f64::NAN; 3], |e| [e[from], e[from + 1], e[from + 2]])
    };
    let knowledge = BiasKnowledge {
        accel_rmse: last(&r.rmse, 9),
        accel_sigma: last(&r.sigma, 9),
        gyro_rmse: last(&r.rmse, 12),
        gyro_sigma: last(&r.sigma, 12),
    };
    (
        Judgement {
            pass: decision == Decision::Pass,
            score: r.score,
            interval: (r.diverged_runs == 0)
                .then(|| crate::mc::score::score_interval(r.score, r.score_se))
                .flatten(),
            runs: r.runs,
            settled,
            undecided: decision == Decision::Undecided,
            worst_state: r.worst.name,
            diverged_runs: r.diverged_runs,
            spread: r.score_se,
            method: Method::MonteCarlo,
            table_marginal: false,
            note: None,
        },
        knowledge,
    )
}

#[cfg(test)]
mod tests {
    use super::{BiasKnowledge, Judgement, Method, cache_text, from_cache_text};

    #[test]
    fn a_verdict_reads_back_from_its_cache_text_bit_for_bit() {
        let j = Judgement {
            pass: true,
            score: 1.234_567_890_123_456_7,
            interval: Some((0.9, 1.6)),
            runs: 32,
            settled: true,
            undecided: false,
            worst_state: "bg_z",
            diverged_runs: 0,
            spread: Some(0.1),
            method: Method::MonteCarlo,
            table_marginal: false,
            note: None,
        };
        let k = BiasKnowledge {
            accel_rmse: [1e-3, 2e-3, f64::NAN],
            accel_sigma: [1.0; 3],
            gyro_rmse: [1e-5; 3],
            gyro_sigma: [f64::INFINITY; 3],
        };
        let bits = |x: &BiasKnowledge| {
            [x.accel_rmse, x.accel_sigma, x.gyro_rmse, x.gyro_sigma]
                .concat()
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        let (j2, k2) = from_cache_text(&cache_text(&j, &k).unwrap()).unwrap();
        assert_eq!(j2, j);
        assert_eq!(bits(&k2), bits(&k));
        // A diverged point (no interval, no spread) too.
        let d = Judgement {
            pass: false,
            interval: None,
            spread: None,
            diverged_runs: 3,
            ..j.clone()
        };
        assert_eq!(from_cache_text(&cache_text(&d, &k).unwrap()).unwrap().0, d);
        // A table answer or a noted one is never stored; a word short, an
        // unknown state or a bad flag is not read.
        assert!(
            cache_text(
                &Judgement {
                    method: Method::Table,
                    ..j.clone()
                },
                &k
            )
            .is_none()
        );
        assert!(
            cache_text(
                &Judgement {
                    note: Some("x".into()),
                    ..j.clone()
                },
                &k
            )
            .is_none()
        );
        let text = cache_text(&j, &k).unwrap();
        assert!(from_cache_text(text.rsplit_once(' ').unwrap().0).is_none());
        assert!(from_cache_text(&text.replace("bg_z", "bg_q")).is_none());
        assert!(from_cache_text(&format!("2{}", &text[1..])).is_none());
    }
}
