//! `imucheck [check] FILE.yaml...`: verdicts, advice and reports for
//! datasheets (interface.md), in table, markdown, JSON or YAML form: the
//! work ([`judge_all`]) and the exit status ([`exit_status`]); the options
//! are in `check_args`, their validation in `check_config`.

use crate::advisor::policy::{Chosen, Source};
use crate::advisor::{Ledger, MonteCarloJudge, Scope, SensorReport, evaluate_sizes};
pub use crate::cli::check_args::{CheckArgs, JudgeMode};
use crate::cli::check_config::refused;
pub use crate::cli::check_config::{CheckConfig, GROWTH, MAX_MOTIONS, MAX_SIZES};
use crate::cli::progress;
use crate::error::Result;
use crate::report::check::{Cost, MotionInfo, RunInfo, render};
use crate::report::review::{ReviewFigures, Sources};
use crate::sim::kf_terms::FilterVariant;

/// Runs timed before the work starts where a point has more runs than
/// [`PROBE_FIRST_ABOVE`], in case no point is done when the announcement
/// is due. Engineering choice: a rough rate in a fraction of a second
/// (interface.md "Progress").
const PROBE_RUNS: usize = 4;

/// Above this many runs a point, [`PROBE_RUNS`] are timed before the work
/// starts. Engineering choice: a point of 1,000 runs takes about half a
/// second, well inside the wait before the announcement.
const PROBE_FIRST_ABOVE: usize = 1000;

/// A check's reports and what the report says of the run.
pub struct Checked {
    pub reports: Vec<SensorReport>,
    pub info: RunInfo,
    /// The review page's figures (`--format html` only).
    pub figures: Option<ReviewFigures>,
}

