//! The binary as users and scripts drive it: exit statuses, files,
//! and refusals of bad input (file, line/field, exit 2, no panic).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn imucheck(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_imucheck"))
        .args(args)
        .output()
        .unwrap()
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
}

#[test]
fn oversized_yaml_is_refused_quickly() {
    let big = format!("profile: car\nmode: ins\nimu: {{}}\n#{}\n", "x".repeat(1_100_000));
    let sc = write("big.yaml", &big);
    let out = imucheck(&["trace", sc.to_str().unwrap(), "--out", tmp("bad_out").to_str().unwrap()]);
    assert_refused(&out, &sc, &["limited to"]);
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(imucheck(&["trace"]).status.code(), Some(2));
    assert_eq!(imucheck(&["profile", "helicopter"]).status.code(), Some(2));
    assert_eq!(imucheck(&["--help"]).status.code(), Some(0));
}

#[test]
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
    let p = imucheck::profile::Profile::read_csv(&path).unwrap();
    assert_eq!(p.rows.len(), 17_501);
    assert_eq!(p.duration(), 175.0);
}
