//! Whole runs against the oracle: `trace` reproduces Groves' INS-only cases
//! a0, a, aq and loosely-coupled cases c, c0 (oracle/README.md) within
//! 1e-5 m, 1e-7 m/s, 1e-8 rad + 1e-7 relative, every epoch.

use std::path::{Path, PathBuf};

use imucheck::cli::scenario::Scenario;
use imucheck::cli::trace::write_trace;
use imucheck::motion::truth::Truth;

use crate::oracle::{self, Csv, read_csv};

/// The oracle's fixed tactical IMU errors "T" as scenario YAML.
const IMU_T: &str = "  b_a: [0.0088259849999999997, -0.012748645000000001, 0.0078453200000000011]
  b_g: [-4.3633231300000001e-05, 6.3025778544444449e-05, -3.878509448888889e-05]
  M_a: [[5.0e-4, -3.0e-4, 2.0e-4], [-1.5e-4, -6.0e-4, 2.5e-4], [-2.5e-4, 1.0e-4, 4.5e-4]]
  M_g: [[4.0e-4, -3.0e-4, 2.5e-4], [0, -3.0e-4, -1.5e-4], [0, 0, -3.5e-4]]
  G_g: [[4.4493513381226006e-07, -5.4380960799276243e-07, -2.9662342254150672e-07],
        [-2.471861854512556e-07, 9.3930750471477136e-07, -7.9099579344401807e-07],
        [1.4831171127075336e-07, 5.4380960799276243e-07, -6.4268408217326458e-07]]
";

const GNSS_KF: &str = "gnss:
  epoch_interval: 0.5
  init_est_r_ea_e: [0, 0, 0]
  no_sat: 30
  r_os: 2.656175e7
  inclination_deg: 55
  const_delta_lambda_deg: 0
  const_delta_t: 0
  mask_angle_deg: 10
  sis_err_sd: 0
  zenith_iono_err_sd: 0
  zenith_trop_err_sd: 0
  code_track_err_sd: 0
  rate_track_err_sd: 0
  rx_clock_offset: 10000
  rx_clock_drift: 100
  range_rate_los: unrotated
kf:
  init_att_unc: 0.017453292519943295
  init_vel_unc: 0.1
  init_pos_unc: 10
  init_b_a_unc: 0.0098066500000000001
  init_b_g_unc: 4.8481368111111111e-05
  gyro_noise_psd: 3.3846379976520888e-11
  accel_noise_psd: 3.8468153689000013e-06
  accel_bias_psd: 1.0e-7
  gyro_bias_psd: 2.0e-12
  pos_meas_sd: 2.5
  vel_meas_sd: 0.1
";

/// Scenario text for an oracle case on Groves' Profile_1.
pub fn case_yaml(case: &str) -> String {
    case_yaml_on(case, &oracle::profile_path("Profile_1.csv"))
}

/// Scenario text for an oracle case on the profile file `profile`.
pub fn case_yaml_on(case: &str, profile: &Path) -> String {
    let imu = match case {
        "a0" => "  accel_noise_root_psd: 0\n".to_string(),
        "aq" => format!("{IMU_T}  accel_quant_level: 1.0e-2\n  gyro_quant_level: 2.0e-4\n"),
        _ => IMU_T.to_string(),
    };
    let (mode, tail) = match case {
        "c" => (
            "lc",
            format!(
                "init:\n  delta_eul_nb_n: [-0.00087266462600000009, 0.00069813170080000001, 0.01745329252]\n{GNSS_KF}"
            ),
        ),
        "c0" => ("lc", format!("init:\n  delta_eul_nb_n: [0, 0, 0]\n{GNSS_KF}")),
        _ => (
            "ins",
            "init:\n  delta_r_eb_n: [0, 0, 0]\n  delta_v_eb_n: [0, 0, 0]\n  delta_eul_nb_n: [0, 0, 0]\n".to_string(),
        ),
    };
    format!(
        "profile: {}\nmode: {mode}\nseed: 1\nimu:\n{imu}{tail}",
        profile.display()
    )
}

