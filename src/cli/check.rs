//! `imucheck [check] FILE.yaml...`: verdicts, advice and reports for
//! datasheets (interface.md), in table, markdown, JSON or YAML form.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::advisor::datasheet::Datasheet;
use crate::advisor::policy::Chosen;
use crate::advisor::policy::{Policy, Refusal, Source};
use crate::advisor::{MonteCarloJudge, Scope, SensorReport, evaluate_sizes};
use crate::cli::options::{MAX_RUNS, RunOptions, array_size};
use crate::cli::report::check::{Cost, MotionInfo, RunInfo, render};
use crate::error::{Error, Result};
use crate::motion::source::{Motion, MotionKind, load_motion};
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

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum ReportFormat {
    Table,
    Markdown,
    Json,
    Yaml,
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

/// A table given must hold the filter the verdicts are made with.
fn tables_match_filter(
    tables: &[crate::boundary::lookup::Table],
    filter: FilterVariant,
    paths: &[PathBuf],
) -> Result<()> {
    for (t, path) in tables.iter().zip(paths) {
        if t.spec.filter != filter {
            return Err(Error::new(
                path,
                format!(
                    "the table was built with the {} filter and the verdicts are the {} filter's (the smallest --filter): give --filter {} or a table built with `boundary build --filter {}`",
                    t.spec.filter.name(),
                    filter.name(),
                    t.spec.filter.name(),
                    filter.name()
                ),
            )
            .in_field("--table"));
        }
    }
    Ok(())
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

/// A table given for a user motion must have been built on that motion:
/// its `# motion:` fingerprint is the motion's.
fn tables_match_motions(
    tables: &[crate::boundary::lookup::Table],
    motions: &[Motion],
    paths: &[PathBuf],
) -> Result<()> {
    for (t, path) in tables.iter().zip(paths) {
        let Some(fp) = t.spec.motion else {
            continue;
        };
        let Some(m) = motions.iter().find(|m| m.name == t.spec.profile) else {
            return Err(Error::new(
                path,
                format!(
                    "the table is for the motion `{}`, which no --profile names: add --profile with that motion's file",
                    t.spec.profile
                ),
            )
            .in_field("--table"));
        };
        let own = crate::boundary::fingerprint(&m.profile);
        if m.kind == MotionKind::BuiltIn || own != fp {
            return Err(Error::new(
                path,
                format!(
                    "the table was built on another motion named `{}` (fingerprint {fp:016x}; this motion's is {own:016x}): the motion file changed since; rebuild the table with `imucheck boundary build --profile {} --out {}`",
                    t.spec.profile,
                    m.file.as_ref().map_or(m.name.clone(), |f| f.display().to_string()),
                    path.display()
                ),
            )
            .in_field("--table"));
        }
    }
    Ok(())
}

/// Read a boundary table file (once); its header names its motion.
fn load_table(path: &std::path::Path) -> Result<crate::boundary::lookup::Table> {
    crate::cli::boundary::read_table_file(path).map_err(|e| if e.field.is_none() { e.in_field("--table") } else { e })
}

/// Runs timed to estimate a long fresh Monte Carlo before it starts.
/// Engineering choice: a rough rate in a fraction of a second, for an estimate announced only
/// above a minute (interface.md, "long work").
const PROBE_RUNS: usize = 4;

/// A duration for people: seconds, minutes or hours.
fn duration_text(secs: f64) -> String {
    if secs < 90.0 {
        format!("{secs:.0} s")
    } else if secs < 5400.0 {
        format!("{:.0} min", secs / 60.0)
    } else {
        format!("{:.1} h", secs / 3600.0)
    }
}

/// Monte Carlo points a sensor's evaluation at one array size is expected
/// to take, for the progress bar's estimate: the verdict, the verdict at
/// typical values of missing figures, and, with advice, about seven
/// points per parameter and profile, the binding checks and the plan. An
/// engineering estimate for the progress bar only (it grows the bar when
/// the work runs past it): the MPU-9150's check is estimated at 156 points.
fn points_estimate(profiles: usize, sheet: &Datasheet, sizes: usize, scope: Scope) -> u64 {
    let p = profiles as u64;
    let typical = if sheet.typical_sds().is_some() { p } else { 0 };
    let per_size = p
        + typical
        + match scope {
            Scope::Full => 7 * 7 * p + 4 * p + 30,
            Scope::VerdictsOnly => 0,
        };
    let array = if scope == Scope::Full { 8 * p } else { 0 };
    per_size * sizes as u64 + array
}

/// Read every datasheet, reporting the problems of all of them at once.
/// A name that is no file but close to a command (`imucheck chek x.yaml`)
/// is said to be a mistyped command.
fn read_sheets(files: &[PathBuf]) -> Result<Vec<Datasheet>> {
    let mut sheets = Vec::new();
    let mut errors = Vec::new();
    for f in files {
        if !f.exists() {
            let name = f.to_string_lossy();
            let command = crate::cli::COMMANDS
                .iter()
                .find(|c| f.extension().is_none() && strsim::damerau_levenshtein(&name, c) <= 2);
            errors.push(Error::new(
                f,
                match command {
                    Some(c) => format!(
                        "there is no such datasheet file, nor a command `{name}`; did you mean `imucheck {c}`? (commands: {})",
                        crate::cli::COMMANDS.join(", ")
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

/// Run `check`: exit 0 when every sensor passes every profile, else 1.
pub fn cmd_check(args: &CheckArgs) -> Result<i32> {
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
    let filter = filters[0];
    let motions = load_motions(&args.profile)?;
    let names: Vec<&str> = motions.iter().map(|m| m.name.as_str()).collect();
    let given = args.table.iter().map(|p| load_table(p)).collect::<Result<Vec<_>>>()?;
    tables_match_motions(&given, &motions, &args.table)?;
    tables_match_filter(&given, filter, &args.table)?;
    for m in &motions {
        for w in &m.warnings {
            eprintln!("imucheck: warning: motion {}: {w}", m.name);
        }
    }
    let policy = Policy::new(args.mode.into(), (runs, seed, &tuning, filter), &names, given)?;
    // Refused options come before the datasheets' problems; a missing
    // table after them.
    if let Some(r @ Refusal::TablesHoldDefaultsOnly) = policy.refusal(&names) {
        return Err(refused(r));
    }
    let sheets = read_sheets(&args.files)?;
    let scope = if args.no_advice {
        Scope::VerdictsOnly
    } else {
        Scope::Full
    };
    // The number of points bisection needs is known only roughly: the bar
    // shows an estimate (and its ETA), grown if the work runs past it.
    // indicatif hides it when stderr is not a terminal.
    let estimate: u64 = sheets
        .iter()
        .map(|s| {
            let sizes = arrays.as_ref().map_or(1, Vec::len);
            points_estimate(names.len(), s, sizes, scope)
        })
        .sum();
    // Long work is announced before it starts (issue 20 §5): a fresh Monte
    // Carlo's points times its runs at the rate measured here, on a few
    // runs of the first sensor.
    let fresh_only = !policy.uses_tables();
    let cache = if args.no_cache { None } else { crate::cli::open_cache()? };
    let judge_with = |filter: FilterVariant| -> Result<MonteCarloJudge> {
        let mut judge = MonteCarloJudge::on_motions(&motions, runs, seed, tuning)?;
        judge.cache = cache.clone();
        judge.early = !args.fixed_runs;
        judge.max_runs = max_runs;
        judge.filter = filter;
        Ok(judge)
    };
    let mut judge = judge_with(filter)?;
    // The third remedy's: a judge (and memory) per richer filter.
    let mut richer = filters[1..]
        .iter()
        .map(|&v| judge_with(v))
        .collect::<Result<Vec<_>>>()?;
    // Timed on the judge itself, so its profile is prepared once.
    let expected_secs = match (fresh_only, names.first(), sheets.first()) {
        (true, Some(name), Some(sheet)) => judge
            .seconds_per_run(name, &sheet.sds, PROBE_RUNS)
            .map(|per_run| estimate as f64 * runs as f64 * per_run),
        _ => None,
    };
    if let Some(secs) = expected_secs.filter(|&s| s > 60.0) {
        eprintln!(
            "imucheck: about {estimate} Monte Carlo point{} of {runs} runs ahead: about {} at the rate measured on this machine ({} threads); fewer --runs, or --mode auto with the defaults, answer sooner",
            if estimate == 1 { "" } else { "s" },
            duration_text(secs),
            rayon::current_num_threads()
        );
    }
    let bar = indicatif::ProgressBar::new(estimate.max(1));
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{spinner} {msg}: {pos}/~{len} Monte Carlo points ({prefix}, {per_sec}), {elapsed}, about {eta} left",
    ) {
        bar.set_style(style);
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar.set_message("Monte Carlo points");
    let counter = bar.clone();
    // indicatif draws nothing when stderr is not a terminal: long work
    // piped gets a line every 30 s instead.
    let lines = {
        use std::io::IsTerminal;
        (expected_secs.is_some_and(|s| s > 60.0) || (!richer.is_empty() && scope == Scope::Full))
            && !std::io::stderr().is_terminal()
    };
    let started = std::time::Instant::now();
    let last_line = std::sync::Arc::new(std::sync::Mutex::new(started));
    let runs_done = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let progress = || -> Box<dyn Fn(usize) + Sync> {
        let (counter, last_line, runs_done) = (counter.clone(), last_line.clone(), runs_done.clone());
        progress_callback(counter, lines, started, last_line, runs_done)
    };
    judge.on_point = Some(progress());
    for j in &mut richer {
        j.on_point = Some(progress());
    }
    if let Some(r) = policy.refusal(&names) {
        return Err(refused(r));
    }
    let method = policy.method_text(&names);
    let table_names = policy.table_names(&names);
    let chosen = policy.judge(&judge);
    let mut reports = Vec::new();
    for sheet in &sheets {
        let sizes = arrays.clone().unwrap_or_else(|| vec![sheet.array]);
        reports.extend(evaluate_sizes(chosen.as_judge(), sheet, &sizes, scope, &|stage| {
            bar.set_message(stage.to_string())
        }));
    }
    // The third remedy: for a sensor the smallest filter fails, each
    // richer one asked for (issue 24 §3).
    let richer_judges: Vec<&dyn crate::advisor::Judge> =
        richer.iter().map(|j| j as &dyn crate::advisor::Judge).collect();
    // Every sensor its own tuning fails gets them, a retuning rescuing it
    // or not: the report says beside them when one does.
    let needing = reports.iter().filter(|r| !r.pass()).count();
    if !richer_judges.is_empty() && needing > 0 && scope == Scope::Full {
        // Long work is announced when it starts, for the work it is:
        // measured, the MPU-9150's third remedy with the three richer
        // filters (README "Speed").
        eprintln!(
            "imucheck: the third remedy (--filter {}) for {needing} sensor{} its own tuning fails: a fresh Monte Carlo search per richer filter, about a minute each on a small machine",
            filters.iter().map(|v| v.name()).collect::<Vec<_>>().join(","),
            if needing == 1 { "" } else { "s" }
        );
    }
    if !richer_judges.is_empty() {
        for r in reports.iter_mut().filter(|r| !r.pass()) {
            r.filters = crate::advisor::filter_remedies(&richer_judges, &r.sheet, r.array, scope, &|stage| {
                bar.set_message(stage.to_string())
            });
        }
    }
    bar.finish_and_clear();
    let count = |f: fn(&MonteCarloJudge) -> u64| f(&judge) + richer.iter().map(f).sum::<u64>();
    // Only with --verbose: the report itself is the same whatever the
    // cache held and however long it took.
    let cost = args.verbose.then(|| Cost {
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
    });
    let info = RunInfo {
        runs,
        max_runs,
        early: !args.fixed_runs,
        seed,
        mode: Source::from(args.mode).name(),
        method,
        profiles: names.iter().map(|n| n.to_string()).collect(),
        motions: motions.iter().map(MotionInfo::of).collect(),
        tuning,
        scope,
        simulated: count(|j| j.simulated.load(std::sync::atomic::Ordering::Relaxed)),
        simulated_runs: count(|j| j.simulated_runs.load(std::sync::atomic::Ordering::Relaxed)),
        filters: filters.clone(),
        tables: table_names,
        cost,
    };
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

/// The progress bar's callback after each Monte Carlo point (its runs):
/// counts the runs, and where stderr is no terminal (`lines`) prints a
/// line every 30 s.
fn progress_callback(
    counter: indicatif::ProgressBar,
    lines: bool,
    started: std::time::Instant,
    last_line: std::sync::Arc<std::sync::Mutex<std::time::Instant>>,
    runs_done: std::sync::Arc<std::sync::atomic::AtomicUsize>,
) -> Box<dyn Fn(usize) + Sync> {
    Box::new(move |point_runs| {
        // The runs so far: a point stopped early adds fewer, a verdict
        // grown more (method.md §2 "Runs that adapt").
        let total = runs_done.fetch_add(point_runs, std::sync::atomic::Ordering::Relaxed) + point_runs;
        counter.set_prefix(format!("{total} runs"));
        let estimate = counter.length().unwrap_or(0);
        let done = counter.position() + 1;
        if lines
            && let Ok(mut last) = last_line.lock()
            && last.elapsed().as_secs() >= 30
        {
            *last = std::time::Instant::now();
            let so_far = duration_text(started.elapsed().as_secs_f64());
            if done <= estimate {
                eprintln!("imucheck: {done}/~{estimate} Monte Carlo points ({total} runs), {so_far} so far");
            } else {
                eprintln!(
                    "imucheck: {done} Monte Carlo points ({total} runs), past the estimate of {estimate}, {so_far} so far"
                );
            }
        }
        // Past the estimate the bar shows no total (a total that grew with
        // the count would say nothing): the points so far, the time.
        if done == estimate + 1
            && let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
                "{{spinner}} {{msg}}: {{pos}} Monte Carlo points ({{prefix}}), past the estimate of {estimate}, {{elapsed}}"
            ))
        {
            counter.set_style(style);
        }
        counter.inc(1);
    })
}
