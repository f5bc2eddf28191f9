//! Rendering of results for people and for tools: tables, Markdown, JSON,
//! YAML and the HTML review page, and the SVG figures. The simulation and the advisor hand over
//! values; only this layer formats text.

pub mod boundary_plot;
pub mod check;
pub mod ladder_plot;
pub mod point;
pub mod review;
pub mod svg;
pub mod trace_plot;

/// The form of a check's report (`--format`; interface.md "Reports").
#[derive(Clone, Copy, Debug, clap::ValueEnum, PartialEq, Eq)]
pub enum ReportFormat {
    Table,
    Markdown,
    Json,
    Yaml,
    /// One self-contained page with figures, for a design review.
    Html,
}

use serde::Serialize;

use crate::fmt::g3;

use crate::mc::point::{BiasPsdTuning, BiasPsds, ErrorSds};

/// Width of a text table when the output is not a terminal (a file, a
/// pipe, a CI log): the reports stay readable there too.
/// interface.md (reports wrap at 100 columns).
pub const PIPE_WIDTH: u16 = 100;

/// A terminal table: the condensed UTF-8 style, columns arranged to fit
/// the terminal's width (long cells wrap). When standard output is not a
/// terminal: `$COLUMNS` columns if set to a number (as shells export it),
/// else [`PIPE_WIDTH`].
pub fn text_table() -> comfy_table::Table {
    use std::io::IsTerminal;
    let mut t = comfy_table::Table::new();
    t.load_style(comfy_table::presets::UTF8_FULL_CONDENSED);
    t.set_content_arrangement(comfy_table::ContentArrangement::Dynamic);
    if !std::io::stdout().is_terminal() || t.width().is_none() {
        let columns = std::env::var("COLUMNS").ok().and_then(|c| c.trim().parse::<u16>().ok());
        t.set_width(columns.filter(|&c| c >= 40).unwrap_or(PIPE_WIDTH));
    }
    t
}

pub fn verdict(pass: bool) -> &'static str {
    if pass { "pass" } else { "fail" }
}

pub fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The score a report states: none when any run diverged, so that "pass
/// iff score <= 2" holds in every report (a point with diverged runs
/// fails whatever its surviving runs score); the survivors' score is
/// reported beside it (`score_text`, JSON `surviving_score`).
pub fn reported_score(score: f64, diverged_runs: usize) -> Option<f64> {
    if diverged_runs > 0 { None } else { finite(score) }
}

/// The score as text: the score, or "diverged" with how many runs did and
/// what the others scored.
pub fn score_text(score: f64, diverged_runs: usize) -> String {
    match (diverged_runs, finite(score)) {
        (0, _) => g3(score),
        (d, Some(s)) => format!("diverged ({d} runs; the others {})", g3(s)),
        (d, None) => format!("diverged (all {d} runs)"),
    }
}

/// The filter's bias random-walk tuning at one point (interface.md,
/// `simulate` JSON `filter`): the rule and the per-axis values used, SI.
#[derive(Serialize)]
pub struct JsonFilter {
    /// `designer` or `study` (method.md §1 "Tuning").
    pub tuning_rule: &'static str,
    /// `designer`, `study`, `fixed`, or which sensor is fixed.
    pub bias_psd_rule: &'static str,
    /// T_b (s) where the rule applies to either sensor, else null.
    pub bias_psd_time_s: Option<f64>,
    /// m^2/s^5, body x, y, z.
    pub accel_bias_psd: [f64; 3],
    /// rad^2/s^3, body x, y, z.
    pub gyro_bias_psd: [f64; 3],
    /// The filter's initial accelerometer-bias SD (m/s^2), body x, y, z.
    pub accel_bias_sigma: [f64; 3],
    /// The filter's initial gyro-bias SD (rad/s), body x, y, z.
    pub gyro_bias_sigma: [f64; 3],
    /// The bias SDs the filter was tuned for, where not the truth's (a
    /// retuning), SI; else null.
    pub tuned_for: Option<JsonTunedFor>,
}

/// The bias SDs a retuned filter was set up for (SI, body x, y, z).
#[derive(Serialize)]
pub struct JsonTunedFor {
    pub accel_bias: Option<[f64; 3]>,
    pub gyro_bias: Option<[f64; 3]>,
}

impl JsonFilter {
    /// The filter of a point at SDs `sds` (the truth's) tuned by `tuning`.
    pub fn new(tuning: &BiasPsdTuning, sds: &ErrorSds) -> Self {
        let psds = tuning.psds(sds);
        let (a, g) = tuning.bias_sigmas(sds);
        JsonFilter {
            tuning_rule: tuning.rule.name(),
            bias_psd_rule: tuning.rule_name(),
            bias_psd_time_s: tuning.uses_rule().then_some(tuning.time),
            accel_bias_psd: psds.accel.into(),
            gyro_bias_psd: psds.gyro.into(),
            accel_bias_sigma: a.into(),
            gyro_bias_sigma: g.into(),
            tuned_for: tuning.is_retuned().then(|| JsonTunedFor {
                accel_bias: tuning.tune_accel_bias.map(Into::into),
                gyro_bias: tuning.tune_gyro_bias.map(Into::into),
            }),
        }
    }
}

/// The rule in words (see [`BiasPsdTuning::rule_text`]).
pub fn psd_rule_text(tuning: &BiasPsdTuning) -> String {
    tuning.rule_text()
}

/// The per-axis values used, e.g. "accel [9.6e-8, 9.6e-8, 9.6e-8] m^2/s^5, gyro [...] rad^2/s^3".
pub fn psd_values_text(psds: &BiasPsds) -> String {
    let v = |x: &nalgebra::Vector3<f64>| {
        if x.x == x.y && x.y == x.z {
            format!("{:.4e}", x.x)
        } else {
            format!("[{:.4e}, {:.4e}, {:.4e}]", x.x, x.y, x.z)
        }
    };
    format!("accel {} m^2/s^5, gyro {} rad^2/s^3", v(&psds.accel), v(&psds.gyro))
}
