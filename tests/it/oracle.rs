//! Access to the reference outputs of Groves' MATLAB code in
//! `../shared/oracle` (or `$IMUCHECK_ORACLE`). These tests must run in CI:
//! a missing oracle is a failure, not a skip.

use std::path::PathBuf;

use imucheck::motion::profile::Profile;

pub fn dir() -> PathBuf {
    let d = std::env::var_os("IMUCHECK_ORACLE")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/oracle"));
    assert!(
        d.join("README.md").is_file(),
        "oracle folder {} not found: put ../shared beside the checkout or set IMUCHECK_ORACLE",
        d.display()
    );
    d
}

pub fn path(rel: &str) -> PathBuf {
    dir().join(rel)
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

pub fn profile(name: &str) -> Profile {
    Profile::read_csv(&path(&format!("profiles/{name}"))).unwrap()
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
