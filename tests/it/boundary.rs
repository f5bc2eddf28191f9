//! The boundary table's files: built point by point, resumed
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
        motion: None,
        filter: imucheck::sim::kf_terms::FilterVariant::Basic,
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

/// A stand-in point at grid point `i` with gyro bias `g` (deg/h): a
/// score that grows with gyro and accel bias, 0.5 + 0.4 lg g + 0.1 lg
/// (accel bias) + 0.01 (accel level); runs diverge above 5000 deg/h.
fn compute(spec: &TableSpec) -> impl Fn(usize, f64) -> Row + '_ {
    move |i, g| {
        let v = spec.grid.values(i);
        Row {
            index: i,
            score: stand_in_score(g, v[4], v[0]),
            score_se: Some(0.05),
            exceed_fraction: 0.0,
            worst_state: "bg_z",
            diverged_runs: usize::from(g > 5000.0),
        }
    }
}

fn stand_in_score(gyro_dph: f64, accel_mg: f64, accel_level: f64) -> f64 {
    0.5 + gyro_dph.log10() * 0.4 + accel_mg.log10() * 0.1 + accel_level * 0.01
}

fn tmp(name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("boundary").join(name);
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    let _ = std::fs::remove_file(&p);
    p
}

fn whole(spec: &TableSpec, name: &str) -> (PathBuf, Vec<u8>) {
    let p = tmp(name);
    let built = build(spec, &p, false, None, &compute(spec), &|_, _, _| {}).unwrap();
    assert!(
        built.points == spec.grid.len() && built.rungs > 0 && built.refined,
        "48 points and the refinement rungs: {built:?}"
    );
    let bytes = std::fs::read(&p).unwrap();
    (p, bytes)
}

#[test]
fn a_resumed_build_equals_an_uninterrupted_one() {
    let spec = small();
    let (_, want) = whole(&spec, "whole.tsv");
    let text = String::from_utf8(want.clone()).unwrap();
    // Columns, 48 rows, the refinement's columns and 12 brackets of 4 or
    // 5 rungs (24 rungs between 1000 and 10000 deg/h: 4-5 bisections).
    let lines = text.lines().filter(|l| !l.starts_with('#')).count();
    assert!(
        (1 + 48 + 1 + 12 * 4..=1 + 48 + 1 + 12 * 5).contains(&lines),
        "{lines} lines"
    );
    // Killed at 10 moments: the file cut anywhere (mid-line too), resumed.
    let p = tmp("resumed.tsv");
    let header_len = text.find("\n0\t").unwrap() + 1; // where the first row starts
    for k in 0..10 {
        let cut = header_len + (want.len() - header_len) * k / 10 + 7 * k;
        let cut = cut.min(want.len());
        std::fs::write(&p, &want[..cut]).unwrap();
        let built = build(&spec, &p, true, None, &compute(&spec), &|_, _, _| {}).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), want, "cut at byte {cut}");
        // A cut in the middle of a line is said, with the line's number.
        let mid_line = want[cut - 1] != b'\n';
        let line = want[..cut].iter().filter(|&&b| b == b'\n').count() + 1;
        assert_eq!(built.dropped_line, mid_line.then_some(line), "cut at byte {cut}");
    }
    // A file with gaps (rows in order, some missing, as a table carried
    // over to a larger grid has): the missing points are appended and the
    // file is rewritten in order, the same bytes.
    let points_end = text.find(imucheck::boundary::table::REFINE_NOTE).unwrap();
    let gappy: String = text[..points_end]
        .lines()
        .filter(|l| !(l.starts_with("7\t") || l.starts_with("30\t")))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&p, gappy).unwrap();
    build(&spec, &p, true, None, &compute(&spec), &|_, _, _| {}).unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), want, "gaps filled");
    // A whole file whose points are out of order (refinement and all) is
    // put in order, its rungs kept.
    let mut lines: Vec<&str> = text[..points_end].lines().collect();
    let first_row = lines.iter().position(|l| l.starts_with("0\t")).unwrap();
    lines.swap(first_row, first_row + 5);
    // (Unsealed: a sealed file so edited is refused, below.)
    let seal_at = text.find("# checksum: ").unwrap();
    std::fs::write(&p, lines.join("\n") + "\n" + &text[points_end..seal_at]).unwrap();
    let n = build(&spec, &p, true, None, &compute(&spec), &|_, _, _| {})
        .unwrap()
        .computed();
    assert_eq!((n, std::fs::read(&p).unwrap()), (0, want.clone()), "put in order");
    // Sealed and so edited: refused, naming the checksum's line.
    std::fs::write(&p, lines.join("\n") + "\n" + &text[points_end..]).unwrap();
    let e = build(&spec, &p, true, None, &compute(&spec), &|_, _, _| {}).unwrap_err();
    assert!(
        e.message.contains("is not that of the lines above it") && e.line == Some(text.lines().count()),
        "{e}"
    );
    // Without --resume an existing file is refused.
    let e = build(&spec, &p, false, None, &compute(&spec), &|_, _, _| {}).unwrap_err();
    assert!(e.message.contains("--resume"), "{e}");
}

