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

mod interpolate;
pub mod place;
mod store;

use std::fmt;

use interpolate::{between_levels, lookup_at_levels, near_the_line};
pub use place::{Bound, headroom, level_at_least, level_bound, level_position};
pub use store::Table;

use super::rules::{Rule, Spread, Spreads};
use crate::mc::point::{ErrorSds, Level};

/// A score within this factor of 2 (either way) is marginal: about twice
/// the score's standard error near the pass line at 100 runs (0.13-0.16,
/// `tests/it/montecarlo.rs`).
pub const MARGINAL_BAND: f64 = 1.15;

/// How sure a table answer is.
#[derive(Clone, Debug, PartialEq)]
pub enum Confidence {
    Confident,
    /// Why not.
    Marginal(Reason),
}

/// Why a table answer is unsure (its text is what reports print).
#[derive(Clone, Debug, PartialEq)]
pub enum Reason {
    /// The enclosing table points disagree.
    CornersDisagree,
    /// Runs diverged at an enclosing table point (and another passes).
    Diverged,
    /// The score may lie on either side of 2: within [`MARGINAL_BAND`],
    /// and the `spread` of the edge rules applied (with `interpolated`,
    /// interpolation among them).
    NearTwo {
        score: f64,
        spread: Spread,
        interpolated: bool,
    },
    /// Between higher-order levels whose answers agree, the best guess
    /// between them may lie on either side of 2.
    NearTwoBetweenLevels { score: f64, spread: Spread },
    /// Between higher-order levels (accel, gyro) whose answers differ, or
    /// the lower one (`below_passes` None) is unsure.
    BetweenLevels {
        above: (usize, usize),
        above_passes: bool,
        below: (usize, usize),
        below_passes: Option<bool>,
    },
    /// A grid point the answer needs is not computed yet.
    NotComputed { index: usize },
    /// The sensor is outside what the table holds.
    Outside(Outside),
}

/// How a sensor is outside the table.
#[derive(Clone, Debug, PartialEq)]
pub enum Outside {
    HigherOrderAboveExtreme,
    CoarserQuantization,
    /// A continuous coordinate (in the grid's unit) beyond its axis.
    Axis {
        name: &'static str,
        value: f64,
    },
    /// A grid of one's own that lacks the (accel, gyro) levels.
    NoLevel {
        accel: usize,
        gyro: usize,
    },
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let level = |i: usize| Level::ALL[i].name();
        match self {
            Reason::CornersDisagree => write!(f, "the enclosing table points disagree"),
            Reason::Diverged => write!(f, "runs diverged at an enclosing table point"),
            Reason::NearTwo { score, spread, .. } if *spread == Spread::NONE => {
                write!(
                    f,
                    "the score {} is within a factor {MARGINAL_BAND} of 2",
                    round3(*score)
                )
            }
            Reason::NearTwo {
                score,
                spread,
                interpolated,
            } => write!(
                f,
                "the score {} may lie on either side of 2 (a factor {MARGINAL_BAND}, and {}-{}x for {})",
                round3(*score),
                round3(spread.lo),
                round3(spread.hi),
                if *interpolated {
                    "interpolating and the grid's edge rules"
                } else {
                    "the grid's edge rules"
                }
            ),
            Reason::NearTwoBetweenLevels { score, spread } => write!(
                f,
                "higher-order figures between levels that agree, and the best guess {} between them may lie on either side of 2 (a factor {MARGINAL_BAND}, and {}-{}x for placing it between levels)",
                round3(*score),
                round3(spread.lo),
                round3(spread.hi)
            ),
            Reason::BetweenLevels {
                above,
                above_passes,
                below,
                below_passes,
            } => write!(
                f,
                "higher-order figures between levels: {} / {} {}, {} / {} {}",
                level(above.0),
                level(above.1),
                if *above_passes { "passes" } else { "fails" },
                level(below.0),
                level(below.1),
                match below_passes {
                    Some(true) => "passes",
                    Some(false) => "fails",
                    None => "is unsure",
                }
            ),
            Reason::NotComputed { index } => write!(f, "grid point {index} is not computed yet"),
            Reason::Outside(Outside::HigherOrderAboveExtreme) => {
                write!(f, "higher-order errors above the extreme level: outside the grid")
            }
            Reason::Outside(Outside::CoarserQuantization) => {
                write!(f, "quantization coarser than the table's: outside the grid")
            }
            Reason::Outside(Outside::Axis { name, value }) => {
                write!(f, "{name} {} outside the grid", crate::fmt::fmt_g(*value))
            }
            Reason::Outside(Outside::NoLevel { accel, gyro }) => {
                write!(
                    f,
                    "the table holds no {} / {} higher-order level",
                    level(*accel),
                    level(*gyro)
                )
            }
        }
    }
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
    /// The range by which the true score may differ from the one read (the
    /// edge rules applied, interpolation, placing between levels;
    /// measured, [`super::rules`]).
    pub spread: Spread,
}

impl TableAnswer {
    /// The score's 95 % interval: the score times the reading's
    /// [`Spread`] and [`MARGINAL_BAND`] either way (about two standard
    /// errors of a 100-run score, which the table's points are). An answer
    /// is sure exactly where 2 lies outside it. None without a score.
    pub fn interval(&self) -> Option<(f64, f64)> {
        self.score.is_finite().then(|| {
            (
                self.score * self.spread.lo / MARGINAL_BAND,
                self.score * self.spread.hi * MARGINAL_BAND,
            )
        })
    }
}

/// The table's answer at `s`.
///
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

/// An answer with no score, marginal for `why`.
fn outside(why: Reason) -> TableAnswer {
    TableAnswer {
        pass: false,
        score: f64::NAN,
        confidence: Confidence::Marginal(why),
        worst_state: "-",
        spread: Spread::NONE,
    }
}

/// `x` to 3 decimals, shortest.
fn round3(x: f64) -> String {
    crate::fmt::fmt_g((x * 1000.0).round() / 1000.0)
}
