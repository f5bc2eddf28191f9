//! Where a check's Monte Carlo work goes: per phase of the evaluation
//! (the report's own verdicts, the retuning, each limit's or margin's
//! search, the plan, the array, the figures at typical values) and per
//! purpose (a search step, a report's verdict, a confirmation at another
//! seed, a retuning tried), the points simulated, their runs and seconds,
//! and the points answered from memory (interface.md JSON `run.cost`).
//!
//! The evaluation is sequential at this level (a point's runs are what run
//! in parallel), so the phase is one value the evaluator sets as it goes
//! ([`super::judge::enter`]) and every point simulated is booked to it.

use crate::mc::parameter::Parameter;

/// A phase of one sensor's evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Phase {
    /// The report's own verdicts (grown where they straddle 2).
    #[default]
    Verdicts,
    /// The first remedy: a filter retuned as for a worse sensor.
    Retuning,
    /// The verdicts with the figures left out at their grade's typical
    /// values, their retuning and the "pass only if" bisection.
    Typical,
    /// One parameter's limit (a failing sensor) or margin (a passing one):
    /// its search on the verdicts, edge and confirmation.
    Limit(Parameter, bool),
    /// Limits searched on the failing profiles, checked on every one.
    Everywhere,
    /// The combined pre-calibration plan, its edge and confirmation.
    Plan,
    /// The plan at typical values.
    TypicalPlan,
    /// The smallest array that passes, its edge and confirmation.
    Array,
    /// The smallest array at typical values.
    TypicalArray,
}

impl Phase {
    /// In words, for `--verbose` and the JSON.
    pub fn name(self) -> String {
        match self {
            Phase::Verdicts => "verdicts".into(),
            Phase::Retuning => "retuning".into(),
            Phase::Typical => "typical values".into(),
            Phase::Limit(p, false) => format!("limit {}", p.name()),
            Phase::Limit(p, true) => format!("margin {}", p.name()),
            Phase::Everywhere => "limits on every profile".into(),
            Phase::Plan => "plan".into(),
            Phase::TypicalPlan => "plan at typical values".into(),
            Phase::Array => "array".into(),
            Phase::TypicalArray => "array at typical values".into(),
        }
    }
}

/// What a point was simulated for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Purpose {
    /// A verdict or search step at the judge's seed and tuning.
    Step,
    /// A report's own verdict: grown by more runs where its interval
    /// held 2 (its runs are all of them, grown or not).
    Verdict,
    /// A remedy confirmed at another seed.
    Confirmation,
    /// A retuning tried (another tuning, the judge's seed).
    Retuning,
    /// Asked again and answered from memory (no runs).
    Reused,
    /// Read from the result cache (its runs simulated by an earlier
    /// check, [`super::cache`]).
    Cached,
}

impl Purpose {
    pub fn name(self) -> &'static str {
        match self {
            Purpose::Step => "step",
            Purpose::Verdict => "verdict",
            Purpose::Confirmation => "confirmation",
            Purpose::Retuning => "retuning",
            Purpose::Reused => "reused",
            Purpose::Cached => "cached",
        }
    }
}

/// One line of the book: the points of one phase and purpose.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub phase: Phase,
    pub purpose: Purpose,
    pub points: u64,
    pub runs: u64,
    pub seconds: f64,
}

#[derive(Debug, Default)]
struct Book {
    phase: Phase,
    rows: Vec<Row>,
}

/// The book a [`super::MonteCarloJudge`] keeps of its points.
#[derive(Debug, Default)]
pub struct CostBook(std::sync::Mutex<Book>);

impl CostBook {
    /// Book the points that follow to `phase`.
    pub fn enter(&self, phase: Phase) {
        if let Ok(mut b) = self.0.lock() {
            b.phase = phase;
        }
    }

    /// One point of the current phase: simulated (`runs` in `seconds`) or
    /// reused (`Purpose::Reused`, no runs).
    pub fn book(&self, purpose: Purpose, runs: usize, seconds: f64) {
        let Ok(mut b) = self.0.lock() else {
            return;
        };
        let phase = b.phase;
        match b.rows.iter_mut().find(|r| r.phase == phase && r.purpose == purpose) {
            Some(r) => {
                r.points += 1;
                r.runs += runs as u64;
                r.seconds += seconds;
            }
            None => b.rows.push(Row {
                phase,
                purpose,
                points: 1,
                runs: runs as u64,
                seconds,
            }),
        }
    }

    /// The rows so far, in the order first booked.
    pub fn rows(&self) -> Vec<Row> {
        self.0.lock().map(|b| b.rows.clone()).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::{CostBook, Phase, Purpose};
    use crate::mc::parameter::Parameter;

    #[test]
    fn points_are_booked_to_the_phase_entered() {
        let book = CostBook::default();
        book.book(Purpose::Step, 100, 0.5);
        book.enter(Phase::Limit(Parameter::GyroBias, false));
        book.book(Purpose::Step, 32, 0.1);
        book.book(Purpose::Step, 100, 0.25);
        book.book(Purpose::Confirmation, 100, 0.25);
        book.book(Purpose::Reused, 0, 0.0);
        let rows = book.rows();
        assert_eq!(rows.len(), 4);
        assert_eq!((rows[0].phase, rows[0].points, rows[0].runs), (Phase::Verdicts, 1, 100));
        assert_eq!((rows[1].points, rows[1].runs), (2, 132));
        assert!((rows[1].seconds - 0.35).abs() < 1e-12);
        assert_eq!(rows[1].phase.name(), "limit gyro_bias");
        assert_eq!((rows[3].purpose, rows[3].runs), (Purpose::Reused, 0));
    }
}
