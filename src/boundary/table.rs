//! The boundary table's text form: a header that says how the table was
//! made (and refuses a resume or merge made otherwise), then one
//! tab-separated row per grid point, in index order. No timestamps, host
//! or user names: the same build gives the same bytes.
//!
//! Over 500 lines on purpose: the format written and the format read
//! (header, rows, refinement rows, checksum, the index-only read of the
//! embedded tables) in one file, so that writer and reader cannot drift.

use std::io::Write;
use std::path::Path;

use super::grid::{AXIS_NAMES, Grid};
use crate::error::{Error, Result};
use crate::fmt::fmt_g;
use crate::mc::point::BiasPsdTuning;

/// Bumped whenever a Monte Carlo number changes (noise streams,
/// arithmetic, filter), so a table built by another engine is refused.
pub const ENGINE_REVISION: &str = "imucheck 0.3.0 Monte Carlo engine";

/// How a table was made: everything a verdict depends on.
#[derive(Clone, Debug, PartialEq)]
pub struct TableSpec {
    pub profile: String,
    /// The motion's fingerprint where it is not a built-in one
    /// ([`super::fingerprint`]): a table is used
    /// with the motion it was built on only.
    pub motion: Option<u64>,
    /// The filter its points were judged with (method.md §1 "Richer filters"; the shipped
    /// tables' the basic one, and only a richer one is named in the header:
    /// [`FILTER_PREFIX`]).
    pub filter: crate::sim::kf_terms::FilterVariant,
    pub runs: usize,
    pub seed: u64,
    pub tuning: BiasPsdTuning,
    pub grid: Grid,
}

/// The outcome columns of a row and of a refinement row.
const OUTCOME: [&str; 5] = ["score", "score_se", "exceed_fraction", "worst_state", "diverged_runs"];
/// The columns of a row.
pub const COLUMNS: [&str; 12] = crate::fmt::concat(["index"], AXIS_NAMES, OUTCOME);

impl TableSpec {
    /// The header lines (without a shard line).
    pub fn header(&self) -> Vec<String> {
        let mut h = vec![
            "# imucheck boundary table".to_string(),
            format!("# profile: {}", self.profile),
        ];
        if let Some(fp) = self.motion {
            h.push(format!("{MOTION_PREFIX}{fp:016x} (its truth as Groves CSV text)"));
        }
        if self.filter != crate::sim::kf_terms::FilterVariant::Basic {
            h.push(format!(
                "{FILTER_PREFIX}{} ({} states; docs/method.md §1 \"Richer filters\")",
                self.filter.name(),
                self.filter.n_states()
            ));
        }
        h.extend([
            format!("# runs: {}", self.runs),
            format!("# seed: {}", self.seed),
            "# criterion: pass iff no run diverged and score <= 2; score = the worst state's 95th-percentile over filter epochs of RMSE/sigma (score_se: its jackknife standard error; score is the surviving runs' when some diverged)".into(),
            format!("# tuning: {}", self.tuning.rule_text()),
            format!("# engine: {ENGINE_REVISION}"),
            "# order: gyro_bias fastest, then accel_bias, gyro_noise, accel_noise, gyro_ho, accel_ho; levels 0..5 = tactical, low, medium, high, very-high, extreme".into(),
        ]);
        h.extend(self.grid.header_lines());
        h.push(format!("# points: {}", self.grid.len()));
        let regenerate = if self.motion.is_some() {
            "# regenerate: imucheck boundary build --profile MOTION_FILE --out FILE (MOTION_FILE: the motion named above, unchanged; with --grid GRID if the grid is not the shipped one)".to_string()
        } else if self.grid == Grid::shipped() && self.filter == crate::sim::kf_terms::FilterVariant::Basic {
            format!(
                "# regenerate: imucheck boundary build --profile {} --out boundary/{}.tsv",
                self.profile, self.profile
            )
        } else if self.grid == Grid::shipped() {
            format!(
                "# regenerate: imucheck boundary build --profile {} --out {}-{}.tsv",
                self.profile,
                self.profile,
                self.filter.name()
            )
        } else {
            format!(
                "# regenerate: imucheck boundary build --profile {} --grid GRID --out FILE (GRID: a file of the six `# grid` lines above)",
                self.profile
            )
        };
        h.push(if self.filter == crate::sim::kf_terms::FilterVariant::Basic {
            regenerate
        } else {
            format!("{regenerate} --filter {}", self.filter.name())
        });
        h
    }
}

