//! What a Monte Carlo verdict depends on, as the key the judge remembers
//! it by (and the result cache stores it under).

use crate::mc::point::{BiasPsdTuning, ErrorSds};
use crate::mc::sequential::Schedule;
use crate::sim::kf_terms::FilterVariant;

/// The memo key of [`MonteCarloJudge`]: the point's bits and everything
/// else a verdict depends on (runs, seed, tuning), so a judge copied with
/// another seed cannot answer from the first one's memory.
pub type PointKey = (String, [u64; 33]);

pub(super) fn point_key(
    profile: &str,
    s: &ErrorSds,
    tuning: &BiasPsdTuning,
    schedule: &Schedule,
    seed: u64,
    filter: FilterVariant,
) -> PointKey {
    let f = s.figures();
    let tail = [
        tuning.time,
        tuning.accel.unwrap_or(-1.0),
        tuning.gyro.unwrap_or(-1.0),
        f64::from(tuning.rule as u8),
        tuning.tune_accel_bias.map_or(-1.0, |v| v.x),
        tuning.tune_accel_bias.map_or(-1.0, |v| v.y),
        tuning.tune_accel_bias.map_or(-1.0, |v| v.z),
        tuning.tune_gyro_bias.map_or(-1.0, |v| v.x),
        tuning.tune_gyro_bias.map_or(-1.0, |v| v.y),
        tuning.tune_gyro_bias.map_or(-1.0, |v| v.z),
        tuning.sigma_floor[0],
        tuning.sigma_floor[1],
        f64::from(u8::from(tuning.extra_walk)),
        schedule.runs as f64,
        f64::from(u8::from(schedule.early)),
        schedule.max_runs as f64,
        f64::from_bits(seed),
        filter.n_states() as f64,
    ];
    let mut v = [0u64; 33];
    for (k, x) in f.iter().chain(&tail).enumerate() {
        v[k] = x.to_bits();
    }
    (profile.to_string(), v)
}
