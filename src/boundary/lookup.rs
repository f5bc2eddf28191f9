//! Answering from the table: a sensor placed in grid coordinates, its
//! score interpolated between the enclosing grid points, and a verdict
//! that says how sure it is.
//!
//! The rules (stated here, tested in `tests/it/boundary.rs`):
//! - biases and noises are placed on log axes; a per-axis figure by its
//!   largest axis (the grid's biases are isotropic);
//! - the higher-order errors go onto the five levels conservatively: a
//!   sensor takes the least level whose every figure (scale factor,
//!   cross-axis, g-sensitivity) is at least the sensor's; above the
//!   very-high level it is outside the grid;
//! - accelerometer noise below the grid's least (100 ug/rtHz) is outside
//!   the grid: less noise is not safe to round up to 100, since in the car
//!   table 110 of 12,540 point pairs pass at 200 ug/rtHz but fail at 100
//!   (7 the other way): a larger noise makes the filter more cautious;
//! - the score is interpolated multilinearly in log(score) over the four
//!   continuous axes (16 corners), levels fixed;
//! - the answer is marginal where the corners disagree, where the score
//!   lies within [`MARGINAL_BAND`] of 2, where a corner diverged or is not
//!   computed yet, or where the point is outside the grid.

use super::table::{Row, TableFile, TableSpec};
use crate::mc::point::{ErrorSds, Level};
use crate::mc::score::THRESHOLD;
use crate::sim::earth::{DEG_TO_RAD, G_0};

/// A table in memory: its spec and each point's row, by index.
#[derive(Clone, Debug)]
pub struct Table {
    pub spec: TableSpec,
    pub rows: Vec<Option<Row>>,
}

impl Table {
    pub fn new(spec: TableSpec, file: TableFile) -> Table {
        let mut rows = vec![None; spec.grid.len()];
        for r in file.rows {
            let i = r.index;
            rows[i] = Some(r);
        }
        Table { spec, rows }
    }

    /// Points computed, of all.
    pub fn coverage(&self) -> (usize, usize) {
        (self.rows.iter().filter(|r| r.is_some()).count(), self.rows.len())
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
    pub worst_state: String,
}

/// The least level whose figures are all at least the sensor's (None:
/// above very-high).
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
pub fn lookup(table: &Table, s: &ErrorSds) -> TableAnswer {
    let grid = &table.spec.grid;
    let outside = |why: String| TableAnswer {
        pass: false,
        score: f64::NAN,
        confidence: Confidence::Marginal(why),
        worst_state: String::new(),
    };
    let (Some(la), Some(lg)) = (level_at_least(s, false), level_at_least(s, true)) else {
        return outside("higher-order errors above the very-high level: outside the grid".into());
    };
    let x = place(s);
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
    // The 16 corners (fewer distinct where a fraction is 0 or the axis has
    // one value).
    let mut log_score = 0.0;
    let mut any_pass = false;
    let mut any_fail = false;
    let mut diverged = false;
    let mut nearest: Option<(&Row, f64)> = None;
    for corner in 0..16usize {
        let mut c = [la, lg, 0, 0, 0, 0];
        let mut w = 1.0;
        for k in 0..4 {
            let up = corner >> k & 1 == 1;
            let (i, t) = br[k];
            let n = grid.axes[k + 2].values.len();
            c[k + 2] = if up { (i + 1).min(n - 1) } else { i };
            w *= if up { t } else { 1.0 - t };
        }
        if w == 0.0 {
            continue;
        }
        let Some(row) = &table.rows[grid.index(&c)] else {
            return outside(format!("grid point {} is not computed yet", grid.index(&c)));
        };
        any_pass |= row.pass();
        any_fail |= !row.pass();
        diverged |= row.diverged_runs > 0;
        log_score += w * row.score.ln();
        if nearest.is_none_or(|(_, nw)| w > nw) {
            nearest = Some((row, w));
        }
    }
    let score = log_score.exp();
    let pass = !diverged && score <= THRESHOLD;
    let confidence = if any_pass && any_fail {
        Confidence::Marginal("the enclosing grid points disagree".into())
    } else if diverged && any_pass {
        Confidence::Marginal("runs diverged at an enclosing grid point".into())
    } else if (score / THRESHOLD).ln().abs() <= MARGINAL_BAND.ln() && !diverged {
        Confidence::Marginal(format!(
            "the score {} is within a factor {MARGINAL_BAND} of 2",
            crate::fmt::fmt_g((score * 1000.0).round() / 1000.0)
        ))
    } else {
        Confidence::Confident
    };
    TableAnswer {
        pass: if any_fail && !any_pass { false } else { pass },
        score,
        confidence,
        worst_state: nearest.map_or(String::new(), |(r, _)| r.worst_state.clone()),
    }
}