/// The header line naming a richer filter (`boundary build --filter`).
pub const FILTER_PREFIX: &str = "# filter: ";

/// The header line naming a user motion's fingerprint (FNV-1a 64, hex).
pub const MOTION_PREFIX: &str = "# motion: fnv1a-64 ";

/// The comment line that opens the refinement section, after the last
/// point row.
pub const REFINE_NOTE: &str = "# refinement: where neighbours along gyro bias disagree, the edge bisected on a 10 % geometric ladder above the lower point (gyro bias = the lower's x 1.1^step, 4 significant digits)";

/// The last line of a whole table: a checksum over every byte before it
/// ([`checksum`]), written by `build` (after its refinement), `merge` and
/// `refine`, and verified by every reader. A build in progress (or a
/// shard) has none until it is whole.
pub const CHECKSUM_PREFIX: &str = "# checksum: fnv1a-64 ";

/// FNV-1a, 64 bits (Fowler, Noll & Vo; offset basis 0xcbf29ce484222325,
/// prime 0x100000001b3) over `bytes`: one changed, added or removed byte
/// anywhere changes it. A guard against edits and damage, not against
/// forgery.
pub fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The checksum line for a table whose text (every line before it) is
/// `text`.
pub fn checksum_line(text: &str) -> String {
    format!("{CHECKSUM_PREFIX}{:016x}", checksum(text.as_bytes()))
}

/// The columns of a refinement row.
pub const REFINE_COLUMNS: [&str; 8] = crate::fmt::concat(["lower_index", "step"], [AXIS_NAMES[5]], OUTCOME);

/// One refinement point: the outcome at gyro bias `gyro_bias` (deg/h),
/// `step` rungs of the ladder above grid point `lower` (`row.index`).
#[derive(Clone, Debug, PartialEq)]
pub struct RefineRow {
    pub step: u32,
    pub gyro_bias: f64,
    pub row: Row,
}

impl RefineRow {
    pub fn line(&self) -> String {
        let mut cells = vec![self.row.index.to_string(), self.step.to_string(), fmt_g(self.gyro_bias)];
        cells.extend(self.row.outcome_cells());
        cells.join("\t")
    }

    fn parse(line: &str, grid: &Grid) -> std::result::Result<RefineRow, String> {
        let c = split_cells::<{ REFINE_COLUMNS.len() }>(line)
            .map_err(|found| format!("{found} columns, expected the refinement's {}", REFINE_COLUMNS.len()))?;
        let lower: usize = c[0]
            .parse()
            .map_err(|_| format!("lower_index `{}` is not a whole number", c[0]))?;
        if lower >= grid.len() {
            return Err(format!(
                "lower_index {lower} is outside the grid's {} points",
                grid.len()
            ));
        }
        let step: u32 = c[1]
            .parse()
            .map_err(|_| format!("step `{}` is not a whole number", c[1]))?;
        let steps = grid.ladder_steps(lower);
        if step == 0 || step > steps {
            return Err(format!("step {step} is not on point {lower}'s ladder (1 to {steps})"));
        }
        let want = grid.ladder_value(lower, step);
        if num(c[2], AXIS_NAMES[5])? != want {
            return Err(format!(
                "{} `{}` is not step {step}'s {}",
                AXIS_NAMES[5],
                c[2],
                fmt_g(want)
            ));
        }
        Ok(RefineRow {
            step,
            gyro_bias: want,
            row: Row::from_outcome(lower, &c[3..])?,
        })
    }
}

/// The `N` tab-separated cells of `line`, without allocating (the tables
/// are read at every check); Err(the count) if there are not `N`.
fn split_cells<const N: usize>(line: &str) -> std::result::Result<[&str; N], usize> {
    let mut c = [""; N];
    let mut k = 0;
    let mut start = 0;
    // Bytes, not chars: a tab never occurs inside a UTF-8 sequence.
    for (i, &b) in line.as_bytes().iter().enumerate() {
        if b == b'\t' {
            if k < N {
                c[k] = &line[start..i];
            }
            k += 1;
            start = i + 1;
        }
    }
    if k + 1 != N {
        return Err(k + 1);
    }
    c[k] = &line[start..];
    Ok(c)
}