#[test]
fn shards_merged_equal_a_single_build() {
    let spec = small();
    let (_, want) = whole(&spec, "single.tsv");
    let shards: Vec<PathBuf> = (1..=3)
        .map(|k| {
            let p = tmp(&format!("shard{k}.tsv"));
            build(&spec, &p, false, Some((k, 3)), &compute(&spec), &|_, _, _| {}).unwrap();
            p
        })
        .collect();
    let out = tmp("merged.tsv");
    let refs: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    merge(&spec, &refs, &out).unwrap();
    // The merged points, then the refinement (which needs every point):
    // the single build's bytes.
    let points_only = String::from_utf8(want.clone()).unwrap();
    let points_only = &points_only[..points_only.find(imucheck::boundary::table::REFINE_NOTE).unwrap()];
    let sealed = format!(
        "{points_only}{}\n",
        imucheck::boundary::table::checksum_line(points_only)
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), sealed, "the points, sealed");
    let built = build(&spec, &out, true, None, &compute(&spec), &|_, _, _| {}).unwrap();
    assert_eq!((built.points, built.refined), (0, true));
    let rungs = built.rungs;
    let want_rungs = String::from_utf8(want.clone())
        .unwrap()
        .split(imucheck::boundary::table::REFINE_NOTE)
        .nth(1)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .count()
        - 2;
    assert_eq!(rungs, want_rungs);
    assert_eq!(std::fs::read(&out).unwrap(), want);
    // A whole table is not a shard.
    let e = merge(&spec, &[out.as_path()], &tmp("merged2.tsv")).unwrap_err();
    assert!(e.message.contains("not a shard"), "{e}");
    // A gap (a shard left out) and a duplicate (a shard twice) are refused.
    let (m3, m4) = (tmp("merged3.tsv"), tmp("merged4.tsv"));
    let e = merge(&spec, &refs[..2], &m3).unwrap_err();
    assert!(e.message.contains("lack 16 points"), "{e}");
    let e = merge(&spec, &[refs[0], refs[1], refs[2], refs[0]], &m4).unwrap_err();
    assert!(e.message.contains("in another shard too"), "{e}");
    // A merge never overwrites a table, and leaves it as it was.
    let e = merge(&spec, &refs, &out).unwrap_err();
    assert!(e.message.contains("exists already"), "{e}");
    assert_eq!(std::fs::read(&out).unwrap(), want);
    assert!(!m3.exists() && !m4.exists(), "no file from a refused merge");
    // A shard resumed as another shard is refused.
    let e = build(&spec, &shards[0], true, Some((2, 3)), &compute(&spec), &|_, _, _| {}).unwrap_err();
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
        let e = build(&other, &p, true, None, &compute(&other), &|_, _, _| {}).unwrap_err();
        assert!(e.message.contains("made otherwise"), "{e}");
    }
    // A row whose coordinates are not its point's is refused with its line.
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replacen("\t10000\t", "\t10001\t", 1);
    std::fs::write(&p, text).unwrap();
    let e = build(&spec, &p, true, None, &compute(&spec), &|_, _, _| {}).unwrap_err();
    assert!(e.line.is_some() && e.message.contains("gyro_bias_deg_h"), "{e}");
    // Outcomes no Monte Carlo can give are refused with their
    // line: a score <= 0, more diverged runs than runs, a fraction above 1.
    let (p, _) = whole(&spec, "bad-outcomes.tsv");
    let good = std::fs::read_to_string(&p).unwrap();
    let first_row = good.lines().position(|l| l.starts_with("0	")).unwrap();
    for (cell, bad, why) in [
        (7, "0", "score `0` is not > 0"),
        (7, "-1.5", "is not > 0"),
        (9, "1.2", "exceed_fraction `1.2` is outside 0 to 1"),
        (11, "101", "diverged_runs 101 is more than the table's"),
    ] {
        let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
        let mut cells: Vec<&str> = lines[first_row].split('\t').collect();
        cells[cell] = bad;
        lines[first_row] = cells.join("\t");
        std::fs::write(&p, lines.join("\n") + "\n").unwrap();
        let e = imucheck::boundary::table::read_table(&p, &spec).unwrap_err();
        assert!(e.line == Some(first_row + 1) && e.message.contains(why), "{bad}: {e}");
    }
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
            let fresh = imucheck::boundary::compute_point(&p, &spec, row.index, spec.grid.values(row.index)[5]);
            assert_eq!(&fresh, row, "{profile} point {}", row.index);
            checked += 1;
        }
        // And the first and last refinement rungs, where refined.
        let m = t.refined.len();
        for r in [t.refined.first(), t.refined.get(m / 2)].into_iter().flatten() {
            let fresh = imucheck::boundary::compute_point(&p, &spec, r.row.index, r.gyro_bias);
            assert_eq!(fresh, r.row, "{profile} point {} rung {}", r.row.index, r.step);
            checked += 1;
        }
    }
    assert!(checked >= 5, "boundary/car.tsv is committed: points checked {checked}");
}

