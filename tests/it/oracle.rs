//! Access to the reference outputs of Groves' MATLAB code: the full set
//! (`$IMUCHECK_ORACLE`, else `../shared/oracle`) when present, else the
//! compact copy committed in `tests/oracle` (its README says what it
//! keeps). Groves' truth profiles are not committed: tests that need them
//! are ignored, with the reason, when build.rs finds neither
//! `$IMUCHECK_PROFILES` nor the full oracle's profiles;
//! `IMUCHECK_REQUIRE_ORACLE` (CI) makes a missing full oracle or profile
//! a failure.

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

/// Where Groves' profile `name` (e.g. `Profile_1.csv`) is, if anywhere
/// (the same places build.rs looks).
fn find_profile(name: &str) -> Option<PathBuf> {
    let from_env = std::env::var_os("IMUCHECK_PROFILES").map(|d| PathBuf::from(d).join(name));
    from_env
        .into_iter()
        .chain(full_dir().map(|d| d.join("profiles").join(name)))
        .find(|p| p.is_file())
}

/// Where Groves' profile `name` is. Only tests built with the
/// `groves_profiles` cfg (build.rs found the profiles) call this; the
/// others are ignored with [`NEEDS_PROFILES`] as the reason.
pub fn profile_path(name: &str) -> PathBuf {
    find_profile(name).unwrap_or_else(|| {
        panic!(
            "Groves' {name} was found when the tests were built but is gone now: set IMUCHECK_PROFILES to its folder, or `touch build.rs`"
        )
    })
}

/// Groves' profile `name`, read.
pub fn profile(name: &str) -> Profile {
    Profile::read_csv(&profile_path(name)).unwrap()
}

#[test]
fn the_profiles_found_at_build_time_are_the_ones_found_now() {
    // build.rs and find_profile look in the same places: they must agree,
    // or tests would be ignored that could run (or run and fail to find
    // their input). With IMUCHECK_REQUIRE_ORACLE (CI) the profiles must be
    // there, so that no comparison is ignored.
    let now = ["Profile_1.csv", "Profile_2.csv"]
        .iter()
        .all(|n| find_profile(n).is_some());
    assert_eq!(
        cfg!(groves_profiles),
        now,
        "build.rs found the profiles: {}, the tests find them: {now}; set IMUCHECK_PROFILES or `touch build.rs` to rebuild",
        cfg!(groves_profiles)
    );
    assert!(
        !required() || now,
        "IMUCHECK_REQUIRE_ORACLE is set but Groves' profiles were not found (IMUCHECK_PROFILES, or the full oracle's profiles/)"
    );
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