fn num(s: &str, what: &str) -> std::result::Result<f64, String> {
    match s {
        "Inf" => Ok(f64::INFINITY),
        _ => s
            .parse::<f64>()
            .ok()
            .filter(|x| !x.is_nan())
            .ok_or_else(|| format!("{what} `{s}` is not a number")),
    }
}

/// One computed point.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub index: usize,
    /// The surviving runs' score (infinite if none survived).
    pub score: f64,
    pub score_se: Option<f64>,
    pub exceed_fraction: f64,
    /// A name of [`crate::mc::score::STATE_NAMES`] ("-" if none).
    pub worst_state: &'static str,
    pub diverged_runs: usize,
}

impl Row {
    pub fn pass(&self) -> bool {
        self.diverged_runs == 0 && self.score <= crate::mc::score::THRESHOLD
    }

    /// The row as a line (with its grid coordinates, for readers).
    pub fn line(&self, grid: &Grid) -> String {
        let v = grid.values(self.index);
        let mut cells = vec![self.index.to_string()];
        cells.extend(v.iter().map(|&x| fmt_g(x)));
        cells.extend(self.outcome_cells());
        cells.join("\t")
    }

    /// score, score_se, exceed_fraction, worst_state, diverged_runs.
    fn outcome_cells(&self) -> [String; 5] {
        [
            fmt_g(self.score),
            self.score_se.map_or("-".into(), fmt_g),
            fmt_g(self.exceed_fraction),
            self.worst_state.to_string(),
            self.diverged_runs.to_string(),
        ]
    }

    /// The row of point `index` from its five outcome cells.
    fn from_outcome(index: usize, c: &[&str]) -> std::result::Result<Row, String> {
        let score = num(c[0], "score")?;
        if score <= 0.0 {
            return Err(format!(
                "score `{}` is not > 0 (a score is a ratio of RMSE to sigma)",
                c[0]
            ));
        }
        let exceed_fraction = num(c[2], "exceed_fraction")?;
        if !(0.0..=1.0).contains(&exceed_fraction) {
            return Err(format!(
                "exceed_fraction `{}` is outside 0 to 1 (a fraction of epochs)",
                c[2]
            ));
        }
        let worst_state = crate::mc::score::STATE_NAMES
            .iter()
            .copied()
            .chain(["-"])
            .find(|n| *n == c[3])
            .ok_or_else(|| format!("worst_state `{}` is not a state name", c[3]))?;
        Ok(Row {
            index,
            score,
            score_se: if c[1] == "-" {
                None
            } else {
                Some(num(c[1], "score_se").and_then(|se| {
                    // A standard error above its score is no Monte Carlo's
                    // at 100 runs (the shipped tables' largest is 0.18x).
                    if se >= 0.0 && se.is_finite() && se <= score {
                        Ok(se)
                    } else {
                        Err(format!(
                            "score_se `{}` is not a finite number from 0 to the score {}",
                            c[1],
                            fmt_g(score)
                        ))
                    }
                })?)
            },
            exceed_fraction,
            worst_state,
            diverged_runs: c[4]
                .parse()
                .map_err(|_| format!("diverged_runs `{}` is not a whole number", c[4]))?,
        })
    }

    /// Parse a row line; `grid` checks its coordinates, as written in
    /// `axis_text` (each axis' values as the files print them).
    fn parse(line: &str, grid: &Grid, axis_text: &[Vec<String>]) -> std::result::Result<Row, String> {
        let c = split_cells::<{ COLUMNS.len() }>(line)
            .map_err(|found| format!("{found} columns, expected {}", COLUMNS.len()))?;
        let index: usize = c[0]
            .parse()
            .map_err(|_| format!("index `{}` is not a whole number", c[0]))?;
        if index >= grid.len() {
            return Err(format!("index {index} is outside the grid's {} points", grid.len()));
        }
        for (i, &ci) in grid.coords(index).iter().enumerate() {
            let want = &axis_text[i][ci];
            if c[1 + i] != want {
                return Err(format!(
                    "{} `{}` is not point {index}'s {want}",
                    COLUMNS[1 + i],
                    c[1 + i]
                ));
            }
        }
        Row::from_outcome(index, &c[7..])
    }
}

