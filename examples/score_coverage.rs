//! The measurement behind a score's interval: how often the
//! 95 % interval of one seed's score contains the mean score over 20
//! independent seeds. Up to 8 points per profile with seed-1 scores from
//! 1.5 to 3, at most two of a kind (the shipped datasheets alone and as
//! arrays of 4, 16 and 64; the study's tactical level with its gyro bias
//! scaled; the study's low, medium and high levels at 10 mg along gyro
//! bias), 100 runs, the default tuning; per point, seeds 1-20. Three
//! intervals from the grouped jackknife's standard error `se`
//! (mc::score::score_spread): normal, `score ± 1.96 se`; log-normal,
//! `score · exp(±1.96 se / score)`; Student's, `score ± t(0.975, 9) se`
//! (`mc::score::score_interval`: the se comes from 10 jackknife groups).
//! Prints one line per point and the coverage of each.
//!
//!     cargo run --release --example score_coverage > docs/score-coverage.txt
use imucheck::datasheet::Datasheet;
use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
use imucheck::mc::score::score_interval;
use imucheck::motion::builtin;
use imucheck::sim::earth::{DEG_TO_RAD, G_0};

const SEEDS: u64 = 20;
const RUNS: usize = 100;
const Z: f64 = 1.959_963_984_540_054;

fn main() {
    let profiles: Vec<PreparedProfile> = ["car", "quadcopter"]
        .iter()
        .map(|n| PreparedProfile::new(n, &builtin::builtin(n).unwrap().render()).unwrap())
        .collect();
    let score = |p: &PreparedProfile, sds: &ErrorSds, seed: u64| {
        let r = run_point(
            p,
            &PointSpec {
                sds: *sds,
                tuning: BiasPsdTuning::default(),
                runs: RUNS,
                seed,
                filter: imucheck::sim::kf_terms::FilterVariant::Basic,
            },
        );
        (r.score, r.score_se, r.diverged_runs)
    };
    // Candidates: each shipped datasheet at 1, 4, 16, 64; the tactical
    // level with its gyro bias times 2^k.
    let mut files: Vec<_> = std::fs::read_dir("datasheets")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    let mut candidates: Vec<(String, ErrorSds)> = Vec::new();
    for f in &files {
        let sheet = Datasheet::read(f).unwrap();
        for n in [1u32, 4, 16, 64] {
            candidates.push((format!("{} x{n}", sheet.name), sheet.sds.array(n)));
        }
    }
    let tactical = Datasheet::read(std::path::Path::new("datasheets/tactical.yaml")).unwrap();
    for k in 0..24 {
        let f = 2f64.powf(k as f64 / 2.0);
        let mut s = tactical.sds;
        s.gyro_bias *= f;
        candidates.push((format!("tactical, gyro bias x{f:.0}"), s));
    }
    // The study's grid: 10 mg accelerometer bias, gyro bias from 10 deg/h
    // in steps of 2^(1/4), at the low, medium and high levels.
    for level in [Level::Low, Level::Medium, Level::High] {
        for k in 0..40 {
            let gyro_dph = 10.0 * 2f64.powf(k as f64 / 4.0);
            let s = ErrorSds::from_levels(
                10e-3 * G_0,
                gyro_dph * DEG_TO_RAD / 3600.0,
                100e-6 * G_0,
                0.01 * DEG_TO_RAD / 60.0,
                level,
                level,
            );
            candidates.push((format!("{} levels, 10 mg, {gyro_dph:.0} deg/h", level.name()), s));
        }
    }
    println!(
        "# point\tprofile\tseed-1 score\t20-seed mean\tseed-to-seed SD\tmean jackknife se\tnormal covers\tlog-normal covers\tt(9) covers"
    );
    let (mut points, mut cover_n, mut cover_l, mut cover_t, mut cases) = (0, 0, 0, 0, 0);
    for p in &profiles {
        let mut taken = 0;
        let mut families: Vec<String> = Vec::new();
        for (name, sds) in &candidates {
            if taken >= 8 {
                break;
            }
            // At most two points of one family (the text before the first
            // comma or " x"), so the points spread over kinds of sensor.
            let family = name.split([',', 'x']).next().unwrap_or(name);
            if families.iter().filter(|f| *f == family).count() >= 2 {
                continue;
            }
            let (s1, _, d1) = score(p, sds, 1);
            if d1 > 0 || !(1.5..=3.0).contains(&s1) {
                continue;
            }
            let all: Vec<(f64, Option<f64>, usize)> = (1..=SEEDS).map(|seed| score(p, sds, seed)).collect();
            if all.iter().any(|(_, se, d)| *d > 0 || se.is_none()) {
                println!("# {name} on {}: a seed diverged or has no se; left out", p.name);
                continue;
            }
            taken += 1;
            points += 1;
            families.push(family.to_string());
            let n = all.len() as f64;
            let mean = all.iter().map(|a| a.0).sum::<f64>() / n;
            let sd = (all.iter().map(|a| (a.0 - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let mean_se = all.iter().map(|a| a.1.unwrap()).sum::<f64>() / n;
            let normal = all
                .iter()
                .filter(|(s, se, _)| (s - mean).abs() <= Z * se.unwrap())
                .count();
            let lognormal = all
                .iter()
                .filter(|(s, se, _)| {
                    let w = Z * se.unwrap() / s;
                    s * (-w).exp() <= mean && mean <= s * w.exp()
                })
                .count();
            let student = all
                .iter()
                .filter(|(s, se, _)| score_interval(*s, *se).is_some_and(|(lo, hi)| lo <= mean && mean <= hi))
                .count();
            cover_t += student;
            cover_n += normal;
            cover_l += lognormal;
            cases += all.len();
            println!(
                "{name}\t{}\t{s1:.3}\t{mean:.3}\t{sd:.3}\t{mean_se:.3}\t{normal}/{n}\t{lognormal}/{n}\t{student}/{n}",
                p.name,
                n = all.len()
            );
        }
    }
    println!(
        "{points} points, {cases} seed-point cases: the 20-seed mean lies in the normal interval in {cover_n} ({:.1} %), the log-normal in {cover_l} ({:.1} %), Student's t(9) in {cover_t} ({:.1} %)",
        100.0 * cover_n as f64 / cases as f64,
        100.0 * cover_l as f64 / cases as f64,
        100.0 * cover_t as f64 / cases as f64
    );
}
