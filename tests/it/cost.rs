//! Where a check's work went (interface.md JSON `run.cost`, `--verbose`):
//! every point simulated is booked once, to a phase and purpose.

fn check(args: &[&str]) -> std::process::Output {
    crate::imucheck()
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("COLUMNS", "120")
        .output()
        .unwrap()
}

#[test]
fn every_point_simulated_is_booked_once_and_verbose_says_the_same() {
    let args: Vec<&str> = [&crate::cache::SENSOR[..], &["--format", "json"]].concat();
    let out = check(&[&args[..], &["--verbose"]].concat());
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let run = &v["run"];
    let rows = run["cost"]["phases"].as_array().unwrap();
    let sum = |key: &str, reused: bool| -> u64 {
        rows.iter()
            .filter(|r| (r["purpose"] == "reused") == reused)
            .map(|r| r[key].as_u64().unwrap())
            .sum()
    };
    // The judge counts its points apart from the book: they agree.
    assert_eq!(sum("points", false), run["monte_carlo_points"].as_u64().unwrap());
    assert_eq!(sum("runs", false), run["monte_carlo_runs"].as_u64().unwrap());
    assert_eq!(sum("runs", true), 0, "a reused point runs nothing");
    assert_eq!(run["cost"]["reused"].as_u64().unwrap(), sum("points", true));
    // A confirmation runs its full count, never stopped early (method.md
    // §5 "Confirmation").
    for r in rows.iter().filter(|r| r["purpose"] == "confirmation") {
        assert_eq!(r["runs"].as_u64().unwrap(), 16 * r["points"].as_u64().unwrap(), "{r}");
    }
    // One report verdict per profile, booked to the verdicts.
    let verdicts: Vec<_> = rows.iter().filter(|r| r["phase"] == "verdicts").collect();
    assert_eq!(verdicts.len(), 1, "{verdicts:?}");
    assert_eq!(
        (verdicts[0]["purpose"].as_str(), verdicts[0]["points"].as_u64()),
        (Some("verdict"), Some(1))
    );
    // Each limit searched is booked to its parameter (a failing sensor:
    // limits, not margins).
    for a in v["sensors"][0]["advice"].as_array().unwrap() {
        let phase = format!("limit {}", a["parameter"].as_str().unwrap());
        assert!(rows.iter().any(|r| r["phase"] == phase.as_str()), "no row for {phase}");
    }
    // Points run one after another: the check's wall time is at least
    // their sum (each row to the millisecond).
    let busy: f64 = rows.iter().map(|r| r["elapsed_s"].as_f64().unwrap()).sum();
    let elapsed = run["cost"]["elapsed_s"].as_f64().unwrap();
    assert!(elapsed + 0.0005 * rows.len() as f64 >= busy, "{elapsed} < {busy}");
    // --verbose: the same totals on stderr, stdout as without it.
    let err = String::from_utf8_lossy(&out.stderr);
    let points = run["monte_carlo_points"].as_u64().unwrap();
    let total = err
        .lines()
        .find(|l| l.contains("simulated ("))
        .unwrap_or_else(|| panic!("no total row: {err}"));
    assert!(total.contains(&format!(" {points} ")), "{total}");
    // Without --verbose: the same report, without `run.cost`.
    let plain = check(&args);
    let mut verbose = v.clone();
    verbose["run"].as_object_mut().unwrap().remove("cost");
    assert_eq!(
        serde_json::from_slice::<serde_json::Value>(&plain.stdout).unwrap(),
        verbose
    );
    assert!(!String::from_utf8_lossy(&plain.stdout).contains("\"cost\""));
    assert!(!String::from_utf8_lossy(&plain.stderr).contains("where the work went"));
}

#[test]
fn the_table_alone_simulates_nothing_and_counts_its_answers() {
    let out = check(&[
        "datasheets/mpu9150.yaml",
        "--mode",
        "table",
        "--format",
        "json",
        "--verbose",
    ]);
    assert!(
        matches!(out.status.code(), Some(1 | 3)),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cost = &v["run"]["cost"];
    assert_eq!(cost["points"], 0);
    assert_eq!(cost["phases"].as_array().map(Vec::len), Some(0));
    let t = &cost["table"];
    let (sure, guesses, unsure) = (
        t["sure"].as_u64().unwrap(),
        t["guesses"].as_u64().unwrap(),
        t["unsure"].as_u64().unwrap(),
    );
    // The two profiles' verdicts at least, and the searches' steps.
    assert!(sure + unsure >= 2, "{t}");
    assert!(guesses > 0, "{t}");
}
