//! `imucheck boundary build|merge`: compute the boundary table of a
//! profile (resumable, shardable) and join shards.

use std::path::PathBuf;

use clap::Subcommand;

use crate::boundary::table::parse_shard;
use crate::boundary::{build, compute_point, merge, table_spec};
use crate::error::{Error, Result};
use crate::mc::montecarlo::PreparedProfile;
use crate::motion::builtin;

#[derive(Subcommand, Debug)]
pub enum BoundaryCommand {
    /// Compute a profile's table, each point appended as soon as it is done.
    Build {
        /// car or quadcopter.
        #[arg(long)]
        profile: String,
        /// The table file to write (boundary/PROFILE.tsv).
        #[arg(long)]
        out: PathBuf,
        /// Continue an existing file (its header must match).
        #[arg(long)]
        resume: bool,
        /// Compute only every N-th point from the K-th: K/N (1 <= K <= N).
        #[arg(long)]
        shard: Option<String>,
    },
    /// Coverage, pass fraction per slice, and the largest passing gyro bias per accel bias.
    Show {
        /// car or quadcopter.
        #[arg(long, default_value = "car")]
        profile: String,
        /// The table file (default boundary/PROFILE.tsv).
        #[arg(long)]
        table: Option<PathBuf>,
    },
    /// Join shard files into one table; refuses gaps, duplicates and mismatched headers.
    Merge {
        /// car or quadcopter.
        #[arg(long)]
        profile: String,
        /// The merged table to write.
        #[arg(long)]
        out: PathBuf,
        /// The shard files.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
}

pub fn cmd_boundary(cmd: &BoundaryCommand) -> Result<i32> {
    match cmd {
        BoundaryCommand::Build {
            profile,
            out,
            resume,
            shard,
        } => {
            let spec = table_spec(profile).map_err(|m| Error::flag("--profile", m))?;
            let shard = shard
                .as_deref()
                .map(|s| {
                    parse_shard(s)
                        .ok_or_else(|| Error::flag("--shard", format!("`{s}` is not K/N with 1 <= K <= N (e.g. 3/8)")))
                })
                .transpose()?;
            let motion = builtin::builtin(profile).expect("checked");
            let prep = PreparedProfile::new(profile, &motion.render())?;
            let bar = indicatif::ProgressBar::new(0);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} {msg} ({per_sec}), {elapsed} so far, about {eta} left",
            ) {
                bar.set_style(style);
            }
            bar.set_message("points");
            let computed = build(
                &spec,
                out,
                *resume,
                shard,
                &|i, g| compute_point(&prep, &spec, i, g),
                &|stage, done, total| {
                    if stage == crate::boundary::refine::Stage::Edges && bar.message() == "points" {
                        bar.set_message("edges refined");
                        bar.reset();
                    }
                    bar.set_length(total as u64);
                    bar.set_position(done as u64);
                },
            )?;
            bar.finish_and_clear();
            eprintln!("{}: {computed} points computed (grid and refinement)", out.display());
            Ok(0)
        }
        BoundaryCommand::Show { profile, table } => {
            let spec = table_spec(profile).map_err(|m| Error::flag("--profile", m))?;
            let path = table
                .clone()
                .unwrap_or_else(|| PathBuf::from(format!("boundary/{profile}.tsv")));
            let file = crate::boundary::table::read_table(&path, &spec)?;
            let t = crate::boundary::lookup::Table::new(spec, file);
            print!("{}", show_text(&crate::boundary::summary::summarize(&t), profile));
            Ok(0)
        }
        BoundaryCommand::Merge { profile, out, shards } => {
            let spec = table_spec(profile).map_err(|m| Error::flag("--profile", m))?;
            let paths: Vec<&std::path::Path> = shards.iter().map(PathBuf::as_path).collect();
            merge(&spec, &paths, out)?;
            eprintln!("{}: merged {} shards", out.display(), shards.len());
            Ok(0)
        }
    }
}

/// The summary for people.
fn show_text(s: &crate::boundary::summary::Summary, profile: &str) -> String {
    use crate::fmt::fmt_g;
    let pct = |a: usize, b: usize| {
        if b == 0 {
            "-".to_string()
        } else {
            format!("{:.1} %", 100.0 * a as f64 / b as f64)
        }
    };
    let mut out = format!(
        "{profile}: {} of {} points computed ({}); {} pass, {} with diverged runs\n",
        s.computed,
        s.total,
        pct(s.computed, s.total),
        pct(s.passing, s.computed),
        pct(s.diverged, s.computed)
    );
    for sl in &s.slices {
        let cells: Vec<String> = sl
            .values
            .iter()
            .map(|(v, n, p)| format!("{} {}", fmt_g(*v), pct(*p, *n)))
            .collect();
        out.push_str(&format!("pass fraction by {}: {}\n", sl.axis, cells.join(", ")));
    }
    out.push_str(
        "largest passing gyro bias (deg/h) per accel bias (mg), tactical higher-order errors, least noises:\n",
    );
    for (a, g) in &s.headline {
        out.push_str(&format!(
            "  {} mg: {}\n",
            fmt_g(*a),
            g.map_or("none passes, or not all computed yet".into(), fmt_g)
        ));
    }
    out
}
