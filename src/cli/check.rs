//! `imucheck [check] FILE.yaml...`: verdicts, advice and reports for
//! datasheets (interface.md), in table, markdown, JSON or YAML form.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::advisor::policy::Chosen;
use crate::advisor::policy::{self, Policy, Refusal, Source};
use crate::advisor::{MonteCarloJudge, Scope, SensorReport, evaluate_sizes};
use crate::cli::options::{MAX_RUNS, RunOptions, array_size};
use crate::cli::progress;
use crate::datasheet::Datasheet;
use crate::error::{Error, Result};
use crate::motion::source::{Motion, load_motion};
use crate::report::ReportFormat;
use crate::report::check::{Cost, MotionInfo, RunInfo, render};
use crate::sim::kf_terms::FilterVariant;

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum JudgeMode {
    /// The boundary table, with a fresh Monte Carlo where it cannot decide.
    Auto,
    /// The boundary table only.
    Table,
    /// A fresh Monte Carlo for every point.
    Fresh,
}

/// Options of `imucheck [check]`.
#[derive(Args, Debug, Clone)]
#[command(after_help = crate::units::UNITS_HELP)]
pub struct CheckArgs {
    /// Datasheet files (YAML, see datasheets/).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Array sizes to compare, e.g. 1,4,64 (default: each file's `array`).
    #[arg(long, value_delimiter = ',')]
    pub array: Option<Vec<String>>,
    /// Motions to judge on (repeatable, or comma-separated): car, quadcopter, both (the two), robot,
    /// fixed-wing, all (the four built in), or a motion file: a motion script (.yaml), a
    /// gnss-ins-sim motion definition or a Groves CSV profile (docs/interface.md "Your own motion").
    #[arg(long, value_delimiter = ',', default_value = "both")]
    pub profile: Vec<String>,
    /// Where verdicts come from.
    #[arg(long, value_enum, default_value = "auto")]
    pub mode: JudgeMode,
    #[command(flatten)]
    pub run: RunOptions,
    /// Report format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: ReportFormat,
    /// Verdicts only: no limits, plan or array search (much faster).
    #[arg(long)]
    pub no_advice: bool,
    /// A boundary table to answer from (boundary/PROFILE.tsv; once per profile).
    #[arg(long)]
    pub table: Vec<PathBuf>,
    /// Most runs a Monte Carlo verdict grows to where its 95 % score interval holds 2 (doubling
    /// from --runs); still holding 2 there, it is UNDECIDED [default: 8 x --runs].
    #[arg(long)]
    pub max_runs: Option<String>,
    /// Every Monte Carlo point at exactly --runs runs, as the study ran them: no early stop where a
    /// verdict is clear, no growth where it is not.
    #[arg(long)]
    pub fixed_runs: bool,
    /// Filters to judge with (comma-separated): basic (the study's 15 states), sf (21: + scale
    /// factors), sfc (33: + cross-coupling), full (42: + gyro g-dependence), or all. The verdicts are
    /// the smallest's; for a sensor failing with it, each richer one is the third remedy: its verdict
    /// without pre-calibration, what it still needs pre-calibrated, its smallest array (a fresh Monte
    /// Carlo; docs/interface.md "Richer filters").
    #[arg(long, value_delimiter = ',', default_value = "basic")]
    pub filter: Vec<String>,
    /// After the report, where the work went on stderr: Monte Carlo points, runs and seconds per
    /// phase (verdicts, retuning, each limit or margin, plan, array) and purpose (search step,
    /// verdict, confirmation, retuning, reused, cached), and the table's answers (also in the JSON
    /// report, `run.cost`).
    #[arg(long, short)]
    pub verbose: bool,
    /// Simulate every Monte Carlo point, reading nothing from the result cache and writing nothing to
    /// it (docs/interface.md "The result cache").
    #[arg(long)]
    pub no_cache: bool,
}