fn oracle_prefix(case: &str) -> &'static str {
    match case {
        "a0" => "ins_a0_profile1_no_imu_errors",
        "a" => "ins_a_profile1_tactical_fixed",
        "aq" => "ins_aq_profile1_tactical_fixed_quant",
        "c" => "lc_c_profile1_deterministic",
        "c0" => "lc_c0_profile1_deterministic_zero_init",
        _ => unreachable!(),
    }
}

fn out_dir(case: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("trace_{case}"))
}

fn read_abs(p: &Path) -> Csv {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines
        .map(|l| l.split(',').map(|s| s.parse().unwrap()).collect())
        .collect();
    Csv { header, rows }
}

/// Compare column `c` of two files: max |diff| and whether each row is
/// within abs + rel*|oracle|. Against the compact oracle (every 10th
/// epoch of the long files) our rows at its times are compared.
fn compare(ours: &Csv, theirs: &Csv, file: &str, tol: impl Fn(usize) -> (f64, f64)) -> Vec<(String, f64)> {
    assert_eq!(ours.header, theirs.header, "{file}: headers differ");
    let ours = if ours.rows.len() > theirs.rows.len() && !oracle::is_full() {
        let mut rows = ours.rows.iter().peekable();
        let picked: Vec<Vec<f64>> = theirs
            .rows
            .iter()
            .map(|b| {
                while rows.peek().is_some_and(|a| a[0] < b[0] - 1e-9) {
                    rows.next();
                }
                let a = rows
                    .next()
                    .unwrap_or_else(|| panic!("{file}: no row of ours at t = {}", b[0]));
                assert!((a[0] - b[0]).abs() <= 1e-9, "{file}: no row of ours at t = {}", b[0]);
                a.clone()
            })
            .collect();
        Csv {
            header: ours.header.clone(),
            rows: picked,
        }
    } else {
        Csv {
            header: ours.header.clone(),
            rows: ours.rows.clone(),
        }
    };
    let ours = &ours;
    assert_eq!(ours.rows.len(), theirs.rows.len(), "{file}: row counts differ");
    let mut worst = Vec::new();
    for c in 0..theirs.header.len() {
        let (abs, rel) = tol(c);
        let mut max = 0.0f64;
        for (r, (a, b)) in ours.rows.iter().zip(&theirs.rows).enumerate() {
            let d = (a[c] - b[c]).abs();
            assert!(
                d <= abs + rel * b[c].abs(),
                "{file} row {r} (t = {}) column {}: ours {:e}, oracle {:e}, diff {d:e}",
                b[0],
                theirs.header[c],
                a[c],
                b[c]
            );
            max = max.max(d);
        }
        worst.push((theirs.header[c].clone(), max));
    }
    worst
}

/// Tolerances per oracle README: m, m/s, rad (+1e-7 relative).
fn errors_tol(c: usize) -> (f64, f64) {
    match c {
        0 => (1e-9, 0.0),
        1..=3 => (1e-5, 0.0),
        4..=6 => (1e-7, 0.0),
        _ => (1e-8, 1e-7),
    }
}

fn profile_tol(c: usize) -> (f64, f64) {
    match c {
        0 => (1e-9, 0.0),
        1 | 2 => (1e-5 / 6.4e6, 0.0), // 1e-5 m of arc
        3 => (1e-5, 0.0),
        4..=6 => (1e-7, 0.0),
        _ => (1e-8, 1e-7),
    }
}