/// Judge every datasheet of `config` at every size, the third remedy for
/// those the basic filter fails, with progress on stderr.
pub fn judge_all(config: CheckConfig) -> Result<Checked> {
    let expected = config.expected();
    let sizes: Vec<Vec<u32>> = config.sheets.iter().map(|s| config.sizes(s)).collect();
    let names: Vec<String> = config.motions.iter().map(|m| m.name.clone()).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let method = config.policy.method_text(&names);
    let table_names = config.policy.table_names(&names);
    let scope = config.scope;
    let filters = &config.filters;
    let cache = if config.no_cache {
        None
    } else {
        crate::cli::cache::open_cache()?
    };
    let judge_with = |filter: FilterVariant| -> Result<MonteCarloJudge> {
        let mut judge = MonteCarloJudge::on_motions(&config.motions, config.runs, config.seed, config.tuning)?;
        judge.cache = cache.clone();
        judge.early = !config.fixed_runs;
        judge.max_runs = config.max_runs;
        judge.filter = filter;
        Ok(judge)
    };
    let mut judge = judge_with(filters[0])?;
    // The third remedy's: a judge (and memory) per richer filter.
    let mut richer = filters[1..]
        .iter()
        .map(|&v| judge_with(v))
        .collect::<Result<Vec<_>>>()?;
    let progress = progress::Progress::new(expected, config.runs);
    let bar = progress.bar().clone();
    judge.on_point = Some(progress.callback(judge.filter));
    for j in &mut richer {
        j.on_point = Some(progress.callback(j.filter));
    }
    let started = std::time::Instant::now();
    if let Some(r) = config.policy.refusal(&names) {
        return Err(refused(r));
    }
    let hint = if config.policy.uses_tables() {
        ""
    } else {
        "; fewer --runs, or --mode auto with the defaults, answer sooner"
    };
    // The review page shows what the searches saw: every answer recorded,
    // the table's and the Monte Carlo's.
    let record = crate::advisor::judge::Record::default();
    if config.review {
        judge.record = Some(record.clone());
    }
    let chosen = config.policy.judge(&judge);
    let ledger = Ledger::new(chosen.as_judge(), record);
    let verdicts: &dyn crate::advisor::Judge = if config.review { &ledger } else { chosen.as_judge() };
    // A point of very many runs may outlast the wait before the
    // announcement: a few runs of the first sensor timed first.
    let probe = match (names.first(), config.sheets.first()) {
        (Some(name), Some(sheet)) if config.runs > PROBE_FIRST_ABOVE => {
            judge.seconds_per_run(name, &sheet.sds, PROBE_RUNS)
        }
        _ => None,
    };
    let mut reports = Vec::new();
    std::thread::scope(|s| {
        s.spawn(|| progress.announce_when_due(probe, hint));
        // However the work ends, the announcer is told (else the scope
        // would wait for it).
        let _finish = progress::FinishOnDrop(&progress);
        let stage = |stage: &str| bar.set_message(stage.to_string());
        for (sheet, sizes) in config.sheets.iter().zip(&sizes) {
            reports.extend(evaluate_sizes(verdicts, sheet, sizes, scope, &stage));
        }
        // The third remedy: for a sensor the smallest filter fails, each
        // richer one asked for (method.md §1 "Richer filters"). Every
        // sensor its own tuning fails gets them, a retuning rescuing it or
        // not.
        let richer_judges: Vec<&dyn crate::advisor::Judge> =
            richer.iter().map(|j| j as &dyn crate::advisor::Judge).collect();
        if richer_judges.is_empty() {
            return;
        }
        let needing = reports.iter().filter(|r| !r.pass()).count() as u64;
        if needing > 0 && scope == Scope::Full {
            announce_third_remedy(
                &progress,
                filters,
                (config.motions.len(), config.runs, config.fixed_runs),
                needing,
            );
        }
        for r in reports.iter_mut().filter(|r| !r.pass()) {
            r.filters = crate::advisor::filter_remedies(&richer_judges, &r.sheet, r.array, scope, &stage);
        }
    });
    let count = |f: fn(&MonteCarloJudge) -> u64| f(&judge) + richer.iter().map(f).sum::<u64>();
    // Only with --verbose: the report itself is the same whatever the
    // cache held and however long it took.
    let cost = config.verbose.then(|| Cost {
        elapsed_s: started.elapsed().as_secs_f64(),
        rows: std::iter::once(&judge)
            .chain(&richer)
            .flat_map(|j| j.cost.rows().into_iter().map(|r| (j.filter, r)))
            .collect(),
        table: match &chosen {
            Chosen::Tables(t) => Some(t.answers.counts()),
            Chosen::Fresh(_) => None,
        },
        cache: cache.as_ref().map(|c| c.traffic()),
        expected: {
            let (e, secs) = progress.expectation();
            (e.points, secs)
        },
    });
    let figures = config.review.then(|| {
        bar.set_message("the review page's figures".to_string());
        review_figures(&reports, &chosen, &ledger, &judge, &names)
    });
    let info = RunInfo {
        runs: config.runs,
        max_runs: config.max_runs,
        early: !config.fixed_runs,
        seed: config.seed,
        mode: Source::from(config.mode).name(),
        method,
        profiles: names.iter().map(|n| n.to_string()).collect(),
        motions: config.motions.iter().map(MotionInfo::of).collect(),
        tuning: config.tuning,
        scope,
        simulated: count(|j| j.simulated.load(std::sync::atomic::Ordering::Relaxed)),
        simulated_runs: count(|j| j.simulated_runs.load(std::sync::atomic::Ordering::Relaxed)),
        filters: filters.clone(),
        tables: table_names,
        cost,
    };
    Ok(Checked { reports, info, figures })
}

