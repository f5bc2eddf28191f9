//! A check's options validated and its files read, before any simulation
//! ([`CheckConfig::from_args`]): every problem named with its option or
//! file, the datasheets' all at once.

use std::path::PathBuf;

use crate::advisor::Scope;
use crate::advisor::policy::{self, Policy, Refusal};
use crate::cli::check_args::{CheckArgs, JudgeMode};
use crate::cli::options::{MAX_RUNS, array_size};
use crate::cli::progress;
use crate::datasheet::Datasheet;
use crate::error::{Error, Result};
use crate::motion::source::{Motion, load_motion};
use crate::sim::kf_terms::FilterVariant;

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

/// A policy's refusal as the option it concerns.
pub(super) fn refused(r: Refusal) -> Error {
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
    /// The HTML review page is asked for: the searches' answers are
    /// recorded and the page's figures drawn.
    pub review: bool,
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
            review: args.format == crate::report::ReportFormat::Html,
        })
    }

    pub(super) fn names(&self) -> Vec<&str> {
        self.motions.iter().map(|m| m.name.as_str()).collect()
    }

    /// The array sizes a datasheet is judged at.
    pub(super) fn sizes(&self, sheet: &Datasheet) -> Vec<u32> {
        self.arrays.clone().unwrap_or_else(|| vec![sheet.array])
    }

    /// The work expected before it starts (interface.md "Progress"): the
    /// points of each sensor and size, and of the third remedy for each
    /// the basic filter may fail.
    pub(super) fn expected(&self) -> progress::Expected {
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
