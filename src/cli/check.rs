//! `imucheck [check] FILE.yaml...`: verdicts, advice and reports for
//! datasheets (interface.md), in table, markdown, JSON or YAML form.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use comfy_table::{Table, presets::UTF8_FULL_CONDENSED};
use serde::Serialize;

use crate::advisor::datasheet::{Datasheet, MAX_ARRAY};
use crate::advisor::{Advice, Judge, Judgement, MonteCarloJudge, PlanStep, advise, array_needed, combined_plan};
use crate::cli::simulate::parse_run_options;
use crate::error::{Error, Result};
use crate::mc::montecarlo::PreparedProfile;
use crate::mc::point::BiasPsds;

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum ProfileChoice {
    Car,
    Quadcopter,
    Both,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum JudgeMode {
    /// The boundary table, with a fresh Monte Carlo where it cannot decide.
    Auto,
    /// The boundary table only.
    Table,
    /// A fresh Monte Carlo for every point.
    Fresh,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum ReportFormat {
    Table,
    Markdown,
    Json,
    Yaml,
}

/// Options of `imucheck [check]`.
#[derive(Args, Debug, Clone)]
pub struct CheckArgs {
    /// Datasheet files (YAML, see datasheets/).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Array sizes to compare, e.g. 1,4,64 (default: each file's `array`).
    #[arg(long, value_delimiter = ',')]
    pub array: Option<Vec<String>>,
    /// Truth motion to judge on.
    #[arg(long, value_enum, default_value = "both")]
    pub profile: ProfileChoice,
    /// Where verdicts come from.
    #[arg(long, value_enum, default_value = "auto")]
    pub mode: JudgeMode,
    /// Monte Carlo runs per point.
    #[arg(long, default_value = "100")]
    pub runs: String,
    /// Seed of the run streams.
    #[arg(long, default_value = "1")]
    pub seed: String,
    /// Report format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: ReportFormat,
    /// The filter's accelerometer bias random-walk PSD (m^2/s^5).
    #[arg(long, default_value = "1e-7", allow_hyphen_values = true)]
    pub accel_bias_psd: String,
    /// The filter's gyro bias random-walk PSD (rad^2/s^3).
    #[arg(long, default_value = "2e-12", allow_hyphen_values = true)]
    pub gyro_bias_psd: String,
}

/// One sensor (or array) judged on every profile asked for.
#[derive(Clone, Debug)]
pub struct SensorReport {
    pub sheet: Datasheet,
    pub array: u32,
    pub results: Vec<(String, Judgement)>,
    pub advice: Vec<Advice>,
    pub array_needed: Option<u32>,
    /// For a failing sensor no single parameter rescues: the combined
    /// pre-calibration plan (None when noise alone fails it, or when a
    /// single parameter suffices).
    pub plan: Option<Vec<PlanStep>>,
}

impl SensorReport {
    pub fn pass(&self) -> bool {
        self.results.iter().all(|(_, j)| j.pass)
    }
}

/// Judge `sheet` at array size `n` and work out the advice.
pub fn evaluate(judge: &dyn Judge, sheet: &Datasheet, n: u32) -> SensorReport {
    let profiles = judge.profiles();
    let sds = sheet.sds.array(n);
    let results: Vec<(String, Judgement)> = profiles.iter().map(|p| (p.clone(), judge.judge(p, &sds))).collect();
    let pass = results.iter().all(|(_, j)| j.pass);
    // Limits must hold on every profile; a passing profile cannot bind a
    // failing sensor's limit, so only the failing ones are searched.
    let binding: Vec<String> = if pass {
        profiles.clone()
    } else {
        results
            .iter()
            .filter(|(_, j)| !j.pass)
            .map(|(p, _)| p.clone())
            .collect()
    };
    let advice = advise(judge, &binding, &sds, pass);
    let needed = if pass {
        Some(n)
    } else {
        array_needed(judge, &profiles, &sheet.sds, n)
    };
    // When no single parameter rescues a failing sensor: a combined plan.
    let plan = if pass || advice.iter().any(|a| a.limit.is_some()) {
        None
    } else {
        combined_plan(judge, &binding, &sds)
    };
    SensorReport {
        sheet: sheet.clone(),
        array: n,
        results,
        advice,
        array_needed: needed,
        plan,
    }
}

#[cfg(test)]
mod tests {
    use super::{g, human};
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

#[derive(Serialize)]
struct JsonResult {
    profile: String,
    verdict: &'static str,
    score: Option<f64>,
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
    sigma: f64,
    assumptions: Vec<String>,
    depends_on_assumptions: bool,
}

#[derive(Serialize)]
struct JsonFilter {
    accel_bias_psd: f64,
    gyro_bias_psd: f64,
}

#[derive(Serialize)]
struct JsonReport {
    sensors: Vec<JsonSensor>,
    filter: JsonFilter,
}

fn verdict(pass: bool) -> &'static str {
    if pass { "pass" } else { "fail" }
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn json_report(reports: &[SensorReport], psds: &BiasPsds) -> JsonReport {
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
                        score: finite(j.score),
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
            })
            .collect(),
        filter: JsonFilter {
            accel_bias_psd: psds.accel,
            gyro_bias_psd: psds.gyro,
        },
    }
}

