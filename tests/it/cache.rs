//! The result cache (interface.md "The result cache"): a report is the
//! same whatever the cache holds (nothing, every point, damaged entries,
//! another check writing at the same time); a warm check simulates
//! nothing.

use std::path::{Path, PathBuf};

/// A cache folder of the test's own, empty.
fn folder(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("imucheck-cache-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// `imucheck` on the cache in `dir` (None: `--no-cache`).
fn check(dir: Option<&Path>, args: &[&str]) -> std::process::Output {
    let mut c = crate::imucheck();
    c.env_remove("IMUCHECK_CACHE").env("COLUMNS", "120");
    match dir {
        Some(d) => c.env("IMUCHECK_CACHE_DIR", d).args(args),
        None => c.args(args).arg("--no-cache"),
    };
    c.current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

/// A cheap fresh check of the MPU-9150 (one profile, 16 runs), which
/// tests/it/cost.rs uses too.
pub const SENSOR: [&str; 7] = [
    "datasheets/mpu9150.yaml",
    "--profile",
    "car",
    "--mode",
    "fresh",
    "--runs",
    "16",
];

/// The report in JSON, without `run.cost` (which says what was cached),
/// and `run.cost` apart.
fn json(out: &std::process::Output) -> (serde_json::Value, serde_json::Value) {
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cost = v["run"].as_object_mut().unwrap().remove("cost").unwrap();
    (v, cost)
}

fn entries(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for f in std::fs::read_dir(dir.join("v1")).into_iter().flatten().flatten() {
        out.extend(
            std::fs::read_dir(f.path())
                .into_iter()
                .flatten()
                .flatten()
                .map(|e| e.path()),
        );
    }
    out.sort();
    out
}

#[test]
fn a_report_is_identical_without_with_a_cold_a_warm_and_a_damaged_cache() {
    let dir = folder("identical");
    let text = |d: Option<&Path>| check(d, &SENSOR).stdout;
    let with_json = |d: Option<&Path>| json(&check(d, &[&SENSOR[..], &["--format", "json", "--verbose"]].concat()));
    let (none, none_cost) = with_json(None);
    let none_text = text(None);
    // Cold: every point simulated, and written.
    let (cold, cold_cost) = with_json(Some(&dir));
    assert_eq!(cold, none);
    assert_eq!(cold_cost["cached"], 0);
    assert_eq!(cold_cost["points"], none_cost["points"]);
    let written = entries(&dir);
    assert!(
        written.len() as u64 >= none_cost["points"].as_u64().unwrap(),
        "{}",
        written.len()
    );
    // Warm: nothing simulated, every point read back; the text the same.
    let (warm, warm_cost) = with_json(Some(&dir));
    assert_eq!(warm, none);
    assert_eq!(warm_cost["points"], 0);
    assert_eq!(warm_cost["cached"], none["run"]["monte_carlo_points"]);
    assert_eq!(warm_cost["cache"]["written"], 0);
    assert!(warm_cost["cache"]["read"].as_u64() >= warm_cost["cached"].as_u64());
    assert_eq!(none_cost["cache"], serde_json::Value::Null, "--no-cache: off");
    assert_eq!(text(Some(&dir)), none_text);
    // Damaged: one entry in three with a byte changed, cut short or
    // replaced by garbage; none is trusted, each is simulated again and
    // written whole.
    let mut damaged = 0;
    for (i, f) in written.iter().enumerate().filter(|(i, _)| i % 3 == 0) {
        let mut b = std::fs::read(f).unwrap();
        match i % 9 {
            0 => {
                let at = b.len() / 2;
                b[at] ^= 0x01;
            }
            3 => b.truncate(b.len() / 2),
            _ => b = b"not an entry\n".to_vec(),
        }
        std::fs::write(f, b).unwrap();
        damaged += 1;
    }
    let (mended, mended_cost) = with_json(Some(&dir));
    assert_eq!(mended, none);
    // Entries stored for a point not asked again this time stay damaged,
    // so at most `damaged` points are simulated again, at least one.
    let again = mended_cost["points"].as_u64().unwrap();
    assert!(again >= 1 && again <= damaged, "{again} of {damaged}");
    let found = mended_cost["cache"]["damaged"].as_u64().unwrap();
    assert!(found >= 1 && found <= damaged, "{found} of {damaged} found damaged");
    assert_eq!(text(Some(&dir)), none_text);
    let (_, after) = with_json(Some(&dir));
    assert_eq!(after["points"], 0, "the damaged entries were written whole again");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_checks_at_once_share_one_cache() {
    let dir = folder("concurrent");
    let args: Vec<&str> = [&SENSOR[..], &["--format", "json"]].concat();
    let (alone, _) = json(&check(None, &[&args[..], &["--verbose"]].concat()));
    let spawn = || {
        let mut c = crate::imucheck();
        c.env_remove("IMUCHECK_CACHE")
            .env("IMUCHECK_CACHE_DIR", &dir)
            .env("RAYON_NUM_THREADS", "1")
            .args(&args)
            .arg("--verbose")
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    for out in [a.wait_with_output().unwrap(), b.wait_with_output().unwrap()] {
        assert_eq!(json(&out).0, alone);
    }
    // Every entry whole: a third check simulates nothing.
    let (third, cost) = json(&check(Some(&dir), &[&args[..], &["--verbose"]].concat()));
    assert_eq!(third, alone);
    assert_eq!(cost["points"], 0);
    // No temporary file left behind.
    assert!(entries(&dir).iter().all(|p| !p.to_string_lossy().contains(".tmp-")));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cache_stats_counts_the_entries_and_clear_removes_them() {
    let dir = folder("stats");
    let run = |args: &[&str]| check(Some(&dir), args);
    let _ = run(&[&SENSOR[..], &["--no-advice"]].concat());
    let n = entries(&dir).len();
    assert!(n >= 1);
    let stats = String::from_utf8_lossy(&run(&["cache", "stats"]).stdout).into_owned();
    assert!(stats.contains(&format!("entries  {n}\n")), "{stats}");
    assert!(stats.contains(&dir.display().to_string()), "{stats}");
    let cleared = run(&["cache", "clear"]);
    assert_eq!(cleared.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&cleared.stdout).contains(&format!("removed {n} entries")));
    assert!(entries(&dir).is_empty());
    // A bound that is no size is refused, naming the variable.
    let mut c = crate::imucheck();
    let bad = c
        .env_remove("IMUCHECK_CACHE")
        .env("IMUCHECK_CACHE_DIR", &dir)
        .env("IMUCHECK_CACHE_MAX_MB", "lots")
        .args(["cache", "stats"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("IMUCHECK_CACHE_MAX_MB") && err.contains("lots"), "{err}");
    // So is a switch that is neither on nor off.
    let mut c = crate::imucheck();
    let bad = c
        .env("IMUCHECK_CACHE", "sometimes")
        .args(["cache", "stats"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("IMUCHECK_CACHE") && err.contains("sometimes") && err.contains("on or off"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
