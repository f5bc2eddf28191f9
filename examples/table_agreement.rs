//! The boundary table against fresh Monte Carlo (boundary/README.md,
//! "Agreement"): random points across the whole space, both profiles,
//! mostly off the grid, a third of them arrays of the shipped sensors.
//! For each: the table's answer (as `--mode table` gives it) and a fresh
//! Monte Carlo (100 runs, seed 1, the default tuning). Prints the
//! agreement among the table's confident answers, the share it marks
//! marginal, and every disagreement. Then, as `check` decides a verdict
//! (method.md §2 "Runs that adapt"): each marginal point run
//! again with early stops and growth up to 800 runs, with how many the
//! 100 runs already decide, how many more runs decide, how many stay
//! undecided, and the time each way.
//!
//!     cargo run --release --example table_agreement [POINTS_PER_PROFILE]
use imucheck::boundary::lookup::{Confidence, lookup};
use imucheck::boundary::{embedded, table_spec};
use imucheck::datasheet::Datasheet;
use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::{AccelHigherOrder, ErrorSds, GyroHigherOrder, Level};
use imucheck::mc::sequential::{Decision, Schedule, run_scheduled, sure_side};
use imucheck::motion::builtin;
use rand::{Rng, SeedableRng};

const G_0: f64 = 9.80665;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// Log-uniform in [lo, hi].
fn log_uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    (lo.ln() + u * (hi.ln() - lo.ln())).exp()
}

/// A random point off the grid: biases and noises log-uniform over the
/// grid's span (accel noise from 50 ug/rtHz, below the grid's least),
/// higher-order figures log-uniform between two adjacent levels.
fn random_point(rng: &mut impl Rng) -> ErrorSds {
    let mut pick = |n: u64| (rng.next_u64() % n) as usize;
    let (la, lg) = (pick(6), pick(6));
    let between = |rng: &mut dyn FnMut() -> f64, lo: f64, hi: f64| lo + (hi - lo) * rng();
    let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let lower = |l: usize| if l == 0 { 0 } else { l - 1 };
    let (a_lo, a_hi) = (Level::ALL[lower(la)].accel(), Level::ALL[la].accel());
    let (g_lo, g_hi) = (Level::ALL[lower(lg)].gyro(), Level::ALL[lg].gyro());
    let accel_ho = AccelHigherOrder {
        scale_factor: between(&mut u, a_lo.scale_factor * 0.5, a_hi.scale_factor),
        cross_axis: between(&mut u, a_lo.cross_axis * 0.5, a_hi.cross_axis),
    };
    let gyro_ho = GyroHigherOrder {
        scale_factor: between(&mut u, g_lo.scale_factor * 0.5, g_hi.scale_factor),
        cross_axis: between(&mut u, g_lo.cross_axis * 0.5, g_hi.cross_axis),
        g_sensitivity: between(&mut u, g_lo.g_sensitivity * 0.5, g_hi.g_sensitivity),
    };
    let mut s = ErrorSds::from_levels(
        log_uniform(rng, 0.1, 215.0) * 1e-3 * G_0,
        log_uniform(rng, 0.1, 72000.0) * DEG / 3600.0,
        log_uniform(rng, 50.0, 500.0) * 1e-6 * G_0,
        log_uniform(rng, 0.01, 6.5) * DEG / 60.0,
        Level::Tactical,
        Level::Tactical,
    );
    s.accel_ho = accel_ho;
    s.gyro_ho = gyro_ho;
    s
}