fn run_case(case: &str) -> Vec<(String, String, f64)> {
    let yaml = case_yaml(case);
    let scenario = Scenario::parse(&yaml, Path::new(&format!("{case}.yaml"))).unwrap();
    let profile = imucheck::motion::source::load_profile(&scenario.profile).unwrap();
    let truth = Truth::from_profile(&profile);
    let dir = out_dir(case);
    let summary = write_trace(&scenario, &truth, &dir).unwrap();
    assert_eq!(summary.outcome, imucheck::mc::run::RunOutcome::Completed);
    let prefix = oracle_prefix(case);
    let mut report = Vec::new();
    type Tolerance = Box<dyn Fn(usize) -> (f64, f64)>;
    let mut files: Vec<(&str, &str, Tolerance)> = vec![
        ("errors.csv", "errors", Box::new(errors_tol)),
        ("profile.csv", "profile", Box::new(profile_tol)),
    ];
    if case.starts_with('c') {
        // Bias estimates, SDs and clock "to the same order": absolute floors
        // three orders below the quantities' own scales, plus 1e-6 relative.
        files.push((
            "imu_bias_est.csv",
            "imu_bias_est",
            Box::new(|c| {
                if c == 0 {
                    (1e-9, 0.0)
                } else if c <= 3 {
                    (1e-8, 1e-6)
                } else {
                    (1e-10, 1e-6)
                }
            }),
        ));
        files.push((
            "kf_sd.csv",
            "kf_sd",
            Box::new(|c| if c == 0 { (1e-9, 0.0) } else { (0.0, 1e-6) }),
        ));
        files.push((
            "clock.csv",
            "clock",
            Box::new(|c| [(1e-9, 0.0), (1e-5, 0.0), (1e-7, 0.0)][c]),
        ));
    }
    for (ours, theirs, tol) in &files {
        let a = read_abs(&dir.join(ours));
        let b = read_csv(&format!("{prefix}_{theirs}.csv"));
        for (col, d) in compare(&a, &b, ours, tol) {
            report.push((ours.to_string(), col, d));
        }
    }
    report
}

fn print_report(case: &str, report: &[(String, String, f64)]) {
    let mut worst = std::collections::BTreeMap::<String, (String, f64)>::new();
    for (file, col, d) in report {
        let e = worst.entry(file.clone()).or_insert((col.clone(), 0.0));
        if *d > e.1 {
            *e = (col.clone(), *d);
        }
    }
    for (file, (col, d)) in worst {
        eprintln!("oracle case {case}: {file}: largest deviation {d:.3e} in {col}");
    }
    // Per quantity in the errors file: position, velocity, attitude.
    let group = |prefix: &str| {
        report
            .iter()
            .filter(|(f, c, _)| f == "errors.csv" && c.starts_with(prefix))
            .map(|r| r.2)
            .fold(0.0, f64::max)
    };
    eprintln!(
        "oracle case {case}: errors.csv: position {:.2e} m, velocity {:.2e} m/s, attitude {:.2e} rad",
        group("dr_"),
        group("dv_"),
        group("datt_")
    );
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn case_a0_error_free_ins() {
    print_report("a0", &run_case("a0"));
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn case_a_tactical_ins() {
    print_report("a", &run_case("a"));
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn case_aq_tactical_quantized_ins() {
    print_report("aq", &run_case("aq"));
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn case_c_loosely_coupled() {
    print_report("c", &run_case("c"));
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn case_c0_loosely_coupled_zero_init() {
    print_report("c0", &run_case("c0"));
}

#[test]
fn shipped_example_scenario_is_oracle_case_c() {
    // Everything but the profile (which must be Groves' Profile_1, not
    // needed to compare the rest): both read with the built-in car.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/trace-c.yaml");
    let text = std::fs::read_to_string(&path).unwrap();
    let profile_line = text.lines().find(|l| l.starts_with("profile:")).unwrap();
    assert!(profile_line.trim_end().ends_with("/Profile_1.csv"), "{profile_line}");
    let shipped = Scenario::parse(&text.replace(profile_line, "profile: car"), &path).unwrap();
    let generated = Scenario::parse(&case_yaml_on("c", Path::new("car")), Path::new("c.yaml")).unwrap();
    assert_eq!(shipped, generated);
}