/// The filters `--filter` names, each once, smallest first (`all`: the
/// four).
fn filters(args: &[String]) -> Result<Vec<FilterVariant>> {
    let mut out: Vec<FilterVariant> = Vec::new();
    for a in args {
        let named: Vec<FilterVariant> = if a.trim() == "all" {
            FilterVariant::ALL.to_vec()
        } else {
            vec![crate::cli::options::filter_variant(a)?]
        };
        for v in named {
            if !out.contains(&v) {
                out.push(v);
            }
        }
    }
    out.sort_by_key(|v| v.n_states());
    Ok(out)
}

/// Runs the report's own verdicts may grow to by default: `--runs` times this.
/// Engineering choice (method.md §2 "Runs that adapt"): 100 runs doubled three times, 800, shrink
/// a score's interval by about sqrt(8) = 2.8.
pub const GROWTH: usize = 8;

/// `--max-runs` validated against `--runs` and `--fixed-runs`: the most
/// runs a verdict grows to (`runs`: never grown).
fn max_runs(args: &CheckArgs, runs: usize) -> Result<usize> {
    let Some(text) = &args.max_runs else {
        return Ok(if args.fixed_runs {
            runs
        } else {
            (GROWTH * runs).min(MAX_RUNS).max(runs)
        });
    };
    if args.fixed_runs {
        return Err(Error::flag(
            "--max-runs",
            "is not allowed with --fixed-runs (which never grows a verdict); drop one",
        ));
    }
    let n: usize = text
        .trim()
        .parse()
        .map_err(|_| Error::flag("--max-runs", format!("`{text}` is not a whole number")))?;
    if n < runs || n > MAX_RUNS {
        return Err(Error::flag(
            "--max-runs",
            format!("found {n}; allowed --runs ({runs}) to {MAX_RUNS}"),
        ));
    }
    Ok(n)
}

/// The most motions one check judges on. Engineering choice: each is a
/// whole evaluation per sensor (interface.md, `--profile`).
pub const MAX_MOTIONS: usize = 8;

/// The motions `--profile` names, in order, each once (`both` and `all`
/// expanded), the files read and checked.
fn load_motions(args: &[String]) -> Result<Vec<Motion>> {
    let mut wanted: Vec<&str> = Vec::new();
    for a in args {
        let a = a.trim();
        let expanded: &[&str] = match a {
            "both" => &["car", "quadcopter"],
            "all" => &crate::motion::builtin::BUILTIN_NAMES,
            _ => std::slice::from_ref(&a),
        };
        for &n in expanded {
            if !wanted.contains(&n) {
                wanted.push(n);
            }
        }
    }
    if wanted.len() > MAX_MOTIONS {
        return Err(Error::flag(
            "--profile",
            format!(
                "found {} motions; at most {MAX_MOTIONS} (each is a whole evaluation)",
                wanted.len()
            ),
        ));
    }
    let mut motions: Vec<Motion> = Vec::new();
    for n in wanted {
        let m = load_motion(n)?;
        if let Some(other) = motions.iter().find(|o| o.name == m.name) {
            return Err(Error::flag(
                "--profile",
                format!(
                    "two motions are named `{}` ({} and {}); reports and tables tell motions by name: rename one (a script's `name:`, else its file name)",
                    m.name,
                    other
                        .file
                        .as_ref()
                        .map_or("built in".into(), |f| f.display().to_string()),
                    m.file.as_ref().map_or("built in".into(), |f| f.display().to_string())
                ),
            ));
        }
        motions.push(m);
    }
    Ok(motions)
}

/// Read a boundary table file (once); its header names its motion.
fn load_table(path: &std::path::Path) -> Result<crate::boundary::lookup::Table> {
    crate::cli::boundary::read_table_file(path).map_err(|e| if e.field.is_none() { e.in_field("--table") } else { e })
}

/// Runs timed before the work starts where a point has more runs than
/// [`PROBE_FIRST_ABOVE`], in case no point is done when the announcement
/// is due. Engineering choice: a rough rate in a fraction of a second
/// (interface.md "Progress").
const PROBE_RUNS: usize = 4;

/// Above this many runs a point, [`PROBE_RUNS`] are timed before the work
/// starts. Engineering choice: a point of 1,000 runs takes about half a
/// second, well inside the wait before the announcement.
const PROBE_FIRST_ABOVE: usize = 1000;

