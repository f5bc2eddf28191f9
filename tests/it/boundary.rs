//! The boundary table's files (issue 10): built point by point, resumed
//! after a kill, sharded and merged, all giving the same bytes; headers
//! that differ are refused.

use std::path::{Path, PathBuf};

use imucheck::boundary::grid::{AXIS_NAMES, Axis};
use imucheck::boundary::{Grid, Row, TableSpec, build, merge};
use imucheck::mc::point::BiasPsdTuning;

/// A small grid (2 x 1 x 2 x 1 x 3 x 4 = 48 points).
fn small() -> TableSpec {
    let axis = |i: usize, v: &[f64]| Axis {
        name: AXIS_NAMES[i],
        values: v.to_vec(),
    };
    TableSpec {
        profile: "car".into(),
        runs: 100,
        seed: 1,
        tuning: BiasPsdTuning::default(),
        grid: Grid {
            axes: [
                axis(0, &[0.0, 4.0]),
                axis(1, &[0.0]),
                axis(2, &[100.0, 500.0]),
                axis(3, &[0.01]),
                axis(4, &[1.0, 10.0, 100.0]),
                axis(5, &[10.0, 100.0, 1000.0, 10000.0]),
            ],
        },
    }
}

/// A stand-in point: a score that grows with gyro and accel bias.
fn compute(spec: &TableSpec) -> impl Fn(usize) -> Row + '_ {
    move |i| {
        let v = spec.grid.values(i);
        Row {
            index: i,
            score: 0.5 + v[5].log10() * 0.4 + v[4].log10() * 0.1 + v[0] * 0.01,
            score_se: Some(0.05),
            exceed_fraction: 0.0,
            worst_state: "bg_z".into(),
            diverged_runs: usize::from(v[5] > 5000.0),
        }
    }
}

fn tmp(name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("boundary").join(name);
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    let _ = std::fs::remove_file(&p);
    p
}

fn whole(spec: &TableSpec, name: &str) -> (PathBuf, Vec<u8>) {
    let p = tmp(name);
    let n = build(spec, &p, false, None, &compute(spec), &|_, _| {}).unwrap();
    assert_eq!(n, spec.grid.len());
    let bytes = std::fs::read(&p).unwrap();
    (p, bytes)
}

#[test]
fn a_resumed_build_equals_an_uninterrupted_one() {
    let spec = small();
    let (_, want) = whole(&spec, "whole.tsv");
    let text = String::from_utf8(want.clone()).unwrap();
    assert_eq!(
        text.lines().filter(|l| !l.starts_with('#')).count(),
        1 + 48,
        "columns and 48 rows"
    );
    // Killed at 10 moments: the file cut anywhere (mid-line too), resumed.
    let p = tmp("resumed.tsv");
    let header_len = text.find("\n0\t").unwrap() + 1; // where the first row starts
    for k in 0..10 {
        let cut = header_len + (want.len() - header_len) * k / 10 + 7 * k;
        std::fs::write(&p, &want[..cut.min(want.len())]).unwrap();
        build(&spec, &p, true, None, &compute(&spec), &|_, _| {}).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), want, "cut at byte {cut}");
    }
    // Without --resume an existing file is refused.
    let e = build(&spec, &p, false, None, &compute(&spec), &|_, _| {}).unwrap_err();
    assert!(e.message.contains("--resume"), "{e}");
}

#[test]
fn shards_merged_equal_a_single_build() {
    let spec = small();
    let (_, want) = whole(&spec, "single.tsv");
    let shards: Vec<PathBuf> = (1..=3)
        .map(|k| {
            let p = tmp(&format!("shard{k}.tsv"));
            build(&spec, &p, false, Some((k, 3)), &compute(&spec), &|_, _| {}).unwrap();
            p
        })
        .collect();
    let out = tmp("merged.tsv");
    let refs: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    merge(&spec, &refs, &out).unwrap();
    assert_eq!(std::fs::read(&out).unwrap(), want);
    // A gap (a shard left out) and a duplicate (a shard twice) are refused.
    let e = merge(&spec, &refs[..2], &out).unwrap_err();
    assert!(e.message.contains("lack 16 points"), "{e}");
    let e = merge(&spec, &[refs[0], refs[1], refs[2], refs[0]], &out).unwrap_err();
    assert!(e.message.contains("in another shard too"), "{e}");
    // A shard resumed as another shard is refused.
    let e = build(&spec, &shards[0], true, Some((2, 3)), &compute(&spec), &|_, _| {}).unwrap_err();
    assert!(e.message.contains("shard 1/3, not 2/3"), "{e}");
}

