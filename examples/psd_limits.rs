//! The table of published gyro-bias limits in docs/guide.md ("Filter
//! tuning"): the largest passing gyro-bias SD (deg/h) at tactical
//! higher-order errors, 100 ug/rtHz and 0.01 deg/rth, with an
//! accelerometer bias of 1 and 100 mg, on each profile, for seeds 1, 2 and
//! 3, by log-space bisection to 5 % (100 runs), under the designer's rule,
//! the study's rule and Groves' demo PSDs held fixed; and each as a ratio
//! to the study's published limit (car 2705 / 9337, quadcopter 3684 /
//! 12430 deg/h).
//!
//!     cargo run --release --example psd_limits
use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
use imucheck::motion::builtin;

const G_0: f64 = 9.80665;
const DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;

/// The largest passing gyro bias (deg/h) by bisection in log space from
/// the bracket [lo, hi] (deg/h), to a ratio of 1.05.
fn limit(prep: &PreparedProfile, tuning: BiasPsdTuning, seed: u64, accel_mg: f64) -> f64 {
    let pass = |g: f64| {
        let sds = ErrorSds::from_levels(
            accel_mg * 1e-3 * G_0,
            g * DEG_H,
            100e-6 * G_0,
            0.01 * DEG_H * 60.0,
            Level::Tactical,
            Level::Tactical,
        );
        run_point(
            prep,
            &PointSpec {
                sds,
                tuning,
                runs: 100,
                seed,
                filter: imucheck::sim::kf_terms::FilterVariant::Basic,
            },
        )
        .pass
    };
    let (mut lo, mut hi) = (300.0, 100_000.0);
    assert!(pass(lo), "the bracket's foot passes");
    if pass(hi) {
        return hi;
    }
    while hi / lo > 1.05 {
        let mid = (lo * hi).sqrt();
        if pass(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

fn main() {
    let t0 = std::time::Instant::now();
    let tunings = [
        ("designer (default)", BiasPsdTuning::default()),
        ("study", BiasPsdTuning::study()),
        ("fixed demo PSDs", BiasPsdTuning::demo()),
    ];
    println!(
        "| profile | accel bias | published | {} |",
        tunings
            .map(|(n, _)| format!("{n}: seeds 1 / 2 / 3 (x published)"))
            .join(" | ")
    );
    println!("|---|---|---|---|---|---|");
    for (name, published) in [("car", [2705.0, 9337.0]), ("quadcopter", [3684.0, 12430.0])] {
        let prep = PreparedProfile::new(name, &builtin::builtin(name).unwrap().render()).unwrap();
        for (accel_mg, published) in [1.0, 100.0].into_iter().zip(published) {
            let cells: Vec<String> = tunings
                .iter()
                .map(|(_, tuning)| {
                    let l: Vec<f64> = (1..=3).map(|seed| limit(&prep, *tuning, seed, accel_mg)).collect();
                    let ratio = |x: f64| x / published;
                    let (rmin, rmax) = l
                        .iter()
                        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(ratio(x)), b.max(ratio(x))));
                    format!(
                        "{} ({rmin:.2}-{rmax:.2}x)",
                        l.iter().map(|x| format!("{x:.0}")).collect::<Vec<_>>().join(" / ")
                    )
                })
                .collect();
            println!("| {name} | {accel_mg} mg | {published} | {} |", cells.join(" | "));
        }
    }
    eprintln!("{:.1} s", t0.elapsed().as_secs_f64());
}
