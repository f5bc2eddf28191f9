//! What to pre-calibrate and by how much: the largest passing value of one
//! parameter with the others unchanged (log-space bisection to 10 %), the
//! smallest array that passes, and the combined plan when no single
//! parameter suffices (method.md §4, §5).

use super::judge::Judge;
pub use crate::mc::parameter::Parameter;
use crate::mc::point::ErrorSds;

impl Parameter {
    /// How a user reduces it (method.md §5), cheapest first.
    pub fn how(self) -> &'static str {
        match self {
            Parameter::GyroBias => {
                "static test: the IMU lying still observes the gyro biases (the easiest pre-calibration)"
            }
            Parameter::AccelBias => {
                "six static orientations of a cuboid case: accelerometer biases (and scale factors)"
            }
            Parameter::AccelHigherOrder => {
                "six static orientations of a cuboid case: accelerometer scale factors; cross-axis needs a fixture with known alignment"
            }
            Parameter::GyroGSensitivity => {
                "six static orientations (or a tilt test) observe the gyro's g-dependent bias: a rate offset proportional to specific force"
            }
            Parameter::GyroHigherOrder => {
                "rotations about given axes in a given order, or a rate table: gyro scale factors and cross-coupling"
            }
            Parameter::GyroNoise => {
                "noise cannot be calibrated out: choose a quieter gyro or average an array of sensors"
            }
            Parameter::AccelNoise => {
                "noise cannot be calibrated out: choose a quieter accelerometer or average an array of sensors"
            }
        }
    }

    /// Relative cost of the remedy (lower is cheaper).
    pub fn cost(self) -> u8 {
        match self {
            Parameter::GyroBias => 0,
            Parameter::AccelBias => 1,
            Parameter::AccelHigherOrder => 2,
            Parameter::GyroGSensitivity => 3,
            Parameter::GyroHigherOrder => 4,
            Parameter::GyroNoise | Parameter::AccelNoise => 9,
        }
    }
}

pub use super::remedy::{MAX_TIGHTEN, RESOLUTION, Tighten, Verdicts, checked, edge_on_verdicts, hold, verdicts_pass};

/// How far down a limit is sought (factor 1e-4 of the current value).
/// Engineering choice (interface.md, `limit` null): a sensor 10,000x better in one figure is no
/// remedy to offer.
pub const MIN_FACTOR: f64 = 1e-4;
/// How far up a margin is sought (factor 1e3).
/// Engineering choice (interface.md, `capped`): a margin beyond 1000x is reported as a lower bound.
pub const MAX_MARGIN: f64 = 1e3;
pub use crate::mc::point::MAX_ARRAY;

/// Passes on every profile (a search step's answer)?
pub fn passes_all(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds) -> bool {
    super::remedy::on_every_profile(judge, profiles, &mut |p| judge.search(p, sds).pass)
}

/// [`limit_factor`] of a failing sensor, its answer checked by the judge's
/// verdicts: a limit they do not pass at is searched again on them (a
/// remedy the report offers must hold as the report judges). A passing
/// sensor's margins are the search's ([`limit_factor`] itself).
pub fn checked_limit_factor(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds, param: Parameter) -> Option<f64> {
    checked(
        judge,
        profiles,
        &|j, _| limit_factor(j, profiles, sds, param, false),
        &|k| param.scaled(sds, *k),
        false,
    )
}

/// [`array_needed`], its answer checked by the judge's verdicts (a size
/// they do not pass is searched again on them), then confirmed at other
/// seeds, grown by [`RESOLUTION`] until it holds ([`hold`]); the size and
/// how it was confirmed.
pub fn checked_array_needed(
    judge: &dyn Judge,
    profiles: &[String],
    sds: &ErrorSds,
    known: &[(u32, bool)],
) -> Option<(u32, super::remedy::Confirmation)> {
    checked_array_needed_with_edge(judge, profiles, sds, known).held()
}

