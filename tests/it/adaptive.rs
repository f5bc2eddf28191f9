//! Runs that adapt (method.md §2 "Runs that adapt"): a tally
//! scores the same however its runs arrive; a point stopped early agrees
//! with its full count; a verdict that straddles 2 grows until its
//! interval clears 2 or the budget ends, and UNDECIDED reaches the report
//! and the exit status.

use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, extend, result, run_point};
use imucheck::mc::point::{BiasPsdTuning, Level};
use imucheck::mc::sequential::{
    Decision, EARLY_LOOKS, EARLY_Z, Schedule, run_scheduled, run_scheduled_from, sure_side,
};
use imucheck::mc::tally::Tally;

use crate::mc_reference::sds;

fn prepared(name: &str) -> PreparedProfile {
    let m = imucheck::motion::builtin::builtin(name).unwrap();
    PreparedProfile::new(name, &m.render()).unwrap()
}

fn spec(accel_bias_mg: f64, gyro_bias_dph: f64, level: Level, runs: usize) -> PointSpec {
    PointSpec {
        sds: sds(accel_bias_mg, gyro_bias_dph, level, level),
        tuning: BiasPsdTuning::default(),
        runs,
        seed: 1,
        filter: imucheck::sim::kf_terms::FilterVariant::Basic,
    }
}

#[test]
fn a_tally_scores_the_same_however_its_runs_arrive() {
    // Invariant: the score after N runs depends on the N runs alone, not
    // on how they were cut into calls (nor on threads: run in lockstep
    // groups whose widths differ with the cut).
    let p = prepared("quadcopter");
    let s = spec(1.0, 2000.0, Level::Tactical, 40);
    let whole = run_point(&p, &s);
    let mut t = Tally::new(p.filter_epochs());
    for to in [7, 16, 17, 33, 40] {
        extend(&p, &s, &mut t, to);
    }
    let pieces = result(&p, &s, &t);
    assert_eq!(whole.runs, pieces.runs);
    assert_eq!(whole.score.to_bits(), pieces.score.to_bits());
    assert_eq!(whole.score_se.map(f64::to_bits), pieces.score_se.map(f64::to_bits));
    assert!(whole.score_se.is_some(), "40 runs: a standard error");
    assert_eq!(whole.rmse, pieces.rmse);
    assert_eq!(whole.sigma, pieces.sigma);
    assert_eq!(whole.sample_runs, pieces.sample_runs);
}

#[test]
fn a_point_run_on_from_its_early_stop_is_its_full_count_bit_for_bit() {
    // A confirmation at the report's seed runs on from the search step's
    // runs that stopped early: its answer must be the full count's, the
    // same as from no runs (a far pass stops at the first look).
    let p = prepared("car");
    let s = spec(1.0, 10.0, Level::Tactical, 100);
    let early = Schedule {
        runs: 100,
        early: true,
        max_runs: 100,
    };
    let (stopped, tally) = run_scheduled_from(&p, &s, &early, Tally::new(p.filter_epochs()));
    assert!(
        stopped.early && tally.runs() == EARLY_LOOKS[0],
        "a far pass stops at the first look"
    );
    let fresh = run_point(&p, &s);
    let (on, _) = run_scheduled_from(&p, &s, &Schedule::fixed(100), tally.clone());
    assert_eq!(on.result.runs, 100);
    assert_eq!(on.result.score.to_bits(), fresh.score.to_bits());
    assert_eq!(on.result.score_se.map(f64::to_bits), fresh.score_se.map(f64::to_bits));
    assert_eq!(on.result.rmse, fresh.rmse);
    assert_eq!(on.result.sigma, fresh.sigma);
    // An early schedule given a start starts over: a look before the
    // start's runs could have stopped it.
    let (again, t) = run_scheduled_from(&p, &s, &early, tally);
    assert_eq!((again.result.runs, t.runs()), (EARLY_LOOKS[0], EARLY_LOOKS[0]));
    assert_eq!(again.result.score.to_bits(), stopped.result.score.to_bits());
}

#[test]
fn a_point_stopped_early_agrees_with_its_full_count() {
    // The points of docs/score-coverage.txt and two far from the line, on
    // both profiles: every early decision is the side of 2 the 100 runs
    // give (docs/early-stop.txt: 0 of 931 differed, so one here is a
    // regression, not chance), and the far ones stop at the first look.
    let points = [
        (1.0, 10.0, Level::Tactical, "far pass"),
        (1.0, 72000.0, Level::Tactical, "far fail"),
        (1.0, 2560.0, Level::Tactical, "near"),
        (10.0, 10.0, Level::Low, "near"),
        (10.0, 3620.0, Level::Medium, "near"),
    ];
    let mut early = 0;
    for name in ["car", "quadcopter"] {
        let p = prepared(name);
        for (ba, bg, level, what) in points {
            let s = spec(ba, bg, level, 100);
            let full = run_point(&p, &s);
            let sched = run_scheduled(
                &p,
                &s,
                &Schedule {
                    runs: 100,
                    early: true,
                    max_runs: 100,
                },
            );
            let side = if full.pass { Decision::Pass } else { Decision::Fail };
            assert_eq!(
                sched.decision, side,
                "{name} {what} {bg} deg/h: {:?}",
                sched.result.score
            );
            if sched.early {
                early += 1;
                let r = &sched.result;
                assert!(EARLY_LOOKS.contains(&r.runs) && r.runs < 100);
                // The rule it stopped by: a diverged run, or far from 2.
                let se = r.score_se.unwrap_or(0.0);
                assert!(r.diverged_runs > 0 || (r.score / 2.0).ln().abs() > EARLY_Z * se / r.score);
            } else {
                assert_eq!(sched.result.score.to_bits(), full.score.to_bits());
            }
            if what.starts_with("far") {
                assert!(sched.early && sched.result.runs == EARLY_LOOKS[0], "{name} {what}");
            }
        }
    }
    assert!(early >= 4, "{early} early stops");
}