/// The review page's figures: the maps from the tables that answered (the
/// embedded ones for a fresh Monte Carlo), the ladders from the answers
/// recorded, each verdict's run simulated again as its re-run command
/// would.
fn review_figures(
    reports: &[SensorReport],
    chosen: &Chosen,
    ledger: &Ledger,
    judge: &MonteCarloJudge,
    names: &[&str],
) -> ReviewFigures {
    // A fresh Monte Carlo's verdicts are mapped on an embedded table only
    // where it was built as they were made (runs, seed, tuning, filter).
    let embedded: Vec<crate::boundary::lookup::Table> = match chosen {
        Chosen::Tables(_) => Vec::new(),
        Chosen::Fresh(_) => names
            .iter()
            .filter_map(|n| crate::boundary::embedded::table(n).ok().flatten())
            .filter(|t| {
                (t.spec.runs, t.spec.seed, t.spec.tuning, t.spec.filter)
                    == (judge.runs, judge.seed, judge.tuning, judge.filter)
            })
            .collect(),
    };
    let tables = match chosen {
        Chosen::Tables(t) => t.tables.iter().collect(),
        Chosen::Fresh(_) => embedded.iter().collect(),
    };
    let entries = ledger.entries();
    let point = |profile: &str, sds: &crate::mc::point::ErrorSds, runs: usize| judge.point(profile, sds, runs);
    ReviewFigures::build(
        reports,
        &Sources {
            tables,
            entries: &entries,
            point: &point,
        },
    )
}

/// The third remedy said when it starts, with what it is expected to take
/// at the rate so far (interface.md "Progress").
/// `(profiles, runs, fixed_runs)` as the check's.
fn announce_third_remedy(
    progress: &progress::Progress,
    filters: &[FilterVariant],
    (profiles, runs, fixed_runs): (usize, usize, bool),
    needing: u64,
) {
    let more = progress::expected(
        0,
        needing * progress::expected_filter_points(profiles),
        &filters[1..],
        runs,
        fixed_runs,
    );
    let time = progress
        .seconds_per_run()
        .map(|s| {
            format!(
                ", about {} at the rate so far",
                progress::duration_text(s * more.weighted_runs)
            )
        })
        .unwrap_or_default();
    progress.say(&format!(
        "imucheck: the third remedy (--filter {}) for {needing} sensor{} its own tuning fails: about {} Monte Carlo points more{time}",
        filters.iter().map(|v| v.name()).collect::<Vec<_>>().join(","),
        if needing == 1 { "" } else { "s" },
        more.points
    ));
}

/// Run `check`: its exit status ([`exit_status`]).
pub fn cmd_check(args: &CheckArgs) -> Result<i32> {
    let config = CheckConfig::from_args(args)?;
    let Checked { reports, info, figures } = judge_all(config)?;
    crate::out!("{}", render(args.format, &reports, &info, figures.as_ref())?);
    if let Some(cost) = &info.cost {
        eprintln!("{}", cost.table_text());
    }
    Ok(exit_status(&reports))
}

/// The exit status of a check's reports (interface.md "Exit status").
pub fn exit_status(reports: &[SensorReport]) -> i32 {
    // A fail for sure: the headline fails, not undecided, and some failing
    // profile's answer is not one the table is unsure of (`--mode table`:
    // a marginal fail exits as a marginal pass does, 3).
    let sure_fail = |r: &SensorReport| {
        !r.headline_pass() && !r.undecided() && r.results.iter().any(|(_, j)| !j.pass && !j.table_marginal)
    };
    // 3 where no sensor fails for sure but some answer rests on one the
    // table is unsure of.
    let unsure = reports.iter().any(|r| r.results.iter().any(|(_, j)| j.table_marginal));
    // 4 where every sensor passes at the figures as given (those left out
    // at their favourable values) but some fails with them at its grade's
    // typical values: not a pass to build on until those figures are known.
    let fails_at_typical = reports
        .iter()
        .any(|r| r.headline_pass() && r.typical.as_ref().is_some_and(|t| !t.headline_pass()));
    // 5 where no sensor fails for sure but some verdict stayed undecided
    // at --max-runs (its score's interval still holds 2).
    let undecided = reports.iter().any(SensorReport::undecided);
    if reports.iter().any(sure_fail) {
        1
    } else if fails_at_typical {
        4
    } else if undecided {
        5
    } else if unsure {
        3
    } else {
        0
    }
}