/// What the array search found: a size that holds at the confirmation
/// seeds, or one the verdicts pass at the report's seed that no size up
/// to [`MAX_ARRAY`] held at them (not offered, but not "none passes"
/// either), or no size the verdicts pass.
#[derive(Clone, Debug, PartialEq)]
pub enum ArraySearch {
    /// The size, how it was confirmed, and the interval (95 %, sensors)
    /// in which the pass/fail edge of the report's seed lies.
    Held(u32, super::remedy::Confirmation, Option<super::remedy::Edge>),
    /// The least size the verdicts pass at the report's seed, and the
    /// last confirmation that failed on the way up to [`MAX_ARRAY`].
    Unconfirmed(u32, Option<super::remedy::Confirmation>),
    /// No size up to [`MAX_ARRAY`] passes the verdicts.
    NonePasses,
}

impl ArraySearch {
    /// The size offered and its confirmation (held only).
    pub fn held(&self) -> Option<(u32, super::remedy::Confirmation)> {
        match self {
            ArraySearch::Held(n, c, _) => Some((*n, c.clone())),
            _ => None,
        }
    }
}

/// [`checked_array_needed`], with the interval (95 %, sensors) in which the
/// pass/fail edge of the report's seed lies: from the least size on the
/// ladder the verdicts pass and the next rung down
/// ([`super::remedy::edge_interval`]; None at one sensor, or where a run
/// diverged there).
pub fn checked_array_needed_with_edge(
    judge: &dyn Judge,
    profiles: &[String],
    sds: &ErrorSds,
    known: &[(u32, bool)],
) -> ArraySearch {
    // On best guesses first; where they find no size, or one the verdicts
    // fail, on the verdicts themselves (the table's best guess can fail
    // every size where the Monte Carlo passes: the ICM-20948 at typical
    // values).
    let Some(n) = checked(
        judge,
        profiles,
        &|j, _| array_needed(j, profiles, sds, known),
        &|n| sds.array(*n),
        true,
    ) else {
        return ArraySearch::NonePasses;
    };
    // Grown until it holds, by the steps of a tightening (10 %, growing
    // after the fourth: a factor of about 100 in MAX_TIGHTEN steps), the
    // largest size tried last: a size is "none" only where the largest
    // fails too.
    let tighten = Tighten::default();
    let grow = |k: f64| {
        let max = f64::from(MAX_ARRAY);
        let last = tighten.last_step_next();
        (k < max).then(|| {
            let next = (k * k / tighten.next(k)).ceil().max(k + 1.0).min(max);
            if last { max } else { next }
        })
    };
    // The least size the verdicts pass near the search's (10 % steps down).
    let at = |k: f64| sds.array(k.round().max(1.0) as u32);
    let Some(n) = edge_on_verdicts(judge, profiles, f64::from(n), &at, 1.0, false) else {
        return ArraySearch::NonePasses;
    };
    let n = n.round().max(1.0);
    // The rung below, as a distinct size.
    let below = (n / RESOLUTION).round().min(n - 1.0);
    let edge = (below >= 1.0)
        .then(|| super::remedy::edge_interval(judge, profiles, n, below, &at))
        .flatten();
    match hold(judge, profiles, n, &at, &grow) {
        Ok((k, c)) => ArraySearch::Held(k.round() as u32, c, edge),
        Err(last) => ArraySearch::Unconfirmed(n as u32, last),
    }
}

/// Why a margin search stopped short: the multiplier it reached is a
/// lower bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cap {
    /// [`MAX_MARGIN`]: the search goes no further.
    SearchLimit,
    /// The boundary table's edge (`--mode fresh` searches past it).
    TableEdge,
    /// [`Parameter::physical_max`]: beyond it the figure makes no sense
    /// for an IMU (an accelerometer bias over 1 g), so no margin is
    /// claimed past it.
    PhysicalLimit,
}

impl Cap {
    pub fn name(self) -> &'static str {
        match self {
            Cap::SearchLimit => "search limit",
            Cap::TableEdge => "table edge",
            Cap::PhysicalLimit => "physical limit",
        }
    }
}

