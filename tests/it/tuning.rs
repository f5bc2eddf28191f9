//! A filter tuning that never punishes a better sensor
//! (docs/method.md §1 "Tuning", §5 "Retuning"). Closed forms (an error-free
//! IMU passes), the study's published effect under its own rule (the
//! low-bias corner, its figures 10-13), and the retuning remedy's
//! invariants.

use std::process::Output;

use imucheck::mc::montecarlo::{PointResult, PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::{AccelHigherOrder, BiasPsdTuning, ErrorSds, GyroHigherOrder, Level};
use nalgebra::Vector3;

const G_0: f64 = 9.80665;
const DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;

fn prep(name: &str) -> PreparedProfile {
    PreparedProfile::new(name, &imucheck::motion::builtin::builtin(name).unwrap().render()).unwrap()
}

fn point(prep: &PreparedProfile, sds: ErrorSds, tuning: BiasPsdTuning) -> PointResult {
    run_point(
        prep,
        &PointSpec {
            sds,
            tuning,
            runs: 100,
            seed: 1,
            filter: imucheck::sim::kf_terms::FilterVariant::Basic,
        },
    )
}

fn imucheck(args: &[&str]) -> Output {
    crate::imucheck().args(args).output().unwrap()
}

/// Every figure zero: no bias, noise, higher-order error or quantization.
fn perfect() -> ErrorSds {
    ErrorSds {
        accel_bias: Vector3::zeros(),
        gyro_bias: Vector3::zeros(),
        accel_noise: 0.0,
        gyro_noise: 0.0,
        accel_ho: AccelHigherOrder {
            scale_factor: 0.0,
            cross_axis: 0.0,
        },
        gyro_ho: GyroHigherOrder {
            scale_factor: 0.0,
            cross_axis: 0.0,
            g_sensitivity: 0.0,
        },
        accel_quant: 0.0,
        gyro_quant: 0.0,
    }
}

#[test]
fn a_perfect_sensor_and_zero_biases_pass_with_the_designers_rule() {
    // Closed form: an error-free IMU has nothing the filter could
    // mis-estimate, so its covariance must describe its (GNSS-driven)
    // errors. The study's rule gives its bias states P0 = 0 and no random
    // walk: a singular covariance, every run diverged.
    let zero_biases = ErrorSds {
        accel_bias: Vector3::zeros(),
        gyro_bias: Vector3::zeros(),
        ..ErrorSds::from_levels(
            0.0,
            0.0,
            100e-6 * G_0,
            0.01 * DEG_H * 60.0,
            Level::Tactical,
            Level::Tactical,
        )
    };
    for name in ["car", "quadcopter"] {
        let p = prep(name);
        for (what, sds) in [("perfect", perfect()), ("zero biases, tactical", zero_biases)] {
            let r = point(&p, sds, BiasPsdTuning::default());
            assert!(
                r.pass && r.diverged_runs == 0 && r.score < 1.5,
                "{name} {what}: score {} ({} diverged)",
                r.score,
                r.diverged_runs
            );
        }
        let study = point(&p, perfect(), BiasPsdTuning::study());
        assert_eq!(study.diverged_runs, 100, "{name}: the study's rule at zero SDs");
    }
}

#[test]
fn the_study_rule_keeps_its_low_bias_corner_and_the_designers_does_not() {
    // The study (figures 10, 11, 13): with its tuning, at larger
    // higher-order errors the low-bias corner fails. Car, medium
    // accelerometer and tactical gyro higher-order errors, 92.12 deg/h,
    // the least noises. Measured (seed 1): study 3.40 at 0.1 mg, 2.77 at
    // 1 mg, 1.23 at 10 mg; designer 1.23-1.04 at all three.
    let car = prep("car");
    let at = |mg: f64| {
        ErrorSds::from_levels(
            mg * 1e-3 * G_0,
            92.12 * DEG_H,
            100e-6 * G_0,
            0.01 * DEG_H * 60.0,
            Level::Medium,
            Level::Tactical,
        )
    };
    for (mg, study_passes) in [(0.1, false), (1.0, false), (10.0, true)] {
        let s = point(&car, at(mg), BiasPsdTuning::study());
        let d = point(&car, at(mg), BiasPsdTuning::default());
        assert_eq!(s.pass, study_passes, "study's rule at {mg} mg: {}", s.score);
        assert!(d.pass && d.score < 1.5, "designer's rule at {mg} mg: {}", d.score);
        // Far from the line: another seed would not turn these.
        let se = s.score_se.unwrap();
        assert!((s.score - 2.0).abs() > 3.0 * se, "{mg} mg: {} +- {se}", s.score);
    }
}

#[test]
fn simulate_takes_the_tuning_separately_from_the_truth() {
    let out = imucheck(&[
        "simulate",
        "--runs",
        "4",
        "--format",
        "json",
        "--accel-bias",
        "1 mg",
        "--gyro-bias",
        "10 deg/h",
        "--accel-noise",
        "100 ug/rtHz",
        "--gyro-noise",
        "0.01 deg/rth",
        "--accel-ho",
        "tactical",
        "--gyro-ho",
        "tactical",
        "--tune-gyro-bias",
        "848.5 deg/h",
    ]);
    assert!(
        out.status.code().unwrap() < 2,
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = &v["filter"];
    // The truth is as given; the filter's gyro-bias state is tuned for
    // 848.5 deg/h (RSS with the tactical 1 deg/h/g at 1 g).
    let gyro_truth = v["errors"]["gyro_bias"][0].as_f64().unwrap();
    assert!((gyro_truth - 10.0 * DEG_H).abs() < 1e-15, "{gyro_truth}");
    let tuned = f["tuned_for"]["gyro_bias"][0].as_f64().unwrap();
    assert!((tuned - 848.5 * DEG_H).abs() < 1e-12 * tuned, "{tuned}");
    assert_eq!(f["tuned_for"]["accel_bias"], serde_json::Value::Null);
    let sigma = f["gyro_bias_sigma"][2].as_f64().unwrap();
    let want = (848.5 * DEG_H).hypot(DEG_H);
    assert!((sigma - want).abs() < 1e-12 * want, "{sigma} vs {want}");
    let psd = f["gyro_bias_psd"][2].as_f64().unwrap();
    assert!((psd - want * want / 1000.0).abs() < 1e-9 * psd, "{psd}");
}

/// A sensor in the gyro-bias corner the designer's rule leaves: very-high
/// accelerometer, low gyro higher-order errors (docs/method.md §1).
const CORNER: &str = "name: Corner test
source: \"tests/it/tuning.rs: very-high accelerometer, low gyro higher-order errors\"
sigma: 1
grade: industrial
accelerometer:
  bias: 1 mg
  noise: 100 ug/rtHz
  scale_factor: 3 %
  cross_axis: 1 %
gyroscope:
  bias: 10 deg/h
  noise: 0.03663 deg/rth
  scale_factor: 0.3 %
  cross_axis: 0.2 %
  g_sensitivity: 5 deg/h/g
";

#[test]
fn a_retuned_filter_rescues_the_corner_confirmed_and_with_its_cost() {
    let dir = std::env::temp_dir().join(format!("imucheck-tuning-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("corner.yaml");
    std::fs::write(&file, CORNER).unwrap();
    let out = imucheck(&[
        "check",
        file.to_str().unwrap(),
        "--profile",
        "car",
        "--mode",
        "fresh",
        "--format",
        "json",
    ]);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v["sensors"][0];
    assert_eq!(s["verdict"], "pass");
    assert_eq!(s["verdict_own_tuning"], "fail");
    let t = &s["retuning"];
    assert_eq!(t["confirmed"], true, "{t}");
    assert_eq!(t["confirmation_seeds"], serde_json::json!([2, 3, 4, 5]));
    // The retuning counts: the worse sensor passes with its own tuning,
    // and (the invariant behind it) the better sensor under that tuning
    // scores no worse than it, within the Monte Carlo's spread.
    let own = t["worse_sensor_results"][0]["score"].as_f64().unwrap();
    let retuned = t["results"][0]["score"].as_f64().unwrap();
    assert!(own <= 2.0 && retuned <= own * 1.05, "own {own}, retuned {retuned}");
    // Tuned for more gyro bias than the sensor has, never less.
    let tuned = t["tuned_for_gyro_bias"][0].as_f64().unwrap();
    assert!(tuned > 10.0 * DEG_H, "{tuned}");
    // Its cost: the filter ends less sure of the gyro bias.
    let cost = &t["cost"][0];
    let sigma = |k: &str| cost[k]["gyro_bias_sigma"][0].as_f64().unwrap();
    assert!(sigma("with") > sigma("without"), "{cost}");
    // The command it gives re-runs it: the same score.
    let cmd = t["simulate"].as_str().unwrap();
    let r = crate::rerun::rerun_json(cmd);
    assert_eq!(r["score"].as_f64().unwrap(), retuned, "{cmd}");
}

#[test]
fn at_typical_values_a_retuning_counts_only_if_it_covers_the_figures_as_given_too() {
    // method.md §5 "Retuning", interface.md `typical`: the ICM-42688-P
    // leaves its higher-order figures out; with them at typical consumer
    // values its own tuning fails the car. A retuning passes there,
    // confirmed, and the same tuning passes at the figures as given, so
    // the verdict at typical values is a pass and the exit status 0 (not
    // 4). Each result's command re-runs it with that tuning: the same
    // score bit for bit.
    let out = imucheck(&[
        "check",
        "datasheets/icm42688p.yaml",
        "--profile",
        "car",
        "--mode",
        "fresh",
        "--no-advice",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v["sensors"][0];
    let t = &s["typical"];
    assert_eq!(t["verdict_own_tuning"], "fail", "{t}");
    let rt = &t["retuning"];
    assert_eq!(rt["confirmed"], true, "{rt}");
    assert_eq!(rt["passes_at_given"], true, "{rt}");
    assert_eq!(
        (t["verdict"].as_str(), s["verdict_if_typical"].as_str()),
        (Some("pass"), Some("pass"))
    );
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    // The retuned filter claims more bias than the sensor has, never less.
    let tuned = rt["tuned_for_gyro_bias"][0].as_f64().unwrap();
    assert!(tuned >= 0.5 * 3600.0 * DEG_H, "{tuned}");
    for (what, r) in [
        ("at typical values", &rt["results"][0]),
        ("as given", &rt["at_given"][0]),
    ] {
        let cmd = r["rerun"].as_str().unwrap();
        assert!(cmd.contains("--tune-gyro-bias"), "{what}: {cmd}");
        let rerun = crate::rerun::rerun_json(cmd);
        assert_eq!(rerun["score"], r["score"], "{what}: {cmd}");
        assert!(r["score"].as_f64().unwrap() <= 2.0, "{what}: {r}");
    }
}

#[test]
fn a_navigation_grade_datasheet_passes_alone_and_as_an_array() {
    // With the study's rule, navigation-grade figures (0.01
    // deg/h, 25 ug) failed at 2.75 (car) and 4.15 (quadcopter). The shipped
    // HG9900 (25 ug, 0.0035 deg/h) passes with its own tuning, alone and as
    // an array of 64, on both profiles.
    let out = imucheck(&[
        "check",
        "datasheets/hg9900.yaml",
        "--array",
        "1,64",
        "--mode",
        "fresh",
        "--no-advice",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for s in v["sensors"].as_array().unwrap() {
        assert_eq!(s["verdict_own_tuning"], "pass", "{s}");
        for r in s["results"].as_array().unwrap() {
            assert!(r["score"].as_f64().unwrap() < 1.5, "{r}");
        }
    }
}

#[test]
fn smaller_biases_on_some_axes_never_fail_where_every_axis_at_the_largest_passes() {
    // The designer's rule tunes every axis as the largest (method.md §1).
    // Tuned axis by axis, this quadcopter sensor (the grid point at
    // 215.4 mg / 279.6 deg/h, high / low higher-order errors, 400
    // ug/rtHz, 0.134 deg/rth, with two accelerometer axes cut to 34 % and
    // 19 % and two gyro axes to zero) scored 2.60 where the isotropic
    // point scores 1.04 (boundary/edge-rules.tsv before the change).
    let grid = imucheck::boundary::Grid::shipped();
    let iso = grid.sds(84804);
    let mut cut = iso;
    cut.accel_bias = Vector3::new(iso.accel_bias.x, 0.344 * iso.accel_bias.x, 0.195 * iso.accel_bias.x);
    cut.gyro_bias = Vector3::new(0.0, iso.gyro_bias.y, 0.0);
    let t = BiasPsdTuning::default();
    assert_eq!(t.bias_sigmas(&cut), t.bias_sigmas(&iso), "tuned as the largest axis");
    let p = prep("quadcopter");
    let (a, b) = (point(&p, iso, t), point(&p, cut, t));
    assert!(a.pass && a.score < 1.1, "the isotropic point: {}", a.score);
    assert!(
        b.pass && b.score <= a.score * 1.01,
        "cut: {} against {}",
        b.score,
        a.score
    );
}