fn main() {
    let per_profile: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(150);
    let mut sheets: Vec<Datasheet> = std::fs::read_dir("datasheets")
        .expect("run from the repository root")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .map(|p| Datasheet::read(&p).expect("shipped datasheets read"))
        .collect();
    sheets.sort_by(|a, b| a.name.cmp(&b.name));
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(2026);
    let (mut confident, mut agree, mut marginal, mut total) = (0, 0, 0, 0);
    let mut disagreements = Vec::new();
    // Per marginal point: (decided at 100 runs, decision grown, runs, s at 100, s grown).
    let mut grown: Vec<(bool, Decision, usize, f64, f64)> = Vec::new();
    for name in ["car", "quadcopter"] {
        let spec = table_spec(name).unwrap();
        let table = embedded::table(name).unwrap().expect("an embedded table");
        let (done, all) = table.coverage();
        println!("{name}: table {done} of {all} points computed");
        let prep = PreparedProfile::new(name, &builtin::builtin(name).unwrap().render()).unwrap();
        for k in 0..per_profile {
            // A third arrays of shipped sensors, the rest random points.
            let (what, s) = if k % 3 == 2 {
                let sheet = &sheets[(rng.next_u64() % sheets.len() as u64) as usize];
                let n = [2u32, 4, 9, 16, 64][(rng.next_u64() % 5) as usize];
                (format!("{} x{n}", sheet.name), sheet.sds.array(n))
            } else {
                ("random".to_string(), random_point(&mut rng))
            };
            let a = lookup(&table, &s);
            let point = PointSpec {
                sds: s,
                tuning: spec.tuning,
                runs: 100,
                seed: 1,
                filter: imucheck::sim::kf_terms::FilterVariant::Basic,
            };
            let t0 = std::time::Instant::now();
            let r = run_point(&prep, &point);
            let fixed_secs = t0.elapsed().as_secs_f64();
            total += 1;
            let line = format!(
                "{name} {what}: accel bias {:.4} mg, gyro bias {:.4} deg/h, accel noise {:.1} ug/rtHz, gyro noise {:.4} deg/rth, levels {:?}/{:?}: table {} {:.3}, Monte Carlo {} {:.3} ({} diverged)",
                s.accel_bias.max() / (1e-3 * G_0),
                s.gyro_bias.max() / (DEG / 3600.0),
                s.accel_noise / (1e-6 * G_0),
                s.gyro_noise / (DEG / 60.0),
                imucheck::boundary::lookup::level_at_least(&s, false),
                imucheck::boundary::lookup::level_at_least(&s, true),
                if a.pass { "pass" } else { "fail" },
                a.score,
                if r.pass { "pass" } else { "fail" },
                r.score,
                r.diverged_runs
            );
            match a.confidence {
                Confidence::Confident => {
                    confident += 1;
                    if a.pass == r.pass {
                        agree += 1;
                    } else {
                        disagreements.push(line);
                    }
                }
                Confidence::Marginal(why) => {
                    marginal += 1;
                    println!("  marginal ({why}): {line}");
                    let schedule = Schedule {
                        runs: 100,
                        early: true,
                        max_runs: 800,
                    };
                    let t0 = std::time::Instant::now();
                    let d = run_scheduled(&prep, &point, &schedule);
                    let secs = t0.elapsed().as_secs_f64();
                    println!(
                        "    decided as check does: {} at {} runs, score {:.3} ({:.2} s; 100 fixed runs {:.2} s)",
                        d.decision.name(),
                        d.result.runs,
                        d.result.score,
                        secs,
                        fixed_secs
                    );
                    grown.push((sure_side(&r).is_some(), d.decision, d.result.runs, fixed_secs, secs));
                }
            }
        }
    }
    println!(
        "{total} points: {confident} confident, {marginal} marginal ({:.1} %); agreement among the confident {agree} of {confident} ({:.1} %)",
        100.0 * marginal as f64 / total as f64,
        100.0 * agree as f64 / confident.max(1) as f64
    );
    for d in &disagreements {
        println!("  disagreement: {d}");
    }
    let sure_at_100 = grown.iter().filter(|g| g.0).count();
    let more = grown.iter().filter(|g| !g.0 && g.1 != Decision::Undecided).count();
    let undecided = grown.iter().filter(|g| g.1 == Decision::Undecided).count();
    let early = grown.iter().filter(|g| g.2 < 100).count();
    let (t100, tg) = grown.iter().fold((0.0, 0.0), |(a, b), g| (a + g.3, b + g.4));
    let runs: usize = grown.iter().map(|g| g.2).sum();
    println!(
        "{} marginal points decided as check decides them: {early} stop early, {sure_at_100} are decided by their 100 runs' interval, {more} more by growing up to 800 runs, {undecided} stay undecided; {runs} runs in all against {} fixed ({:.1} s against {:.1} s)",
        grown.len(),
        100 * grown.len(),
        tg,
        t100
    );
}
