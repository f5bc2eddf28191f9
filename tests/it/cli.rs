//! The binary as users and scripts drive it: exit statuses, files,
//! and refusals of bad input (file, line/field, exit 2, no panic).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn imucheck(args: &[&str]) -> Output {
    crate::imucheck().args(args).output().unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn write(name: &str, text: &str) -> PathBuf {
    let p = tmp(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Assert a refusal: exit 2, stderr names the file and each of `needles`.
#[track_caller]
fn assert_refused(out: &Output, file: &Path, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "exit status for {}: stderr {err}",
        file.display()
    );
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(
        err.contains(&*file.display().to_string()),
        "message does not name {}: {err}",
        file.display()
    );
    for n in needles {
        assert!(err.contains(n), "message lacks `{n}`: {err}");
    }
}

const GOOD_ROWS: &str = "0,50,0,10,0,0,0,0,0,0\n0.01,50,0,10,0,0,0,0,0,0\n0.02,50,0,10,0,0,0,0,0,0\n";

fn scenario_for(profile: &Path, extra: &str) -> String {
    format!(
        "profile: {}\nmode: ins\nseed: 1\nimu:\n  b_a: [0, 0, 0]\n{extra}",
        profile.display()
    )
}

#[test]
fn malformed_profiles_are_refused_with_file_and_line() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "cols.csv",
            "0,50,0,10,0,0,0,0,0,0\n0.01,50,0,10,0,0,0,0,0\n",
            &[":2:", "9 columns", "exactly 10"],
        ),
        (
            "nan.csv",
            "0,50,0,10,0,0,0,0,0,0\n0.01,50,0,10,NaN,0,0,0,0,0\n",
            &[":2:", "v_N", "not finite"],
        ),
        (
            "text.csv",
            "0,50,0,10,0,0,0,0,0,0\n0.01,50,0,ten,0,0,0,0,0,0\n",
            &[":2:", "height", "not a number"],
        ),
        (
            "time.csv",
            "0,50,0,10,0,0,0,0,0,0\n0.02,50,0,10,0,0,0,0,0,0\n0.01,50,0,10,0,0,0,0,0,0\n",
            &[":3:", "strictly increasing"],
        ),
        ("empty.csv", "", &["at least 2"]),
        (
            "lat.csv",
            "0,95,0,10,0,0,0,0,0,0\n0.01,95,0,10,0,0,0,0,0,0\n",
            &[":1:", "latitude"],
        ),
    ];
    for (name, text, needles) in cases {
        let csv = write(name, text);
        let sc = write(&format!("{name}.yaml"), &scenario_for(&csv, ""));
        let out = imucheck(&["trace", sc.to_str().unwrap(), "--out", tmp("bad_out").to_str().unwrap()]);
        assert_refused(&out, &csv, needles);
    }
}

