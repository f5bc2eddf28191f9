//! The boundary table's text form: a header that says how the table was
//! made (and refuses a resume or merge made otherwise), then one
//! tab-separated row per grid point, in index order. No timestamps, host
//! or user names: the same build gives the same bytes.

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
    pub runs: usize,
    pub seed: u64,
    pub tuning: BiasPsdTuning,
    pub grid: Grid,
}

/// The columns of a row.
pub const COLUMNS: [&str; 12] = [
    "index",
    AXIS_NAMES[0],
    AXIS_NAMES[1],
    AXIS_NAMES[2],
    AXIS_NAMES[3],
    AXIS_NAMES[4],
    AXIS_NAMES[5],
    "score",
    "score_se",
    "exceed_fraction",
    "worst_state",
    "diverged_runs",
];

impl TableSpec {
    /// The header lines (without a shard line).
    pub fn header(&self) -> Vec<String> {
        let mut h = vec![
            "# imucheck boundary table".to_string(),
            format!("# profile: {}", self.profile),
            format!("# runs: {}", self.runs),
            format!("# seed: {}", self.seed),
            "# criterion: pass iff no run diverged and score <= 2; score = the worst state's 95th-percentile over filter epochs of RMSE/sigma (score_se: its jackknife standard error; score is the surviving runs' when some diverged)".into(),
            format!("# tuning: bias random-walk PSDs {}", self.tuning.rule_text()),
            format!("# engine: {ENGINE_REVISION}"),
            "# order: gyro_bias fastest, then accel_bias, gyro_noise, accel_noise, gyro_ho, accel_ho; levels 0..5 = tactical, low, medium, high, very-high, extreme".into(),
        ];
        h.extend(self.grid.header_lines());
        h.push(format!("# points: {}", self.grid.len()));
        h.push(format!(
            "# regenerate: imucheck boundary build --profile {} --out boundary/{}.tsv",
            self.profile, self.profile
        ));
        h
    }
}

/// The comment line that opens the refinement section, after the last
/// point row.
pub const REFINE_NOTE: &str = "# refinement: where neighbours along gyro bias disagree, the edge bisected on a 10 % geometric ladder above the lower point (gyro bias = the lower's x 1.1^step, 4 significant digits)";

/// The columns of a refinement row.
pub const REFINE_COLUMNS: [&str; 8] = [
    "lower_index",
    "step",
    AXIS_NAMES[5],
    "score",
    "score_se",
    "exceed_fraction",
    "worst_state",
    "diverged_runs",
];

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
        let c: Vec<&str> = line.split('\t').collect();
        if c.len() != REFINE_COLUMNS.len() {
            return Err(format!(
                "{} columns, expected the refinement's {}",
                c.len(),
                REFINE_COLUMNS.len()
            ));
        }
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
    pub worst_state: String,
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
            self.worst_state.clone(),
            self.diverged_runs.to_string(),
        ]
    }

    /// The row of point `index` from its five outcome cells.
    fn from_outcome(index: usize, c: &[&str]) -> std::result::Result<Row, String> {
        let score = num(c[0], "score")?;
        if score < 0.0 {
            return Err(format!("score `{}` is negative", c[0]));
        }
        let worst_state = c[3];
        if !crate::mc::score::STATE_NAMES.contains(&worst_state) && worst_state != "-" {
            return Err(format!("worst_state `{worst_state}` is not a state name"));
        }
        Ok(Row {
            index,
            score,
            score_se: if c[1] == "-" {
                None
            } else {
                Some(num(c[1], "score_se")?)
            },
            exceed_fraction: num(c[2], "exceed_fraction")?,
            worst_state: worst_state.to_string(),
            diverged_runs: c[4]
                .parse()
                .map_err(|_| format!("diverged_runs `{}` is not a whole number", c[4]))?,
        })
    }

    /// Parse a row line; `grid` checks its coordinates.
    fn parse(line: &str, grid: &Grid) -> std::result::Result<Row, String> {
        let c: Vec<&str> = line.split('\t').collect();
        if c.len() != COLUMNS.len() {
            return Err(format!("{} columns, expected {}", c.len(), COLUMNS.len()));
        }
        let index: usize = c[0]
            .parse()
            .map_err(|_| format!("index `{}` is not a whole number", c[0]))?;
        if index >= grid.len() {
            return Err(format!("index {index} is outside the grid's {} points", grid.len()));
        }
        let want = grid.values(index);
        for (i, w) in want.iter().enumerate() {
            if num(c[1 + i], COLUMNS[1 + i])? != *w {
                return Err(format!(
                    "{} `{}` is not point {index}'s {}",
                    COLUMNS[1 + i],
                    c[1 + i],
                    fmt_g(*w)
                ));
            }
        }
        Row::from_outcome(index, &c[7..])
    }
}

