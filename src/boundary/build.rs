//! Building the table: each point computed and appended as soon as it is
//! done; resumable after a kill; shardable across processes or hosts;
//! shards merged into the file a single build would have written.

use std::path::Path;

pub use super::refine::Stage;
use super::table::{
    COLUMNS, Row, TableSpec, append_line, read_table, read_table_to_resume, replace_file, shard_indices,
};
use crate::error::{Error, Result};
use crate::mc::montecarlo::{PointSpec, PreparedProfile, run_point};

/// Compute grid point `index` of `spec`, with its gyro bias SD set to
/// `gyro_bias_deg_h` (its own, or a refinement rung above it), by a fresh
/// Monte Carlo.
pub fn compute_point(prep: &PreparedProfile, spec: &TableSpec, index: usize, gyro_bias_deg_h: f64) -> Row {
    let r = run_point(
        prep,
        &PointSpec {
            sds: spec.grid.sds_at(index, gyro_bias_deg_h),
            tuning: spec.tuning,
            runs: spec.runs,
            seed: spec.seed,
            filter: spec.filter,
        },
    );
    Row {
        index,
        score: round_sig(r.score, 6),
        score_se: r.score_se.map(|x| round_sig(x, 3)),
        exceed_fraction: round_sig(r.worst.exceed_fraction, 6),
        worst_state: r.worst.name,
        diverged_runs: r.diverged_runs,
    }
}

/// `x` to `digits` significant digits: what the table keeps (a score's
/// standard error is a few percent; six digits keep neighbours' common
/// random numbers visible, and the files a third of the size).
pub fn round_sig(x: f64, digits: usize) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{x:.*e}", digits - 1).parse().unwrap_or(x)
}

/// The header of a file (with its shard line, if any).
fn header_text(spec: &TableSpec, shard: Option<(usize, usize)>) -> String {
    let mut lines = spec.header();
    if let Some((k, n)) = shard {
        lines.push(format!("# shard: {k}/{n}"));
    }
    lines.push(COLUMNS.join("\t"));
    lines.join("\n") + "\n"
}

/// What one call of [`build`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Built {
    /// Grid points computed by this call.
    pub points: usize,
    /// Refinement rungs computed by this call.
    pub rungs: usize,
    /// Whether the refinement ran: a whole table's build does, a shard's
    /// never (its points lack their neighbours: the refinement runs on
    /// the merged table).
    pub refined: bool,
    /// The half-written last line a killed build left, dropped on
    /// resuming (its point or rung computed again): its line number.
    pub dropped_line: Option<usize>,
}

impl Built {
    /// Points and rungs computed.
    pub fn computed(&self) -> usize {
        self.points + self.rungs
    }
}

