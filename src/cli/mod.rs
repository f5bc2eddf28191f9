//! Command-line interface: clap structs ("low" arguments) and the
//! commands that turn them into validated runs.

pub mod boundary;
pub mod check;
pub mod options;
pub mod plot;
pub mod progress;
pub mod report;
pub mod scenario;
pub mod simulate;
pub mod trace;

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand};

use crate::cli::scenario::Scenario;
use crate::error::{Error, Result};
use crate::mc::run::RunOutcome;
use crate::motion::source::load_profile;
use crate::motion::stats::MotionStats;
use crate::motion::truth::Truth;

/// imucheck: can a basic INS/GNSS Kalman filter calibrate this IMU in-run?
#[derive(Parser, Debug)]
///
/// `imucheck FILE.yaml...` is `imucheck check FILE.yaml...`: check's
/// options are the top level's too, so shell completions offer them there.
#[command(
    name = "imucheck",
    version,
    about,
    long_about = None,
    args_override_self = true,
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// `check`'s arguments, when no command is named.
    #[command(flatten)]
    pub check: crate::cli::check::CheckArgs,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a motion (built-in, motion script, gnss-ins-sim definition or Groves CSV), export it in Groves' CSV format and print its statistics (k_f, k_w).
    Profile {
        /// A built-in motion (car, quadcopter, robot, fixed-wing) or a motion file.
        motion: String,
        /// Print the built-in motion's script (a start for your own) instead.
        #[arg(long)]
        script: bool,
        /// Write the profile to this CSV file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print duration, speed range, k_f and k_w.
        #[arg(long)]
        stats: bool,
    },
    /// The precomputed pass/fail boundary: build a profile's table, merge shards.
    Boundary {
        #[command(subcommand)]
        action: crate::cli::boundary::BoundaryCommand,
    },
    /// Judge datasheets (the default command): verdicts, advice, reports; exit 0 all pass, 1 any fails, 3 a pass rests on an unsure table answer.
    Check(Box<crate::cli::check::CheckArgs>),
    /// Print shell completions.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// One Monte Carlo point, every parameter explicit; exit 0 pass, 1 fail.
    Simulate(Box<crate::cli::simulate::SimulateArgs>),
    /// The result cache of Monte Carlo points already computed: its size, or clear it.
    Cache {
        #[arg(value_enum)]
        action: CacheAction,
    },
    /// One deterministic run with fixed IMU errors, written as oracle-format CSV files.
    Trace {
        /// Scenario file (YAML, SI units, Groves' configuration names).
        scenario: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
}

/// `imucheck cache ...`.
#[derive(Clone, Copy, Debug, clap::ValueEnum, PartialEq, Eq)]
pub enum CacheAction {
    /// Where the cache is, its entries and size, and its bound.
    Stats,
    /// Remove every entry.
    Clear,
}

/// The subcommands, for "did you mean".
pub const COMMANDS: [&str; 8] = [
    "profile",
    "trace",
    "simulate",
    "check",
    "boundary",
    "cache",
    "completions",
    "help",
];

/// Exit status of a command that ran: 0 ok / pass, 1 fail.
pub type Status = i32;

/// Run the parsed command line.
pub fn run(cli: Cli) -> Result<Status> {
    let Some(command) = cli.command else {
        return crate::cli::check::cmd_check(&cli.check);
    };
    match command {
        Command::Profile {
            motion,
            script,
            out,
            stats,
        } => cmd_profile(&motion, script, out.as_deref(), stats),
        Command::Trace { scenario, out } => cmd_trace(&scenario, &out),
        Command::Simulate(args) => crate::cli::simulate::cmd_simulate(&args),
        Command::Check(args) => crate::cli::check::cmd_check(&args),
        Command::Boundary { action } => crate::cli::boundary::cmd_boundary(&action),
        Command::Cache { action } => cmd_cache(action),
        Command::Completions { shell } => {
            use clap::CommandFactory;
            clap_complete::generate(shell, &mut Cli::command(), "imucheck", &mut std::io::stdout());
            Ok(0)
        }
    }
}

/// The result cache of this environment (interface.md "The result
/// cache"), or None where it is off; an unreadable size bound is an
/// error.
pub fn open_cache() -> Result<Option<std::sync::Arc<crate::advisor::cache::DiskCache>>> {
    let env = |e: String| Error::new("<environment>", e);
    let max = crate::advisor::cache::max_bytes().map_err(env)?;
    Ok(crate::advisor::cache::default_dir()
        .map_err(env)?
        .map(|d| std::sync::Arc::new(crate::advisor::cache::DiskCache::new(&d, max))))
}

