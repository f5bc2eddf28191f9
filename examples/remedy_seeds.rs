//! Every remedy offered for the shipped datasheets
//! (alone and as arrays of 4 and 64), searched at seed 1 and confirmed by
//! the advisor at the next [`CONFIRM_SEEDS`] (fresh Monte Carlo),
//! re-simulated at the two seeds after those, which no search saw, on
//! every profile: limits and margins, combined plans, array sizes,
//! retunings. Prints one line per remedy and the count that hold.
//!
//!     cargo run --release --example remedy_seeds [datasheets/FILE.yaml ...]
use imucheck::advisor::retune::CONFIRM_SEEDS;
use imucheck::advisor::{Judge, MonteCarloJudge, Scope, evaluate_sizes, plan_point};
use imucheck::datasheet::Datasheet;
use imucheck::mc::montecarlo::PreparedProfile;
use imucheck::mc::point::{BiasPsdTuning, ErrorSds};
use imucheck::motion::builtin;

fn main() {
    let mut files: Vec<String> = std::env::args().skip(1).collect();
    if files.is_empty() {
        let mut all: Vec<String> = std::fs::read_dir("datasheets")
            .unwrap()
            .map(|e| e.unwrap().path().display().to_string())
            .filter(|p| p.ends_with(".yaml"))
            .collect();
        all.sort();
        files = all;
    }
    let prep = || -> Vec<PreparedProfile> {
        ["car", "quadcopter"]
            .iter()
            .map(|n| PreparedProfile::new(n, &builtin::builtin(n).unwrap().render()).unwrap())
            .collect()
    };
    let judge = MonteCarloJudge::new(prep(), 100, 1, BiasPsdTuning::default());
    let fresh_seeds = [2 + CONFIRM_SEEDS, 3 + CONFIRM_SEEDS];
    let others: Vec<MonteCarloJudge> = fresh_seeds
        .iter()
        .map(|&s| MonteCarloJudge::new(prep(), 100, s, BiasPsdTuning::default()))
        .collect();
    let profiles = judge.profiles();
    let (mut held, mut total) = (0, 0);
    let mut check = |what: String, sds: &ErrorSds, tuning: Option<BiasPsdTuning>| {
        let mut worst: f64 = 0.0;
        let mut ok = true;
        for j in &others {
            for p in &profiles {
                let r = match tuning {
                    None => j.judge(p, sds),
                    Some(t) => j.judge_with(p, sds, &t, j.seed).0,
                };
                ok &= r.pass;
                worst = worst.max(if r.diverged_runs > 0 { f64::INFINITY } else { r.score });
            }
        }
        total += 1;
        held += usize::from(ok);
        println!(
            "{} | {what} | worst at seeds {fresh_seeds:?}: {worst:.3}",
            if ok { "holds" } else { "FAILS" }
        );
    };
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let sheet = Datasheet::parse(&text, std::path::Path::new(f)).unwrap();
        let t0 = std::time::Instant::now();
        let reports = evaluate_sizes(&judge, &sheet, &[1, 4, 64], Scope::Full, &|_| {});
        eprintln!("{f}: searched in {:.1} s", t0.elapsed().as_secs_f64());
        for r in &reports {
            let sds = r.sds();
            let name = format!("{} x{}", sheet.name, r.array);
            for a in &r.advice {
                if let (Some(limit), true) = (a.limit, a.current > 0.0) {
                    let k = limit / a.current;
                    check(
                        format!(
                            "{name}: {} {} -> {:.4} {}",
                            a.parameter.name(),
                            a.current,
                            limit,
                            a.parameter.unit().0
                        ),
                        &a.parameter.scaled(&sds, k),
                        None,
                    );
                }
            }
            if let Some(plan) = &r.plan {
                check(format!("{name}: combined plan"), &plan_point(&sds, plan), None);
            }
            if let Some(t) = r.retuning.as_ref().filter(|t| t.pass()) {
                check(format!("{name}: retuning"), &sds, Some(t.tuning));
            }
        }
        if let Some(n) = reports[0].array_needed {
            check(format!("{}: array_needed {n}", sheet.name), &sheet.sds.array(n), None);
        }
        if let (Some(n), Some(typical)) = (
            reports[0].typical.as_ref().and_then(|t| t.array_needed),
            sheet.typical_sds(),
        ) {
            check(
                format!("{}: typical-value array_needed {n}", sheet.name),
                &typical.array(n),
                None,
            );
        }
    }
    println!("{held} of {total} remedies hold at seeds {fresh_seeds:?} on both profiles");
}
