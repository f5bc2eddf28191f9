//! The third remedy in words (docs/method.md §5 "A richer
//! filter"): per richer filter asked for, its verdict on the sensor as it
//! is, what it still needs pre-calibrated, and its smallest array.

use super::written::{limit_text, per_sensor, target_text};
use crate::advisor::{CALIBRATABLE, SensorReport};
use crate::fmt::g3;

/// A filter as reports name it: "sf (21 states)".
pub(super) fn filter_name(v: crate::sim::kf_terms::FilterVariant) -> String {
    format!("{} ({} states)", v.name(), v.n_states())
}

/// What a variant's report still asks to pre-calibrate: "none" where it
/// passes; else the single limits that rescue it ("gyro bias <= 0.5
/// deg/s", alternatives joined by "or"), else its combined plan, else that
/// none was found.
pub(super) fn still_needed(r: &SensorReport) -> String {
    if r.headline_pass() {
        return if r.pass() {
            "none".into()
        } else {
            "none (with the retuning its own report names)".into()
        };
    }
    let limits: Vec<String> = r
        .advice
        .iter()
        .filter(|a| CALIBRATABLE.contains(&a.parameter))
        .filter_map(|a| {
            let l = a.limit?;
            Some(format!(
                "{} <= {}",
                a.parameter.words(),
                limit_text(a.parameter, per_sensor(l, r.array), &r.sheet)
            ))
        })
        .collect();
    if !limits.is_empty() {
        return limits.join(", or ");
    }
    if let Some(plan) = &r.plan {
        let steps: Vec<String> = plan
            .iter()
            .filter(|s| s.factor > 1.0 + 1e-9)
            .map(|s| format!("{} to {}", s.parameter.words(), target_text(s, r)))
            .collect();
        return format!("all of: {}", steps.join(", "));
    }
    if r.advice.is_empty() {
        "not searched (--no-advice)".into()
    } else {
        "no single limit or combined plan found (an array may do)".into()
    }
}

/// A variant's headline in a word: PASS (retuned where only a retuning
/// passes it), FAIL or UNDECIDED.
fn headline_word(r: &SensorReport) -> &'static str {
    if r.pass() {
        "PASS"
    } else if r.headline_pass() {
        "PASS retuned"
    } else if r.undecided() {
        "UNDECIDED"
    } else {
        "FAIL"
    }
}

/// The columns of the third remedy's table.
pub(super) const FILTERS_HEADER: [&str; 4] = [
    "filter",
    "verdict, as the sensor is",
    "still to pre-calibrate (per sensor)",
    "smallest array",
];

/// The table of the third remedy, its introduction and rows under
/// [`FILTERS_HEADER`] (None where no richer filter was asked for this
/// sensor).
pub(super) fn filters_table(r: &SensorReport) -> Option<(String, Vec<[String; 4]>)> {
    if r.filters.is_empty() {
        return None;
    }
    let rows = r
        .filters
        .iter()
        .map(|f| {
            let v = &f.report;
            let scores: Vec<String> = v
                .results
                .iter()
                .map(|(p, j)| match j.diverged_runs {
                    0 => format!("{p} {}", g3(j.score)),
                    d => format!("{p} {d} of {} runs diverged", j.runs),
                })
                .collect();
            [
                filter_name(f.filter),
                format!("{} ({})", headline_word(v), scores.join(", ")),
                still_needed(v),
                match v.array_needed {
                    Some(n) => format!("{n}"),
                    None if v.advice.is_empty() => "-".into(),
                    None => format!("none up to {}", crate::mc::point::MAX_ARRAY),
                },
            ]
        })
        .collect();
    const PER_FILTER: &str = "Per filter, the sensor as it is: its verdict, what it still needs pre-calibrated and its smallest array (a fresh Monte Carlo, bias states scored as the observable combinations; docs/method.md §5 \"A richer filter\"):";
    // The smallest that passes with its own tuning, where the smallest
    // that passes needs a retuning.
    let own = r
        .passing_filter()
        .filter(|f| !f.report.pass())
        .and_then(|_| r.filters.iter().find(|f| f.report.pass()))
        .map_or(String::new(), |f| {
            format!(
                " (retuned; with its own tuning the {} filter passes it)",
                filter_name(f.filter)
            )
        });
    let intro = match r.passing_filter() {
        Some(f) => format!(
            "A richer filter (the third remedy): with the {} filter the sensor passes without any pre-calibration{own} (the smallest filter asked for that does). {PER_FILTER}",
            filter_name(f.filter)
        ),
        None => {
            format!("A richer filter (the third remedy): none asked for passes without pre-calibration. {PER_FILTER}")
        }
    };
    // Its own tuning fails; where a retuning rescues it, the two remedies
    // stand side by side.
    let intro = if r.headline_pass() {
        format!(
            "{intro} (A retuning of the {} filter passes it too: above.)",
            r.filter.name()
        )
    } else {
        intro
    };
    Some((intro, rows))
}
