//! The advisor: shipped datasheets, the broken-datasheet corpus, report
//! formats, exit status, and the advice's limits at the pass/fail edge.

use std::path::{Path, PathBuf};

use imucheck::advisor::{Judge, MonteCarloJudge, Parameter, RESOLUTION, Scope, limit_factor};
use imucheck::datasheet::Datasheet;
use imucheck::mc::montecarlo::PreparedProfile;
use imucheck::mc::point::{BiasPsdTuning, Level};
use imucheck::sim::earth::{DEG_TO_RAD, G_0};

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn shipped() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("datasheets"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

#[test]
fn every_shipped_datasheet_loads_with_its_source() {
    let files = shipped();
    assert!(
        files.len() >= 10,
        "tactical, the paper's three files (four sensors) and six more"
    );
    for f in &files {
        let d = Datasheet::read(f).unwrap_or_else(|e| panic!("{e}"));
        assert!(d.source.len() > 20, "{}: source too thin", f.display());
        // Every figure given; a zero only where the maker lists none and
        // the file's source says so (the HG9900's velocity random walk).
        assert!(
            d.sds.accel_bias.min() > 0.0
                && d.sds.gyro_bias.min() > 0.0
                && (d.sds.accel_noise > 0.0 || d.source.contains("no VRW listed"))
                && d.sds.gyro_noise > 0.0,
            "{}",
            f.display()
        );
    }
    // Spot values against the paper's figures (method.md §4), in SI.
    let m = Datasheet::read(&root().join("datasheets/mpu9150.yaml")).unwrap();
    assert_eq!(m.sds.accel_bias.z, 1.47);
    assert!((m.sds.gyro_bias.x - 20.0 * DEG_TO_RAD).abs() < 1e-15);
    assert!((m.sds.gyro_ho.g_sensitivity - 0.1 * DEG_TO_RAD / G_0).abs() < 1e-18);
    assert_eq!(
        m.assumptions.len(),
        1,
        "the MPU-9150 datasheet gives no accelerometer cross-axis figure"
    );
    // tactical.yaml is the study's tactical level (method.md §3), the
    // reference point of the published boundary.
    let tac = Datasheet::read(&root().join("datasheets/tactical.yaml")).unwrap();
    let (la, lg) = (Level::Tactical.accel(), Level::Tactical.gyro());
    let rel = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b;
    assert!(rel(tac.sds.accel_ho.scale_factor, la.scale_factor) && rel(tac.sds.accel_ho.cross_axis, la.cross_axis));
    assert!(
        rel(tac.sds.gyro_ho.scale_factor, lg.scale_factor)
            && rel(tac.sds.gyro_ho.cross_axis, lg.cross_axis)
            && rel(tac.sds.gyro_ho.g_sensitivity, lg.g_sensitivity)
    );
    assert!(rel(tac.sds.accel_bias.x, 1e-3 * G_0) && rel(tac.sds.gyro_bias.x, 10.0 * DEG_TO_RAD / 3600.0));
    assert!(tac.assumptions.is_empty());
    let x = Datasheet::read(&root().join("datasheets/xsens-mti-g.yaml")).unwrap();
    assert!(
        (x.sds.accel_ho.cross_axis - (0.1 * DEG_TO_RAD).sin()).abs() < 1e-15,
        "alignment angle by its sine"
    );
}

#[test]
fn sigma_divides_plus_minus_figures_but_not_noise() {
    let text = "name: X\nsource: test source of figures\nsigma: 3\naccelerometer:\n  bias: 3 mg\n  noise: 100 ug/rtHz\n  scale_factor: 0.3 %\ngyroscope:\n  bias: 30 deg/h\n  noise: 0.01 deg/rth\n";
    let d = Datasheet::parse(text, Path::new("x.yaml")).unwrap();
    assert!((d.sds.accel_bias.x - 1e-3 * G_0).abs() < 1e-15);
    assert!((d.sds.accel_ho.scale_factor - 1e-3).abs() < 1e-15);
    assert!((d.sds.accel_noise - 100e-6 * G_0).abs() < 1e-15);
    assert_eq!(d.assumptions.len(), 4);
}

#[test]
fn broken_datasheets_are_refused_with_file_and_exit_2() {
    let dir = root().join("tests/data/broken");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(files.len() >= 20, "corpus of at least 20");
    // And one over the 1 MB limit, made here.
    let big = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("too_big.yaml");
    std::fs::write(&big, format!("name: X\n#{}\n", "x".repeat(1_100_000))).unwrap();
    files.push(big);
    for f in &files {
        let t = std::time::Instant::now();
        let out = crate::imucheck().arg(f).args(["--runs", "2"]).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {err}", f.display());
        assert!(
            err.contains(&*f.display().to_string()),
            "{}: message does not name the file: {err}",
            f.display()
        );
        assert!(!err.contains("panicked"), "{err}");
        assert!(t.elapsed().as_secs() < 5, "{} took {:?}", f.display(), t.elapsed());
    }
}

fn judge(runs: usize) -> MonteCarloJudge {
    let prep = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
    MonteCarloJudge::new(vec![prep], runs, 1, BiasPsdTuning::default())
}

#[test]
fn the_advised_limit_is_the_pass_fail_edge() {
    // A tactical sensor with a 2 deg/s gyro bias fails on the gyro bias alone.
    let j = judge(100);
    let profiles = j.profiles();
    let s = crate::mc_reference::sds(1.0, 7200.0, Level::Tactical, Level::Tactical);
    assert!(!j.judge("car", &s).pass);
    let k = limit_factor(&j, &profiles, &s, Parameter::GyroBias, false).expect("gyro bias alone suffices");
    let at = Parameter::GyroBias.scaled(&s, k);
    let above = Parameter::GyroBias.scaled(&s, k * RESOLUTION);
    assert!(j.judge("car", &at).pass, "the limit itself passes");
    assert!(!j.judge("car", &above).pass, "10 % above the limit fails");
    // Another parameter cannot rescue it.
    assert_eq!(limit_factor(&j, &profiles, &s, Parameter::AccelNoise, false), None);
}

/// `imucheck` with `args`, its tables 400 columns wide so that a phrase
/// the tests look for is not wrapped inside a cell.
pub fn check(args: &[&str]) -> std::process::Output {
    crate::imucheck()
        .args(args)
        .current_dir(root())
        .env("COLUMNS", "400")
        .output()
        .unwrap()
}

#[test]
fn the_terminal_report_fits_100_columns_when_piped() {
    // The advice column made the report ~260 columns wide.
    // Piped (not a terminal) without $COLUMNS the tables wrap to 100;
    // with it, to its width.
    for (columns, width) in [(None, 100), (Some("80"), 80)] {
        let mut cmd = crate::imucheck();
        cmd.args([
            "datasheets/mpu9150.yaml",
            "datasheets/tactical.yaml",
            "--profile",
            "car",
            "--runs",
            "10",
        ])
        .current_dir(root());
        match columns {
            Some(c) => cmd.env("COLUMNS", c),
            None => cmd.env_remove("COLUMNS"),
        };
        let out = String::from_utf8(cmd.output().unwrap().stdout).unwrap();
        let table_lines: Vec<&str> = out
            .lines()
            .filter(|l| l.starts_with(['│', '┌', '└', '╞', '├']))
            .collect();
        assert!(table_lines.len() > 20, "{out}");
        for l in table_lines {
            assert!(l.chars().count() <= width, "{} columns: {l}", l.chars().count());
        }
        assert!(out.contains("reducing this alone") && out.contains("could be"), "{out}");
    }
}

#[test]
fn report_formats_and_exit_status() {
    let common = [
        "datasheets/hg1700.yaml",
        "datasheets/mpu9150.yaml",
        "--profile",
        "car",
        "--runs",
        "30",
    ];
    let json = check(&[&common[..], &["--format", "json"]].concat());
    assert_eq!(
        json.status.code(),
        Some(1),
        "the MPU-9150 fails: {}",
        String::from_utf8_lossy(&json.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let sensors = v["sensors"].as_array().unwrap();
    assert_eq!(sensors.len(), 2);
    assert_eq!(sensors[0]["name"], "Honeywell HG1700");
    assert_eq!(sensors[0]["verdict"], "pass");
    assert_eq!(sensors[1]["verdict"], "fail");
    for s in sensors {
        for key in ["name", "file", "array", "verdict", "results", "advice", "array_needed"] {
            assert!(s.get(key).is_some(), "{key}");
        }
        assert_eq!(s["results"][0]["method"], "monte-carlo");
        assert_eq!(s["advice"].as_array().unwrap().len(), 7);
        for a in s["advice"].as_array().unwrap() {
            let p = a["parameter"].as_str().unwrap();
            assert!(
                [
                    "gyro_bias",
                    "accel_bias",
                    "accel_higher_order",
                    "gyro_g_sensitivity",
                    "gyro_higher_order",
                    "gyro_noise",
                    "accel_noise"
                ]
                .contains(&p)
            );
        }
    }
    // Every format records how its verdicts were made, so a
    // 30-run exploration cannot pass for a 100-run verdict.
    let run = &v["run"];
    assert_eq!(
        (&run["runs"], &run["seed"], &run["mode"], &run["version"]),
        (
            &serde_json::json!(30),
            &serde_json::json!(1),
            &serde_json::json!("auto"),
            &serde_json::json!(env!("CARGO_PKG_VERSION"))
        )
    );
    assert_eq!(run["profiles"], serde_json::json!(["car"]));
    // Figures to two significant digits; a parameter the plan leaves
    // alone keeps its datasheet value (not a rounding of it).
    let plan = sensors[1]["plan"].as_array().expect("the MPU-9150 gets a plan");
    for step in plan {
        let (c, t, f) = (
            step["current"].as_f64().unwrap(),
            step["target"].as_f64().unwrap(),
            step["factor"].as_f64().unwrap(),
        );
        if f == 1.0 {
            assert_eq!(t, c, "{step}");
        } else {
            assert_eq!(format!("{t:.1e}").parse::<f64>().unwrap(), t, "two digits: {step}");
            assert!(t < c, "{step}");
        }
    }
    // 30 runs: not what the tables hold, and the report says so.
    assert_eq!(
        run["method"],
        "fresh Monte Carlo (the boundary tables hold 100 runs, seed 1 and the default tuning only)"
    );
    assert_eq!(v["filter"]["bias_psd_rule"], "designer");
    assert_eq!(v["filter"]["bias_psd_time_s"], 1000.0);
    let md = String::from_utf8(check(&[&common[..], &["--format", "markdown"]].concat()).stdout).unwrap();
    assert!(
        md.contains("| sensor | array | profile | verdict | score (95 %) | runs | diverged runs | limiting state |")
            && md.contains("## InvenSense MPU-9150")
    );
    // What a reviewer signs. Prose is wrapped at 100 columns.
    assert!(
        md.lines()
            .all(|l| l.starts_with(['|', '#']) || l.starts_with("imucheck simulate") || l.chars().count() <= 100),
        "{md}"
    );
    let flat = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    let md_flat = flat(&md);
    for needle in [
        "Figures as read (1 sigma; a '±' figure is 1 SD;",
        "| gyroscope.bias | 20 deg/s | given |",
        "| accelerometer.cross_axis | 0.025 % | assumed (not given): the tactical value; also judged at the typical consumer 1 % |",
        "binding profile |",
        // The runs a result used (stopped early, grown or 30) and none
        // diverged.
        "| 0 of ",
        "Re-run each result bit for bit:",
        "imucheck simulate --profile car --runs ",
        "What a verdict does not say (docs/method.md §6): the motions named above",
        "Headline: the verdict at the figures as given",
        // The MPU-9150 gives its accelerometer scale factor (3 %) and
        // leaves the cross-axis out: the group's value is marked for the
        // member assumed, not as if all of it were.
        "| accelerometer scale factor and cross-axis | 3 % (cross-axis assumed) |",
    ] {
        assert!(md_flat.contains(needle), "no `{needle}` in {md}");
    }
    // "Depends on this assumption" only where the verdicts at
    // the favourable and the typical figures differ.
    let depends = v["sensors"][1]["depends_on_assumptions"].as_bool().unwrap();
    let differ = v["sensors"][1]["verdict"] != v["sensors"][1]["verdict_if_typical"];
    assert_eq!(depends, differ);
    assert!(
        md.contains("Assumptions and notes:")
            && md.contains(if depends {
                "depends on this assumption"
            } else {
                "the verdict is the same either way"
            })
    );
    let made = format!(
        "imucheck {}: fresh Monte Carlo (the boundary tables hold 100 runs, seed 1 and the default tuning only), 30 runs per point (a Monte Carlo's fewer where its verdict is clear early, grown up to 240 where its interval holds 2), seed 1, --mode auto, profiles car",
        env!("CARGO_PKG_VERSION")
    );
    let tuning = "filter tuning: designer's rule (method.md §1): bias-state sigma = RSS(bias SD, higher-order share) of the largest axis, on every axis, at least 1 mg and 10 deg/h, for P0 and the random walk sigma^2 / T_b, T_b = 1000 s";
    assert!(md_flat.contains(&made) && md_flat.contains(tuning), "{md}");
    let yaml = check(&[&common[..], &["--format", "yaml"]].concat());
    let y: serde_json::Value = serde_saphyr::from_slice(&yaml.stdout).unwrap();
    assert_eq!(y["sensors"][1]["verdict"], "fail");
    assert_eq!(
        (&y["run"]["runs"], &y["run"]["seed"]),
        (&serde_json::json!(30), &serde_json::json!(1))
    );
    let table = String::from_utf8(check(&[&common[..], &["--format", "table"]].concat()).stdout).unwrap();
    assert!(table.contains("Honeywell HG1700") && table.contains("PASS") && table.contains("FAIL"));
    let table_flat = flat(&table);
    assert!(table_flat.contains(&made) && table_flat.contains(tuning) && table_flat.contains("passes iff score <= 2"));
    // The limiting state in words, and 1-sigma values labelled.
    assert!(
        (table.contains("gyro bias (bg_") || table.contains("accelerometer bias (ba_"))
            && table.contains("current (1σ)"),
        "{table}"
    );
    // A passing sensor alone exits 0; `check` may be named or not.
    assert_eq!(
        check(&["check", "datasheets/hg1700.yaml", "--profile", "car", "--runs", "30"])
            .status
            .code(),
        Some(0)
    );
}

#[test]
fn arrays_are_judged_side_by_side() {
    let out = check(&[
        "datasheets/icm42688p.yaml",
        "--array",
        "1,4",
        "--profile",
        "car",
        "--runs",
        "20",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let arrays: Vec<u64> = v["sensors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["array"].as_u64().unwrap())
        .collect();
    assert_eq!(arrays, vec![1, 4]);
    let bad = check(&["datasheets/icm42688p.yaml", "--array", "0"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--array"));
}

#[test]
fn completions_are_printed() {
    let out = check(&["completions", "bash"]);
    assert_eq!(out.status.code(), Some(0));
    let script = String::from_utf8_lossy(&out.stdout);
    // `imucheck FILE.yaml --pro<TAB>` completes: the default
    // command's options are the top level's own (its first `opts=` line).
    let top = script.lines().find(|l| l.trim_start().starts_with("opts=\"-")).unwrap();
    for opt in ["--profile", "--array", "--no-advice", "--format", "--runs"] {
        assert!(top.contains(opt), "top-level completions lack {opt}: {top}");
    }
    assert!(
        top.contains("simulate") && top.contains("check"),
        "and the commands: {top}"
    );
}

#[test]
fn a_combined_plan_passes_when_no_single_parameter_does() {
    use imucheck::advisor::{CALIBRATABLE, combined_plan};
    let j = judge(100);
    let profiles = j.profiles();
    let m = Datasheet::read(&root().join("datasheets/mpu6050.yaml")).unwrap();
    for p in CALIBRATABLE {
        assert_eq!(
            limit_factor(&j, &profiles, &m.sds, p, false),
            None,
            "{p:?} alone rescues the MPU-6050?"
        );
    }
    let plan = combined_plan(&j, &profiles, &m.sds).expect("biases and higher-order errors together can");
    let mut s = m.sds;
    for step in &plan {
        assert!(step.target <= step.current * (1.0 + 1e-12) && step.factor >= 1.0);
        s = step.parameter.scaled(&s, step.target / step.current);
    }
    assert!(j.judge("car", &s).pass, "the plan's targets together pass");
    // A real pre-calibration is asked for, not a rounding of the datasheet.
    assert!(plan.iter().any(|st| st.factor > 2.0));
    // With margin (a plan at the pass/fail edge failed on
    // another seed about half the time): at most PLAN_SCORE on its seed,
    // after pruning too, and passing on two other seeds.
    use imucheck::advisor::{PLAN_SCORE, plan_point, worst_score};
    // The plan's point is the targets applied (to rounding).
    let (a, b) = (
        imucheck::boundary::rules::sensor_field(&plan_point(&m.sds, &plan)),
        imucheck::boundary::rules::sensor_field(&s),
    );
    for (x, y) in a.split(',').zip(b.split(',')) {
        let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
        assert!((x - y).abs() <= 1e-12 * y.abs(), "{a} vs {b}");
    }
    let on_seed = worst_score(&j, &profiles, &s);
    assert!(on_seed <= PLAN_SCORE, "plan scores {on_seed}");
    // Confirmed as the report confirms it (every reduction
    // deepened 10 % at a time until the plan passes at seeds 2-5 with
    // margin), it then passes at seeds 6 and 7, which nothing searched on.
    let deepened = |f: f64| -> Vec<_> {
        plan.iter()
            .map(|st| {
                let mut st = st.clone();
                if st.factor > 1.0 {
                    st.target *= f;
                    st.factor /= f;
                }
                st
            })
            .collect()
    };
    let (f, c) = imucheck::advisor::search::hold(&j, &profiles, 1.0, &|f| plan_point(&m.sds, &deepened(f)), &|f| {
        (f > 1e-3).then_some(f / 1.1)
    })
    .expect("a plan that holds");
    assert!(c.holds(), "{c:?}");
    let held = plan_point(&m.sds, &deepened(f));
    for seed in [6, 7] {
        let other = MonteCarloJudge { seed, ..judge(100) };
        let score = worst_score(&other, &profiles, &held);
        assert!(
            score <= 2.0,
            "seed {seed}: the confirmed plan (deepened {f}) scores {score}"
        );
    }
    // Minimal: undoing any reduction asked for breaks the margin.
    for (i, step) in plan.iter().enumerate().filter(|(_, st)| st.factor > 1.0) {
        let mut undone = plan.clone();
        undone[i].factor = 1.0;
        let without = worst_score(&j, &profiles, &plan_point(&m.sds, &undone));
        assert!(
            without > PLAN_SCORE,
            "{:?} is not needed: {on_seed} -> {without}",
            step.parameter
        );
    }
}

/// A stand-in judge's verdict (score 1 or 3).
fn verdict(pass: bool) -> imucheck::advisor::Judgement {
    imucheck::advisor::Judgement {
        pass,
        score: if pass { 1.0 } else { 3.0 },
        worst_state: "bg_z",
        diverged_runs: 0,
        spread: None,
        method: imucheck::advisor::Method::MonteCarlo,
        table_marginal: false,
        note: None,
        ..Default::default()
    }
}

/// A stand-in judge with a known pass/fail map: a point passes iff its
/// largest gyro-bias SD is at most `limit`, or (to break monotonicity in
/// the array size) equals one of `islands` to 1e-9 relative. Counts the
/// points it is asked.
struct GyroBiasJudge {
    limit: f64,
    islands: Vec<f64>,
    asked: std::sync::atomic::AtomicUsize,
}

impl Judge for GyroBiasJudge {
    fn profiles(&self) -> Vec<String> {
        vec!["car".into(), "quadcopter".into()]
    }
    fn judge(&self, _profile: &str, sds: &imucheck::mc::point::ErrorSds) -> imucheck::advisor::Judgement {
        self.asked.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let g = sds.gyro_bias.amax();
        let pass = g <= self.limit || self.islands.iter().any(|&i| (g - i).abs() <= 1e-9 * i);
        verdict(pass)
    }
}

#[test]
fn array_needed_is_the_smallest_passing_size_whatever_was_asked() {
    // A sensor failing alone and passing as a pair reported 2, 4
    // and 64 for `--array 1,2,4,64` (each asked size that passed reported
    // itself). The answer is 2 for every size asked, and for none asked.
    use imucheck::advisor::{array_needed, evaluate_sizes};
    let sheet = Datasheet::parse(
        &std::fs::read_to_string(root().join("datasheets/mpu9150.yaml")).unwrap(),
        &root().join("datasheets/mpu9150.yaml"),
    )
    .unwrap();
    let g1 = sheet.sds.gyro_bias.amax();
    let judge = GyroBiasJudge {
        limit: g1 / 2f64.sqrt() * 1.000_001,
        islands: vec![],
        asked: 0.into(),
    };
    let profiles = judge.profiles();
    let reports = evaluate_sizes(&judge, &sheet, &[1, 2, 4, 64], Scope::Full, &|_| {});
    let answers: Vec<(u32, bool, Option<u32>)> = reports.iter().map(|r| (r.array, r.pass(), r.array_needed)).collect();
    assert_eq!(
        answers,
        vec![
            (1, false, Some(2)),
            (2, true, Some(2)),
            (4, true, Some(2)),
            (64, true, Some(2))
        ]
    );
    assert_eq!(array_needed(&judge, &profiles, &sheet.sds, &[]), Some(2));
    assert_eq!(array_needed(&judge, &profiles, &sheet.sds, &[(64, true)]), Some(2));
    // Edges of the range: passing alone, and no size up to 1024.
    let alone = GyroBiasJudge { limit: g1, ..judge };
    assert_eq!(array_needed(&alone, &profiles, &sheet.sds, &[]), Some(1));
    let never = GyroBiasJudge {
        limit: g1 / 1025f64.sqrt(),
        islands: vec![],
        asked: 0.into(),
    };
    assert_eq!(array_needed(&never, &profiles, &sheet.sds, &[]), None);
    // Not monotone: 3 passes although 4 to 99 fail and 100 up pass. The
    // search's bracket (1, 4, 16, 64, 256) finds the edge at 100: every
    // larger size passes; a size known to pass below a failing one is no
    // answer, and what is known does not change it.
    let odd = GyroBiasJudge {
        limit: g1 / 100f64.sqrt() * 1.000_001,
        islands: vec![g1 / 3f64.sqrt()],
        asked: 0.into(),
    };
    assert_eq!(array_needed(&odd, &profiles, &sheet.sds, &[]), Some(100));
    assert_eq!(array_needed(&odd, &profiles, &sheet.sds, &[(3, true)]), Some(100));
    // Sizes already judged are not simulated again.
    let before = odd.asked.load(std::sync::atomic::Ordering::Relaxed);
    array_needed(
        &odd,
        &profiles,
        &sheet.sds,
        &[(1, false), (4, false), (16, false), (64, false), (256, true)],
    );
    let bisection = odd.asked.load(std::sync::atomic::Ordering::Relaxed) - before;
    assert!(
        bisection <= 2 * 8,
        "{bisection} points: only the bisection of (64, 256) on two profiles"
    );
}

/// Passes iff the gyro noise is at most `noise` or both biases are at
/// most `bias` times the sheet's (a quieter sensor, or calibrating both
/// biases, rescues it; neither bias alone does).
struct NoiseOrBiasesJudge {
    sheet: imucheck::mc::point::ErrorSds,
}

impl Judge for NoiseOrBiasesJudge {
    fn profiles(&self) -> Vec<String> {
        vec!["car".into()]
    }
    fn judge(&self, _profile: &str, sds: &imucheck::mc::point::ErrorSds) -> imucheck::advisor::Judgement {
        let quiet = sds.gyro_noise <= 0.5 * self.sheet.gyro_noise;
        let calibrated = sds.gyro_bias.amax() <= 0.2 * self.sheet.gyro_bias.amax()
            && sds.accel_bias.amax() <= 0.2 * self.sheet.accel_bias.amax();
        let pass = quiet || calibrated;
        verdict(pass)
    }
}

#[test]
fn a_noise_limit_does_not_suppress_the_calibration_plan() {
    // The combined plan was left out whenever any parameter had a
    // limit, a noise one included; only calibratable parameters count.
    use imucheck::advisor::evaluate_sizes;
    let path = root().join("datasheets/mpu9150.yaml");
    let sheet = Datasheet::parse(&std::fs::read_to_string(&path).unwrap(), &path).unwrap();
    let judge = NoiseOrBiasesJudge { sheet: sheet.sds };
    let r = evaluate_sizes(&judge, &sheet, &[1], Scope::Full, &|_| {}).remove(0);
    assert!(!r.pass());
    let limit = |p: Parameter| r.advice.iter().find(|a| a.parameter == p).unwrap().limit;
    assert!(limit(Parameter::GyroNoise).is_some(), "a quieter gyro alone suffices");
    assert!(limit(Parameter::GyroBias).is_none() && limit(Parameter::AccelBias).is_none());
    let plan = r.plan.expect("calibrating both biases passes: a plan");
    let factor = |p: Parameter| plan.iter().find(|s| s.parameter == p).map(|s| s.factor);
    assert!(factor(Parameter::GyroBias).is_some_and(|f| f >= 5.0 / 1.2), "{plan:?}");
    assert!(factor(Parameter::AccelBias).is_some_and(|f| f >= 5.0 / 1.2), "{plan:?}");
}

/// Two profiles: the car passes iff the gyro bias is at most half the
/// sheet's; the quadcopter passes at the sheet's value but fails once the
/// gyro bias falls to 0.6 of it or below (a score that worsens as an error
/// shrinks). Every other parameter is irrelevant.
struct NonMonotoneJudge {
    sheet_gyro_bias: f64,
}

impl Judge for NonMonotoneJudge {
    fn profiles(&self) -> Vec<String> {
        vec!["car".into(), "quadcopter".into()]
    }
    fn judge(&self, profile: &str, sds: &imucheck::mc::point::ErrorSds) -> imucheck::advisor::Judgement {
        let k = sds.gyro_bias.amax() / self.sheet_gyro_bias;
        let pass = if profile == "car" { k <= 0.5 } else { k > 0.6 };
        verdict(pass)
    }
}

#[test]
fn limits_and_plans_hold_on_every_profile() {
    // Limits were searched on the failing profiles alone, on the
    // assumption that shrinking an error never hurts a passing one. Here the
    // car alone gives a gyro-bias limit of half the sheet's, at which the
    // quadcopter fails: no gyro-bias limit holds on both, and none may be
    // reported; nor a plan (only the gyro bias matters, and no value of it
    // passes both).
    use imucheck::advisor::evaluate_sizes;
    let path = root().join("datasheets/mpu9150.yaml");
    let sheet = Datasheet::parse(&std::fs::read_to_string(&path).unwrap(), &path).unwrap();
    let judge = NonMonotoneJudge {
        sheet_gyro_bias: sheet.sds.gyro_bias.amax(),
    };
    let r = evaluate_sizes(&judge, &sheet, &[1], Scope::Full, &|_| {}).remove(0);
    let verdicts: Vec<bool> = r.results.iter().map(|(_, j)| j.pass).collect();
    assert_eq!(verdicts, vec![false, true], "fails the car only");
    let car_only = limit_factor(&judge, &["car".into()], &r.sds(), Parameter::GyroBias, false);
    assert!(
        car_only.is_some_and(|k| (0.45..=0.5).contains(&k)),
        "the car alone: {car_only:?}"
    );
    for a in &r.advice {
        if let Some(f) = a.factor {
            let at = a.parameter.scaled(&r.sds(), 1.0 / f);
            assert!(
                judge.profiles().iter().all(|p| judge.judge(p, &at).pass),
                "{a:?} fails a profile"
            );
        }
    }
    let gyro = r.advice.iter().find(|a| a.parameter == Parameter::GyroBias).unwrap();
    assert_eq!(gyro.limit, None, "{gyro:?}");
    assert!(r.plan.is_none(), "{:?}", r.plan);
}

/// Passes while the gyro scale factor and g-sensitivity stay small: a
/// stand-in for a sensor whose verdict rests on figures its datasheet
/// leaves out.
struct HigherOrderJudge;

impl Judge for HigherOrderJudge {
    fn profiles(&self) -> Vec<String> {
        vec!["car".into(), "quadcopter".into()]
    }
    fn judge(&self, _profile: &str, sds: &imucheck::mc::point::ErrorSds) -> imucheck::advisor::Judgement {
        verdict(sds.gyro_ho.scale_factor <= 0.002 && sds.gyro_ho.g_sensitivity <= 1e-4)
    }
}

#[test]
fn a_datasheet_missing_figures_reports_both_outcomes() {
    // The ICM-42688-P passed with five figures assumed at the
    // tactical level and failed once typical consumer figures were given.
    // Both outcomes are reported, and where the verdict turns.
    use imucheck::advisor::evaluate_sizes;
    let sheet = Datasheet::read(&root().join("datasheets/icm42688p.yaml")).unwrap();
    assert_eq!(sheet.missing.len(), 5);
    let r = evaluate_sizes(&HigherOrderJudge, &sheet, &[1], Scope::Full, &|_| {}).remove(0);
    assert!(r.pass(), "at the favourable (tactical) figures it passes");
    let t = r.typical.as_ref().expect("judged at typical consumer figures too");
    assert!(!t.pass(), "at typical consumer figures (0.5 % scale factor) it fails");
    let edge = t.pass_only_if.as_ref().expect("a 'pass only if'");
    assert_eq!(edge.len(), 5);
    // Every missing figure moved the same log-fraction t of its span; the
    // edge passes, and the gyro scale factor is the one that binds: it is
    // within the bisection's resolution (1/32 of the span) below 0.2 %.
    let sf = edge
        .iter()
        .find(|(m, _)| m.field() == "gyroscope.scale_factor")
        .unwrap();
    assert!(
        sf.1 <= 0.002 && sf.1 >= 0.002 / (0.005f64 / 0.0003).powf(1.0 / 32.0),
        "{}",
        sf.1
    );
    let mut at_edge = sheet.sds;
    for (m, v) in edge {
        match m.field() {
            "gyroscope.scale_factor" => at_edge.gyro_ho.scale_factor = *v,
            "gyroscope.g_sensitivity" => at_edge.gyro_ho.g_sensitivity = *v,
            _ => {}
        }
    }
    assert!(HigherOrderJudge.judge("car", &at_edge).pass);
    // At typical values an array shrinks the scale factor by sqrt(N):
    // 0.5 % / sqrt(N) <= 0.2 % first at N = 7 (the g-sensitivity, 0.1
    // deg/s/g / sqrt(N) <= 1e-4 rad/s/(m/s^2), already at 4).
    assert_eq!(t.array_needed, Some(7));
    // And the combined pre-calibration that passes at typical values: the
    // gyro scale factor (0.5 %) cut to 0.2 % at most, so its group by at
    // least 2.5x, and the g-sensitivity (0.1 deg/s/g = 1.78e-4
    // rad/s/(m/s^2)) to 1e-4 at most, 1.78x; minimal, so nothing else.
    let plan = t.plan.as_ref().expect("a plan at typical values");
    let typical = sheet.typical_sds().unwrap();
    assert!(
        HigherOrderJudge
            .judge("car", &imucheck::advisor::plan_point(&typical, plan))
            .pass
    );
    let asked: Vec<(Parameter, f64)> = plan
        .iter()
        .filter(|s| s.factor > 1.0)
        .map(|s| (s.parameter, s.factor))
        .collect();
    let g_sens = 0.1 * std::f64::consts::PI / 180.0 / 9.80665 / 1e-4;
    assert_eq!(asked.len(), 2, "{asked:?}");
    for (p, f) in asked {
        match p {
            Parameter::GyroHigherOrder => assert!((2.5..2.5 * 1.1 * 1.1).contains(&f), "{f}"),
            Parameter::GyroGSensitivity => assert!((g_sens..g_sens * 1.1 * 1.1).contains(&f), "{f}"),
            p => panic!("{p:?} asked for"),
        }
    }
    // A sensor whose file gives every figure has one outcome.
    let full = Datasheet::read(&root().join("datasheets/tactical.yaml")).unwrap();
    assert!(
        evaluate_sizes(&HigherOrderJudge, &full, &[1], Scope::VerdictsOnly, &|_| {})[0]
            .typical
            .is_none()
    );
}

#[test]
fn the_report_states_both_outcomes_of_an_incomplete_datasheet() {
    // The same, through the command line: the ICM-42688-P passes at the
    // assumed figures and fails at typical consumer ones with its own
    // tuning. `--mode table` tries no retuning: JSON says both outcomes,
    // the table says "only if".
    let args = [
        "datasheets/icm42688p.yaml",
        "--profile",
        "car",
        "--mode",
        "table",
        "--no-advice",
    ];
    let out = check(&[&args[..], &["--format", "json"]].concat());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v["sensors"][0];
    assert_eq!(
        (&s["verdict"], &s["verdict_if_typical"]),
        (&serde_json::json!("pass"), &serde_json::json!("fail"))
    );
    assert_eq!(s["typical"]["grade"], "consumer");
    assert_eq!(s["missing"].as_array().unwrap().len(), 5);
    assert!(s["advice"].as_array().unwrap().is_empty(), "--no-advice: verdicts only");
    let table = String::from_utf8(check(&args).stdout).unwrap();
    assert!(
        table.contains("PASS only if") && table.contains("FAILS at typical consumer values"),
        "{table}"
    );
    assert!(table.contains("at assumed figures"), "{table}");
    // With a real Monte Carlo (30 runs) its own tuning fails there too,
    // and a retuning that passes there and as given makes the verdict at
    // typical values a pass; the report names it, and keeps "PASS only
    // if" as the alternative to retuning.
    let mc = ["datasheets/icm42688p.yaml", "--profile", "car", "--runs", "30"];
    let v: serde_json::Value =
        serde_json::from_slice(&check(&[&mc[..], &["--no-advice", "--format", "json"]].concat()).stdout).unwrap();
    let s = &v["sensors"][0];
    assert_eq!(s["typical"]["verdict_own_tuning"], "fail");
    assert_eq!(s["typical"]["retuning"]["passes_at_given"], true);
    assert_eq!(s["verdict_if_typical"], "pass");
    let table = String::from_utf8(check(&mc).stdout).unwrap();
    assert!(
        table.contains("with the filter retuned as for a worse sensor")
            && table.contains("without that retuning, it passes only if:"),
        "{table}"
    );
}

#[test]
fn g_sensitivity_is_advised_on_its_own_line() {
    // A tactical IMU with 0.1 deg/s/g failed while the report
    // blamed the gyro scale factor. Its own line now carries the limit.
    let text = std::fs::read_to_string(root().join("datasheets/tactical.yaml"))
        .unwrap()
        .replace("g_sensitivity: 1 deg/h/g", "g_sensitivity: 0.1 deg/s/g");
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("tactical_g.yaml");
    std::fs::write(&path, text).unwrap();
    let out = check(&[
        path.to_str().unwrap(),
        "--profile",
        "car",
        "--runs",
        "30",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v["sensors"][0];
    // Its own tuning does not pass it (it fails, or stays undecided at
    // 8 x 30 runs; a retuning may rescue it: the headline); the
    // pre-calibration advice is for the own tuning.
    assert!(
        ["fail", "undecided"].contains(&s["verdict_own_tuning"].as_str().unwrap()),
        "{s}"
    );
    let advice = s["advice"].as_array().unwrap();
    let line = |p: &str| advice.iter().find(|a| a["parameter"] == p).unwrap();
    let g = line("gyro_g_sensitivity");
    assert_eq!(g["sufficient"], true, "{g}");
    assert_eq!(g["unit_as_written"], "deg/s/g");
    assert!(
        g["limit_as_written"].as_f64().unwrap() < 0.1 && g["current_as_written"] == 0.1,
        "{g}"
    );
    // The scale factor and cross-axis alone cannot rescue it.
    assert_eq!(line("gyro_higher_order")["sufficient"], false);
    // The cheapest sufficient remedies first: a static test before the g line.
    assert_eq!(advice[0]["sufficient"], true);
}

#[test]
fn a_verdict_within_two_spreads_of_the_line_is_marginal() {
    let j = |score: f64, spread: Option<f64>, diverged: usize| imucheck::advisor::Judgement {
        pass: diverged == 0 && score <= 2.0,
        score,
        worst_state: "bg_z",
        diverged_runs: diverged,
        spread,
        method: imucheck::advisor::Method::MonteCarlo,
        table_marginal: false,
        note: None,
        ..Default::default()
    };
    assert!(j(1.85, Some(0.08), 0).marginal() && j(2.15, Some(0.08), 0).marginal());
    assert!(!j(1.83, Some(0.08), 0).marginal() && !j(2.17, Some(0.08), 0).marginal());
    assert!(!j(1.99, None, 0).marginal(), "no spread, no claim");
    // One or two diverged runs with passing survivors: another seed may have none.
    assert!(j(1.5, None, 1).marginal() && j(1.5, None, 2).marginal());
    assert!(!j(1.5, None, 3).marginal() && !j(2.5, None, 1).marginal());
}

#[test]
fn every_advisor_point_can_be_rerun_by_hand() {
    // `simulate` takes per-axis values and quantization levels
    // now, and each result of `check` carries the command that re-runs it;
    // the same bits go in, so the same score comes out, to the last bit.
    let out = check(&[
        "datasheets/mpu9150.yaml",
        "--array",
        "4",
        "--profile",
        "car",
        "--runs",
        "20",
        "--no-advice",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = &v["sensors"][0]["results"][0];
    let cmd = r["rerun"].as_str().unwrap();
    let words = crate::rerun::shell_words(cmd);
    assert!(words.iter().any(|w| w.contains(',')), "per-axis biases: {words:?}");
    let p = crate::rerun::rerun_json(cmd);
    assert_eq!(p["surviving_score"], r["surviving_score"]);
    assert_eq!(
        (&p["diverged_runs"], &p["worst_state"]),
        (&r["diverged_runs"], &r["worst_state"])
    );
    // The array divides the quantization levels too.
    assert_eq!(p["errors"]["accel_quant"], serde_json::json!(0.005));
}

#[test]
fn a_plot_path_is_checked_before_the_simulation() {
    let base = [
        "simulate",
        "--accel-bias",
        "1 mg",
        "--gyro-bias",
        "10 deg/h",
        "--accel-noise",
        "100 ug/rtHz",
    ];
    for (path, why) in [("x.png", "ending in .svg"), ("/nonexistent/x.svg", "does not exist")] {
        let t = std::time::Instant::now();
        let out = check(
            &[
                &base[..],
                &[
                    "--gyro-noise",
                    "0.01 deg/rth",
                    "--accel-ho",
                    "tactical",
                    "--gyro-ho",
                    "tactical",
                    "--plot",
                    path,
                ],
            ]
            .concat(),
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("--plot") && err.contains(why), "{err}");
        assert!(t.elapsed().as_secs_f64() < 1.0, "refused before simulating");
    }
}

/// A judge whose search steps (a table's best guess) are optimistic: they
/// pass up to twice the gyro bias its verdicts (a fresh Monte Carlo where
/// a table is unsure) pass.
struct OptimisticSearch {
    verdicts: GyroBiasJudge,
}

impl Judge for OptimisticSearch {
    fn profiles(&self) -> Vec<String> {
        self.verdicts.profiles()
    }
    fn judge(&self, profile: &str, sds: &imucheck::mc::point::ErrorSds) -> imucheck::advisor::Judgement {
        self.verdicts.judge(profile, sds)
    }
    fn search(&self, _profile: &str, sds: &imucheck::mc::point::ErrorSds) -> imucheck::advisor::Judgement {
        verdict(sds.gyro_bias.amax() <= 2.0 * self.verdicts.limit)
    }
}

#[test]
fn a_remedy_steered_by_best_guesses_holds_by_the_verdicts() {
    // A limit or array size found on a table's best guesses is checked by
    // the verdicts a report gives; where they do not pass it is searched
    // again on them. Closed form: verdicts pass iff gyro bias <= L, the
    // search's steps iff <= 2L. From 10 L: the search alone finds 0.2 (to
    // 10 %); checked, 0.1. Arrays: the search alone finds 25 (sqrt(25) =
    // 5 >= 10/2), checked 100.
    use imucheck::advisor::{array_needed, checked_array_needed, checked_limit_factor};
    let sheet = Datasheet::parse(
        &std::fs::read_to_string(root().join("datasheets/tactical.yaml")).unwrap(),
        &root().join("datasheets/tactical.yaml"),
    )
    .unwrap();
    let g = sheet.sds.gyro_bias.amax();
    let j = OptimisticSearch {
        verdicts: GyroBiasJudge {
            limit: g / 10.0,
            islands: vec![],
            asked: 0.into(),
        },
    };
    let profiles = j.profiles();
    let alone = limit_factor(&j, &profiles, &sheet.sds, Parameter::GyroBias, false).unwrap();
    assert!((0.2 / RESOLUTION..=0.2).contains(&alone), "{alone}");
    let checked = checked_limit_factor(&j, &profiles, &sheet.sds, Parameter::GyroBias).unwrap();
    assert!((0.1 / RESOLUTION..=0.1).contains(&checked), "{checked}");
    assert_eq!(array_needed(&j, &profiles, &sheet.sds, &[]), Some(25));
    // No Monte Carlo behind these verdicts: the size comes back
    // unconfirmed, as in `--mode table`.
    assert_eq!(
        checked_array_needed(&j, &profiles, &sheet.sds, &[]),
        Some((100, imucheck::advisor::Confirmation::Unconfirmed))
    );
}

#[test]
fn margins_stop_at_the_physical_limits() {
    // A passing sensor was told its accelerometer bias
    // "could be 1000x worse" (over 1 g). With every point passing, each
    // margin stops at its physical limit (1 g of bias, 100 deg/s, ...)
    // or the search's 1000x, whichever comes first, and says which.
    use imucheck::advisor::{Cap, advise};
    let sheet = Datasheet::parse(
        &std::fs::read_to_string(root().join("datasheets/xsens-mti-g.yaml")).unwrap(),
        &root().join("datasheets/xsens-mti-g.yaml"),
    )
    .unwrap();
    let j = GyroBiasJudge {
        limit: f64::INFINITY,
        islands: vec![],
        asked: 0.into(),
    };
    let advice = advise(&j, &j.profiles(), &sheet.sds, true);
    for a in &advice {
        let (k, max) = (1.0 / a.factor.unwrap(), a.parameter.physical_max());
        let now = a.parameter.value(&sheet.sds);
        if now * 1000.0 > max {
            assert_eq!(a.capped, Some(Cap::PhysicalLimit), "{a:?}");
            assert!((k * now - max).abs() <= 1e-9 * max, "{a:?}: {} vs {max}", k * now);
        } else {
            assert_eq!((a.capped, k), (Some(Cap::SearchLimit), 1000.0), "{a:?}");
        }
    }
    let accel = advice.iter().find(|a| a.parameter == Parameter::AccelBias).unwrap();
    assert_eq!(
        accel.capped,
        Some(Cap::PhysicalLimit),
        "the 0.02 m/s^2 bias stops at 1 g"
    );
}

#[test]
fn auto_finds_the_typical_value_array_the_fresh_monte_carlo_finds() {
    // At typical values of the figures it leaves out, auto said
    // "no array up to 1024 passes" for the ICM-20948 where fresh found 12
    // (the table's best guess failed every size). Both modes now agree
    // within the search's 10 %.
    let needed =
        |mode: &str| car_json("datasheets/icm20948.yaml", mode)["sensors"][0]["typical"]["array_needed"].as_u64();
    let (auto, fresh) = (needed("auto"), needed("fresh"));
    let (Some(a), Some(f)) = (auto, fresh) else {
        panic!("auto {auto:?}, fresh {fresh:?}");
    };
    assert!((a as f64 / f as f64 - 1.0).abs() <= 0.1 + 1e-9, "auto {a}, fresh {f}");
}

#[test]
fn auto_and_fresh_give_the_same_pass_only_if_edges() {
    // The "PASS only if" edges of a datasheet that leaves
    // figures out were bisected on the table's best guesses in auto and
    // lay up to 3x from fresh's (ICM-42688-P: accelerometer cross-axis
    // 0.22 % against 0.40 %). Both are now bisected on the verdicts.
    let edges = |mode: &str| -> Vec<f64> {
        car_json("datasheets/icm42688p.yaml", mode)["sensors"][0]["missing"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["pass_only_if_at_most"].as_f64().expect("a pass-only-if edge"))
            .collect()
    };
    let (auto, fresh) = (edges("auto"), edges("fresh"));
    assert_eq!(auto.len(), 5);
    for (a, f) in auto.iter().zip(&fresh) {
        assert!((a / f - 1.0).abs() <= 0.1, "auto {auto:?}, fresh {fresh:?}");
    }
    // Each carries where its pass/fail edge lies; the value
    // that holds (confirmed at seeds 2-5, stepped back where it did not)
    // lies at or below the edge's upper end, on the safe side.
    for m in car_json("datasheets/icm42688p.yaml", "fresh")["sensors"][0]["missing"]
        .as_array()
        .unwrap()
    {
        let (lo, hi, at_most) = (
            m["pass_only_if_edge_low"].as_f64().expect("an edge"),
            m["pass_only_if_edge_high"].as_f64().expect("an edge"),
            m["pass_only_if_at_most"].as_f64().unwrap(),
        );
        assert!(lo <= hi && at_most <= hi * (1.0 + 1e-9), "{m}");
    }
}

/// The JSON report of `sheet` on the car profile in `mode`.
fn car_json(sheet: &str, mode: &str) -> serde_json::Value {
    let out = check(&[sheet, "--profile", "car", "--mode", mode, "--format", "json"]);
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn a_confirmation_that_stops_early_decides_as_the_rule_on_every_seed() {
    // method.md §5 "Confirmation": a remedy holds iff every profile passes
    // at the report's seed and the four after it, and exp(mean + 3 s) of
    // each profile's five ln-scores is at most 2 (s the larger of their
    // SD and largest relative standard error). `confirm` stops a remedy
    // that cannot hold early; its answer must be the rule's, computed
    // here on all ten points, along a gyro-bias line through the edge.
    let car = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
    let quad = PreparedProfile::new("quadcopter", &imucheck::motion::builtin::quadcopter().render()).unwrap();
    let j = MonteCarloJudge::new(vec![car, quad], 32, 1, BiasPsdTuning::default());
    let profiles = j.profiles();
    let (mut held, mut not) = (0, 0);
    for gyro_dph in [400.0, 1000.0, 1600.0, 2000.0, 2400.0, 2800.0, 3600.0] {
        let s = crate::mc_reference::sds(1.0, gyro_dph, Level::Tactical, Level::Tactical);
        let before = j.simulated.load(std::sync::atomic::Ordering::Relaxed);
        let c = imucheck::advisor::confirm(&j, &profiles, &s, None);
        let spent = j.simulated.load(std::sync::atomic::Ordering::Relaxed) - before;
        let rule = profiles.iter().all(|p| {
            let js: Vec<_> = (1..=5).map(|seed| j.judge_full(p, &s, &j.tuning, seed)).collect();
            if js.iter().any(|x| !x.pass) {
                return false;
            }
            let logs: Vec<f64> = js.iter().map(|x| x.score.ln()).collect();
            let mean = logs.iter().sum::<f64>() / 5.0;
            let sd = (logs.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / 4.0).sqrt();
            let rel = js.iter().map(|x| x.spread.unwrap_or(0.0) / x.score).fold(0.0, f64::max);
            (mean + 3.0 * sd.max(rel)).exp() <= 2.0
        });
        assert_eq!(c.holds(), rule, "{gyro_dph} deg/h: {}", c.text());
        if rule {
            held += 1;
            assert_eq!(spent, 10, "{gyro_dph} deg/h: a remedy that holds is simulated in full");
        } else {
            not += 1;
        }
    }
    assert!(held > 0 && not > 0, "the line crosses the edge: {held} held, {not} not");
}
