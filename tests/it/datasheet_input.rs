//! Datasheets typed as printed: the spellings datasheets use
//! are read as meant, and every refusal names the field as written, its
//! line, what was found and how to fix it, all problems of a file at once.

use std::path::Path;

use imucheck::datasheet::{Datasheet, Grade};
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
        "  bias: 3 mg (max)\n  noise: 100 ug/rtHz\n",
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
    let out = crate::imucheck()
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
fn golden_the_guide_lists_the_units_help_verbatim() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/guide.md")).unwrap();
    assert!(
        readme.contains(imucheck::units::UNITS_HELP),
        "docs/guide.md's unit list differs from --help's"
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

/// The spellings and keys of printed datasheets, round two.
mod round_two {
    use super::*;

    const DPH: f64 = DEG_TO_RAD / 3600.0;

    fn notes(d: &Datasheet) -> String {
        d.notes.join("\n")
    }

    #[test]
    fn times_sign_flattened_powers_and_micrometres_read_as_meant() {
        let d = parse(&sheet(
            "  bias: 50 µm/sec²\n  noise: 120 µg x Hz-1/2\n",
            "  bias: 3 deg/h\n  noise: 0.005 dps/Hz1/2\n",
        ))
        .unwrap();
        assert!(rel(d.sds.accel_bias.x, 50e-6), "{}", d.sds.accel_bias.x);
        assert!(rel(d.sds.accel_noise, 120e-6 * G_0));
        assert!(rel(d.sds.gyro_noise, 0.005 * DEG_TO_RAD));
        // Reports print the unit as written.
        assert_eq!(d.written("accelerometer.noise").unwrap().unit, "µg x Hz-1/2");
    }

    #[test]
    fn percent_of_full_scale_needs_the_range_and_reads_against_it() {
        let d = parse(&sheet(
            "  range: ±16 g\n  bias: 0.5 %FS\n  noise: 100 ug/rtHz\n  scale_factor: 0.1 %FS\n",
            "  range: ±2000 dps\n  bias: 0.1 % FS\n  noise: 0.01 deg/rth\n",
        ))
        .unwrap();
        assert!(rel(d.sds.accel_bias.x, 0.005 * 16.0 * G_0));
        assert!(rel(d.sds.gyro_bias.x, 2.0 * DEG_TO_RAD));
        assert!(rel(d.sds.accel_ho.scale_factor, 0.001));
        assert!(notes(&d).contains("share of the full-scale range"), "{}", notes(&d));
        let m = refusal(&sheet(
            "  bias: 0.5 %FS\n  noise: 100 ug/rtHz\n",
            "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
        ));
        assert!(
            m[0].starts_with("x.yaml:4: field `accelerometer.bias`") && m[0].contains("range: 16 g"),
            "{m:?}"
        );
        let m = refusal(&sheet(
            "  range: 0 g\n  bias: 1 mg\n  noise: 100 ug/rtHz\n",
            "  bias: 3 deg/h\n  noise: 0.01 %FS\n",
        ));
        assert!(
            m[0].contains("accelerometer.range") && m[0].contains("above 0"),
            "{m:?}"
        );
        assert!(m[1].contains("not given as a percentage of full scale"), "{m:?}");
    }

    #[test]
    fn bounds_are_read_only_with_bound_sigma() {
        for b in [
            "< 6 deg/hr",
            "≤ 6 deg/hr",
            "<= 6 deg/hr",
            "up to 6 deg/hr",
            "6 deg/hr max",
            "6 deg/hr (max)",
        ] {
            let text = sheet(
                "  bias: 3 mg\n  noise: 100 ug/rtHz\n",
                &format!("  bias: {b}\n  noise: 0.01 deg/rth\n"),
            );
            let m = refusal(&text);
            assert!(
                m[0].starts_with("x.yaml:7: field `gyroscope.bias`") && m[0].contains("bound_sigma: 3"),
                "{b}: {m:?}"
            );
            // Told how many SDs a bound is, the SD is the bound / 3, while
            // `sigma` still divides the '±' figures.
            let d = parse(&format!("bound_sigma: 3\nsigma: 2\n{text}")).unwrap();
            assert!(rel(d.sds.gyro_bias.x, 2.0 * DPH), "{b}: {}", d.sds.gyro_bias.x / DPH);
            assert!(rel(d.sds.accel_bias.x, 1.5e-3 * G_0), "{b}");
            assert!(notes(&d).contains("read as 3 SDs"), "{b}");
        }
        // A noise bound is the worse figure, used as it stands.
        let d = parse(&format!(
            "bound_sigma: 3\n{}",
            sheet(
                "  bias: 3 mg\n  noise: < 150 ug/rtHz\n",
                "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n"
            )
        ))
        .unwrap();
        assert!(rel(d.sds.accel_noise, 150e-6 * G_0));
        let m = refusal(&sheet(
            "  bias: \"> 3 mg\"\n  noise: 100 ug/rtHz\n",
            "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
        ));
        assert!(m[0].contains("lower bound"), "{m:?}");
        let m = refusal(&format!(
            "bound_sigma: none\n{}",
            sheet(
                "  bias: 3 mg\n  noise: 100 ug/rtHz\n",
                "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n"
            )
        ));
        assert!(
            m[0].contains("field `bound_sigma`") && m[0].contains("how many SDs a bound"),
            "{m:?}"
        );
    }

    #[test]
    fn every_bias_key_stands_for_the_turn_on_bias_by_the_stated_rule() {
        let gyro = |keys: &str| {
            sheet(
                "  bias: 3 mg\n  noise: 100 ug/rtHz\n",
                &format!("{keys}  noise: 0.01 deg/rth\n"),
            )
        };
        // Each key alone is the bias, with the note the rule gives.
        for (key, note) in [
            ("bias", None),
            ("turn_on_bias", None),
            ("zero_rate_offset", None),
            (
                "bias_over_temperature",
                Some("the bias over temperature (5 deg/h) stands for it"),
            ),
        ] {
            let d = parse(&gyro(&format!("  {key}: 5 deg/h\n"))).unwrap_or_else(|e| panic!("{key}: {e}"));
            assert!(rel(d.sds.gyro_bias.x, 5.0 * DPH), "{key}");
            match note {
                None => assert!(d.notes.is_empty(), "{key}: {:?}", d.notes),
                Some(n) => assert!(notes(&d).contains(n), "{key}: {:?}", d.notes),
            }
        }
        // The in-run stability alone stands for it only for a
        // factory-calibrated module; for any other it is refused with the
        // remedy, never a silent favourable pass (docs/method.md §4).
        for key in ["in_run_bias_stability", "bias_instability"] {
            let d = parse(&format!("calibrated: true\n{}", gyro(&format!("  {key}: 5 deg/h\n"))))
                .unwrap_or_else(|e| panic!("{key}: {e}"));
            assert!(rel(d.sds.gyro_bias.x, 5.0 * DPH), "{key}");
            assert!(
                notes(&d).contains("only the in-run bias stability (5 deg/h) is given"),
                "{key}"
            );
            let m = refusal(&gyro(&format!("  {key}: 5 deg/h\n")));
            assert!(
                m[0].starts_with(&format!("x.yaml:7: field `gyroscope.{key}`"))
                    && m[0].contains("understates the turn-on bias")
                    && m[0].contains("zero_rate_offset")
                    && m[0].contains("calibrated: true"),
                "{key}: {m:?}"
            );
        }
        for key in ["turn_on_bias", "zero_g_offset", "bias_over_temperature"] {
            let d = parse(&sheet(
                &format!("  {key}: 2 mg\n  noise: 100 ug/rtHz\n"),
                "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
            ))
            .unwrap_or_else(|e| panic!("{key}: {e}"));
            assert!(rel(d.sds.accel_bias.x, 2e-3 * G_0), "{key}");
        }
        // The turn-on figure wins; the others are named as not used, why.
        let d = parse(&gyro(
            "  in_run_bias_stability: 2 deg/h\n  turn_on_bias: 50 deg/h\n  bias_over_temperature: 90 deg/h\n",
        ))
        .unwrap();
        assert!(rel(d.sds.gyro_bias.x, 50.0 * DPH));
        let n = notes(&d);
        assert!(
            n.contains("in_run_bias_stability (2 deg/h) is not used") && n.contains("far smaller"),
            "{n}"
        );
        assert!(
            n.contains("bias_over_temperature (90 deg/h) is not used") && n.contains("one temperature"),
            "{n}"
        );
        // Over temperature before in-run stability.
        let d = parse(&gyro(
            "  in_run_bias_stability: 2 deg/h\n  bias_over_temperature: 90 deg/h\n",
        ))
        .unwrap();
        assert!(rel(d.sds.gyro_bias.x, 90.0 * DPH));
        // Two keys for one figure, and none at all, are refused.
        let m = refusal(&gyro("  bias: 5 deg/h\n  zero_rate_offset: 6 deg/h\n"));
        assert!(
            m[0].starts_with("x.yaml:8: field `gyroscope.zero_rate_offset`") && m[0].contains("both the turn-on bias"),
            "{m:?}"
        );
        let m = refusal(&gyro("  bias_instability: 5 deg/h\n  in_run_bias_stability: 6 deg/h\n"));
        assert!(m.iter().any(|x| x.contains("both the in-run bias stability")), "{m:?}");
        let m = refusal(&gyro(""));
        assert!(
            m[0].contains("`gyroscope.bias` is missing") && m[0].contains("in_run_bias_stability"),
            "{m:?}"
        );
        // An unused figure is still checked.
        let m = refusal(&gyro("  bias: 5 deg/h\n  bias_over_temperature: 90\n"));
        assert!(
            m[0].contains("gyroscope.bias_over_temperature") && m[0].contains("bare number"),
            "{m:?}"
        );
    }

    #[test]
    fn calibrated_sets_the_grade_so_it_is_not_inferred_from_a_bias_figure() {
        let base = sheet(
            "  in_run_bias_stability: 15 ug\n  noise: 60 ug/rtHz\n",
            "  in_run_bias_stability: 8 deg/h\n  noise: 0.01 deg/s/rtHz\n",
        );
        // Not inferred tactical from 8 deg/h of in-run stability (a
        // favourable pass in silence): refused, both sections, with the remedy.
        let m = refusal(&base);
        assert_eq!(m.len(), 2, "{m:?}");
        assert!(m.iter().all(|x| x.contains("only the in-run bias stability")), "{m:?}");
        let d = parse(&format!("calibrated: true\n{base}")).unwrap();
        assert_eq!(
            (d.grade, d.grade_given, d.calibrated),
            (Grade::Industrial, true, Some(true))
        );
        assert!(
            notes(&d).contains("factory-calibrated module (`calibrated: true`)"),
            "{:?}",
            d.notes
        );
        let t = d.typical_sds().unwrap();
        assert!(rel(
            t.gyro_ho.scale_factor,
            imucheck::mc::point::Level::Low.gyro().scale_factor
        ));
        let d = parse(&format!(
            "calibrated: no\n{}",
            sheet(
                "  bias: 15 mg\n  noise: 60 ug/rtHz\n",
                "  bias: 1 deg/s\n  noise: 0.01 deg/s/rtHz\n"
            )
        ))
        .unwrap();
        assert_eq!(d.grade, Grade::Consumer);
        let m = refusal(&format!("calibrated: no\n{base}"));
        assert!(m[0].contains("only the in-run bias stability"), "{m:?}");
        let m = refusal(&format!("calibrated: false\ngrade: industrial\n{base}"));
        assert!(m[0].contains("contradicts `grade: industrial`"), "{m:?}");
        let m = refusal(&format!("calibrated: maybe\n{base}"));
        assert!(
            m[0].starts_with("x.yaml:1: field `calibrated`") && m[0].contains("`maybe`"),
            "{m:?}"
        );
    }

    #[test]
    fn negative_zero_and_impossible_biases_are_flagged() {
        let m = refusal(&sheet(
            "  bias: -5 mg\n  noise: 100 ug/rtHz\n",
            "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
        ));
        assert!(
            m[0].contains("`-5 mg`, which is negative") && m[0].contains("per axis"),
            "{m:?}"
        );
        // Signed offsets per axis are a part's measured offsets: read by size.
        let d = parse(&sheet(
            "  bias: [-5 mg, 5 mg, 2 mg]\n  noise: 100 ug/rtHz\n",
            "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
        ))
        .unwrap();
        assert!(rel(d.sds.accel_bias.x, 5e-3 * G_0));
        let m = refusal(&sheet(
            "  bias: 1 mg\n  noise: 100 ug/rtHz\n",
            "  bias: 5000 deg/s\n  noise: 0.01 deg/rth\n",
        ));
        assert!(m[0].contains("above 100 deg/s"), "{m:?}");
        // A zero is judged as given, and flagged: no real sensor has none.
        let d = parse(&sheet(
            "  bias: 0 mg\n  noise: 100 ug/rtHz\n",
            "  bias: 0 deg/h\n  noise: 0.01 deg/rth\n",
        ))
        .unwrap();
        assert_eq!(d.sds.gyro_bias.x, 0.0);
        let n = notes(&d);
        assert!(
            n.contains("accelerometer.bias is 0: no real sensor has none") && n.contains("gyroscope.bias is 0"),
            "{n}"
        );
    }
}

#[test]
fn a_bias_beyond_the_full_scale_range_is_refused() {
    // "A bias above its full-scale range, if given".
    let m = refusal(&sheet(
        "  range: ±0.5 g\n  bias: 0.7 g\n  noise: 100 ug/rtHz\n",
        "  range: ±250 dps\n  zero_rate_offset: 300 dps\n  noise: 0.01 deg/rth\n",
    ));
    assert!(
        m[0].starts_with("x.yaml:5: field `accelerometer.bias`")
            && m[0].contains("above the full-scale range given (0.5 g)"),
        "{m:?}"
    );
    assert!(
        m.iter()
            .any(|x| x.contains("gyroscope.zero_rate_offset") && x.contains("(250 deg/s)")),
        "{m:?}"
    );
}

#[test]
fn a_sigma_written_beside_a_figure_is_that_figures_own() {
    // interface.md "The datasheet file": `(2σ)`, `(3 sigma)`, `(1-sigma)`,
    // `1σ` beside a figure is its sigma, overriding the file's `sigma:`;
    // the notes say so where the two differ.
    for (file_sigma, written, k) in [
        (1.0, "±30 mg (3σ)", 3.0),
        (1.0, "±30 mg (3 sigma)", 3.0),
        (1.0, "30 mg typ (2σ)", 2.0),
        (3.0, "±30 mg (1-sigma)", 1.0),
        (3.0, "±30 mg 1σ", 1.0),
        (2.0, "30 mg (2 SD)", 2.0),
        (3.0, "±1.5 °/s", 3.0),
    ] {
        let (accel, gyro) = if written.contains("°/s") {
            (
                "  bias: 3 mg\n  noise: 100 ug/rtHz\n".to_string(),
                format!("  bias: {written}\n  noise: 0.01 deg/rth\n"),
            )
        } else {
            (
                format!("  bias: {written}\n  noise: 100 ug/rtHz\n"),
                "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n".to_string(),
            )
        };
        let text = format!("sigma: {file_sigma}\n{}", sheet(&accel, &gyro));
        let d = parse(&text).unwrap_or_else(|e| panic!("{written}: {e}"));
        if written.contains("°/s") {
            assert!(
                rel(d.sds.gyro_bias.x, 1.5 * DEG_TO_RAD / k),
                "{written}: {}",
                d.sds.gyro_bias.x
            );
        } else {
            assert!(
                rel(d.sds.accel_bias.x, 30e-3 * G_0 / k),
                "{written}: {}",
                d.sds.accel_bias.x
            );
            // The other sensor keeps the file's sigma.
            assert!(
                rel(d.sds.gyro_bias.x, 3.0 * DEG_TO_RAD / 3600.0 / file_sigma),
                "{written}"
            );
            let said = d.notes.iter().any(|n| n.contains("read at the sigma beside it"));
            assert_eq!(said, k != file_sigma, "{written}: {:?}", d.notes);
        }
    }
    // A bound with a sigma beside it needs no `bound_sigma`.
    let d = parse(&sheet(
        "  bias: 3 mg\n  noise: 100 ug/rtHz\n",
        "  bias: 6 deg/h max (3σ)\n  noise: 0.01 deg/rth\n",
    ))
    .unwrap();
    assert!(rel(d.sds.gyro_bias.x, 2.0 * DEG_TO_RAD / 3600.0));
    // A noise density is RMS: a sigma other than 1 beside it is refused.
    let m = refusal(&sheet(
        "  bias: 3 mg\n  noise: 100 ug/rtHz (3σ)\n",
        "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
    ));
    assert!(
        m[0].contains("accelerometer.noise") && m[0].contains("RMS figure"),
        "{m:?}"
    );
    let d = parse(&sheet(
        "  bias: 3 mg\n  noise: 100 ug/rtHz (1σ)\n",
        "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
    ))
    .unwrap();
    assert!(rel(d.sds.accel_noise, 100e-6 * G_0));
}

#[test]
fn datasheet_names_get_ours_and_figures_not_modelled_say_so() {
    for (section, key, ours) in [
        ("accelerometer", "sensitivity_tolerance", "scale_factor"),
        ("gyroscope", "sensitivity_error", "scale_factor"),
        ("gyroscope", "linear_acceleration_effect", "g_sensitivity"),
        ("gyroscope", "angular_random_walk", "noise"),
    ] {
        let extra = format!("  {key}: 1 %\n");
        let (a, g) = if section == "accelerometer" {
            (
                format!("  bias: 3 mg\n  noise: 100 ug/rtHz\n{extra}"),
                "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n".to_string(),
            )
        } else {
            (
                "  bias: 3 mg\n  noise: 100 ug/rtHz\n".to_string(),
                format!("  bias: 3 deg/h\n  noise: 0.01 deg/rth\n{extra}"),
            )
        };
        let m = refusal(&sheet(&a, &g));
        assert!(m[0].contains(&format!("did you mean `{ours}`")), "{key}: {m:?}");
    }
    for key in ["nonlinearity", "offset_tempco"] {
        let m = refusal(&sheet(
            &format!("  bias: 3 mg\n  noise: 100 ug/rtHz\n  {key}: 0.5 %\n"),
            "  bias: 3 deg/h\n  noise: 0.01 deg/rth\n",
        ));
        assert!(
            m[0].contains("does not model") && m[0].contains("docs/method.md §6") && !m[0].contains("unknown key"),
            "{key}: {m:?}"
        );
    }
}

#[test]
fn a_cross_axis_written_as_an_angle_is_read_by_its_sine_and_shown_back_in_its_unit() {
    let text = sheet(
        "  bias: 20 mg\n  noise: 70 ug/rtHz\n  cross_axis: ±0.25 degrees\n",
        "  bias: 0.5 deg/s\n  noise: 2.8 mdps/rtHz\n",
    );
    let d = parse(&text).unwrap();
    let si = (0.25 * DEG_TO_RAD).sin();
    assert!(rel(d.sds.accel_ho.cross_axis, si), "{}", d.sds.accel_ho.cross_axis);
    let w = d.written("accelerometer.cross_axis").expect("written");
    assert!(w.angle && w.unit == "degrees");
    assert!((w.from_si(si) - 0.25).abs() < 1e-12, "{}", w.from_si(si));
    // The report shows it as written: 0.25 degrees, not 0.4363 %.
    let file = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cross-deg.yaml");
    std::fs::write(&file, &text).unwrap();
    let out = crate::imucheck()
        .args([file.to_str().unwrap(), "--no-advice", "--format", "markdown"])
        .output()
        .unwrap();
    let md = String::from_utf8_lossy(&out.stdout);
    assert!(
        md.contains("| accelerometer.cross_axis | 0.25 degrees | given |"),
        "{md}"
    );
}