#[test]
fn bad_build_options_are_refused_naming_them() {
    let run = |args: &[&str]| crate::imucheck().args(args).output().unwrap();
    for (args, needle) in [
        (
            vec!["boundary", "build", "--profile", "helicopter", "--out", "x.tsv"],
            "nor a built-in motion",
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
    use imucheck::boundary::lookup::{Confidence, Outside, Reason, Table, level_at_least, lookup};
    use imucheck::boundary::rules::Rule;
    use imucheck::boundary::table::parse_table;
    use imucheck::mc::point::{ErrorSds, Level};
    use imucheck::sim::earth::{DEG_TO_RAD, G_0};

    fn table(spec: &TableSpec, name: &str, keep: impl Fn(usize) -> bool) -> Table {
        let p = tmp(name);
        build(spec, &p, false, None, &compute(spec), &|_, _, _| {}).unwrap();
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
    fn the_refinement_finds_the_closed_form_edge_on_the_ladder() {
        // The stand-in passes while g <= 5000 deg/h and its score <= 2,
        // i.e. lg g <= (1.5 - 0.1 lg a - 0.01 level) / 0.4: each bracket's
        // edge lies between the last rung at or below that and the next.
        let spec = small();
        let t = table(&spec, "lookup_edges.tsv", |_| true);
        let g = &spec.grid;
        let mut brackets = 0;
        for lower in 0..g.len() {
            let Some((last, first)) = t.edge(lower) else { continue };
            brackets += 1;
            let v = g.values(lower);
            let edge = 5000f64.min(10f64.powf((1.5 - 0.1 * v[4].log10() - 0.01 * v[0]) / 0.4));
            let rungs: Vec<f64> = (0..=g.ladder_steps(lower)).map(|k| g.ladder_value(lower, k)).collect();
            let want_last = rungs.iter().copied().filter(|&r| r <= edge).fold(0.0, f64::max);
            let want_first = rungs.iter().copied().find(|&r| r > edge).unwrap_or(10000.0);
            assert_eq!((last, first), (want_last, want_first), "point {lower}, edge {edge}");
            assert!(first / last < 1.1 + 1e-3, "one rung apart: {last} {first}");
        }
        assert_eq!(brackets, 12);
    }

    #[test]
    fn lookup_interpolates_between_rungs_along_gyro_bias() {
        // At a = 10 mg, level 0, the rungs between 1000 and 10000 deg/h
        // sit where the bisection put them; a gyro bias between two
        // adjacent samples gets the log-linear blend of their scores, and
        // one just inside the refined edge is answered confidently, where
        // the grid points alone (1000 pass, 10000 fail) could not.
        let spec = small();
        let t = table(&spec, "lookup_rungs.tsv", |_| true);
        let g = &spec.grid;
        let lower = g.index(&[0, 0, 0, 0, 1, 2]);
        let (last, first) = t.edge(lower).unwrap();
        let x = (last * first).sqrt();
        let at = lookup(&t, &sds(10.0, x, 100.0, Level::Tactical));
        let want = (stand_in_score(last, 10.0, 0.0) * stand_in_score(first, 10.0, 0.0)).sqrt();
        assert!((at.score - want).abs() < 1e-12, "{at:?} vs {want}");
        assert!(
            matches!(at.confidence, Confidence::Marginal(_)),
            "straddles the edge: {at:?}"
        );
        // Well inside (a thirtieth of the edge, score 1.41): pass, confident.
        let inside = lookup(&t, &sds(10.0, last / 30.0, 100.0, Level::Tactical));
        assert!(inside.pass && inside.confidence == Confidence::Confident, "{inside:?}");
    }

    #[test]
    fn outside_uncomputed_and_edge_rules() {
        let spec = small();
        let t = table(&spec, "lookup_gap.tsv", |i| i != 0);
        // Below the least accel noise: read at the least, the band widened
        // by its spread (the stand-in ignores noise, so the score is the same).
        let at_least = lookup(&t, &sds(10.0, 100.0, 100.0, Level::Tactical));
        let low = lookup(&t, &sds(10.0, 100.0, 20.0, Level::Tactical));
        assert_eq!((low.score, low.pass), (at_least.score, at_least.pass));
        // Score 1.7 (1 mg at 1000 deg/h): 2/1.7 = 1.176, outside the band
        // 1.15, but 1.7 x 1.05 (the low-noise rule's spread) x 1.15 = 2.05.
        let s17 = lookup(&t, &sds(1.0, 1000.0, 100.0, Level::Tactical));
        assert!(
            (s17.score - 1.7).abs() < 1e-12 && s17.confidence == Confidence::Confident,
            "{s17:?}"
        );
        let s17_low = lookup(&t, &sds(1.0, 1000.0, 50.0, Level::Tactical));
        assert!(
            matches!(&s17_low.confidence, Confidence::Marginal(Reason::NearTwo { spread, interpolated: false, .. }) if *spread == Rule::LowAccelNoise.spread("car")),
            "{s17_low:?}"
        );
        // Finer quantization (an array's): at 1.3 (100 deg/h), 1.3 x 1.05
        // x 1.15 = 1.57 < 2, still confident; at 1.7, 2.05: marginal;
        // coarser: outside.
        let mut fine = sds(1.0, 100.0, 100.0, Level::Tactical);
        fine.accel_quant /= 8.0;
        let f = lookup(&table(&spec, "lookup_fine.tsv", |_| true), &fine);
        assert!(
            (f.score - 1.3).abs() < 1e-12 && f.confidence == Confidence::Confident,
            "1.3 x 1.05 x 1.15 < 2: {f:?}"
        );
        let mut fine = sds(1.0, 1000.0, 100.0, Level::Tactical);
        fine.accel_quant /= 8.0;
        let f = lookup(&t, &fine);
        assert!(
            f.score == s17.score
                && matches!(&f.confidence, Confidence::Marginal(Reason::NearTwo { spread, .. }) if *spread == Rule::FinerQuant.spread("car")),
            "1.7 x 1.05 x 1.15 > 2: {f:?}"
        );
        let mut coarse = fine;
        coarse.gyro_quant *= 100.0;
        assert!(matches!(
            lookup(&t, &coarse).confidence,
            Confidence::Marginal(Reason::Outside(Outside::CoarserQuantization))
        ));
        // Above the grid: outside, marginal.
        let out = lookup(&t, &sds(1000.0, 100.0, 100.0, Level::Tactical));
        assert!(
            matches!(
                &out.confidence,
                Confidence::Marginal(Reason::Outside(Outside::Axis { .. }))
            ),
            "{out:?}"
        );
        // A bias below the grid's least (1 mg, 10 deg/h here) is read at the
        // least: 0.1 mg at 100 deg/h scores 1.3 as at 1 mg, and 1.3 x 1.04
        // (the low accel-bias rule's spread) x 1.15 = 1.55 < 2: a confident
        // pass; at 1000 deg/h (1.7) the spread reaches past 2: marginal.
        // (On a table with point 0, which this one lacks.)
        let t = table(&spec, "lookup_low_bias.tsv", |_| true);
        let b13 = lookup(&t, &sds(0.1, 100.0, 100.0, Level::Tactical));
        assert!(
            (b13.score - 1.3).abs() < 1e-12 && b13.pass && b13.confidence == Confidence::Confident,
            "{b13:?}"
        );
        let b17 = lookup(&t, &sds(0.1, 1000.0, 100.0, Level::Tactical));
        assert!(
            matches!(&b17.confidence, Confidence::Marginal(Reason::NearTwo { spread, .. }) if *spread == Rule::LowAccelBias.spread("car")),
            "{b17:?}"
        );
        let g1 = lookup(&t, &sds(10.0, 1.0, 100.0, Level::Tactical));
        assert!(
            (g1.score - 1.0).abs() < 1e-12 && g1.confidence == Confidence::Confident,
            "1 deg/h read at 10: {g1:?}"
        );
        // A corner not computed yet (point 0): marginal, said so.
        let t = table(&spec, "lookup_gap.tsv", |i| i != 0);
        let missing = lookup(&t, &sds(1.0, 10.0, 100.0, Level::Tactical));
        assert!(
            matches!(&missing.confidence, Confidence::Marginal(Reason::NotComputed { .. })),
            "{missing:?}"
        );
    }

    #[test]
    fn a_margin_from_the_table_stops_at_its_edge_and_says_so() {
        // The stand-in ignores noise and passes while 0.5 + 0.4 lg g + 0.1
        // lg a <= 2 and g <= 5000 deg/h. At 1 mg, 10 deg/h, 100 ug/rtHz:
        // the accel noise and bias margins reach the grid's top (500
        // ug/rtHz, 100 mg) passing, so they are lower bounds, capped at the
        // table's edge (5x, 100x); the gyro bias margin is found inside
        // (the divergence at 5000 deg/h, located to a 10 % rung: 500x, to
        // the 10 % resolution of the search).
        use imucheck::advisor::{Cap, Parameter, TableJudge, advise};
        let spec = small();
        let t = table(&spec, "lookup_margins.tsv", |_| true);
        let judge = TableJudge::new(vec![t], None);
        let s = sds(1.0, 10.0, 100.0, Level::Tactical);
        let advice = advise(&judge, &["car".into()], &s, true);
        let of = |p: Parameter| advice.iter().find(|a| a.parameter == p).unwrap();
        for (p, k) in [(Parameter::AccelNoise, 5.0), (Parameter::AccelBias, 100.0)] {
            let a = of(p);
            assert_eq!(a.capped, Some(Cap::TableEdge), "{a:?}");
            assert!((1.0 / a.factor.unwrap() - k).abs() < 1e-9 * k, "{a:?}");
        }
        let gyro = of(Parameter::GyroBias);
        let k = 1.0 / gyro.factor.unwrap();
        assert!(gyro.capped.is_none() && (500.0 / 1.21..=500.0).contains(&k), "{gyro:?}");
    }

    #[test]
    fn between_levels_only_agreeing_neighbours_decide() {
        // A stand-in whose score triples with each accel level: 0.5 at
        // tactical, 1.5 at low (pass), 4.5 at medium, 13.5 at high (fail).
        let axis = |i: usize, v: &[f64]| Axis {
            name: AXIS_NAMES[i],
            values: v.to_vec(),
        };
        let spec_on = |levels: &[f64]| TableSpec {
            grid: Grid {
                axes: [
                    axis(0, levels),
                    axis(1, &[0.0]),
                    axis(2, &[100.0]),
                    axis(3, &[0.01]),
                    axis(4, &[1.0]),
                    axis(5, &[10.0, 100.0]),
                ],
            },
            ..small()
        };
        let built = |spec: &TableSpec, name: &str| {
            let p = tmp(name);
            let compute = |i: usize, _g: f64| Row {
                index: i,
                score: 0.5 * 3f64.powf(spec.grid.values(i)[0]),
                score_se: Some(0.05),
                exceed_fraction: 0.0,
                worst_state: "ba_z",
                diverged_runs: 0,
            };
            build(spec, &p, false, None, &compute, &|_, _, _| {}).unwrap();
            Table::new(
                spec.clone(),
                parse_table(&std::fs::read_to_string(&p).unwrap(), &p, spec).unwrap(),
            )
        };
        let spec = spec_on(&[0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        let t = built(&spec, "levels.tsv");
        let at = |sf: f64, cross: f64| {
            let mut s = sds(1.0, 10.0, 100.0, Level::Tactical);
            s.accel_ho.scale_factor = sf;
            s.accel_ho.cross_axis = cross;
            lookup(&t, &s)
        };
        // On the low level: 1.5, a confident pass.
        let low = at(0.005, 0.0025);
        assert!(low.pass && low.confidence == Confidence::Confident, "{low:?}");
        // Between low and medium: medium fails, low passes: marginal.
        let mid = at(0.007, 0.003);
        assert!(
            matches!(
                &mid.confidence,
                Confidence::Marginal(Reason::BetweenLevels { .. } | Reason::NearTwoBetweenLevels { .. })
            ),
            "{mid:?}"
        );
        // Its score is the best guess: the mean of the figures' places on
        // the level ladder (scale factor 1 + lg(1.4)/lg 2, cross-axis
        // 1 + lg(1.2)/lg 2), the score blended in log space: 1.5 x 3^0.374.
        let p = (1.0 + 1.4f64.log2() + 1.0 + 1.2f64.log2()) / 2.0;
        let want = 1.5 * 3f64.powf(p - 1.0);
        assert!(
            (mid.score - want).abs() < 1e-9 && mid.pass == (want <= 2.0),
            "{mid:?} vs {want}"
        );
        // Figures at different levels (scale factor at medium, cross-axis
        // at low) sit at 1.5, as both at the middle in log space do.
        let mixed = at(0.01, 0.0025);
        let middle = at(0.005 * 2f64.sqrt(), 0.0025 * 2f64.sqrt());
        let want = (1.5f64 * 4.5).sqrt();
        for a in [&mixed, &middle] {
            assert!(
                (a.score - want).abs() < 1e-9 && !a.pass && matches!(a.confidence, Confidence::Marginal(_)),
                "{a:?} vs {want}"
            );
        }
        // Between medium and high: both fail, a confident fail, its score
        // the best guess (places 2 + lg(1.5)/lg 2 and 2 + lg(1.2)/lg 1.5 on
        // the ladder).
        let hi = at(0.015, 0.006);
        let p = (2.0 + 1.5f64.log2() + 2.0 + 1.2f64.ln() / 1.5f64.ln()) / 2.0;
        let want = 1.5 * 3f64.powf(p - 1.0);
        assert!(
            !hi.pass && hi.confidence == Confidence::Confident && (hi.score - want).abs() < 1e-9,
            "{hi:?} vs {want}"
        );
        // Below tactical: read at tactical (0.5) with the rule's spread,
        // 0.5 x 1.15 x 1.15 < 2: a confident pass.
        let below = at(0.0003, 0.0001);
        assert!(below.pass && below.confidence == Confidence::Confident, "{below:?}");
        // The score need not grow with the level. Scores
        // 4.5 / 3^level: tactical 4.5 fails, low 1.5 passes. Between them
        // a pass above is no pass: marginal (it was a confident pass).
        let p = tmp("levels-down.tsv");
        let down = |i: usize, _g: f64| Row {
            index: i,
            score: 4.5 / 3f64.powf(spec.grid.values(i)[0]),
            score_se: Some(0.01),
            exceed_fraction: 0.0,
            worst_state: "ba_z",
            diverged_runs: 0,
        };
        build(&spec, &p, false, None, &down, &|_, _, _| {}).unwrap();
        let t_down = Table::new(
            spec.clone(),
            parse_table(&std::fs::read_to_string(&p).unwrap(), &p, &spec).unwrap(),
        );
        let mut s = sds(1.0, 10.0, 100.0, Level::Tactical);
        s.accel_ho.scale_factor = 0.002;
        s.accel_ho.cross_axis = 0.001;
        let a = lookup(&t_down, &s);
        assert!(
            matches!(&a.confidence, Confidence::Marginal(w @ Reason::BetweenLevels { above: (1, 0), above_passes: true, below: (0, 0), below_passes: Some(false) }) if w.to_string().contains("low / tactical passes, tactical / tactical fails")),
            "{a:?}"
        );
        // A grid without the medium level: a sensor on it is outside.
        let gap = spec_on(&[0.0, 1.0, 3.0, 4.0, 5.0]);
        let t = built(&gap, "levels-gap.tsv");
        let mut s = sds(1.0, 10.0, 100.0, Level::Medium);
        s.gyro_ho = Level::Tactical.gyro();
        let a = lookup(&t, &s);
        assert!(
            matches!(&a.confidence, Confidence::Marginal(w @ Reason::Outside(Outside::NoLevel { accel: 2, .. })) if w.to_string().contains("holds no medium")),
            "{a:?}"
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
        s.accel_ho.scale_factor = 0.031; // above very-high's 3 %, within extreme's 4 %
        assert_eq!(level_at_least(&s, false), Some(5));
        s.accel_ho.cross_axis = 0.0201; // above extreme's 2 %
        assert_eq!(level_at_least(&s, false), None);
        let mut g = sds(1.0, 10.0, 100.0, Level::Tactical);
        g.gyro_ho.g_sensitivity = 0.1 * DEG_TO_RAD / G_0; // 360 deg/h/g: extreme's, not very-high's 100
        assert_eq!(level_at_least(&g, true), Some(5));
        g.gyro_ho.g_sensitivity *= 1.01;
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
    let run = |args: &[&str]| crate::imucheck().args(args).current_dir(root).output().unwrap();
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
    assert_eq!(r["confidence"], "confident");
    let method = v["run"]["method"].as_str().unwrap();
    assert!(
        method.starts_with("boundary table only (unsure answers marked marginal;")
            && method.contains("points computed: car "),
        "{method}"
    );
    // Without --table the embedded table (the same committed file) answers.
    let out = run(&[&base[..], &["--mode", "table"]].concat());
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    let r = &v["sensors"][0]["results"][0];
    assert_eq!(
        (&r["method"], r["surviving_score"].as_f64()),
        (&serde_json::json!("table"), Some(row.score))
    );
    // The tables hold the defaults only: other runs or seeds are refused.
    for (extra, why) in [
        (vec!["--mode", "table", "--runs", "20"], "100 runs, seed 1"),
        (vec!["--mode", "table", "--seed", "2"], "100 runs, seed 1"),
    ] {
        let out = run(&[&base[..], &extra[..]].concat());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(why), "{extra:?}: {err}");
    }
    // Auto: an MPU-9150 with twice its g-sensitivity (0.2 deg/s/g) is above
    // the grid's extreme level, so it falls back to a fresh Monte Carlo and
    // says why.
    let sheet = tmp("mpu9150-double-g.yaml");
    let text = std::fs::read_to_string(root.join("datasheets/mpu9150.yaml"))
        .unwrap()
        .replace("g_sensitivity: 0.1 deg/s/g", "g_sensitivity: 0.2 deg/s/g");
    std::fs::write(&sheet, text).unwrap();
    let mpu = [
        sheet.to_str().unwrap(),
        "--profile",
        "car",
        "--no-advice",
        "--format",
        "json",
    ];
    let out = run(&[&mpu[..], &["--table", "boundary/car.tsv"]].concat());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let method = v["run"]["method"].as_str().unwrap();
    assert!(
        method.starts_with("boundary table, with a fresh Monte Carlo where it is unsure"),
        "{method}"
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
    // largest passing grid value at every accel bias (1, 10, 100 mg), and
    // the refined edges above it put the largest passing rung at
    // 1000 x 1.1^k for the largest k within 5000, 3162 and 1778 deg/h.
    use imucheck::boundary::lookup::Table;
    use imucheck::boundary::summary::summarize;
    let spec = small();
    let (p, _) = whole(&spec, "summary.tsv");
    let t = Table::new(spec.clone(), imucheck::boundary::table::read_table(&p, &spec).unwrap());
    let s = summarize(&t);
    assert_eq!((s.computed, s.total), (48, 48));
    assert_eq!(s.diverged, 12, "gyro bias 10000 deg/h diverges: a quarter");
    let rung = |k: u32| spec.grid.ladder_value(spec.grid.index(&[0, 0, 0, 0, 0, 2]), k);
    assert_eq!((rung(16), rung(12), rung(6)), (4595.0, 3138.0, 1772.0));
    assert_eq!(
        s.headline,
        vec![(1.0, Some(rung(16))), (10.0, Some(rung(12))), (100.0, Some(rung(6)))]
    );
    // By gyro bias: 10, 100 and 1000 deg/h pass everywhere, 10000 nowhere.
    let by_gyro: Vec<(usize, usize)> = s.slices[5].values.iter().map(|&(_, n, p)| (n, p)).collect();
    assert_eq!(by_gyro, vec![(12, 12), (12, 12), (12, 12), (12, 0)]);
}

/// A 6-point grid for the process tests: tactical levels, the least
/// noises, accel bias 1 and 100 mg, gyro bias 10, 1000 and 30000 deg/h
/// (each edge refined with real Monte Carlo rungs).
const PROCESS_GRID: &str = "# grid accel_ho: 0\n# grid gyro_ho: 0\n# grid accel_noise_ug_rthz: 100\n# grid gyro_noise_deg_rth: 0.01\n# grid accel_bias_mg: 1 100\n# grid gyro_bias_deg_h: 10 1000 30000\n";

fn imucheck(args: &[&str]) -> std::process::Command {
    let mut c = crate::imucheck();
    c.args(args);
    c
}

fn build_args<'a>(grid: &'a str, out: &'a str) -> Vec<&'a str> {
    vec!["boundary", "build", "--profile", "car", "--grid", grid, "--out", out]
}

fn single_process_build(name: &str) -> (PathBuf, Vec<u8>) {
    let grid = tmp(&format!("{name}.grid"));
    std::fs::write(&grid, PROCESS_GRID).unwrap();
    let out = tmp(&format!("{name}.tsv"));
    let o = imucheck(&build_args(grid.to_str().unwrap(), out.to_str().unwrap()))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (grid, std::fs::read(&out).unwrap())
}

#[test]
fn shards_built_by_parallel_processes_merge_into_the_single_build() {
    let (grid, want) = single_process_build("proc-single");
    let text = String::from_utf8(want.clone()).unwrap();
    assert!(text.contains("--grid GRID") && text.contains(imucheck::boundary::table::REFINE_NOTE));
    let g = grid.to_str().unwrap();
    let shards: Vec<PathBuf> = (1..=3).map(|k| tmp(&format!("proc-shard{k}.tsv"))).collect();
    let children: Vec<_> = shards
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let shard = format!("{}/3", k + 1);
            let mut args = build_args(g, p.to_str().unwrap());
            args.extend(["--shard", &shard]);
            imucheck(&args).stderr(std::process::Stdio::piped()).spawn().unwrap()
        })
        .collect();
    for c in children {
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let merged = tmp("proc-merged.tsv");
    let mut args = vec![
        "boundary",
        "merge",
        "--profile",
        "car",
        "--grid",
        g,
        "--out",
        merged.to_str().unwrap(),
    ];
    args.extend(shards.iter().map(|p| p.to_str().unwrap()));
    let o = imucheck(&args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The merged points, then the refinement by a resumed build.
    let o = imucheck(&[build_args(g, merged.to_str().unwrap()), vec!["--resume"]].concat())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&merged).unwrap(), want);
}

#[test]
fn a_build_killed_with_sigkill_and_resumed_equals_the_single_build() {
    let (grid, want) = single_process_build("proc-kill-single");
    let g = grid.to_str().unwrap();
    let out = tmp("proc-killed.tsv");
    let o = out.to_str().unwrap();
    // Killed once a given number of lines is on disk: during the points
    // (1 and 4 of 6 rows) and during the refinement (2 rungs).
    let header_lines = 17; // 16 header lines and the column line
    for lines in [header_lines + 1, header_lines + 4, header_lines + 6 + 2 + 2] {
        let _ = std::fs::remove_file(&out);
        let mut child = imucheck(&build_args(g, o))
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let t = std::time::Instant::now();
        loop {
            let n = std::fs::read_to_string(&out).map_or(0, |s| s.lines().count());
            if n >= lines || t.elapsed().as_secs() > 60 {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        let o2 = imucheck(&[build_args(g, o), vec!["--resume"]].concat())
            .output()
            .unwrap();
        assert!(o2.status.success(), "{}", String::from_utf8_lossy(&o2.stderr));
        assert_eq!(std::fs::read(&out).unwrap(), want, "killed at {lines} lines");
    }
}

#[test]
fn a_build_killed_at_10_random_moments_and_resumed_each_time_equals_the_single_build() {
    // One build, killed with SIGKILL at 10 random moments
    // (seeded: uniform over the single build's own duration), resumed
    // after each kill, then run to the end: the same bytes.
    use rand::{Rng, SeedableRng};
    let t0 = std::time::Instant::now();
    let (grid, want) = single_process_build("proc-kill10-single");
    let took = t0.elapsed().as_secs_f64();
    let g = grid.to_str().unwrap();
    let out = tmp("proc-kill10.tsv");
    let o = out.to_str().unwrap();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(11);
    let mut interrupted = 0;
    for k in 0..10 {
        let mut args = build_args(g, o);
        if k > 0 {
            args.push("--resume");
        }
        let mut child = imucheck(&args).stderr(std::process::Stdio::null()).spawn().unwrap();
        let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        std::thread::sleep(std::time::Duration::from_secs_f64(u * took));
        let _ = child.kill(); // SIGKILL (a no-op if it has finished)
        child.wait().unwrap();
        // A kill that landed mid-build leaves the file short of the end.
        interrupted += usize::from(std::fs::read(&out).map_or(true, |b| b != want));
    }
    // On a machine whose load fell since the single build was timed, each
    // seeded kill may come after the end: then kill fresh builds early
    // (a twentieth of that time) until one lands.
    for _ in 0..10 {
        if interrupted > 0 {
            break;
        }
        let _ = std::fs::remove_file(&out);
        let mut child = imucheck(&build_args(g, o))
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_secs_f64(took / 20.0));
        let _ = child.kill();
        child.wait().unwrap();
        interrupted += usize::from(std::fs::read(&out).map_or(true, |b| b != want));
    }
    assert!(interrupted >= 1, "no kill landed before the build's end");
    let done = imucheck(&[build_args(g, o), vec!["--resume"]].concat())
        .output()
        .unwrap();
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));
    assert_eq!(std::fs::read(&out).unwrap(), want);
}

#[test]
fn a_build_gives_the_same_bytes_at_1_2_and_8_threads() {
    let (grid, want) = single_process_build("proc-threads-single");
    let g = grid.to_str().unwrap();
    for threads in ["1", "2", "8"] {
        let out = tmp(&format!("proc-threads-{threads}.tsv"));
        let o = imucheck(&build_args(g, out.to_str().unwrap()))
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(std::fs::read(&out).unwrap(), want, "{threads} threads");
    }
}

#[test]
fn the_plot_draws_region_edge_and_one_marker_per_sensor_and_size() {
    // Figure 16: accel bias against gyro bias on the embedded car table,
    // two sensors at sizes 1, 4 and 64: a circle, a square and a diamond
    // in each sensor's colour, the refined edge as a path, a legend.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = tmp("fig16.svg");
    let o = crate::imucheck()
        .current_dir(root)
        .args([
            "boundary",
            "plot",
            "--profile",
            "car",
            "--x",
            "accel_bias",
            "--y",
            "gyro_bias",
            "--sensors",
        ])
        .args([
            "datasheets/tactical.yaml",
            "datasheets/xsens-mti-g.yaml",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    for colour in ["#1f77b4", "#d62728"] {
        let circles = svg.matches(&format!(r#"r="6" fill="{colour}""#)).count();
        let squares = svg
            .matches(&format!(r#"width="12" height="12" fill="{colour}""#))
            .count();
        let diamonds = svg.matches(&format!(r#"Z" fill="{colour}""#)).count();
        // The legend repeats each sensor's circle once.
        assert_eq!((circles, squares, diamonds), (2, 1, 1), "{colour}");
    }
    assert!(svg.contains(r#"stroke="black" stroke-width="2"/>"#), "the refined edge");
    assert!(svg.contains("Tactical-grade reference IMU") && svg.contains("array of 64"));
    // Each marker's ring is the verdict at all of the sensor's own figures
    //: the same as `check --mode table` on that profile.
    for (file, name) in [
        (
            "datasheets/tactical.yaml",
            "Tactical-grade reference IMU (study's tactical level)",
        ),
        ("datasheets/xsens-mti-g.yaml", "Xsens MTi-G"),
    ] {
        let o = crate::imucheck()
            .current_dir(root)
            .args([
                file,
                "--profile",
                "car",
                "--mode",
                "table",
                "--no-advice",
                "--array",
                "1,4,64",
            ])
            .args(["--format", "json"])
            .output()
            .unwrap();
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        for sensor in v["sensors"].as_array().unwrap() {
            let r = &sensor["results"][0];
            let want = match (r["verdict"].as_str().unwrap(), r["marginal"].as_bool().unwrap()) {
                (_, true) => "table unsure",
                (v, false) => v,
            };
            let title = format!("<title>{name} x{}: {want} at its own figures</title>", sensor["array"]);
            assert!(svg.contains(&title), "{title}");
        }
    }
    // --own-slice: the background is the first sensor's own slice. The
    // tactical reference sits on the default slice, so its own slice is
    // that one (with the refined edge); the MPU-9150's is not.
    let slice_of = |sensor: &str, own: bool| {
        let mut c = crate::imucheck();
        c.current_dir(root)
            .args(["boundary", "plot", "--x", "accel_bias", "--y", "gyro_bias"])
            .args(["--sensors", sensor, "--out", out.to_str().unwrap()]);
        if own {
            c.arg("--own-slice");
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let svg = std::fs::read_to_string(&out).unwrap();
        let slice = svg
            .split("slice: ")
            .nth(1)
            .unwrap()
            .split("</text>")
            .next()
            .unwrap()
            .to_string();
        (slice, svg.contains(r#"stroke="black" stroke-width="2"/>"#))
    };
    let default = slice_of("datasheets/tactical.yaml", false);
    assert_eq!(
        default.0,
        "accel_ho tactical, gyro_ho tactical, accel_noise 100 ug/rtHz, gyro_noise 0.01 deg/rth"
    );
    assert_eq!(slice_of("datasheets/tactical.yaml", true), default);
    // The MPU-9150's own noises, to three digits: 0.0039 m/s^2/rtHz /
    // 9.80665e-6 = 397.7 ug/rtHz, 0.005 deg/s/rtHz x 60 = 0.3 deg/rth.
    let mpu = slice_of("datasheets/mpu9150.yaml", true);
    assert!(
        mpu.0.contains("accel_noise 398 ug/rtHz, gyro_noise 0.3 deg/rth"),
        "{}",
        mpu.0
    );
    // A bad parameter and the same one twice are refused, naming the flag.
    for (args, needle) in [
        (vec!["--x", "accel_bias", "--y", "gyro_drift"], "--y"),
        (vec!["--x", "gyro_bias", "--y", "gyro_bias"], "two different"),
        (
            vec!["--x", "accel_bias", "--y", "gyro_bias", "--fix", "accel_noise=loud"],
            "--fix",
        ),
        (
            vec!["--x", "accel_bias", "--y", "gyro_bias", "--own-slice"],
            "--own-slice",
        ),
    ] {
        let o = crate::imucheck()
            .current_dir(root)
            .args(["boundary", "plot", "--out", out.to_str().unwrap()])
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// The measured spreads of the table's reading rules
/// (`src/boundary/rules.rs`).
mod rules {
    use std::path::Path;

    use imucheck::boundary::rules::{Measured, Rule, Spread, measured_range};
    use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};

    fn record(file: &str) -> (String, Vec<Measured>) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
        let rows = Measured::read_all(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
        (text, rows)
    }

    /// The records and the rules each measures (as `Rule::record` names
    /// them).
    fn records() -> Vec<(&'static str, Vec<Rule>)> {
        let mut v: Vec<(&'static str, Vec<Rule>)> = Vec::new();
        for r in Rule::ALL {
            let file = r.record().split(' ').next().unwrap();
            match v.iter_mut().find(|(f, _)| *f == file) {
                Some((_, rules)) => rules.push(r),
                None => v.push((file, vec![r])),
            }
        }
        assert_eq!(v.len(), 2, "{v:?}");
        v
    }

    /// The embedded table of `profile`, read once per test process.
    fn embedded(profile: &str) -> &'static imucheck::boundary::lookup::Table {
        use std::sync::OnceLock;
        static TABLES: [OnceLock<imucheck::boundary::lookup::Table>; 2] = [OnceLock::new(), OnceLock::new()];
        let i = usize::from(profile == "quadcopter");
        TABLES[i].get_or_init(|| imucheck::boundary::embedded::table(profile).unwrap().unwrap())
    }

    fn score(profile: &str, s: imucheck::mc::point::ErrorSds) -> f64 {
        let m = imucheck::motion::builtin::builtin(profile).unwrap();
        let prep = PreparedProfile::new(profile, &m.render()).unwrap();
        let spec = imucheck::boundary::table_spec(profile).unwrap();
        let r = run_point(
            &prep,
            &PointSpec {
                sds: s,
                tuning: spec.tuning,
                runs: 100,
                seed: 1,
                filter: imucheck::sim::kf_terms::FilterVariant::Basic,
            },
        );
        if r.diverged_runs == 0 { r.score } else { f64::INFINITY }
    }

    #[test]
    fn every_spread_is_its_committed_measurement_widened_by_one_percent() {
        for (file, rules) in records() {
            let (text, rows) = record(file);
            for (&rule, profile) in rules.iter().flat_map(|r| {
                let p: &[Option<&str>] = if r.per_profile() {
                    &[Some("car"), Some("quadcopter")]
                } else {
                    &[None]
                };
                p.iter().map(move |p| (r, *p))
            }) {
                let (lo, hi, n, diverged) = measured_range(&rows, rule, profile);
                assert!(n >= 200, "{file}: {} has {n} rows", rule.name());
                // The record's own summary says the same.
                let summary = match profile {
                    None => format!(
                        "# {}: {n} rows, true / read {lo:.4} to {hi:.4}, {diverged} diverged;",
                        rule.name()
                    ),
                    Some(p) => format!(
                        "# {} ({p}): {n} rows, true / read {lo:.4} to {hi:.4}, {diverged} diverged;",
                        rule.name()
                    ),
                };
                assert!(text.contains(&summary), "{file}: no line `{summary}`");
                let profile_or_any = profile.unwrap_or("car");
                assert_eq!(
                    rule.spread(profile_or_any),
                    Spread::from_measured(lo, hi),
                    "{} {profile_or_any}",
                    rule.name()
                );
                if profile.is_none() {
                    assert_eq!(rule.spread("car"), rule.spread("quadcopter"), "{}", rule.name());
                } else {
                    // A table of another motion: the wider of the two.
                    let (c, q) = (rule.spread("car"), rule.spread("quadcopter"));
                    let other = rule.spread("my-tractor");
                    assert!(
                        other.lo <= c.lo.min(q.lo) && other.hi >= c.hi.max(q.hi),
                        "{}",
                        rule.name()
                    );
                }
                // A cut sensor that diverged was cut from one that fails
                // (a diverged run where the edge passes would be a
                // confident wrong answer no spread covers).
                for r in rows
                    .iter()
                    .filter(|r| r.rule == rule && profile.is_none_or(|p| r.profile == p) && !r.truth.is_finite())
                {
                    if r.reference.is_none() {
                        // Read from the table: never a confident pass.
                        let t = embedded(&r.profile);
                        let a = imucheck::boundary::lookup::lookup(t, &r.sensor);
                        assert!(
                            !(a.pass && a.confidence == imucheck::boundary::lookup::Confidence::Confident),
                            "{file}: {} diverged where the table confidently passes: {a:?}",
                            rule.name()
                        );
                        continue;
                    }
                    assert!(
                        r.read > 2.0,
                        "{file}: {} diverged where the edge scores {}",
                        rule.name(),
                        r.read
                    );
                }
                // The spread covers every ratio measured, by at least 1 %.
                let s = rule.spread(profile_or_any);
                assert!(s.lo <= lo / 1.01 && s.hi >= hi * 1.01, "{}", rule.name());
            }
        }
    }

    /// The table's confident answers against a fresh Monte Carlo, on
    /// points the spreads were not fitted on: boundary/table-error.tsv's
    /// random points off the grid, each (rule, profile)'s rows alternately
    /// in one half or the other (record order), the per-profile spreads
    /// (interpolation, between levels) fitted on one half as the shipped
    /// ones are on all (range widened 1 %, `Spread::from_measured`) and the
    /// other half read with them; then the halves swapped. The other
    /// rules' spreads come from another record (boundary/edge-rules.tsv).
    /// Returns (confident answers, those the Monte Carlo contradicts).
    fn held_out_confident_errors() -> (usize, Vec<String>) {
        use imucheck::boundary::rules::{MEASURED, Spreads};
        let (_, rows) = record("boundary/table-error.tsv");
        let mut confident = 0;
        let mut wrong = Vec::new();
        for held in [0, 1] {
            let mut count = std::collections::HashMap::new();
            let (fit, test): (Vec<&Measured>, Vec<&Measured>) = rows.iter().partition(|r| {
                let k = count.entry((r.rule, r.profile.clone())).or_insert(0usize);
                *k += 1;
                *k % 2 != held
            });
            let fit: Vec<Measured> = fit.into_iter().cloned().collect();
            let mut spreads = MEASURED;
            for m in spreads.iter_mut().filter(|m| m.rule.per_profile()) {
                let (lo, hi, ..) = measured_range(&fit, m.rule, Some("car"));
                m.car = Spread::from_measured(lo, hi);
                let (lo, hi, ..) = measured_range(&fit, m.rule, Some("quadcopter"));
                m.quadcopter = Spread::from_measured(lo, hi);
            }
            for r in test {
                let a = imucheck::boundary::lookup::lookup_with(embedded(&r.profile), &r.sensor, &Spreads(&spreads));
                if a.confidence == imucheck::boundary::lookup::Confidence::Confident {
                    confident += 1;
                    let truth = r.truth.is_finite() && r.truth <= 2.0;
                    if a.pass != truth {
                        wrong.push(format!(
                            "{} {}: table {:?} {}, Monte Carlo {}",
                            r.profile,
                            r.rule.name(),
                            a.pass,
                            a.score,
                            r.truth
                        ));
                    }
                }
            }
        }
        (confident, wrong)
    }

    #[test]
    fn no_confident_table_answer_disagrees_with_its_monte_carlo_where_its_spreads_were_not_fitted() {
        let (confident, wrong) = held_out_confident_errors();
        eprintln!("held out: {confident} confident answers, {} wrong", wrong.len());
        assert!(confident >= 250, "only {confident} confident answers held out");
        assert!(
            wrong.is_empty(),
            "confident answers the Monte Carlo contradicts:\n{}",
            wrong.join("\n")
        );
    }

    #[test]
    fn rows_of_the_records_rerun_identically() {
        // The first row of each rule: the edge rules' read (the grid point
        // they read) and true scores re-simulated; the table's reading
        // re-read from the embedded table and its true score re-simulated.
        let grid = imucheck::boundary::Grid::shipped();
        let mut checked = 0;
        for (file, rules) in records() {
            let (_, rows) = record(file);
            for &rule in &rules {
                let r = rows.iter().find(|r| r.rule == rule).expect("a row");
                let read = match r.reference {
                    Some(i) => score(&r.profile, grid.sds(i)),
                    None => {
                        let t = embedded(&r.profile);
                        imucheck::boundary::lookup::lookup(t, &r.sensor).score
                    }
                };
                assert_eq!(read, r.read, "{file}: {} read", rule.name());
                assert_eq!(score(&r.profile, r.sensor), r.truth, "{file}: {} true", rule.name());
                checked += 1;
            }
        }
        assert_eq!(checked, Rule::ALL.len());
    }
}

#[test]
fn a_table_answer_is_sure_exactly_where_its_interval_clears_2() {
    // Invariant: a table answer's 95 % interval is the
    // score times the reading's measured spread and the 100-run band; a
    // confident answer's interval lies on one side of 2 and holds the
    // score, and an answer marginal only for being near 2 holds 2.
    use imucheck::boundary::lookup::{Confidence, MARGINAL_BAND, Reason, lookup};
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = (0, 0);
    for profile in ["car", "quadcopter"] {
        let Some(table) = imucheck::boundary::embedded::table(profile).unwrap() else {
            continue;
        };
        for f in std::fs::read_dir(root.join("datasheets")).unwrap() {
            let path = f.unwrap().path();
            if path.extension().is_none_or(|x| x != "yaml") {
                continue;
            }
            let sheet = imucheck::datasheet::Datasheet::read(&path).unwrap();
            for n in [1, 2, 4, 9, 16, 64, 256] {
                let a = lookup(&table, &sheet.sds.array(n));
                let Some((lo, hi)) = a.interval() else {
                    assert!(!a.score.is_finite());
                    continue;
                };
                assert!(lo <= a.score && a.score <= hi);
                assert!((hi / a.score / (a.spread.hi * MARGINAL_BAND) - 1.0).abs() < 1e-12);
                match &a.confidence {
                    Confidence::Confident => {
                        assert!(hi < 2.0 || lo > 2.0, "{profile} {} x{n}: {lo}-{hi}", sheet.name);
                        assert_eq!(a.pass, hi < 2.0);
                        checked.0 += 1;
                    }
                    Confidence::Marginal(Reason::NearTwo { .. } | Reason::NearTwoBetweenLevels { .. }) => {
                        assert!(lo <= 2.0 && 2.0 <= hi, "{profile} {} x{n}: {lo}-{hi}", sheet.name);
                        checked.1 += 1;
                    }
                    Confidence::Marginal(_) => {}
                }
            }
        }
    }
    assert!(checked.0 >= 20, "{checked:?}");
}
