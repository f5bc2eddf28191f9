//! The measurement behind early stopping
//! (`mc::sequential`, method.md §2 "Runs that adapt"): how often a verdict
//! decided at an early look differs from the verdict at the full 100 runs,
//! and how many runs it spares, for several look schedules and margins.
//!
//! Points: each shipped datasheet alone and as arrays of 4, 16, 64 and
//! 256, and random points (a level drawn for each of the accelerometer
//! and gyro, biases and noises log-uniform over the table's span, 1-in-3
//! of them with their biases divided by 10-1000 to reach the low-bias
//! corner), on both built-in profiles, the default tuning, seed 1; and,
//! to crowd the pass line, the tactical datasheet with its gyro bias
//! times 2^(k/2) and the study's low, medium and high levels at 10 mg
//! along gyro bias (10 deg/h times 2^(k/2)), each at seeds 1-4. For
//! each, the tally is scored at 16, 24, 32, 48, 64 and 80 runs and at 100.
//! A schedule stops at its first look where a run diverged (a fail) or
//! |ln(score / 2)| > z · se / score; a false decision is one whose side
//! differs from the 100-run verdict.
//!
//!     cargo run --release --example early_stop [RANDOM_POINTS_PER_PROFILE] > docs/early-stop.txt
use imucheck::datasheet::Datasheet;
use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, extend, result};
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
use imucheck::mc::tally::Tally;
use imucheck::motion::builtin;
use imucheck::sim::earth::{DEG_TO_RAD, G_0};
use rand::{Rng, SeedableRng};

const LOOKS: [usize; 7] = [16, 24, 32, 48, 64, 80, 100];

/// Log-uniform in [lo, hi].
fn log_uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    (lo.ln() + u * (hi.ln() - lo.ln())).exp()
}

/// (score, se, diverged runs) at each of [`LOOKS`].
type Looks = Vec<(f64, Option<f64>, usize)>;

