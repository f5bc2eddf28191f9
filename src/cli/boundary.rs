//! `imucheck boundary build|merge`: compute the boundary table of a
//! profile (resumable, shardable) and join shards.

use std::path::PathBuf;

use clap::Subcommand;

use crate::boundary::table::parse_shard;
use crate::boundary::{build, compute_point, merge, table_spec};
use crate::error::{Error, Result};
use crate::mc::montecarlo::PreparedProfile;

#[derive(Subcommand, Debug)]
pub enum BoundaryCommand {
    /// Compute a profile's table, each point appended as soon as it is done.
    Build {
        /// A built-in motion (car, quadcopter, robot, fixed-wing) or a motion file
        /// (motion script, gnss-ins-sim definition, Groves CSV).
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
        /// A grid of your own: a file of the six `# grid NAME: v1 v2 ...`
        /// lines (default: the shipped grid, boundary/README.md).
        #[arg(long)]
        grid: Option<PathBuf>,
        /// The filter the points are judged with: basic (the shipped tables'), sf, sfc or full
        /// (docs/method.md §1 "Richer filters"; a richer filter costs 3.6-14x per run).
        #[arg(long, default_value = "basic")]
        filter: String,
    },
    /// Coverage, pass fraction per slice, and the largest passing gyro bias per accel bias.
    Show {
        /// The motion's name (car, quadcopter, or a table's own with --table).
        #[arg(long, default_value = "car")]
        profile: String,
        /// The table file (default boundary/PROFILE.tsv).
        #[arg(long)]
        table: Option<PathBuf>,
    },
    /// The pass/fail region over two parameters as SVG, the others fixed
    /// (the study's figure 16: --x accel_bias --y gyro_bias).
    Plot {
        /// The motion's name (car, quadcopter, or a table's own with --table).
        #[arg(long, default_value = "car")]
        profile: String,
        /// Parameter across: accel_bias, gyro_bias, accel_noise, gyro_noise, accel_ho, gyro_ho.
        #[arg(long)]
        x: String,
        /// Parameter up (as --x).
        #[arg(long)]
        y: String,
        /// Fix another parameter, NAME=VALUE, in mg, deg/h, ug/rtHz or
        /// deg/rth, levels by name (default: 1 mg, 10 deg/h, 100 ug/rtHz,
        /// 0.01 deg/rth, tactical).
        #[arg(long)]
        fix: Vec<String>,
        /// Datasheets to mark.
        #[arg(long, num_args = 1..)]
        sensors: Vec<PathBuf>,
        /// Draw the first sensor's own slice: the parameters not plotted
        /// at its own figures (at the first array size), not at the
        /// defaults; --fix still overrides.
        #[arg(long)]
        own_slice: bool,
        /// Array sizes to mark each sensor at.
        #[arg(long, value_delimiter = ',', default_value = "1,4,64")]
        array: Vec<String>,
        /// The table file (default: the embedded table).
        #[arg(long)]
        table: Option<PathBuf>,
        /// The SVG file to write.
        #[arg(long)]
        out: PathBuf,
    },
    /// Join shard files into one table; refuses gaps, duplicates and mismatched headers.
    Merge {
        /// The motion the shards were built on, as given to build.
        #[arg(long)]
        profile: String,
        /// The merged table to write.
        #[arg(long)]
        out: PathBuf,
        /// The shard files.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The grid the shards were built on, if not the shipped one.
        #[arg(long)]
        grid: Option<PathBuf>,
        /// The filter the shards were built with, as given to build.
        #[arg(long, default_value = "basic")]
        filter: String,
    },
}

