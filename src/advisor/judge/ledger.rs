//! A judge that keeps a record of every answer it passes on: what the
//! searches saw, rung by rung, for the review report's figures (score
//! against a figure along the ladder actually measured). It only
//! delegates, so a check judged through it gives the same verdicts and
//! remedies bit for bit.

use super::record::{Asked, Entry, Record, Rung, keep};
use super::{Judge, Judgement, MonteCarloJudge};
use crate::mc::parameter::Parameter;
use crate::mc::point::ErrorSds;
use crate::sim::kf_terms::FilterVariant;

/// The recording judge over `inner`.
pub struct Ledger<'a> {
    inner: &'a dyn Judge,
    record: Record,
}

impl<'a> Ledger<'a> {
    /// A ledger writing to `record` (give the same record to the Monte
    /// Carlo judge under `inner` to see the searches that ask it directly).
    pub fn new(inner: &'a dyn Judge, record: Record) -> Self {
        Ledger { inner, record }
    }

    fn keep(&self, profile: &str, sds: &ErrorSds, asked: Asked, judgement: &Judgement) {
        keep(Some(&self.record), profile, sds, asked, judgement);
    }

    /// Every answer given so far, in order.
    pub fn entries(&self) -> Vec<Entry> {
        self.record.lock().map(|e| e.clone()).unwrap_or_default()
    }
}

/// The rungs along `param` through `through`: the answers at points
/// that differ from it in `param` alone (every other figure equal to
/// 1 part in 1e9), by profile and multiplier, each point's most
/// settled answer (a verdict grown over a verdict over a search
/// step's), ordered by profile then multiplier.
pub fn ladder(entries: &[Entry], through: &ErrorSds, param: Parameter) -> Vec<Rung> {
    let at = param.value(through);
    if at <= 0.0 {
        return Vec::new();
    }
    let mut rungs: Vec<Rung> = Vec::new();
    for e in entries {
        let k = param.value(&e.sds) / at;
        if !(k.is_finite() && k > 0.0 && same_figures(&param.scaled(through, k), &e.sds)) {
            continue;
        }
        match rungs
            .iter_mut()
            .find(|r| r.profile == e.profile && (r.k / k - 1.0).abs() < 1e-9)
        {
            Some(r) if r.asked < e.asked => {
                r.asked = e.asked;
                r.judgement = e.judgement.clone();
            }
            Some(_) => {}
            None => rungs.push(Rung {
                profile: e.profile.clone(),
                k,
                asked: e.asked,
                judgement: e.judgement.clone(),
            }),
        }
    }
    rungs.sort_by(|a, b| a.profile.cmp(&b.profile).then(a.k.total_cmp(&b.k)));
    rungs
}

/// Whether two points have the same 15 figures, to 1 part in 1e9 (a
/// multiplier applied and divided out again).
fn same_figures(a: &ErrorSds, b: &ErrorSds) -> bool {
    a.figures()
        .iter()
        .zip(b.figures())
        .all(|(x, y)| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()))
}

impl Judge for Ledger<'_> {
    fn profiles(&self) -> Vec<String> {
        self.inner.profiles()
    }

    fn judge(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        let j = self.inner.judge(profile, sds);
        self.keep(profile, sds, Asked::Verdict, &j);
        j
    }

    fn decide(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        let j = self.inner.decide(profile, sds);
        self.keep(profile, sds, Asked::Decided, &j);
        j
    }

    fn search(&self, profile: &str, sds: &ErrorSds) -> Judgement {
        let j = self.inner.search(profile, sds);
        self.keep(profile, sds, Asked::Search, &j);
        j
    }

    fn search_ceiling(&self, profile: &str, sds: &ErrorSds, param: Parameter) -> Option<f64> {
        self.inner.search_ceiling(profile, sds, param)
    }

    fn fresh(&self) -> Option<&MonteCarloJudge> {
        self.inner.fresh()
    }

    fn filter(&self) -> FilterVariant {
        self.inner.filter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A judge whose score is the gyro bias in deg/h over 10 (pass at
    /// most 20 deg/h), the same on every profile.
    struct Linear;

    impl Judge for Linear {
        fn profiles(&self) -> Vec<String> {
            vec!["car".into(), "quadcopter".into()]
        }
        fn judge(&self, _profile: &str, sds: &ErrorSds) -> Judgement {
            let score = sds.gyro_bias.max() / crate::units::display::DEG_PER_H / 10.0;
            Judgement {
                pass: score <= 2.0,
                score,
                runs: 100,
                ..Default::default()
            }
        }
    }

    #[test]
    fn the_ladder_is_the_points_on_one_parameter_each_once_with_its_most_settled_answer() {
        let base = ErrorSds::from_levels(
            1e-3 * 9.80665,
            40.0 * crate::units::display::DEG_PER_H,
            1e-4,
            1e-5,
            crate::mc::point::Level::Tactical,
            crate::mc::point::Level::Tactical,
        );
        let inner = Linear;
        let ledger = Ledger::new(&inner, Record::default());
        let p = Parameter::GyroBias;
        for k in [1.0, 0.5, 0.25, 0.5] {
            ledger.search("car", &p.scaled(&base, k));
        }
        ledger.judge("car", &p.scaled(&base, 0.5));
        // Off the ladder: another parameter changed too.
        ledger.judge("car", &Parameter::AccelBias.scaled(&p.scaled(&base, 0.5), 0.5));
        ledger.decide("quadcopter", &base);
        let rungs = ladder(&ledger.entries(), &base, p);
        let seen: Vec<(&str, f64, Asked)> = rungs.iter().map(|r| (r.profile.as_str(), r.k, r.asked)).collect();
        assert_eq!(
            seen,
            vec![
                ("car", 0.25, Asked::Search),
                ("car", 0.5, Asked::Verdict),
                ("car", 1.0, Asked::Search),
                ("quadcopter", 1.0, Asked::Decided),
            ]
        );
        // The answers are the inner judge's: 40 deg/h scores 4, half 2.
        assert!((rungs[1].judgement.score - 2.0).abs() < 1e-12);
        assert!((rungs[3].judgement.score - 4.0).abs() < 1e-12);
        assert!(
            ladder(&ledger.entries(), &base, Parameter::AccelBias)
                .iter()
                .all(|r| r.k == 1.0)
        );
    }
}