fn main() {
    let random: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(100);
    let mut files: Vec<_> = std::fs::read_dir("datasheets")
        .expect("run from the repository root")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    let mut points: Vec<(String, ErrorSds)> = Vec::new();
    for f in &files {
        let sheet = Datasheet::read(f).unwrap();
        for n in [1u32, 4, 16, 64, 256] {
            points.push((format!("{} x{n}", sheet.name), sheet.sds.array(n)));
        }
    }
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(22);
    for k in 0..random {
        let la = Level::ALL[(rng.next_u64() % 6) as usize];
        let lg = Level::ALL[(rng.next_u64() % 6) as usize];
        let low = if k % 3 == 2 {
            log_uniform(&mut rng, 10.0, 1000.0)
        } else {
            1.0
        };
        let s = ErrorSds::from_levels(
            log_uniform(&mut rng, 0.1, 215.0) * 1e-3 * G_0 / low,
            log_uniform(&mut rng, 0.1, 72000.0) * DEG_TO_RAD / 3600.0 / low,
            log_uniform(&mut rng, 50.0, 500.0) * 1e-6 * G_0,
            log_uniform(&mut rng, 0.01, 6.5) * DEG_TO_RAD / 60.0,
            la,
            lg,
        );
        points.push((format!("random {k} ({}/{})", la.name(), lg.name()), s));
    }
    let mut points: Vec<(String, ErrorSds, u64)> = points.into_iter().map(|(w, s)| (w, s, 1)).collect();
    let tactical = Datasheet::read(std::path::Path::new("datasheets/tactical.yaml")).unwrap();
    for k in 0..24 {
        let f = 2f64.powf(k as f64 / 2.0);
        let mut s = tactical.sds;
        s.gyro_bias *= f;
        for seed in 1..=4 {
            points.push((format!("tactical, gyro bias x{f:.0}"), s, seed));
        }
    }
    for level in [Level::Low, Level::Medium, Level::High] {
        for k in 0..24 {
            let bg = 10.0 * 2f64.powf(k as f64 / 2.0);
            let s = ErrorSds::from_levels(
                10e-3 * G_0,
                bg * DEG_TO_RAD / 3600.0,
                100e-6 * G_0,
                0.01 * DEG_TO_RAD / 60.0,
                level,
                level,
            );
            for seed in 1..=4 {
                points.push((format!("{} levels, 10 mg, {bg:.0} deg/h", level.name()), s, seed));
            }
        }
    }
    let mut all: Vec<(String, Looks)> = Vec::new();
    for name in ["car", "quadcopter"] {
        let prep = PreparedProfile::new(name, &builtin::builtin(name).unwrap().render()).unwrap();
        for (what, sds, seed) in &points {
            let spec = PointSpec {
                sds: *sds,
                tuning: BiasPsdTuning::default(),
                runs: 100,
                seed: *seed,
                filter: imucheck::sim::kf_terms::FilterVariant::Basic,
            };
            let mut tally = Tally::new(prep.filter_epochs());
            let looks: Looks = LOOKS
                .iter()
                .map(|&n| {
                    extend(&prep, &spec, &mut tally, n);
                    let r = result(&prep, &spec, &tally);
                    (r.score, r.score_se, r.diverged_runs)
                })
                .collect();
            let line = looks
                .iter()
                .zip(LOOKS)
                .map(|((s, se, d), n)| format!("{n}:{s:.3}±{:.3}/{d}", se.unwrap_or(f64::NAN)))
                .collect::<Vec<_>>()
                .join(" ");
            println!("# {name}\t{what}\tseed {seed}\t{line}");
            all.push((format!("{name} {what} seed {seed}"), looks));
        }
    }
    let full = LOOKS.len() - 1;
    let verdict = |l: &(f64, Option<f64>, usize)| l.2 == 0 && l.0 <= 2.0;
    let near = |l: &(f64, Option<f64>, usize)| l.2 == 0 && (1.2..=3.5).contains(&l.0);
    println!(
        "# {} points ({} per profile); 100-run passes: {}; 100-run scores from 1.2 to 3.5: {}",
        all.len(),
        points.len(),
        all.iter().filter(|(_, l)| verdict(&l[full])).count(),
        all.iter().filter(|(_, l)| near(&l[full])).count()
    );
    println!("schedule\tz\tstopped early\tof them scoring 1.2-3.5 at 100\tfalse decisions\tmean runs\truns spared");
    let schedules: [&[usize]; 4] = [&[32, 64], &[32, 48, 64, 80], &[16, 32, 64], &[24, 48, 80]];
    for sched in schedules {
        for z in [2.5, 3.0, 3.5, 4.0, 5.0] {
            let (mut early, mut early_near, mut wrong, mut runs) = (0, 0, 0, 0usize);
            let mut wrong_lines = Vec::new();
            for (what, looks) in &all {
                let mut used = 100;
                for &n in sched {
                    let l = looks[LOOKS.iter().position(|&x| x == n).unwrap()];
                    let side = if l.2 > 0 {
                        Some(false)
                    } else {
                        l.1.filter(|se| se.is_finite() && *se > 0.0)
                            .and_then(|se| ((l.0 / 2.0).ln().abs() > z * se / l.0).then_some(l.0 <= 2.0))
                    };
                    if let Some(pass) = side {
                        early += 1;
                        early_near += usize::from(near(&looks[full]));
                        used = n;
                        if pass != verdict(&looks[full]) {
                            wrong += 1;
                            wrong_lines.push(format!(
                                "#   {what}: at {n} runs {:.3}, at 100 {:.3}",
                                l.0, looks[full].0
                            ));
                        }
                        break;
                    }
                }
                runs += used;
            }
            let mean = runs as f64 / all.len() as f64;
            println!(
                "{}\t{z}\t{early}\t{early_near}\t{wrong}\t{mean:.1}\t{:.1} %",
                sched.iter().map(usize::to_string).collect::<Vec<_>>().join(","),
                100.0 * (1.0 - mean / 100.0)
            );
            for w in wrong_lines {
                println!("{w}");
            }
        }
    }
}
