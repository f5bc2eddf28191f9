//! Where a check's work went (`--verbose` on stderr, JSON `run.cost`):
//! the Monte Carlo points, runs and seconds of each phase and purpose
//! ([`crate::advisor::cost`]), per filter, and the boundary table's
//! answers.

use serde::Serialize;

use crate::advisor::cost::{Purpose, Row};
use crate::sim::kf_terms::FilterVariant;

/// A check's cost.
#[derive(Clone, Debug, Default)]
pub struct Cost {
    /// The check's wall time, from its first point to the report.
    pub elapsed_s: f64,
    /// Per filter (the verdicts' first, then the third remedy's), the
    /// points booked to each phase and purpose.
    pub rows: Vec<(FilterVariant, Row)>,
    /// The table's (sure answers, best guesses to a search, unsure
    /// answers); None without a table.
    pub table: Option<(u64, u64, u64)>,
    /// The result cache's (entries read, written, found damaged); None
    /// where it is off.
    pub cache: Option<(u64, u64, u64)>,
    /// The points the check was expected to take, and the seconds
    /// expected when the announcement was due (None: over by then).
    pub expected: (u64, Option<f64>),
}

/// One line of JSON `run.cost.phases`.
#[derive(Serialize)]
pub struct JsonCostRow {
    filter: &'static str,
    phase: String,
    purpose: &'static str,
    points: u64,
    runs: u64,
    elapsed_s: f64,
}

/// JSON `run.cost.table`.
#[derive(Serialize)]
pub struct JsonTableAnswers {
    sure: u64,
    guesses: u64,
    unsure: u64,
}

/// JSON `run.cost.cache`.
#[derive(Serialize)]
pub struct JsonCacheTraffic {
    read: u64,
    written: u64,
    damaged: u64,
}

/// JSON `run.cost`.
#[derive(Serialize)]
pub struct JsonCost {
    /// Monte Carlo points simulated now (reused and cached ones not
    /// counted) and their runs.
    points: u64,
    runs: u64,
    /// Points asked again and answered from memory.
    reused: u64,
    /// Points read from the result cache.
    cached: u64,
    elapsed_s: f64,
    phases: Vec<JsonCostRow>,
    table: Option<JsonTableAnswers>,
    cache: Option<JsonCacheTraffic>,
    expected: JsonExpected,
}

/// JSON `run.cost.expected`: what the progress expected
/// (interface.md "Progress").
#[derive(Serialize)]
pub struct JsonExpected {
    points: u64,
    seconds: Option<f64>,
}

/// Seconds as the JSON gives them: to the millisecond.
fn ms(s: f64) -> f64 {
    (s * 1000.0).round() / 1000.0
}

impl Cost {
    /// The rows of points simulated now (not reused, not cached).
    fn simulated(&self) -> impl Iterator<Item = &Row> {
        self.rows
            .iter()
            .map(|(_, r)| r)
            .filter(|r| !matches!(r.purpose, Purpose::Reused | Purpose::Cached))
    }

    fn points_of(&self, purpose: Purpose) -> u64 {
        self.rows
            .iter()
            .filter(|(_, r)| r.purpose == purpose)
            .map(|(_, r)| r.points)
            .sum()
    }

    /// (points simulated, their runs, points reused, points read from
    /// the cache) over every filter.
    pub fn totals(&self) -> (u64, u64, u64, u64) {
        (
            self.simulated().map(|r| r.points).sum(),
            self.simulated().map(|r| r.runs).sum(),
            self.points_of(Purpose::Reused),
            self.points_of(Purpose::Cached),
        )
    }

    pub fn json(&self) -> JsonCost {
        let (points, runs, reused, cached) = self.totals();
        JsonCost {
            points,
            runs,
            reused,
            cached,
            elapsed_s: ms(self.elapsed_s),
            phases: self
                .rows
                .iter()
                .map(|(f, r)| JsonCostRow {
                    filter: f.name(),
                    phase: r.phase.name(),
                    purpose: r.purpose.name(),
                    points: r.points,
                    runs: r.runs,
                    elapsed_s: ms(r.seconds),
                })
                .collect(),
            table: self
                .table
                .map(|(sure, guesses, unsure)| JsonTableAnswers { sure, guesses, unsure }),
            cache: self
                .cache
                .map(|(read, written, damaged)| JsonCacheTraffic { read, written, damaged }),
            expected: JsonExpected {
                points: self.expected.0,
                seconds: self.expected.1.map(ms),
            },
        }
    }

    /// The breakdown as a table for people (`--verbose`).
    pub fn table_text(&self) -> String {
        let mut t = crate::report::text_table();
        t.set_header(vec!["filter", "phase", "purpose", "points", "runs", "seconds"]);
        for (f, r) in &self.rows {
            t.add_row(vec![
                f.name().to_string(),
                r.phase.name(),
                r.purpose.name().to_string(),
                r.points.to_string(),
                r.runs.to_string(),
                format!("{:.2}", r.seconds),
            ]);
        }
        let (points, runs, reused, cached) = self.totals();
        let busy: f64 = self.simulated().map(|r| r.seconds).sum();
        t.add_row(vec![
            "all".to_string(),
            "all".to_string(),
            format!("simulated ({reused} reused, {cached} cached)"),
            points.to_string(),
            runs.to_string(),
            format!("{busy:.2}"),
        ]);
        let table = self.table.map_or(String::new(), |(sure, guesses, unsure)| {
            format!(
                "\nboundary table: {sure} sure answers, {guesses} best guesses to search steps, {unsure} unsure (a Monte Carlo judged instead, or marked)"
            )
        });
        let cache = self
            .cache
            .map_or("\nresult cache: off".to_string(), |(read, written, damaged)| {
                format!(
                    "\nresult cache: {read} entries read, {written} written, {damaged} found damaged (simulated again)"
                )
            });
        format!(
            "imucheck: where the work went ({:.1} s in all):\n{t}{table}{cache}",
            self.elapsed_s
        )
    }
}