#[test]
fn malformed_scenarios_are_refused_with_file_and_line_or_field() {
    let csv = write("good.csv", GOOD_ROWS);
    let p = csv.display();
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "unknown_key.yaml",
            scenario_for(&csv, "  b_z: [0, 0, 0]\n"),
            vec![":6:", "unknown field `b_z`"],
        ),
        (
            "top_key.yaml",
            scenario_for(&csv, "gnsss: {}\n"),
            vec![":6:", "unknown field `gnsss`"],
        ),
        (
            "wrong_len.yaml",
            format!("profile: {p}\nmode: ins\nimu:\n  b_a: [1, 2]\n"),
            vec![":4:", "length 2"],
        ),
        (
            "wrong_shape.yaml",
            format!("profile: {p}\nmode: ins\nimu:\n  M_a: [[1, 2, 3], [1, 2, 3]]\n"),
            vec![":4:", "length 2"],
        ),
        (
            "wrong_type.yaml",
            format!("profile: {p}\nmode: ins\nseed: abc\nimu: {{}}\n"),
            vec![":3:"],
        ),
        (
            "bad_mode.yaml",
            format!("profile: {p}\nmode: tight\nimu: {{}}\n"),
            vec![":2:", "tight"],
        ),
        (
            "dup.yaml",
            format!("profile: {p}\nmode: ins\nmode: lc\nimu: {{}}\n"),
            vec![":3:", "duplicate"],
        ),
        (
            "missing.yaml",
            format!("profile: {p}\nimu: {{}}\n"),
            vec!["missing field `mode`"],
        ),
        (
            "negative.yaml",
            format!("profile: {p}\nmode: lc\nimu: {{}}\ngnss:\n  code_track_err_sd: -1\n"),
            vec!["gnss.code_track_err_sd", ">= 0"],
        ),
        (
            "nan.yaml",
            format!("profile: {p}\nmode: ins\nimu:\n  gyro_noise_root_psd: .nan\n"),
            vec!["imu.gyro_noise_root_psd", "finite"],
        ),
        (
            "sats.yaml",
            format!("profile: {p}\nmode: lc\nimu: {{}}\ngnss:\n  no_sat: 2\n"),
            vec!["gnss.no_sat", "4 to 64"],
        ),
        ("not_yaml.yaml", "profile: [unclosed\n".to_string(), vec![":"]),
    ];
    for (name, text, needles) in &cases {
        let sc = write(name, text);
        let out = imucheck(&["trace", sc.to_str().unwrap(), "--out", tmp("bad_out").to_str().unwrap()]);
        assert_refused(&out, &sc, needles);
    }
    // A missing scenario file and a missing profile are named too.
    let out = imucheck(&["trace", "/nonexistent/s.yaml", "--out", "x"]);
    assert_refused(&out, Path::new("/nonexistent/s.yaml"), &[]);
    let sc = write("noprofile.yaml", "profile: /nonexistent/p.csv\nmode: ins\nimu: {}\n");
    let out = imucheck(&["trace", sc.to_str().unwrap(), "--out", tmp("bad_out").to_str().unwrap()]);
    assert_refused(&out, Path::new("/nonexistent/p.csv"), &[]);
    // A relative profile path that is in neither place names
    // the scenario, its field and both paths tried.
    let sc = write("relprofile.yaml", "profile: no_such_prof.csv\nmode: ins\nimu: {}\n");
    let beside = sc.parent().unwrap().join("no_such_prof.csv");
    let out = crate::imucheck()
        .args(["trace", sc.to_str().unwrap(), "--out", tmp("bad_out").to_str().unwrap()])
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    assert_refused(
        &out,
        &sc,
        &[
            "field `profile`",
            "tried `no_such_prof.csv`",
            &beside.display().to_string(),
            "beside the scenario",
        ],
    );
}

#[test]
fn oversized_yaml_is_refused_quickly() {
    let big = format!("profile: car\nmode: ins\nimu: {{}}\n#{}\n", "x".repeat(1_100_000));
    let sc = write("big.yaml", &big);
    let out = imucheck(&["trace", sc.to_str().unwrap(), "--out", tmp("bad_out").to_str().unwrap()]);
    assert_refused(&out, &sc, &["limited to"]);
}

