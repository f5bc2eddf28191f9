//! The cells and sentences every text report prints: verdicts with their
//! qualifiers, the headline and what it rests on, the "passes only if"
//! figures, advice and plan rows, retuning, array and confirmation lines,
//! the assumptions and the caveats.

use super::RunInfo;
use super::written::*;
use crate::advisor::{Advice, Cap, Judgement, PLAN_SCORE, PlanStep, Scope, SensorReport};
use crate::datasheet::MAX_ARRAY;
use crate::fmt::{g, g3};
use crate::fmt::{sig2, sig2_down, sig3};
use crate::mc::score::state_words;
use crate::report::{score_text, verdict};

/// The score with its 95 % interval, or "diverged ...".
pub(super) fn score_cell(j: &Judgement) -> String {
    match (j.diverged_runs, j.interval) {
        (0, Some(i)) => format!("{} {}", g3(j.score), interval_text(i)),
        (0, None) => g3(j.score),
        (d, _) => score_text(j.score, d),
    }
}

/// An interval, compactly: "(1.67-2.17)".
pub(super) fn interval_text((lo, hi): (f64, f64)) -> String {
    format!("({}-{})", g3(lo), g3(hi))
}

/// The runs behind a verdict: "32", "800", "100 (table)" (the table's per
/// grid point).
pub(super) fn runs_cell(j: &Judgement) -> String {
    match j.method {
        crate::advisor::Method::Table => format!("{} (table)", j.runs),
        crate::advisor::Method::MonteCarlo => j.runs.to_string(),
    }
}

pub(super) fn verdict_cell(j: &Judgement) -> String {
    qualified(j, false)
}

/// The verdict with its qualifiers: marginal, and (`assumed`) a pass that
/// rests on figures the datasheet leaves out.
pub(super) fn qualified(j: &Judgement, assumed: bool) -> String {
    let mut q = Vec::new();
    if j.undecided {
        q.push("at the most runs allowed");
    } else if j.marginal() {
        q.push("marginal");
    }
    if assumed && j.pass {
        q.push("at assumed figures");
    }
    let v = j.decision().name().to_uppercase();
    if q.is_empty() {
        v
    } else {
        format!("{v} ({})", q.join("; "))
    }
}

/// The results table's verdict of result `i` (`j`): with the sensor's own
/// tuning, and where a retuning is the headline, that verdict beside it,
/// so that no row reads FAIL where the headline passes without saying
/// why (the table comes before the headline).
pub(super) fn row_verdict(r: &SensorReport, i: usize, j: &Judgement) -> String {
    let own = qualified(j, r.typical.is_some());
    match r.retuning.as_ref().filter(|t| !r.pass() && t.pass()) {
        Some(t) => {
            let retuned = t
                .results
                .get(i)
                .map_or(String::new(), |(_, rj)| format!(", {}", score_cell(rj)));
            format!("{own} with its own tuning; headline PASS retuned{retuned}")
        }
        None => own,
    }
}

/// The verdict of result `i` with the missing figures at typical values.
pub(super) fn typical_cell(r: &SensorReport, i: usize) -> String {
    r.typical.as_ref().map_or("-".into(), |tp| {
        let (_, tj) = &tp.results[i];
        let retuned = tp
            .retuning
            .as_ref()
            .filter(|x| x.retuning.pass())
            .and_then(|x| x.retuning.results.get(i))
            .map_or(String::new(), |(_, j)| {
                format!("; retuned {} {}", verdict_cell(j), score_cell(j))
            });
        format!(
            "{} {} ({} grade){retuned}",
            verdict_cell(tj),
            score_cell(tj),
            r.sheet.grade.name()
        )
    })
}

pub(super) fn state_cell(j: &Judgement) -> String {
    format!("{} ({})", state_words(j.worst_state), j.worst_state)
}

