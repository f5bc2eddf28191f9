//! The score read between grid points: along gyro bias between the
//! nearest samples of each grid line (refinement rungs included), across
//! the other three continuous axes multilinearly, all in log(score) and
//! log(figure), with the levels fixed; the best guess between levels;
//! whether an answer is sure.

use super::Table;
use super::answer::{Confidence, MARGINAL_BAND, Outside, Reason, TableAnswer, outside};
use super::place::{AXIS_SLACK, FLOAT_SLACK, bracket, level_position, place};
use crate::boundary::rules::{Rule, Spread, Spreads};
use crate::boundary::table::Row;
use crate::mc::point::{ACCEL_QUANT, ErrorSds, GYRO_QUANT};
use crate::mc::score::THRESHOLD;

/// The table's best guess for a sensor between levels, for the searches
/// and as the score of a marginal answer: the score interpolated in log
/// space between the levels around its [`level_position`]s (bilinear over
/// accelerometer and gyro levels). None where a corner has no score.
pub(super) fn between_levels(table: &Table, s: &ErrorSds, spreads: &Spreads) -> Option<TableAnswer> {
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
            let a = lookup_at_levels(table, s, (fa + da).min(5), (fg + dg).min(5), Spread::NONE, spreads);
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
        spread: spreads.of(Rule::BetweenLevels, &table.spec.profile),
    })
}

/// The table's answer at `s` with the higher-order errors read at levels
/// `la` (accel) and `lg` (gyro), the true score within `spread` of the
/// one read (and of the other edge rules it applies). A grid of one's own
/// may hold only some levels: a level it lacks is outside it. `spreads`:
/// the edge rules' ([`Spreads::SHIPPED`] but in tests).
pub(super) fn lookup_at_levels(
    table: &Table,
    s: &ErrorSds,
    la: usize,
    lg: usize,
    spread: Spread,
    spreads: &Spreads,
) -> TableAnswer {
    let grid = &table.spec.grid;
    let position = |k: usize, level: usize| grid.axes[k].values.iter().position(|&v| v == level as f64);
    let (Some(la), Some(lg)) = (position(0, la), position(1, lg)) else {
        return outside(Reason::Outside(Outside::NoLevel { accel: la, gyro: lg }));
    };
    // The table's quantization is the method's fixed one (method.md §1).
    let mut spread = spread;
    if s.accel_quant > ACCEL_QUANT * (1.0 + AXIS_SLACK) || s.gyro_quant > GYRO_QUANT * (1.0 + AXIS_SLACK) {
        return outside(Reason::Outside(Outside::CoarserQuantization));
    }
    if s.accel_quant < ACCEL_QUANT * (1.0 - AXIS_SLACK) || s.gyro_quant < GYRO_QUANT * (1.0 - AXIS_SLACK) {
        spread = spread.and(spreads.of(Rule::FinerQuant, &table.spec.profile));
    }
    let mut x = place(s);
    for (k, rule) in [
        (0, Rule::LowAccelNoise),
        (1, Rule::LowGyroNoise),
        (2, Rule::LowAccelBias),
        (3, Rule::LowGyroBias),
    ] {
        let least = grid.axes[k + 2].values[0];
        if x[k] < least * (1.0 - AXIS_SLACK) {
            x[k] = least;
            spread = spread.and(spreads.of(rule, &table.spec.profile));
        }
    }
    // Biases that differ by axis are read as isotropic at the largest.
    let anisotropic = |v: &nalgebra::Vector3<f64>| v.min() < v.max() * (1.0 - AXIS_SLACK);
    if anisotropic(&s.accel_bias) || anisotropic(&s.gyro_bias) {
        spread = spread.and(spreads.of(Rule::PerAxisBias, &table.spec.profile));
    }
    let mut br = [(0usize, 0.0f64); 4];
    for (k, axis) in (2..6).enumerate() {
        match bracket(&grid.axes[axis].values, x[k]) {
            Some(b) => br[k] = b,
            None => {
                return outside(Reason::Outside(Outside::Axis {
                    name: grid.axes[axis].name,
                    value: x[k],
                }));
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
    let strictly_between = |t: f64| t > AXIS_SLACK && t < 1.0 - AXIS_SLACK;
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
            Err(index) => return outside(Reason::NotComputed { index }),
        };
        // The adjacent pair around the gyro bias (or the one sample on it).
        let xg = x[3].clamp(samples[0].0, samples[samples.len() - 1].0);
        let b = samples
            .iter()
            .position(|(g, _)| *g >= xg * (1.0 - FLOAT_SLACK))
            .unwrap_or(samples.len() - 1);
        let used: Vec<(&Row, f64)> = if b == 0 || samples[b].0 <= xg * (1.0 + FLOAT_SLACK) {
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
        spread = spread.and(spreads.of(Rule::Interpolation, &table.spec.profile));
    }
    let confidence = if any_pass && any_fail {
        Confidence::Marginal(Reason::CornersDisagree)
    } else if diverged && any_pass {
        Confidence::Marginal(Reason::Diverged)
    } else if !diverged && near_the_line(score, spread) {
        Confidence::Marginal(Reason::NearTwo {
            score,
            spread,
            interpolated,
        })
    } else {
        Confidence::Confident
    };
    TableAnswer {
        pass: if any_fail && !any_pass { false } else { pass },
        score,
        confidence,
        worst_state: nearest.map_or("-", |(r, _)| r.worst_state),
        spread,
    }
}

/// Whether 2 lies within `score`'s range (`spread`, times the band).
pub(super) fn near_the_line(score: f64, spread: Spread) -> bool {
    score * spread.lo / MARGINAL_BAND <= THRESHOLD && THRESHOLD <= score * spread.hi * MARGINAL_BAND
}
