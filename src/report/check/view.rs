//! The view model of a check report: every cell and sentence the text
//! formats print, made once from the advisor's reports (values in the
//! units the datasheet wrote, rounded as printed, verdicts with their
//! qualifiers), unwrapped; the renderers only lay it out. The reports
//! themselves stay reachable for the JSON and YAML renderer, which
//! writes numbers, not text.

use super::RunInfo;
use super::lines::*;
use super::notes::*;
use super::written::*;
use crate::advisor::{Judgement, Method, SensorReport};
use crate::fmt::g;

/// One report format: lays out a view built once for every format.
pub trait Renderer {
    /// The report's text, as written to standard output.
    fn render(&self, view: &CheckView) -> crate::error::Result<String>;
}

/// A whole report.
pub struct CheckView<'a> {
    pub reports: &'a [SensorReport],
    pub info: &'a RunInfo,
    /// How the verdicts were made, then the tables that answered: one
    /// paragraph each.
    pub header: Vec<String>,
    /// Whether any sensor has figures left out (the results table then
    /// has a column for their typical values).
    pub any_typical: bool,
    /// The results table: a row per sensor, array and profile.
    pub results: Vec<ResultRow>,
    pub sensors: Vec<SensorView>,
    /// What a verdict does not say.
    pub caveats: &'static str,
}

/// The results table's columns, then the one of the verdict at typical
/// values (where [`CheckView::any_typical`]).
pub const RESULT_COLUMNS: [&str; 8] = [
    "sensor",
    "array",
    "profile",
    "verdict",
    "score (95 %)",
    "runs",
    "diverged runs",
    "limiting state",
];
pub const TYPICAL_COLUMN: &str = "at typical values of the figures left out";

/// One row of the results table.
pub struct ResultRow {
    pub sensor: String,
    pub array: String,
    pub profile: String,
    pub verdict: String,
    pub score: String,
    /// The runs behind the verdict.
    pub runs: String,
    /// Runs diverged ("unknown (table answer)" for a table answer).
    pub diverged: String,
    pub state: String,
    /// The verdict at typical values of the figures left out (where
    /// [`CheckView::any_typical`]).
    pub typical: Option<String>,
}

/// A table of rows under an introduction (the advice, a plan).
pub struct TableView<const N: usize> {
    pub intro: String,
    pub header: [String; N],
    pub rows: Vec<[String; N]>,
}

/// One sensor at one array size.
pub struct SensorView {
    /// "NAME (array of N)".
    pub title: String,
    pub headline: String,
    pub source: String,
    /// Which of the two verdicts the headline is, where they differ.
    pub headline_basis: Option<String>,
    /// The '±' convention of the figures, then their rows (field, 1 sigma
    /// as used, given or assumed).
    pub figures_intro: String,
    pub figures: Vec<[String; 3]>,
    /// The array's averaging, said once (arrays only).
    pub array_note: Option<String>,
    pub retuning: Vec<String>,
    /// "passes only if" figures and how each is measured; whether they
    /// are the alternative to a retuning.
    pub only_if: Vec<String>,
    pub only_if_how: Vec<&'static str>,
    pub only_if_without_retuning: bool,
    /// Per parameter: words, current, limit or margin, advice, binding
    /// profile (the terminal leaves the last out).
    pub advice: Option<TableView<5>>,
    /// The combined plan: parameter, current, target, how.
    pub plan: Option<TableView<4>>,
    /// Why the limiting state can be one the plan leaves alone.
    pub limiting_state: Option<String>,
    pub no_plan: Option<String>,
    pub array_line: Option<String>,
    /// The third remedy: per richer filter asked for, its verdict, what
    /// it still needs pre-calibrated, its smallest array.
    pub filters: Option<TableView<4>>,
    pub typical_plan: Option<TableView<4>>,
    pub no_typical_plan: Option<String>,
    pub confirmation: Option<String>,
    pub assumptions: Vec<String>,
    /// The `simulate` command of each result.
    pub reruns: Vec<String>,
}

impl ResultRow {
    /// Its cells in [`RESULT_COLUMNS`]' order (the typical one apart).
    pub fn cells(&self) -> [&str; 8] {
        [
            &self.sensor,
            &self.array,
            &self.profile,
            &self.verdict,
            &self.score,
            &self.runs,
            &self.diverged,
            &self.state,
        ]
    }
}

