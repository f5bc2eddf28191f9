//! The study's prediction that estimating the higher-order
//! errors does not raise the tolerable gyro bias at tactical higher-order
//! errors, but lets the richer filters pass with medium and high ones. For
//! each profile, higher-order level and filter variant: the gyro biases of
//! a doubling ladder (1 to 65,536 deg/h) that pass at 1 mg, 100 ug/rtHz,
//! 0.01 deg/rth, 100 runs, seed 1, the designer's tuning, on the 15 basic
//! states, under the verdict's criterion (a richer filter's bias states as
//! the observable combinations, docs/method.md §1) and, beside, per state.
//! Prints the largest passing bias and the ladder's pass pattern (P pass,
//! . fail) for each.
//! `cargo run --release --example variant_prediction > docs/variant-prediction.txt`

use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
use imucheck::sim::earth::{DEG_TO_RAD, G_0};
use imucheck::sim::kf_terms::FilterVariant;

fn main() {
    let ladder: Vec<f64> = (0..17).map(|i| 2f64.powi(i)).collect();
    println!(
        "# largest passing gyro bias (deg/h) at 1 mg, per variant; ladder 1, 2, 4, ... 65536 deg/h (P pass, . fail)"
    );
    println!(
        "# imucheck {}, 100 runs, seed 1, designer's tuning, on the 15 basic states: the verdict's criterion (each bias as the observable combination b + M f_mean) and, beside, the per-state one",
        env!("CARGO_PKG_VERSION")
    );
    let started = std::time::Instant::now();
    for name in ["car", "quadcopter"] {
        let prep = PreparedProfile::new(name, &imucheck::motion::builtin::builtin(name).unwrap().render()).unwrap();
        for level in Level::ALL {
            for v in FilterVariant::ALL {
                let verdicts: Vec<(bool, bool)> = ladder
                    .iter()
                    .map(|&gb| {
                        let sds = ErrorSds::from_levels(
                            1e-3 * G_0,
                            gb * DEG_TO_RAD / 3600.0,
                            100e-6 * G_0,
                            0.01 * DEG_TO_RAD / 60.0,
                            level,
                            level,
                        );
                        let spec = PointSpec {
                            sds,
                            tuning: BiasPsdTuning::default(),
                            runs: 100,
                            seed: 1,
                            filter: imucheck::sim::kf_terms::FilterVariant::Basic,
                        };
                        let r = run_point(&prep, &PointSpec { filter: v, ..spec });
                        // The per-state criterion: each bias alone (the
                        // basic filter's is its verdict).
                        let per_state = r.per_state.map_or(r.pass, |p| r.diverged_runs == 0 && p.score <= 2.0);
                        (r.pass, per_state)
                    })
                    .collect();
                let largest = |passes: &[bool]| {
                    ladder
                        .iter()
                        .zip(passes)
                        .filter(|(_, p)| **p)
                        .map(|(g, _)| *g)
                        .fold(None, |_, g| Some(g))
                        .map_or("none".to_string(), |g| format!("{g}"))
                };
                let pattern =
                    |passes: &[bool]| -> String { passes.iter().map(|&p| if p { 'P' } else { '.' }).collect() };
                let combined: Vec<bool> = verdicts.iter().map(|v| v.0).collect();
                let per_state: Vec<bool> = verdicts.iter().map(|v| v.1).collect();
                println!(
                    "{name:10} {:9} {:5} combination {:>6} {}  per-state {:>6} {}",
                    level.name(),
                    v.name(),
                    largest(&combined),
                    pattern(&combined),
                    largest(&per_state),
                    pattern(&per_state)
                );
            }
        }
    }
    eprintln!("{:.0} s", started.elapsed().as_secs_f64());
}
