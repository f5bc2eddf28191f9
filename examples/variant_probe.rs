//! The richer filters against the basic one where
//! only scale factors err (cross-coupling and g-dependence zero), medium to
//! very high, at 1 mg and gyro biases of 10, 100, 1000 deg/h, 40 runs, both
//! profiles; each variant's score on the 15 basic states and its time.
//! `cargo run --release --example variant_probe`.

use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
use imucheck::sim::earth::{DEG_TO_RAD, G_0};
use imucheck::sim::kf_terms::FilterVariant;

fn main() {
    for name in ["car", "quadcopter"] {
        let prep = PreparedProfile::new(name, &imucheck::motion::builtin::builtin(name).unwrap().render()).unwrap();
        for level in [Level::Medium, Level::High, Level::VeryHigh] {
            for gb in [10.0, 100.0, 1000.0] {
                let mut sds = ErrorSds::from_levels(
                    1e-3 * G_0,
                    gb * DEG_TO_RAD / 3600.0,
                    100e-6 * G_0,
                    0.01 * DEG_TO_RAD / 60.0,
                    level,
                    level,
                );
                sds.accel_ho.cross_axis = 0.0;
                sds.gyro_ho.cross_axis = 0.0;
                sds.gyro_ho.g_sensitivity = 0.0;
                let spec = PointSpec {
                    sds,
                    tuning: BiasPsdTuning::default(),
                    runs: 40,
                    seed: 1,
                    filter: imucheck::sim::kf_terms::FilterVariant::Basic,
                };
                let line: Vec<String> = FilterVariant::ALL
                    .iter()
                    .map(|&v| {
                        let t = std::time::Instant::now();
                        let r = run_point(&prep, &PointSpec { filter: v, ..spec });
                        format!(
                            "{} {:.2}{} ({:.2}s)",
                            v.name(),
                            r.score,
                            if r.diverged_runs > 0 { "D" } else { "" },
                            t.elapsed().as_secs_f64()
                        )
                    })
                    .collect();
                println!("{name} {level:?} gb {gb}: {}", line.join(" | "));
            }
        }
    }
}