#[test]
fn a_table_made_otherwise_is_refused() {
    let spec = small();
    let (p, _) = whole(&spec, "other.tsv");
    for other in [
        TableSpec { seed: 2, ..small() },
        TableSpec { runs: 20, ..small() },
        TableSpec {
            tuning: BiasPsdTuning {
                time: 500.0,
                ..BiasPsdTuning::default()
            },
            ..small()
        },
        TableSpec {
            profile: "quadcopter".into(),
            ..small()
        },
    ] {
        let e = build(&other, &p, true, None, &compute(&other), &|_, _| {}).unwrap_err();
        assert!(e.message.contains("made otherwise"), "{e}");
    }
    // A row whose coordinates are not its point's is refused with its line.
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replacen("\t10000\t", "\t10001\t", 1);
    std::fs::write(&p, text).unwrap();
    let e = build(&spec, &p, true, None, &compute(&spec), &|_, _| {}).unwrap_err();
    assert!(e.line.is_some() && e.message.contains("gyro_bias_deg_h"), "{e}");
}

#[test]
fn committed_points_regenerate_identically() {
    // CI never rebuilds the table: it recomputes a handful of committed
    // points (fresh, same seed) and checks the rows come out identical.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let prep = |name: &str| {
        let m = imucheck::motion::builtin::builtin(name).unwrap();
        imucheck::mc::montecarlo::PreparedProfile::new(name, &m.render()).unwrap()
    };
    let mut checked = 0;
    for profile in ["car", "quadcopter"] {
        let path = root.join(format!("boundary/{profile}.tsv"));
        if !path.exists() {
            continue;
        }
        let spec = imucheck::boundary::table_spec(profile).unwrap();
        let t = imucheck::boundary::table::read_table(&path, &spec).unwrap();
        let p = prep(profile);
        // Spread over what is computed: first, last and three between.
        let n = t.rows.len();
        for k in [0, n / 4, n / 2, 3 * n / 4, n.saturating_sub(1)]
            .into_iter()
            .filter(|_| n > 0)
        {
            let row = &t.rows[k];
            let fresh = imucheck::boundary::compute_point(&p, &spec, row.index);
            assert_eq!(&fresh, row, "{profile} point {}", row.index);
            checked += 1;
        }
    }
    assert!(checked >= 5, "boundary/car.tsv is committed: points checked {checked}");
}

#[test]
fn bad_build_options_are_refused_naming_them() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_imucheck"))
            .args(args)
            .output()
            .unwrap()
    };
    for (args, needle) in [
        (
            vec!["boundary", "build", "--profile", "helicopter", "--out", "x.tsv"],
            "not a built-in profile",
        ),
        (
            vec![
                "boundary",
                "build",
                "--profile",
                "car",
                "--out",
                "x.tsv",
                "--shard",
                "0/3",
            ],
            "--shard",
        ),
        (
            vec![
                "boundary",
                "build",
                "--profile",
                "car",
                "--out",
                "x.tsv",
                "--shard",
                "4/3",
            ],
            "1 <= K <= N",
        ),
        (
            vec!["boundary", "build", "--profile", "car", "--out", "/nonexistent/x.tsv"],
            "does not exist",
        ),
        (
            vec![
                "boundary",
                "merge",
                "--profile",
                "car",
                "--out",
                "x.tsv",
                "/nonexistent/a.tsv",
            ],
            "/nonexistent/a.tsv",
        ),
    ] {
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle) && !err.contains("panicked"), "{args:?}: {err}");
    }
}

