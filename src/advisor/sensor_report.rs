//! A sensor's (or array's) answer as a value: its verdicts on every
//! profile, the advice, the verdict at typical values of what its
//! datasheet leaves out, the third remedy; what the reports render
//! (`advisor::evaluate` works it out).

use super::judge::Judgement;
use super::plan::PlanStep;
use super::search::Advice;
use crate::datasheet::{Datasheet, Missing};
use crate::mc::point::ErrorSds;

/// How much of the advice to work out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// Verdicts, limits, the combined plan and the smallest array.
    Full,
    /// Verdicts only (`--no-advice`): no searches.
    VerdictsOnly,
}

/// The verdict at the unfavourable end of what a datasheet leaves out:
/// every missing figure at its grade's typical value.
#[derive(Clone, Debug)]
pub struct TypicalOutcome {
    pub results: Vec<(String, Judgement)>,
    /// When the favourable assumption passes and the typical one fails
    /// with its own tuning: each missing figure at the largest common step
    /// (in log space, from favourable towards typical) that still passes
    /// every profile; the verdict is "pass only if" they are at most these
    /// (SI), or, where a retuning passes at typical values, "without that
    /// retuning, pass only if".
    pub pass_only_if: Option<Vec<(Missing, f64)>>,
    /// How the "pass only if" figures were confirmed at other seeds.
    pub pass_only_if_confirmation: Option<super::remedy::Confirmation>,
    /// Where their pass/fail edge lies (95 %), as the common step from
    /// favourable (0) towards typical (1): each figure left out at
    /// `sheet.missing_at(m, t)` for t in this interval.
    pub pass_only_if_edge: Option<(f64, f64)>,
    /// The smallest array that passes every profile with the missing
    /// figures at their typical values (set by [`evaluate_sizes`]), and
    /// how it was confirmed.
    pub array_needed: Option<u32>,
    pub array_confirmation: Option<super::remedy::Confirmation>,
    /// The interval (95 %, sensors) in which the smallest passing size
    /// lies at the report's seed ([`super::search::checked_array_needed_with_edge`]).
    pub array_edge: Option<(f64, f64)>,
    /// Where no size is offered but one passes at the report's seed: that
    /// size, and the last confirmation that failed on the way to the
    /// largest ([`super::search::ArraySearch::Unconfirmed`]).
    pub array_unconfirmed: Option<(u32, Option<super::remedy::Confirmation>)>,
    /// Where it fails at typical values: the combined pre-calibration plan
    /// that passes there (as [`SensorReport::plan`], with its worst score
    /// and confirmation), so a designer who cannot measure the figures
    /// left out knows what calibrating instead would take.
    pub plan: Option<Vec<PlanStep>>,
    pub plan_score: Option<f64>,
    /// Its 95 % interval: that of the profile scoring it.
    pub plan_interval: Option<(f64, f64)>,
    /// Where the plan's pass/fail edge lies along its line, as multipliers
    /// of its targets (95 %, method.md §5 "Edges").
    pub plan_edge: Option<(f64, f64)>,
    pub plan_confirmation: Option<super::retune::Confirmation>,
    /// Where its own tuning fails at typical values: the filter retuned as
    /// for a worse sensor, as for the figures as given (the first remedy),
    /// with the same tuning judged at the figures as given.
    pub retuning: Option<TypicalRetuning>,
}

/// A retuning found at typical values, and whether the one tuning also
/// passes at the figures as given: a designer who does not know the
/// figures left out tunes the filter once, for both.
#[derive(Clone, Debug)]
pub struct TypicalRetuning {
    pub retuning: super::retune::Retuning,
    /// The figures as given (those left out at their favourable values)
    /// judged with the retuned filter, per profile (seed of the report).
    pub at_given: Vec<(String, Judgement)>,
    /// Those confirmed at the other seeds (None where they fail first).
    pub given_confirmation: Option<super::retune::Confirmation>,
}

impl TypicalRetuning {
    /// The retuning passes at typical values and at the figures as given,
    /// both confirmed at the other seeds.
    pub fn covers_both(&self) -> bool {
        self.retuning.pass()
            && self.at_given.iter().all(|(_, j)| j.pass)
            && self
                .given_confirmation
                .as_ref()
                .is_some_and(super::retune::Confirmation::holds)
    }
}

impl TypicalOutcome {
    /// Passes at typical values with the designer's tuning of those SDs.
    pub fn pass(&self) -> bool {
        self.results.iter().all(|(_, j)| j.pass)
    }

    /// Passes at typical values with its own tuning, or with one retuning
    /// that passes both there and at the figures as given.
    pub fn headline_pass(&self) -> bool {
        self.pass() || self.retuning.as_ref().is_some_and(TypicalRetuning::covers_both)
    }
}