/// Read every datasheet, reporting the problems of all of them at once.
/// A name that is no file but close to a command (`imucheck chek x.yaml`)
/// is said to be a mistyped command.
fn read_sheets(files: &[PathBuf]) -> Result<Vec<Datasheet>> {
    let mut sheets = Vec::new();
    let mut errors = Vec::new();
    for f in files {
        if !f.exists() {
            let name = f.to_string_lossy();
            let command = crate::cli::options::COMMANDS
                .iter()
                .find(|c| f.extension().is_none() && strsim::damerau_levenshtein(&name, c) <= 2);
            errors.push(Error::new(
                f,
                match command {
                    Some(c) => format!(
                        "there is no such datasheet file, nor a command `{name}`; did you mean `imucheck {c}`? (commands: {})",
                        crate::cli::options::COMMANDS.join(", ")
                    ),
                    None => "there is no such datasheet file (give the path of a YAML datasheet, e.g. datasheets/mpu9150.yaml)".into(),
                },
            ));
            continue;
        }
        match Datasheet::read(f) {
            Ok(s) => sheets.push(s),
            Err(e) => errors.extend(e.each().map(|x| Error {
                also: Vec::new(),
                ..x.clone()
            })),
        }
    }
    match Error::all(errors) {
        Some(e) => Err(e),
        None => Ok(sheets),
    }
}

/// The most array sizes one check compares: each is a whole evaluation
/// (verdicts and advice) per file.
/// Engineering choice (interface.md, `--array`).
pub const MAX_SIZES: usize = 32;

/// `--array` sizes without repeats, in the order given; more than
/// [`MAX_SIZES`] distinct sizes are refused.
fn distinct_sizes(sizes: Vec<u32>) -> Result<Vec<u32>> {
    let mut seen = std::collections::HashSet::new();
    let out: Vec<u32> = sizes.into_iter().filter(|n| seen.insert(*n)).collect();
    if out.len() > MAX_SIZES {
        return Err(Error::flag(
            "--array",
            format!(
                "found {} distinct sizes; at most {MAX_SIZES} (each is a whole evaluation)",
                out.len()
            ),
        ));
    }
    Ok(out)
}

impl From<JudgeMode> for Source {
    fn from(m: JudgeMode) -> Source {
        match m {
            JudgeMode::Auto => Source::Auto,
            JudgeMode::Table => Source::Table,
            JudgeMode::Fresh => Source::Fresh,
        }
    }
}

/// A policy's refusal as the option it concerns.
fn refused(r: Refusal) -> Error {
    match r {
        Refusal::TablesHoldDefaultsOnly => Error::flag(
            "--mode",
            "the boundary tables hold 100 runs, seed 1 and the default tuning only; drop --runs, --seed and the PSD options, or use --mode fresh",
        ),
        Refusal::NoTableFor(p) => Error::flag(
            "--table",
            format!("no table for the {p} profile: give --table boundary/{p}.tsv (or --profile to leave it out)"),
        ),
    }
}

/// A check as validated from its arguments: every option read and every
/// file loaded, before any simulation.
pub struct CheckConfig {
    pub runs: usize,
    pub seed: u64,
    pub tuning: crate::mc::point::BiasPsdTuning,
    /// The most runs a verdict grows to.
    pub max_runs: usize,
    /// `--array` sizes, else each datasheet's own.
    pub arrays: Option<Vec<u32>>,
    /// The filters asked, smallest first: the first makes the verdicts.
    pub filters: Vec<FilterVariant>,
    pub motions: Vec<Motion>,
    pub policy: Policy,
    pub sheets: Vec<Datasheet>,
    pub scope: Scope,
    pub mode: JudgeMode,
    pub fixed_runs: bool,
    pub no_cache: bool,
    pub verbose: bool,
}

