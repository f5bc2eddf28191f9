//! The reports of `imucheck check`: terminal table, Markdown for a design
//! review, JSON and YAML (interface.md), all rendered from the advisor's
//! [`SensorReport`] values.

use comfy_table::{Table, presets::UTF8_FULL_CONDENSED};
use serde::Serialize;

use super::{JsonFilter, finite, g, psd_rule_text, psd_values_text, reported_score, score_text, verdict};
use crate::advisor::datasheet::MAX_ARRAY;
use crate::advisor::{Advice, PLAN_SCORE, Parameter, PlanStep, SensorReport};
use crate::mc::point::BiasPsdTuning;

#[derive(Serialize)]
struct JsonResult {
    profile: String,
    verdict: &'static str,
    /// Null when any run diverged (pass iff score <= 2).
    score: Option<f64>,
    /// The score of the runs that completed (null if none did).
    surviving_score: Option<f64>,
    method: &'static str,
    worst_state: &'static str,
    diverged_runs: usize,
}

#[derive(Serialize)]
struct JsonAdvice {
    parameter: &'static str,
    current: f64,
    limit: Option<f64>,
    unit: &'static str,
    factor: Option<f64>,
    /// Whether reducing this parameter alone suffices (false: limit null).
    sufficient: bool,
    /// For a passing sensor the limit is a margin; `capped` means at least.
    capped: bool,
    how: &'static str,
}

#[derive(Serialize)]
struct JsonPlanStep {
    parameter: &'static str,
    current: f64,
    target: f64,
    unit: &'static str,
    factor: f64,
    how: &'static str,
}

#[derive(Serialize)]
struct JsonSensor {
    name: String,
    file: String,
    source: String,
    array: u32,
    verdict: &'static str,
    results: Vec<JsonResult>,
    advice: Vec<JsonAdvice>,
    array_needed: Option<u32>,
    /// When no single parameter suffices: the combined pre-calibration plan.
    plan: Option<Vec<JsonPlanStep>>,
    /// The worst score over every profile at the plan's point (plans keep
    /// at most 1.8, room below the pass line of 2).
    plan_score: Option<f64>,
    sigma: f64,
    assumptions: Vec<String>,
    depends_on_assumptions: bool,
    /// The bias random-walk PSDs at this sensor's (or array's) point.
    filter: JsonFilter,
}

/// The tuning rule of the whole report; the values at each sensor's point
/// are in that sensor's `filter`.
#[derive(Serialize)]
struct JsonTuning {
    bias_psd_rule: &'static str,
    bias_psd_time_s: Option<f64>,
    /// A fixed accelerometer PSD (m^2/s^5), null where the rule applies.
    accel_bias_psd_fixed: Option<f64>,
    /// A fixed gyro PSD (rad^2/s^3), null where the rule applies.
    gyro_bias_psd_fixed: Option<f64>,
}

#[derive(Serialize)]
pub struct JsonReport {
    sensors: Vec<JsonSensor>,
    filter: JsonTuning,
}

pub fn json_report(reports: &[SensorReport], tuning: &BiasPsdTuning) -> JsonReport {
    JsonReport {
        sensors: reports
            .iter()
            .map(|r| JsonSensor {
                name: r.sheet.name.clone(),
                file: r.sheet.file.display().to_string(),
                source: r.sheet.source.clone(),
                array: r.array,
                verdict: verdict(r.pass()),
                results: r
                    .results
                    .iter()
                    .map(|(p, j)| JsonResult {
                        profile: p.clone(),
                        verdict: verdict(j.pass),
                        score: reported_score(j.score, j.diverged_runs),
                        surviving_score: finite(j.score),
                        method: j.method,
                        worst_state: j.worst_state,
                        diverged_runs: j.diverged_runs,
                    })
                    .collect(),
                advice: r
                    .advice
                    .iter()
                    .map(|a| JsonAdvice {
                        parameter: a.parameter.name(),
                        current: a.current,
                        limit: a.limit,
                        unit: a.parameter.unit().0,
                        factor: a.factor,
                        sufficient: a.limit.is_some(),
                        capped: a.capped,
                        how: a.parameter.how(),
                    })
                    .collect(),
                array_needed: r.array_needed,
                plan_score: r.plan_score,
                plan: r.plan.as_ref().map(|p| {
                    p.iter()
                        .map(|s| JsonPlanStep {
                            parameter: s.parameter.name(),
                            current: s.current,
                            target: s.target,
                            unit: s.parameter.unit().0,
                            factor: s.factor,
                            how: s.parameter.how(),
                        })
                        .collect()
                }),
                sigma: r.sheet.sigma,
                assumptions: r.sheet.assumptions.clone(),
                depends_on_assumptions: !r.sheet.assumptions.is_empty(),
                filter: JsonFilter::new(tuning, &tuning.psds(&r.sds())),
            })
            .collect(),
        filter: JsonTuning {
            bias_psd_rule: tuning.rule_name(),
            bias_psd_time_s: tuning.uses_rule().then_some(tuning.time),
            accel_bias_psd_fixed: tuning.accel,
            gyro_bias_psd_fixed: tuning.gyro,
        },
    }
}