/// A table file read back (its header checked against the spec's): its
/// shard, rows in file order.
#[derive(Clone, Debug)]
pub struct TableFile {
    pub shard: Option<(usize, usize)>,
    pub rows: Vec<Row>,
    /// Whether the refinement section has begun (its note and columns).
    pub refining: bool,
    /// The refinement rows, in file order.
    pub refined: Vec<RefineRow>,
    /// Bytes of the file up to the last complete row (a build killed
    /// mid-line leaves a partial line after it).
    pub complete_len: usize,
    /// Read with [`Depth::Index`]: (index, byte offset of its line) of
    /// each point row and (lower index, offset) of each refinement row,
    /// their rows left unparsed (`rows` and `refined` empty).
    pub point_lines: Vec<(usize, usize)>,
    pub refine_lines: Vec<(usize, usize)>,
    /// The line the text ends in the middle of, if it does (dropped).
    pub cut_line: Option<usize>,
    /// Whether it ends in a checksum line (verified; [`CHECKSUM_PREFIX`]).
    pub sealed: bool,
    /// That checksum (16 hex digits), for reports to name the table by.
    pub checksum: Option<String>,
    /// Whether it is a whole table (every point, no shard) without one.
    pub unsealed: bool,
}

/// How deep [`parse_table_at`] reads the rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Depth {
    /// Every cell of every row, checked.
    Full,
    /// The header checked, each row's first cell (its index) and place
    /// only; the rows are parsed when asked for ([`parse_point_line`]).
    Index,
}

/// Each axis' values as the files print them.
pub fn axis_text(grid: &Grid) -> Vec<Vec<String>> {
    grid.axes
        .iter()
        .map(|a| a.values.iter().map(|&v| fmt_g(v)).collect())
        .collect()
}

/// `row`, unless more of its runs diverged than the table ran.
fn runs_at_most<R>(row: R, runs: usize, get: impl Fn(&R) -> &Row) -> std::result::Result<R, String> {
    let r = get(&row);
    let d = r.diverged_runs;
    if d > runs {
        return Err(format!("diverged_runs {d} is more than the table's {runs} runs"));
    }
    // The score is that of the surviving runs: infinite only with none.
    if r.score.is_infinite() && d < runs {
        return Err(format!(
            "score Inf with {d} of {runs} runs diverged: a score is infinite only when every run diverged"
        ));
    }
    Ok(row)
}

/// The point row on the line starting at byte `at` of `text`.
pub fn parse_point_line(
    text: &str,
    at: usize,
    grid: &Grid,
    axis_text: &[Vec<String>],
) -> std::result::Result<Row, String> {
    let line = &text[at..];
    Row::parse(&line[..line.find('\n').unwrap_or(line.len())], grid, axis_text)
}

/// The refinement row on the line starting at byte `at` of `text`.
pub fn parse_refine_line(text: &str, at: usize, grid: &Grid) -> std::result::Result<RefineRow, String> {
    let line = &text[at..];
    RefineRow::parse(&line[..line.find('\n').unwrap_or(line.len())], grid)
}

/// The whole number before the first tab of `line`, below `len`.
fn first_cell_index(line: &str, len: usize, what: &str) -> std::result::Result<usize, String> {
    let cell = &line[..line.find('\t').unwrap_or(line.len())];
    match cell.parse::<usize>() {
        Ok(i) if i < len => Ok(i),
        Ok(i) => Err(format!("{what} {i} is outside the grid's {len} points")),
        Err(_) => Err(format!("{what} `{}` is not a whole number", crate::fmt::clip(cell, 30))),
    }
}

/// `K/N` with 1 <= K <= N.
pub fn parse_shard(s: &str) -> Option<(usize, usize)> {
    let (k, n) = s.split_once('/')?;
    let (k, n): (usize, usize) = (k.trim().parse().ok()?, n.trim().parse().ok()?);
    (k >= 1 && k <= n && n <= 100_000).then_some((k, n))
}

/// The largest table file read: the shipped ones are 7 MB; a grid of
/// one's own may be larger, up to this.
/// Engineering choice (interface.md, input limits): over 100x the shipped tables (8 MB).
pub const MAX_TABLE_BYTES: u64 = 1 << 30;

/// Read a table file against the spec it must have been made with, in
/// full: a file that ends in the middle of a line is refused (it was cut).
pub fn read_table(path: &Path, spec: &TableSpec) -> Result<TableFile> {
    let text = crate::error::read_bounded(path, MAX_TABLE_BYTES, "table files")?;
    parse_table(&text, path, spec)
}