impl CheckConfig {
    /// Read and check every option and file of `args`: a refused option
    /// comes before the datasheets' problems (all of them at once), a
    /// missing table after them ([`judge_all`]).
    pub fn from_args(args: &CheckArgs) -> Result<CheckConfig> {
        let (runs, seed, tuning) = args.run.validate()?;
        let max_runs = max_runs(args, runs)?;
        let arrays: Option<Vec<u32>> = match &args.array {
            None => None,
            Some(list) => Some(
                list.iter()
                    .map(|s| array_size(s))
                    .collect::<Result<Vec<u32>>>()
                    .and_then(distinct_sizes)?,
            ),
        };
        let filters = filters(&args.filter)?;
        let motions = load_motions(&args.profile)?;
        let names: Vec<&str> = motions.iter().map(|m| m.name.as_str()).collect();
        let given = args.table.iter().map(|p| load_table(p)).collect::<Result<Vec<_>>>()?;
        policy::tables_match_motions(&given, &motions, &args.table)?;
        policy::tables_match_filter(&given, filters[0], &args.table)?;
        for m in &motions {
            for w in &m.warnings {
                eprintln!("imucheck: warning: motion {}: {w}", m.name);
            }
        }
        let policy = Policy::new(args.mode.into(), (runs, seed, &tuning, filters[0]), &names, given)?;
        if let Some(r @ Refusal::TablesHoldDefaultsOnly) = policy.refusal(&names) {
            return Err(refused(r));
        }
        let sheets = read_sheets(&args.files)?;
        Ok(CheckConfig {
            runs,
            seed,
            tuning,
            max_runs,
            arrays,
            filters,
            motions,
            policy,
            sheets,
            scope: if args.no_advice {
                Scope::VerdictsOnly
            } else {
                Scope::Full
            },
            mode: args.mode,
            fixed_runs: args.fixed_runs,
            no_cache: args.no_cache,
            verbose: args.verbose,
        })
    }

    fn names(&self) -> Vec<&str> {
        self.motions.iter().map(|m| m.name.as_str()).collect()
    }

    /// The array sizes a datasheet is judged at.
    fn sizes(&self, sheet: &Datasheet) -> Vec<u32> {
        self.arrays.clone().unwrap_or_else(|| vec![sheet.array])
    }

    /// The work expected before it starts (interface.md "Progress"): the
    /// points of each sensor and size, and of the third remedy for each
    /// the basic filter may fail.
    fn expected(&self) -> progress::Expected {
        let names = self.names();
        let sizes = self.arrays.as_ref().map_or(1, Vec::len) as u64;
        let basic_points: u64 = self
            .sheets
            .iter()
            .map(|s| sizes * progress::expected_points(names.len(), s.typical_sds().is_some(), self.scope))
            .sum();
        // The third remedy is searched for a sensor the basic filter
        // fails: where a table answers every profile, those its best guess
        // fails.
        let may_fail = |sds: &crate::mc::point::ErrorSds| {
            names.iter().any(|n| {
                self.policy
                    .tables
                    .iter()
                    .find(|t| t.spec.profile == *n)
                    .map(|t| crate::boundary::lookup::lookup(t, sds))
                    .is_none_or(|a| !a.score.is_finite() || !a.pass)
            })
        };
        let filter_points: u64 = match self.scope {
            Scope::Full if self.filters.len() > 1 => {
                self.sheets
                    .iter()
                    .flat_map(|s| self.sizes(s).into_iter().map(move |n| s.sds.array(n)))
                    .filter(|sds| may_fail(sds))
                    .count() as u64
                    * progress::expected_filter_points(names.len())
            }
            _ => 0,
        };
        progress::expected(
            basic_points,
            filter_points,
            &self.filters[1..],
            self.runs,
            self.fixed_runs,
        )
    }
}

/// A check's reports and what the report says of the run.
pub struct Checked {
    pub reports: Vec<SensorReport>,
    pub info: RunInfo,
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
    let chosen = config.policy.judge(&judge);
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
            reports.extend(evaluate_sizes(chosen.as_judge(), sheet, sizes, scope, &stage));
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
    Ok(Checked { reports, info })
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
    let Checked { reports, info } = judge_all(config)?;
    crate::out!("{}", render(args.format, &reports, &info)?);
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