mod lookup {
    use super::*;
    use imucheck::boundary::lookup::{Confidence, Table, level_at_least, lookup};
    use imucheck::boundary::table::parse_table;
    use imucheck::mc::point::{ErrorSds, Level};
    use imucheck::sim::earth::{DEG_TO_RAD, G_0};

    fn table(spec: &TableSpec, name: &str, keep: impl Fn(usize) -> bool) -> Table {
        let p = tmp(name);
        build(spec, &p, false, None, &compute(spec), &|_, _| {}).unwrap();
        let mut t = parse_table(&std::fs::read_to_string(&p).unwrap(), &p, spec).unwrap();
        t.rows.retain(|r| keep(r.index));
        Table::new(spec.clone(), t)
    }

    fn sds(accel_mg: f64, gyro_dph: f64, accel_ug: f64, level: Level) -> ErrorSds {
        ErrorSds::from_levels(
            accel_mg * 1e-3 * G_0,
            gyro_dph * DEG_TO_RAD / 3600.0,
            accel_ug * 1e-6 * G_0,
            0.01 * DEG_TO_RAD / 60.0,
            level,
            Level::Tactical,
        )
    }

    #[test]
    fn interpolation_is_exact_for_a_score_linear_in_the_logs() {
        // The stand-in's log(score) is not linear in log(bias), but at grid
        // points the lookup returns the row itself, and between two points
        // along one axis the log-linear blend of the two.
        let spec = small();
        let t = table(&spec, "lookup_all.tsv", |_| true);
        let at = lookup(&t, &sds(10.0, 100.0, 100.0, Level::Tactical));
        assert!((at.score - (0.5 + 0.8 + 0.1)).abs() < 1e-12, "{at:?}");
        let between = lookup(&t, &sds(10.0, 10f64.powf(1.5), 100.0, Level::Tactical));
        let (a, b) = (0.5f64 + 0.4 + 0.1, 0.5f64 + 0.8 + 0.1);
        assert!((between.score - (a * b).sqrt()).abs() < 1e-12, "{between:?}");
        assert_eq!(between.confidence, Confidence::Confident);
        // Near 2: marginal; corners on both sides: marginal.
        let edge = lookup(&t, &sds(100.0, 3000.0, 100.0, Level::Tactical));
        assert!(matches!(edge.confidence, Confidence::Marginal(_)), "{edge:?}");
    }

    #[test]
    fn outside_uncomputed_and_edge_rules() {
        let spec = small();
        let t = table(&spec, "lookup_gap.tsv", |i| i != 0);
        // Below the least accel noise: outside (less noise is not safe to
        // round up: a larger noise makes the filter more cautious).
        let low = lookup(&t, &sds(10.0, 100.0, 20.0, Level::Tactical));
        assert!(
            matches!(&low.confidence, Confidence::Marginal(w) if w.contains("accel_noise")),
            "{low:?}"
        );
        // Above the grid: outside, marginal.
        let out = lookup(&t, &sds(1000.0, 100.0, 100.0, Level::Tactical));
        assert!(
            matches!(&out.confidence, Confidence::Marginal(w) if w.contains("outside")),
            "{out:?}"
        );
        // A corner not computed yet (point 0): marginal, said so.
        let missing = lookup(&t, &sds(1.0, 10.0, 100.0, Level::Tactical));
        assert!(
            matches!(&missing.confidence, Confidence::Marginal(w) if w.contains("not computed")),
            "{missing:?}"
        );
    }

    #[test]
    fn higher_order_figures_go_to_the_least_level_that_covers_them() {
        let mut s = sds(1.0, 10.0, 100.0, Level::Tactical);
        assert_eq!(level_at_least(&s, false), Some(0));
        s.accel_ho.scale_factor = 0.004; // 0.4 %: above tactical's 0.06 %, within low's 0.5 %
        assert_eq!(level_at_least(&s, false), Some(1));
        s.accel_ho.cross_axis = 0.006; // above medium's 0.5 % cross-axis
        assert_eq!(level_at_least(&s, false), Some(3));
        s.accel_ho.scale_factor = 0.031; // above very-high's 3 %
        assert_eq!(level_at_least(&s, false), None);
        let mut g = sds(1.0, 10.0, 100.0, Level::Tactical);
        g.gyro_ho.g_sensitivity = 0.1 * DEG_TO_RAD / G_0; // 360 deg/h/g > 100
        assert_eq!(level_at_least(&g, true), None);
    }
}