/// The sensor's overall verdict in words, with what it rests on.
pub(super) fn headline(r: &SensorReport) -> String {
    if !r.pass() && r.headline_pass() {
        let scores = r
            .retuning
            .as_ref()
            .map(|t| {
                t.results
                    .iter()
                    .map(|(p, j)| format!("{p} {}", score_cell(j)))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default();
        return format!(
            "PASS with the filter retuned as for a worse sensor ({scores}; see below); {} with the filter tuned for its own SDs",
            r.own_decision().name().to_uppercase()
        );
    }
    if r.undecided() {
        let scores = r
            .results
            .iter()
            .filter(|(_, j)| j.undecided)
            .map(|(p, j)| format!("{p} at {} runs: score {}", j.runs, score_cell(j)))
            .collect::<Vec<_>>()
            .join("; ");
        return format!("UNDECIDED ({scores}): the score's interval still holds 2; more --max-runs may decide it");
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
pub(super) fn typical_scores(t: &crate::advisor::TypicalOutcome) -> String {
    let part = |pass: bool| {
        t.results
            .iter()
            .filter(|(_, j)| j.pass == pass)
            .map(|(p, j)| format!("{p} {}", score_cell(j)))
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
pub(super) fn retuned_at_typical(r: &SensorReport) -> bool {
    r.typical.as_ref().is_some_and(|t| !t.pass() && t.headline_pass())
}

/// "pass only if" lines: each missing figure's largest passing value.
pub(super) fn pass_only_if_lines(r: &SensorReport) -> Vec<String> {
    let Some(t) = &r.typical else { return Vec::new() };
    let Some(edge) = &t.pass_only_if else {
        return Vec::new();
    };
    // A figure in its unit (g-sensitivity in deg/h/g below 0.01 deg/s/g,
    // the rest in %), rounded by `round`.
    let figure = |field: &str, v: f64, round: fn(f64) -> f64| {
        if field.ends_with("g_sensitivity") {
            let dps_g = v / crate::units::display::DEG_PER_S_PER_G;
            if dps_g < 0.01 {
                (round(dps_g * 3600.0), "deg/h/g")
            } else {
                (round(dps_g), "deg/s/g")
            }
        } else {
            (round(v * 100.0), "%")
        }
    };
    edge.iter()
        .map(|(m, v)| {
            let (x, unit) = figure(m.field(), *v, sig2_down);
            let interval = t.pass_only_if_edge.map_or(String::new(), |(lo, hi)| {
                let (a, _) = figure(m.field(), r.sheet.missing_at(m, lo), sig3);
                let (b, _) = figure(m.field(), r.sheet.missing_at(m, hi), sig3);
                format!(" (edge {}-{}, 95 %)", g(a), g(b))
            });
            format!(
                "{} at most {} {unit}{interval} (assumed {}; typical {} {})",
                m.field(),
                g(x),
                m.favourable_text(),
                r.sheet.grade.name(),
                m.typical_text()
            )
        })
        .collect()
}

/// The profile that binds a limit, for the report's column.
pub(super) fn binding_profile(a: &Advice, r: &SensorReport) -> String {
    match (&a.binding_profile, a.limit, r.results.len()) {
        (Some(p), _, 1) => p.clone(),
        (Some(p), _, _) => format!("{p} (the first to fail past it)"),
        (None, Some(_), _) => "none reached (the search stopped first)".into(),
        (None, None, _) => "-".into(),
    }
}

/// Where a limit's pass/fail edge lies, compactly: " (edge 2.1-2.6, 95 %)"
/// in the limit's unit as written, per sensor; empty where unknown.
pub(super) fn edge_text(a: &Advice, r: &SensorReport) -> String {
    if let (None, Some(why)) = (a.edge, a.edge_note) {
        return format!(" (edge not found: {why})");
    }
    a.edge.map_or(String::new(), |(lo, hi)| {
        let (lo, _) = as_written(a.parameter, per_sensor(lo, r.array), &r.sheet);
        let (hi, _) = as_written(a.parameter, per_sensor(hi, r.array), &r.sheet);
        format!(" (edge {}-{}, 95 %)", g(sig3(lo)), g(sig3(hi)))
    })
}

/// An array size's edge as every report shows it: rounded outwards to
/// whole sensors, at least one.
pub(super) fn array_edge_shown((lo, hi): (f64, f64)) -> (f64, f64) {
    (lo.floor().max(1.0), hi.ceil())
}

/// Where the smallest passing array size lies: " (edge 160-230, 95 %)".
pub(super) fn array_edge_text(edge: Option<(f64, f64)>) -> String {
    edge.map(array_edge_shown)
        .map_or(String::new(), |(lo, hi)| format!(" (edge {lo}-{hi}, 95 %)"))
}

pub(super) fn advice_text(a: &Advice, r: &SensorReport) -> (String, String, String) {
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
        (Some(l), Some(_)) if a.unsure => (
            current,
            format!("about {} (the table is unsure)", limit_text(a.parameter, per_sensor(l, r.array), sheet)),
            "not advised from the table alone: it is unsure at this value or the next; --mode auto settles it by a Monte Carlo".into(),
        ),
        (Some(l), Some(_)) if r.pass() => {
            let k = shown_ratio(l);
            (
                current,
                format!(
                    "{}{}{}",
                    if a.capped.is_some() { ">= " } else { "" },
                    limit_text(a.parameter, per_sensor(l, r.array), sheet),
                    edge_text(a, r)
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
            format!(
                "{}{}",
                limit_text(a.parameter, per_sensor(l, r.array), sheet),
                edge_text(a, r)
            ),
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

/// What a plan step asks of the user.
pub(super) fn plan_how(s: &PlanStep) -> String {
    if s.factor > 1.0 + 1e-9 {
        format!("reduce {}x: {}", g(sig2(s.factor)), s.parameter.how())
    } else {
        "no pre-calibration needed".into()
    }
}

/// A plan's worst score with its interval: "1.45 (1.31-1.59)".
pub(super) fn plan_score_text(score: Option<f64>, interval: Option<(f64, f64)>) -> String {
    match (score, interval) {
        (Some(s), Some(i)) => format!("{} {}", g3(s), interval_text(i)),
        (Some(s), None) => g3(s),
        (None, _) => "-".into(),
    }
}

pub(super) fn plan_intro(r: &SensorReport) -> String {
    format!(
        "No single parameter suffices; a combined pre-calibration that passes with margin (worst score {}, at most {PLAN_SCORE}, targets per sensor):",
        plan_score_text(r.plan_score, r.plan_interval)
    )
}

/// The plan at typical values of the figures left out, where the sensor
/// fails there: (its introduction, the plan).
pub(super) fn typical_plan(r: &SensorReport) -> Option<(String, &[PlanStep])> {
    let t = r.typical.as_ref().filter(|t| !t.headline_pass())?;
    let plan = t.plan.as_ref()?;
    if same_targets(plan, r.plan.as_deref()) {
        return None;
    }
    Some((
        format!(
            "At typical {} values of the figures left out it fails; a combined pre-calibration that passes there with margin (worst score {}, at most {PLAN_SCORE}, targets per sensor):",
            r.sheet.grade.name(),
            plan_score_text(t.plan_score, t.plan_interval)
        ),
        plan,
    ))
}

/// A plan's rows: parameter, current value (1 sigma; a figure left out
/// marked assumed, or typical for the plan at typical values), target,
/// how.
pub(super) fn plan_rows(plan: &[PlanStep], r: &SensorReport, at_typical: bool) -> Vec<[String; 4]> {
    let edge = if at_typical {
        r.typical.as_ref().and_then(|t| t.plan_edge)
    } else {
        r.plan_edge
    };
    plan.iter()
        .map(|s| {
            let v = per_sensor(s.current, r.array);
            let current = match assumed_mark(s.parameter, &r.sheet, "typical").filter(|_| at_typical) {
                Some(mark) => format!("{} {mark}", current_text(s.parameter, v, &r.sheet)),
                None => current_cell(s.parameter, v, r),
            };
            let target = match edge.filter(|_| s.factor > 1.0 + 1e-9) {
                Some((lo, hi)) => {
                    let w = |m: f64| as_written(s.parameter, per_sensor(s.target * m, r.array), &r.sheet).0;
                    format!(
                        "{} (edge {}-{}, 95 %)",
                        target_text(s, r),
                        g(sig3(w(lo))),
                        g(sig3(w(hi)))
                    )
                }
                None => target_text(s, r),
            };
            [s.parameter.words().to_string(), current, target, plan_how(s)]
        })
        .collect()
}

/// Whether two plans ask the same reductions (the same targets).
pub(super) fn same_targets(a: &[PlanStep], b: Option<&[PlanStep]>) -> bool {
    // A step's target as printed, None where it asks for nothing.
    let asked = |s: &PlanStep| (s.parameter, (s.factor > 1.0 + 1e-9).then(|| sig2_down(s.target)));
    b.is_some_and(|b| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| asked(x) == asked(y)))
}

/// Where the plan at typical values was searched but none holds, or is
/// the plan at the figures as given.
pub(super) fn no_typical_plan_line(r: &SensorReport) -> Option<String> {
    let t = r.typical.as_ref().filter(|t| !t.headline_pass())?;
    if t.plan.as_ref().is_some_and(|p| same_targets(p, r.plan.as_deref())) {
        return Some(format!(
            "At typical {} values of the figures left out the same combined pre-calibration passes too (worst score {}).",
            r.sheet.grade.name(),
            plan_score_text(t.plan_score, t.plan_interval)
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

/// Why no array is offered: none up to the largest passes, or one passes
/// at the report's seed but no size up to the largest holds at the
/// confirmation seeds (`unconfirmed`).
pub(super) fn no_array_text(unconfirmed: Option<&(u32, Option<crate::advisor::Confirmation>)>) -> String {
    match unconfirmed {
        None => format!("no array up to {MAX_ARRAY} sensors passes"),
        Some((n, last)) => format!(
            "an array of {n} passes at the report's seed, but no array up to {MAX_ARRAY} holds at the other seeds{}: none is offered",
            last.as_ref()
                .map_or(String::new(), |c| format!(" (the last tried {})", c.text()))
        ),
    }
}

pub(super) fn array_line(r: &SensorReport, info: &RunInfo) -> Option<String> {
    if info.scope == Scope::VerdictsOnly {
        return None;
    }
    let typical = r.typical.as_ref().filter(|t| !t.headline_pass()).map(|t| {
        let grade = r.sheet.grade.name();
        match t.array_needed {
            Some(n) => format!(
                "at typical {grade} values of the figures left out, an array of {n} would pass{}",
                array_edge_text(t.array_edge)
            ),
            None => format!(
                "at typical {grade} values of the figures left out, {}",
                no_array_text(t.array_unconfirmed.as_ref())
            ),
        }
    });
    match (r.pass(), typical) {
        (true, None) => None,
        (true, Some(t)) => Some(format!("{}{}.", t[..1].to_uppercase(), &t[1..])),
        (false, t) => Some(format!(
            "{}{}.",
            match r.array_needed {
                Some(n) => format!(
                    "An array of {n} such sensors (averaged) would pass{}",
                    array_edge_text(r.array_edge)
                ),
                None => {
                    let t = no_array_text(r.array_unconfirmed.as_ref());
                    format!("{}{}", t[..1].to_uppercase(), &t[1..])
                }
            },
            t.map_or(String::new(), |t| format!("; {t}"))
        )),
    }
}
/// `text` wrapped at `width` columns, continuation lines indented by
/// `indent` (Markdown reads them as one paragraph or list item).
pub(super) fn wrap(text: &str, width: usize, indent: &str) -> String {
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