impl<'a> CheckView<'a> {
    pub fn new(reports: &'a [SensorReport], info: &'a RunInfo) -> CheckView<'a> {
        let mut header = info.lines();
        header.extend(info.tables.iter().map(|t| format!("boundary table {t}")));
        let any_typical = reports.iter().any(|r| r.typical.is_some());
        let diverged_cell = |j: &Judgement| {
            if j.method == Method::Table {
                "unknown (table answer)".to_string()
            } else {
                format!("{} of {}", j.diverged_runs, j.runs)
            }
        };
        let results = reports
            .iter()
            .flat_map(|r| {
                r.results.iter().enumerate().map(move |(i, (p, j))| ResultRow {
                    sensor: r.sheet.name.clone(),
                    array: r.array.to_string(),
                    profile: p.clone(),
                    verdict: row_verdict(r, i, j),
                    score: score_cell(j),
                    runs: runs_cell(j),
                    diverged: diverged_cell(j),
                    state: state_cell(j),
                    typical: any_typical.then(|| typical_cell(r, i)),
                })
            })
            .collect();
        CheckView {
            reports,
            info,
            header,
            any_typical,
            results,
            sensors: reports.iter().map(|r| SensorView::new(r, info)).collect(),
            caveats: CAVEATS,
        }
    }
}

impl SensorView {
    fn new(r: &SensorReport, info: &RunInfo) -> SensorView {
        let plan_table = |intro: String, plan: &[crate::advisor::PlanStep], at_typical: bool| TableView {
            intro,
            header: [
                "parameter".to_string(),
                current_header(r),
                "target".into(),
                "how".into(),
            ],
            rows: plan_rows(plan, r, at_typical),
        };
        let only_if_how = r
            .typical
            .as_ref()
            .and_then(|t| t.pass_only_if.as_ref())
            .map(|e| e.iter().map(|(m, _)| measure_how(m.field())).collect())
            .unwrap_or_default();
        let sigma = r.sheet.sigma;
        SensorView {
            title: format!("{} (array of {})", r.sheet.name, r.array),
            headline: headline(r),
            source: r.sheet.source.clone(),
            headline_basis: headline_basis(r),
            figures_intro: format!(
                "Figures as read (1 sigma; a '±' figure is {} SD{}; noise densities are RMS, not divided):",
                g(sigma),
                if sigma == 1.0 { "" } else { "s" }
            ),
            figures: figure_rows(r),
            array_note: (r.array > 1).then(|| {
                format!(
                    "Array of {}: every SD and noise root-PSD of the averaged output is a sensor's / sqrt({}); the figures above, limits and targets are per sensor.",
                    r.array, r.array
                )
            }),
            retuning: retuning_lines(r, info),
            only_if: pass_only_if_lines(r),
            only_if_how,
            only_if_without_retuning: retuned_at_typical(r),
            advice: (!r.advice.is_empty()).then(|| TableView {
                intro: String::new(),
                header: [
                    "parameter".to_string(),
                    current_header(r),
                    limit_header(r).to_string(),
                    "advice".to_string(),
                    "binding profile".to_string(),
                ],
                rows: r
                    .advice
                    .iter()
                    .map(|a| {
                        let (c, l, how) = advice_text(a, r);
                        [a.parameter.words().to_string(), c, l, how, binding_profile(a, r)]
                    })
                    .collect(),
            }),
            plan: r.plan.as_ref().map(|p| plan_table(plan_intro(r), p, false)),
            limiting_state: r.plan.as_ref().and_then(|_| limiting_state_note(r)),
            no_plan: no_plan_line(r),
            array_line: array_line(r, info),
            filters: super::filters::filters_table(r).map(|(intro, rows)| TableView {
                intro,
                header: super::filters::FILTERS_HEADER.map(String::from),
                rows,
            }),
            typical_plan: typical_plan(r).map(|(intro, p)| plan_table(intro, p, true)),
            no_typical_plan: no_typical_plan_line(r),
            confirmation: confirmation_line(r, info),
            assumptions: assumptions_lines(r, &info.tuning),
            reruns: r
                .results
                .iter()
                .map(|(p, j)| {
                    crate::report::point::simulate_command(
                        &info.motion_arg(p),
                        &r.sds(),
                        j.runs,
                        info.seed,
                        &info.tuning,
                        r.filter,
                    )
                })
                .collect(),
        }
    }
}