#[test]
fn check_answers_from_a_table_where_it_is_sure() {
    // The committed (partial) car table: the tactical point is grid point
    // 24 (1 mg, 10 deg/h, the least noises, tactical levels), so the table
    // answers with that row's score; `--mode table` refuses non-default
    // runs and a missing table; `auto` says where it fell back.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_imucheck"))
            .args(args)
            .current_dir(root)
            .output()
            .unwrap()
    };
    let spec = imucheck::boundary::table_spec("car").unwrap();
    let t = imucheck::boundary::table::read_table(&root.join("boundary/car.tsv"), &spec).unwrap();
    let row = t.rows.iter().find(|r| r.index == 24).expect("point 24 is computed");
    let base = [
        "datasheets/tactical.yaml",
        "--profile",
        "car",
        "--no-advice",
        "--format",
        "json",
    ];
    let out = run(&[&base[..], &["--mode", "table", "--table", "boundary/car.tsv"]].concat());
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    let r = &v["sensors"][0]["results"][0];
    assert_eq!(r["method"], "table");
    assert_eq!(r["surviving_score"].as_f64(), Some(row.score));
    assert_eq!(
        v["run"]["method"],
        "boundary table only (unsure answers marked marginal)"
    );
    for (extra, why) in [
        (vec!["--mode", "table"], "--table boundary/PROFILE.tsv"),
        (
            vec!["--mode", "table", "--table", "boundary/car.tsv", "--runs", "20"],
            "100 runs, seed 1",
        ),
        (
            vec!["--mode", "table", "--table", "boundary/car.tsv", "--profile", "both"],
            "no table for the quadcopter",
        ),
    ] {
        let out = run(&[&base[..], &extra[..]].concat());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(why), "{extra:?}: {err}");
    }
    // Auto: the MPU-9150's 0.1 deg/s/g g-sensitivity is above the grid's
    // very-high level, so it falls back to a fresh Monte Carlo and says why.
    let mpu = [
        "datasheets/mpu9150.yaml",
        "--profile",
        "car",
        "--no-advice",
        "--format",
        "json",
    ];
    let out = run(&[&mpu[..], &["--table", "boundary/car.tsv"]].concat());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        v["run"]["method"],
        "boundary table, with a fresh Monte Carlo where it is unsure"
    );
    let r = &v["sensors"][0]["results"][0];
    assert_eq!(r["method"], "monte-carlo");
    let note = r["note"].as_str().unwrap_or_default();
    assert!(note.contains("unsure") && note.contains("outside the grid"), "{r}");
}

#[test]
fn the_summary_counts_and_finds_the_largest_passing_gyro_bias() {
    // The stand-in passes while 0.5 + 0.4 lg(gyro bias) + 0.1 lg(accel
    // bias) <= 2 and the gyro bias is at most 5000 deg/h: 1000 deg/h is the
    // largest passing grid value at every accel bias (1, 10, 100 mg).
    use imucheck::boundary::lookup::Table;
    use imucheck::boundary::summary::summarize;
    let spec = small();
    let (p, _) = whole(&spec, "summary.tsv");
    let t = Table::new(spec.clone(), imucheck::boundary::table::read_table(&p, &spec).unwrap());
    let s = summarize(&t);
    assert_eq!((s.computed, s.total), (48, 48));
    assert_eq!(s.diverged, 12, "gyro bias 10000 deg/h diverges: a quarter");
    assert_eq!(
        s.headline,
        vec![(1.0, Some(1000.0)), (10.0, Some(1000.0)), (100.0, Some(1000.0))]
    );
    // By gyro bias: 10, 100 and 1000 deg/h pass everywhere, 10000 nowhere.
    let by_gyro: Vec<(usize, usize)> = s.slices[5].values.iter().map(|&(_, n, p)| (n, p)).collect();
    assert_eq!(by_gyro, vec![(12, 12), (12, 12), (12, 12), (12, 0)]);
}