/// Read the table a build or refinement resumes: as [`read_table`], but a
/// partial last line (a build killed mid-write) is dropped, to be
/// computed again.
pub fn read_table_to_resume(path: &Path, spec: &TableSpec) -> Result<TableFile> {
    let text = crate::error::read_bounded(path, MAX_TABLE_BYTES, "table files")?;
    parse_lines(&text, path, spec, Depth::Full)
}

/// Parse table text (see [`read_table`]).
pub fn parse_table(text: &str, path: &Path, spec: &TableSpec) -> Result<TableFile> {
    parse_table_at(text, path, spec, Depth::Full)
}

/// Parse table text to `depth`; a cut last line is refused.
pub fn parse_table_at(text: &str, path: &Path, spec: &TableSpec, depth: Depth) -> Result<TableFile> {
    let t = parse_lines(text, path, spec, depth)?;
    if let Some(n) = t.cut_line {
        return Err(Error::new(
            path,
            "the file ends in the middle of this line (no newline after it): cut short; an interrupted build is resumed with --resume",
        )
        .at_line(n));
    }
    if t.unsealed {
        return Err(Error::new(
            path,
            format!(
                "every point is there but the closing `{CHECKSUM_PREFIX}...` line is not: a table is whole only with its checksum (`imucheck boundary build --resume` on it writes one after checking its rows)"
            ),
        ));
    }
    Ok(t)
}

/// Parse table text to `depth`, a partial last line noted and dropped.
fn parse_lines(text: &str, path: &Path, spec: &TableSpec, depth: Depth) -> Result<TableFile> {
    let want = spec.header();
    let mut point_lines = Vec::new();
    let mut refine_lines = Vec::new();
    let mut header = Vec::new();
    let mut header_at = Vec::new();
    let mut shard = None;
    let mut rows = Vec::new();
    let mut complete_len = 0;
    let mut offset = 0;
    let mut columns_seen = false;
    let mut refined = Vec::new();
    // 0: before the refinement note, 1: after it, 2: after its columns.
    let mut refine_stage = 0;
    let mut note_start = 0;
    let axis_text = axis_text(&spec.grid);
    let mut cut_line = None;
    let mut sealed = false;
    let mut checksum_hex = None;
    let mut unsealed = false;
    for (n, raw) in text.split_inclusive('\n').enumerate() {
        let line_no = n + 1;
        offset += raw.len();
        if !raw.ends_with('\n') {
            cut_line = Some(line_no); // a partial last line: dropped
            break;
        }
        let line = raw.trim_end_matches('\n');
        if sealed {
            return Err(
                Error::new(path, "a line after the checksum line: the checksum closes a table").at_line(line_no),
            );
        }
        if columns_seen && line.starts_with(CHECKSUM_PREFIX) {
            let body = &text[..offset - raw.len()];
            let want = checksum_line(body);
            if line != want {
                return Err(Error::new(
                    path,
                    format!(
                        "the checksum `{}` is not that of the lines above it (`{}`): the table was changed after it was written; rebuild it, or take it again from where it came",
                        &line[CHECKSUM_PREFIX.len()..],
                        &want[CHECKSUM_PREFIX.len()..]
                    ),
                )
                .at_line(line_no));
            }
            if refine_stage == 1 {
                return Err(
                    Error::new(path, "the checksum follows a refinement note without its column line").at_line(line_no),
                );
            }
            sealed = true;
            checksum_hex = Some(line[CHECKSUM_PREFIX.len()..].to_string());
            continue;
        }
        if columns_seen && (refine_stage > 0 || line.starts_with('#')) {
            match refine_stage {
                0 if line == REFINE_NOTE => {
                    refine_stage = 1;
                    note_start = complete_len;
                }
                1 if line == REFINE_COLUMNS.join("\t") => refine_stage = 2,
                2 if !line.starts_with('#') => match depth {
                    Depth::Full => refined.push(
                        RefineRow::parse(line, &spec.grid)
                            .and_then(|r| runs_at_most(r, spec.runs, |r| &r.row))
                            .map_err(|m| Error::new(path, m).at_line(line_no))?,
                    ),
                    Depth::Index => refine_lines.push((
                        first_cell_index(line, spec.grid.len(), "lower_index")
                            .map_err(|m| Error::new(path, m).at_line(line_no))?,
                        offset - raw.len(),
                    )),
                },
                _ => {
                    return Err(Error::new(
                        path,
                        format!(
                            "`{}` is out of place: after the point rows come only the refinement note, its column line and its rows",
                            crate::fmt::clip(line, 60)
                        ),
                    )
                    .at_line(line_no));
                }
            }
            complete_len = offset;
            continue;
        }
        if let Some(s) = line.strip_prefix("# shard: ") {
            shard = Some(
                parse_shard(s).ok_or_else(|| Error::new(path, format!("`{s}` is not a shard K/N")).at_line(line_no))?,
            );
        } else if line.starts_with('#') {
            header.push(line.to_string());
            header_at.push(line_no);
        } else if !columns_seen {
            if line != COLUMNS.join("\t") {
                return Err(Error::new(path, "the column line differs from this version's").at_line(line_no));
            }
            if header != want {
                let (at, first) = header
                    .iter()
                    .zip(&want)
                    .zip(&header_at)
                    .find(|((a, b), _)| a != b)
                    .map_or_else(
                        || {
                            (
                                line_no,
                                format!("{} header lines, expected {}", header.len(), want.len()),
                            )
                        },
                        |((a, b), &at)| {
                            let (a, b) = from_first_difference(a, b);
                            (at, format!("found `{a}`, expected `{b}`"))
                        },
                    );
                return Err(Error::new(path, format!("the table was made otherwise than asked: {first}")).at_line(at));
            }
            columns_seen = true;
        } else {
            let index = if depth == Depth::Full {
                let r = Row::parse(line, &spec.grid, &axis_text)
                    .and_then(|r| runs_at_most(r, spec.runs, |r| r))
                    .map_err(|m| Error::new(path, m).at_line(line_no))?;
                rows.push(r);
                rows[rows.len() - 1].index
            } else {
                let i = first_cell_index(line, spec.grid.len(), "index")
                    .map_err(|m| Error::new(path, m).at_line(line_no))?;
                point_lines.push((i, offset - raw.len()));
                i
            };
            // A shard K/N holds the points K-1, K-1+N, ... only.
            if let Some((k, n)) = shard
                && index % n != k - 1
            {
                return Err(Error::new(
                    path,
                    format!(
                        "point {index} is not shard {k}/{n}'s (its points are {}, {}, {}, ...)",
                        k - 1,
                        k - 1 + n,
                        k - 1 + 2 * n
                    ),
                )
                .at_line(line_no));
            }
        }
        complete_len = offset;
    }
    if !columns_seen {
        return Err(Error::new(
            path,
            "no column line: not a boundary table (or cut before its header ended)",
        ));
    }
    if refine_stage == 1 {
        // Killed between the note and its column line: as if before both.
        complete_len = note_start;
    }
    let points = match depth {
        Depth::Full => rows.len(),
        Depth::Index => point_lines.len(),
    };
    if !sealed && shard.is_none() && points == spec.grid.len() && cut_line.is_none() && refine_stage != 1 {
        // Every point there but no checksum: a whole table is sealed.
        unsealed = true;
    }
    Ok(TableFile {
        shard,
        rows,
        refining: refine_stage == 2,
        refined,
        complete_len,
        point_lines,
        refine_lines,
        cut_line,
        sealed,
        checksum: checksum_hex,
        unsealed,
    })
}

