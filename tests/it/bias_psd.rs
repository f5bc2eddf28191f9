//! The filter's bias random-walk PSDs follow the bias
//! SDs (docs: method.md §1 "Tuning"): the designer's rule S_b = sigma^2 /
//! T_b with sigma the bias state's P0 SD, the study's rule S_b = SD_b^2 /
//! T_b (`--tuning study`), unless fixed per sensor.
//! Checked against the closed form of the rule and against the published
//! trend it exists to reproduce (the gyro-bias limit rises with the
//! accelerometer bias).

use std::process::Output;

use imucheck::advisor::{Judge, MonteCarloJudge, Parameter, limit_factor};
use imucheck::mc::montecarlo::PreparedProfile;
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};

const G_0: f64 = 9.80665;
const DEG: f64 = std::f64::consts::PI / 180.0;

fn imucheck(args: &[&str]) -> Output {
    crate::imucheck().args(args).output().unwrap()
}

/// A car point at 3 mg, 30 deg/h, tactical higher-order errors (biases
/// unlike Groves' demo values, so the rule's PSDs differ from his).
const POINT: [&str; 13] = [
    "simulate",
    "--accel-bias",
    "3 mg",
    "--gyro-bias",
    "30 deg/h",
    "--accel-noise",
    "100 ug/rtHz",
    "--gyro-noise",
    "0.01 deg/rth",
    "--accel-ho",
    "tactical",
    "--gyro-ho",
    "tactical",
];