/// A tactical point on the car whose 95 % interval at 20 runs holds 2:
/// its gyro bias (deg/h), found along 10 deg/h x 2^(k/4).
fn straddling_at_20_runs(p: &PreparedProfile) -> f64 {
    (0..80)
        .map(|k| 10.0 * 2f64.powf(k as f64 / 4.0))
        .find(|&bg| {
            let r = run_point(p, &spec(1.0, bg, Level::Tactical, 20));
            sure_side(&r).is_none() && r.diverged_runs == 0
        })
        .expect("some point along the line straddles 2 at 20 runs")
}

#[test]
fn a_verdict_that_straddles_2_grows_until_its_interval_clears_or_the_budget_ends() {
    let p = prepared("car");
    let bg = straddling_at_20_runs(&p);
    let s = spec(1.0, bg, Level::Tactical, 20);
    let grown = run_scheduled(
        &p,
        &s,
        &Schedule {
            runs: 20,
            early: true,
            max_runs: 160,
        },
    );
    let r = &grown.result;
    assert!([40, 80, 160].contains(&r.runs), "grown by doubling: {} runs", r.runs);
    match grown.decision {
        Decision::Undecided => assert!(r.runs == 160 && sure_side(r).is_none()),
        d => {
            assert_eq!(sure_side(r), Some(d == Decision::Pass));
            // It stopped at the first count that decides.
            let half = run_point(&p, &PointSpec { runs: r.runs / 2, ..s });
            assert!(r.runs == 40 || sure_side(&half).is_none());
        }
    }
    // The grown verdict is the fixed count's at those runs, to the bit
    // (what the report's re-run command gives).
    let fixed = run_point(&p, &PointSpec { runs: r.runs, ..s });
    assert_eq!(fixed.score.to_bits(), r.score.to_bits());
    // Without growth it stays at its runs, decided by the criterion.
    let fixed_20 = run_scheduled(&p, &s, &Schedule::fixed(20));
    assert_eq!(fixed_20.result.runs, 20);
    assert_ne!(fixed_20.decision, Decision::Undecided);
}

