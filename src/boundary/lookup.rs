//! Answering from the table: a sensor placed in grid coordinates, its
//! score interpolated between the enclosing grid points, and a verdict
//! that says how sure it is.
//!
//! The rules (stated here and in boundary/README.md, tested in
//! `tests/it/boundary.rs`):
//! - biases and noises are placed on log axes; a per-axis figure by its
//!   largest axis (the grid's biases are isotropic);
//! - the higher-order errors go onto the six levels: a sensor is read at
//!   the least level whose every figure (scale factor, cross-axis,
//!   g-sensitivity) is at least the sensor's and at the greatest whose
//!   figures are all at most the sensor's; where those differ, the answer
//!   is sure only if both levels are sure and agree (the score is not
//!   monotone in the higher-order errors), its score then the best guess
//!   of [`level_position`] between them (the score blended between the
//!   levels around the mean of the figures' places on the level ladder);
//!   above the extreme level a sensor is outside the grid;
//! - a noise below the grid's least (100 ug/rtHz, 0.01 deg/rth; the quiet
//!   parts and most arrays) is read at the least, and so is a bias below
//!   the least (0.1 mg, 0.1 deg/h: tactical arrays, deep
//!   pre-calibration); a quantization finer than the table's (an array's
//!   is smaller by sqrt(N)) at the table's; a higher-order figure below
//!   tactical at tactical; a coarser quantization is outside;
//! - along gyro bias the score is interpolated between the nearest samples
//!   of each grid line, the refinement rungs included; across the other
//!   three continuous axes multilinearly (8 lines), all in log(score) and
//!   log(figure), levels fixed;
//! - every such reading (an edge rule, per-axis biases, interpolation, the
//!   best guess between levels) carries the range by which the true score
//!   may differ from the one read ([`Spread`], measured: see
//!   [`super::rules`]), and the answer is marginal where 2 lies within the
//!   score's range times [`MARGINAL_BAND`]; so it is where the samples it
//!   uses disagree, where one of them diverged or is not computed, or
//!   where the point is outside the grid.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use super::rules::{Rule, Spread};
use super::table::{Row, TableFile, TableSpec};
use crate::mc::point::{ErrorSds, Level};
use crate::mc::score::THRESHOLD;
use crate::sim::earth::{DEG_TO_RAD, G_0};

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

    /// A table over `text` read with [`super::table::Depth::Index`]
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
                axis_text: super::table::axis_text(&spec.grid),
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
                        .then(|| super::table::parse_point_line(text, at[i], &self.spec.grid, axis_text).ok())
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
                        .filter_map(|&off| super::table::parse_refine_line(text, off, &self.spec.grid).ok())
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
    fn line(&self, lower: usize) -> std::result::Result<Vec<(f64, &Row)>, usize> {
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

/// A score within this factor of 2 (either way) is marginal: about twice
/// the score's standard error near the pass line at 100 runs (0.13-0.16,
/// `tests/it/montecarlo.rs`).
pub const MARGINAL_BAND: f64 = 1.15;

/// How sure a table answer is.
#[derive(Clone, Debug, PartialEq)]
pub enum Confidence {
    Confident,
    /// Why not: the corners disagree, near the line, outside the grid, ...
    Marginal(String),
}

/// A verdict from the table.
#[derive(Clone, Debug, PartialEq)]
pub struct TableAnswer {
    pub pass: bool,
    /// The interpolated score (infinite when every corner diverged).
    pub score: f64,
    pub confidence: Confidence,
    /// The worst state of the nearest corner.
    pub worst_state: &'static str,
}

/// The least level whose figures are all at least the sensor's (None:
/// above the extreme level).
pub fn level_at_least(s: &ErrorSds, gyro: bool) -> Option<usize> {
    Level::ALL.iter().position(|l| {
        if gyro {
            let g = l.gyro();
            s.gyro_ho.scale_factor <= g.scale_factor * (1.0 + 1e-12)
                && s.gyro_ho.cross_axis <= g.cross_axis * (1.0 + 1e-12)
                && s.gyro_ho.g_sensitivity <= g.g_sensitivity * (1.0 + 1e-12)
        } else {
            let a = l.accel();
            s.accel_ho.scale_factor <= a.scale_factor * (1.0 + 1e-12)
                && s.accel_ho.cross_axis <= a.cross_axis * (1.0 + 1e-12)
        }
    })
}

/// Where `x` falls on an ascending axis: (lower index, fraction in log
/// space), or None outside it.
fn bracket(values: &[f64], x: f64) -> Option<(usize, f64)> {
    let (first, last) = (values[0], values[values.len() - 1]);
    if !(first * (1.0 - 1e-9)..=last * (1.0 + 1e-9)).contains(&x) {
        return None;
    }
    if values.len() == 1 {
        return Some((0, 0.0));
    }
    let x = x.clamp(first, last);
    let i = values.windows(2).position(|w| x <= w[1]).unwrap_or(values.len() - 2);
    let t = (x.ln() - values[i].ln()) / (values[i + 1].ln() - values[i].ln());
    Some((i, t.clamp(0.0, 1.0)))
}

/// The sensor's coordinates in the grid's display units:
/// (accel noise, gyro noise, accel bias, gyro bias).
fn place(s: &ErrorSds) -> [f64; 4] {
    [
        s.accel_noise / (1e-6 * G_0),
        s.gyro_noise / (DEG_TO_RAD / 60.0),
        s.accel_bias.max() / (1e-3 * G_0),
        s.gyro_bias.max() / (DEG_TO_RAD / 3600.0),
    ]
}

/// The table's answer at `s`.
///
/// A sensor between levels (or below tactical in some figure) is read at
/// the level above and at the level below: only where both are sure and
/// agree does that answer stand (issue 18 §4). The score is not monotone in
/// the higher-order errors (the filter's Q grows with them: in the tables
/// built with the study's rule, 25,049 car and 59,712 quadcopter pairs of
/// adjacent levels had the lower level scoring higher), so a pass above is
/// no pass below, nor a fail below a fail above. Otherwise the answer is
/// marginal, its score the best guess between the levels.
pub fn lookup(table: &Table, s: &ErrorSds) -> TableAnswer {
    let (Some(ha), Some(hg)) = (level_at_least(s, false), level_at_least(s, true)) else {
        return outside("higher-order errors above the extreme level: outside the grid".into());
    };
    let (la, lg) = (level_at_most(s, false), level_at_most(s, true));
    // A sensor whose figures fall below tactical is read at tactical, with
    // that rule's spread.
    let spread_if = |below: bool| {
        if below {
            Rule::BelowTactical.spread(&table.spec.profile)
        } else {
            Spread::NONE
        }
    };
    let above_spread = spread_if((ha == 0 && la.is_none()) || (hg == 0 && lg.is_none()));
    let above = lookup_at_levels(table, s, ha, hg, above_spread);
    if (la, lg) == (Some(ha), Some(hg)) || (ha, hg) == (0, 0) {
        return above;
    }
    // Between levels the score is always the best guess between them
    // (what `examples/table_error.rs` measures), however sure the answer.
    let best = between_levels(table, s).unwrap_or_else(|| above.clone());
    if above.confidence != Confidence::Confident {
        return TableAnswer {
            confidence: above.confidence,
            ..best
        };
    }
    let below_tactical = spread_if(la.is_none() || lg.is_none());
    let (la, lg) = (la.unwrap_or(0), lg.unwrap_or(0));
    let below = lookup_at_levels(table, s, la, lg, below_tactical);
    if below.confidence == Confidence::Confident && below.pass == above.pass {
        // Both levels agree: the answer is theirs, its score the best
        // guess between them, sure only where 2 lies outside that guess's
        // measured error (times the band).
        let spread = Rule::BetweenLevels.spread(&table.spec.profile);
        let confidence = if near_the_line(best.score, spread) {
            Confidence::Marginal(format!(
                "higher-order figures between levels that agree, and the best guess {} between them may lie on either side of 2 (a factor {MARGINAL_BAND}, and {}-{}x for placing it between levels)",
                round3(best.score),
                round3(spread.lo),
                round3(spread.hi)
            ))
        } else {
            Confidence::Confident
        };
        return TableAnswer {
            pass: above.pass,
            score: best.score,
            confidence,
            worst_state: above.worst_state,
        };
    }
    TableAnswer {
        confidence: Confidence::Marginal(format!(
            "higher-order figures between levels: {} / {} {}, {} / {} {}",
            Level::ALL[ha].name(),
            Level::ALL[hg].name(),
            if above.pass { "passes" } else { "fails" },
            Level::ALL[la].name(),
            Level::ALL[lg].name(),
            match (&below.confidence, below.pass) {
                (Confidence::Confident, true) => "passes",
                (Confidence::Confident, false) => "fails",
                _ => "is unsure",
            }
        )),
        ..best
    }
}

/// A sensor's place on the level ladder of one sensor (accelerometer, or
/// gyro with `gyro`): per figure, the level index it reaches, fractional
/// between two levels (log scale), 0 at or below tactical; the mean over
/// its figures. A best guess for a sensor whose figures sit at different
/// levels (a g-sensitivity at "high" with scale factors at "low"): the
/// confident answers keep the conservative rule of [`lookup`]. None above
/// the extreme level.
pub fn level_position(s: &ErrorSds, gyro: bool) -> Option<f64> {
    let ladder = |f: fn(&Level) -> f64| Level::ALL.map(|l| f(&l));
    // Fixed-size (searches call this at every step): the gyro's three
    // figures, or the accelerometer's two.
    let all: [(f64, [f64; 6]); 3] = if gyro {
        [
            (s.gyro_ho.scale_factor, ladder(|l| l.gyro().scale_factor)),
            (s.gyro_ho.cross_axis, ladder(|l| l.gyro().cross_axis)),
            (s.gyro_ho.g_sensitivity, ladder(|l| l.gyro().g_sensitivity)),
        ]
    } else {
        [
            (s.accel_ho.scale_factor, ladder(|l| l.accel().scale_factor)),
            (s.accel_ho.cross_axis, ladder(|l| l.accel().cross_axis)),
            (0.0, [0.0; 6]),
        ]
    };
    let figures = &all[..if gyro { 3 } else { 2 }];
    let sum = figures.iter().try_fold(0.0f64, |sum, (x, l)| {
        let i = l.iter().position(|&v| *x <= v * (1.0 + 1e-12))?;
        let p = if i == 0 {
            0.0
        } else {
            (i - 1) as f64 + ((x / l[i - 1]).ln() / (l[i] / l[i - 1]).ln()).clamp(0.0, 1.0)
        };
        Some(sum + p)
    })?;
    Some(sum / figures.len() as f64)
}

/// The table's best guess for a sensor between levels, for the searches
/// and as the score of a marginal answer: the score interpolated in log
/// space between the levels around its [`level_position`]s (bilinear over
/// accelerometer and gyro levels). None where a corner has no score.
fn between_levels(table: &Table, s: &ErrorSds) -> Option<TableAnswer> {
    let (pa, pg) = (level_position(s, false)?, level_position(s, true)?);
    let (fa, fg) = (pa.floor() as usize, pg.floor() as usize);
    let (ta, tg) = (pa - fa as f64, pg - fg as f64);
    let mut log_score = 0.0;
    let mut nearest: Option<(TableAnswer, f64)> = None;
    for (da, wa) in [(0, 1.0 - ta), (1, ta)] {
        for (dg, wg) in [(0, 1.0 - tg), (1, tg)] {
            let w = wa * wg;
            if w == 0.0 {
                continue;
            }
            let a = lookup_at_levels(table, s, (fa + da).min(5), (fg + dg).min(5), Spread::NONE);
            if !a.score.is_finite() {
                return None;
            }
            log_score += w * a.score.ln();
            if nearest.as_ref().is_none_or(|(_, nw)| w > *nw) {
                nearest = Some((a, w));
            }
        }
    }
    let (near, w) = nearest?;
    let score = log_score.exp();
    // A dominant corner that fails only through diverged runs fails here.
    let pass = score <= THRESHOLD && !(w > 0.5 && !near.pass && near.score <= THRESHOLD);
    Some(TableAnswer {
        pass,
        score,
        confidence: near.confidence,
        worst_state: near.worst_state,
    })
}

/// How far `param` may be multiplied at `s` before the sensor leaves the
/// table's grid upward (its top noise or bias, its highest higher-order
/// level): the edge of what the table can answer. None where the
/// parameter is zero (no edge to reach). Below 1 where the sensor is past
/// the edge already.
pub fn headroom(table: &Table, s: &ErrorSds, param: crate::mc::parameter::Parameter) -> Option<f64> {
    use crate::mc::parameter::Parameter as P;
    let grid = &table.spec.grid;
    let top = |axis: usize| grid.axes[axis].values[grid.axes[axis].values.len() - 1];
    let x = place(s);
    let level = |axis: usize| Level::ALL[top(axis) as usize];
    let ratio = |edge: f64, now: f64| (now > 0.0).then(|| edge / now);
    let min = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    match param {
        P::AccelNoise => ratio(top(2), x[0]),
        P::GyroNoise => ratio(top(3), x[1]),
        P::AccelBias => ratio(top(4), x[2]),
        P::GyroBias => ratio(top(5), x[3]),
        P::AccelHigherOrder => {
            let a = level(0).accel();
            min(
                ratio(a.scale_factor, s.accel_ho.scale_factor),
                ratio(a.cross_axis, s.accel_ho.cross_axis),
            )
        }
        P::GyroHigherOrder => {
            let g = level(1).gyro();
            min(
                ratio(g.scale_factor, s.gyro_ho.scale_factor),
                ratio(g.cross_axis, s.gyro_ho.cross_axis),
            )
        }
        P::GyroGSensitivity => ratio(level(1).gyro().g_sensitivity, s.gyro_ho.g_sensitivity),
    }
}

/// An answer with no score, marginal for `why`.
fn outside(why: String) -> TableAnswer {
    TableAnswer {
        pass: false,
        score: f64::NAN,
        confidence: Confidence::Marginal(why),
        worst_state: "-",
    }
}

/// The greatest level whose figures are all at most the sensor's (None:
/// some figure below tactical's).
pub fn level_at_most(s: &ErrorSds, gyro: bool) -> Option<usize> {
    Level::ALL.iter().rposition(|l| {
        if gyro {
            let g = l.gyro();
            s.gyro_ho.scale_factor >= g.scale_factor * (1.0 - 1e-12)
                && s.gyro_ho.cross_axis >= g.cross_axis * (1.0 - 1e-12)
                && s.gyro_ho.g_sensitivity >= g.g_sensitivity * (1.0 - 1e-12)
        } else {
            let a = l.accel();
            s.accel_ho.scale_factor >= a.scale_factor * (1.0 - 1e-12)
                && s.accel_ho.cross_axis >= a.cross_axis * (1.0 - 1e-12)
        }
    })
}

/// The table's answer at `s` with the higher-order errors read at levels
/// `la` (accel) and `lg` (gyro), the true score within `spread` of the
/// one read (and of the other edge rules it applies). A grid of one's own
/// may hold only some levels: a level it lacks is outside it.
fn lookup_at_levels(table: &Table, s: &ErrorSds, la: usize, lg: usize, spread: Spread) -> TableAnswer {
    let grid = &table.spec.grid;
    let position = |k: usize, level: usize| grid.axes[k].values.iter().position(|&v| v == level as f64);
    let (Some(la), Some(lg)) = (position(0, la), position(1, lg)) else {
        return outside(format!(
            "the table holds no {} / {} higher-order level",
            Level::ALL[la].name(),
            Level::ALL[lg].name()
        ));
    };
    // The table's quantization is the method's fixed one (method.md §1).
    use crate::mc::point::{ACCEL_QUANT, GYRO_QUANT};
    let mut spread = spread;
    if s.accel_quant > ACCEL_QUANT * (1.0 + 1e-9) || s.gyro_quant > GYRO_QUANT * (1.0 + 1e-9) {
        return outside("quantization coarser than the table's: outside the grid".into());
    }
    if s.accel_quant < ACCEL_QUANT * (1.0 - 1e-9) || s.gyro_quant < GYRO_QUANT * (1.0 - 1e-9) {
        spread = spread.and(Rule::FinerQuant.spread(&table.spec.profile));
    }
    let mut x = place(s);
    for (k, rule) in [
        (0, Rule::LowAccelNoise),
        (1, Rule::LowGyroNoise),
        (2, Rule::LowAccelBias),
        (3, Rule::LowGyroBias),
    ] {
        let least = grid.axes[k + 2].values[0];
        if x[k] < least * (1.0 - 1e-9) {
            x[k] = least;
            spread = spread.and(rule.spread(&table.spec.profile));
        }
    }
    // Biases that differ by axis are read as isotropic at the largest.
    let anisotropic = |v: &nalgebra::Vector3<f64>| v.min() < v.max() * (1.0 - 1e-9);
    if anisotropic(&s.accel_bias) || anisotropic(&s.gyro_bias) {
        spread = spread.and(Rule::PerAxisBias.spread(&table.spec.profile));
    }
    let mut br = [(0usize, 0.0f64); 4];
    for (k, axis) in (2..6).enumerate() {
        match bracket(&grid.axes[axis].values, x[k]) {
            Some(b) => br[k] = b,
            None => {
                return outside(format!(
                    "{} {} outside the grid",
                    grid.axes[axis].name,
                    crate::fmt::fmt_g(x[k])
                ));
            }
        }
    }
    // The 8 lines along gyro bias (fewer distinct where a fraction is 0
    // or an axis has one value), each sampled at the sensor's gyro bias.
    let mut log_score = 0.0;
    let mut any_pass = false;
    let mut any_fail = false;
    let mut diverged = false;
    let mut nearest: Option<(&Row, f64)> = None;
    let strictly_between = |t: f64| t > 1e-9 && t < 1.0 - 1e-9;
    let mut interpolated = br[..3].iter().any(|&(_, t)| strictly_between(t));
    for corner in 0..8usize {
        let mut c = [la, lg, 0, 0, 0, br[3].0];
        let mut w = 1.0;
        for k in 0..3 {
            let up = corner >> k & 1 == 1;
            let (i, t) = br[k];
            let n = grid.axes[k + 2].values.len();
            c[k + 2] = if up { (i + 1).min(n - 1) } else { i };
            w *= if up { t } else { 1.0 - t };
        }
        if w == 0.0 {
            continue;
        }
        let samples = match table.line(grid.index(&c)) {
            Ok(v) => v,
            Err(i) => return outside(format!("grid point {i} is not computed yet")),
        };
        // The adjacent pair around the gyro bias (or the one sample on it).
        let xg = x[3].clamp(samples[0].0, samples[samples.len() - 1].0);
        let b = samples
            .iter()
            .position(|(g, _)| *g >= xg * (1.0 - 1e-12))
            .unwrap_or(samples.len() - 1);
        let used: Vec<(&Row, f64)> = if b == 0 || samples[b].0 <= xg * (1.0 + 1e-12) {
            vec![(samples[b].1, 1.0)]
        } else {
            let (ga, gb) = (samples[b - 1].0, samples[b].0);
            let t = (xg.ln() - ga.ln()) / (gb.ln() - ga.ln());
            interpolated |= strictly_between(t);
            vec![(samples[b - 1].1, 1.0 - t), (samples[b].1, t)]
        };
        for (row, wl) in used {
            any_pass |= row.pass();
            any_fail |= !row.pass();
            diverged |= row.diverged_runs > 0;
            log_score += w * wl * row.score.ln();
            if nearest.is_none_or(|(_, nw)| w * wl > nw) {
                nearest = Some((row, w * wl));
            }
        }
    }
    let score = log_score.exp();
    let pass = !diverged && score <= THRESHOLD;
    if interpolated {
        spread = spread.and(Rule::Interpolation.spread(&table.spec.profile));
    }
    let confidence = if any_pass && any_fail {
        Confidence::Marginal("the enclosing table points disagree".into())
    } else if diverged && any_pass {
        Confidence::Marginal("runs diverged at an enclosing table point".into())
    } else if !diverged && near_the_line(score, spread) {
        Confidence::Marginal(if spread == Spread::NONE {
            format!("the score {} is within a factor {MARGINAL_BAND} of 2", round3(score))
        } else {
            format!(
                "the score {} may lie on either side of 2 (a factor {MARGINAL_BAND}, and {}-{}x for {})",
                round3(score),
                round3(spread.lo),
                round3(spread.hi),
                if interpolated {
                    "interpolating and the grid's edge rules"
                } else {
                    "the grid's edge rules"
                }
            )
        })
    } else {
        Confidence::Confident
    };
    TableAnswer {
        pass: if any_fail && !any_pass { false } else { pass },
        score,
        confidence,
        worst_state: nearest.map_or("-", |(r, _)| r.worst_state),
    }
}

/// Whether 2 lies within `score`'s range (`spread`, times the band).
fn near_the_line(score: f64, spread: Spread) -> bool {
    score * spread.lo / MARGINAL_BAND <= THRESHOLD && THRESHOLD <= score * spread.hi * MARGINAL_BAND
}

/// `x` to 3 decimals, shortest.
fn round3(x: f64) -> String {
    crate::fmt::fmt_g((x * 1000.0).round() / 1000.0)
}
