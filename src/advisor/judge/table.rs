//! The boundary tables' judge: a lookup per profile, with a fresh Monte
//! Carlo where a table is unsure.

use super::fresh::{Judge, MonteCarloJudge};
use super::judgement::{Judgement, Method};
use crate::mc::parameter::Parameter;
use crate::mc::point::ErrorSds;
use crate::sim::kf_terms::FilterVariant;

/// Verdicts from the boundary tables, one per profile; where a table is
/// unsure (or has no answer) the `fallback` judges instead, if there is
/// one (`--mode auto`), else the table's own answer is given as marginal
/// (`--mode table`).
pub struct TableJudge<'a> {
    pub tables: Vec<crate::boundary::lookup::Table>,
    pub fallback: Option<&'a dyn Judge>,
    /// The table's answers given so far (interface.md JSON `run.cost`).
    pub answers: TableAnswers,
}

/// How often a table answered: sure answers given as verdicts, best
/// guesses given to a search step, and answers it was unsure of (a Monte
/// Carlo judged instead, or, in `--mode table`, given marked marginal).
#[derive(Debug, Default)]
pub struct TableAnswers {
    pub sure: std::sync::atomic::AtomicU64,
    pub guesses: std::sync::atomic::AtomicU64,
    pub unsure: std::sync::atomic::AtomicU64,
}

impl TableAnswers {
    fn count(n: &std::sync::atomic::AtomicU64) {
        n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }

    /// (sure, guesses, unsure) so far.
    pub fn counts(&self) -> (u64, u64, u64) {
        let get = |n: &std::sync::atomic::AtomicU64| n.load(std::sync::atomic::Ordering::Relaxed);
        (get(&self.sure), get(&self.guesses), get(&self.unsure))
    }
}

impl<'a> TableJudge<'a> {
    /// A judge on `tables`, a Monte Carlo `fallback` where they are unsure
    /// (`--mode auto`) or none (`--mode table`).
    pub fn new(tables: Vec<crate::boundary::lookup::Table>, fallback: Option<&'a dyn Judge>) -> Self {
        TableJudge {
            tables,
            fallback,
            answers: TableAnswers::default(),
        }
    }
}

impl Judge for TableJudge<'_> {
    fn profiles(&self) -> Vec<String> {
        match self.fallback {
            Some(f) => f.profiles(),
            None => self.tables.iter().map(|t| t.spec.profile.clone()).collect(),
        }
    }

    fn judge(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        self.answer(profile, sds, false)
    }

    /// As [`Judge::judge`], the fallback growing its runs where needed.
    fn decide(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        self.answer(profile, sds, true)
    }

    /// A search step: the table's best guess (its interpolated score,
    /// sure or not), so that a search costs milliseconds; the fallback
    /// only where the table has no score.
    fn search(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        self.best_guess(profile, sds)
    }

    /// The table's edge: a margin is sought only as far as the table
    /// answers. A sensor past the edge already is searched by the fallback
    /// (a fresh Monte Carlo) where there is one; without one its margin is
    /// "at least as it is".
    fn fresh(&self) -> Option<&MonteCarloJudge> {
        self.fallback.and_then(|f| f.fresh())
    }

    fn filter(&self) -> FilterVariant {
        self.tables.first().map_or(FilterVariant::Basic, |t| t.spec.filter)
    }

    fn search_ceiling(&self, profile: &str, sds: &ErrorSds, param: Parameter) -> Option<f64> {
        let table = self.tables.iter().find(|t| t.spec.profile == profile)?;
        let k = crate::boundary::lookup::headroom(table, sds, param)?;
        match (k >= 1.0, self.fallback) {
            (true, _) => Some(k),
            (false, Some(_)) => None,
            (false, None) => Some(1.0),
        }
    }
}

impl TableJudge<'_> {
    /// The table's answer where it is sure, else the fallback's (deciding,
    /// with `decide`: [`Judge::decide`]) or the table's marked marginal.
    fn answer(&self, profile: &str, sds: &ErrorSds, decide: bool) -> Judgement {
        use crate::boundary::lookup::{Confidence, lookup};
        let fallback = |f: &dyn Judge| {
            if decide {
                f.decide(profile, sds)
            } else {
                f.judge(profile, sds)
            }
        };
        let Some(table) = self.tables.iter().find(|t| t.spec.profile == profile) else {
            return match self.fallback {
                Some(f) => Judgement {
                    note: Some(format!("fresh Monte Carlo: no table for {profile}")),
                    ..fallback(f)
                },
                None => unreachable_table(profile),
            };
        };
        let a = lookup(table, sds);
        let from_table = |note: Option<String>| Judgement {
            table_marginal: note.is_some(),
            note,
            ..table_judgement(table, &a)
        };
        match &a.confidence {
            Confidence::Confident => TableAnswers::count(&self.answers.sure),
            Confidence::Marginal(_) => TableAnswers::count(&self.answers.unsure),
        }
        match (&a.confidence, self.fallback) {
            (Confidence::Confident, _) => from_table(None),
            (Confidence::Marginal(why), Some(f)) => Judgement {
                note: Some(format!("fresh Monte Carlo: the table is unsure here ({why})")),
                ..fallback(f)
            },
            (Confidence::Marginal(why), None) => from_table(Some(format!("the table is unsure here: {why}"))),
        }
    }

    /// The table's best guess at `sds` (its interpolated answer, sure or
    /// not); the fallback (or the marginal answer) only where the table has
    /// no score (outside the grid, not computed).
    fn best_guess(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        let Some(table) = self.tables.iter().find(|t| t.spec.profile == profile) else {
            return self.judge(profile, sds);
        };
        let a = crate::boundary::lookup::lookup(table, sds);
        if a.score.is_finite() {
            TableAnswers::count(&self.answers.guesses);
            Judgement {
                table_marginal: a.confidence != crate::boundary::lookup::Confidence::Confident,
                ..table_judgement(table, &a)
            }
        } else {
            self.judge(profile, sds)
        }
    }
}

/// A table's answer as a verdict (sure: not marginal; the caller says
/// otherwise).
fn table_judgement(table: &crate::boundary::lookup::Table, a: &crate::boundary::lookup::TableAnswer) -> Judgement {
    Judgement {
        pass: a.pass,
        score: a.score,
        interval: a.interval(),
        runs: table.spec.runs,
        worst_state: a.worst_state,
        method: Method::Table,
        ..Judgement::default()
    }
}

/// A table judge without a fallback is only built with a table for every
/// profile (the command line checks); a missing one is a bug.
fn unreachable_table(profile: &str) -> Judgement {
    Judgement {
        pass: false,
        score: f64::NAN,
        worst_state: "-",
        method: Method::Table,
        table_marginal: true,
        note: Some(format!("no table for {profile}")),
        ..Judgement::default()
    }
}