/// [`POINT`] with 4 runs, as JSON.
fn simulate_json(extra: &[&str]) -> serde_json::Value {
    let out = imucheck(&[&POINT[..], &["--runs", "4", "--format", "json"], extra].concat());
    assert!(
        out.status.code().unwrap() < 2,
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn axes(v: &serde_json::Value) -> [f64; 3] {
    let a = v.as_array().expect("three axes");
    assert_eq!(a.len(), 3);
    [0, 1, 2].map(|i| a[i].as_f64().unwrap())
}

#[track_caller]
fn assert_rel(got: f64, want: f64, tol: f64) {
    assert!((got - want).abs() <= tol * want.abs(), "{got} vs {want}");
}

#[test]
fn simulate_reports_per_axis_psds_equal_to_sd_squared_over_t() {
    // The designer's rule: one sigma for P0 and the random walk,
    // RSS(bias SD, g x the larger of scale factor and cross-axis) for the
    // accelerometers (0.06 % at tactical), RSS(bias SD, g x SD_G) for the
    // gyros (1 deg/h/g), at least 1 mg and 10 deg/h.
    let d = simulate_json(&[]);
    let f = &d["filter"];
    assert_eq!(f["tuning_rule"], "designer");
    assert_eq!(f["bias_psd_rule"], "designer");
    let sigma_a = (3e-3 * G_0).hypot(G_0 * 0.0006);
    let sigma_g = (30.0 * DEG / 3600.0).hypot(DEG / 3600.0);
    for (p, s) in axes(&f["accel_bias_psd"]).iter().zip(axes(&f["accel_bias_sigma"])) {
        assert_rel(s, sigma_a, 1e-12);
        assert_rel(*p, sigma_a * sigma_a / 1000.0, 1e-12);
    }
    for (p, s) in axes(&f["gyro_bias_psd"]).iter().zip(axes(&f["gyro_bias_sigma"])) {
        assert_rel(s, sigma_g, 1e-12);
        assert_rel(*p, sigma_g * sigma_g / 1000.0, 1e-12);
    }
    // Below the floor the sigma is the floor.
    let low = simulate_json(&["--accel-bias", "0.1 mg", "--gyro-bias", "0.1 deg/h"]);
    let floor_a = (1e-3 * G_0).max((0.1e-3 * G_0).hypot(G_0 * 0.0006));
    for s in axes(&low["filter"]["accel_bias_sigma"]) {
        assert_rel(s, floor_a, 1e-12);
    }
    for s in axes(&low["filter"]["gyro_bias_sigma"]) {
        assert_rel(s, 10.0 * DEG / 3600.0, 1e-12);
    }
    // The study's rule: the bias SD alone.
    let v = simulate_json(&["--tuning", "study"]);
    let f = &v["filter"];
    assert_eq!(f["tuning_rule"], "study");
    assert_eq!(f["bias_psd_rule"], "study");
    assert_eq!(f["bias_psd_time_s"], 1000.0);
    let (sd_a, sd_g) = (3e-3 * G_0, 30.0 * DEG / 3600.0);
    for a in axes(&f["accel_bias_psd"]) {
        assert_rel(a, sd_a * sd_a / 1000.0, 1e-12);
    }
    for g in axes(&f["gyro_bias_psd"]) {
        assert_rel(g, sd_g * sd_g / 1000.0, 1e-12);
    }
    // Half the time constant doubles both.
    let h = simulate_json(&["--tuning", "study", "--bias-psd-time", "500 s"]);
    assert_eq!(h["filter"]["bias_psd_time_s"], 500.0);
    for (x, y) in axes(&h["filter"]["accel_bias_psd"])
        .iter()
        .zip(axes(&f["accel_bias_psd"]))
    {
        assert_rel(*x, 2.0 * y, 1e-12);
    }
    for (x, y) in axes(&h["filter"]["gyro_bias_psd"])
        .iter()
        .zip(axes(&f["gyro_bias_psd"]))
    {
        assert_rel(*x, 2.0 * y, 1e-12);
    }
    // A duration in other units means the same.
    let m = simulate_json(&["--tuning", "study", "--bias-psd-time", "8.333333333333334 min"]);
    assert_rel(m["filter"]["bias_psd_time_s"].as_f64().unwrap(), 500.0, 1e-12);
}

#[test]
fn a_fixed_psd_overrides_only_its_sensor() {
    let rule = simulate_json(&[]);
    let a = simulate_json(&["--accel-bias-psd", "1e-7"]);
    assert_eq!(a["filter"]["bias_psd_rule"], "accel fixed, gyro designer");
    assert_eq!(axes(&a["filter"]["accel_bias_psd"]), [1e-7; 3]);
    assert_eq!(a["filter"]["gyro_bias_psd"], rule["filter"]["gyro_bias_psd"]);
    let g = simulate_json(&["--gyro-bias-psd", "2e-12 rad^2/s^3"]);
    assert_eq!(g["filter"]["bias_psd_rule"], "accel designer, gyro fixed");
    assert_eq!(axes(&g["filter"]["gyro_bias_psd"]), [2e-12; 3]);
    assert_eq!(g["filter"]["accel_bias_psd"], rule["filter"]["accel_bias_psd"]);
    let both = simulate_json(&["--accel-bias-psd", "1e-7", "--gyro-bias-psd", "2e-12"]);
    assert_eq!(both["filter"]["bias_psd_rule"], "fixed");
    assert_eq!(both["filter"]["bias_psd_time_s"], serde_json::Value::Null);
    // The rule is in the human report too.
    let out = imucheck(&[&POINT[..], &["--runs", "2"]].concat());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("sigma^2 / T_b, T_b = 1000 s"), "{text}");
}

#[test]
fn check_reports_the_psds_of_each_sensor_and_array() {
    // The MPU-9150's accelerometer bias differs per axis (0.784, 0.784,
    // 1.47 m/s^2); an array of 4 halves every SD, so quarters the PSDs.
    const MPU_CAR: [&str; 6] = ["check", "datasheets/mpu9150.yaml", "--profile", "car", "--runs", "2"];
    let out = imucheck(
        &[
            &MPU_CAR[..],
            &["--array", "1,4", "--format", "json", "--tuning", "study", "--no-advice"],
        ]
        .concat(),
    );
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["filter"]["bias_psd_rule"], "study");
    let sensors = v["sensors"].as_array().unwrap();
    assert_eq!(sensors.len(), 2, "the sensor alone and its array of 4");
    let sd_g = 20.0 * DEG;
    for (s, n) in sensors.iter().zip([1.0, 4.0]) {
        assert_eq!(s["array"], n);
        let a = axes(&s["filter"]["accel_bias_psd"]);
        for (got, sd) in a.iter().zip([0.784, 0.784, 1.47]) {
            assert_rel(*got, sd * sd / n / 1000.0, 1e-12);
        }
        for got in axes(&s["filter"]["gyro_bias_psd"]) {
            assert_rel(got, sd_g * sd_g / n / 1000.0, 1e-12);
        }
    }
    // The designer's rule: the random walk is the P0 sigma squared over T_b.
    let out = imucheck(&[&MPU_CAR[..], &["--array", "1,4", "--format", "json", "--no-advice"]].concat());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for s in v["sensors"].as_array().unwrap() {
        for (psd, sigma) in ["accel", "gyro"].map(|x| (format!("{x}_bias_psd"), format!("{x}_bias_sigma"))) {
            for (p, s) in axes(&s["filter"][&psd]).iter().zip(axes(&s["filter"][&sigma])) {
                assert_rel(*p, s * s / 1000.0, 1e-9);
            }
        }
    }
    let md = imucheck(
        &[
            &MPU_CAR[..],
            &["--gyro-bias-psd", "2e-12", "--format", "markdown", "--no-advice"],
        ]
        .concat(),
    );
    let text = String::from_utf8_lossy(&md.stdout);
    assert!(
        text.contains("T_b = 1000 s; gyro random walk fixed at 2e-12 rad^2/s^3"),
        "{text}"
    );
}

