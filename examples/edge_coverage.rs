//! The measurement behind a limit's edge interval
//! (`advisor::remedy::edge_interval`, method.md §5 "Edges"): how often the
//! 95 % interval of one seed's pass/fail edge contains the edge over 20
//! seeds (the geometric mean of their 20 estimates). Limits along one
//! parameter with the others as the datasheet gives them, each on one
//! profile: the tactical datasheet's and the HG1700's gyro-bias margins on
//! the car and the quadcopter, the ICM-42688-P's gyro-bias margins on both
//! and its accelerometer-bias margin on the car (the HG1700's margins
//! reach the search's 1000x, and the tactical accelerometer bias's the
//! physical limit, 1 g, before any edge: no edge to measure; the
//! ICM-42688-P's accelerometer bias turns through diverged runs at most
//! seeds, where no interval is given). Per seed, a fresh Monte Carlo
//! of 100 fixed runs, the search as `check` runs it (log bisection to 10 %,
//! then the edge on the 1.1^i ladder), and the interval from the two rungs
//! beside the edge.
//!
//!     cargo run --release --example edge_coverage > docs/edge-coverage.txt
use imucheck::advisor::MonteCarloJudge;
use imucheck::advisor::remedy::{RESOLUTION, edge_interval, edge_on_verdicts};
use imucheck::advisor::search::{Parameter, limit_factor, margin_ceiling, passes_all};
use imucheck::datasheet::Datasheet;
use imucheck::mc::point::BiasPsdTuning;

const SEEDS: u64 = 20;

fn main() {
    let sheet = |f: &str| Datasheet::read(std::path::Path::new(f)).expect("run from the repository root");
    let tactical = sheet("datasheets/tactical.yaml");
    let hg1700 = sheet("datasheets/hg1700.yaml");
    let icm = sheet("datasheets/icm42688p.yaml");
    let limits = [
        (&tactical, Parameter::GyroBias, "car"),
        (&tactical, Parameter::GyroBias, "quadcopter"),
        (&hg1700, Parameter::GyroBias, "car"),
        (&hg1700, Parameter::GyroBias, "quadcopter"),
        (&icm, Parameter::GyroBias, "car"),
        (&icm, Parameter::GyroBias, "quadcopter"),
        (&icm, Parameter::AccelBias, "car"),
    ];
    println!("# limit\tprofile\tseed\tedge (x the datasheet)\tinterval lo\tinterval hi");
    let (mut covered, mut cases) = (0, 0);
    let mut summary = Vec::new();
    for (sheet, param, profile) in limits {
        let profiles = vec![profile.to_string()];
        let mut edges = Vec::new();
        for seed in 1..=SEEDS {
            let judge = MonteCarloJudge::builtin(&[profile], 100, seed, BiasPsdTuning::default()).unwrap();
            let sds = &sheet.sds;
            let at = |k: f64| param.scaled(sds, k);
            let passes = passes_all(&judge, &profiles, sds);
            let (ceiling, _) = margin_ceiling(&judge, &profiles, sds, param);
            let edge = limit_factor(&judge, &profiles, sds, param, passes)
                .and_then(|k| edge_on_verdicts(&judge, &profiles, k, &at, if passes { ceiling } else { 1.0 }, true))
                .and_then(|k| edge_interval(&judge, &profiles, k, k * RESOLUTION, &at));
            match edge {
                Some(e) => {
                    println!(
                        "{} {}\t{profile}\t{seed}\t{:.4}\t{:.4}\t{:.4}",
                        sheet.name,
                        param.words(),
                        e.at,
                        e.lo,
                        e.hi
                    );
                    edges.push(e);
                }
                None => println!("{} {}\t{profile}\t{seed}\tno edge", sheet.name, param.words()),
            }
        }
        let n = edges.len() as f64;
        if edges.is_empty() {
            summary.push(format!(
                "# {} {} on {profile}: no edge at any seed",
                sheet.name,
                param.words()
            ));
            continue;
        }
        let mean = (edges.iter().map(|e| e.at.ln()).sum::<f64>() / n).exp();
        let sd = (edges.iter().map(|e| (e.at.ln() - mean.ln()).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let hits = edges.iter().filter(|e| e.lo <= mean && mean <= e.hi).count();
        let half = edges.iter().map(|e| 0.5 * (e.hi / e.lo).ln()).sum::<f64>() / n;
        covered += hits;
        cases += edges.len();
        summary.push(format!(
            "# {} {} on {profile}: 20-seed edge {mean:.4} x the datasheet, seed-to-seed SD of ln(edge) {sd:.3}, mean ln half-width {half:.3}; {hits} of {} intervals hold it",
            sheet.name,
            param.words(),
            edges.len()
        ));
    }
    for s in summary {
        println!("{s}");
    }
    println!(
        "# {cases} seed-limit cases: one seed's edge interval holds the 20-seed edge in {covered} ({:.1} %)",
        100.0 * covered as f64 / cases.max(1) as f64
    );
}
