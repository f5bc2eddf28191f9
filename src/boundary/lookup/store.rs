//! A table in memory: every row parsed (a file), or indexed and parsed
//! on first use (the embedded tables); the refinement rungs above each
//! refined point; the refined edges and the gyro-bias lines the
//! interpolation reads.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use crate::boundary::table::{Row, TableFile, TableSpec};

/// A table in memory: its spec and each point's row, by index, with the
/// refinement rungs above each refined point.
///
/// A table read from a file ([`Table::new`]) has every row parsed and
/// checked. The embedded tables ([`Table::indexed`]) are only indexed
/// when loaded (each row's place in the text) and a row is parsed the
/// first time a lookup asks for it: a check reads a few hundred rows of
/// the 118,800, and loading in full would cost more than the answer.
#[derive(Debug)]
pub struct Table {
    pub spec: TableSpec,
    /// Where it came from (a path, or the embedded file), and its
    /// checksum where sealed: reports name the table that answered.
    pub origin: String,
    pub checksum: Option<String>,
    rows: Rows,
}

/// The line offsets of a point's rungs, and the rungs once parsed.
type LazyLadder = (Vec<usize>, OnceLock<Vec<(f64, Row)>>);

#[derive(Debug)]
enum Rows {
    Parsed {
        rows: Vec<Option<Row>>,
        ladders: BTreeMap<usize, Vec<(f64, Row)>>,
    },
    Indexed {
        text: &'static str,
        axis_text: Vec<Vec<String>>,
        /// Byte offset of each point's line (usize::MAX: not computed).
        at: Vec<usize>,
        rows: Vec<OnceLock<Option<Row>>>,
        /// Line offsets of the rungs above each refined point.
        ladder_at: BTreeMap<usize, LazyLadder>,
    },
}

impl Table {
    /// A table of rows already parsed.
    pub fn new(spec: TableSpec, file: TableFile) -> Table {
        let mut rows = vec![None; spec.grid.len()];
        for r in file.rows {
            let i = r.index;
            rows[i] = Some(r);
        }
        let mut ladders: BTreeMap<usize, Vec<(f64, Row)>> = BTreeMap::new();
        for r in file.refined {
            ladders.entry(r.row.index).or_default().push((r.gyro_bias, r.row));
        }
        for l in ladders.values_mut() {
            l.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        Table {
            spec,
            origin: String::new(),
            checksum: file.checksum,
            rows: Rows::Parsed { rows, ladders },
        }
    }

    /// A table over `text` read with [`crate::boundary::table::Depth::Index`]
    /// (`file`): rows parsed on first use. A row that does not parse
    /// counts as not computed (the embedded tables are checked whole by
    /// a test, so none does).
    pub fn indexed(spec: TableSpec, text: &'static str, file: &TableFile) -> Table {
        let n = spec.grid.len();
        let mut at = vec![usize::MAX; n];
        for &(i, off) in &file.point_lines {
            at[i] = off;
        }
        let mut ladder_at: BTreeMap<usize, LazyLadder> = BTreeMap::new();
        for &(lower, off) in &file.refine_lines {
            ladder_at.entry(lower).or_default().0.push(off);
        }
        Table {
            origin: String::new(),
            checksum: file.checksum.clone(),
            rows: Rows::Indexed {
                text,
                axis_text: crate::boundary::table::axis_text(&spec.grid),
                at,
                rows: (0..n).map(|_| OnceLock::new()).collect(),
                ladder_at,
            },
            spec,
        }
    }

    /// Grid point `i`'s row, if computed.
    pub fn row(&self, i: usize) -> Option<&Row> {
        match &self.rows {
            Rows::Parsed { rows, .. } => rows[i].as_ref(),
            Rows::Indexed {
                text,
                axis_text,
                at,
                rows,
                ..
            } => rows[i]
                .get_or_init(|| {
                    (at[i] != usize::MAX)
                        .then(|| crate::boundary::table::parse_point_line(text, at[i], &self.spec.grid, axis_text).ok())
                        .flatten()
                        .filter(|r| r.index == i)
                })
                .as_ref(),
        }
    }

    /// The rungs above grid point `lower`: (gyro bias deg/h, row), ascending.
    pub fn ladder(&self, lower: usize) -> &[(f64, Row)] {
        match &self.rows {
            Rows::Parsed { ladders, .. } => ladders.get(&lower).map_or(&[], Vec::as_slice),
            Rows::Indexed { text, ladder_at, .. } => match ladder_at.get(&lower) {
                None => &[],
                Some((offsets, parsed)) => parsed.get_or_init(|| {
                    let mut v: Vec<(f64, Row)> = offsets
                        .iter()
                        .filter_map(|&off| crate::boundary::table::parse_refine_line(text, off, &self.spec.grid).ok())
                        .filter(|r| r.row.index == lower)
                        .map(|r| (r.gyro_bias, r.row))
                        .collect();
                    v.sort_by(|a, b| a.0.total_cmp(&b.0));
                    v
                }),
            },
        }
    }

    /// Every computed row, in index order.
    pub fn computed(&self) -> impl Iterator<Item = &Row> {
        (0..self.spec.grid.len()).filter_map(|i| self.row(i))
    }

    /// The refined edge above grid point `lower`: the last rung (gyro
    /// bias, deg/h) agreeing with the lower point and the first
    /// disagreeing one (the upper grid point if no rung does). None where
    /// the two points agree or a point is not computed.
    pub fn edge(&self, lower: usize) -> Option<(f64, f64)> {
        let g = &self.spec.grid;
        let n = g.axes[5].values.len();
        if lower % n + 1 >= n {
            return None;
        }
        let (a, b) = (self.row(lower)?, self.row(lower + 1)?);
        if a.pass() == b.pass() {
            return None;
        }
        let mut last = g.ladder_value(lower, 0);
        let mut first = g.ladder_value(lower + 1, 0);
        for (bias, r) in self.ladder(lower) {
            if r.pass() == a.pass() {
                last = last.max(*bias);
            } else {
                first = first.min(*bias);
            }
        }
        Some((last, first))
    }

    /// The samples along the gyro-bias line through grid point `lower`
    /// and its upper neighbour: (gyro bias, row), ascending; None where a
    /// point is not computed.
    pub(super) fn line(&self, lower: usize) -> std::result::Result<Vec<(f64, &Row)>, usize> {
        let g = &self.spec.grid;
        let n = g.axes[5].values.len();
        let row = |i: usize| self.row(i).ok_or(i);
        let mut v = vec![(g.ladder_value(lower, 0), row(lower)?)];
        if lower % n + 1 < n {
            v.extend(self.ladder(lower).iter().map(|(b, r)| (*b, r)));
            v.push((g.ladder_value(lower + 1, 0), row(lower + 1)?));
        }
        Ok(v)
    }

    /// Points computed, of all.
    pub fn coverage(&self) -> (usize, usize) {
        let n = self.spec.grid.len();
        match &self.rows {
            Rows::Parsed { rows, .. } => (rows.iter().filter(|r| r.is_some()).count(), n),
            Rows::Indexed { at, .. } => (at.iter().filter(|&&a| a != usize::MAX).count(), n),
        }
    }
}
