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
//!
//! In parts: `store` (the table in memory), [`place`] (a sensor on the
//! levels and axes), `interpolate` (the score between grid points and
//! how sure it is); the edge rules' measured spreads are data in
//! [`super::rules`]. A marginal answer carries its [`Reason`].

mod answer;
mod interpolate;
pub mod place;
mod store;

use answer::outside;
pub use answer::{Confidence, MARGINAL_BAND, Outside, Reason, TableAnswer};
use interpolate::{between_levels, lookup_at_levels, near_the_line};
pub use place::{Bound, headroom, level_at_least, level_bound, level_position};
pub use store::Table;

use super::rules::{Rule, Spread, Spreads};
use crate::mc::point::ErrorSds;

/// A sensor between levels (or below tactical in some figure) is read at
/// the level above and at the level below: only where both are sure and
/// agree does that answer stand (method.md §5 "Edges"). The score is not monotone in
/// the higher-order errors (the filter's Q grows with them: in the tables
/// built with the study's rule, 25,049 car and 59,712 quadcopter pairs of
/// adjacent levels had the lower level scoring higher), so a pass above is
/// no pass below, nor a fail below a fail above. Otherwise the answer is
/// marginal, its score the best guess between the levels.
pub fn lookup(table: &Table, s: &ErrorSds) -> TableAnswer {
    lookup_with(table, s, &Spreads::SHIPPED)
}

/// [`lookup`] with the edge rules' spreads `spreads`: the shipped ones,
/// or in a test others fitted on part of a record.
pub fn lookup_with(table: &Table, s: &ErrorSds, spreads: &Spreads) -> TableAnswer {
    let (Some(ha), Some(hg)) = (
        level_bound(s, false, Bound::AtLeast),
        level_bound(s, true, Bound::AtLeast),
    ) else {
        return outside(Reason::Outside(Outside::HigherOrderAboveExtreme));
    };
    let (la, lg) = (
        level_bound(s, false, Bound::AtMost),
        level_bound(s, true, Bound::AtMost),
    );
    // A sensor whose figures fall below tactical is read at tactical, with
    // that rule's spread.
    let spread_if = |below: bool| {
        if below {
            spreads.of(Rule::BelowTactical, &table.spec.profile)
        } else {
            Spread::NONE
        }
    };
    let above_spread = spread_if((ha == 0 && la.is_none()) || (hg == 0 && lg.is_none()));
    let above = lookup_at_levels(table, s, ha, hg, above_spread, spreads);
    if (la, lg) == (Some(ha), Some(hg)) || (ha, hg) == (0, 0) {
        return above;
    }
    // Between levels the score is always the best guess between them
    // (what `examples/table_error.rs` measures), however sure the answer.
    let best = between_levels(table, s, spreads).unwrap_or_else(|| above.clone());
    if above.confidence != Confidence::Confident {
        return TableAnswer {
            confidence: above.confidence,
            ..best
        };
    }
    let below_tactical = spread_if(la.is_none() || lg.is_none());
    let (la, lg) = (la.unwrap_or(0), lg.unwrap_or(0));
    let below = lookup_at_levels(table, s, la, lg, below_tactical, spreads);
    if below.confidence == Confidence::Confident && below.pass == above.pass {
        // Both levels agree: the answer is theirs, its score the best
        // guess between them, sure only where 2 lies outside that guess's
        // measured error (times the band).
        let spread = spreads.of(Rule::BetweenLevels, &table.spec.profile);
        let confidence = if near_the_line(best.score, spread) {
            Confidence::Marginal(Reason::NearTwoBetweenLevels {
                score: best.score,
                spread,
            })
        } else {
            Confidence::Confident
        };
        return TableAnswer {
            pass: above.pass,
            score: best.score,
            confidence,
            worst_state: above.worst_state,
            spread,
        };
    }
    TableAnswer {
        confidence: Confidence::Marginal(Reason::BetweenLevels {
            above: (ha, hg),
            above_passes: above.pass,
            below: (la, lg),
            below_passes: (below.confidence == Confidence::Confident).then_some(below.pass),
        }),
        ..best
    }
}
