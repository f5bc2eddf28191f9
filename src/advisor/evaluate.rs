//! A sensor (or array) judged on every profile, with its advice: the
//! advisor's answer as a value, rendered by the command line's reports.

use super::datasheet::Datasheet;
use super::judge::{Judge, Judgement};
use super::search::{Advice, PlanStep, advise, array_needed, combined_plan};
use crate::mc::point::ErrorSds;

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
    /// The SDs judged: the datasheet's, divided for the array.
    pub fn sds(&self) -> ErrorSds {
        self.sheet.sds.array(self.array)
    }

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
