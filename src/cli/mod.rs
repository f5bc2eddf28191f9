//! Command-line interface: clap structs ("low" arguments) and the
//! commands that turn them into validated runs.

pub mod boundary;
pub mod cache;
pub mod check;
pub mod check_args;
pub mod check_config;
pub mod man;
pub mod options;
pub mod output;
pub mod profile;
pub mod progress;
pub mod scenario;
pub mod simulate;
pub mod trace;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::error::Result;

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
    /// Judge datasheets (the default command): verdicts, advice, reports.
    Check(Box<crate::cli::check::CheckArgs>),
    /// Print shell completions.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// One Monte Carlo point, every parameter explicit.
    Simulate(Box<crate::cli::simulate::SimulateArgs>),
    /// The result cache of Monte Carlo points already computed: its size, or clear it.
    Cache {
        #[arg(value_enum)]
        action: cache::CacheAction,
    },
    /// Print the manual page (roff) of imucheck, or of one of its commands: `imucheck man > imucheck.1; man ./imucheck.1`.
    Man {
        /// The command whose page to print (check, simulate, ...); none: imucheck's own.
        command: Option<String>,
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

/// The exit statuses `check` (and a bare `imucheck FILE.yaml`) ends with,
/// in docs/interface.md "Exit status"'s order and words.
pub const CHECK_EXITS: &str = "Exit status:
  0  every sensor passes every profile asked for
  1  some sensor fails some profile
  2  bad input or usage: the message names the file, line and field
  3  --mode table: no sensor fails for sure, but some verdict rests on a table answer the table is unsure of
  4  no sensor fails for sure, but one that passes fails at its grade's typical values of the figures its datasheet leaves out (\"PASS only if\")
  5  no sensor fails for sure, but some verdict is UNDECIDED at --max-runs";

/// `simulate`'s exit statuses (docs/interface.md "Exit status").
pub const SIMULATE_EXITS: &str = "Exit status:
  0  the point passes
  1  the point fails
  2  bad input or usage: the message names the file, line and field";

/// `trace`'s exit statuses (docs/interface.md "Exit status").
pub const TRACE_EXITS: &str = "Exit status:
  0  the run completed and its files are written
  1  the run diverged (its files are written up to there)
  2  bad input or usage: the message names the file, line and field";

/// The other commands' exit statuses (docs/interface.md "Exit status").
pub const OTHER_EXITS: &str = "Exit status:
  0  done
  2  bad input or usage: the message names the file, line and field";

/// The command line as the binary parses it: [`Cli`] with every command's
/// exit statuses after its help (and the top level's, which is `check`'s).
pub fn command() -> clap::Command {
    use clap::CommandFactory;
    fn with(c: clap::Command, exits: &'static str) -> clap::Command {
        let text = match c.get_after_help() {
            Some(h) => format!("{h}\n\n{exits}"),
            None => exits.to_owned(),
        };
        c.after_help(text)
    }
    let mut cmd = with(Cli::command(), CHECK_EXITS);
    let names: Vec<String> = cmd.get_subcommands().map(|c| c.get_name().to_owned()).collect();
    for name in names {
        let exits = match name.as_str() {
            "check" => CHECK_EXITS,
            "simulate" => SIMULATE_EXITS,
            "trace" => TRACE_EXITS,
            _ => OTHER_EXITS,
        };
        cmd = cmd.mut_subcommand(name, |c| with(c, exits));
    }
    cmd
}

/// Run the parsed command line.
pub fn run(cli: Cli) -> Result<output::Status> {
    let Some(command) = cli.command else {
        return crate::cli::check::cmd_check(&cli.check);
    };
    match command {
        Command::Profile {
            motion,
            script,
            out,
            stats,
        } => profile::cmd_profile(&motion, script, out.as_deref(), stats),
        Command::Trace { scenario, out } => trace::cmd_trace(&scenario, &out),
        Command::Simulate(args) => crate::cli::simulate::cmd_simulate(&args),
        Command::Check(args) => crate::cli::check::cmd_check(&args),
        Command::Boundary { action } => crate::cli::boundary::cmd_boundary(&action),
        Command::Cache { action } => cache::cmd_cache(action),
        Command::Man { command } => {
            crate::out!("{}", man::page(&self::command(), command.as_deref())?);
            Ok(0)
        }
        Command::Completions { shell } => {
            clap_complete::generate(shell, &mut self::command(), "imucheck", &mut std::io::stdout());
            Ok(0)
        }
    }
}
