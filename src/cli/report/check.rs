//! The reports of `imucheck check`: terminal table, Markdown for a design
//! review, JSON and YAML (interface.md), all rendered from the advisor's
//! [`SensorReport`] values.
//!
//! What a reader needs to not misread a verdict is in every format: how it
//! was made (tool version, runs, seed, mode, profiles, filter tuning), what
//! the score means, its spread, whether it is marginal, what was assumed
//! and how the verdict changes at typical values of what was assumed.
//! Limits and targets are printed to two significant digits (the searches
//! resolve 10 %) and rounded down (towards passing); values per sensor, in
//! the unit the datasheet used.

use serde::Serialize;

use super::{
    JsonFilter, finite, g, g3, psd_rule_text, psd_values_text, reported_score, score_text, text_table, verdict,
};
use crate::advisor::datasheet::{Datasheet, MAX_ARRAY};
use crate::advisor::{Advice, Cap, Judgement, PLAN_SCORE, Parameter, PlanStep, Scope, SensorReport};
use crate::fmt::{clean, sig2, sig2_down};
use crate::mc::point::BiasPsdTuning;
use crate::mc::score::state_words;
use crate::sim::earth::{DEG_TO_RAD, G_0};

/// How the verdicts of a report were made.
#[derive(Clone, Debug)]
pub struct RunInfo {
    pub runs: usize,
    pub seed: u64,
    /// The `--mode` asked for.
    pub mode: &'static str,
    /// Where the verdicts came from, in words.
    pub method: String,
    pub profiles: Vec<String>,
    pub tuning: BiasPsdTuning,
    pub scope: Scope,
    /// Points simulated by a fresh Monte Carlo for this report.
    pub simulated: u64,
    /// The boundary tables that answered, each named by where it came
    /// from and its checksum (empty for a fresh Monte Carlo).
    pub tables: Vec<String>,
}

impl RunInfo {
    /// One paragraph for the text reports.
    fn lines(&self) -> Vec<String> {
        vec![
            format!(
                "imucheck {}: {}, {} runs per point, seed {}, --mode {}, profiles {}{}",
                env!("CARGO_PKG_VERSION"),
                self.method,
                self.runs,
                self.seed,
                self.mode,
                self.profiles.join(", "),
                if self.scope == Scope::VerdictsOnly {
                    " (verdicts only, --no-advice)"
                } else {
                    ""
                }
            ),
            format!("filter tuning: {}", psd_rule_text(&self.tuning)),
            "score: the worst state's 95th-percentile (over filter epochs) of RMSE/sigma; a point passes iff score <= 2. \
             ± is the score's standard error over runs; a verdict is marginal when 2 lies within two of them \
             (another seed may turn it)"
                .into(),
        ]
    }
}

/// A value of `param` (in its JSON display unit) in the unit the datasheet
/// wrote it in, else in a unit for people (gyro biases below 0.1 deg/s in
/// deg/h, gyro noise below 0.001 deg/s/rtHz in deg/rth).
fn as_written(param: Parameter, v: f64, sheet: &Datasheet) -> (f64, String) {
    if let Some(w) = sheet.written(param.datasheet_field()) {
        return (v / param.unit().1 / w.to_si, w.unit.clone());
    }
    for_people(param, v)
}

/// A value of `param` (its JSON display unit) in a unit for people.
fn for_people(param: Parameter, v: f64) -> (f64, String) {
    use Parameter::*;
    match param {
        GyroBias if v < 0.1 => (v * 3600.0, "deg/h".into()),
        GyroNoise if v < 1e-3 => (v * 60.0, "deg/rth".into()),
        GyroGSensitivity if v < 0.01 => (v * 3600.0, "deg/h/g".into()),
        p => (v, p.unit().0.into()),
    }
}

/// A datasheet figure for people (the number as typed).
fn current_text(param: Parameter, v: f64, sheet: &Datasheet) -> String {
    let (x, u) = as_written(param, v, sheet);
    format!("{} {u}", g(clean(x)))
}

/// A limit or target for people: two significant digits, rounded down.
fn limit_text(param: Parameter, v: f64, sheet: &Datasheet) -> String {
    let (x, u) = as_written(param, v, sheet);
    format!("{} {u}", g(sig2_down(x)))
}

/// Per-sensor value of an array's averaged figure.
fn per_sensor(v: f64, array: u32) -> f64 {
    v * f64::from(array).sqrt()
}

/// The score with its spread, or "diverged ...".
fn score_cell(j: &Judgement) -> String {
    match (j.diverged_runs, j.spread) {
        (0, Some(se)) => format!("{} ± {}", g3(j.score), g(sig2(se))),
        (0, None) => g3(j.score),
        (d, _) => score_text(j.score, d),
    }
}

fn verdict_cell(j: &Judgement) -> String {
    qualified(j, false)
}

/// The verdict with its qualifiers: marginal, and (`assumed`) a pass that
/// rests on figures the datasheet leaves out.
fn qualified(j: &Judgement, assumed: bool) -> String {
    let mut q = Vec::new();
    if j.marginal() {
        q.push("marginal");
    }
    if assumed && j.pass {
        q.push("at assumed figures");
    }
    let v = verdict(j.pass).to_uppercase();
    if q.is_empty() {
        v
    } else {
        format!("{v} ({})", q.join("; "))
    }
}

/// The verdict of result `i` with the missing figures at typical values.
fn typical_cell(r: &SensorReport, i: usize) -> String {
    r.typical.as_ref().map_or("-".into(), |tp| {
        let (_, tj) = &tp.results[i];
        let retuned = tp
            .retuning
            .as_ref()
            .filter(|x| x.retuning.pass())
            .and_then(|x| x.retuning.results.get(i))
            .map_or(String::new(), |(_, j)| {
                format!("; retuned {} {}", verdict_cell(j), score_text(j.score, j.diverged_runs))
            });
        format!(
            "{} {} ({} grade){retuned}",
            verdict_cell(tj),
            score_text(tj.score, tj.diverged_runs),
            r.sheet.grade.name()
        )
    })
}

fn state_cell(j: &Judgement) -> String {
    format!("{} ({})", state_words(j.worst_state), j.worst_state)
}