/// Two lines that differ, each from a little before their first
/// difference (`...` where cut), so that a message quoting them (cut at
/// [`crate::error::ECHO_CHARS`]) shows where they part.
fn from_first_difference(a: &str, b: &str) -> (String, String) {
    let first = a.chars().zip(b.chars()).take_while(|(x, y)| x == y).count();
    let start = first.saturating_sub(30);
    let from = |s: &str| {
        if start == 0 {
            s.to_string()
        } else {
            format!("...{}", s.chars().skip(start).collect::<String>())
        }
    };
    (from(a), from(b))
}

/// The indices a shard computes, in order: every N-th point from K-1
/// (round robin, so each shard gets its share of the slow corners).
pub fn shard_indices(points: usize, shard: Option<(usize, usize)>) -> impl Iterator<Item = usize> {
    let (k, n) = shard.unwrap_or((1, 1));
    (k - 1..points).step_by(n)
}

/// Append one line and hand it to the OS at once: a build killed at any
/// moment loses at most the point in flight (a partial line, dropped on
/// resume).
pub fn append_line(file: &mut std::fs::File, line: &str, path: &Path) -> Result<()> {
    file.write_all(format!("{line}\n").as_bytes())
        .and_then(|_| file.flush())
        .map_err(|e| Error::io(path, &e))
}

pub use crate::files::replace_file;