/// One richer filter's answer for a sensor.
#[derive(Clone, Debug)]
pub struct FilterRemedy {
    pub filter: crate::sim::kf_terms::FilterVariant,
    /// The sensor (at the same array size) judged and advised with it:
    /// its verdicts, limits, plan and smallest array.
    pub report: SensorReport,
}

/// One sensor (or array) judged on every profile asked for.
#[derive(Clone, Debug)]
pub struct SensorReport {
    pub sheet: Datasheet,
    pub array: u32,
    pub results: Vec<(String, Judgement)>,
    pub advice: Vec<Advice>,
    /// The smallest array of this sensor that passes every profile (the
    /// same for every size asked; see [`evaluate_sizes`]), and how it was
    /// confirmed at other seeds.
    pub array_needed: Option<u32>,
    pub array_confirmation: Option<super::remedy::Confirmation>,
    /// The interval (95 %, sensors) in which the smallest passing size
    /// lies at the report's seed ([`super::search::checked_array_needed_with_edge`]).
    pub array_edge: Option<(f64, f64)>,
    /// Where no size is offered but one passes at the report's seed: that
    /// size, and the last confirmation that failed on the way to the
    /// largest ([`super::search::ArraySearch::Unconfirmed`]).
    pub array_unconfirmed: Option<(u32, Option<super::remedy::Confirmation>)>,
    /// For a failing sensor no single calibratable parameter rescues: the
    /// combined pre-calibration plan (None when noise alone fails it, or
    /// when calibrating one parameter suffices).
    pub plan: Option<Vec<PlanStep>>,
    /// The worst score over every profile at the plan's point (at most
    /// [`super::plan::PLAN_SCORE`]; lower where confirmation deepened it;
    /// the (at most five) negligible reductions dropped).
    pub plan_score: Option<f64>,
    /// Its 95 % interval: that of the profile scoring it.
    pub plan_interval: Option<(f64, f64)>,
    /// Where its pass/fail edge lies along the plan's line, as multipliers
    /// of its targets (95 %, method.md §5 "Edges").
    pub plan_edge: Option<(f64, f64)>,
    /// How the plan was confirmed at other seeds.
    pub plan_confirmation: Option<super::retune::Confirmation>,
    /// For a datasheet that leaves figures out (and is not tactical grade):
    /// the verdict at typical values for its grade.
    pub typical: Option<TypicalOutcome>,
    /// For a sensor the designer's tuning fails: the filter retuned as for
    /// a worse sensor that passes, where that rescues it (the first remedy:
    /// it costs no hardware), or the best one tried.
    pub retuning: Option<super::retune::Retuning>,
    /// The filter the verdicts and advice were made with.
    pub filter: crate::sim::kf_terms::FilterVariant,
    /// For a sensor that fails: the third remedy, the sensor judged and
    /// advised with each richer filter asked for, smallest first
    /// ([`super::filters::filter_remedies`]; empty where none was asked).
    pub filters: Vec<FilterRemedy>,
}

impl SensorReport {
    /// The SDs judged: the datasheet's, divided for the array.
    pub fn sds(&self) -> ErrorSds {
        self.sheet.sds.array(self.array)
    }

    /// The SDs judged at typical values of the figures left out (those
    /// as given where nothing is left out), divided for the array.
    pub fn typical_sds(&self) -> ErrorSds {
        self.sheet.typical_sds().unwrap_or(self.sheet.sds).array(self.array)
    }

    /// Passes every profile with the designer's tuning of its own SDs.
    pub fn pass(&self) -> bool {
        self.results.iter().all(|(_, j)| j.pass)
    }

    /// The headline verdict: a pass with its own tuning, or with the
    /// filter retuned as for a worse sensor that passes (confirmed at other
    /// seeds). A better sensor never fails where a worse one passes only
    /// through this (method.md §5 "Retuning").
    pub fn headline_pass(&self) -> bool {
        self.pass() || self.retuning.as_ref().is_some_and(|t| t.pass())
    }

    /// The verdict with its own tuning in one word: a pass on every
    /// profile; undecided where no profile fails for sure but some verdict
    /// is undecided at the most runs allowed; else a fail.
    pub fn own_decision(&self) -> crate::mc::sequential::Decision {
        use crate::mc::sequential::Decision;
        if self.pass() {
            Decision::Pass
        } else if self.results.iter().all(|(_, j)| j.pass || j.undecided) {
            Decision::Undecided
        } else {
            Decision::Fail
        }
    }

    /// Undecided with its own tuning and no retuning passes: the headline
    /// says UNDECIDED (exit status 5).
    pub fn undecided(&self) -> bool {
        !self.headline_pass() && self.own_decision() == crate::mc::sequential::Decision::Undecided
    }

    /// The smallest richer filter asked for that passes the sensor
    /// without any pre-calibration (its headline verdict), if one does.
    pub fn passing_filter(&self) -> Option<&FilterRemedy> {
        self.filters.iter().find(|f| f.report.headline_pass())
    }
}