/// The sensor's overall verdict in words, with what it rests on.
fn headline(r: &SensorReport) -> String {
    if !r.pass() && r.headline_pass() {
        let scores = r
            .retuning
            .as_ref()
            .map(|t| {
                t.results
                    .iter()
                    .map(|(p, j)| format!("{p} {}", score_text(j.score, j.diverged_runs)))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default();
        return format!(
            "PASS with the filter retuned as for a worse sensor ({scores}; see below); FAIL with the filter tuned for its own SDs"
        );
    }
    let v = verdict(r.pass()).to_uppercase();
    let marginal = r.results.iter().any(|(_, j)| j.marginal());
    let mut s = if marginal { format!("{v} (marginal)") } else { v };
    if let Some(t) = &r.typical {
        let retuned = !t.pass() && t.headline_pass();
        match (r.pass(), t.headline_pass()) {
            (true, true) if retuned => s.push_str(&format!(
                " (also at typical {} values of the figures the datasheet leaves out, with the filter retuned as for a worse sensor: see below)",
                r.sheet.grade.name()
            )),
            (true, false) => s.push_str(&format!(
                " only if the figures the datasheet leaves out are small: it FAILS at typical {} values ({})",
                r.sheet.grade.name(),
                typical_scores(t)
            )),
            (true, true) => s.push_str(&format!(
                " (also at typical {} values of the figures the datasheet leaves out)",
                r.sheet.grade.name()
            )),
            (false, true) if t.pass() => s.push_str(&format!(
                " (yet PASSES at typical {} values of the figures left out: the score is not monotone here)",
                r.sheet.grade.name()
            )),
            _ => {}
        }
    }
    s
}

/// The failing profiles' scores at typical values, then any passing ones
/// named as passing (a passing score is never printed as a failure).
fn typical_scores(t: &crate::advisor::TypicalOutcome) -> String {
    let part = |pass: bool| {
        t.results
            .iter()
            .filter(|(_, j)| j.pass == pass)
            .map(|(p, j)| format!("{p} {}", score_text(j.score, j.diverged_runs)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (fails, passes) = (part(false), part(true));
    if passes.is_empty() || fails.is_empty() {
        fails + &passes
    } else {
        format!("{fails}; passes on {passes}")
    }
}

/// Whether the verdict at typical values is a pass through a retuning
/// (its own tuning fails there).
fn retuned_at_typical(r: &SensorReport) -> bool {
    r.typical.as_ref().is_some_and(|t| !t.pass() && t.headline_pass())
}

/// "pass only if" lines: each missing figure's largest passing value.
fn pass_only_if_lines(r: &SensorReport) -> Vec<String> {
    let Some(t) = &r.typical else { return Vec::new() };
    let Some(edge) = &t.pass_only_if else {
        return Vec::new();
    };
    edge.iter()
        .map(|(m, v)| {
            let shown = if m.field().ends_with("g_sensitivity") {
                let dps_g = v / crate::sim::earth::DEG_TO_RAD * crate::sim::earth::G_0;
                if dps_g < 0.01 {
                    format!("{} deg/h/g", g(sig2_down(dps_g * 3600.0)))
                } else {
                    format!("{} deg/s/g", g(sig2_down(dps_g)))
                }
            } else {
                format!("{} %", g(sig2_down(v * 100.0)))
            };
            format!(
                "{} at most {shown} (assumed {}; typical {} {})",
                m.field(),
                m.favourable_text(),
                r.sheet.grade.name(),
                m.typical_text()
            )
        })
        .collect()
}

/// A current value for a report's column, marked where the datasheet
/// leaves it out (the value is then the assumed one).
fn current_cell(param: Parameter, v: f64, r: &SensorReport) -> String {
    let t = current_text(param, v, &r.sheet);
    match assumed_mark(param, &r.sheet, "assumed") {
        Some(mark) => format!("{t} {mark}"),
        None => t,
    }
}

/// The profile that binds a limit, for the report's column.
fn binding_profile(a: &Advice, r: &SensorReport) -> String {
    match (&a.binding_profile, a.limit, r.results.len()) {
        (Some(p), _, 1) => p.clone(),
        (Some(p), _, _) => format!("{p} (the first to fail past it)"),
        (None, Some(_), _) => "none reached (the search stopped first)".into(),
        (None, None, _) => "-".into(),
    }
}

fn advice_text(a: &Advice, r: &SensorReport) -> (String, String, String) {
    let sheet = &r.sheet;
    let current = current_cell(a.parameter, per_sensor(a.current, r.array), r);
    // The factor between the figures as printed (the limit rounded down to
    // two digits), so the ratio the reader computes is the one shown.
    let shown_ratio = |l: f64| {
        // The limit as printed, back in the display unit (the two may be
        // printed in different units: deg/h/g and deg/s/g).
        let (x, _) = as_written(a.parameter, per_sensor(l, r.array), sheet);
        let printed = if x > 0.0 { l * sig2_down(x) / x } else { l };
        printed / a.current
    };
    match (a.limit, a.factor) {
        (Some(l), Some(_)) if r.pass() => {
            let k = shown_ratio(l);
            (
                current,
                format!(
                    "{}{}",
                    if a.capped.is_some() { ">= " } else { "" },
                    limit_text(a.parameter, per_sensor(l, r.array), sheet)
                ),
                match a.capped {
                    None if k < 1.05 => "no margin: at its limit".to_string(),
                    None => format!("could be {}x worse", g(sig2_down(k))),
                    Some(Cap::SearchLimit) => format!("could be at least {}x worse", g(sig2_down(k))),
                    Some(Cap::TableEdge) => format!(
                        "could be at least {}x worse (the table's edge; --mode fresh looks further)",
                        g(sig2_down(k))
                    ),
                    Some(Cap::PhysicalLimit) => format!(
                        "could be at least {}x worse (searched up to the physical limit shown)",
                        g(sig2_down(k))
                    ),
                },
            )
        }
        (Some(l), Some(_)) => (
            current,
            limit_text(a.parameter, per_sensor(l, r.array), sheet),
            format!(
                "reduce {}x{}: {}",
                g(sig2(1.0 / shown_ratio(l))),
                a.binding.map_or(String::new(), |b| format!(" ({b} binds)")),
                a.parameter.how()
            ),
        ),
        _ => (current, "none".into(), "reducing this alone does not suffice".into()),
    }
}

/// A plan step's target: the datasheet value itself where none is asked.
fn target_text(s: &PlanStep, r: &SensorReport) -> String {
    if s.factor > 1.0 + 1e-9 {
        limit_text(s.parameter, per_sensor(s.target, r.array), &r.sheet)
    } else {
        current_text(s.parameter, per_sensor(s.current, r.array), &r.sheet)
    }
}

/// What a plan step asks of the user.
fn plan_how(s: &PlanStep) -> String {
    if s.factor > 1.0 + 1e-9 {
        format!("reduce {}x: {}", g(sig2(s.factor)), s.parameter.how())
    } else {
        "no pre-calibration needed".into()
    }
}

fn plan_intro(r: &SensorReport) -> String {
    format!(
        "No single parameter suffices; a combined pre-calibration that passes with margin (worst score {}, at most {PLAN_SCORE}, targets per sensor):",
        r.plan_score.map_or("-".into(), g3)
    )
}

/// The plan at typical values of the figures left out, where the sensor
/// fails there: (its introduction, the plan).
fn typical_plan(r: &SensorReport) -> Option<(String, &[PlanStep])> {
    let t = r.typical.as_ref().filter(|t| !t.headline_pass())?;
    let plan = t.plan.as_ref()?;
    if same_targets(plan, r.plan.as_deref()) {
        return None;
    }
    Some((
        format!(
            "At typical {} values of the figures left out it fails; a combined pre-calibration that passes there with margin (worst score {}, at most {PLAN_SCORE}, targets per sensor):",
            r.sheet.grade.name(),
            t.plan_score.map_or("-".into(), g3)
        ),
        plan,
    ))
}

/// A plan's rows: parameter, current value (1 sigma; a figure left out
/// marked assumed, or typical for the plan at typical values), target,
/// how.
fn plan_rows(plan: &[PlanStep], r: &SensorReport, at_typical: bool) -> Vec<[String; 4]> {
    plan.iter()
        .map(|s| {
            let v = per_sensor(s.current, r.array);
            let current = match assumed_mark(s.parameter, &r.sheet, "typical").filter(|_| at_typical) {
                Some(mark) => format!("{} {mark}", current_text(s.parameter, v, &r.sheet)),
                None => current_cell(s.parameter, v, r),
            };
            [s.parameter.words().to_string(), current, target_text(s, r), plan_how(s)]
        })
        .collect()
}

/// A plan on the terminal: its (wrapped) introduction, then its table.
fn plan_text(intro: &str, plan: &[PlanStep], r: &SensorReport, at_typical: bool) -> String {
    let mut t = text_table();
    t.set_header(vec![
        "parameter".to_string(),
        current_header(r),
        "target".into(),
        "how".into(),
    ]);
    for row in plan_rows(plan, r, at_typical) {
        t.add_row(row.to_vec());
    }
    format!("{intro}{t}\n")
}

/// A plan in Markdown: its (wrapped) introduction, then its table.
fn plan_markdown(intro: &str, plan: &[PlanStep], r: &SensorReport, at_typical: bool) -> String {
    let mut out = format!(
        "\n{intro}\n\n| parameter | {} | target | how |\n|---|---|---|---|\n",
        current_header(r)
    );
    for row in plan_rows(plan, r, at_typical) {
        out.push_str(&format!("| {} |\n", row.join(" | ")));
    }
    out
}

/// Whether two plans ask the same reductions (the same targets).
fn same_targets(a: &[PlanStep], b: Option<&[PlanStep]>) -> bool {
    // A step's target as printed, None where it asks for nothing.
    let asked = |s: &PlanStep| (s.parameter, (s.factor > 1.0 + 1e-9).then(|| sig2_down(s.target)));
    b.is_some_and(|b| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| asked(x) == asked(y)))
}

/// Where the plan at typical values was searched but none holds, or is
/// the plan at the figures as given.
fn no_typical_plan_line(r: &SensorReport) -> Option<String> {
    let t = r.typical.as_ref().filter(|t| !t.headline_pass())?;
    if t.plan.as_ref().is_some_and(|p| same_targets(p, r.plan.as_deref())) {
        return Some(format!(
            "At typical {} values of the figures left out the same combined pre-calibration passes too (worst score {}).",
            r.sheet.grade.name(),
            t.plan_score.map_or("-".into(), g3)
        ));
    }
    match (&t.plan, &t.plan_confirmation) {
        (None, Some(c)) => Some(format!(
            "At typical {} values of the figures left out, no combined pre-calibration holds at other seeds: the last tried {}",
            r.sheet.grade.name(),
            c.text()
        )),
        _ => None,
    }
}

fn array_line(r: &SensorReport, info: &RunInfo) -> Option<String> {
    if info.scope == Scope::VerdictsOnly {
        return None;
    }
    let typical = r.typical.as_ref().filter(|t| !t.headline_pass()).map(|t| {
        let grade = r.sheet.grade.name();
        match t.array_needed {
            Some(n) => format!("at typical {grade} values of the figures left out, an array of {n} would pass"),
            None => format!("at typical {grade} values of the figures left out, no array up to {MAX_ARRAY} passes"),
        }
    });
    match (r.pass(), typical) {
        (true, None) => None,
        (true, Some(t)) => Some(format!("{}{}.", t[..1].to_uppercase(), &t[1..])),
        (false, t) => Some(format!(
            "{}{}.",
            match r.array_needed {
                Some(n) => format!("An array of {n} such sensors (averaged) would pass"),
                None => format!("No array up to {MAX_ARRAY} sensors passes"),
            },
            t.map_or(String::new(), |t| format!("; {t}"))
        )),
    }
}

fn current_header(r: &SensorReport) -> String {
    let mut h = String::from("current (1σ");
    if r.array > 1 {
        h.push_str(", per sensor");
    }
    if r.sheet.sigma != 1.0 {
        h.push_str(&format!(": ± figure / {}", g(r.sheet.sigma)));
    }
    h.push(')');
    h
}

fn limit_header(r: &SensorReport) -> &'static str {
    match (r.pass(), r.array > 1) {
        (true, false) => "could be up to",
        (true, true) => "could be up to (per sensor)",
        (false, false) => "limit",
        (false, true) => "limit (per sensor)",
    }
}

fn assumptions_lines(r: &SensorReport, tuning: &BiasPsdTuning) -> Vec<String> {
    let mut v = vec![format!(
        "sigma: a '±' figure is {} SD(s); values shown are 1 sigma",
        g(r.sheet.sigma)
    )];
    if r.array > 1 {
        v.push(format!(
            "array of {}: every SD and noise root-PSD of the averaged output is a sensor's / sqrt({}); current values, limits and targets are per sensor",
            r.array, r.array
        ));
    }
    if !r.sheet.missing.is_empty() {
        v.push(format!(
            "grade: {} ({})",
            r.sheet.grade.name(),
            if let Some(c) = r.sheet.calibrated {
                format!("`calibrated: {c}` in the datasheet file")
            } else if r.sheet.grade_given {
                "as the datasheet file says".to_string()
            } else {
                "from the gyro bias; set `grade:` in the file to change it".to_string()
            }
        ));
    }
    v.extend(r.sheet.notes.iter().cloned());
    let depends = verdict_depends(r);
    for a in &r.sheet.assumptions {
        v.push(match (&r.typical, depends) {
            (None, _) => a.clone(),
            (Some(_), true) => format!("{a}; the verdict depends on this assumption"),
            (Some(_), false) if retuned_at_typical(r) => {
                format!("{a}; the verdict is the same either way, at typical values with the retuning above")
            }
            (Some(_), false) => format!("{a}; the verdict is the same either way"),
        });
    }
    let (p0_a, p0_g) = tuning.bias_sigmas(&r.sds());
    v.push(format!(
        "filter: initial bias SDs accel {} m/s^2, gyro {} rad/s; bias random-walk PSDs: {} ({})",
        axes(&p0_a, ""),
        axes(&p0_g, ""),
        psd_values_text(&tuning.psds(&r.sds())),
        psd_rule_text(tuning)
    ));
    v
}

/// Whether the datasheet's assumptions decide the verdict: the verdicts
/// at the favourable and the typical values of the missing figures differ.
fn verdict_depends(r: &SensorReport) -> bool {
    !r.sheet.assumptions.is_empty()
        && r.typical
            .as_ref()
            .is_some_and(|t| t.headline_pass() != r.headline_pass())
}

/// The retuning remedy in words (method.md §5 "Retuning"): what to tell
/// the filter, the values to put in it, what it costs, how it was
/// confirmed, and the command that re-runs it.
fn retuning_lines(r: &SensorReport, info: &RunInfo) -> Vec<String> {
    let mut lines = match r.retuning.as_ref().filter(|t| t.pass()) {
        Some(t) => retuning_text(t, &r.sds(), info),
        None => Vec::new(),
    };
    if !lines.is_empty() {
        lines.push("without retuning: the pre-calibration below".into());
    }
    // At typical values of the figures left out, where its own tuning
    // fails there and a retuning passes.
    if let Some(x) = r
        .typical
        .as_ref()
        .and_then(|t| t.retuning.as_ref())
        .filter(|x| x.retuning.pass())
    {
        let typical = r.typical_sds();
        let grade = r.sheet.grade.name();
        for (i, l) in retuning_text(&x.retuning, &typical, info).into_iter().enumerate() {
            lines.push(if i == 0 {
                format!("at typical {grade} values of the figures left out (its own tuning fails there), {l}")
            } else {
                l
            });
        }
        let scores = x
            .at_given
            .iter()
            .map(|(p, j)| format!("{p} {}", score_text(j.score, j.diverged_runs)))
            .collect::<Vec<_>>()
            .join(", ");
        let confirmed = x
            .given_confirmation
            .as_ref()
            .map_or(String::new(), |c| format!(", {}", c.text()));
        lines.push(if x.covers_both() {
            format!(
                "the same retuning at the figures as given: {scores}{confirmed}: it passes there too, so one tuning covers both"
            )
        } else {
            format!(
                "the same retuning at the figures as given: {scores}{confirmed}: it does not hold there, so no one tuning is known to cover both"
            )
        });
    }
    lines
}

/// One retuning in words, for the sensor at `sds`.
fn retuning_text(t: &crate::advisor::Retuning, sds: &crate::mc::point::ErrorSds, info: &RunInfo) -> Vec<String> {
    let mg = |v: &nalgebra::Vector3<f64>| axes(&(v * (1e3 / G_0)), "mg");
    let dph = |v: &nalgebra::Vector3<f64>| axes(&(v * (3600.0 / DEG_TO_RAD)), "deg/h");
    let sds = *sds;
    let (p0_a, p0_g) = t.tuning.bias_sigmas(&sds);
    let psds = t.tuning.psds(&sds);
    let scores = |v: &[(String, Judgement)]| {
        v.iter()
            .map(|(p, j)| format!("{p} {}", score_text(j.score, j.diverged_runs)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut lines = vec![
        format!(
            "remedy (no hardware): retune the filter as for accelerometer bias {} and gyro bias {} (the designer's tuning of that worse sensor, which itself passes: {}); with it this sensor scores {}, {}",
            mg(&t.accel_bias),
            dph(&t.gyro_bias),
            scores(&t.own),
            scores(&t.results),
            t.confirmation.text()
        ),
        format!(
            "retuned filter: initial bias SDs accel {} m/s^2, gyro {} rad/s; bias random walks accel {} m^2/s^5, gyro {} rad^2/s^3",
            axes(&p0_a, ""),
            axes(&p0_g, ""),
            axes(&psds.accel, ""),
            axes(&psds.gyro, "")
        ),
    ];
    for (p, without, with) in &t.cost {
        let worst = |v: &[f64; 3]| v.iter().cloned().fold(0.0, f64::max);
        lines.push(format!(
            "cost on {p}: at the end of the run the filter's bias sigma is accel {:.3} mg, gyro {:.3} deg/h (RMSE {:.3} mg, {:.3} deg/h), against {:.3} mg, {:.3} deg/h (RMSE {:.3} mg, {:.3} deg/h) tuned for its own SDs (worst axis)",
            worst(&with.accel_sigma) * 1e3 / G_0,
            worst(&with.gyro_sigma) * 3600.0 / DEG_TO_RAD,
            worst(&with.accel_rmse) * 1e3 / G_0,
            worst(&with.gyro_rmse) * 3600.0 / DEG_TO_RAD,
            worst(&without.accel_sigma) * 1e3 / G_0,
            worst(&without.gyro_sigma) * 3600.0 / DEG_TO_RAD,
            worst(&without.accel_rmse) * 1e3 / G_0,
            worst(&without.gyro_rmse) * 3600.0 / DEG_TO_RAD,
        ));
    }
    if let Some((p, _)) = t.results.first() {
        lines.push(format!(
            "re-run: {}",
            super::point::simulate_command(p, &sds, info.runs, info.seed, &t.tuning)
        ));
    }
    lines
}

/// A per-axis figure: one number when the axes agree.
fn axes(v: &nalgebra::Vector3<f64>, unit: &str) -> String {
    let u = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    if v.x == v.y && v.y == v.z {
        format!("{}{u}", g(v.x))
    } else {
        format!("[{}, {}, {}]{u}", g(v.x), g(v.y), g(v.z))
    }
}

pub fn table_report(reports: &[SensorReport], info: &RunInfo) -> String {
    let mut out = String::new();
    // Prose wraps at the tables' width, continuation lines indented.
    let width = usize::from(text_table().width().unwrap_or(super::PIPE_WIDTH));
    let para = |text: &str, first: &str, rest: &str| format!("{}\n", wrap(&format!("{first}{text}"), width, rest));
    for l in info.lines() {
        out.push_str(&para(&l, "", "  "));
    }
    for t in &info.tables {
        out.push_str(&para(&format!("boundary table {t}"), "", "  "));
    }
    let any_typical = reports.iter().any(|r| r.typical.is_some());
    let mut t = text_table();
    let mut header = vec!["sensor", "array", "profile", "verdict", "score", "limiting state"];
    if any_typical {
        header.push("at typical values of the figures left out");
    }
    t.set_header(header);
    for r in reports {
        for (i, (p, j)) in r.results.iter().enumerate() {
            let mut row = vec![
                r.sheet.name.clone(),
                r.array.to_string(),
                p.clone(),
                qualified(j, r.typical.is_some()),
                score_cell(j),
                state_cell(j),
            ];
            if any_typical {
                row.push(typical_cell(r, i));
            }
            t.add_row(row);
        }
    }
    out.push_str(&t.to_string());
    out.push('\n');
    for r in reports {
        out.push('\n');
        out.push_str(&para(
            &format!("{} (array of {}): {}", r.sheet.name, r.array, headline(r)),
            "",
            "  ",
        ));
        for l in retuning_lines(r, info) {
            out.push_str(&para(&l, "  ", "    "));
        }
        let only_if = pass_only_if_lines(r);
        if !only_if.is_empty() {
            out.push_str(if retuned_at_typical(r) {
                "  without that retuning, it passes only if:\n"
            } else {
                "  it passes only if:\n"
            });
            for l in only_if {
                out.push_str(&para(&l, "    ", "      "));
            }
        }
        if !r.advice.is_empty() {
            let mut a = text_table();
            a.set_header(vec![
                "parameter".to_string(),
                current_header(r),
                limit_header(r).to_string(),
                "advice".to_string(),
            ]);
            for adv in &r.advice {
                let (c, l, how) = advice_text(adv, r);
                a.add_row(vec![adv.parameter.words().to_string(), c, l, how]);
            }
            out.push_str(&a.to_string());
            out.push('\n');
        }
        if let Some(plan) = &r.plan {
            out.push_str(&plan_text(&para(&plan_intro(r), "", "  "), plan, r, false));
            if let Some(l) = limiting_state_note(r) {
                out.push_str(&para(&l, "", "  "));
            }
        }
        if let Some(l) = no_plan_line(r) {
            out.push_str(&para(&l, "", "  "));
        }
        if let Some(l) = array_line(r, info) {
            out.push_str(&para(&l, "", "  "));
        }
        if let Some((intro, plan)) = typical_plan(r) {
            out.push_str(&plan_text(&para(&intro, "", "  "), plan, r, true));
        }
        if let Some(l) = no_typical_plan_line(r) {
            out.push_str(&para(&l, "", "  "));
        }
        if let Some(l) = confirmation_line(r, info) {
            out.push_str(&para(&l, "  ", "    "));
        }
        for line in assumptions_lines(r, &info.tuning) {
            out.push_str(&para(&line, "  assumption: ", "    "));
        }
    }
    out
}

/// `text` wrapped at `width` columns, continuation lines indented by
/// `indent` (Markdown reads them as one paragraph or list item).
fn wrap(text: &str, width: usize, indent: &str) -> String {
    let body = text.trim_start_matches(' ');
    let mut out = String::new();
    let mut line = text[..text.len() - body.len()].to_string();
    for word in body.split(' ') {
        if !line.trim().is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            out.push_str(&line);
            out.push('\n');
            line = format!("{indent}{word}");
        } else {
            if !line.trim().is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
    }
    out.push_str(&line);
    out
}

/// A datasheet's figures, in the order the report lists them.
const FIELDS: [&str; 9] = [
    "accelerometer.bias",
    "accelerometer.noise",
    "accelerometer.scale_factor",
    "accelerometer.cross_axis",
    "gyroscope.bias",
    "gyroscope.noise",
    "gyroscope.scale_factor",
    "gyroscope.cross_axis",
    "gyroscope.g_sensitivity",
];

/// Which of a parameter's figures the datasheet leaves out, as a mark
/// for its value: "(assumed)" (all of them), "(cross-axis assumed)" (one
/// of a group), None (all given); `word` is "assumed" or "typical".
fn assumed_mark(param: Parameter, sheet: &Datasheet, word: &str) -> Option<String> {
    let fields: Vec<&str> = FIELDS.into_iter().filter(|f| field_parameter(f) == param).collect();
    let left_out: Vec<&str> = fields
        .iter()
        .filter(|f| sheet.missing.iter().any(|m| m.field() == **f))
        .map(|f| match f.split_once('.').map_or(*f, |(_, k)| k) {
            "scale_factor" => "scale factor",
            "cross_axis" => "cross-axis",
            "g_sensitivity" => "g-sensitivity",
            k => k,
        })
        .collect();
    match left_out.len() {
        0 => None,
        n if n == fields.len() => Some(format!("({word})")),
        _ => Some(format!("({} {word})", left_out.join(", "))),
    }
}

/// The parameter a datasheet field belongs to.
fn field_parameter(field: &str) -> Parameter {
    match field {
        "accelerometer.bias" => Parameter::AccelBias,
        "accelerometer.noise" => Parameter::AccelNoise,
        "accelerometer.scale_factor" | "accelerometer.cross_axis" => Parameter::AccelHigherOrder,
        "gyroscope.bias" => Parameter::GyroBias,
        "gyroscope.noise" => Parameter::GyroNoise,
        "gyroscope.g_sensitivity" => Parameter::GyroGSensitivity,
        _ => Parameter::GyroHigherOrder,
    }
}

/// The figures as read (Markdown rows): each field, its 1-sigma value
/// as used (in the unit written, else a unit for people), and whether the
/// datasheet gives it or it is assumed.
fn figure_rows(r: &SensorReport) -> Vec<String> {
    let sheet = &r.sheet;
    let s = &sheet.sds;
    let vec_text = |v: &nalgebra::Vector3<f64>, f: &str| {
        let one = |x: f64| value_as_written(f, x, sheet);
        if v.x == v.y && v.y == v.z {
            one(v.x)
        } else {
            format!("[{}, {}, {}]", one(v.x), one(v.y), one(v.z))
        }
    };
    let scalar = |f: &str| match f {
        "accelerometer.noise" => s.accel_noise,
        "accelerometer.scale_factor" => s.accel_ho.scale_factor,
        "accelerometer.cross_axis" => s.accel_ho.cross_axis,
        "gyroscope.noise" => s.gyro_noise,
        "gyroscope.scale_factor" => s.gyro_ho.scale_factor,
        "gyroscope.cross_axis" => s.gyro_ho.cross_axis,
        _ => s.gyro_ho.g_sensitivity,
    };
    let fields: Vec<(&str, String)> = FIELDS
        .into_iter()
        .map(|f| {
            let v = match f {
                "accelerometer.bias" => vec_text(&s.accel_bias, f),
                "gyroscope.bias" => vec_text(&s.gyro_bias, f),
                _ => value_as_written(f, scalar(f), sheet),
            };
            (f, v)
        })
        .collect();
    fields
        .iter()
        .map(|(f, v)| {
            let how = match sheet.missing.iter().find(|m| m.field() == *f) {
                Some(m) if m.typical != m.favourable => format!(
                    "assumed (not given): the tactical value; also judged at the typical {} {}",
                    sheet.grade.name(),
                    m.typical_text()
                ),
                Some(_) => "assumed (not given): the tactical value".to_string(),
                None => {
                    let noise = f.ends_with("noise");
                    if noise || sheet.sigma == 1.0 {
                        "given".to_string()
                    } else {
                        format!("given; the '±' figure / {}", g(sheet.sigma))
                    }
                }
            };
            format!("| {f} | {v} | {how} |")
        })
        .collect()
}

/// A 1-sigma SI value of a datasheet field in the unit the datasheet
/// wrote it in, else in a unit for people.
fn value_as_written(field: &str, si: f64, sheet: &Datasheet) -> String {
    if let Some(w) = sheet.written(field) {
        return format!("{} {}", g(clean(si / w.to_si)), w.unit);
    }
    let p = field_parameter(field);
    let (x, u) = for_people(p, si * p.unit().1);
    format!("{} {u}", g(clean(x)))
}

/// Why the limiting state can be one the plan leaves alone.
fn limiting_state_note(r: &SensorReport) -> Option<String> {
    let plan = r.plan.as_ref()?;
    let (_, worst) = r.results.iter().max_by(|a, b| a.1.score.total_cmp(&b.1.score))?;
    let param = match worst.worst_state.get(..3) {
        Some("ba_") => Parameter::AccelBias,
        Some("bg_") => Parameter::GyroBias,
        _ => return None,
    };
    let untouched = plan.iter().any(|s| s.parameter == param && s.factor <= 1.0 + 1e-9);
    untouched.then(|| {
        format!(
            "The limiting state, the {}, is the state the filter estimates worst, not the error to remove: the errors the plan reduces are what keep it from being estimated; with them reduced the {} is estimated in-run and needs no pre-calibration.",
            state_words(worst.worst_state),
            param.words()
        )
    })
}

/// How to verify a "PASS only if" figure: the test that measures it.
fn measure_how(field: &str) -> &'static str {
    field_parameter(field).how()
}

/// docs/method.md §6, in brief, for a report a reviewer signs.
const CAVEATS: &str = "What a verdict does not say (docs/method.md §6): two motions (a car and a quadcopter) of 2-3 minutes each, with GNSS throughout (no outages); a basic 15-state filter; IMU errors constant over the run, Gaussian and independent, with no temperature effects or bias instability; a verdict is on the filter's consistency (its errors within its own uncertainty), not on an accuracy figure.";

/// Which of the two verdicts (the figures left out at favourable or at
/// typical values) the headline is, and why.
fn headline_basis(r: &SensorReport) -> Option<String> {
    let t = r.typical.as_ref()?;
    let at_typical = match (t.pass(), t.headline_pass()) {
        (true, _) => "passes too",
        (false, true) => {
            "passes too, with the filter retuned as for a worse sensor (one tuning that passes at the figures as given as well)"
        }
        (false, false) => "fails",
    };
    let exit = if r.headline_pass() && !t.headline_pass() {
        " The exit status gives the worse of the two (4: passes as given, fails at typical values; interface.md \"Exit status\"): measure the figures left out to settle it."
    } else {
        ""
    };
    Some(format!(
        "Headline: the verdict at the figures as given, those left out at the tactical values (the most favourable); at their typical {} values it {at_typical}.{exit}",
        r.sheet.grade.name(),
    ))
}

/// The design-review report (Markdown).
pub fn markdown_report(reports: &[SensorReport], info: &RunInfo) -> String {
    const WIDTH: usize = 100;
    let mut out = String::from("# imucheck: in-run calibration verdicts\n\n");
    out.push_str(&wrap(
        "Method: Martin, Groves & Newman, NAVIGATION 63(2) 2016, on Groves' loosely-coupled INS/GNSS filter (docs/method.md in the imucheck repository).",
        WIDTH,
        "",
    ));
    out.push_str("\n\n");
    for l in info.lines() {
        out.push_str(&wrap(&format!("- {l}"), WIDTH, "  "));
        out.push('\n');
    }
    for t in &info.tables {
        out.push_str(&wrap(&format!("- boundary table {t}"), WIDTH, "  "));
        out.push('\n');
    }
    let any_typical = reports.iter().any(|r| r.typical.is_some());
    out.push_str("\n| sensor | array | profile | verdict | score | diverged runs | limiting state |");
    out.push_str(if any_typical {
        " at typical values of the figures left out |\n|---|---|---|---|---|---|---|---|\n"
    } else {
        "\n|---|---|---|---|---|---|---|\n"
    });
    let diverged_cell = |j: &Judgement| {
        if j.method == "table" {
            "unknown (table answer)".to_string()
        } else {
            format!("{} of {}", j.diverged_runs, info.runs)
        }
    };
    for r in reports {
        for (i, (p, j)) in r.results.iter().enumerate() {
            out.push_str(&format!(
                "| {} | {} | {p} | {} | {} | {} | {} |",
                r.sheet.name,
                r.array,
                qualified(j, r.typical.is_some()),
                score_cell(j),
                diverged_cell(j),
                state_cell(j)
            ));
            if any_typical {
                out.push_str(&format!(" {} |", typical_cell(r, i)));
            }
            out.push('\n');
        }
    }
    for r in reports {
        out.push_str(&format!(
            "\n## {} (array of {}): {}\n\n",
            r.sheet.name,
            r.array,
            headline(r)
        ));
        out.push_str(&wrap(&format!("Source: {}", r.sheet.source), WIDTH, ""));
        out.push_str("\n\n");
        if let Some(l) = headline_basis(r) {
            out.push_str(&wrap(&l, WIDTH, ""));
            out.push_str("\n\n");
        }
        out.push_str(&format!(
            "Figures as read (1 sigma; a '±' figure is {} SD{}; noise densities are RMS, not divided):\n\n| figure | 1σ as used | given or assumed |\n|---|---|---|\n",
            g(r.sheet.sigma),
            if r.sheet.sigma == 1.0 { "" } else { "s" }
        ));
        for row in figure_rows(r) {
            out.push_str(&row);
            out.push('\n');
        }
        out.push('\n');
        if r.array > 1 {
            out.push_str(&wrap(
                &format!(
                    "Array of {}: every SD and noise root-PSD of the averaged output is a sensor's / sqrt({}); the figures above, limits and targets are per sensor.",
                    r.array, r.array
                ),
                WIDTH,
                "",
            ));
            out.push_str("\n\n");
        }
        let retune = retuning_lines(r, info);
        if !retune.is_empty() {
            for l in retune {
                out.push_str(&wrap(&format!("- {l}"), WIDTH, "  "));
                out.push('\n');
            }
            out.push('\n');
        }
        let only_if = pass_only_if_lines(r);
        if !only_if.is_empty() {
            out.push_str(if retuned_at_typical(r) {
                "Without that retuning it passes only if (each measured by the test named):\n\n"
            } else {
                "It passes only if (each measured by the test named):\n\n"
            });
            let fields: Vec<&str> = r
                .typical
                .as_ref()
                .and_then(|t| t.pass_only_if.as_ref())
                .map(|e| e.iter().map(|(m, _)| m.field()).collect())
                .unwrap_or_default();
            for (l, f) in only_if.iter().zip(fields) {
                out.push_str(&wrap(&format!("- {l}; measured by {}", measure_how(f)), WIDTH, "  "));
                out.push('\n');
            }
            out.push('\n');
        }
        if !r.advice.is_empty() {
            out.push_str(&format!(
                "| parameter | {} | {} | advice | binding profile |\n|---|---|---|---|---|\n",
                current_header(r),
                limit_header(r)
            ));
            for adv in &r.advice {
                let (c, l, how) = advice_text(adv, r);
                out.push_str(&format!(
                    "| {} | {c} | {l} | {how} | {} |\n",
                    adv.parameter.words(),
                    binding_profile(adv, r)
                ));
            }
        }
        if let Some(plan) = &r.plan {
            out.push_str(&plan_markdown(&wrap(&plan_intro(r), WIDTH, ""), plan, r, false));
            if let Some(l) = limiting_state_note(r) {
                out.push('\n');
                out.push_str(&wrap(&l, WIDTH, ""));
                out.push('\n');
            }
        }
        if let Some(l) = no_plan_line(r) {
            out.push_str(&format!("\n{}\n", wrap(&l, WIDTH, "")));
        }
        if let Some(l) = array_line(r, info) {
            out.push_str(&format!("\n{}\n", wrap(&l, WIDTH, "")));
        }
        if let Some((intro, plan)) = typical_plan(r) {
            out.push_str(&plan_markdown(&wrap(&intro, WIDTH, ""), plan, r, true));
        }
        if let Some(l) = no_typical_plan_line(r) {
            out.push_str(&format!("\n{}\n", wrap(&l, WIDTH, "")));
        }
        if let Some(l) = confirmation_line(r, info) {
            out.push_str(&format!(
                "\n{}\n",
                wrap(&format!("{}{}", l[..1].to_uppercase(), &l[1..]), WIDTH, "")
            ));
        }
        out.push_str("\nAssumptions and notes:\n");
        for line in assumptions_lines(r, &info.tuning) {
            out.push_str(&wrap(&format!("- {line}"), WIDTH, "  "));
            out.push('\n');
        }
        out.push_str("\nRe-run each result bit for bit:\n\n```sh\n");
        for (p, _) in &r.results {
            out.push_str(&super::point::simulate_command(
                p,
                &r.sds(),
                info.runs,
                info.seed,
                &info.tuning,
            ));
            out.push('\n');
        }
        out.push_str("```\n");
    }
    out.push('\n');
    out.push_str(&wrap(CAVEATS, WIDTH, ""));
    out.push('\n');
    out
}

// ---- JSON and YAML ----

#[derive(Serialize)]
struct JsonResult {
    profile: String,
    verdict: &'static str,
    /// Null when any run diverged (pass iff score <= 2).
    score: Option<f64>,
    /// The score of the runs that completed (null if none did).
    surviving_score: Option<f64>,
    /// The score's standard error over runs (null where unknown).
    score_spread: Option<f64>,
    /// Whether another seed could turn the verdict.
    marginal: bool,
    /// "marginal" where the verdict could turn (another seed; or, from the
    /// table, the corners disagree, the score is near 2 or the point is
    /// outside the grid), else "confident".
    confidence: &'static str,
    /// "table" or "monte-carlo".
    method: &'static str,
    worst_state: &'static str,
    worst_state_words: String,
    /// Runs diverged; null for a table answer (interpolated: unknown).
    diverged_runs: Option<usize>,
    /// The `imucheck simulate` command that re-runs this point (the same
    /// bits in, the same score out).
    rerun: String,
    /// Why the verdict came from where it did, where worth saying.
    note: Option<String>,
}

impl JsonResult {
    fn new(p: &str, j: &Judgement, sds: &crate::mc::point::ErrorSds, info: &RunInfo) -> Self {
        Self::tuned(p, j, sds, info, &info.tuning)
    }

    /// A result judged with the filter tuned by `tuning` (a retuning):
    /// its `rerun` command carries that tuning.
    fn tuned(p: &str, j: &Judgement, sds: &crate::mc::point::ErrorSds, info: &RunInfo, tuning: &BiasPsdTuning) -> Self {
        JsonResult {
            profile: p.to_string(),
            verdict: verdict(j.pass),
            score: reported_score(j.score, j.diverged_runs),
            surviving_score: finite(j.score),
            score_spread: j.spread,
            marginal: j.marginal(),
            confidence: if j.marginal() { "marginal" } else { "confident" },
            method: j.method,
            worst_state: j.worst_state,
            worst_state_words: state_words(j.worst_state),
            diverged_runs: (j.method != "table").then_some(j.diverged_runs),
            rerun: super::point::simulate_command(p, sds, info.runs, info.seed, tuning),
            note: j.note.clone(),
        }
    }
}

#[derive(Serialize)]
struct JsonAdvice {
    parameter: &'static str,
    /// Per sensor, 1 sigma, in `unit`.
    current: f64,
    /// Two significant digits, rounded down.
    limit: Option<f64>,
    unit: &'static str,
    factor: Option<f64>,
    /// The same in the unit the datasheet used.
    unit_as_written: String,
    current_as_written: f64,
    limit_as_written: Option<f64>,
    /// Whether reducing this parameter alone suffices (false: limit null).
    sufficient: bool,
    /// For a passing sensor the limit is a margin; `capped` means at least.
    capped: bool,
    /// Where a capped margin search stopped: "search limit" (1000x),
    /// "table edge" (the boundary table's grid ends there) or "physical
    /// limit" (a figure past sense: 1 g of bias, 10 % scale factor, ...).
    capped_by: Option<&'static str>,
    /// For a higher-order limit: which of its errors binds.
    binding: Option<&'static str>,
    /// The profile that binds the limit (null: none reached).
    binding_profile: Option<String>,
    how: &'static str,
    /// Whether the limit or margin holds at the confirmation seeds.
    confirmed: bool,
    /// How it was confirmed, in words (null: nothing to confirm).
    confirmation: Option<String>,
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
struct JsonMissing {
    field: &'static str,
    /// SI (a ratio, or rad/s per m/s^2).
    assumed: f64,
    typical: f64,
    /// The largest value that still passes (null unless the verdict is
    /// "pass only if").
    pass_only_if_at_most: Option<f64>,
}

#[derive(Serialize)]
struct JsonTypicalRetuning {
    #[serde(flatten)]
    retuning: JsonRetuning,
    /// Whether the same tuning passes every profile at the figures as
    /// given (those left out at their favourable values).
    passes_at_given: bool,
    /// How the pass at the figures as given was confirmed at other seeds.
    given_confirmation: Option<String>,
    at_given: Vec<JsonResult>,
}

#[derive(Serialize)]
struct JsonTypical {
    grade: &'static str,
    /// The verdict at these values: with the designer's tuning of them,
    /// or with `retuning` where that one tuning passes here and at the
    /// figures as given.
    verdict: &'static str,
    /// With the designer's tuning of these values.
    verdict_own_tuning: &'static str,
    /// Where its own tuning fails here: the retuning that passes here
    /// (confirmed), judged at the figures as given too.
    retuning: Option<JsonTypicalRetuning>,
    results: Vec<JsonResult>,
    /// The smallest array that passes at these values (null if none up
    /// to 1024, or with --no-advice).
    array_needed: Option<u32>,
    /// Where it fails at these values: the combined pre-calibration plan
    /// that passes there (null otherwise, or with --no-advice).
    plan: Option<Vec<JsonPlanStep>>,
    plan_score: Option<f64>,
    plan_confirmation: Option<String>,
}

#[derive(Serialize)]
struct JsonSensor {
    name: String,
    file: String,
    source: String,
    array: u32,
    /// The headline: `verdict_own_tuning`, or a pass with the filter
    /// retuned (`retuning`).
    verdict: &'static str,
    /// The verdict with the designer's tuning of the sensor's own SDs.
    verdict_own_tuning: &'static str,
    /// The retuning that rescues a sensor its own tuning fails (null
    /// otherwise).
    retuning: Option<JsonRetuning>,
    /// Whether another seed could turn some profile's verdict.
    marginal: bool,
    /// The verdict with the missing figures at typical values for the
    /// sensor's grade (null when nothing is missing or the grade is
    /// tactical).
    verdict_if_typical: Option<&'static str>,
    results: Vec<JsonResult>,
    /// Current values, limits and targets are per sensor of the array.
    per: &'static str,
    advice: Vec<JsonAdvice>,
    array_needed: Option<u32>,
    /// When no single parameter suffices: the combined pre-calibration plan.
    plan: Option<Vec<JsonPlanStep>>,
    /// The worst score over every profile at the plan's point (plans keep
    /// at most 1.8, room below the pass line of 2).
    plan_score: Option<f64>,
    /// How the plan was confirmed at other seeds (null: no plan).
    plan_confirmation: Option<String>,
    sigma: f64,
    grade: &'static str,
    grade_given: bool,
    /// `calibrated:` as the datasheet says it (null: not said).
    calibrated: Option<bool>,
    assumptions: Vec<String>,
    /// How figures were read otherwise than printed, with the reason.
    notes: Vec<String>,
    depends_on_assumptions: bool,
    missing: Vec<JsonMissing>,
    typical: Option<JsonTypical>,
    /// The bias random-walk PSDs at this sensor's (or array's) point.
    filter: JsonFilter,
}

/// A retuning (interface.md, `retuning`): the bias SDs the filter is
/// tuned for, its filter values, the results, the cost, the confirmation.
#[derive(Serialize)]
struct JsonRetuning {
    /// SI, body x, y, z.
    tuned_for_accel_bias: [f64; 3],
    tuned_for_gyro_bias: [f64; 3],
    filter: JsonFilter,
    results: Vec<JsonResult>,
    /// The worse sensor with its own tuning (it passes).
    worse_sensor_results: Vec<JsonResult>,
    confirmed: bool,
    confirmation: String,
    confirmation_seeds: Vec<u64>,
    /// Per profile, the biases' final sigma and RMSE without and with it.
    cost: Vec<JsonRetuneCost>,
    simulate: String,
}

#[derive(Serialize)]
struct JsonRetuneCost {
    profile: String,
    /// SI, per axis: m/s^2 and rad/s.
    without: JsonKnowledge,
    with: JsonKnowledge,
}

#[derive(Serialize)]
struct JsonKnowledge {
    accel_bias_sigma: [f64; 3],
    accel_bias_rmse: [f64; 3],
    gyro_bias_sigma: [f64; 3],
    gyro_bias_rmse: [f64; 3],
}

impl JsonKnowledge {
    fn new(k: &crate::advisor::BiasKnowledge) -> Self {
        JsonKnowledge {
            accel_bias_sigma: k.accel_sigma,
            accel_bias_rmse: k.accel_rmse,
            gyro_bias_sigma: k.gyro_sigma,
            gyro_bias_rmse: k.gyro_rmse,
        }
    }
}

impl JsonRetuning {
    fn new(t: &crate::advisor::Retuning, sds: &crate::mc::point::ErrorSds, info: &RunInfo) -> Self {
        let worse = crate::mc::point::ErrorSds {
            accel_bias: t.accel_bias,
            gyro_bias: t.gyro_bias,
            ..*sds
        };
        JsonRetuning {
            tuned_for_accel_bias: t.accel_bias.into(),
            tuned_for_gyro_bias: t.gyro_bias.into(),
            filter: JsonFilter::new(&t.tuning, sds),
            results: t
                .results
                .iter()
                .map(|(p, j)| JsonResult::tuned(p, j, sds, info, &t.tuning))
                .collect(),
            worse_sensor_results: t.own.iter().map(|(p, j)| JsonResult::new(p, j, &worse, info)).collect(),
            confirmed: t.confirmation.holds(),
            confirmation: t.confirmation.text(),
            confirmation_seeds: match &t.confirmation {
                crate::advisor::Confirmation::Confirmed { seeds, .. } => seeds.clone(),
                _ => Vec::new(),
            },
            cost: t
                .cost
                .iter()
                .map(|(p, without, with)| JsonRetuneCost {
                    profile: p.clone(),
                    without: JsonKnowledge::new(without),
                    with: JsonKnowledge::new(with),
                })
                .collect(),
            simulate: t
                .results
                .first()
                .map(|(p, _)| super::point::simulate_command(p, sds, info.runs, info.seed, &t.tuning))
                .unwrap_or_default(),
        }
    }
}

/// The tuning rule of the whole report; the values at each sensor's point
/// are in that sensor's `filter`.
#[derive(Serialize)]
struct JsonTuning {
    /// `designer` or `study` (method.md §1 "Tuning").
    tuning_rule: &'static str,
    bias_psd_rule: &'static str,
    bias_psd_time_s: Option<f64>,
    /// A fixed accelerometer PSD (m^2/s^5), null where the rule applies.
    accel_bias_psd_fixed: Option<f64>,
    /// A fixed gyro PSD (rad^2/s^3), null where the rule applies.
    gyro_bias_psd_fixed: Option<f64>,
}

/// How the report was made.
#[derive(Serialize)]
struct JsonRun {
    tool: &'static str,
    version: &'static str,
    mode: &'static str,
    method: String,
    /// Points simulated by a fresh Monte Carlo for this report (0 when
    /// the tables answered everything).
    monte_carlo_points: u64,
    runs: usize,
    seed: u64,
    profiles: Vec<String>,
    advice: bool,
    criterion: &'static str,
}

#[derive(Serialize)]
pub struct JsonReport {
    run: JsonRun,
    sensors: Vec<JsonSensor>,
    filter: JsonTuning,
}

fn json_advice(a: &Advice, r: &SensorReport) -> JsonAdvice {
    let (_, unit_as_written) = as_written(a.parameter, 1.0, &r.sheet);
    let to_written = |v: f64| as_written(a.parameter, v, &r.sheet).0;
    let current = clean(per_sensor(a.current, r.array));
    let limit = a.limit.map(|l| sig2_down(per_sensor(l, r.array)));
    JsonAdvice {
        parameter: a.parameter.name(),
        current,
        limit,
        unit: a.parameter.unit().0,
        factor: a.factor.map(sig2),
        unit_as_written,
        current_as_written: clean(to_written(per_sensor(a.current, r.array))),
        limit_as_written: a.limit.map(|l| sig2_down(to_written(per_sensor(l, r.array)))),
        sufficient: a.limit.is_some(),
        capped: a.capped.is_some(),
        capped_by: a.capped.map(Cap::name),
        binding: a.binding,
        binding_profile: a.binding_profile.clone(),
        how: a.parameter.how(),
        confirmed: a.confirmation.as_ref().is_some_and(crate::advisor::Confirmation::holds),
        confirmation: a.confirmation.as_ref().map(crate::advisor::Confirmation::text),
    }
}

/// Where a combined plan was searched but none holds at the confirmation
/// seeds: say so, and why (issue 18 §2: no remedy is offered that fails
/// another seed).
fn no_plan_line(r: &SensorReport) -> Option<String> {
    match (&r.plan, &r.plan_confirmation) {
        (None, Some(c)) => Some(format!(
            "No combined pre-calibration holds at other seeds (deepened to 1/100 of the datasheet's errors): the last tried {}",
            c.text()
        )),
        _ => None,
    }
}

/// How the remedies of a report were confirmed (issue 18 §2), one line.
fn confirmation_line(r: &SensorReport, info: &RunInfo) -> Option<String> {
    if info.scope == Scope::VerdictsOnly {
        return None;
    }
    let all: Vec<&crate::advisor::Confirmation> = r
        .advice
        .iter()
        .filter_map(|a| a.confirmation.as_ref())
        .chain(r.plan_confirmation.as_ref().filter(|_| r.plan.is_some()))
        .chain(
            r.typical
                .iter()
                .filter(|t| t.plan.is_some())
                .filter_map(|t| t.plan_confirmation.as_ref()),
        )
        .collect();
    if all.is_empty() {
        return None;
    }
    if all.iter().any(|c| **c == crate::advisor::Confirmation::Unconfirmed) {
        return Some(
            "confirmation: the limits, margins, plan and array sizes above are UNCONFIRMED: the table alone cannot re-simulate them at other seeds (--mode auto or fresh confirms them)".into(),
        );
    }
    let seeds = crate::advisor::retune::confirm_seeds(info.seed);
    Some(format!(
        "confirmation: every limit, margin, plan and array size above was re-simulated at seeds {} ({} more runs per profile each) and passes there with no run diverged (tightened a 10 % step at a time where it did not); with {} runs and none diverged a remedy's rate of diverging runs is below {:.1} % (95 %)",
        seeds.iter().map(u64::to_string).collect::<Vec<_>>().join(" and "),
        info.runs * seeds.len(),
        info.runs * (seeds.len() + 1),
        300.0 / (info.runs * (seeds.len() + 1)) as f64
    ))
}

/// A plan's steps for the JSON report (values per sensor, SI).
fn json_plan(plan: &[PlanStep], r: &SensorReport) -> Vec<JsonPlanStep> {
    plan.iter()
        .map(|s| JsonPlanStep {
            parameter: s.parameter.name(),
            current: clean(per_sensor(s.current, r.array)),
            target: if s.factor > 1.0 + 1e-9 {
                sig2_down(per_sensor(s.target, r.array))
            } else {
                clean(per_sensor(s.current, r.array))
            },
            unit: s.parameter.unit().0,
            factor: sig2(s.factor),
            how: s.parameter.how(),
        })
        .collect()
}

pub fn json_report(reports: &[SensorReport], info: &RunInfo) -> JsonReport {
    let tuning = &info.tuning;
    JsonReport {
        run: JsonRun {
            tool: "imucheck",
            version: env!("CARGO_PKG_VERSION"),
            mode: info.mode,
            method: info.method.clone(),
            monte_carlo_points: info.simulated,
            runs: info.runs,
            seed: info.seed,
            profiles: info.profiles.clone(),
            advice: info.scope == Scope::Full,
            criterion: "pass iff score <= 2: the worst state's 95th-percentile over filter epochs of RMSE/sigma",
        },
        sensors: reports
            .iter()
            .map(|r| JsonSensor {
                name: r.sheet.name.clone(),
                file: r.sheet.file.display().to_string(),
                source: r.sheet.source.clone(),
                array: r.array,
                verdict: verdict(r.headline_pass()),
                verdict_own_tuning: verdict(r.pass()),
                retuning: r
                    .retuning
                    .as_ref()
                    .filter(|t| t.pass())
                    .map(|t| JsonRetuning::new(t, &r.sds(), info)),
                marginal: r.results.iter().any(|(_, j)| j.marginal()),
                verdict_if_typical: r.typical.as_ref().map(|t| verdict(t.headline_pass())),
                results: r
                    .results
                    .iter()
                    .map(|(p, j)| JsonResult::new(p, j, &r.sds(), info))
                    .collect(),
                per: "sensor",
                advice: r.advice.iter().map(|a| json_advice(a, r)).collect(),
                array_needed: r.array_needed,
                plan_score: r.plan_score,
                plan_confirmation: r.plan_confirmation.as_ref().map(crate::advisor::Confirmation::text),
                plan: r.plan.as_ref().map(|p| json_plan(p, r)),
                sigma: r.sheet.sigma,
                grade: r.sheet.grade.name(),
                grade_given: r.sheet.grade_given,
                calibrated: r.sheet.calibrated,
                assumptions: r.sheet.assumptions.clone(),
                notes: r.sheet.notes.clone(),
                depends_on_assumptions: verdict_depends(r),
                missing: r
                    .sheet
                    .missing
                    .iter()
                    .map(|m| JsonMissing {
                        field: m.field(),
                        assumed: m.favourable,
                        typical: m.typical,
                        pass_only_if_at_most: r
                            .typical
                            .as_ref()
                            .and_then(|t| t.pass_only_if.as_ref())
                            .and_then(|e| e.iter().find(|(x, _)| x.field() == m.field()))
                            .map(|(_, v)| *v),
                    })
                    .collect(),
                typical: r.typical.as_ref().map(|t| JsonTypical {
                    grade: r.sheet.grade.name(),
                    verdict: verdict(t.headline_pass()),
                    verdict_own_tuning: verdict(t.pass()),
                    retuning: t
                        .retuning
                        .as_ref()
                        .filter(|x| x.retuning.pass())
                        .map(|x| JsonTypicalRetuning {
                            retuning: JsonRetuning::new(&x.retuning, &r.typical_sds(), info),
                            passes_at_given: x.covers_both(),
                            given_confirmation: x.given_confirmation.as_ref().map(crate::advisor::Confirmation::text),
                            at_given: x
                                .at_given
                                .iter()
                                .map(|(p, j)| JsonResult::tuned(p, j, &r.sds(), info, &x.retuning.tuning))
                                .collect(),
                        }),
                    array_needed: t.array_needed,
                    plan: t.plan.as_ref().map(|p| json_plan(p, r)),
                    plan_score: t.plan_score,
                    plan_confirmation: t.plan_confirmation.as_ref().map(crate::advisor::Confirmation::text),
                    results: t
                        .results
                        .iter()
                        .map(|(p, j)| {
                            let typical = r.typical_sds();
                            JsonResult::new(p, j, &typical, info)
                        })
                        .collect(),
                }),
                filter: {
                    let mut f = JsonFilter::new(tuning, &r.sds());
                    f.accel_bias_psd = f.accel_bias_psd.map(clean);
                    f.gyro_bias_psd = f.gyro_bias_psd.map(clean);
                    f
                },
            })
            .collect(),
        filter: JsonTuning {
            tuning_rule: tuning.rule.name(),
            bias_psd_rule: tuning.rule_name(),
            bias_psd_time_s: tuning.uses_rule().then_some(tuning.time),
            accel_bias_psd_fixed: tuning.accel,
            gyro_bias_psd_fixed: tuning.gyro,
        },
    }
}