/// How far up a margin search of `param` at `sds` goes: [`MAX_MARGIN`], or
/// less where the judge answers searches only up to a bound on some
/// profile (the table's edge) or the parameter would pass its physical
/// limit, and which of them binds.
pub fn margin_ceiling(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds, param: Parameter) -> (f64, Cap) {
    margin_ceiling_of(judge, profiles, sds, param, 1)
}

/// [`margin_ceiling`] of an array of `array` sensors (`sds` averaged):
/// the physical limit is each sensor's.
pub fn margin_ceiling_of(
    judge: &dyn Judge,
    profiles: &[String],
    sds: &ErrorSds,
    param: Parameter,
    array: u32,
) -> (f64, Cap) {
    profiles
        .iter()
        .filter_map(|p| judge.search_ceiling(p, sds, param).map(|c| (c, Cap::TableEdge)))
        .fold(physical_ceiling(sds, param, array), |(k, cap), (c, why)| {
            if c < k { (c, why) } else { (k, cap) }
        })
}

/// [`MAX_MARGIN`], or less where the parameter would pass its physical
/// limit first: a sensor's, so for an array of `array` averaged (`sds`,
/// each figure a sensor's / sqrt(array)) the limit of each sensor in it
/// (a margin of 8 g of bias per sensor in an array of 64 is none a sensor
/// can have, though its average would be 1 g).
fn physical_ceiling(sds: &ErrorSds, param: Parameter, array: u32) -> (f64, Cap) {
    let now = param.value(sds) * f64::from(array.max(1)).sqrt();
    match (now > 0.0).then(|| (param.physical_max() / now).max(1.0)) {
        Some(c) if c < MAX_MARGIN => (c, Cap::PhysicalLimit),
        _ => (MAX_MARGIN, Cap::SearchLimit),
    }
}

/// The largest multiplier k of `param` (others unchanged) for which the
/// point passes every profile in `profiles`, to [`RESOLUTION`]: below 1 for
/// a failing point (None if even [`MIN_FACTOR`] fails), above 1 for a
/// passing one (capped at [`margin_ceiling`]: a result equal to it is a
/// lower bound).
pub fn limit_factor(
    judge: &dyn Judge,
    profiles: &[String],
    sds: &ErrorSds,
    param: Parameter,
    passes_now: bool,
) -> Option<f64> {
    limit_factor_of(judge, profiles, sds, param, passes_now, 1)
}

