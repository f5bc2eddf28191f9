//! Access to the reference outputs of Groves' MATLAB code: the full set
//! (`$IMUCHECK_ORACLE`, else `../shared/oracle`) when present, else the
//! compact copy committed in `tests/oracle` (its README says what it
//! keeps). Groves' truth profiles are not committed: tests that need them
//! skip, saying so, when neither `$IMUCHECK_PROFILES` nor the full oracle
//! has them, unless `IMUCHECK_REQUIRE_ORACLE` is set (CI), which makes a
//! missing full oracle or profile a failure.

use std::path::PathBuf;

use imucheck::motion::profile::Profile;

fn full_dir() -> Option<PathBuf> {
    let d = std::env::var_os("IMUCHECK_ORACLE")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/oracle"));
    d.join("README.md").is_file().then_some(d)
}

fn required() -> bool {
    std::env::var_os("IMUCHECK_REQUIRE_ORACLE").is_some_and(|v| !v.is_empty() && v != "0")
}

/// The folder the reference outputs are read from.
pub fn dir() -> PathBuf {
    match full_dir() {
        Some(d) => d,
        None => {
            assert!(
                !required(),
                "IMUCHECK_REQUIRE_ORACLE is set but the full oracle is missing: put ../shared beside the checkout or set IMUCHECK_ORACLE"
            );
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/oracle")
        }
    }
}

/// Whether the full oracle is used (every epoch), not the compact copy.
pub fn is_full() -> bool {
    full_dir().is_some()
}

pub fn path(rel: &str) -> PathBuf {
    dir().join(rel)
}

/// Where Groves' profile `name` (e.g. `Profile_1.csv`) is, if anywhere.
/// None means the calling test should return at once: it has said, on
/// stderr, that it was skipped and why.
pub fn profile_path(name: &str) -> Option<PathBuf> {
    let from_env = std::env::var_os("IMUCHECK_PROFILES").map(|d| PathBuf::from(d).join(name));
    let found = from_env
        .into_iter()
        .chain(full_dir().map(|d| d.join("profiles").join(name)))
        .find(|p| p.is_file());
    if found.is_none() {
        assert!(
            !required(),
            "IMUCHECK_REQUIRE_ORACLE is set but Groves' {name} was not found (IMUCHECK_PROFILES, or the full oracle's profiles/)"
        );
        // Written to the terminal directly, past the test harness's
        // capture, so that a skip shows in a plain `cargo test`.
        use std::io::Write;
        let test = std::thread::current().name().unwrap_or("test").to_string();
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED {test} (needs Groves' {name}: set IMUCHECK_PROFILES to the folder of his profiles, or put ../shared beside the checkout)"
        );
    }
    found
}

/// Groves' profile `name`, read; None (the test skips, said so) if absent.
pub fn profile(name: &str) -> Option<Profile> {
    profile_path(name).map(|p| Profile::read_csv(&p).unwrap())
}

/// A CSV with one header line and numeric rows.
pub struct Csv {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

pub fn read_csv(rel: &str) -> Csv {
    let p = path(rel);
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(|s| s.trim().to_string()).collect();
    let rows = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|s| s.trim().parse::<f64>().unwrap()).collect())
        .collect();
    Csv { header, rows }
}

/// Fields of one `[call N]` block of a `*_first3_kf_epochs.txt` file.
pub fn kf_calls(rel: &str) -> Vec<std::collections::HashMap<String, Vec<f64>>> {
    let text = std::fs::read_to_string(path(rel)).unwrap();
    let mut calls = Vec::new();
    for line in text.lines() {
        if line.starts_with("[call") {
            calls.push(std::collections::HashMap::new());
        } else if let Some((lhs, rhs)) = line.split_once(" = ") {
            let name = lhs.split_whitespace().next().unwrap().to_string();
            let vals = rhs.split_whitespace().map(|s| s.parse::<f64>().unwrap()).collect();
            calls.last_mut().unwrap().insert(name, vals);
        }
    }
    calls
}

/// |a - b| <= abs + rel * |b|, with a message naming what differs.
#[track_caller]
pub fn assert_close(a: f64, b: f64, abs: f64, rel: f64, what: &str) {
    assert!(
        (a - b).abs() <= abs + rel * b.abs(),
        "{what}: got {a:e}, oracle {b:e} (diff {:e})",
        a - b
    );
}
