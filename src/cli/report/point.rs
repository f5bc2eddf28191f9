//! The report of `imucheck simulate`: one point as a table or as the JSON
//! of interface.md.

use comfy_table::{Table, presets::UTF8_FULL_CONDENSED};
use serde::Serialize;

use super::{JsonFilter, finite, psd_rule_text, psd_values_text, reported_score, score_text};
use crate::mc::montecarlo::PointResult;

#[derive(Serialize)]
struct JsonState {
    name: &'static str,
    score: Option<f64>,
    exceed_fraction: f64,
}

/// The JSON of interface.md, "imucheck simulate".
#[derive(Serialize)]
pub struct JsonPoint {
    profile: String,
    runs: usize,
    seed: u64,
    pass: bool,
    /// Null when any run diverged (pass iff score <= 2).
    score: Option<f64>,
    /// The score of the runs that completed (null if none did).
    surviving_score: Option<f64>,
    worst_state: &'static str,
    exceed_fraction: f64,
    states: Vec<JsonState>,
    diverged_runs: usize,
    elapsed_s: f64,
    filter: JsonFilter,
}

impl JsonPoint {
    pub fn new(r: &PointResult, elapsed_s: f64) -> Self {
        JsonPoint {
            profile: r.profile.clone(),
            runs: r.runs,
            seed: r.seed,
            pass: r.pass,
            score: reported_score(r.score, r.diverged_runs),
            surviving_score: finite(r.score),
            worst_state: r.worst.name,
            exceed_fraction: r.worst.exceed_fraction,
            states: r
                .states
                .iter()
                .map(|s| JsonState {
                    name: s.name,
                    score: finite(s.score),
                    exceed_fraction: s.exceed_fraction,
                })
                .collect(),
            diverged_runs: r.diverged_runs,
            elapsed_s,
            filter: JsonFilter::new(&r.tuning, &r.psds),
        }
    }
}

/// The human-readable report of one point.
pub fn table(r: &PointResult, elapsed_s: f64) -> String {
    let mut out = String::new();
    let verdict = if r.pass { "PASS" } else { "FAIL" };
    out.push_str(&format!(
        "{verdict}: profile {}, {} runs (seed {}), score {} on {} ({:.1} % of epochs above 2 sigma), {} diverged, {:.2} s\n",
        r.profile,
        r.runs,
        r.seed,
        score_text(r.score, r.diverged_runs),
        r.worst.name,
        100.0 * r.worst.exceed_fraction,
        r.diverged_runs,
        elapsed_s
    ));
    out.push_str(&format!(
        "filter bias random-walk PSDs: {} ({}); pass iff score <= 2\n",
        psd_values_text(&r.psds),
        psd_rule_text(&r.tuning)
    ));
    let mut t = Table::new();
    t.load_style(UTF8_FULL_CONDENSED);
    t.set_header(vec!["state", "score (95th pct RMSE/sigma)", "epochs above 2 sigma", ""]);
    for s in &r.states {
        let mark = if s.name == r.worst.name { "worst" } else { "" };
        let score = if s.score.is_finite() {
            format!("{:.3}", s.score)
        } else {
            "inf".into()
        };
        t.add_row(vec![
            s.name.to_string(),
            score,
            format!("{:.1} %", 100.0 * s.exceed_fraction),
            mark.to_string(),
        ]);
    }
    out.push_str(&t.to_string());
    out.push('\n');
    out
}