#[test]
fn an_undecided_verdict_heads_the_report_and_exits_5() {
    // A datasheet whose car verdict straddles 2 at 10 runs and still does
    // at 20: with --max-runs 20 it is UNDECIDED (interface.md "Exit
    // status" 5); with --fixed-runs it is decided by the criterion.
    let p = prepared("car");
    let dir = std::env::temp_dir().join(format!("imucheck-undecided-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let tactical = std::fs::read_to_string(crate::advisor::root().join("datasheets/tactical.yaml")).unwrap();
    let sheet_at = |bg: f64| {
        let file = dir.join(format!("straddle-{bg}.yaml"));
        std::fs::write(&file, tactical.replace("bias: 10 deg/h", &format!("bias: {bg} deg/h"))).unwrap();
        file
    };
    let still = |runs: usize, bg: f64| {
        let sheet = imucheck::datasheet::Datasheet::read(&sheet_at(bg)).unwrap();
        let r = run_point(
            &p,
            &PointSpec {
                sds: sheet.sds,
                tuning: BiasPsdTuning::default(),
                runs,
                seed: 1,
                filter: imucheck::sim::kf_terms::FilterVariant::Basic,
            },
        );
        sure_side(&r).is_none() && r.diverged_runs == 0
    };
    // Candidates straddling at 10 and at 20 runs; a retuning may rescue
    // one (the headline then PASSES with it, exit 0), so the first that
    // no retuning rescues is the one to show.
    // Up to 10 deg/h x 2^15 = 328,000 deg/h (the method takes 100 deg/s).
    let candidates: Vec<f64> = (0..121)
        .map(|k| (10.0 * 2f64.powf(k as f64 / 8.0) * 100.0).round() / 100.0)
        .filter(|&bg| still(10, bg) && still(20, bg))
        .take(8)
        .collect();
    assert!(
        !candidates.is_empty(),
        "a gyro bias whose car verdict straddles 2 at 10 and 20 runs"
    );
    let json_at = |bg: f64, extra: &[&str]| {
        let file = sheet_at(bg);
        let mut args = vec![
            file.to_str().unwrap().to_string(),
            "--profile".into(),
            "car".into(),
            "--mode".into(),
            "fresh".into(),
            "--runs".into(),
            "10".into(),
            "--no-advice".into(),
            "--format".into(),
            "json".into(),
        ];
        args.extend(extra.iter().map(|e| e.to_string()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        crate::advisor::check(&args)
    };
    let mut shown = None;
    for &bg in &candidates {
        let out = json_at(bg, &["--max-runs", "20"]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let s = &v["sensors"][0];
        let r = &s["results"][0];
        assert_eq!(
            (&r["verdict"], &r["runs"]),
            (&"undecided".into(), &20.into()),
            "{bg} deg/h"
        );
        assert_eq!(v["run"]["max_runs"], 20);
        let (lo, hi) = (r["score_low"].as_f64().unwrap(), r["score_high"].as_f64().unwrap());
        assert!(lo <= 2.0 && 2.0 <= hi, "the interval holds 2: {lo}-{hi}");
        // Not a fail: UNDECIDED with its own tuning, or a PASS retuned.
        assert_eq!(s["verdict_own_tuning"], "undecided");
        match s["verdict"].as_str() {
            Some("undecided") => {
                assert_eq!(out.status.code(), Some(5), "{}", String::from_utf8_lossy(&out.stderr));
                shown = Some(bg);
                break;
            }
            v => assert_eq!((v, out.status.code()), (Some("pass"), Some(0)), "{bg} deg/h"),
        }
    }
    let bg = shown.expect("a straddling sensor no retuning rescues among the candidates");
    let file = sheet_at(bg);
    let run = |extra: &[&str]| json_at(bg, extra);
    // The terminal report says so in its headline.
    let text = crate::advisor::check(&[
        file.to_str().unwrap(),
        "--profile",
        "car",
        "--mode",
        "fresh",
        "--runs",
        "10",
        "--max-runs",
        "20",
        "--no-advice",
    ]);
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(text.contains("UNDECIDED (car at 20 runs: score"), "{text}");
    // --fixed-runs: the criterion decides at 10 runs, exit 0 or 1.
    let fixed = run(&["--fixed-runs"]);
    assert!(matches!(fixed.status.code(), Some(0 | 1)));
    let v: serde_json::Value = serde_json::from_slice(&fixed.stdout).unwrap();
    assert_eq!(v["sensors"][0]["results"][0]["runs"], 10);
    assert_eq!(v["run"]["early_stop"], false);
    // And the two options together are refused, naming both.
    let both = run(&["--fixed-runs", "--max-runs", "20"]);
    assert_eq!(both.status.code(), Some(2));
    let err = String::from_utf8_lossy(&both.stderr);
    assert!(err.contains("--max-runs") && err.contains("--fixed-runs"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_limit_edge_interval_holds_the_edge_over_seeds() {
    // Kept cheap: the tactical datasheet's gyro-bias margin
    // on the car at 6 seeds (100 runs each, the search `check` runs); the
    // geometric mean of their edge estimates lies in at least 4 of their
    // 6 intervals. Measured (examples/edge_coverage, docs/edge-coverage.txt)
    // one seed's interval holds the 20-seed edge in 80 of 83 cases (96.4 %);
    // at a coverage of 0.96 the chance of 3 or fewer of 6 is 0.1 %
    // (binomial), the false-alarm rate of this test (at 0.9, 1.6 %).
    use imucheck::advisor::MonteCarloJudge;
    use imucheck::advisor::remedy::{RESOLUTION, edge_interval, edge_on_verdicts};
    use imucheck::advisor::search::{Parameter, limit_factor, margin_ceiling};
    let sheet = imucheck::datasheet::Datasheet::read(&crate::advisor::root().join("datasheets/tactical.yaml")).unwrap();
    let profiles = vec!["car".to_string()];
    let edges: Vec<_> = (1..=6u64)
        .map(|seed| {
            let judge = MonteCarloJudge::builtin(&["car"], 100, seed, BiasPsdTuning::default()).unwrap();
            let at = |k: f64| Parameter::GyroBias.scaled(&sheet.sds, k);
            let (ceiling, _) = margin_ceiling(&judge, &profiles, &sheet.sds, Parameter::GyroBias);
            let k = limit_factor(&judge, &profiles, &sheet.sds, Parameter::GyroBias, true).unwrap();
            let k = edge_on_verdicts(&judge, &profiles, k, &at, ceiling, true).unwrap();
            edge_interval(&judge, &profiles, k, k * RESOLUTION, &at).expect("an edge")
        })
        .collect();
    let mean = (edges.iter().map(|e| e.at.ln()).sum::<f64>() / 6.0).exp();
    let held = edges.iter().filter(|e| e.lo <= mean && mean <= e.hi).count();
    assert!(held >= 4, "{held} of 6 hold the 6-seed edge {mean}: {edges:?}");
    // Each interval holds its own estimate, and is narrower than the
    // factor 2 a single rung stride spans.
    for e in &edges {
        assert!(e.lo <= e.at && e.at <= e.hi && e.hi / e.lo < 2.0, "{e:?}");
    }
}
