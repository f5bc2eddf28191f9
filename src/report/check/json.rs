//! The JSON and YAML reports (interface.md, "The check report"): the
//! serde structs, built from the reports with the values per sensor in SI
//! and as written; the two formats serialize the same structs.
//!
//! Over 500 lines on purpose: the whole JSON schema of interface.md is
//! here, struct by struct in the contract's order, so that one file reads
//! against the contract.

use serde::Serialize;

use super::notes::*;
use super::view::CheckView;
use super::written::*;
use super::{Renderer, RunInfo};
use crate::advisor::{Advice, Cap, Judgement, Method, PlanStep, Scope, SensorReport};
use crate::error::{Error, Result};
use crate::fmt::{clean, sig2, sig2_down, sig3};
use crate::mc::point::BiasPsdTuning;
use crate::mc::score::state_words;
use crate::report::{JsonFilter, finite, reported_score, verdict};
use crate::sim::kf_terms::FilterVariant;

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
    /// The score's 95 % interval (null where unknown: a run diverged):
    /// a Monte Carlo's score ± t(0.975, 9) standard errors, a table's the
    /// score times the reading's measured error and a 100-run score's.
    score_low: Option<f64>,
    score_high: Option<f64>,
    /// Runs behind the verdict: a Monte Carlo's (fewer than `run.runs`
    /// where it stopped early, more where it grew), or the table's per
    /// grid point.
    runs: usize,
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
    fn new(p: &str, j: &Judgement, sds: &crate::mc::point::ErrorSds, info: &RunInfo, filter: FilterVariant) -> Self {
        Self::tuned(p, j, sds, info, &info.tuning, filter)
    }

    /// A result judged with the filter tuned by `tuning` (a retuning):
    /// its `rerun` command carries that tuning.
    fn tuned(
        p: &str,
        j: &Judgement,
        sds: &crate::mc::point::ErrorSds,
        info: &RunInfo,
        tuning: &BiasPsdTuning,
        filter: FilterVariant,
    ) -> Self {
        JsonResult {
            profile: p.to_string(),
            verdict: j.decision().name(),
            score: reported_score(j.score, j.diverged_runs),
            surviving_score: finite(j.score),
            score_spread: j.spread,
            score_low: j.interval.map(|i| i.0),
            score_high: j.interval.map(|i| i.1),
            runs: j.runs,
            marginal: j.marginal(),
            confidence: if j.marginal() { "marginal" } else { "confident" },
            method: j.method.name(),
            worst_state: j.worst_state,
            worst_state_words: state_words(j.worst_state),
            diverged_runs: (j.method != Method::Table).then_some(j.diverged_runs),
            rerun: crate::report::point::simulate_command(&info.motion_arg(p), sds, j.runs, info.seed, tuning, filter),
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
    /// The interval (95 %, in `unit`, two significant digits) in which the
    /// pass/fail edge of the report's seed lies; `limit` (what holds at the
    /// confirmation seeds) may lie below it. Null where no edge was found.
    edge_low: Option<f64>,
    edge_high: Option<f64>,
    /// Why a limit or margin carries no edge (null: it has one, or there
    /// is no limit).
    edge_note: Option<&'static str>,
    /// `--mode table`: the table is unsure at the limit or the rung past
    /// it; the limit is not offered as advice (`--mode auto` settles it).
    unsure: bool,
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
    /// Where the plan's pass/fail edge lies for this target (95 %, the
    /// plan's targets scaled together; null where it asks for nothing or
    /// no edge was found).
    target_edge_low: Option<f64>,
    target_edge_high: Option<f64>,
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
    /// Where its pass/fail edge lies (95 %, SI; null where unknown).
    pass_only_if_edge_low: Option<f64>,
    pass_only_if_edge_high: Option<f64>,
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
    /// The interval (95 %, sensors) in which its edge lies.
    array_edge_low: Option<f64>,
    array_edge_high: Option<f64>,
    /// Where no size is offered though one passes at the report's seed
    /// (none holds at the confirmation seeds up to 1024): why, in words
    /// (null otherwise).
    array_note: Option<String>,
    /// Where it fails at these values: the combined pre-calibration plan
    /// that passes there (null otherwise, or with --no-advice).
    plan: Option<Vec<JsonPlanStep>>,
    plan_score: Option<f64>,
    /// The plan score's 95 % interval (null where unknown).
    plan_score_low: Option<f64>,
    plan_score_high: Option<f64>,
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
    /// The interval (95 %, sensors) in which the smallest passing size's
    /// edge lies (null: not found).
    array_edge_low: Option<f64>,
    array_edge_high: Option<f64>,
    /// Where no size is offered though one passes at the report's seed
    /// (none holds at the confirmation seeds up to 1024): why, in words
    /// (null otherwise).
    array_note: Option<String>,
    /// When no single parameter suffices: the combined pre-calibration plan.
    plan: Option<Vec<JsonPlanStep>>,
    /// The worst score over every profile at the plan's point (plans keep
    /// at most 1.8, room below the pass line of 2).
    plan_score: Option<f64>,
    /// The plan score's 95 % interval (null where unknown).
    plan_score_low: Option<f64>,
    plan_score_high: Option<f64>,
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
    /// The filter variant the verdicts and advice were made with
    /// (`--filter`, the smallest asked; docs/method.md §1 "Richer filters").
    filter_variant: &'static str,
    /// The third remedy (a sensor the verdicts' filter fails, with richer
    /// filters asked for): per richer filter, smallest first, the sensor
    /// judged and advised with it.
    filters: Vec<JsonFilterRemedy>,
    /// The bias random-walk PSDs at this sensor's (or array's) point.
    filter: JsonFilter,
}

/// One richer filter's answer for a sensor (interface.md, `filters`).
#[derive(Serialize)]
struct JsonFilterRemedy {
    filter: &'static str,
    states: usize,
    /// Its headline verdict passes with no pre-calibration.
    passes_without_precalibration: bool,
    /// The sensor judged and advised with it: its verdicts, limits
    /// (what it still needs pre-calibrated), plan and smallest array.
    report: JsonSensor,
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
    fn new(
        t: &crate::advisor::Retuning,
        sds: &crate::mc::point::ErrorSds,
        info: &RunInfo,
        filter: FilterVariant,
    ) -> Self {
        let worse = crate::mc::point::ErrorSds {
            accel_bias: t.accel_bias,
            gyro_bias: t.gyro_bias,
            ..*sds
        };
        JsonRetuning {
            tuned_for_accel_bias: t.accel_bias.into(),
            tuned_for_gyro_bias: t.gyro_bias.into(),
            filter: JsonFilter::new(&t.tuning, &crate::mc::variant::unestimated(sds, filter)),
            results: t
                .results
                .iter()
                .map(|(p, j)| JsonResult::tuned(p, j, sds, info, &t.tuning, filter))
                .collect(),
            worse_sensor_results: t
                .own
                .iter()
                .map(|(p, j)| JsonResult::new(p, j, &worse, info, filter))
                .collect(),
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
                .map(|(p, j)| {
                    crate::report::point::simulate_command(
                        &info.motion_arg(p),
                        sds,
                        j.runs,
                        info.seed,
                        &t.tuning,
                        filter,
                    )
                })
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
    /// The runs those points took (fewer than points x runs where they
    /// stopped early, more where a verdict grew).
    monte_carlo_runs: u64,
    runs: usize,
    /// The most runs a Monte Carlo verdict grows to where its interval
    /// holds 2 (`runs`: never grown).
    max_runs: usize,
    /// Whether a Monte Carlo point stops early where its verdict is clear.
    early_stop: bool,
    seed: u64,
    profiles: Vec<String>,
    motions: Vec<JsonMotion>,
    advice: bool,
    criterion: &'static str,
    /// Where the work went, by phase and purpose (interface.md), with
    /// `--verbose` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    cost: Option<super::cost::JsonCost>,
}

/// A motion judged on (interface.md, JSON `run.motions`).
#[derive(Serialize)]
struct JsonMotion {
    name: String,
    kind: &'static str,
    file: Option<String>,
    duration_s: f64,
    k_f_m_s2: f64,
    k_w_rad_s: f64,
    warnings: Vec<String>,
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
        edge_low: a.edge.map(|e| sig3(per_sensor(e.0, r.array))),
        edge_high: a.edge.map(|e| sig3(per_sensor(e.1, r.array))),
        edge_note: a.edge_note,
        unsure: a.unsure,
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

/// Where a "pass only if" figure's edge lies (its low or `high` end, SI),
/// for a figure the verdict asks about.
fn edge_at(r: &SensorReport, m: &crate::datasheet::Missing, high: bool) -> Option<f64> {
    let t = r.typical.as_ref()?;
    t.pass_only_if.as_ref()?.iter().find(|(x, _)| x.field() == m.field())?;
    let (lo, hi) = t.pass_only_if_edge?;
    Some(r.sheet.missing_at(m, if high { hi } else { lo }))
}

/// A plan's steps for the JSON report (values per sensor, SI).
fn json_plan(plan: &[PlanStep], r: &SensorReport, edge: Option<(f64, f64)>) -> Vec<JsonPlanStep> {
    plan.iter()
        .map(|s| JsonPlanStep {
            target_edge_low: edge
                .filter(|_| s.factor > 1.0 + 1e-9)
                .map(|e| sig3(per_sensor(s.target * e.0, r.array))),
            target_edge_high: edge
                .filter(|_| s.factor > 1.0 + 1e-9)
                .map(|e| sig3(per_sensor(s.target * e.1, r.array))),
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
            monte_carlo_runs: info.simulated_runs,
            runs: info.runs,
            max_runs: info.max_runs,
            early_stop: info.early,
            seed: info.seed,
            profiles: info.profiles.clone(),
            motions: info
                .motions
                .iter()
                .map(|m| JsonMotion {
                    name: m.name.clone(),
                    kind: m.kind,
                    file: m.file.clone(),
                    duration_s: m.duration,
                    k_f_m_s2: m.k_f,
                    k_w_rad_s: m.k_w,
                    warnings: m.warnings.clone(),
                })
                .collect(),
            advice: info.scope == Scope::Full,
            criterion: "pass iff score <= 2: the worst state's 95th-percentile over filter epochs of RMSE/sigma",
            cost: info.cost.as_ref().map(super::cost::Cost::json),
        },
        sensors: reports.iter().map(|r| json_sensor(r, info)).collect(),
        filter: JsonTuning {
            tuning_rule: tuning.rule.name(),
            bias_psd_rule: tuning.rule_name(),
            bias_psd_time_s: tuning.uses_rule().then_some(tuning.time),
            accel_bias_psd_fixed: tuning.accel,
            gyro_bias_psd_fixed: tuning.gyro,
        },
    }
}

/// One sensor's (or array's) JSON: its verdicts, advice and, for one the
/// verdicts' filter fails, the third remedy per richer filter.
fn json_sensor(r: &SensorReport, info: &RunInfo) -> JsonSensor {
    JsonSensor {
        name: r.sheet.name.clone(),
        file: r.sheet.file.display().to_string(),
        source: r.sheet.source.clone(),
        array: r.array,
        verdict: if r.undecided() {
            "undecided"
        } else {
            verdict(r.headline_pass())
        },
        verdict_own_tuning: r.own_decision().name(),
        retuning: r
            .retuning
            .as_ref()
            .filter(|t| t.pass())
            .map(|t| JsonRetuning::new(t, &r.sds(), info, r.filter)),
        marginal: r.results.iter().any(|(_, j)| j.marginal()),
        verdict_if_typical: r.typical.as_ref().map(|t| verdict(t.headline_pass())),
        results: r
            .results
            .iter()
            .map(|(p, j)| JsonResult::new(p, j, &r.sds(), info, r.filter))
            .collect(),
        per: "sensor",
        advice: r.advice.iter().map(|a| json_advice(a, r)).collect(),
        array_needed: r.array_needed,
        array_edge_low: r.array_edge.map(|e| super::lines::array_edge_shown(e).0),
        array_edge_high: r.array_edge.map(|e| super::lines::array_edge_shown(e).1),
        array_note: r
            .array_unconfirmed
            .as_ref()
            .map(|u| super::lines::no_array_text(Some(u))),
        plan_score: r.plan_score,
        plan_score_low: r.plan_interval.map(|i| i.0),
        plan_score_high: r.plan_interval.map(|i| i.1),
        plan_confirmation: r.plan_confirmation.as_ref().map(crate::advisor::Confirmation::text),
        plan: r.plan.as_ref().map(|p| json_plan(p, r, r.plan_edge)),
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
                pass_only_if_edge_low: edge_at(r, m, false),
                pass_only_if_edge_high: edge_at(r, m, true),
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
                    retuning: JsonRetuning::new(&x.retuning, &r.typical_sds(), info, r.filter),
                    passes_at_given: x.covers_both(),
                    given_confirmation: x.given_confirmation.as_ref().map(crate::advisor::Confirmation::text),
                    at_given: x
                        .at_given
                        .iter()
                        .map(|(p, j)| JsonResult::tuned(p, j, &r.sds(), info, &x.retuning.tuning, r.filter))
                        .collect(),
                }),
            array_needed: t.array_needed,
            array_edge_low: t.array_edge.map(|e| super::lines::array_edge_shown(e).0),
            array_edge_high: t.array_edge.map(|e| super::lines::array_edge_shown(e).1),
            array_note: t
                .array_unconfirmed
                .as_ref()
                .map(|u| super::lines::no_array_text(Some(u))),
            plan: t.plan.as_ref().map(|p| json_plan(p, r, t.plan_edge)),
            plan_score: t.plan_score,
            plan_score_low: t.plan_interval.map(|i| i.0),
            plan_score_high: t.plan_interval.map(|i| i.1),
            plan_confirmation: t.plan_confirmation.as_ref().map(crate::advisor::Confirmation::text),
            results: t
                .results
                .iter()
                .map(|(p, j)| {
                    let typical = r.typical_sds();
                    JsonResult::new(p, j, &typical, info, r.filter)
                })
                .collect(),
        }),
        filter_variant: r.filter.name(),
        filters: r
            .filters
            .iter()
            .map(|f| JsonFilterRemedy {
                filter: f.filter.name(),
                states: f.filter.n_states(),
                passes_without_precalibration: f.report.headline_pass(),
                report: json_sensor(&f.report, info),
            })
            .collect(),
        filter: {
            let mut f = JsonFilter::new(&info.tuning, &crate::mc::variant::unestimated(&r.sds(), r.filter));
            f.accel_bias_psd = f.accel_bias_psd.map(clean);
            f.gyro_bias_psd = f.gyro_bias_psd.map(clean);
            f
        },
    }
}

/// The JSON report (pretty, one trailing newline).
pub struct Json;

/// The YAML report: the JSON report's structs.
pub struct Yaml;

impl Renderer for Json {
    fn render(&self, v: &CheckView) -> Result<String> {
        let text = serde_json::to_string_pretty(&json_report(v.reports, v.info))
            .map_err(|e| Error::new("<stdout>", e.to_string()))?;
        Ok(format!("{text}\n"))
    }
}

impl Renderer for Yaml {
    fn render(&self, v: &CheckView) -> Result<String> {
        serde_saphyr::to_string(&json_report(v.reports, v.info)).map_err(|e| Error::new("<stdout>", e.to_string()))
    }
}
