//! The inputs and tables that got through. Each refusal names
//! the file, the line (and column or field) and what is allowed, with
//! exit status 2, never a panic, an abort or a silent drop.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use imucheck::boundary::grid::{AXIS_NAMES, Axis};
use imucheck::boundary::{Grid, Row, TableSpec, build};
use imucheck::mc::point::BiasPsdTuning;

fn imucheck(args: &[&str]) -> Output {
    crate::imucheck().args(args).output().unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("imucheck-hardening-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

/// A refusal: exit 2, one message naming `file` (and `line`, where
/// given) and containing each of `says`.
#[track_caller]
fn refused(o: &Output, file: &Path, line: Option<usize>, says: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let at = match line {
        Some(n) => format!("{}:{n}:", file.display()),
        None => format!("{}:", file.display()),
    };
    assert!(err.contains(&at), "no `{at}` in: {err}");
    for s in says {
        assert!(err.contains(s), "no `{s}` in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

/// A 12-point grid on the car profile and a table over it with stand-in
/// scores (0.5 + 0.4 lg gyro bias: 10 and 100 deg/h pass, 10000 fails).
fn small_table(name: &str) -> (PathBuf, String) {
    let axis = |i: usize, v: &[f64]| Axis {
        name: AXIS_NAMES[i],
        values: v.to_vec(),
    };
    let spec = TableSpec {
        profile: "car".into(),
        motion: None,
        filter: imucheck::sim::kf_terms::FilterVariant::Basic,
        runs: 100,
        seed: 1,
        tuning: BiasPsdTuning::default(),
        grid: Grid {
            axes: [
                axis(0, &[0.0]),
                axis(1, &[0.0]),
                axis(2, &[100.0]),
                axis(3, &[0.01]),
                axis(4, &[1.0, 10.0, 100.0]),
                axis(5, &[10.0, 100.0, 1000.0, 10000.0]),
            ],
        },
    };
    let p = tmp(name);
    let compute = |i: usize, g: f64| Row {
        index: i,
        score: 0.5 + 0.4 * g.log10() + 0.1 * spec.grid.values(i)[4].log10(),
        score_se: Some(0.05),
        exceed_fraction: 0.0,
        worst_state: "bg_z",
        diverged_runs: 0,
    };
    build(&spec, &p, false, None, &compute, &|_, _, _| {}).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    (p, text)
}

/// The 1-based line of the first row (after the column line).
fn first_row_line(text: &str) -> usize {
    text.lines().position(|l| l.starts_with("index\t")).unwrap() + 2
}

const SHEET: &str = "datasheets/mpu9150.yaml";

/// `simulate` with every figure but the accelerometer's bias and
/// higher-order errors, 10 runs: each test adds those it is about.
const SIMULATE: [&str; 11] = [
    "simulate",
    "--gyro-bias",
    "10 deg/h",
    "--accel-noise",
    "100 ug/rtHz",
    "--gyro-noise",
    "0.01 deg/rth",
    "--gyro-ho",
    "low",
    "--runs",
    "10",
];

fn root(p: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(p)
        .to_string_lossy()
        .into_owned()
}

/// Every reader of a table file: check, show, merge.
fn readers(table: &Path) -> Vec<Vec<String>> {
    let t = table.to_string_lossy().into_owned();
    let out = tmp("merged.tsv").to_string_lossy().into_owned();
    vec![
        vec![
            "check".into(),
            root(SHEET),
            "--table".into(),
            t.clone(),
            "--profile".into(),
            "car".into(),
            "--mode".into(),
            "table".into(),
            "--no-advice".into(),
        ],
        vec!["boundary".into(), "show".into(), "--table".into(), t.clone()],
        vec![
            "boundary".into(),
            "merge".into(),
            "--profile".into(),
            "car".into(),
            "--grid".into(),
            t.clone(),
            "--out".into(),
            out,
            t,
        ],
    ]
}

fn run(args: &[String]) -> Output {
    imucheck(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

#[test]
fn a_grid_bomb_is_refused_at_once_naming_the_line() {
    // Six lines declaring 60^6 = 4.7e10 points: refused before anything
    // is allocated, within a second and under a 100 MB address-space
    // limit (the allocation it once tried was 2.9 TB).
    let vals: Vec<String> = (1..=60).map(|v| v.to_string()).collect();
    let mut grid = String::from("# grid accel_ho: 0 1 2 3 4 5\n# grid gyro_ho: 0 1 2 3 4 5\n");
    for name in &AXIS_NAMES[2..] {
        grid += &format!("# grid {name}: {}\n", vals.join(" "));
    }
    let g = tmp("bomb.grid");
    std::fs::write(&g, &grid).unwrap();
    let out = tmp("bomb.tsv");
    let t0 = std::time::Instant::now();
    let o = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 100000; exec \"$0\" boundary build --profile car --grid \"$1\" --out \"$2\"")
        .arg(env!("CARGO_BIN_EXE_imucheck"))
        .arg(&g)
        .arg(&out)
        .output()
        .unwrap();
    assert!(t0.elapsed().as_secs_f64() < 1.0, "{:?}", t0.elapsed());
    refused(&o, &g, Some(6), &["6 x 6 x 60 x 60 x 60 x 60 points: at most 500000"]);
    // A table whose header declares it: every reader refuses alike.
    let table = tmp("bomb-table.tsv");
    std::fs::write(&table, format!("# imucheck boundary table\n# profile: car\n{grid}")).unwrap();
    for args in readers(&table) {
        refused(&run(&args), &table, Some(8), &["at most 500000"]);
    }
    // Too many values on one axis.
    let many: Vec<String> = (1..=65).map(|v| v.to_string()).collect();
    std::fs::write(&g, grid.replace(&vals.join(" "), &many.join(" "))).unwrap();
    let o = imucheck(&[
        "boundary",
        "build",
        "--profile",
        "car",
        "--grid",
        g.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(&o, &g, Some(3), &["65 values on axis accel_noise_ug_rthz: at most 64"]);
}

#[test]
fn a_bad_grid_names_its_line_and_value() {
    let good = Grid::shipped().header_lines().join("\n") + "\n";
    let g = tmp("bad.grid");
    let out = tmp("bad-grid.tsv");
    for (from, to, line, says) in [
        (
            "# grid accel_bias_mg: 0.1 0.3162",
            "# grid accel_bias_mg: 0.3162 0.1",
            5,
            "`0.1` after `0.3162` on axis accel_bias_mg: values ascend",
        ),
        (
            "# grid accel_ho: 0 1 2 3 4 5",
            "# grid accel_ho: 0 1 7",
            1,
            "`7` on axis accel_ho: levels are 0-5",
        ),
        (
            "# grid gyro_noise_deg_rth: 0.01",
            "# grid gyro_noise_deg_rth: -0.01",
            4,
            "`-0.01` on axis gyro_noise_deg_rth: values are finite and > 0",
        ),
        (
            "# grid gyro_bias_deg_h: 0.1",
            "# grid gyro_bias_deg_h: 1e400",
            6,
            "`1e400` on axis gyro_bias_deg_h: values are finite and > 0",
        ),
        (
            "# grid gyro_ho",
            "# grid gyro_h0",
            2,
            "axis `gyro_h0` where `gyro_ho` belongs",
        ),
    ] {
        std::fs::write(&g, good.replacen(from, to, 1)).unwrap();
        let o = imucheck(&[
            "boundary",
            "build",
            "--profile",
            "car",
            "--grid",
            g.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        refused(&o, &g, Some(line), &[says]);
    }
    std::fs::write(&g, good.lines().take(4).collect::<Vec<_>>().join("\n")).unwrap();
    let o = imucheck(&[
        "boundary",
        "build",
        "--profile",
        "car",
        "--grid",
        g.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(&o, &g, None, &["4 of the six", "missing `accel_bias_mg`"]);
}

#[test]
fn a_header_that_differs_names_its_line() {
    let (p, text) = small_table("seed.tsv");
    let n = text.lines().position(|l| l == "# seed: 1").unwrap() + 1;
    std::fs::write(&p, text.replace("# seed: 1\n", "# seed: 2\n")).unwrap();
    for args in readers(&p) {
        refused(&run(&args), &p, Some(n), &["found `# seed: 2`, expected `# seed: 1`"]);
    }
    // A long line differing late is quoted from near the difference.
    let (p, text) = small_table("tuning.tsv");
    let n = text.lines().position(|l| l.starts_with("# tuning:")).unwrap() + 1;
    std::fs::write(&p, text.replace("T_b = 1000 s", "T_b = 2000 s")).unwrap();
    refused(&run(&readers(&p)[1]), &p, Some(n), &["T_b = 2000 s", "T_b = 1000 s"]);
}

#[test]
fn a_table_cut_without_its_last_newline_is_refused_by_every_reader() {
    let (p, text) = small_table("cut.tsv");
    let cut = &text[..text.len() - 5];
    std::fs::write(&p, cut).unwrap();
    let last = cut.lines().count();
    for args in readers(&p) {
        refused(&run(&args), &p, Some(last), &["ends in the middle of this line"]);
    }
}

#[test]
fn impossible_table_values_are_refused_with_file_and_line() {
    let (p, text) = small_table("values.tsv");
    let at = first_row_line(&text);
    let row: Vec<&str> = text.lines().nth(at - 1).unwrap().split('\t').collect();
    // Columns 7-11: score, score_se, exceed_fraction, worst_state, diverged_runs.
    for (col, value, says) in [
        (7, "inf", "a score is infinite only when every run diverged"),
        (7, "1e400", "a score is infinite only when every run diverged"),
        (7, "0", "is not > 0"),
        (8, "-5", "score_se `-5` is not a finite number from 0 to the score"),
        (8, "1e30", "score_se `1e30` is not a finite number from 0 to the score"),
        (9, "inf", "exceed_fraction `inf` is outside 0 to 1"),
        (9, "2", "exceed_fraction `2` is outside 0 to 1"),
        (9, "-0.5", "exceed_fraction `-0.5` is outside 0 to 1"),
        (11, "101", "diverged_runs 101 is more than the table's 100 runs"),
    ] {
        let mut bad = row.clone();
        bad[col] = value;
        let corrupt = text.replacen(&row.join("\t"), &bad.join("\t"), 1);
        std::fs::write(&p, &corrupt).unwrap();
        for args in readers(&p) {
            refused(&run(&args), &p, Some(at), &[says]);
        }
    }
}

#[test]
fn merge_refuses_its_own_input_as_out_and_a_shard_holding_another_shards_points() {
    let (p, text) = small_table("shard.tsv");
    let ps = p.to_str().unwrap();
    let o = imucheck(&["boundary", "merge", "--profile", "car", "--grid", ps, "--out", ps, ps]);
    refused(&o, &p, None, &["exists already", "never overwrites"]);
    assert_eq!(std::fs::read_to_string(&p).unwrap(), text, "the input is untouched");
    // Labelled shard 2/3, holding point 0 (shard 1/3's).
    let at = first_row_line(&text);
    let labelled = text.replacen("index\t", "# shard: 2/3\nindex\t", 1);
    std::fs::write(&p, labelled).unwrap();
    let o = imucheck(&[
        "boundary",
        "merge",
        "--profile",
        "car",
        "--grid",
        ps,
        "--out",
        tmp("m.tsv").to_str().unwrap(),
        ps,
    ]);
    refused(
        &o,
        &p,
        Some(at + 1),
        &["point 0 is not shard 2/3's (its points are 1, 4, 7, ...)"],
    );
}

#[test]
fn profile_values_no_vehicle_can_have_are_refused_with_line_and_column() {
    let good = "0,50.425,-3.5958333,50,0,10,0,0,0,90\n0.01,50.425,-3.595831893,50,0,10,0,0,0,90\n";
    let p = tmp("profile.csv");
    for (col, value, field) in [
        (8, "1.8e19", "pitch"),
        (9, "-1e308", "yaw"),
        (2, "-1e7", "longitude"),
        (3, "-1e7", "height"),
        (5, "5000", "v_E"),
        (7, "400", "roll"),
    ] {
        let mut row: Vec<&str> = good.lines().nth(1).unwrap().split(',').collect();
        row[col] = value;
        std::fs::write(&p, format!("{}\n{}\n", good.lines().next().unwrap(), row.join(","))).unwrap();
        let o = imucheck(
            &[
                &SIMULATE[..],
                &[
                    "--accel-bias",
                    "1 mg",
                    "--accel-ho",
                    "low",
                    "--profile",
                    p.to_str().unwrap(),
                ],
            ]
            .concat(),
        );
        refused(
            &o,
            &p,
            Some(2),
            &[
                &format!("field `{field}`"),
                &format!("(column {})", col + 1),
                "is outside [",
            ],
        );
    }
}

#[test]
fn figures_beyond_any_sensor_are_refused_by_datasheets_and_simulate_alike() {
    let p = tmp("50g.yaml");
    std::fs::write(
        &p,
        "name: x\nsource: y\naccelerometer:\n  bias: 50 g\n  noise: 100 ug/rtHz\ngyroscope:\n  bias: 10 deg/h\n  noise: 0.01 deg/rth\n",
    )
    .unwrap();
    let o = imucheck(&[p.to_str().unwrap()]);
    refused(
        &o,
        &p,
        Some(4),
        &["field `accelerometer.bias`", "found 50 g", "above 1 g"],
    );
    let o = imucheck(
        &[
            &SIMULATE[..],
            &["--accel-bias", "1 mg", "--accel-sf", "150 %", "--accel-cross", "0.1 %"],
        ]
        .concat(),
    );
    refused(
        &o,
        Path::new("<command line>"),
        None,
        &["option `--accel-sf`", "found `150 %`", "above 10 %"],
    );
    let o = imucheck(&[&SIMULATE[..], &["--accel-bias", "50 g", "--accel-ho", "low"]].concat());
    refused(
        &o,
        Path::new("<command line>"),
        None,
        &["option `--accel-bias`", "found `50 g`", "above 1 g"],
    );
}

#[test]
fn messages_quote_input_bounded_and_visibly() {
    let p = tmp("echo.yaml");
    let sheet = |bias: &str| {
        format!(
            "name: x\nsource: y\naccelerometer:\n  bias: {bias}\n  noise: 100 ug/rtHz\ngyroscope:\n  bias: 10 deg/h\n  noise: 0.01 deg/rth\n"
        )
    };
    // 600,000 digits: the message stays short.
    std::fs::write(&p, sheet(&format!("1{} mg", "0".repeat(600_000)))).unwrap();
    let o = imucheck(&[p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stderr.len() < 2000, "{} bytes on stderr", o.stderr.len());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("..."),
        "cut with an ellipsis"
    );
    // A zero-width space inside a number is shown, escaped.
    std::fs::write(&p, sheet("2.3\u{200b}6 mg")).unwrap();
    let o = imucheck(&[p.to_str().unwrap()]);
    refused(&o, &p, Some(4), &["2.3\\u{200b}6"]);
    // Invalid UTF-8: the byte, its line and column.
    let mut bytes = sheet("3 mg").into_bytes();
    let at = bytes.iter().position(|&b| b == b'3').unwrap();
    bytes[at] = 0xff;
    std::fs::write(&p, &bytes).unwrap();
    let o = imucheck(&[p.to_str().unwrap()]);
    refused(&o, &p, Some(4), &[&format!("byte {at} (0xff, column 9) is not UTF-8")]);
}

#[test]
fn the_checksum_catches_a_changed_digit_a_removed_rung_and_a_missing_seal() {
    let (p, text) = small_table("sealed.tsv");
    let last = text.lines().count();
    assert!(
        text.lines().last().unwrap().starts_with("# checksum: fnv1a-64 "),
        "a whole table is sealed"
    );
    assert!(text.contains("# refinement:"), "and refined");
    // One digit of one score changed to another valid score.
    let at = first_row_line(&text);
    let row = text.lines().nth(at - 1).unwrap();
    let changed = row.replacen("\t0.9\t", "\t0.8\t", 1);
    assert_ne!(changed, row);
    std::fs::write(&p, text.replacen(row, &changed, 1)).unwrap();
    for args in readers(&p) {
        refused(&run(&args), &p, Some(last), &["is not that of the lines above it"]);
    }
    // A refinement rung removed.
    let rung = text
        .lines()
        .collect::<Vec<_>>()
        .iter()
        .rposition(|l| !l.starts_with('#'))
        .unwrap();
    let lines: Vec<&str> = text
        .lines()
        .enumerate()
        .filter(|&(i, _)| i != rung)
        .map(|(_, l)| l)
        .collect();
    std::fs::write(&p, lines.join("\n") + "\n").unwrap();
    refused(
        &run(&readers(&p)[0]),
        &p,
        Some(last - 1),
        &["is not that of the lines above it"],
    );
    // No checksum on a whole table: refused, and `build --resume` seals it.
    let unsealed: String = text
        .lines()
        .filter(|l| !l.starts_with("# checksum"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&p, &unsealed).unwrap();
    refused(
        &run(&readers(&p)[1]),
        &p,
        None,
        &["closing `# checksum: fnv1a-64 ...` line is not"],
    );
    let ps = p.to_str().unwrap();
    let o = imucheck(&[
        "boundary",
        "build",
        "--profile",
        "car",
        "--grid",
        ps,
        "--out",
        ps,
        "--resume",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(&p).unwrap(), text, "resealed, the same bytes");
}

#[test]
fn every_whole_shipped_table_is_sealed_and_a_changed_digit_in_a_copy_is_caught() {
    for profile in ["car", "quadcopter"] {
        let text = imucheck::boundary::embedded::text(profile).unwrap();
        let spec = imucheck::boundary::table_spec(profile).unwrap();
        let t = imucheck::boundary::table::parse_table(text, Path::new(profile), &spec).unwrap();
        if !t.sealed {
            // A build in progress: not every point is there yet.
            assert!(t.rows.len() < spec.grid.len(), "{profile}: whole but unsealed");
            eprintln!(
                "{profile}: {} of {} points, not sealed yet (a rebuild in progress)",
                t.rows.len(),
                spec.grid.len()
            );
            continue;
        }
        // Change the last digit of the score in the middle row.
        let lines: Vec<&str> = text.lines().collect();
        // A point row from the middle on whose score (column 8) has a
        // fraction.
        let mid = (lines.len() / 2..lines.len())
            .find(|&i| {
                lines[i]
                    .split('\t')
                    .nth(7)
                    .is_some_and(|c| c.contains('.') && !lines[i].starts_with('#'))
            })
            .unwrap();
        let mut cells: Vec<String> = lines[mid].split('\t').map(String::from).collect();
        let last = cells[7].pop().unwrap();
        cells[7].push(if last == '1' { '2' } else { '1' });
        let mut copy: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        copy[mid] = cells.join("\t");
        let p = tmp(&format!("{profile}-copy.tsv"));
        std::fs::write(&p, copy.join("\n") + "\n").unwrap();
        refused(
            &run(&[
                "boundary".into(),
                "show".into(),
                "--profile".into(),
                profile.into(),
                "--table".into(),
                p.to_string_lossy().into_owned(),
            ]),
            &p,
            Some(lines.len()),
            &["is not that of the lines above it"],
        );
    }
}
