//! Every answer of a report consistent with every other, on sensors
//! nothing here was tuned on (docs/method.md §5 "What a report promises"):
//! the invariants of tests/support/advice_invariants.rs checked on random
//! datasheets (a cheap fixed-seed set: `--runs 16`, so every point is a
//! fresh Monte Carlo of exactly 16 runs and a re-simulation at the
//! report's seed reproduces its points), and each of the contradictions
//! once found on typed datasheets, on the sensor that showed it.

#[path = "../support/advice_invariants.rs"]
#[allow(dead_code)]
pub mod checker;

use checker::{Checker, Generator};
use rand::SeedableRng;
use std::path::PathBuf;

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_imucheck"))
}

fn checker(dir: &std::path::Path, opts: &[&str]) -> Checker {
    Checker {
        bin: bin(),
        dir: dir.to_path_buf(),
        profiles: vec![],
        check_opts: opts.iter().map(|s| s.to_string()).collect(),
        runs: Default::default(),
        filters: false,
        table: false,
        log: false,
        sims: Default::default(),
    }
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("imucheck-advice-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The consumer 6-axis sensor typed from a public sheet on which the
/// first contradictions were found (its own tuning fails, a retuning
/// rescues it, arrays pass from a few hundred sensors).
const CONSUMER: &str = "name: consumer 6-axis\nsource: \"typed from a public consumer sheet\"\naccelerometer:\n  zero_g_offset: ±20 mg typ\n  noise: 175 µg/√Hz\n  scale_factor: ±0.5 %\n  cross_axis: 0.5 %\ngyroscope:\n  zero_rate_offset: ±1 °/s typ\n  noise: 0.014 °/s/√Hz\n  scale_factor: ±1 %\n  cross_axis: ±1 %\n  g_sensitivity: 0.1 °/s/g\n  range: ±2000 °/s\n";

#[test]
fn random_datasheets_keep_every_invariant() {
    // 20 sensors from seed 2026 (consumer to navigation grade, figures
    // missing at random, sigma beside figures, units as printed, arrays),
    // the car and the quadcopter in turn, `--filter all` on every tenth. Deterministic:
    // the same sensors, seeds and runs give the same reports, so a pass is
    // a pass every time; the (g) re-simulations are the statistical part,
    // each remedy kept with a margin of three seed-to-seed spreads
    // (method.md §5 "Confirmation": 0.13 % per seed for a Gaussian next
    // seed), about 400 checks here, so a false alarm is possible at about
    // one run in two of new sensors, never in this fixed set once green.
    let dir = temp("random");
    let mut generator = Generator::new(2026);
    let mut better_rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(2026);
    let mut broken = Vec::new();
    let mut checked = 0;
    for index in 0..20 {
        let sheet = generator.sheet(index);
        let better = sheet.better(&mut better_rng);
        let mut c = checker(&dir, &["--runs", "16"]);
        // The study's two motions, one each in turn (half the cost).
        c.profiles = vec![if index % 2 == 0 { "car" } else { "quadcopter" }.to_string()];
        c.filters = index % 10 == 0;
        let o = c.check(&sheet, &better);
        if let Some(why) = &o.refused {
            broken.push(format!("sensor {index} refused: {why}\n{}", sheet.yaml()));
            continue;
        }
        checked += 1;
        for v in &o.violations {
            broken.push(format!(
                "sensor {index} ({}): ({}) {}",
                sheet.grade, v.invariant, v.what
            ));
        }
    }
    assert_eq!(checked, 20);
    assert!(broken.is_empty(), "{}", broken.join("\n"));
}

#[test]
fn the_consumer_sensor_keeps_every_invariant_in_auto_and_table_mode() {
    // Its own tuning fails and a retuning rescues it; arrays pass from a
    // few hundred sensors at the report's seed: the report once called
    // every array impossible, read FAIL in its first table under a PASS
    // headline, and gave table advice auto does not (findings 1, 4, 5).
    let dir = temp("consumer");
    let mut c = checker(&dir, &[]);
    c.table = true;
    let o = c.check_text("consumer", CONSUMER, CONSUMER);
    assert!(o.refused.is_none(), "{:?}", o.refused);
    let broken: Vec<String> = o
        .violations
        .iter()
        .map(|v| format!("({}) {}", v.invariant, v.what))
        .collect();
    assert!(broken.is_empty(), "{}", broken.join("\n"));
    let out = checker::run(
        &bin(),
        &[
            "check".into(),
            dir.join("consumer.yaml").display().to_string(),
            "--format".into(),
            "json".into(),
        ],
    );
    let v: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    let s = &v["sensors"][0];
    assert_eq!(
        (s["verdict"].as_str(), s["verdict_own_tuning"].as_str()),
        (Some("pass"), Some("fail"))
    );
    // An array is offered (it held at seeds 2-5), or the report says why
    // none is, never "no array passes" where one does.
    assert!(s["array_needed"].is_u64() || s["array_note"].is_string(), "{s}");
}

#[test]
fn a_sensor_its_own_tuning_fails_gets_the_richer_filters_even_where_a_retuning_rescues_it() {
    // Finding 3: `--filter all` dropped the third remedy for a sensor a
    // retuning rescues (filters: [], no note, though its work was
    // announced). 16 runs: a fresh Monte Carlo, verdicts only.
    let dir = temp("filters");
    let file = dir.join("consumer.yaml");
    std::fs::write(&file, CONSUMER).unwrap();
    let args: Vec<String> = [
        "check",
        &file.display().to_string(),
        "--filter",
        "basic,sfc",
        "--runs",
        "16",
        "--no-advice",
        "--format",
        "json",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let out = checker::run(&bin(), &args);
    let v: serde_json::Value = serde_json::from_str(&out.stdout).unwrap_or_else(|e| panic!("{e}: {}", out.stderr));
    let s = &v["sensors"][0];
    assert_eq!(s["verdict_own_tuning"], "fail", "{s}");
    let filters = s["filters"].as_array().expect("filters");
    assert_eq!(filters.len(), 1, "{s}");
    assert_eq!(filters[0]["filter"], "sfc");
    assert_eq!(filters[0]["report"]["results"].as_array().map(Vec::len), Some(2));
    // With advice the work is announced when it starts, for that sensor.
    let md: Vec<String> = [
        "check",
        &file.display().to_string(),
        "--filter",
        "basic,sf",
        "--runs",
        "16",
        "--format",
        "markdown",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let out = checker::run(&bin(), &md);
    assert!(
        out.stderr
            .contains("the third remedy (--filter basic,sf) for 1 sensor its own tuning fails"),
        "{}",
        out.stderr
    );
    let words = out.stdout.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        words.contains("A retuning of the basic filter passes it too"),
        "{}",
        out.stdout
    );
}

#[test]
fn a_verdict_whose_interval_holds_two_is_undecided_at_any_max_runs() {
    // Finding 6: at --max-runs equal to --runs (no growth) the Groves demo
    // IMU printed "PASS (marginal) 1.92 (1.69-2.14)" with its own tuning;
    // interface.md says UNDECIDED. Its headline is a confirmed retuning.
    let out = checker::run(
        &bin(),
        &[
            "check",
            "datasheets/groves-demo.yaml",
            "--no-advice",
            "--max-runs",
            "100",
            "--format",
            "json",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>(),
    );
    let v: serde_json::Value = serde_json::from_str(&out.stdout).unwrap_or_else(|e| panic!("{e}: {}", out.stderr));
    let s = &v["sensors"][0];
    let car = &s["results"][0];
    let (lo, hi) = (car["score_low"].as_f64().unwrap(), car["score_high"].as_f64().unwrap());
    assert!(lo <= 2.0 && 2.0 <= hi, "{car}");
    assert_eq!(car["verdict"], "undecided", "{car}");
    assert_eq!(s["verdict_own_tuning"], "undecided");
    assert_eq!(out.status, checker::expected_status(&v, "auto"));
}

mod edges {
    use imucheck::advisor::remedy::{edge_interval, edge_interval_why};
    use imucheck::advisor::{Judge, Judgement};
    use imucheck::mc::point::{ErrorSds, Level};

    /// A judge whose score along the gyro bias is `k * x^slope` (x the
    /// bias in deg/h) with a ±`width` relative 95 % interval, and whose
    /// runs diverge from `diverge` deg/h up.
    struct Line {
        k: f64,
        slope: f64,
        width: f64,
        diverge: f64,
    }

    fn at(x: f64) -> ErrorSds {
        ErrorSds::from_levels(
            1e-3 * 9.80665,
            x * std::f64::consts::PI / 180.0 / 3600.0,
            1e-3,
            1e-4,
            Level::Tactical,
            Level::Tactical,
        )
    }

    impl Judge for Line {
        fn profiles(&self) -> Vec<String> {
            vec!["p".into()]
        }
        fn judge(&self, _: &str, sds: &ErrorSds) -> Judgement {
            let x = sds.gyro_bias.x * 180.0 / std::f64::consts::PI * 3600.0;
            let score = self.k * x.powf(self.slope);
            let diverged = usize::from(x >= self.diverge);
            Judgement {
                pass: score <= 2.0 && diverged == 0,
                score,
                interval: (diverged == 0).then_some((score * (1.0 - self.width), score * (1.0 + self.width))),
                runs: 100,
                diverged_runs: diverged,
                ..Default::default()
            }
        }
    }

    #[test]
    fn an_edge_lies_between_the_rungs_measured() {
        // Finding 2: a flat score with a wide interval put the edge's
        // interval past the value that fails (gyro scale factor 1 % failing
        // at 2.26 with "edge 0.93-1.1"). A slope of 0.3 and ±13 % would
        // spread it over ±40 %; cut to the rungs, it stays between them.
        let j = Line {
            k: 2.0 / 100f64.powf(0.3),
            slope: 0.3,
            width: 0.13,
            diverge: f64::INFINITY,
        };
        let e = edge_interval(&j, &j.profiles(), 95.0, 104.5, &at).expect("an edge");
        assert!(95.0 <= e.lo && e.lo < e.at && e.at < e.hi && e.hi <= 104.5, "{e:?}");
        assert_eq!((e.lo, e.hi), (95.0, 104.5));
        // Steep and narrow: the interval inside the bracket, as computed
        // (slope 3, ±5 %: ln half-width 0.05 / 3 around 100).
        let j = Line {
            k: 2.0 / 100f64.powi(3),
            slope: 3.0,
            width: 0.05,
            diverge: f64::INFINITY,
        };
        let e = edge_interval(&j, &j.profiles(), 95.0, 104.5, &at).expect("an edge");
        assert!((e.at / 100.0 - 1.0).abs() < 1e-9, "{e:?}");
        assert!(e.lo > 95.0 && e.hi < 104.5, "{e:?}");
        assert!(((e.hi / e.at).ln() - 0.05f64.ln_1p() / 3.0).abs() < 0.01, "{e:?}");
    }

    #[test]
    fn an_edge_next_to_diverged_runs_says_so() {
        // The Xsens MTi-G's accelerometer-bias margin carried no edge,
        // silently: the rung above ended in diverged runs.
        let j = Line {
            k: 1.0 / 100.0,
            slope: 1.0,
            width: 0.1,
            diverge: 100.0,
        };
        let why = edge_interval_why(&j, &j.profiles(), 95.0, 104.5, &at).expect_err("no edge");
        assert!(why.contains("diverged"), "{why}");
    }
}

#[test]
fn table_mode_exits_alike_for_marginal_answers_and_marks_advice_it_is_unsure_of() {
    // Finding 5, on two random sensors of the first invariant run (seed 1,
    // `--plain`, sensors 11 and 13): an array of 9 consumer parts the table
    // fails marginally (it exited 1 where a marginal pass exits 3), and a
    // tactical IMU whose table advice gave a gyro higher-order limit where
    // auto finds no single parameter that suffices.
    let dir = temp("table");
    let array9 = "name: random sensor 11\nsource: \"generated (seeded), consumer grade\"\nsigma: 3\narray: 9\naccelerometer:\n  zero_g_offset: ±0.7738 m/s^2\n  noise: 0.001537 m/s^2/rtHz\n  scale_factor: ±73470 ppm\n  cross_axis: 1.582 %\ngyroscope:\n  bias: 10270 °/h\n  noise: 1.576 °/√h\n  scale_factor: ±110200 ppm typ\n  cross_axis: ±2.373 % typ\n  g_sensitivity: 226.4 °/h/g\n";
    let tactical = "name: random sensor 13\nsource: \"generated (seeded), tactical grade\"\nsigma: 3\naccelerometer:\n  zero_g_offset: ±0.3159 mg typ\n  noise: 0.0002617 m/s^2/rtHz\n  cross_axis: 0.1319 %\ngyroscope:\n  bias: 0.0002973 dps typ\n  noise: 0.02371 deg/rth\n  scale_factor: ±2152 ppm\n  g_sensitivity: ±0.002087 °/s/g\n";
    let json = |name: &str, text: &str, mode: &str| {
        let file = dir.join(format!("{name}.yaml"));
        std::fs::write(&file, text).unwrap();
        let args: Vec<String> = ["check", &file.display().to_string(), "--mode", mode, "--format", "json"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let out = checker::run(&bin(), &args);
        let v: serde_json::Value = serde_json::from_str(&out.stdout).unwrap_or_else(|e| panic!("{e}: {}", out.stderr));
        (v, out.status)
    };
    let (t, status) = json("array9", array9, "table");
    let s = &t["sensors"][0];
    let results = s["results"].as_array().unwrap();
    assert!(results.iter().any(|r| r["verdict"] == "fail"), "{s}");
    assert!(
        results.iter().all(|r| r["verdict"] != "fail" || r["marginal"] == true),
        "{s}"
    );
    assert_eq!(status, 3);
    assert_eq!(status, checker::expected_status(&t, "table"));
    let (t, status) = json("tactical", tactical, "table");
    assert_eq!(status, checker::expected_status(&t, "table"));
    let (a, _) = json("tactical", tactical, "auto");
    let mut broken = Vec::new();
    checker::table_agrees_with_auto(&t, &a, &mut |c, w| broken.push(format!("({c}) {w}")));
    assert!(broken.is_empty(), "{}", broken.join("\n"));
}
