//! The richer filters in `check` and `boundary build` (§3,
//! §5): the third remedy in the report, a table built with a variant and
//! used only with it.

use crate::advisor::{check, root};

/// A temporary file of `text` named `name` in the test's own folder.
fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("imucheck-filters-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The study's least accelerometer bias and noises (1 mg, 100 ug/rtHz,
/// 0.01 deg/rth), its high higher-order level (docs/method.md §3:
/// accelerometer 2 % scale factor, 0.75 % cross-axis; gyro 2 %, 1.5 %,
/// 50 deg/h/g) and a gyro bias of 8000 deg/h.
const HIGH: &str = "name: High higher-order test IMU
source: the study's high higher-order level, docs/method.md §3
sigma: 1
grade: industrial
accelerometer:
  bias: 1 mg
  noise: 100 ug/rtHz
  scale_factor: 2 %
  cross_axis: 0.75 %
gyroscope:
  bias: 8000 deg/h
  noise: 0.01 deg/rth
  scale_factor: 2 %
  cross_axis: 1.5 %
  g_sensitivity: 50 deg/h/g
";

#[test]
fn the_third_remedy_names_the_smallest_filter_that_passes_and_what_the_others_still_need() {
    // docs/variant-prediction.txt: at the high level on the car the basic
    // filter and `sf` (which leaves the cross-coupling out) fail at every
    // gyro bias, `sfc` passes up to 8192 deg/h; at 8000 deg/h no retuning
    // rescues the basic filter either. The report says so, and what `sf` still
    // needs; its verdicts are those `simulate --filter` gives at the same
    // point and seed (the same runs: reproducible), and a limit it offers
    // passes there with that filter (a remedy a user can rely on).
    let sheet = temp_file("high.yaml", HIGH);
    let s = sheet.to_str().unwrap();
    let out = check(&[
        s,
        "--profile",
        "car",
        "--filter",
        "basic,sf,sfc",
        "--no-advice",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let sensor = &json["sensors"][0];
    assert_eq!(sensor["filter_variant"], "basic");
    assert_eq!(sensor["verdict"], "fail");
    let filters = sensor["filters"].as_array().unwrap();
    let names: Vec<&str> = filters.iter().map(|f| f["filter"].as_str().unwrap()).collect();
    assert_eq!(names, ["sf", "sfc"]);
    assert_eq!(filters[0]["states"], 21);
    assert_eq!(filters[0]["passes_without_precalibration"], false);
    assert_eq!(filters[1]["passes_without_precalibration"], true);
    assert_eq!(filters[1]["report"]["filter_variant"], "sfc");
    // The same verdict as simulate's at the point, to the printed digits.
    let sfc_score = filters[1]["report"]["results"][0]["score"].as_f64().unwrap();
    let sim = crate::imucheck()
        .args([
            "simulate",
            "--profile",
            "car",
            "--accel-bias",
            "1 mg",
            "--gyro-bias",
            "8000 deg/h",
            "--accel-noise",
            "100 ug/rtHz",
            "--gyro-noise",
            "0.01 deg/rth",
            "--accel-ho",
            "high",
            "--gyro-ho",
            "high",
            "--filter",
            "sfc",
            "--runs",
            &filters[1]["report"]["results"][0]["runs"].to_string(),
            "--format",
            "json",
        ])
        .current_dir(root())
        .output()
        .unwrap();
    let sim: serde_json::Value = serde_json::from_slice(&sim.stdout).unwrap();
    let sim_score = sim["score"].as_f64().unwrap();
    // The report's own re-run command names the filter and gives the
    // same score bit for bit (the same SDs, runs, seed and filter).
    let rerun = filters[1]["report"]["results"][0]["rerun"].as_str().unwrap();
    assert!(rerun.ends_with(" --filter sfc"), "{rerun}");
    let again = crate::rerun::rerun_json(rerun);
    assert_eq!(again["filter_variant"], "sfc");
    assert_eq!(again["score"].as_f64(), Some(sfc_score), "{rerun}");
    let basic_rerun = sensor["results"][0]["rerun"].as_str().unwrap();
    assert!(!basic_rerun.contains("--filter"), "{basic_rerun}");
    assert!(
        (sim_score / sfc_score - 1.0).abs() < 1e-3,
        "check {sfc_score} vs simulate {sim_score}"
    );
    // The terminal report names the remedy (`sf` left out here: its
    // retuning search is the slow part).
    let text = check(&[s, "--profile", "car", "--filter", "basic,sfc", "--no-advice"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("with the sfc (33 states) filter the sensor passes without any pre-calibration"),
        "{text}"
    );
}

#[test]
fn a_table_built_with_a_richer_filter_answers_for_that_filter_only() {
    // `boundary build --filter sf` on a 6-point grid (one shard, merged),
    // then `check --filter sf --table` answers the tactical IMU (on a grid
    // point) from it with the same score a fresh `sf` Monte Carlo gives;
    // the basic filter refuses it, and `--mode table --filter sf` without
    // a table is refused (the shipped tables hold the basic filter).
    let grid = temp_file(
        "small.grid",
        "# grid accel_ho: 0\n# grid gyro_ho: 0\n# grid accel_noise_ug_rthz: 100\n# grid gyro_noise_deg_rth: 0.01\n# grid accel_bias_mg: 1 100\n# grid gyro_bias_deg_h: 10 1000 30000\n",
    );
    let dir = grid.parent().unwrap().to_path_buf();
    let (g, shard, table) = (grid.to_str().unwrap(), dir.join("car-sf.1.tsv"), dir.join("car-sf.tsv"));
    for f in [&shard, &table] {
        let _ = std::fs::remove_file(f);
    }
    let (sh, t) = (shard.to_str().unwrap(), table.to_str().unwrap());
    let run = |args: &[&str]| check(args);
    let o = run(&[
        "boundary",
        "build",
        "--profile",
        "car",
        "--grid",
        g,
        "--filter",
        "sf",
        "--shard",
        "1/1",
        "--out",
        sh,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    // A merge without the filter finds another header.
    let o = run(&["boundary", "merge", "--profile", "car", "--grid", g, "--out", t, sh]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    let o = run(&[
        "boundary",
        "merge",
        "--profile",
        "car",
        "--grid",
        g,
        "--filter",
        "sf",
        "--out",
        t,
        sh,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&table).unwrap();
    assert!(text.contains("\n# filter: sf (21 states"), "{}", &text[..600]);
    let o = run(&[
        "datasheets/tactical.yaml",
        "--profile",
        "car",
        "--filter",
        "sf",
        "--table",
        t,
        "--mode",
        "table",
        "--no-advice",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let result = &json["sensors"][0]["results"][0];
    assert_eq!(result["method"], "table", "{result}");
    assert_eq!(json["sensors"][0]["filter_variant"], "sf");
    let from_table = result["score"].as_f64().unwrap();
    let fresh = run(&[
        "datasheets/tactical.yaml",
        "--profile",
        "car",
        "--filter",
        "sf",
        "--mode",
        "fresh",
        "--fixed-runs",
        "--no-advice",
        "--format",
        "json",
    ]);
    let fresh: serde_json::Value = serde_json::from_slice(&fresh.stdout).unwrap();
    let fresh_score = fresh["sensors"][0]["results"][0]["score"].as_f64().unwrap();
    assert!(
        (from_table / fresh_score - 1.0).abs() < 1e-5,
        "table {from_table} vs fresh {fresh_score}"
    );
    // The basic filter refuses the sf table.
    let o = run(&[
        "datasheets/tactical.yaml",
        "--profile",
        "car",
        "--table",
        t,
        "--no-advice",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("built with the sf filter") && err.contains("--filter sf"),
        "{err}"
    );
    // No table holds sf for the quadcopter.
    let o = run(&[
        "datasheets/tactical.yaml",
        "--profile",
        "quadcopter",
        "--filter",
        "sf",
        "--mode",
        "table",
        "--no-advice",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no table for the quadcopter profile"), "{err}");
}

#[test]
fn check_refuses_a_filter_that_is_not_one() {
    let o = check(&["datasheets/tactical.yaml", "--filter", "basic,kalman", "--no-advice"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--filter") && err.contains("`kalman` is not a filter; allowed: basic, sf, sfc, full"),
        "{err}"
    );
}