/// Build (or with `resume`, continue) the table of `spec` into `out`,
/// only the points of `shard` if given; a whole table (no shard) then
/// goes on to the refinement along gyro bias ([`super::refine`]).
/// `compute(index, gyro_bias_deg_h)` gives a point's row;
/// `progress(stage, done, total)` is told after each. Returns what it
/// computed and whether it dropped a half-written line ([`Built`]).
///
/// Points are computed in index order, each appended as it is done. A
/// resumed file may hold its rows in any order (a table carried over to
/// a larger grid has gaps); once every point is there the file is
/// rewritten in index order (a new file renamed over it), so the bytes
/// are the same however the build went.
pub fn build(
    spec: &TableSpec,
    out: &Path,
    resume: bool,
    shard: Option<(usize, usize)>,
    compute: &dyn Fn(usize, f64) -> Row,
    progress: &dyn Fn(Stage, usize, usize),
) -> Result<Built> {
    let todo: Vec<usize> = shard_indices(spec.grid.len(), shard).collect();
    let mut dropped_line = None;
    let mut have = vec![false; spec.grid.len()];
    let mut sorted = true;
    let mut last_index = None;
    if out.exists() {
        if !resume {
            return Err(Error::new(
                out,
                "exists; give --resume to continue it, or remove it to start again",
            ));
        }
        let t = read_table_to_resume(out, spec)?;
        if t.shard != shard {
            return Err(Error::new(
                out,
                format!(
                    "was built as shard {}, not {}",
                    t.shard.map_or("none".into(), |(k, n)| format!("{k}/{n}")),
                    shard.map_or("none".into(), |(k, n)| format!("{k}/{n}"))
                ),
            ));
        }
        if t.refining && shard.is_some() {
            return Err(Error::new(out, "is a whole table being refined, not a shard"));
        }
        let (k, n) = shard.unwrap_or((1, 1));
        for (i, r) in t.rows.iter().enumerate() {
            if r.index % n != k - 1 {
                return Err(Error::new(
                    out,
                    format!("row {} is point {}, which is not in shard {k}/{n}", i + 1, r.index),
                ));
            }
            if std::mem::replace(&mut have[r.index], true) {
                return Err(Error::new(out, format!("row {} repeats point {}", i + 1, r.index)));
            }
        }
        sorted = t.rows.windows(2).all(|w| w[0].index < w[1].index);
        last_index = t.rows.last().map(|r| r.index);
        if t.refining && t.rows.len() < spec.grid.len() {
            return Err(Error::new(
                out,
                "has a refinement section but not every point: not a file this build writes",
            ));
        }
        // Drop a partial last line left by a kill.
        dropped_line = t.cut_line;
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(out)
            .map_err(|e| Error::io(out, &e))?;
        f.set_len(t.complete_len as u64).map_err(|e| Error::io(out, &e))?;
    } else {
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty())
            && !dir.is_dir()
        {
            return Err(Error::new(
                out,
                format!("the folder `{}` does not exist", dir.display()),
            ));
        }
        std::fs::write(out, header_text(spec, shard)).map_err(|e| Error::io(out, &e))?;
    }
    let mut file = std::fs::OpenOptions::new()
        .append(true)
        .open(out)
        .map_err(|e| Error::io(out, &e))?;
    let total = todo.len();
    let missing: Vec<usize> = todo.iter().copied().filter(|&i| !have[i]).collect();
    let mut done = total - missing.len();
    for &index in &missing {
        let row = compute(index, spec.grid.values(index)[5]);
        append_line(&mut file, &row.line(&spec.grid), out)?;
        done += 1;
        progress(Stage::Points, done, total);
    }
    drop(file);
    // Points appended before the last one already there (a file with gaps)
    // leave it out of order too.
    let appended_below = matches!((missing.first(), last_index), (Some(&m), Some(l)) if m < l);
    if !sorted || appended_below {
        rewrite_in_order(spec, out, shard)?;
    }
    let (rungs, cut) = match shard {
        // A shard lacks its neighbours: the refinement runs on the merged
        // table (`build --resume` after `merge`).
        Some(_) => (0, None),
        None => super::refine::refine(spec, out, compute, progress)?,
    };
    Ok(Built {
        points: missing.len(),
        rungs,
        refined: shard.is_none(),
        dropped_line: dropped_line.or(cut),
    })
}

/// Rewrite `out` with its point rows in index order, its refinement
/// section (if any) kept as it is: a new file beside it, renamed over it
/// (a kill leaves the old file or the new, never half).
fn rewrite_in_order(spec: &TableSpec, out: &Path, shard: Option<(usize, usize)>) -> Result<()> {
    let mut t = read_table_to_resume(out, spec)?;
    t.rows.sort_by_key(|r| r.index);
    let mut text = header_text(spec, shard);
    for r in &t.rows {
        text.push_str(&r.line(&spec.grid));
        text.push('\n');
    }
    if t.refining {
        text.push_str(&format!(
            "{}\n{}\n",
            super::table::REFINE_NOTE,
            super::table::REFINE_COLUMNS.join("\t")
        ));
        for r in &t.refined {
            text.push_str(&r.line());
            text.push('\n');
        }
    }
    replace_file(out, &text)
}

/// Join shard files into `out`: the same bytes a single build writes.
/// Refuses mismatched headers, duplicate points and gaps.
/// `out` must not exist (a merge never overwrites a table); it is written
/// whole beside and renamed into place, so a kill leaves no half file.
pub fn merge(spec: &TableSpec, shards: &[&Path], out: &Path) -> Result<()> {
    if out.exists() {
        return Err(Error::new(
            out,
            "exists already; a merge writes a new table and never overwrites one: remove it or give another --out",
        ));
    }
    let mut rows: Vec<Option<Row>> = vec![None; spec.grid.len()];
    for &path in shards {
        let t = read_table(path, spec)?;
        if t.refining {
            return Err(Error::new(
                path,
                "is a whole table (it has a refinement section), not a shard",
            ));
        }
        for r in t.rows {
            let i = r.index;
            if rows[i].is_some() {
                return Err(Error::new(path, format!("point {i} is in another shard too")));
            }
            rows[i] = Some(r);
        }
    }
    if let Some(gap) = rows.iter().position(Option::is_none) {
        let missing = rows.iter().filter(|r| r.is_none()).count();
        return Err(Error::new(
            out,
            format!("the shards lack {missing} points, the first point {gap}: finish every shard (--resume) first"),
        ));
    }
    let mut text = header_text(spec, None);
    for r in rows.into_iter().flatten() {
        text.push_str(&r.line(&spec.grid));
        text.push('\n');
    }
    let seal = super::table::checksum_line(&text);
    text.push_str(&seal);
    text.push('\n');
    replace_file(out, &text)
}