fn cmd_cache(action: CacheAction) -> Result<Status> {
    let Some(cache) = open_cache()? else {
        crate::outln!("the result cache is off (IMUCHECK_CACHE=off, or no home folder known)");
        return Ok(0);
    };
    let dir = cache.dir().display().to_string();
    match action {
        CacheAction::Stats => {
            let s = cache.stats();
            crate::outln!("folder   {dir}");
            crate::outln!("entries  {}", s.entries);
            crate::outln!("size     {:.1} MB", s.bytes as f64 / (1 << 20) as f64);
            crate::outln!(
                "bound    {:.1} MB (IMUCHECK_CACHE_MAX_MB; the least recently used go first)",
                crate::advisor::cache::max_bytes().unwrap_or(0) as f64 / (1 << 20) as f64
            );
            crate::outln!("engine   {}", crate::advisor::cache::ENGINE);
        }
        CacheAction::Clear => {
            let n = cache.clear().map_err(|e| Error::io(Path::new(&dir), &e))?;
            crate::outln!("removed {n} entries from {dir}");
        }
    }
    Ok(0)
}

fn cmd_profile(which: &str, script: bool, out: Option<&Path>, stats: bool) -> Result<Status> {
    if script {
        let text = crate::motion::builtin::builtin_script(which).ok_or_else(|| {
            Error::flag(
                "--script",
                format!(
                    "`{which}` is not a built-in motion; built in: {}",
                    crate::motion::source::builtin_names_text()
                ),
            )
        })?;
        crate::out!("{text}");
        return Ok(0);
    }
    let motion = crate::motion::source::load_motion(which)?;
    for w in &motion.warnings {
        eprintln!("imucheck: warning: {}: {w}", motion.name);
    }
    let profile = &motion.profile;
    if let Some(path) = out {
        std::fs::write(path, profile.to_csv()).map_err(|e| Error::io(path, &e))?;
        eprintln!("wrote {} ({} epochs)", path.display(), profile.rows.len());
    }
    if stats || out.is_none() {
        let s = MotionStats::of(&Truth::from_profile(profile));
        let rate = (profile.rows.len() - 1) as f64 / s.duration.max(f64::MIN_POSITIVE);
        crate::outln!("profile    {} ({})", motion.name, motion.kind.describe());
        crate::outln!(
            "duration   {:.2} s ({} epochs at {} Hz)",
            s.duration,
            profile.rows.len(),
            crate::fmt::fmt_g(rate.round())
        );
        crate::outln!("speed      {:.2} to {:.2} m/s", s.speed_min, s.speed_max);
        let (a, w) = (s.k_f_axes, s.k_w_axes);
        crate::outln!(
            "k_f        {:.4} m/s^2  (x {:.4}, y {:.4}, z {:.4})",
            s.k_f,
            a.x,
            a.y,
            a.z
        );
        crate::outln!(
            "k_w        {:.6} rad/s  (x {:.6}, y {:.6}, z {:.6})",
            s.k_w,
            w.x,
            w.y,
            w.z
        );
        crate::outln!(
            "peak acceleration {:.3} m/s^2 (1 s mean)",
            crate::motion::validate::peak_acceleration(profile)
        );
    }
    Ok(0)
}

fn cmd_trace(scenario_path: &Path, out: &Path) -> Result<Status> {
    let scenario = Scenario::read(scenario_path)?;
    let profile = load_profile(&scenario.profile).map_err(|mut e| {
        if e.file == Path::new("<profile>") {
            e.file = scenario_path.to_path_buf();
            e.field = Some("profile".into());
        }
        e
    })?;
    let truth = Truth::from_profile(&profile);
    let summary = crate::cli::trace::write_trace(&scenario, &truth, out)?;
    let d = summary.final_delta_r_eb_n;
    match summary.outcome {
        RunOutcome::Completed => {
            crate::outln!(
                "trace: {} epochs written to {}; final position error N {:.6} E {:.6} D {:.6} m",
                summary.epochs,
                out.display(),
                d.x,
                d.y,
                d.z
            );
            Ok(0)
        }
        RunOutcome::Diverged { t, reason } => {
            crate::outln!(
                "trace: run diverged at t = {t} s ({reason}); {} epochs written to {}",
                summary.epochs,
                out.display()
            );
            Ok(1)
        }
    }
}

/// Write `text` to standard output. A closed pipe (`imucheck ... | head`)
/// ends the output quietly: the command still exits with its verdict's
/// status, never a panic.
pub fn out(text: &str) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    if let Err(e) = o.write_all(text.as_bytes()).and_then(|()| o.flush())
        && e.kind() != std::io::ErrorKind::BrokenPipe
    {
        eprintln!("imucheck: <stdout>: {e}");
    }
}

/// `print!` through [`out`].
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => { $crate::cli::out(&format!($($arg)*)) };
}

/// `println!` through [`out`].
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => { $crate::cli::out(&format!("{}\n", format!($($arg)*))) };
}
