//! What a table lookup answers: a verdict, its score and range, and how
//! sure it is ([`Confidence`], with the [`Reason`] where it is not).

use std::fmt;

use crate::boundary::rules::Spread;
use crate::mc::point::Level;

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
/// An answer with no score, marginal for `why`.
pub(super) fn outside(why: Reason) -> TableAnswer {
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
