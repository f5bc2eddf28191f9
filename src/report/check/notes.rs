//! The notes under a verdict: the assumptions (figures, tuning, the
//! datasheet's readings), the retuning that makes the headline, why the
//! limiting state can be one a plan leaves alone, which verdict the
//! headline is, plans that do not hold, how the remedies were confirmed,
//! and the caveats.

use super::RunInfo;
use super::lines::*;
use super::written::*;
use crate::advisor::{Judgement, Parameter, Scope, SensorReport};
use crate::fmt::g;
use crate::mc::point::BiasPsdTuning;
use crate::mc::score::state_words;
use crate::report::{psd_rule_text, psd_values_text};
use crate::units::display::{DEG_PER_H, MG};

pub(super) fn assumptions_lines(r: &SensorReport, tuning: &BiasPsdTuning) -> Vec<String> {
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
pub(super) fn verdict_depends(r: &SensorReport) -> bool {
    !r.sheet.assumptions.is_empty()
        && r.typical
            .as_ref()
            .is_some_and(|t| t.headline_pass() != r.headline_pass())
}

/// The retuning remedy in words (method.md §5 "Retuning"): what to tell
/// the filter, the values to put in it, what it costs, how it was
/// confirmed, and the command that re-runs it.
pub(super) fn retuning_lines(r: &SensorReport, info: &RunInfo) -> Vec<String> {
    let mut lines = match r.retuning.as_ref().filter(|t| t.pass()) {
        Some(t) => retuning_text(t, &r.sds(), info, r.filter),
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
        for (i, l) in retuning_text(&x.retuning, &typical, info, r.filter)
            .into_iter()
            .enumerate()
        {
            lines.push(if i == 0 {
                format!("at typical {grade} values of the figures left out (its own tuning fails there), {l}")
            } else {
                l
            });
        }
        let scores = x
            .at_given
            .iter()
            .map(|(p, j)| format!("{p} {}", score_cell(j)))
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
pub(super) fn retuning_text(
    t: &crate::advisor::Retuning,
    sds: &crate::mc::point::ErrorSds,
    info: &RunInfo,
    filter: crate::sim::kf_terms::FilterVariant,
) -> Vec<String> {
    let mg = |v: &nalgebra::Vector3<f64>| axes(&(v / MG), "mg");
    let dph = |v: &nalgebra::Vector3<f64>| axes(&(v / DEG_PER_H), "deg/h");
    let sds = *sds;
    let (p0_a, p0_g) = t.tuning.bias_sigmas(&sds);
    // The PSDs its 15 states get (a richer filter's on the errors it does
    // not estimate, `mc::variant::variant_tuning`).
    let psds = t.tuning.psds(&crate::mc::variant::unestimated(&sds, filter));
    let scores = |v: &[(String, Judgement)]| {
        v.iter()
            .map(|(p, j)| format!("{p} {}", score_cell(j)))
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
            worst(&with.accel_sigma) / MG,
            worst(&with.gyro_sigma) / DEG_PER_H,
            worst(&with.accel_rmse) / MG,
            worst(&with.gyro_rmse) / DEG_PER_H,
            worst(&without.accel_sigma) / MG,
            worst(&without.gyro_sigma) / DEG_PER_H,
            worst(&without.accel_rmse) / MG,
            worst(&without.gyro_rmse) / DEG_PER_H,
        ));
    }
    if let Some((p, j)) = t.results.first() {
        lines.push(format!(
            "re-run: {}",
            crate::report::point::simulate_command(&info.motion_arg(p), &sds, j.runs, info.seed, &t.tuning, filter)
        ));
    }
    lines
}

/// Why the limiting state can be one the plan leaves alone.
pub(super) fn limiting_state_note(r: &SensorReport) -> Option<String> {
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

/// docs/method.md §6, in brief, for a report a reviewer signs.
pub(super) const CAVEATS: &str = "What a verdict does not say (docs/method.md §6): the motions named above (by default the study's two, a car and a quadcopter, of 2-3 minutes each), with GNSS throughout (no outages); a basic 15-state filter; IMU errors constant over the run, Gaussian and independent, with no temperature effects or bias instability; a verdict is on the filter's consistency (its errors within its own uncertainty), not on an accuracy figure.";

/// Which of the two verdicts (the figures left out at favourable or at
/// typical values) the headline is, and why.
pub(super) fn headline_basis(r: &SensorReport) -> Option<String> {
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

/// Where a combined plan was searched but none holds at the confirmation
/// seeds: say so, and why (method.md §5 "Confirmation": no remedy is
/// offered that fails another seed).
pub(super) fn no_plan_line(r: &SensorReport) -> Option<String> {
    match (&r.plan, &r.plan_confirmation) {
        (None, Some(c)) => Some(format!(
            "No combined pre-calibration holds at other seeds (deepened to 1/100 of the datasheet's errors): the last tried {}",
            c.text()
        )),
        _ => None,
    }
}

/// How the remedies of a report were confirmed (method.md §5 "Confirmation"), one line.
pub(super) fn confirmation_line(r: &SensorReport, info: &RunInfo) -> Option<String> {
    if info.scope == Scope::VerdictsOnly {
        return None;
    }
    let all: Vec<&crate::advisor::Confirmation> = r
        .advice
        .iter()
        .filter_map(|a| a.confirmation.as_ref())
        .chain(r.plan_confirmation.as_ref().filter(|_| r.plan.is_some()))
        .chain(r.array_confirmation.as_ref())
        .chain(
            r.typical
                .iter()
                .filter(|t| t.plan.is_some())
                .filter_map(|t| t.plan_confirmation.as_ref()),
        )
        .chain(r.typical.iter().filter_map(|t| t.array_confirmation.as_ref()))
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