/// A value of `param` (in its JSON display unit) for people: gyro biases
/// below 0.1 deg/s in deg/h, gyro noise below 0.001 deg/s/rtHz in deg/rth.
fn human(param: Parameter, v: f64) -> String {
    use Parameter::*;
    match param {
        GyroBias if v < 0.1 => format!("{} deg/h", g(v * 3600.0)),
        GyroNoise if v < 1e-3 => format!("{} deg/rth", g(v * 60.0)),
        GyroGSensitivity if v < 0.01 => format!("{} deg/h/g", g(v * 3600.0)),
        p => format!("{} {}", g(v), p.unit().0),
    }
}

fn advice_text(a: &Advice, pass: bool) -> (String, String, String) {
    let current = human(a.parameter, a.current);
    match (a.limit, a.factor) {
        (Some(l), Some(f)) if pass => (
            current,
            format!("{}{}", if a.capped { ">= " } else { "" }, human(a.parameter, l)),
            format!("could be {:.1}x worse", 1.0 / f),
        ),
        (Some(l), Some(f)) => (
            current,
            human(a.parameter, l),
            format!("reduce {f:.1}x: {}", a.parameter.how()),
        ),
        _ => (current, "none".into(), "reducing this alone does not suffice".into()),
    }
}

/// What a plan step asks of the user.
fn plan_how(s: &PlanStep) -> String {
    if s.factor > 1.0 + 1e-9 {
        format!("reduce {:.1}x: {}", s.factor, s.parameter.how())
    } else {
        "no pre-calibration needed".into()
    }
}

fn assumptions_lines(r: &SensorReport, tuning: &BiasPsdTuning) -> Vec<String> {
    let mut v = vec![format!("sigma: a '±' figure is {} SD(s)", r.sheet.sigma)];
    for a in &r.sheet.assumptions {
        v.push(format!("{a}; the verdict depends on this assumption"));
    }
    v.push(format!(
        "filter bias random-walk PSDs: {} ({})",
        psd_values_text(&tuning.psds(&r.sds())),
        psd_rule_text(tuning)
    ));
    v
}

/// The terminal report.
pub fn table_report(reports: &[SensorReport], tuning: &BiasPsdTuning) -> String {
    let mut out = String::new();
    let mut t = Table::new();
    t.load_style(UTF8_FULL_CONDENSED);
    t.set_header(vec!["sensor", "array", "profile", "verdict", "score", "limiting state"]);
    for r in reports {
        for (p, j) in &r.results {
            t.add_row(vec![
                r.sheet.name.clone(),
                r.array.to_string(),
                p.clone(),
                verdict(j.pass).to_uppercase(),
                score_text(j.score, j.diverged_runs),
                j.worst_state.to_string(),
            ]);
        }
    }
    out.push_str(&t.to_string());
    out.push('\n');
    for r in reports {
        out.push_str(&format!(
            "\n{} (array of {}): {}\n",
            r.sheet.name,
            r.array,
            verdict(r.pass()).to_uppercase()
        ));
        let mut a = Table::new();
        a.load_style(UTF8_FULL_CONDENSED);
        a.set_header(vec![
            "parameter",
            "current",
            if r.pass() { "could be up to" } else { "limit" },
            "advice",
        ]);
        for adv in &r.advice {
            let (c, l, how) = advice_text(adv, r.pass());
            a.add_row(vec![adv.parameter.name().to_string(), c, l, how]);
        }
        out.push_str(&a.to_string());
        out.push('\n');
        if let Some(plan) = &r.plan {
            out.push_str(&format!(
                "no single parameter suffices; a combined pre-calibration that passes with margin (worst score {}, at most {PLAN_SCORE}):\n",
                r.plan_score.map_or("-".into(), g)
            ));
            let mut t = Table::new();
            t.load_style(UTF8_FULL_CONDENSED);
            t.set_header(vec!["parameter", "current", "target", "how"]);
            for s in plan {
                t.add_row(vec![
                    s.parameter.name().to_string(),
                    human(s.parameter, s.current),
                    human(s.parameter, s.target),
                    plan_how(s),
                ]);
            }
            out.push_str(&t.to_string());
            out.push('\n');
        }
        if !r.pass() {
            match r.array_needed {
                Some(n) => out.push_str(&format!("an array of {n} such sensors (averaged) would pass\n")),
                None => out.push_str(&format!("no array up to {MAX_ARRAY} sensors passes\n")),
            }
        }
        for line in assumptions_lines(r, tuning) {
            out.push_str(&format!("  assumption: {line}\n"));
        }
    }
    out
}