/// A table file read back: its header lines, shard, rows in file order.
#[derive(Clone, Debug)]
pub struct TableFile {
    pub header: Vec<String>,
    pub shard: Option<(usize, usize)>,
    pub rows: Vec<Row>,
    /// Whether the refinement section has begun (its note and columns).
    pub refining: bool,
    /// The refinement rows, in file order.
    pub refined: Vec<RefineRow>,
    /// Bytes of the file up to the last complete row (a build killed
    /// mid-line leaves a partial line after it).
    pub complete_len: usize,
}

/// `K/N` with 1 <= K <= N.
pub fn parse_shard(s: &str) -> Option<(usize, usize)> {
    let (k, n) = s.split_once('/')?;
    let (k, n): (usize, usize) = (k.trim().parse().ok()?, n.trim().parse().ok()?);
    (k >= 1 && k <= n && n <= 100_000).then_some((k, n))
}

/// Read a table file against the spec it must have been made with.
pub fn read_table(path: &Path, spec: &TableSpec) -> Result<TableFile> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, &e))?;
    parse_table(&text, path, spec)
}

/// Parse table text (see [`read_table`]).
pub fn parse_table(text: &str, path: &Path, spec: &TableSpec) -> Result<TableFile> {
    let want = spec.header();
    let mut header = Vec::new();
    let mut shard = None;
    let mut rows = Vec::new();
    let mut complete_len = 0;
    let mut offset = 0;
    let mut columns_seen = false;
    let mut refined = Vec::new();
    // 0: before the refinement note, 1: after it, 2: after its columns.
    let mut refine_stage = 0;
    let mut note_start = 0;
    for (n, raw) in text.split_inclusive('\n').enumerate() {
        let line_no = n + 1;
        offset += raw.len();
        if !raw.ends_with('\n') {
            break; // a partial last line: dropped
        }
        let line = raw.trim_end_matches('\n');
        if columns_seen && (refine_stage > 0 || line.starts_with('#')) {
            match refine_stage {
                0 if line == REFINE_NOTE => {
                    refine_stage = 1;
                    note_start = complete_len;
                }
                1 if line == REFINE_COLUMNS.join("\t") => refine_stage = 2,
                2 if !line.starts_with('#') => {
                    refined.push(RefineRow::parse(line, &spec.grid).map_err(|m| Error::new(path, m).at_line(line_no))?)
                }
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
        } else if !columns_seen {
            if line != COLUMNS.join("\t") {
                return Err(Error::new(path, "the column line differs from this version's").at_line(line_no));
            }
            if header != want {
                let first = header.iter().zip(&want).find(|(a, b)| a != b).map_or_else(
                    || format!("{} header lines, expected {}", header.len(), want.len()),
                    |(a, b)| format!("found `{a}`, expected `{b}`"),
                );
                return Err(Error::new(
                    path,
                    format!("the table was made otherwise than asked: {first}"),
                ));
            }
            columns_seen = true;
        } else {
            rows.push(Row::parse(line, &spec.grid).map_err(|m| Error::new(path, m).at_line(line_no))?);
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
    Ok(TableFile {
        header,
        shard,
        rows,
        refining: refine_stage == 2,
        refined,
        complete_len,
    })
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
