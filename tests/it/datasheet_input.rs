//! Datasheets typed as printed (issue 9 §3): the spellings datasheets use
//! are read as meant, and every refusal names the field as written, its
//! line, what was found and how to fix it, all problems of a file at once.

use std::path::Path;
use std::process::Command;

use imucheck::advisor::datasheet::{Datasheet, Grade};
use imucheck::sim::earth::{DEG_TO_RAD, G_0};

fn sheet(accel: &str, gyro: &str) -> String {
    format!("name: X\nsource: test figures\naccelerometer:\n{accel}gyroscope:\n{gyro}")
}

fn parse(text: &str) -> Result<Datasheet, imucheck::error::Error> {
    Datasheet::parse(text, Path::new("x.yaml"))
}

fn rel(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

#[test]
fn printed_spellings_give_the_figures_meant() {
    // One datasheet per spelling, each figure against its SI value.
    let d2r = DEG_TO_RAD;
    let cases: Vec<(&str, &str, f64)> = vec![
        ("gyroscope.bias", "3 deg/sec", 3.0 * d2r),
        ("gyroscope.bias", "3 °/sec", 3.0 * d2r),
        ("gyroscope.bias", "3 mrad/s", 3e-3),
        ("gyroscope.bias", "±3 dps", 3.0 * d2r),
        ("gyroscope.bias", "[3 dps, -3 dps, 3 dps]", 3.0 * d2r),
        ("gyroscope.bias", "0.5 dps (typ)", 0.5 * d2r),
        ("gyroscope.noise", "0.005 dps/sqrtHz", 0.005 * d2r),
        ("gyroscope.noise", "0.005 dps/√(Hz)", 0.005 * d2r),
        ("gyroscope.noise", "0.005 dps/Hz^0.5", 0.005 * d2r),
        ("gyroscope.noise", "0.3 deg/rt-hr", 0.3 * d2r / 60.0),
        ("gyroscope.noise", "0.3 deg/√hour", 0.3 * d2r / 60.0),
        ("accelerometer.noise", "0.3 ft/s/√h", 0.3 * 0.3048 / 60.0),
        ("accelerometer.bias", "50 mm/s^2", 0.05),
        ("accelerometer.bias", "20 milli-g", 0.02 * G_0),
        ("accelerometer.bias", "±20 mg", 0.02 * G_0),
        ("accelerometer.scale_factor", "0.5 percent", 0.005),
        ("accelerometer.scale_factor", "±1 %", 0.01),
        ("gyroscope.g_sensitivity", "0.01 dps/(m/s^2)", 0.01 * d2r),
    ];
    for (field, value, si) in cases {
        let (section, key) = field.split_once('.').unwrap();
        let mut a = vec![("bias", "1 mg"), ("noise", "100 ug/rtHz")];
        let mut g = vec![("bias", "1 deg/h"), ("noise", "0.01 deg/rth")];
        let list = if section == "accelerometer" { &mut a } else { &mut g };
        match list.iter_mut().find(|(k, _)| *k == key) {
            Some(kv) => kv.1 = value,
            None => list.push((key, value)),
        }
        let body = |l: &[(&str, &str)]| -> String {
            l.iter()
                .map(|(k, v)| {
                    let v = if v.starts_with('[') {
                        v.to_string()
                    } else {
                        format!("\"{v}\"")
                    };
                    format!("  {k}: {v}\n")
                })
                .collect()
        };
        let d = parse(&sheet(&body(&a), &body(&g))).unwrap_or_else(|e| panic!("{field}: {value}: {e}"));
        let s = &d.sds;
        let got = match field {
            "gyroscope.bias" => s.gyro_bias.max(),
            "gyroscope.noise" => s.gyro_noise,
            "accelerometer.noise" => s.accel_noise,
            "accelerometer.bias" => s.accel_bias.max(),
            "accelerometer.scale_factor" => s.accel_ho.scale_factor,
            "gyroscope.g_sensitivity" => s.gyro_ho.g_sensitivity,
            _ => unreachable!(),
        };
        assert!(rel(got, si), "{field}: {value}: {got} vs {si}");
        if field == "gyroscope.bias" && value.starts_with('[') {
            assert!(s.gyro_bias.iter().all(|&x| rel(x, si)), "signed axes give magnitudes");
        }
    }
}

#[test]
fn sigma_is_read_with_its_word() {
    for (text, want) in [
        ("3", 3.0),
        ("3 sigma", 3.0),
        ("\"3σ\"", 3.0),
        ("3-sigma", 3.0),
        ("2 SD", 2.0),
    ] {
        let t = format!(
            "sigma: {text}\n{}",
            sheet(
                "  bias: 3 mg\n  noise: 100 ug/rtHz\n",
                "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n"
            )
        );
        let d = parse(&t).unwrap_or_else(|e| panic!("sigma: {text}: {e}"));
        assert_eq!(d.sigma, want);
        assert!(rel(d.sds.accel_bias.x, 3e-3 * G_0 / want));
    }
}

/// The messages of a refused file, one per problem, as printed.
fn refusal(text: &str) -> Vec<String> {
    let e = parse(text).expect_err("must be refused");
    e.each().map(|x| x.headline()).collect()
}

#[test]
fn every_problem_is_named_at_once_in_file_order() {
    let text = "name: Test\nsource: x\nsigma: three\naccelerometer:\n  bias: ±20 mg\n  nosie: 100 ug/rtHz\n  scale_factor: 0.5 percent\ngyroscope:\n  bias: [3 dps, -3 dps, 3 dps]\n  noise: -0.005 dps/rtHz\n  bias: 2 dps\n  g_sens: 0.1 dps/g\n  cross_axis: 20 LSB\ngyro_noise: 1\n";
    let m = refusal(text);
    let want: [(&str, &[&str]); 8] = [
        ("x.yaml:3: field `sigma`", &["`three`", "how many SDs", "sigma: 3"]),
        (
            "x.yaml:4: field `accelerometer.noise`",
            &["is missing", "noise: 100 ug/rtHz", "under `accelerometer:`"],
        ),
        (
            "x.yaml:6: field `accelerometer.nosie`",
            &["unknown key `nosie`", "did you mean `noise`?"],
        ),
        // Echoed as typed, not in SI.
        ("x.yaml:10: field `gyroscope.noise`", &["`-0.005 dps/rtHz`", "negative"]),
        (
            "x.yaml:11: field `gyroscope.bias`",
            &["given twice (lines 9 and 11)", "keep one"],
        ),
        (
            "x.yaml:12: field `gyroscope.g_sens`",
            &["did you mean `g_sensitivity`?"],
        ),
        (
            "x.yaml:13: field `gyroscope.cross_axis`",
            &["`20 LSB`", "sensor counts", "divide it by"],
        ),
        (
            "x.yaml:14: field `gyro_noise`",
            &["write it as `noise:` under `gyroscope:`"],
        ),
    ];
    assert_eq!(m.len(), want.len(), "{m:#?}");
    for (got, (head, needles)) in m.iter().zip(want) {
        assert!(got.starts_with(head), "{got} should start {head}");
        for n in needles {
            assert!(got.contains(n), "{got} lacks {n}");
        }
        assert!(!got.contains("DuplicateKeyPolicy") && !got.contains("invalid"), "{got}");
    }
}

#[test]
fn lsb_figures_name_the_sensitivity_that_converts_them() {
    let m = refusal(&sheet(
        "  bias: 60 LSB\n  noise: 100 ug/rtHz\n",
        "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
    ));
    assert!(m[0].contains("accelerometer's sensitivity (LSB/g"), "{m:?}");
    let m = refusal(&sheet(
        "  bias: 1 mg\n  noise: 100 ug/rtHz\n",
        "  bias: 131 LSB\n  noise: 0.01 deg/rth\n",
    ));
    assert!(m[0].contains("gyro's sensitivity (LSB/(°/s)"), "{m:?}");
}

#[test]
fn other_typos_and_misplacements_get_a_fix() {
    let m = refusal(&sheet(
        "  bias: 1 mg\n  noise: 100 ug/rtHz\n  g_sensitivity: 0.1 dps/g\n",
        "  offset: 3 deg/h\n  noise: 0.01 deg/rth\n",
    ));
    assert!(
        m.iter()
            .any(|x| x.contains("`g_sensitivity` belongs under `gyroscope:`")),
        "{m:?}"
    );
    assert!(
        m.iter()
            .any(|x| x.contains("unknown key `offset`; did you mean `bias`?")),
        "{m:?}"
    );
    assert!(m.iter().any(|x| x.contains("`gyroscope.bias` is missing")), "{m:?}");
    let m = refusal(
        "name: X\nsource: y\naccelerometer:\n  bias: 1 mg\n  noise: 100 ug/rtHz\ngyro:\n  bias: 1 deg/h\n  noise: 0.01 deg/rth\n",
    );
    assert!(
        m.iter()
            .any(|x| x.contains("unknown key `gyro`; did you mean `gyroscope`?")),
        "{m:?}"
    );
    let m = refusal(&sheet(
        "  bias: 1 mg\n  noise: 100\n",
        "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
    ));
    assert!(
        m[0].contains("bare number 100") && m[0].contains("e.g. `noise: 100 ug/rtHz`"),
        "{m:?}"
    );
    let m = refusal(&sheet(
        "  bias: 3 dps (max)\n  noise: 100 ug/rtHz\n",
        "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
    ));
    assert!(m[0].contains("not an SD figure"), "{m:?}");
}

#[test]
fn the_grade_sets_the_typical_figures_and_is_checked() {
    let base = sheet(
        "  bias: 20 mg\n  noise: 70 ug/rtHz\n",
        "  bias: 0.5 deg/s\n  noise: 2.8 mdps/rtHz\n",
    );
    let d = parse(&base).unwrap();
    assert_eq!((d.grade, d.grade_given), (Grade::Consumer, false));
    assert_eq!(d.missing.len(), 5);
    let t = d.typical_sds().unwrap();
    assert!(rel(t.gyro_ho.scale_factor, 0.005) && rel(t.accel_ho.cross_axis, 0.01));
    assert!(rel(t.gyro_ho.g_sensitivity, 0.1 * DEG_TO_RAD / G_0));
    let d = parse(&format!("grade: tactical\n{base}")).unwrap();
    assert!(d.grade_given && d.typical_sds().is_none(), "tactical: one outcome");
    let m = refusal(&format!("grade: hobby\n{base}"));
    assert!(m[0].contains("allowed: consumer, industrial, tactical"), "{m:?}");
}

#[test]
fn a_mistyped_command_is_named_as_one() {
    let out = Command::new(env!("CARGO_BIN_EXE_imucheck"))
        .args(["chek", "datasheets/tactical.yaml"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("did you mean `imucheck check`?"), "{err}");
    assert!(!err.contains("os error"), "{err}");
}

#[test]
fn the_readme_lists_the_units_help_verbatim() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    assert!(
        readme.contains(imucheck::units::UNITS_HELP),
        "README's unit list differs from --help's"
    );
    // And every example the list gives reads as its dimension.
    use imucheck::units::{Dimension::*, parse_quantity};
    for (u, d) in [
        ("deg/s/rtHz", RateNoise),
        ("dps/Hz^0.5", RateNoise),
        ("deg/√hour", RateNoise),
        ("ft/s/√h", AccelNoise),
        ("mm/s^2", Acceleration),
        ("dps/(m/s^2)", GSensitivity),
    ] {
        assert!(parse_quantity(&format!("1 {u}"), d).is_ok(), "{u}");
    }
}
