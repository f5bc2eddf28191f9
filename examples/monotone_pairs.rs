//! Monotone headline verdicts. Random pairs S <= S'
//! (S' drawn over and below the study's range; S the same sensor with its
//! biases and noises cut by random factors, or an array of 4-64 of it),
//! both profiles, fresh Monte Carlo (100 runs, seed 1). The headline is the
//! designer's tuning or a confirmed retuning (method.md §5). Counted: pairs
//! where S' passes with confidence and S fails with confidence (score above
//! 2 by two standard errors, or runs diverged). Separately, along the
//! higher-order levels: S' one level above S, the same biases and noises.
//!
//!     cargo run --release --example monotone_pairs [pairs]
use imucheck::advisor::{Judge, MonteCarloJudge, find_retuning};
use imucheck::mc::montecarlo::PreparedProfile;
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
use imucheck::motion::builtin;
use rand::{Rng, SeedableRng};

const G_0: f64 = 9.80665;
const DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;

/// (confident pass, confident fail) of the headline at `sds`.
fn headline(judge: &MonteCarloJudge, profiles: &[String], sds: &ErrorSds) -> (bool, bool, f64) {
    let results: Vec<_> = profiles.iter().map(|p| judge.judge(p, sds)).collect();
    let worst = results.iter().map(|j| j.score).fold(0.0, f64::max);
    if results.iter().all(|j| j.pass) {
        return (results.iter().all(|j| !j.marginal()), false, worst);
    }
    if let Some(t) = find_retuning(judge, profiles, sds, &[])
        && t.pass()
    {
        return (true, false, t.results.iter().map(|(_, j)| j.score).fold(0.0, f64::max));
    }
    let confident_fail = results
        .iter()
        .any(|j| !j.pass && (j.diverged_runs > 0 || !j.marginal()));
    (false, confident_fail, worst)
}

fn main() {
    let pairs: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(200);
    let prepared: Vec<PreparedProfile> = ["car", "quadcopter"]
        .iter()
        .map(|n| PreparedProfile::new(n, &builtin::builtin(n).unwrap().render()).unwrap())
        .collect();
    let judge = MonteCarloJudge::new(prepared, 100, 1, BiasPsdTuning::default());
    let profiles = judge.profiles();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1818);
    let mut u = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let log_uniform = |u: f64, lo: f64, hi: f64| (lo.ln() + u * (hi / lo).ln()).exp();
    let (mut both_confident, mut violations, mut s_prime_passes) = (0, 0, 0);
    let (mut ho_pairs, mut ho_violations) = (0, 0);
    for i in 0..pairs {
        // S' over the grid and below it; levels up to very-high.
        let la = Level::ALL[(u() * 5.0) as usize % 5];
        let lg = Level::ALL[(u() * 5.0) as usize % 5];
        let worse = ErrorSds::from_levels(
            log_uniform(u(), 0.03, 200.0) * 1e-3 * G_0,
            log_uniform(u(), 0.03, 20_000.0) * DEG_H,
            log_uniform(u(), 50.0, 500.0) * 1e-6 * G_0,
            log_uniform(u(), 0.003, 2.0) * DEG_H * 60.0,
            la,
            lg,
        );
        let better = if i % 2 == 0 {
            let mut s = worse;
            s.accel_bias *= log_uniform(u(), 0.1, 1.0);
            s.gyro_bias *= log_uniform(u(), 0.1, 1.0);
            s.accel_noise *= log_uniform(u(), 0.3, 1.0);
            s.gyro_noise *= log_uniform(u(), 0.3, 1.0);
            s
        } else {
            worse.array([4, 16, 64][(u() * 3.0) as usize % 3])
        };
        let (w_pass, _, w_score) = headline(&judge, &profiles, &worse);
        if w_pass {
            s_prime_passes += 1;
            let (b_pass, b_fail, b_score) = headline(&judge, &profiles, &better);
            if b_pass || b_fail {
                both_confident += 1;
            }
            if b_fail {
                violations += 1;
                eprintln!("VIOLATION {i}: S' {w_score:.2} passes, S {b_score:.2} fails: {worse:?} / {better:?}");
            }
        }
        // Along the levels: the same biases and noises one level lower.
        let (ia, ig) = (
            Level::ALL.iter().position(|l| *l == la).unwrap(),
            Level::ALL.iter().position(|l| *l == lg).unwrap(),
        );
        if ia > 0 && ig > 0 && w_pass {
            let lower = ErrorSds {
                accel_ho: Level::ALL[ia - 1].accel(),
                gyro_ho: Level::ALL[ig - 1].gyro(),
                ..worse
            };
            ho_pairs += 1;
            let (_, f, s) = headline(&judge, &profiles, &lower);
            if f {
                ho_violations += 1;
                eprintln!(
                    "LEVELS {i}: {} {} passes {w_score:.2}, one level lower fails {s:.2}",
                    la.name(),
                    lg.name()
                );
            }
        }
        if (i + 1) % 20 == 0 {
            eprintln!(
                "{} pairs, {s_prime_passes} with S' passing, {violations} violations",
                i + 1
            );
        }
    }
    println!(
        "{pairs} random pairs S <= S': S' passes with confidence in {s_prime_passes}; S then confident in {both_confident}; S fails with confidence in {violations}"
    );
    println!(
        "higher-order levels, one lower on both sensors (S' passing): {ho_pairs} pairs, {ho_violations} where the lower fails with confidence"
    );
}
