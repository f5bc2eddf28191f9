//! Refinement along gyro bias (method.md §3, as the study located its
//! edges): where two neighbouring grid points along gyro bias disagree
//! (one passes, the other fails), the edge between them is bisected on a
//! 10 % geometric ladder of gyro biases above the lower point. Each rung
//! computed is a row of the table's refinement section, appended as soon
//! as it is done; a resumed build replays the rows it finds and goes on.
//!
//! Brackets are refined in index order, each by a plain bisection; a
//! resumed build takes the rungs it finds (in any order) and computes the
//! rest. At the end the section is rewritten sorted by (lower point,
//! step), so the file's bytes are the same however often the build was
//! cut and resumed.

use std::path::Path;

use super::table::{REFINE_COLUMNS, REFINE_NOTE, RefineRow, Row, TableSpec, append_line, read_table_to_resume};
use crate::error::{Error, Result};

/// What a build is computing, for its progress report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The grid points.
    Points,
    /// The refinement rungs (counted by bracket).
    Edges,
}

/// The lower points of the brackets to refine: where a point and its
/// neighbour up the gyro-bias axis disagree and a rung lies between them.
/// `rows` holds every point, by index (`rows[i].index == i`).
pub fn brackets(spec: &TableSpec, rows: &[&Row]) -> Vec<usize> {
    let n = spec.grid.axes[5].values.len();
    (0..rows.len())
        .filter(|&i| i % n + 1 < n && rows[i].pass() != rows[i + 1].pass() && spec.grid.ladder_steps(i) > 0)
        .collect()
}

/// Bisect one bracket: rungs 0 (the lower point, verdict `lower_pass`)
/// and `steps + 1` (the upper point) disagree; `verdict(step)` gives a
/// rung's. Returns the adjacent pair (last rung agreeing with the lower
/// point, first disagreeing), `steps + 1` standing for the upper point.
pub fn bisect(steps: u32, lower_pass: bool, verdict: &mut dyn FnMut(u32) -> Result<bool>) -> Result<(u32, u32)> {
    let (mut lo, mut hi) = (0, steps + 1);
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if verdict(mid)? == lower_pass {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo, hi))
}

/// Refine the whole table in `out` (every point computed), continuing its
/// refinement section if it has one. Returns the rungs computed and the
/// half-written last line a kill left, dropped (its line number).
pub(super) fn refine(
    spec: &TableSpec,
    out: &Path,
    compute: &dyn Fn(usize, f64) -> Row,
    progress: &dyn Fn(Stage, usize, usize),
) -> Result<(usize, Option<usize>)> {
    let t = read_table_to_resume(out, spec)?;
    if t.rows.len() != spec.grid.len() {
        return Err(Error::new(
            out,
            format!(
                "has {} of {} points: refinement needs them all",
                t.rows.len(),
                spec.grid.len()
            ),
        ));
    }
    let file = std::fs::OpenOptions::new()
        .write(true)
        .open(out)
        .map_err(|e| Error::io(out, &e))?;
    // Drop a partial last line (or a note without its columns).
    file.set_len(t.complete_len as u64).map_err(|e| Error::io(out, &e))?;
    drop(file);
    let mut file = std::fs::OpenOptions::new()
        .append(true)
        .open(out)
        .map_err(|e| Error::io(out, &e))?;
    if !t.refining {
        append_line(&mut file, &format!("{REFINE_NOTE}\n{}", REFINE_COLUMNS.join("\t")), out)?;
    }
    // Every point by its index, whatever order the file holds them in.
    let mut by_index: Vec<Option<&Row>> = vec![None; spec.grid.len()];
    for r in &t.rows {
        by_index[r.index] = Some(r);
    }
    let Some(rows) = by_index.into_iter().collect::<Option<Vec<&Row>>>() else {
        return Err(Error::new(out, "lacks a point: refinement needs them all"));
    };
    let todo = brackets(spec, &rows);
    let mut found: std::collections::BTreeMap<(usize, u32), (usize, RefineRow)> = Default::default();
    for (k, r) in t.refined.iter().enumerate() {
        if found.insert((r.row.index, r.step), (k, r.clone())).is_some() {
            return Err(Error::new(
                out,
                format!("refinement row {} repeats point {} step {}", k + 1, r.row.index, r.step),
            ));
        }
    }
    let mut used = Vec::new();
    let mut computed = 0;
    for (n, &lower) in todo.iter().enumerate() {
        let steps = spec.grid.ladder_steps(lower);
        bisect(steps, rows[lower].pass(), &mut |step| {
            if let Some((_, r)) = found.remove(&(lower, step)) {
                let pass = r.row.pass();
                used.push(r);
                return Ok(pass);
            }
            let gyro_bias = spec.grid.ladder_value(lower, step);
            let row = RefineRow {
                step,
                gyro_bias,
                row: compute(lower, gyro_bias),
            };
            append_line(&mut file, &row.line(), out)?;
            computed += 1;
            let pass = row.row.pass();
            used.push(row);
            Ok(pass)
        })?;
        progress(Stage::Edges, n + 1, todo.len());
    }
    drop(file);
    if let Some((_, (k, r))) = found.into_iter().next() {
        return Err(Error::new(
            out,
            format!(
                "refinement row {} (point {} step {}) is not one this build computes from the points above it",
                k + 1,
                r.row.index,
                r.step
            ),
        ));
    }
    // The canonical order: by lower point, then step.
    used.sort_by_key(|r| (r.row.index, r.step));
    // The section in canonical order and the checksum closing the whole
    // table (the same bytes however the build went).
    let text = crate::error::read_bounded(out, super::table::MAX_TABLE_BYTES, "table files")?;
    let head = &text[..text.find(REFINE_NOTE).unwrap_or(text.len())];
    let mut new = format!("{head}{REFINE_NOTE}\n{}\n", REFINE_COLUMNS.join("\t"));
    for r in &used {
        new.push_str(&r.line());
        new.push('\n');
    }
    let seal = super::table::checksum_line(&new);
    new.push_str(&seal);
    new.push('\n');
    if new != text {
        super::table::replace_file(out, &new)?;
    }
    Ok((computed, t.cut_line))
}