/// Four significant digits, plain where readable.
fn g(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-3..5).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - mag).max(0) as usize;
    let t = format!("{v:.decimals$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// A value of `param` (in its JSON display unit) for people: gyro biases
/// below 0.1 deg/s in deg/h, gyro noise below 0.001 deg/s/rtHz in deg/rth.
fn human(param: crate::advisor::Parameter, v: f64) -> String {
    use crate::advisor::Parameter::*;
    match param {
        GyroBias if v < 0.1 => format!("{} deg/h", g(v * 3600.0)),
        GyroNoise if v < 1e-3 => format!("{} deg/rth", g(v * 60.0)),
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

fn assumptions_lines(r: &SensorReport, psds: &BiasPsds) -> Vec<String> {
    let mut v = vec![format!("sigma: a '±' figure is {} SD(s)", r.sheet.sigma)];
    for a in &r.sheet.assumptions {
        v.push(format!("{a}; the verdict depends on this assumption"));
    }
    v.push(format!(
        "filter bias random-walk PSDs: accel {:e} m^2/s^5, gyro {:e} rad^2/s^3",
        psds.accel, psds.gyro
    ));
    v
}

/// The terminal report.
pub fn table_report(reports: &[SensorReport], psds: &BiasPsds) -> String {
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
                g(j.score),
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
            out.push_str("no single parameter suffices; a combined pre-calibration that passes:\n");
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
        for line in assumptions_lines(r, psds) {
            out.push_str(&format!("  assumption: {line}\n"));
        }
    }
    out
}

/// The design-review report (Markdown).
pub fn markdown_report(reports: &[SensorReport], psds: &BiasPsds) -> String {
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
                g(j.score),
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
            out.push_str("\nNo single parameter suffices. A combined pre-calibration that passes:\n\n| parameter | current | target | how |\n|---|---|---|---|\n");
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
        for line in assumptions_lines(r, psds) {
            out.push_str(&format!("- {line}\n"));
        }
    }
    out
}

/// Run `check`: exit 0 when every sensor passes every profile, else 1.
pub fn cmd_check(args: &CheckArgs) -> Result<i32> {
    let (runs, seed, psds) = parse_run_options(&args.runs, &args.seed, &args.accel_bias_psd, &args.gyro_bias_psd)?;
    let arrays: Option<Vec<u32>> = match &args.array {
        None => None,
        Some(list) => Some(
            list.iter()
                .map(|s| match s.trim().parse::<u32>() {
                    Ok(n) if (1..=MAX_ARRAY).contains(&n) => Ok(n),
                    _ => Err(Error::flag(
                        "--array",
                        format!("`{s}` is not an array size; allowed whole numbers 1 to {MAX_ARRAY}"),
                    )),
                })
                .collect::<Result<_>>()?,
        ),
    };
    if args.mode == JudgeMode::Table {
        return Err(Error::flag(
            "--mode",
            "the boundary table is not built yet; use --mode fresh (or auto, which falls back to a fresh Monte Carlo)",
        ));
    }
    let sheets: Vec<Datasheet> = args.files.iter().map(|f| Datasheet::read(f)).collect::<Result<_>>()?;
    let names: Vec<&str> = match args.profile {
        ProfileChoice::Car => vec!["car"],
        ProfileChoice::Quadcopter => vec!["quadcopter"],
        ProfileChoice::Both => vec!["car", "quadcopter"],
    };
    let prepared = names
        .iter()
        .map(|n| PreparedProfile::new(n, &crate::motion::builtin::builtin(n).expect("built-in").render()))
        .collect::<Result<Vec<_>>>()?;
    // A spinner with a count: the number of points bisection needs is not
    // known in advance. indicatif hides it when stderr is not a terminal.
    let bar = indicatif::ProgressBar::new_spinner();
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{spinner} {msg}: {pos} Monte Carlo points ({per_sec}), {elapsed}")
    {
        bar.set_style(style);
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar.set_message("Monte Carlo points");
    let counter = bar.clone();
    let judge = MonteCarloJudge {
        prepared,
        runs,
        seed,
        psds,
        on_point: Some(Box::new(move || counter.inc(1))),
    };
    let mut reports = Vec::new();
    for sheet in &sheets {
        let sizes = arrays.clone().unwrap_or_else(|| vec![sheet.array]);
        for n in sizes {
            bar.set_message(format!("{} (array of {n})", sheet.name));
            reports.push(evaluate(&judge, sheet, n));
        }
    }
    bar.finish_and_clear();
    match args.format {
        ReportFormat::Table => print!("{}", table_report(&reports, &psds)),
        ReportFormat::Markdown => print!("{}", markdown_report(&reports, &psds)),
        ReportFormat::Json => {
            let text = serde_json::to_string_pretty(&json_report(&reports, &psds))
                .map_err(|e| Error::new("<stdout>", e.to_string()))?;
            println!("{text}");
        }
        ReportFormat::Yaml => {
            let text = serde_saphyr::to_string(&json_report(&reports, &psds))
                .map_err(|e| Error::new("<stdout>", e.to_string()))?;
            print!("{text}");
        }
    }
    Ok(if reports.iter().all(SensorReport::pass) { 0 } else { 1 })
}