/// [`limit_factor`] of an array of `array` sensors (`sds` averaged): a
/// margin stops at each sensor's physical limit ([`margin_ceiling_of`]).
pub fn limit_factor_of(
    judge: &dyn Judge,
    profiles: &[String],
    sds: &ErrorSds,
    param: Parameter,
    passes_now: bool,
    array: u32,
) -> Option<f64> {
    let ok = |k: f64| passes_all(judge, profiles, &param.scaled(sds, k));
    let (mut lo, mut hi) = if passes_now {
        // Grow until it fails, or reaches the ceiling passing.
        let (ceiling, _) = margin_ceiling_of(judge, profiles, sds, param, array);
        let mut k: f64 = 1.0;
        loop {
            let next = (k * 10.0).min(ceiling);
            if next <= k {
                return Some(k);
            }
            if !ok(next) {
                break (k, next);
            }
            if next == ceiling {
                return Some(ceiling);
            }
            k = next;
        }
    } else {
        // Shrink until it passes.
        let mut k = 1.0;
        loop {
            let next = k / 10.0;
            if next < MIN_FACTOR {
                return None;
            }
            if ok(next) {
                break (next, k);
            }
            k = next;
        }
    };
    while hi / lo > RESOLUTION {
        let mid = (lo * hi).sqrt();
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

/// The smallest array size in [1, [`MAX_ARRAY`]] whose averaged SDs pass
/// every profile in `profiles` (None if none does), whatever sizes were
/// asked (interface.md: `array_needed`). `sds` are the single-triad SDs;
/// `known` holds sizes already judged on those profiles (size, passes),
/// which the search reuses instead of simulating again.
///
/// Sizes are bracketed by factors of 4 from 1 and the bracket bisected to
/// one sensor. The answer is the edge found: every size the search tried
/// above it passed (method.md §5; a smaller size that happens to pass below
/// a failing one is no size a user can rely on).
pub fn array_needed(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds, known: &[(u32, bool)]) -> Option<u32> {
    let mut seen: std::collections::BTreeMap<u32, bool> = known.iter().copied().collect();
    let mut ok = |n: u32| {
        *seen
            .entry(n)
            .or_insert_with(|| passes_all(judge, profiles, &sds.array(n)))
    };
    let mut lo = 0; // size 0: "fails"
    let mut hi = 1;
    let bracketed = loop {
        if ok(hi) {
            break true;
        }
        lo = hi;
        if hi == MAX_ARRAY {
            break false;
        }
        hi = (hi * 4).min(MAX_ARRAY);
    };
    if bracketed {
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if ok(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }
    // The edge the bracket and bisection found: every size tried above it
    // passed. `known` only spares simulations; it never is the answer.
    bracketed.then_some(hi)
}

/// One line of advice.
#[derive(Clone, Debug, PartialEq)]
pub struct Advice {
    pub parameter: Parameter,
    /// Current value and limit in the parameter's display unit; `limit`
    /// None when reducing this parameter alone (to 1e-4 of it) does not pass.
    pub current: f64,
    pub limit: Option<f64>,
    /// current / limit (> 1: reduce by this factor; < 1: margin).
    pub factor: Option<f64>,
    /// Whether the limit is a lower bound (margin search capped), and
    /// where it stopped.
    pub capped: Option<Cap>,
    /// For a higher-order limit of a failing sensor: which of its errors
    /// binds ("scale factor", "cross-axis" or both), so the right fixture
    /// is asked for.
    pub binding: Option<&'static str>,
    /// The profile that binds the limit: the one scoring worst a
    /// resolution step past it (None: no limit, or the search stopped at
    /// its ceiling before any profile turned).
    pub binding_profile: Option<String>,
    /// How the limit or margin was confirmed at other seeds (None: no
    /// limit to confirm).
    pub confirmation: Option<super::remedy::Confirmation>,
    /// The interval (95 %, display unit) in which the pass/fail edge of
    /// the report's seed lies ([`super::remedy::edge_interval`]); the
    /// `limit` that holds may lie below it (confirmed at other seeds,
    /// tightened where it did not hold). None: no edge found (no limit, a
    /// margin at its ceiling, a diverged run beside the edge).
    pub edge: Option<(f64, f64)>,
    /// Why a limit or margin found carries no edge (a diverged run at the
    /// next rung, ...): said in the report.
    pub edge_note: Option<&'static str>,
    /// `--mode table` only: the table is unsure at the limit or the rung
    /// past it, so the limit is not offered as advice (`--mode auto`
    /// settles it by a Monte Carlo).
    pub unsure: bool,
}

/// Which of a higher-order parameter's two errors binds at its limit
/// (multiplier `k`): each is put back to its datasheet value in turn with
/// the other at the limit; the one that then fails binds.
pub fn binding_component(
    judge: &dyn Judge,
    profiles: &[String],
    sds: &ErrorSds,
    param: Parameter,
    k: f64,
) -> Option<&'static str> {
    // The (scale factor, cross-axis) pair of a higher-order parameter.
    fn pair(s: &mut ErrorSds, p: Parameter) -> Option<(&mut f64, &mut f64)> {
        match p {
            Parameter::AccelHigherOrder => Some((&mut s.accel_ho.scale_factor, &mut s.accel_ho.cross_axis)),
            Parameter::GyroHigherOrder => Some((&mut s.gyro_ho.scale_factor, &mut s.gyro_ho.cross_axis)),
            _ => None,
        }
    }
    let (sf0, cross0) = pair(&mut sds.clone(), param).map(|(a, b)| (*a, *b))?;
    let at = param.scaled(sds, k);
    let (mut sf_back, mut cross_back) = (at, at);
    *pair(&mut sf_back, param)?.0 = sf0;
    *pair(&mut cross_back, param)?.1 = cross0;
    let sf_binds = !passes_all(judge, profiles, &sf_back);
    let cross_binds = !passes_all(judge, profiles, &cross_back);
    match (sf_binds, cross_binds) {
        (true, false) => Some("scale factor"),
        (false, true) => Some("cross-axis"),
        _ => Some("scale factor and cross-axis"),
    }
}

/// Advice for every parameter: limits for a failing sensor (ordered: those
/// that suffice alone first, cheapest remedy first), margins for a passing
/// one.
pub fn advise(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds, passes_now: bool) -> Vec<Advice> {
    advise_array(judge, profiles, sds, passes_now, 1)
}

/// [`advise`] for an array of `array` sensors (`sds` averaged): margins
/// stop at each sensor's physical limit.
pub fn advise_array(
    judge: &dyn Judge,
    profiles: &[String],
    sds: &ErrorSds,
    passes_now: bool,
    array: u32,
) -> Vec<Advice> {
    let mut out: Vec<Advice> = Parameter::ALL
        .iter()
        .map(|&p| {
            super::judge::enter(judge, super::cost::Phase::Limit(p, passes_now));
            let (_, to_display) = p.unit();
            let current = p.value(sds) * to_display;
            let found = if passes_now {
                limit_factor_of(judge, profiles, sds, p, true, array)
            } else {
                checked_limit_factor(judge, profiles, sds, p)
            };
            let (ceiling, cap) = verdict_ceiling(judge, profiles, sds, p, array);
            // The verdicts' edge on the ladder: a limit up to the sensor as
            // it is, a margin up to its ceiling.
            let top = if passes_now { ceiling } else { 1.0 };
            let found = found.and_then(|k| edge_on_verdicts(judge, profiles, k, &|k| p.scaled(sds, k), top, true));
            // A passing sensor's margin is at least the sensor itself: its
            // verdict, grown where it straddled 2, passes; a search step's
            // (not grown) may not, and then the margin is none (1x).
            let found = found.map(|k| if passes_now { k.max(1.0) } else { k });
            // Confirmed at other seeds, tightened a step at a time until it
            // holds: a limit down to the search's least, a margin down to
            // the sensor as it is (1x).
            let tighten = Tighten::default();
            let held = found.and_then(|k| {
                hold(judge, profiles, k, &|k| p.scaled(sds, k), &|k| {
                    let next = tighten.next(k);
                    if passes_now {
                        (k > 1.0).then_some(next.max(1.0))
                    } else {
                        (next >= MIN_FACTOR).then_some(next)
                    }
                })
                .ok()
            });
            let k = held.as_ref().map(|(k, _)| *k);
            // Where the edge lies, for a limit or margin offered: between
            // the rung found and the next, the next no further than the
            // value measured beyond it (the sensor as it is for a limit,
            // the ceiling for a margin).
            let found = found.filter(|_| k.is_some());
            let edge_found = found.filter(|&k| !(passes_now && k >= ceiling)).map(|k| {
                super::remedy::edge_interval_why(judge, profiles, k, (k * RESOLUTION).min(top), &|k| p.scaled(sds, k))
            });
            let edge = edge_found.and_then(Result::ok).map(|e| e.scaled(current));
            // A margin whose verdicts pass up to the ceiling has its edge
            // beyond it (the margin offered may be tightened below it).
            let beyond = found.filter(|&k| passes_now && k >= ceiling).map(|_| match cap {
                Cap::PhysicalLimit => "the verdicts pass up to the physical limit: the edge lies beyond it",
                Cap::TableEdge => "the table passes up to its edge: the edge lies beyond it",
                Cap::SearchLimit => "the verdicts pass up to the search limit (1000x): the edge lies beyond it",
            });
            let edge_note = edge_found.and_then(Result::err).or(beyond);
            let capped = (passes_now && k == Some(ceiling)).then_some(cap);
            // With the table alone (`--mode table`): a limit at which, or
            // one rung past which, the table is unsure is no advice to
            // give as found (a Monte Carlo may find none there).
            let unsure = judge.fresh().is_none()
                && k.is_some_and(|k| {
                    let rungs: &[f64] = if capped.is_some() { &[k] } else { &[k, k * RESOLUTION] };
                    rungs.iter().any(|&x| {
                        let at = p.scaled(sds, x);
                        profiles.iter().any(|pr| judge.judge(pr, &at).table_marginal)
                    })
                });
            let binding_profile = k.filter(|_| capped.is_none()).and_then(|k| {
                let past = p.scaled(sds, k * RESOLUTION);
                profiles
                    .iter()
                    .map(|pr| (pr, judge.judge(pr, &past).score))
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(pr, _)| pr.clone())
            });
            Advice {
                parameter: p,
                current,
                limit: k.map(|k| current * k),
                factor: k.map(|k| 1.0 / k),
                capped,
                binding_profile,
                confirmation: held.map(|(_, c)| c),
                edge,
                edge_note,
                unsure,
                binding: match k {
                    Some(k) if !passes_now => binding_component(judge, profiles, sds, p, k),
                    _ => None,
                },
            }
        })
        .collect();
    out.sort_by_key(|a| (a.limit.is_none(), a.parameter.cost()));
    out
}

/// The ceiling of a margin searched on the verdicts: [`margin_ceiling`]
/// without the table's edge where a Monte Carlo answers past it.
pub fn verdict_ceiling(
    judge: &dyn Judge,
    profiles: &[String],
    sds: &ErrorSds,
    param: Parameter,
    array: u32,
) -> (f64, Cap) {
    match judge.fresh() {
        None => margin_ceiling_of(judge, profiles, sds, param, array),
        Some(_) => physical_ceiling(sds, param, array),
    }
}

/// The worst score over `profiles` at `sds`: infinite as soon as one
/// fails (diverged runs included; the other profiles are not simulated).
pub fn worst_score(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds) -> f64 {
    let mut worst: f64 = 0.0;
    let all_pass = super::remedy::on_every_profile(judge, profiles, &mut |p| {
        let j = judge.search(p, sds);
        worst = worst.max(j.score);
        j.pass
    });
    if all_pass { worst } else { f64::INFINITY }
}

/// Whether every profile passes at `sds` with a score of at most `limit`
/// (`worst_score(..) <= limit`, the profiles after the first above it not
/// simulated).
pub fn all_at_most(judge: &dyn Judge, profiles: &[String], sds: &ErrorSds, limit: f64) -> bool {
    super::remedy::on_every_profile(judge, profiles, &mut |p| {
        let j = judge.search(p, sds);
        j.pass && j.score <= limit
    })
}

#[cfg(test)]
mod tests {
    use super::{Cap, Parameter, physical_ceiling};
    use crate::mc::point::{ErrorSds, Level};
    use crate::sim::earth::G_0;

    #[test]
    fn an_arrays_margin_stops_at_each_sensors_physical_limit_not_its_averages() {
        // 20 mg of accelerometer bias per sensor, 64 averaged: 2.5 mg.
        let one = ErrorSds::from_levels(20e-3 * G_0, 1e-4, 1e-4, 1e-5, Level::Tactical, Level::Tactical);
        let avg = one.array(64);
        // Each sensor may reach 1 g: 50x its 20 mg (not 400x the average's
        // 2.5 mg, which would be 8 g a sensor).
        let (k, cap) = physical_ceiling(&avg, Parameter::AccelBias, 64);
        assert!((k - 50.0).abs() < 1e-9 && cap == Cap::PhysicalLimit, "{k} {cap:?}");
        let (k, _) = physical_ceiling(&one, Parameter::AccelBias, 1);
        assert!((k - 50.0).abs() < 1e-9, "{k}");
        // Far below the limit the search's own 1000x binds.
        let (k, cap) = physical_ceiling(&avg, Parameter::GyroBias, 64);
        assert!(k == super::MAX_MARGIN && cap == Cap::SearchLimit, "{k} {cap:?}");
    }
}