#[test]
fn resource_bombs_are_refused_at_once_with_a_message() {
    // Each is refused (exit 2, a message naming the input and
    // the limit) long before it could cost anything. The bound asserted is
    // a generous 5 s against hangs; measured, each takes milliseconds.
    let check = |args: &[&str], needles: &[&str]| {
        let t = std::time::Instant::now();
        let out = crate::imucheck()
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        let took = t.elapsed();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        for n in needles {
            assert!(err.contains(n) && !err.contains("panicked"), "{args:?}: {err}");
        }
        assert!(took.as_secs_f64() < 5.0, "{args:?} took {took:?}");
    };
    // A 20 MB datasheet.
    let big = write("big-sheet.yaml", &format!("name: x\n#{}\n", "x".repeat(20 << 20)));
    check(&[big.to_str().unwrap()], &["big-sheet.yaml", "limited to"]);
    // A 2 GB profile CSV (sparse: no disk used).
    let huge = tmp("huge.csv");
    std::fs::File::create(&huge).unwrap().set_len(2 << 30).unwrap();
    let mut sim: Vec<&str> = vec!["simulate", "--profile", huge.to_str().unwrap()];
    sim.extend_from_slice(&TACTICAL);
    check(&sim, &["huge.csv", "limited to"]);
    // An alias bomb (a billion laughs) in a datasheet.
    let mut bomb = String::from("a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n");
    for i in 1..10 {
        let refs = vec![format!("*a{}", i - 1); 10].join(", ");
        bomb += &format!("a{i}: &a{i} [{refs}]\n");
    }
    bomb += "name: *a9\n";
    let bomb = write("bomb.yaml", &bomb);
    check(&[bomb.to_str().unwrap()], &["bomb.yaml", "aliases are limited"]);
    // A 10,000-sensor array, in the file and on the command line.
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("datasheets/tactical.yaml")).unwrap()
        + "array: 10000\n";
    let arr = write("array-10000.yaml", &text);
    check(&[arr.to_str().unwrap()], &["array-10000.yaml", "array", "1024"]);
    check(
        &["datasheets/tactical.yaml", "--array", "10000"],
        &["--array", "1 to 1024"],
    );
    // --runs 100000000.
    check(
        &["datasheets/tactical.yaml", "--runs", "100000000"],
        &["--runs", "1 to 100000"],
    );
    // A device or a pipe where a file belongs (it would never end).
    check(&["/dev/zero"], &["/dev/zero", "not a regular file"]);
    let mut sim: Vec<&str> = vec!["simulate", "--profile", "/dev/zero"];
    sim.extend_from_slice(&TACTICAL);
    check(&sim, &["/dev/zero", "not a regular file"]);
    // An array list of 10,000 sizes.
    let sizes: Vec<String> = (0..10_000).map(|i| (i % 1024 + 1).to_string()).collect();
    let list = sizes.join(",");
    check(
        &["datasheets/tactical.yaml", "--array", &list],
        &["--array", "distinct sizes", "at most 32"],
    );
}

