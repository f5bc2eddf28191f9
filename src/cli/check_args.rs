//! The options of `imucheck [check]` as clap reads them.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::advisor::policy::Source;
use crate::cli::options::RunOptions;
use crate::report::ReportFormat;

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

impl From<JudgeMode> for Source {
    fn from(m: JudgeMode) -> Source {
        match m {
            JudgeMode::Auto => Source::Auto,
            JudgeMode::Table => Source::Table,
            JudgeMode::Fresh => Source::Fresh,
        }
    }
}