#[test]
fn bad_psd_options_are_refused_naming_the_flag() {
    let cases: &[(&str, &str, &str)] = &[
        ("--bias-psd-time", "-5 s", "> 0"),
        ("--bias-psd-time", "0 s", "> 0"),
        ("--bias-psd-time", "1000 m", "a duration is needed"),
        (
            "--bias-psd-time",
            "1000 deg/s",
            "an angular rate, but a duration is needed",
        ),
        ("--bias-psd-time", "NaN s", "not a number"),
        ("--bias-psd-time", "1000", "no unit"),
        ("--accel-bias-psd", "-1e-7", "> 0"),
        ("--accel-bias-psd", "0", "> 0"),
        ("--accel-bias-psd", "NaN", "not a number"),
        ("--accel-bias-psd", "1e-7 rad^2/s^3", "allowed: m^2/s^5"),
        ("--gyro-bias-psd", "0 rad^2/s^3", "> 0"),
        ("--gyro-bias-psd", "inf", "not a number"),
        ("--gyro-bias-psd", "2e-12 deg/h", "allowed: rad^2/s^3"),
    ];
    for (flag, value, why) in cases {
        for cmd in [
            vec!["simulate", "--accel-bias", "1 mg", flag, value],
            vec!["check", "datasheets/tactical.yaml", flag, value],
        ] {
            let out = imucheck(&cmd);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{cmd:?}: {err}");
            assert!(
                err.contains(flag) && err.contains(why) && !err.contains("panicked"),
                "{cmd:?}: {err}"
            );
        }
    }
}

/// The largest passing gyro-bias SD (rad/s) on the car at tactical
/// higher-order errors, 100 ug/rtHz and 0.01 deg/rth, to 10 %.
fn gyro_bias_limit(judge: &MonteCarloJudge, accel_bias: f64) -> f64 {
    let start = 1000.0 * DEG / 3600.0;
    let s = ErrorSds::from_levels(
        accel_bias,
        start,
        100e-6 * G_0,
        0.01 * DEG / 60.0,
        Level::Tactical,
        Level::Tactical,
    );
    let pass = judge.judge("car", &s).pass;
    start * limit_factor(judge, &judge.profiles(), &s, Parameter::GyroBias, pass).expect("a limit")
}

#[test]
fn the_gyro_bias_limit_rises_with_accel_bias_under_the_rule_only() {
    // The published study: the tolerable gyro bias rises by more than 3x
    // from 1 to 100 mg. Measured here (seed 1): 2370 -> 8660 deg/h with the
    // rule, 2370 -> 1910 deg/h with Groves' demo PSDs held fixed.
    let judge = |tuning| {
        let car = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
        MonteCarloJudge::new(vec![car], 100, 1, tuning)
    };
    let rule = judge(BiasPsdTuning::default());
    let (lo, hi) = (gyro_bias_limit(&rule, 1e-3 * G_0), gyro_bias_limit(&rule, 0.1 * G_0));
    assert!(hi >= 2.0 * lo, "rule: {lo} -> {hi} rad/s");
    let demo = judge(BiasPsdTuning::demo());
    let (dlo, dhi) = (gyro_bias_limit(&demo, 1e-3 * G_0), gyro_bias_limit(&demo, 0.1 * G_0));
    assert!(dhi < 2.0 * dlo, "fixed demo PSDs: {dlo} -> {dhi} rad/s");
}