#[test]
fn ctrl_c_stops_long_work_without_a_partial_file() {
    // Legitimate large work (here 20,000 runs with a plot) stopped in the
    // middle of its simulation leaves no file: the SVG is written only
    // once the point is done. (A stop in the middle of the write itself
    // leaves the target whole or absent: the text goes to a file beside
    // it, renamed over it, `files::replace_file` and its unit tests.)
    // Sent as SIGTERM, whose default action
    // is Ctrl-C's (SIGINT's): a test run started in the background (as CI
    // may start it) inherits SIGINT ignored, so SIGINT would not stop it.
    let svg = tmp("interrupted.svg");
    let _ = std::fs::remove_file(&svg);
    let mut child = crate::imucheck()
        .arg("simulate")
        .args(TACTICAL)
        .args(["--runs", "20000", "--plot", svg.to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    let sent = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let status = child.wait().unwrap();
    assert!(!status.success(), "stopped before the end: {status:?}");
    assert!(!svg.exists(), "no partial plot after the interruption");
    assert!(
        !imucheck::files::partial_path(&svg).exists(),
        "nor a partial file beside it"
    );
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(imucheck(&["trace"]).status.code(), Some(2));
    assert_eq!(imucheck(&["profile", "helicopter"]).status.code(), Some(2));
    assert_eq!(imucheck(&["--help"]).status.code(), Some(0));
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn trace_writes_the_oracle_file_set() {
    let yaml = crate::oracle_trace::case_yaml("c");
    let sc = write("case_c.yaml", &yaml);
    let dir = tmp("case_c_out");
    let out = imucheck(&["trace", sc.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    for (f, rows) in [
        ("errors.csv", 6001),
        ("profile.csv", 6001),
        ("imu_bias_est.csv", 121),
        ("kf_sd.csv", 121),
        ("clock.csv", 121),
    ] {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        let ours = text.lines().next().unwrap().to_string();
        let prefix = "lc_c_profile1_deterministic";
        let theirs = std::fs::read_to_string(crate::oracle::path(&format!("{prefix}_{}", f))).unwrap();
        assert_eq!(ours, theirs.lines().next().unwrap(), "{f} header");
        assert_eq!(text.lines().count() - 1, rows, "{f} rows");
    }
}

#[test]
fn profile_export_round_trips_and_reports_statistics() {
    let path = tmp("car.csv");
    let out = imucheck(&["profile", "car", "--out", path.to_str().unwrap(), "--stats"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let k_f: f64 = stdout
        .lines()
        .find(|l| l.starts_with("k_f"))
        .unwrap()
        .split_whitespace()
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!((k_f - 0.1058).abs() < 0.1 * 0.1058, "{stdout}");
    let p = imucheck::motion::profile::Profile::read_csv(&path).unwrap();
    assert_eq!(p.rows.len(), 17_501);
    assert_eq!(p.duration(), 175.0);
}

const TACTICAL: [&str; 12] = [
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
];

fn simulate(extra: &[&str], threads: Option<&str>) -> Output {
    let mut cmd = crate::imucheck();
    cmd.arg("simulate").args(TACTICAL).args(extra);
    if let Some(t) = threads {
        cmd.env("RAYON_NUM_THREADS", t);
    }
    cmd.output().unwrap()
}

fn json_without_timing(out: &Output) -> String {
    let text = String::from_utf8_lossy(&out.stdout);
    text.lines()
        .filter(|l| !l.contains("\"elapsed_s\""))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn simulate_json_is_identical_at_any_thread_count() {
    let a = simulate(&["--runs", "12", "--format", "json", "--seed", "3"], Some("1"));
    for t in ["2", "8"] {
        let b = simulate(&["--runs", "12", "--format", "json", "--seed", "3"], Some(t));
        assert_eq!(a.status.code(), b.status.code());
        assert_eq!(json_without_timing(&a), json_without_timing(&b), "{t} threads");
    }
    let c = simulate(&["--runs", "12", "--format", "json", "--seed", "4"], Some("2"));
    assert_ne!(json_without_timing(&a), json_without_timing(&c), "the seed must matter");
}

#[test]
fn check_output_is_identical_at_1_2_and_8_threads() {
    // `check`: fresh Monte Carlo (with advice searches) and
    // the table (with its fallback) give the same bytes at any thread
    // count, in JSON and on the terminal.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let run = |threads: &str, args: &[&str]| {
        crate::imucheck()
            .args(args)
            .current_dir(root)
            .env("RAYON_NUM_THREADS", threads)
            .env("COLUMNS", "120")
            .output()
            .unwrap()
    };
    let cases: [&[&str]; 3] = [
        &[
            "datasheets/xsens-mti-g.yaml",
            "--profile",
            "car",
            "--mode",
            "fresh",
            "--runs",
            "12",
            "--format",
            "json",
        ],
        &[
            "datasheets/mpu9150.yaml",
            "datasheets/xsens-mti-g.yaml",
            "--array",
            "1,4",
            "--profile",
            "car",
            "--format",
            "json",
        ],
        &["datasheets/mpu9250.yaml", "--array", "1,64", "--profile", "car"],
    ];
    for args in cases {
        let one = run("1", args);
        // Run, not refused (2): a verdict's status (0, 1, 3, 4).
        assert!(
            one.status.code().unwrap() != 2,
            "{}",
            String::from_utf8_lossy(&one.stderr)
        );
        for t in ["2", "8"] {
            let other = run(t, args);
            assert_eq!(one.status.code(), other.status.code(), "{args:?}");
            // The JSON's timings (`elapsed_s`) aside.
            let same = |o: &std::process::Output| {
                String::from_utf8_lossy(&o.stdout)
                    .lines()
                    .filter(|l| !l.contains("\"elapsed_s\""))
                    .collect::<Vec<_>>()
                    .join("\n")
            };
            assert!(same(&one) == same(&other), "{args:?}: {t} threads differ");
        }
    }
}

#[test]
fn simulate_json_follows_the_interface() {
    let out = simulate(&["--runs", "20", "--format", "json"], None);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "profile",
        "runs",
        "seed",
        "pass",
        "score",
        "worst_state",
        "exceed_fraction",
        "states",
        "diverged_runs",
        "elapsed_s",
        "filter",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(v["profile"], "car");
    assert_eq!(v["runs"], 20);
    assert_eq!(v["pass"], true);
    assert_eq!(v["filter"]["bias_psd_rule"], "designer");
    assert_eq!(v["filter"]["tuning_rule"], "designer");
    assert_eq!(v["filter"]["tuned_for"], serde_json::Value::Null);
    assert_eq!(v["filter"]["bias_psd_time_s"], 1000.0);
    assert_eq!(v["filter"]["accel_bias_psd"].as_array().unwrap().len(), 3);
    let states = v["states"].as_array().unwrap();
    assert_eq!(states.len(), 15);
    assert_eq!(states[0]["name"], "att_x");
    assert_eq!(states[14]["name"], "bg_z");
    // score is the worst state's; pass iff score <= 2 iff exceed_fraction <= 0.05.
    let max = states.iter().map(|s| s["score"].as_f64().unwrap()).fold(0.0, f64::max);
    assert_eq!(v["score"].as_f64().unwrap(), max);
}

#[test]
fn simulate_exit_status_is_the_verdict() {
    let fail = simulate(&["--runs", "8", "--gyro-bias", "20 deg/s"], None);
    assert_eq!(fail.status.code(), Some(1), "{}", String::from_utf8_lossy(&fail.stdout));
    assert!(String::from_utf8_lossy(&fail.stdout).starts_with("FAIL"));
    let plot = tmp("point.svg");
    let pass = simulate(
        &[
            "--runs",
            "8",
            "--profile",
            "quadcopter",
            "--plot",
            plot.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(pass.status.code(), Some(0), "{}", String::from_utf8_lossy(&pass.stdout));
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("RMSE over runs") && svg.trim_end().ends_with("</svg>"));
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn simulate_accepts_a_groves_csv_profile() {
    let p = crate::oracle::profile_path("Profile_1.csv");
    let out = simulate(
        &["--runs", "4", "--profile", p.to_str().unwrap(), "--format", "json"],
        None,
    );
    assert!(
        out.status.code().unwrap() < 2,
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["profile"], p.to_str().unwrap());
}

#[test]
fn simulate_refuses_bad_values_naming_the_option() {
    let cases: &[(&[&str], &str, &str)] = &[
        (&["--accel-bias", "1 deg/s"], "--accel-bias", "angular rate"),
        (&["--gyro-bias", "-10 deg/h"], "--gyro-bias", "negative"),
        (&["--accel-noise", "NaN ug/rtHz"], "--accel-noise", "not a number"),
        (&["--gyro-noise", "0.01"], "--gyro-noise", "no unit"),
        (&["--runs", "0"], "--runs", "1 to"),
        (&["--runs", "ten"], "--runs", "whole number"),
        (&["--accel-ho", "ultra"], "--accel-ho", "not a level"),
        (&["--accel-sf", "1 %"], "--accel-ho", "not both"),
        (&["--accel-bias-psd", "-1"], "--accel-bias-psd", "> 0"),
        (
            &["--gyro-bias-psd", "1e-12 m^2/s^5"],
            "--gyro-bias-psd",
            "allowed: rad^2/s^3",
        ),
        (&["--profile", "/nonexistent/x.csv"], "/nonexistent/x.csv", ""),
    ];
    for (extra, needle, why) in cases {
        let out = simulate(extra, None);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(
            err.contains(needle) && err.contains(why) && !err.contains("panicked"),
            "{extra:?}: {err}"
        );
    }
    // A missing parameter is named.
    let out = crate::imucheck()
        .args(["simulate", "--gyro-bias", "1 deg/h"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("--accel") && err.contains("required"), "{err}");
}

#[test]
fn clap_definition_is_consistent() {
    use clap::CommandFactory;
    imucheck::cli::Cli::command().debug_assert();
}

#[test]
fn a_point_with_diverged_runs_reports_no_score_so_pass_iff_score_at_most_2() {
    // A point whose runs partly blew up reported the survivors'
    // score next to `pass: false`, so "pass iff score <= 2" did not hold.
    // Now `score` is null whenever a run diverged and the survivors' score
    // is `surviving_score`; the text says "diverged".
    let point = |extra: &[&str]| {
        let mut args = vec!["simulate", "--profile", "car", "--runs", "20", "--format", "json"];
        args.extend_from_slice(extra);
        let out = imucheck(&args);
        // Exit 0 on pass, 1 on fail.
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let consumer = [
        "--accel-bias",
        "150 mg",
        "--gyro-bias",
        "20 deg/s",
        "--accel-noise",
        "400 ug/rtHz",
        "--gyro-noise",
        "0.6 deg/rth",
        "--accel-ho",
        "very-high",
        "--gyro-ho",
        "very-high",
    ];
    let diverging = point(&consumer);
    let passing = point(&TACTICAL);
    assert!(
        diverging["diverged_runs"].as_u64().unwrap() > 0,
        "the consumer point has diverged runs"
    );
    assert!(diverging["score"].is_null());
    assert!(
        diverging["surviving_score"].as_f64().is_some(),
        "some runs survived: {diverging}"
    );
    assert_eq!(passing["diverged_runs"], 0);
    assert_eq!(passing["score"], passing["surviving_score"]);
    for v in [&diverging, &passing] {
        let pass = v["pass"].as_bool().unwrap();
        assert_eq!(pass, v["score"].as_f64().is_some_and(|s| s <= 2.0), "{v}");
    }
    let text = imucheck(&[&["simulate", "--profile", "car", "--runs", "20"][..], &consumer[..]].concat());
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.starts_with("FAIL") && text.contains("score diverged ("), "{text}");
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    // `imucheck ... | head` exited 101 with a panic. The
    // reader closes the pipe before the report is written (the Monte Carlo
    // takes longer than the spawn); the command ends with its verdict's
    // status (0: the tactical IMU passes), nothing on stderr.
    let mut child = crate::imucheck()
        .args([
            "simulate",
            "--runs",
            "4",
            "--accel-bias",
            "1 mg",
            "--gyro-bias",
            "10 deg/h",
        ])
        .args(["--accel-noise", "100 ug/rtHz", "--gyro-noise", "0.01 deg/rth"])
        .args(["--accel-ho", "tactical", "--gyro-ho", "tactical"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the pipe's only reader: closed
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{:?}: {err}", out.status);
    assert!(err.is_empty(), "nothing on stderr: {err}");
}

#[test]
fn a_table_pass_the_table_is_unsure_of_exits_3_and_a_sure_one_0() {
    // interface.md "Exit status". A reproducer on the quadcopter
    // table: between levels, near 2 within the measured spreads, so the
    // table's PASS is marginal; the HG1700 is a confident pass.
    let sheet = write(
        "reproducer.yaml",
        "name: reproducer\nsource: a found case\naccelerometer:\n  bias: 0.1 mg\n  noise: 400 ug/rtHz\n  scale_factor: 0.061 %\n  cross_axis: 0.0251 %\ngyroscope:\n  bias: 2575 deg/h\n  noise: 0.01 deg/rth\n  scale_factor: 0.03 %\n  cross_axis: 0.02 %\n  g_sensitivity: 1 deg/h/g\n",
    );
    let s = sheet.to_str().unwrap();
    let out = imucheck(&[
        s,
        "--profile",
        "quadcopter",
        "--mode",
        "table",
        "--no-advice",
        "--format",
        "json",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("\"verdict\": \"pass\"") && text.contains("\"confidence\": \"marginal\""),
        "{text}"
    );
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
    let out = imucheck(&["datasheets/hg1700.yaml", "--mode", "table", "--no-advice"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn a_pass_that_fails_at_typical_values_of_the_figures_left_out_exits_4() {
    // interface.md "Exit status": the ICM-42688-P leaves its scale
    // factors, cross-axis and g-sensitivity out; it passes at the tactical
    // values and fails at typical consumer ones, and `--mode table` tries
    // no retuning there, so a CI script sees 4. (In auto and fresh modes a
    // retuning covers both: tests/it/tuning.rs.)
    let out = imucheck(&[
        "datasheets/icm42688p.yaml",
        "--mode",
        "table",
        "--no-advice",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v["sensors"][0];
    assert_eq!(
        (s["verdict"].as_str(), s["verdict_if_typical"].as_str()),
        (Some("pass"), Some("fail"))
    );
    assert_eq!(out.status.code(), Some(4), "{}", String::from_utf8_lossy(&out.stderr));
    // A tactical-grade datasheet has one outcome (its missing figures are
    // typical at the tactical level): the HG9900 exits 0.
    let out = imucheck(&["datasheets/hg9900.yaml", "--mode", "table", "--no-advice"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn long_work_is_announced_before_it_starts() {
    // A point of 100,000 full runs: its estimate (points x runs x a rate
    // measured on a few runs first) is the first line on stderr, piped or
    // not, a second into the work (interface.md "Progress"); the run is
    // then stopped.
    use std::io::{BufRead, BufReader};
    let mut child = crate::imucheck()
        .args([
            "datasheets/hg1700.yaml",
            "--runs",
            "100000",
            "--fixed-runs",
            "--profile",
            "car",
            "--no-advice",
        ])
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stderr.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let _ = child.kill();
    let _ = child.wait();
    assert!(line.contains("Monte Carlo point of 100000 runs ahead: about"), "{line}");
}

#[test]
fn every_commands_help_lists_the_exit_statuses_interface_md_gives_it() {
    // docs/interface.md "Exit status": the table, in order.
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/interface.md")).unwrap();
    let table = &doc[doc.find("## Exit status").unwrap()..];
    let start = table.find("| status |").unwrap();
    let table = &table[start..start + table[start..].find("\n\n").unwrap()];
    let statuses: Vec<u8> = table
        .lines()
        .filter_map(|l| l.strip_prefix("| ")?.split(' ').next()?.parse().ok())
        .collect();
    assert_eq!(statuses, [0, 1, 2, 3, 4, 5], "the table's statuses, in order");
    let listed = |args: &[&str]| -> Vec<u8> {
        let out = imucheck(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        let block = &text[text
            .find("Exit status:")
            .unwrap_or_else(|| panic!("{args:?}: no exit statuses\n{text}"))..];
        // Each status starts its line (`  N  meaning`); a long meaning
        // wraps onto indented lines; a blank line ends the list.
        block
            .lines()
            .skip(1)
            .take_while(|l| !l.trim().is_empty())
            .filter_map(|l| {
                let (n, tail) = l.strip_prefix("  ")?.split_once("  ")?;
                (!tail.starts_with(' ')).then(|| n.parse().ok()).flatten()
            })
            .collect()
    };
    assert_eq!(listed(&["--help"]), statuses);
    assert_eq!(listed(&["check", "--help"]), statuses);
    assert_eq!(listed(&["simulate", "--help"]), [0, 1, 2]);
    assert_eq!(listed(&["trace", "--help"]), [0, 1, 2]);
    for c in ["profile", "boundary", "cache", "completions", "man"] {
        assert_eq!(listed(&[c, "--help"]), [0, 2], "{c}");
    }
}

#[test]
fn the_did_you_mean_list_of_commands_is_clap_s_own() {
    let mut clap: Vec<String> = imucheck::cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .chain(["help".to_string()])
        .collect();
    let mut ours: Vec<String> = imucheck::cli::options::COMMANDS.iter().map(|c| c.to_string()).collect();
    clap.sort();
    ours.sort();
    assert_eq!(ours, clap);
}

#[test]
fn the_man_page_is_the_clap_definitions_with_every_exit_status_and_renders_in_man() {
    let out = imucheck(&["man"]);
    assert_eq!(out.status.code(), Some(0));
    let page = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        page.starts_with(".ie") && page.contains(".TH IMUCHECK 1"),
        "{}",
        &page[..200]
    );
    // One preamble, then the sections in man(7)'s order.
    assert_eq!(page.matches(".ds Aq").count(), 2, "one preamble");
    let at = |s: &str| page.find(s).unwrap_or_else(|| panic!("no {s}"));
    let order = [
        ".SH NAME",
        ".SH SYNOPSIS",
        ".SH DESCRIPTION",
        ".SH OPTIONS",
        ".SH SUBCOMMANDS",
        ".SH UNITS",
        ".SH \"EXIT STATUS\"",
        ".SH VERSION",
        ".SH \"SEE ALSO\"",
    ];
    assert!(order.windows(2).all(|w| at(w[0]) < at(w[1])), "sections in order");
    // Every option of `check` is there, each exit status of --help.
    for arg in imucheck::cli::command().get_arguments() {
        if let Some(long) = arg.get_long() {
            assert!(
                page.contains(&format!("\\fB\\-\\-{}\\fR", long.replace('-', "\\-"))),
                "--{long}"
            );
        }
    }
    let exits = page.split(".SH \"EXIT STATUS\"").nth(1).unwrap_or_default();
    let codes: Vec<&str> = exits
        .lines()
        .filter_map(|l| l.strip_prefix("\\fB")?.strip_suffix("\\fR"))
        .collect();
    assert_eq!(codes, ["0", "1", "2", "3", "4", "5"]);
    // A command's own page; an unknown one is refused, naming those there are.
    let sim = String::from_utf8_lossy(&imucheck(&["man", "simulate"]).stdout).to_string();
    assert!(
        sim.contains(".TH IMUCHECK\\-SIMULATE 1") || sim.contains(".TH IMUCHECK-SIMULATE 1"),
        "{}",
        &sim[..300]
    );
    assert!(sim.contains("\\fBimucheck simulate\\fR"), "its synopsis");
    let bad = imucheck(&["man", "simulat"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("allowed: profile"));
    // man(1) reads it, where installed: the page as a reader sees it.
    let file = std::env::temp_dir().join(format!("imucheck-{}.1", std::process::id()));
    std::fs::write(&file, &page).expect("page written");
    if let Ok(shown) = std::process::Command::new("man")
        .arg("-l")
        .arg(&file)
        .env("MANWIDTH", "80")
        .output()
    {
        let text = String::from_utf8_lossy(&shown.stdout);
        if shown.status.success() {
            assert!(text.contains("EXIT STATUS") && text.contains("--format"), "{text}");
        }
    }
    let _ = std::fs::remove_file(&file);
}

#[test]
fn a_mistyped_motion_name_is_told_the_built_in_it_is_close_to() {
    for (typed, meant) in [
        ("carr", "car"),
        ("quadcoptr", "quadcopter"),
        ("Robot", "robot"),
        ("fixedwing", "fixed-wing"),
    ] {
        let out = imucheck(&["datasheets/hg1700.yaml", "--profile", typed, "--no-advice"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{typed}: {err}");
        assert!(err.contains(&format!("did you mean `{meant}`?")), "{typed}: {err}");
    }
    // Far from every name: no guess.
    let out = imucheck(&["profile", "helicopter"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(!err.contains("did you mean"), "{err}");
}

#[test]
fn a_built_in_motion_exported_and_read_back_is_judged_named_by_its_file() {
    // `profile car --out car.csv`, then `--profile car.csv`: the same
    // motion, told from the built-in by its file name (no table answers
    // for it: a fresh Monte Carlo).
    let dir = std::env::temp_dir().join(format!("imucheck-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("car.csv");
    let out = imucheck(&["profile", "car", "--out", csv.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let out = imucheck(&[
        "datasheets/hg1700.yaml",
        "--profile",
        csv.to_str().unwrap(),
        "--no-advice",
        "--format",
        "json",
    ]);
    assert!(
        out.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = v.to_string();
    assert!(text.contains("\"car.csv\""), "named by its file: {text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_percent_of_full_scale_figure_is_noted_to_its_few_digits() {
    // 0.1 %FS of 2000 deg/s is 2 deg/s = 0.034906585... rad/s: said to
    // four significant digits, not sixteen.
    let sheet = write(
        "fs.yaml",
        "name: fs\nsource: a test\naccelerometer:\n  bias: 1 mg\n  noise: 100 ug/rtHz\ngyroscope:\n  range: 2000 deg/s\n  bias: 0.1 %FS\n  noise: 0.01 deg/rth\n",
    );
    let out = imucheck(&[
        sheet.to_str().unwrap(),
        "--mode",
        "table",
        "--no-advice",
        "--format",
        "json",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    // (The rerun commands keep every digit: they must reproduce the run.)
    assert!(
        text.contains("read as that share of the full-scale range (`range:`), 0.03491 rad/s\""),
        "{text}"
    );
}
