//! The [`Judge`] trait and the fresh Monte Carlo behind every judge
//! ([`MonteCarloJudge`]): memoised points, runs that adapt, the result
//! cache.

use super::cache_text::{cache_text, from_cache_text};
use super::judgement::{BiasKnowledge, Judgement, Method};
use super::key::{PointKey, point_key};
use crate::advisor::cost::{CostBook, Phase, Purpose};
use crate::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use crate::mc::parameter::Parameter;
use crate::mc::point::{BiasPsdTuning, ErrorSds};
use crate::mc::sequential::{Decision, Schedule, can_run_on, run_scheduled_from};
use crate::mc::tally::Tally;
use crate::sim::kf_terms::FilterVariant;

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
pub fn enter(judge: &dyn Judge, phase: Phase) {
    if let Some(mc) = judge.fresh() {
        mc.cost.enter(phase);
    }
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
    pub cost: CostBook,
    /// Points computed before, by this or another process
    /// ([`super::cache`]); None: every point simulated.
    pub cache: Option<std::sync::Arc<crate::advisor::cache::DiskCache>>,
    /// The profile that last failed a test on every profile
    /// ([`crate::advisor::remedy::on_every_profile`]): tried first in the next.
    pub binding: std::sync::Mutex<Option<String>>,
    /// The runs of the last few points stopped early, kept so that the
    /// same point asked at its full count (a confirmation at the report's
    /// seed after the search stopped there early) runs only the rest.
    pub partial: std::sync::Mutex<std::collections::VecDeque<(PointKey, Tally)>>,
    /// Where its verdicts at its own seed and tuning are recorded, as they
    /// are given (a [`super::Ledger`]'s record: the searches that ask this
    /// judge directly, a plan's, are seen too); None: not recorded.
    pub record: Option<super::record::Record>,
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
            record: None,
        }
    }
}

impl Judge for MonteCarloJudge {
    fn profiles(&self) -> Vec<String> {
        self.prepared.iter().map(|p| p.name.clone()).collect()
    }

    fn judge(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        let j = self.judge_with(profile, sds, &self.tuning, self.seed).0;
        super::record::keep(self.record.as_ref(), profile, sds, super::Asked::Verdict, &j);
        j
    }

    /// The search step's verdict where it is sure (stopped early, or its
    /// interval clear of 2 at `runs`): the same answer as growing, which
    /// starts from the same runs; else grown ([`run_scheduled`]).
    fn decide(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        let j = self.decided(profile, sds);
        super::record::keep(self.record.as_ref(), profile, sds, super::Asked::Decided, &j);
        j
    }

    fn fresh(&self) -> Option<&MonteCarloJudge> {
        Some(self)
    }
}

impl MonteCarloJudge {
    /// [`Judge::decide`]'s answer.
    fn decided(&self, profile: &str, sds: &ErrorSds) -> Judgement {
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
            self.cost.book(Purpose::Reused, 0, 0.0);
            return Judgement { settled: true, ..j };
        }
        let schedule = Schedule {
            max_runs: self.max_runs,
            ..self.schedule()
        };
        self.scheduled(profile, sds, &self.tuning, self.seed, &schedule).0
    }
}

impl MonteCarloJudge {
    /// Seconds a run at `sds` on `profile` takes on this machine, timed on
    /// `runs` runs (the profile prepared first, untimed, once for the
    /// judge's later work): the rate an estimate of long work scales. Not
    /// memoized, not counted as a point. None for an unknown profile.
    pub fn seconds_per_run(&self, profile: &str, sds: &ErrorSds, runs: usize) -> Option<f64> {
        self.prepared.iter().find(|p| p.name == profile)?.get();
        let t = std::time::Instant::now();
        self.point(profile, sds, runs)?;
        Some(t.elapsed().as_secs_f64() / runs.max(1) as f64)
    }

    /// The point at `sds` on `profile` of `runs` runs, at the judge's seed,
    /// tuning and filter, with its time series: what `imucheck simulate`
    /// computes for a verdict's re-run command. Not memoized, not counted.
    /// None for an unknown profile.
    pub fn point(&self, profile: &str, sds: &ErrorSds, runs: usize) -> Option<crate::mc::montecarlo::PointResult> {
        let prep = self.prepared.iter().find(|p| p.name == profile)?.get();
        let spec = PointSpec {
            sds: *sds,
            tuning: self.tuning,
            runs,
            seed: self.seed,
            filter: self.filter,
        };
        Some(run_point(prep, &spec))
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
            self.cost.book(Purpose::Reused, 0, 0.0);
            return j;
        }
        let slot = self.prepared.iter().find(|p| p.name == profile).expect("known profile");
        let started = std::time::Instant::now();
        // The result cache: keyed by the engine, the motion and the point.
        let cache = self.cache.as_deref().zip(slot.motion);
        let cache_key = |key: &PointKey| {
            cache.map(|(_, motion)| {
                let bits: String = key.1.iter().map(|b| format!(" {b:016x}")).collect();
                format!("{} {motion:016x} {}{bits}", crate::advisor::cache::ENGINE, key.0)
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
            self.cost
                .book(Purpose::Cached, found.0.runs, started.elapsed().as_secs_f64());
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
            Purpose::Confirmation
        } else if *tuning != self.tuning {
            Purpose::Retuning
        } else if schedule.max_runs > schedule.runs {
            Purpose::Verdict
        } else {
            Purpose::Step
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