/// The design-review report (Markdown).
pub fn markdown_report(reports: &[SensorReport], tuning: &BiasPsdTuning) -> String {
    let mut out = String::from("# imucheck: in-run calibration verdicts\n\n");
    out.push_str("Method: Martin, Groves & Newman, NAVIGATION 63(2) 2016, on Groves' loosely-coupled INS/GNSS filter; a point passes when the worst state's RMSE stays within 2 sigma of the filter at 95 % of filter epochs (score <= 2).\n\n");
    out.push_str("| sensor | array | profile | verdict | score | limiting state |\n|---|---|---|---|---|---|\n");
    for r in reports {
        for (p, j) in &r.results {
            out.push_str(&format!(
                "| {} | {} | {p} | {} | {} | {} |\n",
                r.sheet.name,
                r.array,
                verdict(j.pass),
                score_text(j.score, j.diverged_runs),
                j.worst_state
            ));
        }
    }
    for r in reports {
        out.push_str(&format!(
            "\n## {} (array of {}): {}\n\n",
            r.sheet.name,
            r.array,
            verdict(r.pass())
        ));
        out.push_str(&format!("Source: {}\n\n", r.sheet.source));
        out.push_str(&format!(
            "| parameter | current | {} | advice |\n|---|---|---|---|\n",
            if r.pass() { "could be up to" } else { "limit" }
        ));
        for adv in &r.advice {
            let (c, l, how) = advice_text(adv, r.pass());
            out.push_str(&format!("| {} | {c} | {l} | {how} |\n", adv.parameter.name()));
        }
        if let Some(plan) = &r.plan {
            out.push_str(&format!(
                "\nNo single parameter suffices. A combined pre-calibration that passes with margin (worst score {}, at most {PLAN_SCORE}):\n\n| parameter | current | target | how |\n|---|---|---|---|\n",
                r.plan_score.map_or("-".into(), g)
            ));
            for s in plan {
                out.push_str(&format!(
                    "| {} | {} | {} | {} |\n",
                    s.parameter.name(),
                    human(s.parameter, s.current),
                    human(s.parameter, s.target),
                    plan_how(s)
                ));
            }
        }
        if !r.pass() {
            out.push_str(&match r.array_needed {
                Some(n) => format!("\nAn array of {n} such sensors (averaged) would pass.\n"),
                None => format!("\nNo array up to {MAX_ARRAY} sensors passes.\n"),
            });
        }
        out.push_str("\nAssumptions:\n");
        for line in assumptions_lines(r, tuning) {
            out.push_str(&format!("- {line}\n"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::g;
    use super::human;
    use crate::advisor::Parameter;

    #[test]
    fn numbers_for_people() {
        assert_eq!(g(149.8983), "149.9");
        assert_eq!(g(0.6796), "0.6796");
        assert_eq!(g(20.0), "20");
        assert_eq!(g(1.0e-5), "1.000e-5");
        assert_eq!(human(Parameter::GyroBias, 1.0 / 3600.0), "1 deg/h");
        assert_eq!(human(Parameter::GyroBias, 20.0), "20 deg/s");
        assert_eq!(human(Parameter::GyroNoise, 0.01 / 60.0), "0.01 deg/rth");
        assert_eq!(human(Parameter::GyroNoise, 0.005), "0.005 deg/s/rtHz");
    }
}