pub fn cmd_boundary(cmd: &BoundaryCommand) -> Result<i32> {
    match cmd {
        BoundaryCommand::Build {
            profile,
            out,
            resume,
            shard,
            grid,
            filter,
        } => {
            let (spec, motion) = spec_with(profile, grid.as_deref(), filter)?;
            let shard = shard
                .as_deref()
                .map(|s| {
                    parse_shard(s)
                        .ok_or_else(|| Error::flag("--shard", format!("`{s}` is not K/N with 1 <= K <= N (e.g. 3/8)")))
                })
                .transpose()?;
            for w in &motion.warnings {
                eprintln!("imucheck: warning: {}: {w}", motion.name);
            }
            let prep = PreparedProfile::new(&motion.name, &motion.profile)?;
            let bar = indicatif::ProgressBar::new(0);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} {msg} ({per_sec}), {elapsed} so far, about {eta} left",
            ) {
                bar.set_style(style);
            }
            bar.set_message("points");
            let built = build(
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
            if let Some(n) = built.dropped_line {
                eprintln!(
                    "{}: line {n} was half-written (a build killed mid-line): dropped, and computed again",
                    out.display()
                );
            }
            match shard {
                Some((k, n)) => eprintln!(
                    "{}: {} points computed (shard {k}/{n}; the refinement runs on the merged table: `boundary merge`, then `boundary build --resume` on it)",
                    out.display(),
                    built.points
                ),
                None => eprintln!(
                    "{}: {} grid points and {} refinement rungs computed",
                    out.display(),
                    built.points,
                    built.rungs
                ),
            }
            Ok(0)
        }
        BoundaryCommand::Show { profile, table } => {
            if table.is_none() {
                table_spec(profile).map_err(|m| Error::flag("--profile", m.to_string()))?;
            }
            let t = match table {
                Some(path) => read_own_table(profile, path)?,
                None => crate::boundary::embedded::table(profile)?
                    .ok_or_else(|| Error::flag("--profile", format!("no embedded table for {profile}")))?,
            };
            crate::out!("{}", show_text(&crate::boundary::summary::summarize(&t), profile));
            Ok(0)
        }
        BoundaryCommand::Plot {
            profile,
            x,
            y,
            fix,
            sensors,
            own_slice,
            array,
            table,
            out,
        } => {
            let args = PlotArgs {
                profile,
                x,
                y,
                fix,
                sensors,
                own_slice: *own_slice,
                array,
                table: table.as_deref(),
                out,
            };
            cmd_plot(&args)
        }
        BoundaryCommand::Merge {
            profile,
            out,
            shards,
            grid,
            filter,
        } => {
            let (spec, _) = spec_with(profile, grid.as_deref(), filter)?;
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
        "largest passing gyro bias (deg/h, refined on the 10 % ladder) per accel bias (mg), tactical higher-order errors, least noises:\n",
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

struct PlotArgs<'a> {
    profile: &'a str,
    x: &'a str,
    y: &'a str,
    fix: &'a [String],
    sensors: &'a [PathBuf],
    own_slice: bool,
    array: &'a [String],
    table: Option<&'a std::path::Path>,
    out: &'a std::path::Path,
}

const PARAM_LIST: &str = "accel_bias, gyro_bias, accel_noise, gyro_noise, accel_ho, gyro_ho";

fn cmd_plot(a: &PlotArgs) -> Result<i32> {
    use crate::report::boundary_plot::{DEFAULT_FIXED, Marker, param_axis, slice_svg};
    if a.table.is_none() {
        table_spec(a.profile).map_err(|m| Error::flag("--profile", m.to_string()))?;
    }
    crate::report::svg::check_plot_path("--out", a.out)?;
    let axis = |flag: &str, name: &str| {
        param_axis(name).ok_or_else(|| Error::flag(flag, format!("`{name}` is not a parameter; allowed: {PARAM_LIST}")))
    };
    let (x, y) = (axis("--x", a.x)?, axis("--y", a.y)?);
    if x == y {
        return Err(Error::flag(
            "--y",
            format!("`{}` is --x too; give two different parameters", a.y),
        ));
    }
    let sizes = a
        .array
        .iter()
        .map(|s| crate::cli::options::array_size(s))
        .collect::<Result<Vec<u32>>>()?;
    let mut markers = Vec::new();
    for (k, path) in a.sensors.iter().enumerate() {
        let sheet = crate::datasheet::Datasheet::read(path)?;
        for &n in &sizes {
            markers.push(Marker {
                label: format!("{} x{n}", sheet.name),
                colour: k,
                array: n,
                sds: sheet.sds.array(n),
            });
        }
    }
    // The slice: the defaults, or the first sensor's own figures; then
    // --fix.
    let mut fixed = DEFAULT_FIXED;
    if a.own_slice {
        let first = markers.first().ok_or_else(|| {
            Error::flag(
                "--own-slice",
                "needs a sensor to take the slice from: give --sensors FILE",
            )
        })?;
        fixed = crate::report::boundary_plot::coords_of(&first.sds);
    }
    for f in a.fix {
        let (name, value) = f
            .split_once('=')
            .ok_or_else(|| Error::flag("--fix", format!("`{f}` is not NAME=VALUE (e.g. accel_noise=200)")))?;
        let k = axis("--fix", name.trim())?;
        let value = value.trim();
        fixed[k] = if k < 2 {
            crate::mc::point::Level::ALL
                .iter()
                .position(|l| l.name() == value)
                .ok_or_else(|| {
                    Error::flag(
                        "--fix",
                        format!("`{value}` is not a level; allowed: tactical, low, medium, high, very-high, extreme"),
                    )
                })? as f64
        } else {
            match value.parse::<f64>() {
                Ok(v) if v.is_finite() && v > 0.0 => v,
                _ => {
                    return Err(Error::flag(
                        "--fix",
                        format!(
                            "`{value}` for {name} is not a positive number in the axis' unit ({})",
                            crate::report::boundary_plot::PARAMS[k].1
                        ),
                    ));
                }
            }
        };
    }
    let table = match a.table {
        Some(p) => read_own_table(a.profile, p)?,
        None => crate::boundary::embedded::table(a.profile)?
            .ok_or_else(|| Error::flag("--profile", format!("no embedded table for {}", a.profile)))?,
    };
    let (done, all) = table.coverage();
    let title = format!(
        "imucheck {}: {} profile, pass/fail from the boundary table ({done} of {all} points computed)",
        env!("CARGO_PKG_VERSION"),
        a.profile
    );
    let svg = slice_svg(&table, x, y, &fixed, &markers, &title);
    crate::files::replace_file(a.out, &svg)?;
    eprintln!("{}: written", a.out.display());
    Ok(0)
}

/// The motion `profile` names (a built-in one or a motion file) and the
/// spec of its table on the shipped grid or the one in `grid`, judged
/// with the filter `filter` names.
fn spec_with(
    profile: &str,
    grid: Option<&std::path::Path>,
    filter: &str,
) -> Result<(crate::boundary::TableSpec, crate::motion::source::Motion)> {
    let filter = crate::cli::options::filter_variant(filter)?;
    let motion = crate::motion::source::load_motion(profile)?;
    let spec = crate::boundary::TableSpec {
        filter,
        ..crate::boundary::table_spec_of(&motion)
    };
    Ok(match grid {
        None => (spec, motion),
        Some(p) => (
            crate::boundary::TableSpec {
                grid: crate::boundary::read_grid(p)?,
                ..spec
            },
            motion,
        ),
    })
}

/// A table file of `profile` (a built-in motion's or a user motion's name,
/// as its header names it), on the grid its header names, read in full.
pub fn read_own_table(profile: &str, path: &std::path::Path) -> Result<crate::boundary::lookup::Table> {
    let t = read_table_file(path)?;
    if t.spec.profile != profile {
        return Err(Error::new(
            path,
            format!("the table is for the motion `{}`, not `{profile}`", t.spec.profile),
        ));
    }
    Ok(t)
}

/// A table file read once, in full: its motion and grid from its header.
pub fn read_table_file(path: &std::path::Path) -> Result<crate::boundary::lookup::Table> {
    let text = crate::error::read_bounded(path, crate::boundary::table::MAX_TABLE_BYTES, "table files")?;
    let named = crate::boundary::table_spec_from_header(&text).map_err(|m| Error::new(path, m))?;
    let grid = crate::boundary::parse_grid(&text, path)?;
    let spec = crate::boundary::TableSpec { grid, ..named };
    let file = crate::boundary::table::parse_table(&text, path, &spec)?;
    let mut t = crate::boundary::lookup::Table::new(spec, file);
    t.origin = path.display().to_string();
    Ok(t)
}
